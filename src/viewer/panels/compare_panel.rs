//! Compare's state (`ui::compare_section` draws it, `Viewer::update_comparison` applies
//! it): which two files, the layout, the offset, and the comparison last computed.

use super::curve_data::Curve;
use crate::analysis::compare::{Align, Comparison};
use crate::pose::TranslationMode;

/// How many of the worst joints are listed.
pub(in crate::viewer) const WORST: usize = 5;

/// How far Auto-align looks for the best offset, at most (seconds each way).
pub(in crate::viewer) const ALIGN_SEARCH_SECONDS: f64 = 2.0;

/// What is compared; when it changes, the comparison is computed again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(in crate::viewer) struct Key {
    pub(in crate::viewer) reference: usize,
    pub(in crate::viewer) other: usize,
    pub(in crate::viewer) align: Align,
    pub(in crate::viewer) offset: f64,
    pub(in crate::viewer) translation: TranslationMode,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompareLayout {
    /// Side by side in one view, as files opened together stand.
    Beside,
    /// B on A, both in their own data's coordinates.
    Overlay,
    /// A and B each alone in a view of its own, side by side, seen from the same angle.
    TwoViews,
}

#[derive(Debug)]
pub struct ComparePanel {
    pub enabled: bool,
    /// A: the reference; B: the one compared with it.
    pub reference: usize,
    pub other: usize,
    pub align: Align,
    /// B's time = A's time − offset (seconds).
    pub offset: f64,
    /// Where B is drawn: beside A, on A, or in a view of its own.
    pub layout: CompareLayout,
    /// B's joints coloured by their mean error.
    pub heat: bool,
    pub(in crate::viewer) computed: Option<(Key, Result<Comparison, String>)>,
    /// The MPJPE over A's frames (gaps outside the overlap), for the plot.
    pub(in crate::viewer) curve: Option<Curve>,
    /// B's joint colours by error, made with the comparison.
    pub(in crate::viewer) heat_colors: Option<Vec<[u8; 4]>>,
    /// What `update` last applied to the stage (the comparison, layout and heat shown).
    pub(in crate::viewer) applied: Option<(Key, CompareLayout, bool)>,
    pub(in crate::viewer) columns: Vec<Option<(f32, f32)>>,
    /// The error plot's rectangle last frame, in points (for tests and tools).
    pub plot_rect: Option<egui::Rect>,
}

impl Default for ComparePanel {
    fn default() -> ComparePanel {
        ComparePanel {
            enabled: false,
            reference: 0,
            other: 1,
            align: Align::None,
            offset: 0.0,
            layout: CompareLayout::Beside,
            heat: true,
            computed: None,
            curve: None,
            heat_colors: None,
            applied: None,
            columns: Vec::new(),
            plot_rect: None,
        }
    }
}

impl ComparePanel {
    /// Applies the layout and heat to the stage again next frame (the stage laid itself out
    /// anew, as "match sizes" does).
    pub fn reapply(&mut self) {
        self.applied = None;
    }

    /// The comparison shown, if any (an `Err` says why there is none).
    pub fn result(&self) -> Option<&Result<Comparison, String>> {
        self.computed.as_ref().map(|(_, result)| result)
    }

    /// Forgets the comparison (other files were opened).
    pub fn invalidate(&mut self) {
        self.computed = None;
        self.curve = None;
        self.heat_colors = None;
        self.applied = None;
    }
}
