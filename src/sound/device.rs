//! The default output device, through cpal, playing one `Sound` as a
//! `kinema_core::sound_sync::SoundOutput`: the clock asks where it is heard, and moves it.
//!
//! How it works: the audio thread's callback reads the sound from a shared position, writes
//! the device's buffer (at the device's rate and channel count: the sound is resampled by
//! taking the nearest sample, which is plenty for speech and music cues beside a motion)
//! and notes when that buffer will be heard. `heard` is that note plus the wall time since,
//! so it moves smoothly between callbacks rather than a buffer at a time.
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
    /// The last buffer written: when it was written, where in the sound it starts, how long
    /// it lasts and how long until it is heard.
    written: Option<(Instant, f64, Duration, Duration)>,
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
    let rate = f64::from(sound.rate);
    let playhead = Arc::clone(playhead);
    let callback = move |data: &mut [T], info: &cpal::OutputCallbackInfo| {
        let mut head = playhead.lock().unwrap_or_else(PoisonError::into_inner);
        let frames = data.len() / channels;
        if !head.playing {
            data.fill(T::from_sample(0.0));
            return;
        }
        let start = head.next;
        for (i, frame) in data.chunks_mut(channels).enumerate() {
            let at = ((start + i as f64 * step) * rate).round() as i64;
            for (channel, out) in frame.iter_mut().enumerate() {
                let value = if channel < 2 {
                    sound.sample(at, channel)
                } else {
                    0
                };
                *out = T::from_sample(f32::from(value) / 32768.0);
            }
        }
        let stamp = info.timestamp();
        let latency = stamp
            .playback
            .checked_duration_since(stamp.callback)
            .unwrap_or_default();
        let length = Duration::from_secs_f64(frames as f64 * step);
        head.written = Some((Instant::now(), start, length, latency));
        head.next = start + frames as f64 * step;
    };
    let on_error = |error: cpal::Error| log::warn!("audio output: {error}");
    device
        .build_output_stream(config, callback, on_error, None)
        .map_err(|error| format!("the audio device refuses the stream: {error}"))
}

impl SoundOutput for DeviceOutput {
    fn heard(&self) -> f64 {
        let head = self.lock();
        match head.written {
            // The buffer written at `at` starts being heard `latency` later, and plays on
            // for its length; between callbacks the wall clock fills in.
            Some((at, start, length, latency)) => {
                let since = at.elapsed().saturating_sub(latency).min(length * 2);
                start + since.as_secs_f64()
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
        head.written = None;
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
