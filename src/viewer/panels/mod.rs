//! What the panels keep between frames: the curves and their computed series, the glitch
//! finder's findings, compare's results, the Export window's settings and the export
//! running, the help and the banners, and what the UI asks of the window. `ui` draws them.

pub mod compare_panel;
pub mod curve_data;
pub mod curves_panel;
pub mod export_settings;
pub mod glitch_panel;

use std::path::PathBuf;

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
    pub curves: curves_panel::CurvesPanel,
    /// The glitch finder: its thresholds and each file's findings.
    pub glitches: glitch_panel::GlitchPanel,
    /// Compare: B against a reference A, with two or more files open.
    pub compare: compare_panel::ComparePanel,
    /// The Export window: shown, its settings, and the export running in the background.
    pub export_open: bool,
    pub export_settings: export_settings::ExportSettings,
    pub export: Option<export_settings::RunningExport>,
    pub help_open: bool,
    /// The last load error, shown until dismissed; the motion shown stays.
    pub error: Option<String>,
    /// A message about the file dialog (none available, say).
    pub notice: Option<String>,
    /// What the UI asked of the window this frame (`Viewer::request`, `take_requests`).
    pub requests: Vec<Request>,
}
