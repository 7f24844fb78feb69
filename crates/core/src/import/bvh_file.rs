//! BVH, Kinema's own model: the file is the motion, as kinema-bvh reads it. A BVH says
//! nothing of its units or axes (`analysis` guesses them) and brings no mesh.

use std::io::Read;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use kinema_bvh::LoadError;

use super::{Format, ImportError, Imported, Reading, SourceSpace};

pub(super) fn open(path: &Path, reading: Reading) -> Result<Imported, ImportError> {
    let bvh = match reading.progress {
        Some(counter) => {
            let file = std::fs::File::open(path).map_err(LoadError::Io)?;
            let len = file.metadata().ok().map(|metadata| metadata.len());
            let counted = CountingReader {
                inner: file,
                counter,
            };
            kinema_bvh::read(counted, len)?
        }
        None if reading.on_this_thread => kinema_bvh::load_on_this_thread(path)?,
        None => kinema_bvh::load(path)?,
    };
    Ok(imported(bvh))
}

pub(super) fn from_bytes(bytes: &[u8]) -> Result<Imported, ImportError> {
    let bvh = kinema_bvh::parse(bytes).map_err(LoadError::from)?;
    Ok(imported(bvh))
}

fn imported(bvh: kinema_bvh::Bvh) -> Imported {
    Imported {
        bvh,
        format: Format::Bvh,
        source: SourceSpace::default(),
        character: None,
    }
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
