//! The rigged character the motions are shown on (Look ▸ Character…): choosing it,
//! retargeting each file onto it, and a joint map slot fixed by hand.

use crate::motion_file::MotionFile;
use crate::on_character::OnCharacter;
use crate::stage::{Character, UpChoice};
use crate::viewer::Viewer;
use crate::viewer::documents::character_panel::MotionMap;
use kinema_core::retarget::Slot;
use std::path::Path;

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
