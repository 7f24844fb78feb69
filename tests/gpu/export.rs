//! Video and GIF export, for real: frames rendered on lavapipe, MP4 and WebM through Debian's
//! ffmpeg and checked with ffprobe (`scripts/test` installs both), GIFs decoded with the gif
//! crate; cancelled and failed exports leave nothing; the command line's refusals. Clips are
//! short and small so the suite stays quick.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use glam::Vec2;
use kinema::export::{
    CameraSettings, ExportError, Format, FrameSink, Job, Pipelining, RootTrack, Shot, TimeRange,
    render_frames,
};
use kinema::headless::Headless;
use kinema::motion_file::MotionFile;
use kinema::pose::{TranslationMode, Wrap};
use kinema::render::AdapterPreference;
use kinema::render::offscreen::Image;
use kinema::stage::{Character, Stage, StageOptions, UpChoice};

const SIZE: (u32, u32) = (160, 120);

fn walk() -> PathBuf {
    common::file("corpus/cmu_12_01_walk_crlf.bvh").expect("the walk is vendored")
}

fn stage() -> Stage {
    let path = walk();
    let bvh = kinema_bvh::load(&path).unwrap();
    let file = MotionFile::from_path(path, bvh);
    Stage::new(vec![
        Character::new(file, 0, UpChoice::Auto, TranslationMode::Auto).unwrap(),
    ])
}

fn options() -> StageOptions {
    StageOptions {
        wrap: Wrap::Clamp,
        ..StageOptions::default()
    }
}

/// `frames` frames at `fps` from the walk's start, single-sampled on the software adapter.
fn job(format: Format, path: &Path, frames: usize, fps: f64) -> Job {
    let range = TimeRange::new(0.0, frames as f64 / fps).unwrap();
    Job {
        fps,
        size: SIZE,
        samples: 1,
        adapter: AdapterPreference::Software,
        ..Job::new(stage(), options(), range, format, path.to_owned())
    }
}

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> PathBuf {
    kinema_testkit::fresh_dir(
        PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("export-{name}")),
    )
}

use kinema_testkit::file_names as entries;

fn never() -> AtomicBool {
    AtomicBool::new(false)
}

/// (frames, duration in seconds) as ffprobe reads them: frames decoded one by one, the
/// container's duration (WebM keeps none per stream).
fn probe(path: &Path) -> (usize, f64) {
    let output = Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args(["-show_entries", "stream=nb_read_frames:format=duration"])
        .args(["-of", "csv=p=0"])
        .arg(path)
        .output()
        .expect("ffprobe (package ffmpeg; scripts/test installs it)");
    assert!(output.status.success(), "{output:?}");
    let text = String::from_utf8(output.stdout).unwrap();
    let values: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    assert_eq!(values.len(), 2, "ffprobe said {text:?}");
    (values[0].parse().unwrap(), values[1].parse().unwrap())
}

#[test]
fn mp4_and_webm_have_every_frame_and_last_as_long_as_the_motion() {
    let dir = scratch("video");
    for (format, name) in [(Format::Mp4, "walk.mp4"), (Format::Webm, "walk.webm")] {
        let path = dir.join(name);
        let done = Mutex::new(Vec::new());
        let exported = kinema::export::run(
            job(format, &path, 30, 30.0),
            |done_frames, total| done.lock().unwrap().push((done_frames, total)),
            &never(),
        )
        .unwrap();
        assert_eq!(exported.path, path);
        assert_eq!(exported.frames, 30);
        let (frames, duration) = probe(&path);
        assert_eq!(frames, 30, "{name}");
        assert!((duration - 1.0).abs() < 0.02, "{name}: {duration} s");
        let done = done.into_inner().unwrap();
        assert_eq!(done.len(), 30);
        assert_eq!(done.last(), Some(&(30, 30)));
    }
    // Nothing else: the temporary files were renamed.
    assert_eq!(entries(&dir), ["walk.mp4", "walk.webm"]);
}

#[test]
fn a_gif_has_every_frame_its_size_and_delays_that_keep_real_time() {
    let dir = scratch("gif");
    let path = dir.join("walk.gif");
    // 24 fps: delays of 4 and 5 cs, which must add up to the 1.25 s the frames last.
    kinema::export::run(job(Format::Gif, &path, 30, 24.0), |_, _| {}, &never()).unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(&path).unwrap())
        .unwrap();
    assert_eq!(
        (u32::from(decoder.width()), u32::from(decoder.height())),
        SIZE
    );
    let mut delays = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        delays.push(u32::from(frame.delay));
    }
    assert_eq!(delays.len(), 30);
    let total: u32 = delays.iter().sum();
    assert!(
        total.abs_diff(125) <= 1,
        "delays {delays:?} add up to {total} cs"
    );
    assert!(delays.iter().all(|d| (4..=5).contains(d)), "{delays:?}");
    assert_eq!(entries(&dir), ["walk.gif"]);
}

/// Keeps every frame it is given.
struct Collect(Arc<Mutex<Vec<Image>>>);

impl FrameSink for Collect {
    fn frame(&mut self, image: &Image) -> Result<(), ExportError> {
        self.0.lock().unwrap().push(image.clone());
        Ok(())
    }
    fn finish(self: Box<Self>) -> Result<(), ExportError> {
        Ok(())
    }
}

#[test]
fn the_pipeline_delivers_the_same_frames_in_the_same_order_as_one_at_a_time() {
    let mut headless = Headless::new(AdapterPreference::Software, stage(), options(), 96, 64, 1)
        .expect("a Vulkan adapter: mesa-vulkan-drivers (lavapipe)");
    let settings = CameraSettings {
        turntable_degrees_per_second: Some(90.0),
        ..CameraSettings::default()
    };
    let shot = Shot::plan(
        &headless,
        &settings,
        TimeRange::new(0.0, 0.5).unwrap(),
        24.0,
    );
    let mut frames = Vec::new();
    for pipelining in [Pipelining::Overlapped, Pipelining::Sequential] {
        let images = Arc::new(Mutex::new(Vec::new()));
        let sink = Box::new(Collect(images.clone()));
        render_frames(&mut headless, &shot, sink, pipelining, &|_, _| {}, &never()).unwrap();
        frames.push(std::mem::take(&mut *images.lock().unwrap()));
    }
    assert_eq!(frames[0].len(), 12);
    // Frames differ from each other (the figure moves, the camera turns)…
    assert_ne!(frames[0][0], frames[0][6]);
    // …and the pipeline puts each in its place.
    assert!(
        frames[0] == frames[1],
        "pipelined frames differ from sequential ones"
    );
}

#[test]
fn a_cancelled_export_leaves_nothing() {
    let dir = scratch("cancel");
    for (format, name) in [(Format::Gif, "walk.gif"), (Format::Mp4, "walk.mp4")] {
        let cancel = AtomicBool::new(false);
        let result = kinema::export::run(
            job(format, &dir.join(name), 60, 30.0),
            |done, _| {
                if done == 3 {
                    cancel.store(true, Ordering::SeqCst);
                }
            },
            &cancel,
        );
        assert!(matches!(result, Err(ExportError::Cancelled)), "{result:?}");
    }
    assert!(entries(&dir).is_empty(), "left behind: {:?}", entries(&dir));
}

#[test]
fn an_unwritable_output_fails_before_rendering_and_leaves_nothing() {
    let dir = scratch("unwritable");
    let not_a_dir = dir.join("file");
    std::fs::write(&not_a_dir, b"x").unwrap();
    for format in [Format::Gif, Format::Mp4] {
        let path = not_a_dir.join("walk.gif");
        let error =
            kinema::export::run(job(format, &path, 10, 30.0), |_, _| {}, &never()).unwrap_err();
        assert!(matches!(error, ExportError::Output { .. }), "{error}");
        assert!(error.to_string().contains("walk.gif"), "{error}");
    }
    assert_eq!(entries(&dir), ["file"]);
}

#[test]
fn following_keeps_the_walkers_root_in_the_middle() {
    let headless = Headless::new(AdapterPreference::Software, stage(), options(), 320, 180, 1)
        .expect("a Vulkan adapter: mesa-vulkan-drivers (lavapipe)");
    let range = TimeRange::new(0.0, 4.0).unwrap();
    let size = Vec2::new(320.0, 180.0);
    let mut track = RootTrack::default();
    let mut spread = Vec::new();
    for follow in [None, Some(0.0)] {
        let settings = CameraSettings {
            follow_smoothing: follow,
            ..CameraSettings::default()
        };
        let shot = Shot::plan(&headless, &settings, range, 10.0);
        let (mut min, mut max) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN));
        for &time in &shot.times {
            let camera = track.camera(&shot.camera, &headless.stage, &headless.options, time);
            let root = track.at(&headless.stage, &headless.options, time);
            let pixel = camera.project(root, size, 1e4).unwrap();
            min = min.min(pixel);
            max = max.max(pixel);
        }
        spread.push((max - min).length());
    }
    // A still camera sees the root cross the picture; following, it barely moves.
    assert!(spread[0] > 60.0, "{spread:?}");
    assert!(spread[1] < 2.0, "{spread:?}");
}

fn kinema(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_kinema"));
    command.args(args).env("NODEVICE_SELECT", "1");
    for (key, value) in env {
        command.env(key, value);
    }
    command.output().unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn the_command_line_writes_a_turntable_video() {
    let dir = scratch("cli-video");
    let out = dir.join("walk.mp4");
    let walk = walk();
    let output = kinema(
        &[
            "render",
            walk.to_str().unwrap(),
            "--start",
            "0.5",
            "--end",
            "1.5",
            "--fps",
            "20",
            "--size",
            "161x121",
            "--turntable",
            "--msaa",
            "1",
            "-o",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("20 frames, 1.00 s at 20 fps"),
        "{}",
        stderr(&output)
    );
    let (frames, duration) = probe(&out);
    assert_eq!(frames, 20);
    assert!((duration - 1.0).abs() < 0.02, "{duration}");
    assert_eq!(entries(&dir), ["walk.mp4"]);
}

#[test]
fn the_command_line_refuses_what_it_cannot_write_and_leaves_nothing() {
    let dir = scratch("cli-refusals");
    let walk = walk();
    let walk = walk.to_str().unwrap();
    let out = |name: &str| dir.join(name).to_str().unwrap().to_owned();
    let fake_ffmpeg = dir.join("fake-ffmpeg");
    std::fs::write(
        &fake_ffmpeg,
        "#!/bin/sh\necho 'fake ffmpeg: the codec exploded' >&2\nexit 3\n",
    )
    .unwrap();
    std::fs::set_permissions(
        &fake_ffmpeg,
        std::os::unix::fs::PermissionsExt::from_mode(0o755),
    )
    .unwrap();
    let fake = fake_ffmpeg.to_str().unwrap();
    // (arguments, environment, what stderr must say)
    type Case<'a> = (Vec<String>, &'a [(&'a str, &'a str)], &'a str);
    let cases: [Case; 6] = [
        (
            vec!["-o".into(), out("walk.avi")],
            &[],
            "unknown output format: use .mp4, .webm, .gif or .png",
        ),
        (
            vec![
                "--start".into(),
                "2".into(),
                "--end".into(),
                "2".into(),
                "-o".into(),
                out("walk.gif"),
            ],
            &[],
            "the range from 2 s to 2 s is empty",
        ),
        (
            vec!["-o".into(), out("walk.mp4")],
            &[("KINEMA_FFMPEG", "/nonexistent")],
            "cannot find ffmpeg (KINEMA_FFMPEG=/nonexistent is not a file)",
        ),
        (
            vec!["--end".into(), "0.2".into(), "-o".into(), out("walk.webm")],
            &[("KINEMA_FFMPEG", fake)],
            "fake ffmpeg: the codec exploded",
        ),
        (
            vec![
                "-o".into(),
                dir.join("no/such/dir/walk.gif").to_str().unwrap().into(),
            ],
            &[],
            "cannot write",
        ),
        (
            vec!["--frame".into(), "3".into(), "-o".into(), out("walk.gif")],
            &[],
            "a video shows a range of the motion",
        ),
    ];
    for (args, env, message) in cases {
        let mut all = vec!["render", walk, "--size", "64x48", "--msaa", "1"];
        all.extend(args.iter().map(String::as_str));
        let output = kinema(&all, env);
        assert_eq!(
            output.status.code(),
            Some(1),
            "{args:?}: {}",
            stderr(&output)
        );
        assert!(
            stderr(&output).contains(message),
            "{args:?}: {}",
            stderr(&output)
        );
    }
    let fake_error = kinema(
        &["render", walk, "--end", "0.2", "-o", &out("walk.mp4")],
        &[("KINEMA_FFMPEG", fake)],
    );
    assert!(
        stderr(&fake_error).contains("exit status: 3"),
        "{}",
        stderr(&fake_error)
    );
    assert!(
        stderr(&kinema(
            &["render", walk, "-o", &out("walk.mp4")],
            &[("KINEMA_FFMPEG", "/nonexistent")]
        ))
        .contains("apt-get install ffmpeg"),
    );
    assert_eq!(entries(&dir), ["fake-ffmpeg"]);
}

#[test]
fn ctrl_c_stops_an_export_with_130_and_leaves_nothing() {
    let dir = scratch("ctrl-c");
    let out = dir.join("walk.mp4");
    let walk = walk();
    // 30,000 frames: far more than the test waits for.
    let child = Command::new(env!("CARGO_BIN_EXE_kinema"))
        .args([
            "render",
            walk.to_str().unwrap(),
            "--size",
            "64x48",
            "--msaa",
            "1",
        ])
        .args(["--fps", "30", "--end", "1000", "-o", out.to_str().unwrap()])
        .env("NODEVICE_SELECT", "1")
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The hidden file appears once the export has begun, after the handler is set.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while !entries(&dir)
        .iter()
        .any(|name| name.starts_with(".walk.mp4"))
    {
        assert!(
            std::time::Instant::now() < deadline,
            "the export never began"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(500));
    // SAFETY: a signal to the child this test started and has not yet waited for.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGINT) }, 0);
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(130), "{}", stderr(&output));
    assert!(stderr(&output).contains("cancelled"), "{}", stderr(&output));
    assert!(entries(&dir).is_empty(), "left behind: {:?}", entries(&dir));
}

#[test]
fn a_transparent_background_keeps_its_alpha_in_webm_and_is_refused_by_mp4_and_gif() {
    let dir = scratch("alpha");
    let transparent = |format, name: &str| {
        let mut job = job(format, &dir.join(name), 10, 30.0);
        job.options.look.transparent = true;
        kinema::export::run(job, |_, _| {}, &never())
    };
    transparent(Format::Webm, "walk.webm").unwrap();
    let output = Command::new("ffprobe")
        .args(["-v", "error", "-select_streams", "v:0"])
        .args(["-show_entries", "stream_tags=alpha_mode", "-of", "csv=p=0"])
        .arg(dir.join("walk.webm"))
        .output()
        .expect("ffprobe (package ffmpeg)");
    assert_eq!(String::from_utf8_lossy(&output.stdout).trim(), "1");
    for (format, name) in [(Format::Mp4, "walk.mp4"), (Format::Gif, "walk.gif")] {
        let error = transparent(format, name).unwrap_err();
        assert!(matches!(error, ExportError::NoAlpha), "{error}");
    }
    assert_eq!(entries(&dir), ["walk.webm"]);
}

#[test]
fn labels_are_painted_on_exported_frames() {
    let dir = scratch("label");
    let walk = walk();
    let render = |name: &str, label: bool| {
        let out = dir.join(name);
        let mut args = vec!["render", walk.to_str().unwrap(), "--frames", "3..5"];
        args.extend([
            "--size",
            "160x120",
            "--msaa",
            "1",
            "-o",
            out.to_str().unwrap(),
        ]);
        if label {
            args.push("--label");
        }
        let output = kinema(&args, &[]);
        assert!(output.status.success(), "{}", stderr(&output));
        common::golden::load_png(&out.join("frame_00003.png")).unwrap()
    };
    let (plain, labelled) = (render("plain", false), render("labelled", true));
    // The label sits in the top-left corner; elsewhere the frames are the same.
    let differs = |x0: u32, x1: u32, y0: u32, y1: u32| {
        (y0..y1).any(|y| (x0..x1).any(|x| plain.pixel(x, y) != labelled.pixel(x, y)))
    };
    assert!(differs(0, 80, 0, 20), "no label in the corner");
    assert!(
        !differs(0, 160, 60, 120),
        "the label changed the lower half"
    );
}
