//! `Motion.from_arrays`: a BVH motion from NumPy arrays (a model's output), checked as the
//! writer would check it, with Euler angles chosen continuous in time as `convert` does.

use glam::DQuat;
use kinema_bvh::{Axis, Bvh, Channel, ChannelKind, EndSite, Joint, Motion as BvhMotion, Skeleton};
use kinema_core::pose::euler;
use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// An array argument: its shape and values, C order.
struct Numbers<T> {
    shape: Vec<usize>,
    values: Vec<T>,
}

fn refuse(name: &str, problem: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{name}: {problem}"))
}

/// `value` as a C-contiguous array of `dtype`, refusing anything but numbers (and, for an
/// integer `dtype`, anything but integers).
fn numbers<'py, T: numpy::Element + Copy>(
    value: &Bound<'py, PyAny>,
    name: &str,
    dtype: &str,
) -> PyResult<Numbers<T>> {
    let numpy = value.py().import("numpy")?;
    let array = numpy
        .call_method1("asarray", (value,))
        .map_err(|error| refuse(name, format!("expected an array of numbers ({error})")))?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    let integers_only = dtype.starts_with("int");
    let accepted = if integers_only { "iu" } else { "iuf" };
    if !accepted.contains(kind.as_str()) {
        let found = array.getattr("dtype")?.str()?;
        let wanted = if integers_only {
            "integers"
        } else {
            "real numbers"
        };
        return Err(refuse(
            name,
            format!("expected {wanted}, got dtype {found}"),
        ));
    }
    let array = numpy.call_method1("ascontiguousarray", (array, dtype))?;
    let array: PyReadonlyArrayDyn<T> = array.extract()?;
    Ok(Numbers {
        shape: array.shape().to_vec(),
        values: array
            .as_slice()
            .map_err(|error| refuse(name, error))?
            .to_vec(),
    })
}

fn floats(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Numbers<f32>> {
    let array = numbers::<f32>(value, name, "float32")?;
    if let Some(bad) = array.values.iter().find(|v| !v.is_finite()) {
        return Err(refuse(
            name,
            format!("holds {bad}; every value must be finite"),
        ));
    }
    Ok(array)
}

fn expect_shape(
    name: &str,
    shape: &[usize],
    expected: &[Option<usize>],
    spelled: &str,
) -> PyResult<()> {
    let fits = shape.len() == expected.len()
        && shape
            .iter()
            .zip(expected)
            .all(|(got, want)| want.is_none_or(|want| *got == want));
    if fits {
        Ok(())
    } else {
        Err(refuse(
            name,
            format!("expected shape {spelled}, got {shape:?}"),
        ))
    }
}

/// What `from_arrays` was given, read and shape-checked.
pub struct Request<'py> {
    pub names: Vec<String>,
    pub parents: Bound<'py, PyAny>,
    pub offsets: Bound<'py, PyAny>,
    pub rotations: Bound<'py, PyAny>,
    pub root_positions: Option<Bound<'py, PyAny>>,
    pub fps: f64,
    pub rotation_kind: String,
    pub euler_order: [Axis; 3],
    pub end_sites: Option<(Bound<'py, PyAny>, Bound<'py, PyAny>)>,
}

/// The arrays of a request, read and checked against each other.
struct Arrays {
    parents: Vec<i64>,
    offsets: Vec<f32>,
    /// `[frame][joint][width]`: quaternions (w, x, y, z) or Euler angles.
    rotations: Vec<f32>,
    quaternions: bool,
    frame_count: usize,
    /// `[frame][root][xyz]`, when the roots have position channels.
    root_positions: Option<Vec<f32>>,
    root_count: usize,
}

impl Arrays {
    fn width(&self) -> usize {
        if self.quaternions { 4 } else { 3 }
    }
}

fn read_arrays(request: &Request<'_>) -> PyResult<Arrays> {
    let joint_count = request.names.len();
    if joint_count == 0 {
        return Err(refuse("names", "expected at least one joint"));
    }
    let parents = numbers::<i64>(&request.parents, "parents", "int64")?;
    expect_shape("parents", &parents.shape, &[Some(joint_count)], "(J,)")?;
    check_pre_order(&parents.values)?;
    let offsets = floats(&request.offsets, "offsets")?;
    let joints_by_3 = [Some(joint_count), Some(3)];
    expect_shape("offsets", &offsets.shape, &joints_by_3, "(J, 3)")?;
    if !(request.fps.is_finite() && request.fps > 0.0) {
        let problem = format!("expected a positive rate, got {}", request.fps);
        return Err(refuse("fps", problem));
    }
    let quaternions = match request.rotation_kind.as_str() {
        "quat" => true,
        "euler" => false,
        other => {
            let problem = format!("expected \"quat\" or \"euler\", got {other:?}");
            return Err(refuse("rotation_kind", problem));
        }
    };
    let rotations = floats(&request.rotations, "rotations")?;
    let (width, spelled) = if quaternions {
        (4, "(F, J, 4)")
    } else {
        (3, "(F, J, 3)")
    };
    let expected = [None, Some(joint_count), Some(width)];
    expect_shape("rotations", &rotations.shape, &expected, spelled)?;
    let frame_count = rotations.shape[0];
    let root_count = parents.values.iter().filter(|&&parent| parent < 0).count();
    let root_positions = match &request.root_positions {
        None => None,
        Some(value) => {
            let positions = floats(value, "root_positions")?;
            let fits_one = positions.shape == [frame_count, 3] && root_count == 1;
            let fits_each = positions.shape == [frame_count, root_count, 3];
            if !(fits_one || fits_each) {
                let problem = format!(
                    "expected shape ({frame_count}, 3) or ({frame_count}, {root_count}, 3), got {:?}",
                    positions.shape
                );
                return Err(refuse("root_positions", problem));
            }
            Some(positions.values)
        }
    };
    Ok(Arrays {
        parents: parents.values,
        offsets: offsets.values,
        rotations: rotations.values,
        quaternions,
        frame_count,
        root_positions,
        root_count,
    })
}

pub fn bvh_from_arrays(request: &Request<'_>) -> PyResult<Bvh> {
    let arrays = read_arrays(request)?;
    let (joints, channel_count) = joints(request, &arrays);
    let values = motion_rows(request.euler_order, &arrays, channel_count)?;
    let end_sites = match &request.end_sites {
        None => Vec::new(),
        Some((site_parents, site_offsets)) => {
            end_sites(&arrays.parents, site_parents, site_offsets)?
        }
    };
    let skeleton = Skeleton::new(joints, end_sites).map_err(|error| refuse("parents", error))?;
    let motion = BvhMotion::new(1.0 / request.fps, arrays.frame_count, channel_count, values)
        .map_err(|error| refuse("rotations", error))?;
    let bvh = Bvh::new(skeleton, motion).map_err(|error| refuse("names", error))?;
    // The writer's own check (names it could not write back, and the like), now rather than
    // at the first save.
    kinema_bvh::to_string(&bvh).map_err(|error| refuse("names", error))?;
    Ok(bvh)
}

/// The joints, each with its rotations in `euler_order` (roots with position channels first
/// when there are root positions), and the channel count.
fn joints(request: &Request<'_>, arrays: &Arrays) -> (Vec<Joint>, usize) {
    let mut joints = Vec::with_capacity(request.names.len());
    let mut column = 0;
    for (index, name) in request.names.iter().enumerate() {
        let parent = usize::try_from(arrays.parents[index]).ok();
        let mut channels = Vec::new();
        if parent.is_none() && arrays.root_positions.is_some() {
            let positions = [
                ChannelKind::Xposition,
                ChannelKind::Yposition,
                ChannelKind::Zposition,
            ];
            for kind in positions {
                channels.push(Channel::new(kind, column));
                column += 1;
            }
        }
        for axis in request.euler_order {
            channels.push(Channel::new(rotation_channel(axis), column));
            column += 1;
        }
        let offset = [0, 1, 2].map(|k| arrays.offsets[index * 3 + k]);
        joints.push(Joint::new(name.as_str(), parent, offset, channels));
    }
    (joints, column)
}

/// The motion rows in the joints' channel order: root positions as given, quaternions as the
/// Euler angles nearest the previous frame's (continuous curves), Euler angles as given.
fn motion_rows(axes: [Axis; 3], arrays: &Arrays, channel_count: usize) -> PyResult<Vec<f32>> {
    let joint_count = arrays.parents.len();
    let width = arrays.width();
    let mut values = Vec::with_capacity(arrays.frame_count * channel_count);
    let mut previous = vec![[0.0f64; 3]; joint_count];
    for frame in 0..arrays.frame_count {
        let mut root_slot = 0;
        for (joint, near) in previous.iter_mut().enumerate() {
            if arrays.parents[joint] < 0 {
                if let Some(positions) = &arrays.root_positions {
                    let start = (frame * arrays.root_count + root_slot) * 3;
                    values.extend_from_slice(&positions[start..start + 3]);
                }
                root_slot += 1;
            }
            let at = (frame * joint_count + joint) * width;
            let given = &arrays.rotations[at..at + width];
            if !arrays.quaternions {
                values.extend_from_slice(given);
                continue;
            }
            let [w, x, y, z] = [0, 1, 2, 3].map(|k| f64::from(given[k]));
            let rotation = DQuat::from_xyzw(x, y, z, w);
            let length = rotation.length();
            if length < 1e-6 {
                let problem =
                    format!("frame {frame}, joint {joint}: a quaternion of length {length}");
                return Err(refuse("rotations", problem));
            }
            let angles = euler::angles_for(rotation / length, &axes, near);
            *near = [angles[0], angles[1], angles[2]];
            values.extend(angles.iter().map(|&angle| angle as f32));
        }
    }
    Ok(values)
}

fn rotation_channel(axis: Axis) -> ChannelKind {
    match axis {
        Axis::X => ChannelKind::Xrotation,
        Axis::Y => ChannelKind::Yrotation,
        Axis::Z => ChannelKind::Zrotation,
    }
}

/// Parents in pre-order, as a BVH file lists joints: each joint's parent is on the path of
/// the joint before it (or it is a new root).
fn check_pre_order(parents: &[i64]) -> PyResult<()> {
    let mut path: Vec<i64> = Vec::new();
    for (joint, &parent) in parents.iter().enumerate() {
        if parent < -1 || parent >= joint as i64 {
            return Err(refuse(
                "parents",
                format!(
                    "joint {joint} has parent {parent}; a parent comes before its joint (-1 for a root)"
                ),
            ));
        }
        while path.last().is_some_and(|&top| top != parent) {
            path.pop();
        }
        if parent >= 0 && path.is_empty() {
            return Err(refuse(
                "parents",
                format!(
                    "joint {joint} does not follow its parent {parent} in pre-order (each subtree contiguous)"
                ),
            ));
        }
        path.push(joint as i64);
    }
    Ok(())
}

/// End Sites from their parents and offsets, each placed after its parent's subtree.
fn end_sites(
    parents: &[i64],
    site_parents: &Bound<'_, PyAny>,
    site_offsets: &Bound<'_, PyAny>,
) -> PyResult<Vec<EndSite>> {
    let site_parents = numbers::<i64>(site_parents, "end_sites", "int64")?;
    let count = site_parents.values.len();
    expect_shape("end_sites", &site_parents.shape, &[Some(count)], "(E,)")?;
    let offsets = floats(site_offsets, "end_sites")?;
    expect_shape(
        "end_sites",
        &offsets.shape,
        &[Some(count), Some(3)],
        "(E, 3)",
    )?;
    let mut sites = Vec::with_capacity(count);
    for (index, &parent) in site_parents.values.iter().enumerate() {
        let parent = usize::try_from(parent)
            .ok()
            .filter(|&parent| parent < parents.len())
            .ok_or_else(|| refuse("end_sites", format!("End Site {index} has parent {parent}")))?;
        let mut after = parent + 1;
        while after < parents.len() && descends_from(parents, after, parent) {
            after += 1;
        }
        let offset = [0, 1, 2].map(|k| offsets.values[index * 3 + k]);
        sites.push(EndSite::new(parent, offset, after));
    }
    // The writer wants End Sites in file order.
    sites.sort_by_key(EndSite::joints_before);
    Ok(sites)
}

fn descends_from(parents: &[i64], mut joint: usize, ancestor: usize) -> bool {
    while let Ok(parent) = usize::try_from(parents[joint]) {
        if parent == ancestor {
            return true;
        }
        joint = parent;
    }
    false
}
