//! Writes a skeleton and motion back as BVH text that parses to the same data.
//!
//! Values are written with Rust's shortest round-trip formatting, so `parse(write(x)) == x`
//! bit for bit. Indentation stops deepening past `MAX_INDENT` so that a 100,000-deep
//! hierarchy stays linear in size.
//!
//! How it works: `check` first proves the data writable, so nothing is written for data that
//! would read back different (a name the parser would trim or cut, a joint out of pre-order,
//! a NaN); then the hierarchy is walked with an explicit stack. Every model `parse` returns
//! passes `check`.

use std::io::{self, Write};

use crate::model::{Bvh, ChannelKind, Skeleton};
use crate::number::is_space;

const MAX_INDENT: usize = 32;

/// Why a `Bvh` cannot be written as text that reads back the same. `#[non_exhaustive]`: a
/// `match` on it needs a `_` arm.
///
/// Every `Bvh` that [`parse`](crate::parse) returns is writable. The sizes that must agree
/// (values, frames, channels) and the frame time are invariants of [`Bvh`] and
/// [`Motion`](crate::Motion), so they need no error here.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// A joint's name is empty.
    #[error("joint {index} has an empty name")]
    EmptyName {
        /// The joint's index.
        index: usize,
    },
    /// A joint's name holds `\n` or `\r`.
    #[error("joint {index} `{name}` has a line break in its name")]
    LineBreakInName {
        /// The joint's index.
        index: usize,
        /// Its name.
        name: String,
    },
    /// A joint's name starts or ends with whitespace.
    #[error(
        "joint {index} `{name}` starts or ends with whitespace, which a reader drops from names"
    )]
    SpaceAroundName {
        /// The joint's index.
        index: usize,
        /// Its name.
        name: String,
    },
    /// The joints are not in pre-order: a joint's parent is not on the path the joints before
    /// it have opened.
    #[error(
        "joint {index} `{name}` does not follow its parent in pre-order (parents first, each \
         subtree contiguous)"
    )]
    OutOfOrder {
        /// The joint's index.
        index: usize,
        /// Its name.
        name: String,
    },
    /// An End Site's [`joints_before`](crate::EndSite::joints_before) does not put it inside
    /// its parent's subtree, or the End Sites are not in file order.
    #[error(
        "End Site {index} under joint {parent} does not stand inside its parent's subtree, in \
         file order"
    )]
    EndSiteOutOfPlace {
        /// The End Site's index.
        index: usize,
        /// Its parent's index.
        parent: usize,
    },
    /// A joint lists one channel kind twice.
    #[error("joint `{joint}` lists channel {channel} twice")]
    DuplicateChannel {
        /// The joint's name.
        joint: String,
        /// The repeated kind.
        channel: ChannelKind,
    },
    /// The channels do not use every motion column exactly once.
    #[error(
        "the channels' motion columns are not each of 0..{channel_count} once (joint `{joint}`)"
    )]
    MotionColumns {
        /// The first joint with a repeated column.
        joint: String,
        /// The channel count.
        channel_count: usize,
    },
    /// An OFFSET holds a NaN or an infinity.
    #[error("`{joint}` has a non-finite OFFSET")]
    NonFiniteOffset {
        /// The joint's name, or `<parent>_End` for an End Site.
        joint: String,
    },
    /// A motion value is a NaN or an infinity.
    #[error("frame {frame}, motion column {column} is {value}, not a finite number")]
    NonFiniteValue {
        /// The frame.
        frame: usize,
        /// The column within the frame.
        column: usize,
        /// The value.
        value: f32,
    },
}

/// Writes `bvh` as BVH text (skeleton and motion; warnings are not part of a file), with
/// values in shortest round-trip form, so that parsing the text gives `bvh` back bit for bit.
///
/// # Errors
///
/// Data that would not read back the same fails with `io::ErrorKind::InvalidInput` wrapping
/// a [`WriteError`], before anything is written. Errors of `out` are returned as they come.
pub fn write(bvh: &Bvh, out: impl Write) -> io::Result<()> {
    let columns = check(bvh).map_err(|error| io::Error::new(io::ErrorKind::InvalidInput, error))?;
    write_checked(bvh, &columns, out)
}

/// The whole file as a string: what [`write`](fn@write) writes.
///
/// # Errors
///
/// A [`WriteError`] when the data would not read back the same.
pub fn to_string(bvh: &Bvh) -> Result<String, WriteError> {
    let columns = check(bvh)?;
    let mut bytes = Vec::new();
    // Writing to a Vec cannot fail, and checked data writes whole.
    write_checked(bvh, &columns, &mut bytes).expect("writing checked data to memory");
    Ok(String::from_utf8(bytes).expect("the writer emits UTF-8"))
}

/// The motion column of each channel in written (file) order, when that is not simply
/// 0, 1, 2, ...
type Columns = Option<Vec<usize>>;

fn write_checked(bvh: &Bvh, columns: &Columns, out: impl Write) -> io::Result<()> {
    let mut out = io::BufWriter::new(out);
    out.write_all(b"HIERARCHY\n")?;
    write_hierarchy(&bvh.skeleton, &mut out)?;
    let motion = &bvh.motion;
    out.write_all(b"MOTION\n")?;
    writeln!(out, "Frames: {}", motion.frame_count)?;
    writeln!(out, "Frame Time: {}", motion.frame_time)?;
    if motion.channel_count > 0 {
        for row in motion.values.chunks_exact(motion.channel_count) {
            let mut separator = "";
            let mut put = |value: f32| {
                let result = write!(out, "{separator}{value}");
                separator = " ";
                result
            };
            match columns {
                None => row.iter().try_for_each(|&value| put(value))?,
                Some(columns) => columns.iter().try_for_each(|&column| put(row[column]))?,
            }
            out.write_all(b"\n")?;
        }
    } else {
        for _ in 0..motion.frame_count {
            out.write_all(b"\n")?;
        }
    }
    out.flush()
}

/// Whether a name reads back as itself from `ROOT name` / `JOINT name`: the parser takes the
/// rest of the line and trims whitespace (a final `{` is handled by the writer).
fn check_name(index: usize, name: &str) -> Result<(), WriteError> {
    let bytes = name.as_bytes();
    if bytes.is_empty() {
        return Err(WriteError::EmptyName { index });
    }
    let name = || name.to_owned();
    if bytes.iter().any(|&b| b == b'\n' || b == b'\r') {
        return Err(WriteError::LineBreakInName {
            index,
            name: name(),
        });
    }
    if is_space(bytes[0]) || is_space(bytes[bytes.len() - 1]) {
        return Err(WriteError::SpaceAroundName {
            index,
            name: name(),
        });
    }
    Ok(())
}

/// Everything that must hold for the written text to parse back to `bvh`; returns the motion
/// column order.
fn check(bvh: &Bvh) -> Result<Columns, WriteError> {
    let skeleton = &bvh.skeleton;
    for (index, joint) in skeleton.joints.iter().enumerate() {
        check_name(index, &joint.name)?;
        if !joint.offset.iter().all(|v| v.is_finite()) {
            return Err(WriteError::NonFiniteOffset {
                joint: joint.name.clone(),
            });
        }
        let mut listed = [false; ChannelKind::ALL.len()];
        for channel in &joint.channels {
            let seen = &mut listed[channel.kind as usize];
            if *seen {
                return Err(WriteError::DuplicateChannel {
                    joint: joint.name.clone(),
                    channel: channel.kind,
                });
            }
            *seen = true;
        }
    }
    // Before naming End Sites, which needs their parents in range.
    check_order(skeleton)?;
    let names = skeleton.end_site_names();
    for (site, name) in skeleton.end_sites.iter().zip(names) {
        if !site.offset.iter().all(|v| v.is_finite()) {
            return Err(WriteError::NonFiniteOffset { joint: name });
        }
    }
    let columns = check_columns(bvh)?;
    // Sizes and the frame time are invariants of `Bvh` and `Motion`: only values can be bad.
    let motion = &bvh.motion;
    if let Some(index) = motion.values.iter().position(|v| !v.is_finite()) {
        return Err(WriteError::NonFiniteValue {
            frame: index / motion.channel_count,
            column: index % motion.channel_count,
            value: motion.values[index],
        });
    }
    Ok(columns)
}

/// Joints in pre-order and End Sites in file order, each inside its parent's subtree: what
/// the writer's walk needs to put every node back under its own parent.
fn check_order(skeleton: &Skeleton) -> Result<(), WriteError> {
    let joints = &skeleton.joints;
    let mut open: Vec<usize> = Vec::new();
    // Pops down to `parent`; false if it is not on the open path.
    let close_to =
        |open: &mut Vec<usize>, parent: usize| match open.iter().rposition(|&j| j == parent) {
            Some(depth) => {
                open.truncate(depth + 1);
                true
            }
            None => false,
        };
    let mut sites = skeleton.end_sites.iter().enumerate().peekable();
    let mut previous_site = 0;
    for index in 0..=joints.len() {
        while let Some((site_index, site)) = sites.next_if(|(_, site)| site.joints_before <= index)
        {
            let in_order = site.joints_before >= previous_site;
            previous_site = site.joints_before;
            if !in_order || !close_to(&mut open, site.parent) {
                return Err(WriteError::EndSiteOutOfPlace {
                    index: site_index,
                    parent: site.parent,
                });
            }
        }
        let Some(joint) = joints.get(index) else {
            break;
        };
        match joint.parent {
            None => open.clear(),
            Some(parent) => {
                if !close_to(&mut open, parent) {
                    return Err(WriteError::OutOfOrder {
                        index,
                        name: joint.name.clone(),
                    });
                }
            }
        }
        open.push(index);
    }
    if let Some((index, site)) = sites.next() {
        return Err(WriteError::EndSiteOutOfPlace {
            index,
            parent: site.parent,
        });
    }
    Ok(())
}

/// The parser numbers motion columns in file order; data numbered otherwise is written with
/// each row reordered to match, which needs every column exactly once.
fn check_columns(bvh: &Bvh) -> Result<Columns, WriteError> {
    let skeleton = &bvh.skeleton;
    // The motion's channel count, as `Bvh` keeps them equal.
    let channel_count = skeleton.channel_count();
    let channels = || {
        skeleton
            .joints
            .iter()
            .flat_map(|joint| joint.channels.iter().map(move |c| (joint, c.motion_index)))
    };
    if channels().enumerate().all(|(n, (_, column))| n == column) {
        return Ok(None);
    }
    let mut seen = vec![false; channel_count];
    for (joint, column) in channels() {
        match seen.get_mut(column) {
            Some(seen) if !*seen => *seen = true,
            _ => {
                return Err(WriteError::MotionColumns {
                    joint: joint.name.clone(),
                    channel_count,
                });
            }
        }
    }
    Ok(Some(channels().map(|(_, column)| column).collect()))
}

/// Walks joints in stored (pre-)order with an explicit stack of open joints, putting each
/// End Site back between the same joints it stood between in the source. `check_order`
/// has made sure every parent is on the stack when its child comes.
fn write_hierarchy(skeleton: &Skeleton, out: &mut impl Write) -> io::Result<()> {
    let mut open: Vec<usize> = Vec::new();
    let mut sites = skeleton.end_sites.iter().peekable();
    for index in 0..=skeleton.joints.len() {
        while let Some(site) = sites.next_if(|site| site.joints_before <= index) {
            close_until(&mut open, Some(site.parent), out)?;
            let depth = open.len();
            indent(out, depth)?;
            out.write_all(b"End Site\n")?;
            indent(out, depth)?;
            out.write_all(b"{\n")?;
            indent(out, depth + 1)?;
            write_offset(out, site.offset)?;
            indent(out, depth)?;
            out.write_all(b"}\n")?;
        }
        let Some(joint) = skeleton.joints.get(index) else {
            break;
        };
        close_until(&mut open, joint.parent, out)?;
        let depth = open.len();
        indent(out, depth)?;
        let keyword = if joint.parent.is_none() {
            "ROOT"
        } else {
            "JOINT"
        };
        if joint.name.ends_with('{') {
            // On its own line the brace would be read as part of the name; after a space on
            // the name's line, the parser strips it and keeps the name's own `{`.
            writeln!(out, "{keyword} {} {{", joint.name)?;
        } else {
            writeln!(out, "{keyword} {}", joint.name)?;
            indent(out, depth)?;
            out.write_all(b"{\n")?;
        }
        indent(out, depth + 1)?;
        write_offset(out, joint.offset)?;
        indent(out, depth + 1)?;
        write!(out, "CHANNELS {}", joint.channels.len())?;
        for channel in &joint.channels {
            write!(out, " {}", channel.kind)?;
        }
        out.write_all(b"\n")?;
        open.push(index);
    }
    close_until(&mut open, None, out)
}

/// Closes open joints until `parent` is on top (or, for `None`, all of them).
fn close_until(
    open: &mut Vec<usize>,
    parent: Option<usize>,
    out: &mut impl Write,
) -> io::Result<()> {
    while let Some(&top) = open.last() {
        if Some(top) == parent {
            break;
        }
        open.pop();
        indent(out, open.len())?;
        out.write_all(b"}\n")?;
    }
    Ok(())
}

fn indent(out: &mut impl Write, depth: usize) -> io::Result<()> {
    const TABS: &[u8; MAX_INDENT] = &[b'\t'; MAX_INDENT];
    out.write_all(&TABS[..depth.min(MAX_INDENT)])
}

fn write_offset(out: &mut impl Write, offset: [f32; 3]) -> io::Result<()> {
    writeln!(out, "OFFSET {} {} {}", offset[0], offset[1], offset[2])
}
