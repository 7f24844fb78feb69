//! The motion scan eight numbers at a time, on x86_64 CPUs with AVX-512 (F, BW, VBMI, VBMI2,
//! VPOPCNTDQ) and BMI2: Intel since Ice Lake, AMD since Zen 4. Other CPUs take `motion`'s
//! scan, which reads one number at a time; both give the same values, bit for bit.
//!
//! How it works: a window of 128 bytes gives, as 64-bit masks, where the whitespace, the
//! digits, the points, the signs and the exponents' `e`s are. Up to eight tokens starting in
//! its first 64 bytes are read together, one to a 64-bit lane (`tokens`). The next window
//! starts at the ninth token, or past the first half.
//!
//! A token of another spelling, or whose f32 the f64 leaves in doubt, goes to
//! `read_other_spelling` in its turn, so values stay in file order. The last 128 bytes go to
//! the one-at-a-time scan. Lines are counted from the same window as it goes, since a
//! second pass over a large file would read it from memory again.

mod tokens;

use std::arch::x86_64::{
    __m512i, _bzhi_u64, _mm512_cmpeq_epi8_mask, _mm512_cmple_epu8_mask, _mm512_loadu_si512,
    _mm512_or_si512, _mm512_set1_epi8, _mm512_set1_epi64, _mm512_sub_epi8, _pdep_u64,
};

use crate::error::ParseError;
use crate::scan_position::{ChunkStart, FirstNonFinite, Resume, line_breaks};
use crate::value_buffer::ValueSink;
use crate::whitespace::{space_bits, token_starts};

/// Bytes loaded at once; tokens start in the first half, and one the vector reader takes (at
/// most 22 bytes) ends with its whitespace inside.
const WINDOW: usize = 128;

/// How far ahead of the window the scan asks for the text.
const PREFETCH_AHEAD: usize = 1024;

/// Tokens read together.
const LANES: u32 = 8;

/// Whether this CPU runs `scan_values` (checked once, then cached by std): every feature its
/// functions enable, since a virtual machine may hide any one of them.
pub(crate) fn available() -> bool {
    is_x86_feature_detected!("avx512f")
        && is_x86_feature_detected!("avx512bw")
        && is_x86_feature_detected!("avx512vbmi")
        && is_x86_feature_detected!("avx512vbmi2")
        && is_x86_feature_detected!("avx512vpopcntdq")
        && is_x86_feature_detected!("bmi1")
        && is_x86_feature_detected!("bmi2")
        && is_x86_feature_detected!("popcnt")
}

/// `motion::scan_values` on a CPU that has what `available` checks.
///
/// # Safety
/// `available()` must be true.
#[target_feature(
    enable = "avx512f,avx512bw,avx512vbmi,avx512vbmi2,avx512vpopcntdq,bmi1,bmi2,popcnt"
)]
pub(crate) unsafe fn scan_values(
    bytes: &[u8],
    start: ChunkStart,
    out: &mut impl ValueSink,
    non_finite: &mut Option<FirstNonFinite>,
) -> Result<usize, ParseError> {
    let mut resume = Resume {
        at: 0,
        whitespace_before: 1,
    };
    let mut breaks = 0;
    while resume.at + WINDOW <= bytes.len() {
        // SAFETY: the loop's bound keeps the window inside `bytes`.
        let window = unsafe { Window::load(bytes, resume.at) };
        // The next window's address waits on this one's tokens, so the loads are not the
        // stream a prefetcher follows unasked: ask, a little ahead. A prefetch never faults.
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
            bytes
                .as_ptr()
                .wrapping_add(resume.at + PREFETCH_AHEAD)
                .cast(),
        );
        let space = window.space;
        let starts = token_starts(space, resume.whitespace_before);
        let count = starts.count_ones();
        // Past the eighth token's start, or past the window's first half.
        let (advance, whitespace_before) = if count > LANES {
            let ninth = _pdep_u64(1 << LANES, starts).trailing_zeros() as usize;
            (ninth, 1)
        } else {
            (64, space >> 63)
        };
        if count > 0 {
            let take = count.min(LANES);
            // Most files have no exponents: their windows take the reader without them.
            if window.exponent[0] | window.exponent[1] == 0 {
                tokens::read_tokens::<false>(bytes, &window, starts, take, start, out, non_finite)?;
            } else {
                tokens::read_tokens::<true>(bytes, &window, starts, take, start, out, non_finite)?;
            }
        }
        breaks += window.line_breaks_before(advance);
        resume = Resume {
            at: resume.at + advance,
            whitespace_before,
        };
    }
    // SAFETY: AVX-512 implies SSSE3 and SSE4.1.
    unsafe { crate::scan_scalar::scan_values_sse(bytes, resume, start, out, non_finite)? };
    Ok(start.line + breaks + line_breaks(&bytes[resume.at..]))
}

/// `motion::token_count` on a CPU with AVX-512F and BW: 64 bytes to a mask.
///
/// # Safety
/// The CPU must have AVX-512F and BW.
#[target_feature(enable = "avx512f,avx512bw,popcnt")]
pub(crate) unsafe fn token_count(bytes: &[u8]) -> usize {
    let mut from = Resume {
        at: 0,
        whitespace_before: 1,
    };
    let mut count = 0;
    while from.at + 64 <= bytes.len() {
        // SAFETY: the loop's bound keeps the 64 bytes inside `bytes`.
        let half = unsafe { _mm512_loadu_si512(bytes.as_ptr().add(from.at).cast()) };
        let space = space_bits(half);
        count += token_starts(space, from.whitespace_before).count_ones() as usize;
        from = Resume {
            at: from.at + 64,
            whitespace_before: space >> 63,
        };
    }
    count + crate::whitespace::token_count(bytes, from)
}

/// The masks of one window, bit k for byte `at + k`, and its digits' values.
///
/// The masks that each token's lane shifts are kept broadcast to every lane, as one pair of
/// vectors per mask (its first half, then its second): kept as pairs of integers, the
/// compiler packed them into vectors of its own through the stack, and the loads that
/// straddled its stores stalled the scan.
struct Window {
    at: usize,
    /// Whitespace in the first half, where tokens start.
    space: u64,
    wide_space: [__m512i; 2],
    /// Bytes that are neither whitespace nor digits.
    wide_other: [__m512i; 2],
    wide_point: [__m512i; 2],
    wide_minus: [__m512i; 2],
    /// `e` and `E`, and `+`, as bits: broadcast only for a window that has an `e`.
    exponent: [u64; 2],
    plus: [u64; 2],
    feeds: u64,
    returns: u64,
    /// Whether the byte after the first half is an LF, which makes a CR before it half of a
    /// CRLF.
    feed_after: bool,
    /// Each byte less `'0'`: the digits' values.
    digit_values: [__m512i; 2],
}

impl Window {
    /// # Safety
    /// `bytes[at..at + WINDOW]` must exist, and the CPU have AVX-512F and BW.
    #[inline]
    #[target_feature(enable = "avx512f,avx512bw")]
    unsafe fn load(bytes: &[u8], at: usize) -> Window {
        // SAFETY: the caller checked that the window's 128 bytes exist.
        let halves = unsafe {
            let text = bytes.as_ptr().add(at);
            [
                _mm512_loadu_si512(text.cast()),
                _mm512_loadu_si512(text.add(64).cast()),
            ]
        };
        let zero = _mm512_set1_epi8(b'0' as i8);
        let digit_values = halves.map(|half| _mm512_sub_epi8(half, zero));
        let is =
            |half: __m512i, byte: u8| _mm512_cmpeq_epi8_mask(half, _mm512_set1_epi8(byte as i8));
        let space = halves.map(|half| space_bits(half));
        let other = [0, 1].map(|half| {
            let digit = _mm512_cmple_epu8_mask(digit_values[half], _mm512_set1_epi8(9));
            !(space[half] | digit)
        });
        let wide = |bits: [u64; 2]| bits.map(|bits| _mm512_set1_epi64(bits as i64));
        let lower_case = _mm512_set1_epi8(0x20);
        Window {
            at,
            space: space[0],
            wide_space: wide(space),
            wide_other: wide(other),
            wide_point: wide(halves.map(|half| is(half, b'.'))),
            wide_minus: wide(halves.map(|half| is(half, b'-'))),
            exponent: halves.map(|half| is(_mm512_or_si512(half, lower_case), b'e')),
            plus: halves.map(|half| is(half, b'+')),
            feeds: is(halves[0], b'\n'),
            returns: is(halves[0], b'\r'),
            feed_after: bytes[at + 64] == b'\n',
            digit_values,
        }
    }

    /// Line breaks among the first `count` (1..=64) bytes, by `scan_position::line_breaks`'s rule:
    /// each LF, and each CR not followed by an LF.
    #[inline]
    #[target_feature(enable = "bmi2,popcnt")]
    fn line_breaks_before(&self, count: usize) -> usize {
        let feeds_next = (self.feeds >> 1) | (u64::from(self.feed_after) << 63);
        let breaks = self.feeds | (self.returns & !feeds_next);
        _bzhi_u64(breaks, count as u32).count_ones() as usize
    }
}

/// 64 bytes as a vector.
#[inline(always)]
fn load<T: Copy, const N: usize>(items: &[T; N]) -> __m512i {
    const { assert!(size_of::<[T; N]>() == 64) };
    // SAFETY: the array is 64 bytes (asserted above) of plain integers; an unaligned read.
    unsafe { std::ptr::read_unaligned(items.as_ptr().cast()) }
}

#[cfg(test)]
mod tests;
