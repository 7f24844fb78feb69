//! The curves panel: the selected joint's channels, world position and speed over the whole
//! clip, one plot per kind of value, all on one time axis with the playhead. Click or drag
//! to seek; Shift+drag or right-drag selects an A–B loop; the wheel pans along time,
//! Ctrl+wheel (or a pinch) zooms, a double click shows the whole clip again.
//!
//! Each frame draws only what the pixels can show (`Curve::decimate`), so a long clip costs
//! what a short one does; the series themselves are computed once per joint. After a fix,
//! each curve it changed is drawn faded under the new one as it was before ("before fix"),
//! so the change shows where it was made.

use egui::{Color32, RichText};
use egui_plot::{Legend, Span, VLine};

use super::column_curve::{ColumnCurve, time_plot};
use crate::viewer::Viewer;
use crate::viewer::panels::curve_data::{CurveGroup, CurveKey, CurveSet};

/// Colours by axis: x red, y green, z blue, as the 3D world's axes are drawn everywhere.
const AXIS_COLORS: [Color32; 4] = [
    Color32::from_rgb(235, 90, 85),
    Color32::from_rgb(110, 200, 95),
    Color32::from_rgb(90, 150, 240),
    Color32::from_rgb(230, 190, 80),
];

/// Whether the panel has anything to show: a joint is selected and the panel is open.
pub fn wanted(viewer: &Viewer) -> bool {
    viewer.panels.curves.open && viewer.documents.selected.is_some()
}

/// Computes the selected joint's curves if they are not yet (or are of another joint).
fn refresh(viewer: &mut Viewer) {
    let Some((character, joint)) = viewer.documents.selected else {
        viewer.panels.curves.set = None;
        return;
    };
    let Some(shown) = viewer.documents.stage.characters.get(character) else {
        viewer.panels.curves.set = None;
        return;
    };
    // End Sites have no channels; their curves would be only world position.
    if joint >= shown.file.bvh.skeleton().joints().len() {
        viewer.panels.curves.set = None;
        return;
    }
    let key = CurveKey {
        character,
        joint,
        translation: viewer.toggles.translation,
    };
    if viewer
        .panels
        .curves
        .set
        .as_ref()
        .is_none_or(|set| set.key != key)
    {
        viewer.panels.curves.set = Some(CurveSet::new(key, &shown.file.bvh, &shown.evaluator));
        let before = (viewer.documents.stage.before_fix.as_ref()).filter(|b| b.index == character);
        let before =
            before.map(|b| CurveSet::new(key, &b.character.file.bvh, &b.character.evaluator));
        let set = viewer.panels.curves.set.as_ref();
        viewer.panels.curves.changed = set.map_or_else(Vec::new, |set| {
            let differs = |(i, curve)| {
                let old = before.as_ref().and_then(|b| b.curves.get(i));
                old.is_some_and(|old| !same_values(old, curve))
            };
            set.curves.iter().enumerate().map(differs).collect()
        });
        viewer.panels.curves.before = before;
    }
}

/// The panel's contents (the caller places it under the 3D view).
pub fn show(ui: &mut egui::Ui, viewer: &mut Viewer) {
    refresh(viewer);
    let Some(set) = viewer.panels.curves.set.take() else {
        ui.label("Select a joint to see its curves.");
        return;
    };
    header(ui, viewer, &set);
    let whole = (0.0, viewer.playback.clock.duration().max(set.frame_time));
    let (start, end) = viewer.panels.curves.span.unwrap_or(whole);
    let groups: Vec<CurveGroup> = CurveGroup::ALL
        .into_iter()
        .filter(|&g| viewer.panels.curves.group_shown(g) && set.curves.iter().any(|c| c.group == g))
        .collect();
    if groups.is_empty() {
        viewer.panels.curves.plot_rects.clear();
        ui.label("No curves of this kind for this joint.");
        viewer.panels.curves.set = Some(set);
        return;
    }
    let spacing = ui.spacing().item_spacing.y;
    let height = ((ui.available_height() - spacing * (groups.len() - 1) as f32)
        / groups.len() as f32)
        .max(60.0);
    // One value range per pixel column is all a line can show: the plot's width (last
    // frame's; the y axis takes some of what is available) in physical pixels.
    let width = viewer
        .panels
        .curves
        .plot_rects
        .first()
        .map_or(ui.available_width() - 48.0, egui::Rect::width);
    let columns = (width * ui.ctx().pixels_per_point()).clamp(1.0, 8192.0) as usize;
    viewer.panels.curves.plot_rects.clear();
    let mut buffers = std::mem::take(&mut viewer.panels.curves.columns);
    let mut before_buffers = std::mem::take(&mut viewer.panels.curves.before_columns);
    let before_set = viewer.panels.curves.before.take();
    for group in groups {
        let shown: Vec<usize> = (0..set.curves.len())
            .filter(|&i| set.curves[i].group == group)
            .collect();
        buffers.resize_with(buffers.len().max(shown.len()), Vec::new);
        before_buffers.resize_with(before_buffers.len().max(shown.len()), Vec::new);
        let changed = changed_curves(&viewer.panels.curves.changed, before_set.as_ref(), &shown);
        let y_range = fill_columns(
            &set,
            (&shown, &changed),
            (start, end, columns),
            (&mut buffers, &mut before_buffers),
        );
        let (y0, y1) = padded(y_range.unwrap_or((-1.0, 1.0)));
        let time = viewer.playback.clock.time();
        let loop_range = viewer.playback.clock.range();
        // Under the curves, faded: one legend entry ("before fix") toggles them all.
        let before_lines: Vec<ColumnCurve> = (shown.iter().enumerate())
            .filter(|&(slot, _)| changed[slot].is_some())
            .map(|(slot, &curve)| {
                ColumnCurve::new(
                    "before fix",
                    AXIS_COLORS[set.curves[curve].axis.min(3)].gamma_multiply(0.55),
                    (start, end),
                    &before_buffers[slot],
                )
            })
            .collect();
        let lines: Vec<ColumnCurve> = shown
            .iter()
            .enumerate()
            .map(|(slot, &curve)| {
                let curve = &set.curves[curve];
                ColumnCurve::new(
                    curve.name.clone(),
                    AXIS_COLORS[curve.axis.min(3)],
                    (start, end),
                    &buffers[slot],
                )
            })
            .collect();
        let response = time_plot(("curves", group), height)
            .y_axis_min_width(40.0)
            .legend(
                Legend::default()
                    .position(egui_plot::Corner::RightTop)
                    .text_style(egui::TextStyle::Small)
                    .background_alpha(0.6)
                    .follow_insertion_order(true),
            )
            .show(ui, |plot| {
                plot.set_plot_bounds_x(start..=end);
                plot.set_plot_bounds_y(y0..=y1);
                if let Some((a, b)) = loop_range {
                    plot.span(
                        Span::new("A–B loop", a..=b)
                            .fill(Color32::from_rgba_unmultiplied(120, 160, 255, 28)),
                    );
                }
                for line in before_lines.into_iter().chain(lines) {
                    plot.add(line);
                }
                plot.vline(VLine::new("", time).color(Color32::WHITE).width(1.0));
            });
        viewer
            .panels
            .curves
            .plot_rects
            .push(*response.transform.frame());
        interact(ui, viewer, &response, whole);
    }
    viewer.panels.curves.columns = buffers;
    viewer.panels.curves.before_columns = before_buffers;
    viewer.panels.curves.before = before_set;
    viewer.panels.curves.set = Some(set);
}

/// Whether two curves hold the same values (NaN equal to NaN): an unchanged curve has no
/// "before" to draw.
fn same_values(
    a: &crate::viewer::panels::curve_data::Curve,
    b: &crate::viewer::panels::curve_data::Curve,
) -> bool {
    a.len() == b.len()
        && (0..a.len()).all(|f| a.value(f).map(f32::to_bits) == b.value(f).map(f32::to_bits))
}

/// For each shown curve, the curve a fix changed as it was before (the same joint: the same
/// curves in order), or `None` where the fix left it alone.
fn changed_curves<'a>(
    changed: &[bool],
    before: Option<&'a CurveSet>,
    shown: &[usize],
) -> Vec<Option<&'a crate::viewer::panels::curve_data::Curve>> {
    shown
        .iter()
        .map(|&curve| {
            let old = before?.curves.get(curve)?;
            changed.get(curve).copied().unwrap_or(false).then_some(old)
        })
        .collect()
}

/// Pixel columns of one frame's column buffers, a curve's and its "before fix" curve's.
type ColumnBuffers<'b> = (
    &'b mut [Vec<Option<(f32, f32)>>],
    &'b mut [Vec<Option<(f32, f32)>>],
);

/// This frame's pixel columns of the shown curves (and of their "before fix" curves), over
/// `start..end` seconds in `columns` columns; the value range they cover.
fn fill_columns(
    set: &CurveSet,
    (shown, changed): (
        &[usize],
        &[Option<&crate::viewer::panels::curve_data::Curve>],
    ),
    (start, end, columns): (f64, f64, usize),
    (buffers, before_buffers): ColumnBuffers<'_>,
) -> Option<(f32, f32)> {
    let mut y_range: Option<(f32, f32)> = None;
    for (slot, &curve) in shown.iter().enumerate() {
        let range =
            set.curves[curve].columns(set.frame_time, start, end, columns, &mut buffers[slot]);
        // The old values count too: the spike a fix took out stays in view.
        let before_range = changed[slot].and_then(|before| {
            before.columns(
                set.frame_time,
                start,
                end,
                columns,
                &mut before_buffers[slot],
            )
        });
        for range in [range, before_range] {
            y_range = match (y_range, range) {
                (Some((a, b)), Some((c, d))) => Some((a.min(c), b.max(d))),
                (a, b) => a.or(b),
            };
        }
    }
    y_range
}

fn padded((lo, hi): (f32, f32)) -> (f64, f64) {
    let (lo, hi) = (f64::from(lo), f64::from(hi));
    let margin = ((hi - lo) * 0.08).max(1e-3 * hi.abs().max(lo.abs()).max(1.0));
    (lo - margin, hi + margin)
}

fn header(ui: &mut egui::Ui, viewer: &mut Viewer, set: &CurveSet) {
    ui.horizontal(|ui| {
        ui.label(RichText::new(format!("Curves: {}", set.joint_name)).strong());
        ui.separator();
        let panel = &mut viewer.panels.curves;
        ui.checkbox(&mut panel.show_channels, "Channels");
        ui.checkbox(&mut panel.show_world, "World position");
        ui.checkbox(&mut panel.show_speed, "Speed");
        ui.separator();
        if ui
            .add_enabled(panel.span.is_some(), egui::Button::new("Whole clip"))
            .on_hover_text("Show the whole clip (double-click a plot)")
            .clicked()
        {
            panel.span = None;
        }
        let clock = &mut viewer.playback.clock;
        if ui
            .add_enabled(clock.range().is_some(), egui::Button::new("Clear A–B"))
            .on_hover_text("Play the whole clip again (X)")
            .clicked()
        {
            clock.clear_range();
        }
        ui.label(RichText::new("?").weak()).on_hover_text(
            "Click or drag: seek\nShift+drag or right-drag: A–B loop\n\
             Wheel: pan along time\nCtrl+wheel or pinch: zoom\nDouble-click: the whole clip",
        );
    });
}

/// Seeking, range selection, panning and zooming on one plot.
fn interact(
    ui: &egui::Ui,
    viewer: &mut Viewer,
    plot: &egui_plot::PlotResponse<()>,
    whole: (f64, f64),
) {
    let response = &plot.response;
    let time_at = |pos: egui::Pos2| plot.transform.value_from_position(pos).x;
    let shift = ui.input(|i| i.modifiers.shift);
    let selecting = response.dragged_by(egui::PointerButton::Secondary)
        || (response.dragged_by(egui::PointerButton::Primary) && shift);
    if let Some(pointer) = response.interact_pointer_pos() {
        let time = time_at(pointer);
        if selecting {
            // From where the button went down: a drag is only seen once it has moved.
            let origin = ui.input(|i| i.pointer.press_origin());
            let from = *viewer
                .panels
                .curves
                .selecting_from
                .get_or_insert_with(|| origin.map_or(time, time_at));
            viewer.playback.clock.set_range(from, time);
        } else if response.clicked() || response.dragged_by(egui::PointerButton::Primary) {
            viewer.playback.clock.playing = false;
            viewer.playback.clock.seek(time);
        }
    }
    if response.drag_stopped() {
        viewer.panels.curves.selecting_from = None;
    }
    if response.double_clicked() {
        viewer.panels.curves.span = None;
    }
    if !response.hovered() {
        return;
    }
    let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta, i.zoom_delta()));
    let (start, end) = viewer.panels.curves.span.unwrap_or(whole);
    let width = f64::from(plot.transform.frame().width().max(1.0));
    let length = end - start;
    let mut next = (start, end);
    let pan = if scroll.x != 0.0 { scroll.x } else { scroll.y };
    if pan != 0.0 && zoom == 1.0 {
        let shift = -f64::from(pan) / width * length;
        next = (start + shift, end + shift);
    }
    if zoom != 1.0 {
        let center = response.hover_pos().map_or((start + end) * 0.5, time_at);
        let factor = 1.0 / f64::from(zoom);
        next = (
            center + (start - center) * factor,
            center + (end - center) * factor,
        );
    }
    if next != (start, end) {
        viewer.panels.curves.span = fit_span(next, whole);
    }
}

/// Keeps a span inside the clip and at least a few frames long; the whole clip or more is
/// `None`.
fn fit_span((start, end): (f64, f64), (first, last): (f64, f64)) -> Option<(f64, f64)> {
    let whole = last - first;
    let length = (end - start).clamp(whole * 1e-4, whole);
    if !(length.is_finite() && start.is_finite()) || length >= whole {
        return None;
    }
    let start = start.clamp(first, last - length);
    Some((start, start + length))
}

#[cfg(test)]
mod tests {
    use super::fit_span;

    #[test]
    fn spans_stay_inside_the_clip() {
        assert_eq!(fit_span((-1.0, 2.0), (0.0, 10.0)), Some((0.0, 3.0)));
        assert_eq!(fit_span((9.0, 12.0), (0.0, 10.0)), Some((7.0, 10.0)));
        assert_eq!(fit_span((-5.0, 50.0), (0.0, 10.0)), None);
        assert_eq!(fit_span((1.0, f64::NAN), (0.0, 10.0)), None);
    }
}
