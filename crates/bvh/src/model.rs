//! The BVH data model: a flat skeleton (parents before children) and frame-major motion.
//!
//! Nothing here is recursive: nesting depth is data ([`Joint::parent`]), so a 100,000-deep
//! hierarchy costs no stack. Fields are private so that the invariants each type states hold
//! for every value: the parser builds values that keep them, and the public constructors
//! check them. Within the crate the fields are `pub(crate)`, and the parser and
//! [`Skeleton::new`]/[`Motion::new`] are what keep the invariants.

use std::fmt;

use crate::warning::Warning;

/// One parsed BVH file: a skeleton, its motion and what the parser recovered from.
///
/// Invariant: the motion has one channel per skeleton channel
/// (`motion.channel_count() == skeleton.channel_count()`).
#[derive(Debug, Clone, PartialEq)]
pub struct Bvh {
    pub(crate) skeleton: Skeleton,
    pub(crate) motion: Motion,
    pub(crate) warnings: Vec<Warning>,
}

impl Bvh {
    /// A file made of `skeleton` and `motion`, with no warnings: what [`write`](fn@crate::write)
    /// takes.
    ///
    /// # Errors
    ///
    /// [`ModelError::ChannelCount`] when the motion's channel count is not the skeleton's.
    pub fn new(skeleton: Skeleton, motion: Motion) -> Result<Bvh, ModelError> {
        if skeleton.channel_count() != motion.channel_count {
            return Err(ModelError::ChannelCount {
                skeleton: skeleton.channel_count(),
                motion: motion.channel_count,
            });
        }
        Ok(Bvh {
            skeleton,
            motion,
            warnings: Vec::new(),
        })
    }

    /// The hierarchy.
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// The motion data.
    pub fn motion(&self) -> &Motion {
        &self.motion
    }

    /// What the parser recovered from, in file order; empty for a clean file (and for a
    /// `Bvh` built with [`Bvh::new`]).
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// The skeleton, motion and warnings, moved out.
    pub fn into_parts(self) -> (Skeleton, Motion, Vec<Warning>) {
        (self.skeleton, self.motion, self.warnings)
    }
}

/// Joints in file order (a depth-first pre-order, so every parent precedes its children) and
/// the End Sites.
///
/// Invariants, which [`Skeleton::new`] checks and every parsed skeleton keeps:
/// - a joint's parent comes before it (`parent < index`), so one pass in order visits
///   parents first;
/// - an End Site's parent is a joint of the skeleton;
/// - every channel's [`motion_index`](Channel::motion_index) is below
///   [`channel_count`](Skeleton::channel_count).
///
/// A parsed skeleton is moreover in pre-order (each subtree contiguous) with every motion
/// column used once; [`write`](fn@crate::write) checks those and refuses data without them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Skeleton {
    pub(crate) joints: Vec<Joint>,
    pub(crate) end_sites: Vec<EndSite>,
}

impl Skeleton {
    /// A skeleton of `joints` (in file order) and `end_sites` (in file order).
    ///
    /// # Errors
    ///
    /// When an invariant of [`Skeleton`] does not hold: [`ModelError::ParentNotBefore`],
    /// [`ModelError::EndSiteParent`] or [`ModelError::MotionIndex`], naming the first
    /// offender.
    pub fn new(joints: Vec<Joint>, end_sites: Vec<EndSite>) -> Result<Skeleton, ModelError> {
        let skeleton = Skeleton { joints, end_sites };
        let channel_count = skeleton.channel_count();
        for (index, joint) in skeleton.joints.iter().enumerate() {
            if let Some(parent) = joint.parent.filter(|&parent| parent >= index) {
                return Err(ModelError::ParentNotBefore {
                    joint: index,
                    parent,
                });
            }
            if let Some(channel) = joint
                .channels
                .iter()
                .find(|channel| channel.motion_index >= channel_count)
            {
                return Err(ModelError::MotionIndex {
                    joint: index,
                    motion_index: channel.motion_index,
                    channel_count,
                });
            }
        }
        let joint_count = skeleton.joints.len();
        if let Some((index, site)) =
            (skeleton.end_sites.iter().enumerate()).find(|(_, site)| site.parent >= joint_count)
        {
            return Err(ModelError::EndSiteParent {
                end_site: index,
                parent: site.parent,
                joint_count,
            });
        }
        Ok(skeleton)
    }

    /// The joints in file order: every parent before its children.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Joint `index`, or `None` past the last.
    pub fn joint(&self, index: usize) -> Option<&Joint> {
        self.joints.get(index)
    }

    /// End Sites in file order. They are points, not joints: they carry no channels.
    pub fn end_sites(&self) -> &[EndSite] {
        &self.end_sites
    }

    /// Indices of the joints without a parent (ROOTs), in file order. Several ROOTs make
    /// several trees of one skeleton.
    pub fn roots(&self) -> impl Iterator<Item = usize> + '_ {
        self.joints
            .iter()
            .enumerate()
            .filter(|(_, joint)| joint.parent.is_none())
            .map(|(index, _)| index)
    }

    /// The number of channels of all joints together: the length of each motion frame.
    pub fn channel_count(&self) -> usize {
        self.joints.iter().map(|joint| joint.channels.len()).sum()
    }

    /// Names of the End Sites as reported to users: `<parent>_End`, then `_End2`, `_End3` for
    /// further End Sites under the same joint (docs/fk.md in the repository).
    pub fn end_site_names(&self) -> Vec<String> {
        let mut seen_under = vec![0usize; self.joints.len()];
        self.end_sites
            .iter()
            .map(|site| {
                // In range: End Site parents are joints (an invariant of `Skeleton`).
                seen_under[site.parent] += 1;
                let parent = &self.joints[site.parent].name;
                match seen_under[site.parent] {
                    1 => format!("{parent}_End"),
                    n => format!("{parent}_End{n}"),
                }
            })
            .collect()
    }

    /// Depth of every joint (roots are 0), computed in one pass since parents come first.
    pub fn depths(&self) -> Vec<usize> {
        let mut depths = Vec::with_capacity(self.joints.len());
        for joint in &self.joints {
            // In range: parents come before their children (an invariant of `Skeleton`).
            let depth = joint.parent.map_or(0, |parent| depths[parent] + 1);
            depths.push(depth);
        }
        depths
    }
}

/// A ROOT or JOINT: its name, parent, offset from the parent and channels.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub(crate) name: String,
    pub(crate) parent: Option<usize>,
    pub(crate) offset: [f32; 3],
    pub(crate) channels: Vec<Channel>,
}

impl Joint {
    /// A joint; [`Skeleton::new`] checks that `parent` and the channels fit the skeleton.
    pub fn new(
        name: impl Into<String>,
        parent: Option<usize>,
        offset: [f32; 3],
        channels: Vec<Channel>,
    ) -> Joint {
        Joint {
            name: name.into(),
            parent,
            offset,
            channels,
        }
    }

    /// The name as written after `ROOT`/`JOINT`, trimmed (it may hold spaces, `:` and `.`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The parent joint's index; `None` for a ROOT.
    pub fn parent(&self) -> Option<usize> {
        self.parent
    }

    /// OFFSET: where the joint sits in its parent's frame (for a ROOT, in the world).
    pub fn offset(&self) -> [f32; 3] {
        self.offset
    }

    /// In the order the CHANNELS line lists them; that order is the rotation order.
    pub fn channels(&self) -> &[Channel] {
        &self.channels
    }
}

/// An End Site: a point at an offset from its parent joint, with no channels.
#[derive(Debug, Clone, PartialEq)]
pub struct EndSite {
    pub(crate) parent: usize,
    pub(crate) offset: [f32; 3],
    pub(crate) joints_before: usize,
}

impl EndSite {
    /// An End Site; [`Skeleton::new`] checks that `parent` is one of its joints.
    pub fn new(parent: usize, offset: [f32; 3], joints_before: usize) -> EndSite {
        EndSite {
            parent,
            offset,
            joints_before,
        }
    }

    /// The index of the joint it hangs from.
    pub fn parent(&self) -> usize {
        self.parent
    }

    /// OFFSET: where it sits in its parent's frame.
    pub fn offset(&self) -> [f32; 3] {
        self.offset
    }

    /// How many joints precede this End Site in the file. The writer uses it to put the End
    /// Site back exactly where it stood among its parent's children.
    pub fn joints_before(&self) -> usize {
        self.joints_before
    }
}

/// One channel of a joint and the column of the motion data that drives it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Channel {
    pub(crate) kind: ChannelKind,
    pub(crate) motion_index: usize,
}

impl Channel {
    /// Channel `kind` reading column `motion_index` of each frame; [`Skeleton::new`] checks
    /// that the column exists.
    pub fn new(kind: ChannelKind, motion_index: usize) -> Channel {
        Channel { kind, motion_index }
    }

    /// Which position or rotation axis it drives.
    pub fn kind(&self) -> ChannelKind {
        self.kind
    }

    /// Index into each frame ([`Motion::frame`]); below the skeleton's channel count.
    pub fn motion_index(&self) -> usize {
        self.motion_index
    }
}

/// The six channel kinds BVH defines. Not `#[non_exhaustive]`: the format is fixed, and code
/// that matches on the kinds (the pose evaluator) should fail to compile, not fall through to
/// a `_` arm, if this ever changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ChannelKind {
    /// Translation along X.
    Xposition,
    /// Translation along Y.
    Yposition,
    /// Translation along Z.
    Zposition,
    /// Rotation about X, in degrees.
    Xrotation,
    /// Rotation about Y, in degrees.
    Yrotation,
    /// Rotation about Z, in degrees.
    Zrotation,
}

/// A coordinate axis; the value is the component index (`X = 0`). Not `#[non_exhaustive]`:
/// space has three axes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Axis {
    /// The first component.
    #[default]
    X = 0,
    /// The second component.
    Y = 1,
    /// The third component.
    Z = 2,
}

impl ChannelKind {
    /// All six, positions first, each group in X, Y, Z order.
    pub const ALL: [ChannelKind; 6] = [
        ChannelKind::Xposition,
        ChannelKind::Yposition,
        ChannelKind::Zposition,
        ChannelKind::Xrotation,
        ChannelKind::Yrotation,
        ChannelKind::Zrotation,
    ];

    /// The axis it moves along or turns about.
    pub fn axis(self) -> Axis {
        match self {
            ChannelKind::Xposition | ChannelKind::Xrotation => Axis::X,
            ChannelKind::Yposition | ChannelKind::Yrotation => Axis::Y,
            ChannelKind::Zposition | ChannelKind::Zrotation => Axis::Z,
        }
    }

    /// Whether it is a rotation (else a position).
    pub fn is_rotation(self) -> bool {
        matches!(
            self,
            ChannelKind::Xrotation | ChannelKind::Yrotation | ChannelKind::Zrotation
        )
    }

    /// The spelling BVH files use.
    pub fn name(self) -> &'static str {
        match self {
            ChannelKind::Xposition => "Xposition",
            ChannelKind::Yposition => "Yposition",
            ChannelKind::Zposition => "Zposition",
            ChannelKind::Xrotation => "Xrotation",
            ChannelKind::Yrotation => "Yrotation",
            ChannelKind::Zrotation => "Zrotation",
        }
    }

    /// Case-insensitive, as real files vary (`XPOSITION`, `xrotation`).
    pub fn from_name(name: &[u8]) -> Option<ChannelKind> {
        ChannelKind::ALL
            .into_iter()
            .find(|kind| kind.name().as_bytes().eq_ignore_ascii_case(name))
    }
}

impl fmt::Display for ChannelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Motion data: [`frame_count`](Motion::frame_count) rows of
/// [`channel_count`](Motion::channel_count) values, frame-major.
///
/// Invariants, which [`Motion::new`] checks and every parsed motion keeps:
/// - `values().len() == frame_count() * channel_count()`;
/// - the frame time is finite and positive (the parser substitutes 1/30 s for a bad one and
///   warns).
///
/// Parsed values are all finite (the parser replaces others and warns); values given to
/// [`Motion::new`] may not be, and [`write`](fn@crate::write) refuses those.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    pub(crate) frame_time: f64,
    pub(crate) frame_count: usize,
    pub(crate) channel_count: usize,
    pub(crate) values: Vec<f32>,
}

impl Motion {
    /// `frame_count` frames of `channel_count` values each, `values` holding them frame after
    /// frame; `frame_time` seconds apart.
    ///
    /// # Errors
    ///
    /// [`ModelError::FrameTime`] when `frame_time` is not finite and positive;
    /// [`ModelError::MotionSize`] when `values` does not hold exactly `frame_count` ×
    /// `channel_count` values.
    pub fn new(
        frame_time: f64,
        frame_count: usize,
        channel_count: usize,
        values: Vec<f32>,
    ) -> Result<Motion, ModelError> {
        if !(frame_time.is_finite() && frame_time > 0.0) {
            return Err(ModelError::FrameTime(frame_time));
        }
        if frame_count.checked_mul(channel_count) != Some(values.len()) {
            return Err(ModelError::MotionSize {
                values: values.len(),
                frames: frame_count,
                channels: channel_count,
            });
        }
        Ok(Motion {
            frame_time,
            frame_count,
            channel_count,
            values,
        })
    }

    /// No frames, for a skeleton with `channel_count` channels; the frame time is 1/30 s.
    pub fn empty(channel_count: usize) -> Motion {
        Motion {
            frame_time: 1.0 / 30.0,
            frame_count: 0,
            channel_count,
            values: Vec::new(),
        }
    }

    /// Seconds per frame; finite and positive.
    pub fn frame_time(&self) -> f64 {
        self.frame_time
    }

    /// The number of frames.
    pub fn frame_count(&self) -> usize {
        self.frame_count
    }

    /// Values per frame: the skeleton's channel count.
    pub fn channel_count(&self) -> usize {
        self.channel_count
    }

    /// All values, frame after frame: value `c` of frame `f` is at
    /// `f * channel_count() + c`.
    pub fn values(&self) -> &[f32] {
        &self.values
    }

    /// The values, moved out (as [`Motion::new`] takes them).
    pub fn into_values(self) -> Vec<f32> {
        self.values
    }

    /// The values of frame `index`, one per channel (indexed by [`Channel::motion_index`]),
    /// or `None` when `index >= frame_count()`.
    pub fn frame(&self, index: usize) -> Option<&[f32]> {
        if index >= self.frame_count {
            return None;
        }
        // In range, and without overflow: index < frame_count and
        // frame_count * channel_count == values.len().
        let start = index * self.channel_count;
        Some(&self.values[start..start + self.channel_count])
    }

    /// Every frame in order, as [`Motion::frame`] gives them. With no channels, each frame
    /// is empty (there are still `frame_count()` of them).
    pub fn frames(&self) -> impl ExactSizeIterator<Item = &[f32]> + DoubleEndedIterator + '_ {
        let channels = self.channel_count;
        // In range for every index below frame_count (the invariant of `Motion`).
        (0..self.frame_count).map(move |index| &self.values[index * channels..][..channels])
    }

    /// Frames per second: `1 / frame_time()`.
    pub fn frames_per_second(&self) -> f64 {
        1.0 / self.frame_time
    }

    /// Time from the first frame to the last (0 for fewer than two frames).
    pub fn duration_seconds(&self) -> f64 {
        self.frame_count.saturating_sub(1) as f64 * self.frame_time
    }
}

/// Why [`Bvh::new`], [`Skeleton::new`] or [`Motion::new`] refused its parts: an invariant of
/// the type would not hold. `#[non_exhaustive]`: checks may be added.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A joint's parent does not come before it.
    #[error("joint {joint} has parent {parent}, which does not come before it")]
    ParentNotBefore {
        /// The joint's index.
        joint: usize,
        /// Its parent's index, not below `joint`.
        parent: usize,
    },
    /// An End Site's parent is not a joint of the skeleton.
    #[error("End Site {end_site} has parent {parent}, but the skeleton has {joint_count} joints")]
    EndSiteParent {
        /// The End Site's index.
        end_site: usize,
        /// Its parent's index.
        parent: usize,
        /// How many joints there are.
        joint_count: usize,
    },
    /// A channel reads a motion column past the skeleton's channel count.
    #[error(
        "joint {joint} has a channel in motion column {motion_index}, but the skeleton has \
         {channel_count} channels"
    )]
    MotionIndex {
        /// The joint's index.
        joint: usize,
        /// The channel's column.
        motion_index: usize,
        /// The skeleton's channel count.
        channel_count: usize,
    },
    /// The values are not whole frames of the channel count.
    #[error("the motion holds {values} values, not {frames} frames of {channels}")]
    MotionSize {
        /// How many values were given.
        values: usize,
        /// The frame count given.
        frames: usize,
        /// The channel count given.
        channels: usize,
    },
    /// The frame time is not a positive finite number of seconds.
    #[error("frame time {0} is not a positive finite number of seconds")]
    FrameTime(f64),
    /// The skeleton and the motion disagree on the channel count.
    #[error("the skeleton has {skeleton} channels but the motion {motion}")]
    ChannelCount {
        /// The skeleton's channel count.
        skeleton: usize,
        /// The motion's channel count.
        motion: usize,
    },
}
