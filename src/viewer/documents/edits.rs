//! Fixing in the viewer: a finding's Fix (or "Fix all" of a kind) replaces that file's motion
//! with `edit::fix_findings`'s, checked as `kinema fix` checks; each edit keeps the motion it
//! replaced, so Undo and Redo (Ctrl+Z, Ctrl+Shift+Z) step through them, and Save as… writes
//! the edited motion through the writer, never over the original without asking.

use std::path::PathBuf;

use kinema_bvh::Bvh;

use crate::motion_file::MotionFile;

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
    pub(in crate::viewer) done: Vec<Edit>,
    pub(in crate::viewer) undone: Vec<Edit>,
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
