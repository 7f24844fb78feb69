//! Look ▸ Character…: the motions shown, retargeted onto a rigged character (`--character`
//! on the command line), and the Character window that shows how its joints were matched:
//! how many, which of the character's stayed unmatched, and per slot which joint of the
//! motion and of the character fills it, for the user to change. A change is saved for that
//! character (`crate::on_character::save_fixes`) and the motions are retargeted again.

use std::path::Path;

use kinema_core::retarget::{JointMap, Slot, all_slots};

use crate::motion_file::MotionFile;
use crate::on_character::OnCharacter;
use crate::stage::{Character, UpChoice};
use crate::viewer::Viewer;

pub struct CharacterPanel {
    pub on: Option<OnCharacter>,
    /// Where joint-map fixes are kept (`crate::config::character_maps_dir` unless a test
    /// says otherwise through `Viewer::keep_joint_maps_in`).
    maps_dir: Option<std::path::PathBuf>,
    pub window_open: bool,
    /// The motions shown, as opened: retargeting starts again from these.
    sources: Vec<(MotionFile, UpChoice)>,
    /// Per motion shown: its name, its joints' names and how they were matched.
    pub maps: Vec<MotionMap>,
}

impl Default for CharacterPanel {
    fn default() -> CharacterPanel {
        CharacterPanel {
            on: None,
            maps_dir: crate::config::character_maps_dir(),
            window_open: false,
            sources: Vec::new(),
            maps: Vec::new(),
        }
    }
}

pub struct MotionMap {
    pub motion: String,
    pub motion_joints: Vec<String>,
    pub map: JointMap,
}

impl CharacterPanel {
    /// The character's joints no motion joint drives, by name (for the first motion).
    pub fn unmatched(&self) -> Vec<String> {
        let (Some(on), Some(first)) = (&self.on, self.maps.first()) else {
            return Vec::new();
        };
        (first
            .map
            .unmapped_targets(on.rigged.joint_count())
            .into_iter())
        .map(|joint| on.rigged.names[joint].clone())
        .collect()
    }
}

impl Viewer {
    /// Keeps the joint maps fixed in the Character window in `dir` from now on, in place of
    /// the config folder's.
    pub fn keep_joint_maps_in(&mut self, dir: &Path) {
        self.documents.character.maps_dir = Some(dir.to_owned());
    }

    /// Retargets the motions shown onto the character at `path` (`None`: back to their own
    /// skeletons). A character that cannot be read is said, and nothing changes.
    pub fn set_character(&mut self, path: Option<&Path>) {
        let maps_dir = self.documents.character.maps_dir.as_deref();
        let on = match (path.map(|path| OnCharacter::open(path, maps_dir))).transpose() {
            Ok(on) => on,
            Err(error) => {
                self.panels.error = Some(format!("{error:#}"));
                return;
            }
        };
        if self.documents.character.on.is_none() {
            // Shown so far on their own skeletons: these are the motions as opened.
            self.documents.character.sources = (self.documents.stage.characters.iter())
                .map(|c| (c.file.as_opened().clone(), c.up_choice))
                .collect();
        }
        self.documents.character.window_open = on.is_some();
        self.documents.character.on = on;
        self.show_sources_again();
    }

    /// Makes the stage's character for `file`: on the rigged character when one is chosen.
    pub(in crate::viewer) fn stage_character(
        &mut self,
        file: MotionFile,
        index: usize,
        up: UpChoice,
    ) -> Result<Character, String> {
        // A motion shown on a character goes back to itself (as opened) before anything.
        let file = match &file.retargeted_from {
            Some(opened) => (**opened).clone(),
            None => file,
        };
        let Some(on) = &self.documents.character.on else {
            let name = file.name.clone();
            return Character::new(file, index, up, self.toggles.translation)
                .map_err(|error| format!("{name}: inconsistent skeleton: {error}"));
        };
        match on.retarget(&file, index, up, self.toggles.translation) {
            Ok((character, map)) => {
                self.documents.character.maps.push(MotionMap {
                    motion: file.name.clone(),
                    motion_joints: (file.bvh.skeleton().joints().iter())
                        .map(|joint| joint.name().to_owned())
                        .collect(),
                    map,
                });
                Ok(character)
            }
            Err(error) => Err(format!("{error:#}")),
        }
    }

    /// Before the files are made into characters: remember them as opened when a character
    /// is on, and forget the last maps.
    pub(in crate::viewer) fn files_shown(&mut self, files: &[(MotionFile, UpChoice)]) {
        self.documents.character.maps.clear();
        if self.documents.character.on.is_some() {
            self.documents.character.sources = (files.iter())
                .map(|(file, up)| (file.as_opened().clone(), *up))
                .collect();
        }
    }

    /// Fills `slot` with `joint` (`None`: empty) on the character's side or the motion's,
    /// keeps that for the character and retargets again.
    pub fn fix_slot(&mut self, character_side: bool, slot: Slot, joint: Option<String>) {
        let Some(on) = &mut self.documents.character.on else {
            return;
        };
        let fixes = if character_side {
            &mut on.fixes.character
        } else {
            &mut on.fixes.motion
        };
        fixes.insert(slot, joint);
        if let Err(error) =
            crate::on_character::save_fixes(&on.path, on.maps_dir.as_deref(), &on.fixes)
        {
            self.panels.notice = Some(format!("the joint map is not kept: {error:#}"));
        }
        self.show_sources_again();
    }

    fn show_sources_again(&mut self) {
        let sources = std::mem::take(&mut self.documents.character.sources);
        if sources.is_empty() {
            return;
        }
        self.show_files(sources);
    }
}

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
