//! The MOTION header: `Frames:` and `Frame Time:`.

use crate::cursor::{Cursor, Token};
use crate::error::{Found, ParseError, ParseErrorKind};
use crate::number::is_space;
use crate::warning::{Warning, WarningKind};

/// What the motion header says: the declared frames, the frame time and where the values
/// start.
pub(crate) struct MotionHeader {
    pub declared_frames: u64,
    pub declared_frames_line: usize,
    pub frame_time: f64,
    /// Byte index where motion values may start (the end of the `Frame Time:` line).
    pub data_start: usize,
    /// Line of `data_start`.
    pub data_line: usize,
}

/// `Frames: N` and `Frame Time: S`, in either order. Real files vary the spacing
/// (`Frame Time:\t.0333`, `Frames:10`, `FRAME TIME : 0.01`), so each line is compared with its
/// whitespace removed.
///
/// Real exporters also cut it short, and each of these reads with a warning: a file that
/// ends after `MOTION` or after `Frames:` is the skeleton with zero frames (`Ok(None)`, as a
/// file without MOTION; the streaming reader then reads on, so a buffer's end is never
/// taken for the file's), and rows straight after `Frames:` mean `Frame Time:` is missing
/// (30 fps).
pub(crate) fn parse_motion_header(
    cursor: &mut Cursor,
    warnings: &mut Vec<Warning>,
) -> Result<Option<MotionHeader>, ParseError> {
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
            if frame_time.is_some() {
                return Err(cursor.expected_here(expected));
            }
            warnings.push(Warning {
                line: cursor.line,
                column: 1,
                kind: WarningKind::MotionHeaderCut {
                    after: if frames.is_some() {
                        "Frames:"
                    } else {
                        "MOTION"
                    },
                },
            });
            return Ok(None);
        }
        let before_line = cursor.clone();
        let line = cursor.rest_of_line();
        if frames.is_some() && frame_time.is_none() && starts_with_a_number(line.text) {
            // A motion row where `Frame Time:` should be.
            warnings.push(Warning {
                line: line.line,
                column: line.column(bytes),
                kind: WarningKind::MissingFrameTime,
            });
            *cursor = before_line;
            frame_time = Some(1.0 / 30.0);
            break;
        }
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
                    kind: WarningKind::InvalidFrameTime {
                        found: String::from_utf8_lossy(value.text).into_owned(),
                    },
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
    Ok(Some(MotionHeader {
        declared_frames,
        declared_frames_line,
        frame_time: frame_time.unwrap_or(1.0 / 30.0),
        data_start: cursor.pos,
        data_line: cursor.line,
    }))
}

/// Whether a line's first token is a number (a motion row).
fn starts_with_a_number(text: &[u8]) -> bool {
    let first = crate::number::token_end(text, 0);
    !text.is_empty()
        && matches!(
            crate::number::scan_f32(&text[..first], 0).0,
            crate::number::Scanned::Value(_)
        )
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
