//! FK on the GPU in the window (`Viewer::posing`): which `GpuStage` poses what is shown, when
//! each is made and let go. The library's grid has its own, kept while that library is open,
//! so its tiles go up to the GPU once, as they arrive, and stay there while a clip is opened
//! from it and closed again; anything else shown (a clip, files opened together) has
//! another, made anew for each new stage, and compare's second view a third, posing B alone.

use super::{Viewer, library_view};
use crate::render::Gpu;
use crate::stage::{GpuFrame, GpuStage, PosedFigures};

#[derive(Default)]
pub struct GpuPosing {
    /// (library id, its figures).
    library: Option<(u64, GpuStage)>,
    /// (stage id, its figures): the first view's.
    clip: Option<(u64, GpuStage)>,
    /// (stage id, B's figures) for compare's second view.
    second: Option<(u64, GpuStage)>,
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

/// Lets go of `held` unless it was made for `id`.
fn keep_if(held: &mut Option<(u64, GpuStage)>, id: Option<u64>) {
    if held
        .as_ref()
        .is_some_and(|(made_for, _)| Some(*made_for) != id)
    {
        *held = None;
    }
}

impl GpuPosing {
    /// Lets go of figures made for a library or stage no longer shown, then, with FK on the
    /// GPU, records this frame's pass that poses what is shown and writes its instances
    /// (uploading what is new on the stage first), for each view. A failure says why in the
    /// viewer, which draws on the CPU from then.
    pub fn pose(&mut self, gpu: &Gpu, viewer: &mut Viewer) -> Option<wgpu::CommandBuffer> {
        let slot = slot(viewer);
        keep_if(&mut self.library, viewer.library.as_ref().map(|l| l.id));
        let shown_stage = match slot {
            Slot::Clip(stage) => Some(stage),
            Slot::Library(_) => None,
        };
        keep_if(&mut self.clip, shown_stage);
        let second_view = viewer.two_views().map(|(_, b)| b);
        keep_if(
            &mut self.second,
            shown_stage.filter(|_| second_view.is_some()),
        );
        if !viewer.posing().on_gpu() {
            return None;
        }
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let options = viewer.stage_options();
        let frame = GpuFrame {
            only: viewer.first_view_only(),
            // Culled against the 3D view: a library's tiles out of it cost nothing to draw.
            view: Some(viewer.scene_clip_from_world()),
            ..GpuFrame::at(viewer.clock.time(), &options)
        };
        let (held, id) = match slot {
            Slot::Library(id) => (&mut self.library, id),
            Slot::Clip(id) => (&mut self.clip, id),
        };
        let mut views = vec![(held, id, frame)];
        if let (Some(b), Slot::Clip(id)) = (second_view, slot) {
            let frame = GpuFrame {
                only: Some(b),
                view: viewer.second_clip_from_world(),
                ..frame
            };
            views.push((&mut self.second, id, frame));
        }
        for (held, id, frame) in views {
            if let Err(failure) = update(gpu, viewer, held, id, &frame, &mut encoder) {
                *held = None;
                viewer.gpu_fk_failed(failure);
                return None;
            }
        }
        Some(encoder.finish())
    }

    /// Bytes of motion and rig tables on the GPU: the library's, and the other figures'.
    pub fn uploaded_bytes(&self) -> (u64, u64) {
        let bytes = |held: &Option<(u64, GpuStage)>| {
            held.as_ref()
                .map_or(0, |(_, figures)| figures.uploaded_bytes())
        };
        (
            bytes(&self.library),
            bytes(&self.clip) + bytes(&self.second),
        )
    }

    /// What the last `pose` posed for the first view, when this frame draws it; else the
    /// stage's own figures.
    pub fn posed<'a>(&'a self, viewer: &'a Viewer) -> PosedFigures<'a> {
        let figures = match slot(viewer) {
            Slot::Library(id) => held_for(&self.library, id),
            Slot::Clip(id) => held_for(&self.clip, id),
        };
        posed_by(viewer, figures)
    }

    /// The same for compare's second view.
    pub fn posed_second<'a>(&'a self, viewer: &'a Viewer) -> PosedFigures<'a> {
        let figures = match slot(viewer) {
            Slot::Clip(id) if viewer.two_views().is_some() => held_for(&self.second, id),
            _ => None,
        };
        posed_by(viewer, figures)
    }
}

fn held_for(held: &Option<(u64, GpuStage)>, id: u64) -> Option<&GpuStage> {
    held.as_ref()
        .filter(|(made_for, _)| *made_for == id)
        .map(|(_, figures)| figures)
}

fn posed_by<'a>(viewer: &'a Viewer, figures: Option<&'a GpuStage>) -> PosedFigures<'a> {
    match figures.filter(|_| viewer.posing().on_gpu()) {
        Some(figures) => figures.posed(&viewer.stage, &viewer.stage_options()),
        None => PosedFigures::Cpu,
    }
}

/// Makes `held` for stage or library `id` if it is not there, and records its pass for
/// `frame`; the failure is worded to follow "FK on the GPU".
fn update(
    gpu: &Gpu,
    viewer: &Viewer,
    held: &mut Option<(u64, GpuStage)>,
    id: u64,
    frame: &GpuFrame,
    encoder: &mut wgpu::CommandEncoder,
) -> Result<(), String> {
    if held.is_none() {
        let figures = GpuStage::new(gpu, &viewer.stage).map_err(|e| format!("cannot run: {e}"))?;
        *held = Some((id, figures));
    }
    let (_, figures) = held.as_mut().expect("made above");
    (figures.update(gpu, &viewer.stage, frame, encoder)).map_err(|e| format!("failed: {e}"))
}
