//! Export… in the viewer: format, range, frame rate, size and camera chosen in a window; the
//! export then runs on a background thread (its own GPU device, through `export::run`, the
//! same pipeline as `kinema render -o clip.mp4`) with a progress bar and Cancel, while the
//! viewer stays responsive. The result (the path, or what went wrong) is shown when done.

use crate::viewer::Viewer;
use crate::viewer::exporting::{default_path, start};
use crate::viewer::panels::export_settings::{CameraChoice, ExportSettings, FormatChoice};

/// The Sound row, when the motion has a sound: whether the video carries it.
fn sound_row(ui: &mut egui::Ui, settings: &mut ExportSettings, track: &crate::sound::Sound) {
    ui.label("Sound");
    ui.add_enabled(
        settings.format != FormatChoice::Gif,
        egui::Checkbox::new(&mut settings.with_sound, track.name()),
    )
    .on_hover_text("The exported range's sound, with the offset set under the timeline")
    .on_disabled_hover_text("A GIF has no sound");
    ui.end_row();
}

/// The Export window: its controls while idle, progress and Cancel while running.
pub fn window(ctx: &egui::Context, viewer: &mut Viewer) {
    if !viewer.panels.export_open && viewer.panels.export.is_none() {
        return;
    }
    let mut open = true;
    egui::Window::new("Export")
        .open(&mut open)
        .resizable(false)
        .collapsible(false)
        .show(ctx, |ui| {
            if let Some(running) = &viewer.panels.export {
                let (done, total) = running.progress();
                ui.label(format!("Exporting {}", running.path.display()));
                let fraction = if total == 0 {
                    0.0
                } else {
                    done as f32 / total as f32
                };
                ui.add(egui::ProgressBar::new(fraction).text(format!("{done} / {total} frames")));
                if ui.button("Cancel").clicked() {
                    running.cancel();
                }
                return;
            }
            controls(ui, viewer);
        });
    if !open {
        viewer.panels.export_open = false;
        if let Some(running) = &viewer.panels.export {
            running.cancel();
        }
    }
}

fn controls(ui: &mut egui::Ui, viewer: &mut Viewer) {
    let duration = viewer.documents.stage.duration();
    let hint = default_path(viewer, viewer.panels.export_settings.format)
        .display()
        .to_string();
    let loop_range = viewer.playback.clock.range();
    let sound = viewer.playback.sound.track.clone();
    let settings = &mut viewer.panels.export_settings;
    egui::Grid::new("export settings")
        .num_columns(2)
        .show(ui, |ui| {
            ui.label("Format");
            ui.horizontal(|ui| {
                for format in FormatChoice::ALL {
                    ui.selectable_value(&mut settings.format, format, format.name());
                }
            });
            ui.end_row();

            ui.label("Range");
            ui.horizontal(|ui| {
                let mut whole = settings.range.is_none();
                if ui.radio_value(&mut whole, true, "Whole clip").clicked() {
                    settings.range = None;
                }
                let on_loop = loop_range.is_some() && settings.range == loop_range;
                if ui
                    .add_enabled(
                        loop_range.is_some(),
                        egui::RadioButton::new(on_loop, "A–B loop"),
                    )
                    .on_hover_text("The range the timeline loops (A and B keys)")
                    .on_disabled_hover_text(
                        "No A–B loop is set (A and B keys, or drag in the curves)",
                    )
                    .clicked()
                {
                    settings.range = loop_range;
                }
                let custom = !whole && !on_loop;
                if ui.radio(custom, "From").clicked() && settings.range.is_none() {
                    settings.range = Some((0.0, duration));
                }
                if let Some((start, end)) = &mut settings.range {
                    ui.add(
                        egui::DragValue::new(start)
                            .range(0.0..=duration)
                            .speed(0.05)
                            .suffix(" s"),
                    );
                    ui.label("to");
                    ui.add(
                        egui::DragValue::new(end)
                            .range(0.0..=duration)
                            .speed(0.05)
                            .suffix(" s"),
                    );
                }
            });
            ui.end_row();

            ui.label("Frame rate");
            ui.horizontal(|ui| {
                let mut own = settings.fps.is_none();
                if ui
                    .checkbox(&mut own, "The motion's (at most 60, GIF 30)")
                    .changed()
                {
                    settings.fps = if own { None } else { Some(30.0) };
                }
                if let Some(fps) = &mut settings.fps {
                    ui.add(egui::DragValue::new(fps).range(1.0..=240.0).suffix(" fps"));
                }
            });
            ui.end_row();

            ui.label("Size");
            ui.horizontal(|ui| {
                ui.add(egui::DragValue::new(&mut settings.size.0).range(16..=7680));
                ui.label("×");
                ui.add(egui::DragValue::new(&mut settings.size.1).range(16..=4320));
            });
            ui.end_row();

            ui.label("Camera");
            ui.horizontal(|ui| {
                ui.selectable_value(
                    &mut settings.camera,
                    CameraChoice::CurrentView,
                    "Current view",
                );
                ui.selectable_value(&mut settings.camera, CameraChoice::Turntable, "Turntable");
                ui.selectable_value(&mut settings.camera, CameraChoice::Follow, "Follow root");
                if settings.camera == CameraChoice::Turntable {
                    ui.add(
                        egui::DragValue::new(&mut settings.turntable_degrees_per_second)
                            .range(-360.0..=360.0)
                            .suffix(" °/s"),
                    );
                }
            });
            ui.end_row();

            if let Some(track) = &sound {
                sound_row(ui, settings, track);
            }

            ui.label("File");
            ui.add(
                egui::TextEdit::singleline(&mut settings.path)
                    .hint_text(hint)
                    .desired_width(320.0),
            );
            ui.end_row();
        });
    if ui.button("Start export").clicked() {
        match start(viewer, &viewer.panels.export_settings.clone()) {
            Ok(running) => viewer.panels.export = Some(running),
            Err(error) => viewer.panels.error = Some(format!("export: {error}")),
        }
    }
}
