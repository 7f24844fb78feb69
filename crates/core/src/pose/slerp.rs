//! Fast slerp for a whole pose at one blend factor.
//!
//! How it works (Eberly, "A Fast and Accurate Algorithm for Computing SLERP"):
//! `sin(tθ)/sin θ` is a power series in `x - 1`, where `x = cos θ`, whose coefficients depend
//! only on `t`. A pose blends every joint with the same `t`, so the coefficients are computed
//! once per pose and each joint costs two short polynomials instead of `acos` and three
//! `sin`s. Neighbouring mocap frames are close (x near 1), where the truncated series is
//! accurate to f32 precision; far-apart rotations fall back to the exact formula.

use glam::{Quat, Vec4};

/// Enough for |x - 1| <= 0.15: the first dropped term is below 6e-8 (|a_6| < 0.0053 t).
/// GPU FK's slerp (gpu_fk/fk.wgsl) reads this and the next through the generated prelude.
pub const SERIES_TERMS: usize = 6;

/// Below this `x - 1` the series' truncation error could show; use the exact formula.
pub const SERIES_MIN_X_MINUS_1: f32 = -0.15;

/// The series coefficients for one blend factor `t` and for `1 - t`.
#[derive(Clone, Copy, Debug)]
pub struct SlerpWeights {
    t: f32,
    /// Lane 0: the series for `1 - t` (weight of the start); lane 1: for `t` (the end). Both
    /// polynomials run in one SIMD Horner loop.
    coefficients: [Vec4; SERIES_TERMS],
}

impl SlerpWeights {
    pub fn new(t: f32) -> SlerpWeights {
        let from_start = coefficients(1.0 - t);
        let from_end = coefficients(t);
        SlerpWeights {
            t,
            coefficients: std::array::from_fn(|i| Vec4::new(from_start[i], from_end[i], 0.0, 0.0)),
        }
    }

    /// Spherical interpolation from `start` to `end` along the shorter arc.
    #[inline]
    pub fn slerp(&self, start: Quat, end: Quat) -> Quat {
        let a = Vec4::from(start);
        let mut b = Vec4::from(end);
        let mut x = a.dot(b);
        if x < 0.0 {
            b = -b;
            x = -x;
        }
        let y = x - 1.0;
        if y < SERIES_MIN_X_MINUS_1 {
            return exact_slerp(a, b, x, self.t);
        }
        let weights = horner(&self.coefficients, Vec4::splat(y));
        Quat::from_vec4(a * weights.x + b * weights.y)
    }
}

/// `a_0 = t`, `a_i = a_{i-1} (t² - i²) / (i (2i + 1))`.
fn coefficients(t: f32) -> [f32; SERIES_TERMS] {
    let mut coefficients = [0.0; SERIES_TERMS];
    let mut a = t as f64;
    let t2 = (t as f64) * (t as f64);
    for (i, coefficient) in coefficients.iter_mut().enumerate() {
        if i > 0 {
            let i = i as f64;
            a *= (t2 - i * i) / (i * (2.0 * i + 1.0));
        }
        *coefficient = a as f32;
    }
    coefficients
}

#[inline(always)]
fn horner(coefficients: &[Vec4; SERIES_TERMS], y: Vec4) -> Vec4 {
    let mut sum = coefficients[SERIES_TERMS - 1];
    for &coefficient in coefficients[..SERIES_TERMS - 1].iter().rev() {
        // Plain multiply-add: `mul_add` is a libm call unless the target has FMA.
        sum = sum * y + coefficient;
    }
    sum
}

#[cold]
fn exact_slerp(a: Vec4, b: Vec4, x: f32, t: f32) -> Quat {
    let theta = x.min(1.0).acos();
    let sin_theta = theta.sin();
    let weight_start = ((1.0 - t) * theta).sin() / sin_theta;
    let weight_end = (t * theta).sin() / sin_theta;
    Quat::from_vec4(a * weight_start + b * weight_end)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DQuat, DVec3};

    /// Reference slerp in f64 from the definition.
    fn reference(a: DQuat, b: DQuat, t: f64) -> DQuat {
        let b = if a.dot(b) < 0.0 { -b } else { b };
        let theta = a.dot(b).clamp(-1.0, 1.0).acos();
        if theta < 1e-12 {
            return a;
        }
        let s = theta.sin();
        a * (((1.0 - t) * theta).sin() / s) + b * ((t * theta).sin() / s)
    }

    #[test]
    fn matches_the_definition_for_near_and_far_rotations() {
        let axis = DVec3::new(0.3, -0.8, 0.52).normalize();
        let start = DQuat::from_axis_angle(DVec3::new(1.0, 0.2, 0.0).normalize(), 0.7);
        for angle_degrees in [
            0.0, 0.01, 0.5, 3.0, 15.0, 40.0, 60.0, 90.0, 170.0, 179.9, 250.0,
        ] {
            let end = start * DQuat::from_axis_angle(axis, f64::to_radians(angle_degrees));
            for t in [0.0, 0.1, 0.25, 0.5, 0.77, 1.0] {
                let expected = reference(start, end, t);
                let got = SlerpWeights::new(t as f32).slerp(start.as_quat(), end.as_quat());
                let error = (got.as_dquat() - expected).length();
                assert!(error < 2e-6, "angle {angle_degrees} t {t}: error {error}");
            }
        }
    }
}
