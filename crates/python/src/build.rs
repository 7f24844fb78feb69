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

pub fn bvh_from_arrays(request: &Request<'_>) -> PyResult<Bvh> {
    let joint_count = request.names.len();
    if joint_count == 0 {
        return Err(refuse("names", "expected at least one joint"));
    }
    let parents = numbers::<i64>(&request.parents, "parents", "int64")?;
    expect_shape("parents", &parents.shape, &[Some(joint_count)], "(J,)")?;
    check_pre_order(&parents.values)?;
    let offsets = floats(&request.offsets, "offsets")?;
    expect_shape(
        "offsets",
        &offsets.shape,
        &[Some(joint_count), Some(3)],
        "(J, 3)",
    )?;
    if !(request.fps.is_finite() && request.fps > 0.0) {
        return Err(refuse(
            "fps",
            format!("expected a positive rate, got {}", request.fps),
        ));
    }

    let quaternions = match request.rotation_kind.as_str() {
        "quat" => true,
        "euler" => false,
        other => {
            return Err(refuse(
                "rotation_kind",
                format!("expected \"quat\" or \"euler\", got {other:?}"),
            ));
        }
    };
    let rotations = floats(&request.rotations, "rotations")?;
    let (width, spelled) = if quaternions {
        (4, "(F, J, 4)")
    } else {
        (3, "(F, J, 3)")
    };
    expect_shape(
        "rotations",
        &rotations.shape,
        &[None, Some(joint_count), Some(width)],
        spelled,
    )?;
    let frame_count = rotations.shape[0];

    let roots: Vec<usize> = (0..joint_count)
        .filter(|&j| parents.values[j] < 0)
        .collect();
    let root_positions = match &request.root_positions {
        None => None,
        Some(value) => {
            let positions = floats(value, "root_positions")?;
            let fits_one = positions.shape == [frame_count, 3] && roots.len() == 1;
            let fits_each = positions.shape == [frame_count, roots.len(), 3];
            if !(fits_one || fits_each) {
                return Err(refuse(
                    "root_positions",
                    format!(
                        "expected shape ({frame_count}, 3) or ({frame_count}, {}, 3), got {:?}",
                        roots.len(),
                        positions.shape
                    ),
                ));
            }
            Some(positions.values)
        }
    };

    let axes = request.euler_order;
    let mut joints = Vec::with_capacity(joint_count);
    let mut column = 0;
    for (index, name) in request.names.iter().enumerate() {
        let parent = usize::try_from(parents.values[index]).ok();
        let mut channels = Vec::new();
        if parent.is_none() && root_positions.is_some() {
            for kind in [
                ChannelKind::Xposition,
                ChannelKind::Yposition,
                ChannelKind::Zposition,
            ] {
                channels.push(Channel::new(kind, column));
                column += 1;
            }
        }
        for axis in axes {
            channels.push(Channel::new(rotation_channel(axis), column));
            column += 1;
        }
        let offset = [0, 1, 2].map(|k| offsets.values[index * 3 + k]);
        joints.push(Joint::new(name.as_str(), parent, offset, channels));
    }
    let channel_count = column;

    let mut values = Vec::with_capacity(frame_count * channel_count);
    let mut previous = vec![[0.0f64; 3]; joint_count];
    for frame in 0..frame_count {
        let mut root_slot = 0;
        for (joint, near) in previous.iter_mut().enumerate() {
            if parents.values[joint] < 0 {
                if let Some(positions) = &root_positions {
                    let start = (frame * roots.len() + root_slot) * 3;
                    values.extend_from_slice(&positions[start..start + 3]);
                }
                root_slot += 1;
            }
            let at = (frame * joint_count + joint) * width;
            let given = &rotations.values[at..at + width];
            if quaternions {
                let rotation = DQuat::from_xyzw(
                    f64::from(given[1]),
                    f64::from(given[2]),
                    f64::from(given[3]),
                    f64::from(given[0]),
                );
                let length = rotation.length();
                if length < 1e-6 {
                    return Err(refuse(
                        "rotations",
                        format!("frame {frame}, joint {joint}: a quaternion of length {length}"),
                    ));
                }
                let angles = euler::angles_for(rotation / length, &axes, near);
                *near = [angles[0], angles[1], angles[2]];
                values.extend(angles.iter().map(|&angle| angle as f32));
            } else {
                values.extend_from_slice(given);
            }
        }
    }

    let end_sites = match &request.end_sites {
        None => Vec::new(),
        Some((site_parents, site_offsets)) => {
            end_sites(&parents.values, site_parents, site_offsets)?
        }
    };
    let skeleton = Skeleton::new(joints, end_sites).map_err(|error| refuse("parents", error))?;
    let motion = BvhMotion::new(1.0 / request.fps, frame_count, channel_count, values)
        .map_err(|error| refuse("rotations", error))?;
    let bvh = Bvh::new(skeleton, motion).map_err(|error| refuse("names", error))?;
    // The writer's own check (names it could not write back, and the like), now rather than
    // at the first save.
    kinema_bvh::to_string(&bvh).map_err(|error| refuse("names", error))?;
    Ok(bvh)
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
