//! Files written whole or not at all: the data goes to a hidden name in the same directory
//! (so the final rename stays on one file system and is atomic), renamed over the real name
//! when complete, and removed when the writing fails, is cancelled or panics. A reader never
//! sees half a file, and a failed write leaves what was there. `kinema convert`, `fix`,
//! `positions -o x.npy`, every export and Python's `save` write this way.

use std::fs::File;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A file that takes its name only on `commit`.
#[derive(Debug)]
pub struct PendingFile {
    temp: PathBuf,
    path: PathBuf,
    committed: bool,
}

impl PendingFile {
    /// Creates `.NAME.kinema-PID-N.partial` beside `path` (the process id and a count keep
    /// two writers of one path apart, in two processes or two threads): an unwritable or
    /// missing directory fails here, before any work.
    pub fn create(path: &Path) -> io::Result<(PendingFile, File)> {
        static WRITES: AtomicUsize = AtomicUsize::new(0);
        let name = path
            .file_name()
            .ok_or_else(|| io::Error::other("the output path names no file"))?
            .to_string_lossy();
        let count = WRITES.fetch_add(1, Ordering::Relaxed);
        let temp = path.with_file_name(format!(
            ".{name}.kinema-{}-{count}.partial",
            std::process::id()
        ));
        let file = File::options().write(true).create_new(true).open(&temp)?;
        Ok((
            PendingFile {
                temp,
                path: path.to_owned(),
                committed: false,
            },
            file,
        ))
    }

    /// Where the data goes until `commit` (for a writer that opens it itself: ffmpeg).
    pub fn temp_path(&self) -> &Path {
        &self.temp
    }

    /// Moves the finished file to its name, replacing what was there.
    pub fn commit(mut self) -> io::Result<PathBuf> {
        std::fs::rename(&self.temp, &self.path)?;
        self.committed = true;
        Ok(self.path.clone())
    }
}

impl Drop for PendingFile {
    fn drop(&mut self) {
        if !self.committed {
            // Best effort: the writing already failed, and its error says why.
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Writes `bytes` to `path` whole or not at all.
pub fn write_whole(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let (pending, mut file) = PendingFile::create(path)?;
    file.write_all(bytes)?;
    file.sync_all()?;
    drop(file);
    pending.commit().map(drop)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        kinema_testkit::temp_scratch(&format!("files-{name}"))
    }

    #[test]
    fn the_file_appears_only_on_commit_and_a_dropped_one_leaves_nothing() {
        let dir = dir("commit");
        let path = dir.join("clip.gif");
        let (pending, mut file) = PendingFile::create(&path).unwrap();
        file.write_all(b"GIF89a").unwrap();
        drop(file);
        let names = kinema_testkit::file_names(&dir);
        assert_eq!(names.len(), 1);
        assert!(names[0].starts_with(".clip.gif.kinema-"), "{names:?}");
        assert!(!path.exists());
        assert_eq!(pending.commit().unwrap(), path);
        assert_eq!(kinema_testkit::file_names(&dir), ["clip.gif"]);
        assert_eq!(std::fs::read(&path).unwrap(), b"GIF89a");
        let (pending, _file) = PendingFile::create(&dir.join("other.mp4")).unwrap();
        drop(pending);
        assert_eq!(kinema_testkit::file_names(&dir), ["clip.gif"]);
        write_whole(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_directory_fails_at_once() {
        assert!(PendingFile::create(Path::new("/nonexistent-kinema-dir/clip.gif")).is_err());
        assert!(write_whole(Path::new("/nonexistent-kinema-dir/x.bvh"), b"x").is_err());
    }
}
