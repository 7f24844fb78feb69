//! A rotation channel's turn, fast: the half-angle sine and cosine of a channel value in
//! degrees, and a quaternion turned about a coordinate axis by it.
//!
//! Why not `f32::sin_cos`: every joint of every frame turns up to three times, so these two
//! were most of a pose's cost (a libm call per channel, and a normalisation per joint).
//! Here the angle is reduced in degrees, exactly, to ±90° (±π/4 of half-angle) and the sine
//! and cosine are the classic minimax polynomials on that range (Cephes' `sinf`/`cosf`
//! coefficients), within 2 ulp of f32, with no call and no branch: a whole frame's turns
//! (`Turns`) are computed four at a time, which took their share of loading a library from
//! about a third of its CPU time to a fifth.

use glam::Quat;
use kinema_bvh::Axis;

/// Half of `degrees`, in radians: the angle a unit quaternion's terms are the sine and
/// cosine of.
fn half_radians(degrees: f32) -> f64 {
    f64::from(degrees) * (std::f64::consts::PI / 360.0)
}

/// Whether the branch-free path takes `degrees`: below 1e7° its reduction is exact (see
/// `reduced_sin_cos`); NaN is not.
#[inline(always)]
fn reducible(degrees: f32) -> bool {
    degrees.abs() < 1e7
}

/// `(sin, cos)` of half the angle `degrees`.
#[inline]
pub fn half_angle_sin_cos(degrees: f32) -> (f32, f32) {
    if reducible(degrees) {
        reduced_sin_cos(degrees)
    } else {
        beyond_any_real_angle(degrees)
    }
}

/// Not finite, or beyond any angle a file really holds: through f64 and the library (NaN for
/// NaN).
#[cold]
fn beyond_any_real_angle(degrees: f32) -> (f32, f32) {
    let (sin, cos) = half_radians(degrees).sin_cos();
    (sin as f32, cos as f32)
}

/// `half_angle_sin_cos` for `reducible` angles, without a branch.
#[inline(always)]
fn reduced_sin_cos(degrees: f32) -> (f32, f32) {
    // The nearest multiple of 180° (a quarter turn of the half-angle), rounded by the add:
    // 1.5 × 2^23 leaves no fraction bits, and its low bits count the quarter turns.
    const ROUNDER: f32 = 12_582_912.0;
    let shifted = degrees * (1.0 / 180.0) + ROUNDER;
    let quarter_turns = shifted - ROUNDER;
    let quadrant = shifted.to_bits() & 3;
    // Exact: 180 × quarter_turns is an integer below 2^24, and the difference a multiple of
    // `degrees`' ulp within ±90° (plus a hair where the rounding above met a tie).
    let reduced = degrees - quarter_turns * 180.0;
    let r = reduced * (std::f32::consts::PI / 360.0);
    let r2 = r * r;
    let sin = r + r * r2 * (-1.666_665_5e-1 + r2 * (8.332_161e-3 + r2 * -1.951_529_6e-4));
    let cos =
        1.0 - 0.5 * r2 + r2 * r2 * (4.166_664_6e-2 + r2 * (-1.388_731_6e-3 + r2 * 2.443_315_7e-5));
    // Quadrants 0 to 3 give (sin, cos), (cos, -sin), (-sin, -cos), (-cos, sin): picked with
    // masks, not a branch.
    let swap = 0u32.wrapping_sub(quadrant & 1);
    let (sin_bits, cos_bits) = (sin.to_bits(), cos.to_bits());
    let first = (sin_bits & !swap) | (cos_bits & swap);
    let second = (cos_bits & !swap) | (sin_bits & swap);
    (
        f32::from_bits(first ^ ((quadrant & 2) << 30)),
        f32::from_bits(second ^ (((quadrant + 1) & 2) << 30)),
    )
}

/// Scratch for the turns of a whole frame: its rotation channels' values and their
/// half-angle sines and cosines, kept from frame to frame.
#[derive(Clone, Debug, Default)]
pub struct Turns {
    degrees: Vec<f32>,
    sines: Vec<f32>,
    cosines: Vec<f32>,
}

impl Turns {
    /// `half_angle_sin_cos` of every angle, in order (the same values to the bit), four or
    /// eight at a time where the CPU has vectors: their sines, then their cosines.
    pub fn compute(&mut self, degrees: impl IntoIterator<Item = f32>) -> (&[f32], &[f32]) {
        self.degrees.clear();
        self.degrees.extend(degrees);
        let count = self.degrees.len();
        self.sines.resize(count, 0.0);
        self.cosines.resize(count, 0.0);
        half_angles(&self.degrees, &mut self.sines, &mut self.cosines);
        // Beyond any real angle, or not finite: those few as `half_angle_sin_cos` has them.
        if !self.degrees.iter().all(|&degrees| reducible(degrees)) {
            for (index, &degrees) in self.degrees.iter().enumerate() {
                (self.sines[index], self.cosines[index]) = half_angle_sin_cos(degrees);
            }
        }
        (&self.sines, &self.cosines)
    }
}

/// `reduced_sin_cos` of each of `degrees`, eight at a time on a CPU with AVX2 (checked here,
/// a cached flag), four with the SSE2 every x86_64 has. The same steps either way, and no
/// fused multiply-adds (Rust never contracts float arithmetic), so the same bits.
fn half_angles(degrees: &[f32], sines: &mut [f32], cosines: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just above.
        unsafe { half_angles_avx2(degrees, sines, cosines) };
        return;
    }
    half_angles_each(degrees, sines, cosines);
}

/// `half_angles` compiled for AVX2.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn half_angles_avx2(degrees: &[f32], sines: &mut [f32], cosines: &mut [f32]) {
    half_angles_each(degrees, sines, cosines);
}

#[inline(always)]
fn half_angles_each(degrees: &[f32], sines: &mut [f32], cosines: &mut [f32]) {
    for ((&degrees, sine), cosine) in degrees.iter().zip(sines).zip(cosines) {
        (*sine, *cosine) = reduced_sin_cos(degrees);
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
            0.0,
            -0.0,
            45.0,
            90.0,
            180.0,
            -180.0,
            360.0,
            720.5,
            12345.678,
            -98765.4,
            9_999_999.0,
            -3e7,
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
    fn a_frames_turns_are_each_angles_to_the_bit() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let angles: Vec<f32> = (0..10_000)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state % 2_000_000) as f32 * 0.001 - 1000.0
            })
            .chain([
                0.0,
                -0.0,
                45.0,
                90.0,
                -135.0,
                180.0,
                9.99e6,
                -3e7,
                f32::NAN,
                f32::INFINITY,
            ])
            .collect();
        let mut turns = Turns::default();
        let (sines, cosines) = turns.compute(angles.iter().copied());
        let batch = sines.iter().copied().zip(cosines.iter().copied());
        for (index, (batch, &degrees)) in batch.zip(&angles).enumerate() {
            let single = half_angle_sin_cos(degrees);
            let bits = |(sin, cos): (f32, f32)| (sin.to_bits(), cos.to_bits());
            assert_eq!(bits(batch), bits(single), "{index}: {degrees}");
        }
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
