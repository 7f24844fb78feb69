//! Opening a BVH file for any front end: the parse result with its path, and errors and
//! warnings spelled the compiler way (`path:line:col: error: message`).

use std::fmt;
use std::path::{Path, PathBuf};

use kinema_bvh::{Bvh, LoadError, Warning};

/// A file that failed to open or parse.
#[derive(Debug, thiserror::Error)]
pub struct FileError {
    pub path: PathBuf,
    pub error: LoadError,
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = self.path.display();
        match &self.error {
            LoadError::Parse(error) => {
                write!(
                    f,
                    "{path}:{}:{}: error: {}",
                    error.line, error.column, error.kind
                )
            }
            LoadError::Io(error) => write!(f, "{path}: error: cannot read: {error}"),
        }
    }
}

pub fn open(path: &Path) -> Result<Bvh, FileError> {
    kinema_bvh::load(path).map_err(|error| FileError {
        path: path.to_owned(),
        error,
    })
}

/// `path:line:col: warning: message`.
pub fn warning_line(path: &Path, warning: &Warning) -> String {
    format!(
        "{}:{}:{}: warning: {}",
        path.display(),
        warning.line,
        warning.column,
        warning.kind
    )
}
