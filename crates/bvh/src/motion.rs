//! The MOTION values: a flat stream of numbers, `channel_count` to a row.
//!
//! Rows are not lines: exporters wrap long rows, so values are read as one stream and cut
//! into rows afterwards. Large inputs are split at a line break and scanned on two threads.
//! The scan does not count lines as it goes: a chunk's lines are counted at its end in one
//! vectorised pass, and the line of an error counted back from the chunk's start.
//!
//! How it works: `MotionBuilder` is fed the motion text in chunks of whole lines (one chunk
//! for an in-memory parse, many for a streaming one) and then finished, so both paths share
//! every rule: a value that is `nan`, infinite or beyond f32 goes in as a NaN placeholder
//! (real values are always finite) and is replaced by the previous frame's value at the end;
//! values past the declared frames go to `trailing` to tell more rows from trailing data; a
//! hierarchy's implicit joints stand or fall by the motion (`lenient`).

use crate::error::ParseError;
use crate::lenient::implicit_joints_proven;
use crate::model::Motion;
use crate::motion_header::MotionHeader;
use crate::number::scan_common_f32;
use crate::scan_position::{ChunkStart, FirstNonFinite, Resume, line_breaks};
#[cfg(target_arch = "x86_64")]
use crate::scan_scalar::scan_values_sse;
use crate::scan_scalar::scan_values_with;
use crate::trailing::{LineRecord, Tail, classify_tail, record_last_lines, record_lines};
use crate::value_buffer::{Slots, ValueSink};
use crate::warning::{Warning, WarningKind};

/// Below this many bytes a second thread costs more than it saves.
const PARALLEL_MIN_BYTES: usize = 1 << 20;

/// Appends every value in `bytes` to `out`, a NaN for each one that is not a finite f32
/// (noting the first in `non_finite` if it holds none yet); returns the line the chunk ends
/// on.
pub(crate) fn scan_values(
    bytes: &[u8],
    start: ChunkStart,
    out: &mut impl ValueSink,
    non_finite: &mut Option<FirstNonFinite>,
) -> Result<usize, ParseError> {
    #[cfg(target_arch = "x86_64")]
    {
        if crate::scan_avx512::available() {
            // SAFETY: the CPU has what it needs, checked just above.
            return unsafe { crate::scan_avx512::scan_values(bytes, start, out, non_finite) };
        }
        if std::arch::is_x86_feature_detected!("ssse3")
            && std::arch::is_x86_feature_detected!("sse4.1")
        {
            // SAFETY: the CPU has both, checked just above.
            unsafe { scan_values_sse(bytes, Resume::CHUNK_START, start, out, non_finite)? };
            return Ok(start.line + line_breaks(bytes));
        }
    }
    scan_values_with(
        bytes,
        Resume::CHUNK_START,
        start,
        out,
        non_finite,
        scan_common_f32,
    )?;
    Ok(start.line + line_breaks(bytes))
}

/// Like `scan_values`, but splits a large input at a line break and scans the second half on
/// another thread. Values land in `out` in file order either way.
pub(crate) fn scan_values_parallel(
    bytes: &[u8],
    start: ChunkStart,
    out: &mut Vec<f32>,
    non_finite: &mut Option<FirstNonFinite>,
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
        return scan_values(bytes, start, out, non_finite);
    };
    let (first, second) = bytes.split_at(split);
    let earlier_non_finite = non_finite.clone();
    // Each half's values land in their own run of `out`'s spare room, sized by a count of its
    // tokens (a value each), so that neither half is copied after. One thread for the second
    // half both counts and scans it, told its run by a channel: a second thread for the
    // count had cost more than it saved on a 3 MB file.
    let len = out.len();
    let (counts, (first_result, first_full), (second_result, second_full, second_non_finite)) =
        std::thread::scope(|scope| {
            let (count_sender, count_receiver) = std::sync::mpsc::channel();
            let (run_sender, run_receiver) = std::sync::mpsc::channel();
            let worker = scope.spawn(move || {
                // Neither channel fails while the other thread runs this scope.
                let _ = count_sender.send(token_count(second));
                let run = run_receiver.recv().unwrap_or_default();
                // Its own slots and non-finite note, written at every value: sharing a cache
                // line with the other thread's had cost more than the second thread won.
                let mut slots = Slots::new(run);
                let mut second_non_finite = None;
                let from_zero = ChunkStart {
                    line: 0,
                    line_start: 0,
                };
                let result = scan_values(second, from_zero, &mut slots, &mut second_non_finite);
                (result, slots.exactly_full(), second_non_finite)
            });
            let first_count = token_count(first);
            // The worker only counts and scans; a panic there is a bug in this module.
            let second_count = count_receiver
                .recv()
                .expect("motion scanner thread panicked");
            out.reserve(first_count + second_count);
            let (first_run, rest) = out.spare_capacity_mut().split_at_mut(first_count);
            let _ = run_sender.send(&mut rest[..second_count]);
            let mut slots = Slots::new(first_run);
            let mut first_non_finite = non_finite.clone();
            let result = scan_values(first, start, &mut slots, &mut first_non_finite);
            *non_finite = first_non_finite;
            let first = (result, slots.exactly_full());
            let second = worker.join().expect("motion scanner thread panicked");
            ((first_count, second_count), first, second)
        });
    let first_end_line = first_result?;
    // The second half counted lines from 0: shift them to where it really starts.
    let second_end_line = second_result.map_err(|mut error| {
        error.line += first_end_line;
        error
    })?;
    if !(first_full && second_full) {
        // Never: each token gives one value or an error. Should the counts ever disagree,
        // the plain way is slower but still right.
        *non_finite = earlier_non_finite;
        return scan_values(bytes, start, out, non_finite);
    }
    // SAFETY: the two runs, `first_count` and then `second_count` slots right after `len`,
    // each hold a value in every slot (`exactly_full`).
    unsafe { out.set_len(len + counts.0 + counts.1) };
    // The first half's first non-finite value comes first in the file.
    if non_finite.is_none()
        && let Some(mut second) = second_non_finite
    {
        second.line += first_end_line;
        *non_finite = Some(second);
    }
    Ok(first_end_line + second_end_line)
}

/// How many tokens (runs of non-whitespace) `bytes` holds, for a chunk that starts a line.
fn token_count(bytes: &[u8]) -> usize {
    #[cfg(target_arch = "x86_64")]
    if crate::scan_avx512::available() {
        // SAFETY: the CPU has what it needs, checked just above.
        return unsafe { crate::scan_avx512::token_count(bytes) };
    }
    crate::whitespace::token_count(bytes, Resume::CHUNK_START)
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

/// Gathers the motion values chunk by chunk and applies the rules that need all of them.
pub(crate) struct MotionBuilder {
    declared_frames: u64,
    declared_frames_line: usize,
    frame_time: f64,
    data_line: usize,
    channel_count: usize,
    /// `declared_frames × channel_count`, saturated.
    declared_values: u64,
    /// The hierarchy's unproven implicit joints, as the error they stand for.
    implicit_joint_error: Option<ParseError>,
    values: Vec<f32>,
    /// The line the text fed so far ends on.
    line: usize,
    non_finite: Option<FirstNonFinite>,
    /// Lines of the first row, and whether they are all in.
    first_row: Vec<LineRecord>,
    first_row_done: bool,
    /// Lines holding values past the declared ones.
    tail: Vec<LineRecord>,
}

impl MotionBuilder {
    /// `data_bytes` (the motion text's length, or 0 if unknown) only bounds the reservation.
    pub fn new(
        header: &MotionHeader,
        channel_count: usize,
        implicit_joint_error: Option<ParseError>,
        data_bytes: u64,
    ) -> MotionBuilder {
        let capacity = plausible_value_count(header.declared_frames, channel_count, data_bytes);
        MotionBuilder {
            declared_frames: header.declared_frames,
            declared_frames_line: header.declared_frames_line,
            frame_time: header.frame_time,
            data_line: header.data_line,
            channel_count,
            declared_values: header.declared_frames.saturating_mul(channel_count as u64),
            implicit_joint_error,
            values: crate::value_buffer::with_capacity(capacity),
            line: header.data_line,
            non_finite: None,
            first_row: Vec::new(),
            first_row_done: channel_count == 0,
            tail: Vec::new(),
        }
    }

    /// Scans the next chunk of motion text, which must end at a line break (or the file's
    /// end) so that no line straddles two chunks.
    pub fn feed(&mut self, chunk: &[u8], allow_threads: bool) -> Result<(), ParseError> {
        let start = ChunkStart {
            line: self.line,
            line_start: 0,
        };
        let before = self.values.len() as u64;
        if !self.first_row_done {
            // Before scanning, so that an error in the first line still knows its length.
            let row = 0..self.channel_count as u64;
            self.first_row_done = record_lines(chunk, start, before, row, &mut self.first_row);
        }
        let scanned = scan_values_parallel(
            chunk,
            start,
            &mut self.values,
            &mut self.non_finite,
            allow_threads,
        );
        match scanned {
            Ok(line) => self.line = line,
            Err(error) => return Err(self.first_error(error)),
        }
        // A look at lines, only at values past what the header announced.
        let end_value = self.values.len() as u64;
        if end_value > self.declared_values && self.channel_count > 0 {
            let from = self.declared_values.max(before);
            record_last_lines(chunk, self.line, end_value, from, &mut self.tail);
        }
        Ok(())
    }

    /// A motion error, unless an implicit joint before it stands unproven: then that one.
    fn first_error(&mut self, error: ParseError) -> ParseError {
        match self.implicit_joint_error.take() {
            Some(earlier) if !self.implicit_joints_proven(None) => earlier,
            _ => error,
        }
    }

    fn implicit_joints_proven(&self, total_values: Option<usize>) -> bool {
        let first_line = self.first_row.first().map(|record| record.values);
        implicit_joints_proven(
            self.channel_count,
            self.declared_frames,
            total_values,
            first_line,
        )
    }

    /// Cuts the value stream into rows and records what did not match the header.
    pub fn finish(mut self, warnings: &mut Vec<Warning>) -> Result<Motion, ParseError> {
        if let Some(error) = self.implicit_joint_error.take()
            && !self.implicit_joints_proven(Some(self.values.len()))
        {
            return Err(error);
        }
        let channel_count = self.channel_count;
        let mut values = std::mem::take(&mut self.values);
        if channel_count == 0 {
            // No channels: rows are empty, so the header is all there is. Bound it by the
            // lines present so that nothing sized by it can explode.
            let lines = (self.line - self.data_line) as u64;
            return Ok(Motion {
                frame_time: self.frame_time,
                frame_count: usize::try_from(self.declared_frames.min(lines)).unwrap_or(0),
                channel_count,
                values: Vec::new(),
            });
        }
        let mut trailing = None;
        if values.len() as u64 > self.declared_values {
            let tail = classify_tail(
                &self.first_row,
                &self.tail,
                channel_count,
                self.declared_values,
                values.len(),
            );
            if let Tail::Trailing {
                keep,
                line,
                column,
                lines,
                values: ignored,
            } = tail
            {
                values.truncate(keep);
                trailing = Some(Warning {
                    line,
                    column,
                    kind: WarningKind::TrailingData {
                        frames: keep / channel_count,
                        lines,
                        values: ignored,
                    },
                });
            }
        }
        let complete = values.len() / channel_count;
        let leftover = values.len() % channel_count;
        values.truncate(complete * channel_count);
        if let Some(first) = self.non_finite.take() {
            let held = hold_non_finite(&mut values, channel_count);
            let count = held.count;
            // The first non-finite value in the stream is among the kept ones whenever any
            // is, since only a suffix of the stream is ever dropped.
            if count > 0 {
                warnings.push(Warning {
                    line: first.line,
                    column: first.column,
                    kind: WarningKind::NonFiniteValues {
                        count,
                        first: first.token,
                        held: held.positions,
                    },
                });
            }
        }
        warnings.extend(trailing);
        if leftover != 0 {
            warnings.push(Warning {
                line: self.line,
                column: 1,
                kind: WarningKind::IncompleteLastRow {
                    values: leftover,
                    expected: channel_count,
                },
            });
        }
        if complete as u64 != self.declared_frames {
            warnings.push(Warning {
                line: self.declared_frames_line,
                column: 1,
                kind: WarningKind::FrameCountMismatch {
                    declared: self.declared_frames,
                    found: complete,
                },
            });
        }
        values.shrink_to_fit();
        Ok(Motion {
            frame_time: self.frame_time,
            frame_count: complete,
            channel_count,
            values,
        })
    }
}

/// Replaces each NaN placeholder by the value of the same channel one frame earlier (0 in
/// the first frame); returns how many there were. Front to back, so a run of them in one
/// channel holds the last real value.
fn hold_non_finite(values: &mut [f32], channel_count: usize) -> Held {
    let mut held = Held {
        count: 0,
        positions: Vec::new(),
    };
    for index in 0..values.len() {
        if values[index].is_nan() {
            held.count += 1;
            if held.positions.len() < HELD_POSITIONS_KEPT {
                held.positions.push(index);
            }
            values[index] = index
                .checked_sub(channel_count)
                .map_or(0.0, |previous| values[previous]);
        }
    }
    held
}

/// How many replaced values' positions a warning keeps: every one in any real file, and a
/// bound on the memory a file of nothing but `nan` can take.
pub const HELD_POSITIONS_KEPT: usize = 1 << 16;

/// What `hold_non_finite` replaced: how many, and where (the first `HELD_POSITIONS_KEPT`).
struct Held {
    count: usize,
    positions: Vec<usize>,
}
