//! Onion skin: translucent ghosts of the poses a little before and a little after the current
//! time, the animator's view of spacing. Ghosts before are tinted cool, ghosts after warm, and
//! both fade the further they are in time; they go into the strobe's ghost lists, so the
//! frame is still two opaque instanced draws plus the one translucent pass.
//!
//! How it works: `OnionSkin::ghosts` is pure time arithmetic (which moments, which side, how
//! opaque), tested on its own; `Stage::append_onion` builds copy 0 of each character at those
//! moments through the same `build_figures` as every other pose and tints the instances.
//! With `Wrap::Clamp` there are no ghosts beyond the clip's ends; with `Wrap::Loop` they wrap
//! round, but never a whole clip or more away (that pose would repeat the current one).

use std::fmt;
use std::str::FromStr;

use glam::Vec3;

use super::look::Theme;
use super::{GhostLook, Moment, StageOptions};
use crate::pose::Wrap;

/// The most ghosts on each side.
pub const MAX_GHOSTS: usize = 20;

/// Opacity of the ghost nearest in time, and of the farthest.
const NEAREST_OPACITY: f32 = 0.45;
const FARTHEST_OPACITY: f32 = 0.12;
/// How much more opaque ghosts are on the light theme.
const LIGHT_THEME_OPACITY: f32 = 1.6;
/// How far a ghost's colour goes from the character's own towards its side's tint.
const TINT_MIX: f32 = 0.75;

/// How far apart the ghosts are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spacing {
    /// Every this many frames of each character's own motion.
    Frames(u32),
    /// Every this many seconds.
    Seconds(f64),
}

impl Spacing {
    /// The step in seconds for a motion of `frame_time` seconds per frame.
    pub fn seconds(self, frame_time: f64) -> f64 {
        match self {
            Spacing::Frames(frames) => f64::from(frames) * frame_time,
            Spacing::Seconds(seconds) => seconds,
        }
    }
}

/// `4` (frames) or `0.25s` (seconds), as `kinema render --onion-step` takes it.
impl FromStr for Spacing {
    type Err = String;
    fn from_str(text: &str) -> Result<Spacing, String> {
        let text = text.trim();
        if let Some(seconds) = text.strip_suffix('s') {
            return match seconds.trim().parse::<f64>() {
                Ok(seconds) if seconds.is_finite() && seconds > 0.0 => {
                    Ok(Spacing::Seconds(seconds))
                }
                _ => Err(format!(
                    "`{text}`: seconds must be a positive number, like 0.25s"
                )),
            };
        }
        match text.parse::<u32>() {
            Ok(frames) if frames > 0 => Ok(Spacing::Frames(frames)),
            _ => Err(format!(
                "`{text}`: expected a whole number of frames (4) or seconds (0.25s)"
            )),
        }
    }
}

impl fmt::Display for Spacing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Spacing::Frames(frames) => write!(f, "{frames}"),
            Spacing::Seconds(seconds) => write!(f, "{seconds}s"),
        }
    }
}

/// Ghosts before and after the current time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnionSkin {
    pub before: usize,
    pub after: usize,
    pub spacing: Spacing,
}

impl Default for OnionSkin {
    fn default() -> OnionSkin {
        OnionSkin {
            before: 3,
            after: 3,
            spacing: Spacing::Seconds(0.1),
        }
    }
}

/// Which side of the current time a ghost is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Before,
    After,
}

impl Side {
    /// The ghost's tint, linear RGB: a cool teal before, a warm orange after (apart from the
    /// default figure's steel blue), deeper on the light theme so that they read on white.
    pub fn tint(self, theme: Theme) -> Vec3 {
        match (self, theme) {
            (Side::Before, Theme::Dark) => Vec3::new(0.05, 0.72, 0.5),
            (Side::After, Theme::Dark) => Vec3::new(1.0, 0.34, 0.08),
            (Side::Before, Theme::Light) => Vec3::new(0.0, 0.3, 0.2),
            (Side::After, Theme::Light) => Vec3::new(0.7, 0.13, 0.0),
        }
    }
}

/// One ghost: when, on which side, and how opaque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ghost {
    pub seconds: f64,
    pub side: Side,
    pub opacity: f32,
}

impl OnionSkin {
    /// The ghosts of a motion of `duration` seconds (`frame_time` per frame) at time `now`,
    /// farthest first, so that nearer ghosts are blended over farther ones.
    pub fn ghosts(&self, now: f64, frame_time: f64, duration: f64, wrap: Wrap) -> Vec<Ghost> {
        let mut ghosts = Vec::new();
        let step = self.spacing.seconds(frame_time);
        if !(now.is_finite() && step.is_finite() && step > 0.0 && duration > 0.0) {
            return ghosts;
        }
        let (before, after) = (self.before.min(MAX_GHOSTS), self.after.min(MAX_GHOSTS));
        let now = match wrap {
            Wrap::Clamp => now.clamp(0.0, duration),
            Wrap::Loop => now,
        };
        // Rounding must not drop a ghost that lands on an end.
        let slack = frame_time.max(1e-9) * 1e-6;
        let farthest = before.max(after);
        for distance in (1..=farthest).rev() {
            let offset = step * distance as f64;
            if wrap == Wrap::Loop && offset >= duration - slack {
                continue;
            }
            let opacity = if farthest == 1 {
                NEAREST_OPACITY
            } else {
                let t = (distance - 1) as f32 / (farthest - 1) as f32;
                NEAREST_OPACITY + (FARTHEST_OPACITY - NEAREST_OPACITY) * t
            };
            for (side, count, seconds) in [
                (Side::Before, before, now - offset),
                (Side::After, after, now + offset),
            ] {
                let inside = wrap == Wrap::Loop || (-slack..=duration + slack).contains(&seconds);
                if distance <= count && inside {
                    ghosts.push(Ghost {
                        seconds: if wrap == Wrap::Clamp {
                            seconds.clamp(0.0, duration)
                        } else {
                            seconds
                        },
                        side,
                        opacity,
                    });
                }
            }
        }
        ghosts
    }
}

impl super::Stage {
    /// Ghosts of copy 0 of every character around `seconds`, after the build's own poses.
    pub(super) fn append_onion(
        &self,
        out: &mut super::Figures,
        onion: &OnionSkin,
        seconds: f64,
        options: &StageOptions,
    ) {
        let copies = options.copies.max(1);
        for index in 0..self.characters.len() {
            let evaluator = &self.characters[index].evaluator;
            let ghosts = onion.ghosts(
                seconds,
                evaluator.frame_time(),
                evaluator.duration(),
                options.wrap,
            );
            let first_copy = index * copies;
            for ghost in ghosts {
                let moment = Moment {
                    seconds: ghost.seconds,
                    shift: Vec3::ZERO,
                };
                // Translucent colour over white washes out: more opaque on the light theme.
                let opacity = match options.look.theme {
                    Theme::Dark => ghost.opacity,
                    Theme::Light => (ghost.opacity * LIGHT_THEME_OPACITY).min(0.8),
                };
                let look = GhostLook {
                    opacity,
                    tint: Some((ghost.side.tint(options.look.theme), TINT_MIX)),
                    shadows: false,
                };
                self.append_ghosts(out, first_copy..first_copy + 1, moment, options, look);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn skin(before: usize, after: usize, spacing: Spacing) -> OnionSkin {
        OnionSkin {
            before,
            after,
            spacing,
        }
    }

    fn times(ghosts: &[Ghost], side: Side) -> Vec<f64> {
        let mut times: Vec<f64> = ghosts
            .iter()
            .filter(|g| g.side == side)
            .map(|g| (g.seconds * 1e6).round() / 1e6)
            .collect();
        times.sort_by(f64::total_cmp);
        times
    }

    #[test]
    fn frames_and_seconds_space_the_ghosts() {
        // 10 frames at 0.1 s each side of 5 s in a 10 s clip.
        let ghosts = skin(2, 3, Spacing::Frames(10)).ghosts(5.0, 0.01, 10.0, Wrap::Clamp);
        assert_eq!(times(&ghosts, Side::Before), [4.8, 4.9]);
        assert_eq!(times(&ghosts, Side::After), [5.1, 5.2, 5.3]);
        let ghosts = skin(2, 1, Spacing::Seconds(0.5)).ghosts(5.0, 0.01, 10.0, Wrap::Clamp);
        assert_eq!(times(&ghosts, Side::Before), [4.0, 4.5]);
        assert_eq!(times(&ghosts, Side::After), [5.5]);
    }

    #[test]
    fn ghosts_fade_with_distance_and_come_farthest_first() {
        let ghosts = skin(3, 3, Spacing::Seconds(1.0)).ghosts(5.0, 0.1, 10.0, Wrap::Clamp);
        assert_eq!(ghosts.len(), 6);
        let distance = |g: &Ghost| (g.seconds - 5.0).abs();
        for pair in ghosts.windows(2) {
            assert!(distance(&pair[0]) >= distance(&pair[1]), "{ghosts:?}");
            assert!(pair[0].opacity <= pair[1].opacity, "{ghosts:?}");
        }
        assert!((ghosts[0].opacity - FARTHEST_OPACITY).abs() < 1e-6);
        assert!((ghosts[5].opacity - NEAREST_OPACITY).abs() < 1e-6);
        // The same distance, the same opacity, whichever side.
        assert_eq!(ghosts[4].opacity, ghosts[5].opacity);
        assert_ne!(ghosts[4].side, ghosts[5].side);
    }

    #[test]
    fn clamping_leaves_no_ghosts_beyond_the_ends() {
        let onion = skin(3, 3, Spacing::Seconds(1.0));
        let ghosts = onion.ghosts(1.0, 0.1, 10.0, Wrap::Clamp);
        assert_eq!(times(&ghosts, Side::Before), [0.0]);
        assert_eq!(times(&ghosts, Side::After), [2.0, 3.0, 4.0]);
        // Past the end, the pose held is the last one: ghosts before it only.
        let ghosts = onion.ghosts(12.0, 0.1, 10.0, Wrap::Clamp);
        assert_eq!(times(&ghosts, Side::Before), [7.0, 8.0, 9.0]);
        assert!(times(&ghosts, Side::After).is_empty());
    }

    #[test]
    fn looping_wraps_but_never_a_whole_clip() {
        let onion = skin(3, 3, Spacing::Seconds(1.0));
        let ghosts = onion.ghosts(0.5, 0.1, 10.0, Wrap::Loop);
        // Unwrapped times: the evaluator wraps them (-0.5 s is 9.5 s into the clip).
        assert_eq!(times(&ghosts, Side::Before), [-2.5, -1.5, -0.5]);
        assert_eq!(times(&ghosts, Side::After), [1.5, 2.5, 3.5]);
        let ghosts = onion.ghosts(0.5, 0.1, 2.5, Wrap::Loop);
        assert_eq!(ghosts.len(), 4, "1 s and 2 s away, not 3 s: {ghosts:?}");
    }

    #[test]
    fn nothing_to_ghost_gives_no_ghosts() {
        let onion = OnionSkin::default();
        assert!(
            onion.ghosts(0.0, 0.1, 0.0, Wrap::Loop).is_empty(),
            "one frame"
        );
        assert!(onion.ghosts(f64::NAN, 0.1, 5.0, Wrap::Loop).is_empty());
        assert!(
            skin(0, 0, Spacing::Frames(2))
                .ghosts(1.0, 0.1, 5.0, Wrap::Loop)
                .is_empty()
        );
        let many = skin(1000, 1000, Spacing::Frames(1)).ghosts(50.0, 0.01, 100.0, Wrap::Clamp);
        assert_eq!(many.len(), 2 * MAX_GHOSTS);
    }

    #[test]
    fn the_stage_draws_tinted_ghosts_of_copy_0_and_none_beyond_a_clamped_start() {
        use crate::stage::StageOptions;
        let (stage, mut figures) = (
            super::super::sample_stage(),
            super::super::Figures::default(),
        );
        let joints = stage.characters[0].evaluator.rig().joint_count();
        let options = StageOptions {
            copies: 4,
            wrap: Wrap::Clamp,
            onion: Some(skin(2, 3, Spacing::Frames(5))),
            ..StageOptions::default()
        };
        stage.build(2.0, &options, &mut figures);
        assert_eq!(figures.ghost_joints().len(), 5 * joints, "copy 0 only");
        assert_eq!(
            figures.joint_instance_count(),
            4 * joints,
            "the poses stay opaque"
        );
        // Farthest first: an after ghost 3 steps away, warm; the last two are the nearest.
        let first = figures.ghost_joints()[0].color;
        assert!(first[0] > first[2] && first[3] < 50, "{first:?}");
        let nearest = figures.ghost_joints()[figures.ghost_joints().len() - 1].color;
        assert!(nearest[3] > first[3], "nearer is more opaque");
        let colors: Vec<[u8; 4]> = figures.ghost_bones().iter().map(|b| b.color).collect();
        assert!(
            colors.iter().any(|c| u16::from(c[2]) > 2 * u16::from(c[0])),
            "cool ghosts before"
        );
        assert!(colors.iter().all(|c| c[3] < 255));
        // At a clamped start there is nothing before: the three after ghosts only.
        stage.build(0.0, &options, &mut figures);
        assert_eq!(figures.ghost_joints().len(), 3 * joints);
        assert!(
            figures
                .ghost_bones()
                .iter()
                .all(|b| b.color[0] > b.color[2])
        );
        // Off: no ghosts.
        stage.build(0.0, &StageOptions::default(), &mut figures);
        assert!(figures.ghost_joints().is_empty() && figures.ghost_bones().is_empty());
    }

    #[test]
    fn spacing_parses_frames_and_seconds() {
        assert_eq!("4".parse::<Spacing>(), Ok(Spacing::Frames(4)));
        assert_eq!("0.25s".parse::<Spacing>(), Ok(Spacing::Seconds(0.25)));
        assert_eq!(" 2 s".parse::<Spacing>(), Ok(Spacing::Seconds(2.0)));
        for bad in ["0", "-1", "1.5", "0s", "-1s", "NaNs", "xs", ""] {
            assert!(bad.parse::<Spacing>().is_err(), "{bad}");
        }
        assert_eq!(Spacing::Seconds(0.25).to_string(), "0.25s");
        assert_eq!(Spacing::Frames(3).seconds(0.5), 1.5);
    }
}
