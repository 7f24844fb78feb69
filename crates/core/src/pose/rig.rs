//! The skeleton as the evaluator sees it: parents, offsets and which motion columns drive
//! each joint, plus the two functions that turn one frame's values into a local transform.
//! Both the cached evaluator and the streaming one (bounds over huge files) use them, so
//! the FK rules of docs/fk.md live in exactly one place.

use glam::{Affine3A, Quat, Vec3};
use kinema_bvh::{Axis, Motion, Skeleton};

use super::Pose;
use super::translation::{self, PositionColumns, TranslationMode, TranslationRule};
use super::turn::{self, Turns};
use super::turn_plan::TurnPlan;

#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum RigError {
    #[error("joint {child} names parent {parent}, which does not come before it")]
    ParentNotBeforeChild { child: usize, parent: usize },
    #[error("End Site {site} names joint {parent}, which does not exist")]
    MissingEndSiteParent { site: usize, parent: usize },
    #[error("a channel reads motion column {index}, but frames have {channel_count} values")]
    ChannelOutOfRange { index: usize, channel_count: usize },
}

/// Which motion columns drive one joint.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct JointDrive {
    /// Rotation channels in CHANNELS order: axis and motion column.
    rotations: [(Axis, u32); 3],
    rotation_count: u8,
    /// Motion column of the X, Y and Z position channels, where present.
    positions: PositionColumns,
    /// The rule `TranslationMode::Auto` applies, decided from the data at load.
    auto_rule: TranslationRule,
}

impl JointDrive {
    pub fn has_position_channels(&self) -> bool {
        self.positions.iter().any(Option::is_some)
    }

    fn rotation_channels(&self) -> &[(Axis, u32)] {
        &self.rotations[..usize::from(self.rotation_count)]
    }

    /// The product of its rotation channels' turns (half-angle sine and cosine, one per
    /// channel in CHANNELS order), each intrinsic.
    #[inline]
    fn turned(&self, turns: impl Iterator<Item = (f32, f32)>) -> Quat {
        let mut rotation = [0.0, 0.0, 0.0, 1.0];
        for (&(axis, _), turn) in self.rotation_channels().iter().zip(turns) {
            rotation = turn::then_about_axis(rotation, axis, turn);
        }
        turn::renormalized(rotation)
    }
}

/// Static skeleton data, joints first, then End Sites ("points" covers both).
#[derive(Clone, Debug)]
pub struct Rig {
    pub(crate) joint_count: usize,
    /// Parent of every point; End Sites always have one.
    pub(crate) parents: Vec<Option<u32>>,
    pub(crate) offsets: Vec<Vec3>,
    pub(crate) drives: Vec<JointDrive>,
    /// How a frame's turns are gathered and multiplied, eight joints at a time
    /// (`local_rotations_into`).
    turn_plan: TurnPlan,
    pub(crate) channel_count: usize,
    names: Vec<String>,
}

impl Rig {
    /// The skeleton's static data, with each joint's `Auto` translation rule decided from
    /// `motion` (see `translation`).
    pub fn new(skeleton: &Skeleton, motion: &Motion) -> Result<Rig, RigError> {
        let channel_count = motion.channel_count();
        let joint_count = skeleton.joints().len();
        let point_count = joint_count + skeleton.end_sites().len();
        let mut parents = Vec::with_capacity(point_count);
        let mut offsets = Vec::with_capacity(point_count);
        let mut drives = Vec::with_capacity(joint_count);
        for (index, joint) in skeleton.joints().iter().enumerate() {
            if let Some(parent) = joint.parent()
                && parent >= index
            {
                return Err(RigError::ParentNotBeforeChild {
                    child: index,
                    parent,
                });
            }
            parents.push(joint.parent().map(|parent| parent as u32));
            offsets.push(Vec3::from(joint.offset()));
            let mut drive = JointDrive::default();
            for channel in joint.channels() {
                if channel.motion_index() >= channel_count {
                    return Err(RigError::ChannelOutOfRange {
                        index: channel.motion_index(),
                        channel_count,
                    });
                }
                let column = channel.motion_index() as u32;
                let axis = channel.kind().axis();
                if channel.kind().is_rotation() {
                    // The parser rejects repeated channels, so at most three rotations exist.
                    if usize::from(drive.rotation_count) < 3 {
                        drive.rotations[usize::from(drive.rotation_count)] = (axis, column);
                        drive.rotation_count += 1;
                    }
                } else {
                    drive.positions[axis as usize] = Some(column);
                }
            }
            drives.push(drive);
        }
        for (site_index, site) in skeleton.end_sites().iter().enumerate() {
            if site.parent() >= joint_count {
                return Err(RigError::MissingEndSiteParent {
                    site: site_index,
                    parent: site.parent(),
                });
            }
            parents.push(Some(site.parent() as u32));
            offsets.push(Vec3::from(site.offset()));
        }
        let largest_offset = offsets
            .iter()
            .map(|offset| offset.length())
            .fold(0.0, f32::max);
        for (joint, drive) in drives.iter_mut().enumerate() {
            // A ROOT's channels place the figure in the world: every real file restates or
            // replaces its OFFSET there (MakeHuman's root included; Kinect v2 writes an OFFSET
            // that only its children's OFFSETs undo). Only joints below decide from data.
            if drive.has_position_channels() && parents[joint].is_some() {
                drive.auto_rule =
                    translation::decide(offsets[joint], &drive.positions, motion, largest_offset);
            }
        }
        let mut names: Vec<String> = (skeleton.joints().iter())
            .map(|j| j.name().to_owned())
            .collect();
        names.extend(skeleton.end_site_names());
        let turn_plan = TurnPlan::new(drives.iter().map(JointDrive::rotation_channels));
        Ok(Rig {
            joint_count,
            parents,
            offsets,
            drives,
            turn_plan,
            channel_count,
            names,
        })
    }

    pub fn joint_count(&self) -> usize {
        self.joint_count
    }

    /// Joints and End Sites.
    pub fn point_count(&self) -> usize {
        self.parents.len()
    }

    /// Joint names, then End Site names (`<parent>_End`).
    pub fn point_names(&self) -> &[String] {
        &self.names
    }

    pub fn parent(&self, point: usize) -> Option<usize> {
        self.parents[point].map(|parent| parent as usize)
    }

    /// Every joint with position channels and the rule it follows under `mode`.
    pub fn translation_rules(
        &self,
        mode: TranslationMode,
    ) -> impl Iterator<Item = (usize, TranslationRule)> + '_ {
        self.drives
            .iter()
            .enumerate()
            .filter(|(_, drive)| drive.has_position_channels())
            .map(move |(joint, drive)| (joint, TranslationRule::under(mode, drive.auto_rule)))
    }

    /// OFFSET of a joint or End Site.
    pub fn offset(&self, point: usize) -> Vec3 {
        self.offsets[point]
    }

    /// The rotation channels of `joint` in CHANNELS order: axis and motion column.
    pub fn rotation_channels(&self, joint: usize) -> &[(Axis, u32)] {
        self.drives[joint].rotation_channels()
    }

    /// Motion column of the X, Y and Z position channels of `joint`, where present.
    pub fn position_columns(&self, joint: usize) -> [Option<u32>; 3] {
        self.drives[joint].positions
    }

    /// Values per frame of the motion this rig was made for.
    pub fn channel_count(&self) -> usize {
        self.channel_count
    }

    /// The root of `point`'s tree.
    pub fn root_of(&self, mut point: usize) -> usize {
        while let Some(parent) = self.parent(point) {
            point = parent;
        }
        point
    }

    /// Non-root joints whose position channels hold world-space positions rather than a
    /// local translation: far from both their OFFSET and zero (more than twice the OFFSET's
    /// length), and nearer their root's own position channels than either, which they follow
    /// (`thorax` and `head` in CMU's motorcycle take).
    /// BVH has no such channels; FK still reads them as local, so the user gets a warning.
    pub fn world_space_position_joints(&self, motion: &Motion) -> Vec<usize> {
        let mut joints = Vec::new();
        for (joint, drive) in self.drives.iter().enumerate() {
            let root = self.root_of(joint);
            if root == joint || !drive.has_position_channels() {
                continue;
            }
            let root_drive = &self.drives[root];
            if !root_drive.has_position_channels() {
                continue;
            }
            let offset = self.offsets[joint];
            let spread = translation::position_spread(offset, &drive.positions, motion);
            let local_miss = spread.to_offset.min(spread.to_zero);
            let to_root = translation::distance_between_columns(
                &drive.positions,
                &root_drive.positions,
                motion,
            );
            if local_miss > 2.0 * offset.length() && to_root < local_miss {
                joints.push(joint);
            }
        }
        joints
    }

    /// Local rotation of `joint` for one frame's values (empty for the rest pose): the
    /// product of its rotation channels in CHANNELS order, each intrinsic, in degrees
    /// (`turn.rs`: within a few ulp of f32 of the exact product).
    pub fn local_rotation(&self, joint: usize, frame: &[f32]) -> Quat {
        let drive = &self.drives[joint];
        if frame.is_empty() {
            return Quat::IDENTITY;
        }
        let turns = drive.rotation_channels().iter();
        drive.turned(turns.map(|&(_, column)| turn::half_angle_sin_cos(frame[column as usize])))
    }

    /// `local_rotation` of every joint, in joint order, appended to `out` (`turns` is
    /// scratch). The same values to the bit, faster over a whole frame: the half-angle sines
    /// and cosines of all its rotation channels come first, eight at a time (`Turns`), and
    /// then their products, eight joints at a time (`TurnPlan`).
    pub(crate) fn local_rotations_into(
        &self,
        frame: &[f32],
        turns: &mut Turns,
        out: &mut Vec<Quat>,
    ) {
        if frame.is_empty() {
            out.extend(std::iter::repeat_n(Quat::IDENTITY, self.joint_count));
            return;
        }
        let degrees = self
            .turn_plan
            .columns()
            .iter()
            .map(|&column| frame[column as usize]);
        let (sines, cosines) = turns.compute(degrees);
        let start = out.len();
        out.resize(start + self.joint_count, Quat::IDENTITY);
        self.turn_plan
            .rotations_into(sines, cosines, &mut out[start..]);
    }

    /// Local translation of `joint` for one frame's values (empty for the rest pose).
    pub fn local_translation(&self, joint: usize, frame: &[f32], mode: TranslationMode) -> Vec3 {
        let offset = self.offsets[joint];
        let mut translation = offset;
        if frame.is_empty() {
            return translation;
        }
        let drive = &self.drives[joint];
        let rule = TranslationRule::under(mode, drive.auto_rule);
        for (axis, column) in drive.positions.iter().enumerate() {
            if let Some(column) = column {
                let value = frame[*column as usize];
                translation[axis] = match rule {
                    TranslationRule::Replace => value,
                    TranslationRule::Add => offset[axis] + value,
                };
            }
        }
        translation
    }

    /// `world_from_point` for every point from `pose.parent_from_joint`. Parents come first,
    /// so one forward pass suffices. Kept apart from building the local transforms: those are
    /// independent and pipeline well, while this pass is one dependency chain per limb.
    #[inline]
    pub(crate) fn compose(&self, pose: &mut Pose) {
        let Pose {
            world_from_point,
            parent_from_joint,
            ..
        } = pose;
        let joint_count = self.joint_count;
        let parents = &self.parents[..joint_count];
        let locals = &parent_from_joint[..joint_count];
        for joint in 0..joint_count {
            world_from_point[joint] = match parents[joint] {
                Some(parent) => world_from_point[parent as usize] * locals[joint],
                None => locals[joint],
            };
        }
        for point in joint_count..self.parents.len() {
            // End Sites always have a parent (checked in `new`).
            let parent = self.parents[point].unwrap_or(0) as usize;
            let world_from_parent = world_from_point[parent];
            world_from_point[point] = Affine3A {
                matrix3: world_from_parent.matrix3,
                translation: world_from_parent.transform_point3a(self.offsets[point].into()),
            };
        }
    }

    /// A pose sized for this skeleton, to reuse across evaluations.
    pub fn new_pose(&self) -> Pose {
        Pose {
            world_from_point: vec![Affine3A::IDENTITY; self.point_count()],
            parent_from_joint: vec![Affine3A::IDENTITY; self.joint_count],
            ..Pose::default()
        }
    }

    /// One frame straight from the motion values (empty: the rest pose), with no cache: for
    /// passes over every frame of files too large to cache (bounds in `kinema info`).
    pub fn evaluate_values(&self, frame: &[f32], mode: TranslationMode, pose: &mut Pose) {
        pose.local_rotations.clear();
        self.local_rotations_into(frame, &mut pose.turns, &mut pose.local_rotations);
        for (joint, &rotation) in pose.local_rotations.iter().enumerate() {
            pose.parent_from_joint[joint] = Affine3A::from_rotation_translation(
                rotation,
                self.local_translation(joint, frame, mode),
            );
        }
        self.compose(pose);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frames_rotations_at_once_are_each_joints_to_the_bit() {
        // Channel orders of real exporters, a joint of two rotations and one of none.
        let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n \
             CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n \
             JOINT Spine\n {\n  OFFSET 0 1 0\n  CHANNELS 3 Yrotation Xrotation Zrotation\n  \
             JOINT Neck\n  {\n   OFFSET 0 1 0\n   CHANNELS 2 Xrotation Zrotation\n   \
             JOINT Head\n   {\n    OFFSET 0 1 0\n    CHANNELS 3 Xposition Yposition Zposition\n    \
             End Site\n    {\n     OFFSET 0 1 0\n    }\n   }\n  }\n }\n}\n\
             MOTION\nFrames: 3\nFrame Time: 0.1\n\
             1 2 3 10 -20 30 45 -135 179.5 -90 12.25 0 0 0\n\
             0 0 0 0 0 0 0 0 0 0 0 0 0 0\n\
             -4 5 6 359 -720 0.001 90 180 -45 33.3 -66.6 1 2 3\n";
        let small = kinema_bvh::parse(text.as_bytes()).unwrap();
        // Real rigs: 30 joints of one order (batches of eight and a part-filled one), and a
        // hand-made one of mixed orders.
        let files = ["corpus/cmu_12_01_walk_crlf.bvh", "corpus/bvhio_example.bvh"]
            .map(|file| kinema_bvh::load(kinema_testkit::file(file).unwrap()).unwrap());
        for bvh in [small].iter().chain(&files) {
            rotations_match_each_joint(bvh);
        }
    }

    fn rotations_match_each_joint(bvh: &kinema_bvh::Bvh) {
        let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
        let mut turns = Turns::default();
        let frames = bvh.motion().frame_count();
        for frame in (0..frames).step_by((frames / 50).max(1)) {
            let values = bvh.motion().frame(frame).unwrap();
            let mut batch = Vec::new();
            rig.local_rotations_into(values, &mut turns, &mut batch);
            assert_eq!(batch.len(), rig.joint_count());
            for (joint, rotation) in batch.iter().enumerate() {
                let single = rig.local_rotation(joint, values);
                assert_eq!(
                    rotation.to_array().map(f32::to_bits),
                    single.to_array().map(f32::to_bits),
                    "frame {frame}, joint {joint}"
                );
            }
        }
    }
}
