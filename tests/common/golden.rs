//! Golden-image comparison for the GPU tests: an RGBA8 render against `tests/golden/NAME.png`,
//! within a stated tolerance, with images of what differed written on failure.
//!
//! Tolerance: a pixel differs when any colour channel differs by more than
//! [`CHANNEL_TOLERANCE`] (of 255), and an image matches when at most
//! [`PIXEL_FRACTION_TOLERANCE`] of its pixels (0.5%) differ. `UPDATE_GOLDEN=1` rewrites the
//! golden images instead of comparing. On failure NAME-actual.png and NAME-diff.png
//! (differing pixels in red, the rest dimmed) go to `golden-failures/` in the caller's
//! `CARGO_TARGET_TMPDIR` (`target/tmp/golden-failures/`), and the panic says where.

use std::io;
use std::path::{Path, PathBuf};

use kinema::render::offscreen::Image;

/// A pixel differs when any colour channel differs by more than this (of 255).
pub const CHANNEL_TOLERANCE: u8 = 24;
/// An image matches when at most this fraction of its pixels differ.
pub const PIXEL_FRACTION_TOLERANCE: f64 = 0.005;

/// Reads an 8-bit RGBA PNG (what `Image::save_png` writes).
pub fn load_png(path: &Path) -> io::Result<Image> {
    let decoder = png::Decoder::new(io::BufReader::new(std::fs::File::open(path)?));
    let mut reader = decoder.read_info().map_err(io::Error::other)?;
    let mut pixels = vec![0; reader.output_buffer_size().unwrap_or(0)];
    let info = reader.next_frame(&mut pixels).map_err(io::Error::other)?;
    if info.color_type != png::ColorType::Rgba || info.bit_depth != png::BitDepth::Eight {
        return Err(io::Error::other(format!(
            "{}: not 8-bit RGBA",
            path.display()
        )));
    }
    pixels.truncate(info.buffer_size());
    Ok(Image {
        width: info.width,
        height: info.height,
        pixels,
    })
}

/// `tests/golden` in the repository.
pub fn golden_dir() -> PathBuf {
    kinema_testkit::repo_dir().join("tests/golden")
}

/// `golden-failures/` under `target_tmpdir` (pass `env!("CARGO_TARGET_TMPDIR")`), created.
pub fn failure_dir(target_tmpdir: &str) -> PathBuf {
    let dir = Path::new(target_tmpdir).join("golden-failures");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Whether two RGBA pixels differ beyond [`CHANNEL_TOLERANCE`] in a colour channel.
pub fn pixels_differ(a: &[u8], b: &[u8]) -> bool {
    (0..3).any(|c| a[c].abs_diff(b[c]) > CHANNEL_TOLERANCE)
}

/// How many pixels of two same-sized RGBA8 buffers differ (see [`pixels_differ`]).
pub fn differing_pixels(a: &[u8], b: &[u8]) -> usize {
    a.chunks(4)
        .zip(b.chunks(4))
        .filter(|(p, q)| pixels_differ(p, q))
        .count()
}

/// Compares a `width` × `height` RGBA8 image with tests/golden/NAME.png (`UPDATE_GOLDEN=1`
/// rewrites it). On failure writes NAME-actual.png and NAME-diff.png to
/// [`failure_dir`]`(target_tmpdir)` and panics saying where.
pub fn assert_matches_golden(
    name: &str,
    width: u32,
    height: u32,
    pixels: &[u8],
    target_tmpdir: &str,
) {
    let actual = Image {
        width,
        height,
        pixels: pixels.to_vec(),
    };
    let golden_path = golden_dir().join(format!("{name}.png"));
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::create_dir_all(golden_dir()).unwrap();
        actual.save_png(&golden_path).unwrap();
        return;
    }
    let expected = load_png(&golden_path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (UPDATE_GOLDEN=1 creates it)",
            golden_path.display()
        )
    });
    assert_eq!(
        (expected.width, expected.height),
        (actual.width, actual.height),
        "{name}: size"
    );
    let mut diff = actual.clone();
    let mut differing = 0usize;
    for (i, (a, e)) in actual
        .pixels
        .chunks(4)
        .zip(expected.pixels.chunks(4))
        .enumerate()
    {
        let out = &mut diff.pixels[i * 4..i * 4 + 4];
        if pixels_differ(a, e) {
            differing += 1;
            out.copy_from_slice(&[255, 0, 0, 255]);
        } else {
            for channel in &mut out[..3] {
                *channel /= 3;
            }
        }
    }
    let fraction = differing as f64 / (actual.width * actual.height) as f64;
    if fraction > PIXEL_FRACTION_TOLERANCE {
        let dir = failure_dir(target_tmpdir);
        let actual_path = dir.join(format!("{name}-actual.png"));
        let diff_path = dir.join(format!("{name}-diff.png"));
        actual.save_png(&actual_path).unwrap();
        diff.save_png(&diff_path).unwrap();
        panic!(
            "{name}: {:.2}% of pixels differ by more than {CHANNEL_TOLERANCE}/255 (tolerance {:.2}%); wrote {} and {}",
            fraction * 100.0,
            PIXEL_FRACTION_TOLERANCE * 100.0,
            actual_path.display(),
            diff_path.display()
        );
    }
}
