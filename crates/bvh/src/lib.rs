//! kinema-bvh: a fast, lenient reader and writer of BVH (Biovision Hierarchy) motion capture.
//!
//! ```
//! let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n \
//!             End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3\n";
//! let bvh = kinema_bvh::parse(text.as_bytes())?;
//! let hips = &bvh.skeleton().joints()[0];
//! assert_eq!(hips.name(), "Hips");
//! assert_eq!(hips.channels()[2].kind(), kinema_bvh::ChannelKind::Zposition);
//! assert_eq!(bvh.motion().frame(0), Some(&[1.0, 2.0, 3.0][..]));
//! assert_eq!(bvh.motion().frame(1), None);
//! assert!(bvh.warnings().is_empty());
//! # Ok::<(), kinema_bvh::ParseError>(())
//! ```
//!
//! Every error carries a line and column ([`ParseError`]); what the parser recovers from is
//! reported as [`Warning`]s. Nothing recurses, nothing is sized by an unchecked header value,
//! and time is linear in the input. [`write`](fn@write) and [`to_string`] put a [`Bvh`] back as text
//! that parses to the same data.
//!
//! The model's fields are private: [`Skeleton`], [`Motion`] and [`Bvh`] state invariants
//! (parents before children, whole frames of the channel count, ...) that the parser keeps
//! and their constructors check, so no accessor panics. No public function of this crate
//! panics.
#![warn(missing_docs)]

mod cursor;
mod error;
mod header;
mod lenient;
mod model;
mod motion;
mod motion_header;
mod number;
#[cfg(target_arch = "x86_64")]
mod number_sse;
mod reader;
#[cfg(target_arch = "x86_64")]
mod scan_avx512;
mod scan_position;
mod scan_scalar;
mod trailing;
mod value_buffer;
mod warning;
mod whitespace;
mod writer;

pub use error::{Found, LoadError, ParseError, ParseErrorKind};
pub use model::{Axis, Bvh, Channel, ChannelKind, EndSite, Joint, ModelError, Motion, Skeleton};
pub use reader::{load, load_on_this_thread, read, read_in_chunks, read_on_this_thread};
pub use warning::{Warning, WarningKind};
pub use writer::{WriteError, to_string, write};

use motion::MotionBuilder;

/// The README's example, run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

/// Parses a whole BVH file held in memory. Large motion sections use two threads.
///
/// # Errors
///
/// A [`ParseError`] at the first line and column the parser cannot read past; what it can
/// read past is in [`Bvh::warnings`] instead.
pub fn parse(bytes: &[u8]) -> Result<Bvh, ParseError> {
    parse_with_threads(bytes, true)
}

/// [`parse`] on the calling thread only, to measure one core.
///
/// # Errors
///
/// As [`parse`].
#[doc(hidden)]
pub fn parse_single_threaded(bytes: &[u8]) -> Result<Bvh, ParseError> {
    parse_with_threads(bytes, false)
}

fn parse_with_threads(bytes: &[u8], allow_threads: bool) -> Result<Bvh, ParseError> {
    let header = header::parse_header(bytes).map_err(header::HeaderError::first)?;
    let mut warnings = header.warnings;
    let skeleton = header.skeleton;
    let channel_count = skeleton.channel_count();
    let Some(motion_header) = header.motion else {
        // Implicit joints need motion rows to prove them.
        if let Some(error) = header.implicit_joint_error {
            return Err(error);
        }
        return Ok(Bvh {
            skeleton,
            motion: Motion::empty(channel_count),
            warnings,
        });
    };
    let data = &bytes[motion_header.data_start..];
    let mut builder = MotionBuilder::new(
        &motion_header,
        channel_count,
        header.implicit_joint_error,
        data.len() as u64,
    );
    builder.feed(data, allow_threads)?;
    let motion = builder.finish(&mut warnings)?;
    Ok(Bvh {
        skeleton,
        motion,
        warnings,
    })
}
