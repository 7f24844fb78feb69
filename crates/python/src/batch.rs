//! `kinema.load_dir`: every BVH file under a folder, parsed on worker threads with the GIL
//! released; a file that fails maps to its exception instead of raising.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use kinema_bvh::{Bvh, LoadError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::motion::{Motion, translation_mode};

/// Every `.bvh` file under `root` (any depth), sorted; folders are walked with a stack, so
/// a deep tree cannot overflow ours.
fn bvh_files(root: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    let mut folders = vec![root.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder)? {
            let path = entry?.path();
            if path.is_dir() {
                folders.push(path);
            } else if path
                .extension()
                .is_some_and(|extension| extension.eq_ignore_ascii_case("bvh"))
            {
                files.push(path);
            }
        }
    }
    files.sort();
    Ok(files)
}

/// Loads every file, `workers` at a time, in file order.
fn load_all(files: &[PathBuf], workers: usize) -> Vec<Result<Bvh, LoadError>> {
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Option<Result<Bvh, LoadError>>>> =
        files.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..workers.clamp(1, files.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    let Some(path) = files.get(index) else { break };
                    let loaded = kinema_bvh::load(path);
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
            taken.unwrap_or_else(|| Err(LoadError::Io(std::io::Error::other("not loaded"))))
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
    let files = bvh_files(&path).map_err(|error| {
        pyo3::exceptions::PyOSError::new_err(format!("{}: {error}", path.display()))
    })?;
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
            Err(error) => errors::load_error(py, Some(&shown), error)
                .into_value(py)
                .into_bound(py)
                .into_any(),
        };
        results.set_item(shown, value)?;
    }
    Ok(results)
}
