//! The 3D views, as a list of panes: the main one and, in compare's two views, a second
//! beside it showing B alone. Each pane has its rectangle (set by `panels::show`), the
//! texture it shows (set by whoever paints it), the one character it shows if it shows one,
//! and from those its camera, its clip_from_world (GPU FK culls against it), its draw data
//! through the one frame path, and where a point lands in it.

use crate::viewer::panels::compare_panel::CompareLayout;

/// What the viewer shows (`Viewer::shown`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shown {
    /// The motions opened, side by side (the sample, files opened together).
    Clips,
    /// A library's grid of tiles.
    LibraryGrid,
    /// One tile of a library (its index in the library's entries), opened on its own.
    LibraryTile(usize),
    /// Compare: B against A, laid out beside it, on it, or in a view of its own.
    Comparison {
        a: usize,
        b: usize,
        layout: CompareLayout,
    },
}

/// One 3D view on screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pane {
    /// Where it is, in points.
    pub rect: egui::Rect,
    /// The texture it shows (`scene_view::SceneView::texture_id`), once painted.
    pub texture: Option<egui::TextureId>,
    /// The one character it shows (compare's two views show one each); `None`: everyone.
    pub only: Option<usize>,
}

impl Pane {
    pub fn new(rect: egui::Rect) -> Pane {
        Pane {
            rect,
            texture: None,
            only: None,
        }
    }
}
