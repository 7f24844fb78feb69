//! The library view: every clip under some folders as a grid of tiles on one floor, all
//! playing at once, each labelled; a filter by name, sorting by name, duration or joint count;
//! a click opens a clip on its own and "Back to library" comes back; a file that fails is a tile
//! showing its error. Files load on worker threads (`library::load`) and tiles appear as they
//! arrive. Each file's motion is held once: a character lives either in its entry or on the
//! stage, moved between them, never copied.

use std::path::PathBuf;

use egui::text::{LayoutJob, TextFormat, TextWrapping};
use egui::{Color32, RichText};

use crate::library::grid::{Cell, arrange};
use crate::library::{LibraryLoader, ScanError, find_bvh_files};
use crate::motion_file::ChannelValues;
use crate::stage::{Character, Stage};
use crate::viewer::{Framing, Shown, Viewer};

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
    held_tile: Option<Box<Character>>,
}

impl Entry {
    /// A load's outcome: the character (and what sorting needs of it), or its error.
    fn take(&mut self, loaded: crate::library::Loaded) {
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

    /// Every cell of the grid in its order: the tiles', then the failed files'.
    pub fn cells(&self) -> Vec<Cell> {
        self.tile_cells
            .iter()
            .copied()
            .chain(self.error_cells.iter().map(|(_, cell)| *cell))
            .collect()
    }
}

/// Takes in files that finished loading and lays the tiles out when needed. Returns whether
/// files are still loading.
pub fn update(viewer: &mut Viewer) -> bool {
    let Some(library) = &mut viewer.documents.library else {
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
    let Some(library) = &mut viewer.documents.library else {
        return;
    };
    let characters = std::mem::take(&mut viewer.documents.stage.characters);
    for (character, &index) in characters.into_iter().zip(&library.shown) {
        // `usize::MAX`: a tile reloaded from disk meanwhile; its old character goes.
        if let Some(entry) = library.entries.get_mut(index) {
            // The clip that was open on its own (read whole, travel and all) gives way to
            // the tile it was opened from.
            let tile = (library.focus.is_none() && character.file.values == ChannelValues::Held)
                .then(|| entry.held_tile.take())
                .flatten();
            entry.state = EntryState::Ready(tile.unwrap_or(Box::new(character)));
        }
    }
    // A clip opened on its own is read whole again: tiles hold no channel values.
    if let Some(focus) = library.focus
        && let Some(entry) = library.entries.get_mut(focus)
        && matches!(&entry.state, EntryState::Ready(c) if c.file.values == ChannelValues::LetGo)
    {
        let loaded = match crate::library::load::load_one(&entry.path, focus) {
            Ok(character) => EntryState::Ready(Box::new(character)),
            Err(error) => EntryState::Failed(error),
        };
        if let EntryState::Ready(tile) = std::mem::replace(&mut entry.state, loaded) {
            entry.held_tile = Some(tile);
        }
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
    let was_empty = viewer.documents.stage.characters.is_empty();
    viewer.documents.stage = stage;
    viewer.views.figures.clear();
    let (frames, frame_time) = viewer.longest_clip();
    viewer.playback.clock.retime(frames, frame_time);
    viewer.documents.selected = None;
    viewer.panels.curves.invalidate();
    viewer.panels.glitches.invalidate();
    viewer.panels.compare.invalidate();
    if was_empty || matches!(viewer.shown(), Shown::LibraryTile(_)) {
        viewer.views.framing = Some(Framing::Figure);
    }
}

/// Opens entry `index` on its own (a tile was clicked), or comes back to the grid (`None`).
pub fn focus(viewer: &mut Viewer, index: Option<usize>) {
    if let Some(library) = &mut viewer.documents.library {
        library.focus = index;
        library.dirty = true;
    }
    // Fixes made to a clip opened on its own belong to it: back in the grid they are gone
    // (the tile is read again from its file), and so is their history.
    viewer.documents.edits.clear();
    if index.is_some() {
        // A clip on its own is seen as any file is: the grid's front view was for rows.
        viewer.views.camera = crate::camera::OrbitCamera::default();
    }
    update(viewer);
    viewer.views.framing = Some(Framing::Figure);
    viewer.playback.clock.playing = true;
}

/// The bar above the 3D view: counts, loading progress, filter, sort, the way back.
pub fn bar(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let mut back = false;
    let Some(library) = &mut viewer.documents.library else {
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

/// Every tile's name under its figure, cut to its cell's width, and each failed file's cell
/// filled with its name and error.
pub fn labels(ui: &egui::Ui, viewer: &Viewer, rect: egui::Rect) {
    let Some(library) = &viewer.documents.library else {
        return;
    };
    if library.focus.is_some() {
        return;
    }
    let painter = ui.painter_at(rect);
    let floor = viewer.documents.stage.floor_height();
    for (cell, &entry) in library.tile_cells.iter().zip(&library.shown) {
        let Some((at, width)) = name_place(viewer, cell, floor) else {
            continue;
        };
        if width < 24.0 {
            continue;
        }
        let font = egui::FontId::proportional((width / 11.0).clamp(9.0, 14.0));
        let name = one_line(
            &library.entries[entry].name,
            font,
            Color32::from_gray(215),
            width,
        );
        let galley = painter.layout_job(name);
        painter.galley(
            at - egui::vec2(galley.size().x * 0.5, -2.0),
            galley,
            Color32::WHITE,
        );
    }
    for (entry, cell) in &library.error_cells {
        let EntryState::Failed(error) = &library.entries[*entry].state else {
            continue;
        };
        let Some(frame) = cell_on_screen(viewer, cell, floor) else {
            continue;
        };
        painter.rect_filled(frame, 4.0, Color32::from_rgba_unmultiplied(90, 20, 20, 220));
        let path = library.entries[*entry].path.display().to_string();
        let error = first_line(error.strip_prefix(&path).unwrap_or(error));
        let width = frame.width() - 8.0;
        let size = (frame.width() / 12.0).clamp(8.0, 12.0);
        let mut text = LayoutJob::default();
        text.append(
            &format!("{}\n", library.entries[*entry].name),
            0.0,
            TextFormat::simple(egui::FontId::proportional(size), Color32::WHITE),
        );
        text.append(
            error.trim_start_matches(':').trim(),
            0.0,
            TextFormat::simple(
                egui::FontId::proportional(size * 0.9),
                Color32::from_rgb(255, 170, 150),
            ),
        );
        text.wrap = TextWrapping {
            max_width: width.max(8.0),
            max_rows: 6,
            break_anywhere: true,
            overflow_character: Some('…'),
        };
        let galley = painter.layout_job(text);
        painter.galley(frame.min + egui::vec2(4.0, 4.0), galley, Color32::WHITE);
    }
}

/// `text` on one line of at most `width` points, cut with an ellipsis.
fn one_line(text: &str, font: egui::FontId, color: Color32, width: f32) -> LayoutJob {
    let mut job = LayoutJob::single_section(text.to_owned(), TextFormat::simple(font, color));
    job.wrap = TextWrapping::truncate_at_width(width);
    job
}

/// Where `cell`'s name goes on screen (its top middle) and how wide it may be.
fn name_place(viewer: &Viewer, cell: &Cell, floor: f32) -> Option<(egui::Pos2, f32)> {
    let (at, width) = cell.name_on_screen(floor, |point| {
        viewer.project(point).map(|p| glam::Vec2::new(p.x, p.y))
    })?;
    Some((egui::pos2(at.x, at.y), width))
}

/// The screen rectangle of `cell`'s figure box: what its figure fills, and where a failed
/// file shows its error.
fn cell_on_screen(viewer: &Viewer, cell: &Cell, floor: f32) -> Option<egui::Rect> {
    // Its upright face through where the figure stands: the box's depth would reach up
    // into the names of the row behind.
    let mut face = cell.figure_box(floor);
    (face.min.z, face.max.z) = (cell.stand().y, cell.stand().y);
    let corners = face.corners();
    let mut points = corners.iter().map(|&corner| viewer.project(corner));
    let first = points.next()??;
    points.try_fold(egui::Rect::from_min_max(first, first), |rect, point| {
        Some(rect.union(egui::Rect::from_min_max(point?, point?)))
    })
}

/// The hover card of entry `entry`: its name, folder and what it holds.
pub fn details(ui: &mut egui::Ui, viewer: &Viewer, index: usize) {
    let Some(library) = &viewer.documents.library else {
        return;
    };
    let entry = &library.entries[index];
    ui.label(RichText::new(&entry.name).strong());
    if let Some(folder) = entry.path.parent() {
        ui.label(RichText::new(folder.display().to_string()).small());
    }
    if let EntryState::Failed(error) = &entry.state {
        ui.label(RichText::new(error).color(Color32::from_rgb(255, 170, 150)));
        return;
    }
    let shown = library
        .shown
        .iter()
        .position(|&e| e == index)
        .and_then(|place| viewer.documents.stage.characters.get(place));
    if let Some(character) = shown {
        let evaluator = &character.evaluator;
        ui.label(format!(
            "{} frames at {:.1} fps, {:.2} s",
            evaluator.frame_count(),
            1.0 / evaluator.frame_time(),
            evaluator.duration()
        ));
        ui.label(format!(
            "{} joints; up axis {}; {} warnings",
            evaluator.rig().joint_count(),
            character.up.name(),
            character.file.warnings.len() + character.motion_notes.len()
        ));
    }
    ui.label(RichText::new("Click to open it on its own").small().weak());
}

/// Whether entry `index` can be opened on its own: it loaded.
pub fn opens(viewer: &Viewer, index: usize) -> bool {
    viewer.documents.library.as_ref().is_some_and(|library| {
        library
            .entries
            .get(index)
            .is_some_and(|entry| !matches!(entry.state, EntryState::Failed(_)))
    })
}

/// Moves the camera `pixels` (screen points, wheel-sized) through the rows: down the list
/// for positive, in a view `view_height` points high.
pub fn scroll(viewer: &mut Viewer, pixels: f32, view_height: f32) {
    let per_unit = viewer
        .views
        .camera
        .pixels_per_unit_at_target(view_height)
        .max(1e-6);
    let row_on_screen = crate::library::grid::CELL_DEPTH
        * crate::library::grid::VIEW_PITCH_DEGREES.to_radians().sin();
    crate::library::grid::scroll(&mut viewer.views.camera, pixels / per_unit / row_on_screen);
    // No further than the first and the last row.
    let cells = viewer
        .documents
        .library
        .as_ref()
        .map(Library::cells)
        .unwrap_or_default();
    if let (Some(first), Some(last)) = (cells.first(), cells.last()) {
        let target = &mut viewer.views.camera.target;
        target.z = target
            .z
            .clamp(first.stand().y, last.stand().y.max(first.stand().y));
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

/// The tile (or failed file) whose cell is under `pointer` on screen.
pub fn tile_at(viewer: &Viewer, pointer: egui::Pos2) -> Option<usize> {
    let library = viewer.documents.library.as_ref()?;
    let floor = viewer.documents.stage.floor_height();
    let tiles = library.tile_cells.iter().zip(library.shown.iter().copied());
    let failed = library
        .error_cells
        .iter()
        .map(|(entry, cell)| (cell, *entry));
    tiles.chain(failed).find_map(|(cell, entry)| {
        let frame = cell_on_screen(viewer, cell, floor)?;
        // The name below the figure belongs to the tile too.
        let (name, _) = name_place(viewer, cell, floor)?;
        let frame = frame.union(egui::Rect::from_center_size(name, egui::vec2(1.0, 28.0)));
        frame.contains(pointer).then_some(entry)
    })
}

/// Loads again the library's files among `changed` (a file edited on disk), each in its tile.
pub fn reload(viewer: &mut Viewer, changed: &[PathBuf]) {
    let Some(library) = &mut viewer.documents.library else {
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
