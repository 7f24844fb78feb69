//! Warnings: what the parser accepted but a user may want to know about, each at a line and
//! column of the file.

use std::fmt;

/// Something the parser accepted but a user may want to know about: where, and what.
///
/// `Display` prints `line:column: message`, the same shape as a [`ParseError`](crate::ParseError).
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    pub(crate) line: usize,
    pub(crate) column: usize,
    pub(crate) kind: WarningKind,
}

impl Warning {
    /// The 1-based line the warning points at.
    pub fn line(&self) -> usize {
        self.line
    }

    /// The 1-based column, in characters (a tab counts as one).
    pub fn column(&self) -> usize {
        self.column
    }

    /// What was recovered from.
    pub fn kind(&self) -> &WarningKind {
        &self.kind
    }

    /// `path:line:col: warning: message`, as compilers spell it (and `kinema check`, the
    /// viewer's side panel and Python's `ParseWarning`).
    pub fn located(&self, path: impl fmt::Display) -> String {
        format!(
            "{path}:{}:{}: warning: {}",
            self.line, self.column, self.kind
        )
    }
}

/// What the parser recovered from. New kinds come as the parser learns to read more files,
/// so the enum is `#[non_exhaustive]`: a `match` on it needs a `_` arm.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum WarningKind {
    /// `Frames:` disagreed with the number of complete rows; the rows win.
    FrameCountMismatch {
        /// The number the `Frames:` line gave.
        declared: u64,
        /// The number of complete rows, which the motion holds.
        found: usize,
    },
    /// The last row stopped short; it was dropped.
    IncompleteLastRow {
        /// How many values the row had.
        values: usize,
        /// How many a row holds (the skeleton's channel count).
        expected: usize,
    },
    /// The file ends after the hierarchy.
    NoMotionSection,
    /// `MOTION` came while blocks were still open (the last `}` or more missing, as a
    /// one-joint JSON converter writes): they were closed there. The warning points at
    /// `MOTION`.
    UnclosedAtMotion {
        /// The blocks that were open, innermost first, as the message names them
        /// (`` `Hips` ``, ``End Site of `Head` ``).
        blocks: Vec<String>,
    },
    /// `Frames:` came right after the hierarchy with no `MOTION` line before it (amc2bvh):
    /// it was read as the motion section. The warning points at `Frames:`.
    MissingMotionKeyword,
    /// No `Frame Time:` line before the motion rows: 1/30 s (30 fps) was assumed. The
    /// warning points at the first row.
    MissingFrameTime,
    /// The file ends inside the motion header (right after `MOTION`, or after `Frames:`):
    /// the skeleton has zero frames, shown in its rest pose.
    MotionHeaderCut {
        /// The last header line the file has: `MOTION` or `Frames:`.
        after: &'static str,
    },
    /// A joint or End Site without OFFSET; zero was used.
    MissingOffset {
        /// The joint's name, or ``End Site of `<parent>` `` for an End Site.
        joint: String,
    },
    /// `Frame Time:` was zero, negative or not finite; 1/30 s was used.
    InvalidFrameTime {
        /// The value as written (text, so that `nan` compares equal to itself).
        found: String,
    },
    /// Lines that start with a word BVH does not define and hold only numbers after it
    /// (Kinect's `ROT qx qy qz qw`) were skipped. One warning per word, at its first line.
    UnknownLinesSkipped {
        /// The word, as first written.
        keyword: String,
        /// How many lines started with it.
        lines: usize,
    },
    /// A joint block declared OFFSET and CHANNELS a second time (MocapNET's `head`) and the
    /// motion rows hold both channel lists: the second declaration was read as joint
    /// `implicit`, nested in `joint`, holding what followed in the block. The warning points
    /// at the second declaration.
    ImplicitJoint {
        /// The joint whose block declared twice.
        joint: String,
        /// The name given to the new joint: `<joint>.2` (or `.3`, ... when that is taken).
        implicit: String,
        /// Channels of both declarations together.
        channels: usize,
        /// Whether the second declaration had its own OFFSET (else the new joint's is zero).
        second_offset: bool,
    },
    /// A block had a second OFFSET line with no second CHANNELS line to pair with; the last
    /// OFFSET was used, as before.
    RepeatedOffset {
        /// The joint whose block it was.
        joint: String,
    },
    /// After the declared frames came numeric lines not shaped like motion rows (QAvimator's
    /// keyframe lists); they were ignored. The warning points at where they start.
    TrailingData {
        /// The frames read before them.
        frames: usize,
        /// How many lines were ignored.
        lines: usize,
        /// How many values those lines held.
        values: usize,
    },
    /// Motion values spelled `nan`/`inf`/`infinity` or beyond f32 range; each was replaced by
    /// the same channel's value in the previous frame (0 in the first). The warning points at
    /// the first one.
    NonFiniteValues {
        /// How many values were replaced.
        count: usize,
        /// The first, as written.
        first: String,
        /// Where they are in `Motion::values` (frame × channels + channel), the first
        /// 65,536 (a bound for a file of nothing but `nan`): what `kinema fix --fill` mends.
        held: Vec<usize>,
    },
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
            WarningKind::UnclosedAtMotion { blocks } => write!(
                f,
                "`MOTION` before the `}}` closing {}: closed here",
                blocks.join(", ")
            ),
            WarningKind::MissingMotionKeyword => f.write_str(
                "`Frames:` without a `MOTION` line before it: read as the motion section",
            ),
            WarningKind::MissingFrameTime => f.write_str(
                "no `Frame Time:` line before the motion rows: assuming 30 fps (0.0333333 s)",
            ),
            WarningKind::MotionHeaderCut { after } => write!(
                f,
                "the file ends after `{after}`: the skeleton has zero frames (its rest pose)"
            ),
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
            WarningKind::NonFiniteValues { count, first, .. } => write!(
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
