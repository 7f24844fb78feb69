//! CPU time of one viewer frame with the panels open: the egui UI, its tessellation, the
//! clock, pose evaluation, instance building and the frame's draw data — everything the
//! window does per frame except uploading, waiting for the GPU and vsync.
//! `cargo bench --bench viewer_frame`.
//!
//! The curves panel's cost is measured on the UI alone (egui's run and tessellation, which
//! is all the panel adds to), with and without six curves of a 4,918-frame clip and of a
//! 100,000-frame one, side by side in one run. Targets: 1 ms and 2 ms.
//!
//! The waveform lane's cost, on the UI alone too: a 10-minute clip without sound, with a
//! 10-minute 48 kHz stereo sound (its columns kept from frame to frame), and with the offset
//! dragged every frame (the columns computed again each time). Target: 0.3 ms over none.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use kinema::motion_file::MotionFile;
use kinema::stage::PosedFigures;
use kinema::viewer::{Viewer, ui};

fn input() -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(1280.0, 760.0),
        )),
        ..Default::default()
    }
}

fn open(path: &Path, bvh: kinema_bvh::Bvh) -> Viewer {
    let name = kinema_testkit::file_name(path);
    Viewer::new(vec![MotionFile::new(Some(path.into()), name, bvh)], 1)
}

/// The UI of one frame: egui's run of the panels and its tessellation.
fn ui_frame(ctx: &egui::Context, viewer: &mut Viewer) {
    let mut output = ctx.run_ui(input(), |ui| ui::show(ui, viewer));
    // No renderer takes the font atlas here; egui wants deltas cleared, not dropped.
    std::mem::take(&mut output.textures_delta).clear();
    black_box(ctx.tessellate(output.shapes, output.pixels_per_point));
}

fn viewer_frame(c: &mut Criterion) {
    const FILE: &str = "corpus/cmu_01_01_fairmotion.bvh";
    let Some(path) = kinema_testkit::file(FILE) else {
        println!("skipped viewer_frame: {FILE} is only in ../shared, which is not here");
        return;
    };
    let mut viewer = open(&path, kinema_bvh::load(&path).unwrap());
    viewer.select(Some((0, 5)));
    viewer.curves_mut().open = false;
    viewer.toggles_mut().stats = true;
    let ctx = egui::Context::default();
    c.bench_function(
        "viewer frame: UI + tessellation + pose + instances (31 joints)",
        |b| {
            b.iter(|| {
                ui_frame(&ctx, &mut viewer);
                viewer.update(Duration::from_micros(16_667));
                // The 3D view's draw data, through the one frame path.
                black_box(viewer.pane_draw_data(0, PosedFigures::Cpu, 1.0));
            })
        },
    );
}

/// `path`'s motion rows repeated to `frames` frames.
fn repeated(path: &Path, frames: usize) -> kinema_bvh::Bvh {
    let text = std::fs::read(path).unwrap();
    let long = kinema_testkit::synthetic::repeat_motion_to_frames(&text, frames);
    kinema_bvh::read(long.as_slice(), Some(long.len() as u64)).unwrap()
}

/// The root's six channels as curves, playing, on a clip of `frames` frames (the file's own
/// when `None`, else its rows repeated).
fn curves_viewer(path: &Path, frames: Option<usize>, curves: bool) -> Viewer {
    let bvh = match frames {
        None => kinema_bvh::load(path).unwrap(),
        Some(frames) => repeated(path, frames),
    };
    let mut viewer = open(path, bvh);
    viewer.select(Some((0, 0)));
    viewer.curves_mut().open = curves;
    viewer.curves_mut().show_channels = true;
    viewer.curves_mut().show_world = false;
    viewer.curves_mut().show_speed = false;
    viewer
}

fn curves_frame(c: &mut Criterion) {
    const FILE: &str = "wild/lafan1_walk4_subject1.bvh";
    let Some(path) = kinema_testkit::file(FILE) else {
        println!("skipped curves: {FILE} is only in ../shared, which is not here");
        return;
    };
    let ctx = egui::Context::default();
    let mut group = c.benchmark_group("viewer UI (egui run + tessellation)");
    for (label, frames) in [("4,918 frames", None), ("100,000 frames", Some(100_000))] {
        for curves in [false, true] {
            let mut viewer = curves_viewer(&path, frames, curves);
            let frame_count = viewer.clock().frame_count();
            // The first frame computes the curves; the benchmark times the frames after.
            ui_frame(&ctx, &mut viewer);
            viewer.update(Duration::from_micros(16_667));
            let shown = viewer.curves().set().map_or(0, |s| {
                s.curves
                    .iter()
                    .filter(|c| c.group <= kinema::viewer::panels::curve_data::CurveGroup::Position)
                    .count()
            });
            assert_eq!(shown, if curves { 6 } else { 0 });
            let name = format!(
                "{label} ({frame_count}), {}",
                if curves { "6 curves" } else { "no curves" }
            );
            group.bench_function(name, |b| {
                b.iter(|| {
                    ui_frame(&ctx, &mut viewer);
                    // The clock moves on, so the playhead and the values shown change.
                    viewer.clock_mut().advance(Duration::from_micros(16_667));
                })
            });
        }
    }
    group.finish();
}

/// 10 minutes of 48 kHz stereo: a tone whose loudness swells and falls every second.
fn ten_minute_sound() -> kinema::sound::Sound {
    let frames = 600 * 48_000;
    let samples = (0..frames)
        .flat_map(|i| {
            let t = i as f32 / 48_000.0;
            let loudness = (t * std::f32::consts::PI).sin().abs();
            let value = (loudness * 20_000.0 * (t * 440.0 * std::f32::consts::TAU).sin()) as i16;
            [value, value / 2]
        })
        .collect();
    kinema::sound::Sound::new("ten_minutes.wav".into(), 48_000, 2, samples)
}

fn waveform_frame(c: &mut Criterion) {
    const FILE: &str = "corpus/cmu_01_01_fairmotion.bvh";
    let Some(path) = kinema_testkit::file(FILE) else {
        println!("skipped waveform: {FILE} is only in ../shared, which is not here");
        return;
    };
    let sound = std::sync::Arc::new(ten_minute_sound());
    let ctx = egui::Context::default();
    // 10 minutes at the file's 120 fps.
    let ten_minutes = repeated(&path, 600 * 120);
    let mut group = c.benchmark_group("waveform lane (egui run + tessellation, 10-minute clip)");
    for (name, with_sound, drag_offset) in [
        ("no sound", false, false),
        ("10-minute WAV", true, false),
        ("10-minute WAV, offset dragged", true, true),
    ] {
        let mut viewer = open(&path, ten_minutes.clone());
        viewer.curves_mut().open = false;
        viewer.sound_mut().track = with_sound.then(|| std::sync::Arc::clone(&sound));
        ui_frame(&ctx, &mut viewer);
        let mut offset = 0.0;
        group.bench_function(name, |b| {
            b.iter(|| {
                if drag_offset {
                    offset = if offset == 0.0 { 1.0 } else { 0.0 };
                    viewer.sound_mut().set_offset_ms(offset);
                }
                ui_frame(&ctx, &mut viewer);
                viewer.clock_mut().advance(Duration::from_micros(16_667));
            })
        });
    }
    group.finish();
}

criterion_group!(benches, viewer_frame, curves_frame, waveform_frame);
criterion_main!(benches);
