//! A sound beside a motion (WAV, FLAC, Ogg Vorbis, MP3, any bytes under those names): an
//! error or samples, never more than Kinema keeps, one or two channels at a rate above 0.

use kinema_core::sound_decode::{MAX_SAMPLES, decode_bytes};

pub fn check(bytes: &[u8]) {
    if let Ok(decoded) = decode_bytes("fuzzed", bytes.to_vec()) {
        assert!(decoded.samples.len() <= MAX_SAMPLES, "beyond the cap");
        assert!(
            matches!(decoded.channels, 1 | 2),
            "{} channels",
            decoded.channels
        );
        assert!(decoded.rate > 0);
        assert!(!decoded.samples.is_empty());
    }
}
