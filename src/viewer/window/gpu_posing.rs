//! FK on the GPU in the window (`Viewer::posing`): which `GpuStage` poses what is shown, when
//! each is made and let go. The library's grid has its own, kept while that library is open,
//! so its tiles go up to the GPU once, as they arrive, and stay there while a clip is opened
//! from it and closed again; anything else shown (a clip, files opened together) has one per
//! 3D view (`Viewer::panes`), made anew for each new stage: compare's second view poses B
//! alone.

use crate::render::Gpu;
use crate::stage::{GpuFrame, GpuStage, PosedFigures};
use crate::viewer::{Shown, Viewer};

#[derive(Default)]
pub struct GpuPosing {
    /// (library id, its figures): the main view's while the grid is shown.
    library: Option<(u64, GpuStage)>,
    /// Per 3D view (`Viewer::panes`): (stage id, its figures).
    panes: Vec<Option<(u64, GpuStage)>>,
}

/// Which poses what pane `pane` of `viewer` shows, and the id it must have been made for.
enum Slot {
    Library(u64),
    Clip(u64),
}

fn slot(viewer: &Viewer, pane: usize) -> Slot {
    match &viewer.documents.library {
        Some(library) if pane == 0 && viewer.shown() == Shown::LibraryGrid => {
            Slot::Library(library.id)
        }
        _ => Slot::Clip(viewer.documents.stage.id()),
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
    /// Lets go of figures made for a library, stage or view no longer shown, then, with FK on
    /// the GPU, records this frame's pass that poses what each view shows and writes its
    /// instances (uploading what is new on the stage first). A failure says why in the
    /// viewer, which draws on the CPU from then.
    pub fn pose(&mut self, gpu: &Gpu, viewer: &mut Viewer) -> Option<wgpu::CommandBuffer> {
        keep_if(
            &mut self.library,
            viewer.documents.library.as_ref().map(|l| l.id),
        );
        let panes = viewer.panes().len();
        self.panes.resize_with(panes, || None);
        for (pane, held) in self.panes.iter_mut().enumerate() {
            let shown_stage = match slot(viewer, pane) {
                Slot::Clip(stage) => Some(stage),
                Slot::Library(_) => None,
            };
            keep_if(held, shown_stage);
        }
        if !viewer.posing().on_gpu() {
            return None;
        }
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let options = viewer.stage_options();
        for pane in 0..panes {
            let frame = GpuFrame {
                only: viewer.panes()[pane].only,
                // Culled against the view: a library's tiles out of it cost nothing to draw.
                view: Some(viewer.pane_clip_from_world(pane)),
                ..GpuFrame::at(viewer.playback.clock.time(), &options)
            };
            let (held, id) = match slot(viewer, pane) {
                Slot::Library(id) => (&mut self.library, id),
                Slot::Clip(id) => (&mut self.panes[pane], id),
            };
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
        (bytes(&self.library), self.panes.iter().map(bytes).sum())
    }

    /// What the last `pose` posed for pane `pane`, when this frame draws it; else the
    /// stage's own figures.
    pub fn posed<'a>(&'a self, viewer: &'a Viewer, pane: usize) -> PosedFigures<'a> {
        let figures = match slot(viewer, pane) {
            Slot::Library(id) => held_for(&self.library, id),
            Slot::Clip(id) => self.panes.get(pane).and_then(|held| held_for(held, id)),
        };
        match figures.filter(|_| viewer.posing().on_gpu()) {
            Some(figures) => figures.posed(&viewer.documents.stage, &viewer.stage_options()),
            None => PosedFigures::Cpu,
        }
    }
}

fn held_for(held: &Option<(u64, GpuStage)>, id: u64) -> Option<&GpuStage> {
    held.as_ref()
        .filter(|(made_for, _)| *made_for == id)
        .map(|(_, figures)| figures)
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
        let figures =
            GpuStage::new(gpu, &viewer.documents.stage).map_err(|e| format!("cannot run: {e}"))?;
        *held = Some((id, figures));
    }
    let (_, figures) = held.as_mut().expect("made above");
    (figures.update(gpu, &viewer.documents.stage, frame, encoder))
        .map_err(|e| format!("failed: {e}"))
}
