//! `kinema render -o clip.mp4|.webm|.gif` and `--frames A..B -o DIR`: the command line's side
//! of `crate::export` — the range, rate, size and camera from the options, a progress bar on
//! stderr, and Ctrl+C (exit 130, nothing written).

use std::path::Path;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};

use super::render_args::{DEFAULT_SIZE, RenderArgs, Size, check_frame};
use crate::export::{CameraSettings, ExportError, Format, Job, LabelText, TimeRange};
use crate::pose::Wrap;
use crate::render::text::Label;
use crate::stage::{Character, Stage, StageOptions};

/// A GIF's size unless `--size` says otherwise: GIFs grow fast with their area.
const GIF_SIZE: Size = Size {
    width: 640,
    height: 360,
};

/// Set by Ctrl+C; the frame loop stops at the next frame.
static CANCEL: AtomicBool = AtomicBool::new(false);

/// What `args` ask to write to `output`: an export format, or `None` for a single PNG.
pub fn format(args: &RenderArgs, output: &Path) -> anyhow::Result<Option<Format>> {
    let extension = output
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let range = args.frames.is_some() || args.start.is_some() || args.end.is_some();
    if args.look.strobe.is_some() {
        // A strobe is one image of several moments of its --frames range.
        return match extension.as_deref() {
            Some("png") | None => Ok(None),
            Some(_) => bail!("--strobe draws one image: -o must name a .png"),
        };
    }
    match extension.as_deref() {
        Some("png") | None if range => Ok(Some(Format::PngSequence {
            first_number: args.frames.map_or(0, |frames| frames.start),
        })),
        Some("png") | None => {
            if args.fps.is_some() || args.turntable.is_some() || args.follow.is_some() {
                bail!(
                    "--fps, --turntable and --follow make a video: use -o with .mp4, .webm or .gif, or --frames A..B for PNGs"
                );
            }
            Ok(None)
        }
        Some(_) => {
            let format = Format::for_path(output)?;
            if args.frame.is_some() || args.time.is_some() {
                bail!(
                    "a video shows a range of the motion: use --frames A..B or --start S --end S, not --frame or --time"
                );
            }
            Ok(Some(format))
        }
    }
}

pub fn run(
    character: Character,
    args: &RenderArgs,
    output: &Path,
    format: Format,
) -> anyhow::Result<ExitCode> {
    let frame_time = character.evaluator.frame_time();
    let frame_count = character.evaluator.frame_count();
    let range = match args.frames {
        Some(frames) => {
            check_frame(frames.end_exclusive - 1, frame_count, &args.file)?;
            TimeRange::new(
                frames.start as f64 * frame_time,
                frames.end_exclusive as f64 * frame_time,
            )?
        }
        None => TimeRange::new(
            args.start.unwrap_or(0.0),
            // Every frame, the last one shown for a frame's time like the others.
            args.end.unwrap_or(frame_count.max(1) as f64 * frame_time),
        )?,
    };
    let (fps, size) = rate_and_size(args, format, frame_time);
    let camera = camera_settings(args, crate::camera::OrbitCamera::default())?;
    // The label names the motion frame where a frame shows one (a PNG sequence of --frames).
    let label = args.look.label.is_some().then(|| {
        let (look, name) = (args.look.clone(), character.name().to_owned());
        let label: LabelText = Box::new(move |seconds| {
            let frame = seconds / frame_time;
            let on_frame = ((frame - frame.round()).abs() < 1e-6).then_some(frame.round() as usize);
            let moment = super::render_args::moment_text(seconds, on_frame);
            // `is_some` above: LookArgs::label gives a label whenever --label was given.
            look.label(&name, &moment).unwrap_or(Label {
                text: moment,
                color: [255; 4],
                names: Vec::new(),
            })
        });
        label
    });
    let trails = args.overlays.trails(character.evaluator.rig())?;
    let options = StageOptions {
        copies: args.copies as usize,
        // A single figure stops at its last frame; a crowd's copies, each at another
        // moment, loop, or most would stand still by the end.
        wrap: if args.copies > 1 {
            Wrap::Loop
        } else {
            Wrap::Clamp
        },
        look: args.look.look(),
        onion: args.overlays.onion(),
        trails,
        ..StageOptions::default()
    };
    let job = Job {
        camera,
        fps,
        size: (size.width, size.height),
        samples: args.msaa,
        label,
        fk_on_gpu: args.fk == super::args::Fk::Gpu,
        sound: sound_clip(args, format, range),
        ..Job::new(
            Stage::new(vec![character]),
            options,
            range,
            format,
            output.to_owned(),
        )
    };
    run_job(job)
}

/// The sound a video of `args` carries: `--audio`, else the file beside the motion with its
/// stem; none with `--no-audio` or in a GIF or PNGs (said, when `--audio` asked for it). A
/// sound that cannot be read is a warning: the video is made without it.
fn sound_clip(
    args: &RenderArgs,
    format: Format,
    range: TimeRange,
) -> Option<crate::export::SoundClip> {
    if args.no_audio {
        return None;
    }
    let video = matches!(format, Format::Mp4 | Format::Webm);
    if !video {
        if args.audio.is_some() {
            eprintln!("kinema: note: a GIF or PNG has no sound; --audio is not used");
        }
        return None;
    }
    let path = args
        .audio
        .clone()
        .or_else(|| crate::sound::beside(&args.file))?;
    match crate::sound::decode(&path) {
        Ok(sound) => {
            let offset = args.audio_offset / 1000.0;
            eprintln!("kinema: sound: {}", path.display());
            if let Some(note) = sound.fit_note(range.end - range.start, range.start + offset) {
                eprintln!("kinema: note: {note}");
            }
            Some(crate::export::SoundClip {
                sound: std::sync::Arc::new(sound),
                offset,
            })
        }
        Err(error) => {
            eprintln!("kinema: warning: {error}; the video has no sound");
            None
        }
    }
}

/// The frame rate (`--fps`, else `format`'s default for frames `frame_time` apart) and the
/// size (`--size`, else a GIF's or a video's default) of an export.
pub(super) fn rate_and_size(args: &RenderArgs, format: Format, frame_time: f64) -> (f64, Size) {
    let fps = args.fps.unwrap_or_else(|| format.default_fps(frame_time));
    let size = args.size.unwrap_or(match format {
        Format::Gif => GIF_SIZE,
        _ => DEFAULT_SIZE,
    });
    (fps, size)
}

/// The export's camera from `--view`, `--ortho`, `--camera`, `--turntable` and `--follow`,
/// starting from `start`'s angles; a rate or window that is no number is refused.
pub(super) fn camera_settings(
    args: &RenderArgs,
    mut start: crate::camera::OrbitCamera,
) -> anyhow::Result<CameraSettings> {
    super::render_args::apply_view(&mut start, args);
    let mut camera = CameraSettings {
        yaw_degrees: start.yaw.to_degrees(),
        pitch_degrees: start.pitch.to_degrees(),
        orthographic: start.orthographic,
        turntable_degrees_per_second: args.turntable,
        follow_smoothing: args.follow,
        follow_when_travelling: !args.no_follow,
        ..CameraSettings::default()
    };
    if let Some(given) = args.camera {
        camera.yaw_degrees = given.yaw_degrees;
        camera.pitch_degrees = given.pitch_degrees;
        camera.distance = Some(given.distance);
    }
    if camera
        .turntable_degrees_per_second
        .is_some_and(|rate| !rate.is_finite())
        || camera
            .follow_smoothing
            .is_some_and(|window| !(window.is_finite() && window >= 0.0))
    {
        bail!("--turntable takes degrees per second and --follow a number of seconds, 0 or more");
    }
    Ok(camera)
}

/// Runs `job` with a progress bar and Ctrl+C, and says what it wrote.
pub(super) fn run_job(job: Job) -> anyhow::Result<ExitCode> {
    let (output, fps) = (job.path.clone(), job.fps);
    if let Err(error) = ctrlc::set_handler(|| CANCEL.store(true, Ordering::SeqCst)) {
        // Without it Ctrl+C still stops the export, only less tidily.
        log::warn!("cannot catch Ctrl+C: {error}");
    }
    let progress = Progress::new();
    let result = crate::export::run(job, |done, total| progress.update(done, total), &CANCEL);
    progress.bar.finish_and_clear();
    match result {
        Ok(exported) => {
            eprintln!(
                "kinema render: {} ({} frames, {:.2} s at {} fps) on {}",
                exported.path.display(),
                exported.frames,
                exported.frames as f64 / fps,
                (fps * 1000.0).round() / 1000.0,
                exported.gpu
            );
            Ok(ExitCode::SUCCESS)
        }
        Err(ExportError::Cancelled) => {
            eprintln!(
                "kinema render: cancelled; {} was not written",
                output.display()
            );
            // 128 + SIGINT, what a shell reports for a program stopped by Ctrl+C.
            Ok(ExitCode::from(130))
        }
        Err(error) => Err(error).with_context(|| format!("cannot export {}", output.display())),
    }
}

/// Frames done, rate and ETA on stderr, shown once an export has taken a second (a short one
/// stays quiet); indicatif draws nothing when stderr is no terminal.
struct Progress {
    bar: ProgressBar,
    started: Instant,
    shown: AtomicBool,
}

impl Progress {
    fn new() -> Progress {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template(
            "{spinner} [{bar:30}] {pos}/{len} frames, {rate}, ETA {eta}",
        ) {
            let style = style.progress_chars("=> ").with_key(
                "rate",
                |state: &ProgressState, out: &mut dyn std::fmt::Write| {
                    // Only for the display: a failed write loses one redraw.
                    let _ = write!(out, "{:.1} frames/s", state.per_sec());
                },
            );
            bar.set_style(style);
        }
        Progress {
            bar,
            started: Instant::now(),
            shown: AtomicBool::new(false),
        }
    }

    fn update(&self, done: usize, total: usize) {
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
        if self.started.elapsed() > Duration::from_secs(1)
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }
}
