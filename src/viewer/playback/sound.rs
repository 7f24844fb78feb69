//! Sound in the viewer: which sound goes with the motion shown (one with the first file's
//! stem beside it, `--audio`, or one dropped on the window), decoding it off the UI thread,
//! the offset and mute, and keeping the clock on the device's clock while it plays.
//!
//! The device is the window's to open (`output_wanted` / `set_output`): the viewer only
//! knows it as a `SoundOutput`, so UI tests give it a simulated one. A viewer with no sound
//! never opens one.

use std::path::{Path, PathBuf};
use std::sync::{Arc, mpsc};

use kinema_core::sound_sync::{SoundOutput, SoundSync};

use crate::playback::Clock;
use crate::sound::{Sound, SoundError};

/// How many files' offsets the settings keep.
pub const MAX_OFFSETS: usize = 200;

/// Where the device stands.
enum Output {
    /// No sound to play, or not asked for yet.
    Closed,
    Open(Box<dyn SoundOutput>),
    /// It could not be opened for the sound shown; not tried again for it.
    Failed,
}

pub struct SoundPanel {
    /// The sound shown beside the motion, once decoded.
    pub track: Option<Arc<Sound>>,
    pub muted: bool,
    /// Where the motion's time 0 is in the sound, in milliseconds (positive: the sound's
    /// first milliseconds are skipped). Kept per motion file in `offsets`.
    pub offset_ms: f64,
    /// The offsets set, by motion file, most recent first: saved with the settings.
    pub offsets: Vec<(PathBuf, f64)>,
    /// The motion file the sound goes with (`None`: the embedded sample).
    pub(in crate::viewer) motion: Option<PathBuf>,
    /// `--audio`: the sound for the next files shown, instead of the one beside them.
    pub(in crate::viewer) requested: Option<PathBuf>,
    pub(in crate::viewer) decoding: Option<mpsc::Receiver<Result<Sound, SoundError>>>,
    output: Output,
    pub(in crate::viewer) sync: SoundSync,
    /// The waveform lane's columns, kept while the lane's size, span and offset stay.
    pub(in crate::viewer) waveform: Option<super::waveform::Columns>,
}

impl Default for SoundPanel {
    fn default() -> SoundPanel {
        SoundPanel {
            track: None,
            muted: false,
            offset_ms: 0.0,
            offsets: Vec::new(),
            motion: None,
            requested: None,
            decoding: None,
            output: Output::Closed,
            sync: SoundSync::default(),
            waveform: None,
        }
    }
}

impl SoundPanel {
    /// `--audio FILE`: the sound for the files about to be shown.
    pub fn request(&mut self, path: PathBuf) {
        self.requested = Some(path);
    }

    /// The files the requested sound was for did not open.
    pub fn cancel_request(&mut self) {
        self.requested = None;
    }

    /// Other files are shown, the first of them `first` (`None`: the sample): its sound is
    /// the one asked for with `--audio`, else the one beside it, else none.
    pub fn motion_shown(&mut self, first: Option<&Path>) {
        // Absolute, so the offset kept for it holds wherever the viewer is started from.
        self.motion = first.map(|path| std::path::absolute(path).unwrap_or_else(|_| path.into()));
        match self
            .requested
            .take()
            .or_else(|| first.and_then(crate::sound::beside))
        {
            Some(path) => self.attach(path),
            None => self.detach(),
        }
    }

    /// Decodes `path` (on a worker thread) as the sound of the motion shown.
    pub fn attach(&mut self, path: PathBuf) {
        self.detach();
        let (sender, receiver) = mpsc::channel();
        std::thread::spawn(move || {
            // The viewer may have moved on; then no one waits for this sound.
            let _ = sender.send(crate::sound::decode(&path));
        });
        self.decoding = Some(receiver);
    }

    /// No sound: the device closes.
    pub fn detach(&mut self) {
        self.track = None;
        self.decoding = None;
        self.output = Output::Closed;
        self.sync = SoundSync::default();
        self.waveform = None;
        self.offset_ms = self.remembered_offset();
    }

    pub fn decoding(&self) -> bool {
        self.decoding.is_some()
    }

    /// Waits for the sound being decoded (for tests, which have nothing else to do).
    pub fn wait(&mut self, clock: &Clock) -> Option<String> {
        let result = self.decoding.take()?.recv().ok()?;
        self.take(result, motion_length(clock))
    }

    /// Takes in a finished decode; a note for the user when there is one to give (the
    /// sound could not be read, or is shorter or longer than the motion).
    pub fn poll(&mut self, clock: &Clock) -> Option<String> {
        let result = self.decoding.as_ref()?.try_recv();
        match result {
            Ok(result) => {
                self.decoding = None;
                Some(self.take(result, motion_length(clock)))
            }
            Err(mpsc::TryRecvError::Empty) => None,
            Err(mpsc::TryRecvError::Disconnected) => {
                self.decoding = None;
                None
            }
        }
        .flatten()
    }

    fn take(&mut self, result: Result<Sound, SoundError>, motion_seconds: f64) -> Option<String> {
        match result {
            Ok(sound) => {
                let note = sound.fit_note(motion_seconds, self.offset_ms / 1000.0);
                self.track = Some(Arc::new(sound));
                self.output = Output::Closed;
                self.sync = SoundSync::default();
                note
            }
            Err(error) => {
                let why = error.to_string();
                let why = why.trim_end().trim_end_matches('.');
                Some(format!("{why}. The motion plays without sound."))
            }
        }
    }

    /// The sound a device should be opened for, when there is one and none is open yet.
    pub fn output_wanted(&self) -> Option<Arc<Sound>> {
        matches!(self.output, Output::Closed)
            .then(|| self.track.clone())
            .flatten()
    }

    /// The device opened for the sound, or why none could be: then the motion plays on
    /// silently, and the note says so.
    pub fn set_output(&mut self, output: Result<Box<dyn SoundOutput>, String>) -> Option<String> {
        match output {
            Ok(output) => {
                self.output = Output::Open(output);
                self.sync = SoundSync::default();
                None
            }
            Err(why) => {
                self.output = Output::Failed;
                // cpal's own messages end with a full stop.
                let why = why.trim_end().trim_end_matches('.');
                Some(format!("No sound: {why}. The motion plays silently."))
            }
        }
    }

    /// Keeps the sound with the clock for this frame (see `SoundSync`).
    pub fn step(&mut self, clock: &mut Clock) {
        let audible = !self.muted && self.track.is_some();
        if let Output::Open(output) = &mut self.output {
            self.sync
                .step(clock, output.as_mut(), self.offset_ms / 1000.0, audible);
        }
    }

    pub fn toggle_mute(&mut self) {
        self.muted = !self.muted;
    }

    /// Sets the offset, remembered for the motion file.
    pub fn set_offset_ms(&mut self, ms: f64) {
        if !ms.is_finite() {
            return;
        }
        let max = crate::sound::MAX_OFFSET_MS;
        let ms = ms.clamp(-max, max);
        self.offset_ms = ms;
        // The sound moves to the motion at once instead of pulling the motion slowly.
        self.sync = SoundSync::default();
        if let Some(motion) = &self.motion {
            self.offsets.retain(|(path, _)| path != motion);
            self.offsets.insert(0, (motion.clone(), ms));
            self.offsets.truncate(MAX_OFFSETS);
        }
    }

    fn remembered_offset(&self) -> f64 {
        self.offsets
            .iter()
            .find(|(path, _)| Some(path) == self.motion.as_ref())
            .map_or(0.0, |&(_, ms)| ms)
    }
}

/// How long the motion plays: its last frame shows for a frame's time like the others, as
/// an export's video lasts.
fn motion_length(clock: &Clock) -> f64 {
    clock.duration() + clock.frame_time()
}
