//! The 3D view's widget, as egui's `custom3d_wgpu` example has it: it claims its rectangle,
//! shows each pane's texture there, and turns the pointer into what the user asked: of the
//! camera (orbit, pan, zoom towards a point), of the library (scroll its rows) and of the
//! figures (a click, to pick). It changes nothing itself; the viewer applies its response.

use egui::{PointerButton, Pos2, Rect, Sense};

use super::panes::Pane;
use super::scene_view;
use crate::stage::Theme;

/// How far a drag turns or moves the camera: radians per point orbiting; panning moves the
/// target by the drag over the view's height, in units of the camera's distance.
const ORBIT_PER_POINT: f32 = 0.01;
/// How much one point of wheel zooms: `exp(-ZOOM_PER_POINT * scroll)`.
const ZOOM_PER_POINT: f32 = 0.002;

pub struct SceneWidget<'a> {
    panes: &'a [Pane],
    theme: Theme,
    wheel_scrolls: bool,
}

/// What the user did in the 3D view this frame.
pub struct SceneResponse {
    /// The whole view's, for hovers and tooltips.
    pub response: egui::Response,
    /// Left drag: yaw and pitch to turn the camera by, in radians.
    pub orbit: Option<(f32, f32)>,
    /// Right or middle drag, or Shift + left drag: right and up, as fractions of the view's
    /// height.
    pub pan: Option<(f32, f32)>,
    /// The wheel or a pinch.
    pub zoom: Option<Zoom>,
    /// The wheel, in points, where the view scrolls instead of zooming (`wheel_scrolls`).
    pub scroll: f32,
    /// Where a click landed.
    pub clicked_at: Option<Pos2>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Zoom {
    /// The camera's distance is multiplied by it (below 1: closer).
    pub factor: f32,
    /// The pointer, over the main pane, to zoom towards; `None`: towards the target (the
    /// pointer is over another pane, which another camera would have to project).
    pub toward: Option<Pos2>,
}

impl<'a> SceneWidget<'a> {
    /// `panes`: laid out already, the main one first (`Viewer::lay_out_panes`).
    pub fn new(panes: &'a [Pane], theme: Theme) -> SceneWidget<'a> {
        SceneWidget {
            panes,
            theme,
            wheel_scrolls: false,
        }
    }

    /// The wheel scrolls (a browser's rows); Ctrl + wheel or a pinch still zooms.
    pub fn wheel_scrolls(mut self, scrolls: bool) -> SceneWidget<'a> {
        self.wheel_scrolls = scrolls;
        self
    }

    pub fn show(self, ui: &mut egui::Ui, rect: Rect) -> SceneResponse {
        let response = ui.allocate_rect(rect, Sense::click_and_drag());
        for pane in self.panes {
            scene_view::show(ui, pane.rect, pane.texture, self.theme);
        }
        let delta = response.drag_delta();
        let shift = ui.input(|i| i.modifiers.shift);
        let height = rect.height().max(1.0);
        let orbiting = response.dragged_by(PointerButton::Primary) && !shift;
        let panning = response.dragged_by(PointerButton::Secondary)
            || response.dragged_by(PointerButton::Middle)
            || (response.dragged_by(PointerButton::Primary) && shift);
        let orbit = orbiting.then(|| (-delta.x * ORBIT_PER_POINT, delta.y * ORBIT_PER_POINT));
        let pan = (panning && !orbiting).then(|| (-delta.x / height, delta.y / height));

        let (mut zoom, mut scroll) = (None, 0.0);
        if response.hovered() {
            let (mut wheel, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            if self.wheel_scrolls && wheel != 0.0 {
                scroll = -wheel;
                wheel = 0.0;
            }
            let factor = pinch.recip() * (-wheel * ZOOM_PER_POINT).exp();
            if (factor - 1.0).abs() > 1e-4 {
                let toward = response
                    .hover_pos()
                    .filter(|p| !self.panes[1..].iter().any(|pane| pane.rect.contains(*p)));
                zoom = Some(Zoom { factor, toward });
            }
        }
        let clicked_at = response
            .clicked()
            .then(|| response.interact_pointer_pos())
            .flatten();
        SceneResponse {
            response,
            orbit,
            pan,
            zoom,
            scroll,
            clicked_at,
        }
    }
}
