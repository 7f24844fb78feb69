//! The viewer's real egui UI driven through egui_kittest: clicks, drags and keys as a user
//! would, and snapshot images of the panels at a fixed frame (rendered with wgpu on lavapipe).
//! The curves, compare and the library have files of their own (viewer_curves.rs,
//! viewer_compare.rs, viewer_library.rs).

use crate::common;

use std::time::{Duration, Instant};

use egui_kittest::kittest::Queryable;
use kinema::stage::PosedFigures;

use kinema::viewer::Viewer;

use common::ui::{finish_loading, harness, rendered_harness, viewer};

#[test]
fn a_file_opens_playing_and_pause_and_play_stop_and_start_the_clock() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    assert!(harness.state().clock().playing, "an opened file plays");
    harness.get_by_label("Pause").click();
    harness.run_steps(2);
    let stopped_at = harness.state().clock().time();
    harness.run_steps(5);
    assert!(!harness.state().clock().playing);
    assert_eq!(
        harness.state().clock().time(),
        stopped_at,
        "paused, the clock stands still"
    );
    harness.get_by_label("Play").click();
    harness.run_steps(10);
    let state = harness.state();
    assert!(state.clock().playing, "Play starts the clock");
    assert!(
        state.clock().time() > stopped_at + 0.1,
        "time advanced to {}",
        state.clock().time()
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
    let frame = state.clock().frame();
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
    let joint = harness.state().stage().characters[0]
        .file
        .bvh
        .skeleton()
        .joints()
        .iter()
        .position(|j| j.name() == "LeftHip")
        .unwrap();
    assert_eq!(harness.state().selected(), Some((0, joint)));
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
    assert!(!harness.state().clock().playing, "Space pauses");
    harness.key_press(egui::Key::Home);
    harness.run_steps(1);
    harness.key_press(egui::Key::ArrowRight);
    harness.run_steps(1);
    harness.key_press(egui::Key::ArrowRight);
    harness.run_steps(1);
    assert_eq!(harness.state().clock().frame(), 2);
    harness.key_press(egui::Key::CloseBracket);
    harness.run_steps(1);
    assert_eq!(harness.state().clock().speed(), 1.5);
    harness.key_press(egui::Key::End);
    harness.run_steps(1);
    assert_eq!(harness.state().clock().frame(), 124);
    harness.key_press(egui::Key::Space);
    harness.run_steps(3);
    assert!(harness.state().clock().playing);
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
    let character = &viewer.stage().characters[0];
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
        viewer.stage().characters[0].name(),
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
    assert!(harness.state().error().is_none());
}

#[test]
fn the_viewer_opens_by_content_and_names_what_it_reads_otherwise() {
    let dir = common::out_dir("viewer_ui", "by_content");
    // A BVH named as a text file opens as one.
    let named_oddly = dir.join("walk.txt");
    std::fs::copy(
        common::require_file!("corpus/cmu_12_01_walk_crlf.bvh"),
        &named_oddly,
    )
    .unwrap();
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.open_paths(vec![named_oddly], || {});
    finish_loading(&mut viewer);
    assert_eq!(viewer.stage().characters[0].name(), "walk.txt");
    // A file of no format Kinema reads: the one message, and the motion shown stays.
    let picture = dir.join("picture.png");
    std::fs::write(&picture, b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR").unwrap();
    viewer.open_paths(vec![picture.clone()], || {});
    finish_loading(&mut viewer);
    assert_eq!(viewer.stage().characters[0].name(), "walk.txt");
    let mut harness = harness(viewer);
    harness.run_steps(2);
    harness.get_by_label_contains(&format!(
        "{}: error: not a motion file Kinema reads: it reads BVH (.bvh), glTF (.glb, .gltf), FBX (.fbx)",
        picture.display()
    ));
}

#[test]
fn clicking_a_joint_in_the_3d_view_selects_it() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(3);
    harness.key_press(egui::Key::Space);
    harness.run_steps(1);
    let state = harness.state();
    // The topmost joint: the head, clear of the others on screen.
    let joints = state.stage().characters[0]
        .file
        .bvh
        .skeleton()
        .joints()
        .len();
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
        harness.state().selected(),
        Some((0, head)),
        "the clicked joint is selected"
    );
}

/// The viewer on the jumping jacks, paused at frame 40 with the root selected, drawn; with
/// `figure` false, its bones and joints hidden.
pub fn panels_at_frame_40(figure: bool) -> egui_kittest::Harness<'static, Viewer> {
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.clock_mut().playing = false;
    viewer.clock_mut().seek_frame(40);
    viewer.select(Some((0, 0)));
    viewer.toggles_mut().bones = figure;
    viewer.toggles_mut().joints = figure;
    let mut harness = rendered_harness(viewer, egui::vec2(1100.0, 700.0));
    harness.run_steps(3);
    harness
}

#[test]
fn snapshot_of_the_panels_at_frame_40() {
    let mut harness = panels_at_frame_40(true);
    common::ui::snapshot(&mut harness, "viewer_panels_frame40");
}

#[test]
fn files_opened_together_stand_side_by_side_on_one_timeline() {
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    // As a drop of two files, or Ctrl+O picking two.
    let first = common::require_file!("corpus/cmu_jumping_jacks_animdraw.bvh");
    let second = common::require_file!("corpus/cmu_01_01_fairmotion.bvh");
    viewer.open_paths(vec![first.clone(), second], || {});
    finish_loading(&mut viewer);
    assert_eq!(viewer.stage().characters.len(), 2);
    assert_eq!(
        viewer.title(),
        format!("{} (+1) — Kinema", common::file_name(&first))
    );
    let characters = &viewer.stage().characters;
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
    assert_eq!(viewer.clock().frame_count(), 2752);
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
    viewer.clock_mut().playing = false;
    viewer.clock_mut().seek(2.5);
    // The file changes on disk (the window's watcher then opens the same paths again).
    std::fs::copy(
        common::require_file!("corpus/cmu_12_01_walk_crlf.bvh"),
        &path,
    )
    .unwrap();
    viewer.open_paths(vec![path], || {});
    finish_loading(&mut viewer);
    assert!(
        (viewer.clock().time() - 2.5).abs() < 1e-9,
        "time kept: {}",
        viewer.clock().time()
    );
}

#[test]
fn the_translation_toggle_switches_auto_replace_and_add() {
    use kinema::pose::TranslationMode;
    let mut viewer = viewer("synthetic_add_deltas.bvh");
    viewer.clock_mut().playing = false;
    let mut harness = harness(viewer);
    harness.run_steps(2);
    assert_eq!(harness.state().toggles().translation, TranslationMode::Auto);
    harness.get_by_label("replace 1, add 7");
    let auto = harness.state().pose_positions(0).to_vec();

    harness.get_by_label("Replace").click();
    harness.run_steps(2);
    assert_eq!(
        harness.state().toggles().translation,
        TranslationMode::Replace
    );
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
    assert!(!viewer.toggles().grid && viewer.toggles().names);
    assert_eq!(viewer.toggles().translation, TranslationMode::Add);
    assert_eq!(
        (viewer.clock().speed(), viewer.clock().looping),
        (2.0, false)
    );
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
    // What the window does with `Gpu::take_error` (tests/gpu/render.rs checks that it is recorded).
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
    viewer.clock_mut().playing = false;
    viewer.clock_mut().seek_frame(12);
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
    let take = || {
        kinema::viewer::window::screenshot::take(
            &gpu,
            &renderer,
            viewer,
            PosedFigures::Cpu,
            (200, 150),
        )
        .unwrap()
    };
    let saved = take();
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
    assert_eq!(take(), dir.join("walk_frame00012-2.png"));
}

#[test]
fn the_look_menu_switches_shadows_capsules_the_light_theme_and_the_body() {
    use kinema::stage::{BoneStyle, Theme};
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.clock_mut().playing = false;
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
    let joints = harness.state().figures().joint_instance_count();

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
    assert!(viewer.figures().joint_instance_count() > joints);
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
    assert_eq!(viewer.figures().bone_instance_count(), 0);
}

#[test]
fn export_runs_in_the_background_and_cancel_leaves_nothing() {
    use kinema::viewer::panels::export_settings::{ExportSettings, FormatChoice};
    let dir = kinema_testkit::fresh_dir(
        std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("export_ui"),
    );
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.clock_mut().playing = false;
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
        harness.state().error()
    );
    let decoder = gif::DecodeOptions::new()
        .read_info(std::fs::File::open(&gif).unwrap())
        .unwrap();
    assert_eq!((decoder.width(), decoder.height()), (64, 48));

    // A long one, cancelled at once: nothing is written.
    let cancelled = dir.join("cancelled.gif");
    harness.get_by_label("Export…").click();
    harness.run_steps(1);
    *harness.state_mut().export_settings_mut() = ExportSettings {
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
        harness.state().exporting(),
        "the long export runs: {:?} / {:?}",
        harness.state().error(),
        harness.state().notice()
    );
    harness.run_steps(2);
    harness.get_by_label("Cancel").click();
    let deadline = Instant::now() + Duration::from_secs(120);
    while harness.state().exporting() {
        assert!(
            Instant::now() < deadline,
            "the cancelled export never stopped"
        );
        harness.run_steps(1);
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(!cancelled.exists());
    let notice = harness.state().notice().unwrap_or_default();
    assert!(notice.contains("cancelled"), "{notice}");
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "only the finished GIF, no temporary file"
    );
}

#[test]
fn on_a_software_adapter_the_first_frames_are_quick_then_the_view_has_its_msaa() {
    use kinema::render::{AdapterPreference, Gpu};
    use kinema::viewer::views::scene_view::SceneView;
    let gpu = Gpu::headless(AdapterPreference::Software).expect("lavapipe");
    assert_eq!(
        gpu.adapter.get_info().device_type,
        wgpu::DeviceType::Cpu,
        "the tests run on lavapipe"
    );
    let viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    let mut egui_renderer = egui_wgpu::Renderer::new(
        &gpu.device,
        wgpu::TextureFormat::Rgba8Unorm,
        egui_wgpu::RendererOptions::default(),
    );
    let mut scene = SceneView::quick_to_start(&gpu.device, &gpu.adapter, 4, None);
    let mut paint = |scene: &mut SceneView| {
        let (draw, _) = viewer.pane_draw_data_sized(0, PosedFigures::Cpu, (160, 120));
        assert!(draw.shadow_map.is_some(), "the viewer asks for shadows");
        let commands = scene.paint(
            &gpu.device,
            &gpu.queue,
            &mut egui_renderer,
            (160, 120),
            &draw,
        );
        gpu.queue.submit([commands]);
    };
    assert!(scene.is_quick());
    assert_eq!(
        scene.renderer().sample_count(),
        1,
        "the first frame: 1 sample"
    );
    paint(&mut scene);
    let first_texture = scene.texture_id().expect("registered with egui");
    // The second frame starts the MSAA renderer's build; it draws quickly meanwhile.
    paint(&mut scene);
    scene.finish_starting(&gpu.device);
    assert!(!scene.is_quick());
    assert_eq!(scene.renderer().sample_count(), 4);
    paint(&mut scene);
    assert_eq!(
        scene.texture_id(),
        Some(first_texture),
        "egui shows the same texture id, now of the MSAA renderer's image"
    );
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .unwrap();
    assert_eq!(gpu.take_error(), None, "no GPU error on the way");
    // A GPU that compiles at creation draws the full look from the first frame.
    let direct = SceneView::new(&gpu.device, 4);
    assert!(!direct.is_quick());
}

#[test]
fn a_renderer_without_shadow_sampling_draws_what_one_with_it_draws_without_a_shadow_map() {
    use kinema::render::offscreen::{OFFSCREEN_FORMAT, Offscreen};
    use kinema::render::{AdapterPreference, Gpu, SceneRenderer, ShadowMaps};
    let gpu = Gpu::headless(AdapterPreference::Software).expect("lavapipe");
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.update(Duration::from_millis(16));
    let image = |shadow_maps: ShadowMaps, with_shadow_map: bool| {
        let renderer =
            SceneRenderer::with_cache(&gpu.device, None, OFFSCREEN_FORMAT, 1, shadow_maps);
        let mut offscreen = Offscreen::new(&gpu, &renderer, 160, 120);
        let (mut draw, _) = viewer.pane_draw_data_sized(0, PosedFigures::Cpu, (160, 120));
        assert!(draw.shadow_map.is_some(), "the viewer asks for shadows");
        if !with_shadow_map {
            draw.shadow_map = None;
        }
        offscreen.draw(&gpu, &renderer, &draw).unwrap();
        offscreen.read(&gpu).unwrap().pixels
    };
    let shadowed = image(ShadowMaps::Sampled, true);
    let unshadowed = image(ShadowMaps::Sampled, false);
    let compiled_out = image(ShadowMaps::CompiledOut, true);
    let differing =
        |a: &[u8], b: &[u8]| a.chunks(4).zip(b.chunks(4)).filter(|(p, q)| p != q).count();
    let shadow_pixels = differing(&shadowed, &unshadowed);
    assert!(
        shadow_pixels > 50,
        "the shadow map darkens what it shadows ({shadow_pixels} pixels differ)"
    );
    assert_eq!(
        differing(&compiled_out, &unshadowed),
        0,
        "compiled out, a frame's shadow map is passed over, pixel for pixel"
    );
    assert_eq!(gpu.take_error(), None, "no GPU error on the way");
}
