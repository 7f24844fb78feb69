//! How `kinema render` draws figures: the look flags (shadows, bones, theme, background), the
//! strobe (several moments in one image) and the label. One flattened block of `RenderArgs`,
//! so the rest of the command stays as it was.

use std::path::Path;
use std::process::ExitCode;

use glam::Vec3;

use super::render::{RenderArgs, apply_camera};
use crate::headless::Headless;
use crate::render::text::Label;
use crate::stage::{BoneStyle, Look, Strobe, Theme};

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

/// `--strobe N`: N moments over the range in one image at `output`. `run` has checked the
/// range and built `headless` with the look.
pub fn render_strobe(
    mut headless: Headless,
    args: &RenderArgs,
    count: u32,
    output: &Path,
) -> anyhow::Result<ExitCode> {
    let character = &headless.stage.characters[0];
    let frame_time = character.evaluator.frame_time();
    let (first, last) = match args.frames {
        Some(range) => (range.start, range.end_exclusive - 1),
        None => (0, character.evaluator.frame_count().saturating_sub(1)),
    };
    let name = character.name().to_owned();
    // Sideways is across the view, along the floor: the camera's angles first.
    apply_camera(&mut headless, args.camera);
    let yaw = headless.camera.yaw;
    let across = Vec3::new(yaw.cos(), 0.0, -yaw.sin());
    let step = across * args.look.strobe_spacing * headless.stage.figure_height();
    let (start, end) = (first as f64 * frame_time, last as f64 * frame_time);
    let strobe = Strobe::spread(start, end, count as usize, step);
    headless.fit_strobe(&strobe);
    apply_camera(&mut headless, args.camera);
    headless.label = args.look.label(
        &name,
        &format!("{count} poses, {start:.2}–{end:.2} s (frames {first}–{last})"),
    );
    let image = headless.render_strobe(&strobe)?;
    super::render::write_image(&image, output, &headless)
}
