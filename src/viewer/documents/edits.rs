//! Fixing in the viewer: a finding's Fix (or "Fix all" of a kind) replaces that file's motion
//! with `edit::fix_findings`'s, checked as `kinema fix` checks; each edit keeps the motion it
//! replaced, so Undo and Redo (Ctrl+Z, Ctrl+Shift+Z) step through them, and Save as… writes
//! the edited motion through the writer, never over the original without asking.

use std::path::{Path, PathBuf};

use kinema_bvh::Bvh;

use crate::analysis::lint::Finding;
use crate::motion_file::MotionFile;
use crate::stage::{Character, UpChoice};
use crate::viewer::Viewer;

/// One edit of one file's motion: what it was and what it became.
#[derive(Clone, Debug)]
pub struct Edit {
    pub character: usize,
    pub before: Bvh,
    pub after: Bvh,
    /// What it did, for the Undo button's tooltip and the notice.
    pub summary: String,
    /// The frames it changed, where the motion before it shows as a ghost.
    pub frames: Vec<std::ops::RangeInclusive<usize>>,
}

/// The edits made since the files were opened, in order, and those undone (to redo); and
/// the Save as… window, when open.
#[derive(Clone, Debug, Default)]
pub struct EditHistory {
    done: Vec<Edit>,
    undone: Vec<Edit>,
    pub save_as: Option<SaveAs>,
}

/// The Save as… window: which file, where to, and whether an existing file may go.
#[derive(Clone, Debug)]
pub struct SaveAs {
    pub character: usize,
    pub path: String,
    pub overwrite: bool,
    pub error: Option<String>,
}

impl EditHistory {
    pub fn clear(&mut self) {
        self.done.clear();
        self.undone.clear();
        self.save_as = None;
    }

    /// Opens Save as… for character `index`, at the path beside its file.
    pub fn open_save_as(&mut self, index: usize, file: &MotionFile) {
        self.save_as = Some(SaveAs {
            character: index,
            path: suggested_path(file).display().to_string(),
            overwrite: false,
            error: None,
        });
    }

    pub fn can_undo(&self) -> Option<&str> {
        self.done.last().map(|edit| edit.summary.as_str())
    }

    pub fn can_redo(&self) -> Option<&str> {
        self.undone.last().map(|edit| edit.summary.as_str())
    }

    /// Whether `character`'s motion differs from its file's (an edit not undone).
    pub fn edited(&self, character: usize) -> bool {
        self.done.iter().any(|edit| edit.character == character)
    }
}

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

/// Where Save as… suggests writing a file's edited motion: beside it, `_fixed` added.
pub fn suggested_path(file: &MotionFile) -> PathBuf {
    let path = file
        .path
        .clone()
        .unwrap_or_else(|| PathBuf::from(&file.name));
    let stem = path
        .file_stem()
        .map_or_else(|| "motion".to_owned(), |s| s.to_string_lossy().into_owned());
    path.with_file_name(format!("{stem}_fixed.bvh"))
}

fn same_file(a: &Path, b: &Path) -> bool {
    a == b || matches!((a.canonicalize(), b.canonicalize()), (Ok(a), Ok(b)) if a == b)
}

/// The Save as… window, while open: the path, Overwrite, Save and Cancel.
pub fn save_as_window(ctx: &egui::Context, viewer: &mut Viewer) {
    let Some(mut dialog) = viewer.documents.edits.save_as.take() else {
        return;
    };
    let mut open = true;
    let (mut save, mut cancel) = (false, false);
    egui::Window::new("Save as")
        .open(&mut open)
        .collapsible(false)
        .resizable(false)
        .show(ctx, |ui| {
            ui.label("The fixed motion, through the writer, to:");
            ui.add(egui::TextEdit::singleline(&mut dialog.path).desired_width(360.0));
            ui.checkbox(
                &mut dialog.overwrite,
                "Overwrite if it exists (even the original)",
            );
            if let Some(error) = &dialog.error {
                ui.colored_label(egui::Color32::from_rgb(255, 120, 100), error);
            }
            ui.horizontal(|ui| {
                save = ui.button("Save").clicked();
                cancel = ui.button("Cancel").clicked();
            });
        });
    if save {
        let path = PathBuf::from(dialog.path.trim());
        match viewer.save_motion(dialog.character, &path, dialog.overwrite) {
            Ok(()) => return,
            Err(error) => dialog.error = Some(error),
        }
    }
    if open && !cancel {
        viewer.documents.edits.save_as = Some(dialog);
    }
}
