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
            crate::scan_scalar::scan_values_sse(bytes, from, start, &mut out, &mut non_finite)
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
    // 200,000 random values of 1 to 7 digits and a point and 0 to 8 more, a quarter with an
    // exponent, the sign at random, each as `str::parse::<f32>` reads it.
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
        if next(4) == 0 {
            text.push_str(["e", "E", "e-", "e+", "e-0"][next(5) as usize]);
            text.push_str(&next(40).to_string());
        }
        text.push(if next(8) == 0 { '\n' } else { ' ' });
    }
    let (result, bits, _) = scan(text.as_bytes(), true);
    assert!(result.is_ok());
    for (token, got) in text.split_ascii_whitespace().zip(&bits) {
        let expected: f32 = token.parse().unwrap();
        if expected.is_finite() {
            assert_eq!(*got, expected.to_bits(), "{token}");
        } else {
            // Beyond f32: the scan's placeholder, which the motion replaces later.
            assert!(f32::from_bits(*got).is_nan(), "{token}");
        }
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
        "9.27476e-16",
        "3.55271e-015",
        "-9.53674e-007",
        "1.5e+02",
        "1.e5",
        "5e",
        "1e-0003",
        "1.5e5e",
        "1.5e-5-",
        "2e-45",
        "1.17549435e-38",
        "1.2e-38",
        "7e9",
        "7e10",
        "-0e0",
        "123.45678E-5",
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
