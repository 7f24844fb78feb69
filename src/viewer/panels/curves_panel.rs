//! What the curves panel shows (`ui::curves` draws it), and what it keeps between frames:
//! the selected joint's series, computed once per joint, and its pixel columns.

use super::curve_data::{CurveGroup, CurveSet};

/// What the panel shows, and what it keeps between frames.
#[derive(Debug)]
pub struct CurvesPanel {
    /// Shown when a joint is selected (G toggles).
    pub open: bool,
    pub show_channels: bool,
    pub show_world: bool,
    pub show_speed: bool,
    /// The time span shown, in seconds; `None`: the whole clip.
    pub span: Option<(f64, f64)>,
    /// The curves of the selected joint, computed when the selection changes.
    pub(in crate::viewer) set: Option<CurveSet>,
    /// The same joint's curves before the last fix of its file, while its ghost shows, and
    /// for each curve whether the fix changed it (found once, when they are computed).
    pub(in crate::viewer) before: Option<CurveSet>,
    pub(in crate::viewer) changed: Vec<bool>,
    /// Where a range selection started (seconds).
    pub(in crate::viewer) selecting_from: Option<f64>,
    /// Per shown curve, this frame's pixel columns (kept to reuse their memory), and its
    /// "before fix" curve's.
    pub(in crate::viewer) columns: Vec<Vec<Option<(f32, f32)>>>,
    pub(in crate::viewer) before_columns: Vec<Vec<Option<(f32, f32)>>>,
    /// Each plot's rectangle last frame, in points, top to bottom (for tests and tools).
    pub plot_rects: Vec<egui::Rect>,
}

impl Default for CurvesPanel {
    fn default() -> CurvesPanel {
        CurvesPanel {
            open: true,
            show_channels: true,
            show_world: true,
            show_speed: false,
            span: None,
            set: None,
            before: None,
            changed: Vec::new(),
            selecting_from: None,
            columns: Vec::new(),
            before_columns: Vec::new(),
            plot_rects: Vec::new(),
        }
    }
}

impl CurvesPanel {
    /// Drops the computed curves (the files or the position-channel rule changed).
    pub fn invalidate(&mut self) {
        self.set = None;
        self.before = None;
        self.span = None;
    }

    /// The curves before the last fix, when one of the shown joint's file is in view.
    pub fn before(&self) -> Option<&CurveSet> {
        self.before.as_ref()
    }

    /// The curves shown, if computed.
    pub fn set(&self) -> Option<&CurveSet> {
        self.set.as_ref()
    }

    pub(in crate::viewer) fn group_shown(&self, group: CurveGroup) -> bool {
        match group {
            CurveGroup::Rotation | CurveGroup::Position => self.show_channels,
            CurveGroup::World => self.show_world,
            CurveGroup::Speed => self.show_speed,
        }
    }
}
