//! `kinema positions FILE --format npy -o OUT.npy`: every joint and End Site position of the
//! chosen frames as a NumPy array, float32 little-endian, shape `[frames, points, 3]`, with the
//! point names beside it (`OUT.json`, a list in the array's point order).
//!
//! How it works: frames are posed in chunks by a `PointSource` (on the CPU one at a time,
//! straight from the motion values with one reused pose, no per-frame cache; on the GPU a
//! few megabytes at a time) and written as they come, so a 100 MB file needs no memory
//! beyond its motion. The array goes to a temporary file beside the output,
//! renamed into place when complete: a failed or interrupted run leaves no partial `.npy`.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use kinema_core::files::PendingFile;

use super::point_source::PointSource;

/// The NPY format's version 1.0 header for a C-order float32 array of `shape`, padded so the
/// data starts on a 64-byte boundary, as the format asks.
pub fn header(shape: [usize; 3]) -> Vec<u8> {
    let dict = format!(
        "{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}, {}), }}",
        shape[0], shape[1], shape[2]
    );
    // magic (6) + version (2) + header length (2) + dict + padding + '\n'
    let unpadded = 10 + dict.len() + 1;
    let padding = unpadded.next_multiple_of(64) - unpadded;
    let header_len = dict.len() + padding + 1;
    let mut bytes = Vec::with_capacity(10 + header_len);
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    // `header_len` < 64 + a few numbers' digits: always fits in the u16 that v1.0 allows.
    bytes.extend_from_slice(&(header_len as u16).to_le_bytes());
    bytes.extend_from_slice(dict.as_bytes());
    bytes.extend(std::iter::repeat_n(b' ', padding));
    bytes.push(b'\n');
    bytes
}

/// Writes the positions of `frames` from `source` to `output` and the point names to
/// `output` with a `.json` extension; returns the names file's path.
pub fn write(
    output: &Path,
    names: &[String],
    source: &mut PointSource,
    frames: &[usize],
) -> anyhow::Result<PathBuf> {
    let names_path = output.with_extension("json");
    // Nothing partial stays behind if anything fails; the error says what went wrong.
    let (pending, file) = PendingFile::create(output)?;
    write_array(file, names.len(), source, frames)?;
    kinema_core::files::write_whole(&names_path, &serde_json::to_vec_pretty(names)?)?;
    pending.commit()?;
    Ok(names_path)
}

fn write_array(
    file: File,
    point_count: usize,
    source: &mut PointSource,
    frames: &[usize],
) -> anyhow::Result<()> {
    let mut out = BufWriter::new(file);
    out.write_all(&header([frames.len(), point_count, 3]))?;
    let mut positions = Vec::new();
    for chunk in frames.chunks(source.frames_per_chunk()) {
        source.positions(chunk, &mut positions)?;
        for position in &positions {
            for coordinate in position.to_array() {
                out.write_all(&coordinate.to_le_bytes())?;
            }
        }
    }
    out.flush()?;
    out.into_inner()
        .map_err(|error| error.into_error())?
        .sync_all()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_header_is_aligned_and_describes_the_array() {
        let bytes = header([10, 38, 3]);
        assert_eq!(bytes.len() % 64, 0);
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!(10 + len, bytes.len());
        let dict = std::str::from_utf8(&bytes[10..]).unwrap();
        assert!(
            dict.starts_with("{'descr': '<f4', 'fortran_order': False, 'shape': (10, 38, 3), }")
        );
        assert!(dict.ends_with('\n'));
    }
}
