//! The BVH data model: a flat skeleton (parents before children) and frame-major motion.
//!
//! Nothing here is recursive: nesting depth is data (`Joint::parent`), so a 100,000-deep
//! hierarchy costs no stack.

use std::fmt;

/// One parsed BVH file.
#[derive(Debug, Clone, PartialEq)]
pub struct Bvh {
    pub skeleton: Skeleton,
    pub motion: Motion,
    /// What the parser recovered from; empty for a clean file.
    pub warnings: Vec<Warning>,
}

/// Joints in file order (a depth-first pre-order, so every parent precedes its children).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Skeleton {
    pub joints: Vec<Joint>,
    /// End Sites in file order. They are points, not joints: they carry no channels.
    pub end_sites: Vec<EndSite>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub name: String,
    /// `None` for a ROOT. Several ROOTs make several trees of one skeleton.
    pub parent: Option<usize>,
    pub offset: [f32; 3],
    /// In the order the CHANNELS line lists them; that order is the rotation order.
    pub channels: Vec<Channel>,
}

/// One channel of a joint and the column of the motion data that drives it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Channel {
    pub kind: ChannelKind,
    /// Index into each frame of `Motion::values`.
    pub motion_index: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ChannelKind {
    Xposition,
    Yposition,
    Zposition,
    Xrotation,
    Yrotation,
    Zrotation,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Axis {
    #[default]
    X = 0,
    Y = 1,
    Z = 2,
}

#[derive(Debug, Clone, PartialEq)]
pub struct EndSite {
    pub parent: usize,
    pub offset: [f32; 3],
    /// How many joints precede this End Site in the file. The writer uses it to put the End
    /// Site back exactly where it stood among its parent's children.
    pub joints_before: usize,
}

/// Motion data: `frame_count` rows of `channel_count` values, frame-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// Seconds per frame; always finite and positive (the parser substitutes 1/30 s and warns).
    pub frame_time: f64,
    pub frame_count: usize,
    pub channel_count: usize,
    pub values: Vec<f32>,
}

/// Something the parser accepted but a user may want to know about.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    pub line: usize,
    pub column: usize,
    pub kind: WarningKind,
}

#[derive(Debug, Clone, PartialEq)]
pub enum WarningKind {
    /// `Frames:` disagreed with the number of complete rows; the rows win.
    FrameCountMismatch { declared: u64, found: usize },
    /// The last row stopped short; it was dropped.
    IncompleteLastRow { values: usize, expected: usize },
    /// The file ends after the hierarchy.
    NoMotionSection,
    /// A joint or End Site without OFFSET; zero was used.
    MissingOffset { joint: String },
    /// `Frame Time:` was zero, negative or not finite; 1/30 s was used. `found` is the value
    /// as written (text, so that `nan` compares equal to itself).
    InvalidFrameTime { found: String },
    /// Lines that start with a word BVH does not define and hold only numbers after it
    /// (Kinect's `ROT qx qy qz qw`) were skipped. One warning per word, at its first line.
    UnknownLinesSkipped { keyword: String, lines: usize },
    /// A joint block declared OFFSET and CHANNELS a second time (MocapNET's `head`) and the
    /// motion rows hold both channel lists: the second declaration was read as joint
    /// `implicit`, nested in `joint`, holding what followed in the block. The warning points
    /// at the second declaration.
    ImplicitJoint {
        joint: String,
        implicit: String,
        /// Channels of both declarations together.
        channels: usize,
        /// Whether the second declaration had its own OFFSET (else the new joint's is zero).
        second_offset: bool,
    },
    /// A block had a second OFFSET line with no second CHANNELS line to pair with; the last
    /// OFFSET was used, as before.
    RepeatedOffset { joint: String },
    /// After the declared frames came numeric lines not shaped like motion rows (QAvimator's
    /// keyframe lists); they were ignored. The warning points at where they start.
    TrailingData {
        frames: usize,
        lines: usize,
        values: usize,
    },
    /// Motion values spelled `nan`/`inf`/`infinity` or beyond f32 range; each was replaced by
    /// the same channel's value in the previous frame (0 in the first). The warning points at
    /// the first one; `count` is all of them.
    NonFiniteValues { count: usize, first: String },
}

impl ChannelKind {
    pub const ALL: [ChannelKind; 6] = [
        ChannelKind::Xposition,
        ChannelKind::Yposition,
        ChannelKind::Zposition,
        ChannelKind::Xrotation,
        ChannelKind::Yrotation,
        ChannelKind::Zrotation,
    ];

    pub fn axis(self) -> Axis {
        match self {
            ChannelKind::Xposition | ChannelKind::Xrotation => Axis::X,
            ChannelKind::Yposition | ChannelKind::Yrotation => Axis::Y,
            ChannelKind::Zposition | ChannelKind::Zrotation => Axis::Z,
        }
    }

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

impl Skeleton {
    pub fn roots(&self) -> impl Iterator<Item = usize> + '_ {
        self.joints
            .iter()
            .enumerate()
            .filter(|(_, joint)| joint.parent.is_none())
            .map(|(index, _)| index)
    }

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
            let depth = joint.parent.map_or(0, |parent| depths[parent] + 1);
            depths.push(depth);
        }
        depths
    }
}

impl Motion {
    /// No frames, for a skeleton with `channel_count` channels.
    pub fn empty(channel_count: usize) -> Motion {
        Motion {
            frame_time: 1.0 / 30.0,
            frame_count: 0,
            channel_count,
            values: Vec::new(),
        }
    }

    /// The values of frame `index`, one per channel. Panics if `index >= frame_count`.
    pub fn frame(&self, index: usize) -> &[f32] {
        let start = index * self.channel_count;
        &self.values[start..start + self.channel_count]
    }

    pub fn frames_per_second(&self) -> f64 {
        1.0 / self.frame_time
    }

    /// Time from the first frame to the last.
    pub fn duration_seconds(&self) -> f64 {
        self.frame_count.saturating_sub(1) as f64 * self.frame_time
    }
}

impl fmt::Display for WarningKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WarningKind::FrameCountMismatch { declared, found } => write!(
                f,
                "`Frames: {declared}` but the file holds {found} complete rows; using {found}"
            ),
            WarningKind::IncompleteLastRow { values, expected } => write!(
                f,
                "the last row has {values} of {expected} values; it was dropped"
            ),
            WarningKind::NoMotionSection => {
                f.write_str("no MOTION section: the skeleton has zero frames")
            }
            WarningKind::MissingOffset { joint } => {
                write!(f, "`{joint}` has no OFFSET; using 0 0 0")
            }
            WarningKind::InvalidFrameTime { found } => {
                write!(
                    f,
                    "`Frame Time: {found}` is not a positive time; using 1/30 s"
                )
            }
            WarningKind::UnknownLinesSkipped { keyword, lines } => write!(
                f,
                "`{keyword}` is not a BVH keyword: skipped {} that start with it and hold only \
                 numbers (the first is here)",
                plural(*lines, "line", "lines")
            ),
            WarningKind::ImplicitJoint {
                joint,
                implicit,
                channels,
                second_offset,
            } => {
                let what = if *second_offset {
                    "OFFSET and CHANNELS"
                } else {
                    "CHANNELS"
                };
                write!(
                    f,
                    "`{joint}` declares {what} a second time: read as joint `{implicit}` nested \
                     in `{joint}`: the motion rows hold both declarations' {channels} channels"
                )
            }
            WarningKind::RepeatedOffset { joint } => write!(
                f,
                "`{joint}` has a second OFFSET line and no second CHANNELS line; the last \
                 OFFSET is used"
            ),
            WarningKind::TrailingData {
                frames,
                lines,
                values,
            } => write!(
                f,
                "{} ({}) follow the {} but are not shaped like motion rows; ignored",
                plural(*lines, "line", "lines"),
                plural(*values, "value", "values"),
                plural(*frames, "frame", "frames"),
            ),
            WarningKind::NonFiniteValues { count, first } => write!(
                f,
                "{} not a finite 32-bit number (the first is `{first}`); each was replaced \
                 by its channel's value in the previous frame (0 in the first frame)",
                if *count == 1 {
                    "1 motion value is".to_owned()
                } else {
                    format!("{count} motion values are")
                }
            ),
        }
    }
}

fn plural(count: usize, one: &str, many: &str) -> String {
    if count == 1 {
        format!("1 {one}")
    } else {
        format!("{count} {many}")
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.kind)
    }
}
