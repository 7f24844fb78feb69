//! What comes after the declared frames: more rows, or data that is not motion.
//!
//! Rows are read as one stream of values, so lines do not matter on the fast path. Only when
//! the stream holds more than `Frames: × channels` values does the line structure decide
//! what the extra values are: lines shaped like the file's rows (the per-line value counts
//! of its first row, repeated) are more frames, as they always were; anything else from the
//! first row that breaks the shape on (QAvimator's keyframe lists of 8 or 9 integers after
//! 60-channel rows) is trailing data, ignored with a warning.
//!
//! How it works: `record_lines` counts the tokens of each line of a chunk of motion text,
//! keeping the lines that hold values of a wanted range of stream indices; it reads the first
//! row (always: it is short). Only for chunks that hold values past the declared ones,
//! `record_last_lines` does the same backwards from the chunk's end down to the first value
//! past the declared ones, so a file with one row too many costs one row more, not a second
//! pass. Chunks hold whole lines, so the in-memory parse (one chunk) and the streaming one
//! (many) see the same lines.

use std::ops::Range;

use crate::cursor::column;
use crate::number::{is_space, token_end};
use crate::scan_position::ChunkStart;

/// One non-blank line of motion text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct LineRecord {
    pub line: usize,
    /// Column of the line's first value.
    pub column: usize,
    /// Stream index of the line's first value.
    pub first_value: u64,
    pub values: usize,
}

impl LineRecord {
    fn end(&self) -> u64 {
        self.first_value + self.values as u64
    }
}

/// Appends a record for every line of `bytes` that holds a value whose stream index is in
/// `wanted`, and returns whether the line holding index `wanted.end - 1` was reached (then
/// it stops there). `first_value` is the stream index of the chunk's first value. Lines are
/// counted as the value scanner counts them (LF, CRLF or a lone CR).
pub(crate) fn record_lines(
    bytes: &[u8],
    start: ChunkStart,
    first_value: u64,
    wanted: Range<u64>,
    out: &mut Vec<LineRecord>,
) -> bool {
    let mut line = start.line;
    let mut line_start = start.line_start;
    let mut next_value = first_value;
    let mut current: Option<LineRecord> = None;
    // Keeps a finished line if it is wanted; true once the range is done.
    let finish_line = |record: LineRecord, out: &mut Vec<LineRecord>| {
        if record.end() > wanted.start && record.first_value < wanted.end {
            out.push(record);
        }
        record.end() >= wanted.end
    };
    let mut i = 0;
    while i < bytes.len() {
        let byte = bytes[i];
        if byte == b'\n' || byte == b'\r' {
            if let Some(record) = current.take()
                && finish_line(record, out)
            {
                return true;
            }
            i += 1;
            if byte == b'\r' && bytes.get(i) == Some(&b'\n') {
                i += 1;
            }
            line += 1;
            line_start = i;
        } else if is_space(byte) {
            i += 1;
        } else {
            match &mut current {
                Some(record) => record.values += 1,
                None => {
                    current = Some(LineRecord {
                        line,
                        column: column(bytes, line_start.min(i), i),
                        first_value: next_value,
                        values: 1,
                    })
                }
            }
            next_value += 1;
            i = token_end(bytes, i);
        }
    }
    current.is_some_and(|record| finish_line(record, out))
}

/// Appends, in file order, a record for every line of `bytes` that holds a value whose
/// stream index is `from` or more, walking back from the end: the cost is that of the lines
/// recorded, not of the chunk. `end_line` is the line the chunk ends on and `end_value` the
/// stream index just past its last value (the scanner knows both). Gives exactly the records
/// `record_lines` gives for `from..`.
pub(crate) fn record_last_lines(
    bytes: &[u8],
    end_line: usize,
    end_value: u64,
    from: u64,
    out: &mut Vec<LineRecord>,
) {
    // A line break ends a line at `p` as the scanner counts it: LF, or CR not before LF.
    let ends_a_line =
        |p: usize| bytes[p] == b'\n' || (bytes[p] == b'\r' && bytes.get(p + 1) != Some(&b'\n'));
    let first_new = out.len();
    let mut end = bytes.len();
    let mut line = end_line;
    let mut next_value = end_value;
    while next_value > from {
        let start = (0..end)
            .rev()
            .find(|&p| ends_a_line(p))
            .map_or(0, |p| p + 1);
        let text = &bytes[start..end];
        let mut values = 0;
        let mut first_token = None;
        let mut i = 0;
        while i < text.len() {
            if is_space(text[i]) {
                i += 1;
            } else {
                first_token.get_or_insert(i);
                values += 1;
                i = token_end(text, i);
            }
        }
        if let Some(first_token) = first_token {
            next_value = next_value.saturating_sub(values as u64);
            out.push(LineRecord {
                line,
                column: column(bytes, start, start + first_token),
                first_value: next_value,
                values,
            });
        }
        if start == 0 {
            break;
        }
        end = start - 1;
        line -= 1;
    }
    out[first_new..].reverse();
}

/// What the values past the declared ones are.
#[derive(Debug, PartialEq, Eq)]
pub(crate) enum Tail {
    /// More rows (or a last row cut short): everything is motion, as without this module.
    Rows,
    /// Trailing data from `line`:`column` on: keep only the first `keep` values.
    Trailing {
        keep: usize,
        line: usize,
        column: usize,
        lines: usize,
        values: usize,
    },
}

/// Decides what the values past `declared_values` are. `first_row` holds the lines of the
/// first `channel_count` values, `tail` the lines holding values from `declared_values` on.
pub(crate) fn classify_tail(
    first_row: &[LineRecord],
    tail: &[LineRecord],
    channel_count: usize,
    declared_values: u64,
    total_values: usize,
) -> Tail {
    let shape: Vec<usize> = first_row.iter().map(|record| record.values).collect();
    // A first row that does not end with its line (all values on one line, say) gives no
    // line shape to compare with: the stream decides, as it always did.
    let aligned = first_row
        .last()
        .is_some_and(|record| record.end() == channel_count as u64);
    // Neither does a declared part that ends inside a line.
    let starts_a_line = tail
        .first()
        .is_some_and(|record| record.first_value == declared_values);
    if !aligned || !starts_a_line {
        return Tail::Rows;
    }
    let mut in_row = 0;
    let mut row_start = 0;
    let mut rows = 0usize;
    for (index, record) in tail.iter().enumerate() {
        let expected = shape[in_row];
        if record.values == expected {
            in_row += 1;
            if in_row == shape.len() {
                in_row = 0;
                rows += 1;
                row_start = index + 1;
            }
        } else if index + 1 == tail.len() && record.values < expected {
            // The file stops inside a row: the last row is incomplete, as before.
            return Tail::Rows;
        } else {
            let trailing = &tail[row_start..];
            // Declared values fit in memory (they were read), so the sum fits in usize.
            let keep = declared_values as usize + rows * channel_count;
            return Tail::Trailing {
                keep,
                line: trailing[0].line,
                column: trailing[0].column,
                lines: trailing.len(),
                values: total_values - keep,
            };
        }
    }
    Tail::Rows
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(text: &str, wanted: Range<u64>) -> Vec<LineRecord> {
        let mut out = Vec::new();
        let start = ChunkStart {
            line: 1,
            line_start: 0,
        };
        record_lines(text.as_bytes(), start, 0, wanted, &mut out);
        out
    }

    #[test]
    fn records_count_values_per_line_with_every_line_ending() {
        let records = lines("\n1 2 3\r\n  4 5\r6\n\n7", 0..u64::MAX);
        let summary: Vec<_> = records
            .iter()
            .map(|r| (r.line, r.column, r.first_value, r.values))
            .collect();
        assert_eq!(
            summary,
            [(2, 1, 0, 3), (3, 3, 3, 2), (4, 1, 5, 1), (6, 1, 6, 1)]
        );
    }

    #[test]
    fn records_stop_after_the_wanted_range() {
        let records = lines("1 2\n3 4\n5 6\n", 0..3);
        assert_eq!(records.len(), 2);
        let records = lines("1 2\n3 4\n5 6\n", 4..u64::MAX);
        assert_eq!(records.iter().map(|r| r.line).collect::<Vec<_>>(), [3]);
    }

    fn last_lines(text: &str, from: u64) -> Vec<LineRecord> {
        let all = lines(text, 0..u64::MAX);
        let end_value = all.last().map_or(0, |r| r.end());
        let breaks =
            text.matches('\n').count() + text.matches('\r').count() - text.matches("\r\n").count();
        let mut out = Vec::new();
        record_last_lines(text.as_bytes(), 1 + breaks, end_value, from, &mut out);
        out
    }

    #[test]
    fn backwards_records_are_the_forward_ones() {
        for text in [
            "1 2 3\n4 5 6\n7 8 9\n",
            "\n1 2 3\r\n  4 5\r6\n\n7",
            "1\r\r2 3\r\n\r\n 4 5 6 \n\t7\n",
            "",
            "\n\n",
        ] {
            let total = lines(text, 0..u64::MAX)
                .iter()
                .map(|r| r.values)
                .sum::<usize>();
            for from in 0..=total as u64 {
                assert_eq!(
                    last_lines(text, from),
                    lines(text, from..u64::MAX),
                    "{text:?} from {from}"
                );
            }
        }
    }

    fn classify(text: &str, channels: usize, declared_rows: u64) -> Tail {
        let declared = declared_rows * channels as u64;
        let first_row = lines(text, 0..channels as u64);
        let tail = last_lines(text, declared);
        let total = lines(text, 0..u64::MAX).iter().map(|r| r.values).sum();
        classify_tail(&first_row, &tail, channels, declared, total)
    }

    #[test]
    fn extra_lines_shaped_like_rows_are_rows() {
        assert_eq!(classify("1 2 3\n4 5 6\n7 8 9\n", 3, 2), Tail::Rows);
        // Wrapped rows: 2 + 1 values per row.
        assert_eq!(classify("1 2\n3\n4 5\n6\n7 8\n9\n", 3, 1), Tail::Rows);
        // A last row cut short stays an incomplete row.
        assert_eq!(classify("1 2 3\n4 5 6\n7\n", 3, 1), Tail::Rows);
        // All values on one line: no line shape to go by.
        assert_eq!(classify("1 2 3 4 5 6 7 8 9\n", 3, 1), Tail::Rows);
    }

    #[test]
    fn extra_lines_of_another_shape_are_trailing_data() {
        assert_eq!(
            classify("1 2 3\n4 5 6\n8 1 9 39\n7 9 39\n", 3, 2),
            Tail::Trailing {
                keep: 6,
                line: 3,
                column: 1,
                lines: 2,
                values: 7
            }
        );
        // One more row first, then the lists.
        assert_eq!(
            classify("1 2 3\n4 5 6\n7 8 9\n1 2\n3 4\n", 3, 1),
            Tail::Trailing {
                keep: 9,
                line: 4,
                column: 1,
                lines: 2,
                values: 4
            }
        );
    }
}
