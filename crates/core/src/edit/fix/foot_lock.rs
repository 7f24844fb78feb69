//! `--foot-lock`: feet that should stand still while planted, pinned there with two-bone IK
//! (hip, knee, ankle), blending in and out at the ends of each contact so the step does not
//! snap.
//!
//! How it works: a foot (a joint named foot or ankle, with a knee and a hip above it) is
//! planted over a run of frames where it is near the floor (lint's contact height), the
//! lowest of the feet and slow across the floor, for at least lint's contact time. Its pin is where it is, on average,
//! over the run. At each frame of the run the ankle's target is the pin (blended with where it
//! was over the first and last quarter); the knee bends about its own bend axis to make the
//! hip–ankle distance right (law of cosines), then the hip turns the leg onto the target, and
//! the ankle keeps its world orientation, so the foot does not tilt.

use glam::{Quat, Vec3};
use kinema_bvh::Joint;

use super::Change;
use super::repair::{Rows, runs};
use crate::analysis::UpAxis;
use crate::analysis::lint::Thresholds;
use crate::edit::convert::rotation_channels;
use crate::pose::{Pose, Rig, TranslationMode, euler};

/// Faster than this across the floor (heights per second), a foot is stepping, not planted:
/// a slide lint reports crawls at 0.2 to 0.5, the roll into the next step is faster.
const PLANTED_SPEED: f32 = 0.6;

/// A leg: hip, knee and ankle joints.
#[derive(Clone, Copy, Debug)]
struct Leg {
    hip: usize,
    knee: usize,
    ankle: usize,
}

/// Pins planted feet; fails (nothing changed) where the skeleton has no legs to pin.
pub(super) fn foot_lock(
    rig: &Rig,
    joints: &[Joint],
    rows: &mut Rows,
    (up, height): (UpAxis, f32),
    frame_time: f64,
    changes: &mut Vec<Change>,
) -> Result<(), String> {
    let legs = legs(rig);
    if legs.is_empty() {
        return Err(
            "the skeleton has no leg to pin: no joint named foot or ankle with a knee and a hip \
             above it"
                .into(),
        );
    }
    let thresholds = Thresholds::default();
    let mut pose = rig.new_pose();
    // Each frame's foot positions, before any pinning (a leg's IK does not move the others).
    let ankles: Vec<Vec<Vec3>> = rows
        .iter()
        .map(|row| {
            rig.evaluate_values(row, TranslationMode::Auto, &mut pose);
            legs.iter().map(|leg| pose.position(leg.ankle)).collect()
        })
        .collect();
    // Each frame's lowest foot; the floor is their median (lint's rule, over the feet).
    let lowest_foot: Vec<f32> = ankles
        .iter()
        .map(|feet| {
            feet.iter()
                .map(|&p| up.height_of(p))
                .fold(f32::MAX, f32::min)
        })
        .collect();
    if lowest_foot.is_empty() {
        return Ok(());
    }
    let floor = crate::analysis::lint::floor_from_lowest(&mut lowest_foot.clone());
    let contact = floor + thresholds.contact_height_fraction * height;
    let min_frames = ((thresholds.min_contact_seconds / frame_time).ceil() as usize).max(3);
    for (index, leg) in legs.iter().enumerate() {
        let planted: Vec<usize> = (0..rows.len())
            .filter(|&frame| {
                let foot = up.height_of(ankles[frame][index]);
                let lowest = lowest_foot[frame];
                // Slow across the floor too: a slide, not the roll from heel to toe that
                // starts the next step.
                let step = |from: usize, to: usize| {
                    let mut moved = ankles[to][index] - ankles[from][index];
                    moved[up.index()] = 0.0;
                    moved.length()
                };
                let speed = (frame.saturating_sub(1)..=(frame + 1).min(rows.len() - 1))
                    .collect::<Vec<_>>()
                    .windows(2)
                    .map(|pair| step(pair[0], pair[1]))
                    .fold(0.0, f32::max)
                    / frame_time as f32;
                foot < contact && foot <= lowest + 0.01 * height && speed < PLANTED_SPEED * height
            })
            .collect();
        for run in runs(&planted)
            .into_iter()
            .filter(|run| run.clone().count() >= min_frames)
        {
            let (first, last) = (*run.start(), *run.end());
            let pin =
                (first..=last).map(|f| ankles[f][index]).sum::<Vec3>() / (last - first + 1) as f32;
            let drift = (first..=last)
                .map(|f| ankles[f][index].distance(pin))
                .fold(0.0, f32::max);
            if drift < 1e-3 * height {
                continue;
            }
            let blend = ((last - first + 1) / 4).max(1);
            for frame in first..=last {
                let weight =
                    ((frame - first + 1).min(last + 1 - frame) as f32 / blend as f32).min(1.0);
                let target = ankles[frame][index].lerp(pin, weight);
                rig.evaluate_values(&rows[frame], TranslationMode::Auto, &mut pose);
                reach(rig, joints, &mut rows[frame], &pose, *leg, target);
            }
            changes.push(Change {
                fix: "foot-lock",
                joint: rig.point_names()[leg.ankle].clone(),
                frames: run,
                detail: format!("pinned; it slid {drift:.3} over the contact"),
            });
        }
    }
    Ok(())
}

/// Every leg: a joint named foot or ankle (the highest such in its chain), its parent the
/// knee, its grandparent the hip.
fn legs(rig: &Rig) -> Vec<Leg> {
    let names: Vec<String> = rig.point_names()[..rig.joint_count()]
        .iter()
        .map(|name| name.to_lowercase())
        .collect();
    let is_foot = |joint: usize| names[joint].contains("foot") || names[joint].contains("ankle");
    (0..names.len())
        .filter(|&joint| is_foot(joint) && !rig.parent(joint).is_some_and(is_foot))
        .filter_map(|ankle| {
            let knee = rig.parent(ankle)?;
            let hip = rig.parent(knee)?;
            Some(Leg { hip, knee, ankle })
        })
        .collect()
}

/// Turns the knee, then the hip, so that the ankle reaches `target`; the ankle keeps its world
/// orientation. Writes the three joints' rotation channels in `row`.
fn reach(rig: &Rig, joints: &[Joint], row: &mut [f32], pose: &Pose, leg: Leg, target: Vec3) {
    let world_rotation =
        |joint: usize| Quat::from_mat3a(&pose.world_from_point[joint].matrix3).normalize();
    let (a, b, c) = (
        pose.position(leg.hip),
        pose.position(leg.knee),
        pose.position(leg.ankle),
    );
    let (upper, lower) = (a.distance(b), b.distance(c));
    if upper < 1e-6 || lower < 1e-6 {
        return;
    }
    let reach = a
        .distance(target)
        .clamp((upper - lower).abs() + 1e-4, upper + lower - 1e-4);
    // The knee's interior angle now and the one that makes hip to ankle `reach` long.
    let now = (a - b).angle_between(c - b);
    let wanted = ((upper * upper + lower * lower - reach * reach) / (2.0 * upper * lower))
        .clamp(-1.0, 1.0)
        .acos();
    let bend_axis = (a - b)
        .cross(c - b)
        .try_normalize()
        .unwrap_or_else(|| world_rotation(leg.hip) * Vec3::X);
    // About (hip − knee) × (ankle − knee), a positive turn opens the knee.
    let knee_turn = Quat::from_axis_angle(bend_axis, wanted - now);
    let bent = b + knee_turn * (c - b);
    let hip_turn = Quat::from_rotation_arc(
        (bent - a).normalize_or_zero(),
        (target - a).normalize_or_zero(),
    );
    let hip_parent = rig.parent(leg.hip).map_or(Quat::IDENTITY, world_rotation);
    let (hip, knee, ankle) = (
        world_rotation(leg.hip),
        world_rotation(leg.knee),
        world_rotation(leg.ankle),
    );
    let new_hip = hip_turn * hip;
    let new_knee = hip_turn * knee_turn * knee;
    let local = [
        (leg.hip, hip_parent.inverse() * new_hip),
        (leg.knee, hip.inverse() * knee_turn * knee),
        (leg.ankle, new_knee.inverse() * ankle),
    ];
    for (joint, rotation) in local {
        let (axes, columns) = rotation_channels(&joints[joint]);
        if axes.is_empty() {
            continue;
        }
        let near: Vec<f64> = columns.iter().map(|&c| f64::from(row[c])).collect();
        for (column, angle) in
            columns
                .iter()
                .zip(euler::angles_for(rotation.as_dquat(), &axes, &near))
        {
            row[*column] = angle as f32;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reaching_puts_the_ankle_on_the_target_and_keeps_its_orientation() {
        let path = kinema_testkit::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
        let bvh = kinema_bvh::load(&path).unwrap();
        let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
        let leg = legs(&rig)[0];
        let mut row = bvh.motion().frame(30).unwrap().to_vec();
        let mut pose = rig.new_pose();
        rig.evaluate_values(&row, TranslationMode::Auto, &mut pose);
        let before = Quat::from_mat3a(&pose.world_from_point[leg.ankle].matrix3);
        let target = pose.position(leg.ankle) + Vec3::new(0.4, 0.3, -0.2);
        reach(&rig, bvh.skeleton().joints(), &mut row, &pose, leg, target);
        rig.evaluate_values(&row, TranslationMode::Auto, &mut pose);
        let reached = pose.position(leg.ankle);
        assert!(reached.distance(target) < 1e-3, "{reached} is not {target}");
        let after = Quat::from_mat3a(&pose.world_from_point[leg.ankle].matrix3);
        assert!(after.angle_between(before) < 1e-3);
    }
}
