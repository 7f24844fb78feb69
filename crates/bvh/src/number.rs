//! Number scanning: one pass that finds the end of a token and its value together.
//!
//! How it works: digits accumulate into a u64 mantissa and a decimal exponent. When the
//! mantissa fits in f32's 24-bit significand and |exponent| <= 10, both `m` and `10^e` are
//! exact in f32, so one IEEE multiply or divide gives the correctly rounded result (Clinger's
//! fast path). That covers nearly every value in real mocap files; anything else goes to
//! `str::parse::<f32>`, which is correct for all inputs. Either way the result is the f32
//! nearest to the decimal, so writing with `{}` and parsing back is exact.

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

const POW10: [f32; 11] = [1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10];

/// Index of the first whitespace byte at or after `from`, or `bytes.len()`.
#[inline]
pub(crate) fn token_end(bytes: &[u8], from: usize) -> usize {
    bytes[from..]
        .iter()
        .position(|&b| is_space(b))
        .map_or(bytes.len(), |offset| from + offset)
}

/// Scans the number that starts at `start` (a non-space byte) and returns it with the index
/// just past its token. A token is a maximal run of non-space bytes; a number must fill it.
#[inline]
pub(crate) fn scan_f32(bytes: &[u8], start: usize) -> (Scanned, usize) {
    let mut i = start;
    let negative = match bytes.get(i) {
        Some(b'-') => {
            i += 1;
            true
        }
        Some(b'+') => {
            i += 1;
            false
        }
        _ => false,
    };

    let mut mantissa: u64 = 0;
    let mut significant_digits = 0u32;
    let mut exponent: i32 = 0;
    let mut any_digit = false;
    // More than 19 significant digits cannot sit in the u64; the slow path then decides.
    let mut truncated = false;

    while let Some(&byte) = bytes.get(i) {
        let digit = byte.wrapping_sub(b'0');
        if digit > 9 {
            break;
        }
        any_digit = true;
        if significant_digits < 19 {
            mantissa = mantissa * 10 + u64::from(digit);
            if mantissa != 0 {
                significant_digits += 1;
            }
        } else {
            exponent += 1;
            truncated = true;
        }
        i += 1;
    }
    if bytes.get(i) == Some(&b'.') {
        i += 1;
        while let Some(&byte) = bytes.get(i) {
            let digit = byte.wrapping_sub(b'0');
            if digit > 9 {
                break;
            }
            any_digit = true;
            if significant_digits < 19 {
                mantissa = mantissa * 10 + u64::from(digit);
                if mantissa != 0 {
                    significant_digits += 1;
                }
                exponent -= 1;
            } else {
                truncated = true;
            }
            i += 1;
        }
    }
    if !any_digit {
        return not_a_number(bytes, start, i);
    }
    if matches!(bytes.get(i), Some(b'e' | b'E')) {
        i += 1;
        let exponent_negative = match bytes.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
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

    let magnitude = if mantissa == 0 {
        0.0
    } else if !truncated && mantissa <= 1 << 24 && (-10..=10).contains(&exponent) {
        let m = mantissa as f32;
        if exponent >= 0 {
            m * POW10[exponent as usize]
        } else {
            m / POW10[(-exponent) as usize]
        }
    } else {
        // The grammar above admits only ASCII sign, digits, '.', 'e', so this is valid UTF-8
        // and a valid Rust float literal.
        let text = std::str::from_utf8(&bytes[start..i]).unwrap_or("");
        match text.parse::<f32>() {
            Ok(value) if value.is_finite() => return (Scanned::Value(value), i),
            _ => return (Scanned::OutOfRange, i),
        }
    };
    (
        Scanned::Value(if negative { -magnitude } else { magnitude }),
        i,
    )
}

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

    #[test]
    fn scan_stops_at_whitespace() {
        let bytes = b"1.5\t-2 3";
        assert_eq!(scan_f32(bytes, 0), (Scanned::Value(1.5), 3));
        assert_eq!(scan_f32(bytes, 4), (Scanned::Value(-2.0), 6));
    }
}
