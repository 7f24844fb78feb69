//! The Character window: how the rigged character's joints were matched to the motion's,
//! each slot to change by hand.

use crate::viewer::Viewer;
use kinema_core::retarget::{Slot, all_slots};

/// The Character window.
pub fn window(ctx: &egui::Context, viewer: &mut Viewer) {
    let Some(on) = &viewer.documents.character.on else {
        return;
    };
    let mut open = viewer.documents.character.window_open;
    let mut fix: Option<(bool, Slot, Option<String>)> = None;
    let mut remove = false;
    let name = on.name();
    let character_joints = on.rigged.names.clone();
    egui::Window::new("Character")
        .open(&mut open)
        .default_width(420.0)
        .show(ctx, |ui| {
            ui.horizontal(|ui| {
                ui.label(format!("{name}: {} joints", character_joints.len()));
                if ui.button("Change…").clicked() {
                    viewer.request(crate::viewer::Request::PickCharacter);
                }
                if ui
                    .button("None")
                    .on_hover_text("Back to the motions' own skeletons")
                    .clicked()
                {
                    remove = true;
                }
            });
            for shown in &viewer.documents.character.maps {
                ui.separator();
                let unmatched = shown.map.unmapped_targets(character_joints.len());
                ui.label(format!(
                    "{}: {} of {} joints matched",
                    shown.motion,
                    character_joints.len() - unmatched.len(),
                    character_joints.len()
                ));
                let names: Vec<&str> = unmatched
                    .iter()
                    .map(|&j| character_joints[j].as_str())
                    .collect();
                ui.label(if names.is_empty() {
                    "Unmatched: none".to_owned()
                } else {
                    format!("Unmatched: {}", names.join(", "))
                });
            }
            let Some(first) = viewer.documents.character.maps.first() else {
                return;
            };
            ui.separator();
            egui::ScrollArea::vertical()
                .max_height(320.0)
                .show(ui, |ui| {
                    egui::Grid::new("joint map").striped(true).show(ui, |ui| {
                        ui.strong("Slot");
                        ui.strong("Motion");
                        ui.strong("Character");
                        ui.end_row();
                        for slot in all_slots() {
                            ui.label(slot.to_string());
                            let motion = first
                                .map
                                .source_slots
                                .get(&slot)
                                .map(|&j| first.motion_joints[j].clone());
                            let character = first
                                .map
                                .target_slots
                                .get(&slot)
                                .map(|&j| character_joints[j].clone());
                            for (character_side, chosen, joints) in [
                                (false, motion, &first.motion_joints),
                                (true, character, &character_joints),
                            ] {
                                let id = format!("{slot} {character_side}");
                                let shown = chosen.clone().unwrap_or_else(|| "—".to_owned());
                                let side = if character_side {
                                    "character"
                                } else {
                                    "motion"
                                };
                                let combo = egui::ComboBox::from_id_salt(id)
                                    .selected_text(shown)
                                    .show_ui(ui, |ui| {
                                        if ui.selectable_label(chosen.is_none(), "—").clicked() {
                                            fix = Some((character_side, slot, None));
                                        }
                                        for joint in joints {
                                            let picked = chosen.as_deref() == Some(joint.as_str());
                                            if ui.selectable_label(picked, joint).clicked() {
                                                fix = Some((
                                                    character_side,
                                                    slot,
                                                    Some(joint.clone()),
                                                ));
                                            }
                                        }
                                    });
                                // Named for screen readers (and the UI tests): its slot and side.
                                combo.response.widget_info(|| {
                                    egui::WidgetInfo::labeled(
                                        egui::Role::ComboBox,
                                        true,
                                        format!("{slot}: {side} joint"),
                                    )
                                });
                            }
                            ui.end_row();
                        }
                    });
                });
        });
    viewer.documents.character.window_open = open;
    if let Some((character_side, slot, joint)) = fix {
        viewer.fix_slot(character_side, slot, joint);
    }
    if remove {
        viewer.set_character(None);
    }
}
