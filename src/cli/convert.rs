//! `kinema convert IN -o OUT.bvh`: the command line of `kinema_core::edit::convert` (trim,
//! resample, scale, reorient, rewrite the position channels, rename joints, each checked by
//! FK). Only a result that passes is written: to a temporary file beside the output, renamed
//! when complete.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};
use kinema_core::analysis::{Units, UpAxis};
use kinema_core::edit::{self, ConvertOptions, Lengths};
use kinema_core::pose::TranslationRule;

use super::Translation;
use super::render::FrameRange;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum UnitsArg {
    M,
    Cm,
    Mm,
    In,
}

#[derive(clap::Args, Debug)]
pub struct ConvertArgs {
    pub input: PathBuf,
    /// The converted file.
    #[arg(short = 'o', long = "output", value_name = "OUT.bvh")]
    pub output: PathBuf,
    /// Keep frames A..B (B excluded) or A..=B, 0-based.
    #[arg(long, value_name = "A..B")]
    pub trim: Option<FrameRange>,
    /// Resample to N frames per second (rotations slerp, positions lerp, as in playback).
    #[arg(long, value_name = "N")]
    pub fps: Option<f64>,
    /// Multiply every length (OFFSETs, position channels) by S.
    #[arg(long, value_name = "S", conflicts_with = "units")]
    pub scale: Option<f32>,
    /// Convert lengths to these units, from the units guessed from the figure's height.
    #[arg(long, value_enum)]
    pub units: Option<UnitsArg>,
    /// Reorient the file so that this axis is up (x, -x, y, -y, z or -z), from the up axis
    /// guessed from the pose.
    #[arg(long, value_name = "AXIS", value_parser = super::up_axis_arg, allow_hyphen_values = true)]
    pub up: Option<UpAxis>,
    /// Rewrite position channels so that they mean this for every joint (read as `auto`).
    #[arg(long, value_enum)]
    pub translation: Option<Translation>,
    /// Rename a joint: FROM=TO (repeatable).
    #[arg(long, value_name = "FROM=TO")]
    pub rename: Vec<String>,
}

pub fn run(args: &ConvertArgs) -> anyhow::Result<ExitCode> {
    super::known_extension(&args.output, &["bvh"])?;
    let Some(bvh) = super::open_or_report(&args.input) else {
        return Ok(ExitCode::FAILURE);
    };
    let converted = edit::convert(&bvh, &options(args)?)
        .map_err(|error| anyhow::anyhow!("{error}; nothing was written"))?;
    kinema_core::files::write_whole(&args.output, converted.text.as_bytes())
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    let motion = converted.bvh.motion();
    eprintln!(
        "kinema convert: {} ({} frames at {:.4} fps; checked against {})",
        args.output.display(),
        motion.frame_count(),
        motion.frames_per_second(),
        args.input.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// The command line's words as the core's options.
fn options(args: &ConvertArgs) -> anyhow::Result<ConvertOptions> {
    let renames = args
        .rename
        .iter()
        .map(|rename| match rename.split_once('=') {
            Some((from, to)) => Ok((from.to_owned(), to.to_owned())),
            None => bail!("--rename {rename}: expected FROM=TO"),
        })
        .collect::<anyhow::Result<_>>()?;
    let translation = match args.translation {
        None => None,
        Some(Translation::Auto) => {
            bail!("--translation: convert rewrites to `replace` or `add` (auto is how it reads)")
        }
        Some(Translation::Replace) => Some(TranslationRule::Replace),
        Some(Translation::Add) => Some(TranslationRule::Add),
    };
    let lengths = match (args.scale, args.units) {
        (Some(scale), _) => Lengths::Scale(scale),
        (None, Some(units)) => Lengths::Units(match units {
            UnitsArg::M => Units::Meters,
            UnitsArg::Cm => Units::Centimeters,
            UnitsArg::Mm => Units::Millimeters,
            UnitsArg::In => Units::Inches,
        }),
        (None, None) => Lengths::Unchanged,
    };
    Ok(ConvertOptions {
        trim: args.trim.map(|range| range.start..range.end_exclusive),
        fps: args.fps,
        lengths,
        up: args.up,
        translation,
        renames,
    })
}
