//! The command line (docs/cli.md). Each subcommand lives in its own module and
//! returns the process exit code; `main` only parses arguments.

mod args;
mod check;
mod compare;
mod contact_sheet;
mod convert;
mod export;
mod fix;
mod info;
mod lint;
mod npy;
pub mod overlays;
mod point_source;
mod positions;
pub mod render;
pub mod render_args;
pub mod render_strobe;
pub mod rendering;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::analysis::UpAxis;
use crate::stage::UpChoice;
pub use args::{Fk, Format, Translation, known_extension, up_axis_arg, up_choice_arg};

#[derive(Parser, Debug)]
#[command(
    name = "kinema",
    version,
    about = "A fast, real-time viewer for BVH motion capture",
    args_conflicts_with_subcommands = true
)]
pub struct Cli {
    /// BVH files to open in the viewer (none: the embedded sample).
    pub files: Vec<PathBuf>,
    /// In the viewer, a crowd: N copies of each motion with staggered times.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub copies: u32,
    /// In the viewer, where forward kinematics runs (default: as last time, View menu).
    #[arg(long, value_enum)]
    pub fk: Option<Fk>,
    /// In the viewer, which file axis is up: auto (guessed), x, -x, y, -y, z or -z.
    #[arg(long, value_name = "AXIS", default_value = "auto", value_parser = up_choice_arg, allow_hyphen_values = true)]
    pub up: UpChoice,
    /// In the viewer, the sound to play with the motion (default: a .wav, .flac, .ogg or
    /// .mp3 with the first file's name beside it).
    #[arg(long, value_name = "FILE")]
    pub audio: Option<PathBuf>,
    /// In the viewer, retarget the motions onto this rigged character (.glb), as Look ▸
    /// Character… does.
    #[arg(long, value_name = "CHARACTER.glb")]
    pub character: Option<PathBuf>,
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Skeleton and motion summary, with the parser's warnings.
    Info {
        file: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        #[arg(long, value_enum, default_value_t = Translation::Auto)]
        translation: Translation,
        #[command(flatten)]
        take: args::TakeArg,
    },
    /// Validate files; each problem as `path:line:col: error: message`; exit 1 if any is invalid.
    Check {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Treat warnings as errors.
        #[arg(long)]
        strict: bool,
    },
    /// World positions of every joint and End Site.
    Positions {
        file: PathBuf,
        /// 0-based frame to print; repeat for several. Default: frame 0.
        #[arg(long = "frame", value_name = "N")]
        frames: Vec<usize>,
        /// Print every frame.
        #[arg(long, conflicts_with = "frames")]
        all: bool,
        /// The output's format (default: from -o's extension, else CSV).
        #[arg(long, value_enum)]
        format: Option<Format>,
        #[arg(long, value_enum, default_value_t = Translation::Auto)]
        translation: Translation,
        /// Which evaluates the poses: the CPU, or the GPU's FK compute pass, read back.
        #[arg(long, value_enum, default_value_t = Fk::Cpu)]
        fk: Fk,
        /// Write to this file instead of standard output (.csv, .json or .npy; needed for npy).
        #[arg(short = 'o', long = "output", value_name = "OUT")]
        output: Option<PathBuf>,
        /// Turn the positions so that this axis is up (x, -x, y, -y, z or -z), from the up
        /// axis guessed from the pose; without it, the file's own coordinates.
        #[arg(long, value_name = "AXIS", value_parser = up_axis_arg, allow_hyphen_values = true)]
        up: Option<UpAxis>,
        #[command(flatten)]
        take: args::TakeArg,
    },
    /// The viewer's renderer, offscreen, to PNG, MP4, WebM or GIF (no display needed).
    Render(render_args::RenderArgs),
    /// Motion glitches: rotation and root pops, frozen runs, foot sliding, joints below the
    /// floor, changing bone lengths, non-finite values; exit 1 on error-class findings.
    Lint {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print a JSON list of findings instead of lines.
        #[arg(long)]
        json: bool,
    },
    /// MPJPE of B against A (joints matched by name): mean, max, per joint; `--csv` per frame.
    Compare(compare::CompareArgs),
    /// Trim, resample, scale, reorient, rewrite translations or rename joints, into a new
    /// BVH file checked against the original.
    Convert(convert::ConvertArgs),
    /// Repair what lint finds: Euler wraps and flips, frozen runs and NaN, spikes (the
    /// default), and on request the motion in place, on the floor or facing a way; checked by
    /// FK before it is written.
    Fix(fix::FixArgs),
    /// Register Kinema for .bvh files for this user (Linux desktops): MIME type, desktop
    /// entry, icons, default application.
    InstallDesktop,
    /// Remove what install-desktop installed and restore the previous default.
    UninstallDesktop,
}

pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Some(Command::Info {
            file,
            json,
            translation,
            take,
        }) => info::run(&file, json, translation.into(), take.take.as_deref()),
        Some(Command::Check { files, strict }) => Ok(check::run(&files, strict)),
        Some(Command::Positions {
            file,
            frames,
            all,
            format,
            translation,
            fk,
            output,
            up,
            take,
        }) => positions::run(
            &file,
            &positions::Selection {
                take: take.take,
                frames,
                all,
            },
            Format::for_output(format, output.as_deref())?,
            translation.into(),
            fk,
            output.as_deref(),
            up,
        ),
        Some(Command::Render(args)) => render::run(&args),
        Some(Command::Convert(args)) => convert::run(&args),
        Some(Command::Fix(args)) => fix::run(&args),
        Some(Command::Compare(args)) => compare::run(&args),
        Some(Command::Lint { files, json }) => lint::run(&files, json),
        Some(Command::InstallDesktop) => crate::desktop::install().map(|()| ExitCode::SUCCESS),
        Some(Command::UninstallDesktop) => crate::desktop::uninstall().map(|()| ExitCode::SUCCESS),
        None => {
            crate::viewer::window::app::run(
                cli.files,
                cli.copies as usize,
                cli.fk.map(|fk| fk == Fk::Gpu),
                cli.up,
                cli.audio,
                cli.character,
            )?;
            Ok(ExitCode::SUCCESS)
        }
    }
}
