//! Parse errors: every one carries a 1-based line and column and says what was expected and
//! what was found, so a user can go straight to the spot.

use std::fmt;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{line}:{column}: {kind}")]
pub struct ParseError {
    pub line: usize,
    /// 1-based, in characters (a tab counts as one).
    pub column: usize,
    pub kind: ParseErrorKind,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParseErrorKind {
    #[error("expected {expected}, found {found}")]
    Unexpected {
        expected: &'static str,
        found: Found,
    },
    #[error("expected `}}` closing `{joint}` (opened at line {opened_line}), found end of file")]
    Unclosed { joint: String, opened_line: usize },
    #[error("expected a channel count from 0 to 6, found {found}")]
    ChannelCount { found: Found },
    #[error("`{joint}` has a second CHANNELS line; expected one per joint")]
    RepeatedChannels { joint: String },
    #[error("channel {channel} is listed twice for `{joint}`")]
    DuplicateChannel { joint: String, channel: String },
    #[error("expected a finite number that fits in 32 bits, found {found}")]
    NumberOutOfRange { found: Found },
}

/// What stood where something else was expected, ready to print.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Found {
    Token(String),
    EndOfLine,
    EndOfFile,
}

impl Found {
    /// Quotes a token, shortening it and escaping control characters so one error stays
    /// one readable line whatever the file holds.
    pub fn token(bytes: &[u8]) -> Found {
        const MAX_CHARS: usize = 40;
        let text = String::from_utf8_lossy(bytes);
        let mut shown: String = text
            .chars()
            .take(MAX_CHARS)
            .map(|c| {
                if c.is_control() {
                    c.escape_default().collect()
                } else {
                    c.to_string()
                }
            })
            .collect();
        if text.chars().count() > MAX_CHARS {
            shown.push('…');
        }
        Found::Token(shown)
    }
}

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Found::Token(text) => write!(f, "`{text}`"),
            Found::EndOfLine => f.write_str("end of line"),
            Found::EndOfFile => f.write_str("end of file"),
        }
    }
}

/// Reading a file can fail before parsing does.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("cannot read: {0}")]
    Io(#[from] std::io::Error),
    #[error(transparent)]
    Parse(#[from] ParseError),
}
