//! The command line's tools for Python: `kinema.compare` and `Motion.convert`.

use kinema_core::analysis::compare::{Align, best_offset, compare as compare_motions};
use kinema_core::analysis::{Units, UpAxis, guess_up_axis};
use kinema_core::edit::{self, ConvertOptions, Lengths};
use kinema_core::pose::{PoseEvaluator, TranslationRule};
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

/// The keyword arguments of `Motion.convert`.
pub struct ConvertRequest {
    pub trim: Option<(i64, i64)>,
    pub fps: Option<f64>,
    pub scale: Option<f32>,
    pub units: Option<String>,
    pub up: Option<String>,
    pub translation: Option<String>,
    pub rename: Vec<(String, String)>,
}

fn option_error(name: &str, expected: &str, got: &str) -> PyErr {
    PyValueError::new_err(format!("{name}: expected {expected}, got {got:?}"))
}

/// An axis direction given by name to option `name` (`convert(up=)`, `fix(face=)`).
pub fn axis_option(name: &str, value: &str) -> PyResult<UpAxis> {
    UpAxis::from_name(value)
        .ok_or_else(|| option_error(name, "\"x\", \"-x\", \"y\", \"-y\", \"z\" or \"-z\"", value))
}

pub fn convert(py: Python<'_>, motion: &Motion, request: ConvertRequest) -> PyResult<Motion> {
    let lengths = match (request.scale, request.units.as_deref()) {
        (Some(_), Some(_)) => {
            return Err(PyValueError::new_err(
                "scale and units: give one or the other",
            ));
        }
        (Some(scale), None) => Lengths::Scale(scale),
        (None, Some(units)) => Lengths::Units(
            [
                Units::Meters,
                Units::Centimeters,
                Units::Millimeters,
                Units::Inches,
            ]
            .into_iter()
            .find(|known| known.name() == units)
            .ok_or_else(|| option_error("units", "\"m\", \"cm\", \"mm\" or \"in\"", units))?,
        ),
        (None, None) => Lengths::Unchanged,
    };
    let up = request
        .up
        .as_deref()
        .map(|name| axis_option("up", name))
        .transpose()?;
    let translation = match request.translation.as_deref() {
        None => None,
        Some("replace") => Some(TranslationRule::Replace),
        Some("add") => Some(TranslationRule::Add),
        Some(other) => return Err(option_error("translation", "\"replace\" or \"add\"", other)),
    };
    let trim = match request.trim {
        None => None,
        Some((start, end)) => match (usize::try_from(start), usize::try_from(end)) {
            (Ok(start), Ok(end)) => Some(start..end),
            _ => {
                return Err(PyValueError::new_err(format!(
                    "trim: expected (start, end) frame numbers from 0, got ({start}, {end})"
                )));
            }
        },
    };
    let options = ConvertOptions {
        trim,
        fps: request.fps,
        lengths,
        up,
        translation,
        renames: request.rename,
        ..ConvertOptions::default()
    };
    let converted = py
        .detach(|| edit::convert(&motion.bvh, &options))
        .map_err(errors::value_error)?;
    Motion::new(converted.bvh, converted.read_as, None)
}
