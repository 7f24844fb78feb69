//! The HIERARCHY section (the MOTION header is `motion_header`).
//!
//! How it works: one loop over tokens with an explicit stack of open joints and End Sites, so
//! nesting depth costs heap, not call stack. Joints are appended as they open, which makes the
//! joint list a depth-first pre-order with parents first. What it tolerates beyond the format
//! (unknown keyword lines, a second OFFSET/CHANNELS pair) is described in `lenient`.

use crate::cursor::{Cursor, Token};
use crate::error::{Found, ParseError, ParseErrorKind};
use crate::lenient::Lenient;
use crate::model::{Channel, ChannelKind, EndSite, Joint, Skeleton};
use crate::motion_header::{MotionHeader, parse_motion_header};
use crate::number::{Scanned, is_space, parse_f32_token};
use crate::warning::{Warning, WarningKind};

/// Everything before the first motion value.
pub(crate) struct Header {
    pub skeleton: Skeleton,
    pub warnings: Vec<Warning>,
    /// `None` when the file ends after the hierarchy.
    pub motion: Option<MotionHeader>,
    /// When the hierarchy holds implicit joints (see `lenient`): the `RepeatedChannels` error
    /// of the first, which stands unless the motion proves them.
    pub implicit_joint_error: Option<ParseError>,
}

/// A header error, and the earlier error of an implicit joint that no motion can prove now
/// that the header has failed.
pub(crate) struct HeaderError {
    pub error: ParseError,
    /// Boxed: rare, and it keeps the error small.
    pub implicit_joint_error: Option<Box<ParseError>>,
}

impl HeaderError {
    /// The error to report: the first in file order.
    pub fn first(self) -> ParseError {
        self.implicit_joint_error.map_or(self.error, |error| *error)
    }
}

enum Node {
    Joint(usize),
    EndSite(usize),
}

struct Open {
    node: Node,
    name: String,
    opened_line: usize,
    opened_column: usize,
    has_offset: bool,
    has_channels: bool,
    /// A JOINT or End Site has opened in this block: a later OFFSET/CHANNELS cannot start an
    /// implicit joint, since the children before it would have no consistent parent.
    has_children: bool,
    /// A second OFFSET after this block's CHANNELS, held until it is known whether a second
    /// CHANNELS line pairs with it (an implicit joint) or not (it replaces the first OFFSET).
    second_offset: Option<HeldOffset>,
    /// The block of an implicit joint: it has no braces of its own, so the `}` that closes it
    /// closes its owner too.
    implicit: bool,
}

struct HeldOffset {
    offset: [f32; 3],
    line: usize,
    column: usize,
}

/// What the hierarchy loop builds, kept outside it so that an error can still be paired
/// with the implicit joints read before it.
#[derive(Default)]
struct Built {
    skeleton: Skeleton,
    warnings: Vec<Warning>,
    lenient: Lenient,
    implicit_joint_error: Option<ParseError>,
}

pub(crate) fn parse_header(bytes: &[u8]) -> Result<Header, HeaderError> {
    let mut built = Built::default();
    match parse_hierarchy(bytes, &mut built) {
        Ok(motion) => {
            let Built {
                mut skeleton,
                mut warnings,
                lenient,
                implicit_joint_error,
            } = built;
            lenient.finish(&mut skeleton, &mut warnings);
            Ok(Header {
                skeleton,
                warnings,
                motion,
                implicit_joint_error,
            })
        }
        Err(error) => Err(HeaderError {
            error,
            implicit_joint_error: built.implicit_joint_error.map(Box::new),
        }),
    }
}

fn parse_hierarchy(bytes: &[u8], built: &mut Built) -> Result<Option<MotionHeader>, ParseError> {
    let mut cursor = Cursor::new(bytes);
    match cursor.token() {
        Some(token) if token.is("HIERARCHY") => {}
        Some(token) => return Err(token.unexpected(bytes, "`HIERARCHY`")),
        None => return Err(cursor.expected_here("`HIERARCHY`")),
    }

    let Built {
        skeleton,
        warnings,
        lenient,
        implicit_joint_error,
    } = built;
    let mut stack: Vec<Open> = Vec::new();
    let mut next_motion_index = 0;

    loop {
        let Some(token) = cursor.token() else {
            return end_of_input(&cursor, &stack, skeleton, warnings);
        };

        if token.is("MOTION") && !stack.is_empty() && !skeleton.joints.is_empty() {
            // The last `}` (or more) missing: a one-joint JSON converter writes this.
            close_all_at_motion(&mut stack, skeleton, warnings, token, bytes);
            return parse_motion_header(&mut cursor, warnings);
        }
        let Some(top) = stack.last_mut() else {
            if token.is("ROOT") {
                let open = open_joint(&mut cursor, token, None, skeleton)?;
                stack.push(open);
                continue;
            }
            return after_the_roots(&mut cursor, token, skeleton, warnings);
        };

        match top.node {
            Node::Joint(joint) => {
                if token.is("OFFSET") {
                    let offset = read_offset(&mut cursor)?;
                    let here = HeldOffset {
                        offset,
                        line: token.line,
                        column: token.column(bytes),
                    };
                    joint_offset(top, joint, here, skeleton, warnings);
                } else if token.is("CHANNELS") {
                    if !top.has_channels && top.has_children {
                        // Motion columns follow CHANNELS lines in file order; a list after a
                        // child would number them out of hierarchy order, which no writer can
                        // reproduce (the mutation fuzz test found such a file).
                        return Err(token.error(
                            bytes,
                            ParseErrorKind::ChannelsAfterChildren {
                                joint: top.name.clone(),
                            },
                        ));
                    }
                    if !top.has_channels {
                        top.has_channels = true;
                        let channels =
                            read_channels(&mut cursor, &top.name, &mut next_motion_index)?;
                        skeleton.joints[joint].channels = channels;
                    } else if top.has_children || top.implicit {
                        // A second list would leave the first one's motion columns orphaned.
                        return Err(repeated_channels(bytes, token, &top.name));
                    } else {
                        let open = open_implicit_joint(
                            &mut cursor,
                            token,
                            top,
                            joint,
                            &mut next_motion_index,
                            built_parts(skeleton, warnings, lenient, implicit_joint_error),
                        )?;
                        stack.push(open);
                    }
                } else if token.is("JOINT") {
                    flush_second_offset(top, skeleton, warnings);
                    top.has_children = true;
                    let open = open_joint(&mut cursor, token, Some(joint), skeleton)?;
                    stack.push(open);
                } else if token.is("End") {
                    flush_second_offset(top, skeleton, warnings);
                    top.has_children = true;
                    let open = open_end_site(&mut cursor, token, &top.name, joint, skeleton)?;
                    stack.push(open);
                } else if token.is("}") {
                    flush_second_offset(top, skeleton, warnings);
                    close(&mut stack, warnings);
                } else if !lenient.skip_unknown_line(&mut cursor, token, warnings) {
                    return Err(token.unexpected(bytes, "OFFSET, CHANNELS, JOINT, End Site or `}`"));
                }
            }
            Node::EndSite(site) => {
                if token.is("OFFSET") {
                    let offset = read_offset(&mut cursor)?;
                    if top.has_offset {
                        let here = HeldOffset {
                            offset,
                            line: token.line,
                            column: token.column(bytes),
                        };
                        warnings.push(repeated_offset_warning(top, &here));
                    }
                    skeleton.end_sites[site].offset = offset;
                    top.has_offset = true;
                } else if token.is("}") {
                    close(&mut stack, warnings);
                } else if !lenient.skip_unknown_line(&mut cursor, token, warnings) {
                    return Err(token.unexpected(bytes, "OFFSET or `}` in an End Site"));
                }
            }
        }
    }
}

/// A `Frames:` line's first token (`Frames:`, or `Frames` before a spaced colon).
fn is_frames_line(token: Token) -> bool {
    let text = token.text.strip_suffix(b":").unwrap_or(token.text);
    text.eq_ignore_ascii_case(b"Frames")
}

/// Closes every block still open when `MOTION` comes, with one warning naming them.
fn close_all_at_motion(
    stack: &mut Vec<Open>,
    skeleton: &mut Skeleton,
    warnings: &mut Vec<Warning>,
    motion: Token,
    bytes: &[u8],
) {
    let joints = stack
        .iter()
        .rev()
        .filter(|open| !open.implicit)
        .map(|open| match open.node {
            Node::Joint(_) => format!("`{}`", open.name),
            // Already spelled ``End Site of `Parent` ``.
            Node::EndSite(_) => open.name.clone(),
        })
        .collect();
    warnings.push(Warning {
        line: motion.line,
        column: motion.column(bytes),
        kind: WarningKind::UnclosedAtMotion { blocks: joints },
    });
    while let Some(top) = stack.last_mut() {
        if matches!(top.node, Node::Joint(_)) {
            flush_second_offset(top, skeleton, warnings);
        }
        close(stack, warnings);
    }
}

/// What the hierarchy loop builds, borrowed apart so that a helper can take all of it.
struct BuiltParts<'a> {
    skeleton: &'a mut Skeleton,
    warnings: &'a mut Vec<Warning>,
    lenient: &'a mut Lenient,
    implicit_joint_error: &'a mut Option<ParseError>,
}

fn built_parts<'a>(
    skeleton: &'a mut Skeleton,
    warnings: &'a mut Vec<Warning>,
    lenient: &'a mut Lenient,
    implicit_joint_error: &'a mut Option<ParseError>,
) -> BuiltParts<'a> {
    BuiltParts {
        skeleton,
        warnings,
        lenient,
        implicit_joint_error,
    }
}

/// The text ends inside the hierarchy: an open block is an error, a whole hierarchy is the
/// skeleton without motion.
fn end_of_input(
    cursor: &Cursor,
    stack: &[Open],
    skeleton: &Skeleton,
    warnings: &mut Vec<Warning>,
) -> Result<Option<MotionHeader>, ParseError> {
    if let Some(open) = stack.last() {
        return Err(cursor.error_here(ParseErrorKind::Unclosed {
            joint: open.name.clone(),
            opened_line: open.opened_line,
        }));
    }
    if skeleton.joints.is_empty() {
        return Err(cursor.expected_here("`ROOT`"));
    }
    warnings.push(Warning {
        line: cursor.line,
        column: 1,
        kind: WarningKind::NoMotionSection,
    });
    Ok(None)
}

/// An OFFSET line in joint `joint`'s block `top`: the first is its OFFSET; one after its
/// CHANNELS may open a second declaration (held until a CHANNELS line pairs with it);
/// otherwise the last one counts.
fn joint_offset(
    top: &mut Open,
    joint: usize,
    here: HeldOffset,
    skeleton: &mut Skeleton,
    warnings: &mut Vec<Warning>,
) {
    if !top.has_offset {
        skeleton.joints[joint].offset = here.offset;
        top.has_offset = true;
    } else if top.has_channels && !top.has_children && !top.implicit && top.second_offset.is_none()
    {
        // Perhaps a second declaration: wait for its CHANNELS line.
        top.second_offset = Some(here);
    } else {
        flush_second_offset(top, skeleton, warnings);
        replace_offset(top, skeleton, warnings, here);
    }
}

/// A token at the top level, between or after the roots (not `ROOT`): `MOTION` ends the
/// hierarchy, and so does `Frames:` with no `MOTION` line (amc2bvh writes that); anything
/// else is an error.
fn after_the_roots(
    cursor: &mut Cursor,
    token: Token,
    skeleton: &Skeleton,
    warnings: &mut Vec<Warning>,
) -> Result<Option<MotionHeader>, ParseError> {
    let bytes = cursor.bytes;
    if skeleton.joints.is_empty() {
        return Err(token.unexpected(bytes, "`ROOT`"));
    }
    if token.is("MOTION") {
        return parse_motion_header(cursor, warnings);
    }
    if !is_frames_line(token) {
        return Err(token.unexpected(bytes, "`ROOT` or `MOTION`"));
    }
    warnings.push(Warning {
        line: token.line,
        column: token.column(bytes),
        kind: WarningKind::MissingMotionKeyword,
    });
    cursor.pos = token.start;
    cursor.line = token.line;
    cursor.line_start = token.line_start;
    parse_motion_header(cursor, warnings)
}

/// `End Site` and its `{`, under `joint` (whose block is `owner`): the new End Site's block.
fn open_end_site(
    cursor: &mut Cursor,
    token: Token,
    owner: &str,
    joint: usize,
    skeleton: &mut Skeleton,
) -> Result<Open, ParseError> {
    let bytes = cursor.bytes;
    match cursor.token() {
        Some(site) if site.is("Site") => {}
        Some(site) => return Err(site.unexpected(bytes, "`Site` after `End`")),
        None => return Err(cursor.expected_here("`Site` after `End`")),
    }
    expect_open_brace(cursor)?;
    skeleton.end_sites.push(EndSite {
        parent: joint,
        offset: [0.0; 3],
        joints_before: skeleton.joints.len(),
    });
    Ok(Open {
        node: Node::EndSite(skeleton.end_sites.len() - 1),
        name: format!("End Site of `{owner}`"),
        opened_line: token.line,
        opened_column: token.column(bytes),
        has_offset: false,
        has_channels: false,
        has_children: false,
        second_offset: None,
        implicit: false,
    })
}

/// A second CHANNELS line in `top`'s block (the joint `joint`), before its children: read as
/// an implicit joint nested in it (MocapNET's `head`), proven later by the motion rows or
/// else reported as the error it was (`implicit_joint_error`). Returns the implicit joint's
/// block, which holds the rest of `top`'s.
fn open_implicit_joint(
    cursor: &mut Cursor,
    token: Token,
    top: &mut Open,
    joint: usize,
    next_motion_index: &mut usize,
    built: BuiltParts,
) -> Result<Open, ParseError> {
    let bytes = cursor.bytes;
    let error = repeated_channels(bytes, token, &top.name);
    let held = top.second_offset.take();
    let channels = read_channels(cursor, &top.name, next_motion_index)?;
    let (line, column) = held
        .as_ref()
        .map_or((token.line, token.column(bytes)), |h| (h.line, h.column));
    built.warnings.push(Warning {
        line,
        column,
        kind: WarningKind::ImplicitJoint {
            joint: top.name.clone(),
            // Named once the whole hierarchy is known (`Lenient::finish`).
            implicit: String::new(),
            channels: built.skeleton.joints[joint].channels.len() + channels.len(),
            second_offset: held.is_some(),
        },
    });
    let implicit = built.skeleton.joints.len();
    built
        .lenient
        .add_implicit_joint(implicit, joint, built.warnings.len() - 1);
    built.implicit_joint_error.get_or_insert(error);
    built.skeleton.joints.push(Joint {
        name: String::new(),
        parent: Some(joint),
        offset: held.as_ref().map_or([0.0; 3], |h| h.offset),
        channels,
    });
    Ok(Open {
        node: Node::Joint(implicit),
        name: top.name.clone(),
        opened_line: top.opened_line,
        opened_column: top.opened_column,
        has_offset: held.is_some(),
        has_channels: true,
        has_children: false,
        second_offset: None,
        implicit: true,
    })
}

fn repeated_channels(bytes: &[u8], token: Token, joint: &str) -> ParseError {
    token.error(
        bytes,
        ParseErrorKind::RepeatedChannels {
            joint: joint.to_owned(),
        },
    )
}

/// A held second OFFSET that no CHANNELS line paired with replaces the first, as a repeated
/// OFFSET always did.
fn flush_second_offset(top: &mut Open, skeleton: &mut Skeleton, warnings: &mut Vec<Warning>) {
    if let Some(held) = top.second_offset.take() {
        replace_offset(top, skeleton, warnings, held);
    }
}

fn replace_offset(
    top: &Open,
    skeleton: &mut Skeleton,
    warnings: &mut Vec<Warning>,
    offset: HeldOffset,
) {
    if let Node::Joint(joint) = top.node {
        skeleton.joints[joint].offset = offset.offset;
    }
    warnings.push(repeated_offset_warning(top, &offset));
}

fn repeated_offset_warning(top: &Open, at: &HeldOffset) -> Warning {
    Warning {
        line: at.line,
        column: at.column,
        kind: WarningKind::RepeatedOffset {
            joint: top.name.clone(),
        },
    }
}

fn close(stack: &mut Vec<Open>, warnings: &mut Vec<Warning>) {
    let Some(mut open) = stack.pop() else {
        return;
    };
    if open.implicit {
        // An implicit joint always sits on its owner, whose `}` this is.
        match stack.pop() {
            Some(owner) => open = owner,
            None => return,
        }
    }
    if !open.has_offset {
        warnings.push(Warning {
            line: open.opened_line,
            column: open.opened_column,
            kind: WarningKind::MissingOffset { joint: open.name },
        });
    }
}

/// After `ROOT` or `JOINT`: the name is the rest of the line (names hold spaces, `:`, `.`),
/// then `{`, which may end the same line.
fn open_joint(
    cursor: &mut Cursor,
    keyword: Token,
    parent: Option<usize>,
    skeleton: &mut Skeleton,
) -> Result<Open, ParseError> {
    let bytes = cursor.bytes;
    let name_token = cursor.rest_of_line();
    let mut name = name_token.text;
    let brace_on_same_line = name.ends_with(b"{");
    if brace_on_same_line {
        // Trimmed as `rest_of_line` trims (vertical tab and form feed too), so that every
        // name read here is one the writer can put back.
        let before_brace = &name[..name.len() - 1];
        let kept = before_brace
            .iter()
            .rposition(|&b| !is_space(b))
            .map_or(0, |i| i + 1);
        name = &before_brace[..kept];
    }
    if name.is_empty() {
        return Err(if brace_on_same_line {
            name_token.unexpected(bytes, "a joint name")
        } else {
            cursor.expected_here("a joint name")
        });
    }
    if !brace_on_same_line {
        expect_open_brace(cursor)?;
    }
    let name = String::from_utf8_lossy(name).into_owned();
    skeleton.joints.push(Joint {
        name: name.clone(),
        parent,
        offset: [0.0; 3],
        channels: Vec::new(),
    });
    Ok(Open {
        node: Node::Joint(skeleton.joints.len() - 1),
        name,
        opened_line: keyword.line,
        opened_column: keyword.column(bytes),
        has_offset: false,
        has_channels: false,
        has_children: false,
        second_offset: None,
        implicit: false,
    })
}

fn expect_open_brace(cursor: &mut Cursor) -> Result<(), ParseError> {
    match cursor.token() {
        Some(token) if token.is("{") => Ok(()),
        Some(token) => Err(token.unexpected(cursor.bytes, "`{`")),
        None => Err(cursor.expected_here("`{`")),
    }
}

fn read_offset(cursor: &mut Cursor) -> Result<[f32; 3], ParseError> {
    let mut offset = [0.0; 3];
    for value in &mut offset {
        *value = read_number(cursor)?;
    }
    Ok(offset)
}

fn read_number(cursor: &mut Cursor) -> Result<f32, ParseError> {
    let Some(token) = cursor.token() else {
        return Err(cursor.expected_here("a number"));
    };
    match parse_f32_token(token.text) {
        Scanned::Value(value) => Ok(value),
        Scanned::NotANumber => Err(token.unexpected(cursor.bytes, "a number")),
        Scanned::OutOfRange => Err(token.error(
            cursor.bytes,
            ParseErrorKind::NumberOutOfRange {
                found: Found::token(token.text),
            },
        )),
    }
}

fn read_channels(
    cursor: &mut Cursor,
    joint: &str,
    next_motion_index: &mut usize,
) -> Result<Vec<Channel>, ParseError> {
    let bytes = cursor.bytes;
    let Some(count_token) = cursor.token() else {
        return Err(cursor.expected_here("a channel count"));
    };
    let count = std::str::from_utf8(count_token.text)
        .ok()
        .filter(|text| text.bytes().all(|b| b.is_ascii_digit()))
        .and_then(|text| text.parse::<usize>().ok())
        .filter(|&count| count <= 6)
        .ok_or_else(|| {
            count_token.error(
                bytes,
                ParseErrorKind::ChannelCount {
                    found: Found::token(count_token.text),
                },
            )
        })?;
    let mut channels: Vec<Channel> = Vec::with_capacity(count);
    for _ in 0..count {
        let Some(name) = cursor.token() else {
            return Err(cursor.expected_here(CHANNEL_NAMES));
        };
        let kind = ChannelKind::from_name(name.text)
            .ok_or_else(|| name.unexpected(bytes, CHANNEL_NAMES))?;
        if channels.iter().any(|channel| channel.kind == kind) {
            return Err(name.error(
                bytes,
                ParseErrorKind::DuplicateChannel {
                    joint: joint.to_owned(),
                    channel: kind.name().to_owned(),
                },
            ));
        }
        channels.push(Channel {
            kind,
            motion_index: *next_motion_index,
        });
        *next_motion_index += 1;
    }
    Ok(channels)
}

const CHANNEL_NAMES: &str =
    "a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)";
