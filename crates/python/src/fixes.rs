//! `Motion.fix`: `kinema fix` for Python, the same core fixes and the same rule for which
//! run: with none named, the safe ones (unroll, fill, despike); naming any runs only those.

use kinema_core::analysis::UpAxis;
use kinema_core::edit::{self, FixOptions};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::motion::Motion;

/// What the Python call asked for.
pub struct FixRequest {
    pub unroll: bool,
    pub fill: bool,
    pub despike: bool,
    pub in_place: bool,
    pub keep_facing: bool,
    pub ground: bool,
    pub face: Option<String>,
}

/// The fixed motion and what changed: a dict per change (`fix`, `joint`, `first_frame`,
/// `last_frame`, `detail`; `joint` is "" for every joint).
pub fn fix<'py>(
    py: Python<'py>,
    motion: &Motion,
    request: FixRequest,
) -> PyResult<(Motion, Vec<Bound<'py, PyDict>>)> {
    let face = match request.face.as_deref() {
        None => None,
        Some(name) => Some(UpAxis::from_name(name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "face: expected \"x\", \"-x\", \"y\", \"-y\", \"z\" or \"-z\", got {name:?}"
            ))
        })?),
    };
    if request.keep_facing && !request.in_place {
        return Err(PyValueError::new_err(
            "keep_facing: only with in_place=True",
        ));
    }
    let named = request.unroll || request.fill || request.despike;
    let placing = request.in_place || request.ground || face.is_some();
    let safe = !(named || placing);
    let options = FixOptions {
        unroll: request.unroll || safe,
        fill: request.fill || safe,
        despike: request.despike || safe,
        in_place: request.in_place,
        keep_facing: request.keep_facing,
        ground: request.ground,
        face,
    };
    let fixed = py
        .detach(|| edit::fix(&motion.bvh, &options))
        .map_err(errors::value_error)?;
    let changes = fixed
        .changes
        .iter()
        .map(|change| {
            let dict = PyDict::new(py);
            dict.set_item("fix", change.fix)?;
            dict.set_item("joint", &change.joint)?;
            dict.set_item("first_frame", *change.frames.start())?;
            dict.set_item("last_frame", *change.frames.end())?;
            dict.set_item("detail", &change.detail)?;
            Ok(dict)
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok((Motion::new(fixed.bvh, motion.mode, None)?, changes))
}
