//! kinema-bvh: a fast, lenient reader and writer of BVH (Biovision Hierarchy) motion capture.
//!
//! ```
//! let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n \
//!             End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3\n";
//! let bvh = kinema_bvh::parse(text.as_bytes()).unwrap();
//! assert_eq!(bvh.skeleton.joints[0].name, "Hips");
//! assert_eq!(bvh.motion.frame(0), &[1.0, 2.0, 3.0]);
//! ```
//!
//! Every error carries a line and column ([`ParseError`]); what the parser recovers from is
//! reported as [`Warning`]s. Nothing recurses, nothing is sized by an unchecked header value,
//! and time is linear in the input.

mod cursor;
mod error;
mod header;
mod model;
mod motion;
mod number;
mod reader;
#[doc(hidden)]
pub mod synthetic;
mod writer;

pub use error::{Found, LoadError, ParseError, ParseErrorKind};
pub use model::{
    Axis, Bvh, Channel, ChannelKind, EndSite, Joint, Motion, Skeleton, Warning, WarningKind,
};
pub use reader::{load, read, read_in_chunks};
pub use writer::{to_string, write};

use motion::{ChunkStart, finish_motion, plausible_value_count, scan_values_parallel};

/// Parses a whole BVH file held in memory. Large motion sections use two threads.
pub fn parse(bytes: &[u8]) -> Result<Bvh, ParseError> {
    parse_with_threads(bytes, true)
}

/// `parse` on the calling thread only, to measure one core.
#[doc(hidden)]
pub fn parse_single_threaded(bytes: &[u8]) -> Result<Bvh, ParseError> {
    parse_with_threads(bytes, false)
}

fn parse_with_threads(bytes: &[u8], allow_threads: bool) -> Result<Bvh, ParseError> {
    let header = header::parse_header(bytes)?;
    let mut warnings = header.warnings;
    let skeleton = header.skeleton;
    let channel_count = skeleton.channel_count();
    let Some(motion_header) = header.motion else {
        return Ok(Bvh {
            skeleton,
            motion: Motion::empty(channel_count),
            warnings,
        });
    };
    let data = &bytes[motion_header.data_start..];
    let mut values = Vec::with_capacity(plausible_value_count(
        motion_header.declared_frames,
        channel_count,
        data.len() as u64,
    ));
    let start = ChunkStart {
        line: motion_header.data_line,
        line_start: 0,
    };
    let last_line = scan_values_parallel(data, start, &mut values, allow_threads)?;
    let motion = finish_motion(
        &motion_header,
        channel_count,
        values,
        last_line,
        &mut warnings,
    );
    Ok(Bvh {
        skeleton,
        motion,
        warnings,
    })
}
