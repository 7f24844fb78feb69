//! The MOTION values: a flat stream of numbers, `channel_count` to a row.
//!
//! Rows are not lines: exporters wrap long rows, so values are read as one stream and cut
//! into rows afterwards. Large inputs are split at a line break and scanned on two threads.

use crate::cursor::column;
use crate::error::{Found, ParseError, ParseErrorKind};
use crate::header::MotionHeader;
use crate::model::{Motion, Warning, WarningKind};
use crate::number::{Scanned, scan_f32};

/// Where a chunk of motion text begins: its first line and that line's start, which may lie
/// before the chunk (the motion header's last line).
#[derive(Clone, Copy)]
pub(crate) struct ChunkStart {
    pub line: usize,
    /// Index in the chunk of the byte where `line` starts; 0 for chunks that start a line.
    pub line_start: usize,
}

/// Below this many bytes a second thread costs more than it saves.
const PARALLEL_MIN_BYTES: usize = 1 << 20;

/// Appends every value in `bytes` to `out`; returns the line the chunk ends on.
pub(crate) fn scan_values(
    bytes: &[u8],
    start: ChunkStart,
    out: &mut Vec<f32>,
) -> Result<usize, ParseError> {
    let mut line = start.line;
    let mut line_start = start.line_start;
    let mut i = 0;
    let len = bytes.len();
    loop {
        while i < len {
            let byte = bytes[i];
            if byte == b' ' || byte == b'\t' {
                i += 1;
            } else if byte == b'\n' {
                i += 1;
                line += 1;
                line_start = i;
            } else if byte == b'\r' {
                i += 1;
                if bytes.get(i) != Some(&b'\n') {
                    line += 1;
                    line_start = i;
                }
            } else if byte == 0x0b || byte == 0x0c {
                i += 1;
            } else {
                break;
            }
        }
        if i >= len {
            return Ok(line);
        }
        let (scanned, end) = scan_f32(bytes, i);
        match scanned {
            Scanned::Value(value) => out.push(value),
            Scanned::NotANumber => {
                return Err(value_error(bytes, line, line_start, i, end, false));
            }
            Scanned::OutOfRange => {
                return Err(value_error(bytes, line, line_start, i, end, true));
            }
        }
        i = end;
    }
}

#[cold]
fn value_error(
    bytes: &[u8],
    line: usize,
    line_start: usize,
    start: usize,
    end: usize,
    out_of_range: bool,
) -> ParseError {
    let found = Found::token(&bytes[start..end]);
    ParseError {
        line,
        // A chunk that starts mid-line (rare) reports columns from the chunk start.
        column: column(bytes, line_start.min(start), start),
        kind: if out_of_range {
            ParseErrorKind::NumberOutOfRange { found }
        } else {
            ParseErrorKind::Unexpected {
                expected: "a number",
                found,
            }
        },
    }
}

/// Like `scan_values`, but splits a large input at a line break and scans the second half on
/// another thread. Values land in `out` in file order either way.
pub(crate) fn scan_values_parallel(
    bytes: &[u8],
    start: ChunkStart,
    out: &mut Vec<f32>,
    allow_threads: bool,
) -> Result<usize, ParseError> {
    let parallel = allow_threads
        && bytes.len() >= PARALLEL_MIN_BYTES
        && std::thread::available_parallelism().is_ok_and(|n| n.get() >= 2);
    let split = if parallel {
        after_line_break_near(bytes, bytes.len() / 2)
    } else {
        None
    };
    let Some(split) = split else {
        return scan_values(bytes, start, out);
    };
    let (first, second) = bytes.split_at(split);
    let mut second_values = Vec::new();
    let (first_result, second_result) = std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            // Room for the densest plausible text: one digit and one separator per value.
            second_values.reserve(second.len() / 4);
            scan_values(
                second,
                ChunkStart {
                    line: 0,
                    line_start: 0,
                },
                &mut second_values,
            )
        });
        let first_result = scan_values(first, start, out);
        // The worker only scans; a panic there is a bug in this module.
        let second_result = worker.join().expect("motion scanner thread panicked");
        (first_result, second_result)
    });
    let first_end_line = first_result?;
    // The second half counted lines from 0: shift them to where it really starts.
    let second_end_line = second_result.map_err(|mut error| {
        error.line += first_end_line;
        error
    })?;
    out.extend_from_slice(&second_values);
    Ok(first_end_line + second_end_line)
}

/// Index just past the first line break at or after `from`.
fn after_line_break_near(bytes: &[u8], from: usize) -> Option<usize> {
    let offset = bytes[from..].iter().position(|&b| b == b'\n')?;
    Some(from + offset + 1)
}

/// Index just past the last line break that is certainly complete: an LF, or a CR that is
/// not the final byte (it may be the first half of a CRLF split across reads).
pub(crate) fn after_last_line_break(bytes: &[u8]) -> Option<usize> {
    let last = bytes.len().checked_sub(1)?;
    bytes
        .iter()
        .rposition(|&b| b == b'\n')
        .or_else(|| bytes[..last].iter().rposition(|&b| b == b'\r'))
        .map(|index| index + 1)
}

/// How many values to reserve: the declared count, but never more than the text could hold
/// (each value takes at least two bytes), so `Frames: 99999999999` reserves nothing extra.
pub(crate) fn plausible_value_count(
    declared_frames: u64,
    channel_count: usize,
    data_bytes: u64,
) -> usize {
    let declared = declared_frames.saturating_mul(channel_count as u64);
    let plausible = data_bytes / 2 + 1;
    usize::try_from(declared.min(plausible)).unwrap_or(0)
}

/// Cuts the value stream into rows and records what did not match the header.
pub(crate) fn finish_motion(
    header: &MotionHeader,
    channel_count: usize,
    mut values: Vec<f32>,
    last_line: usize,
    warnings: &mut Vec<Warning>,
) -> Motion {
    let frame_count = if let Some(complete) = values.len().checked_div(channel_count) {
        let leftover = values.len() % channel_count;
        if leftover != 0 {
            warnings.push(Warning {
                line: last_line,
                column: 1,
                kind: WarningKind::IncompleteLastRow {
                    values: leftover,
                    expected: channel_count,
                },
            });
            values.truncate(complete * channel_count);
        }
        if complete as u64 != header.declared_frames {
            warnings.push(Warning {
                line: header.declared_frames_line,
                column: 1,
                kind: WarningKind::FrameCountMismatch {
                    declared: header.declared_frames,
                    found: complete,
                },
            });
        }
        complete
    } else {
        // No channels: rows are empty, so the header is all there is. Bound it by the lines
        // present so that nothing sized by it can explode.
        let lines = (last_line - header.data_line) as u64;
        values.clear();
        usize::try_from(header.declared_frames.min(lines)).unwrap_or(0)
    };
    values.shrink_to_fit();
    Motion {
        frame_time: header.frame_time,
        frame_count,
        channel_count,
        values,
    }
}
