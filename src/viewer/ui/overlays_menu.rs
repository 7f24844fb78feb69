//! Overlays ▾: the onion skin (ghosts before and after the current time) and trails (the
//! paths of joints), their settings, and their keys, O and T. What it sets is plain data in
//! `ViewToggles::overlays`, remembered between launches as it is, and turned into the
//! stage's `OnionSkin` and `Trails` by `Viewer::stage_options`.

use egui::{DragValue, Key, Modifiers};

use crate::stage::MAX_GHOSTS;
use crate::viewer::Viewer;
use crate::viewer::settings::overlay_settings::{
    MAX_STEP_FRAMES, MAX_STEP_SECONDS, MAX_TRAIL_SECONDS, MIN_STEP_SECONDS, Overlays,
};

/// O: onion skin on / off; T: trails on / off.
pub fn handle_keys(input: &mut egui::InputState, overlays: &mut Overlays) {
    if input.consume_key(Modifiers::NONE, Key::O) {
        overlays.onion = !overlays.onion;
    }
    if input.consume_key(Modifiers::NONE, Key::T) {
        overlays.trails = !overlays.trails;
    }
}

/// The toolbar's Overlays ▾ menu.
pub fn menu(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let overlays = &mut viewer.toggles.overlays;
    ui.menu_button("Overlays", |ui| {
        ui.checkbox(&mut overlays.onion, "Onion skin")
            .on_hover_text("Ghosts before (cool) and after (warm) the current time (O)");
        ui.add_enabled_ui(overlays.onion, |ui| onion_settings(ui, overlays));
        ui.separator();
        ui.checkbox(&mut overlays.trails, "Trails").on_hover_text(
            "Paths of the selected joint around the current time, past cool, future warm (T)",
        );
        ui.add_enabled_ui(overlays.trails, |ui| {
            egui::Grid::new("trail settings")
                .num_columns(2)
                .show(ui, |ui| {
                    ui.label("Window ±");
                    ui.add(
                        DragValue::new(&mut overlays.trail_seconds)
                            .range(0.05..=MAX_TRAIL_SECONDS)
                            .speed(0.02)
                            .max_decimals(2)
                            .suffix(" s"),
                    );
                    ui.end_row();
                });
            ui.checkbox(&mut overlays.trail_ends, "All end effectors")
                .on_hover_text(
                    "Trails of every End Site and leaf joint too (with no joint selected, these \
                     are what is drawn)",
                );
        });
    })
    .response
    .on_hover_text("Onion skin and trails");
}

fn onion_settings(ui: &mut egui::Ui, overlays: &mut Overlays) {
    egui::Grid::new("onion settings")
        .num_columns(2)
        .show(ui, |ui| {
            ui.label("Before");
            ui.add(DragValue::new(&mut overlays.onion_before).range(0..=MAX_GHOSTS));
            ui.end_row();
            ui.label("After");
            ui.add(DragValue::new(&mut overlays.onion_after).range(0..=MAX_GHOSTS));
            ui.end_row();
            ui.label("Spacing");
            ui.horizontal(|ui| {
                ui.selectable_value(&mut overlays.onion_in_frames, true, "frames");
                ui.selectable_value(&mut overlays.onion_in_frames, false, "seconds");
            });
            ui.end_row();
            ui.label("Step");
            if overlays.onion_in_frames {
                ui.add(
                    DragValue::new(&mut overlays.onion_frames)
                        .range(1..=MAX_STEP_FRAMES)
                        .suffix(" frames"),
                );
            } else {
                ui.add(
                    DragValue::new(&mut overlays.onion_seconds)
                        .range(MIN_STEP_SECONDS..=MAX_STEP_SECONDS)
                        .speed(0.005)
                        .max_decimals(3)
                        .suffix(" s"),
                );
            }
            ui.end_row();
        });
}
