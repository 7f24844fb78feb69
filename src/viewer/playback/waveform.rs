//! The waveform lane under the timeline: the sound's lowest and highest value per pixel
//! column (from `sound::Peaks`, like the curves' columns), lined up with the scrub slider so
//! a beat sits under the frame it goes with; with mute, the offset and the sound's name.

/// Columns computed for one lane size, span of the sound and offset, reused while those stay.
pub struct Columns {
    pub(in crate::viewer) key: (usize, u64, u64),
    pub(in crate::viewer) values: Vec<(f32, f32)>,
}
