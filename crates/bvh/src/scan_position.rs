//! Where a scan of motion text stands: the chunk's first line, the place a scan resumes, the
//! first value that is not a finite f32, and the line-break count every scanner shares. A leaf
//! module, so that the scanners (scalar, SSE, AVX-512) and the motion builder that drives them
//! all import it and none imports another's types back.

/// Where a chunk of motion text begins: its first line and that line's start, which may lie
/// before the chunk (the motion header's last line).
#[derive(Clone, Copy)]
pub(crate) struct ChunkStart {
    pub line: usize,
    /// Index in the chunk of the byte where `line` starts; 0 for chunks that start a line.
    pub line_start: usize,
}

/// Where the first value that is not a finite f32 stands, and how it was spelled.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FirstNonFinite {
    pub line: usize,
    pub column: usize,
    pub token: String,
}

/// Where a scan picks up: at byte `at`, with `whitespace_before` 1 if the byte before it is
/// whitespace (so that a token starting at `at` is a new one).
#[derive(Clone, Copy)]
pub(crate) struct Resume {
    pub at: usize,
    pub whitespace_before: u64,
}

impl Resume {
    /// A chunk starts a line, so its first byte starts a token unless it is whitespace.
    pub(crate) const CHUNK_START: Resume = Resume {
        at: 0,
        whitespace_before: 1,
    };
}

/// Line breaks in `bytes`: each LF, and each CR not followed by an LF (a CRLF is one break,
/// an old Mac file's lone CR another). A CR that ends `bytes` counts: chunks are cut after
/// whole line breaks only (`after_last_line_break`).
///
/// Counted in runs of 255 into a byte-wide sum, with `&` and `|` rather than `&&` and `||`, so
/// that the compiler compares and adds 16 bytes at a time.
pub(crate) fn line_breaks(bytes: &[u8]) -> usize {
    let Some(&last) = bytes.last() else {
        return 0;
    };
    // LFs and CRs in one pass; without a CR, the LFs are the answer.
    let (feeds, returns) = bytes
        .chunks(255)
        .map(|run| {
            run.iter().fold((0u8, 0u8), |(feeds, returns), &byte| {
                (
                    feeds + u8::from(byte == b'\n'),
                    returns + u8::from(byte == b'\r'),
                )
            })
        })
        .fold(
            (0usize, 0usize),
            |(feeds, returns), (run_feeds, run_returns)| {
                (
                    feeds + usize::from(run_feeds),
                    returns + usize::from(run_returns),
                )
            },
        );
    if returns == 0 {
        return feeds;
    }
    // Each byte with the one after it; the last byte has none.
    let pairs = bytes.len() - 1;
    let mut breaks = usize::from(last == b'\n' || last == b'\r');
    for from in (0..pairs).step_by(255) {
        let to = (from + 255).min(pairs);
        let run = bytes[from..to].iter().zip(&bytes[from + 1..=to]);
        let sum = run.fold(0u8, |sum, (&byte, &next)| {
            sum + u8::from((byte == b'\n') | ((byte == b'\r') & (next != b'\n')))
        });
        breaks += usize::from(sum);
    }
    breaks
}
