//! The viewer driven through egui_kittest, as the UI tests share it: a viewer on a file,
//! the harness that runs the window's UI and update per frame (with or without painting the
//! 3D view on lavapipe), and a library folder made from the vendored files.
#![allow(dead_code)]

use std::time::{Duration, Instant};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use kinema::motion_file::MotionFile;
use kinema::stage::PosedFigures;
use kinema::viewer::views::scene_view::SceneView;
use kinema::viewer::{Viewer, ui};

pub const STEP: Duration = Duration::from_millis(16);

pub fn viewer(file: &str) -> Viewer {
    viewer_with_copies(file, 1)
}

/// `viewer`, each figure drawn `copies` times (`--copies`).
pub fn viewer_with_copies(file: &str, copies: usize) -> Viewer {
    let path = kinema_testkit::file(&format!("corpus/{file}"))
        .unwrap_or_else(|| panic!("{file} is vendored or shipped, so always here"));
    let bvh = kinema_bvh::load(&path).unwrap();
    Viewer::new(
        vec![MotionFile::new(Some(path), file.to_owned(), bvh)],
        copies,
    )
}

/// Waits (up to 30 s) for the files the viewer is loading, and takes them in.
pub fn finish_loading(viewer: &mut Viewer) {
    let deadline = std::time::Instant::now() + Duration::from_secs(30);
    while !viewer.poll_loading() {
        assert!(
            std::time::Instant::now() < deadline,
            "loading never finished"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// The UI as the window runs it: panels, then the clock and stage, once per frame.
pub fn harness(viewer: Viewer) -> Harness<'static, Viewer> {
    Harness::builder()
        .with_size(egui::vec2(1100.0, 700.0))
        .build_ui_state(
            |ui, viewer: &mut Viewer| {
                ui::show(ui, viewer);
                viewer.update(STEP);
            },
            viewer,
        )
}

/// The UI with the 3D view painted as the window paints it (an egui widget), on the test
/// renderer's own device, so a snapshot holds the skeleton too.
pub fn rendered_harness(viewer: Viewer, size: egui::Vec2) -> Harness<'static, Viewer> {
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let renderer = egui_kittest::wgpu::WgpuTestRenderer::from_render_state(render_state.clone());
    let mut scene = SceneView::new(&render_state.device, 1);
    let mut second = SceneView::new(&render_state.device, 1);
    Harness::builder()
        .with_size(size)
        .renderer(renderer)
        .build_ui_state(
            move |ui, viewer: &mut Viewer| {
                viewer.set_pane_textures([scene.texture_id(), second.texture_id()]);
                ui::show(ui, viewer);
                viewer.update(Duration::ZERO);
                let pixels_per_point = ui.ctx().pixels_per_point();
                let (draw, size) = viewer.pane_draw_data(0, PosedFigures::Cpu, pixels_per_point);
                let mut renderer = render_state.renderer.write();
                let mut commands = vec![scene.paint(
                    &render_state.device,
                    &render_state.queue,
                    &mut renderer,
                    size,
                    &draw,
                )];
                // Compare's second view, when shown, as the window paints it.
                if viewer.panes().len() > 1 {
                    let (draw, size) =
                        viewer.pane_draw_data(1, PosedFigures::Cpu, pixels_per_point);
                    commands.push(second.paint(
                        &render_state.device,
                        &render_state.queue,
                        &mut renderer,
                        size,
                        &draw,
                    ));
                }
                render_state.queue.submit(commands);
            },
            viewer,
        )
}

/// A library of `count` real files (the vendored ones, linked again and again in nested
/// folders), one broken file and one that is not BVH at all.
pub fn library_folder(name: &str, count: usize) -> std::path::PathBuf {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let sources: Vec<_> = std::fs::read_dir(kinema_testkit::vendored_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "bvh"))
        .filter(|p| !p.to_string_lossy().contains("truncated"))
        .collect();
    for i in 0..count {
        let source = &sources[i % sources.len()];
        let folder = dir.join(format!("take{}", i / 10));
        std::fs::create_dir_all(&folder).unwrap();
        let target = folder.join(format!(
            "{i:03}_{}",
            source.file_name().unwrap().to_string_lossy()
        ));
        if std::fs::hard_link(source, &target).is_err() {
            std::fs::copy(source, &target).unwrap();
        }
    }
    std::fs::write(
        dir.join("broken.bvh"),
        "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("not_a_bvh.bvh"),
        [0x89u8, b'P', b'N', b'G', 0, 1, 2],
    )
    .unwrap();
    dir
}

pub fn finish_library(harness: &mut Harness<'static, Viewer>) {
    let deadline = Instant::now() + Duration::from_secs(60);
    while harness
        .state()
        .library()
        .as_ref()
        .is_some_and(|l| l.progress().0 < l.progress().1)
    {
        assert!(
            Instant::now() < deadline,
            "the library never finished loading"
        );
        std::thread::sleep(Duration::from_millis(20));
        harness.run_steps(1);
    }
    harness.run_steps(3);
}

/// A viewer on the library view of `library_folder(name, count)`, in a 1280×800 harness,
/// every file loaded.
pub fn library_harness(name: &str, count: usize) -> Harness<'static, Viewer> {
    let dir = library_folder(name, count);
    let mut viewer = Viewer::new(Vec::new(), 1);
    viewer.open_library(&[dir], || {}).unwrap();
    let mut harness = harness(viewer);
    harness.set_size(egui::vec2(1280.0, 800.0));
    finish_library(&mut harness);
    harness
}

/// The Export window's settings for a small, quick clip: 0–0.5 s at 10 fps, 64×48, to `path`.
pub fn small_export(
    format: kinema::viewer::panels::export_settings::FormatChoice,
    path: &std::path::Path,
) -> kinema::viewer::panels::export_settings::ExportSettings {
    kinema::viewer::panels::export_settings::ExportSettings {
        format,
        range: Some((0.0, 0.5)),
        fps: Some(10.0),
        size: (64, 48),
        path: path.display().to_string(),
        ..Default::default()
    }
}

/// Opens Export…, sets `settings`, starts it and runs the UI until it is done: the notice it
/// left. The export runs in the background, the UI going on meanwhile.
pub fn run_export(
    harness: &mut Harness<'static, Viewer>,
    settings: kinema::viewer::panels::export_settings::ExportSettings,
) -> String {
    harness.get_by_label("Export…").click();
    harness.run_steps(2);
    *harness.state_mut().export_settings_mut() = settings;
    harness.run_steps(1);
    harness.get_by_label("Start export").click();
    harness.run_steps(1);
    assert!(
        harness.state().exporting(),
        "it runs in the background: {:?}",
        harness.state().error()
    );
    let deadline = Instant::now() + Duration::from_secs(120);
    while harness.state().exporting() {
        assert!(Instant::now() < deadline, "the export never finished");
        harness.run_steps(1);
        std::thread::sleep(Duration::from_millis(50));
    }
    harness.state().notice().unwrap_or_default().to_owned()
}

/// The mouse wheel turned by `delta_y` points (negative: scrolled down), where the pointer is.
pub fn wheel(harness: &mut Harness<'static, Viewer>, delta_y: f32) {
    harness.event(egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(0.0, delta_y),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Unknown,
        modifiers: egui::Modifiers::NONE,
    });
}

/// A press and release of the primary button at `at`, as a mouse click.
pub fn click_at(harness: &mut Harness<'static, Viewer>, at: egui::Pos2) {
    harness.hover_at(at);
    harness.drag_at(at);
    harness.run_steps(1);
    harness.drop_at(at);
    harness.run_steps(2);
}

/// A viewer of these vendored corpus files, side by side on one timeline.
pub fn open_together(files: &[&str]) -> Viewer {
    let load = |file: &&str| {
        let path = super::file(&format!("corpus/{file}")).unwrap();
        let bvh = kinema_bvh::load(&path).unwrap();
        MotionFile::new(Some(path), (*file).to_owned(), bvh)
    };
    Viewer::new(files.iter().map(load).collect(), 1)
}

/// Selects `joint` by clicking it in the tree; returns the curves panel's plot rectangles.
pub fn select_in_tree(harness: &mut Harness<'static, Viewer>, joint: &str) -> Vec<egui::Rect> {
    harness.get_by_label(joint).click();
    harness.run_steps(3);
    harness.state().curves().plot_rects.clone()
}

/// A pointer press, move and release with `button` from `from` to `to`, as a mouse does.
pub fn drag_with(
    harness: &mut Harness<'static, Viewer>,
    button: egui::PointerButton,
    from: egui::Pos2,
    to: egui::Pos2,
) {
    let press = |pos, pressed| egui::Event::PointerButton {
        pos,
        button,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    harness.event(egui::Event::PointerMoved(from));
    harness.event(press(from, true));
    harness.run_steps(1);
    for step in 1..=4 {
        harness.event(egui::Event::PointerMoved(from.lerp(to, step as f32 / 4.0)));
        harness.run_steps(1);
    }
    harness.event(press(to, false));
    harness.run_steps(2);
}

/// The viewer's views (the 3D view, and compare's second one) drawn with the stage's CPU
/// figures, then with FK on the GPU as the window poses them (`GpuPosing`): the same pictures
/// within the golden tolerance. FK on the GPU is off again after.
pub fn gpu_views_match_cpu(harness: &mut Harness<'_, Viewer>, name: &str) {
    use kinema::render::offscreen::{Image, OFFSCREEN_FORMAT, Offscreen};
    use kinema::render::{AdapterPreference, DrawData, Gpu, SceneRenderer};
    use kinema::viewer::window::gpu_posing::GpuPosing;
    let gpu = Gpu::headless(AdapterPreference::Software).expect("lavapipe");
    let renderer = SceneRenderer::new(&gpu.device, OFFSCREEN_FORMAT, 1);
    let render = |(draw, size): (DrawData<'_>, (u32, u32))| -> Image {
        let mut offscreen = Offscreen::new(&gpu, &renderer, size.0, size.1);
        offscreen.draw(&gpu, &renderer, &draw).unwrap();
        offscreen.read(&gpu).unwrap()
    };
    let views = |viewer: &Viewer, posing: Option<&GpuPosing>| -> Vec<Image> {
        (0..viewer.panes().len())
            .map(|pane| {
                let figures = posing.map_or(PosedFigures::Cpu, |p| p.posed(viewer, pane));
                render(viewer.pane_draw_data(pane, figures, 1.0))
            })
            .collect()
    };
    let on_cpu = views(harness.state(), None);
    harness.state_mut().toggles_mut().fk_on_gpu = true;
    harness.run_steps(2);
    assert!(
        harness.state().posing().on_gpu(),
        "{}",
        harness.state().posing()
    );
    assert_eq!(
        harness.state().figures().joint_instance_count(),
        0,
        "no CPU figures"
    );
    let mut posing = GpuPosing::default();
    let pass = posing.pose(&gpu, harness.state_mut()).expect("posed");
    gpu.queue.submit([pass]);
    let on_gpu = views(harness.state(), Some(&posing));
    assert_eq!(on_cpu.len(), on_gpu.len());
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    for (view, (cpu, gpu)) in on_cpu.iter().zip(&on_gpu).enumerate() {
        let pixels = f64::from(cpu.width * cpu.height);
        let allowed = (pixels * super::golden::PIXEL_FRACTION_TOLERANCE) as usize;
        let differing = super::golden::differing_pixels(&cpu.pixels, &gpu.pixels);
        cpu.save_png(&out.join(format!("{name}-{view}-cpu.png")))
            .unwrap();
        gpu.save_png(&out.join(format!("{name}-{view}-gpu.png")))
            .unwrap();
        assert!(
            differing <= allowed,
            "{name}, view {view}: the GPU's differs from the CPU's in {differing} pixels (at most {allowed})"
        );
    }
    harness.state_mut().toggles_mut().fk_on_gpu = false;
    harness.run_steps(2);
}

/// Ghost instances and line vertices in the 3D view's draw data.
pub fn overlay_counts(viewer: &Viewer) -> (usize, usize) {
    let (draw, _) = viewer.pane_draw_data(0, PosedFigures::Cpu, 1.0);
    let ghosts = draw.ghost_bones.iter().chain(&draw.ghost_joints);
    (
        ghosts.map(|part| part.len()).sum(),
        draw.lines.iter().map(|part| part.len()).sum(),
    )
}

/// Where the UI snapshots are kept (egui_kittest's default, stated once).
pub const SNAPSHOT_DIR: &str = "tests/snapshots";

/// A pixel of a UI snapshot counts as different when its weighted squared YIQ distance to
/// the recorded pixel (egui_kittest's measure, 0 to 35 215) is above this: about 5/255 in
/// grey, so the last-bit rounding of lavapipe's shading on another CPU passes and text or a
/// bone drawn or not does not. egui_kittest's default (0.6) is under 2/255.
pub const SNAPSHOT_PIXEL_THRESHOLD: f32 = 12.0;

/// …and a snapshot fails when more than this many of its pixels do (anti-aliased edge
/// pixels aside, which dify tells apart): lavapipe on another CPU moves a few edge pixels
/// of the 3D view across a triangle's edge, while a missing label or figure is hundreds.
pub const SNAPSHOT_MAX_FAILED_PIXELS: usize = 40;

/// The options every UI snapshot is checked with, recorded in `dir`.
pub fn snapshot_options_in(dir: impl Into<std::path::PathBuf>) -> egui_kittest::SnapshotOptions {
    egui_kittest::SnapshotOptions::new()
        .threshold(SNAPSHOT_PIXEL_THRESHOLD)
        .max_failed_pixels(SNAPSHOT_MAX_FAILED_PIXELS)
        .output_path(dir)
}

/// The UI as drawn now against its snapshot `name` in tests/snapshots, with the stated
/// tolerance; on failure egui_kittest writes `name.new.png` and `name.diff.png` beside it,
/// and `UPDATE_SNAPSHOTS=1` records it anew.
#[track_caller]
pub fn snapshot<T>(harness: &mut Harness<'_, T>, name: &str) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(SNAPSHOT_DIR);
    harness.snapshot_options(name, &snapshot_options_in(dir));
}
