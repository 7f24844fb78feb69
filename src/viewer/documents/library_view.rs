//! The library view: every clip under some folders as a grid of tiles on one floor, all
//! playing at once, each labelled; a filter by name, sorting by name, duration or joint count;
//! a click opens a clip on its own and "Back to library" comes back; a file that fails is a tile
//! showing its error. Files load on worker threads (`library::load`) and tiles appear as they
//! arrive. Each file's motion is held once: a character lives either in its entry or on the
//! stage, moved between them, never copied.

use std::path::PathBuf;

use crate::library::grid::Cell;
use crate::library::{LibraryLoader, ScanError, find_motion_files};
use crate::stage::Character;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SortKey {
    Name,
    Duration,
    Joints,
}

pub enum EntryState {
    Loading,
    /// Loaded, not on the stage now.
    Ready(Box<Character>),
    /// Loaded and on the stage (at `Library::shown`'s place of this entry).
    OnStage,
    Failed(String),
}

pub struct Entry {
    pub path: PathBuf,
    pub name: String,
    pub state: EntryState,
    /// Known once loaded, for sorting.
    pub duration: f64,
    pub joints: usize,
    /// The tile, kept aside while its clip is open on its own (read whole): it goes back
    /// as it was, already on the GPU, when the grid comes back.
    pub(in crate::viewer) held_tile: Option<Box<Character>>,
}

impl Entry {
    /// A load's outcome: the character (and what sorting needs of it), or its error.
    pub(in crate::viewer) fn take(&mut self, loaded: crate::library::Loaded) {
        // Read again from the file: a tile kept aside is out of date.
        self.held_tile = None;
        self.state = match loaded {
            Ok(character) => {
                self.duration = character.evaluator.duration();
                self.joints = character.evaluator.rig().joint_count();
                EntryState::Ready(Box::new(character))
            }
            Err(error) => EntryState::Failed(error),
        };
    }
}

pub struct Library {
    /// Unique to this library (made by `open`): the window's GPU figures are kept per library.
    pub id: u64,
    pub entries: Vec<Entry>,
    /// Shown: names containing this, any case.
    pub filter: String,
    pub sort: SortKey,
    /// The clip opened on its own, if any.
    pub focus: Option<usize>,
    /// The entry each stage character came from, in stage order.
    pub shown: Vec<usize>,
    /// Each shown character's cell, in stage order, and the failed files' cells.
    pub tile_cells: Vec<Cell>,
    pub error_cells: Vec<(usize, Cell)>,
    /// What the folder scan could not read.
    pub skipped: Vec<String>,
    pub(in crate::viewer) loader: Option<LibraryLoader>,
    /// Set when the tiles must be laid out again (arrivals, filter, sort, focus).
    pub(in crate::viewer) dirty: bool,
    /// Set once when the last file has arrived (the window then watches them all).
    pub just_finished: bool,
}

impl Library {
    /// Finds the files under `roots` and starts loading them on `workers` threads.
    pub fn open(
        roots: &[PathBuf],
        workers: usize,
        wake: impl Fn() + Clone + Send + 'static,
    ) -> Result<Library, ScanError> {
        let found = find_motion_files(roots)?;
        let entries = found
            .files
            .iter()
            .map(|path| Entry {
                path: path.clone(),
                name: path.file_name().map_or_else(
                    || path.display().to_string(),
                    |n| n.to_string_lossy().into_owned(),
                ),
                state: EntryState::Loading,
                duration: 0.0,
                joints: 0,
                held_tile: None,
            })
            .collect();
        Ok(Library {
            id: crate::unique_id(),
            entries,
            filter: String::new(),
            sort: SortKey::Name,
            focus: None,
            shown: Vec::new(),
            tile_cells: Vec::new(),
            error_cells: Vec::new(),
            skipped: found.skipped,
            loader: Some(LibraryLoader::start(found.files, workers, wake)),
            dirty: true,
            just_finished: false,
        })
    }

    /// (finished, all) files.
    pub fn progress(&self) -> (usize, usize) {
        self.loader.as_ref().map_or(
            (self.entries.len(), self.entries.len()),
            LibraryLoader::progress,
        )
    }

    pub fn failed(&self) -> usize {
        self.entries
            .iter()
            .filter(|e| matches!(e.state, EntryState::Failed(_)))
            .count()
    }

    /// Whether `entry` passes the filter.
    pub(in crate::viewer) fn matches(&self, entry: &Entry) -> bool {
        self.filter.is_empty()
            || entry
                .name
                .to_lowercase()
                .contains(&self.filter.to_lowercase())
    }

    /// The entries shown now, in order: the focused one, or all that pass the filter, sorted.
    pub(in crate::viewer) fn visible(&self) -> Vec<usize> {
        if let Some(focus) = self.focus {
            return vec![focus];
        }
        let mut visible: Vec<usize> = (0..self.entries.len())
            .filter(|&i| self.matches(&self.entries[i]))
            .filter(|&i| !matches!(self.entries[i].state, EntryState::Loading))
            .collect();
        let entries = &self.entries;
        match self.sort {
            SortKey::Name => visible.sort_by(|&a, &b| entries[a].name.cmp(&entries[b].name)),
            SortKey::Duration => {
                visible.sort_by(|&a, &b| entries[b].duration.total_cmp(&entries[a].duration))
            }
            SortKey::Joints => visible.sort_by_key(|&i| std::cmp::Reverse(entries[i].joints)),
        }
        visible
    }

    /// Lays the tiles out again when something asked for it.
    pub fn mark_dirty(&mut self) {
        self.dirty = true;
    }

    /// Every cell of the grid in its order: the tiles', then the failed files'.
    pub fn cells(&self) -> Vec<Cell> {
        self.tile_cells
            .iter()
            .copied()
            .chain(self.error_cells.iter().map(|(_, cell)| *cell))
            .collect()
    }
}
