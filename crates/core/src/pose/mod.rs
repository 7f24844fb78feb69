//! Forward kinematics: Skeleton + Motion + time → `world_from_point` for every joint and
//! End Site (the rules: docs/fk.md).
//!
//! How it works: at load, every frame's local rotations become quaternions and every
//! animated translation a vector, so that a pose at time t is one slerp (or copy), one
//! transform build and one multiply per joint. Evaluation allocates nothing: the caller owns
//! the output `Pose` and reuses it.

pub mod euler;
mod rig;
mod slerp;
mod translation;
mod turn;
mod turn_plan;

pub use rig::{Rig, RigError};
pub use slerp::{SERIES_MIN_X_MINUS_1, SERIES_TERMS, SlerpWeights};
pub use translation::{TranslationMode, TranslationRule};

use glam::{Affine3A, Quat, Vec3};
use kinema_bvh::{Motion, Skeleton};

/// What happens past the last frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Wrap {
    #[default]
    Clamp,
    Loop,
}

/// Between frames: blend the neighbours, or snap to the nearest.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Sampling {
    #[default]
    Interpolate,
    Nearest,
}

/// World transforms of every point: joints first, then End Sites, in `Rig` order. Made by
/// `Rig::new_pose` or `PoseEvaluator::new_pose` and reused for every evaluation.
#[derive(Clone, Debug, Default)]
pub struct Pose {
    pub world_from_point: Vec<Affine3A>,
    /// Scratch: each joint's local transform for the pose being evaluated.
    parent_from_joint: Vec<Affine3A>,
    /// Scratch for `Rig::evaluate_values`: the frame's turns and local rotations.
    turns: turn::Turns,
    local_rotations: Vec<Quat>,
}

impl Pose {
    pub fn position(&self, point: usize) -> Vec3 {
        self.world_from_point[point].translation.into()
    }

    pub fn positions(&self) -> impl Iterator<Item = Vec3> + '_ {
        self.world_from_point
            .iter()
            .map(|transform| Vec3::from(transform.translation))
    }
}

/// A frame position: which two frames to blend and by how much.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FramePosition {
    pub frame: usize,
    pub next: usize,
    /// 0 at `frame`, towards 1 at `next`.
    pub blend: f32,
}

impl FramePosition {
    /// Exactly on `frame`.
    pub fn on_frame(frame: usize) -> FramePosition {
        FramePosition {
            frame,
            next: frame,
            blend: 0.0,
        }
    }

    /// Where time `seconds` falls in a motion of `frame_count` frames `frame_time` apart.
    /// A free function of the clip's timing, so that the GPU path, which keeps no
    /// `PoseEvaluator`, places its characters exactly as the CPU does.
    pub fn at_time(frame_count: usize, frame_time: f64, seconds: f64, wrap: Wrap) -> FramePosition {
        if frame_count <= 1 || !seconds.is_finite() {
            return FramePosition::on_frame(0);
        }
        let last = frame_count - 1;
        let mut frames = seconds / frame_time;
        frames = match wrap {
            Wrap::Clamp => frames.clamp(0.0, last as f64),
            Wrap::Loop => frames.rem_euclid(last as f64),
        };
        let frame = (frames.floor() as usize).min(last);
        let blend = (frames - frame as f64) as f32;
        FramePosition {
            frame,
            next: (frame + 1).min(last),
            blend,
        }
    }

    /// This position under `sampling`: unchanged, or snapped to the nearer frame.
    pub fn sampled(self, sampling: Sampling) -> FramePosition {
        match sampling {
            Sampling::Interpolate => self,
            Sampling::Nearest if self.blend >= 0.5 => FramePosition::on_frame(self.next),
            Sampling::Nearest => FramePosition::on_frame(self.frame),
        }
    }
}

#[derive(Clone)]
pub struct PoseEvaluator {
    rig: Rig,
    frame_count: usize,
    frame_time: f64,
    mode: TranslationMode,
    /// `rotations[frame * joint_count + joint]`.
    rotations: Vec<Quat>,
    /// Joints with position channels, and their slot in each frame of `translations`.
    translated_slot: Vec<Option<u32>>,
    translated_count: usize,
    /// `translations[frame * translated_count + slot]`.
    translations: Vec<Vec3>,
    /// Raw motion values for the position channels, kept to rebuild `translations` when the
    /// translation mode changes.
    motion_positions: Vec<f32>,
    position_columns: Vec<usize>,
}

impl PoseEvaluator {
    pub fn new(
        skeleton: &Skeleton,
        motion: &Motion,
        mode: TranslationMode,
    ) -> Result<PoseEvaluator, RigError> {
        let rig = Rig::new(skeleton, motion)?;
        let joint_count = rig.joint_count();
        let frame_count = motion.frame_count();

        let mut rotations = Vec::with_capacity(frame_count * joint_count);
        let mut turns = turn::Turns::default();
        for values in motion.frames() {
            rig.local_rotations_into(values, &mut turns, &mut rotations);
        }

        let mut translated_slot = vec![None; joint_count];
        let mut translated_count = 0;
        for (joint, slot) in translated_slot.iter_mut().enumerate() {
            if rig.drives[joint].has_position_channels() {
                *slot = Some(translated_count as u32);
                translated_count += 1;
            }
        }
        let position_columns: Vec<usize> = skeleton
            .joints()
            .iter()
            .flat_map(|joint| joint.channels())
            .filter(|channel| !channel.kind().is_rotation())
            .map(|channel| channel.motion_index())
            .collect();
        let mut motion_positions = Vec::with_capacity(frame_count * position_columns.len());
        for values in motion.frames() {
            motion_positions.extend(position_columns.iter().map(|&column| values[column]));
        }

        let mut evaluator = PoseEvaluator {
            rig,
            frame_count,
            frame_time: motion.frame_time(),
            mode,
            rotations,
            translated_slot,
            translated_count,
            translations: Vec::new(),
            motion_positions,
            position_columns,
        };
        evaluator.rebuild_translations();
        Ok(evaluator)
    }

    /// Rebuilds the translation cache from the kept position values. The rig reads values by
    /// motion column, so a sparse frame with only the position columns filled is enough.
    fn rebuild_translations(&mut self) {
        let mut sparse_frame = vec![0.0f32; self.rig.channel_count];
        let per_frame = self.position_columns.len();
        self.translations.clear();
        self.translations
            .reserve(self.frame_count * self.translated_count);
        for frame in 0..self.frame_count {
            let values = &self.motion_positions[frame * per_frame..(frame + 1) * per_frame];
            for (&column, &value) in self.position_columns.iter().zip(values) {
                sparse_frame[column] = value;
            }
            for joint in 0..self.rig.joint_count() {
                if self.translated_slot[joint].is_some() {
                    let translation = self.rig.local_translation(joint, &sparse_frame, self.mode);
                    self.translations.push(translation);
                }
            }
        }
    }

    pub fn rig(&self) -> &Rig {
        &self.rig
    }

    pub fn frame_count(&self) -> usize {
        self.frame_count
    }

    pub fn frame_time(&self) -> f64 {
        self.frame_time
    }

    /// Time from the first frame to the last.
    pub fn duration(&self) -> f64 {
        self.frame_count.saturating_sub(1) as f64 * self.frame_time
    }

    pub fn translation_mode(&self) -> TranslationMode {
        self.mode
    }

    pub fn set_translation_mode(&mut self, mode: TranslationMode) {
        if mode != self.mode {
            self.mode = mode;
            self.rebuild_translations();
        }
    }

    /// Every frame's joint rotations as evaluation reads them: `joint_count` per frame,
    /// frame-major. With `cached_translations`, what GPU FK uploads for a motion whose channel
    /// values were let go (a library tile).
    pub fn cached_rotations(&self) -> &[Quat] {
        &self.rotations
    }

    /// Every frame's local translations of the joints with position channels, under the
    /// current translation mode: `translated_count` per frame, in `translation_slot` order.
    pub fn cached_translations(&self) -> &[Vec3] {
        &self.translations
    }

    /// Joints with position channels, each frame's translations per frame.
    pub fn translated_count(&self) -> usize {
        self.translated_count
    }

    /// `joint`'s place among a frame's `cached_translations` (none: it stands at OFFSET).
    pub fn translation_slot(&self, joint: usize) -> Option<usize> {
        self.translated_slot[joint].map(|slot| slot as usize)
    }

    /// A pose sized for this skeleton, to reuse across evaluations.
    pub fn new_pose(&self) -> Pose {
        self.rig.new_pose()
    }

    /// Where time `seconds` falls between frames.
    pub fn frame_position(&self, seconds: f64, wrap: Wrap) -> FramePosition {
        FramePosition::at_time(self.frame_count, self.frame_time, seconds, wrap)
    }

    /// The pose at frame `frame` (clamped to the last frame; the rest pose if there are none).
    pub fn evaluate_frame(&self, frame: usize, pose: &mut Pose) {
        let frame = frame.min(self.frame_count.saturating_sub(1));
        self.evaluate_position(FramePosition::on_frame(frame), pose);
    }

    /// The pose at time `seconds`.
    pub fn evaluate_time(&self, seconds: f64, wrap: Wrap, sampling: Sampling, pose: &mut Pose) {
        let position = self.frame_position(seconds, wrap).sampled(sampling);
        self.evaluate_position(position, pose);
    }

    /// The pose at a frame position: rotations slerp, translations lerp.
    pub fn evaluate_position(&self, at: FramePosition, pose: &mut Pose) {
        debug_assert_eq!(pose.world_from_point.len(), self.rig.point_count());
        if self.frame_count == 0 {
            self.rig.evaluate_values(&[], self.mode, pose);
            return;
        }
        let joints = self.rig.joint_count();
        let rotations_a = &self.rotations[at.frame * joints..(at.frame + 1) * joints];
        let rotations_b = &self.rotations[at.next * joints..(at.next + 1) * joints];
        let slots = self.translated_count;
        let translations_a = &self.translations[at.frame * slots..(at.frame + 1) * slots];
        let translations_b = &self.translations[at.next * slots..(at.next + 1) * slots];
        let offsets = &self.rig.offsets[..joints];
        let slot_of = &self.translated_slot[..joints];
        let locals = &mut pose.parent_from_joint[..joints];

        if at.blend == 0.0 || at.frame == at.next {
            for joint in 0..joints {
                let translation = match slot_of[joint] {
                    Some(slot) => translations_a[slot as usize],
                    None => offsets[joint],
                };
                locals[joint] =
                    Affine3A::from_rotation_translation(rotations_a[joint], translation);
            }
        } else {
            let weights = SlerpWeights::new(at.blend);
            for joint in 0..joints {
                let rotation = weights.slerp(rotations_a[joint], rotations_b[joint]);
                let translation = match slot_of[joint] {
                    Some(slot) => {
                        let slot = slot as usize;
                        translations_a[slot].lerp(translations_b[slot], at.blend)
                    }
                    None => offsets[joint],
                };
                locals[joint] = Affine3A::from_rotation_translation(rotation, translation);
            }
        }
        self.rig.compose(pose);
    }
}

#[cfg(test)]
mod tests;
