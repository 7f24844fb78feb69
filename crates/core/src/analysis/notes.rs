//! Warnings about a motion that only FK can give (the parser's warnings are about the text).

use kinema_bvh::Motion;

use crate::pose::Rig;

/// One line per finding, naming the joint: position channels that hold world-space positions
/// (see `Rig::world_space_position_joints`).
pub fn motion_notes(rig: &Rig, motion: &Motion) -> Vec<String> {
    let names = rig.point_names();
    rig.world_space_position_joints(motion)
        .into_iter()
        .map(|joint| {
            let root = &names[rig.root_of(joint)];
            format!(
                "`{}`: its position channels follow the root `{root}`'s: they look like \
                 world-space positions, which BVH does not define; they are drawn as local \
                 translations, so the bone to it looks stretched",
                names[joint]
            )
        })
        .collect()
}
