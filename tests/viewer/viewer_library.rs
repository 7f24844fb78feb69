//! Overlays, hostile values, the library browser and FK on the GPU in the viewer through
//! egui_kittest: the onion skin and trails, NaN values, a library's grid, filter, opened clip
//! and return, and the grid posed on the GPU against the CPU's picture.

use crate::common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use kinema::motion_file::MotionFile;
use kinema::stage::PosedFigures;

use kinema::viewer::Viewer;

use common::ui::{
    click_at, finish_library, harness, library_folder, library_harness, overlay_counts,
    rendered_harness, viewer, wheel,
};

#[test]
fn the_overlays_menu_and_keys_o_and_t_toggle_the_onion_skin_and_trails() {
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.clock_mut().playing = false;
    viewer.clock_mut().seek_frame(60);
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
    let stage = &harness.state().figures();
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
    assert!(harness.state().toggles().overlays.trails);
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
    let view = harness.state().toggles();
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
    viewer.clock_mut().playing = false;
    viewer.select(Some((0, 0)));
    // Rendered: the GPU draws whatever FK made of those frames.
    let mut harness = rendered_harness(viewer, egui::vec2(1100.0, 700.0));
    for frame in [10, 11, 12, 20] {
        harness.state_mut().clock_mut().seek_frame(frame);
        harness.run_steps(2);
    }
    assert_eq!(
        harness.state().curves().plot_rects.len(),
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
    let library = state.library().unwrap();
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
        .zip(&state.stage().characters)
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
        wheel(&mut harness, -120.0);
        harness.run_steps(2);
    }
    assert!(in_view(harness.state(), &last), "scrolled to the end");
    assert!(harness.state().stage().characters.len() == 100);
}

#[test]
fn a_library_of_100_files_shows_tiles_filters_opens_a_clip_and_comes_back() {
    let mut harness = library_harness("library-100", 100);
    let state = harness.state();
    let library = state.library().unwrap();
    assert_eq!(library.entries.len(), 102);
    assert_eq!(
        library.failed(),
        2,
        "the broken file and the PNG are error tiles"
    );
    assert_eq!(library.error_cells.len(), 2);
    assert_eq!(library.shown.len(), 100, "every real file is a tile");
    assert_eq!(state.stage().characters.len(), 100);
    assert!(
        state
            .stage()
            .characters
            .iter()
            .all(|c| c.file.values == kinema::motion_file::ChannelValues::LetGo)
    );
    assert!(state.clock().playing, "all playing at once");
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
        .library()
        .as_ref()
        .unwrap()
        .entries
        .iter()
        .filter(|e| e.name.to_lowercase().contains("walk"))
        .count();
    assert!(walks > 0 && walks < 100);
    assert_eq!(
        harness.state().stage().characters.len(),
        walks,
        "only the walks"
    );
    // Sorting by joint count puts the most joints first.
    harness.get_by_label("Joint count").click();
    harness.run_steps(2);
    let joints: Vec<usize> = harness
        .state()
        .stage()
        .characters
        .iter()
        .map(|c| c.evaluator.rig().joint_count())
        .collect();
    assert!(joints.windows(2).all(|w| w[0] >= w[1]), "{joints:?}");
    // A click on a tile opens that clip alone; "Back to library" comes back.
    let state = harness.state();
    let library = state.library().unwrap();
    let (cell, entry) = (library.tile_cells[0], library.shown[0]);
    let height = state.stage().characters[0].figure_size.y;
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
    assert_eq!(state.library().unwrap().focus, Some(entry), "{name} opened");
    assert_eq!(state.stage().characters.len(), 1);
    assert_eq!(state.stage().characters[0].file.name, name);
    // Tiles hold no channel values (the evaluator has what drawing needs); the opened clip
    // is read whole, for its curves and glitches.
    let opened = &state.stage().characters[0].file;
    assert!(
        opened.values == kinema::motion_file::ChannelValues::Held
            && opened.bvh.motion().frame_count() > 0
    );
    // A fix in the clip opened on its own keeps the library to go back to.
    harness.state_mut().fix_findings(0, &[]);
    harness.run_steps(1);
    assert!(harness.state().library().is_some(), "still in the library");
    harness.get_by_label("Back to library").click();
    harness.run_steps(3);
    let state = harness.state();
    assert_eq!(state.library().unwrap().focus, None);
    assert_eq!(
        state.stage().characters.len(),
        walks,
        "back to the filtered tiles"
    );
    assert!(
        state
            .stage()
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
        error
            .to_string()
            .starts_with("no motion files (.bvh, .fbx) under"),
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
    harness.state_mut().clock_mut().playing = false;
    harness.state_mut().clock_mut().seek(0.5);
    harness.state_mut().frame(kinema::viewer::Framing::Figure);
    harness.run_steps(3);
    common::ui::snapshot(&mut harness, "viewer_library");
}

#[test]
fn fk_on_the_gpu_in_the_view_menu_leaves_the_cpu_one_pose_per_file_and_a_selection_on_the_gpu() {
    let crowd = common::ui::viewer_with_copies("cmu_jumping_jacks_animdraw.bvh", 25);
    let mut harness = harness(crowd);
    harness.run_steps(2);
    // Paused, so that both FK paths are asked for the same moment.
    harness.get_by_label("Pause").click();
    harness.run_steps(2);
    let cpu_joints = harness.state().figures().joint_instance_count();
    assert_eq!(cpu_joints, 25 * 31, "the CPU builds every copy's joints");
    let shown_on_cpu = harness.state().pose_positions(0).to_vec();
    assert!(!harness.state().posing().on_gpu());

    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label("FK on the GPU").click();
    harness.run_steps(3);
    let state = harness.state();
    assert!(state.toggles().fk_on_gpu && state.posing().on_gpu());
    // The GPU draws the figures: the CPU builds no instances, only copy 0's points, for the
    // names, picking and following, and they are the points the CPU drew at this time.
    assert_eq!(state.figures().joint_instance_count(), 0);
    assert_eq!(state.figures().bone_instance_count(), 0);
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
    assert!(state.selected().is_some());
    assert!(state.toggles().fk_on_gpu && state.posing().on_gpu());
    assert_eq!(state.figures().joint_instance_count(), 0);
    // A GPU that cannot run it: the reason is kept, shown, and the CPU draws.
    harness
        .state_mut()
        .gpu_fk_failed("cannot run: no compute shaders".into());
    harness.run_steps(2);
    assert_eq!(
        harness.state().posing().fallback(),
        Some("cannot run: no compute shaders")
    );
    assert_eq!(harness.state().figures().joint_instance_count(), 25 * 31);
}

/// The library's grid drawn as the window draws it with FK on the GPU (`GpuPosing`): tiles
/// whose channel values were let go are posed from their evaluators' rotations, and the
/// picture is the CPU's. Their tables go up once: opening a clip and coming back uploads
/// nothing more for the grid.
#[test]
fn the_library_grid_drawn_with_fk_on_the_gpu_is_the_cpus_picture() {
    use kinema::render::offscreen::{Image, OFFSCREEN_FORMAT, Offscreen};
    use kinema::render::{AdapterPreference, Gpu, SceneRenderer};
    use kinema::viewer::window::gpu_posing::GpuPosing;
    let dir = library_folder("library-gpu", 24);
    let mut viewer = Viewer::new(Vec::new(), 1);
    viewer.open_library(&[dir], || {}).unwrap();
    let mut harness = harness(viewer);
    finish_library(&mut harness);
    harness.state_mut().clock_mut().playing = false;
    harness.state_mut().clock_mut().seek_frame(7);
    harness.run_steps(2);
    let tiles = harness.state().stage().characters.len();
    assert_eq!(tiles, 24);
    assert!(
        harness
            .state()
            .stage()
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

    harness.state_mut().toggles_mut().fk_on_gpu = true;
    harness.run_steps(2);
    assert!(harness.state().posing().on_gpu());
    // The CPU poses nothing for the tiles.
    assert_eq!(harness.state().figures().joint_instance_count(), 0);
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
    let focused = harness.state().library().unwrap().shown[3];
    harness.state_mut().library_mut().unwrap().focus = Some(focused);
    harness.state_mut().library_mut().unwrap().mark_dirty();
    harness.run_steps(2);
    assert!(harness.state().posing().on_gpu());
    assert!(
        harness.state().stage().characters[0].file.values
            == kinema::motion_file::ChannelValues::Held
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
    assert!(harness.state().library().unwrap().focus.is_none());
    // Coming back plays: the same moment as before, to compare.
    harness.state_mut().clock_mut().playing = false;
    harness.state_mut().clock_mut().seek_frame(7);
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

#[test]
fn a_tiles_bounds_from_poses_every_thirtieth_of_a_second_and_around_their_extremes_are_every_frames()
 {
    use kinema::pose::TranslationMode;
    use kinema::stage::{Character, UpChoice};
    let mut sampled_some = 0;
    let mut worst = 0.0f32;
    for path in kinema_testkit::valid_files() {
        let Ok(bvh) = kinema_bvh::load(&path) else {
            continue;
        };
        let file = || MotionFile::new(Some(path.clone()), String::new(), bvh.clone());
        let every = Character::new(file(), 0, UpChoice::Auto, TranslationMode::Auto).unwrap();
        let tile = Character::for_tile(file(), 0, UpChoice::Auto, TranslationMode::Auto).unwrap();
        let frame_time = bvh.motion().frame_time();
        sampled_some += usize::from(frame_time < 1.0 / 45.0);
        // Within every frame's, and the same to 0.1% of the figure's height: the steps around
        // the extremes the samples found hold the true ones in every corpus and wild file
        // (without them a pirouette's hands fell 2.4% short).
        let tolerance = 0.001 * every.figure_size.y.max(f32::EPSILON);
        let (all, few) = (every.bounds, tile.bounds);
        let name = kinema_testkit::file_name(&path);
        assert!(
            few.min.cmpge(all.min).all() && few.max.cmple(all.max).all(),
            "{name}: {few:?} lies within {all:?} (the same poses, fewer of them)"
        );
        let short = (few.min - all.min).max(all.max - few.max).max_element();
        worst = worst.max(short / every.figure_size.y.max(f32::EPSILON));
        assert!(
            short <= tolerance,
            "{name}: short of every frame's bounds by {short} (figure {})",
            every.figure_size.y
        );
    }
    assert!(
        sampled_some > 0,
        "some files are faster than 45 fps, so sampled"
    );
    eprintln!(
        "the most a tile's bounds fell short: {:.2}% of the figure's height",
        worst * 100.0
    );
}
