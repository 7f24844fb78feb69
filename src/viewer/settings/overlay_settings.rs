//! Onion skin and trails (the Overlays menu, `ui::overlays_menu`): what they show, saved
//! with the settings.

use crate::stage::{MAX_GHOSTS, OnionSkin, Spacing, Trails};
use serde::{Deserialize, Serialize};

/// The longest trail window, seconds each side.
pub const MAX_TRAIL_SECONDS: f64 = 30.0;

/// The widest onion-skin step, in frames and in seconds.
pub const MAX_STEP_FRAMES: u32 = 600;

pub const MAX_STEP_SECONDS: f64 = 10.0;

pub const MIN_STEP_SECONDS: f64 = 0.005;

/// What the Overlays menu chose.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Overlays {
    pub onion: bool,
    pub onion_before: usize,
    pub onion_after: usize,
    /// Ghosts every `onion_frames` frames (of each file's own rate) instead of every
    /// `onion_seconds`; both are kept, so switching back and forth loses neither.
    pub onion_in_frames: bool,
    pub onion_frames: u32,
    pub onion_seconds: f64,
    pub trails: bool,
    /// Seconds shown each side of the current time.
    pub trail_seconds: f64,
    /// Trails of every end effector as well as of the selected joint.
    pub trail_ends: bool,
}

impl Default for Overlays {
    fn default() -> Overlays {
        let onion = OnionSkin::default();
        Overlays {
            onion: false,
            onion_before: onion.before,
            onion_after: onion.after,
            onion_in_frames: false,
            onion_frames: 4,
            onion_seconds: onion.spacing.seconds(1.0),
            trails: false,
            trail_seconds: 1.0,
            trail_ends: false,
        }
    }
}

impl Overlays {
    /// The onion skin to draw, if it is on.
    pub fn onion_skin(&self) -> Option<OnionSkin> {
        self.onion.then_some(OnionSkin {
            before: self.onion_before,
            after: self.onion_after,
            spacing: if self.onion_in_frames {
                Spacing::Frames(self.onion_frames)
            } else {
                Spacing::Seconds(self.onion_seconds)
            },
        })
    }

    /// The trails to draw, if they are on: of the selected point, and of every end effector
    /// when asked or when no point is selected (so that T always shows something).
    pub fn trails(&self, selected: Option<(usize, usize)>) -> Option<Trails> {
        self.trails.then(|| Trails {
            seconds: self.trail_seconds,
            points: selected.into_iter().collect(),
            end_effectors: self.trail_ends || selected.is_none(),
        })
    }

    /// Values a settings file may hold that the viewer cannot use, brought into range.
    pub fn sanitized(self) -> Overlays {
        let defaults = Overlays::default();
        let within = |value: f64, low: f64, high: f64, default: f64| {
            if value.is_finite() {
                value.clamp(low, high)
            } else {
                default
            }
        };
        Overlays {
            onion_before: self.onion_before.min(MAX_GHOSTS),
            onion_after: self.onion_after.min(MAX_GHOSTS),
            onion_frames: self.onion_frames.clamp(1, MAX_STEP_FRAMES),
            onion_seconds: within(
                self.onion_seconds,
                MIN_STEP_SECONDS,
                MAX_STEP_SECONDS,
                defaults.onion_seconds,
            ),
            trail_seconds: within(
                self.trail_seconds,
                0.05,
                MAX_TRAIL_SECONDS,
                defaults.trail_seconds,
            ),
            ..self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trails_fall_back_to_the_end_effectors_without_a_selection() {
        let overlays = Overlays {
            trails: true,
            ..Overlays::default()
        };
        let none = overlays.trails(None).unwrap();
        assert!(none.points.is_empty() && none.end_effectors);
        let one = overlays.trails(Some((0, 3))).unwrap();
        assert_eq!(one.points, [(0, 3)]);
        assert!(!one.end_effectors);
        assert!(Overlays::default().trails(Some((0, 3))).is_none());
    }

    #[test]
    fn the_onion_skin_spaces_by_frames_or_seconds_and_bad_values_come_into_range() {
        let mut overlays = Overlays {
            onion: true,
            onion_in_frames: true,
            onion_frames: 6,
            ..Overlays::default()
        };
        assert_eq!(overlays.onion_skin().unwrap().spacing, Spacing::Frames(6));
        overlays.onion_in_frames = false;
        assert_eq!(
            overlays.onion_skin().unwrap().spacing,
            Spacing::Seconds(0.1)
        );
        let wild = Overlays {
            onion_before: 500,
            onion_frames: 0,
            onion_seconds: f64::NAN,
            trail_seconds: -2.0,
            ..Overlays::default()
        }
        .sanitized();
        assert_eq!(wild.onion_before, MAX_GHOSTS);
        assert_eq!(wild.onion_frames, 1);
        assert_eq!(wild.onion_seconds, Overlays::default().onion_seconds);
        assert_eq!(wild.trail_seconds, 0.05);
    }
}
