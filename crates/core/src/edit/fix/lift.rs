//! `--lift`: where the figure's lowest point dips under the floor (lint's below-floor), the
//! joints that carry the travel are raised along the up axis by just as much, so it stays on
//! the floor. The floor is lint's: the median over frames of the lowest point
//! (`lint::floor_from_lowest`).
//!
//! Each dip lint found is lifted whole, from where the lowest point goes under the floor to
//! where it is back on it (to within a thousandth of the figure's height), so the lift starts
//! and ends at next to nothing: no blend is needed, and frames outside the dips keep their
//! values. Dips lint did not report are left alone.

use std::ops::RangeInclusive;

use kinema_bvh::Joint;

use super::repair::Rows;
use super::{Change, FixError};
use crate::analysis::UpAxis;
use crate::analysis::lint::{Finding, FindingKind, floor_from_lowest};
use crate::edit::convert::{position_columns, travelling_joints};
use crate::pose::{Pose, Rig, TranslationMode};

/// Raises the travel over each dip that contains one of lint's below-floor `findings`.
pub(super) fn lift(
    rig: &Rig,
    joints: &[Joint],
    rows: &mut Rows,
    (up, height): (UpAxis, f32),
    findings: &[Finding],
    changes: &mut Vec<Change>,
) -> Result<(), FixError> {
    let found: Vec<RangeInclusive<usize>> = findings
        .iter()
        .filter(|f| f.kind == FindingKind::BelowFloor)
        .map(|f| f.frame..=f.last_frame.max(f.frame))
        .collect();
    if found.is_empty() {
        return Ok(());
    }
    let lowest = lowest_points(rig, rows, up);
    let floor = floor_from_lowest(&mut lowest.iter().map(|&(_, h)| h).collect::<Vec<_>>());
    let need: Vec<f32> = lowest.iter().map(|&(_, h)| (floor - h).max(0.0)).collect();
    let dips = dips(&need, &found, 1e-3 * height);
    if dips.is_empty() {
        return Ok(());
    }
    let carriers = carriers(joints, up)?;
    let names: Vec<&str> = carriers.iter().map(|&(j, _)| joints[j].name()).collect();
    for dip in &dips {
        for frame in dip.clone() {
            for &(_, column) in &carriers {
                rows[frame][column] += need[frame] * up.sign();
            }
        }
        let (deepest, point) = dip
            .clone()
            .map(|frame| (need[frame], lowest[frame].0))
            .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
        changes.push(Change {
            fix: "lift",
            joint: names.join(","),
            frames: dip.clone(),
            detail: format!(
                "raised by up to {deepest:.3} so `{}` stays on the floor at {floor:.3}",
                rig.point_names()[point]
            ),
        });
    }
    // Measured on what it made: the lowest point of every lifted frame on the floor.
    let mut pose = rig.new_pose();
    for frame in dips.into_iter().flatten() {
        let (_, lowest) = lowest_at(rig, &rows[frame], up, &mut pose);
        if lowest < floor - 1e-3 * height {
            return Err(FixError::Check(format!(
                "after --lift frame {frame} is {} under the floor",
                floor - lowest
            )));
        }
    }
    Ok(())
}

/// Each frame's lowest point and its height along `up`.
fn lowest_points(rig: &Rig, rows: &Rows, up: UpAxis) -> Vec<(usize, f32)> {
    let mut pose = rig.new_pose();
    rows.iter()
        .map(|row| lowest_at(rig, row, up, &mut pose))
        .collect()
}

/// `row`'s lowest point (`place::lowest_point`).
fn lowest_at(rig: &Rig, row: &[f32], up: UpAxis, pose: &mut Pose) -> (usize, f32) {
    rig.evaluate_values(row, TranslationMode::Auto, pose);
    super::place::lowest_point(pose, up)
}

/// The joints that carry the travel (`travelling_joints`: a root, or the hips under a still
/// root) and their up position column. A carrier under a joint that turns cannot be raised
/// along the up axis by its own channel, so that is refused.
fn carriers(joints: &[Joint], up: UpAxis) -> Result<Vec<(usize, usize)>, FixError> {
    let turns = |joint: &Joint| joint.channels().iter().any(|c| c.kind().is_rotation());
    let mut carriers = Vec::new();
    for carrier in travelling_joints(joints) {
        let joint = &joints[carrier];
        let mut above = joint.parent();
        while let Some(parent) = above {
            if turns(&joints[parent]) {
                return Err(FixError::Lift(format!(
                    "`{}` carries the travel under `{}`, which turns: it cannot be raised \
                     along {up}",
                    joint.name(),
                    joints[parent].name()
                )));
            }
            above = joints[parent].parent();
        }
        let column = position_columns(joint)[up.index()].ok_or_else(|| {
            FixError::Lift(format!(
                "`{}` has no {up} position channel to raise",
                joint.name()
            ))
        })?;
        carriers.push((carrier, column));
    }
    if carriers.is_empty() {
        return Err(FixError::Lift(
            "no joint has position channels to raise".into(),
        ));
    }
    Ok(carriers)
}

/// The whole dip around each of `found`: the run, through it, where the lowest point is more
/// than `epsilon` under the floor. Dips that overlap are one.
fn dips(need: &[f32], found: &[RangeInclusive<usize>], epsilon: f32) -> Vec<RangeInclusive<usize>> {
    let under = |frame: usize| need.get(frame).is_some_and(|&n| n > epsilon);
    let mut dips: Vec<RangeInclusive<usize>> = Vec::new();
    for range in found {
        let Some(mut first) = range.clone().find(|&f| under(f)) else {
            continue;
        };
        let mut last = range.clone().rev().find(|&f| under(f)).unwrap_or(first);
        while first > 0 && under(first - 1) {
            first -= 1;
        }
        while under(last + 1) {
            last += 1;
        }
        match dips.last_mut() {
            Some(previous) if *previous.end() + 1 >= first => {
                *previous = *previous.start()..=last.max(*previous.end());
            }
            _ => dips.push(first..=last),
        }
    }
    dips
}

#[cfg(test)]
mod tests {
    use super::dips;

    #[test]
    fn a_dip_runs_from_under_the_floor_to_back_on_it() {
        let need = [0.0, 0.1, 0.5, 1.2, 0.4, 0.0, 0.0, 0.3, 0.0, 2.0];
        // Found at frame 3 and at frame 9: each whole dip around them; frame 7 was not found.
        assert_eq!(dips(&need, &[3..=3, 9..=9], 0.01), vec![1..=4, 9..=9]);
        // Two findings in one dip make one.
        assert_eq!(dips(&need, &[2..=2, 4..=4], 0.01), vec![1..=4]);
        // Under epsilon is on the floor.
        assert_eq!(dips(&need, &[2..=2], 0.2), vec![2..=4]);
        assert_eq!(dips(&need, &[5..=6], 0.01), vec![]);
    }
}
