//! What `kinema render` is asked (`RenderArgs`: the frame, size, camera, look, overlays and
//! FK) and what every way of rendering shares from it: the single image (`render`), the
//! video, GIF and sequence export (`export`), the contact sheet and the strobe (`look`). They
//! all import this module; it imports none of them.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::str::FromStr;
use std::time::Duration;

use anyhow::{Context, bail};

use super::args::{Fk, Translation, up_choice_arg};
use crate::camera::ViewPreset;
use crate::headless::Headless;
use crate::render::offscreen::Image;
use crate::render::text::Label;
use crate::stage::{BoneStyle, Look, Theme, UpChoice};

/// `WxH`, e.g. `1280x720`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Size {
    pub width: u32,
    pub height: u32,
}

impl FromStr for Size {
    type Err = String;
    fn from_str(text: &str) -> Result<Size, String> {
        let (w, h) = text
            .split_once(['x', 'X'])
            .ok_or("expected WIDTHxHEIGHT, like 1280x720")?;
        let parse = |v: &str| {
            v.trim()
                .parse::<u32>()
                .ok()
                .filter(|&n| (1..=16384).contains(&n))
        };
        match (parse(w), parse(h)) {
            (Some(width), Some(height)) => Ok(Size { width, height }),
            _ => Err("width and height must be whole numbers from 1 to 16384".into()),
        }
    }
}

/// `YAW,PITCH,DIST`: degrees, degrees, distance in file units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraArg {
    pub yaw_degrees: f32,
    pub pitch_degrees: f32,
    pub distance: f32,
}

impl FromStr for CameraArg {
    type Err = String;
    fn from_str(text: &str) -> Result<CameraArg, String> {
        let values: Vec<f32> = text
            .split(',')
            .map(|v| {
                v.trim()
                    .parse::<f32>()
                    .map_err(|_| format!("`{v}` is not a number"))
            })
            .collect::<Result<_, _>>()?;
        match values[..] {
            [yaw_degrees, pitch_degrees, distance]
                if distance > 0.0 && values.iter().all(|v| v.is_finite()) =>
            {
                Ok(CameraArg {
                    yaw_degrees,
                    pitch_degrees,
                    distance,
                })
            }
            _ => {
                Err("expected YAW,PITCH,DIST: two angles in degrees and a positive distance".into())
            }
        }
    }
}

/// `A..B` (B excluded) or `A..=B` (B included), 0-based frames.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameRange {
    pub start: usize,
    pub end_exclusive: usize,
}

impl FromStr for FrameRange {
    type Err = String;
    fn from_str(text: &str) -> Result<FrameRange, String> {
        let (start, end, inclusive) = if let Some((a, b)) = text.split_once("..=") {
            (a, b, true)
        } else if let Some((a, b)) = text.split_once("..") {
            (a, b, false)
        } else {
            return Err("expected A..B or A..=B, like 0..120".into());
        };
        let number = |v: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| format!("`{v}` is not a frame number"))
        };
        let start = number(start)?;
        // `A..=usize::MAX` has no exclusive end that fits.
        let end = number(end)?
            .checked_add(usize::from(inclusive))
            .ok_or_else(|| format!("`{}` is too large a frame number", end.trim()))?;
        if end <= start {
            return Err("the range is empty".into());
        }
        Ok(FrameRange {
            start,
            end_exclusive: end,
        })
    }
}

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    pub file: PathBuf,
    #[command(flatten)]
    pub take: super::args::TakeArg,
    /// 0-based frame to render (default 0).
    #[arg(long, conflicts_with_all = ["time", "frames"])]
    pub frame: Option<usize>,
    /// Time in seconds (between frames, the pose is interpolated).
    #[arg(long, conflicts_with = "frames")]
    pub time: Option<f64>,
    /// Frames A..B (or A..=B): a video of them, or with a PNG or no extension the directory
    /// given with -o, as frame_00000.png…
    #[arg(long, value_name = "A..B")]
    pub frames: Option<FrameRange>,
    /// A video's first moment, seconds (default 0).
    #[arg(long, value_name = "S", conflicts_with_all = ["frame", "time", "frames"])]
    pub start: Option<f64>,
    /// A video's end, seconds, excluded (default: the end of the motion).
    #[arg(long, value_name = "S", conflicts_with_all = ["frame", "time", "frames"])]
    pub end: Option<f64>,
    /// A video's frames per second (default: the motion's rate, at most 60; GIF: 30).
    #[arg(long, value_name = "N")]
    pub fps: Option<f64>,
    /// Turn the camera around the figure, DEG_PER_S degrees per second of motion (default
    /// 30; `--turntable=-30` turns the other way).
    #[arg(long, value_name = "DEG_PER_S", num_args = 0..=1, default_missing_value = "30")]
    pub turntable: Option<f32>,
    /// Keep the first figure's root in view, its path averaged over SECONDS (default 1; 0
    /// follows it exactly).
    /// Without it, a video follows the root when the motion travels further than the figure
    /// is tall (as the viewer does), unless --no-follow, --turntable or --camera is given.
    #[arg(long, value_name = "SECONDS", num_args = 0..=1, default_missing_value = "1")]
    pub follow: Option<f64>,
    /// A still camera framing the whole clip, even for a motion that travels.
    #[arg(long, conflicts_with = "follow")]
    pub no_follow: bool,
    /// Image size (default 1280x720; GIF: 640x360).
    #[arg(long, value_name = "WxH")]
    pub size: Option<Size>,
    /// A crowd: N copies laid out on the floor, each at a different time.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub copies: u32,
    /// Camera angles in degrees and distance in file units (default: framed automatically).
    #[arg(long, value_name = "YAW,PITCH,DIST", allow_hyphen_values = true)]
    pub camera: Option<CameraArg>,
    /// Look from the front, a side, the top…: orthographic, framed automatically (the
    /// figures of papers; `--camera` sets free angles instead).
    #[arg(long, value_enum, conflicts_with = "camera")]
    pub view: Option<ViewPreset>,
    /// Orthographic projection, at any angle (implied by --view).
    #[arg(long)]
    pub ortho: bool,
    /// Which file axis is up: auto (guessed from the pose), x, -x, y, -y, z or -z.
    #[arg(long, value_name = "AXIS", default_value = "auto", value_parser = up_choice_arg, allow_hyphen_values = true)]
    pub up: UpChoice,
    /// Draw the motion on this rigged character (.glb), retargeted (see `convert --onto`).
    #[arg(long, value_name = "CHARACTER.glb")]
    pub character: Option<PathBuf>,
    /// Multisampling: 4 where the GPU supports it, or 1 for exact, repeatable images.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=4))]
    pub msaa: u32,
    #[arg(long, value_enum, default_value_t = Translation::Auto)]
    pub translation: Translation,
    /// Which poses the figures and builds their instances: the CPU, or the GPU's FK compute
    /// pass and instance kernel, drawn from where they are written (`--bench` times both).
    #[arg(long, value_enum, default_value_t = Fk::Cpu)]
    pub fk: Fk,
    /// The sound to put in an MP4 or WebM (default: a .wav, .flac, .ogg or .mp3 with the
    /// motion's name beside it). A GIF has none.
    #[arg(long, value_name = "FILE", conflicts_with = "no_audio")]
    pub audio: Option<PathBuf>,
    /// No sound in the video, even with one beside the motion.
    #[arg(long)]
    pub no_audio: bool,
    /// Where the motion's first frame is in the sound, in milliseconds (positive: the
    /// sound's start is skipped).
    #[arg(
        long,
        value_name = "MS",
        default_value_t = 0.0,
        allow_hyphen_values = true,
        value_parser = crate::sound::offset_arg
    )]
    pub audio_offset: f64,
    /// Shadows, bones, theme, background, strobe and label (src/cli/render_strobe.rs).
    #[command(flatten)]
    pub look: LookArgs,
    /// Onion skin and trails (src/cli/overlays.rs); boxed, so that the subcommands stay
    /// near one size.
    #[command(flatten)]
    pub overlays: Box<super::overlays::OverlayArgs>,
    /// Output: .png (a directory with --frames), .mp4, .webm or .gif.
    #[arg(
        short = 'o',
        long = "output",
        value_name = "OUT",
        required_unless_present = "bench"
    )]
    pub output: Option<PathBuf>,
    /// Print a timing table for 1, 100, 1000 and 10000 copies (with --grid: for the whole
    /// library), FK on the CPU and on the GPU side by side, instead of writing images.
    #[arg(long)]
    pub bench: bool,
    /// A contact sheet: FILE is a folder, and every .bvh under it is drawn laid out as the
    /// library view's tiles: one PNG at --time (default 0 s), or with -o .mp4/.webm/.gif the
    /// library playing from --start to --end.
    #[arg(long, conflicts_with_all = ["frame", "frames", "copies", "strobe"])]
    pub grid: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OnOff {
    On,
    Off,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BonesArg {
    /// Tapered octahedra, pointing from parent to child.
    Octahedron,
    /// Cylinders with round ends.
    Capsule,
    /// A smooth mannequin made from the skeleton, skinned to its joints.
    Body,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ThemeArg {
    /// Light figures on dark blue-grey, as in the viewer.
    Dark,
    /// Dark figures on white with a light grey grid, for papers.
    Light,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BackgroundArg {
    /// The theme's colour.
    Theme,
    /// Transparent: the PNG keeps alpha (0 where nothing is drawn); the floor shows only its
    /// lines and the shadows.
    Transparent,
}

#[derive(clap::Args, Clone, Debug)]
pub struct LookArgs {
    /// Soft shadows from the key light on the floor and the figure.
    #[arg(long, value_enum, default_value_t = OnOff::On)]
    pub shadows: OnOff,
    #[arg(long, value_enum, default_value_t = BonesArg::Octahedron)]
    pub bones: BonesArg,
    #[arg(long, value_enum, default_value_t = ThemeArg::Dark)]
    pub theme: ThemeArg,
    #[arg(long, value_enum, default_value_t = BackgroundArg::Theme)]
    pub background: BackgroundArg,
    /// One image of N poses spread evenly over --frames (default: the whole clip), older ones
    /// fainter, the last opaque; -o names the PNG.
    #[arg(long, value_name = "N", conflicts_with_all = ["frame", "time", "bench"],
          value_parser = clap::value_parser!(u32).range(2..=100))]
    pub strobe: Option<u32>,
    /// With --strobe, shift each pose sideways (across the view) by this many figure
    /// heights, so a motion in place reads as a filmstrip.
    #[arg(
        long,
        value_name = "HEIGHTS",
        default_value_t = 0.0,
        requires = "strobe",
        allow_hyphen_values = true
    )]
    pub strobe_spacing: f32,
    /// Text in the top-left corner: TEXT, or with no value the file name and the time.
    #[arg(long, value_name = "TEXT", num_args = 0..=1, default_missing_value = "")]
    pub label: Option<String>,
}

impl LookArgs {
    pub fn look(&self) -> Look {
        Look {
            theme: match self.theme {
                ThemeArg::Dark => Theme::Dark,
                ThemeArg::Light => Theme::Light,
            },
            bones: match self.bones {
                BonesArg::Octahedron => BoneStyle::Octahedron,
                BonesArg::Capsule => BoneStyle::Capsule,
                BonesArg::Body => BoneStyle::Body,
            },
            shadows: self.shadows == OnOff::On,
            transparent: self.background == BackgroundArg::Transparent,
        }
    }

    /// The label for an image of `file_name` at `moment` (a description of the time shown),
    /// if one was asked for.
    pub fn label(&self, file_name: &str, moment: &str) -> Option<Label> {
        let text = match self.label.as_deref()? {
            "" => format!("{file_name} · {moment}"),
            text => text.to_owned(),
        };
        Some(Label {
            text,
            color: self.look().theme.text_color(),
            names: Vec::new(),
        })
    }
}

/// How the time of one image reads in its label.
pub fn moment_text(seconds: f64, frame: Option<usize>) -> String {
    match frame {
        Some(frame) => format!("frame {frame} · {seconds:.2} s"),
        None => format!("{seconds:.2} s"),
    }
}

/// Writes one rendered image as PNG and says where, and on which GPU.
pub fn write_image(image: &Image, output: &Path, headless: &Headless) -> anyhow::Result<ExitCode> {
    image
        .save_png(output)
        .with_context(|| format!("cannot write {}", output.display()))?;
    eprintln!(
        "kinema render: {} on {}",
        output.display(),
        headless.gpu.describe()
    );
    Ok(ExitCode::SUCCESS)
}

/// The size of images, and of videos but GIFs, unless `--size` says otherwise.
pub const DEFAULT_SIZE: Size = Size {
    width: 1280,
    height: 720,
};

pub fn check_frame(frame: usize, frame_count: usize, file: &Path) -> anyhow::Result<()> {
    if frame >= frame_count.max(1) {
        bail!(
            "{}: frame {frame} does not exist: the motion has {frame_count} frames (0 to {})",
            file.display(),
            frame_count.saturating_sub(1)
        );
    }
    Ok(())
}

/// `--view` and `--ortho`, before framing (which keeps the angles it is given).
pub fn apply_view(camera: &mut crate::camera::OrbitCamera, args: &RenderArgs) {
    if let Some(view) = args.view {
        camera.set_view(view);
    }
    camera.orthographic |= args.ortho;
}

pub fn apply_camera(headless: &mut Headless, camera: Option<CameraArg>) {
    if let Some(camera) = camera {
        headless.camera.yaw = camera.yaw_degrees.to_radians();
        headless.camera.pitch = camera.pitch_degrees.to_radians();
        headless.camera.distance = camera.distance;
    }
}

/// Medians of pose, encode, their sum and GPU time in ms; `None` without samples.
pub fn medians(samples: &[crate::headless::HeadlessTiming]) -> Option<[f64; 4]> {
    if samples.is_empty() {
        return None;
    }
    let median = |pick: &dyn Fn(&crate::headless::HeadlessTiming) -> Duration| {
        let mut values: Vec<f64> = samples
            .iter()
            .map(|s| pick(s).as_secs_f64() * 1e3)
            .collect();
        values.sort_by(f64::total_cmp);
        values[values.len() / 2]
    };
    Some([
        median(&|s| s.pose_and_instances),
        median(&|s| s.encode),
        median(&|s| s.pose_and_instances + s.encode),
        median(&|s| s.gpu),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_ranges_parse_and_reject_overflow() {
        let range: FrameRange = "2..=4".parse().unwrap();
        assert_eq!((range.start, range.end_exclusive), (2, 5));
        let range: FrameRange = "0..3".parse().unwrap();
        assert_eq!((range.start, range.end_exclusive), (0, 3));
        let error = "0..=18446744073709551615"
            .parse::<FrameRange>()
            .unwrap_err();
        assert!(error.contains("too large"), "{error}");
        assert!("5..5".parse::<FrameRange>().is_err());
        assert!("3..1".parse::<FrameRange>().is_err());
    }
}
