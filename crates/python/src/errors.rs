//! Errors and warnings as Python sees them: `kinema.ParseError` (a `ValueError` with `line`,
//! `column` and `path`) and `kinema.ParseWarning`, both defined in `kinema/_errors.py`.

use std::ffi::CString;

use kinema_bvh::{LoadError, ParseError, Warning};
use kinema_core::import::ImportError;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;

/// The CLI's spelling of a place in a file: `path:line:col`.
fn place(path: &str, line: usize, column: usize) -> String {
    format!("{path}:{line}:{column}")
}

/// `kinema.ParseError(message, line, column, path)`.
pub fn parse_error(py: Python<'_>, path: Option<&str>, error: &ParseError) -> PyErr {
    let shown = path.unwrap_or("<bytes>");
    let message = format!(
        "{}: error: {}",
        place(shown, error.line(), error.column()),
        error.kind()
    );
    let made = py
        .import("kinema._errors")
        .and_then(|errors| errors.getattr("ParseError"))
        .and_then(|class| class.call1((message, error.line(), error.column(), path)));
    match made {
        Ok(instance) => PyErr::from_value(instance),
        Err(failure) => failure,
    }
}

/// A load failure: `ParseError` for bad text, `OSError` (`FileNotFoundError` where it fits)
/// for a file that cannot be read.
pub fn load_error(py: Python<'_>, path: Option<&str>, error: LoadError) -> PyErr {
    match error {
        LoadError::Parse(error) => parse_error(py, path, &error),
        LoadError::Io(error) => {
            let message = format!("{}: cannot read: {error}", path.unwrap_or("<bytes>"));
            if error.kind() == std::io::ErrorKind::NotFound {
                PyFileNotFoundError::new_err(message)
            } else {
                PyOSError::new_err(message)
            }
        }
        other => PyValueError::new_err(format!("{}: {other}", path.unwrap_or("<bytes>"))),
    }
}

/// An open failure of any format: a BVH's as `load_error`, a file that cannot be read as
/// `OSError`, anything else (a glTF Kinema cannot read, a format it does not know) as
/// `ValueError`, each with the path first.
pub fn import_error(py: Python<'_>, path: Option<&str>, error: ImportError) -> PyErr {
    match error {
        ImportError::Bvh(error) => load_error(py, path, error),
        ImportError::Io(error) => load_error(py, path, LoadError::Io(error)),
        other => PyValueError::new_err(format!("{}: error: {other}", path.unwrap_or("<bytes>"))),
    }
}

/// Each parser warning through Python's `warnings`, as `kinema.ParseWarning`.
pub fn warn_all(py: Python<'_>, path: Option<&str>, warnings: &[Warning]) -> PyResult<()> {
    if warnings.is_empty() {
        return Ok(());
    }
    let category = py.import("kinema._errors")?.getattr("ParseWarning")?;
    let shown = path.unwrap_or("<bytes>");
    for warning in warnings {
        let message = warning.located(shown);
        // A NUL cannot come from the parser's words, but a path may hold one in theory.
        let message = CString::new(message.replace('\0', "?"))
            .map_err(|error| PyValueError::new_err(error.to_string()))?;
        PyErr::warn(py, &category, &message, 2)?;
    }
    Ok(())
}

/// Any displayable error as a `ValueError`.
pub fn value_error(error: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(error.to_string())
}
