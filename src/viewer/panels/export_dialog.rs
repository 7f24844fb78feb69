//! Export… in the viewer: format, range, frame rate, size and camera chosen in a window; the
//! export then runs on a background thread (its own GPU device, through `export::run`, the
//! same pipeline as `kinema render -o clip.mp4`) with a progress bar and Cancel, while the
//! viewer stays responsive. The result (the path, or what went wrong) is shown when done.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

use crate::export::{self, CameraSettings, ExportError, Exported, Format, Job, TimeRange};
use crate::stage::{Character, Stage};

use crate::viewer::Viewer;

/// What the dialog's controls hold.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportSettings {
    pub format: FormatChoice,
    /// `None`: the whole clip; else start and end seconds.
    pub range: Option<(f64, f64)>,
    /// `None`: the format's default for the motion's rate.
    pub fps: Option<f64>,
    pub size: (u32, u32),
    pub camera: CameraChoice,
    pub turntable_degrees_per_second: f32,
    /// Where it goes; empty: beside the first file, named after it.
    pub path: String,
    /// Put the motion's sound in an MP4 or WebM, when it has one.
    pub with_sound: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FormatChoice {
    Mp4,
    Webm,
    Gif,
}

impl FormatChoice {
    pub const ALL: [FormatChoice; 3] = [FormatChoice::Mp4, FormatChoice::Webm, FormatChoice::Gif];

    pub fn name(self) -> &'static str {
        match self {
            FormatChoice::Mp4 => "MP4 (H.264)",
            FormatChoice::Webm => "WebM",
            FormatChoice::Gif => "GIF",
        }
    }

    fn extension(self) -> &'static str {
        match self {
            FormatChoice::Mp4 => "mp4",
            FormatChoice::Webm => "webm",
            FormatChoice::Gif => "gif",
        }
    }

    fn format(self) -> Format {
        match self {
            FormatChoice::Mp4 => Format::Mp4,
            FormatChoice::Webm => Format::Webm,
            FormatChoice::Gif => Format::Gif,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraChoice {
    /// The 3D view's camera as it is now.
    CurrentView,
    Turntable,
    Follow,
}

impl Default for ExportSettings {
    fn default() -> ExportSettings {
        ExportSettings {
            format: FormatChoice::Mp4,
            range: None,
            fps: None,
            size: (1280, 720),
            camera: CameraChoice::CurrentView,
            turntable_degrees_per_second: 30.0,
            path: String::new(),
            with_sound: true,
        }
    }
}

/// An export running on its own thread.
pub struct RunningExport {
    pub path: PathBuf,
    done: Arc<AtomicUsize>,
    total: Arc<AtomicUsize>,
    cancel: Arc<AtomicBool>,
    result: mpsc::Receiver<Result<Exported, ExportError>>,
}

impl RunningExport {
    /// Frames written and frames in all.
    pub fn progress(&self) -> (usize, usize) {
        (
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
        )
    }

    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// The result once the thread is done, without waiting.
    pub fn poll(&self) -> Option<Result<Exported, ExportError>> {
        match self.result.try_recv() {
            Ok(result) => Some(result),
            Err(mpsc::TryRecvError::Empty) => None,
            Err(mpsc::TryRecvError::Disconnected) => Some(Err(ExportError::EncoderStopped)),
        }
    }
}

/// Where an export goes unless the dialog says: `<first file's stem>.<ext>` beside it (in the
/// working directory for the embedded sample).
pub fn default_path(viewer: &Viewer, format: FormatChoice) -> PathBuf {
    let (dir, stem) = viewer.output_place();
    dir.join(format!("{stem}.{}", format.extension()))
}

/// The export draws on its own thread and device: it gets its own stage of the figures
/// shown, each where it stands (side by side, or in the library's cells) and posed from the
/// same data (a library tile's file holds no channel values: `Character::duplicate`).
pub fn export_stage(viewer: &Viewer) -> Result<Stage, String> {
    let shown = &viewer.documents.stage.characters;
    if shown.is_empty() {
        return Err("nothing to export: no motion is open".into());
    }
    let mut stage = Stage::new(shown.iter().map(Character::duplicate).collect());
    for (copy, character) in stage.characters.iter_mut().zip(shown) {
        copy.placement = character.placement;
    }
    Ok(stage)
}

/// Starts exporting what the viewer shows with `settings`.
pub fn start(viewer: &Viewer, settings: &ExportSettings) -> Result<RunningExport, String> {
    let job = job(viewer, settings)?;
    let path = job.path.clone();
    let done = Arc::new(AtomicUsize::new(0));
    let total = Arc::new(AtomicUsize::new(0));
    let cancel = Arc::new(AtomicBool::new(false));
    let (sender, result) = mpsc::channel();
    let (thread_done, thread_total, thread_cancel) =
        (Arc::clone(&done), Arc::clone(&total), Arc::clone(&cancel));
    std::thread::spawn(move || {
        let outcome = export::run(
            job,
            |frames_done, frames_total| {
                thread_done.store(frames_done, Ordering::Relaxed);
                thread_total.store(frames_total, Ordering::Relaxed);
            },
            &thread_cancel,
        );
        // The viewer may have closed; then nobody waits for the result.
        let _ = sender.send(outcome);
    });
    Ok(RunningExport {
        path,
        done,
        total,
        cancel,
        result,
    })
}

/// The export of what the viewer shows with `settings`: its stage, camera and range, posed
/// where the window poses them.
pub fn job(viewer: &Viewer, settings: &ExportSettings) -> Result<Job, String> {
    let path = if settings.path.trim().is_empty() {
        default_path(viewer, settings.format)
    } else {
        PathBuf::from(settings.path.trim())
    };
    let stage = export_stage(viewer)?;
    let (start, end) = settings.range.unwrap_or((0.0, stage.duration()));
    // The last frame is included: the range ends just after it.
    let range = TimeRange::new(start, end + 1e-6).map_err(|e| e.to_string())?;
    let frame_time = viewer.playback.clock.frame_time();
    let format = settings.format.format();
    let fps = settings
        .fps
        .unwrap_or_else(|| format.default_fps(frame_time));
    let camera = match settings.camera {
        // The view as it is, following the root where the view follows it now.
        CameraChoice::CurrentView => CameraSettings {
            yaw_degrees: viewer.views.camera.yaw.to_degrees(),
            pitch_degrees: viewer.views.camera.pitch.to_degrees(),
            orthographic: viewer.views.camera.orthographic,
            distance: Some(viewer.views.camera.distance),
            target: (!viewer.follows_root()).then_some(viewer.views.camera.target),
            follow_smoothing: viewer
                .follows_root()
                .then_some(crate::export::AUTOMATIC_FOLLOW_SMOOTHING),
            ..CameraSettings::default()
        },
        CameraChoice::Turntable => CameraSettings {
            yaw_degrees: viewer.views.camera.yaw.to_degrees(),
            pitch_degrees: viewer.views.camera.pitch.to_degrees(),
            orthographic: viewer.views.camera.orthographic,
            turntable_degrees_per_second: Some(settings.turntable_degrees_per_second),
            ..CameraSettings::default()
        },
        CameraChoice::Follow => CameraSettings {
            yaw_degrees: viewer.views.camera.yaw.to_degrees(),
            pitch_degrees: viewer.views.camera.pitch.to_degrees(),
            orthographic: viewer.views.camera.orthographic,
            follow_smoothing: Some(0.5),
            ..CameraSettings::default()
        },
    };
    let mut options = viewer.stage_options();
    options.selected = None;
    Ok(Job {
        camera,
        fps,
        size: settings.size,
        // Posed where the window poses them, by the same rule.
        fk_on_gpu: viewer.posing().on_gpu(),
        sound: sound_clip(viewer, settings),
        ..Job::new(stage, options, range, format, path)
    })
}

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

/// The sound an export of `settings` carries: the motion's, with its offset, in a video.
fn sound_clip(viewer: &Viewer, settings: &ExportSettings) -> Option<export::SoundClip> {
    let wanted = settings.with_sound && settings.format != FormatChoice::Gif;
    let sound = viewer.playback.sound.track.clone().filter(|_| wanted)?;
    Some(export::SoundClip {
        sound,
        offset: viewer.playback.sound.offset_ms / 1000.0,
    })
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

/// Takes a finished export's result into the viewer's notice or error. Returns whether an
/// export is still running (the window keeps redrawing for its progress).
pub fn poll(viewer: &mut Viewer) -> bool {
    let Some(running) = &viewer.panels.export else {
        return false;
    };
    let Some(result) = running.poll() else {
        return true;
    };
    match result {
        Ok(exported) => {
            viewer.panels.notice = Some(format!(
                "Exported {} ({} frames)",
                exported.path.display(),
                exported.frames
            ));
            viewer.panels.export_open = false;
        }
        Err(ExportError::Cancelled) => {
            viewer.panels.notice = Some("Export cancelled; nothing written.".into())
        }
        Err(error) => viewer.panels.error = Some(format!("export: {error}")),
    }
    viewer.panels.export = None;
    false
}
