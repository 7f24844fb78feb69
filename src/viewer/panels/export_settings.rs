//! The Export window's settings (format, range, frame rate, size, camera, sound) and the
//! export running in the background.

use crate::export::{ExportError, Exported, Format};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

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

    pub(in crate::viewer) fn extension(self) -> &'static str {
        match self {
            FormatChoice::Mp4 => "mp4",
            FormatChoice::Webm => "webm",
            FormatChoice::Gif => "gif",
        }
    }

    pub(in crate::viewer) fn format(self) -> Format {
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
    pub(in crate::viewer) done: Arc<AtomicUsize>,
    pub(in crate::viewer) total: Arc<AtomicUsize>,
    pub(in crate::viewer) cancel: Arc<AtomicBool>,
    pub(in crate::viewer) result: mpsc::Receiver<Result<Exported, ExportError>>,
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
