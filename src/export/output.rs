//! An output file that appears only when it is complete: written under a hidden name in the
//! same directory (so the final rename stays on one file system and is atomic), renamed when
//! the export succeeds, removed when it fails, is cancelled or panics.

use std::fs::File;
use std::path::{Path, PathBuf};

use super::ExportError;

pub struct PendingFile {
    temp: PathBuf,
    path: PathBuf,
    committed: bool,
}

impl PendingFile {
    /// Creates the hidden file beside `path`: an unwritable or missing directory fails here,
    /// before any frame is rendered.
    pub fn create(path: &Path) -> Result<(PendingFile, File), ExportError> {
        let name = path
            .file_name()
            .ok_or_else(|| ExportError::Output {
                path: path.to_owned(),
                error: std::io::Error::other("the output path names no file"),
            })?
            .to_string_lossy();
        // The process id keeps two exports to the same path from sharing a temporary file.
        let temp = path.with_file_name(format!(".{name}.kinema-{}.partial", std::process::id()));
        let file = File::create(&temp).map_err(|error| ExportError::Output {
            path: path.to_owned(),
            error,
        })?;
        let pending = PendingFile {
            temp,
            path: path.to_owned(),
            committed: false,
        };
        Ok((pending, file))
    }

    /// Where the data goes until `commit`.
    pub fn temp_path(&self) -> &Path {
        &self.temp
    }

    /// Moves the finished file to its name, replacing what was there.
    pub fn commit(mut self) -> Result<PathBuf, ExportError> {
        std::fs::rename(&self.temp, &self.path).map_err(|error| ExportError::Output {
            path: self.path.clone(),
            error,
        })?;
        self.committed = true;
        Ok(self.path.clone())
    }
}

impl Drop for PendingFile {
    fn drop(&mut self) {
        if !self.committed {
            // Best effort: the export already failed, and its error says why.
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use kinema_testkit::file_names as names;

    fn dir(name: &str) -> PathBuf {
        kinema_testkit::fresh_dir(
            std::env::temp_dir().join(format!("kinema-output-{name}-{}", std::process::id())),
        )
    }

    #[test]
    fn the_file_appears_only_on_commit() {
        let dir = dir("commit");
        let path = dir.join("clip.gif");
        let (pending, mut file) = PendingFile::create(&path).unwrap();
        std::io::Write::write_all(&mut file, b"GIF89a").unwrap();
        drop(file);
        assert_eq!(names(&dir).len(), 1);
        assert!(names(&dir)[0].starts_with(".clip.gif.kinema-"));
        assert!(!path.exists());
        assert_eq!(pending.commit().unwrap(), path);
        assert_eq!(names(&dir), ["clip.gif"]);
        assert_eq!(std::fs::read(&path).unwrap(), b"GIF89a");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_dropped_file_leaves_nothing() {
        let dir = dir("drop");
        let (pending, _file) = PendingFile::create(&dir.join("clip.mp4")).unwrap();
        drop(pending);
        assert!(names(&dir).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_directory_fails_at_once() {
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
