//! Browsing a library (`kinema DIR`): its files taken in as they load and laid out as
//! tiles on the stage, a tile opened on its own and back, the rows scrolled, the tile under
//! the pointer, files reloaded in their tiles.

use crate::library::grid::{Cell, arrange};
use crate::motion_file::ChannelValues;
use crate::stage::Stage;
use crate::viewer::documents::library_view::{EntryState, Library};
use crate::viewer::{Framing, Shown, Viewer};
use std::path::PathBuf;

/// Takes in files that finished loading and lays the tiles out when needed. Returns whether
/// files are still loading.
pub(super) fn update(viewer: &mut Viewer) -> bool {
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
pub(super) fn lay_out(viewer: &mut Viewer) {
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
pub(super) fn focus(viewer: &mut Viewer, index: Option<usize>) {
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

/// Where `cell`'s name goes on screen (its top middle) and how wide it may be.
pub(super) fn name_place(viewer: &Viewer, cell: &Cell, floor: f32) -> Option<(egui::Pos2, f32)> {
    let (at, width) = cell.name_on_screen(floor, |point| {
        viewer.project(point).map(|p| glam::Vec2::new(p.x, p.y))
    })?;
    Some((egui::pos2(at.x, at.y), width))
}

/// The screen rectangle of `cell`'s figure box: what its figure fills, and where a failed
/// file shows its error.
pub(super) fn cell_on_screen(viewer: &Viewer, cell: &Cell, floor: f32) -> Option<egui::Rect> {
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

/// Whether entry `index` can be opened on its own: it loaded.
pub(super) fn opens(viewer: &Viewer, index: usize) -> bool {
    viewer.documents.library.as_ref().is_some_and(|library| {
        library
            .entries
            .get(index)
            .is_some_and(|entry| !matches!(entry.state, EntryState::Failed(_)))
    })
}

/// Moves the camera `pixels` (screen points, wheel-sized) through the rows: down the list
/// for positive, in a view `view_height` points high.
pub(super) fn scroll(viewer: &mut Viewer, pixels: f32, view_height: f32) {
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

/// The tile (or failed file) whose cell is under `pointer` on screen.
pub(super) fn tile_at(viewer: &Viewer, pointer: egui::Pos2) -> Option<usize> {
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
pub(super) fn reload(viewer: &mut Viewer, changed: &[PathBuf]) {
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

impl Viewer {
    /// `update` for the frame: returns whether files are still loading.
    pub(super) fn update_library(&mut self) -> bool {
        update(self)
    }
}
