//! The safe fixes, each confined to the frames and joints at fault: Euler continuity
//! (`unroll`, which leaves FK as it is), and runs of bad frames replaced by what playback
//! would show between the good frames on either side (`interpolate_run`, used by `fill` for
//! frozen runs and values the parser held for NaN, and by `despike` for pops that return).

use std::ops::RangeInclusive;

use kinema_bvh::{Joint, WarningKind};

use super::Change;
use crate::analysis::lint::{Finding, FindingKind};
use crate::edit::convert::{position_columns, rotation_channels};
use crate::pose::{Rig, euler};

/// Rows of channel values, one per frame, being fixed.
pub(super) type Rows = Vec<Vec<f32>>;

/// A rewrite smaller than this (degrees) is rounding, not a change.
const ANGLE_EPSILON: f64 = 1e-3;

/// How many frames a pop may stay away before returning, to count as a spike.
const MAX_SPIKE_FRAMES: usize = 4;

/// Rewrites each frame's angles to the equivalent set nearest the frame before (no ±360°
/// wraps, no gimbal flips between the two Euler solutions); the rotations stay the same.
pub(super) fn unroll(joints: &[Joint], rows: &mut Rows, changes: &mut Vec<Change>) {
    for joint in joints {
        let (axes, columns) = rotation_channels(joint);
        if axes.is_empty() {
            continue;
        }
        let mut changed: Vec<usize> = Vec::new();
        for frame in 1..rows.len() {
            let near: Vec<f64> = columns
                .iter()
                .map(|&c| f64::from(rows[frame - 1][c]))
                .collect();
            let degrees: Vec<f64> = columns.iter().map(|&c| f64::from(rows[frame][c])).collect();
            let angles = euler::angles_for(euler::rotation_of(&axes, &degrees), &axes, &near);
            if angles
                .iter()
                .zip(&degrees)
                .any(|(new, old)| (new - old).abs() > ANGLE_EPSILON)
            {
                for (column, angle) in columns.iter().zip(angles) {
                    rows[frame][*column] = angle as f32;
                }
                changed.push(frame);
            }
        }
        for run in runs(&changed) {
            changes.push(Change {
                fix: "unroll",
                joint: joint.name().to_owned(),
                frames: run,
                detail: "angles rewritten to the equivalent set nearest the frame before".into(),
            });
        }
    }
}

/// Replaces frames `bad` of `joint` (its rotation and position channels) by playback's blend
/// of the good frames on either side: slerp for the rotation, written back nearest the lerp
/// of the angles, lerp for positions. At an end of the clip, the one good side is held.
/// Returns whether any value changed.
pub(super) fn interpolate_run(
    rig: &Rig,
    joints: &[Joint],
    rows: &mut Rows,
    joint: usize,
    bad: RangeInclusive<usize>,
) -> bool {
    let original: Vec<Vec<f32>> = bad.clone().filter_map(|f| rows.get(f).cloned()).collect();
    let (first, last) = (*bad.start(), *bad.end());
    let before = first.checked_sub(1);
    let after = (last + 1 < rows.len()).then_some(last + 1);
    let (from, to) = match (before, after) {
        (Some(a), Some(b)) => (a, b),
        (Some(a), None) => (a, a),
        (None, Some(b)) => (b, b),
        (None, None) => return false,
    };
    let (axes, rotation_columns) = rotation_channels(&joints[joint]);
    let positions = position_columns(&joints[joint]);
    let (start, end) = (rows[from].clone(), rows[to].clone());
    let (q0, q1) = (
        rig.local_rotation(joint, &start),
        rig.local_rotation(joint, &end),
    );
    for frame in bad.clone() {
        let blend = if to == from {
            0.0
        } else {
            (frame - from) as f32 / (to - from) as f32
        };
        for column in positions.iter().flatten() {
            rows[frame][*column] = start[*column] + (end[*column] - start[*column]) * blend;
        }
        if !axes.is_empty() {
            let near: Vec<f64> = rotation_columns
                .iter()
                .map(|&c| f64::from(start[c] + (end[c] - start[c]) * blend))
                .collect();
            let rotation = q0.slerp(q1, blend).as_dquat();
            for (column, angle) in rotation_columns
                .iter()
                .zip(euler::angles_for(rotation, &axes, &near))
            {
                rows[frame][*column] = angle as f32;
            }
        }
    }
    bad.zip(original).any(|(frame, was)| rows[frame] != was)
}

/// Frozen runs inside motion (lint's `frozen`: the first row of a run is the last good one)
/// and values the parser held for NaN or inf, each bridged from the good frames around it.
pub(super) fn fill(
    rig: &Rig,
    joints: &[Joint],
    rows: &mut Rows,
    findings: &[Finding],
    warnings: &[kinema_bvh::Warning],
    changes: &mut Vec<Change>,
) {
    for finding in findings.iter().filter(|f| f.kind == FindingKind::Frozen) {
        let bad = finding.frame + 1..=finding.last_frame;
        if bad.is_empty() {
            continue;
        }
        let mut changed = false;
        for joint in 0..joints.len() {
            changed |= interpolate_run(rig, joints, rows, joint, bad.clone());
        }
        // A run to the clip's end has no good frame after it to bridge to.
        if !changed {
            continue;
        }
        changes.push(Change {
            fix: "fill",
            joint: String::new(),
            frames: bad,
            detail: format!("a frozen run bridged ({})", finding.detail),
        });
    }
    // The values the parser held for NaN and inf (its warnings say where).
    let width = rows.first().map_or(0, Vec::len).max(1);
    let owner = channel_owners(joints, width);
    let mut held: Vec<Vec<usize>> = vec![Vec::new(); joints.len()];
    for warning in warnings {
        if let WarningKind::NonFiniteValues {
            held: positions, ..
        } = warning.kind()
        {
            for &position in positions {
                let (frame, channel) = (position / width, position % width);
                if let Some(&joint) = owner.get(channel) {
                    held[joint].push(frame);
                }
            }
        }
    }
    for (joint, frames) in held.iter_mut().enumerate() {
        frames.sort_unstable();
        frames.dedup();
        for run in runs(frames) {
            if !interpolate_run(rig, joints, rows, joint, run.clone()) {
                continue;
            }
            changes.push(Change {
                fix: "fill",
                joint: joints[joint].name().to_owned(),
                frames: run,
                detail: "values written as NaN or inf, bridged".into(),
            });
        }
    }
}

/// Rotation pops and root pops that come back within a few frames (a spike, not a step)
/// replaced by the blend of the frames on either side. A pop that does not return is a step
/// in the capture and stays.
pub(super) fn despike(
    rig: &Rig,
    joints: &[Joint],
    rows: &mut Rows,
    findings: &[Finding],
    height: f32,
    changes: &mut Vec<Change>,
) {
    let names = rig.point_names();
    // What this pass bridged, per joint: a pop's return, reported as a pop of its own, is
    // measured from a frame already mended and must be left alone.
    let mut bridged: Vec<(usize, RangeInclusive<usize>)> = Vec::new();
    for finding in findings {
        let returned_within = match finding.kind {
            FindingKind::RotationPop | FindingKind::RootPop => MAX_SPIKE_FRAMES,
            _ => continue,
        };
        let Some(joint) = names[..rig.joint_count()]
            .iter()
            .position(|name| *name == finding.joint)
        else {
            continue;
        };
        let Some(before) = finding.frame.checked_sub(1) else {
            continue;
        };
        if bridged
            .iter()
            .any(|(j, run)| *j == joint && (run.contains(&before) || run.contains(&finding.frame)))
        {
            continue;
        }
        let last = (finding.frame + returned_within).min(rows.len().saturating_sub(1));
        let pop = distance(rig, joints, &rows[before], &rows[finding.frame], joint);
        let back = (finding.frame + 1..=last).find(|&frame| {
            let back = distance(rig, joints, &rows[before], &rows[frame], joint);
            // Most of the way back, as it left: a quarter of the pop's turn and travel, with
            // room for the motion of the frames between.
            back.0 < (pop.0 * 0.25).max(10.0) && back.1 <= (pop.1 * 0.25).max(0.01 * height)
        });
        let Some(back) = back else {
            continue;
        };
        let bad = finding.frame..=back - 1;
        if !interpolate_run(rig, joints, rows, joint, bad.clone()) {
            continue;
        }
        bridged.push((joint, bad.clone()));
        changes.push(Change {
            fix: "despike",
            joint: finding.joint.clone(),
            frames: bad,
            detail: format!(
                "a {} that returned ({})",
                finding.kind.name(),
                finding.detail
            ),
        });
    }
}

/// How far `joint` is from `a` to `b`: its turn (degrees) and the travel of its position
/// channels (file units, summed over the axes).
fn distance(rig: &Rig, joints: &[Joint], a: &[f32], b: &[f32], joint: usize) -> (f32, f32) {
    let turned = rig
        .local_rotation(joint, a)
        .angle_between(rig.local_rotation(joint, b))
        .to_degrees();
    let moved: f32 = position_columns(&joints[joint])
        .iter()
        .flatten()
        .map(|&c| (a[c] - b[c]).abs())
        .sum();
    (turned, moved)
}

/// Which joint owns each channel column.
fn channel_owners(joints: &[Joint], width: usize) -> Vec<usize> {
    let mut owner = vec![0; width];
    for (index, joint) in joints.iter().enumerate() {
        for channel in joint.channels() {
            if let Some(slot) = owner.get_mut(channel.motion_index()) {
                *slot = index;
            }
        }
    }
    owner
}

/// Consecutive runs of the sorted `frames`.
pub(super) fn runs(frames: &[usize]) -> Vec<RangeInclusive<usize>> {
    let mut runs: Vec<RangeInclusive<usize>> = Vec::new();
    for &frame in frames {
        match runs.last_mut() {
            Some(run) if *run.end() + 1 == frame => *run = *run.start()..=frame,
            _ => runs.push(frame..=frame),
        }
    }
    runs
}
