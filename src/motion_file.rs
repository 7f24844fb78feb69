//! A motion file as the app's front ends hold it: what `kinema_core::import` read from it
//! (any format, told by content), with its path, and errors and warnings spelled the
//! compiler way (`path:line:col: error: message`).

use std::fmt;
use std::path::{Path, PathBuf};

use kinema_bvh::{Bvh, LoadError, Warning};
use kinema_core::import::{self, ImportError, Imported, Reading};

/// A file's channel values: held in its `Bvh`, or let go once its evaluator had all it
/// draws from (a library tile: thousands of tiles hold no values twice; opening one reads
/// the file again).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ChannelValues {
    #[default]
    Held,
    /// The `Bvh` has the hierarchy and no frames; the character's evaluator has the motion.
    LetGo,
}

/// A loaded motion: where it came from (`None`: the embedded sample), the name shown for it,
/// what the parser read, and the parser's warnings spelled the compiler way.
#[derive(Debug, Clone)]
pub struct MotionFile {
    pub path: Option<PathBuf>,
    pub name: String,
    pub bvh: Bvh,
    /// `path:line:col: warning: message`, one per parser warning.
    pub warnings: Vec<String>,
    /// Whether `bvh` holds its channel values, or they were let go (a library tile).
    pub values: ChannelValues,
    /// The motion as opened, when this is it retargeted onto a rigged character: what the
    /// viewer goes back to (another character, none, the up axis chosen again).
    pub retargeted_from: Option<std::sync::Arc<MotionFile>>,
}

impl MotionFile {
    pub fn new(path: Option<PathBuf>, name: String, bvh: Bvh) -> MotionFile {
        let shown_path = path.clone().unwrap_or_else(|| PathBuf::from(&name));
        let warnings = bvh
            .warnings()
            .iter()
            .map(|warning| warning_line(&shown_path, warning))
            .collect();
        MotionFile {
            path,
            name,
            bvh,
            warnings,
            values: ChannelValues::Held,
            retargeted_from: None,
        }
    }

    /// The motion as opened: this one, or the one it was retargeted from.
    pub fn as_opened(&self) -> &MotionFile {
        self.retargeted_from.as_deref().unwrap_or(self)
    }

    /// Named after the file.
    pub fn from_path(path: PathBuf, bvh: Bvh) -> MotionFile {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |name| name.to_string_lossy().into_owned(),
        );
        MotionFile::new(Some(path), name, bvh)
    }
}

/// A file that failed to open or parse.
#[derive(Debug, thiserror::Error)]
pub struct FileError {
    pub path: PathBuf,
    pub error: ImportError,
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = self.path.display();
        match &self.error {
            ImportError::Bvh(LoadError::Parse(error)) => write!(
                f,
                "{path}:{}:{}: error: {}",
                error.line(),
                error.column(),
                error.kind()
            ),
            ImportError::Bvh(LoadError::Io(error)) | ImportError::Io(error) => {
                write!(f, "{path}: error: cannot read: {error}")
            }
            // Kinds added later print as the library words them.
            other => write!(f, "{path}: error: {other}"),
        }
    }
}

/// The motion in the file at `path`, whatever its format (`kinema_core::import`).
pub fn open(path: &Path) -> Result<Bvh, FileError> {
    open_reading(path, Reading::default()).map(|imported| imported.bvh)
}

/// `open` on the calling thread only, for a library's workers, which already keep every
/// core busy.
pub fn open_on_this_thread(path: &Path) -> Result<Bvh, FileError> {
    let reading = Reading {
        on_this_thread: true,
        ..Reading::default()
    };
    open_reading(path, reading).map(|imported| imported.bvh)
}

/// Everything the file at `path` holds, read as `reading` says, its error with its path.
pub fn open_reading(path: &Path, reading: Reading) -> Result<Imported, FileError> {
    import::open_reading(path, reading).map_err(|error| FileError {
        path: path.to_owned(),
        error,
    })
}

/// `path:line:col: warning: message`.
pub fn warning_line(path: &Path, warning: &Warning) -> String {
    warning.located(path.display())
}
