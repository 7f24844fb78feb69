//! The panels around the 3D view: the egui layout (`layout::show`) and what each panel keeps
//! between frames (the curves, the glitch finder, compare, the Export window, the help, the
//! banners), and what they ask of the window.

pub mod column_curve;
pub mod compare_panel;
pub mod curve_data;
pub mod curves;
pub mod export_dialog;
pub mod glitches;
mod layout;
pub mod overlays_menu;
mod toolbar;

use std::path::PathBuf;

pub use layout::show;

/// What the UI asks of the window, which only the window can do: panels and keys `request`
/// them, and the window carries them out after the frame (`take_requests`).
#[derive(Clone, Debug, PartialEq)]
pub enum Request {
    /// A file dialog to open motions (Ctrl+O, Open…).
    OpenDialog,
    /// Open these files (the Recent menu).
    Open(Vec<PathBuf>),
    /// The 3D view to a PNG beside the file (F12, Screenshot), by `screenshot::take`.
    Screenshot,
    /// A file dialog to choose the rigged character (Look ▸ Character…, Change…).
    PickCharacter,
}

#[derive(Default)]
pub struct Panels {
    /// The curves panel under the 3D view: what it shows and its computed series.
    pub curves: curves::CurvesPanel,
    /// The glitch finder: its thresholds and each file's findings.
    pub glitches: glitches::GlitchPanel,
    /// Compare: B against a reference A, with two or more files open.
    pub compare: compare_panel::ComparePanel,
    /// The Export window: shown, its settings, and the export running in the background.
    pub export_open: bool,
    pub export_settings: export_dialog::ExportSettings,
    pub export: Option<export_dialog::RunningExport>,
    pub help_open: bool,
    /// The last load error, shown until dismissed; the motion shown stays.
    pub error: Option<String>,
    /// A message about the file dialog (none available, say).
    pub notice: Option<String>,
    /// What the UI asked of the window this frame (`Viewer::request`, `take_requests`).
    pub requests: Vec<Request>,
}
