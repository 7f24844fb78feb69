//! Screenshot (F12, the toolbar button): the 3D view as it is now, rendered offscreen through
//! the one frame path at the view's size, to a PNG beside the first file shown.

use std::path::PathBuf;

use anyhow::Context as _;

use crate::render::offscreen::Offscreen;
use crate::render::{Gpu, SceneRenderer};
use crate::stage::PosedFigures;
use crate::viewer::Viewer;

/// Where the next screenshot goes: `<file stem>_frame<N>.png` beside the first file shown
/// (in the working directory for the embedded sample), with `-2`, `-3`, … when taken.
pub fn path_for(viewer: &Viewer) -> PathBuf {
    let (dir, stem) = viewer.output_place();
    let base = format!("{stem}_frame{:05}", viewer.playback.clock.frame());
    let mut candidate = dir.join(format!("{base}.png"));
    let mut n = 2;
    while candidate.exists() {
        candidate = dir.join(format!("{base}-{n}.png"));
        n += 1;
    }
    candidate
}

/// Renders the view at `size` pixels on `gpu` with `renderer` (made for the offscreen
/// format) and writes it to `path_for(viewer)`; returns that path. `figures`: those of the
/// frame just shown (FK on the GPU's, or the stage's).
pub fn take<'a>(
    gpu: &Gpu,
    renderer: &SceneRenderer,
    viewer: &'a Viewer,
    figures: PosedFigures<'a>,
    size: (u32, u32),
) -> anyhow::Result<PathBuf> {
    let mut offscreen = Offscreen::new(gpu, renderer, size.0, size.1);
    let (draw, _) = viewer.pane_draw_data_sized(0, figures, size);
    offscreen
        .draw(gpu, renderer, &draw)
        .context("the screenshot could not be drawn")?;
    let image = offscreen
        .read(gpu)
        .context("the screenshot could not be read back")?;
    let path = path_for(viewer);
    image
        .save_png(&path)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}
