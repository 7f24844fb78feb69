//! Writing 16-bit PCM WAV: the exported range's sound handed to ffmpeg, and test sounds.

use std::io::{self, Write};

/// Writes `samples` (interleaved over `channels`, at `rate` Hz) as a 16-bit PCM WAV file.
pub fn write(writer: &mut impl Write, rate: u32, channels: u16, samples: &[i16]) -> io::Result<()> {
    let data_bytes = u32::try_from(samples.len() * 2)
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "over 4 GB of sound"))?;
    let block_align = channels * 2;
    let mut header = Vec::with_capacity(44);
    header.extend_from_slice(b"RIFF");
    header.extend_from_slice(&(36 + data_bytes).to_le_bytes());
    header.extend_from_slice(b"WAVEfmt ");
    header.extend_from_slice(&16u32.to_le_bytes());
    header.extend_from_slice(&1u16.to_le_bytes()); // PCM
    header.extend_from_slice(&channels.to_le_bytes());
    header.extend_from_slice(&rate.to_le_bytes());
    header.extend_from_slice(&(rate * u32::from(block_align)).to_le_bytes());
    header.extend_from_slice(&block_align.to_le_bytes());
    header.extend_from_slice(&16u16.to_le_bytes());
    header.extend_from_slice(b"data");
    header.extend_from_slice(&data_bytes.to_le_bytes());
    writer.write_all(&header)?;
    // A block at a time, so a long cut is not held twice in memory.
    let mut block = Vec::with_capacity(64 * 1024);
    for chunk in samples.chunks(32 * 1024) {
        block.clear();
        block.extend(chunk.iter().flat_map(|s| s.to_le_bytes()));
        writer.write_all(&block)?;
    }
    Ok(())
}

/// `write` into a new file at `path`.
pub fn write_file(
    path: &std::path::Path,
    rate: u32,
    channels: u16,
    samples: &[i16],
) -> io::Result<()> {
    let mut file = io::BufWriter::new(std::fs::File::create(path)?);
    write(&mut file, rate, channels, samples)?;
    file.flush()
}
