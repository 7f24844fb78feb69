//! The 3D views: the main one and, in compare's two views, a second beside it showing B
//! alone. What each shows, its camera, its clip_from_world (GPU FK culls against it), its draw
//! data through the one frame path, and where a point lands in it.

use glam::{Vec2, Vec3};

use super::Viewer;
use crate::camera::OrbitCamera;
use crate::render::DrawData;
use crate::stage::{FrameSettings, FrameTarget, PosedFigures, draw_data};

impl Viewer {
    /// The 3D view's size in pixels.
    pub fn view_pixels(&self, pixels_per_point: f32) -> (u32, u32) {
        (
            (self.viewport.width() * pixels_per_point).round().max(1.0) as u32,
            (self.viewport.height() * pixels_per_point).round().max(1.0) as u32,
        )
    }

    /// This frame's draw data for the 3D view (through the one frame path, as headless) with
    /// `figures` (those GPU FK posed, or the stage's), and the view's size in pixels.
    pub fn scene_draw_data<'a>(
        &'a self,
        figures: PosedFigures<'a>,
        pixels_per_point: f32,
    ) -> (DrawData<'a>, (u32, u32)) {
        self.scene_draw_data_sized(figures, self.view_pixels(pixels_per_point))
    }

    /// The same for a view of `size` pixels (a screenshot, an export). With compare's two
    /// views, the first shows A alone.
    pub fn scene_draw_data_sized<'a>(
        &'a self,
        figures: PosedFigures<'a>,
        size: (u32, u32),
    ) -> (DrawData<'a>, (u32, u32)) {
        let settings = FrameSettings {
            copies: self.copies,
            show_grid: self.view.grid,
            only: self.first_view_only(),
        };
        let draw = draw_data(
            &self.stage,
            figures,
            &self.camera,
            FrameTarget::whole(size.0, size.1),
            &settings,
        );
        (draw, size)
    }

    /// The 3D view's clip_from_world, as `scene_draw_data` draws it.
    pub fn scene_clip_from_world(&self) -> glam::Mat4 {
        let size = (
            self.viewport.width().round().max(1.0) as u32,
            self.viewport.height().round().max(1.0) as u32,
        );
        crate::stage::clip_from_world(
            &self.stage,
            &self.camera,
            &FrameTarget::whole(size.0, size.1),
            self.copies,
        )
    }

    /// The one character the first view shows: A, in compare's two views; else everyone.
    pub fn first_view_only(&self) -> Option<usize> {
        self.two_views().map(|(a, _)| a)
    }

    /// The second view's clip_from_world, as `second_scene_draw_data` draws it.
    pub fn second_clip_from_world(&self) -> Option<glam::Mat4> {
        let (rect, camera) = (self.second_viewport?, self.second_camera()?);
        let size = (
            rect.width().round().max(1.0),
            rect.height().round().max(1.0),
        );
        Some(crate::stage::clip_from_world(
            &self.stage,
            &camera,
            &FrameTarget::whole(size.0 as u32, size.1 as u32),
            self.copies,
        ))
    }

    /// Compare's two views, when chosen: (A, B), each alone in its own view, one timeline.
    pub fn two_views(&self) -> Option<(usize, usize)> {
        let compare = &self.compare;
        (compare.enabled
            && compare.layout == super::compare_panel::CompareLayout::TwoViews
            && self.stage.characters.len() > 1)
            .then_some((compare.reference, compare.other))
    }

    /// The second view's camera: the first's, moved by where B stands from A, so B is seen
    /// exactly as A is (orbit, pan and zoom move both).
    pub fn second_camera(&self) -> Option<OrbitCamera> {
        let (a, b) = self.two_views()?;
        let placement = |i: usize| self.stage.characters.get(i).map(|c| c.placement);
        Some(OrbitCamera {
            target: self.camera.target + placement(b)? - placement(a)?,
            ..self.camera
        })
    }

    /// The second view's draw data with `figures` (B's), and its size in pixels, when there
    /// is one.
    pub fn second_scene_draw_data<'a>(
        &'a self,
        figures: PosedFigures<'a>,
        pixels_per_point: f32,
    ) -> Option<(DrawData<'a>, (u32, u32))> {
        let ((_, b), rect, camera) = (
            self.two_views()?,
            self.second_viewport?,
            self.second_camera()?,
        );
        let size = (
            (rect.width() * pixels_per_point).round().max(1.0) as u32,
            (rect.height() * pixels_per_point).round().max(1.0) as u32,
        );
        let settings = FrameSettings {
            copies: self.copies,
            show_grid: self.view.grid,
            only: Some(b),
        };
        let draw = draw_data(
            &self.stage,
            figures,
            &camera,
            FrameTarget::whole(size.0, size.1),
            &settings,
        );
        Some((draw, size))
    }

    /// Where a display-space point lands in the viewport, in points.
    pub fn project(&self, point: Vec3) -> Option<egui::Pos2> {
        let size = Vec2::new(self.viewport.width(), self.viewport.height());
        let radius = self.stage.scene_radius(self.copies, &self.camera);
        let pixel = self.camera.project(point, size, radius)?;
        Some(self.viewport.min + egui::vec2(pixel.x, pixel.y))
    }

    /// Where a display-space point of `character` lands on screen: in the view that shows it
    /// (compare's two views each show one character; a character in neither is nowhere).
    pub fn project_for(&self, character: usize, point: Vec3) -> Option<egui::Pos2> {
        match self.two_views() {
            None => self.project(point),
            Some((a, _)) if character == a => self.project(point),
            Some((_, b)) if character == b => {
                let (rect, camera) = (self.second_viewport?, self.second_camera()?);
                let size = Vec2::new(rect.width(), rect.height());
                let radius = self.stage.scene_radius(self.copies, &camera);
                let pixel = camera.project(point, size, radius)?;
                Some(rect.min + egui::vec2(pixel.x, pixel.y))
            }
            Some(_) => None,
        }
    }
}
