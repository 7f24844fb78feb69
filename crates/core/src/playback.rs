//! The playback clock: pure logic, driven by real elapsed time, so a 10 s motion plays in
//! 10 s whatever the display's refresh rate and the file's frame time.

use std::time::Duration;

use crate::pose::{Sampling, Wrap};

/// Speeds offered by `[` and `]`.
pub const SPEEDS: [f64; 9] = [0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0];
pub const MIN_SPEED: f64 = 0.1;
pub const MAX_SPEED: f64 = 4.0;

#[derive(Clone, Debug, PartialEq)]
pub struct Clock {
    /// Current time in seconds, from the first frame.
    time: f64,
    duration: f64,
    frame_time: f64,
    pub playing: bool,
    speed: f64,
    pub looping: bool,
    pub sampling: Sampling,
    /// The A–B loop: play (and loop) only from A to B seconds. `None`: the whole clip.
    range: Option<(f64, f64)>,
    /// How many times the time jumped rather than ran: seeks, steps, loop wraps. Sound
    /// playing beside the motion follows a jump at once (`SoundSync`).
    jumps: u64,
}

impl Clock {
    /// A paused clock at the start of a motion of `frame_count` frames.
    pub fn new(frame_count: usize, frame_time: f64) -> Clock {
        Clock {
            time: 0.0,
            duration: frame_count.saturating_sub(1) as f64 * frame_time,
            frame_time: if frame_time > 0.0 {
                frame_time
            } else {
                1.0 / 30.0
            },
            playing: false,
            speed: 1.0,
            looping: true,
            sampling: Sampling::Interpolate,
            range: None,
            jumps: 0,
        }
    }

    /// Keeps the current time (clamped) for a motion that was reloaded or replaced.
    pub fn retime(&mut self, frame_count: usize, frame_time: f64) {
        let time = self.time;
        let (playing, speed, looping, sampling, range, jumps) = (
            self.playing,
            self.speed,
            self.looping,
            self.sampling,
            self.range,
            self.jumps,
        );
        *self = Clock::new(frame_count, frame_time);
        self.jumps = jumps;
        (self.playing, self.speed, self.looping, self.sampling) =
            (playing, speed, looping, sampling);
        if let Some((start, end)) = range {
            self.set_range(start, end);
        }
        self.seek(time);
    }

    /// The A–B loop, in seconds, if one is set.
    pub fn range(&self) -> Option<(f64, f64)> {
        self.range
    }

    /// Sets the A–B loop to `a`..`b` seconds (either order), clamped to the clip. A range
    /// shorter than one frame clears it: there would be nothing to play.
    pub fn set_range(&mut self, a: f64, b: f64) {
        if !(a.is_finite() && b.is_finite()) {
            return;
        }
        let start = a.min(b).clamp(0.0, self.duration);
        let end = a.max(b).clamp(0.0, self.duration);
        self.range = (end - start >= self.frame_time * 0.999).then_some((start, end));
    }

    /// Sets A (`start`) or B at the current time, keeping the other end (or the clip's).
    pub fn set_range_end_here(&mut self, start: bool) {
        let (a, b) = self.range.unwrap_or((0.0, self.duration));
        // An end set past the other one moves that one to the clip's end (or start), so
        // the loop is never lost: A at 5 s of a 2–4 s loop gives 5 s to the end.
        if start {
            let end = if self.time >= b { self.duration } else { b };
            self.set_range(self.time, end);
        } else {
            let begin = if self.time <= a { 0.0 } else { a };
            self.set_range(begin, self.time);
        }
    }

    pub fn clear_range(&mut self) {
        self.range = None;
    }

    /// What plays: the A–B loop, or the whole clip.
    pub fn play_range(&self) -> (f64, f64) {
        self.range.unwrap_or((0.0, self.duration))
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn duration(&self) -> f64 {
        self.duration
    }

    pub fn frame_time(&self) -> f64 {
        self.frame_time
    }

    pub fn frame_count(&self) -> usize {
        (self.duration / self.frame_time).round() as usize + 1
    }

    /// The frame the clock is on (the nearest one).
    pub fn frame(&self) -> usize {
        ((self.time / self.frame_time).round() as usize).min(self.frame_count() - 1)
    }

    pub fn speed(&self) -> f64 {
        self.speed
    }

    pub fn set_speed(&mut self, speed: f64) {
        self.speed = if speed.is_finite() {
            speed.clamp(MIN_SPEED, MAX_SPEED)
        } else {
            1.0
        };
    }

    /// The next preset speed up (`]`) or down (`[`).
    pub fn step_speed(&mut self, faster: bool) {
        let next = if faster {
            SPEEDS.iter().copied().find(|&s| s > self.speed + 1e-9)
        } else {
            SPEEDS
                .iter()
                .rev()
                .copied()
                .find(|&s| s < self.speed - 1e-9)
        };
        if let Some(speed) = next {
            self.speed = speed;
        }
    }

    pub fn wrap(&self) -> Wrap {
        if self.looping {
            Wrap::Loop
        } else {
            Wrap::Clamp
        }
    }

    pub fn toggle_play(&mut self) {
        let (start, end) = self.play_range();
        if !self.playing && !self.looping && self.time >= end {
            // Play at the end of a non-looping clip (or A–B range) starts it again.
            self.time = start;
            self.jumps += 1;
        }
        self.playing = !self.playing;
    }

    /// Advances by real elapsed time while playing. Returns whether the time changed.
    pub fn advance(&mut self, elapsed: Duration) -> bool {
        if !self.playing || self.duration <= 0.0 {
            return false;
        }
        let before = self.time;
        let (start, end) = self.play_range();
        // Outside an A–B loop, playing jumps into it.
        let from = if (start..=end).contains(&self.time) {
            self.time
        } else {
            self.jumps += 1;
            start
        };
        let next = from + elapsed.as_secs_f64() * self.speed;
        if next >= end {
            if self.looping {
                self.time = start + (next - start).rem_euclid(end - start);
                self.jumps += 1;
            } else {
                self.time = end;
                self.playing = false;
            }
        } else {
            self.time = next;
        }
        self.time != before
    }

    /// Moves to `seconds`, clamped to the clip.
    pub fn seek(&mut self, seconds: f64) {
        self.jumps += 1;
        self.time = if seconds.is_finite() {
            seconds.clamp(0.0, self.duration)
        } else {
            0.0
        };
    }

    /// How many times the time jumped (a seek, a step, a loop's wrap) rather than ran.
    pub fn jumps(&self) -> u64 {
        self.jumps
    }

    /// Moves the time by `seconds` without counting a jump, within the clip (or the A–B
    /// loop while it plays): how a playing clock is pulled onto the sound device's clock.
    pub fn nudge(&mut self, seconds: f64) {
        if !seconds.is_finite() {
            return;
        }
        let (start, end) = if self.playing {
            self.play_range()
        } else {
            (0.0, self.duration)
        };
        self.time = (self.time + seconds).clamp(start, end);
    }

    pub fn seek_frame(&mut self, frame: usize) {
        self.seek(frame as f64 * self.frame_time);
    }

    /// One frame back or forward from the current frame; pauses, as a step is for study.
    pub fn step(&mut self, forward: bool) {
        self.playing = false;
        let frame = self.frame();
        let last = self.frame_count() - 1;
        let target = if forward {
            if frame >= last && self.looping {
                0
            } else {
                (frame + 1).min(last)
            }
        } else if frame == 0 && self.looping {
            last
        } else {
            frame.saturating_sub(1)
        };
        self.seek_frame(target);
    }

    /// To the first frame, or to A when an A–B loop is set.
    pub fn to_start(&mut self) {
        self.seek(self.play_range().0);
    }

    /// To the last frame, or to B when an A–B loop is set.
    pub fn to_end(&mut self) {
        self.seek(self.play_range().1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 10 s: 301 frames at 30 fps.
    fn ten_seconds() -> Clock {
        Clock::new(301, 1.0 / 30.0)
    }

    #[test]
    fn ten_seconds_play_in_ten_seconds_at_any_refresh_rate() {
        for refresh_hz in [30.0, 60.0, 144.0, 240.0] {
            let mut clock = ten_seconds();
            clock.looping = false;
            clock.toggle_play();
            let tick = Duration::from_secs_f64(1.0 / refresh_hz);
            let mut elapsed = 0.0;
            while clock.playing {
                clock.advance(tick);
                elapsed += tick.as_secs_f64();
            }
            assert!(
                (elapsed - 10.0).abs() <= 1.0 / refresh_hz + 1e-9,
                "{refresh_hz} Hz: {elapsed}"
            );
            assert_eq!(clock.frame(), 300);
        }
    }

    #[test]
    fn speed_scales_time_and_is_clamped() {
        let mut clock = ten_seconds();
        clock.toggle_play();
        clock.set_speed(2.0);
        clock.advance(Duration::from_secs(1));
        assert!((clock.time() - 2.0).abs() < 1e-9);
        clock.set_speed(100.0);
        assert_eq!(clock.speed(), MAX_SPEED);
        clock.set_speed(0.0);
        assert_eq!(clock.speed(), MIN_SPEED);
        clock.set_speed(1.0);
        clock.step_speed(true);
        assert_eq!(clock.speed(), 1.5);
        clock.step_speed(false);
        clock.step_speed(false);
        assert_eq!(clock.speed(), 0.75);
    }

    #[test]
    fn looping_wraps_and_clamping_stops_at_the_end() {
        let mut clock = ten_seconds();
        clock.toggle_play();
        clock.advance(Duration::from_secs_f64(10.5));
        assert!((clock.time() - 0.5).abs() < 1e-9 && clock.playing);
        clock.looping = false;
        clock.advance(Duration::from_secs(20));
        assert_eq!(clock.time(), 10.0);
        assert!(!clock.playing, "a clip that does not loop stops at its end");
        clock.toggle_play();
        assert_eq!(clock.time(), 0.0, "play at the end starts again");
    }

    #[test]
    fn paused_clocks_do_not_move() {
        let mut clock = ten_seconds();
        assert!(!clock.advance(Duration::from_secs(1)));
        assert_eq!(clock.time(), 0.0);
    }

    #[test]
    fn stepping_moves_one_frame_and_pauses() {
        let mut clock = ten_seconds();
        clock.toggle_play();
        clock.seek_frame(10);
        clock.step(true);
        assert_eq!(clock.frame(), 11);
        assert!(!clock.playing);
        clock.step(false);
        clock.step(false);
        assert_eq!(clock.frame(), 9);
        clock.to_start();
        clock.step(false);
        assert_eq!(clock.frame(), 300, "looping wraps back to the last frame");
        clock.looping = false;
        clock.step(true);
        assert_eq!(clock.frame(), 300, "without looping the last frame stays");
        clock.to_start();
        assert_eq!(clock.frame(), 0);
        clock.to_end();
        assert_eq!(clock.frame(), 300);
    }

    #[test]
    fn retime_keeps_the_time_and_settings() {
        let mut clock = ten_seconds();
        clock.seek(4.0);
        clock.set_speed(2.0);
        clock.retime(61, 1.0 / 30.0);
        assert_eq!(clock.time(), 2.0, "clamped to the shorter clip");
        assert_eq!(clock.speed(), 2.0);
    }

    #[test]
    fn an_a_b_loop_plays_only_its_range() {
        let mut clock = ten_seconds();
        clock.set_range(6.0, 2.0);
        assert_eq!(clock.range(), Some((2.0, 6.0)), "either order");
        clock.toggle_play();
        clock.advance(Duration::from_millis(10));
        assert!(
            (2.0..2.1).contains(&clock.time()),
            "playing from outside the range jumps into it: {}",
            clock.time()
        );
        let mut seen = (f64::MAX, f64::MIN);
        for _ in 0..1000 {
            clock.advance(Duration::from_millis(16));
            seen = (seen.0.min(clock.time()), seen.1.max(clock.time()));
        }
        assert!(seen.0 >= 2.0 && seen.1 <= 6.0, "{seen:?}");
        assert!(
            seen.0 < 2.1 && seen.1 > 5.9,
            "it loops over all of it: {seen:?}"
        );
        clock.looping = false;
        clock.advance(Duration::from_secs(5));
        assert_eq!(clock.time(), 6.0, "without looping it stops at B");
        assert!(!clock.playing);
        clock.toggle_play();
        assert_eq!(clock.time(), 2.0, "play at B starts again from A");
        clock.to_end();
        assert_eq!(clock.time(), 6.0);
        clock.to_start();
        assert_eq!(clock.time(), 2.0);
        clock.clear_range();
        clock.to_end();
        assert_eq!(clock.time(), 10.0);
    }

    #[test]
    fn a_b_ends_set_at_the_current_time_and_ranges_stay_inside_the_clip() {
        let mut clock = ten_seconds();
        clock.seek(3.0);
        clock.set_range_end_here(true);
        assert_eq!(clock.range(), Some((3.0, 10.0)));
        clock.seek(7.0);
        clock.set_range_end_here(false);
        assert_eq!(clock.range(), Some((3.0, 7.0)));
        clock.set_range(-5.0, 50.0);
        assert_eq!(clock.range(), Some((0.0, 10.0)));
        clock.set_range(4.0, 4.01);
        assert_eq!(clock.range(), None, "shorter than a frame: no range");
        clock.set_range(1.0, 3.0);
        clock.set_range(1.0, f64::NAN);
        assert_eq!(
            clock.range(),
            Some((1.0, 3.0)),
            "NaN leaves the range as it was"
        );
        // A past B (or B before A) moves the other end instead of losing the loop.
        clock.set_range(2.0, 4.0);
        clock.seek(5.0);
        clock.set_range_end_here(true);
        assert_eq!(clock.range(), Some((5.0, 10.0)));
        clock.set_range(2.0, 4.0);
        clock.seek(1.0);
        clock.set_range_end_here(false);
        assert_eq!(clock.range(), Some((0.0, 1.0)));
        clock.set_range(2.0, 8.0);
        clock.retime(121, 1.0 / 30.0);
        assert_eq!(
            clock.range(),
            Some((2.0, 4.0)),
            "clamped to the shorter clip"
        );
    }

    #[test]
    fn single_frame_and_empty_motions_are_still() {
        for frames in [0, 1] {
            let mut clock = Clock::new(frames, 0.1);
            clock.toggle_play();
            assert!(!clock.advance(Duration::from_secs(1)));
            assert_eq!(clock.frame(), 0);
            clock.step(true);
            assert_eq!(clock.frame(), 0);
        }
    }
}
