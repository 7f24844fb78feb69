//! The one-value-at-a-time scan of motion text: each token read by the common-spelling
//! reader (scalar, or SSE when the CPU has it) and any other spelling by `scan_f32`. The
//! AVX-512 scan hands its tail and its unusual tokens here, so this module sits below it.

use crate::cursor::column;
use crate::error::{Found, ParseError, ParseErrorKind};
use crate::number::{Scanned, scan_common_f32, scan_f32};
use crate::scan_position::{ChunkStart, FirstNonFinite, Resume, line_breaks};
use crate::value_buffer::ValueSink;
use crate::whitespace::{BLOCK, token_starts, whitespace_mask};

/// `scan_values_with` compiled for SSSE3 and SSE4.1, reading the common spelling in vector
/// registers (`number_sse`) and falling back to the scalar reader near the end.
///
/// # Safety
/// The CPU must have SSSE3 and SSE4.1.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "ssse3,sse4.1")]
pub(crate) unsafe fn scan_values_sse(
    bytes: &[u8],
    from: Resume,
    start: ChunkStart,
    out: &mut impl ValueSink,
    non_finite: &mut Option<FirstNonFinite>,
) -> Result<(), ParseError> {
    scan_values_with(bytes, from, start, out, non_finite, |bytes, at| {
        crate::number_sse::scan_common_f32(bytes, at).or_else(|| scan_common_f32(bytes, at))
    })
}

/// The scan of `bytes[from.at..]`, with `common` the reader of the common spelling
/// (`scan_common_f32` or a vector one); every other spelling goes to `read_other_spelling`.
#[inline(always)]
pub(crate) fn scan_values_with(
    bytes: &[u8],
    from: Resume,
    start: ChunkStart,
    out: &mut impl ValueSink,
    non_finite: &mut Option<FirstNonFinite>,
    common: impl Fn(&[u8], usize) -> Option<(f32, usize)>,
) -> Result<(), ParseError> {
    let mut whitespace_before = from.whitespace_before;
    for block in (from.at..bytes.len()).step_by(BLOCK) {
        let whitespace = whitespace_mask(bytes, block);
        let mut starts = token_starts(whitespace, whitespace_before);
        whitespace_before = whitespace >> (BLOCK - 1);
        while starts != 0 {
            let at = block + starts.trailing_zeros() as usize;
            starts &= starts - 1;
            if let Some((value, _)) = common(bytes, at) {
                out.push(value);
                continue;
            }
            out.push(read_other_spelling(bytes, start, at, non_finite)?);
        }
    }
    Ok(())
}

/// The value of the token at `at` in any spelling (`scan_f32`; a token is a whole run of
/// non-whitespace either way), or a NaN if it is not a finite f32, noting the first.
#[inline(always)]
pub(crate) fn read_other_spelling(
    bytes: &[u8],
    start: ChunkStart,
    at: usize,
    non_finite: &mut Option<FirstNonFinite>,
) -> Result<f32, ParseError> {
    let (scanned, end) = scan_f32(bytes, at);
    match scanned {
        Scanned::Value(value) => Ok(value),
        Scanned::NotANumber => Err(value_error(bytes, start, at, end)),
        Scanned::OutOfRange => {
            if non_finite.is_none() {
                *non_finite = Some(first_non_finite(bytes, start, at, end));
            }
            Ok(f32::NAN)
        }
    }
}

/// The line of byte `at` of a chunk and the index where that line starts (the chunk's own
/// `line_start` while `at` is still on the chunk's first line).
fn line_of(bytes: &[u8], start: ChunkStart, at: usize) -> (usize, usize) {
    let before = &bytes[..at];
    let line_start = before
        .iter()
        .rposition(|&byte| byte == b'\n' || byte == b'\r')
        .map_or(start.line_start, |index| index + 1);
    (start.line + line_breaks(before), line_start)
}

#[cold]
fn value_error(bytes: &[u8], chunk: ChunkStart, start: usize, end: usize) -> ParseError {
    let (line, line_start) = line_of(bytes, chunk, start);
    ParseError {
        line,
        // A chunk that starts mid-line (rare) reports columns from the chunk start.
        column: column(bytes, line_start.min(start), start),
        kind: ParseErrorKind::Unexpected {
            expected: "a number",
            found: Found::token(&bytes[start..end]),
        },
    }
}

#[cold]
fn first_non_finite(bytes: &[u8], chunk: ChunkStart, start: usize, end: usize) -> FirstNonFinite {
    let (line, line_start) = line_of(bytes, chunk, start);
    let token = match Found::token(&bytes[start..end]) {
        Found::Token(text) => text,
        Found::EndOfLine | Found::EndOfFile => String::new(),
    };
    FirstNonFinite {
        line,
        column: column(bytes, line_start.min(start), start),
        token,
    }
}
