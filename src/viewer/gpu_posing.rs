//! FK on the GPU in the window (`Viewer::fk_draws_on_gpu`): which `GpuStage` poses what is
//! shown, when each is made and let go. The library's grid has its own, kept while that
//! library is open, so its tiles go up to the GPU once, as they arrive, and stay there while
//! a clip is opened from it and closed again; anything else shown (a clip, files opened
//! together) has another, made anew for each new stage.

use super::{Viewer, library_view};
use crate::render::{BodyDraw, Gpu, GpuInstances};
use crate::stage::GpuStage;

#[derive(Default)]
pub struct GpuPosing {
    /// (library id, its figures).
    library: Option<(u64, GpuStage)>,
    /// (stage id, its figures).
    clip: Option<(u64, GpuStage)>,
}

/// Which of the two poses what `viewer` shows, and the id it must have been made for.
enum Slot {
    Library(u64),
    Clip(u64),
}

fn slot(viewer: &Viewer) -> Slot {
    match &viewer.library {
        Some(library) if library_view::grid_shown(viewer) => Slot::Library(library.id),
        _ => Slot::Clip(viewer.stage.id()),
    }
}

impl GpuPosing {
    /// Lets go of figures made for a library or stage no longer shown, then, with FK on the
    /// GPU, records this frame's pass that poses what is shown and writes its instances
    /// (uploading what is new on the stage first). A failure says why in the viewer, which
    /// draws on the CPU from then.
    pub fn pose(&mut self, gpu: &Gpu, viewer: &mut Viewer) -> Option<wgpu::CommandBuffer> {
        let open_library = viewer.library.as_ref().map(|library| library.id);
        if self
            .library
            .as_ref()
            .is_some_and(|(id, _)| Some(*id) != open_library)
        {
            self.library = None;
        }
        let slot = slot(viewer);
        let shown_stage = match slot {
            Slot::Clip(stage) => Some(stage),
            Slot::Library(_) => None,
        };
        if self
            .clip
            .as_ref()
            .is_some_and(|(id, _)| Some(*id) != shown_stage)
        {
            self.clip = None;
        }
        if !viewer.fk_draws_on_gpu() {
            return None;
        }
        let (held, id) = match slot {
            Slot::Library(id) => (&mut self.library, id),
            Slot::Clip(id) => (&mut self.clip, id),
        };
        if held.is_none() {
            match GpuStage::new(gpu, &viewer.stage) {
                Ok(figures) => *held = Some((id, figures)),
                Err(error) => {
                    viewer.gpu_fk_failed(format!("cannot run: {error}"));
                    return None;
                }
            }
        }
        let (_, figures) = held.as_mut()?;
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let options = viewer.stage_options();
        // Culled against the 3D view: a library's tiles out of it cost nothing to draw.
        let view = viewer.scene_clip_from_world();
        if let Err(error) = figures.update(
            gpu,
            &viewer.stage,
            viewer.clock.time(),
            &options,
            Some(view),
            &mut encoder,
        ) {
            *held = None;
            viewer.gpu_fk_failed(format!("failed: {error}"));
            return None;
        }
        Some(encoder.finish())
    }

    /// Bytes of motion and rig tables on the GPU: the library's, and the other figures'.
    pub fn uploaded_bytes(&self) -> (u64, u64) {
        let bytes = |held: &Option<(u64, GpuStage)>| {
            held.as_ref()
                .map_or(0, |(_, figures)| figures.uploaded_bytes())
        };
        (bytes(&self.library), bytes(&self.clip))
    }

    /// The instances the last `pose` wrote for what `viewer` shows, when this frame draws them.
    pub fn instances<'a>(&'a self, viewer: &Viewer) -> Option<GpuInstances<'a>> {
        let figures = self.shown(viewer)?;
        Some(figures.instances(&viewer.stage, &viewer.stage_options()))
    }

    /// The bodies the last `pose` posed for what `viewer` shows, when this frame draws them.
    pub fn bodies<'a>(&'a self, viewer: &'a Viewer) -> Vec<BodyDraw<'a>> {
        match self.shown(viewer) {
            Some(figures) => figures.bodies(&viewer.stage, &viewer.stage_options()),
            None => Vec::new(),
        }
    }

    fn shown(&self, viewer: &Viewer) -> Option<&GpuStage> {
        if !viewer.fk_draws_on_gpu() {
            return None;
        }
        let figures = match slot(viewer) {
            Slot::Library(id) => self.library.as_ref().filter(|(held, _)| *held == id),
            Slot::Clip(id) => self.clip.as_ref().filter(|(held, _)| *held == id),
        };
        figures.map(|(_, figures)| figures)
    }
}
