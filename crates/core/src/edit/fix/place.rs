//! Where the motion is, rather than what is wrong with it: on the spot (`in_place`), on the
//! floor (`ground`) and facing a chosen way (`face`). Each turns or moves the roots only; the
//! joints below follow through FK.

use glam::{DQuat, DVec3, Vec3};
use kinema_bvh::Joint;

use super::{Change, FixError};
use crate::analysis::UpAxis;
use crate::edit::convert::{position_columns, reorient, rotation_channels, travelling_joints};
use crate::pose::{Pose, Rig, TranslationMode, euler};

use super::repair::Rows;

/// The roots' position channels across the floor held at the first frame's; unless
/// `keep_facing`, each root's turning about the up axis taken out too, so the figure keeps
/// facing the way it faced at the first frame.
pub(super) fn in_place(
    rig: &Rig,
    joints: &[Joint],
    rows: &mut Rows,
    up: UpAxis,
    keep_facing: bool,
    changes: &mut Vec<Change>,
) {
    let last = rows.len().saturating_sub(1);
    // The travel: the top-most joints with position channels (the root, or the hips under
    // a root that stands still).
    for carrier in travelling_joints(joints) {
        let columns = position_columns(&joints[carrier]);
        for (axis, column) in columns.into_iter().enumerate() {
            let Some(column) = column.filter(|_| axis != up.index()) else {
                continue;
            };
            let first = rows.first().map_or(0.0, |row| row[column]);
            for row in rows.iter_mut() {
                row[column] = first;
            }
        }
    }
    for root in (0..joints.len()).filter(|&j| joints[j].parent().is_none()) {
        if !keep_facing {
            let (axes, rotation_columns) = rotation_channels(&joints[root]);
            if !axes.is_empty() && !rows.is_empty() {
                let axis = up.vector().as_dvec3();
                let first = heading(rig.local_rotation(root, &rows[0]).as_dquat(), up);
                for row in rows.iter_mut() {
                    let rotation = rig.local_rotation(root, row).as_dquat();
                    let turn = DQuat::from_axis_angle(axis, first - heading(rotation, up));
                    let near: Vec<f64> = rotation_columns
                        .iter()
                        .map(|&c| f64::from(row[c]))
                        .collect();
                    let angles = euler::angles_for(turn * rotation, &axes, &near);
                    for (column, angle) in rotation_columns.iter().zip(angles) {
                        row[*column] = angle as f32;
                    }
                }
            }
        }
        changes.push(Change {
            fix: "in-place",
            joint: joints[root].name().to_owned(),
            frames: 0..=last,
            detail: if keep_facing {
                "travel across the floor removed; turns kept".into()
            } else {
                "travel across the floor and turns about the up axis removed".into()
            },
        });
    }
}

/// The angle (radians, about `up`) a rotation turns the horizontal axis that is X for Y-up
/// files (for a Z-up file also X; for X-up, Y).
fn heading(rotation: DQuat, up: UpAxis) -> f64 {
    let axis = up.vector().as_dvec3();
    let reference = if up.index() == 0 { DVec3::Y } else { DVec3::X };
    let side = axis.cross(reference);
    let turned = rotation * reference;
    let flat = turned - axis * turned.dot(axis);
    flat.dot(side).atan2(flat.dot(reference))
}

/// The figure moved along the up axis so that where it stands most of the time (the median
/// over frames of its lowest point, lint's floor) is at height 0: through the roots' up
/// position channel where they have one, else their OFFSETs.
pub(super) fn ground(
    rig: &Rig,
    joints: &mut [Joint],
    rows: &mut Rows,
    up: UpAxis,
    changes: &mut Vec<Change>,
) {
    let floor = floor_height(rig, rows, up);
    if floor == 0.0 || !floor.is_finite() {
        return;
    }
    let last = rows.len().saturating_sub(1);
    let roots: Vec<usize> = (0..joints.len())
        .filter(|&j| joints[j].parent().is_none())
        .collect();
    for root in roots {
        // Height in file coordinates is along `up.index()`, growing with `up.sign()`.
        let shift = -floor * up.sign();
        // Without frames (a rest pose alone) the channels hold nothing to move.
        match position_columns(&joints[root])[up.index()].filter(|_| !rows.is_empty()) {
            Some(column) => {
                for row in rows.iter_mut() {
                    row[column] += shift;
                }
            }
            None => {
                let mut offset = joints[root].offset();
                offset[up.index()] += shift;
                joints[root] = Joint::new(
                    joints[root].name(),
                    None,
                    offset,
                    joints[root].channels().to_vec(),
                );
            }
        }
        changes.push(Change {
            fix: "ground",
            joint: joints[root].name().to_owned(),
            frames: 0..=last,
            detail: format!("moved {:.4} along {up} to put the floor at 0", -floor),
        });
    }
}

/// The floor as `ground` finds it: the median over frames of the lowest point's height.
pub(super) fn floor_height(rig: &Rig, rows: &Rows, up: UpAxis) -> f32 {
    let mut pose = rig.new_pose();
    let mut lowest: Vec<f32> = rows
        .iter()
        .map(|row| {
            rig.evaluate_values(row, TranslationMode::Auto, &mut pose);
            lowest_point(&pose, up).1
        })
        .collect();
    if lowest.is_empty() {
        rig.evaluate_values(&[], TranslationMode::Auto, &mut pose);
        lowest.push(lowest_point(&pose, up).1);
    }
    crate::analysis::lint::floor_from_lowest(&mut lowest)
}

/// The way the figure faces at the first frame, flat on the floor (zero if straight up).
pub(super) fn first_facing(rig: &Rig, rows: &Rows, up: UpAxis) -> Vec3 {
    let mut pose = rig.new_pose();
    rig.evaluate_values(
        rows.first().map_or(&[][..], Vec::as_slice),
        TranslationMode::Auto,
        &mut pose,
    );
    let axis = up.vector();
    let facing = facing_of(rig, &pose, up);
    (facing - axis * facing.dot(axis)).normalize_or_zero()
}

/// The pose's lowest point (the first, where several are as low) and its height along `up`.
pub(super) fn lowest_point(pose: &Pose, up: UpAxis) -> (usize, f32) {
    pose.positions().map(|p| up.height_of(p)).enumerate().fold(
        (0, f32::INFINITY),
        |low, (point, height)| {
            if height < low.1 { (point, height) } else { low }
        },
    )
}

/// Turns the whole motion about the up axis (through the origin) so that at the first frame
/// the figure faces `toward`, a horizontal axis of its up axis. Its facing is the direction
/// from its right side to its left crossed with up, where the names say which is which, else
/// its root's forward (+Z for a Y-up file).
pub(super) fn face(
    rig: &Rig,
    joints: &mut [Joint],
    rows: &mut Rows,
    up: UpAxis,
    toward: UpAxis,
    changes: &mut Vec<Change>,
) -> Result<(), FixError> {
    if toward.index() == up.index() {
        return Err(FixError::Face(format!(
            "{toward} is the up axis; a figure faces one of the two axes across the floor"
        )));
    }
    if rows.is_empty() {
        return Err(FixError::Face(
            "the file has no frames: its rest pose has no root rotation to turn".into(),
        ));
    }
    let axis = up.vector();
    let flat = first_facing(rig, rows, up);
    if flat == Vec3::ZERO {
        return Err(FixError::Face(
            "the figure faces straight up or down at the first frame".into(),
        ));
    }
    let target = toward.vector();
    let angle = flat.cross(target).dot(axis).atan2(flat.dot(target));
    let turn = DQuat::from_axis_angle(axis.as_dvec3(), f64::from(angle));
    reorient(joints, rows, turn).map_err(|error| FixError::Face(error.to_string()))?;
    changes.push(Change {
        fix: "face",
        joint: String::new(),
        frames: 0..=rows.len().saturating_sub(1),
        detail: format!(
            "turned {:.1}° about {up} to face {toward}",
            angle.to_degrees()
        ),
    });
    Ok(())
}

/// Which way the figure faces: its left side minus its right side, crossed with up (for a
/// Y-up figure facing +Z, left is +X), from hips, legs or shoulders named left and right;
/// else its root's local +Z (rotated into the file) for Y-up and −Y-up figures, +Y otherwise.
fn facing_of(rig: &Rig, pose: &Pose, up: UpAxis) -> Vec3 {
    let names: Vec<String> = rig.point_names()[..rig.joint_count()]
        .iter()
        .map(|name| name.to_lowercase())
        .collect();
    let side = |left: bool| {
        names.iter().position(|name| {
            let sided = if left {
                name.contains("left")
                    || name.starts_with("l_")
                    || name.ends_with(".l")
                    || name.starts_with('l') && name.contains("hip")
            } else {
                name.contains("right")
                    || name.starts_with("r_")
                    || name.ends_with(".r")
                    || name.starts_with('r') && name.contains("hip")
            };
            sided
                && ["hip", "upleg", "thigh", "shoulder"]
                    .iter()
                    .any(|part| name.contains(part))
        })
    };
    if let (Some(left), Some(right)) = (side(true), side(false)) {
        let across = pose.position(left) - pose.position(right);
        let facing = across.cross(up.vector());
        if facing.length_squared() > 0.0 {
            return facing;
        }
    }
    let forward = if up.index() == 1 { Vec3::Z } else { Vec3::Y };
    pose.world_from_point[0].matrix3 * forward
}
