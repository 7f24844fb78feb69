//! Compare in the viewer: with two or more files open, B against a reference A — as
//! `kinema compare` computes it (`analysis::compare`) — with the error shown three ways: the
//! per-frame MPJPE as a curve under the numbers (click to seek), each of B's joints coloured
//! by its mean error, and the worst joints listed. B stands beside A or on it (overlay);
//! a time offset (typed, or found by Auto-align) and the root alignment are the CLI's.

use egui::{Color32, RichText};
use egui_plot::VLine;

use super::column_curve::{ColumnCurve, time_plot};
use crate::analysis::compare::{Align, best_offset};
use crate::analysis::guess_units;
use crate::viewer::panels::compare_panel::{ALIGN_SEARCH_SECONDS, CompareLayout, WORST};
use crate::viewer::{Framing, Viewer};

/// The side panel's section.
pub fn section(ui: &mut egui::Ui, viewer: &mut Viewer) {
    if viewer.documents.stage.characters.len() < 2 {
        return;
    }
    ui.separator();
    egui::CollapsingHeader::new(RichText::new("Compare").heading())
        .id_salt("compare")
        .default_open(true)
        .show(ui, |ui| {
            ui.checkbox(&mut viewer.panels.compare.enabled, "Compare B with A")
                .on_hover_text("Mean per-joint position error (MPJPE) of B against A");
            if viewer.panels.compare.enabled {
                controls(ui, viewer);
                results(ui, viewer);
            }
        });
}

fn controls(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let names: Vec<String> = viewer
        .documents
        .stage
        .characters
        .iter()
        .map(|c| c.name().to_owned())
        .collect();
    let mut refit = false;
    let panel = &mut viewer.panels.compare;
    egui::Grid::new("compare controls")
        .num_columns(2)
        .show(ui, |ui| {
            for (label, slot) in [("A", &mut panel.reference), ("B", &mut panel.other)] {
                let label = ui.label(label);
                egui::ComboBox::from_id_salt(("compare file", label.id))
                    .selected_text(names[(*slot).min(names.len() - 1)].as_str())
                    .show_ui(ui, |ui| {
                        for (index, name) in names.iter().enumerate() {
                            ui.selectable_value(slot, index, name);
                        }
                    })
                    .response
                    .labelled_by(label.id);
                ui.end_row();
            }
            ui.label("Align");
            ui.horizontal(|ui| {
                for (align, name, hover) in [
                    (Align::None, "None", "Positions as they are"),
                    (Align::Root, "Root", "B's root moved onto A's, every frame"),
                    (
                        Align::Yaw,
                        "Root + facing",
                        "And turned about the up axis to face where A faces",
                    ),
                ] {
                    ui.selectable_value(&mut panel.align, align, name)
                        .on_hover_text(hover);
                }
            });
            ui.end_row();
            ui.label("Offset");
            ui.horizontal(|ui| {
                ui.add(
                    egui::DragValue::new(&mut panel.offset)
                        .speed(0.01)
                        .range(-3600.0..=3600.0)
                        .suffix(" s"),
                )
                .on_hover_text("B's time = A's time − offset");
                if ui
                    .button("Auto-align")
                    .on_hover_text("The offset (within ±2 s) at which B matches A best")
                    .clicked()
                {
                    // Indices from last frame: the files may have changed since.
                    let last = viewer.documents.stage.characters.len() - 1;
                    let a = &viewer.documents.stage.characters[panel.reference.min(last)];
                    let b = &viewer.documents.stage.characters[panel.other.min(last)];
                    let search = ALIGN_SEARCH_SECONDS
                        .min(a.evaluator.duration().max(b.evaluator.duration()));
                    panel.offset =
                        best_offset(&a.evaluator, &b.evaluator, a.up, panel.align, search);
                }
            });
            ui.end_row();
            ui.label("Show");
            ui.horizontal(|ui| {
                for (layout, name, hover) in [
                    (CompareLayout::Beside, "Beside", "B beside A in one view"),
                    (
                        CompareLayout::Overlay,
                        "Overlay",
                        "B on A, in their own coordinates",
                    ),
                    (
                        CompareLayout::TwoViews,
                        "Two views",
                        "A and B each in a view of its own, seen alike, one timeline",
                    ),
                ] {
                    if ui
                        .selectable_value(&mut panel.layout, layout, name)
                        .on_hover_text(hover)
                        .changed()
                    {
                        // Each layout frames what it shows.
                        refit = true;
                    }
                }
            });
            ui.end_row();
            ui.label("");
            ui.checkbox(&mut panel.heat, "Error heat")
                .on_hover_text("B's joints coloured by their mean error: blue none, red the worst");
            ui.end_row();
        });
    if refit {
        viewer.views.framing = Some(Framing::Figure);
    }
}

fn results(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let Some((key, result)) = &viewer.panels.compare.computed else {
        return;
    };
    let result = match result {
        Ok(result) => result,
        Err(message) => {
            ui.label(RichText::new(message).color(Color32::from_rgb(255, 140, 120)));
            return;
        }
    };
    let a = &viewer.documents.stage.characters[key.reference];
    // In the file's units: "match sizes" scales what is drawn, not what is compared.
    let units = guess_units(a.figure_size.y / a.scale());
    let metres = units.metres();
    let amount = |value: f32| match metres {
        Some(m) => format!(
            "{value:.3} {} ({:.1} mm)",
            units.name(),
            f64::from(value) * m * 1000.0
        ),
        None => format!("{value:.3} units"),
    };
    ui.label(format!("MPJPE mean {}", amount(result.mean)));
    ui.label(format!(
        "max {}   over {} frames, {} joints",
        amount(result.max),
        result.per_frame.len(),
        result.matched.len()
    ));
    let mut order: Vec<usize> = (0..result.per_joint.len()).collect();
    order.sort_by(|&x, &y| result.per_joint[y].total_cmp(&result.per_joint[x]));
    ui.label(RichText::new("Worst joints").strong());
    for &slot in order.iter().take(WORST) {
        ui.label(format!(
            "{}: {}",
            result.matched[slot].2,
            amount(result.per_joint[slot])
        ));
    }
    if !result.unmatched_a.is_empty() || !result.unmatched_b.is_empty() {
        egui::CollapsingHeader::new(format!(
            "Unmatched: {} in A, {} in B",
            result.unmatched_a.len(),
            result.unmatched_b.len()
        ))
        .id_salt("unmatched")
        .show(ui, |ui| {
            for name in &result.unmatched_a {
                ui.label(format!("A: {name}"));
            }
            for name in &result.unmatched_b {
                ui.label(format!("B: {name}"));
            }
        });
    }
    error_plot(ui, viewer);
}

/// The per-frame MPJPE over A's clip with the playhead; a click or drag seeks.
fn error_plot(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let Some(curve) = viewer.panels.compare.curve.take() else {
        return;
    };
    let frame_time = viewer.documents.stage.characters[viewer.panels.compare.reference]
        .evaluator
        .frame_time();
    let end = (curve.len().saturating_sub(1) as f64 * frame_time).max(frame_time);
    let mut columns = std::mem::take(&mut viewer.panels.compare.columns);
    let pixels = (ui.available_width() * ui.ctx().pixels_per_point()).max(1.0) as usize;
    let range = curve.columns(frame_time, 0.0, end, pixels, &mut columns);
    let top = f64::from(range.map_or(1.0, |(_, hi)| hi)).max(1e-6) * 1.1;
    let time = viewer.playback.clock.time();
    let response = time_plot("mpjpe", 120.0).show(ui, |plot| {
        plot.set_plot_bounds_x(0.0..=end);
        plot.set_plot_bounds_y(0.0..=top);
        plot.add(ColumnCurve::new(
            "MPJPE",
            Color32::from_rgb(255, 120, 90),
            (0.0, end),
            &columns,
        ));
        plot.vline(VLine::new("", time).color(Color32::WHITE).width(1.0));
    });
    viewer.panels.compare.plot_rect = Some(*response.transform.frame());
    if let Some(pointer) = response.response.interact_pointer_pos()
        && (response.response.clicked() || response.response.dragged())
    {
        viewer.playback.clock.playing = false;
        viewer
            .playback
            .clock
            .seek(response.transform.value_from_position(pointer).x);
    }
    viewer.panels.compare.columns = columns;
    viewer.panels.compare.curve = Some(curve);
}
