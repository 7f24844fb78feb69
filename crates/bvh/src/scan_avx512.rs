//! The motion scan eight numbers at a time, on x86_64 CPUs with AVX-512 (F, BW, VBMI, VBMI2,
//! VPOPCNTDQ) and BMI2: Intel since Ice Lake, AMD since Zen 4. Other CPUs take `motion`'s
//! scan, which reads one number at a time; both give the same values, bit for bit.
//!
//! How it works: a window of 128 bytes gives, as 64-bit masks, where the whitespace, the
//! digits, the points and the signs are. Up to eight tokens starting in its first 64 bytes
//! are read together, one to a 64-bit lane:
//! - each lane shifts the masks to its token's start, which gives the token's length, sign,
//!   point and whether it has the common spelling (`number::scan_common_f32`'s: an optional
//!   `-`, 1 to 7 digits, then a point and digits or nothing), here with up to 8 digits after
//!   the point where the one-at-a-time readers take 7: the fraction's field has room for 8,
//!   and exporters that write six significant digits write `-0.00125237`;
//! - one byte permute per four tokens lays each one's digits out as two fields of eight, the
//!   integer's right-aligned and the fraction's left-aligned, and multiply-adds combine them
//!   into the integer over 10^8 that the scalar reader makes; from there the steps are
//!   `number::eighths_to_f32`'s, in eight f64 lanes.
//!
//! A token of any other spelling, or whose f32 the f64 leaves in doubt, goes to
//! `read_other_spelling` in its turn, so values stay in file order. The last 128 bytes go to
//! the one-at-a-time scan. Lines are counted from the same window as it goes, since a
//! second pass over a large file would read it from memory again.

use std::arch::x86_64::{
    __m512i, _bzhi_u64, _mm256_castps_si256, _mm256_or_si256, _mm256_slli_epi32, _mm512_add_epi8,
    _mm512_add_epi64, _mm512_and_si512, _mm512_andnot_si512, _mm512_castpd_si512,
    _mm512_castsi512_si128, _mm512_castsi512_si256, _mm512_cmpeq_epi8_mask, _mm512_cmple_epu8_mask,
    _mm512_cmple_epu64_mask, _mm512_cmplt_epu8_mask, _mm512_cvtepi32_pd, _mm512_cvtepi64_epi32,
    _mm512_cvtepu8_epi64, _mm512_cvtpd_ps, _mm512_extracti64x4_epi64, _mm512_fmadd_pd,
    _mm512_loadu_si512, _mm512_madd_epi16, _mm512_maddubs_epi16, _mm512_mask_sub_epi64,
    _mm512_maskz_compress_epi8, _mm512_maskz_permutex2var_epi8, _mm512_mul_pd, _mm512_or_si512,
    _mm512_packus_epi32, _mm512_permutexvar_epi8, _mm512_permutexvar_epi32, _mm512_popcnt_epi64,
    _mm512_set1_epi8, _mm512_set1_epi16, _mm512_set1_epi32, _mm512_set1_epi64, _mm512_set1_pd,
    _mm512_shrdv_epi64, _mm512_slli_epi64, _mm512_srlv_epi64, _mm512_sub_epi8, _mm512_sub_epi64,
    _mm512_test_epi64_mask, _pdep_u64,
};

use crate::error::ParseError;
use crate::motion::{ChunkStart, FirstNonFinite, Resume, line_breaks, read_other_spelling};
use crate::number::{
    COMMON_MAX_DIGITS, DROPPED_BITS, EIGHTH_DIGIT, NEAR_HALFWAY_FROM, NEAR_HALFWAY_SPAN,
};
use crate::value_buffer::ValueSink;
use crate::whitespace::space_bits;

/// Digits after the point this reader takes: its fraction field's width. With at most
/// `COMMON_MAX_DIGITS` before the point, the integer over 10^8 stays below 10^15, exact in
/// f64, which is all `eighths_to_f32`'s steps ask.
const MAX_FRACTION_DIGITS: i64 = 8;

/// Bytes loaded at once; tokens start in the first half, and a common one (at most 17 bytes)
/// ends with its whitespace inside.
const WINDOW: usize = 128;

/// How far ahead of the window the scan asks for the text.
const PREFETCH_AHEAD: usize = 1024;

/// Tokens read together.
const LANES: u32 = 8;

/// Whether this CPU runs `scan_values` (checked once, then cached by std).
pub(crate) fn available() -> bool {
    is_x86_feature_detected!("avx512f")
        && is_x86_feature_detected!("avx512bw")
        && is_x86_feature_detected!("avx512vbmi")
        && is_x86_feature_detected!("avx512vbmi2")
        && is_x86_feature_detected!("avx512vpopcntdq")
        && is_x86_feature_detected!("bmi2")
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
        let starts = !space & ((space << 1) | resume.whitespace_before);
        let count = starts.count_ones();
        // Past the eighth token's start, or past the window's first half.
        let (advance, whitespace_before) = if count > LANES {
            let ninth = _pdep_u64(1 << LANES, starts).trailing_zeros() as usize;
            (ninth, 1)
        } else {
            (64, space >> 63)
        };
        if count > 0 {
            read_tokens(
                bytes,
                &window,
                starts,
                count.min(LANES),
                start,
                out,
                non_finite,
            )?;
        }
        breaks += window.line_breaks_before(advance);
        resume = Resume {
            at: resume.at + advance,
            whitespace_before,
        };
    }
    // SAFETY: AVX-512 implies SSSE3 and SSE4.1.
    unsafe { crate::motion::scan_values_sse(bytes, resume, start, out, non_finite)? };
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
        count += (!space & ((space << 1) | from.whitespace_before)).count_ones() as usize;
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
/// vectors per mask: kept as pairs of integers, the compiler packed them into vectors of its
/// own through the stack, and the loads that straddled its stores stalled the scan.
struct Window {
    at: usize,
    /// Whitespace in the first half, where tokens start.
    space: u64,
    /// Each mask broadcast: its first half, then its second.
    wide_space: [__m512i; 2],
    /// Bytes that are neither whitespace nor digits.
    wide_other: [__m512i; 2],
    wide_point: [__m512i; 2],
    /// In the first half only, where tokens start.
    wide_minus: __m512i,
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
        let (low, high) = unsafe {
            let text = bytes.as_ptr().add(at);
            (
                _mm512_loadu_si512(text.cast()),
                _mm512_loadu_si512(text.add(64).cast()),
            )
        };
        let zero = _mm512_set1_epi8(b'0' as i8);
        let digit_values = [_mm512_sub_epi8(low, zero), _mm512_sub_epi8(high, zero)];
        let is =
            |half: __m512i, byte: u8| _mm512_cmpeq_epi8_mask(half, _mm512_set1_epi8(byte as i8));
        let digit = |values: __m512i| _mm512_cmple_epu8_mask(values, _mm512_set1_epi8(9));
        let wide = |bits: u64| _mm512_set1_epi64(bits as i64);
        let (space_low, space_high) = (space_bits(low), space_bits(high));
        let other_low = !(space_low | digit(digit_values[0]));
        let other_high = !(space_high | digit(digit_values[1]));
        Window {
            at,
            space: space_low,
            wide_space: [wide(space_low), wide(space_high)],
            wide_other: [wide(other_low), wide(other_high)],
            wide_point: [wide(is(low, b'.')), wide(is(high, b'.'))],
            wide_minus: wide(is(low, b'-')),
            feeds: is(low, b'\n'),
            returns: is(low, b'\r'),
            feed_after: bytes[at + 64] == b'\n',
            digit_values,
        }
    }

    /// Line breaks among the first `count` (1..=64) bytes, by `motion::line_breaks`'s rule:
    /// each LF, and each CR not followed by an LF.
    #[inline]
    #[target_feature(enable = "bmi2,popcnt")]
    fn line_breaks_before(&self, count: usize) -> usize {
        let feeds_next = (self.feeds >> 1) | (u64::from(self.feed_after) << 63);
        let breaks = self.feeds | (self.returns & !feeds_next);
        _bzhi_u64(breaks, count as u32).count_ones() as usize
    }
}

/// Reads the first `take` (1..=8) tokens that start at `starts`'s bits in `window`.
#[inline]
#[target_feature(
    enable = "avx512f,avx512bw,avx512vbmi,avx512vbmi2,avx512vpopcntdq,bmi1,bmi2,popcnt"
)]
fn read_tokens(
    bytes: &[u8],
    window: &Window,
    starts: u64,
    take: u32,
    start: ChunkStart,
    out: &mut impl ValueSink,
    non_finite: &mut Option<FirstNonFinite>,
) -> Result<(), ParseError> {
    let one = _mm512_set1_epi64(1);
    // Each token's start in the window, in the low byte of its lane.
    let positions = _mm512_maskz_compress_epi8(starts, load(&BYTE_INDEX));
    let token_start = _mm512_cvtepu8_epi64(_mm512_castsi512_si128(positions));
    // A mask's bits from each token's start on.
    let from_start = |[low, high]: [__m512i; 2]| _mm512_shrdv_epi64(low, high, token_start);
    let space = from_start(window.wide_space);
    // The bits before the token's end; as many as its bytes.
    let body = _mm512_andnot_si512(space, _mm512_sub_epi64(space, one));
    let length = _mm512_popcnt_epi64(body);
    let negative = _mm512_and_si512(_mm512_srlv_epi64(window.wide_minus, token_start), one);
    // The token's bytes that are not digits, but for a leading minus.
    let others = _mm512_andnot_si512(
        negative,
        _mm512_and_si512(from_start(window.wide_other), body),
    );
    let not_points = _mm512_andnot_si512(from_start(window.wide_point), others);
    // The common spelling has at most one such byte, and it a point.
    let spelled_otherwise = _mm512_test_epi64_mask(not_points, not_points)
        | _mm512_test_epi64_mask(others, _mm512_sub_epi64(others, one));
    let has_point = _mm512_test_epi64_mask(others, others);
    // The point's index in the token, or its length without one.
    let point_or_end = _mm512_or_si512(others, _mm512_add_epi64(body, one));
    let point_at = _mm512_popcnt_epi64(_mm512_andnot_si512(
        point_or_end,
        _mm512_sub_epi64(point_or_end, one),
    ));
    let integer = _mm512_sub_epi64(point_at, negative);
    let after_point = _mm512_sub_epi64(length, point_at);
    let fraction = _mm512_mask_sub_epi64(after_point, has_point, after_point, one);
    let most = _mm512_set1_epi64(COMMON_MAX_DIGITS as i64);
    let common = !spelled_otherwise
        & _mm512_cmple_epu64_mask(_mm512_sub_epi64(integer, one), _mm512_sub_epi64(most, one))
        & _mm512_cmple_epu64_mask(fraction, _mm512_set1_epi64(MAX_FRACTION_DIGITS));

    // What lays out each token's digits, a byte each: where in the window its point is, the
    // first of the 16 field bytes that has a digit, and how many do.
    let eight = _mm512_set1_epi64(8);
    let layout = _mm512_or_si512(
        _mm512_add_epi64(token_start, point_at),
        _mm512_or_si512(
            _mm512_slli_epi64::<8>(_mm512_sub_epi64(eight, integer)),
            _mm512_slli_epi64::<16>(_mm512_add_epi64(integer, fraction)),
        ),
    );
    let [first_four, last_four] = [0, 1].map(|quarter| {
        let fields = laid_out_digits(window, layout, quarter);
        let pairs = _mm512_maddubs_epi16(fields, _mm512_set1_epi16(0x010A));
        _mm512_madd_epi16(pairs, _mm512_set1_epi32(0x0001_0064))
    });
    // Per 128-bit lane k: tokens k and 4 + k, each its integer field then its fraction field.
    let fields = _mm512_madd_epi16(
        _mm512_packus_epi32(first_four, last_four),
        _mm512_set1_epi32(0x0001_2710),
    );
    let in_token_order = _mm512_permutexvar_epi32(load(&TOKEN_ORDER), fields);
    let integers = _mm512_cvtepi32_pd(_mm512_castsi512_si256(in_token_order));
    let fractions = _mm512_cvtepi32_pd(_mm512_extracti64x4_epi64::<1>(in_token_order));
    // Exact: both fields and the sum are integers below 2^53.
    let eighths = _mm512_fmadd_pd(integers, _mm512_set1_pd(1e8), fractions);
    let magnitude = _mm512_mul_pd(eighths, _mm512_set1_pd(EIGHTH_DIGIT));
    let dropped = _mm512_and_si512(
        _mm512_castpd_si512(magnitude),
        _mm512_set1_epi64(DROPPED_BITS as i64),
    );
    let near_halfway = _mm512_cmple_epu64_mask(
        _mm512_sub_epi64(dropped, _mm512_set1_epi64(NEAR_HALFWAY_FROM as i64)),
        _mm512_set1_epi64(NEAR_HALFWAY_SPAN as i64),
    );
    let signs = _mm256_slli_epi32::<31>(_mm512_cvtepi64_epi32(negative));
    let values = _mm256_or_si256(_mm256_castps_si256(_mm512_cvtpd_ps(magnitude)), signs);

    let taken = 0xFFu8 >> (LANES - take);
    let read = common & !near_halfway & taken;
    // SAFETY: eight f32s are 32 bytes, as the vector is, and any bits are some f32.
    let values: [f32; LANES as usize] = unsafe { std::mem::transmute(values) };
    let first = out.len();
    out.push_first(&values, take as usize);
    // A token of another spelling has a placeholder now: its value, in its turn, so that
    // the first non-finite one noted is the first in the file.
    let mut others = taken & !read;
    while others != 0 {
        let lane = others.trailing_zeros();
        others &= others - 1;
        let at = window.at + _pdep_u64(1 << lane, starts).trailing_zeros() as usize;
        let value = read_other_spelling(bytes, start, at, non_finite)?;
        out.set(first + lane as usize, value);
    }
    Ok(())
}

/// Four tokens' digit fields (`quarter` 0: tokens 0 to 3, 1: 4 to 7), 16 bytes to a token:
/// bytes 0..8 the integer's digits right-aligned, 8..16 the fraction's left-aligned, zeros
/// around them. `layout` holds each token's point, first field byte and field byte count.
#[inline]
#[target_feature(enable = "avx512f,avx512bw,avx512vbmi")]
fn laid_out_digits(window: &Window, layout: __m512i, quarter: usize) -> __m512i {
    // Each of a token's 16 bytes picks byte `field` of that token's lane.
    let spread = |field: usize| _mm512_permutexvar_epi8(load(&SPREAD[quarter][field]), layout);
    let (points, first_digits, digit_counts) = (spread(0), spread(1), spread(2));
    let has_digit = _mm512_cmplt_epu8_mask(
        _mm512_sub_epi8(load(&FIELD_BYTE), first_digits),
        digit_counts,
    );
    _mm512_maskz_permutex2var_epi8(
        has_digit,
        window.digit_values[0],
        _mm512_add_epi8(points, load(&FIELD_OFFSET)),
        window.digit_values[1],
    )
}

/// For `laid_out_digits`' byte k of token t's 16, byte `8t + field` of the layout, which
/// holds token t's `field`.
const SPREAD: [[[u8; 64]; 3]; 2] = {
    let mut table = [[[0; 64]; 3]; 2];
    let mut index = 0;
    while index < 2 * 3 * 64 {
        let (quarter, field, byte) = (index / 192, index / 64 % 3, index % 64);
        table[quarter][field][byte] = (8 * (4 * quarter + byte / 16) + field) as u8;
        index += 1;
    }
    table
};

/// Each byte's index among its token's 16 field bytes.
const FIELD_BYTE: [u8; 64] = {
    let mut table = [0; 64];
    let mut byte = 0;
    while byte < 64 {
        table[byte] = (byte % 16) as u8;
        byte += 1;
    }
    table
};

/// Field byte k holds the text's byte `point + k - 8` before the point's field, and
/// `point + k - 7` (past the point) after it.
const FIELD_OFFSET: [u8; 64] = {
    let mut table = [0; 64];
    let mut byte = 0;
    while byte < 64 {
        let k = (byte % 16) as u8;
        table[byte] = if k < 8 { k.wrapping_sub(8) } else { k - 7 };
        byte += 1;
    }
    table
};

/// 0, 1, …, 63: each byte's index in a half window.
const BYTE_INDEX: [u8; 64] = {
    let mut table = [0; 64];
    let mut byte = 0;
    while byte < 64 {
        table[byte] = byte as u8;
        byte += 1;
    }
    table
};

/// Where each token's two fields are after the multiply-adds (128-bit lane k holds tokens
/// k and 4 + k): the integers in token order, then the fractions.
const TOKEN_ORDER: [u32; 16] = [0, 4, 8, 12, 2, 6, 10, 14, 1, 5, 9, 13, 3, 7, 11, 15];

/// 64 bytes as a vector.
#[inline(always)]
fn load<T: Copy, const N: usize>(items: &[T; N]) -> __m512i {
    const { assert!(size_of::<[T; N]>() == 64) };
    // SAFETY: the array is 64 bytes (asserted above) of plain integers; an unaligned read.
    unsafe { std::ptr::read_unaligned(items.as_ptr().cast()) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What a scan gives: the line it ends on or its error, the values' bits, the first
    /// non-finite value.
    type Scan = (Result<usize, String>, Vec<u32>, Option<FirstNonFinite>);

    fn scan(bytes: &[u8], eight_at_a_time: bool) -> Scan {
        let start = ChunkStart {
            line: 7,
            line_start: 0,
        };
        let mut out = Vec::new();
        let mut non_finite = None;
        // SAFETY: the tests check `available()` first, and AVX-512 implies SSE4.1.
        let result = unsafe {
            if eight_at_a_time {
                scan_values(bytes, start, &mut out, &mut non_finite)
            } else {
                let from = Resume {
                    at: 0,
                    whitespace_before: 1,
                };
                crate::motion::scan_values_sse(bytes, from, start, &mut out, &mut non_finite)
                    .map(|()| start.line + line_breaks(bytes))
            }
        };
        // After an error the values are dropped, and each scan stops where it found it.
        let bits = match result {
            Ok(_) => out.iter().map(|value| value.to_bits()).collect(),
            Err(_) => Vec::new(),
        };
        (result.map_err(|error| error.to_string()), bits, non_finite)
    }

    fn assert_agree(bytes: &[u8], what: &str) {
        let (wide, narrow) = (scan(bytes, true), scan(bytes, false));
        let first_difference = wide.1.iter().zip(&narrow.1).position(|(a, b)| a != b);
        if let Some(index) = first_difference {
            panic!(
                "{what}: value {index} is {} here and {} one at a time",
                f32::from_bits(wide.1[index]),
                f32::from_bits(narrow.1[index])
            );
        }
        assert_eq!(wide, narrow, "{what}");
        // The parallel scan sizes each half by these counts: a value per token.
        if wide.0.is_ok() {
            // SAFETY: the tests check `available()` first.
            assert_eq!(unsafe { token_count(bytes) }, wide.1.len(), "{what}");
            let from = Resume {
                at: 0,
                whitespace_before: 1,
            };
            let counted = crate::whitespace::token_count(bytes, from);
            assert_eq!(counted, wide.1.len(), "{what}");
        }
    }

    #[test]
    fn agrees_with_the_one_at_a_time_scan_on_real_files() {
        if !available() {
            return;
        }
        let shared = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared");
        let mut files = 0;
        for folder in ["corpus", "wild", "malformed", "wild/malformed"] {
            let Ok(entries) = std::fs::read_dir(shared.join(folder)) else {
                continue;
            };
            for path in entries.flatten().map(|entry| entry.path()) {
                if path.extension().is_none_or(|extension| extension != "bvh") {
                    continue;
                }
                let bytes = std::fs::read(&path).unwrap();
                // From the first row on, as the parser feeds it.
                let time = bytes.windows(10).position(|w| w == b"Frame Time");
                let rows = time.and_then(|time| {
                    let end = bytes[time..].iter().position(|&byte| byte == b'\n')?;
                    Some(time + end + 1)
                });
                assert_agree(&bytes[rows.unwrap_or(0)..], &path.display().to_string());
                files += 1;
            }
        }
        println!("{files} files");
    }

    #[test]
    fn reads_every_common_spelling_as_std_does() {
        if !available() {
            return;
        }
        // 200,000 random values of 1 to 7 digits and a point and 0 to 8 more, the sign at
        // random, each as `str::parse::<f32>` reads it.
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut next = |below: u64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state % below
        };
        let mut text = String::new();
        for _ in 0..200_000 {
            if next(2) == 0 {
                text.push('-');
            }
            for _ in 0..=next(7) {
                text.push(char::from(b'0' + next(10) as u8));
            }
            let fraction = next(10);
            if fraction < 9 {
                text.push('.');
                (0..fraction).for_each(|_| text.push(char::from(b'0' + next(10) as u8)));
            }
            text.push(if next(8) == 0 { '\n' } else { ' ' });
        }
        let (result, bits, _) = scan(text.as_bytes(), true);
        assert!(result.is_ok());
        for (token, got) in text.split_ascii_whitespace().zip(&bits) {
            let expected: f32 = token.parse().unwrap();
            assert_eq!(*got, expected.to_bits(), "{token}");
        }
        assert_eq!(bits.len(), 200_000);
    }

    /// Every spelling the two readers tell apart, at every offset in a window, in rows
    /// broken by each kind of line break.
    #[test]
    fn agrees_on_every_spelling_at_every_offset() {
        if !available() {
            return;
        }
        let spellings = [
            "-0.00125237",
            "1234567.12345678",
            "-1234567.12345678",
            "0.123456789",
            "131072.00781250",
            "0",
            "-0",
            "7",
            "-7.",
            "1.5",
            "-12.345678",
            "1234567.1234567",
            "-1234567.1234567",
            "12345678",
            "0.12345678",
            "131072.0078125",
            "-0.000",
            "1e5",
            "-2.5E-3",
            "+1",
            ".5",
            "-.5",
            "5.",
            "1.2.3",
            "1-2",
            "--1",
            "nan",
            "-inf",
            "1e39",
            "00000001.5",
            "0.0000001",
            "16777217",
            "1.00000000000000000001",
            "3.4028236e38",
        ];
        let breaks = [" ", "\t", "\n", "\r\n", "\r", "  \x0b\x0c "];
        for pad in 0..70 {
            let mut text = " ".repeat(pad);
            for (index, spelling) in spellings.iter().cycle().take(200).enumerate() {
                text.push_str(spelling);
                text.push_str(breaks[(index * 7 + pad) % breaks.len()]);
            }
            assert_agree(text.as_bytes(), &format!("pad {pad}"));
            // And with a token the scan cannot read, wherever it falls.
            for bad in [13, 150, 400, text.len() - 3] {
                let mut broken = text.clone().into_bytes();
                broken[bad] = b'#';
                assert_agree(&broken, &format!("pad {pad}, # at {bad}"));
            }
        }
        // A token longer than a window, and a file that is one.
        let long = format!("1.5 {} 2.5\n", "9".repeat(300));
        assert_agree(long.as_bytes(), "a 300-digit token");
        assert_agree("8".repeat(500).as_bytes(), "one token");
    }
}
