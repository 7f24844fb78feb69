//! glTF motion back to BVH (`convert IN.glb -o OUT.bvh`, and the viewer opening a `.glb`):
//! the first skin's joints become the hierarchy (each joint's parent is its nearest ancestor
//! among them), the nodes' rest transforms the OFFSETs, and the first animation is sampled at
//! the rate of its keys (uneven keys at the smallest step between them).
//!
//! Every joint's BVH rotation and translation come from the world transforms the file gives
//! (`Scene::world_at`), so transforms of nodes between joints (an armature's scale and turn)
//! are kept. A file kinema wrote says, in its scene's extras, which units and up axis the BVH
//! had: those are restored, so BVH → glTF → BVH keeps positions in the BVH's own units and
//! axes. Any other file comes in as glTF has it: metres, Y up.
//! The result is checked like every output: its FK against the file's own world positions.

use glam::{Affine3A, Quat, Vec3};
use kinema_bvh::{Axis, Bvh, Channel, ChannelKind, EndSite, Joint, Motion, Skeleton};

use super::GltfError;
use super::scene::{Scene, placed};
use crate::analysis::UpAxis;
use crate::edit::WorstMiss;
use crate::pose::{Rig, TranslationMode, euler};

/// Most frames an import makes: keys a microsecond apart over an hour would otherwise ask
/// for billions.
const MAX_FRAMES: usize = 1_000_000;

/// The rotation channels written for every joint.
const ROTATION_ORDER: [Axis; 3] = [Axis::Z, Axis::X, Axis::Y];

/// A BVH motion read from glTF bytes (`.glb`, or `.gltf` with its buffers inline).
pub fn import(bytes: &[u8]) -> Result<Bvh, GltfError> {
    let (document, buffers, _) =
        ::gltf::import_slice(bytes).map_err(|error| GltfError::Read(error.to_string()))?;
    from_document(&document, &buffers)
}

/// A BVH motion read from a glTF file on disk (its buffers may be files beside it).
pub fn import_file(path: &std::path::Path) -> Result<Bvh, GltfError> {
    let (document, buffers, _) =
        ::gltf::import(path).map_err(|error| GltfError::Read(error.to_string()))?;
    from_document(&document, &buffers)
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
    let hierarchy = Hierarchy::new(&scene, &skin_nodes)?;
    let source = source_of(document);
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
/// else the smallest step between distinct key times.
/// Keys closer than this are one key written twice (f32 times of separate tracks differ in
/// their last bits), not a rate of 10 kHz.
const SMALLEST_STEP: f64 = 1e-4;

/// Most joint-frames an import makes (about 0.5 GB of poses and channel values).
const MAX_JOINT_FRAMES: usize = 10_000_000;

fn frame_times(
    scene: &Scene,
    frame_time: Option<f64>,
    joint_count: usize,
) -> Result<(f64, Vec<f32>), GltfError> {
    let keys = scene.key_times();
    let (Some(&first), Some(&last)) = (keys.first(), keys.last()) else {
        return Err(GltfError::Invalid("the animation has no keys".to_owned()));
    };
    let smallest = keys
        .windows(2)
        .map(|pair| f64::from(pair[1] - pair[0]))
        .filter(|step| *step > SMALLEST_STEP)
        .fold(f64::INFINITY, f64::min);
    let step = frame_time.unwrap_or(if smallest.is_finite() {
        smallest
    } else {
        1.0 / 30.0
    });
    let duration = f64::from(last - first);
    let count = (duration / step + 1e-3).floor() as usize + 1;
    if count > MAX_FRAMES || count.saturating_mul(joint_count.max(1)) > MAX_JOINT_FRAMES {
        return Err(GltfError::Invalid(format!(
            "the animation's keys are {step} s apart over {duration} s: {count} frames of {joint_count} joints, more than kinema reads ({MAX_FRAMES} frames, {MAX_JOINT_FRAMES} joint-frames)"
        )));
    }
    let times = (0..count)
        .map(|frame| (f64::from(first) + frame as f64 * step) as f32)
        .collect();
    Ok((step, times))
}

/// The skin's joints as a BVH hierarchy: pre-order, each after its parent.
#[derive(Clone, Debug)]
pub(crate) struct Hierarchy {
    /// Scene node of each BVH joint.
    pub nodes: Vec<usize>,
    pub parents: Vec<Option<usize>>,
}

impl Hierarchy {
    pub(crate) fn new(scene: &Scene, skin_nodes: &[usize]) -> Result<Hierarchy, GltfError> {
        if skin_nodes.is_empty() {
            return Err(GltfError::Invalid(
                "the first skin has no joints".to_owned(),
            ));
        }
        let is_joint = |node: usize| skin_nodes.contains(&node);
        let joint_parent = |node: usize| {
            let mut above = scene.nodes[node].parent;
            while let Some(ancestor) = above {
                if is_joint(ancestor) {
                    return Some(ancestor);
                }
                above = scene.nodes[ancestor].parent;
            }
            None
        };
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); scene.nodes.len()];
        let mut roots = Vec::new();
        for &node in skin_nodes {
            match joint_parent(node) {
                Some(parent) => children[parent].push(node),
                None => roots.push(node),
            }
        }
        let mut nodes = Vec::with_capacity(skin_nodes.len());
        let mut parents = Vec::with_capacity(skin_nodes.len());
        let mut stack: Vec<(usize, Option<usize>)> =
            roots.iter().rev().map(|&r| (r, None)).collect();
        while let Some((node, parent)) = stack.pop() {
            if nodes.contains(&node) {
                continue;
            }
            let index = nodes.len();
            nodes.push(node);
            parents.push(parent);
            stack.extend(
                children[node]
                    .iter()
                    .rev()
                    .map(|&child| (child, Some(index))),
            );
        }
        Ok(Hierarchy { nodes, parents })
    }

    /// `rest_nodes`: every scene node's rest pose in the BVH's space; `rest` and `frames`:
    /// the joints'.
    pub(crate) fn to_bvh(
        &self,
        scene: &Scene,
        rest_nodes: &[(Vec3, Quat)],
        rest: &[(Vec3, Quat)],
        frames: &[Vec<(Vec3, Quat)>],
        frame_time: f64,
    ) -> Result<Bvh, GltfError> {
        let local = |pose: &[(Vec3, Quat)], joint: usize| -> (Vec3, Quat) {
            let (position, rotation) = pose[joint];
            match self.parents[joint] {
                Some(parent) => {
                    let (parent_position, parent_rotation) = pose[parent];
                    let inverse = parent_rotation.inverse();
                    (
                        inverse * (position - parent_position),
                        (inverse * rotation).normalize(),
                    )
                }
                None => (position, rotation),
            }
        };
        let figure = rest
            .iter()
            .map(|(p, _)| p.abs().max_element())
            .fold(0.0f32, f32::max);
        let mut joints = Vec::with_capacity(self.nodes.len());
        let mut columns: Vec<(usize, bool)> = Vec::new();
        let mut channel_count = 0;
        for (joint, &node) in self.nodes.iter().enumerate() {
            let offset = local(rest, joint).0;
            let moves = self.parents[joint].is_none()
                || frames
                    .iter()
                    .any(|pose| local(pose, joint).0.distance(offset) > 1e-5 * figure.max(1.0));
            let mut kinds = Vec::new();
            if moves {
                kinds.extend([
                    ChannelKind::Xposition,
                    ChannelKind::Yposition,
                    ChannelKind::Zposition,
                ]);
            }
            kinds.extend([
                ChannelKind::Zrotation,
                ChannelKind::Xrotation,
                ChannelKind::Yrotation,
            ]);
            let channels = kinds
                .into_iter()
                .enumerate()
                .map(|(k, kind)| Channel::new(kind, channel_count + k))
                .collect::<Vec<_>>();
            channel_count += channels.len();
            columns.push((joint, moves));
            let name = bvh_name(&scene.nodes[node].name, joint);
            joints.push(Joint::new(
                &name,
                self.parents[joint],
                offset.to_array(),
                channels,
            ));
        }
        let end_sites = self.end_sites(scene, rest_nodes);

        let mut values = Vec::with_capacity(frames.len() * channel_count);
        let mut near = vec![[0.0f64; 3]; self.nodes.len()];
        for pose in frames {
            for &(joint, moves) in &columns {
                let (translation, rotation) = local(pose, joint);
                if moves {
                    values.extend(translation.to_array());
                }
                let angles = euler::angles_for(rotation.as_dquat(), &ROTATION_ORDER, &near[joint]);
                near[joint] = [angles[0], angles[1], angles[2]];
                values.extend(angles.iter().map(|&a| a as f32));
            }
        }
        let skeleton =
            Skeleton::new(joints, end_sites).map_err(|e| GltfError::Invalid(e.to_string()))?;
        let motion = Motion::new(frame_time, frames.len(), channel_count, values)
            .map_err(|e| GltfError::Invalid(e.to_string()))?;
        Bvh::new(skeleton, motion).map_err(|e| GltfError::Invalid(e.to_string()))
    }

    /// An End Site under every joint without joint children: at its first child node that
    /// has no children of its own (what kinema writes for End Sites), else at the joint.
    fn end_sites(&self, scene: &Scene, rest_nodes: &[(Vec3, Quat)]) -> Vec<EndSite> {
        let mut sites = Vec::new();
        for (joint, &node) in self.nodes.iter().enumerate() {
            if self.parents.contains(&Some(joint)) {
                continue;
            }
            let leaf_child = (0..scene.nodes.len()).find(|&child| {
                scene.nodes[child].parent == Some(node)
                    && !scene.nodes.iter().any(|other| other.parent == Some(child))
            });
            // In the joint's own frame at rest, as an OFFSET is.
            let (position, rotation) = rest_nodes[node];
            let offset = leaf_child.map_or(Vec3::ZERO, |child| {
                rotation.inverse() * (rest_nodes[child].0 - position)
            });
            sites.push(EndSite::new(joint, offset.to_array(), joint + 1));
        }
        sites
    }
}

/// A BVH name from a node's: whitespace would split it, an empty one gets the joint's index.
fn bvh_name(name: &str, joint: usize) -> String {
    let cleaned: String = name
        .chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect();
    if cleaned.is_empty() {
        format!("joint{joint}")
    } else {
        cleaned
    }
}

/// The BVH's FK at every frame against the world positions it was made from.
pub(crate) fn check(bvh: &Bvh, frames: &[Vec<(Vec3, Quat)>]) -> Result<(), GltfError> {
    let rig = Rig::new(bvh.skeleton(), bvh.motion())?;
    let mut pose = rig.new_pose();
    let mut worst = WorstMiss::default();
    for (frame, want) in frames.iter().enumerate() {
        rig.evaluate_values(
            bvh.motion().frame(frame).unwrap_or(&[]),
            TranslationMode::Auto,
            &mut pose,
        );
        for (joint, (position, _)) in want.iter().enumerate() {
            let have = Vec3::from(pose.world_from_point[joint].translation);
            worst.note(*position, have, frame, joint);
        }
    }
    if worst.fails() {
        return Err(GltfError::Invalid(format!(
            "the motion read does not match the file: `{}` at frame {} is {} off (tolerance {}); this is a bug",
            bvh.skeleton().joints()[worst.point].name(),
            worst.frame,
            worst.error,
            worst.tolerance()
        )));
    }
    Ok(())
}
