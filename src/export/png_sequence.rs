//! A directory of numbered PNG files, `frame_00000.png`…: what `kinema render --frames A..B
//! -o DIR` has always written. Each file appears complete (written under a hidden name, then
//! renamed); an export that fails or is cancelled removes the files it wrote, and the
//! directory when it made it.

use std::path::{Path, PathBuf};

use super::output::PendingFile;
use super::{ExportError, FrameSink};
use crate::render::offscreen::Image;

pub struct PngSequence {
    dir: PathBuf,
    /// The number in the first file's name (the first motion frame, for `--frames`).
    next_number: usize,
    written: Vec<PathBuf>,
    created_dir: bool,
    finished: bool,
}

impl PngSequence {
    /// Creates `dir` if it is not there.
    pub fn create(dir: &Path, first_number: usize) -> Result<PngSequence, ExportError> {
        let created_dir = !dir.is_dir();
        std::fs::create_dir_all(dir).map_err(|error| ExportError::Output {
            path: dir.to_owned(),
            error,
        })?;
        Ok(PngSequence {
            dir: dir.to_owned(),
            next_number: first_number,
            written: Vec::new(),
            created_dir,
            finished: false,
        })
    }
}

impl FrameSink for PngSequence {
    fn frame(&mut self, image: &Image) -> Result<(), ExportError> {
        let path = self.dir.join(format!("frame_{:05}.png", self.next_number));
        let (pending, file) = PendingFile::create(&path)?;
        // The file is reopened by name below; this handle only proved the directory writable.
        drop(file);
        image
            .save_png(pending.temp_path())
            .map_err(|error| ExportError::Output {
                path: path.clone(),
                error,
            })?;
        self.written.push(pending.commit()?);
        self.next_number += 1;
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> Result<(), ExportError> {
        self.finished = true;
        Ok(())
    }
}

impl Drop for PngSequence {
    fn drop(&mut self) {
        if self.finished {
            return;
        }
        // Best effort: the export already failed, and its error says why.
        for path in &self.written {
            let _ = std::fs::remove_file(path);
        }
        if self.created_dir {
            // Only succeeds when empty: files someone else put there stay.
            let _ = std::fs::remove_dir(&self.dir);
        }
    }
}
