//! `--lift`: where the figure's lowest point dips under the floor (lint's below-floor), the
//! roots are raised along the up axis by just as much, so it stays on the floor. The floor
//! is lint's: the median over frames of the lowest point (`lint::floor_from_lowest`).
//!
//! The lift runs over each whole dip, from where the lowest point goes under the floor to
//! where it comes back, so it starts and ends at zero and is as smooth as the foot's own
//! path: no blend is needed. Frames outside the dips keep their values.

use kinema_bvh::Joint;

use super::repair::Rows;
use super::{Change, FixError};
use crate::analysis::UpAxis;
use crate::analysis::lint::floor_from_lowest;
use crate::edit::convert::position_columns;
use crate::pose::{Rig, TranslationMode};

/// Raises the roots over every dip deeper than `threshold` (file units) under the floor.
pub(super) fn lift(
    rig: &Rig,
    joints: &[Joint],
    rows: &mut Rows,
    up: UpAxis,
    threshold: f32,
    changes: &mut Vec<Change>,
) -> Result<(), FixError> {
    let mut pose = rig.new_pose();
    let lowest: Vec<(usize, f32)> = rows
        .iter()
        .map(|row| {
            rig.evaluate_values(row, TranslationMode::Auto, &mut pose);
            pose.positions().map(|p| up.height_of(p)).enumerate().fold(
                (0, f32::INFINITY),
                |low, (point, h)| {
                    if h < low.1 { (point, h) } else { low }
                },
            )
        })
        .collect();
    let floor = floor_from_lowest(&mut lowest.iter().map(|&(_, h)| h).collect::<Vec<_>>());
    let need: Vec<f32> = lowest.iter().map(|&(_, h)| (floor - h).max(0.0)).collect();
    let dips = dips(&need, threshold);
    if dips.is_empty() {
        return Ok(());
    }
    let roots: Vec<usize> = (0..joints.len())
        .filter(|&j| joints[j].parent().is_none())
        .collect();
    let mut columns = Vec::new();
    for &root in &roots {
        let column = position_columns(&joints[root])[up.index()].ok_or_else(|| {
            FixError::Lift(format!(
                "the root `{}` has no {up} position channel to raise",
                joints[root].name()
            ))
        })?;
        columns.push(column);
    }
    for dip in dips {
        for frame in dip.clone() {
            for &column in &columns {
                rows[frame][column] += need[frame] * up.sign();
            }
        }
        let (deepest, point) = dip
            .clone()
            .map(|frame| (need[frame], lowest[frame].0))
            .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
        changes.push(Change {
            fix: "lift",
            joint: joints[roots[0]].name().to_owned(),
            frames: dip,
            detail: format!(
                "raised by up to {deepest:.3} so `{}` stays on the floor at {floor:.3}",
                rig.point_names()[point]
            ),
        });
    }
    Ok(())
}

/// The frames of each dip that goes deeper than `threshold`: the whole run around it where
/// the lowest point is under the floor at all.
fn dips(need: &[f32], threshold: f32) -> Vec<std::ops::RangeInclusive<usize>> {
    let mut dips = Vec::new();
    let mut frame = 0;
    while frame < need.len() {
        if need[frame] <= threshold {
            frame += 1;
            continue;
        }
        let mut first = frame;
        while first > 0 && need[first - 1] > 0.0 {
            first -= 1;
        }
        let mut last = frame;
        while last + 1 < need.len() && need[last + 1] > 0.0 {
            last += 1;
        }
        dips.push(first..=last);
        frame = last + 1;
    }
    dips
}

#[cfg(test)]
mod tests {
    use super::dips;

    #[test]
    fn a_dip_runs_from_under_the_floor_to_back_on_it() {
        let need = [0.0, 0.1, 0.5, 1.2, 0.4, 0.0, 0.0, 0.3, 0.0, 2.0];
        assert_eq!(dips(&need, 1.0), vec![1..=4, 9..=9]);
        assert_eq!(dips(&need, 5.0), vec![]);
    }
}
