//! The HIERARCHY section and the MOTION header (`Frames:`, `Frame Time:`).
//!
//! How it works: one loop over tokens with an explicit stack of open joints and End Sites, so
//! nesting depth costs heap, not call stack. Joints are appended as they open, which makes the
//! joint list a depth-first pre-order with parents first.

use crate::cursor::{Cursor, Token};
use crate::error::{Found, ParseError, ParseErrorKind};
use crate::model::{Channel, ChannelKind, EndSite, Joint, Skeleton, Warning, WarningKind};
use crate::number::{Scanned, is_space, parse_f32_token};

/// Everything before the first motion value.
pub(crate) struct Header {
    pub skeleton: Skeleton,
    pub warnings: Vec<Warning>,
    /// `None` when the file ends after the hierarchy.
    pub motion: Option<MotionHeader>,
}

pub(crate) struct MotionHeader {
    pub declared_frames: u64,
    pub declared_frames_line: usize,
    pub frame_time: f64,
    /// Byte index where motion values may start (the end of the `Frame Time:` line).
    pub data_start: usize,
    /// Line of `data_start`.
    pub data_line: usize,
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
}

pub(crate) fn parse_header(bytes: &[u8]) -> Result<Header, ParseError> {
    let mut cursor = Cursor::new(bytes);
    match cursor.token() {
        Some(token) if token.is("HIERARCHY") => {}
        Some(token) => return Err(token.unexpected(bytes, "`HIERARCHY`")),
        None => return Err(cursor.expected_here("`HIERARCHY`")),
    }

    let mut skeleton = Skeleton::default();
    let mut warnings = Vec::new();
    let mut stack: Vec<Open> = Vec::new();
    let mut next_motion_index = 0;

    loop {
        let Some(token) = cursor.token() else {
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
            return Ok(Header {
                skeleton,
                warnings,
                motion: None,
            });
        };

        let Some(top) = stack.last_mut() else {
            if token.is("ROOT") {
                let open = open_joint(&mut cursor, token, None, &mut skeleton)?;
                stack.push(open);
            } else if token.is("MOTION") && !skeleton.joints.is_empty() {
                let motion = parse_motion_header(&mut cursor, &mut warnings)?;
                return Ok(Header {
                    skeleton,
                    warnings,
                    motion: Some(motion),
                });
            } else if skeleton.joints.is_empty() {
                return Err(token.unexpected(bytes, "`ROOT`"));
            } else {
                return Err(token.unexpected(bytes, "`ROOT` or `MOTION`"));
            }
            continue;
        };

        match top.node {
            Node::Joint(joint) => {
                if token.is("OFFSET") {
                    skeleton.joints[joint].offset = read_offset(&mut cursor)?;
                    top.has_offset = true;
                } else if token.is("CHANNELS") {
                    // A second list would leave the first one's motion columns orphaned.
                    if top.has_channels {
                        return Err(token.error(
                            bytes,
                            ParseErrorKind::RepeatedChannels {
                                joint: top.name.clone(),
                            },
                        ));
                    }
                    top.has_channels = true;
                    let channels = read_channels(&mut cursor, &top.name, &mut next_motion_index)?;
                    skeleton.joints[joint].channels = channels;
                } else if token.is("JOINT") {
                    let open = open_joint(&mut cursor, token, Some(joint), &mut skeleton)?;
                    stack.push(open);
                } else if token.is("End") {
                    match cursor.token() {
                        Some(site) if site.is("Site") => {}
                        Some(site) => return Err(site.unexpected(bytes, "`Site` after `End`")),
                        None => return Err(cursor.expected_here("`Site` after `End`")),
                    }
                    expect_open_brace(&mut cursor)?;
                    skeleton.end_sites.push(EndSite {
                        parent: joint,
                        offset: [0.0; 3],
                        joints_before: skeleton.joints.len(),
                    });
                    let name = format!("End Site of `{}`", top.name);
                    stack.push(Open {
                        node: Node::EndSite(skeleton.end_sites.len() - 1),
                        name,
                        opened_line: token.line,
                        opened_column: token.column(bytes),
                        has_offset: false,
                        has_channels: false,
                    });
                } else if token.is("}") {
                    close(&mut stack, &mut warnings);
                } else {
                    return Err(token.unexpected(bytes, "OFFSET, CHANNELS, JOINT, End Site or `}`"));
                }
            }
            Node::EndSite(site) => {
                if token.is("OFFSET") {
                    skeleton.end_sites[site].offset = read_offset(&mut cursor)?;
                    top.has_offset = true;
                } else if token.is("}") {
                    close(&mut stack, &mut warnings);
                } else {
                    return Err(token.unexpected(bytes, "OFFSET or `}` in an End Site"));
                }
            }
        }
    }
}

fn close(stack: &mut Vec<Open>, warnings: &mut Vec<Warning>) {
    if let Some(open) = stack.pop()
        && !open.has_offset
    {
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
        name = name[..name.len() - 1].trim_ascii_end();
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

/// `Frames: N` and `Frame Time: S`, in either order. Real files vary the spacing
/// (`Frame Time:\t.0333`, `Frames:10`, `FRAME TIME : 0.01`), so each line is compared with its
/// whitespace removed.
fn parse_motion_header(
    cursor: &mut Cursor,
    warnings: &mut Vec<Warning>,
) -> Result<MotionHeader, ParseError> {
    let bytes = cursor.bytes;
    let mut frames: Option<(u64, usize)> = None;
    let mut frame_time: Option<f64> = None;
    while frames.is_none() || frame_time.is_none() {
        let expected = if frames.is_none() {
            "`Frames: N`"
        } else {
            "`Frame Time: SECONDS`"
        };
        cursor.skip_space();
        if cursor.at_end() {
            return Err(cursor.expected_here(expected));
        }
        let line = cursor.rest_of_line();
        let compact: Vec<u8> = line
            .text
            .iter()
            .filter(|byte| !is_space(**byte))
            .map(u8::to_ascii_lowercase)
            .collect();
        let value = value_after_colon(line);
        if frames.is_none() && compact.starts_with(b"frames:") {
            let count = std::str::from_utf8(value.text)
                .ok()
                .filter(|text| !text.is_empty() && text.bytes().all(|b| b.is_ascii_digit()))
                // A count too big for u64 is as untrustworthy as any other: rows decide.
                .map(|text| text.parse::<u64>().unwrap_or(u64::MAX))
                .ok_or_else(|| value_error(bytes, value, "a frame count after `Frames:`"))?;
            frames = Some((count, line.line));
        } else if frame_time.is_none() && compact.starts_with(b"frametime:") {
            let seconds = std::str::from_utf8(value.text)
                .ok()
                .and_then(|text| text.parse::<f64>().ok())
                .ok_or_else(|| value_error(bytes, value, "seconds after `Frame Time:`"))?;
            if seconds.is_finite() && seconds > 0.0 {
                frame_time = Some(seconds);
            } else {
                warnings.push(Warning {
                    line: value.line,
                    column: value.column(bytes),
                    kind: WarningKind::InvalidFrameTime { found: seconds },
                });
                frame_time = Some(1.0 / 30.0);
            }
        } else {
            let first_word = &line.text[..crate::number::token_end(line.text, 0)];
            let token = Token {
                text: first_word,
                ..line
            };
            return Err(token.unexpected(bytes, expected));
        }
    }
    let (declared_frames, declared_frames_line) = frames.unwrap_or_default();
    Ok(MotionHeader {
        declared_frames,
        declared_frames_line,
        frame_time: frame_time.unwrap_or(1.0 / 30.0),
        data_start: cursor.pos,
        data_line: cursor.line,
    })
}

/// The trimmed text after the first `:` of a header line.
fn value_after_colon(line: Token<'_>) -> Token<'_> {
    let colon = line.text.iter().position(|&b| b == b':');
    let after = colon.map_or(line.text.len(), |index| index + 1);
    let rest = &line.text[after..];
    let leading = rest.len() - rest.trim_ascii_start().len();
    Token {
        text: rest.trim_ascii(),
        start: line.start + after + leading,
        ..line
    }
}

fn value_error(bytes: &[u8], value: Token, expected: &'static str) -> ParseError {
    if value.text.is_empty() {
        value.error(
            bytes,
            ParseErrorKind::Unexpected {
                expected,
                found: Found::EndOfLine,
            },
        )
    } else {
        value.unexpected(bytes, expected)
    }
}
