//! Decoding a whole audio file (WAV, FLAC, Ogg Vorbis, MP3) with symphonia into its
//! samples: what the app's `sound::Sound` is made from. A file that cannot be read is an
//! error to show beside the motion, never a reason for the motion not to play (and never a
//! panic or an unbounded allocation: `fuzz/` feeds it broken files).

use std::fs::File;
use std::io::Cursor;
use std::path::Path;

use symphonia::core::codecs::audio::AudioDecoderOptions;
use symphonia::core::errors::Error as SymphoniaError;
use symphonia::core::formats::probe::Hint;
use symphonia::core::formats::{FormatOptions, TrackType};
use symphonia::core::io::{MediaSource, MediaSourceStream};
use symphonia::core::meta::MetadataOptions;

/// The longest sound kept: two hours of one channel at 48 kHz (660 MB at 16 bits), so a
/// mislabelled or endless stream cannot take all memory.
pub const MAX_SAMPLES: usize = 2 * 3600 * 48_000;

#[derive(Debug, thiserror::Error)]
pub enum SoundError {
    #[error("{path}: cannot open: {error}")]
    Open { path: String, error: std::io::Error },
    #[error("{path}: not a sound Kinema reads ({why}); it reads WAV, FLAC, Ogg Vorbis and MP3")]
    Unsupported { path: String, why: String },
    #[error("{path}: cannot decode: {why}")]
    Decode { path: String, why: String },
    #[error("{path}: has no sound in it")]
    Empty { path: String },
    #[error("{path}: longer than Kinema keeps ({} million samples)", MAX_SAMPLES / 1_000_000)]
    TooLong { path: String },
}

/// A decoded sound's samples: interleaved 16-bit, one or two channels (more are mixed
/// down to one), at `rate` Hz per channel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Decoded {
    pub rate: u32,
    pub channels: u16,
    pub samples: Vec<i16>,
}

/// Reads and decodes the whole of `path`'s first audio track.
pub fn decode_file(path: &Path) -> Result<Decoded, SoundError> {
    let name = path.display().to_string();
    let file = File::open(path).map_err(|error| SoundError::Open {
        path: name.clone(),
        error,
    })?;
    let extension = path.extension().and_then(|e| e.to_str());
    decode_source(name, Box::new(file), extension)
}

/// Decodes a whole sound held in memory; `name` is what its errors call it.
pub fn decode_bytes(name: &str, bytes: Vec<u8>) -> Result<Decoded, SoundError> {
    decode_source(name.to_owned(), Box::new(Cursor::new(bytes)), None)
}

/// [`decode_all`], with a panic inside the decoder (symphonia's own overflow checks in a
/// debug build, say) reported as this file's error rather than taken down with it.
fn decode_source(
    name: String,
    source: Box<dyn MediaSource>,
    extension: Option<&str>,
) -> Result<Decoded, SoundError> {
    let shown = name.clone();
    let decoded = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        decode_all(name, source, extension)
    }));
    decoded.unwrap_or_else(|_| {
        Err(SoundError::Decode {
            path: shown,
            why: "the decoder failed on it".to_owned(),
        })
    })
}

fn decode_all(
    name: String,
    source: Box<dyn MediaSource>,
    extension: Option<&str>,
) -> Result<Decoded, SoundError> {
    let unsupported = |why: String| SoundError::Unsupported {
        path: name.clone(),
        why,
    };
    let stream = MediaSourceStream::new(source, Default::default());
    let mut hint = Hint::new();
    if let Some(extension) = extension {
        hint.with_extension(extension);
    }
    let mut format = symphonia::default::get_probe()
        .probe(
            &hint,
            stream,
            FormatOptions::default(),
            MetadataOptions::default(),
        )
        .map_err(|error| unsupported(error.to_string()))?;
    let track = format
        .default_track(TrackType::Audio)
        .ok_or_else(|| unsupported("no audio track".into()))?;
    let track_id = track.id;
    let parameters = track
        .codec_params
        .as_ref()
        .and_then(|p| p.audio())
        .ok_or_else(|| unsupported("no audio parameters".into()))?;
    let mut decoder = symphonia::default::get_codecs()
        .make_audio_decoder(parameters, &AudioDecoderOptions::default())
        .map_err(|error| unsupported(error.to_string()))?;

    let mut samples: Vec<i16> = Vec::new();
    let mut packet_samples: Vec<i16> = Vec::new();
    let mut layout: Option<(u32, usize)> = None;
    loop {
        let packet = match format.next_packet() {
            Ok(Some(packet)) => packet,
            Ok(None) => break,
            // A file cut short ends where its data does.
            Err(SymphoniaError::IoError(error))
                if error.kind() == std::io::ErrorKind::UnexpectedEof =>
            {
                break;
            }
            Err(error) => {
                return Err(SoundError::Decode {
                    path: name,
                    why: error.to_string(),
                });
            }
        };
        if packet.track_id != track_id {
            continue;
        }
        let buffer = match decoder.decode(&packet) {
            Ok(buffer) => buffer,
            // A damaged packet is skipped, as players do.
            Err(SymphoniaError::DecodeError(_)) => continue,
            Err(error) => {
                return Err(SoundError::Decode {
                    path: name,
                    why: error.to_string(),
                });
            }
        };
        let spec = buffer.spec();
        let channels = layout
            .get_or_insert((spec.rate(), spec.channels().count().max(1)))
            .1;
        buffer.copy_to_vec_interleaved(&mut packet_samples);
        append_mixed(&mut samples, &packet_samples, channels);
        if samples.len() > MAX_SAMPLES {
            return Err(SoundError::TooLong { path: name });
        }
    }
    let Some((rate, channels)) = layout.filter(|_| !samples.is_empty()) else {
        return Err(SoundError::Empty { path: name });
    };
    if rate == 0 {
        return Err(unsupported("a sample rate of 0 Hz".into()));
    }
    Ok(Decoded {
        rate,
        channels: if channels == 2 { 2 } else { 1 },
        samples,
    })
}

/// Appends a packet's interleaved samples: one or two channels as they are, more mixed
/// down to one (the mean), since a speaker pair and a waveform need no more.
fn append_mixed(samples: &mut Vec<i16>, packet: &[i16], channels: usize) {
    if channels <= 2 {
        samples.extend_from_slice(packet);
        return;
    }
    samples.extend(packet.chunks_exact(channels).map(|frame| {
        let sum: i32 = frame.iter().map(|&s| i32::from(s)).sum();
        (sum / channels as i32) as i16
    }));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_header_the_decoder_overflows_on_is_an_error_not_a_panic() {
        // 65535 channels of 32 bits: symphonia's block-align product overflows a u16, which
        // its overflow check (on in debug builds, as in the tests) turns into a panic.
        let corpus = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fuzz/corpus/sound_decode/fixed_wav_block_align_overflow.wav");
        let bytes = std::fs::read(corpus).unwrap();
        assert!(decode_bytes("overflow.wav", bytes).is_err());
        assert!(matches!(
            decode_bytes("empty", Vec::new()),
            Err(SoundError::Unsupported { .. })
        ));
    }
}
