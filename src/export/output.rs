//! An export's output file, appearing only when it is complete: `kinema_core::files`'
//! `PendingFile`, its errors named after the export's path.

use std::fs::File;
use std::path::{Path, PathBuf};

use super::ExportError;

pub struct PendingFile(kinema_core::files::PendingFile, PathBuf);

impl PendingFile {
    /// Creates the hidden file beside `path`: an unwritable or missing directory fails here,
    /// before any frame is rendered.
    pub fn create(path: &Path) -> Result<(PendingFile, File), ExportError> {
        let (pending, file) =
            kinema_core::files::PendingFile::create(path).map_err(|error| ExportError::Output {
                path: path.to_owned(),
                error,
            })?;
        Ok((PendingFile(pending, path.to_owned()), file))
    }

    /// Where the data goes until `commit`.
    pub fn temp_path(&self) -> &Path {
        self.0.temp_path()
    }

    /// Moves the finished file to its name, replacing what was there.
    pub fn commit(self) -> Result<PathBuf, ExportError> {
        let PendingFile(pending, path) = self;
        pending
            .commit()
            .map_err(|error| ExportError::Output { path, error })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_directory_fails_at_once_naming_the_path() {
        let error = PendingFile::create(Path::new("/nonexistent-kinema-dir/clip.gif"))
            .err()
            .unwrap();
        assert!(
            error
                .to_string()
                .contains("/nonexistent-kinema-dir/clip.gif"),
            "{error}"
        );
    }
}
