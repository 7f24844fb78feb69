//! A strobe: several moments of a motion in one picture, the filmstrip figure of motion
//! papers. The last moment is drawn as usual; the earlier ones are translucent ghosts, the
//! older the fainter, so the eye reads the order. Each moment can also be shifted sideways,
//! so that a motion in place (a jump, a turn) spreads out like frames on a strip.

use glam::Vec3;

/// Opacity of the oldest ghost and of the newest one (the last moment itself is opaque).
const OLDEST_OPACITY: f32 = 0.18;
const NEWEST_GHOST_OPACITY: f32 = 0.68;

#[derive(Clone, Debug, PartialEq)]
pub struct Strobe {
    /// The moments shown, in seconds, oldest first.
    pub times: Vec<f64>,
    /// Display-space shift from one moment to the next; the moments are centred on where
    /// the motion itself puts them.
    pub step: Vec3,
}

impl Strobe {
    /// `count` moments evenly spread from `start` to `end` seconds, both included.
    pub fn spread(start: f64, end: f64, count: usize, step: Vec3) -> Strobe {
        let times = match count {
            0 => Vec::new(),
            1 => vec![end],
            _ => (0..count)
                .map(|i| start + (end - start) * i as f64 / (count - 1) as f64)
                .collect(),
        };
        Strobe { times, step }
    }

    /// Where moment `index` is shifted to.
    pub fn shift(&self, index: usize) -> Vec3 {
        let middle = self.times.len().saturating_sub(1) as f32 * 0.5;
        self.step * (index as f32 - middle)
    }

    /// The moment drawn opaque, and where it stands off its place: the last one (time 0,
    /// unshifted, for a strobe of no moments).
    pub fn last_moment(&self) -> (f64, Vec3) {
        match self.times.last() {
            Some(&last) => (last, self.shift(self.times.len() - 1)),
            None => (0.0, Vec3::ZERO),
        }
    }

    /// How opaque moment `index` is drawn: from faint (the oldest) to nearly solid, and
    /// fully opaque for the last.
    pub fn opacity(&self, index: usize) -> f32 {
        let ghosts = self.times.len().saturating_sub(1);
        if index >= ghosts {
            return 1.0;
        }
        if ghosts == 1 {
            return (OLDEST_OPACITY + NEWEST_GHOST_OPACITY) * 0.5;
        }
        let t = index as f32 / (ghosts - 1) as f32;
        OLDEST_OPACITY + (NEWEST_GHOST_OPACITY - OLDEST_OPACITY) * t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_spread_evenly_and_fade_towards_the_past() {
        let strobe = Strobe::spread(1.0, 3.0, 5, Vec3::X);
        assert_eq!(strobe.times, vec![1.0, 1.5, 2.0, 2.5, 3.0]);
        assert_eq!(strobe.shift(0), Vec3::X * -2.0);
        assert_eq!(strobe.shift(2), Vec3::ZERO);
        assert_eq!(strobe.opacity(4), 1.0);
        assert!((strobe.opacity(0) - OLDEST_OPACITY).abs() < 1e-6);
        assert!((strobe.opacity(3) - NEWEST_GHOST_OPACITY).abs() < 1e-6);
        assert!(strobe.opacity(1) < strobe.opacity(2));
        assert_eq!(Strobe::spread(0.0, 2.0, 1, Vec3::ZERO).times, vec![2.0]);
    }
}
