//! `kinema convert IN -o OUT.bvh|.glb|.gltf`: the command line of `kinema_core::edit::convert`
//! (trim, resample, scale, reorient, rewrite the position channels, rename joints, each
//! checked by FK) and of `kinema_core::gltf::export` (the same trim, resample and rename, in
//! metres and Y up, with the mannequin). Only a result that passes is written: to a
//! temporary file beside the output, renamed when complete.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};
use kinema_core::analysis::{Units, UpAxis};
use kinema_core::edit::{self, ConvertOptions, Lengths};
use kinema_core::gltf::{self, GltfFormat, GltfOptions, SourceLengths};
use kinema_core::pose::{TranslationMode, TranslationRule};

use super::args::Translation;
use super::render_args::FrameRange;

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
    #[command(flatten)]
    pub take: super::args::TakeArg,
    /// The converted file: .bvh, or glTF 2.0 as .glb (one binary file) or .gltf (JSON with
    /// the data inline).
    #[arg(short = 'o', long = "output", value_name = "OUT.bvh|.glb|.gltf")]
    pub output: PathBuf,
    /// Keep frames A..B (B excluded) or A..=B, 0-based.
    #[arg(long, value_name = "A..B")]
    pub trim: Option<FrameRange>,
    /// Resample to N frames per second (rotations slerp, positions lerp, as in playback).
    #[arg(long, value_name = "N")]
    pub fps: Option<f64>,
    /// Multiply every length (OFFSETs, position channels) by S (for glTF: S metres per unit
    /// of the input).
    #[arg(long, value_name = "S", conflicts_with_all = ["units", "from_units"])]
    pub scale: Option<f32>,
    /// Convert lengths to these units, from the input's (--from-units, else guessed from
    /// the figure's height). glTF is always in metres.
    #[arg(long, value_enum)]
    pub units: Option<UnitsArg>,
    /// Reorient the file so that this axis is up (x, -x, y, -y, z or -z), from the input's
    /// (--from-up, else guessed from the pose). glTF is always Y up.
    #[arg(long, value_name = "AXIS", value_parser = super::args::up_axis_arg, allow_hyphen_values = true)]
    pub up: Option<UpAxis>,
    /// The input's units, instead of the guess.
    #[arg(long, value_enum, value_name = "UNITS")]
    pub from_units: Option<UnitsArg>,
    /// The input's up axis, instead of the guess.
    #[arg(long, value_name = "AXIS", value_parser = super::args::up_axis_arg, allow_hyphen_values = true)]
    pub from_up: Option<UpAxis>,
    /// BVH: rewrite position channels so that they mean this for every joint (read as
    /// `auto`). glTF: how the input's position channels are read (default auto).
    #[arg(long, value_enum)]
    pub translation: Option<Translation>,
    /// glTF: leave out the mannequin skinned to the joints (viewers then show nothing but
    /// the nodes).
    #[arg(long)]
    pub no_mesh: bool,
    /// Retarget the motion onto this rigged character (.glb) and write the character with
    /// it (-o OUT.glb): joints matched by name, rest poses aligned by bone directions.
    #[arg(long, value_name = "CHARACTER.glb")]
    pub onto: Option<PathBuf>,
    /// Rename a joint: FROM=TO (repeatable).
    #[arg(long, value_name = "FROM=TO")]
    pub rename: Vec<String>,
}

pub fn run(args: &ConvertArgs) -> anyhow::Result<ExitCode> {
    let extension = super::args::known_extension(&args.output, &["bvh", "glb", "gltf"])?;
    if let Some(character) = &args.onto {
        return run_onto(args, character);
    }
    if let Some(format) = GltfFormat::from_extension(extension) {
        return run_gltf(args, format);
    }
    if args.no_mesh {
        bail!("--no-mesh: a .bvh has no mesh (it applies to .glb and .gltf)");
    }
    let Some(bvh) = super::args::take_or_report(&args.input, args.take.take.as_deref()) else {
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

fn run_onto(args: &ConvertArgs, character_path: &std::path::Path) -> anyhow::Result<ExitCode> {
    if super::args::known_extension(&args.output, &["glb"]).is_err() {
        bail!("--onto writes the character with the motion: -o must name a .glb");
    }
    if args.trim.is_some()
        || args.fps.is_some()
        || args.units.is_some()
        || args.up.is_some()
        || args.translation.is_some()
        || !args.rename.is_empty()
        || args.no_mesh
    {
        bail!(
            "--onto takes the whole motion as it is, onto the character's own mesh: convert it \
             first for --trim, --fps, --units, --up, --translation or --rename (--from-units, \
             --scale and --from-up say what the motion is in)"
        );
    }
    let Some(bvh) = super::args::take_or_report(&args.input, args.take.take.as_deref()) else {
        return Ok(ExitCode::FAILURE);
    };
    let character = crate::on_character::open(character_path)?;
    let maps_dir = crate::config::character_maps_dir();
    let fixes = crate::on_character::saved_fixes(character_path, maps_dir.as_deref());
    let source = (source_lengths(args), args.from_up);
    let retargeted = kinema_core::retarget::retarget_from(&bvh, source, &character, &fixes)
        .map_err(|error| anyhow::anyhow!("{error}; nothing was written"))?;
    let name = args
        .input
        .file_stem()
        .map_or_else(|| "motion".into(), |stem| stem.to_string_lossy());
    let bytes = kinema_core::retarget::write_onto(&character, &retargeted, &name)
        .map_err(|error| anyhow::anyhow!("{error}; nothing was written"))?;
    kinema_core::files::write_whole(&args.output, &bytes)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    let unmapped = retargeted.map.unmapped_targets(character.joint_count());
    eprintln!(
        "kinema convert: {} ({} frames onto {}: {} of its {} joints matched, travel scaled {:.3}{}; checked)",
        args.output.display(),
        retargeted.frames.len(),
        character_path.display(),
        retargeted.map.pairs.len(),
        character.joint_count(),
        retargeted.travel_scale,
        if unmapped.is_empty() {
            String::new()
        } else {
            format!(
                "; unmatched: {}",
                unmapped
                    .iter()
                    .map(|&j| character.names[j].as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    );
    Ok(ExitCode::SUCCESS)
}

fn run_gltf(args: &ConvertArgs, format: GltfFormat) -> anyhow::Result<ExitCode> {
    if args.units.is_some() {
        bail!(
            "--units: glTF is always in metres (--from-units or --scale say what the input is in)"
        );
    }
    if args.up.is_some() {
        bail!("--up: glTF is always Y up (--from-up says which axis is up in the input)");
    }
    let Some(bvh) = super::args::take_or_report(&args.input, args.take.take.as_deref()) else {
        return Ok(ExitCode::FAILURE);
    };
    let options = GltfOptions {
        trim: args.trim.map(|range| range.start..range.end_exclusive),
        fps: args.fps,
        renames: renames(args)?,
        translation: args.translation.map_or(TranslationMode::Auto, Into::into),
        lengths: source_lengths(args),
        up: args.from_up,
        mesh: !args.no_mesh,
        format,
    };
    let name = args
        .input
        .file_stem()
        .map_or_else(|| "motion".into(), |stem| stem.to_string_lossy());
    let exported = gltf::export(&bvh, &options, &name)
        .map_err(|error| anyhow::anyhow!("{error}; nothing was written"))?;
    kinema_core::files::write_whole(&args.output, &exported.bytes)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    let conversion = exported.conversion;
    let units = if conversion.units_assumed {
        format!(
            "units unknown ({:.1} units tall), scaled to {} m tall: --from-units or --scale to choose",
            conversion.height,
            gltf::UNKNOWN_UNITS_HEIGHT_M
        )
    } else {
        format!("{} m per unit", conversion.scale)
    };
    eprintln!(
        "kinema convert: {} ({} frames at {:.4} fps, {}, {}, {}; checked against {})",
        args.output.display(),
        exported.frame_count,
        1.0 / exported.frame_time,
        units,
        match conversion.source_up {
            kinema_core::analysis::UpAxis::Y => "Y up".to_owned(),
            other => format!("{other} up turned to Y up"),
        },
        match exported.vertex_count {
            0 => "no mesh".to_owned(),
            count => format!("a mannequin of {count} vertices"),
        },
        args.input.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// What the input's lengths are in, for a glTF output or `--onto`: `--scale` metres per unit,
/// `--from-units`, or the guess.
fn source_lengths(args: &ConvertArgs) -> SourceLengths {
    match (args.scale, args.from_units) {
        (Some(scale), _) => SourceLengths::Scale(scale),
        (None, Some(units)) => SourceLengths::Units(units.into()),
        (None, None) => SourceLengths::Guess,
    }
}

fn renames(args: &ConvertArgs) -> anyhow::Result<Vec<(String, String)>> {
    args.rename
        .iter()
        .map(|rename| match rename.split_once('=') {
            Some((from, to)) => Ok((from.to_owned(), to.to_owned())),
            None => bail!("--rename {rename}: expected FROM=TO"),
        })
        .collect()
}

impl From<UnitsArg> for Units {
    fn from(units: UnitsArg) -> Units {
        match units {
            UnitsArg::M => Units::Meters,
            UnitsArg::Cm => Units::Centimeters,
            UnitsArg::Mm => Units::Millimeters,
            UnitsArg::In => Units::Inches,
        }
    }
}

/// The command line's words as the core's options.
fn options(args: &ConvertArgs) -> anyhow::Result<ConvertOptions> {
    let renames = renames(args)?;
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
        (None, Some(units)) => Lengths::Units(units.into()),
        (None, None) => Lengths::Unchanged,
    };
    Ok(ConvertOptions {
        trim: args.trim.map(|range| range.start..range.end_exclusive),
        fps: args.fps,
        lengths,
        up: args.up,
        source_units: args.from_units.map(Into::into),
        source_up: args.from_up,
        translation,
        renames,
    })
}
