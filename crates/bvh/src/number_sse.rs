//! The common spelling (`number::scan_common_f32`'s: an optional `-`, 1 to 7 digits, then a
//! point and up to 7 digits or nothing, then whitespace) read 16 bytes at a time in vector
//! registers, on x86_64 CPUs with SSSE3 and SSE4.1 (all since 2008; checked once per scan).
//!
//! How it works: one 16-byte load gives, by comparisons, where the token ends, which bytes
//! are digits and where its point is. A shuffle from a table (picked by the sign, the integer
//! digits and the fraction digits) lays the digits out as two fields of eight, the integer's
//! right-aligned and the fraction's left-aligned, and three multiply-adds combine them into
//! the same integer over 10^8 the scalar reader makes; from there both take the same steps
//! (`number::eighths_to_f32`). Anything else, and a token within 16 bytes of the end, is
//! left to the scalar readers.

use std::arch::x86_64::{
    __m128i, _mm_cmpeq_epi8, _mm_cvtsi128_si64, _mm_loadu_si128, _mm_madd_epi16, _mm_maddubs_epi16,
    _mm_min_epu8, _mm_movemask_epi8, _mm_packus_epi32, _mm_set1_epi8, _mm_setr_epi8,
    _mm_setr_epi16, _mm_shuffle_epi8, _mm_sub_epi8,
};

use crate::number::{COMMON_MAX_DIGITS, eighths_to_f32};
use crate::whitespace::space_lanes;

/// A shuffle per (sign, integer digits, fraction digits): where each of the 16 output
/// bytes comes from in the token, or 0x80 for a zero. Output bytes 0..8 are the integer's
/// digits right-aligned, 8..16 the fraction's left-aligned.
const LAYOUTS: [[u8; 16]; 2 * 8 * 8] = {
    let mut table = [[0x80u8; 16]; 128];
    let mut index = 0;
    while index < 128 {
        let sign = index / 64;
        let integer = (index / 8) % 8;
        let fraction = index % 8;
        let mut k = 0;
        while k < integer {
            table[index][8 - integer + k] = (sign + k) as u8;
            k += 1;
        }
        let mut k = 0;
        while k < fraction {
            table[index][8 + k] = (sign + integer + 1 + k) as u8;
            k += 1;
        }
        index += 1;
    }
    table
};

/// The value of the common spelling at `start` and the index of the whitespace after it,
/// or `None` (another spelling, or within 16 bytes of the end).
///
/// # Safety
/// The CPU must have SSSE3 and SSE4.1 (`is_x86_feature_detected!`).
#[inline]
#[target_feature(enable = "ssse3,sse4.1")]
pub(crate) fn scan_common_f32(bytes: &[u8], start: usize) -> Option<(f32, usize)> {
    let sixteen: &[u8; 16] = bytes.get(start..start + 16)?.try_into().ok()?;
    // SAFETY: the load reads the 16 bytes of `sixteen`, at any alignment.
    let text = unsafe { _mm_loadu_si128(sixteen.as_ptr().cast::<__m128i>()) };
    let mask_of = |lanes: __m128i| _mm_movemask_epi8(lanes) as u32;
    let length = (mask_of(space_lanes(text)) | 1 << 16).trailing_zeros() as usize;
    let digit_values = _mm_sub_epi8(text, _mm_set1_epi8(b'0' as i8));
    let digits = mask_of(_mm_cmpeq_epi8(
        _mm_min_epu8(digit_values, _mm_set1_epi8(9)),
        digit_values,
    ));
    let negative = sixteen[0] == b'-';
    let sign = usize::from(negative);
    let body = ((1u32 << length) - 1) & !(sign as u32);
    // The token's one byte that is not a digit (nor its sign) must be its point, if any.
    let not_digits = body & !digits;
    let point = mask_of(_mm_cmpeq_epi8(text, _mm_set1_epi8(b'.' as i8)));
    let point_at = (not_digits | 1 << length).trailing_zeros() as usize;
    let integer = point_at.wrapping_sub(sign);
    let fraction = length.saturating_sub(point_at + 1);
    let common = (not_digits & !point == 0)
        & (not_digits & not_digits.wrapping_sub(1) == 0)
        & (1..=COMMON_MAX_DIGITS).contains(&integer)
        & (fraction <= COMMON_MAX_DIGITS)
        & (length < 16);
    if !common {
        return None;
    }
    let layout = &LAYOUTS[sign * 64 + integer * 8 + fraction];
    // SAFETY: the load reads the 16 bytes of `layout`.
    let order = unsafe { _mm_loadu_si128(layout.as_ptr().cast::<__m128i>()) };
    // Digit values in order, zeros where the layout has none (0x80).
    let laid_out = _mm_shuffle_epi8(digit_values, order);
    let pairs = _mm_maddubs_epi16(
        laid_out,
        _mm_setr_epi8(10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1),
    );
    let fours = _mm_madd_epi16(pairs, _mm_setr_epi16(100, 1, 100, 1, 100, 1, 100, 1));
    let fours = _mm_packus_epi32(fours, fours);
    let eights = _mm_madd_epi16(fours, _mm_setr_epi16(10000, 1, 10000, 1, 0, 0, 0, 0));
    let both = _mm_cvtsi128_si64(eights) as u64;
    let eighths = (both & 0xFFFF_FFFF) * 100_000_000 + (both >> 32);
    Some((eighths_to_f32(eighths, negative)?, start + length))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Option<(f32, usize)> {
        if !(is_x86_feature_detected!("ssse3") && is_x86_feature_detected!("sse4.1")) {
            return None;
        }
        let padded = format!("{text}________________");
        // SAFETY: the CPU has SSSE3 and SSE4.1, checked above.
        unsafe { scan_common_f32(padded.as_bytes(), 0) }
    }

    #[test]
    fn reads_the_common_spelling_and_nothing_else() {
        if !(is_x86_feature_detected!("ssse3") && is_x86_feature_detected!("sse4.1")) {
            return;
        }
        for text in [
            "0 ",
            "90\t",
            "1.\n",
            "-12.345678 ",
            "1234567.1234567 ",
            "-0.0000001\r\n",
        ] {
            let (got, end) = read(text).unwrap_or_else(|| panic!("{text:?}"));
            let expected: f32 = text.trim_end().parse().unwrap();
            assert_eq!(got.to_bits(), expected.to_bits(), "{text:?}");
            assert_eq!(end, text.trim_end().len(), "{text:?}");
        }
        let (zero, _) = read("-0.000 ").unwrap();
        assert!(zero.is_sign_negative(), "-0.000 keeps its sign");
        for text in [
            "- ",
            ". ",
            "-.5 ",
            "+1 ",
            "1.2.3 ",
            "1-2 ",
            "12345678 ",
            "0.12345678 ",
            "1e5 ",
            "--1 ",
            "1.5x ",
            "nan ",
        ] {
            assert_eq!(read(text), None, "{text:?}");
        }
        // A token that reaches 16 bytes, or one within 16 bytes of the end, is left to the
        // scalar reader.
        assert_eq!(read("-1234567.12345670"), None);
        // SAFETY: as in `read`.
        assert_eq!(unsafe { scan_common_f32(b"1.5 ", 0) }, None);
    }
}
