//! A motion given as world transforms, made into BVH: what every importer of a format that
//! is not BVH ends in (glTF today; FBX, SMPL-family parameters and joint arrays next), and
//! what retargeting onto a character writes. Each frame gives every joint's world position
//! and rotation; the BVH takes each joint's local rotation (ZXY Euler, continuous in time)
//! and, where a joint moves off its rest OFFSET, its local translation as position
//! channels. The result is checked like every output: its FK against the world positions it
//! was made from.

use glam::{Quat, Vec3};
use kinema_bvh::{Axis, Bvh, Channel, ChannelKind, EndSite, Joint, Motion, Skeleton};

use crate::edit::WorstMiss;
use crate::pose::{Rig, RigError, TranslationMode, euler};

/// The rotation channels written for every joint.
const ROTATION_ORDER: [Axis; 3] = [Axis::Z, Axis::X, Axis::Y];

/// A joint's world (or local) position and rotation.
pub type Placed = (Vec3, Quat);

#[derive(Debug, thiserror::Error)]
pub enum WorldMotionError {
    #[error("inconsistent skeleton: {0}")]
    Rig(#[from] RigError),
    #[error("{0}")]
    Invalid(String),
    #[error(
        "the motion read does not match the file: `{point}` at frame {frame} is {error} off (tolerance {tolerance}); this is a bug"
    )]
    Mismatch {
        point: String,
        frame: usize,
        error: f32,
        tolerance: f32,
    },
}

/// A skeleton as its joints' names and parents (pre-order: each after its parent), and
/// the End Sites that close its chains.
#[derive(Clone, Debug)]
pub struct WorldSkeleton {
    /// BVH joint names: no whitespace, none empty (`bvh_name`).
    pub names: Vec<String>,
    pub parents: Vec<Option<usize>>,
    pub end_sites: Vec<EndSite>,
}

/// A BVH name from a file's: whitespace would split it, an empty one gets the joint's index.
pub fn bvh_name(name: &str, joint: usize) -> String {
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

impl WorldSkeleton {
    /// `rest` and each of `frames`: every joint's world placement, in the BVH's space.
    pub fn to_bvh(
        &self,
        rest: &[Placed],
        frames: &[Vec<Placed>],
        frame_time: f64,
    ) -> Result<Bvh, WorldMotionError> {
        let local = |pose: &[Placed], joint: usize| -> Placed {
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
        let mut joints = Vec::with_capacity(self.names.len());
        let mut columns: Vec<(usize, bool)> = Vec::new();
        let mut channel_count = 0;
        for (joint, name) in self.names.iter().enumerate() {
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
            joints.push(Joint::new(
                name,
                self.parents[joint],
                offset.to_array(),
                channels,
            ));
        }

        let mut values = Vec::with_capacity(frames.len() * channel_count);
        let mut near = vec![[0.0f64; 3]; self.names.len()];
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
        let invalid = |error: &dyn std::fmt::Display| WorldMotionError::Invalid(error.to_string());
        let skeleton = Skeleton::new(joints, self.end_sites.clone()).map_err(|e| invalid(&e))?;
        let motion = Motion::new(frame_time, frames.len(), channel_count, values)
            .map_err(|e| invalid(&e))?;
        Bvh::new(skeleton, motion).map_err(|e| invalid(&e))
    }
}

/// The BVH's FK at every frame against the world positions it was made from.
pub fn check(bvh: &Bvh, frames: &[Vec<Placed>]) -> Result<(), WorldMotionError> {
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
        return Err(WorldMotionError::Mismatch {
            point: bvh.skeleton().joints()[worst.point].name().to_owned(),
            frame: worst.frame,
            error: worst.error,
            tolerance: worst.tolerance(),
        });
    }
    Ok(())
}
