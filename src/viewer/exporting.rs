//! Exporting what is shown: the stage and job an export gets from the viewer, starting it on
//! its own thread, and taking in its progress and result.

use crate::export::{self, CameraSettings, ExportError, Job, TimeRange};
use crate::stage::{Character, Stage};
use crate::viewer::Viewer;
use crate::viewer::panels::export_settings::{
    CameraChoice, ExportSettings, FormatChoice, RunningExport,
};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

/// Where an export goes unless the dialog says: `<first file's stem>.<ext>` beside it (in the
/// working directory for the embedded sample).
pub(super) fn default_path(viewer: &Viewer, format: FormatChoice) -> PathBuf {
    let (dir, stem) = viewer.output_place();
    dir.join(format!("{stem}.{}", format.extension()))
}

/// The export draws on its own thread and device: it gets its own stage of the figures
/// shown, each where it stands (side by side, or in the library's cells) and posed from the
/// same data (a library tile's file holds no channel values: `Character::duplicate`).
pub(super) fn export_stage(viewer: &Viewer) -> Result<Stage, String> {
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
pub(super) fn start(viewer: &Viewer, settings: &ExportSettings) -> Result<RunningExport, String> {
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
pub(super) fn job(viewer: &Viewer, settings: &ExportSettings) -> Result<Job, String> {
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

/// The sound an export of `settings` carries: the motion's, with its offset, in a video.
fn sound_clip(viewer: &Viewer, settings: &ExportSettings) -> Option<export::SoundClip> {
    let wanted = settings.with_sound && settings.format != FormatChoice::Gif;
    let sound = viewer.playback.sound.track.clone().filter(|_| wanted)?;
    Some(export::SoundClip {
        sound,
        offset: viewer.playback.sound.offset_ms / 1000.0,
    })
}

/// Takes a finished export's result into the viewer's notice or error. Returns whether an
/// export is still running (the window keeps redrawing for its progress).
pub(super) fn poll(viewer: &mut Viewer) -> bool {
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

impl Viewer {
    /// The stage an export of what is shown draws (`export_stage`).
    pub fn export_stage(&self) -> Result<Stage, String> {
        export_stage(self)
    }

    /// The job the Export window would start with `settings` (`job`).
    pub fn export_job(&self, settings: &ExportSettings) -> Result<Job, String> {
        job(self, settings)
    }

    /// `poll` for the frame: returns whether an export is running.
    pub(super) fn poll_export(&mut self) -> bool {
        poll(self)
    }
}
