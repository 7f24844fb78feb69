//! A byte cursor that knows its line: tokens, rest-of-line reads and error positions.
//!
//! Line breaks are LF, CRLF or a lone CR; each counts once.

use crate::error::{Found, ParseError, ParseErrorKind};
use crate::number::{is_space, token_end};

#[derive(Clone)]
pub(crate) struct Cursor<'a> {
    pub bytes: &'a [u8],
    pub pos: usize,
    /// 1-based line of `pos`.
    pub line: usize,
    /// Byte index where `line` starts.
    pub line_start: usize,
}

/// A token's bytes and where it starts.
#[derive(Clone, Copy)]
pub(crate) struct Token<'a> {
    pub text: &'a [u8],
    pub start: usize,
    pub line: usize,
    pub line_start: usize,
}

impl<'a> Cursor<'a> {
    pub fn new(bytes: &'a [u8]) -> Cursor<'a> {
        // A UTF-8 byte order mark is not part of the first keyword.
        let pos = if bytes.starts_with(b"\xEF\xBB\xBF") {
            3
        } else {
            0
        };
        Cursor {
            bytes,
            pos,
            line: 1,
            line_start: pos,
        }
    }

    pub fn at_end(&self) -> bool {
        self.pos >= self.bytes.len()
    }

    /// Skips whitespace and line breaks.
    pub fn skip_space(&mut self) {
        while let Some(&byte) = self.bytes.get(self.pos) {
            if !is_space(byte) {
                break;
            }
            self.pos += 1;
            let line_break =
                byte == b'\n' || (byte == b'\r' && self.bytes.get(self.pos) != Some(&b'\n'));
            if line_break {
                self.line += 1;
                self.line_start = self.pos;
            }
        }
    }

    /// Skips spaces and tabs but stops at a line break.
    pub fn skip_inline_space(&mut self) {
        while let Some(&byte) = self.bytes.get(self.pos) {
            if byte == b'\n' || byte == b'\r' || !is_space(byte) {
                break;
            }
            self.pos += 1;
        }
    }

    /// The next whitespace-delimited token, or `None` at end of input.
    pub fn token(&mut self) -> Option<Token<'a>> {
        self.skip_space();
        if self.at_end() {
            return None;
        }
        let start = self.pos;
        self.pos = token_end(self.bytes, start);
        Some(Token {
            text: &self.bytes[start..self.pos],
            start,
            line: self.line,
            line_start: self.line_start,
        })
    }

    /// The rest of the current line, trimmed, and where it starts. Consumes it, but not the
    /// line break.
    pub fn rest_of_line(&mut self) -> Token<'a> {
        self.skip_inline_space();
        let start = self.pos;
        while let Some(&byte) = self.bytes.get(self.pos) {
            if byte == b'\n' || byte == b'\r' {
                break;
            }
            self.pos += 1;
        }
        let mut end = self.pos;
        while end > start && is_space(self.bytes[end - 1]) {
            end -= 1;
        }
        Token {
            text: &self.bytes[start..end],
            start,
            line: self.line,
            line_start: self.line_start,
        }
    }

    /// An error at the current position (for "found end of file/line").
    pub fn error_here(&self, kind: ParseErrorKind) -> ParseError {
        ParseError {
            line: self.line,
            column: column(self.bytes, self.line_start, self.pos),
            kind,
        }
    }

    pub fn expected_here(&self, expected: &'static str) -> ParseError {
        let found = if self.at_end() {
            Found::EndOfFile
        } else {
            Found::EndOfLine
        };
        self.error_here(ParseErrorKind::Unexpected { expected, found })
    }
}

impl Token<'_> {
    pub fn error(&self, bytes: &[u8], kind: ParseErrorKind) -> ParseError {
        ParseError {
            line: self.line,
            column: column(bytes, self.line_start, self.start),
            kind,
        }
    }

    pub fn unexpected(&self, bytes: &[u8], expected: &'static str) -> ParseError {
        self.error(
            bytes,
            ParseErrorKind::Unexpected {
                expected,
                found: Found::token(self.text),
            },
        )
    }

    pub fn column(&self, bytes: &[u8]) -> usize {
        column(bytes, self.line_start, self.start)
    }

    pub fn is(&self, keyword: &str) -> bool {
        self.text.eq_ignore_ascii_case(keyword.as_bytes())
    }
}

/// 1-based column of `pos`, in characters from `line_start`.
pub(crate) fn column(bytes: &[u8], line_start: usize, pos: usize) -> usize {
    String::from_utf8_lossy(&bytes[line_start..pos.min(bytes.len())])
        .chars()
        .count()
        + 1
}
