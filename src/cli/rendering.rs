//! What one `kinema render` makes, decided once from its arguments before any file is
//! opened (`Rendering::decide`): `render` then runs the one kind, and each kind's module
//! reads only what it takes.

use std::path::Path;

use anyhow::{Context, bail};

use super::render_args::RenderArgs;
use crate::export::Format;

/// What one `kinema render` makes, decided once from its arguments before any file is
/// opened; each kind then runs with what it takes.
pub enum Rendering<'a> {
    /// `--grid`: a library's contact sheet (a PNG, a video, or its timing with `--bench`).
    Grid(SheetOutput<'a>),
    /// `--bench`: the timing table at 1 to 10,000 copies, CPU and GPU FK side by side.
    Bench,
    /// `--strobe N`: N moments of the range in one PNG.
    Strobe { count: u32, output: &'a Path },
    /// A video, a GIF or a PNG sequence of a range (`super::export`).
    Export { format: Format, output: &'a Path },
    /// One PNG of one moment.
    Image { moment: Moment, output: &'a Path },
}

/// What `--grid` writes.
pub enum SheetOutput<'a> {
    Sheet(&'a Path),
    Video(&'a Path, Format),
    Bench,
}

/// The moment a single image shows: a frame, or a time between frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Moment {
    Frame(usize),
    Time(f64),
}

impl<'a> Rendering<'a> {
    pub fn decide(args: &'a RenderArgs) -> anyhow::Result<Rendering<'a>> {
        if args.grid {
            return Ok(Rendering::Grid(SheetOutput::decide(args)?));
        }
        if args.bench {
            return Ok(Rendering::Bench);
        }
        let output = args.output.as_deref().context("-o OUT is required")?;
        // `export::format` also refuses a strobe written as anything but a PNG.
        let format = super::export::format(args, output)?;
        if let Some(count) = args.look.strobe {
            return Ok(Rendering::Strobe { count, output });
        }
        if let Some(format) = format {
            return Ok(Rendering::Export { format, output });
        }
        let moment = match args.time {
            Some(seconds) if !seconds.is_finite() => {
                bail!("--time must be a finite number of seconds")
            }
            Some(seconds) => Moment::Time(seconds),
            None => Moment::Frame(args.frame.unwrap_or(0)),
        };
        Ok(Rendering::Image { moment, output })
    }
}

impl<'a> SheetOutput<'a> {
    /// What `--grid` writes, from `-o` (and `--bench`).
    fn decide(args: &'a RenderArgs) -> anyhow::Result<SheetOutput<'a>> {
        if args.bench {
            return Ok(SheetOutput::Bench);
        }
        let output = args.output.as_deref().context("-o OUT is required")?;
        if output
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"))
        {
            return Ok(SheetOutput::Sheet(output));
        }
        let format = Format::for_path(output).map_err(|_| {
            anyhow::anyhow!(
                "--grid writes one PNG image or a video: give -o SHEET.png, .mp4, .webm or .gif"
            )
        })?;
        if args.time.is_some() || args.follow.is_some() {
            bail!(
                "a library video plays --start S to --end S (default: the longest clip), from a still camera or --turntable: not --time or --follow"
            );
        }
        Ok(SheetOutput::Video(output, format))
    }
}
