//! Streaming reads: a file is parsed from a few fixed-size buffers, so peak memory is the
//! motion values plus those buffers, never the whole text.
//!
//! How it works: bytes are read until the buffer holds the complete header (a parse that
//! runs into the end of a partial buffer reads more, doubling, so header time stays linear).
//! Then each buffer is cut at its last complete line break, scanned, and the partial line is
//! carried into the next read.

use std::fs::File;
use std::io::Read;
use std::path::Path;

use crate::error::{Found, LoadError, ParseErrorKind};
use crate::header::{Header, parse_header};
use crate::model::{Bvh, Motion};
use crate::motion::{MotionBuilder, after_last_line_break};

const FIRST_READ_BYTES: usize = 64 * 1024;
const MOTION_READ_BYTES: usize = 8 * 1024 * 1024;

/// Reads and parses a BVH file from disk, streaming: peak memory is the motion values and a
/// few buffers, not the file.
///
/// # Errors
///
/// [`LoadError::Io`] when the file cannot be opened or read; [`LoadError::Parse`] as
/// [`parse`](crate::parse) gives it.
pub fn load(path: impl AsRef<Path>) -> Result<Bvh, LoadError> {
    load_file(path.as_ref(), true)
}

/// [`load`] on the calling thread only, for callers that already load several files at
/// once, one per core (a library): a second thread per file would only contend with them.
///
/// # Errors
///
/// As [`load`].
pub fn load_on_this_thread(path: impl AsRef<Path>) -> Result<Bvh, LoadError> {
    load_file(path.as_ref(), false)
}

/// [`read`] on the calling thread only, as [`load_on_this_thread`] is [`load`]: for a
/// caller that has the file open already (it read the first bytes to tell the format).
///
/// # Errors
///
/// As [`read`].
pub fn read_on_this_thread(reader: impl Read, len: Option<u64>) -> Result<Bvh, LoadError> {
    read_chunked(reader, len, FIRST_READ_BYTES, MOTION_READ_BYTES, false)
}

/// `path` streamed in the usual buffer sizes, its length sizing the motion buffer.
fn load_file(path: &Path, allow_threads: bool) -> Result<Bvh, LoadError> {
    let file = File::open(path)?;
    let len = file.metadata().ok().map(|metadata| metadata.len());
    read_chunked(
        file,
        len,
        FIRST_READ_BYTES,
        MOTION_READ_BYTES,
        allow_threads,
    )
}

/// Parses a BVH stream. `len`, when known, only sizes the motion buffer up front.
///
/// # Errors
///
/// [`LoadError::Io`] when reading fails; [`LoadError::Parse`] as [`parse`](crate::parse)
/// gives it, at the same line and column.
pub fn read(reader: impl Read, len: Option<u64>) -> Result<Bvh, LoadError> {
    read_in_chunks(reader, len, FIRST_READ_BYTES, MOTION_READ_BYTES)
}

/// [`read`] with chosen buffer sizes, so tests can put chunk boundaries anywhere.
///
/// # Errors
///
/// As [`read`], whatever the sizes.
#[doc(hidden)]
pub fn read_in_chunks(
    reader: impl Read,
    len: Option<u64>,
    first_read_bytes: usize,
    motion_read_bytes: usize,
) -> Result<Bvh, LoadError> {
    read_chunked(reader, len, first_read_bytes, motion_read_bytes, true)
}

/// `read_in_chunks`; `allow_threads`: a large chunk's values may be scanned on two threads.
fn read_chunked(
    mut reader: impl Read,
    len: Option<u64>,
    first_read_bytes: usize,
    motion_read_bytes: usize,
    allow_threads: bool,
) -> Result<Bvh, LoadError> {
    let first_read_bytes = first_read_bytes.max(1);
    let motion_read_bytes = motion_read_bytes.max(1);
    let mut buffer = Vec::new();
    let mut at_end = fill(&mut reader, &mut buffer, first_read_bytes)?;
    let (header, header_end) = loop {
        let usable = if at_end {
            buffer.len()
        } else {
            after_last_line_break(&buffer).unwrap_or(0)
        };
        match parse_header(&buffer[..usable]) {
            // A hierarchy that seems to end the file may only end this buffer.
            Ok(header) if header.motion.is_none() && !at_end => {
                let more = buffer.len().max(first_read_bytes);
                at_end = fill(&mut reader, &mut buffer, more)?;
            }
            Ok(header) => break (header, usable),
            Err(error) if !at_end && ran_out(&error.error.kind) => {
                let more = buffer.len().max(first_read_bytes);
                at_end = fill(&mut reader, &mut buffer, more)?;
            }
            Err(error) => return Err(error.first().into()),
        }
    };
    let Header {
        skeleton,
        mut warnings,
        motion: motion_header,
        implicit_joint_error,
    } = header;
    let channel_count = skeleton.channel_count();
    let Some(motion_header) = motion_header else {
        // Implicit joints need motion rows to prove them.
        if let Some(error) = implicit_joint_error {
            return Err(error.into());
        }
        return Ok(Bvh {
            skeleton,
            motion: Motion::empty(channel_count),
            warnings,
        });
    };

    let data_bytes = len.map_or(0, |len| len.saturating_sub(motion_header.data_start as u64));
    let mut builder = MotionBuilder::new(
        &motion_header,
        channel_count,
        implicit_joint_error,
        data_bytes,
    );
    // What was read past the header but not yet scanned.
    buffer.drain(..motion_header.data_start.min(header_end));
    loop {
        if !at_end && buffer.len() < motion_read_bytes {
            at_end = fill(&mut reader, &mut buffer, motion_read_bytes)?;
        }
        let usable = if at_end {
            buffer.len()
        } else {
            match after_last_line_break(&buffer) {
                Some(usable) => usable,
                // One line longer than the buffer: read on until it ends.
                None => {
                    let more = buffer.len().max(motion_read_bytes);
                    at_end = fill(&mut reader, &mut buffer, more)?;
                    continue;
                }
            }
        };
        builder.feed(&buffer[..usable], allow_threads)?;
        buffer.drain(..usable);
        if at_end {
            break;
        }
    }
    let motion = builder.finish(&mut warnings)?;
    Ok(Bvh {
        skeleton,
        motion,
        warnings,
    })
}

/// Whether a header error came from the buffer ending rather than from the text.
fn ran_out(kind: &ParseErrorKind) -> bool {
    match kind {
        ParseErrorKind::Unclosed { .. } => true,
        ParseErrorKind::Unexpected { found, .. } => *found == Found::EndOfFile,
        _ => false,
    }
}

/// Appends up to `want` bytes; returns whether the stream has ended. Reads into the
/// buffer's spare room without zeroing it first: a library opens thousands of files, each
/// far smaller than the motion buffer's 8 MB.
fn fill(reader: &mut impl Read, buffer: &mut Vec<u8>, want: usize) -> std::io::Result<bool> {
    let want = want as u64;
    let read = reader.by_ref().take(want).read_to_end(buffer)?;
    Ok((read as u64) < want)
}
