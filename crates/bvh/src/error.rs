//! Parse errors: every one carries a 1-based line and column and says what was expected and
//! what was found, so a user can go straight to the spot.

use std::fmt;

/// Why a file did not parse, and where: `Display` prints `line:column: message`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{line}:{column}: {kind}")]
pub struct ParseError {
    pub(crate) line: usize,
    pub(crate) column: usize,
    pub(crate) kind: ParseErrorKind,
}

impl ParseError {
    /// The 1-based line of the offending text.
    pub fn line(&self) -> usize {
        self.line
    }

    /// The 1-based column, in characters (a tab counts as one).
    pub fn column(&self) -> usize {
        self.column
    }

    /// What was wrong there.
    pub fn kind(&self) -> &ParseErrorKind {
        &self.kind
    }
}

/// What was wrong. `#[non_exhaustive]`: a `match` on it needs a `_` arm, so that errors can
/// be told apart more finely later.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParseErrorKind {
    /// A joint's CHANNELS line after one of its JOINT or End Site blocks.
    #[error(
        "`{joint}` lists its CHANNELS after a child JOINT or End Site; expected CHANNELS before the joint's children"
    )]
    ChannelsAfterChildren {
        /// The joint whose CHANNELS line came late.
        joint: String,
    },
    /// Something other than what the grammar allows here.
    #[error("expected {expected}, found {found}")]
    Unexpected {
        /// What would have been read, in words (`` `{` ``, "a number").
        expected: &'static str,
        /// What stood there.
        found: Found,
    },
    /// The file ended inside a joint's block.
    #[error("expected `}}` closing `{joint}` (opened at line {opened_line}), found end of file")]
    Unclosed {
        /// The innermost open joint (or ``End Site of `<parent>` ``).
        joint: String,
        /// The line where it opened.
        opened_line: usize,
    },
    /// CHANNELS gave a count that is not 0 to 6.
    #[error("expected a channel count from 0 to 6, found {found}")]
    ChannelCount {
        /// The count as written.
        found: Found,
    },
    /// A joint block had a second CHANNELS line that could not be read as a nested joint.
    #[error("`{joint}` has a second CHANNELS line; expected one per joint")]
    RepeatedChannels {
        /// The joint's name.
        joint: String,
    },
    /// A CHANNELS line named a channel twice.
    #[error("channel {channel} is listed twice for `{joint}`")]
    DuplicateChannel {
        /// The joint's name.
        joint: String,
        /// The channel as written the second time.
        channel: String,
    },
    /// An OFFSET value is spelled as a number but is not finite or is beyond f32 range.
    #[error("expected a finite number that fits in 32 bits, found {found}")]
    NumberOutOfRange {
        /// The number as written.
        found: Found,
    },
}

/// What stood where something else was expected, ready to print. `#[non_exhaustive]`: a
/// `match` on it needs a `_` arm.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum Found {
    /// A token, quoted as printed: shortened to 40 characters and with control characters
    /// escaped.
    Token(String),
    /// The end of the line.
    EndOfLine,
    /// The end of the file.
    EndOfFile,
}

impl Found {
    /// Quotes a token, shortening it and escaping control characters so one error stays
    /// one readable line whatever the file holds.
    pub(crate) fn token(bytes: &[u8]) -> Found {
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

/// Why [`load`](crate::load) or [`read`](crate::read) failed: reading a file can fail before
/// parsing does. `#[non_exhaustive]`: a `match` on it needs a `_` arm.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The file could not be opened or read.
    #[error("cannot read: {0}")]
    Io(#[from] std::io::Error),
    /// The text did not parse.
    #[error(transparent)]
    Parse(#[from] ParseError),
}
