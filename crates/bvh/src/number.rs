//! Number scanning: one pass that finds the end of a token and its value together.
//!
//! How it works: digits accumulate into a u64 mantissa and a decimal exponent. A mantissa of
//! up to 53 bits with |exponent| <= 22 is multiplied in f64 by the power of ten (or its
//! reciprocal), which lands within two f64 ulps of the decimal; rounding that to f32 gives the
//! f32 nearest the decimal unless it lies within those ulps of a point halfway between two
//! f32s, which is checked and left to std (`through_f64`). A multiply, not Clinger's divide:
//! the divide's latency was the scan's critical path. That covers nearly every value in real
//! mocap files; anything else goes to `str::parse::<f32>`, which is correct for all inputs.
//! Either way the result is the f32 nearest to the decimal, so writing with `{}` and parsing
//! back is exact.

/// Outcome of scanning one token.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Scanned {
    Value(f32),
    /// Not a number at all (`<<<<<<<`, `{0`, `1.#IND`).
    NotANumber,
    /// Well-formed but infinite in f32 (`1e39`), or spelled `nan`/`inf`.
    OutOfRange,
}

/// Whitespace as BVH files use it. Everything else, control characters included, is part of
/// a token.
#[inline(always)]
pub(crate) fn is_space(byte: u8) -> bool {
    matches!(byte, b' ' | b'\t' | b'\n' | b'\r' | 0x0b | 0x0c)
}

/// Index of the first whitespace byte at or after `from`, or `bytes.len()`.
#[inline]
pub(crate) fn token_end(bytes: &[u8], from: usize) -> usize {
    bytes[from..]
        .iter()
        .position(|&b| is_space(b))
        .map_or(bytes.len(), |offset| from + offset)
}

/// 10^n for every count of digits the fast path can meet.
const POW10_U64: [u64; 20] = {
    let mut table = [1u64; 20];
    let mut n = 1;
    while n < 20 {
        table[n] = table[n - 1] * 10;
        n += 1;
    }
    table
};

/// Number of ASCII digits at the start of an 8-byte little-endian word. A digit byte
/// (0x30..=0x39) neither carries nor borrows in the two sums below, so the lowest flagged
/// byte is exactly the first non-digit.
#[inline(always)]
fn leading_digit_count(word: u64) -> usize {
    let flags = (word.wrapping_add(0x4646_4646_4646_4646)
        | word.wrapping_sub(0x3030_3030_3030_3030))
        & 0x8080_8080_8080_8080;
    (flags.trailing_zeros() / 8) as usize
}

/// The value of the first `count` (1..=8) digits of `word`, by SWAR: the digits are shifted to
/// the top and the freed low bytes filled with '0', then all eight are combined at once.
#[inline(always)]
fn swar_digits_value(word: u64, count: usize) -> u64 {
    let word = if count >= 8 {
        word
    } else {
        (word << (64 - 8 * count)) | (0x3030_3030_3030_3030u64 >> (8 * count))
    };
    eight_digits_value(word.wrapping_sub(0x3030_3030_3030_3030))
}

/// The first `count` (0..=7) digits of `word` as if zeros followed them to eight digits:
/// their value × 10^(8 - count). A mask instead of `swar_digits_value`'s shifts; a byte
/// past the digits may borrow from the one above it, which the mask drops.
#[inline(always)]
fn swar_digits_scaled(word: u64, count: usize) -> u64 {
    let digits = word.wrapping_sub(0x3030_3030_3030_3030) & ((1u64 << (8 * count)) - 1);
    eight_digits_value(digits)
}

/// Eight digit values (0..=9), the first in the low byte, combined into one number.
#[inline(always)]
fn eight_digits_value(mut value: u64) -> u64 {
    value = value.wrapping_mul(10).wrapping_add(value >> 8);
    const MASK: u64 = 0x0000_00FF_0000_00FF;
    const MUL1: u64 = 0x000F_4240_0000_0064;
    const MUL2: u64 = 0x0000_2710_0000_0001;
    ((value & MASK)
        .wrapping_mul(MUL1)
        .wrapping_add(((value >> 16) & MASK).wrapping_mul(MUL2)))
        >> 32
}

/// The 8 bytes from `at` as a little-endian word, or `None` within 8 bytes of the end.
#[inline(always)]
fn word_at(bytes: &[u8], at: usize) -> Option<u64> {
    let chunk = bytes.get(at..at + 8)?;
    Some(u64::from_le_bytes(chunk.try_into().unwrap_or([0; 8])))
}

/// A run of digits from `i`: its value (wrapping past 19 digits; callers check the count)
/// and how many digits it has.
#[inline(always)]
fn scan_digits(bytes: &[u8], mut i: usize) -> (u64, usize) {
    let start = i;
    let mut value = 0u64;
    while let Some(word) = word_at(bytes, i) {
        let count = leading_digit_count(word);
        if count == 0 {
            return (value, i - start);
        }
        value = value
            .wrapping_mul(POW10_U64[count])
            .wrapping_add(swar_digits_value(word, count));
        i += count;
        if count < 8 {
            return (value, i - start);
        }
    }
    // Fewer than eight bytes left: one at a time.
    while let Some(&byte) = bytes.get(i) {
        let digit = byte.wrapping_sub(b'0');
        if digit > 9 {
            break;
        }
        value = value.wrapping_mul(10).wrapping_add(u64::from(digit));
        i += 1;
    }
    (value, i - start)
}

/// The most digits the common spelling has before its point, and after it: with 7 and 7 the
/// integer over 10^8 stays below 10^15, exact in f64 (`eighths_to_f32`).
pub(crate) const COMMON_MAX_DIGITS: usize = 7;

/// Reads the spelling nearly every mocap value has: an optional `-`, 1 to 7 digits, then a
/// point and up to 7 digits or nothing, then whitespace (`-12.345678`, `0.0000`, `90`). Two
/// 8-byte loads and no branch on the digits or the sign, which real files mix at random.
/// Returns the value and the index of the whitespace after it, or `None` for any other
/// spelling (and near the end of `bytes`), which `scan_f32` then reads; both give the same
/// f32.
#[inline(always)]
pub(crate) fn scan_common_f32(bytes: &[u8], start: usize) -> Option<(f32, usize)> {
    let negative = *bytes.get(start)? == b'-';
    let integer_start = start + usize::from(negative);
    let integer_word = word_at(bytes, integer_start)?;
    let integer_digits = leading_digit_count(integer_word);
    // With 1 to 7 digits (checked below) the byte after them is in the word; the mask keeps
    // the shift in range for the other counts.
    let after_integer = (integer_word >> ((8 * integer_digits) & 63)) as u8;
    let fraction_start = integer_start + integer_digits + usize::from(after_integer == b'.');
    // Without a point this word starts at the byte after the digits, which is not a digit.
    let fraction_word = word_at(bytes, fraction_start)?;
    let fraction_digits = leading_digit_count(fraction_word);
    let end = fraction_start + fraction_digits;
    let terminator = *bytes.get(end)?;
    let common = (1..=COMMON_MAX_DIGITS).contains(&integer_digits)
        & (fraction_digits <= COMMON_MAX_DIGITS)
        & is_space(terminator);
    if !common {
        return None;
    }
    // The digits as one integer over 10^8: integer × 10^8 + fraction × 10^(8 - digits); the
    // value lies between 1e-7 and 1e7, or is 0, so f32's range is no concern.
    let eighths = swar_digits_scaled(integer_word, integer_digits) * POW10_U64[integer_digits]
        + swar_digits_scaled(fraction_word, fraction_digits);
    Some((eighths_to_f32(eighths, negative)?, end))
}

/// The f32 nearest `eighths` × 10^-8, negated when `negative`, where that is unambiguous in
/// f64 (`unambiguous_f32`). `eighths` is below 10^15, exact in f64 (through i64, one
/// instruction where u64 takes five).
#[inline(always)]
pub(crate) fn eighths_to_f32(eighths: u64, negative: bool) -> Option<f32> {
    let magnitude = unambiguous_f32(eighths as i64 as f64 * EIGHTH_DIGIT)?;
    Some(with_sign(magnitude, negative))
}

/// `magnitude` (never negative) with its sign bit set when `negative`: no branch on a sign
/// that real files mix at random, and `-0.000` reads as -0.0.
#[inline(always)]
fn with_sign(magnitude: f32, negative: bool) -> f32 {
    f32::from_bits(magnitude.to_bits() | (u32::from(negative) << 31))
}

/// Scans the number that starts at `start` (a non-space byte) and returns it with the index
/// just past its token. A token is a maximal run of non-space bytes; a number must fill it.
#[inline]
pub(crate) fn scan_f32(bytes: &[u8], start: usize) -> (Scanned, usize) {
    let mut i = start;
    let negative = bytes.get(i) == Some(&b'-');
    if negative || bytes.get(i) == Some(&b'+') {
        i += 1;
    }
    let (integer, integer_digits) = scan_digits(bytes, i);
    i += integer_digits;
    let (fraction, fraction_digits) = if bytes.get(i) == Some(&b'.') {
        i += 1;
        scan_digits(bytes, i)
    } else {
        (0, 0)
    };
    i += fraction_digits;
    let digits = integer_digits + fraction_digits;
    if digits == 0 {
        return not_a_number(bytes, start, i);
    }
    let mut exponent = -(fraction_digits.min(100_000) as i32);
    if matches!(bytes.get(i), Some(b'e' | b'E')) {
        i += 1;
        let exponent_negative = bytes.get(i) == Some(&b'-');
        if exponent_negative || bytes.get(i) == Some(&b'+') {
            i += 1;
        }
        let digits_start = i;
        let mut written: i32 = 0;
        while let Some(&byte) = bytes.get(i) {
            let digit = byte.wrapping_sub(b'0');
            if digit > 9 {
                break;
            }
            // Saturate: 1e99999999999 must not overflow, and is out of range anyway.
            written = (written * 10 + i32::from(digit)).min(100_000);
            i += 1;
        }
        if i == digits_start {
            return not_a_number(bytes, start, i);
        }
        exponent += if exponent_negative { -written } else { written };
    }
    if i < bytes.len() && !is_space(bytes[i]) {
        return not_a_number(bytes, start, i);
    }

    if digits <= 19 {
        // At most 19 digits: exact in u64.
        let mantissa = integer * POW10_U64[fraction_digits] + fraction;
        if let Some(magnitude) = through_f64(mantissa, exponent) {
            return (Scanned::Value(with_sign(magnitude, negative)), i);
        }
    }
    // The grammar above admits only ASCII sign, digits, '.', 'e', so this is valid UTF-8 and
    // a valid Rust float literal.
    let text = std::str::from_utf8(&bytes[start..i]).unwrap_or("");
    match text.parse::<f32>() {
        Ok(value) if value.is_finite() => (Scanned::Value(value), i),
        _ => (Scanned::OutOfRange, i),
    }
}

/// `mantissa × 10^exponent` rounded to f32, for mantissas of up to 53 bits and |exponent|
/// <= 22, or `None` to leave it to `str::parse`.
///
/// `m` is exact in f64 and `10^e` (e >= 0) is too, so `m × 10^e` is the f64 nearest the
/// decimal; `10^-e` is within half an f64 ulp, so `m × 10^-e` is within two ulps of the
/// decimal (`nearest_f32` takes it from there).
#[inline]
fn through_f64(mantissa: u64, exponent: i32) -> Option<f32> {
    if mantissa > 1 << 53 || !(-22..=22).contains(&exponent) {
        return None;
    }
    let m = mantissa as f64;
    let value = if exponent >= 0 {
        m * POW10_F64[exponent as usize]
    } else {
        m * NEG_POW10_F64[(-exponent) as usize]
    };
    nearest_f32(value)
}

/// The f32 nearest a decimal, from a non-negative f64 within two f64 ulps of it, or `None`
/// where the value is subnormal or beyond f32 or `unambiguous_f32` refuses it.
#[inline]
fn nearest_f32(value: f64) -> Option<f32> {
    let bits = value.to_bits();
    let normal = bits.wrapping_sub(F32_NORMAL_LOWEST) < F32_NORMAL_SPAN;
    if normal | (bits == 0) {
        unambiguous_f32(value)
    } else {
        None
    }
}

/// `nearest_f32`'s range, for the vector reader too: a non-negative f64 (whose bits order as
/// it does) is in f32's normal range when its bits less this are below `F32_NORMAL_SPAN`.
pub(crate) const F32_NORMAL_LOWEST: u64 = (f32::MIN_POSITIVE as f64).to_bits();
pub(crate) const F32_NORMAL_SPAN: u64 = (f32::MAX as f64).to_bits() - F32_NORMAL_LOWEST;

/// A non-negative f64 within two f64 ulps of a decimal, rounded to f32: the f32 nearest the
/// decimal, unless a point halfway between two f32s lies within those two ulps (the 29 bits
/// f32 drops within `HALFWAY_MARGIN` of 1000…0, about one value in 30 million), where the
/// decimal may round either way: then `None`. In f32's normal range (or 0) only.
#[inline(always)]
fn unambiguous_f32(value: f64) -> Option<f32> {
    let dropped = value.to_bits() & DROPPED_BITS;
    let near_halfway = dropped.wrapping_sub(NEAR_HALFWAY_FROM) <= NEAR_HALFWAY_SPAN;
    (!near_halfway).then_some(value as f32)
}

/// The bits of an f64 that f32 drops: it keeps the top 23 of f64's 52 fraction bits.
pub(crate) const DROPPED_BITS: u64 = (1 << 29) - 1;
/// How close (in f64 ulps) to a halfway point between two f32s `unambiguous_f32` refuses.
const HALFWAY_MARGIN: u64 = 4;
/// `unambiguous_f32`'s test, for the vector reader too: dropped bits that, less this, are at
/// most `NEAR_HALFWAY_SPAN` (unsigned) lie within the margin of 1000…0.
pub(crate) const NEAR_HALFWAY_FROM: u64 = (1 << 28) - HALFWAY_MARGIN;
pub(crate) const NEAR_HALFWAY_SPAN: u64 = 2 * HALFWAY_MARGIN;
/// The f64 nearest 10^-8, by which `eighths_to_f32` scales.
const EIGHTH_DIGIT: f64 = NEG_POW10_F64[8];

pub(crate) const POW10_F64: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The f64s nearest 10^-n (Rust's literals are correctly rounded).
pub(crate) const NEG_POW10_F64: [f64; 23] = [
    1e0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14,
    1e-15, 1e-16, 1e-17, 1e-18, 1e-19, 1e-20, 1e-21, 1e-22,
];

#[cold]
fn not_a_number(bytes: &[u8], start: usize, from: usize) -> (Scanned, usize) {
    let end = token_end(bytes, from);
    let token = &bytes[start..end];
    let spelled_special = [&b"nan"[..], b"inf", b"infinity"].iter().any(|special| {
        let unsigned = token.strip_prefix(b"-").or(token.strip_prefix(b"+"));
        unsigned.unwrap_or(token).eq_ignore_ascii_case(special)
    });
    if spelled_special {
        (Scanned::OutOfRange, end)
    } else {
        (Scanned::NotANumber, end)
    }
}

/// Parses a whole token as a number (hierarchy OFFSETs, header values).
pub(crate) fn parse_f32_token(token: &[u8]) -> Scanned {
    if token.is_empty() {
        return Scanned::NotANumber;
    }
    let (scanned, end) = scan_f32(token, 0);
    if end == token.len() {
        scanned
    } else {
        Scanned::NotANumber
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(text: &str) -> Scanned {
        parse_f32_token(text.as_bytes())
    }

    #[test]
    fn agrees_with_std_on_real_spellings() {
        for text in [
            "0",
            "-0",
            "1",
            ".5",
            "5.",
            "-.5",
            "+5",
            "0.0083333",
            ".03333",
            "-17.3198",
            "5.1072e-06",
            "8.88178e-016",
            "1E+05",
            "1e-7",
            "0.0417083750417",
            "123456789",
            "16777217",
            "0.016666666666666666",
            "-407.123",
            "3.4028235e38",
            "1.17549435e-38",
            "1e-45",
            "12345678901234567890123",
            "0.000000000000000000000000123",
            "1.0000000596046448",
            "-1.0000000596046448",
            "12.3456789",
            "-0.123456789012",
        ] {
            let expected: f32 = text.parse().unwrap();
            match value(text) {
                Scanned::Value(got) => assert_eq!(
                    got.to_bits(),
                    expected.to_bits(),
                    "{text}: got {got}, expected {expected}"
                ),
                other => panic!("{text}: {other:?}"),
            }
        }
    }

    #[test]
    fn the_f64_route_refuses_what_lands_halfway_between_two_f32s() {
        // 2^24 + 1 is halfway between 2^24 and 2^24 + 2: the f64 is exact, but a decimal a
        // hair above it would round to the same f64, and f32 must round it up.
        assert_eq!(through_f64(16_777_217, 0), None);
        assert_eq!(through_f64(167_772_170, -1), None);
        assert_eq!(through_f64(16_777_219, 0), None);
        assert_eq!(through_f64(123_456_789, -7), Some(12.345_679));
        assert_eq!(through_f64(16_777_218, 0), Some(16_777_218.0));
        // Subnormal f32s and out-of-range values go to std.
        assert_eq!(through_f64(1, -40), None);
        assert_eq!(through_f64(1, 0), Some(1.0));
        assert_eq!(through_f64(0, -3), Some(0.0));
        assert_eq!(through_f64(1 << 53 | 1, 0), None);
    }

    #[test]
    fn rejects_what_is_not_a_number() {
        for text in [
            "", "-", ".", "e5", "1e", "1e+", "1.2.3", "{0", "<<<<<<<", "1,5", "0x10",
        ] {
            assert_eq!(value(text), Scanned::NotANumber, "{text:?}");
        }
        for text in ["1e39", "-1e39", "nan", "-inf", "Infinity", "1e99999999999"] {
            assert_eq!(value(text), Scanned::OutOfRange, "{text:?}");
        }
    }

    #[test]
    fn negative_zero_keeps_its_sign() {
        assert_eq!(value("-0"), Scanned::Value(-0.0));
        let Scanned::Value(zero) = value("-0.000") else {
            panic!()
        };
        assert!(zero.is_sign_negative());
    }

    /// Many generated spellings, compared bit for bit with std: exercises every digit count
    /// on both sides of the point, so each SWAR shift and each vector layout is covered.
    #[test]
    fn agrees_with_std_on_generated_numbers() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut common_reads = 0;
        let mut vector_reads = 0;
        #[cfg(target_arch = "x86_64")]
        let vectors = std::arch::is_x86_feature_detected!("ssse3")
            && std::arch::is_x86_feature_detected!("sse4.1");
        for _ in 0..400_000 {
            let integer_digits = (next() % 12) as usize;
            let fraction_digits = (next() % 18) as usize;
            let mut text = String::new();
            if next() % 3 == 0 {
                text.push('-');
            }
            for _ in 0..integer_digits {
                text.push((b'0' + (next() % 10) as u8) as char);
            }
            if fraction_digits > 0 || next() % 4 == 0 {
                text.push('.');
                for _ in 0..fraction_digits {
                    text.push((b'0' + (next() % 10) as u8) as char);
                }
            }
            if next() % 5 == 0 {
                text.push_str(&format!("e{}", (next() % 60) as i32 - 30));
            }
            let trailing = [" ", "\t", "\n", ""][(next() % 4) as usize];
            // Bytes after the token, so that the vector reader has its 16 to load.
            let input = format!("{text}{trailing}xyzw1234xyzw1234");
            let (scanned, end) = scan_f32(input.as_bytes(), 0);
            // A reader of the common spelling, where it reads the token, agrees to the bit
            // with `scan_f32` and with std.
            let agrees = |(value, reader_end): (f32, usize)| {
                assert_eq!(
                    (Scanned::Value(value), reader_end),
                    (scanned, end),
                    "{text:?}"
                );
                assert_eq!(
                    Some(value.to_bits()),
                    text.parse::<f32>().ok().map(f32::to_bits),
                    "{text:?}"
                );
            };
            if let Some(read) = scan_common_f32(input.as_bytes(), 0) {
                common_reads += 1;
                agrees(read);
            }
            // So does the vector reader of the same spelling.
            #[cfg(target_arch = "x86_64")]
            if vectors {
                // SAFETY: the CPU has SSSE3 and SSE4.1, checked above.
                let read = unsafe { crate::number_sse::scan_common_f32(input.as_bytes(), 0) };
                if let Some(read) = read {
                    vector_reads += 1;
                    agrees(read);
                }
                // It takes the common spellings but those of 16 bytes (a sign, 7 digits, a
                // point, 7 digits: their end is past its load), and nothing else.
                let scalar = scan_common_f32(input.as_bytes(), 0).is_some();
                assert_eq!(read.is_some(), scalar && text.len() < 16, "{text:?}");
            }
            match text.parse::<f32>() {
                Ok(expected) if !trailing.is_empty() && expected.is_finite() => {
                    assert_eq!(end, text.len(), "{text:?}");
                    assert_eq!(scanned, Scanned::Value(expected), "{text:?}");
                    if let Scanned::Value(got) = scanned {
                        assert_eq!(got.to_bits(), expected.to_bits(), "{text:?}");
                    }
                }
                Ok(_) if !trailing.is_empty() => {
                    assert_eq!(scanned, Scanned::OutOfRange, "{text:?}")
                }
                _ => assert!(
                    !matches!(scanned, Scanned::Value(_)),
                    "{input:?} should not scan"
                ),
            }
        }
        // About a quarter of the spellings are common ones.
        assert!(common_reads > 50_000, "{common_reads}");
        #[cfg(target_arch = "x86_64")]
        assert!(
            !vectors || vector_reads > common_reads * 9 / 10,
            "{vector_reads}"
        );
    }

    #[test]
    fn scan_stops_at_whitespace() {
        let bytes = b"1.5\t-2 3";
        assert_eq!(scan_f32(bytes, 0), (Scanned::Value(1.5), 3));
        assert_eq!(scan_f32(bytes, 4), (Scanned::Value(-2.0), 6));
    }
}
