//! Rotations back to channel values: the inverse of `Rig::local_rotation`, for writing a
//! rotation (resampled by slerp, or turned upright) into a joint's own rotation channels.
//!
//! How it works: three distinct axes `i, j, k` in CHANNELS order mean `R = Ri(a)·Rj(b)·Rk(c)`
//! (intrinsic, as FK reads them); `b` comes from the matrix entry `R[i][k]` and `a`, `c` from
//! two atan2s, with the sign of the permutation. Of the two solutions and the 360° turns of
//! each angle, the one nearest `near` (the values around it in the file) is kept, so a
//! rewritten clip stays continuous where the source was. Joints with one or two rotation
//! channels take the best angles of that smaller family.

use glam::{DMat3, DQuat, DVec3};
use kinema_bvh::Axis;

/// Channel values in degrees, one per axis of `axes` (1 to 3 distinct axes, in CHANNELS
/// order), whose product is `rotation` (for 1 or 2 axes: the nearest rotation of that form),
/// chosen nearest `near`.
pub fn angles_for(rotation: DQuat, axes: &[Axis], near: &[f64]) -> Vec<f64> {
    let m = DMat3::from_quat(rotation.normalize());
    // `element(r, c)`: row r, column c.
    let element = |r: usize, c: usize| m.col(c)[r];
    let index = |axis: Axis| axis as usize;
    let solution = match axes {
        [] => Vec::new(),
        [only] => vec![single_axis_angle(rotation, *only)],
        [first, second] => {
            // The two given axes, then the remaining one, which should stay near zero.
            let third = [Axis::X, Axis::Y, Axis::Z]
                .into_iter()
                .find(|a| a != first && a != second)
                .unwrap_or(Axis::X);
            let all = three_axes(&element, [index(*first), index(*second), index(third)]);
            let best = nearest(all, &[near_or(near, 0), near_or(near, 1), 0.0]);
            best[..2].to_vec()
        }
        [first, second, third, ..] => {
            let all = three_axes(&element, [index(*first), index(*second), index(*third)]);
            nearest(all, &[near_or(near, 0), near_or(near, 1), near_or(near, 2)]).to_vec()
        }
    };
    solution
        .iter()
        .enumerate()
        .map(|(n, angle)| unwrap_near(*angle, near_or(near, n)))
        .collect()
}

fn near_or(near: &[f64], n: usize) -> f64 {
    near.get(n).copied().unwrap_or(0.0)
}

fn single_axis_angle(rotation: DQuat, axis: Axis) -> f64 {
    let component = match axis {
        Axis::X => rotation.x,
        Axis::Y => rotation.y,
        Axis::Z => rotation.z,
    };
    (2.0 * component.atan2(rotation.w)).to_degrees()
}

/// Both Tait-Bryan solutions (degrees) of `R = Ri(a)·Rj(b)·Rk(c)`.
fn three_axes(element: &impl Fn(usize, usize) -> f64, [i, j, k]: [usize; 3]) -> [[f64; 3]; 2] {
    // +1 for the cyclic orders (XYZ, YZX, ZXY), -1 for the others.
    let sign = if (j + 3 - i) % 3 == 1 { 1.0 } else { -1.0 };
    let sin_b = (sign * element(i, k)).clamp(-1.0, 1.0);
    let b = sin_b.asin();
    let (a, c) = if sin_b.abs() < 1.0 - 1e-12 {
        (
            (-sign * element(j, k)).atan2(element(k, k)),
            (-sign * element(i, j)).atan2(element(i, i)),
        )
    } else {
        // Gimbal lock: only a ± c is defined; put it all in `a`.
        ((sign * element(k, j)).atan2(element(j, j)), 0.0)
    };
    let first = [a, b, c].map(f64::to_degrees);
    let pi = 180.0;
    let second = [first[0] + pi, pi - first[1], first[2] + pi];
    [first, second]
}

/// The solution whose angles (each unwrapped towards `near`) are nearest `near`.
fn nearest(solutions: [[f64; 3]; 2], near: &[f64; 3]) -> [f64; 3] {
    let distance = |angles: &[f64; 3]| -> f64 {
        angles
            .iter()
            .zip(near)
            .map(|(angle, near)| (unwrap_near(*angle, *near) - near).abs())
            .sum()
    };
    if distance(&solutions[1]) < distance(&solutions[0]) {
        solutions[1]
    } else {
        solutions[0]
    }
}

/// `angle` plus the whole turns that bring it nearest `near`.
fn unwrap_near(angle: f64, near: f64) -> f64 {
    angle + ((near - angle) / 360.0).round() * 360.0
}

/// The rotation the channel values give, as FK reads them (for checks and tests).
pub fn rotation_of(axes: &[Axis], degrees: &[f64]) -> DQuat {
    axes.iter()
        .zip(degrees)
        .fold(DQuat::IDENTITY, |rotation, (axis, angle)| {
            let axis = match axis {
                Axis::X => DVec3::X,
                Axis::Y => DVec3::Y,
                Axis::Z => DVec3::Z,
            };
            rotation * DQuat::from_axis_angle(axis, angle.to_radians())
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    const ORDERS: [[Axis; 3]; 6] = [
        [Axis::X, Axis::Y, Axis::Z],
        [Axis::X, Axis::Z, Axis::Y],
        [Axis::Y, Axis::X, Axis::Z],
        [Axis::Y, Axis::Z, Axis::X],
        [Axis::Z, Axis::X, Axis::Y],
        [Axis::Z, Axis::Y, Axis::X],
    ];

    fn same_rotation(a: DQuat, b: DQuat) -> bool {
        a.dot(b).abs() > 1.0 - 1e-9
    }

    #[test]
    fn every_order_round_trips_and_stays_near_the_reference() {
        let samples = [
            [10.0, 20.0, 30.0],
            [-170.0, 45.0, 95.0],
            [0.0, 89.9, 0.0],
            [300.0, -60.0, 720.5],
            [5.0, 90.0, 7.0],
        ];
        for axes in ORDERS {
            for angles in samples {
                let rotation = rotation_of(&axes, &angles);
                let back = angles_for(rotation, &axes, &angles);
                assert!(
                    same_rotation(rotation_of(&axes, &back), rotation),
                    "{axes:?} {angles:?} -> {back:?}"
                );
                let away_from_lock = (angles[1].rem_euclid(180.0) - 90.0).abs() > 1.0;
                if away_from_lock {
                    for (got, want) in back.iter().zip(angles) {
                        assert!(
                            (got - want).abs() < 1e-6,
                            "{axes:?}: {back:?} vs {angles:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn one_and_two_axes_recover_their_angles() {
        let rotation = rotation_of(&[Axis::Z], &[370.0]);
        assert!((angles_for(rotation, &[Axis::Z], &[360.0])[0] - 370.0).abs() < 1e-9);
        let axes = [Axis::Y, Axis::X];
        let rotation = rotation_of(&axes, &[30.0, -20.0]);
        let back = angles_for(rotation, &axes, &[0.0, 0.0]);
        assert!(
            (back[0] - 30.0).abs() < 1e-9 && (back[1] + 20.0).abs() < 1e-9,
            "{back:?}"
        );
    }
}
