//! Fixing in the viewer: a finding's fix made as one edit on the stage, undo and redo, a
//! motion changed in place, and saving it (beside the file, never over it unasked).

use crate::analysis::lint::Finding;
use crate::motion_file::MotionFile;
use crate::stage::{Character, UpChoice};
use crate::viewer::Viewer;
use crate::viewer::documents::edits::Edit;
use kinema_bvh::Bvh;
use std::path::Path;

impl Viewer {
    /// Fixes `findings` of character `index` (`edit::fix_findings`) as one edit; a notice
    /// says what changed, or why nothing did.
    pub fn fix_findings(&mut self, index: usize, findings: &[Finding]) {
        let Some(character) = self.documents.stage.characters.get(index) else {
            return;
        };
        let before = character.file.bvh.clone();
        let fixed = match crate::edit::fix_findings(&before, findings) {
            Ok(fixed) => fixed,
            Err(error) => {
                self.panels.error = Some(format!("{}: cannot fix: {error}", character.name()));
                return;
            }
        };
        if fixed.changes.is_empty() {
            self.panels.notice = Some(nothing_to_fix(findings));
            return;
        }
        let frames: Vec<String> = fixed
            .changes
            .iter()
            .map(|change| {
                let (first, last) = (change.frames.start(), change.frames.end());
                if first == last {
                    format!("{first}")
                } else {
                    format!("{first}–{last}")
                }
            })
            .collect();
        let first = &fixed.changes[0].frames;
        let (count, one_frame) = (fixed.changes.len(), first.start() == first.end());
        let summary = format!(
            "{count} {} fixed ({} {})",
            if count == 1 { "glitch" } else { "glitches" },
            if count == 1 && one_frame {
                "frame"
            } else {
                "frames"
            },
            frames.join(", ")
        );
        self.panels.notice = Some(format!(
            "{}: {summary}. Ctrl+Z undoes it.",
            character.name()
        ));
        self.documents.edits.undone.clear();
        let edit = Edit {
            character: index,
            before,
            after: fixed.bvh.clone(),
            summary,
            frames: fixed.changes.iter().map(|c| c.frames.clone()).collect(),
        };
        self.show_edited(&edit, fixed.bvh);
        self.documents.edits.done.push(edit);
    }

    /// Character `edit.character` shows `bvh`, and the motion it replaces (the one shown
    /// until now, `edit.before`) shows as a ghost where the new figure stands, over the frames
    /// the edit changed. The ghost is the figure that was shown, not one built again.
    fn show_edited(&mut self, edit: &Edit, bvh: Bvh) {
        let before =
            (self.documents.stage.characters.get(edit.character)).map(Character::duplicate);
        self.show_motion(edit.character, bvh);
        let (Some(mut character), Some(shown)) =
            (before, self.documents.stage.characters.get(edit.character))
        else {
            return;
        };
        character.set_scale(shown.scale());
        character.placement = shown.placement;
        character.time_offset = shown.time_offset;
        character.joint_colors = None;
        self.documents.stage.before_fix = Some(crate::stage::BeforeFix {
            index: edit.character,
            character,
            frames: edit.frames.clone(),
        });
    }

    /// Takes back the last edit.
    pub fn undo(&mut self) {
        if let Some(edit) = self.documents.edits.done.pop() {
            // The ghost goes with the edit (the stage shown again has none); redo brings both.
            self.show_motion(edit.character, edit.before.clone());
            self.panels.notice = Some(format!("Undone: {}", edit.summary));
            self.documents.edits.undone.push(edit);
        }
    }

    /// Makes the last undone edit again.
    pub fn redo(&mut self) {
        if let Some(edit) = self.documents.edits.undone.pop() {
            self.show_edited(&edit, edit.after.clone());
            self.panels.notice = Some(format!("Redone: {}", edit.summary));
            self.documents.edits.done.push(edit);
        }
    }

    /// Shows the files again, the `index`th as `change` makes it (its file and up axis
    /// choice); the clock and the selection stay.
    pub(in crate::viewer) fn show_changed(
        &mut self,
        index: usize,
        change: impl FnOnce(&Character) -> (MotionFile, UpChoice),
    ) {
        let mut change = Some(change);
        let files = (self.documents.stage.characters.iter().enumerate())
            .map(
                |(shown, character)| match change.take_if(|_| shown == index) {
                    Some(change) => change(character),
                    None => (character.file.clone(), character.up_choice),
                },
            )
            .collect();
        let selected = self.documents.selected;
        self.show_files(files);
        self.documents.selected = selected;
    }

    /// Character `index` shows `bvh` instead of its motion, at the same time, with the
    /// same selection; the rest stay as they are.
    fn show_motion(&mut self, index: usize, bvh: Bvh) {
        self.show_changed(index, |character| {
            let file = &character.file;
            let edited = MotionFile::new(file.path.clone(), file.name.clone(), bvh);
            (edited, character.up_choice)
        });
    }

    /// Writes character `index`'s motion, as edited, to `path` through the writer. The
    /// file it came from is written over only when `overwrite` says so.
    pub fn save_motion(
        &mut self,
        index: usize,
        path: &Path,
        overwrite: bool,
    ) -> Result<(), String> {
        let character = self
            .documents
            .stage
            .characters
            .get(index)
            .ok_or_else(|| "no such file".to_owned())?;
        let original = character.file.path.as_deref();
        let same = original.is_some_and(|original| same_file(original, path));
        if (same || path.exists()) && !overwrite {
            return Err(format!(
                "{} exists{}: tick Overwrite to replace it",
                path.display(),
                if same { " (it is the original)" } else { "" }
            ));
        }
        let text = kinema_bvh::to_string(&character.file.bvh).map_err(|error| error.to_string())?;
        kinema_core::files::write_whole(path, text.as_bytes())
            .map_err(|error| format!("cannot write {}: {error}", path.display()))?;
        self.panels.notice = Some(format!("Saved {}", path.display()));
        Ok(())
    }
}

/// Why fixing `findings` changed nothing, in the words of their kind.
fn nothing_to_fix(findings: &[Finding]) -> String {
    use crate::analysis::lint::FindingKind;
    let why = |kind: FindingKind| match kind {
        FindingKind::RotationPop | FindingKind::RootPop => {
            "it does not return within 4 frames (a step in the capture, not a spike)"
        }
        FindingKind::Frozen | FindingKind::NonFinite => {
            "there is no good frame after it to bridge to"
        }
        FindingKind::FootSliding => "the foot lock found no planted foot to pin",
        FindingKind::BelowFloor => "the lift found no dip to take out",
        _ => "this kind has no fix",
    };
    match findings {
        [one] => format!(
            "Nothing to fix at frame {}: the {}: {}",
            one.frame,
            one.kind.name(),
            why(one.kind)
        ),
        [first, ..] => format!("Nothing to fix: {}", why(first.kind)),
        [] => "Nothing to fix".to_owned(),
    }
}

fn same_file(a: &Path, b: &Path) -> bool {
    a == b || matches!((a.canonicalize(), b.canonicalize()), (Ok(a), Ok(b)) if a == b)
}
