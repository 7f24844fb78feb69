//! `kinema.compare`: `kinema compare` for Python, MPJPE of one motion against another.

use kinema_core::analysis::compare::{Align, best_offset, compare as compare_motions};
use kinema_core::analysis::guess_up_axis;
use kinema_core::pose::PoseEvaluator;
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::motion::Motion;

fn evaluator(motion: &Motion) -> PyResult<PoseEvaluator> {
    PoseEvaluator::new(motion.bvh.skeleton(), motion.bvh.motion(), motion.mode)
        .map_err(errors::value_error)
}

/// MPJPE of `b` against `a`, as `kinema compare`: a dict of "mean", "max", "per_joint"
/// (name → mean error), "per_frame" (float32), "times" (float64, A's clock), "matched",
/// "unmatched_a", "unmatched_b" and "offset". `offset` is seconds (B's time = A's − offset)
/// or "auto", the best within ±2 s.
#[pyfunction]
#[pyo3(signature = (a, b, align = "none", offset = None))]
pub fn compare<'py>(
    py: Python<'py>,
    a: &Motion,
    b: &Motion,
    align: &str,
    offset: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let align = match align {
        "none" => Align::None,
        "root" => Align::Root,
        "yaw" => Align::Yaw,
        other => {
            return Err(PyValueError::new_err(format!(
                "align: expected \"none\", \"root\" or \"yaw\", got {other:?}"
            )));
        }
    };
    let (eval_a, eval_b) = (evaluator(a)?, evaluator(b)?);
    let up = guess_up_axis(&a.rig, a.bvh.motion(), a.mode);
    let offset = match offset {
        None => 0.0,
        Some(value) if value.extract::<String>().is_ok_and(|text| text == "auto") => {
            py.detach(|| best_offset(&eval_a, &eval_b, up, align, 2.0))
        }
        Some(value) => match value.extract::<f64>() {
            Ok(seconds) if seconds.is_finite() => seconds,
            _ => {
                return Err(PyValueError::new_err(
                    "offset: expected seconds or \"auto\"",
                ));
            }
        },
    };
    let result = py
        .detach(|| compare_motions(&eval_a, &eval_b, up, align, offset))
        .map_err(errors::value_error)?;
    let dict = PyDict::new(py);
    dict.set_item("mean", result.mean)?;
    dict.set_item("max", result.max)?;
    let per_joint = PyDict::new(py);
    for ((_, _, name), error) in result.matched.iter().zip(&result.per_joint) {
        per_joint.set_item(name, error)?;
    }
    dict.set_item("per_joint", per_joint)?;
    let errors: Vec<f32> = result.per_frame.iter().map(|row| row.2).collect();
    let times: Vec<f64> = result.per_frame.iter().map(|row| row.1).collect();
    dict.set_item("per_frame", errors.into_pyarray(py))?;
    dict.set_item("times", times.into_pyarray(py))?;
    let matched: Vec<&str> = result.matched.iter().map(|m| m.2.as_str()).collect();
    dict.set_item("matched", matched)?;
    dict.set_item("unmatched_a", result.unmatched_a)?;
    dict.set_item("unmatched_b", result.unmatched_b)?;
    dict.set_item("offset", offset)?;
    Ok(dict)
}
