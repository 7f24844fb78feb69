//! Writes a skeleton and motion back as BVH text that parses to the same data.
//!
//! Values are written with Rust's shortest round-trip formatting, so `parse(write(x)) == x`
//! bit for bit. Indentation stops deepening past `MAX_INDENT` so that a 100,000-deep
//! hierarchy stays linear in size.

use std::io::{self, Write};

use crate::model::{Bvh, Skeleton};

const MAX_INDENT: usize = 32;

/// Writes `bvh` (skeleton and motion; warnings are not part of a file).
pub fn write(bvh: &Bvh, out: impl Write) -> io::Result<()> {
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
            for value in row {
                write!(out, "{separator}{value}")?;
                separator = " ";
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

/// The whole file as a string.
pub fn to_string(bvh: &Bvh) -> String {
    let mut bytes = Vec::new();
    // Writing to a Vec cannot fail.
    write(bvh, &mut bytes).expect("writing to memory");
    String::from_utf8(bytes).expect("the writer emits UTF-8")
}

/// Walks joints in stored (pre-)order with an explicit stack of open joints, putting each
/// End Site back between the same joints it stood between in the source.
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
        writeln!(out, "{keyword} {}", joint.name)?;
        indent(out, depth)?;
        out.write_all(b"{\n")?;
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
