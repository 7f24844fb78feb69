//! The library view: every clip under some folders as a grid of tiles on one floor, all
//! playing at once, each labelled; a filter by name, sorting by name, duration or joint count;
//! a click opens a clip on its own and "Back to library" comes back; a file that fails is a tile
//! showing its error. Files load on worker threads (`library::load`) and tiles appear as they
//! arrive. Each file's motion is held once: a character lives either in its entry or on the
//! stage, moved between them, never copied.

use std::path::PathBuf;

use egui::{Align2, Color32, RichText};
use glam::Vec3;

use super::Viewer;
use crate::library::grid::{Cell, arrange};
use crate::library::{LibraryLoader, ScanError, find_bvh_files};
use crate::stage::{Character, Stage};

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
}

impl Entry {
    /// A load's outcome: the character (and what sorting needs of it), or its error.
    fn take(&mut self, loaded: crate::library::Loaded) {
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
    loader: Option<LibraryLoader>,
    /// Set when the tiles must be laid out again (arrivals, filter, sort, focus).
    dirty: bool,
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
        let found = find_bvh_files(roots)?;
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
    fn matches(&self, entry: &Entry) -> bool {
        self.filter.is_empty()
            || entry
                .name
                .to_lowercase()
                .contains(&self.filter.to_lowercase())
    }

    /// The entries shown now, in order: the focused one, or all that pass the filter, sorted.
    fn visible(&self) -> Vec<usize> {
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
}

/// Whether the library grid (not a clip opened from it) is what the window shows.
pub fn grid_shown(viewer: &Viewer) -> bool {
    viewer.library.as_ref().is_some_and(|l| l.focus.is_none())
}

/// Takes in files that finished loading and lays the tiles out when needed. Returns whether
/// files are still loading.
pub fn update(viewer: &mut Viewer) -> bool {
    let Some(library) = &mut viewer.library else {
        return false;
    };
    if let Some(loader) = &mut library.loader {
        for (index, loaded) in loader.poll() {
            library.entries[index].take(loaded);
            library.dirty = true;
        }
        if loader.finished() {
            library.loader = None;
            library.just_finished = true;
        }
    }
    let loading = library.loader.is_some();
    if library.dirty {
        library.dirty = false;
        lay_out(viewer);
    }
    loading
}

/// Moves the stage's characters back to their entries, then the visible ones onto a new
/// stage, each in its cell (or alone, focused), at one size (each in metres where its units
/// are guessed: a library mixes them).
fn lay_out(viewer: &mut Viewer) {
    let Some(library) = &mut viewer.library else {
        return;
    };
    let characters = std::mem::take(&mut viewer.stage.characters);
    for (character, &entry) in characters.into_iter().zip(&library.shown) {
        // `usize::MAX`: a tile reloaded from disk meanwhile; its old character goes.
        if let Some(entry) = library.entries.get_mut(entry) {
            entry.state = EntryState::Ready(Box::new(character));
        }
    }
    // A clip opened on its own is read whole again: tiles hold no channel values.
    if let Some(focus) = library.focus
        && let Some(entry) = library.entries.get_mut(focus)
        && matches!(&entry.state, EntryState::Ready(c) if c.file.motion_dropped)
    {
        entry.state = match crate::library::load::load_one(&entry.path, focus) {
            Ok(character) => EntryState::Ready(Box::new(character)),
            Err(error) => EntryState::Failed(error),
        };
    }
    let visible = library.visible();
    let mut shown = Vec::new();
    let mut on_stage = Vec::new();
    let mut failed = Vec::new();
    for &index in &visible {
        let entry = &mut library.entries[index];
        match std::mem::replace(&mut entry.state, EntryState::OnStage) {
            EntryState::Ready(character) => {
                shown.push(index);
                on_stage.push(*character);
            }
            other => {
                if let EntryState::Failed(_) = other {
                    failed.push(index);
                }
                entry.state = other;
            }
        }
    }
    let mut stage = Stage::new(on_stage);
    library.tile_cells.clear();
    library.error_cells.clear();
    if library.focus.is_none() {
        let cells = arrange(&mut stage, failed.len());
        library.tile_cells = cells[..shown.len()].to_vec();
        library.error_cells = failed
            .iter()
            .copied()
            .zip(cells[shown.len()..].iter().copied())
            .collect();
    } else {
        stage.match_sizes(true);
    }
    library.shown = shown;
    let was_empty = viewer.stage.characters.is_empty();
    viewer.stage = stage;
    let (frames, frame_time) = viewer.longest_clip();
    viewer.clock.retime(frames, frame_time);
    viewer.selected = None;
    viewer.curves.invalidate();
    viewer.glitches.invalidate();
    viewer.compare.invalidate();
    if was_empty || viewer.library.as_ref().is_some_and(|l| l.focus.is_some()) {
        viewer.fit_requested = true;
    }
}

/// Opens entry `index` on its own (a tile was clicked), or comes back to the grid (`None`).
pub fn focus(viewer: &mut Viewer, index: Option<usize>) {
    if let Some(library) = &mut viewer.library {
        library.focus = index;
        library.dirty = true;
    }
    update(viewer);
    viewer.fit_requested = true;
    viewer.clock.playing = true;
}

/// The bar above the 3D view: counts, loading progress, filter, sort, the way back.
pub fn bar(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let mut back = false;
    let Some(library) = &mut viewer.library else {
        return;
    };
    ui.horizontal_wrapped(|ui| {
        if let Some(focus) = library.focus {
            back = ui
                .button("Back to library")
                .on_hover_text("Back to every clip (Backspace)")
                .clicked();
            ui.label(RichText::new(&library.entries[focus].name).strong());
            return;
        }
        let (done, all) = library.progress();
        ui.label(RichText::new(format!("Library: {all} clips")).strong());
        if done < all {
            ui.add(
                egui::ProgressBar::new(done as f32 / all.max(1) as f32)
                    .desired_width(160.0)
                    .text(format!("loading {done} / {all}")),
            );
        }
        let failed = library.failed();
        if failed > 0 {
            ui.label(
                RichText::new(format!("{failed} failed")).color(Color32::from_rgb(255, 120, 100)),
            );
        }
        ui.separator();
        ui.label("Filter");
        let filter = ui.add(
            egui::TextEdit::singleline(&mut library.filter)
                .hint_text("name")
                .desired_width(160.0),
        );
        if filter.changed() {
            library.dirty = true;
        }
        ui.label(format!(
            "{} shown",
            library.shown.len() + library.error_cells.len()
        ));
        ui.separator();
        ui.label("Sort");
        for (key, name) in [
            (SortKey::Name, "Name"),
            (SortKey::Duration, "Duration"),
            (SortKey::Joints, "Joint count"),
        ] {
            if ui.selectable_value(&mut library.sort, key, name).changed() {
                library.dirty = true;
            }
        }
    });
    if back {
        focus(viewer, None);
    }
}

/// Labels under the tiles big enough on screen to hold one, and the failed files' errors.
pub fn labels(ui: &egui::Ui, viewer: &Viewer, rect: egui::Rect) {
    let Some(library) = &viewer.library else {
        return;
    };
    if library.focus.is_some() {
        return;
    }
    let painter = ui.painter_at(rect);
    let floor = viewer.stage.floor_height();
    let front = |cell: &Cell| {
        let (a, b) = (
            Vec3::new(cell.min.x, floor, cell.min.y + cell.size.y),
            Vec3::new(cell.min.x + cell.size.x, floor, cell.min.y + cell.size.y),
        );
        Some((viewer.project(a)?, viewer.project(b)?))
    };
    for (cell, &entry) in library.tile_cells.iter().zip(&library.shown) {
        if let Some((a, b)) = front(cell)
            && a.distance(b) > 48.0
        {
            painter.text(
                a.lerp(b, 0.5) + egui::vec2(0.0, 4.0),
                Align2::CENTER_TOP,
                &library.entries[entry].name,
                egui::FontId::proportional(11.0),
                Color32::from_gray(215),
            );
        }
    }
    for (entry, cell) in &library.error_cells {
        let EntryState::Failed(error) = &library.entries[*entry].state else {
            continue;
        };
        let center = Vec3::new(cell.center().x, floor, cell.center().y);
        if let Some(at) = viewer.project(center) {
            let path = library.entries[*entry].path.display().to_string();
            let error = first_line(error.strip_prefix(&path).unwrap_or(error));
            let text = format!(
                "{}\n{}",
                library.entries[*entry].name,
                error.trim_start_matches(':')
            );
            let galley = painter.layout_no_wrap(
                text,
                egui::FontId::proportional(10.0),
                Color32::from_rgb(255, 170, 150),
            );
            let frame = egui::Rect::from_center_size(at, galley.size() + egui::vec2(12.0, 8.0));
            painter.rect_filled(frame, 4.0, Color32::from_rgba_unmultiplied(90, 20, 20, 210));
            painter.galley(frame.min + egui::vec2(6.0, 4.0), galley, Color32::WHITE);
        }
    }
}

fn first_line(error: &str) -> String {
    error
        .lines()
        .next()
        .unwrap_or(error)
        .chars()
        .map(|c| {
            if c == '\u{FFFD}' || c.is_control() {
                '?'
            } else {
                c
            }
        })
        .collect()
}

/// The tile under `pointer`: the nearest tile centre on screen within its cell's size.
pub fn tile_at(viewer: &Viewer, pointer: egui::Pos2) -> Option<usize> {
    let library = viewer.library.as_ref()?;
    let floor = viewer.stage.floor_height();
    let mut best: Option<(usize, f32)> = None;
    for (index, (cell, character)) in library
        .tile_cells
        .iter()
        .zip(&viewer.stage.characters)
        .enumerate()
    {
        let middle = Vec3::new(
            cell.center().x,
            floor + character.figure_size.y * 0.5,
            cell.center().y,
        );
        let (Some(at), Some(edge)) = (
            viewer.project(middle),
            viewer.project(middle + Vec3::X * cell.size.x * 0.5),
        ) else {
            continue;
        };
        let distance = at.distance(pointer);
        let reach = at.distance(edge).max(12.0) * 1.2;
        if distance < reach && best.is_none_or(|(_, d)| distance < d) {
            best = Some((library.shown[index], distance));
        }
    }
    best.map(|(entry, _)| entry)
}

/// Loads again the library's files among `changed` (a file edited on disk), each in its tile.
pub fn reload(viewer: &mut Viewer, changed: &[PathBuf]) {
    let Some(library) = &mut viewer.library else {
        return;
    };
    // The watcher may name a file by another path (a link, `..`); only a file of the same
    // name is worth resolving, so a change costs no system call per tile.
    let same = |a: &PathBuf, b: &PathBuf| {
        a == b || (a.file_name() == b.file_name() && a.canonicalize().ok() == b.canonicalize().ok())
    };
    let mut any = false;
    for index in 0..library.entries.len() {
        if !changed
            .iter()
            .any(|c| same(c, &library.entries[index].path))
        {
            continue;
        }
        // The old character may be on the stage: lay out without it first.
        any = true;
        let path = &library.entries[index].path;
        let loaded = if library.focus == Some(index) {
            crate::library::load::load_one(path, index)
        } else {
            crate::library::load::load_tile(path, index)
        };
        let entry = &mut library.entries[index];
        let was_on_stage = matches!(entry.state, EntryState::OnStage);
        entry.take(loaded);
        if was_on_stage {
            // Its stale copy on the stage must not go back into the entry.
            if let Some(place) = library.shown.iter().position(|&e| e == index) {
                library.shown[place] = usize::MAX;
            }
        }
    }
    if any {
        library.dirty = true;
        update(viewer);
    }
}
