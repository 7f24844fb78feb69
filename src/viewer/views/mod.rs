//! The 3D views: their panes, the camera they share, how it is framed and followed, and what
//! this frame draws in them (built by `Viewer::update`, posed on the CPU or the GPU); the
//! scene widget that shows them and reads the pointer over them.

pub mod panes;
pub mod scene_view;
pub mod scene_widget;

use std::time::Duration;

use crate::camera::OrbitCamera;
use crate::stage::Figures;

/// How the camera is fitted to what is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Framing {
    /// The figure as it stands now (`Stage::default_framing`), followed if it travels.
    Figure,
    /// All of the clip, held there (the follow paused).
    WholeClip,
}

/// Time spent per frame, for the stats overlay.
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameStats {
    /// CPU time of the last frame, excluding the wait for vsync.
    pub cpu: Duration,
    pub fps: f32,
}

pub struct Views {
    /// The 3D views (`panes::Pane`), the main one first; laid out by `panels::show`.
    pub panes: Vec<panes::Pane>,
    pub camera: OrbitCamera,
    /// How the camera is to be fitted before the next frame, when it is (F, Shift+F, a file
    /// opened, the library's grid shown).
    pub framing: Option<Framing>,
    /// Set by panning the view: the camera stops following until it is framed again.
    pub follow_paused: bool,
    /// What this frame shows of the stage (`Viewer::update` builds it; the views draw it).
    pub figures: Figures,
    /// How many copies of each figure are drawn (`--copies`, a stress test).
    pub copies: usize,
    pub stats: FrameStats,
    /// Why FK on the GPU could not run on this window's GPU ("cannot run: …", "failed: …"),
    /// once it was tried; FK then stays on the CPU until the View menu turns it on again.
    pub gpu_fk_error: Option<String>,
}

impl Views {
    pub fn new(copies: usize) -> Views {
        Views {
            panes: vec![panes::Pane::new(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(800.0, 600.0),
            ))],
            camera: OrbitCamera::default(),
            framing: Some(Framing::Figure),
            follow_paused: false,
            figures: Figures::default(),
            copies: copies.max(1),
            stats: FrameStats::default(),
            gpu_fk_error: None,
        }
    }
}
