//! `import kinema`: the parser, FK and tools of Kinema for Python, as NumPy arrays.
//!
//! The module is `kinema._kinema`; `python/kinema/__init__.py` re-exports it beside the
//! exception classes (defined in Python so that they pickle like any other). Long calls
//! release the GIL; every error is a Python exception, and pyo3 turns a Rust panic into one
//! too (`pyo3_runtime.PanicException`) instead of aborting the interpreter.

mod arrays;
mod batch;
mod build;
mod compare;
mod convert;
mod errors;
mod fixes;
mod motion;
mod options;

use pyo3::prelude::*;

#[pymodule]
fn _kinema(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    module.add_class::<motion::Motion>()?;
    module.add_function(wrap_pyfunction!(motion::load, module)?)?;
    module.add_function(wrap_pyfunction!(batch::load_dir, module)?)?;
    module.add_function(wrap_pyfunction!(compare::compare, module)?)?;
    Ok(())
}
