//! The library's bar above the 3D view (counts, progress, filter, sort, the way back), the
//! names under its tiles, and a tile's details on hover.

use crate::viewer::Viewer;
use crate::viewer::browsing::{cell_on_screen, focus, name_place};
use crate::viewer::documents::library_view::{EntryState, SortKey};
use egui::text::{LayoutJob, TextFormat, TextWrapping};
use egui::{Color32, RichText};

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
