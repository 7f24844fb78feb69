//! Eight tokens of a window read at once, one to a 64-bit lane.
//!
//! How it works:
//! - each lane shifts the window's masks to its token's start, which gives the token's
//!   length, sign, point and exponent, and whether it has the spelling this reader takes: an
//!   optional `-`, 1 to 7 digits, then a point and up to 8 digits or nothing, then an `e` or
//!   `E`, a sign or none and 1 to 3 digits, or nothing (`-12.345678`, `90`, `9.27476e-16`);
//! - one byte permute per four tokens lays each one's digits out as two fields of eight, the
//!   integer's and the fraction's, both right-aligned, and multiply-adds combine each field
//!   into one number; one more permute does the same for the exponents' digits;
//! - from there the steps are `number::scan_f32`'s fast path (`through_f64`) in eight f64
//!   lanes: the digits as one integer, times the f64 power of ten, rounded to f32 unless
//!   that is in doubt. The same f64 and the same checks, so the same f32.

use std::arch::x86_64::{
    __m512d, __m512i, _mm256_castps_si256, _mm256_or_si256, _mm256_slli_epi32, _mm512_add_epi8,
    _mm512_add_epi64, _mm512_and_si512, _mm512_andnot_si512, _mm512_castpd_si512,
    _mm512_castsi512_si128, _mm512_castsi512_si256, _mm512_cmpeq_epi64_mask,
    _mm512_cmpge_epu8_mask, _mm512_cmple_epu64_mask, _mm512_cmplt_epu64_mask, _mm512_cvtepi32_pd,
    _mm512_cvtepi64_epi32, _mm512_cvtepu8_epi64, _mm512_cvtpd_ps, _mm512_extracti64x4_epi64,
    _mm512_fmadd_pd, _mm512_madd_epi16, _mm512_maddubs_epi16, _mm512_mask_blend_pd,
    _mm512_mask_sub_epi64, _mm512_maskz_compress_epi8, _mm512_maskz_mov_epi64,
    _mm512_maskz_permutex2var_epi8, _mm512_mul_pd, _mm512_or_si512, _mm512_packus_epi32,
    _mm512_permutex2var_pd, _mm512_permutexvar_epi8, _mm512_permutexvar_epi32, _mm512_popcnt_epi64,
    _mm512_set1_epi8, _mm512_set1_epi16, _mm512_set1_epi32, _mm512_set1_epi64,
    _mm512_setzero_si512, _mm512_shrdv_epi64, _mm512_shuffle_epi8, _mm512_slli_epi64,
    _mm512_srli_epi64, _mm512_sub_epi8, _mm512_sub_epi64, _mm512_test_epi64_mask, _pdep_u64,
};

use super::{LANES, Window, load};
use crate::error::ParseError;
use crate::number::{
    COMMON_MAX_DIGITS, DROPPED_BITS, F32_NORMAL_LOWEST, F32_NORMAL_SPAN, NEAR_HALFWAY_FROM,
    NEAR_HALFWAY_SPAN, NEG_POW10_F64, POW10_F64,
};
use crate::scan_position::{ChunkStart, FirstNonFinite};
use crate::scan_scalar::read_other_spelling;
use crate::value_buffer::ValueSink;

/// Digits after the point this reader takes: its fraction field's width. With at most
/// `COMMON_MAX_DIGITS` before the point the digits make an integer below 10^15, exact in
/// f64, as `through_f64` asks.
const MAX_FRACTION_DIGITS: i64 = 8;

/// Digits of an exponent this reader takes (`e-015` has three).
const MAX_EXPONENT_DIGITS: i64 = 3;

/// The powers of ten this reader scales by: 10^-22 to 10^9, the f64s `through_f64` uses.
/// Tiny values (`e-16` with five digits after the point is 10^-21) need the low end.
const LOWEST_POWER: i64 = -22;
const POWERS: [f64; 32] = {
    let mut table = [0.0; 32];
    let mut index = 0;
    while index < 32 {
        let power = index as i64 + LOWEST_POWER;
        table[index] = if power < 0 {
            NEG_POW10_F64[(-power) as usize]
        } else {
            POW10_F64[power as usize]
        };
        index += 1;
    }
    table
};

/// Reads the first `take` (1..=8) tokens that start at `starts`'s bits in `window`;
/// without `EXPONENTS`, tokens with exponents are left to `read_other_spelling` (the window
/// has none), and the compiler leaves out the steps that read them.
#[inline]
#[target_feature(
    enable = "avx512f,avx512bw,avx512vbmi,avx512vbmi2,avx512vpopcntdq,bmi1,bmi2,popcnt"
)]
pub(super) fn read_tokens<const EXPONENTS: bool>(
    bytes: &[u8],
    window: &Window,
    starts: u64,
    take: u32,
    start: ChunkStart,
    out: &mut impl ValueSink,
    non_finite: &mut Option<FirstNonFinite>,
) -> Result<(), ParseError> {
    let one = _mm512_set1_epi64(1);
    let below = |bit: __m512i| _mm512_sub_epi64(bit, one);
    // The index of a lane's lowest set bit, or 64.
    let lowest = |bits: __m512i| _mm512_popcnt_epi64(_mm512_andnot_si512(bits, below(bits)));
    let any = |bits: __m512i| _mm512_test_epi64_mask(bits, bits);
    // Each token's start in the window, in the low byte of its lane.
    let positions = _mm512_maskz_compress_epi8(starts, load(&BYTE_INDEX));
    let token_start = _mm512_cvtepu8_epi64(_mm512_castsi512_si128(positions));
    // A mask's bits from each token's start on.
    let from_start = |[low, high]: [__m512i; 2]| _mm512_shrdv_epi64(low, high, token_start);

    // Where the token's parts end, as bits and indices: the token, its mantissa (before the
    // `e`, or all of it) and the point (or the mantissa's end).
    let space = from_start(window.wide_space);
    let body = _mm512_andnot_si512(space, below(space));
    let length = _mm512_popcnt_epi64(body);
    let zero = _mm512_setzero_si512();
    let wide = |bits: [u64; 2]| bits.map(|bits| _mm512_set1_epi64(bits as i64));
    let (exponent_marks, plus) = if EXPONENTS {
        let marks = _mm512_and_si512(from_start(wide(window.exponent)), body);
        (marks, from_start(wide(window.plus)))
    } else {
        (zero, zero)
    };
    let mantissa_end = _mm512_or_si512(exponent_marks, _mm512_add_epi64(body, one));
    let mantissa_length = lowest(mantissa_end);
    let mark = _mm512_add_epi64(_mm512_andnot_si512(mantissa_end, below(mantissa_end)), one);
    let minus = from_start(window.wide_minus);
    let negative = _mm512_and_si512(minus, one);
    let has_exponent = any(exponent_marks);
    let exponent_sign = _mm512_and_si512(
        _mm512_or_si512(minus, plus),
        _mm512_and_si512(_mm512_slli_epi64::<1>(mark), body),
    );
    let exponent_negative = any(_mm512_and_si512(exponent_sign, minus));
    // The bytes that are not digits, but for those the spelling allows: the sign, the `e`
    // and the exponent's sign. What is left must be one point, before the `e`, or nothing.
    let allowed = _mm512_or_si512(negative, _mm512_or_si512(exponent_marks, exponent_sign));
    let others = _mm512_andnot_si512(
        allowed,
        _mm512_and_si512(from_start(window.wide_other), body),
    );
    let has_point = any(others);
    let mantissa = below(mark);
    let not_a_point = _mm512_or_si512(
        _mm512_andnot_si512(from_start(window.wide_point), others),
        _mm512_andnot_si512(mantissa, others),
    );
    let spelled_otherwise = any(not_a_point)
        | _mm512_test_epi64_mask(others, below(others))
        | _mm512_test_epi64_mask(exponent_marks, below(exponent_marks));
    let point_at = lowest(_mm512_or_si512(others, mark));

    let integer = _mm512_sub_epi64(point_at, negative);
    let after_point = _mm512_sub_epi64(mantissa_length, point_at);
    let fraction = _mm512_mask_sub_epi64(after_point, has_point, after_point, one);
    let exponent_start = _mm512_add_epi64(
        _mm512_add_epi64(mantissa_length, one),
        _mm512_popcnt_epi64(exponent_sign),
    );
    let exponent_digits =
        _mm512_maskz_mov_epi64(has_exponent, _mm512_sub_epi64(length, exponent_start));
    let at_most =
        |value: __m512i, most: i64| _mm512_cmple_epu64_mask(value, _mm512_set1_epi64(most));
    let spelled = !spelled_otherwise
        & at_most(below(integer), COMMON_MAX_DIGITS as i64 - 1)
        & at_most(fraction, MAX_FRACTION_DIGITS)
        & (!has_exponent | at_most(below(exponent_digits), MAX_EXPONENT_DIGITS - 1));

    let (integers, fractions) = mantissa_fields(window, token_start, point_at, integer, fraction);
    // The power of ten the digits as one integer are scaled by: 10^-fraction, times the
    // exponent's.
    let (scale, in_table) = if EXPONENTS {
        let end = _mm512_add_epi64(token_start, length);
        let exponents = exponent_values(window, end, exponent_digits);
        let signed_exponent = _mm512_mask_sub_epi64(exponents, exponent_negative, zero, exponents);
        let power = _mm512_sub_epi64(signed_exponent, fraction);
        let index = _mm512_sub_epi64(power, _mm512_set1_epi64(LOWEST_POWER));
        let in_table = _mm512_cmplt_epu64_mask(index, _mm512_set1_epi64(POWERS.len() as i64));
        let [low, high] = [&POWERS[..16], &POWERS[16..]].map(|half| lookup(half, index));
        let upper = _mm512_test_epi64_mask(index, _mm512_set1_epi64(16));
        (_mm512_mask_blend_pd(upper, low, high), in_table)
    } else {
        (lookup(&NEG_POW10_F64[..16], fraction), u8::MAX)
    };
    let field_scale = lookup(&POW10_F64[..16], fraction);
    // Exact: the integer is below 10^15.
    let digits = _mm512_fmadd_pd(integers, field_scale, fractions);
    let magnitude = _mm512_mul_pd(digits, scale);
    let bits = _mm512_castpd_si512(magnitude);
    // Without an exponent the value is 0 or between 10^-8 and 10^7, in f32's normal range.
    let normal = if EXPONENTS {
        _mm512_cmplt_epu64_mask(
            _mm512_sub_epi64(bits, _mm512_set1_epi64(F32_NORMAL_LOWEST as i64)),
            _mm512_set1_epi64(F32_NORMAL_SPAN as i64),
        ) | _mm512_cmpeq_epi64_mask(bits, zero)
    } else {
        u8::MAX
    };
    let dropped = _mm512_and_si512(bits, _mm512_set1_epi64(DROPPED_BITS as i64));
    let near_halfway = _mm512_cmple_epu64_mask(
        _mm512_sub_epi64(dropped, _mm512_set1_epi64(NEAR_HALFWAY_FROM as i64)),
        _mm512_set1_epi64(NEAR_HALFWAY_SPAN as i64),
    );
    let signs = _mm256_slli_epi32::<31>(_mm512_cvtepi64_epi32(negative));
    let values = _mm256_or_si256(_mm256_castps_si256(_mm512_cvtpd_ps(magnitude)), signs);

    let taken = 0xFFu8 >> (LANES - take);
    let read = spelled & in_table & normal & !near_halfway & taken;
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

/// Each token's integer digits and fraction digits, each as a number, in f64 lanes.
#[inline]
#[target_feature(enable = "avx512f,avx512bw,avx512vbmi")]
fn mantissa_fields(
    window: &Window,
    token_start: __m512i,
    point_at: __m512i,
    integer: __m512i,
    fraction: __m512i,
) -> (__m512d, __m512d) {
    // What lays out each token's fields, a byte each: where its point is in the window,
    // where its fraction ends, and the first byte of each field that holds a digit.
    let point = _mm512_add_epi64(token_start, point_at);
    let sixteen = _mm512_set1_epi64(16);
    let layout = _mm512_or_si512(
        _mm512_or_si512(
            point,
            _mm512_slli_epi64::<8>(_mm512_add_epi64(point, fraction)),
        ),
        _mm512_or_si512(
            _mm512_slli_epi64::<16>(_mm512_sub_epi64(_mm512_set1_epi64(8), integer)),
            _mm512_slli_epi64::<24>(_mm512_sub_epi64(sixteen, fraction)),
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
    (
        _mm512_cvtepi32_pd(_mm512_castsi512_si256(in_token_order)),
        _mm512_cvtepi32_pd(_mm512_extracti64x4_epi64::<1>(in_token_order)),
    )
}

/// Four tokens' digit fields (`quarter` 0: tokens 0 to 3, 1: 4 to 7), 16 bytes to a token:
/// bytes 0..8 the integer's digits, 8..16 the fraction's, each right-aligned, zeros before
/// them. `layout` is `mantissa_fields`'.
#[inline]
#[target_feature(enable = "avx512f,avx512bw,avx512vbmi")]
fn laid_out_digits(window: &Window, layout: __m512i, quarter: usize) -> __m512i {
    let spread = |table: &[[u8; 64]; 2]| _mm512_permutexvar_epi8(load(&table[quarter]), layout);
    let has_digit = _mm512_cmpge_epu8_mask(load(&FIELD_BYTE), spread(&SPREAD_FIRST_DIGIT));
    _mm512_maskz_permutex2var_epi8(
        has_digit,
        window.digit_values[0],
        _mm512_add_epi8(spread(&SPREAD_FIELD_END), load(&FIELD_OFFSET)),
        window.digit_values[1],
    )
}

/// Each token's exponent (0 without one), from its last `digits` bytes before `end`.
#[inline]
#[target_feature(enable = "avx512f,avx512bw,avx512vbmi")]
fn exponent_values(window: &Window, end: __m512i, digits: __m512i) -> __m512i {
    // Eight bytes to a token, its lane: byte j holds the text's byte `end - 8 + j`, from
    // the first of its digits on.
    let layout = _mm512_or_si512(
        end,
        _mm512_slli_epi64::<8>(_mm512_sub_epi64(_mm512_set1_epi64(8), digits)),
    );
    let spread = |field: i8| {
        let from = _mm512_add_epi8(load(&LANE_FIRST_BYTE), _mm512_set1_epi8(field));
        _mm512_shuffle_epi8(layout, from)
    };
    let lane_byte = load(&LANE_BYTE);
    let has_digit = _mm512_cmpge_epu8_mask(lane_byte, spread(1));
    let digits = _mm512_maskz_permutex2var_epi8(
        has_digit,
        window.digit_values[0],
        _mm512_add_epi8(spread(0), _mm512_sub_epi8(lane_byte, _mm512_set1_epi8(8))),
        window.digit_values[1],
    );
    // Bytes 5, 6, 7 are the hundreds, tens and ones.
    let pairs = _mm512_maddubs_epi16(digits, _mm512_set1_epi64(0x010A_6400_0000_0000));
    _mm512_srli_epi64::<32>(_mm512_madd_epi16(
        pairs,
        _mm512_set1_epi64(0x0001_0001_0000_0000),
    ))
}

/// `table[index]` in each lane, for an index below 16 (other lanes get some entry).
#[inline]
#[target_feature(enable = "avx512f")]
fn lookup(table: &[f64], index: __m512i) -> __m512d {
    let eight = |from: usize| -> __m512d {
        let entries: &[f64; 8] = table[from..from + 8].try_into().unwrap_or(&[0.0; 8]);
        // SAFETY: 8 f64s are 64 bytes; an unaligned read.
        unsafe { std::ptr::read_unaligned(entries.as_ptr().cast()) }
    };
    _mm512_permutex2var_pd(eight(0), index, eight(8))
}

/// For `laid_out_digits`' byte k of token t's 16, the byte of token t's layout that holds
/// where its field ends (`SPREAD_FIELD_END`: the point for k < 8, the fraction's end after)
/// or which byte of the field holds its first digit (`SPREAD_FIRST_DIGIT`).
const SPREAD_FIELD_END: [[u8; 64]; 2] = spread_table(0);
const SPREAD_FIRST_DIGIT: [[u8; 64]; 2] = spread_table(2);

const fn spread_table(first_field: usize) -> [[u8; 64]; 2] {
    let mut table = [[0; 64]; 2];
    let mut index = 0;
    while index < 128 {
        let (quarter, byte) = (index / 64, index % 64);
        let field = first_field + (byte % 16 >= 8) as usize;
        table[quarter][byte] = (8 * (4 * quarter + byte / 16) + field) as u8;
        index += 1;
    }
    table
}

/// A 64-byte table whose byte `$byte` (0..64) is `$value`, computed at compile time.
macro_rules! byte_table {
    (|$byte:ident| $value:expr) => {{
        let mut table = [0u8; 64];
        let mut $byte = 0;
        while $byte < 64 {
            table[$byte] = $value;
            $byte += 1;
        }
        table
    }};
}

/// Each byte's index among its token's 16 field bytes.
const FIELD_BYTE: [u8; 64] = byte_table!(|byte| (byte % 16) as u8);

/// Field byte k holds the text's byte `point + k - 8` before the point's field, and
/// `fraction end + k - 15` after (the fraction's end is its last digit's index).
const FIELD_OFFSET: [u8; 64] = byte_table!(|byte| {
    let k = (byte % 16) as u8;
    if k < 8 {
        k.wrapping_sub(8)
    } else {
        k.wrapping_sub(15)
    }
});

/// The index, within its 128-bit lane, of the first byte of each byte's 64-bit lane.
const LANE_FIRST_BYTE: [u8; 64] = byte_table!(|byte| (byte % 16 / 8 * 8) as u8);

/// Each byte's index in its 64-bit lane.
const LANE_BYTE: [u8; 64] = byte_table!(|byte| (byte % 8) as u8);

/// 0, 1, …, 63: each byte's index in a half window.
const BYTE_INDEX: [u8; 64] = byte_table!(|byte| byte as u8);

/// Where each token's two fields are after the multiply-adds (128-bit lane k holds tokens
/// k and 4 + k): the integers in token order, then the fractions.
const TOKEN_ORDER: [u32; 16] = [0, 4, 8, 12, 2, 6, 10, 14, 1, 5, 9, 13, 3, 7, 11, 15];
