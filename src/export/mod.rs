//! Exporting a motion as a video, a GIF or numbered PNGs: `kinema render -o clip.mp4` now,
//! the viewer's Export dialog later (`run` on a background thread; `progress` and `cancel`
//! are its hooks).
//!
//! How it works: frame k shows motion time `start + k / fps`, so the clip lasts as long as the
//! motion at any fps. Every frame goes through `Headless`, and so through `stage::draw_data`,
//! the one frame path. A ring of readback buffers keeps several frames in flight: while the
//! GPU draws frame N+1 the CPU maps and reads frame N, and an encoder thread, fed through a
//! short bounded channel, encodes the frames before it, so an export runs at the speed of its
//! slowest stage. Output is written under a hidden name beside the file and renamed when it
//! is complete; a failed or cancelled export leaves nothing.

mod camera_path;
pub mod ffmpeg;
mod framing;
pub mod gif;
mod output;
mod png_sequence;

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

pub use camera_path::{CameraPath, Follow, fit_for_every_yaw, smoothed};
pub use framing::{AUTOMATIC_FOLLOW_SMOOTHING, CameraSettings, RootTrack};

use crate::headless::Headless;
use crate::render::offscreen::{Image, OffscreenError, Readback};
use crate::render::text::Label;
use crate::render::{AdapterPreference, GpuError};
use crate::stage::{Stage, StageOptions};

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("{}: unknown output format: use .mp4, .webm, .gif or .png", path.display())]
    UnknownFormat { path: PathBuf },
    #[error("the range from {start} s to {end} s is empty: the end must come after the start")]
    EmptyRange { start: f64, end: f64 },
    #[error("the frame rate must be a positive number of frames per second, not {0}")]
    BadFps(f64),
    #[error(
        "a GIF plays at most {max} fps ({asked} asked): its frame delays are whole centiseconds, and players slow down delays under 2 cs",
        max = gif::MAX_FPS
    )]
    GifFps { asked: f64 },
    #[error(
        "cannot find ffmpeg ({looked}), which writes MP4 and WebM: install it (Debian and Ubuntu: `apt-get install ffmpeg`, package `ffmpeg`) or set {} to its path",
        ffmpeg::FFMPEG_VARIABLE
    )]
    FfmpegMissing { looked: String },
    // The I/O errors are part of the message, not a `source`: anyhow's `{:#}` would show them
    // twice.
    #[error("cannot run {}: {error}", path.display())]
    FfmpegStart {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("ffmpeg failed ({status}):\n{stderr}")]
    Ffmpeg { status: String, stderr: String },
    #[error("cannot write {}: {error}", path.display())]
    Output {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("cannot encode the GIF: {0}")]
    Gif(String),
    #[error(transparent)]
    Render(#[from] OffscreenError),
    #[error(transparent)]
    Setup(#[from] GpuError),
    #[error(
        "MP4 and GIF have no transparency: use .webm (VP9 with alpha) or .png for a transparent background"
    )]
    NoAlpha,
    #[error("the encoder stopped unexpectedly")]
    EncoderStopped,
    #[error("cancelled")]
    Cancelled,
}

impl From<::gif::EncodingError> for ExportError {
    fn from(error: ::gif::EncodingError) -> ExportError {
        ExportError::Gif(error.to_string())
    }
}

/// What an export writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// H.264 in MP4, through ffmpeg.
    Mp4,
    /// VP9 in WebM, through ffmpeg.
    Webm,
    /// An animated GIF, natively.
    Gif,
    /// `frame_NNNNN.png` files in a directory, numbered from `first_number`.
    PngSequence { first_number: usize },
}

impl Format {
    /// The video format an output's extension names (`.mp4`, `.webm`, `.gif`, any case).
    pub fn for_path(path: &Path) -> Result<Format, ExportError> {
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match extension.as_deref() {
            Some("mp4") => Ok(Format::Mp4),
            Some("webm") => Ok(Format::Webm),
            Some("gif") => Ok(Format::Gif),
            _ => Err(ExportError::UnknownFormat {
                path: path.to_owned(),
            }),
        }
    }

    /// The image size frames are rendered at for `size`: H.264 and VP9 in yuv420p halve the
    /// colour resolution, so their sizes are rounded down to even numbers.
    pub fn frame_size(self, (width, height): (u32, u32)) -> (u32, u32) {
        match self {
            Format::Mp4 | Format::Webm => ((width & !1).max(2), (height & !1).max(2)),
            Format::Gif | Format::PngSequence { .. } => (width.max(1), height.max(1)),
        }
    }

    /// The frame rate used unless one is asked for, for a motion of `frame_time` seconds per
    /// frame: a PNG sequence writes every motion frame; a video plays at the motion's rate,
    /// rounded to a whole number when within 0.1% of one (a frame time written as 0.008333 s
    /// means 120 fps), at most 60 (30 for a GIF, whose size grows with every frame).
    pub fn default_fps(self, frame_time: f64) -> f64 {
        let rate = 1.0 / frame_time.max(1e-6);
        let cap = match self {
            Format::PngSequence { .. } => return rate,
            Format::Gif => 30.0,
            Format::Mp4 | Format::Webm => 60.0,
        };
        let whole = rate.round();
        let rate = if (rate - whole).abs() <= whole * 1e-3 {
            whole
        } else {
            rate
        };
        rate.min(cap)
    }
}

/// Motion time from `start` to `end` (excluded), seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeRange {
    pub start: f64,
    pub end: f64,
}

impl TimeRange {
    pub fn new(start: f64, end: f64) -> Result<TimeRange, ExportError> {
        if start.is_finite() && end.is_finite() && end > start {
            Ok(TimeRange { start, end })
        } else {
            Err(ExportError::EmptyRange { start, end })
        }
    }

    /// The motion time of every frame at `fps`: as many frames as the range lasts (at least
    /// one), frame k at `start + k / fps`.
    pub fn frame_times(&self, fps: f64) -> Vec<f64> {
        let count = ((self.end - self.start) * fps).round().max(1.0) as usize;
        (0..count).map(|k| self.start + k as f64 / fps).collect()
    }
}

/// Everything an export needs; `run` renders it.
pub struct Job {
    pub stage: Stage,
    pub options: StageOptions,
    pub camera: CameraSettings,
    pub range: TimeRange,
    pub fps: f64,
    /// Width and height in pixels (see `Format::frame_size`).
    pub size: (u32, u32),
    /// 1, or 4 for MSAA where the GPU supports it.
    pub samples: u32,
    pub adapter: AdapterPreference,
    pub format: Format,
    /// The file (for a PNG sequence, the directory).
    pub path: PathBuf,
    /// Text painted over each frame (`kinema render --label`).
    pub label: Option<LabelText>,
    /// Pose the figures and build their instances on the GPU (`--fk gpu`).
    pub fk_on_gpu: bool,
    /// The sound muxed into an MP4 or WebM (a GIF and PNGs have none).
    pub sound: Option<SoundClip>,
}

impl Job {
    /// An export of `stage` over `range` to `path` with what most exports take: the default
    /// camera, 30 frames a second, 1280×720, 4× MSAA on a hardware adapter, no label, FK on
    /// the CPU and no sound. A caller names what differs: `Job { fps, ..Job::new(…) }`.
    pub fn new(
        stage: Stage,
        options: StageOptions,
        range: TimeRange,
        format: Format,
        path: PathBuf,
    ) -> Job {
        Job {
            stage,
            options,
            camera: CameraSettings::default(),
            range,
            fps: 30.0,
            size: (1280, 720),
            samples: 4,
            adapter: AdapterPreference::Hardware,
            format,
            path,
            label: None,
            fk_on_gpu: false,
            sound: None,
        }
    }
}

/// A sound to put in a video: the exported range's part of it, padded with silence or cut
/// so it lasts exactly as long as the video.
#[derive(Clone, Debug)]
pub struct SoundClip {
    pub sound: std::sync::Arc<crate::sound::Sound>,
    /// Where the motion's time 0 is in the sound, seconds.
    pub offset: f64,
}

/// A finished export.
#[derive(Clone, Debug)]
pub struct Exported {
    pub path: PathBuf,
    pub frames: usize,
    /// The adapter it rendered on, in one line.
    pub gpu: String,
}

/// The frames to render: when each is and where the camera is for it.
pub struct Shot {
    pub times: Vec<f64>,
    pub camera: CameraPath,
    pub label: Option<LabelText>,
}

/// A frame's label from the motion time it shows.
pub type LabelText = Box<dyn Fn(f64) -> Label + Send>;

impl Shot {
    /// Frames of `range` at `fps`, the camera framed for `headless`'s image.
    pub fn plan(headless: &Headless, camera: &CameraSettings, range: TimeRange, fps: f64) -> Shot {
        let times = range.frame_times(fps);
        let aspect = headless.width() as f32 / headless.height().max(1) as f32;
        let camera = framing::plan(&headless.stage, &headless.options, camera, &times, aspect);
        Shot {
            times,
            camera,
            label: None,
        }
    }

    /// Points `headless`'s camera and label at the frame showing `time`.
    fn aim(&self, headless: &mut Headless, track: &mut RootTrack, time: f64) {
        headless.camera = track.camera(&self.camera, &headless.stage, &headless.options, time);
        headless.label = self.label.as_ref().map(|label| label(time));
    }
}

/// Where encoded frames go: a file format's encoder, or the benchmark's in-memory one.
pub trait FrameSink: Send {
    fn frame(&mut self, image: &Image) -> Result<(), ExportError>;
    /// Completes the output after the last frame. A sink dropped without it was cancelled
    /// or failed, and cleans up.
    fn finish(self: Box<Self>) -> Result<(), ExportError>;
}

/// How frames move from the GPU to the sink.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pipelining {
    /// Several frames in flight, the sink on its own thread (what exports use).
    Overlapped,
    /// Render, wait, read, encode, then the next frame: the benchmark's baseline.
    Sequential,
}

/// Readback buffers in flight: one being drawn into, one being read, one spare so the GPU
/// never waits for the CPU to return a buffer.
const READBACKS: usize = 3;

/// Frames waiting for the encoder: enough to absorb an uneven encode, few enough that
/// memory stays small at any size.
const QUEUED_FRAMES: usize = 2;

/// Frames sampled across the clip to train a GIF's palette.
const PALETTE_SAMPLES: usize = 8;

/// Renders `job`, calling `progress(done, total)` after each frame, until done or `cancel` is
/// set (then `ExportError::Cancelled`, and nothing is written).
pub fn run(
    job: Job,
    progress: impl Fn(usize, usize),
    cancel: &AtomicBool,
) -> Result<Exported, ExportError> {
    let Job {
        stage,
        options,
        camera,
        range,
        fps,
        size,
        samples,
        adapter,
        format,
        path,
        label,
        fk_on_gpu,
        sound,
    } = job;
    // Everything that can be refused is refused before the GPU starts.
    let range = TimeRange::new(range.start, range.end)?;
    if !(fps.is_finite() && fps > 0.0) {
        return Err(ExportError::BadFps(fps));
    }
    if format == Format::Gif && fps > gif::MAX_FPS {
        return Err(ExportError::GifFps { asked: fps });
    }
    let alpha = options.look.transparent;
    if alpha && matches!(format, Format::Mp4 | Format::Gif) {
        return Err(ExportError::NoAlpha);
    }
    let ffmpeg = match format {
        Format::Mp4 | Format::Webm => Some(ffmpeg::find()?),
        Format::Gif | Format::PngSequence { .. } => None,
    };
    let (width, height) = format.frame_size(size);

    enum Destination {
        File(output::PendingFile, std::fs::File),
        Directory(png_sequence::PngSequence),
    }
    let destination = match format {
        Format::PngSequence { first_number } => {
            Destination::Directory(png_sequence::PngSequence::create(&path, first_number)?)
        }
        _ => {
            let (pending, file) = output::PendingFile::create(&path)?;
            Destination::File(pending, file)
        }
    };

    let mut headless = Headless::new(adapter, stage, options, width, height, samples)?;
    headless.fk_on_gpu = fk_on_gpu;
    let shot = Shot {
        label,
        ..Shot::plan(&headless, &camera, range, fps)
    };
    // The exported range's sound, in a hidden WAV beside the output that ffmpeg reads; never
    // committed, so it goes when this returns.
    let sound_file = match (&ffmpeg, sound) {
        (Some(_), Some(clip)) => {
            let seconds = shot.times.len() as f64 / fps;
            Some(write_sound(&path, &clip, range.start, seconds)?)
        }
        _ => None,
    };
    let (sink, pending): (Box<dyn FrameSink>, _) = match (destination, ffmpeg) {
        (Destination::Directory(sequence), _) => (Box::new(sequence), None),
        (Destination::File(pending, file), Some(ffmpeg)) => {
            // ffmpeg opens the temporary file itself; creating it proved the place writable.
            drop(file);
            let codec = if format == Format::Mp4 {
                ffmpeg::Codec::H264
            } else {
                ffmpeg::Codec::Vp9
            };
            let output = ffmpeg::Output {
                codec,
                alpha,
                size: (width, height),
                fps,
            };
            let sink = ffmpeg::FfmpegSink::start(
                &ffmpeg,
                output,
                pending.temp_path(),
                sound_file.as_ref().map(output::PendingFile::temp_path),
            )?;
            (Box::new(sink), Some(pending))
        }
        (Destination::File(pending, file), None) => {
            let samples = sample_frames(&mut headless, &shot, PALETTE_SAMPLES, cancel)?;
            let palette = gif::Palette::from_samples(&samples);
            let writer = std::io::BufWriter::new(file);
            let sink = gif::GifSink::new(writer, width, height, fps, palette)?;
            (Box::new(sink), Some(pending))
        }
    };
    render_frames(
        &mut headless,
        &shot,
        sink,
        Pipelining::Overlapped,
        &progress,
        cancel,
    )?;
    let path = match pending {
        Some(pending) => pending.commit()?,
        None => path,
    };
    Ok(Exported {
        path,
        frames: shot.times.len(),
        gpu: headless.gpu.describe(),
    })
}

/// `seconds` of `clip`'s sound from motion time `start`, as a hidden WAV beside `path`.
fn write_sound(
    path: &Path,
    clip: &SoundClip,
    start: f64,
    seconds: f64,
) -> Result<output::PendingFile, ExportError> {
    let (pending, file) = output::PendingFile::create(&path.with_extension("sound.wav"))?;
    let samples = clip.sound.cut(start + clip.offset, seconds);
    let mut writer = std::io::BufWriter::new(file);
    crate::sound::wav::write(&mut writer, clip.sound.rate, clip.sound.channels, &samples)
        .and_then(|()| std::io::Write::flush(&mut writer))
        .map_err(|error| ExportError::Output {
            path: pending.temp_path().to_owned(),
            error,
        })?;
    Ok(pending)
}

/// Renders every frame of `shot` into `sink` and finishes it.
pub fn render_frames(
    headless: &mut Headless,
    shot: &Shot,
    sink: Box<dyn FrameSink>,
    pipelining: Pipelining,
    progress: &dyn Fn(usize, usize),
    cancel: &AtomicBool,
) -> Result<(), ExportError> {
    match pipelining {
        Pipelining::Sequential => render_sequential(headless, shot, sink, progress, cancel),
        Pipelining::Overlapped => std::thread::scope(|scope| {
            let (sender, receiver) = mpsc::sync_channel(QUEUED_FRAMES);
            let (recycle, spare) = mpsc::channel();
            let encoder = scope.spawn(move || encode(sink, receiver, recycle));
            let rendered = feed(headless, shot, &sender, &spare, progress, cancel);
            if rendered.is_ok() {
                // The encoder outlives this send unless it failed, and then `join` says why.
                let _ = sender.send(Message::End);
            }
            drop(sender);
            let encoded = encoder.join().unwrap_or(Err(ExportError::EncoderStopped));
            match rendered {
                // The encoder hung up: its own error says why.
                Err(ExportError::EncoderStopped) => encoded.and(Err(ExportError::EncoderStopped)),
                Err(error) => Err(error),
                Ok(()) => encoded,
            }
        }),
    }
}

enum Message {
    Frame(Image),
    /// Every frame was sent: finish the output.
    End,
}

/// The encoder thread: frames into the sink until `End`, each frame's buffer back to the
/// renderer through `recycle`. A channel that closes without `End` means the renderer failed
/// or was cancelled; the sink is then dropped unfinished.
fn encode(
    mut sink: Box<dyn FrameSink>,
    frames: mpsc::Receiver<Message>,
    recycle: mpsc::Sender<Vec<u8>>,
) -> Result<(), ExportError> {
    for message in frames {
        match message {
            Message::Frame(image) => {
                sink.frame(&image)?;
                // The renderer may have stopped taking them; the buffer is then just freed.
                let _ = recycle.send(image.pixels);
            }
            Message::End => return sink.finish(),
        }
    }
    Err(ExportError::EncoderStopped)
}

/// The render side of the pipeline: frames into the readback ring, the oldest out to the
/// encoder whenever the ring is full.
fn feed(
    headless: &mut Headless,
    shot: &Shot,
    encoder: &mpsc::SyncSender<Message>,
    spare: &mpsc::Receiver<Vec<u8>>,
    progress: &dyn Fn(usize, usize),
    cancel: &AtomicBool,
) -> Result<(), ExportError> {
    let ring: Vec<Readback> = (0..READBACKS).map(|_| headless.new_readback()).collect();
    let mut in_flight = VecDeque::with_capacity(READBACKS);
    let mut track = RootTrack::default();
    let total = shot.times.len();
    let mut done = 0;
    let mut deliver = |headless: &Headless, slot: usize, pending| {
        // A buffer the encoder is done with, when one is back: a long clip allocates a few
        // images, not one per frame.
        let pixels = spare.try_recv().unwrap_or_default();
        let image = headless.wait(&ring[slot], pending, pixels)?;
        encoder
            .send(Message::Frame(image))
            .map_err(|_| ExportError::EncoderStopped)?;
        done += 1;
        progress(done, total);
        Ok::<(), ExportError>(())
    };
    for (index, &time) in shot.times.iter().enumerate() {
        if cancel.load(Ordering::Relaxed) {
            return Err(ExportError::Cancelled);
        }
        if in_flight.len() == READBACKS
            && let Some((slot, pending)) = in_flight.pop_front()
        {
            deliver(headless, slot, pending)?;
        }
        shot.aim(headless, &mut track, time);
        let slot = index % READBACKS;
        in_flight.push_back((slot, headless.submit(time, &ring[slot])?));
    }
    while let Some((slot, pending)) = in_flight.pop_front() {
        if cancel.load(Ordering::Relaxed) {
            return Err(ExportError::Cancelled);
        }
        deliver(headless, slot, pending)?;
    }
    Ok(())
}

/// One frame at a time on this thread: the baseline the pipeline is measured against.
fn render_sequential(
    headless: &mut Headless,
    shot: &Shot,
    mut sink: Box<dyn FrameSink>,
    progress: &dyn Fn(usize, usize),
    cancel: &AtomicBool,
) -> Result<(), ExportError> {
    let readback = headless.new_readback();
    let mut track = RootTrack::default();
    let mut pixels = Vec::new();
    for (index, &time) in shot.times.iter().enumerate() {
        if cancel.load(Ordering::Relaxed) {
            return Err(ExportError::Cancelled);
        }
        shot.aim(headless, &mut track, time);
        let pending = headless.submit(time, &readback)?;
        let image = headless.wait(&readback, pending, pixels)?;
        sink.frame(&image)?;
        pixels = image.pixels;
        progress(index + 1, shot.times.len());
    }
    sink.finish()
}

/// Up to `count` frames spread over the shot, rendered one by one (a GIF's palette samples).
pub fn sample_frames(
    headless: &mut Headless,
    shot: &Shot,
    count: usize,
    cancel: &AtomicBool,
) -> Result<Vec<Image>, ExportError> {
    let readback = headless.new_readback();
    let mut track = RootTrack::default();
    let total = shot.times.len();
    let count = count.min(total);
    let mut images = Vec::with_capacity(count);
    for i in 0..count {
        if cancel.load(Ordering::Relaxed) {
            return Err(ExportError::Cancelled);
        }
        // Evenly spread, the first frame included.
        let time = shot.times[i * total / count];
        shot.aim(headless, &mut track, time);
        let pending = headless.submit(time, &readback)?;
        images.push(headless.wait(&readback, pending, Vec::new())?);
    }
    Ok(images)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_follow_the_extension() {
        assert_eq!(Format::for_path(Path::new("a/b.mp4")).unwrap(), Format::Mp4);
        assert_eq!(Format::for_path(Path::new("b.WebM")).unwrap(), Format::Webm);
        assert_eq!(Format::for_path(Path::new("b.gif")).unwrap(), Format::Gif);
        for bad in ["b.avi", "b", "b.png"] {
            let error = Format::for_path(Path::new(bad)).unwrap_err();
            assert!(
                error.to_string().contains("unknown output format"),
                "{error}"
            );
        }
    }

    #[test]
    fn video_sizes_are_even() {
        assert_eq!(Format::Mp4.frame_size((641, 361)), (640, 360));
        assert_eq!(Format::Webm.frame_size((1, 1)), (2, 2));
        assert_eq!(Format::Gif.frame_size((641, 361)), (641, 361));
    }

    #[test]
    fn default_rates_follow_the_motion_within_limits() {
        // CMU's 0.008333 s is 120 fps; videos stop at 60, GIFs at 30.
        assert_eq!(Format::Mp4.default_fps(0.008333), 60.0);
        assert_eq!(Format::Gif.default_fps(0.008333), 30.0);
        assert_eq!(Format::Webm.default_fps(1.0 / 30.0003), 30.0);
        assert_eq!(Format::Mp4.default_fps(0.04), 25.0);
        let odd = Format::Mp4.default_fps(1.0 / 23.5);
        assert!((odd - 23.5).abs() < 1e-9);
        let sequence = Format::PngSequence { first_number: 0 }.default_fps(0.008333);
        assert!((sequence - 1.0 / 0.008333).abs() < 1e-9);
    }

    #[test]
    fn frames_keep_real_time_at_any_rate() {
        let range = TimeRange::new(1.0, 11.0).unwrap();
        for fps in [10.0, 24.0, 30.0, 60.0] {
            let times = range.frame_times(fps);
            assert_eq!(times.len(), (10.0 * fps) as usize);
            assert_eq!(times[0], 1.0);
            assert!((times[5] - (1.0 + 5.0 / fps)).abs() < 1e-12);
            assert!(*times.last().unwrap() < 11.0);
        }
        assert_eq!(TimeRange::new(0.0, 0.001).unwrap().frame_times(30.0), [0.0]);
    }

    #[test]
    fn empty_ranges_are_refused() {
        for (start, end) in [
            (2.0, 2.0),
            (3.0, 1.0),
            (0.0, f64::NAN),
            (f64::INFINITY, 1.0),
        ] {
            let error = TimeRange::new(start, end).unwrap_err();
            assert!(matches!(error, ExportError::EmptyRange { .. }), "{error}");
        }
        let message = TimeRange::new(2.0, 2.0).unwrap_err().to_string();
        assert_eq!(
            message,
            "the range from 2 s to 2 s is empty: the end must come after the start"
        );
    }
}
