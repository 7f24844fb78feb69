//! Opening a motion file for any front end (a BVH, or a skinned and animated glTF read as
//! one): the parse result with its path, and errors and warnings spelled the compiler way
//! (`path:line:col: error: message`).

use std::fmt;
use std::path::{Path, PathBuf};

use kinema_bvh::{Bvh, LoadError, Warning};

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
    pub error: OpenError,
}

#[derive(Debug, thiserror::Error)]
pub enum OpenError {
    #[error(transparent)]
    Bvh(#[from] LoadError),
    #[error(transparent)]
    Gltf(#[from] kinema_core::gltf::GltfError),
}

/// Whether a path names a glTF file (`.glb`, `.gltf`, any case), which opens through
/// `kinema_core::gltf::import_file`.
pub fn is_gltf(path: &Path) -> bool {
    path.extension()
        .and_then(|extension| extension.to_str())
        .and_then(kinema_core::gltf::GltfFormat::from_extension)
        .is_some()
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = self.path.display();
        let error = match &self.error {
            OpenError::Bvh(error) => error,
            OpenError::Gltf(error) => return write!(f, "{path}: error: {error}"),
        };
        match error {
            LoadError::Parse(error) => {
                write!(
                    f,
                    "{path}:{}:{}: error: {}",
                    error.line(),
                    error.column(),
                    error.kind()
                )
            }
            LoadError::Io(error) => write!(f, "{path}: error: cannot read: {error}"),
            // Kinds added later print as the library words them.
            other => write!(f, "{path}: error: {other}"),
        }
    }
}

pub fn open(path: &Path) -> Result<Bvh, FileError> {
    open_with(path, |path| kinema_bvh::load(path))
}

/// `open` on the calling thread only (`kinema_bvh::load_on_this_thread`), for a library's
/// workers, which already keep every core busy.
pub fn open_on_this_thread(path: &Path) -> Result<Bvh, FileError> {
    open_with(path, |path| kinema_bvh::load_on_this_thread(path))
}

fn open_with(
    path: &Path,
    load_bvh: fn(&Path) -> Result<Bvh, kinema_bvh::LoadError>,
) -> Result<Bvh, FileError> {
    let opened = if is_gltf(path) {
        kinema_core::gltf::import_file(path).map_err(OpenError::from)
    } else {
        load_bvh(path).map_err(OpenError::from)
    };
    opened.map_err(|error| FileError {
        path: path.to_owned(),
        error,
    })
}

/// `path:line:col: warning: message`.
pub fn warning_line(path: &Path, warning: &Warning) -> String {
    warning.located(path.display())
}
