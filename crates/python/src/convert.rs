//! `Motion.convert`: `kinema convert` for Python, its keyword arguments read into the core's
//! `ConvertOptions`.

use kinema_bvh::Bvh;
use kinema_core::analysis::Units;
use kinema_core::edit::{self, ConvertOptions, Lengths};
use kinema_core::pose::{TranslationMode, TranslationRule};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors;
use crate::options::{axis_option, option_error};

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

/// `bvh` converted as `request` asks, with the translation rule it is now read under.
pub fn convert(
    py: Python<'_>,
    bvh: &Bvh,
    request: ConvertRequest,
) -> PyResult<(Bvh, TranslationMode)> {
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
        .detach(|| edit::convert(bvh, &options))
        .map_err(errors::value_error)?;
    Ok((converted.bvh, converted.read_as))
}
