//! The viewer's real egui UI driven through egui_kittest: clicks, drags and keys as a user
//! would, and snapshot images of the panels at a fixed frame (rendered with wgpu on lavapipe).

mod common;

use std::time::{Duration, Instant};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use kinema::motion_file::MotionFile;
use kinema::stage::PosedFigures;

use kinema::viewer::Viewer;

use common::ui::{
    finish_library, harness, library_folder, library_harness, rendered_harness, viewer,
};

#[test]
fn a_file_opens_playing_and_pause_and_play_stop_and_start_the_clock() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    assert!(harness.state().clock.playing, "an opened file plays");
    harness.get_by_label("Pause").click();
    harness.run_steps(2);
    let stopped_at = harness.state().clock.time();
    harness.run_steps(5);
    assert!(!harness.state().clock.playing);
    assert_eq!(
        harness.state().clock.time(),
        stopped_at,
        "paused, the clock stands still"
    );
    harness.get_by_label("Play").click();
    harness.run_steps(10);
    let state = harness.state();
    assert!(state.clock.playing, "Play starts the clock");
    assert!(
        state.clock.time() > stopped_at + 0.1,
        "time advanced to {}",
        state.clock.time()
    );
}

#[test]
fn dragging_the_slider_sets_the_frame_and_changes_the_pose() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    let before = harness.state().pose_positions(0).to_vec();
    let slider = harness.get_by_label("frame").rect();
    let start = slider.left_center() + egui::vec2(2.0, 0.0);
    let target = egui::pos2(slider.left() + slider.width() * 0.5, slider.center().y);
    harness.drag_at(start);
    harness.run_steps(1);
    harness.hover_at(target);
    harness.run_steps(1);
    harness.drop_at(target);
    harness.run_steps(2);
    let state = harness.state();
    let frame = state.clock.frame();
    assert!(
        (50..=75).contains(&frame),
        "dragged to the middle of 125 frames, got frame {frame}"
    );
    let after = state.pose_positions(0);
    let moved = before
        .iter()
        .zip(after)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f32::max);
    assert!(
        moved > 1.0,
        "the pose changed with the frame (largest move {moved})"
    );
}

#[test]
fn clicking_a_joint_in_the_tree_selects_it_and_shows_its_channels() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    harness.get_by_label("LeftHip").click();
    harness.run_steps(2);
    let joint = harness.state().stage.characters[0]
        .file
        .bvh
        .skeleton()
        .joints()
        .iter()
        .position(|j| j.name() == "LeftHip")
        .unwrap();
    assert_eq!(harness.state().selected, Some((0, joint)));
    harness.get_by_label("Selected: LeftHip");
    // The channel row in the side panel, and the curve of the same name in the legend.
    assert_eq!(harness.get_all_by_label("Zrotation").count(), 2);
}

#[test]
fn keys_step_play_and_change_speed() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    harness.key_press(egui::Key::Space);
    harness.run_steps(1);
    assert!(!harness.state().clock.playing, "Space pauses");
    harness.key_press(egui::Key::Home);
    harness.run_steps(1);
    harness.key_press(egui::Key::ArrowRight);
    harness.run_steps(1);
    harness.key_press(egui::Key::ArrowRight);
    harness.run_steps(1);
    assert_eq!(harness.state().clock.frame(), 2);
    harness.key_press(egui::Key::CloseBracket);
    harness.run_steps(1);
    assert_eq!(harness.state().clock.speed(), 1.5);
    harness.key_press(egui::Key::End);
    harness.run_steps(1);
    assert_eq!(harness.state().clock.frame(), 124);
    harness.key_press(egui::Key::Space);
    harness.run_steps(3);
    assert!(harness.state().clock.playing);
    harness.key_press(egui::Key::F1);
    harness.run_steps(1);
    harness.get_by_label("frame the figure (followed when it travels)");
}

#[test]
fn a_gltf_motion_opens_as_a_bvh_does() {
    let dir = common::out_dir("viewer_ui", "gltf");
    let walk = common::require_file!("corpus/cmu_12_01_walk_crlf.bvh");
    let bvh = kinema_bvh::load(&walk).unwrap();
    let exported = kinema_core::gltf::export(&bvh, &Default::default(), "walk").unwrap();
    let glb = dir.join("walk.glb");
    std::fs::write(&glb, exported.bytes).unwrap();
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.open_paths(vec![glb], || {});
    finish_loading(&mut viewer);
    let character = &viewer.stage.characters[0];
    assert_eq!(character.name(), "walk.glb");
    assert_eq!(
        character.evaluator.frame_count(),
        bvh.motion().frame_count()
    );
    assert_eq!(
        character.file.bvh.skeleton().joints()[0].name(),
        "Hips",
        "the skin's joints, named as in the BVH"
    );
}

#[test]
fn a_bad_file_shows_its_error_and_keeps_the_motion_shown() {
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    let bad = common::require_file!("malformed/fairmotion_01_01_merge_conflict.bvh");
    viewer.open_paths(vec![bad.clone()], || {});
    let deadline = Instant::now() + Duration::from_secs(20);
    while !viewer.poll_loading() {
        assert!(
            Instant::now() < deadline,
            "the bad file never finished loading"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(
        viewer.stage.characters[0].name(),
        "cmu_jumping_jacks_animdraw.bvh",
        "the motion shown stays"
    );
    let mut harness = harness(viewer);
    harness.run_steps(2);
    harness.get_by_label_contains(&format!(
        "{}:2939:1: error: expected a number, found `<<<<<<<`",
        bad.display()
    ));
    harness.get_by_label("Dismiss").click();
    harness.run_steps(2);
    assert!(harness.state().error.is_none());
}

#[test]
fn clicking_a_joint_in_the_3d_view_selects_it() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(3);
    harness.key_press(egui::Key::Space);
    harness.run_steps(1);
    let state = harness.state();
    // The topmost joint: the head, clear of the others on screen.
    let joints = state.stage.characters[0].file.bvh.skeleton().joints().len();
    let positions = &state.pose_positions(0)[..joints];
    let head = (0..joints)
        .max_by(|&a, &b| positions[a].y.total_cmp(&positions[b].y))
        .unwrap();
    let at = state.project(positions[head]).unwrap();
    harness.hover_at(at);
    harness.run_steps(1);
    harness.drag_at(at);
    harness.run_steps(1);
    harness.drop_at(at);
    harness.run_steps(2);
    assert_eq!(
        harness.state().selected,
        Some((0, head)),
        "the clicked joint is selected"
    );
}

#[test]
fn snapshot_of_the_panels_at_frame_40() {
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.clock.playing = false;
    viewer.clock.seek_frame(40);
    viewer.selected = Some((0, 0));
    let mut harness = rendered_harness(viewer, egui::vec2(1100.0, 700.0));
    harness.run_steps(3);
    harness.snapshot("viewer_panels_frame40");
}

fn finish_loading(viewer: &mut Viewer) {
    let deadline = Instant::now() + Duration::from_secs(30);
    while !viewer.poll_loading() {
        assert!(Instant::now() < deadline, "loading never finished");
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn files_opened_together_stand_side_by_side_on_one_timeline() {
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    // As a drop of two files, or Ctrl+O picking two.
    let first = common::require_file!("corpus/cmu_jumping_jacks_animdraw.bvh");
    let second = common::require_file!("corpus/cmu_01_01_fairmotion.bvh");
    viewer.open_paths(vec![first.clone(), second], || {});
    finish_loading(&mut viewer);
    assert_eq!(viewer.stage.characters.len(), 2);
    assert_eq!(
        viewer.title(),
        format!("{} (+1) — Kinema", common::file_name(&first))
    );
    let characters = &viewer.stage.characters;
    assert_ne!(
        characters[0].colors.bone, characters[1].colors.bone,
        "each skeleton has its own colour"
    );
    let first_right = characters[0].placement.x + characters[0].bounds.max.x;
    let second_left = characters[1].placement.x + characters[1].bounds.min.x;
    assert!(
        second_left > first_right,
        "the second stands to the right of the first"
    );
    // One timeline, as long as the longer clip (CMU 01_01: 2752 frames at 120 fps).
    assert_eq!(viewer.clock.frame_count(), 2752);
}

#[test]
fn reloading_a_changed_file_keeps_the_current_time() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("reload");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("walk.bvh");
    std::fs::copy(
        common::require_file!("corpus/cmu_12_01_walk_crlf.bvh"),
        &path,
    )
    .unwrap();
    let mut viewer = Viewer::new(Vec::new(), 1);
    viewer.open_paths(vec![path.clone()], || {});
    finish_loading(&mut viewer);
    viewer.clock.playing = false;
    viewer.clock.seek(2.5);
    // The file changes on disk (the window's watcher then opens the same paths again).
    std::fs::copy(
        common::require_file!("corpus/cmu_12_01_walk_crlf.bvh"),
        &path,
    )
    .unwrap();
    viewer.open_paths(vec![path], || {});
    finish_loading(&mut viewer);
    assert!(
        (viewer.clock.time() - 2.5).abs() < 1e-9,
        "time kept: {}",
        viewer.clock.time()
    );
}

#[test]
fn the_translation_toggle_switches_auto_replace_and_add() {
    use kinema::pose::TranslationMode;
    let mut viewer = viewer("synthetic_add_deltas.bvh");
    viewer.clock.playing = false;
    let mut harness = harness(viewer);
    harness.run_steps(2);
    assert_eq!(harness.state().view.translation, TranslationMode::Auto);
    harness.get_by_label("replace 1, add 7");
    let auto = harness.state().pose_positions(0).to_vec();

    harness.get_by_label("Replace").click();
    harness.run_steps(2);
    assert_eq!(harness.state().view.translation, TranslationMode::Replace);
    harness.get_by_label("replace OFFSET (8)");
    let replaced = harness.state().pose_positions(0).to_vec();
    assert_ne!(auto, replaced, "replacing the deltas moves the joints");

    harness.get_by_label("Auto").click();
    harness.run_steps(2);
    assert_eq!(harness.state().pose_positions(0), &auto[..]);
}

#[test]
fn settings_round_trip_through_the_viewer_and_recent_files_reopen_from_the_menu() {
    use kinema::pose::TranslationMode;
    use kinema::viewer::settings::Settings;
    let walk = common::file("corpus/cmu_12_01_walk_crlf.bvh").expect("vendored");
    let mut settings = Settings {
        view: kinema::viewer::ViewToggles {
            grid: false,
            names: true,
            translation: TranslationMode::Add,
            ..Default::default()
        },
        speed: 2.0,
        looping: false,
        ..Settings::default()
    };
    settings.add_recent(&walk);
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.apply_settings(&settings);
    assert!(!viewer.view.grid && viewer.view.names);
    assert_eq!(viewer.view.translation, TranslationMode::Add);
    assert_eq!((viewer.clock.speed(), viewer.clock.looping), (2.0, false));
    let mut stored = Settings::default();
    viewer.store_settings(&mut stored);
    stored.recent = settings.recent.clone();
    assert_eq!(
        stored, settings,
        "what the viewer stores is what it was given"
    );

    let mut harness = harness(viewer);
    harness.run_steps(2);
    harness.get_by_label("Recent").click();
    harness.run_steps(2);
    harness.get_by_label("cmu_12_01_walk_crlf.bvh").click();
    harness.run_steps(2);
    assert_eq!(
        harness.state().requests(),
        [kinema::viewer::Request::Open(vec![
            std::path::absolute(&walk).unwrap()
        ])]
    );
}

#[test]
fn a_gpu_error_reaches_the_error_banner() {
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    // What the window does with `Gpu::take_error` (tests/render.rs checks that it is recorded).
    viewer.show_gpu_error("Validation Error: buffer too large");
    let mut harness = harness(viewer);
    harness.run_steps(2);
    harness.get_by_label_contains("GPU error: Validation Error: buffer too large");
}

#[test]
fn a_screenshot_is_the_3d_view_as_a_png_beside_the_file() {
    use kinema::render::offscreen::OFFSCREEN_FORMAT;
    use kinema::render::{AdapterPreference, Gpu, SceneRenderer};
    let dir = kinema_testkit::fresh_dir(
        std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("screenshot"),
    );
    let path = dir.join("walk.bvh");
    std::fs::copy(
        common::file("corpus/cmu_12_01_walk_crlf.bvh").unwrap(),
        &path,
    )
    .unwrap();
    let mut viewer = Viewer::new(Vec::new(), 1);
    viewer.open_paths(vec![path.clone()], || {});
    finish_loading(&mut viewer);
    viewer.clock.playing = false;
    viewer.clock.seek_frame(12);
    // F12 asks for one (the window then takes it).
    let mut harness = harness(viewer);
    harness.run_steps(1);
    harness.key_press(egui::Key::F12);
    harness.run_steps(1);
    assert_eq!(
        harness.state().requests(),
        [kinema::viewer::Request::Screenshot]
    );
    let viewer = harness.state();

    let gpu = Gpu::headless(AdapterPreference::Software).expect("lavapipe");
    let renderer = SceneRenderer::new(&gpu.device, OFFSCREEN_FORMAT, 1);
    let saved =
        kinema::viewer::screenshot::take(&gpu, &renderer, viewer, PosedFigures::Cpu, (200, 150))
            .unwrap();
    assert_eq!(saved, dir.join("walk_frame00012.png"));
    let image = common::golden::load_png(&saved).unwrap();
    assert_eq!((image.width, image.height), (200, 150));
    let background = image.pixel(0, 0);
    let drawn = image
        .pixels
        .chunks(4)
        .filter(|p| p[..3] != background[..3])
        .count();
    assert!(drawn > 500, "the skeleton is in it ({drawn} pixels)");
    // A second one does not overwrite the first.
    let second =
        kinema::viewer::screenshot::take(&gpu, &renderer, viewer, PosedFigures::Cpu, (200, 150))
            .unwrap();
    assert_eq!(second, dir.join("walk_frame00012-2.png"));
}

#[test]
fn the_look_menu_switches_shadows_capsules_the_light_theme_and_the_body() {
    use kinema::stage::{BoneStyle, Theme};
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.clock.playing = false;
    let mut harness = harness(viewer);
    harness.run_steps(2);
    let look = harness.state().stage_options().look;
    assert!(
        look.shadows,
        "shadows are on by default, as in kinema render"
    );
    assert_eq!(
        (look.bones, look.theme),
        (BoneStyle::Octahedron, Theme::Dark)
    );
    let joints = harness.state().figures.joint_instance_count();

    for item in ["Shadows", "Capsules", "Light theme"] {
        harness.get_by_label("Look").click();
        harness.run_steps(2);
        harness.get_by_label(item).click();
        harness.run_steps(2);
    }
    let viewer = harness.state();
    let look = viewer.look();
    assert!(!look.shadows);
    assert_eq!((look.bones, look.theme), (BoneStyle::Capsule, Theme::Light));
    // Capsules close each bone with a sphere at both ends, in the joints' draw.
    assert!(viewer.figures.joint_instance_count() > joints);
    let (draw, _) = viewer.pane_draw_data(0, PosedFigures::Cpu, 1.0);
    assert!(draw.shadow_map.is_none());
    assert_eq!(draw.background.truncate(), Theme::Light.background());

    // Body: the skeleton's mannequin instead of its bones, skinned every frame.
    harness.get_by_label("Look").click();
    harness.run_steps(2);
    harness.get_by_label("Body").click();
    harness.run_steps(2);
    let viewer = harness.state();
    assert_eq!(viewer.look().bones, BoneStyle::Body);
    let (draw, _) = viewer.pane_draw_data(0, PosedFigures::Cpu, 1.0);
    assert_eq!(draw.bodies.len(), 1);
    assert!(draw.bodies[0].mesh.vertex_count() > 1000);
    assert_eq!(viewer.figures.bone_instance_count(), 0);
}

#[test]
fn export_runs_in_the_background_and_cancel_leaves_nothing() {
    use kinema::viewer::export_dialog::{ExportSettings, FormatChoice};
    let dir = kinema_testkit::fresh_dir(
        std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("export_ui"),
    );
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.clock.playing = false;
    let mut harness = harness(viewer);
    harness.run_steps(2);
    let gif = dir.join("jacks.gif");
    let notice = common::ui::run_export(
        &mut harness,
        common::ui::small_export(FormatChoice::Gif, &gif),
    );
    assert!(
        notice.starts_with("Exported"),
        "{notice} / {:?}",
        harness.state().error
    );
    let decoder = gif::DecodeOptions::new()
        .read_info(std::fs::File::open(&gif).unwrap())
        .unwrap();
    assert_eq!((decoder.width(), decoder.height()), (64, 48));

    // A long one, cancelled at once: nothing is written.
    let cancelled = dir.join("cancelled.gif");
    harness.get_by_label("Export…").click();
    harness.run_steps(1);
    harness.state_mut().export_settings = ExportSettings {
        format: FormatChoice::Gif,
        range: None,
        fps: Some(30.0),
        size: (320, 240),
        path: cancelled.display().to_string(),
        ..ExportSettings::default()
    };
    harness.run_steps(1);
    harness.get_by_label("Start export").click();
    harness.run_steps(1);
    assert!(
        harness.state().export.is_some(),
        "the long export runs: {:?} / {:?}",
        harness.state().error,
        harness.state().notice
    );
    harness.run_steps(2);
    harness.get_by_label("Cancel").click();
    let deadline = Instant::now() + Duration::from_secs(120);
    while harness.state().export.is_some() {
        assert!(
            Instant::now() < deadline,
            "the cancelled export never stopped"
        );
        harness.run_steps(1);
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(!cancelled.exists());
    let notice = harness.state().notice.clone().unwrap_or_default();
    assert!(notice.contains("cancelled"), "{notice}");
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "only the finished GIF, no temporary file"
    );
}

/// A press and release of the primary button at `at`, as a mouse click.
fn click_at(harness: &mut Harness<'static, Viewer>, at: egui::Pos2) {
    harness.hover_at(at);
    harness.drag_at(at);
    harness.run_steps(1);
    harness.drop_at(at);
    harness.run_steps(2);
}

/// A viewer of these vendored corpus files, side by side on one timeline.
fn open_together(files: &[&str]) -> Viewer {
    let load = |file: &&str| {
        let path = common::file(&format!("corpus/{file}")).unwrap();
        let bvh = kinema_bvh::load(&path).unwrap();
        MotionFile::new(Some(path), (*file).to_owned(), bvh)
    };
    Viewer::new(files.iter().map(load).collect(), 1)
}

/// Selects `joint` by clicking it in the tree; returns the curves panel's plot rectangles.
fn select_in_tree(harness: &mut Harness<'static, Viewer>, joint: &str) -> Vec<egui::Rect> {
    harness.get_by_label(joint).click();
    harness.run_steps(3);
    harness.state().curves.plot_rects.clone()
}

/// A pointer press, move and release with `button` from `from` to `to`, as a mouse does.
fn drag_with(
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

#[test]
fn selecting_a_joint_shows_its_curves_and_clicking_a_plot_seeks() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    assert!(
        harness.state().curves.plot_rects.is_empty(),
        "no joint selected: no curves"
    );
    let plots = select_in_tree(&mut harness, "Hips");
    harness.get_by_label("Curves: Hips");
    // Hips: rotation channels, position channels and world position.
    assert_eq!(plots.len(), 3, "{plots:?}");
    let names: Vec<String> = harness.state().curves.set().unwrap().curves[..6]
        .iter()
        .map(|c| c.name.clone())
        .collect();
    assert!(names.contains(&"Zrotation".to_owned()) && names.contains(&"Xposition".to_owned()));
    let duration = harness.state().clock.duration();
    let plot = plots[0];
    harness.get_by_label("Pause").click();
    harness.run_steps(1);
    let at = egui::pos2(plot.left() + plot.width() * 0.75, plot.center().y);
    click_at(&mut harness, at);
    let time = harness.state().clock.time();
    assert!(
        (time - duration * 0.75).abs() < duration * 0.01,
        "clicked at 75% of {duration} s, the time is {time}"
    );
    // Dragging scrubs.
    let to = egui::pos2(plot.left() + plot.width() * 0.25, plot.center().y);
    drag_with(&mut harness, egui::PointerButton::Primary, at, to);
    let time = harness.state().clock.time();
    assert!(
        (time - duration * 0.25).abs() < duration * 0.01,
        "dragged to 25% of {duration} s, the time is {time}"
    );
    assert!(!harness.state().clock.playing, "seeking in a plot pauses");
    // G hides the panel, and shows it again.
    harness.key_press(egui::Key::G);
    harness.run_steps(2);
    assert!(harness.query_by_label("Curves: Hips").is_none());
    harness.key_press(egui::Key::G);
    harness.run_steps(2);
    harness.get_by_label("Curves: Hips");
}

#[test]
fn a_range_dragged_in_the_curves_is_an_a_b_loop_that_plays_only_that_range() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    let plot = select_in_tree(&mut harness, "LeftHip")[0];
    let duration = harness.state().clock.duration();
    let x = |fraction: f32| egui::pos2(plot.left() + plot.width() * fraction, plot.center().y);
    drag_with(&mut harness, egui::PointerButton::Secondary, x(0.2), x(0.5));
    let (a, b) = harness.state().clock.range().expect("a range was selected");
    assert!(
        (a - duration * 0.2).abs() < duration * 0.01
            && (b - duration * 0.5).abs() < duration * 0.01,
        "selected 20%–50% of {duration} s, got {a}–{b}"
    );
    // The timeline shows the loop (its label clears it) and playing stays inside it.
    let label = format!("{a:.2}–{b:.2} s ×");
    harness.get_by_label(&label);
    harness.state_mut().clock.playing = true;
    let mut seen = (f64::MAX, f64::MIN);
    for _ in 0..120 {
        harness.run_steps(1);
        let t = harness.state().clock.time();
        seen = (seen.0.min(t), seen.1.max(t));
    }
    assert!(seen.0 >= a - 1e-9 && seen.1 <= b + 1e-9, "played {seen:?}");
    assert!(seen.1 - seen.0 > (b - a) * 0.8, "and all of it: {seen:?}");
    harness.get_by_label(&label).click();
    harness.run_steps(1);
    assert_eq!(harness.state().clock.range(), None, "the label clears it");
    // The keys set it too: A at the current time, B later.
    harness.key_press(egui::Key::Space);
    harness.run_steps(1);
    harness.state_mut().clock.seek(1.0);
    harness.key_press(egui::Key::A);
    harness.run_steps(1);
    harness.state_mut().clock.seek(2.0);
    harness.key_press(egui::Key::B);
    harness.run_steps(1);
    assert_eq!(harness.state().clock.range(), Some((1.0, 2.0)));
    harness.key_press(egui::Key::X);
    harness.run_steps(1);
    assert_eq!(harness.state().clock.range(), None);
}

#[test]
fn the_wheel_zooms_and_pans_the_curves_along_time() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    let plot = select_in_tree(&mut harness, "Hips")[0];
    harness.hover_at(plot.center());
    harness.run_steps(1);
    harness.event(egui::Event::Zoom(2.0));
    harness.run_steps(2);
    let duration = harness.state().clock.duration();
    let (start, end) = harness.state().curves.span.expect("zoomed in");
    assert!(
        ((end - start) - duration / 2.0).abs() < duration * 0.02,
        "zoom 2× shows half the clip: {start}–{end} of {duration}"
    );
    harness.event(egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(0.0, -200.0),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Unknown,
        modifiers: egui::Modifiers::NONE,
    });
    harness.run_steps(10);
    let (panned, _) = harness.state().curves.span.unwrap();
    assert!(panned > start, "the wheel pans later: {start} → {panned}");
    harness.get_by_label("Whole clip").click();
    harness.run_steps(1);
    assert_eq!(harness.state().curves.span, None);
}

#[test]
fn the_glitch_list_and_timeline_show_an_injected_flip_and_a_click_jumps_there() {
    let path = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let original = kinema_bvh::load(&path).unwrap();
    let flip = common::column(&original, "LeftShoulder", "Zrotation");
    let glitched = common::with_values(&original, |values, channels| {
        values[60 * channels + flip] += 180.0;
    });
    let mut harness = harness(Viewer::new(
        vec![MotionFile::new(None, "flipped.bvh".into(), glitched)],
        1,
    ));
    harness.run_steps(2);
    // The timeline marks it: an error-class mark at frame 60's time.
    let frame_time = harness.state().clock.frame_time();
    let viewer = harness.state_mut();
    let marks = viewer.glitches.marks(&viewer.stage.characters);
    assert!(
        marks
            .iter()
            .any(|&(t, error)| error && (t - 60.0 * frame_time).abs() < 1e-6),
        "{marks:?}"
    );
    harness.get_by_label("Pause").click();
    harness.run_steps(1);
    harness
        .get_by_label("60 · 2.00 s · LeftShoulder · rotation-pop")
        .click();
    harness.run_steps(2);
    let state = harness.state();
    assert_eq!(state.clock.frame(), 60, "the click jumps to the frame");
    let shoulder = state.stage.characters[0]
        .file
        .bvh
        .skeleton()
        .joints()
        .iter()
        .position(|j| j.name() == "LeftShoulder")
        .unwrap();
    assert_eq!(state.selected, Some((0, shoulder)), "and selects the joint");
    harness.get_by_label("Curves: LeftShoulder");
    // A stricter pop threshold than the flip hides it.
    harness.state_mut().glitches.thresholds.pop_degrees = 190.0;
    harness.state_mut().glitches.invalidate();
    harness.run_steps(2);
    let viewer = harness.state_mut();
    let marks = viewer.glitches.marks(&viewer.stage.characters);
    assert!(
        !marks
            .iter()
            .any(|&(t, error)| error && (t - 60.0 * frame_time).abs() < 1e-6),
        "{marks:?}"
    );
}

#[test]
fn numpad_keys_choose_front_side_and_top_views_and_5_toggles_orthographic() {
    use std::f32::consts::FRAC_PI_2;
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    assert!(!harness.state().camera.orthographic, "perspective at first");
    for (key, yaw, pitch) in [
        (egui::Key::Num1, 0.0, 0.0),
        (egui::Key::Num3, FRAC_PI_2, 0.0),
        (egui::Key::Num7, 0.0, FRAC_PI_2),
    ] {
        harness.key_press(key);
        harness.run_steps(1);
        let camera = harness.state().camera;
        assert!(camera.orthographic, "{key:?} looks orthographic");
        assert!(
            (camera.yaw - yaw).abs() < 1e-6 && (camera.pitch - pitch).abs() < 1e-6,
            "{key:?}: yaw {} pitch {}",
            camera.yaw,
            camera.pitch
        );
    }
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Num1);
    harness.run_steps(1);
    assert!(
        (harness.state().camera.yaw - std::f32::consts::PI).abs() < 1e-6,
        "Ctrl+1: back"
    );
    harness.key_press(egui::Key::Num5);
    harness.run_steps(1);
    assert!(
        !harness.state().camera.orthographic,
        "5 toggles perspective"
    );
    // The View menu does the same.
    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label("Right").click();
    harness.run_steps(1);
    let camera = harness.state().camera;
    assert!(camera.orthographic && (camera.yaw - FRAC_PI_2).abs() < 1e-6);
}

#[test]
#[allow(
    clippy::too_many_lines,
    reason = "one story through the compare panel, step by step"
)]
fn compare_shows_the_error_curve_heat_and_worst_joints_of_the_changed_subtree() {
    let path = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let original = kinema_bvh::load(&path).unwrap();
    let elbow = common::column(&original, "LeftElbow", "Zrotation");
    let changed = common::with_values(&original, |values, channels| {
        for row in values.chunks_mut(channels) {
            row[elbow] += 30.0;
        }
    });
    let mut harness = harness(Viewer::new(
        vec![
            MotionFile::new(None, "captured.bvh".into(), original),
            MotionFile::new(None, "changed.bvh".into(), changed),
        ],
        1,
    ));
    // Tall enough for the whole side panel: the error curve is clicked where it is drawn.
    harness.set_size(egui::vec2(1100.0, 1500.0));
    harness.run_steps(2);
    harness.get_by_label("Pause").click();
    // accesskit's click: the side panel may have scrolled the checkbox out of the window.
    harness.get_by_label("Compare B with A").click_accesskit();
    harness.run_steps(3);
    let state = harness.state();
    assert!(state.compare.enabled, "the checkbox turns compare on");
    let result = state.compare.result().unwrap().as_ref().unwrap();
    // Only the elbow's subtree moved: the elbow itself stays where it was.
    let rig = state.stage.characters[0].evaluator.rig();
    let elbow_point = rig
        .point_names()
        .iter()
        .position(|n| n == "LeftElbow")
        .unwrap();
    let below_elbow = |mut point: usize| {
        while let Some(parent) = rig.parent(point) {
            if parent == elbow_point {
                return true;
            }
            point = parent;
        }
        false
    };
    for ((a, _, name), &error) in result.matched.iter().zip(&result.per_joint) {
        assert_eq!(error > 1e-3, below_elbow(*a), "{name}: {error}");
    }
    assert!(result.mean > 0.0 && result.per_frame.len() == 125);
    // The numbers, the worst joint, the curve and the heat are shown.
    harness.get_by_label_contains("MPJPE mean");
    let worst = result
        .matched
        .iter()
        .zip(&result.per_joint)
        .max_by(|x, y| x.1.total_cmp(y.1))
        .unwrap()
        .0
        .2
        .clone();
    harness.get_by_label_contains(&format!("{worst}: "));
    let heat = state.stage.characters[1]
        .joint_colors
        .clone()
        .expect("heat on B");
    let b_rig = state.stage.characters[1].evaluator.rig();
    let shoulder = b_rig
        .point_names()
        .iter()
        .position(|n| n == "LeftShoulder")
        .unwrap();
    let wrist = b_rig
        .point_names()
        .iter()
        .position(|n| n == "LeftWrist")
        .unwrap();
    assert_ne!(
        heat[shoulder], heat[wrist],
        "the wrist is hotter than the shoulder"
    );
    assert!(
        state.stage.characters[0].joint_colors.is_none(),
        "A keeps its colours"
    );
    harness.get_by_label_contains("MPJPE mean").scroll_to_me();
    harness.run_steps(3);
    let state = harness.state();
    let plot = state.compare.plot_rect.expect("the error curve is drawn");
    let duration = state.clock.duration();
    let at = egui::pos2(plot.left() + plot.width() * 0.6, plot.center().y);
    click_at(&mut harness, at);
    let time = harness.state().clock.time();
    assert!(
        (time - duration * 0.6).abs() < duration * 0.02,
        "seeked to {time}"
    );
    // Overlay stands B where A stands.
    harness.get_by_label("Overlay").click_accesskit();
    harness.run_steps(2);
    let state = harness.state();
    assert_eq!(
        state.stage.characters[0].placement,
        state.stage.characters[1].placement
    );
    let (a, b) = (state.pose_positions(0), state.pose_positions(1));
    assert!(
        (a[0] - b[0]).length() < 1e-4,
        "the roots coincide: {} {}",
        a[0],
        b[0]
    );
    // The offset moves what is drawn, not only the numbers: B shows A's time − offset.
    harness.state_mut().compare.offset = 0.5;
    harness.run_steps(2);
    let state = harness.state();
    let time = state.clock.time();
    let a = &state.stage.characters[0];
    let (mut pose, mut earlier) = (a.evaluator.new_pose(), Vec::new());
    let sampling = state.clock.sampling;
    a.display_positions(
        time - 0.5,
        state.clock.wrap(),
        sampling,
        &mut pose,
        &mut earlier,
    );
    let b_root = state.pose_positions(1)[0];
    assert!(
        (earlier[0] - b_root).length() < 1e-4,
        "{} vs {b_root}",
        earlier[0]
    );
    harness.state_mut().compare.offset = 0.0;
    harness.run_steps(2);
    harness.get_by_label("Beside").click_accesskit();
    harness.run_steps(2);
    assert_ne!(
        harness.state().stage.characters[0].placement,
        harness.state().stage.characters[1].placement,
        "side by side again"
    );
    // Two views: A alone on the left, B alone on the right, seen alike, one timeline.
    harness.get_by_label("Two views").click_accesskit();
    harness.run_steps(2);
    let state = harness.state();
    assert_eq!(state.panes().len(), 2, "a second view");
    let second = state.panes()[1].rect;
    assert!(state.viewport().right() <= second.left() && state.viewport().width() > 100.0);
    let count = |draw: &kinema::render::DrawData| -> usize {
        draw.joints.iter().map(|part| part.len()).sum()
    };
    let joints = state.stage.characters[0].evaluator.rig().joint_count();
    let (first, _) = state.pane_draw_data(0, PosedFigures::Cpu, 1.0);
    let (second_draw, _) = state.pane_draw_data(1, PosedFigures::Cpu, 1.0);
    assert_eq!(count(&first), joints, "A alone in the first view");
    assert_eq!(count(&second_draw), joints, "B alone in the second");
    let a_root = first.joints[0][0];
    let b_root = second_draw.joints[0][0];
    assert_ne!(a_root.color, b_root.color, "B's, not A's (its heat colour)");
    // B's root lands where A's does in its own view: the same camera, moved by B's place.
    let project = |clip: glam::Mat4, instance: &kinema::render::MeshInstance| {
        let [x, y, z] = [0, 1, 2].map(|row| instance.rows[row][3]);
        let p = clip * glam::Vec4::new(x, y, z, 1.0);
        glam::Vec2::new(p.x / p.w, p.y / p.w)
    };
    let a_at = project(first.view.clip_from_world, &a_root);
    let b_at = project(second_draw.view.clip_from_world, &b_root);
    assert!((a_at - b_at).length() < 1e-3, "{a_at} vs {b_at}");
    // FK on the GPU draws both views as the CPU does: A alone, B alone in its heat colours.
    gpu_views_match_cpu(&mut harness, "compare_two_views");
    // A click on B's root in the second view selects it there.
    let b_root_at = {
        let state = harness.state();
        state
            .project_for(1, state.pose_positions(1)[0])
            .expect("B is in the second view")
    };
    assert!(harness.state().panes()[1].rect.contains(b_root_at));
    click_at(&mut harness, b_root_at);
    assert_eq!(
        harness.state().selected,
        Some((1, 0)),
        "B's root, picked in B's view"
    );
    harness.get_by_label("Beside").click_accesskit();
    harness.run_steps(2);
    assert_eq!(harness.state().panes().len(), 1, "one view again");
}

/// The viewer's views (the 3D view, and compare's second one) drawn with the stage's CPU
/// figures, then with FK on the GPU as the window poses them (`GpuPosing`): the same pictures
/// within the golden tolerance. FK on the GPU is off again after.
fn gpu_views_match_cpu(harness: &mut Harness<'_, Viewer>, name: &str) {
    use kinema::render::offscreen::{Image, OFFSCREEN_FORMAT, Offscreen};
    use kinema::render::{AdapterPreference, DrawData, Gpu, SceneRenderer};
    use kinema::viewer::gpu_posing::GpuPosing;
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
    harness.state_mut().view.fk_on_gpu = true;
    harness.run_steps(2);
    assert!(
        harness.state().posing().on_gpu(),
        "{}",
        harness.state().posing()
    );
    assert_eq!(
        harness.state().figures.joint_instance_count(),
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
        let allowed = (pixels * common::golden::PIXEL_FRACTION_TOLERANCE) as usize;
        let differing = common::golden::differing_pixels(&cpu.pixels, &gpu.pixels);
        cpu.save_png(&out.join(format!("{name}-{view}-cpu.png")))
            .unwrap();
        gpu.save_png(&out.join(format!("{name}-{view}-gpu.png")))
            .unwrap();
        assert!(
            differing <= allowed,
            "{name}, view {view}: the GPU's differs from the CPU's in {differing} pixels (at most {allowed})"
        );
    }
    harness.state_mut().view.fk_on_gpu = false;
    harness.run_steps(2);
}

#[test]
fn compare_says_so_when_the_skeletons_share_no_joint_names() {
    let mut harness = harness(open_together(&[
        "cmu_jumping_jacks_animdraw.bvh",
        "fairmotion_sinusoidal.bvh",
    ]));
    harness.run_steps(2);
    // accesskit's click: the side panel may have scrolled the checkbox out of the window.
    harness.get_by_label("Compare B with A").click_accesskit();
    harness.run_steps(3);
    harness.get_by_label_contains("share no joint names");
    assert!(harness.state().compare.plot_rect.is_none());
}

#[test]
fn snapshot_of_compare_in_two_views_with_error_heat() {
    let path = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let original = kinema_bvh::load(&path).unwrap();
    let elbow = common::column(&original, "LeftElbow", "Zrotation");
    let changed = common::with_values(&original, |values, channels| {
        for (frame, row) in values.chunks_mut(channels).enumerate() {
            row[elbow] += 40.0 * (frame as f32 / 20.0).sin();
        }
    });
    let mut viewer = Viewer::new(
        vec![
            MotionFile::new(None, "captured.bvh".into(), original),
            MotionFile::new(None, "generated.bvh".into(), changed),
        ],
        1,
    );
    viewer.clock.playing = false;
    viewer.clock.seek_frame(30);
    viewer.compare.enabled = true;
    viewer.compare.layout = kinema::viewer::compare_panel::CompareLayout::TwoViews;
    let mut harness = rendered_harness(viewer, egui::vec2(1100.0, 1250.0));
    harness.run_steps(3);
    // Framed on A, as F does; B's view follows.
    harness.state_mut().framing = Some(kinema::viewer::Framing::Figure);
    harness.run_steps(3);
    harness.snapshot("viewer_compare");
}

#[test]
fn match_sizes_shows_files_of_different_units_at_their_height_in_metres() {
    // Centimetres (1.74 m), metres (1.35 m), and CMU's unknown units.
    let mut harness = harness(open_together(&[
        "mixamo_freebvh_bvhpython.bvh",
        "fairmotion_pfnn_hierarchy.bvh",
        "cmu_jumping_jacks_animdraw.bvh",
    ]));
    harness.run_steps(2);
    let heights = |harness: &Harness<'static, Viewer>| -> Vec<f32> {
        harness
            .state()
            .stage
            .characters
            .iter()
            .map(|c| c.figure_size.y)
            .collect()
    };
    let own = heights(&harness);
    assert!(own[0] > 100.0 && own[1] < 2.0, "{own:?}");
    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label("Match sizes").click();
    harness.run_steps(3);
    let matched = heights(&harness);
    assert!(
        (matched[0] - own[0] * 0.01).abs() < 1e-3,
        "cm to m: {matched:?}"
    );
    assert!(
        (matched[1] - own[1]).abs() < 1e-4,
        "metres stay: {matched:?}"
    );
    // The upper median of the known heights (1.35, 1.74 m): the Mixamo figure's.
    assert!(
        (matched[2] - matched[0]).abs() < 1e-3,
        "unknown units: at the others' typical height: {matched:?}"
    );
    // Drawn at that size: the bounds of what is shown shrink with the figures, and they
    // still stand side by side without overlapping.
    let state = harness.state();
    let [a, b] = [&state.stage.characters[0], &state.stage.characters[1]];
    assert!(a.placement.x + a.bounds.max.x <= b.placement.x + b.bounds.min.x + 1e-4);
    let head = state
        .pose_positions(0)
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    assert!(
        head < 2.5,
        "the cm figure is drawn in metres: top at {head}"
    );
    // Off again: each in its own units.
    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label("Match sizes").click();
    harness.run_steps(3);
    let back = heights(&harness);
    for (x, y) in back.iter().zip(&own) {
        assert!((x - y).abs() < y * 1e-4, "{back:?} vs {own:?}");
    }
}

/// Ghost instances and line vertices in the 3D view's draw data.
fn overlay_counts(viewer: &Viewer) -> (usize, usize) {
    let (draw, _) = viewer.pane_draw_data(0, PosedFigures::Cpu, 1.0);
    let ghosts = draw.ghost_bones.iter().chain(&draw.ghost_joints);
    (
        ghosts.map(|part| part.len()).sum(),
        draw.lines.iter().map(|part| part.len()).sum(),
    )
}

#[test]
fn the_overlays_menu_and_keys_o_and_t_toggle_the_onion_skin_and_trails() {
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.clock.playing = false;
    viewer.clock.seek_frame(60);
    let mut harness = harness(viewer);
    harness.run_steps(2);
    assert_eq!(overlay_counts(harness.state()), (0, 0), "off by default");

    let click = |harness: &mut Harness<'static, Viewer>, item: &str| {
        harness.get_by_label("Overlays").click();
        harness.run_steps(2);
        harness.get_by_label(item).click();
        harness.run_steps(2);
    };
    click(&mut harness, "Onion skin");
    let (ghosts, lines) = overlay_counts(harness.state());
    // Three ghosts each side (0.1 s apart), each a copy of the pose's bones and joints.
    let stage = &harness.state().figures;
    let pose = stage.bone_instance_count() + stage.joint_instance_count();
    assert_eq!((ghosts, lines), (6 * pose, 0));
    click(&mut harness, "Trails");
    let (_, lines) = overlay_counts(harness.state());
    // No joint selected: the 7 end effectors, ±1 s at 30 fps (frames 30 to 90 and the
    // current time: 61 segments each).
    assert_eq!(lines, 7 * 2 * 61, "trails of the end effectors");
    click(&mut harness, "Onion skin");
    click(&mut harness, "Trails");
    assert_eq!(overlay_counts(harness.state()), (0, 0), "both off again");

    // A selected joint: its trail alone; with All end effectors, the ends' too.
    harness.get_by_label("LeftHip").click();
    harness.run_steps(1);
    harness.key_press(egui::Key::T);
    harness.run_steps(2);
    assert!(harness.state().view.overlays.trails);
    assert_eq!(
        overlay_counts(harness.state()).1,
        2 * 61,
        "the selected joint's trail"
    );
    click(&mut harness, "All end effectors");
    assert_eq!(overlay_counts(harness.state()).1, 8 * 2 * 61);
    harness.key_press(egui::Key::O);
    harness.run_steps(2);
    assert!(overlay_counts(harness.state()).0 > 0, "O: the onion skin");
    harness.key_press(egui::Key::O);
    harness.key_press(egui::Key::T);
    harness.run_steps(2);
    assert_eq!(
        overlay_counts(harness.state()),
        (0, 0),
        "O and T again: off"
    );
    let view = harness.state().view;
    assert!(!view.overlays.onion && !view.overlays.trails);
}

#[test]
fn nan_and_huge_values_neither_crash_the_curves_nor_the_gpu() {
    let path = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let original = kinema_bvh::load(&path).unwrap();
    let x = common::column(&original, "Hips", "Xposition");
    let z = common::column(&original, "LeftShoulder", "Zrotation");
    let broken = common::with_values(&original, |values, channels| {
        values[10 * channels + x] = f32::NAN;
        values[11 * channels + x] = 3e30;
        values[12 * channels + x] = f32::INFINITY;
        values[20 * channels + z] = -3e38;
    });
    let mut viewer = Viewer::new(vec![MotionFile::new(None, "broken.bvh".into(), broken)], 1);
    viewer.clock.playing = false;
    viewer.selected = Some((0, 0));
    // Rendered: the GPU draws whatever FK made of those frames.
    let mut harness = rendered_harness(viewer, egui::vec2(1100.0, 700.0));
    for frame in [10, 11, 12, 20] {
        harness.state_mut().clock.seek_frame(frame);
        harness.run_steps(2);
    }
    assert_eq!(
        harness.state().curves.plot_rects.len(),
        3,
        "the curves are drawn"
    );
    let render = harness.render().expect("the frame renders");
    assert!(render.width() > 0);
}

#[test]
fn the_library_is_a_browser_of_equal_cells_that_scrolls_to_its_error_cells() {
    let mut harness = library_harness("library-browser", 100);
    let state = harness.state();
    let library = state.library.as_ref().unwrap();
    // A browser: equal cells, the first rows in view, each figure fitted to its cell (one
    // display unit tall at most, whatever its file's units) and standing in it.
    use kinema::library::grid::{self, FIGURE_HEIGHT, ROWS_IN_VIEW};
    let columns = grid::columns_for(102);
    let in_view = |state: &Viewer, cell: &grid::Cell| {
        let at = cell.figure_box(0.0).center();
        state
            .project(at)
            .is_some_and(|p| state.viewport().contains(p))
    };
    for (index, (cell, character)) in library
        .tile_cells
        .iter()
        .zip(&state.stage.characters)
        .enumerate()
    {
        assert_eq!(cell.size, library.tile_cells[0].size, "equal cells");
        assert_eq!(
            in_view(state, cell),
            index < columns * ROWS_IN_VIEW,
            "tile {index}"
        );
        assert!(character.figure_size.y <= FIGURE_HEIGHT * 1.001);
        let stands = character.placement + character.bounds.center();
        assert!((stands.x - cell.stand().x).abs() < 1e-3 && character.placement.is_finite());
    }
    // The wheel scrolls down the rows to the last ones (the error cells come last).
    let last = *library.error_cells.last().map(|(_, cell)| cell).unwrap();
    let middle = state.viewport().center();
    harness.hover_at(middle);
    harness.run_steps(1);
    for _ in 0..40 {
        harness.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: egui::vec2(0.0, -120.0),
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Unknown,
            modifiers: egui::Modifiers::NONE,
        });
        harness.run_steps(2);
    }
    assert!(in_view(harness.state(), &last), "scrolled to the end");
    assert!(harness.state().stage.characters.len() == 100);
}

#[test]
fn a_library_of_100_files_shows_tiles_filters_opens_a_clip_and_comes_back() {
    let mut harness = library_harness("library-100", 100);
    let state = harness.state();
    let library = state.library.as_ref().unwrap();
    assert_eq!(library.entries.len(), 102);
    assert_eq!(
        library.failed(),
        2,
        "the broken file and the PNG are error tiles"
    );
    assert_eq!(library.error_cells.len(), 2);
    assert_eq!(library.shown.len(), 100, "every real file is a tile");
    assert_eq!(state.stage.characters.len(), 100);
    assert!(
        state
            .stage
            .characters
            .iter()
            .all(|c| c.file.values == kinema::motion_file::ChannelValues::LetGo)
    );
    assert!(state.clock.playing, "all playing at once");
    assert_eq!(state.title(), "Library (102 clips) — Kinema");
    harness.get_by_label_contains("Library: 102 clips");
    harness.get_by_label("2 failed");
    // The filter, typed.
    harness
        .get_by_role(egui::accesskit::Role::TextInput)
        .click();
    harness.run_steps(1);
    harness
        .get_by_role(egui::accesskit::Role::TextInput)
        .type_text("walk");
    harness.run_steps(3);
    let walks = harness
        .state()
        .library
        .as_ref()
        .unwrap()
        .entries
        .iter()
        .filter(|e| e.name.to_lowercase().contains("walk"))
        .count();
    assert!(walks > 0 && walks < 100);
    assert_eq!(
        harness.state().stage.characters.len(),
        walks,
        "only the walks"
    );
    // Sorting by joint count puts the most joints first.
    harness.get_by_label("Joint count").click();
    harness.run_steps(2);
    let joints: Vec<usize> = harness
        .state()
        .stage
        .characters
        .iter()
        .map(|c| c.evaluator.rig().joint_count())
        .collect();
    assert!(joints.windows(2).all(|w| w[0] >= w[1]), "{joints:?}");
    // A click on a tile opens that clip alone; "Back to library" comes back.
    let state = harness.state();
    let library = state.library.as_ref().unwrap();
    let (cell, entry) = (library.tile_cells[0], library.shown[0]);
    let height = state.stage.characters[0].figure_size.y;
    let at = state
        .project(glam::Vec3::new(
            cell.center().x,
            height * 0.5,
            cell.center().y,
        ))
        .unwrap();
    let name = library.entries[entry].name.clone();
    click_at(&mut harness, at);
    harness.run_steps(1);
    let state = harness.state();
    assert_eq!(
        state.library.as_ref().unwrap().focus,
        Some(entry),
        "{name} opened"
    );
    assert_eq!(state.stage.characters.len(), 1);
    assert_eq!(state.stage.characters[0].file.name, name);
    // Tiles hold no channel values (the evaluator has what drawing needs); the opened clip
    // is read whole, for its curves and glitches.
    let opened = &state.stage.characters[0].file;
    assert!(
        opened.values == kinema::motion_file::ChannelValues::Held
            && opened.bvh.motion().frame_count() > 0
    );
    // A fix in the clip opened on its own keeps the library to go back to.
    harness.state_mut().fix_findings(0, &[]);
    harness.run_steps(1);
    assert!(harness.state().library.is_some(), "still in the library");
    harness.get_by_label("Back to library").click();
    harness.run_steps(3);
    let state = harness.state();
    assert_eq!(state.library.as_ref().unwrap().focus, None);
    assert_eq!(
        state.stage.characters.len(),
        walks,
        "back to the filtered tiles"
    );
    assert!(
        state
            .stage
            .characters
            .iter()
            .all(|c| c.file.values == kinema::motion_file::ChannelValues::LetGo),
        "the clip read whole goes back as a tile holds it, on the spot and without its values"
    );
}

#[test]
fn a_folder_without_bvh_files_is_a_clear_error() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("library-empty");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), "x").unwrap();
    let error = Viewer::new(Vec::new(), 1)
        .open_library(&[dir], || {})
        .unwrap_err();
    assert!(
        error.to_string().starts_with("no .bvh files under"),
        "{error}"
    );
}

#[test]
fn snapshot_of_a_library_of_40_clips() {
    let dir = library_folder("library-snapshot", 40);
    let mut viewer = Viewer::new(Vec::new(), 1);
    viewer.open_library(&[dir], || {}).unwrap();
    let mut harness = rendered_harness(viewer, egui::vec2(1280.0, 800.0));
    finish_library(&mut harness);
    // One moment for every tile, as the snapshot must be the same each run.
    harness.state_mut().clock.playing = false;
    harness.state_mut().clock.seek(0.5);
    harness.state_mut().framing = Some(kinema::viewer::Framing::Figure);
    harness.run_steps(3);
    harness.snapshot("viewer_library");
}

#[test]
fn fk_on_the_gpu_in_the_view_menu_leaves_the_cpu_one_pose_per_file_and_a_selection_on_the_gpu() {
    let mut crowd = viewer("cmu_jumping_jacks_animdraw.bvh");
    crowd.copies = 25;
    let mut harness = harness(crowd);
    harness.run_steps(2);
    // Paused, so that both FK paths are asked for the same moment.
    harness.get_by_label("Pause").click();
    harness.run_steps(2);
    let cpu_joints = harness.state().figures.joint_instance_count();
    assert_eq!(cpu_joints, 25 * 31, "the CPU builds every copy's joints");
    let shown_on_cpu = harness.state().pose_positions(0).to_vec();
    assert!(!harness.state().posing().on_gpu());

    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label("FK on the GPU").click();
    harness.run_steps(3);
    let state = harness.state();
    assert!(state.view.fk_on_gpu && state.posing().on_gpu());
    // The GPU draws the figures: the CPU builds no instances, only copy 0's points, for the
    // names, picking and following, and they are the points the CPU drew at this time.
    assert_eq!(state.figures.joint_instance_count(), 0);
    assert_eq!(state.figures.bone_instance_count(), 0);
    let shown_for_gpu = state.pose_positions(0);
    assert_eq!(shown_for_gpu.len(), shown_on_cpu.len());
    for (a, b) in shown_for_gpu.iter().zip(&shown_on_cpu) {
        assert!(a.distance(*b) < 1e-4, "{a} vs {b}");
    }

    // A selection is drawn by the GPU too: nothing shown sends the figures back to the CPU.
    harness.key_press(egui::Key::Escape);
    harness.run_steps(2);
    harness.get_by_label("LeftHip").click();
    harness.run_steps(2);
    let state = harness.state();
    assert!(state.selected.is_some());
    assert!(state.view.fk_on_gpu && state.posing().on_gpu());
    assert_eq!(state.figures.joint_instance_count(), 0);
    // A GPU that cannot run it: the reason is kept, shown, and the CPU draws.
    harness
        .state_mut()
        .gpu_fk_failed("cannot run: no compute shaders".into());
    harness.run_steps(2);
    assert_eq!(
        harness.state().posing().fallback(),
        Some("cannot run: no compute shaders")
    );
    assert_eq!(harness.state().figures.joint_instance_count(), 25 * 31);
}

/// The library's grid drawn as the window draws it with FK on the GPU (`GpuPosing`): tiles
/// whose channel values were let go are posed from their evaluators' rotations, and the
/// picture is the CPU's. Their tables go up once: opening a clip and coming back uploads
/// nothing more for the grid.
#[test]
fn the_library_grid_drawn_with_fk_on_the_gpu_is_the_cpus_picture() {
    use kinema::render::offscreen::{Image, OFFSCREEN_FORMAT, Offscreen};
    use kinema::render::{AdapterPreference, Gpu, SceneRenderer};
    use kinema::viewer::gpu_posing::GpuPosing;
    let dir = library_folder("library-gpu", 24);
    let mut viewer = Viewer::new(Vec::new(), 1);
    viewer.open_library(&[dir], || {}).unwrap();
    let mut harness = harness(viewer);
    finish_library(&mut harness);
    harness.state_mut().clock.playing = false;
    harness.state_mut().clock.seek_frame(7);
    harness.run_steps(2);
    let tiles = harness.state().stage.characters.len();
    assert_eq!(tiles, 24);
    assert!(
        harness
            .state()
            .stage
            .characters
            .iter()
            .all(|c| c.file.values == kinema::motion_file::ChannelValues::LetGo)
    );

    let gpu = Gpu::headless(AdapterPreference::Software).expect("lavapipe");
    let renderer = SceneRenderer::new(&gpu.device, OFFSCREEN_FORMAT, 1);
    let size = (480, 270);
    let render = |viewer: &Viewer, posing: Option<&GpuPosing>| -> Image {
        let mut offscreen = Offscreen::new(&gpu, &renderer, size.0, size.1);
        let figures = posing.map_or(PosedFigures::Cpu, |posing| posing.posed(viewer, 0));
        let (draw, _) = viewer.pane_draw_data_sized(0, figures, size);
        offscreen.draw(&gpu, &renderer, &draw).unwrap();
        offscreen.read(&gpu).unwrap()
    };
    let on_cpu = render(harness.state(), None);

    harness.state_mut().view.fk_on_gpu = true;
    harness.run_steps(2);
    assert!(harness.state().posing().on_gpu());
    // The CPU poses nothing for the tiles.
    assert_eq!(harness.state().figures.joint_instance_count(), 0);
    let mut posing = GpuPosing::default();
    let pass = posing.pose(&gpu, harness.state_mut()).expect("posed");
    gpu.queue.submit([pass]);
    let on_gpu = render(harness.state(), Some(&posing));
    let allowed = (size.0 as f64 * size.1 as f64 * 0.002) as usize;
    let differing = common::golden::differing_pixels(&on_cpu.pixels, &on_gpu.pixels);
    // Kept for a look, and for a failure.
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    on_cpu.save_png(&out.join("library-cpu.png")).unwrap();
    on_gpu.save_png(&out.join("library-gpu.png")).unwrap();
    assert!(
        differing <= allowed,
        "the grid on the GPU differs from the CPU's in {differing} pixels (at most {allowed})"
    );
    // Drawn at all: without the figures the picture is another.
    let empty = render(harness.state(), None);
    assert!(common::golden::differing_pixels(&empty.pixels, &on_gpu.pixels) > allowed);

    let (library_bytes, _) = posing.uploaded_bytes();
    assert!(library_bytes > 0);
    // A clip opened on its own has figures of its own (its channel values, read again) …
    let focused = harness.state().library.as_ref().unwrap().shown[3];
    harness.state_mut().library.as_mut().unwrap().focus = Some(focused);
    harness.state_mut().library.as_mut().unwrap().mark_dirty();
    harness.run_steps(2);
    assert!(harness.state().posing().on_gpu());
    assert!(
        harness.state().stage.characters[0].file.values == kinema::motion_file::ChannelValues::Held
    );
    gpu.queue
        .submit([posing.pose(&gpu, harness.state_mut()).expect("posed")]);
    let (kept, clip_bytes) = posing.uploaded_bytes();
    assert_eq!(kept, library_bytes);
    assert!(clip_bytes > 0);
    // … and back in the grid, the tiles are found on the GPU again: only the clip, now held
    // whole in its tile, goes up again.
    harness.key_press(egui::Key::Backspace);
    harness.run_steps(3);
    assert!(harness.state().library.as_ref().unwrap().focus.is_none());
    // Coming back plays: the same moment as before, to compare.
    harness.state_mut().clock.playing = false;
    harness.state_mut().clock.seek_frame(7);
    harness.run_steps(2);
    gpu.queue
        .submit([posing.pose(&gpu, harness.state_mut()).expect("posed")]);
    let (after, clip_after) = posing.uploaded_bytes();
    assert_eq!(clip_after, 0, "the clip's figures are let go");
    assert!(
        after <= library_bytes + clip_bytes,
        "{after} bytes after, {library_bytes} before"
    );
    let again = render(harness.state(), Some(&posing));
    let differing = common::golden::differing_pixels(&on_cpu.pixels, &again.pixels);
    assert!(
        differing <= allowed,
        "back in the grid: {differing} pixels differ"
    );
    // Another translation mode changes every tile's translations: the tables start over
    // instead of holding both.
    harness
        .state_mut()
        .set_translation_mode(kinema::pose::TranslationMode::Replace);
    harness.run_steps(2);
    gpu.queue
        .submit([posing.pose(&gpu, harness.state_mut()).expect("posed")]);
    let (replaced, _) = posing.uploaded_bytes();
    assert!(
        replaced < after + after / 2,
        "{replaced} bytes after the mode change, {after} before"
    );
}
