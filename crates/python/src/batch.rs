//! `kinema.load_dir`: every BVH file under a folder (found as the library view finds them:
//! links followed, each folder once), parsed on worker threads with the GIL
//! released; a file that fails maps to its exception instead of raising.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use kinema_bvh::Bvh;
use kinema_core::import::ImportError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::motion::{Motion, translation_mode};

/// Loads every file, `workers` at a time, in file order.
fn load_all(files: &[PathBuf], workers: usize) -> Vec<Result<Bvh, ImportError>> {
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Option<Result<Bvh, ImportError>>>> =
        files.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..workers.clamp(1, files.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    let Some(path) = files.get(index) else { break };
                    let loaded = kinema_core::import::open(path).map(|imported| imported.bvh);
                    if let Ok(mut slot) = results[index].lock() {
                        *slot = Some(loaded);
                    }
                }
            });
        }
    });
    results
        .into_iter()
        .map(|slot| {
            let taken = slot.into_inner().ok().flatten();
            // Every index below `files.len()` was taken by one worker and filled.
            taken.unwrap_or_else(|| Err(ImportError::Io(std::io::Error::other("not loaded"))))
        })
        .collect()
}

/// `{path: Motion or exception}` for every `.bvh` under `path`, in sorted order.
#[pyfunction]
#[pyo3(signature = (path, workers = None, translation = "auto"))]
pub fn load_dir<'py>(
    py: Python<'py>,
    path: PathBuf,
    workers: Option<usize>,
    translation: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let mode = translation_mode(translation)?;
    // A folder that is not there is an error; one without BVH files is an empty result.
    std::fs::metadata(&path).map_err(|error| {
        pyo3::exceptions::PyOSError::new_err(format!("{}: {error}", path.display()))
    })?;
    let files = match kinema_core::scan::find_motion_files(std::slice::from_ref(&path)) {
        Ok(found) => {
            // A folder or entry that cannot be read is passed over, and said.
            let category = py.get_type::<pyo3::exceptions::PyRuntimeWarning>();
            for skipped in &found.skipped {
                let message =
                    std::ffi::CString::new(format!("skipped {skipped}").replace('\0', "?"))
                        .map_err(errors::value_error)?;
                PyErr::warn(py, &category, &message, 1)?;
            }
            found.files
        }
        Err(kinema_core::scan::ScanError::NoFiles(_)) => Vec::new(),
    };
    let workers =
        workers.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let loaded = py.detach(|| load_all(&files, workers));
    let results = PyDict::new(py);
    for (file, result) in files.iter().zip(loaded) {
        let shown = file.display().to_string();
        let value = match result {
            Ok(bvh) => {
                errors::warn_all(py, Some(&shown), bvh.warnings())?;
                match Motion::new(bvh, mode, Some(shown.clone())) {
                    Ok(motion) => Bound::new(py, motion)?.into_any(),
                    Err(error) => error.into_value(py).into_bound(py).into_any(),
                }
            }
            Err(error) => errors::import_error(py, Some(&shown), error)
                .into_value(py)
                .into_bound(py)
                .into_any(),
        };
        results.set_item(shown, value)?;
    }
    Ok(results)
}
