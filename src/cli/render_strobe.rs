//! `kinema render --strobe`: several moments in one image. The look flags it draws with
//! (shadows, bones, theme, background, the label) are `render_args::LookArgs`.

use std::path::Path;
use std::process::ExitCode;

use glam::Vec3;

use super::render_args::{RenderArgs, apply_camera};
use crate::headless::Headless;
use crate::stage::Strobe;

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
    super::render_args::write_image(&image, output, &headless)
}
