//! A curve drawn as the pixels show it: one vertical bar per pixel column from the lowest to
//! the highest value the line takes there (`Curve::columns`), with soft top and bottom edges,
//! as a single mesh. egui's own lines tessellate every point with feathered joins, which for
//! thousands of points per frame costs milliseconds; this costs six vertices a column
//! whatever the clip's length, and looks the same.

use std::ops::RangeInclusive;

use egui::epaint::{Mesh, Vertex, WHITE_UV};
use egui::{Color32, Pos2, Shape, Ui};
use egui_plot::{Plot, PlotBounds, PlotGeometry, PlotItem, PlotItemBase, PlotPoint, PlotTransform};

/// The line's core thickness and its soft edge, in pixels.
const CORE: f32 = 1.0;
const FEATHER: f32 = 0.8;

/// A plot along time (seconds) `height` points tall whose bounds the caller sets every
/// frame: egui_plot's own dragging, zooming and scrolling are off, as the curves and the
/// compare panel handle the pointer themselves (seek, select a range, pan and zoom in time).
pub fn time_plot<'a>(id: impl std::hash::Hash + std::fmt::Debug, height: f32) -> Plot<'a> {
    Plot::new(id)
        .height(height)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .show_x(false)
        .x_axis_formatter(|mark, _| format!("{:.2} s", mark.value))
}

pub struct ColumnCurve<'a> {
    base: PlotItemBase,
    color: Color32,
    /// The time span the columns split, seconds.
    span: (f64, f64),
    columns: &'a [Option<(f32, f32)>],
}

impl<'a> ColumnCurve<'a> {
    pub fn new(
        name: impl Into<String>,
        color: Color32,
        span: (f64, f64),
        columns: &'a [Option<(f32, f32)>],
    ) -> ColumnCurve<'a> {
        ColumnCurve {
            base: PlotItemBase::new(name.into()),
            color,
            span,
            columns,
        }
    }
}

fn push_quad(mesh: &mut Mesh, x: (f32, f32), y: (f32, f32), colors: (Color32, Color32)) {
    let base = mesh.vertices.len() as u32;
    let vertex = |x, y, color| Vertex {
        pos: Pos2::new(x, y),
        uv: WHITE_UV,
        color,
    };
    mesh.vertices.extend([
        vertex(x.0, y.0, colors.0),
        vertex(x.1, y.0, colors.0),
        vertex(x.0, y.1, colors.1),
        vertex(x.1, y.1, colors.1),
    ]);
    mesh.indices
        .extend([base, base + 1, base + 2, base + 1, base + 3, base + 2]);
}

impl PlotItem for ColumnCurve<'_> {
    fn shapes(&self, _ui: &Ui, transform: &PlotTransform, shapes: &mut Vec<Shape>) {
        let (start, end) = self.span;
        let count = self.columns.len();
        if count == 0 {
            return;
        }
        let step = (end - start) / count as f64;
        let x_at = |column: usize| transform.position_from_point_x(start + step * column as f64);
        let mut mesh = Mesh::default();
        mesh.vertices.reserve(count * 12);
        mesh.indices.reserve(count * 18);
        let clear = Color32::TRANSPARENT;
        for (column, range) in self.columns.iter().enumerate() {
            let Some((lo, hi)) = *range else { continue };
            let x = (x_at(column), x_at(column + 1));
            // Screen y grows downwards: the highest value is the top.
            let top = transform.position_from_point_y(f64::from(hi)) - CORE * 0.5;
            let bottom = transform.position_from_point_y(f64::from(lo)) + CORE * 0.5;
            push_quad(&mut mesh, x, (top - FEATHER, top), (clear, self.color));
            push_quad(&mut mesh, x, (top, bottom), (self.color, self.color));
            push_quad(
                &mut mesh,
                x,
                (bottom, bottom + FEATHER),
                (self.color, clear),
            );
        }
        shapes.push(Shape::mesh(mesh));
    }

    fn initialize(&mut self, _x_range: RangeInclusive<f64>) {}

    fn color(&self) -> Color32 {
        self.color
    }

    fn base(&self) -> &PlotItemBase {
        &self.base
    }

    fn base_mut(&mut self) -> &mut PlotItemBase {
        &mut self.base
    }

    fn geometry(&self) -> PlotGeometry<'_> {
        PlotGeometry::None
    }

    fn bounds(&self) -> PlotBounds {
        let (lo, hi) = self
            .columns
            .iter()
            .flatten()
            .fold((f32::MAX, f32::MIN), |(a, b), &(lo, hi)| {
                (a.min(lo), b.max(hi))
            });
        if lo > hi {
            return PlotBounds::NOTHING;
        }
        let mut bounds = PlotBounds::NOTHING;
        bounds.extend_with(&PlotPoint::new(self.span.0, lo));
        bounds.extend_with(&PlotPoint::new(self.span.1, hi));
        bounds
    }
}
