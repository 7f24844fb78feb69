//! Animated GIF, natively (the `gif` crate; no ffmpeg).
//!
//! How it works: one global palette of 255 colours is trained with NeuQuant on frames sampled
//! across the clip before the export starts, so colours do not flicker from frame to frame and
//! no frame pays for a quantiser of its own. Each frame's pixels are mapped to that palette
//! through a lookup table filled as colours first appear. Pixels whose colour index is the
//! same as in the previous frame become the 256th entry, transparent, and each frame is
//! cropped to the rectangle that changed: a still background then costs almost nothing.
//! Frame delays are whole centiseconds, rounded so that their running sum stays within half
//! a centisecond of real time.

use std::io::Write;

use super::{ExportError, FrameSink};
use crate::render::offscreen::Image;

/// The palette index of "unchanged since the previous frame".
const TRANSPARENT: u8 = 255;

/// GIF players hold delays under 2 cs far longer (browsers show them at 10 cs), so faster
/// GIFs would not play in real time.
pub const MAX_FPS: f64 = 50.0;

/// Channel bits the lookup table keys on: 6 of 8 keeps the table at 256 KiB and moves a
/// colour by at most 2/255 before it is matched, well under the palette's own spacing.
const LUT_BITS: u32 = 6;

/// 255 colours (index 255 is transparent) and a lookup from colour to index.
#[derive(Clone)]
pub struct Palette {
    /// RGB triples, 256 entries (the last one unused: transparent).
    rgb: Vec<u8>,
    /// Index per 6-bit-per-channel colour; `TRANSPARENT` where not yet looked up (no real
    /// colour maps to 255, so it doubles as "unknown").
    lookup: Vec<u8>,
}

impl Palette {
    /// Trains the palette on `samples` (RGBA frames of any size).
    pub fn from_samples(samples: &[Image]) -> Palette {
        let mut pixels: Vec<u8> = samples
            .iter()
            .flat_map(|image| image.pixels.iter().copied())
            .collect();
        if pixels.is_empty() {
            pixels.extend_from_slice(&[0, 0, 0, 255]);
        }
        // Sample factor 10: NeuQuant learns from a tenth of the pixels, plenty for the few
        // hundred distinct shades of a rendered scene and ten times faster than all of them.
        let quantizer = color_quant::NeuQuant::new(10, usize::from(TRANSPARENT), &pixels);
        let mut rgb = quantizer.color_map_rgb();
        rgb.resize(256 * 3, 0);
        Palette {
            rgb,
            lookup: vec![TRANSPARENT; 1 << (3 * LUT_BITS)],
        }
    }

    /// The palette index of an RGB colour.
    fn index_of(&mut self, r: u8, g: u8, b: u8) -> u8 {
        let drop = 8 - LUT_BITS;
        let key = (usize::from(r >> drop) << (2 * LUT_BITS))
            | (usize::from(g >> drop) << LUT_BITS)
            | usize::from(b >> drop);
        let cached = self.lookup[key];
        if cached != TRANSPARENT {
            return cached;
        }
        // The nearest colour to the middle of the table cell, so every colour in the cell
        // is matched alike. A search of all 255: it runs once per cell, and a rendered scene
        // touches a few thousand of the 262,144 cells.
        let half = 1i32 << (drop - 1);
        let centre = |v: u8| i32::from(v >> drop << drop) + half;
        let (r, g, b) = (centre(r), centre(g), centre(b));
        let mut best = (i32::MAX, 0u8);
        for (index, colour) in self
            .rgb
            .chunks_exact(3)
            .take(usize::from(TRANSPARENT))
            .enumerate()
        {
            let (dr, dg, db) = (
                i32::from(colour[0]) - r,
                i32::from(colour[1]) - g,
                i32::from(colour[2]) - b,
            );
            let distance = dr * dr + dg * dg + db * db;
            if distance < best.0 {
                // `take` stops at 255 entries, so the index fits below TRANSPARENT.
                best = (distance, index as u8);
            }
        }
        self.lookup[key] = best.1;
        best.1
    }
}

/// The delay of frame `index` at `fps`, in centiseconds: the difference of the rounded
/// running times, so the delays add up to the clip's duration within half a centisecond.
pub fn delay_centiseconds(index: usize, fps: f64) -> u16 {
    let at = |frame: usize| (frame as f64 * 100.0 / fps).round();
    (at(index + 1) - at(index)).clamp(0.0, f64::from(u16::MAX)) as u16
}

/// Writes frames of one size as an endlessly looping GIF.
pub struct GifSink<W: Write> {
    encoder: gif::Encoder<W>,
    palette: Palette,
    width: u16,
    height: u16,
    fps: f64,
    frames: usize,
    /// The colour indices of the last frame, full size (what the viewer shows now).
    previous: Vec<u8>,
    current: Vec<u8>,
    /// The cropped, transparent-where-unchanged indices of the frame being written.
    changed: Vec<u8>,
}

impl<W: Write> GifSink<W> {
    pub fn new(
        writer: W,
        width: u32,
        height: u32,
        fps: f64,
        palette: Palette,
    ) -> Result<GifSink<W>, ExportError> {
        let too_large =
            || ExportError::Gif(format!("{width}x{height} is larger than a GIF can be"));
        let width = u16::try_from(width).map_err(|_| too_large())?;
        let height = u16::try_from(height).map_err(|_| too_large())?;
        let mut encoder = gif::Encoder::new(writer, width, height, &palette.rgb)?;
        encoder.set_repeat(gif::Repeat::Infinite)?;
        Ok(GifSink {
            encoder,
            palette,
            width,
            height,
            fps,
            frames: 0,
            previous: Vec::new(),
            current: Vec::new(),
            changed: Vec::new(),
        })
    }

    /// The writer, after the last frame.
    pub fn into_inner(self) -> Result<W, ExportError> {
        Ok(self.encoder.into_inner()?)
    }

    fn write(&mut self, image: &Image) -> Result<(), ExportError> {
        if (image.width, image.height) != (u32::from(self.width), u32::from(self.height)) {
            return Err(ExportError::Gif(format!(
                "frame of {}x{} in a {}x{} GIF",
                image.width, image.height, self.width, self.height
            )));
        }
        self.current.clear();
        for pixel in image.pixels.chunks_exact(4) {
            let index = self.palette.index_of(pixel[0], pixel[1], pixel[2]);
            self.current.push(index);
        }
        let delay = delay_centiseconds(self.frames, self.fps);
        let (width, height) = (usize::from(self.width), usize::from(self.height));
        let frame = if self.previous.len() != self.current.len() {
            gif::Frame {
                width: self.width,
                height: self.height,
                delay,
                buffer: std::borrow::Cow::Borrowed(&self.current),
                ..gif::Frame::default()
            }
        } else {
            // The rectangle of pixels that changed, or one transparent pixel when none did (a
            // frame is still needed to carry the delay).
            let (mut left, mut top, mut right, mut bottom) = (width, height, 0, 0);
            for (y, (now, before)) in self
                .current
                .chunks_exact(width)
                .zip(self.previous.chunks_exact(width))
                .enumerate()
            {
                let first = now.iter().zip(before).position(|(a, b)| a != b);
                if let Some(first) = first {
                    let last = now
                        .iter()
                        .zip(before)
                        .rposition(|(a, b)| a != b)
                        .unwrap_or(first);
                    left = left.min(first);
                    right = right.max(last + 1);
                    top = top.min(y);
                    bottom = y + 1;
                }
            }
            if right <= left {
                (left, top, right, bottom) = (0, 0, 1, 1);
            }
            self.changed.clear();
            for y in top..bottom {
                let row = y * width;
                for x in left..right {
                    let index = self.current[row + x];
                    self.changed.push(if index == self.previous[row + x] {
                        TRANSPARENT
                    } else {
                        index
                    });
                }
            }
            // Every coordinate is within the u16 frame size checked above.
            gif::Frame {
                left: left as u16,
                top: top as u16,
                width: (right - left) as u16,
                height: (bottom - top) as u16,
                delay,
                transparent: Some(TRANSPARENT),
                buffer: std::borrow::Cow::Borrowed(&self.changed),
                ..gif::Frame::default()
            }
        };
        // Keep: each frame draws over what the last one left.
        self.encoder.write_frame(&gif::Frame {
            dispose: gif::DisposalMethod::Keep,
            ..frame
        })?;
        std::mem::swap(&mut self.previous, &mut self.current);
        self.frames += 1;
        Ok(())
    }
}

impl<W: Write + Send> FrameSink for GifSink<W> {
    fn frame(&mut self, image: &Image) -> Result<(), ExportError> {
        self.write(image)
    }

    fn finish(self: Box<Self>) -> Result<(), ExportError> {
        let mut writer = self.into_inner()?;
        writer
            .flush()
            .map_err(|error| ExportError::Gif(error.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(width: u32, height: u32, colour: impl Fn(u32, u32) -> [u8; 4]) -> Image {
        let mut pixels = Vec::new();
        for y in 0..height {
            for x in 0..width {
                pixels.extend_from_slice(&colour(x, y));
            }
        }
        Image {
            width,
            height,
            pixels,
        }
    }

    #[test]
    fn delays_add_up_to_real_time() {
        for fps in [10.0, 15.0, 24.0, 29.97, 30.0, 50.0] {
            let frames = 301;
            let total: u32 = (0..frames)
                .map(|i| u32::from(delay_centiseconds(i, fps)))
                .sum();
            let duration = frames as f64 / fps * 100.0;
            assert!((f64::from(total) - duration).abs() <= 0.5, "{fps}: {total}");
            for i in 0..frames {
                let delay = f64::from(delay_centiseconds(i, fps));
                assert!(
                    (delay - 100.0 / fps).abs() < 1.0,
                    "{fps}: frame {i}: {delay}"
                );
            }
        }
    }

    #[test]
    fn frames_decode_to_what_was_drawn() {
        let gradient = |shift: u32| {
            image(32, 16, move |x, y| {
                if (4 + shift..10 + shift).contains(&x) && (3..9).contains(&y) {
                    [230, 120, 40, 255]
                } else {
                    [20, 22, 30 + (y * 4) as u8, 255]
                }
            })
        };
        let frames = [gradient(0), gradient(0), gradient(6)];
        let palette = Palette::from_samples(&frames);
        let mut sink = GifSink::new(Vec::new(), 32, 16, 20.0, palette).unwrap();
        for frame in &frames {
            sink.write(frame).unwrap();
        }
        let bytes = sink.into_inner().unwrap();

        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options.read_info(bytes.as_slice()).unwrap();
        let mut screen = vec![0u8; 32 * 16 * 4];
        let mut decoded = 0;
        while let Some(frame) = decoder.read_next_frame().unwrap() {
            assert_eq!(frame.delay, 5);
            // Paint the frame over the screen as a player does (disposal: keep).
            for y in 0..usize::from(frame.height) {
                for x in 0..usize::from(frame.width) {
                    let source = (y * usize::from(frame.width) + x) * 4;
                    if frame.buffer[source + 3] == 0 {
                        continue;
                    }
                    let target =
                        ((y + usize::from(frame.top)) * 32 + x + usize::from(frame.left)) * 4;
                    screen[target..target + 4].copy_from_slice(&frame.buffer[source..source + 4]);
                }
            }
            let expected = &frames[decoded].pixels;
            let worst = screen
                .iter()
                .zip(expected)
                .map(|(a, b)| a.abs_diff(*b))
                .max()
                .unwrap();
            assert!(worst <= 12, "frame {decoded}: a channel is off by {worst}");
            decoded += 1;
        }
        assert_eq!(decoded, 3);
    }

    #[test]
    fn an_unchanged_frame_is_one_transparent_pixel() {
        let still = image(8, 8, |_, _| [40, 40, 40, 255]);
        let palette = Palette::from_samples(std::slice::from_ref(&still));
        let mut sink = GifSink::new(Vec::new(), 8, 8, 10.0, palette).unwrap();
        sink.write(&still).unwrap();
        let one = sink.encoder.get_ref().len();
        sink.write(&still).unwrap();
        let two = sink.encoder.get_ref().len();
        assert!(
            two - one < 40,
            "an unchanged frame took {} bytes",
            two - one
        );
    }
}
