//! A motion played on the spot: each root's travel across the floor held, as the library's
//! tiles show their clips, so a walk walks in its cell instead of out of it.

use kinema_bvh::{Bvh, ModelError, Motion};

use super::convert::{position_columns, travelling_joints};
use crate::analysis::UpAxis;

/// `bvh` with the position channels that carry its travel (each root's, or the top-most
/// joint's with any under a root that has none) along the two floor axes (those beside `up`)
/// held at their first frame's values. Its height (a jump, a crouch), its rotations (a turn
/// on the spot) and every other joint stay as they are. The values are changed where they
/// are, not copied (a library holds thousands); the parser's warnings are not carried over.
pub fn hold_roots_in_place(bvh: Bvh, up: UpAxis) -> Result<Bvh, ModelError> {
    let (skeleton, motion, _) = bvh.into_parts();
    let (frame_time, frame_count, width) = (
        motion.frame_time(),
        motion.frame_count(),
        motion.channel_count(),
    );
    let mut values = motion.into_values();
    for root in travelling_joints(skeleton.joints()) {
        let columns = position_columns(&skeleton.joints()[root]);
        for (axis, column) in columns.into_iter().enumerate() {
            let Some(column) = column.filter(|_| axis != up.index()) else {
                continue;
            };
            let Some(&first) = values.get(column) else {
                continue;
            };
            for row in values.chunks_exact_mut(width.max(1)) {
                row[column] = first;
            }
        }
    }
    let held = Motion::new(frame_time, frame_count, width, values)?;
    Bvh::new(skeleton, held)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::{Rig, TranslationMode};

    #[test]
    fn a_walk_stays_on_its_spot_and_keeps_its_height_and_turns() {
        let path = kinema_testkit::file("corpus/mixamo_standard_walk.bvh").unwrap();
        let walk = kinema_bvh::load(&path).unwrap();
        let held = hold_roots_in_place(walk.clone(), UpAxis::Y).unwrap();
        let rig = Rig::new(walk.skeleton(), walk.motion()).unwrap();
        let (mut a, mut b) = (rig.new_pose(), rig.new_pose());
        let last = walk.motion().frame_count() - 1;
        let root_at = |bvh: &Bvh, frame: usize, pose: &mut crate::pose::Pose| {
            rig.evaluate_values(
                bvh.motion().frame(frame).unwrap(),
                TranslationMode::Auto,
                pose,
            );
            pose.position(0)
        };
        let travel = root_at(&walk, last, &mut a) - root_at(&walk, 0, &mut b);
        assert!(travel.length() > 50.0, "the walk travels {travel}");
        let (start, end) = (root_at(&held, 0, &mut a), root_at(&held, last, &mut b));
        assert_eq!((start.x, start.z), (end.x, end.z), "held on the floor");
        assert_eq!(
            end.y,
            root_at(&walk, last, &mut a).y,
            "its height still moves"
        );
        let rotations = |bvh: &Bvh| bvh.motion().frame(last).unwrap()[3..6].to_vec();
        assert_eq!(rotations(&held), rotations(&walk));
    }
}
