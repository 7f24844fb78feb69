//! How the Python API reads an option given by name (`up="z"`, `units="cm"`), and the one
//! error it raises for a value it does not know: a leaf the tools share.

use kinema_core::analysis::UpAxis;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `name: expected EXPECTED, got "VALUE"`, as a Python `ValueError`.
pub fn option_error(name: &str, expected: &str, got: &str) -> PyErr {
    PyValueError::new_err(format!("{name}: expected {expected}, got {got:?}"))
}

/// An axis direction given by name to option `name` (`convert(up=)`, `fix(face=)`).
pub fn axis_option(name: &str, value: &str) -> PyResult<UpAxis> {
    UpAxis::from_name(value)
        .ok_or_else(|| option_error(name, "\"x\", \"-x\", \"y\", \"-y\", \"z\" or \"-z\"", value))
}
