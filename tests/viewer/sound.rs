//! Sound beside a motion: decoding the formats it is picked up in, the waveform lane in the
//! viewer (snapshot), mute and the offset, the clock kept on a simulated device's clock, bad
//! sound files (a warning, the motion plays), and MP4/WebM exports whose sound lasts as long
//! as their video (ffprobe). No machine here has a sound card: the device is simulated.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use egui_kittest::kittest::Queryable;
use kinema::motion_file::MotionFile;
use kinema::sound;
use kinema::viewer::Viewer;
use kinema::viewer::panels::export_settings::FormatChoice;
use kinema_core::sound_sync::{SimulatedOutput, SoundOutput};

const RATE: u32 = 22_050;

/// `seconds` of a click every half second over a quiet hum, in stereo: a waveform with
/// beats one can line up with steps.
fn clicks(seconds: f64) -> Vec<i16> {
    let frames = (seconds * f64::from(RATE)) as usize;
    let mut samples = Vec::with_capacity(frames * 2);
    for i in 0..frames {
        let t = i as f64 / f64::from(RATE);
        let since_click = t % 0.5;
        let click = if since_click < 0.05 {
            20_000.0 * (1.0 - since_click / 0.05)
        } else {
            0.0
        };
        let hum = 1_500.0 * (t * 220.0 * std::f64::consts::TAU).sin();
        let value = (click * (t * 1_000.0 * std::f64::consts::TAU).sin() + hum) as i16;
        samples.extend([value, value / 2]);
    }
    samples
}

/// The jumping jacks copied into `dir` with a WAV of `seconds` of clicks beside them.
fn take_with_sound(dir: &Path, seconds: f64) -> (PathBuf, PathBuf) {
    let source = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let motion = dir.join("jacks.bvh");
    std::fs::copy(source, &motion).unwrap();
    let wav = dir.join("jacks.wav");
    sound::wav::write_file(&wav, RATE, 2, &clicks(seconds)).unwrap();
    (motion, wav)
}

fn motion_seconds(path: &Path) -> f64 {
    let bvh = kinema_bvh::load(path).unwrap();
    bvh.motion().frame_count() as f64 * bvh.motion().frame_time()
}

fn ffmpeg(args: &[&str]) {
    let status = Command::new("ffmpeg")
        .args(["-hide_banner", "-loglevel", "error", "-y"])
        .args(args)
        .status()
        .expect("ffmpeg (scripts/test installs it)");
    assert!(status.success(), "ffmpeg {args:?}");
}

#[test]
fn wav_flac_ogg_and_mp3_decode_to_the_same_length() {
    let dir = common::out_dir("sound", "formats");
    let wav = dir.join("beat.wav");
    sound::wav::write_file(&wav, RATE, 2, &clicks(2.0)).unwrap();
    let wav_text = wav.to_str().unwrap();
    for (extension, codec) in [
        ("flac", "flac"),
        ("ogg", "libvorbis"),
        ("mp3", "libmp3lame"),
    ] {
        let out = dir.join(format!("beat.{extension}"));
        ffmpeg(&["-i", wav_text, "-c:a", codec, out.to_str().unwrap()]);
    }
    for extension in sound::EXTENSIONS {
        let path = dir.join(format!("beat.{extension}"));
        let decoded = sound::decode(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((decoded.rate, decoded.channels), (RATE, 2), "{extension}");
        // MP3 frames pad the start and end by a few milliseconds.
        assert!(
            (decoded.duration() - 2.0).abs() < 0.06,
            "{extension}: {} s",
            decoded.duration()
        );
        let loudest = decoded
            .samples
            .iter()
            .map(|s| s.unsigned_abs())
            .max()
            .unwrap();
        assert!(
            loudest > 15_000,
            "{extension}: the clicks are there ({loudest})"
        );
    }
}

#[test]
fn the_sound_beside_a_motion_is_found_by_its_stem_in_any_case() {
    let dir = common::out_dir("sound", "beside");
    let motion = dir.join("Take 1.bvh");
    std::fs::write(&motion, "").unwrap();
    assert_eq!(sound::beside(&motion), None);
    std::fs::write(dir.join("Take 1.MP3"), b"").unwrap();
    std::fs::write(dir.join("Take 1.flac"), b"").unwrap();
    std::fs::write(dir.join("Take 10.wav"), b"").unwrap();
    // FLAC comes before MP3 in the order looked for; "Take 10" is another take.
    assert_eq!(sound::beside(&motion), Some(dir.join("Take 1.flac")));
}

#[test]
fn bad_sound_files_are_clear_errors() {
    let dir = common::out_dir("sound", "bad");
    let text = dir.join("notes.wav");
    std::fs::write(&text, "this is not a sound\n").unwrap();
    let error = sound::decode(&text).unwrap_err().to_string();
    assert!(
        error.contains("notes.wav") && error.contains("not a sound"),
        "{error}"
    );
    let missing = sound::decode(&dir.join("missing.ogg"))
        .unwrap_err()
        .to_string();
    assert!(missing.contains("cannot open"), "{missing}");
    // A WAV cut off mid-data keeps what it has.
    let full = dir.join("full.wav");
    sound::wav::write_file(&full, RATE, 2, &clicks(1.0)).unwrap();
    let bytes = std::fs::read(&full).unwrap();
    let cut = dir.join("cut.wav");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let decoded = sound::decode(&cut).unwrap();
    assert!(
        (decoded.duration() - 0.5).abs() < 0.01,
        "{}",
        decoded.duration()
    );
}

/// A viewer on `motion`, its sound decoded.
fn viewer_with_sound(motion: &Path) -> Viewer {
    let bvh = kinema_bvh::load(motion).unwrap();
    let mut viewer = Viewer::new(vec![MotionFile::from_path(motion.to_owned(), bvh)], 1);
    let clock = viewer.clock().clone();
    if let Some(note) = viewer.sound_mut().wait(&clock) {
        viewer.tell(note);
    }
    viewer
}

#[test]
fn the_waveform_lane_draws_under_the_timeline() {
    let dir = common::out_dir("sound", "waveform");
    let (motion, _) = take_with_sound(
        &dir,
        motion_seconds(&common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap()),
    );
    let viewer = viewer_with_sound(&motion);
    assert!(viewer.sound().track.is_some(), "{:?}", viewer.notice());
    let mut harness = common::ui::rendered_harness(viewer, egui::vec2(1100.0, 700.0));
    harness.state_mut().clock_mut().playing = false;
    harness.state_mut().clock_mut().seek(1.0);
    harness.run_steps(3);
    harness.get_by_label("jacks.wav");
    common::ui::snapshot(&mut harness, "viewer_sound_waveform");
}

#[test]
fn m_mutes_and_the_offset_is_kept_for_the_file() {
    let dir = common::out_dir("sound", "mute");
    let (motion, _) = take_with_sound(&dir, 3.0);
    let mut viewer = viewer_with_sound(&motion);
    let device = SimulatedOutput::new(1.0, 0.01);
    assert_eq!(
        viewer.sound_mut().set_output(Ok(Box::new(device.clone()))),
        None
    );
    viewer.clock_mut().playing = true;
    let mut harness = common::ui::harness(viewer);
    harness.run_steps(2);
    assert!(device.is_playing());
    harness.key_press(egui::Key::M);
    harness.run_steps(2);
    assert!(harness.state().sound().muted);
    assert!(!device.is_playing(), "muted: the device is paused");
    harness.key_press(egui::Key::M);
    harness.run_steps(2);
    assert!(device.is_playing());

    // An offset of 250 ms: the sound is 250 ms ahead of the motion, and remembered.
    harness.state_mut().sound_mut().set_offset_ms(250.0);
    harness.run_steps(2);
    let viewer = harness.state();
    let gap = device.exact() - viewer.clock().time();
    assert!((gap - 0.25).abs() < 0.02, "{gap}");
    let mut settings = kinema::viewer::settings::Settings::default();
    viewer.store_settings(&mut settings);
    let absolute = std::path::absolute(&motion).unwrap();
    assert_eq!(settings.sound_offsets, vec![(absolute, 250.0)]);
    let mut again = viewer_with_sound(&motion);
    again.apply_settings(&settings);
    again.sound_mut().motion_shown(Some(&motion));
    assert_eq!(again.sound().offset_ms, 250.0);
}

#[test]
fn ten_minutes_on_a_fast_device_keep_the_viewer_in_sync() {
    // The jumping jacks' rows repeated to 10 minutes, played once through; the device's
    // clock 0.1 % fast (0.6 s over the 10 minutes by the wall clock), frames at an uneven
    // 60 Hz. Compared at every frame with where the device is heard, exactly.
    let dir = common::out_dir("sound", "drift");
    let source = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let long = kinema_testkit::synthetic::repeat_motion_to_frames(
        &std::fs::read(source).unwrap(),
        10 * 60 * 30,
    );
    let motion = dir.join("jacks.bvh");
    std::fs::write(&motion, long).unwrap();
    sound::wav::write_file(&dir.join("jacks.wav"), RATE, 2, &clicks(2.0)).unwrap();
    let mut viewer = viewer_with_sound(&motion);
    let device = SimulatedOutput::new(1.001, 512.0 / 48_000.0);
    assert_eq!(
        viewer.sound_mut().set_output(Ok(Box::new(device.clone()))),
        None
    );
    viewer.clock_mut().looping = false;
    viewer.clock_mut().playing = true;
    let frame_time = viewer.clock().frame_time();
    let (mut frame, mut worst) = (0usize, 0.0f64);
    while viewer.clock().playing {
        let dt = 1.0 / 60.0 + [0.0, 0.003, -0.002, 0.001][frame % 4];
        device.run(dt);
        viewer.update(Duration::from_secs_f64(dt));
        if viewer.clock().playing {
            worst = worst.max((device.exact() - viewer.clock().time()).abs());
        }
        frame += 1;
    }
    eprintln!("10 minutes at 1.001: the motion within {worst:.4} s of the sound");
    assert!(viewer.clock().duration() > 599.0);
    assert!(
        worst <= frame_time,
        "{worst} s apart, a frame is {frame_time} s"
    );
    assert_eq!(device.starts(), 1, "started once, never moved by jitter");
}

#[test]
fn an_unreadable_sound_is_a_note_and_the_motion_plays() {
    let dir = common::out_dir("sound", "unreadable");
    let (motion, wav) = take_with_sound(&dir, 1.0);
    std::fs::write(&wav, "RIFF but no more").unwrap();
    let viewer = viewer_with_sound(&motion);
    assert!(viewer.sound().track.is_none());
    let note = viewer.notice().unwrap_or_default();
    assert!(
        note.contains("jacks.wav") && note.contains("plays without sound"),
        "{note}"
    );
    assert_eq!(viewer.stage().characters.len(), 1);
    // With no device at all (this machine), the same: a note.
    let mut viewer =
        viewer_with_sound(&take_with_sound(&common::out_dir("sound", "nodevice"), 1.0).0);
    let note = viewer
        .sound_mut()
        .set_output(Err("no audio output device".into()))
        .unwrap();
    assert!(note.contains("plays silently"), "{note}");
    viewer.clock_mut().playing = true;
    viewer.update(Duration::from_millis(100));
    assert!(viewer.clock().time() > 0.0);
}

/// Each stream's duration in seconds, as ffprobe reads it (WebM keeps it in a tag).
fn stream_durations(path: &Path) -> Vec<(String, f64)> {
    let output = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-show_entries",
            "stream=codec_type,duration:stream_tags=DURATION",
        ])
        .args(["-of", "csv=p=0"])
        .arg(path)
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    String::from_utf8(output.stdout)
        .unwrap()
        .lines()
        .filter(|line| !line.trim().is_empty())
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            let seconds = fields[1..]
                .iter()
                .find_map(|field| parse_duration(field))
                .unwrap_or_else(|| panic!("no duration in {line:?}"));
            (fields[0].to_owned(), seconds)
        })
        .collect()
}

/// `4.366` or `00:00:04.366000000`.
fn parse_duration(text: &str) -> Option<f64> {
    if let Ok(seconds) = text.parse() {
        return Some(seconds);
    }
    let parts: Vec<f64> = text
        .split(':')
        .map(|p| p.parse().ok())
        .collect::<Option<_>>()?;
    (parts.len() == 3).then(|| parts[0] * 3600.0 + parts[1] * 60.0 + parts[2])
}

/// `kinema render MOTION -o OUT` at a small size, with `extra` options: whether it
/// succeeded, and its stderr.
fn render(motion: &Path, out: &Path, extra: &[&str]) -> (bool, String) {
    let mut args = vec![
        "render",
        motion.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend(["--size", "160x90"]);
    args.extend(extra);
    let run = common::kinema(&args);
    (
        run.status.success(),
        String::from_utf8_lossy(&run.stderr).into_owned(),
    )
}

fn has_audio(video: &Path) -> bool {
    stream_durations(video)
        .iter()
        .any(|(kind, _)| kind == "audio")
}

#[test]
fn mp4_and_webm_carry_the_sound_as_long_as_the_video() {
    let dir = common::out_dir("sound", "video");
    // The sound is shorter than the motion: it is padded, and said.
    let (motion, _) = take_with_sound(&dir, 1.5);
    let fps = 30.0;
    for name in ["jacks.mp4", "jacks.webm"] {
        let out = dir.join(name);
        let (ok, stderr) = render(&motion, &out, &["--fps", "30"]);
        assert!(ok, "{stderr}");
        assert!(stderr.contains("silence after it"), "{stderr}");
        let streams = stream_durations(&out);
        let video = streams.iter().find(|(kind, _)| kind == "video").unwrap().1;
        let audio = streams
            .iter()
            .find(|(kind, _)| kind == "audio")
            .unwrap_or_else(|| panic!("{name}: no audio stream in {streams:?}"))
            .1;
        eprintln!("{name}: video {video:.4} s, audio {audio:.4} s");
        assert!(
            (audio - video).abs() <= 1.0 / fps,
            "{name}: audio {audio} s, video {video} s"
        );
        // Nothing left beside it: the WAV handed to ffmpeg is gone.
        let left: Vec<_> = kinema_testkit::file_names(&dir)
            .into_iter()
            .filter(|n| n.starts_with('.'))
            .collect();
        assert!(left.is_empty(), "{left:?}");
    }
    // --no-audio has none; --audio with a GIF is said not to be used.
    let silent = dir.join("silent.mp4");
    assert!(render(&motion, &silent, &["--no-audio"]).0);
    assert!(!has_audio(&silent));
    let wav = dir.join("jacks.wav");
    let (ok, stderr) = render(
        &motion,
        &dir.join("jacks.gif"),
        &["--audio", wav.to_str().unwrap()],
    );
    assert!(ok && stderr.contains("no sound"), "{stderr}");
}

#[test]
fn an_unreadable_sound_beside_a_render_is_a_warning_and_the_video_is_made() {
    let dir = common::out_dir("sound", "render-bad");
    let (motion, wav) = take_with_sound(&dir, 1.0);
    std::fs::write(&wav, "not a sound").unwrap();
    let out = dir.join("jacks.mp4");
    let (ok, stderr) = render(&motion, &out, &[]);
    assert!(ok, "{stderr}");
    assert!(
        stderr.contains("warning") && stderr.contains("jacks.wav"),
        "{stderr}"
    );
    assert!(!has_audio(&out));
}

#[test]
fn an_mp4_from_the_export_window_carries_the_sound() {
    let dir = common::out_dir("sound", "export-window");
    let (motion, _) = take_with_sound(&dir, 1.0);
    let mut viewer = viewer_with_sound(&motion);
    assert!(viewer.sound().track.is_some());
    viewer.clock_mut().playing = false;
    let mut harness = common::ui::harness(viewer);
    harness.run_steps(2);
    let out = dir.join("jacks.mp4");
    let settings = common::ui::small_export(FormatChoice::Mp4, &out);
    // The window offers the sound (its name is under the timeline too).
    harness.get_by_label("Export…").click();
    harness.run_steps(2);
    assert_eq!(harness.get_all_by_label("jacks.wav").count(), 2);
    let notice = common::ui::run_export(&mut harness, settings);
    assert!(notice.starts_with("Exported"), "{notice}");
    assert!(has_audio(&out));
}
