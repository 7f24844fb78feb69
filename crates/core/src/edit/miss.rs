//! How every checked output decides that it matches: the worst distance between where a
//! point should be and where the output puts it, against a tolerance of a ten-thousandth of
//! the figure's largest coordinate (never less than 1e-4, in the output's units). An output
//! that is not a number where the original is one counts as the worst miss of all; a point
//! the original itself cannot place (NaN in its data) is not compared.

use glam::Vec3;

#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct WorstMiss {
    pub error: f32,
    pub frame: usize,
    pub point: usize,
    largest_coordinate: f32,
    any_nan: bool,
}

impl WorstMiss {
    pub fn note(&mut self, want: Vec3, have: Vec3, frame: usize, point: usize) {
        if !want.is_finite() {
            return;
        }
        self.largest_coordinate = self.largest_coordinate.max(want.abs().max_element());
        let error = want.distance(have);
        if error.is_nan() {
            if !self.any_nan {
                *self = WorstMiss {
                    error,
                    frame,
                    point,
                    any_nan: true,
                    ..*self
                };
            }
        } else if !self.any_nan && error > self.error {
            *self = WorstMiss {
                error,
                frame,
                point,
                ..*self
            };
        }
    }

    pub fn tolerance(&self) -> f32 {
        1e-4 * self.largest_coordinate.max(1.0)
    }

    /// Whether the worst miss is beyond the tolerance (or not a number).
    pub fn fails(&self) -> bool {
        self.any_nan || self.error > self.tolerance()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_worst_miss_is_kept_and_nan_is_worse_than_any() {
        let mut miss = WorstMiss::default();
        miss.note(Vec3::splat(100.0), Vec3::splat(100.0), 0, 0);
        miss.note(Vec3::X * 100.0, Vec3::X * 100.005, 1, 2);
        assert_eq!((miss.frame, miss.point), (1, 2));
        assert!(!miss.fails(), "0.005 of 100 is within 0.01");
        miss.note(Vec3::ZERO, Vec3::X * 0.02, 3, 4);
        assert!(miss.fails());
        miss.note(Vec3::ZERO, Vec3::NAN, 5, 6);
        miss.note(Vec3::ZERO, Vec3::X * 50.0, 7, 8);
        assert_eq!((miss.frame, miss.point), (5, 6));
        assert!(miss.fails());
        let mut faithful = WorstMiss::default();
        faithful.note(Vec3::NAN, Vec3::NAN, 0, 0);
        assert!(
            !faithful.fails(),
            "the original's NaN is not the output's fault"
        );
    }
}
