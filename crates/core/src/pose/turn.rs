//! A rotation channel's turn, fast: the half-angle sine and cosine of a channel value in
//! degrees, and a quaternion turned about a coordinate axis by it.
//!
//! Why not `f32::sin_cos`: every joint of every frame turns up to three times, so these two
//! were most of a pose's cost (a libm call per channel, and a normalisation per joint).
//! Here the angle is reduced to ±π/4 in f64 (exact for any angle a file holds) and the sine
//! and cosine are the classic minimax polynomials on that range (Cephes' `sinf`/`cosf`
//! coefficients), within 2 ulp of f32, with no call.

use glam::Quat;
use kinema_bvh::Axis;

/// Half of `degrees`, in radians: the angle a unit quaternion's terms are the sine and
/// cosine of.
fn half_radians(degrees: f32) -> f64 {
    f64::from(degrees) * (std::f64::consts::PI / 360.0)
}

/// `(sin, cos)` of half the angle `degrees`.
#[inline]
pub fn half_angle_sin_cos(degrees: f32) -> (f32, f32) {
    let x = half_radians(degrees);
    let turns = x * std::f64::consts::FRAC_2_PI;
    if !turns.is_finite() || turns.abs() >= 1e9 {
        // Not finite, or beyond any real angle: the library's answer (NaN for NaN).
        return (x as f32).sin_cos();
    }
    // Rounded to the nearest quarter turn by truncation (`f64::round` is a libm call on
    // baseline x86-64).
    let quarter_turns = (turns + 0.5f64.copysign(turns)) as i64;
    let r = (x - quarter_turns as f64 * std::f64::consts::FRAC_PI_2) as f32;
    let r2 = r * r;
    let sin = r + r * r2 * (-1.666_665_5e-1 + r2 * (8.332_161e-3 + r2 * -1.951_529_6e-4));
    let cos =
        1.0 - 0.5 * r2 + r2 * r2 * (4.166_664_6e-2 + r2 * (-1.388_731_6e-3 + r2 * 2.443_315_7e-5));
    // Within one joint's channel the quadrant rarely changes from frame to frame, so this
    // branch predicts well (a branch-free select measured slower).
    match quarter_turns.rem_euclid(4) {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

/// `rotation * (the turn about axis with half-angle sine and cosine s, c)`, with the terms
/// that are zero for a coordinate axis left out. Plain `[x, y, z, w]` rather than `Quat`:
/// the scalar arithmetic needs no shuffles in and out of a SIMD register.
#[inline]
pub fn then_about_axis([x, y, z, w]: [f32; 4], axis: Axis, (s, c): (f32, f32)) -> [f32; 4] {
    match axis {
        Axis::X => [w * s + x * c, y * c + z * s, z * c - y * s, w * c - x * s],
        Axis::Y => [x * c - z * s, w * s + y * c, x * s + z * c, w * c - y * s],
        Axis::Z => [x * c + y * s, y * c - x * s, w * s + z * c, w * c - z * s],
    }
}

/// `rotation` scaled back to unit length, for one that is within a few ulp of it (a product
/// of unit turns): one Newton step of 1/sqrt from 1, no square root or division.
#[inline]
pub fn renormalized([x, y, z, w]: [f32; 4]) -> Quat {
    let scale = 1.5 - 0.5 * (x * x + y * y + z * z + w * w);
    Quat::from_xyzw(x * scale, y * scale, z * scale, w * scale)
}

#[cfg(test)]
mod tests {
    use glam::{DQuat, DVec3};

    use super::*;

    #[test]
    fn the_polynomials_are_within_2_ulp_of_the_exact_half_angle() {
        let mut worst = 0.0f64;
        // Every 0.01° over ±1,000°, and a few angles files really hold.
        let samples = (-100_000..=100_000).map(|step| step as f32 * 0.01).chain([
            0.0, -0.0, 90.0, 180.0, -180.0, 360.0, 720.5, 12345.678, -98765.4,
        ]);
        for degrees in samples {
            let (sin, cos) = half_angle_sin_cos(degrees);
            let (exact_sin, exact_cos) = half_radians(degrees).sin_cos();
            worst = worst
                .max((f64::from(sin) - exact_sin).abs())
                .max((f64::from(cos) - exact_cos).abs());
        }
        assert!(worst < 2.0 * f64::from(f32::EPSILON), "worst error {worst}");
    }

    #[test]
    fn non_finite_angles_give_nan_not_garbage() {
        assert!(half_angle_sin_cos(f32::NAN).0.is_nan());
        assert!(half_angle_sin_cos(f32::INFINITY).1.is_nan());
    }

    #[test]
    fn turning_about_an_axis_is_the_full_product() {
        let start = Quat::from_xyzw(0.1, -0.7, 0.3, 0.6).normalize();
        let mut rotation = start;
        let mut exact = start.as_dquat();
        for (step, axis) in [Axis::X, Axis::Y, Axis::Z, Axis::Y, Axis::X, Axis::Z]
            .into_iter()
            .enumerate()
        {
            let degrees = 21.0 + 109.0 * step as f32 - if step % 2 == 0 { 172.0 } else { 0.0 };
            let unit = match axis {
                Axis::X => DVec3::X,
                Axis::Y => DVec3::Y,
                Axis::Z => DVec3::Z,
            };
            exact *= DQuat::from_axis_angle(unit, f64::from(degrees).to_radians());
            rotation = renormalized(then_about_axis(
                rotation.to_array(),
                axis,
                half_angle_sin_cos(degrees),
            ));
            let error = (rotation.as_dquat() - exact).length();
            assert!(error < 1e-6, "{axis:?} after {step} turns: {error}");
        }
    }

    #[test]
    fn renormalizing_a_near_unit_quaternion_gives_unit_length() {
        let near = [0.5 * (1.0 + 3e-7); 4];
        assert!((renormalized(near).length() - 1.0).abs() < 1e-7);
    }
}
