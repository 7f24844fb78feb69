//! The export's check: the written bytes read back with the `gltf` crate, the file's own
//! nodes and samplers evaluated at every frame (`Scene`), and each joint's and End Site's
//! position compared with kinema's FK after the unit and axis conversion. The mannequin must
//! be finite, weighted to 1 and bound to joints the skin has.

use glam::{Affine3A, Vec3};
use kinema_bvh::Motion;

use super::GltfError;
use super::export::Take;
use super::scene::Scene;
use crate::edit::WorstMiss;
use crate::pose::{Rig, TranslationMode};

pub(super) fn check(
    bytes: &[u8],
    rig: &Rig,
    motion: &Motion,
    mode: TranslationMode,
    take: &Take,
) -> Result<(), GltfError> {
    let (document, buffers, _) =
        gltf::import_slice(bytes).map_err(|error| GltfError::Read(error.to_string()))?;
    let scene = Scene::new(&document, &buffers)?;
    let names = rig.point_names();
    for (point, name) in names.iter().enumerate() {
        let written = scene.nodes.get(point).map(|node| node.name.as_str());
        if written != Some(name) {
            return Err(GltfError::Invalid(format!(
                "the written file's node {point} is {written:?}, not `{name}` (a bug)"
            )));
        }
    }
    let mut pose = rig.new_pose();
    let mut world: Vec<Affine3A> = Vec::new();
    let mut worst = WorstMiss::default();
    for frame in 0..motion.frame_count().max(1) {
        rig.evaluate_values(motion.frame(frame).unwrap_or(&[]), mode, &mut pose);
        scene.world_at((frame as f64 * motion.frame_time()) as f32, &mut world);
        for (point, want) in pose.positions().enumerate() {
            let want = take.turn * (take.scale * want);
            worst.note(want, Vec3::from(world[point].translation), frame, point);
        }
    }
    if worst.fails() {
        return Err(GltfError::Mismatch {
            point: names[worst.point].clone(),
            frame: worst.frame,
            error: worst.error,
            tolerance: worst.tolerance(),
        });
    }
    check_mesh(&document, &buffers)
}

fn check_mesh(document: &gltf::Document, buffers: &[gltf::buffer::Data]) -> Result<(), GltfError> {
    let joint_count = document
        .skins()
        .next()
        .map_or(0, |skin| skin.joints().count());
    let bad = |what: &str| {
        Err(GltfError::Invalid(format!(
            "the written mannequin has {what} (a bug)"
        )))
    };
    for mesh in document.meshes() {
        for primitive in mesh.primitives() {
            let reader =
                primitive.reader(|buffer| buffers.get(buffer.index()).map(|data| &data.0[..]));
            if let Some(positions) = reader.read_positions()
                && positions.flatten().any(|v| !v.is_finite())
            {
                return bad("a vertex that is not a number");
            }
            if let Some(weights) = reader.read_weights(0)
                && weights
                    .into_f32()
                    .any(|w| (w.iter().sum::<f32>() - 1.0).abs() > 1e-4)
            {
                return bad("weights that do not sum to 1");
            }
            if let Some(joints) = reader.read_joints(0)
                && joints
                    .into_u16()
                    .flatten()
                    .any(|joint| usize::from(joint) >= joint_count)
            {
                return bad("a vertex bound to a joint the skin lacks");
            }
        }
    }
    Ok(())
}
