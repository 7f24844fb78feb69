//! Playback: the clock every view and panel reads its time from, and the sound that plays
//! along with it.

pub mod sound;
pub mod waveform;

use crate::playback::Clock;

pub struct Playback {
    pub clock: Clock,
    /// The sound beside the motion, its waveform and its device.
    pub sound: sound::SoundPanel,
}

impl Default for Playback {
    fn default() -> Playback {
        Playback {
            clock: Clock::new(0, 1.0 / 30.0),
            sound: sound::SoundPanel::default(),
        }
    }
}
