//! The CPU side of GPU FK: motions and rigs flattened into the tables the compute pass reads.
//! Pure data, no device: what goes on the GPU can be checked here without one.
//!
//! A motion is added once and any number of skeletons read it: the same file under several
//! translation modes (as the tests do), or many characters of one clip. A skeleton's
//! translation rules are decided on the CPU (`Rig::translation_rules`, which settles `Auto`
//! from the data); the shader only applies each joint's rule.

use kinema_bvh::Motion;

use super::GpuFkError;
use super::fk_data::{FLAG_ADD, FLAG_QUATERNION, FkPoint, FkSkeleton, NONE};
use crate::pose::{PoseEvaluator, Rig, TranslationMode, TranslationRule};

/// A motion's place in the value tables: its page and its first value there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MotionSlot {
    page: u32,
    first: u32,
    frame_count: u32,
    channel_count: u32,
}

/// A skeleton in the tables, for naming it in a dispatch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SkeletonId(pub(crate) u32);

/// Every table of the pass, built on the CPU and uploaded (`GpuMotion::upload`), or
/// appended to tables already on the GPU (`GpuMotion::append`, from `GpuMotion::next_tables`):
/// then its indices count from where those end (`Bases`).
///
/// Motion values live in pages, each at most `page_values` long (a GPU binds storage buffers
/// of limited size: 128 MB on many, where a library's motions take more): a motion that does
/// not fit in the last page starts the next one, and each FK dispatch reads one page.
#[derive(Clone, Debug)]
pub struct MotionTables {
    /// The new values, page after page (`segments` says where each page's share starts).
    pub(crate) values: Vec<f32>,
    pub(crate) segments: Vec<Segment>,
    pub(crate) skeletons: Vec<FkSkeleton>,
    pub(crate) points: Vec<FkPoint>,
    pub(crate) bases: Bases,
    page_values: usize,
}

/// A run of `MotionTables::values` that goes into one page.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Segment {
    pub page: u32,
    /// Its first value's index in `values`, and where in the page it goes.
    pub start: usize,
    pub page_offset: usize,
}

/// What comes before a table's own: the last page and how many values it holds, and how many
/// skeletons and points there are.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Bases {
    pub page: u32,
    pub values: usize,
    pub skeletons: usize,
    pub points: usize,
}

impl Default for MotionTables {
    fn default() -> MotionTables {
        MotionTables::after(Bases::default(), u32::MAX as usize)
    }
}

impl MotionTables {
    /// Tables in one page as large as u32 indices reach (readback, tests): a GPU that binds
    /// less refuses them at upload.
    pub fn new() -> MotionTables {
        MotionTables::default()
    }

    /// Empty tables whose indices start after `bases`, in pages of `page_values`.
    pub(crate) fn after(bases: Bases, page_values: usize) -> MotionTables {
        MotionTables {
            values: Vec::new(),
            segments: Vec::new(),
            skeletons: Vec::new(),
            points: Vec::new(),
            bases,
            page_values: page_values.clamp(1, u32::MAX as usize),
        }
    }

    /// The last page and how many values it holds, with what was added.
    fn cursor(&self) -> (u32, usize) {
        match self.segments.last() {
            Some(segment) => (
                segment.page,
                segment.page_offset + self.values.len() - segment.start,
            ),
            None => (self.bases.page, self.bases.values),
        }
    }

    /// Appends every channel value of `motion`, frame-major as the file has them.
    pub fn add_motion(&mut self, motion: &Motion) -> Result<MotionSlot, GpuFkError> {
        self.add_values(
            motion.values(),
            motion.frame_count(),
            motion.channel_count(),
        )
    }

    /// Appends `values`: `frame_count` rows of `channel_count`.
    fn add_values(
        &mut self,
        values: &[f32],
        frame_count: usize,
        channel_count: usize,
    ) -> Result<MotionSlot, GpuFkError> {
        // One motion is read through one binding: it must fit in a page.
        if values.len() > self.page_values {
            return Err(GpuFkError::BufferTooLarge {
                what: "a motion's values".into(),
                bytes: size_of_val(values) as u64,
                limit: (self.page_values * size_of::<f32>()) as u64,
            });
        }
        let (mut page, mut first) = self.cursor();
        if first + values.len() > self.page_values {
            page += 1;
            first = 0;
        }
        if self
            .segments
            .last()
            .is_none_or(|segment| segment.page != page)
        {
            self.segments.push(Segment {
                page,
                start: self.values.len(),
                page_offset: first,
            });
        }
        let too_many = || GpuFkError::TooManyValues {
            values: first + values.len(),
        };
        let slot = MotionSlot {
            page,
            // Within `page_values`, which is at most u32::MAX.
            first: first as u32,
            frame_count: u32::try_from(frame_count).map_err(|_| too_many())?,
            channel_count: u32::try_from(channel_count).map_err(|_| too_many())?,
        };
        debug_assert_eq!(
            values.len(),
            frame_count * channel_count,
            "frame-major values"
        );
        self.values.extend_from_slice(values);
        Ok(slot)
    }

    /// Appends what `evaluator` evaluates from, instead of channel values: each frame's joint
    /// rotations as quaternions and the local translations of its joints with position
    /// channels (under its translation mode), with a skeleton that reads them
    /// (`FLAG_QUATERNION`). For motions whose values were let go once the evaluator had them
    /// (library tiles); the GPU then blends exactly what the CPU blends.
    pub fn add_evaluated(&mut self, evaluator: &PoseEvaluator) -> Result<SkeletonId, GpuFkError> {
        let rig = evaluator.rig();
        let joints = rig.joint_count();
        let translated = evaluator.translated_count();
        let per_frame = 4 * joints + 3 * translated;
        let frames = evaluator.frame_count();
        let rotations = evaluator.cached_rotations();
        let translations = evaluator.cached_translations();
        let mut values = Vec::with_capacity(frames * per_frame);
        for frame in 0..frames {
            for rotation in &rotations[frame * joints..(frame + 1) * joints] {
                values.extend_from_slice(&rotation.to_array());
            }
            for translation in &translations[frame * translated..(frame + 1) * translated] {
                values.extend_from_slice(&translation.to_array());
            }
        }
        let motion = self.add_values(&values, frames, per_frame)?;
        drop(values);
        let id = self.next_skeleton();
        let first_point = self.bases.points + self.points.len();
        for point in 0..rig.point_count() {
            let mut row = point_row(rig, point, &[]);
            if point < joints {
                row.rotation_columns = [4 * point as u32, NONE, NONE];
                row.rotation_axes = 0;
                row.position_columns = match evaluator.translation_slot(point) {
                    Some(slot) => {
                        let first = (4 * joints + 3 * slot) as u32;
                        [first, first + 1, first + 2]
                    }
                    None => [NONE; 3],
                };
                row.flags = FLAG_QUATERNION;
            }
            self.points.push(row);
        }
        self.push_skeleton(rig, first_point, motion);
        Ok(id)
    }

    fn next_skeleton(&self) -> SkeletonId {
        SkeletonId((self.bases.skeletons + self.skeletons.len()) as u32)
    }

    fn push_skeleton(&mut self, rig: &Rig, first_point: usize, motion: MotionSlot) {
        self.skeletons.push(FkSkeleton {
            first_point: first_point as u32,
            joint_count: rig.joint_count() as u32,
            point_count: rig.point_count() as u32,
            motion_first: motion.first,
            channel_count: motion.channel_count,
            frame_count: motion.frame_count,
            page: motion.page,
        });
    }

    /// Appends `rig` under `mode`, reading `motion` (the motion the rig was made from).
    pub fn add_skeleton(
        &mut self,
        rig: &Rig,
        mode: TranslationMode,
        motion: MotionSlot,
    ) -> Result<SkeletonId, GpuFkError> {
        if rig.channel_count() != motion.channel_count as usize {
            return Err(GpuFkError::ChannelCountMismatch {
                rig: rig.channel_count(),
                motion: motion.channel_count as usize,
            });
        }
        let id = self.next_skeleton();
        let first_point = self.bases.points + self.points.len();
        let mut adds = vec![false; rig.joint_count()];
        for (joint, rule) in rig.translation_rules(mode) {
            adds[joint] = rule == TranslationRule::Add;
        }
        for point in 0..rig.point_count() {
            self.points.push(point_row(rig, point, &adds));
        }
        self.push_skeleton(rig, first_point, motion);
        Ok(id)
    }

    /// Joints and End Sites of `skeleton`: how many outputs a character of it writes; `None`
    /// for a skeleton not of these tables.
    pub fn point_count(&self, skeleton: SkeletonId) -> Option<usize> {
        self.own(skeleton).map(|s| s.point_count as usize)
    }

    /// Frames of the motion `skeleton` reads; `None` for a skeleton not of these tables.
    pub fn frame_count(&self, skeleton: SkeletonId) -> Option<usize> {
        self.own(skeleton).map(|s| s.frame_count as usize)
    }

    fn own(&self, skeleton: SkeletonId) -> Option<&FkSkeleton> {
        let index = (skeleton.0 as usize).checked_sub(self.bases.skeletons)?;
        self.skeletons.get(index)
    }
}

/// One point's row: End Sites (points past the joints) have no channels.
fn point_row(rig: &Rig, point: usize, adds: &[bool]) -> FkPoint {
    let mut row = FkPoint {
        offset: rig.offset(point).to_array(),
        parent: rig.parent(point).map_or(NONE, |parent| parent as u32),
        rotation_columns: [NONE; 3],
        rotation_axes: 0,
        position_columns: [NONE; 3],
        flags: 0,
    };
    if point >= rig.joint_count() {
        return row;
    }
    for (i, &(axis, column)) in rig.rotation_channels(point).iter().enumerate() {
        row.rotation_columns[i] = column;
        row.rotation_axes |= (axis as u32) << (8 * i);
    }
    for (axis, column) in rig.position_columns(point).iter().enumerate() {
        row.position_columns[axis] = column.unwrap_or(NONE);
    }
    if adds.get(point).copied().unwrap_or(false) {
        row.flags |= FLAG_ADD;
    }
    row
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "HIERARCHY
ROOT Hips
{
  OFFSET 1 2 3
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Chest
  {
    OFFSET 0 10 0
    CHANNELS 4 Yrotation Xposition Xrotation Zposition
    End Site
    {
      OFFSET 0 5 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.5
1 2 3 10 20 30 40 0.01 50 0.02
4 5 6 11 21 31 41 0.01 51 0.02
";

    fn tables(mode: TranslationMode) -> (MotionTables, SkeletonId) {
        let bvh = kinema_bvh::parse(FILE.as_bytes()).unwrap();
        let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
        let mut tables = MotionTables::new();
        let slot = tables.add_motion(bvh.motion()).unwrap();
        let skeleton = tables.add_skeleton(&rig, mode, slot).unwrap();
        (tables, skeleton)
    }

    #[test]
    fn channels_keep_their_file_order_and_columns() {
        let (tables, skeleton) = tables(TranslationMode::Replace);
        assert_eq!(tables.point_count(skeleton), Some(3));
        assert_eq!(tables.values.len(), 20);
        let [hips, chest, end] = tables.points[..] else {
            panic!("three points");
        };
        assert_eq!(hips.parent, NONE);
        assert_eq!(hips.rotation_columns, [3, 4, 5]);
        // Z, X, Y: 2, 0 and 1 in bytes 0, 1 and 2.
        assert_eq!(hips.rotation_axes, 0x01_00_02);
        assert_eq!(hips.position_columns, [0, 1, 2]);
        assert_eq!(chest.parent, 0);
        assert_eq!(chest.rotation_columns, [6, 8, NONE]);
        assert_eq!(chest.rotation_axes, 1);
        assert_eq!(chest.position_columns, [7, NONE, 9]);
        assert_eq!(end.parent, 1);
        assert_eq!(end.offset, [0.0, 5.0, 0.0]);
        assert_eq!(end.rotation_columns, [NONE; 3]);
    }

    #[test]
    fn each_joint_carries_the_rule_its_mode_gives_it() {
        // Chest's position channels cover X and Z, where its OFFSET is 0: both rules agree
        // there, so auto replaces, as on a root. `add` adds on every joint with position
        // channels, and End Sites have none.
        for mode in [TranslationMode::Auto, TranslationMode::Replace] {
            let (tables, _) = tables(mode);
            assert!(
                tables
                    .points
                    .iter()
                    .all(|point| point.flags & FLAG_ADD == 0)
            );
        }
        let (add, _) = tables(TranslationMode::Add);
        assert_eq!(add.points[0].flags & FLAG_ADD, FLAG_ADD);
        assert_eq!(add.points[1].flags & FLAG_ADD, FLAG_ADD);
        assert_eq!(add.points[2].flags & FLAG_ADD, 0);
    }

    #[test]
    fn motions_that_do_not_fit_in_a_page_start_the_next() {
        let bvh = kinema_bvh::parse(FILE.as_bytes()).unwrap();
        let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
        // 20 values a motion, pages of 50: two fit, the third starts page 1.
        let mut tables = MotionTables::after(Bases::default(), 50);
        let slots: Vec<MotionSlot> = (0..4)
            .map(|_| tables.add_motion(bvh.motion()).unwrap())
            .collect();
        let places: Vec<(u32, u32)> = slots.iter().map(|s| (s.page, s.first)).collect();
        assert_eq!(places, [(0, 0), (0, 20), (1, 0), (1, 20)]);
        assert_eq!(
            tables.segments,
            [
                Segment {
                    page: 0,
                    start: 0,
                    page_offset: 0
                },
                Segment {
                    page: 1,
                    start: 40,
                    page_offset: 0
                },
            ]
        );
        let skeleton = tables
            .add_skeleton(&rig, TranslationMode::Auto, slots[2])
            .unwrap();
        assert_eq!(tables.own(skeleton).map(|s| s.page), Some(1));
        // Tables after these go on in the last page, where it ends.
        let (page, values) = tables.cursor();
        let mut more = MotionTables::after(
            Bases {
                page,
                values,
                skeletons: 1,
                points: 3,
            },
            50,
        );
        let next = more.add_motion(bvh.motion()).unwrap();
        assert_eq!((next.page, next.first), (2, 0));
        // A motion larger than a page cannot be bound at all.
        let mut tiny = MotionTables::after(Bases::default(), 10);
        assert!(matches!(
            tiny.add_motion(bvh.motion()),
            Err(GpuFkError::BufferTooLarge { .. })
        ));
    }

    #[test]
    fn a_rig_must_read_a_motion_of_its_width() {
        let bvh = kinema_bvh::parse(FILE.as_bytes()).unwrap();
        let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
        let mut tables = MotionTables::new();
        let narrow = tables.add_motion(&Motion::empty(3)).unwrap();
        assert_eq!(
            tables.add_skeleton(&rig, TranslationMode::Auto, narrow),
            Err(GpuFkError::ChannelCountMismatch { rig: 10, motion: 3 })
        );
    }
}
