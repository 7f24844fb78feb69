//! The embedded sample, and loading files on a background thread with progress.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, mpsc};

use kinema_bvh::Bvh;
use kinema_core::import::{ImportError, Reading};

use crate::motion_file::{FileError, MotionFile};

/// The embedded sample: a short CMU clip (see assets/sample/SOURCE.md).
pub const SAMPLE_NAME: &str = "jumping_jacks.bvh (sample)";
pub const SAMPLE_BVH: &[u8] = include_bytes!("../../../assets/sample/jumping_jacks.bvh");

/// The embedded sample as a motion file.
pub fn sample() -> MotionFile {
    // The sample is a corpus file the tests parse; it cannot fail.
    let bvh = kinema_bvh::parse(SAMPLE_BVH).expect("the embedded sample parses");
    MotionFile::new(None, SAMPLE_NAME.to_owned(), bvh)
}

/// What a file read: its motion, and what the reader said of it (no animation, say).
pub struct Loaded {
    pub bvh: Bvh,
    pub notes: Vec<String>,
}

/// A file being read on a background thread.
pub struct Loading {
    pub path: PathBuf,
    pub bytes_read: Arc<AtomicU64>,
    pub total_bytes: u64,
    receiver: mpsc::Receiver<Result<Loaded, FileError>>,
    finished: Option<Result<Loaded, FileError>>,
}

impl Loading {
    /// Starts reading `path`; `wake` runs when the result is ready (to wake the event loop).
    pub fn start(path: PathBuf, wake: impl Fn() + Send + 'static) -> Loading {
        let bytes_read = Arc::new(AtomicU64::new(0));
        let total_bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        let (sender, receiver) = mpsc::channel();
        let counter = Arc::clone(&bytes_read);
        let thread_path = path.clone();
        std::thread::spawn(move || {
            let loaded = load_counting(&thread_path, counter);
            // The viewer may have closed meanwhile; then nobody needs the result.
            let _ = sender.send(loaded);
            wake();
        });
        Loading {
            path,
            bytes_read,
            total_bytes,
            receiver,
            finished: None,
        }
    }

    /// Whether the result is in, checking without waiting.
    pub fn poll(&mut self) -> bool {
        if self.finished.is_none() {
            match self.receiver.try_recv() {
                Ok(result) => self.finished = Some(result),
                Err(mpsc::TryRecvError::Empty) => {}
                Err(mpsc::TryRecvError::Disconnected) => {
                    self.finished = Some(Err(FileError {
                        path: self.path.clone(),
                        error: ImportError::Io(std::io::Error::other("the loading thread stopped")),
                    }))
                }
            }
        }
        self.finished.is_some()
    }

    /// The result, once `poll` has returned true.
    pub fn take(self) -> Option<Result<Loaded, FileError>> {
        self.finished
    }

    /// 0 to 1.
    pub fn progress(&self) -> f32 {
        if self.total_bytes == 0 {
            return 0.0;
        }
        (self.bytes_read.load(Ordering::Relaxed) as f64 / self.total_bytes as f64).min(1.0) as f32
    }
}

fn load_counting(path: &Path, counter: Arc<AtomicU64>) -> Result<Loaded, FileError> {
    let reading = Reading {
        progress: Some(&counter),
        ..Reading::default()
    };
    let imported = crate::motion_file::open_reading(path, reading)?;
    let name = path
        .file_name()
        .unwrap_or(path.as_os_str())
        .to_string_lossy();
    Ok(Loaded {
        bvh: imported.bvh,
        notes: (imported.notes.iter())
            .map(|note| format!("{name}: {note}"))
            .collect(),
    })
}
