//! BVH, Kinema's own model: the file is the motion, as kinema-bvh reads it. A BVH says
//! nothing of its units or axes (`analysis` guesses them) and brings no mesh.

use std::io::Read;
use std::sync::atomic::{AtomicU64, Ordering};

use kinema_bvh::LoadError;

use super::{Format, ImportError, Imported, Reading, SourceSpace};

/// The rest of an open BVH file, after the `head` already read from it.
pub(super) fn read(
    head: Vec<u8>,
    file: std::fs::File,
    reading: Reading,
) -> Result<Imported, ImportError> {
    let len = file.metadata().ok().map(|metadata| metadata.len());
    let whole = std::io::Cursor::new(head).chain(file);
    let bvh = match reading.progress {
        Some(counter) => {
            let counted = CountingReader {
                inner: whole,
                counter,
            };
            read_bvh(counted, len, reading.on_this_thread)?
        }
        None => read_bvh(whole, len, reading.on_this_thread)?,
    };
    Ok(imported(bvh))
}

fn read_bvh(
    reader: impl Read,
    len: Option<u64>,
    on_this_thread: bool,
) -> Result<kinema_bvh::Bvh, LoadError> {
    if on_this_thread {
        kinema_bvh::read_on_this_thread(reader, len)
    } else {
        kinema_bvh::read(reader, len)
    }
}

pub(super) fn from_bytes(bytes: &[u8]) -> Result<Imported, ImportError> {
    let bvh = kinema_bvh::parse(bytes).map_err(LoadError::from)?;
    Ok(imported(bvh))
}

fn imported(bvh: kinema_bvh::Bvh) -> Imported {
    Imported::motion(bvh, Format::Bvh, SourceSpace::default())
}

/// Counts the bytes that pass, for a progress bar.
struct CountingReader<'a, R> {
    inner: R,
    counter: &'a AtomicU64,
}

impl<R: Read> Read for CountingReader<'_, R> {
    fn read(&mut self, buffer: &mut [u8]) -> std::io::Result<usize> {
        let read = self.inner.read(buffer)?;
        self.counter.fetch_add(read as u64, Ordering::Relaxed);
        Ok(read)
    }
}
