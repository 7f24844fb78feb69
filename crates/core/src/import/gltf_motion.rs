//! glTF motion as BVH (`convert IN.glb -o OUT.bvh`, and the viewer opening a `.glb`): the
//! first skin's joints become the hierarchy (`joint_tree::Hierarchy`), the nodes' rest transforms
//! the OFFSETs, and the first animation is sampled at the rate of its keys (uneven keys at
//! the smallest step between them).
//!
//! Every joint's BVH rotation and translation come from the world transforms the file gives
//! (`Scene::world_at`), so transforms of nodes between joints (an armature's scale and turn)
//! are kept. A file kinema wrote says, in its scene's extras, which units and up axis the BVH
//! had: those are restored, so BVH → glTF → BVH keeps positions in the BVH's own units and
//! axes. Any other file comes in as glTF has it: metres, Y up. The result is checked like
//! every output (`world_motion::check`). A file that also skins a mesh to those joints
//! brings it as its character.

use std::path::Path;

use glam::{Affine3A, Quat, Vec3};
use kinema_bvh::Bvh;

use super::{Format, ImportError, Imported, MAX_FRAMES, MAX_JOINT_FRAMES, SourceSpace};
use crate::analysis::UpAxis;
use crate::gltf::{GltfError, Scene, placed};
use crate::joint_tree::Hierarchy;
use crate::retarget::RiggedCharacter;
use crate::world_motion::check;

/// The motion in glTF bytes (`.glb`, or `.gltf` with its buffers inline).
pub(super) fn from_bytes(bytes: &[u8]) -> Result<Imported, ImportError> {
    let (document, buffers, _) = crate::gltf::read_bytes(bytes)?;
    imported(&document, &buffers, bytes)
}

/// The motion in a glTF file on disk, read once: a self-contained one (a `.glb`, a `.gltf`
/// with its buffers inline) from its bytes; one whose buffers are files beside it, from its
/// place, which the gltf crate resolves them against.
pub(super) fn open(path: &Path) -> Result<Imported, ImportError> {
    let bytes = std::fs::read(path)?;
    let (document, buffers, _) = match crate::gltf::read_bytes(&bytes) {
        Ok(read) => read,
        Err(_) => crate::gltf::read_file(path)?,
    };
    imported(&document, &buffers, &bytes)
}

fn imported(
    document: &::gltf::Document,
    buffers: &[::gltf::buffer::Data],
    bytes: &[u8],
) -> Result<Imported, ImportError> {
    let source = source_of(document);
    let bvh = from_document(document, buffers, &source)?;
    // Its mesh, where the file skins one and holds its buffers itself (a character reads
    // from one self-contained file); a file that has none, or one not self-contained, comes
    // as its motion alone.
    let character = document
        .meshes()
        .next()
        .and_then(|_| RiggedCharacter::from_bytes(bytes.to_vec()).ok());
    let source = SourceSpace {
        metres_per_unit: Some(source.metres_per_unit),
        up: Some(source.up),
    };
    Ok(Imported {
        character,
        ..Imported::motion(bvh, Format::Gltf, source)
    })
}

/// How a file kinema wrote was converted from its BVH.
struct Source {
    metres_per_unit: f32,
    up: UpAxis,
    frame_time: Option<f64>,
}

fn source_of(document: &::gltf::Document) -> Source {
    let extras = document
        .default_scene()
        .or_else(|| document.scenes().next())
        .and_then(|scene| scene.extras().as_ref().map(|raw| raw.get().to_owned()));
    let kinema = extras
        .and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok())
        .and_then(|value| value.get("kinema").cloned());
    let number = |key: &str| {
        kinema
            .as_ref()
            .and_then(|k| k.get(key))
            .and_then(|v| v.as_f64())
    };
    let metres_per_unit = number("metres_per_unit").filter(|s| s.is_finite() && *s > 0.0);
    let up = (kinema.as_ref())
        .and_then(|k| k.get("source_up"))
        .and_then(|v| v.as_str())
        .and_then(UpAxis::from_name);
    Source {
        metres_per_unit: metres_per_unit.map_or(1.0, |s| s as f32),
        up: up.unwrap_or(UpAxis::Y),
        frame_time: number("frame_time").filter(|t| t.is_finite() && *t > 0.0),
    }
}

fn from_document(
    document: &::gltf::Document,
    buffers: &[::gltf::buffer::Data],
    source: &Source,
) -> Result<Bvh, GltfError> {
    let skin = document.skins().next().ok_or_else(|| {
        GltfError::Invalid(
            "the file has no skin: kinema reads the skeleton from the first skin's joints"
                .to_owned(),
        )
    })?;
    if document.animations().next().is_none() {
        return Err(GltfError::Invalid(
            "the file has no animation: there is no motion to read".to_owned(),
        ));
    }
    let scene = Scene::new(document, buffers)?;
    let skin_nodes: Vec<usize> = skin.joints().map(|node| node.index()).collect();
    if skin_nodes.is_empty() {
        return Err(GltfError::Invalid(
            "the first skin has no joints".to_owned(),
        ));
    }
    let hierarchy = Hierarchy::new(&scene, &skin_nodes);
    let (frame_time, times) = frame_times(&scene, source.frame_time, hierarchy.nodes.len())?;

    // glTF world → the BVH's own space: undo the up turn and the unit scale.
    let to_bvh = source.up.turn_to(UpAxis::Y).inverse().as_quat();
    let scale = 1.0 / source.metres_per_unit;
    let in_bvh = |world: &Affine3A| -> (Vec3, Quat) {
        let (translation, rotation) = placed(world);
        (
            to_bvh * (scale * translation),
            (to_bvh * rotation).normalize(),
        )
    };
    let mut world = Vec::new();
    scene.rest_world(&mut world);
    let rest_nodes: Vec<(Vec3, Quat)> = world.iter().map(in_bvh).collect();
    let rest: Vec<(Vec3, Quat)> = hierarchy
        .nodes
        .iter()
        .map(|&node| rest_nodes[node])
        .collect();
    let mut frames: Vec<Vec<(Vec3, Quat)>> = Vec::with_capacity(times.len());
    for &seconds in &times {
        scene.world_at(seconds, &mut world);
        let pose: Vec<(Vec3, Quat)> = (hierarchy.nodes.iter())
            .map(|&node| in_bvh(&world[node]))
            .collect();
        // A zero scale or a zero quaternion in the file leaves a joint nowhere.
        if let Some(joint) = pose
            .iter()
            .position(|(p, q)| !p.is_finite() || !q.is_finite())
        {
            return Err(GltfError::Invalid(format!(
                "node `{}` at {seconds} s has a transform that is not a number (a zero scale or a zero rotation?)",
                scene.nodes[hierarchy.nodes[joint]].name
            )));
        }
        frames.push(pose);
    }
    let bvh = hierarchy.to_bvh(&scene, &rest_nodes, &rest, &frames, frame_time)?;
    check(&bvh, &frames)?;
    Ok(bvh)
}

/// The frame time and each frame's time: kinema's own frame time where the file says it,
/// else the step the keys are on (`key_step`).
/// Keys closer than this are one key written twice (f32 times of separate tracks differ in
/// their last bits), not a rate of 10 kHz.
const SMALLEST_STEP: f64 = 1e-4;

fn frame_times(
    scene: &Scene,
    frame_time: Option<f64>,
    joint_count: usize,
) -> Result<(f64, Vec<f32>), GltfError> {
    let keys = scene.key_times();
    let (Some(&first), Some(&last)) = (keys.first(), keys.last()) else {
        return Err(GltfError::Invalid("the animation has no keys".to_owned()));
    };
    let step = frame_time.unwrap_or_else(|| key_step(&keys).unwrap_or(1.0 / 30.0));
    let duration = f64::from(last) - f64::from(first);
    if !(duration.is_finite() && step.is_finite() && step > 0.0) {
        return Err(GltfError::Invalid(format!(
            "the animation's keys run from {first} s to {last} s, {step} s apart: not a time Kinema can sample"
        )));
    }
    // Counted in f64 first: keys far apart at a tiny step would overflow a usize.
    let frames = (duration / step + 1e-3).floor() + 1.0;
    let most = MAX_FRAMES.min(MAX_JOINT_FRAMES / joint_count.max(1));
    if frames > most as f64 {
        return Err(GltfError::Invalid(format!(
            "the animation's keys are {step} s apart over {duration} s: {frames} frames of {joint_count} joints, more than kinema reads ({MAX_FRAMES} frames, {MAX_JOINT_FRAMES} joint-frames)"
        )));
    }
    let count = frames as usize;
    let times = (0..count)
        .map(|frame| (f64::from(first) + frame as f64 * step) as f32)
        .collect();
    Ok((step, times))
}

/// The step between the frames the keys are on: the smallest step between distinct keys,
/// taken as the mean of every step that equals it within the rounding of f32 key times (far
/// from zero they hold few bits: around 160 s an f32 step of 1/30 s reads anywhere from
/// 0.033318 to 0.033349), and where the keys lie on a grid of it from first to last, exactly
/// the span over the grid's count, so that keys 1/30 s apart come back as 1/30 s however long
/// the clip. Uneven keys are sampled at the smallest step. `None`: fewer than two distinct keys.
fn key_step(keys: &[f32]) -> Option<f64> {
    let steps: Vec<f64> = (keys.windows(2))
        .map(|pair| f64::from(pair[1]) - f64::from(pair[0]))
        .filter(|step| *step > SMALLEST_STEP)
        .collect();
    let smallest = steps.iter().copied().fold(f64::INFINITY, f64::min);
    if !smallest.is_finite() {
        return None;
    }
    // Each of a step's two key times is off by up to half an f32 ulp of the largest time.
    let largest = keys.iter().fold(1.0f32, |most, key| most.max(key.abs()));
    let rounding = f64::from(largest) * f64::from(f32::EPSILON);
    let alike: Vec<f64> = (steps.iter().copied())
        .filter(|step| *step <= smallest + 2.0 * rounding)
        .collect();
    let mean = alike.iter().sum::<f64>() / alike.len() as f64;
    let span = f64::from(keys[keys.len() - 1]) - f64::from(keys[0]);
    let on_grid = |step: f64| {
        let multiple = step / mean;
        (multiple - multiple.round()).abs() < 0.05
    };
    if steps.iter().all(|&step| on_grid(step)) {
        let count = (span / mean).round().max(1.0);
        return Some(span / count);
    }
    Some(mean)
}

#[cfg(test)]
mod tests {
    use super::key_step;

    #[test]
    fn keys_a_thirtieth_apart_come_back_a_thirtieth_apart_however_long_the_clip() {
        // LAFAN1's walk: 4,918 frames at 30 fps, keys as f32 seconds (the last at 163.9 s).
        let keys: Vec<f32> = (0..4918)
            .map(|frame| (frame as f64 / 30.0) as f32)
            .collect();
        let smallest = (keys.windows(2))
            .map(|pair| f64::from(pair[1]) - f64::from(pair[0]))
            .fold(f64::INFINITY, f64::min);
        assert!(
            (smallest - 1.0 / 30.0).abs() > 1e-6,
            "the f32 rounding this is about is there: {smallest}"
        );
        let step = key_step(&keys).unwrap();
        // As exact as the f32 span allows (163.9 s to within 8e-6 s, over 4,917 steps).
        assert!((step - 1.0 / 30.0).abs() < 1e-8, "{step}");
        let span = f64::from(keys[4917] - keys[0]);
        assert_eq!((span / step + 1e-3).floor() + 1.0, 4918.0);
    }

    #[test]
    fn uneven_keys_are_sampled_at_the_smallest_step_and_a_repeated_key_is_one() {
        assert_eq!(key_step(&[0.0, 0.5, 2.0]), Some(0.5));
        let step = key_step(&[0.0, 0.0000003, 0.25, 0.5, 0.7500001, 1.0]).unwrap();
        assert!((step - 0.25).abs() < 1e-7, "{step}");
        assert_eq!(key_step(&[1.0]), None);
        assert_eq!(key_step(&[1.0, 1.0]), None);
    }
}
