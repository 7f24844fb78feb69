//! Sound beside a motion: found (a file with the motion's stem, or one given), decoded whole
//! (`kinema_core::sound_decode`, symphonia), summarised for the waveform lane (`peaks`), played through the
//! default output device (`device`, cpal), and cut to an exported range (`wav`).
//!
//! The clock's side of it, keeping the motion on the device's clock, is GPU- and device-free
//! in `kinema_core::sound_sync`.

pub mod device;
pub mod peaks;
pub mod wav;

use std::path::{Path, PathBuf};

pub use kinema_core::sound_decode::SoundError;
pub use peaks::Peaks;

/// Reads and decodes the whole of `path`'s first audio track, its waveform summarised.
pub fn decode(path: &Path) -> Result<Sound, SoundError> {
    let decoded = kinema_core::sound_decode::decode_file(path)?;
    Ok(Sound::new(
        path.to_owned(),
        decoded.rate,
        decoded.channels,
        decoded.samples,
    ))
}

/// The largest sound offset taken, either way: an hour is a typo, not a sync (the viewer's
/// offset box, `--audio-offset` and the settings all hold to it).
pub const MAX_OFFSET_MS: f64 = 3_600_000.0;

/// `text` as a sound offset in milliseconds, for `--audio-offset`.
pub fn offset_arg(text: &str) -> Result<f64, String> {
    let ms: f64 = text
        .parse()
        .map_err(|_| format!("`{text}` is not a number of milliseconds"))?;
    if ms.is_finite() && ms.abs() <= MAX_OFFSET_MS {
        Ok(ms)
    } else {
        Err(format!("an offset is at most ±{MAX_OFFSET_MS} ms"))
    }
}

/// The audio files picked up beside a motion, in the order they are looked for.
pub const EXTENSIONS: [&str; 4] = ["wav", "flac", "ogg", "mp3"];

/// The audio file beside `motion` with the same stem (`take.bvh` → `take.wav`, …), if any.
/// An extension in any case counts (`TAKE.WAV`).
pub fn beside(motion: &Path) -> Option<PathBuf> {
    let stem = motion.file_stem()?;
    let dir = motion.parent().unwrap_or(Path::new(""));
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let mut found: Vec<(usize, PathBuf)> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(Result::ok)
        // Named as the motion is (a relative path stays relative).
        .map(|entry| motion.with_file_name(entry.file_name()))
        .filter(|path| path.file_stem() == Some(stem) && path.is_file())
        .filter_map(|path| {
            let rank = EXTENSIONS.iter().position(|e| is_extension(&path, e))?;
            Some((rank, path))
        })
        .collect();
    found.sort();
    found.into_iter().next().map(|(_, path)| path)
}

/// Whether `path` names an audio file Kinema reads (by its extension).
pub fn is_audio(path: &Path) -> bool {
    EXTENSIONS.iter().any(|e| is_extension(path, e))
}

fn is_extension(path: &Path, extension: &str) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case(extension))
}

/// A decoded sound: interleaved 16-bit samples, one or two channels (more are mixed down to
/// one). 16 bits is what the waveform and a speaker need, and halves the memory of f32:
/// 10 minutes of 48 kHz stereo take 110 MB.
#[derive(Clone, Debug, PartialEq)]
pub struct Sound {
    pub path: PathBuf,
    /// Samples per second, per channel.
    pub rate: u32,
    pub channels: u16,
    pub samples: Vec<i16>,
    pub peaks: Peaks,
}

impl Sound {
    /// `samples` interleaved over `channels` (1 or 2), at `rate` Hz.
    pub fn new(path: PathBuf, rate: u32, channels: u16, samples: Vec<i16>) -> Sound {
        let channels = channels.clamp(1, 2);
        let peaks = Peaks::new(&samples, usize::from(channels));
        Sound {
            path,
            rate: rate.max(1),
            channels,
            samples,
            peaks,
        }
    }

    /// Sample frames (one sample per channel each).
    pub fn frames(&self) -> usize {
        self.samples.len() / usize::from(self.channels)
    }

    pub fn duration(&self) -> f64 {
        self.frames() as f64 / f64::from(self.rate)
    }

    /// The file's name, for labels and messages.
    pub fn name(&self) -> String {
        self.path.file_name().map_or_else(
            || self.path.display().to_string(),
            |name| name.to_string_lossy().into_owned(),
        )
    }

    /// The sample of `channel` (0 or 1; a mono sound has the same in both) at sample frame
    /// `frame`; silence outside the sound.
    pub fn sample(&self, frame: i64, channel: usize) -> i16 {
        let channels = usize::from(self.channels);
        if frame < 0 || frame as usize >= self.frames() {
            return 0;
        }
        self.samples[frame as usize * channels + channel.min(channels - 1)]
    }

    /// `length` seconds of the sound from `start` seconds, as interleaved samples at the
    /// sound's rate: padded with silence where the sound has none (before 0, past its end),
    /// so what comes back lasts exactly `length`, to a sample.
    pub fn cut(&self, start: f64, length: f64) -> Vec<i16> {
        let rate = f64::from(self.rate);
        let first = (start * rate).round() as i64;
        let count = (length.max(0.0) * rate).round() as usize;
        let channels = usize::from(self.channels);
        let mut samples = Vec::with_capacity(count * channels);
        // `as` saturates, and so does the end: a wild offset cuts silence, never overflows.
        for frame in first..first.saturating_add(count as i64) {
            for channel in 0..channels {
                samples.push(self.sample(frame, channel));
            }
        }
        samples
    }

    /// How the sound's length compares with a motion's lasting `motion_seconds` when it
    /// starts `offset` seconds in (`Some(text)`: it is padded or cut, and says so).
    pub fn fit_note(&self, motion_seconds: f64, offset: f64) -> Option<String> {
        let left = self.duration() - offset;
        let name = self.name();
        // Within a frame of 60 fps is the same length.
        if (left - motion_seconds).abs() <= 1.0 / 60.0 {
            None
        } else if left < motion_seconds {
            Some(format!(
                "{name} ends {:.2} s before the motion: silence after it",
                motion_seconds - left
            ))
        } else {
            Some(format!(
                "{name} runs {:.2} s past the motion: the rest is not played",
                left - motion_seconds
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cut_lasts_what_was_asked_padded_with_silence() {
        let sound = Sound::new("t.wav".into(), 10, 1, (1..=20).collect());
        assert_eq!(sound.cut(0.5, 1.0), (6..=15).collect::<Vec<i16>>());
        assert_eq!(sound.cut(-0.2, 0.5), vec![0, 0, 1, 2, 3]);
        assert_eq!(sound.cut(1.8, 0.4), vec![19, 20, 0, 0]);
        let stereo = Sound::new("t.wav".into(), 10, 2, vec![1, -1, 2, -2]);
        assert_eq!(stereo.cut(0.1, 0.2), vec![2, -2, 0, 0]);
    }

    #[test]
    fn the_length_note_says_padded_or_cut() {
        let sound = Sound::new("take.wav".into(), 100, 1, vec![0; 1000]);
        assert_eq!(sound.fit_note(10.0, 0.0), None);
        assert!(
            sound
                .fit_note(12.0, 0.0)
                .unwrap()
                .contains("ends 2.00 s before")
        );
        assert!(
            sound
                .fit_note(8.0, 0.0)
                .unwrap()
                .contains("runs 2.00 s past")
        );
        assert!(sound.fit_note(8.0, 2.0).is_none());
    }
}
