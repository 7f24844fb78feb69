//! The viewer's Export… of what it shows: a library's grid exports its tiles playing, in
//! their cells (a tile's file holds no channel values, so the export poses from the tile's
//! own data), and a motion with a sound exports an MP4 that carries it.

mod common;

use std::process::Command;
use std::time::{Duration, Instant};

use egui_kittest::kittest::Queryable;
use kinema::motion_file::MotionFile;
use kinema::viewer::Viewer;
use kinema::viewer::export_dialog::{ExportSettings, FormatChoice, export_stage};

#[test]
fn the_library_grid_exports_its_tiles_playing_where_they_stand() {
    let harness = common::ui::library_harness("export_grid", 12);
    let viewer = harness.state();
    let shown = &viewer.stage.characters;
    assert!(shown.len() >= 6, "{} tiles shown", shown.len());
    assert!(
        shown.iter().all(|c| c.file.motion_dropped),
        "tiles hold no values"
    );
    let stage = export_stage(viewer).unwrap();
    assert_eq!(stage.characters.len(), shown.len());
    for (copy, tile) in stage.characters.iter().zip(shown) {
        assert_eq!(
            copy.evaluator.frame_count(),
            tile.evaluator.frame_count(),
            "{}",
            tile.name()
        );
        assert_eq!(
            copy.placement,
            tile.placement,
            "{} stays in its cell",
            tile.name()
        );
        assert_ne!(copy.id, tile.id, "its own GPU uploads");
    }
    assert!(
        stage.duration() > 1.0,
        "the clips play: {} s",
        stage.duration()
    );
}

/// Runs the Export window's current settings to the end; the notice it left.
fn export(harness: &mut egui_kittest::Harness<'static, Viewer>) -> String {
    harness.get_by_label("Start export").click();
    harness.run_steps(1);
    let deadline = Instant::now() + Duration::from_secs(180);
    while harness.state().export.is_some() {
        assert!(Instant::now() < deadline, "the export never finished");
        harness.run_steps(1);
        std::thread::sleep(Duration::from_millis(50));
    }
    let viewer = harness.state();
    assert_eq!(viewer.error, None);
    viewer.notice.clone().unwrap_or_default()
}

#[test]
fn an_mp4_from_the_export_window_carries_the_sound() {
    let dir = common::out_dir("viewer_export", "sound");
    let source = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let motion = dir.join("jacks.bvh");
    std::fs::copy(source, &motion).unwrap();
    // A second of a 440 Hz tone beside it.
    let tone: Vec<i16> = (0..22_050)
        .map(|i| (8_000.0 * (i as f64 * 440.0 * std::f64::consts::TAU / 22_050.0).sin()) as i16)
        .collect();
    kinema::sound::wav::write_file(&dir.join("jacks.wav"), 22_050, 1, &tone).unwrap();
    let bvh = kinema_bvh::load(&motion).unwrap();
    let mut viewer = Viewer::new(vec![MotionFile::from_path(motion, bvh)], 1);
    viewer.sound.wait(&viewer.clock.clone());
    assert!(viewer.sound.track.is_some());
    viewer.clock.playing = false;
    let mut harness = common::ui::harness(viewer);
    harness.run_steps(2);
    harness.get_by_label("Export…").click();
    harness.run_steps(1);
    let out = dir.join("jacks.mp4");
    harness.state_mut().export_settings = ExportSettings {
        format: FormatChoice::Mp4,
        range: Some((0.0, 0.5)),
        fps: Some(10.0),
        size: (64, 48),
        path: out.display().to_string(),
        ..ExportSettings::default()
    };
    harness.run_steps(1);
    // The window offers the sound (beside its name under the timeline).
    assert_eq!(harness.get_all_by_label("jacks.wav").count(), 2);
    assert!(export(&mut harness).starts_with("Exported"));
    let probe = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-show_entries",
            "stream=codec_type",
            "-of",
            "csv=p=0",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let streams = String::from_utf8_lossy(&probe.stdout);
    assert!(streams.contains("audio"), "{streams}");
}
