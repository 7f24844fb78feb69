//! What is shown where: the panes' rectangles and textures, each pane's camera and draw
//! data, what the viewer shows (clips, a library, a comparison) and where a point lands on
//! screen.

use crate::camera::OrbitCamera;
use crate::render::DrawData;
use crate::stage::{FrameSettings, FrameTarget, PosedFigures, draw_data};
use crate::viewer::Viewer;
use crate::viewer::panels::compare_panel::CompareLayout;
use crate::viewer::views::panes::{Pane, Shown};
use glam::{Vec2, Vec3};

impl Viewer {
    /// The 3D views, the main one first; never empty.
    pub fn panes(&self) -> &[Pane] {
        &self.views.panes
    }

    /// The main 3D view's rectangle, in points.
    pub fn viewport(&self) -> egui::Rect {
        self.views.panes[0].rect
    }

    /// Lays the views out as `panels::show` found room for them: (rectangle, the one
    /// character shown) each, the main one first. The textures painted stay with their panes.
    pub fn lay_out_panes(&mut self, panes: &[(egui::Rect, Option<usize>)]) {
        self.views.panes.truncate(panes.len().max(1));
        for (index, &(rect, only)) in panes.iter().enumerate() {
            match self.views.panes.get_mut(index) {
                Some(pane) => (pane.rect, pane.only) = (rect, only),
                None => self.views.panes.push(Pane {
                    only,
                    ..Pane::new(rect)
                }),
            }
        }
    }

    /// The texture each view shows, in the panes' order (the window's or a test's painters).
    pub fn set_pane_textures(
        &mut self,
        textures: impl IntoIterator<Item = Option<egui::TextureId>>,
    ) {
        for (pane, texture) in self.views.panes.iter_mut().zip(textures) {
            pane.texture = texture;
        }
    }

    /// Pane `pane`'s size in pixels.
    pub fn pane_pixels(&self, pane: usize, pixels_per_point: f32) -> (u32, u32) {
        let rect = self
            .views
            .panes
            .get(pane)
            .map_or(self.viewport(), |pane| pane.rect);
        (
            (rect.width() * pixels_per_point).round().max(1.0) as u32,
            (rect.height() * pixels_per_point).round().max(1.0) as u32,
        )
    }

    /// Pane `pane`'s camera: the main one's, moved by where its character stands from the
    /// main pane's, so that B is seen in its view exactly as A is in the first (orbit, pan
    /// and zoom move both).
    pub fn pane_camera(&self, pane: usize) -> OrbitCamera {
        let placement = |only: Option<usize>| {
            only.and_then(|index| self.documents.stage.characters.get(index))
                .map(|character| character.placement)
        };
        let first = self.views.panes[0].only;
        match (
            placement(first),
            placement(self.views.panes.get(pane).and_then(|p| p.only)),
        ) {
            (Some(from), Some(to)) if pane > 0 => OrbitCamera {
                target: self.views.camera.target + to - from,
                ..self.views.camera
            },
            _ => self.views.camera,
        }
    }

    /// Pane `pane`'s clip_from_world, as its draw data draws it.
    pub fn pane_clip_from_world(&self, pane: usize) -> glam::Mat4 {
        let (width, height) = self.pane_pixels(pane, 1.0);
        crate::stage::clip_from_world(
            &self.documents.stage,
            &self.pane_camera(pane),
            &FrameTarget::whole(width, height),
            self.views.copies,
        )
    }

    /// This frame's draw data for pane `pane` (through the one frame path, as headless)
    /// with `figures` (those GPU FK posed for it, or the stage's), and its size in pixels.
    pub fn pane_draw_data<'a>(
        &'a self,
        pane: usize,
        figures: PosedFigures<'a>,
        pixels_per_point: f32,
    ) -> (DrawData<'a>, (u32, u32)) {
        self.pane_draw_data_sized(pane, figures, self.pane_pixels(pane, pixels_per_point))
    }

    /// The same at `size` pixels (a screenshot, an export).
    pub fn pane_draw_data_sized<'a>(
        &'a self,
        pane: usize,
        figures: PosedFigures<'a>,
        size: (u32, u32),
    ) -> (DrawData<'a>, (u32, u32)) {
        let settings = FrameSettings {
            copies: self.views.copies,
            look: self.look(),
            show_grid: self.toggles.grid,
            only: self.views.panes.get(pane).and_then(|pane| pane.only),
        };
        let draw = draw_data(
            &self.documents.stage,
            &self.views.figures,
            figures,
            &self.pane_camera(pane),
            FrameTarget::whole(size.0, size.1),
            &settings,
        );
        (draw, size)
    }

    /// What the viewer shows, read from its state in this one place.
    pub fn shown(&self) -> Shown {
        let compare = &self.panels.compare;
        match &self.documents.library {
            Some(library) => match library.focus {
                Some(tile) => Shown::LibraryTile(tile),
                None => Shown::LibraryGrid,
            },
            None if compare.enabled && self.documents.stage.characters.len() > 1 => {
                Shown::Comparison {
                    a: compare.reference,
                    b: compare.other,
                    layout: compare.layout,
                }
            }
            None => Shown::Clips,
        }
    }

    /// Compare's two views, when shown: (A, B), each alone in its own view, one timeline.
    pub fn two_views(&self) -> Option<(usize, usize)> {
        match self.shown() {
            Shown::Comparison {
                a,
                b,
                layout: CompareLayout::TwoViews,
            } => Some((a, b)),
            _ => None,
        }
    }

    /// Where a display-space point lands in the main view, in points.
    pub fn project(&self, point: Vec3) -> Option<egui::Pos2> {
        self.project_in(0, point)
    }

    fn project_in(&self, pane: usize, point: Vec3) -> Option<egui::Pos2> {
        let rect = self.views.panes.get(pane)?.rect;
        let camera = self.pane_camera(pane);
        let radius = self
            .documents
            .stage
            .scene_radius(self.views.copies, &camera);
        let pixel = camera.project(point, Vec2::new(rect.width(), rect.height()), radius)?;
        Some(rect.min + egui::vec2(pixel.x, pixel.y))
    }

    /// Where a display-space point of `character` lands on screen: in the first view that
    /// shows it (compare's two views each show one character; a character in neither is
    /// nowhere).
    pub fn project_for(&self, character: usize, point: Vec3) -> Option<egui::Pos2> {
        let pane = (self.views.panes.iter())
            .position(|pane| pane.only.is_none_or(|only| only == character))?;
        self.project_in(pane, point)
    }
}
