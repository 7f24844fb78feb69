//! The default output device, through cpal, playing one `Sound` as a
//! `kinema_core::sound_sync::SoundOutput`: the clock asks where it is heard, and moves it.
//!
//! How it works: the audio thread's callback reads the sound from a shared position, writes
//! the device's buffer (at the device's rate and channel count: the sound is resampled by
//! taking the nearest sample, which is plenty for speech and music cues beside a motion)
//! and notes when that buffer will be heard. `heard` is that note plus the wall time since,
//! so it moves smoothly between callbacks rather than a buffer at a time, and keeps moving
//! if the device stalls: the motion plays on, and when the device comes back the gap is
//! large and the sound is moved to the motion.
//!
//! Open it only when a motion has sound: with no sound card, ALSA writes to stderr as the
//! device is looked for, and a launch without sound must stay quiet.

use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use cpal::traits::{DeviceTrait, HostTrait, StreamTrait};
use cpal::{FromSample, SizedSample};

use super::Sound;
use kinema_core::sound_sync::SoundOutput;

/// What the callback and the clock share.
#[derive(Debug)]
struct Playhead {
    playing: bool,
    /// Seconds into the sound of the next sample the callback writes.
    next: f64,
    /// The last buffer written: when it was written, where in the sound it starts and how
    /// long until it is heard.
    written: Option<(Instant, f64, Duration)>,
}

/// A stream on the default output device. Dropping it closes the stream.
pub struct DeviceOutput {
    stream: cpal::Stream,
    playhead: Arc<Mutex<Playhead>>,
    /// The device's name and format, for the log.
    pub description: String,
}

impl DeviceOutput {
    /// Opens the default output device for `sound`. An error says why there is no sound
    /// (no device, a format it refuses); the caller plays on silently.
    pub fn open(sound: Arc<Sound>) -> Result<DeviceOutput, String> {
        let host = cpal::default_host();
        let device = host
            .default_output_device()
            .ok_or_else(|| "no audio output device".to_owned())?;
        let config = device
            .default_output_config()
            .map_err(|error| format!("the audio device cannot play: {error}"))?;
        let playhead = Arc::new(Mutex::new(Playhead {
            playing: false,
            next: 0.0,
            written: None,
        }));
        let description = format!(
            "{} Hz, {} channels, {}",
            config.sample_rate(),
            config.channels(),
            config.sample_format()
        );
        let stream = match config.sample_format() {
            cpal::SampleFormat::F32 => build::<f32>(&device, config.into(), sound, &playhead),
            cpal::SampleFormat::I16 => build::<i16>(&device, config.into(), sound, &playhead),
            cpal::SampleFormat::I32 => build::<i32>(&device, config.into(), sound, &playhead),
            cpal::SampleFormat::U16 => build::<u16>(&device, config.into(), sound, &playhead),
            other => Err(format!(
                "the audio device wants {other} samples, which Kinema does not write"
            )),
        }?;
        stream
            .play()
            .map_err(|error| format!("the audio device does not start: {error}"))?;
        Ok(DeviceOutput {
            stream,
            playhead,
            description,
        })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Playhead> {
        self.playhead.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

fn build<T: SizedSample + FromSample<f32>>(
    device: &cpal::Device,
    config: cpal::StreamConfig,
    sound: Arc<Sound>,
    playhead: &Arc<Mutex<Playhead>>,
) -> Result<cpal::Stream, String> {
    let channels = usize::from(config.channels).max(1);
    let step = 1.0 / f64::from(config.sample_rate.max(1));
    let playhead = Arc::clone(playhead);
    let callback = move |data: &mut [T], info: &cpal::OutputCallbackInfo| {
        // The audio thread never waits: the UI holds the lock for a few instructions, and a
        // buffer of silence is better than a late one.
        let mut head = match playhead.try_lock() {
            Ok(head) => head,
            Err(std::sync::TryLockError::Poisoned(poisoned)) => poisoned.into_inner(),
            Err(std::sync::TryLockError::WouldBlock) => {
                data.fill(T::from_sample(0.0));
                return;
            }
        };
        if !head.playing {
            data.fill(T::from_sample(0.0));
            return;
        }
        let start = head.next;
        fill(data, channels, &sound, start, step);
        let stamp = info.timestamp();
        let latency = stamp
            .playback
            .checked_duration_since(stamp.callback)
            .unwrap_or_default();
        head.written = Some((Instant::now(), start, latency));
        head.next = start + (data.len() / channels) as f64 * step;
    };
    let on_error = |error: cpal::Error| log::warn!("audio output: {error}");
    device
        .build_output_stream(config, callback, on_error, None)
        .map_err(|error| format!("the audio device refuses the stream: {error}"))
}

/// The device's buffer from `start` seconds into the sound, a frame every `step` seconds
/// (nearest sample): left and right on the first two channels, both mixed on a mono device,
/// silence on any others.
fn fill<T: SizedSample + FromSample<f32>>(
    data: &mut [T],
    channels: usize,
    sound: &Sound,
    start: f64,
    step: f64,
) {
    let rate = f64::from(sound.rate);
    let level = |value: i16| f32::from(value) / 32768.0;
    for (i, frame) in data.chunks_mut(channels).enumerate() {
        let at = ((start + i as f64 * step) * rate).round() as i64;
        let (left, right) = (level(sound.sample(at, 0)), level(sound.sample(at, 1)));
        if let [mono] = frame {
            *mono = T::from_sample((left + right) / 2.0);
            continue;
        }
        for (channel, out) in frame.iter_mut().enumerate() {
            *out = T::from_sample(match channel {
                0 => left,
                1 => right,
                _ => 0.0,
            });
        }
    }
}

impl SoundOutput for DeviceOutput {
    fn heard(&self) -> f64 {
        let head = self.lock();
        match head.written {
            // The buffer written at `at` starts being heard `latency` later (until then, the
            // ones before it are); between callbacks, and if they stall, the wall clock
            // carries on.
            Some((at, start, latency)) => {
                start + at.elapsed().as_secs_f64() - latency.as_secs_f64()
            }
            None => head.next,
        }
    }

    fn is_playing(&self) -> bool {
        self.lock().playing
    }

    fn play_from(&mut self, seconds: f64) {
        let mut head = self.lock();
        head.playing = true;
        head.next = seconds;
        // Heard from now on, until the first callback says when.
        head.written = Some((Instant::now(), seconds, Duration::ZERO));
    }

    fn pause(&mut self) {
        let mut head = self.lock();
        head.playing = false;
        head.written = None;
    }
}

impl Drop for DeviceOutput {
    fn drop(&mut self) {
        let _ = self.stream.pause();
    }
}
