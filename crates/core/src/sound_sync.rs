//! Sound beside the motion: while sound plays, the playback clock follows the sound device's
//! clock, not the wall clock, so the two cannot drift apart (a device's crystal runs a little
//! fast or slow; over 10 minutes 0.1 % is 0.6 s, many frames).
//!
//! How it works: each frame the clock first runs on wall time (`Clock::advance`), which is
//! smooth; then [`SoundSync::step`] pulls it a fraction of the way onto where the device is
//! heard (`Clock::nudge`), which removes drift without passing on the device's coarse,
//! buffer-sized steps. A jump of the clock (a seek, a step, a loop's wrap: `Clock::jumps`)
//! moves the sound at once instead. Sound plays at 1× only: off 1× it is muted and the clock
//! runs on wall time, which keeps the pitch true (the choice is stated in docs/sound.md).
//!
//! The device itself lives in the app (cpal); this module knows it only as [`SoundOutput`],
//! so tests drive the clock with [`SimulatedOutput`], a device with its own clock and no sound.

use crate::playback::Clock;

/// An output device playing one sound, as the clock sees it.
pub trait SoundOutput {
    /// Where in the sound the device is heard now, in seconds (it may run past the sound's
    /// end, where it plays silence). Meaningful while `is_playing`.
    fn heard(&self) -> f64;
    fn is_playing(&self) -> bool;
    /// Starts (or restarts) playing from `seconds` into the sound; before 0 is silence.
    fn play_from(&mut self, seconds: f64);
    fn pause(&mut self);
}

/// How much of the gap to the device's clock one frame closes. At 60 frames a second, a
/// device 0.1 % fast leaves the clock 0.1 ms behind it, and a 20 ms device buffer moves
/// the figure by at most 4 ms in a frame.
const PULL_PER_FRAME: f64 = 0.2;

/// A gap this large (a stalled or restarted device) is not pulled but jumped: the sound is
/// moved to the motion.
const LOST_SECONDS: f64 = 0.25;

/// Keeps a playing clock on a sound device's clock.
#[derive(Clone, Debug, Default)]
pub struct SoundSync {
    /// `Clock::jumps` when the sound was last placed.
    jumps_seen: Option<u64>,
}

impl SoundSync {
    /// After the clock ran for this frame: plays, pauses or moves the sound, and pulls the
    /// clock onto the device. `offset` is where the motion's time 0 is in the sound, in
    /// seconds (a positive offset skips the sound's first `offset` seconds). `audible`: sound
    /// is wanted (not muted, a device is open).
    pub fn step(
        &mut self,
        clock: &mut Clock,
        output: &mut dyn SoundOutput,
        offset: f64,
        audible: bool,
    ) {
        let at_one = (clock.speed() - 1.0).abs() < 1e-9;
        if !(audible && clock.playing && at_one) {
            if output.is_playing() {
                output.pause();
            }
            self.jumps_seen = None;
            return;
        }
        let placed = self.jumps_seen == Some(clock.jumps()) && output.is_playing();
        let gap = output.heard() - offset - clock.time();
        if !placed || gap.abs() > LOST_SECONDS {
            output.play_from(clock.time() + offset);
            self.jumps_seen = Some(clock.jumps());
            return;
        }
        clock.nudge(gap * PULL_PER_FRAME);
    }
}

/// A device with its own clock and no sound: it runs `rate` times as fast as the wall clock
/// and reports its position in whole buffers of `buffer_seconds`, as a real device does.
/// Tests and benches drive playback with it, since no machine here has an audio device. A
/// clone is a handle on the same device, so a test can keep one while the viewer owns another.
#[derive(Clone, Debug)]
pub struct SimulatedOutput {
    state: std::sync::Arc<std::sync::Mutex<Simulated>>,
}

#[derive(Clone, Debug)]
struct Simulated {
    rate: f64,
    buffer_seconds: f64,
    playing: bool,
    /// Exactly where the device is in the sound (what a listener hears).
    exact: f64,
    starts: usize,
}

impl SimulatedOutput {
    pub fn new(rate: f64, buffer_seconds: f64) -> SimulatedOutput {
        let state = Simulated {
            rate,
            buffer_seconds,
            playing: false,
            exact: 0.0,
            starts: 0,
        };
        SimulatedOutput {
            state: std::sync::Arc::new(std::sync::Mutex::new(state)),
        }
    }

    fn state(&self) -> std::sync::MutexGuard<'_, Simulated> {
        self.state
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// Lets `wall_seconds` of real time pass.
    pub fn run(&self, wall_seconds: f64) {
        let mut state = self.state();
        if state.playing {
            state.exact += wall_seconds * state.rate;
        }
    }

    /// Where the listener is in the sound, exactly.
    pub fn exact(&self) -> f64 {
        self.state().exact
    }

    /// How often the sound was (re)started.
    pub fn starts(&self) -> usize {
        self.state().starts
    }
}

impl SoundOutput for SimulatedOutput {
    fn heard(&self) -> f64 {
        let state = self.state();
        (state.exact / state.buffer_seconds).floor() * state.buffer_seconds
    }

    fn is_playing(&self) -> bool {
        self.state().playing
    }

    fn play_from(&mut self, seconds: f64) {
        let mut state = self.state();
        state.exact = seconds;
        state.playing = true;
        state.starts += 1;
    }

    fn pause(&mut self) {
        self.state().playing = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    /// A frame interval of about 60 Hz that wobbles, as a compositor's does.
    fn frame_interval(frame: usize) -> f64 {
        1.0 / 60.0 + [0.0, 0.002, -0.0015, 0.004, -0.003][frame % 5]
    }

    /// Ten minutes of 30 fps motion: 18,001 frames.
    fn ten_minutes() -> Clock {
        let mut clock = Clock::new(18_001, 1.0 / 30.0);
        clock.looping = false;
        clock
    }

    /// Plays `seconds` of wall time; returns the largest gap between the motion and the
    /// sound heard (exactly), in seconds.
    fn play(
        clock: &mut Clock,
        device: &mut SimulatedOutput,
        sync: &mut SoundSync,
        offset: f64,
        seconds: f64,
        follow: bool,
    ) -> f64 {
        let mut worst: f64 = 0.0;
        let (mut wall, mut frame) = (0.0, 0);
        while wall < seconds && clock.playing {
            let dt = frame_interval(frame);
            device.run(dt);
            clock.advance(Duration::from_secs_f64(dt));
            if follow {
                sync.step(clock, device, offset, true);
            } else if !device.is_playing() {
                device.play_from(clock.time() + offset);
            }
            if clock.playing {
                worst = worst.max((device.exact() - offset - clock.time()).abs());
            }
            wall += dt;
            frame += 1;
        }
        worst
    }

    #[test]
    fn ten_minutes_with_a_drifting_device_stay_within_a_frame() {
        for rate in [1.001, 0.999, 1.0] {
            let mut clock = ten_minutes();
            let mut device = SimulatedOutput::new(rate, 1024.0 / 48_000.0);
            let mut sync = SoundSync::default();
            clock.toggle_play();
            let worst = play(&mut clock, &mut device, &mut sync, 0.5, 600.0, true);
            assert!(worst <= clock.frame_time(), "rate {rate}: {worst} s apart");
            // Only the first start: no reseeks from jitter.
            assert_eq!(device.starts(), 1, "rate {rate}");
        }
    }

    #[test]
    fn without_following_the_device_the_wall_clock_drifts_off() {
        let mut clock = ten_minutes();
        let mut device = SimulatedOutput::new(1.001, 1024.0 / 48_000.0);
        clock.toggle_play();
        let worst = play(
            &mut clock,
            &mut device,
            &mut SoundSync::default(),
            0.0,
            600.0,
            false,
        );
        assert!(worst > 0.5, "{worst}");
    }

    #[test]
    fn seeks_and_loop_wraps_move_the_sound_with_the_motion() {
        let mut clock = Clock::new(301, 1.0 / 30.0);
        clock.set_range(2.0, 4.0);
        let mut device = SimulatedOutput::new(1.0, 0.01);
        let mut sync = SoundSync::default();
        clock.toggle_play();
        // Three turns of the 2 s loop, then a seek.
        let worst = play(&mut clock, &mut device, &mut sync, 0.0, 6.5, true);
        assert!(worst <= clock.frame_time(), "{worst}");
        assert!(device.starts() >= 4, "{} starts", device.starts());
        clock.seek(3.0);
        sync.step(&mut clock, &mut device, 0.0, true);
        assert!((device.exact() - 3.0).abs() < 1e-9);
    }

    #[test]
    fn off_one_times_pausing_or_muted_the_sound_stops() {
        let mut clock = Clock::new(301, 1.0 / 30.0);
        let mut device = SimulatedOutput::new(1.0, 0.01);
        let mut sync = SoundSync::default();
        clock.toggle_play();
        sync.step(&mut clock, &mut device, 0.0, true);
        assert!(device.is_playing());
        clock.set_speed(2.0);
        sync.step(&mut clock, &mut device, 0.0, true);
        assert!(!device.is_playing());
        clock.set_speed(1.0);
        sync.step(&mut clock, &mut device, 0.0, true);
        assert!(device.is_playing());
        sync.step(&mut clock, &mut device, 0.0, false);
        assert!(!device.is_playing(), "muted");
        sync.step(&mut clock, &mut device, 0.0, true);
        clock.toggle_play();
        sync.step(&mut clock, &mut device, 0.0, true);
        assert!(!device.is_playing(), "paused");
    }
}
