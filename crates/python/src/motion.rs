//! `kinema.Motion` and `kinema.load`: a parsed BVH file with its rig, and the arrays a
//! NumPy user asks of it.

use std::path::PathBuf;
use std::sync::OnceLock;

use kinema_bvh::{Axis, Bvh};
use kinema_core::analysis::{self, stature};
use kinema_core::pose::{Pose, PoseEvaluator, Rig, Sampling, TranslationMode, Wrap};
use numpy::ndarray::{Array, ArrayView2, IxDyn};
use numpy::{IntoPyArray, PyArray2, PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};

use crate::arrays::{self, RotationLayout};
use crate::{build, convert, errors, fixes};

/// A BVH motion: its skeleton, channel values and how to pose it.
#[pyclass(frozen, module = "kinema")]
pub struct Motion {
    pub(crate) bvh: Bvh,
    pub(crate) rig: Rig,
    pub(crate) mode: TranslationMode,
    pub(crate) path: Option<String>,
    /// The file's takes (an FBX file's animation stacks) and the one this motion is.
    pub(crate) takes: Vec<String>,
    pub(crate) take: Option<usize>,
    /// The up axis, units and height, guessed on first use.
    summary: OnceLock<Summary>,
    /// The slerp cache of playback, built on the first `sample`.
    evaluator: OnceLock<PoseEvaluator>,
}

struct Summary {
    up_axis: &'static str,
    units: &'static str,
    height: f32,
}

/// `translation=` as the core's mode.
pub fn translation_mode(name: &str) -> PyResult<TranslationMode> {
    TranslationMode::ALL
        .into_iter()
        .find(|mode| mode.name().eq_ignore_ascii_case(name))
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "translation: expected \"auto\", \"replace\" or \"add\", got {name:?}"
            ))
        })
}

/// A shape and its values as a NumPy array, without a copy.
pub fn array<'py>(
    py: Python<'py>,
    shape: &[usize],
    values: Vec<f32>,
) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
    let array = Array::from_shape_vec(IxDyn(shape), values).map_err(errors::value_error)?;
    Ok(array.into_pyarray(py))
}

impl Motion {
    pub fn new(bvh: Bvh, mode: TranslationMode, path: Option<String>) -> PyResult<Motion> {
        let rig = Rig::new(bvh.skeleton(), bvh.motion()).map_err(errors::value_error)?;
        Ok(Motion {
            bvh,
            rig,
            mode,
            path,
            takes: Vec::new(),
            take: None,
            summary: OnceLock::new(),
            evaluator: OnceLock::new(),
        })
    }

    fn summary(&self) -> &Summary {
        self.summary.get_or_init(|| {
            let motion = self.bvh.motion();
            let stature = stature(&self.rig, motion, self.mode);
            Summary {
                up_axis: stature.up.name(),
                units: stature.units.name(),
                height: stature.height,
            }
        })
    }

    fn evaluator(&self) -> PyResult<&PoseEvaluator> {
        if let Some(evaluator) = self.evaluator.get() {
            return Ok(evaluator);
        }
        let evaluator = PoseEvaluator::new(self.bvh.skeleton(), self.bvh.motion(), self.mode)
            .map_err(errors::value_error)?;
        Ok(self.evaluator.get_or_init(|| evaluator))
    }

    /// `frames=` as frame indices: None is every frame; negative indices count from the end.
    fn frame_indices(&self, frames: Option<&Bound<'_, PyAny>>) -> PyResult<(Vec<usize>, bool)> {
        let count = self.bvh.motion().frame_count();
        let Some(frames) = frames else {
            return Ok(((0..count).collect(), false));
        };
        let index = |frame: i64| -> PyResult<usize> {
            let resolved = if frame < 0 {
                frame + count as i64
            } else {
                frame
            };
            usize::try_from(resolved)
                .ok()
                .filter(|&frame| frame < count)
                .ok_or_else(|| {
                    PyIndexError::new_err(format!(
                        "frame {frame} is out of range for a motion of {count} frames"
                    ))
                })
        };
        if let Ok(frame) = frames.extract::<i64>() {
            return Ok((vec![index(frame)?], true));
        }
        let list: Vec<i64> = frames.extract().map_err(|_| {
            PyValueError::new_err("frames: expected None, a frame index or a sequence of them")
        })?;
        Ok((list.into_iter().map(index).collect::<PyResult<_>>()?, false))
    }

    /// `compute` at the frames `frames=` names, with the GIL released, shaped `[frames,
    /// ...per_frame]` (or `per_frame` for one frame given by its index).
    fn per_frame_array<'py>(
        &self,
        py: Python<'py>,
        frames: Option<&Bound<'py, PyAny>>,
        per_frame: &[usize],
        compute: fn(&Rig, &kinema_bvh::Motion, TranslationMode, &[usize]) -> Vec<f32>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
        let (frames, single) = self.frame_indices(frames)?;
        let (rig, motion, mode) = (&self.rig, self.bvh.motion(), self.mode);
        let values = py.detach(|| compute(rig, motion, mode, &frames));
        array(
            py,
            &Self::frames_shape(frames.len(), single, per_frame),
            values,
        )
    }

    /// `[frames, ...rest]`, or `rest` alone when one frame was asked for by its index.
    fn frames_shape(frames: usize, single: bool, rest: &[usize]) -> Vec<usize> {
        let mut shape = if single { vec![] } else { vec![frames] };
        shape.extend_from_slice(rest);
        shape
    }
}

/// Reads a motion file (a path: BVH, glTF or FBX, told by its content) or the bytes of
/// one; `take` picks one of an FBX file's takes by name or index (default: the first).
#[pyfunction]
#[pyo3(signature = (source, translation = "auto", take = None))]
pub fn load(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    translation: &str,
    take: Option<&Bound<'_, PyAny>>,
) -> PyResult<Motion> {
    let mode = translation_mode(translation)?;
    let take: Option<String> = match take {
        None => None,
        Some(take) if take.is_none() => None,
        Some(take) => Some(match take.extract::<usize>() {
            Ok(index) => index.to_string(),
            Err(_) => take.extract::<String>().map_err(|_| {
                PyValueError::new_err("take: expected a take's name (str) or index (int)")
            })?,
        }),
    };
    let reading = kinema_core::import::Reading {
        take: take.as_deref(),
        ..Default::default()
    };
    let text: Option<Vec<u8>> = if let Ok(bytes) = source.cast::<PyBytes>() {
        Some(bytes.as_bytes().to_vec())
    } else if source.is_instance_of::<pyo3::types::PyByteArray>() {
        Some(source.extract()?)
    } else {
        None
    };
    let (imported, path) = if let Some(text) = text {
        let imported = py.detach(move || kinema_core::import::from_bytes_reading(&text, reading));
        (
            imported.map_err(|error| errors::import_error(py, None, error))?,
            None,
        )
    } else {
        let path: PathBuf = source.extract().map_err(|_| {
            PyValueError::new_err("source: expected a path (str or os.PathLike) or bytes")
        })?;
        let shown = path.display().to_string();
        let imported = py.detach(|| kinema_core::import::open_reading(&path, reading));
        let imported = imported.map_err(|error| errors::import_error(py, Some(&shown), error))?;
        (imported, Some(shown))
    };
    errors::warn_all(py, path.as_deref(), imported.bvh.warnings())?;
    let mut motion = Motion::new(imported.bvh, mode, path)?;
    motion.takes = imported.takes;
    motion.take = imported.take;
    Ok(motion)
}

#[pymethods]
impl Motion {
    /// Joint names, in file order (every parent before its children).
    #[getter]
    fn names(&self) -> Vec<String> {
        let joints = self.bvh.skeleton().joints();
        joints.iter().map(|joint| joint.name().to_owned()).collect()
    }

    /// Each joint's parent index (int32, -1 for a root).
    #[getter]
    fn parents<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<i32>> {
        let joints = self.bvh.skeleton().joints();
        let parents: Vec<i32> = joints
            .iter()
            .map(|joint| joint.parent().map_or(-1, |parent| parent as i32))
            .collect();
        parents.into_pyarray(py)
    }

    /// Each joint's OFFSET, (J, 3) float32.
    #[getter]
    fn offsets<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
        let joints = self.bvh.skeleton().joints();
        let values = joints.iter().flat_map(|joint| joint.offset()).collect();
        array(py, &[joints.len(), 3], values)
    }

    /// The End Sites: (parent joint indices int32 (E,), offsets float32 (E, 3)).
    #[getter]
    fn end_sites<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let sites = self.bvh.skeleton().end_sites();
        let parents: Vec<i32> = sites.iter().map(|site| site.parent() as i32).collect();
        let offsets = sites.iter().flat_map(|site| site.offset()).collect();
        PyTuple::new(
            py,
            [
                parents.into_pyarray(py).into_any(),
                array(py, &[sites.len(), 3], offsets)?.into_any(),
            ],
        )
    }

    /// Joints then End Sites, named as `kinema positions` names them (`<parent>_End`).
    /// The names of the file's takes (an FBX file's animation stacks); empty for a file of
    /// one motion.
    #[getter]
    fn takes(&self) -> Vec<String> {
        self.takes.clone()
    }

    /// The name of the take this motion is, or None.
    #[getter]
    fn take(&self) -> Option<String> {
        self.take.map(|take| self.takes[take].clone())
    }

    #[getter]
    fn point_names(&self) -> Vec<String> {
        self.rig.point_names().to_vec()
    }

    /// Each point's parent point (int32, -1 for a root).
    #[getter]
    fn point_parents<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<i32>> {
        let parents: Vec<i32> = (0..self.rig.point_count())
            .map(|point| self.rig.parent(point).map_or(-1, |parent| parent as i32))
            .collect();
        parents.into_pyarray(py)
    }

    /// One (joint index, channel name) per motion column, e.g. (0, "Xposition").
    #[getter]
    fn channels(&self) -> Vec<(usize, &'static str)> {
        let mut columns = vec![(0, ""); self.bvh.motion().channel_count()];
        for (index, joint) in self.bvh.skeleton().joints().iter().enumerate() {
            for channel in joint.channels() {
                columns[channel.motion_index()] = (index, channel.kind().name());
            }
        }
        columns
    }

    /// The channel values, (F, C) float32: a read-only view of the motion, not a copy.
    #[getter]
    fn values<'py>(this: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let motion = this.get().bvh.motion();
        let view = ArrayView2::from_shape(
            (motion.frame_count(), motion.channel_count()),
            motion.values(),
        )
        .map_err(errors::value_error)?;
        // SAFETY: the values belong to this frozen object, which never changes them and is
        // kept alive by the array (its base) for as long as the array lives.
        let values = unsafe { PyArray2::borrow_from_array(&view, this.clone().into_any()) };
        values.readwrite().make_nonwriteable();
        Ok(values)
    }

    #[getter]
    fn frame_count(&self) -> usize {
        self.bvh.motion().frame_count()
    }

    /// Seconds between frames.
    #[getter]
    fn frame_time(&self) -> f64 {
        self.bvh.motion().frame_time()
    }

    #[getter]
    fn fps(&self) -> f64 {
        self.bvh.motion().frames_per_second()
    }

    /// The axis from the feet to the head, guessed from the pose: "y" or "z".
    #[getter]
    fn up_axis(&self) -> &'static str {
        self.summary().up_axis
    }

    /// "m", "cm", "mm", "in" or "unknown", guessed from the figure's height.
    #[getter]
    fn units(&self) -> &'static str {
        self.summary().units
    }

    /// The figure's typical height along the up axis, in file units.
    #[getter]
    fn height(&self) -> f32 {
        self.summary().height
    }

    /// The translation mode the motion is posed with: "auto", "replace" or "add".
    #[getter]
    fn translation(&self) -> &'static str {
        self.mode.name()
    }

    /// The file it was read from (None for bytes or a motion made from arrays).
    #[getter]
    fn path(&self) -> Option<String> {
        self.path.clone()
    }

    /// World positions of every joint and End Site: (F, P, 3) float32, or (P, 3) for one
    /// frame given by its index.
    #[pyo3(signature = (frames = None))]
    fn positions<'py>(
        &self,
        py: Python<'py>,
        frames: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
        let per_frame = [self.rig.point_count(), 3];
        self.per_frame_array(py, frames, &per_frame, arrays::positions)
    }

    /// The rest pose (OFFSETs, no motion): (P, 3) float32.
    fn rest_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
        let mut pose: Pose = self.rig.new_pose();
        self.rig.evaluate_values(&[], self.mode, &mut pose);
        let values = pose.positions().flat_map(|p| p.to_array()).collect();
        array(py, &[self.rig.point_count(), 3], values)
    }

    /// `world_from_joint` of every joint: (F, J, 4, 4) float32, column vectors (the
    /// translation is `[..., :3, 3]`).
    #[pyo3(signature = (frames = None))]
    fn world_matrices<'py>(
        &self,
        py: Python<'py>,
        frames: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
        let per_frame = [self.rig.joint_count(), 4, 4];
        self.per_frame_array(py, frames, &per_frame, arrays::world_matrices)
    }

    /// Each joint's local rotation at every frame. `kind`: "quat" (F, J, 4) as w, x, y, z;
    /// "matrix" (F, J, 3, 3); "6d" (F, J, 6), the matrix's first two columns; "euler"
    /// (F, J, 3), degrees, intrinsic in `order` ("zyx": R = Rz(a0)·Ry(a1)·Rx(a2)),
    /// continuous from frame to frame.
    #[pyo3(signature = (kind = "quat", order = "zyx"))]
    fn local_rotations<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        order: &str,
    ) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
        let (layout, rest): (RotationLayout, &[usize]) = match kind {
            "quat" => (RotationLayout::Quaternion, &[4]),
            "matrix" => (RotationLayout::Matrix, &[3, 3]),
            "6d" => (RotationLayout::SixD, &[6]),
            "euler" => (RotationLayout::Euler(euler_order(order, "order")?), &[3]),
            other => {
                return Err(PyValueError::new_err(format!(
                    "kind: expected \"quat\", \"matrix\", \"6d\" or \"euler\", got {other:?}"
                )));
            }
        };
        let (rig, motion) = (&self.rig, self.bvh.motion());
        let values = py.detach(|| arrays::local_rotations(rig, motion, layout));
        let mut shape = vec![motion.frame_count(), rig.joint_count()];
        shape.extend_from_slice(rest);
        array(py, &shape, values)
    }

    /// Each joint's local translation as FK uses it (OFFSET, or its position channels under
    /// the translation rule): (F, J, 3) float32.
    fn local_translations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
        let (rig, motion, mode) = (&self.rig, self.bvh.motion(), self.mode);
        let values = py.detach(|| arrays::local_translations(rig, motion, mode));
        array(py, &[motion.frame_count(), rig.joint_count(), 3], values)
    }

    /// Positions at `times` (seconds), as playback shows them: rotations slerp and
    /// translations lerp between frames, clamped to the clip. (T, P, 3) float32.
    fn sample<'py>(
        &self,
        py: Python<'py>,
        times: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
        let evaluator = py.detach(|| self.evaluator())?;
        let indices: Vec<usize> = (0..times.len()).collect();
        let values = py.detach(|| {
            arrays::per_frame_in_parallel(
                &indices,
                self.rig.point_count() * 3,
                || evaluator.new_pose(),
                |pose, index, out| {
                    let at = times[index];
                    evaluator.evaluate_time(at, Wrap::Clamp, Sampling::Interpolate, pose);
                    for (point, xyz) in pose.positions().zip(out.chunks_exact_mut(3)) {
                        xyz.copy_from_slice(&point.to_array());
                    }
                },
            )
        });
        array(py, &[times.len(), self.rig.point_count(), 3], values)
    }

    /// The motion as BVH text, through the writer.
    fn to_bvh(&self) -> PyResult<String> {
        kinema_bvh::to_string(&self.bvh).map_err(errors::value_error)
    }

    /// Writes the motion as a BVH file (complete or not at all: a temporary file beside it
    /// is renamed into place).
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let text = self.to_bvh()?;
        py.detach(|| kinema_core::files::write_whole(&path, text.as_bytes()))
            .map_err(|error| {
                pyo3::exceptions::PyOSError::new_err(format!("{}: {error}", path.display()))
            })
    }

    /// Motion glitches, as `kinema lint` finds them: a list of dicts with "frame", "time",
    /// "joint", "kind", "detail" and "error".
    fn lint<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let thresholds = analysis::lint::Thresholds::default();
        let findings = py.detach(|| analysis::lint::lint(&self.bvh, &self.rig, &thresholds));
        findings
            .into_iter()
            .map(|finding| {
                let dict = PyDict::new(py);
                dict.set_item("frame", finding.frame)?;
                dict.set_item("time", finding.time)?;
                dict.set_item("joint", finding.joint)?;
                dict.set_item("kind", finding.kind.name())?;
                dict.set_item("detail", finding.detail)?;
                dict.set_item("error", finding.kind.is_error())?;
                Ok(dict)
            })
            .collect()
    }

    /// A new motion, converted as `kinema convert` converts (and checked by FK the same
    /// way): `trim=(start, end)` frames (end excluded), `fps`, `scale` or `units` ("m", "cm",
    /// "mm", "in"), `up` ("x", "-x", "y", "-y", "z" or "-z"), `translation` ("replace" or "add"), `rename`
    /// ({old: new}).
    #[pyo3(signature = (*, trim = None, fps = None, scale = None, units = None, up = None, translation = None, rename = None))]
    #[allow(clippy::too_many_arguments)]
    fn convert(
        &self,
        py: Python<'_>,
        trim: Option<(i64, i64)>,
        fps: Option<f64>,
        scale: Option<f32>,
        units: Option<String>,
        up: Option<String>,
        translation: Option<String>,
        rename: Option<std::collections::BTreeMap<String, String>>,
    ) -> PyResult<Motion> {
        let request = convert::ConvertRequest {
            trim,
            fps,
            scale,
            units,
            up,
            translation,
            rename: rename.unwrap_or_default().into_iter().collect(),
        };
        let (converted, read_as) = convert::convert(py, &self.bvh, request)?;
        Motion::new(converted, read_as, None)
    }

    /// What lint finds, repaired (as `kinema fix`): with no fix named, the safe ones
    /// (`unroll`: Euler continuity; `fill`: frozen runs and NaN bridged; `despike`: pops
    /// that return); naming any runs only those. `foot_lock` pins planted feet with IK;
    /// `lift` raises the roots where the lowest point dips under the floor;
    /// `in_place` (with `keep_facing`), `ground`
    /// and `face` (a horizontal axis: "x", "-z", …) place the motion. Checked by FK like
    /// `convert`. Returns the fixed motion and a dict per change.
    #[pyo3(signature = (*, unroll = false, fill = false, despike = false, foot_lock = false, lift = false, in_place = false, keep_facing = false, ground = false, face = None))]
    #[allow(clippy::too_many_arguments)]
    fn fix<'py>(
        &self,
        py: Python<'py>,
        unroll: bool,
        fill: bool,
        despike: bool,
        foot_lock: bool,
        lift: bool,
        in_place: bool,
        keep_facing: bool,
        ground: bool,
        face: Option<String>,
    ) -> PyResult<(Motion, Vec<Bound<'py, PyDict>>)> {
        let options = kinema_core::edit::FixOptions {
            unroll,
            fill,
            despike,
            foot_lock,
            lift,
            in_place,
            keep_facing,
            ground,
            face: None,
        };
        let (fixed, changes) = fixes::fix(py, &self.bvh, options, face.as_deref())?;
        Ok((Motion::new(fixed, self.mode, None)?, changes))
    }

    /// A motion from arrays: `names` (J), `parents` (J,) in pre-order with -1 for a root,
    /// `offsets` (J, 3), `rotations` (F, J, 4) quaternions w, x, y, z or, with
    /// `rotation_kind="euler"`, (F, J, 3) degrees in `euler_order`; `root_positions` (F, 3)
    /// (or (F, R, 3) for R roots) as the roots' position channels, none: they stand at their
    /// OFFSET; `end_sites` (parents (E,), offsets (E, 3)). Every joint's channels are its
    /// rotations in `euler_order` (roots with positions first), written continuous in time.
    #[staticmethod]
    #[pyo3(signature = (names, parents, offsets, rotations, root_positions = None, fps = 30.0, rotation_kind = "quat", euler_order = "zyx", end_sites = None))]
    #[allow(clippy::too_many_arguments)]
    fn from_arrays<'py>(
        names: Bound<'py, PyAny>,
        parents: Bound<'py, PyAny>,
        offsets: Bound<'py, PyAny>,
        rotations: Bound<'py, PyAny>,
        root_positions: Option<Bound<'py, PyAny>>,
        fps: f64,
        rotation_kind: &str,
        euler_order: &str,
        end_sites: Option<(Bound<'py, PyAny>, Bound<'py, PyAny>)>,
    ) -> PyResult<Motion> {
        let names: Vec<String> = names.extract().map_err(|_| {
            PyValueError::new_err("names: expected a sequence of joint names (str)")
        })?;
        let request = build::Request {
            names,
            parents,
            offsets,
            rotations,
            root_positions,
            fps,
            rotation_kind: rotation_kind.to_owned(),
            euler_order: self::euler_order(euler_order, "euler_order")?,
            end_sites,
        };
        let bvh = build::bvh_from_arrays(&request)?;
        Motion::new(bvh, TranslationMode::Auto, None)
    }

    fn __len__(&self) -> usize {
        self.bvh.motion().frame_count()
    }

    fn __repr__(&self) -> String {
        let motion = self.bvh.motion();
        format!(
            "<kinema.Motion {}: {} joints, {} End Sites, {} channels, {} frames at {:.4} fps>",
            self.path.as_deref().unwrap_or("(in memory)"),
            self.rig.joint_count(),
            self.rig.point_count() - self.rig.joint_count(),
            motion.channel_count(),
            motion.frame_count(),
            motion.frames_per_second()
        )
    }

    /// Pickled as its BVH text (the writer's shortest round-trip numbers read back bit for
    /// bit), its translation mode and its path.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let text = PyBytes::new(py, self.to_bvh()?.as_bytes());
        let rebuild = py.import("kinema")?.getattr("_unpickle")?;
        let arguments = PyTuple::new(
            py,
            [
                text.into_any(),
                self.mode.name().into_pyobject(py)?.into_any(),
                self.path.clone().into_pyobject(py)?.into_any(),
            ],
        )?;
        PyTuple::new(py, [rebuild, arguments.into_any()])
    }

    /// For `pickle`: the motion from `_unpickle`'s arguments.
    #[staticmethod]
    fn _from_pickle(
        py: Python<'_>,
        text: &[u8],
        translation: &str,
        path: Option<String>,
    ) -> PyResult<Motion> {
        let bvh = kinema_bvh::parse(text).map_err(|error| errors::parse_error(py, None, &error))?;
        Motion::new(bvh, translation_mode(translation)?, path)
    }
}

/// "zyx" and the like as three distinct axes.
pub fn euler_order(order: &str, argument: &str) -> PyResult<[Axis; 3]> {
    let axes: Vec<Axis> = order
        .chars()
        .filter_map(|letter| match letter.to_ascii_lowercase() {
            'x' => Some(Axis::X),
            'y' => Some(Axis::Y),
            'z' => Some(Axis::Z),
            _ => None,
        })
        .collect();
    match axes[..] {
        [a, b, c] if order.len() == 3 && a != b && b != c && a != c => Ok([a, b, c]),
        _ => Err(PyValueError::new_err(format!(
            "{argument}: expected three distinct axes like \"zyx\", got {order:?}"
        ))),
    }
}
