//! `Motion.fix`: `kinema fix` for Python, the same core fixes under the same rule for which
//! run (`FixOptions::or_safe_fixes`).

use kinema_bvh::Bvh;
use kinema_core::edit::{self, FixOptions};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::options::axis_option;

/// The fixed BVH and what changed: a dict per change (`fix`, `joint`, `first_frame`,
/// `last_frame`, `detail`; `joint` is "" for every joint). `face` is an axis name.
pub fn fix<'py>(
    py: Python<'py>,
    bvh: &Bvh,
    options: FixOptions,
    face: Option<&str>,
) -> PyResult<(Bvh, Vec<Bound<'py, PyDict>>)> {
    let face = face.map(|name| axis_option("face", name)).transpose()?;
    if options.keep_facing && !options.in_place {
        return Err(PyValueError::new_err(
            "keep_facing: only with in_place=True",
        ));
    }
    let options = FixOptions { face, ..options }.or_safe_fixes();
    let fixed = py
        .detach(|| edit::fix(bvh, &options))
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
    Ok((fixed.bvh, changes))
}
