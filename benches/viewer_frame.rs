//! CPU time of one viewer frame with the panels open, for a 31-joint motion: the egui UI,
//! its tessellation, the clock, pose evaluation, instance building and the frame's draw data —
//! everything the window does per frame except uploading, waiting for the GPU and vsync. `cargo bench --bench viewer_frame`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use kinema::motion_file::MotionFile;
use kinema::viewer::{Viewer, panels};

fn viewer_frame(c: &mut Criterion) {
    const FILE: &str = "corpus/cmu_01_01_fairmotion.bvh";
    let Some(path) = kinema_testkit::file(FILE) else {
        println!("skipped viewer_frame: {FILE} is only in ../shared, which is not here");
        return;
    };
    let bvh = kinema_bvh::load(&path).unwrap();
    let mut viewer = Viewer::new(
        vec![MotionFile::new(
            Some(path),
            "cmu_01_01_fairmotion.bvh".into(),
            bvh,
        )],
        1,
    );
    viewer.selected = Some((0, 5));
    viewer.view.stats = true;
    let ctx = egui::Context::default();
    let input = || egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(1280.0, 760.0),
        )),
        ..Default::default()
    };
    c.bench_function(
        "viewer frame: UI + tessellation + pose + instances (31 joints)",
        |b| {
            b.iter(|| {
                let mut output = ctx.run_ui(input(), |ui| panels::show(ui, &mut viewer));
                // No renderer takes the font atlas here; egui wants deltas cleared, not dropped.
                std::mem::take(&mut output.textures_delta).clear();
                let jobs = ctx.tessellate(output.shapes, output.pixels_per_point);
                viewer.update(Duration::from_micros(16_667));
                // The 3D view's draw data, through the one frame path.
                black_box(viewer.scene_draw_data(1.0));
                black_box(jobs);
            })
        },
    );
}

criterion_group!(benches, viewer_frame);
criterion_main!(benches);
