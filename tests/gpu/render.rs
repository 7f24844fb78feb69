//! Real GPU work on lavapipe (the test command installs `mesa-vulkan-drivers`): golden images
//! (the first three without the shadow map, as they were made; the `look_golden_*` ones of
//! shadows, capsules, the light theme, a transparent background and a strobe; the
//! `overlay_golden_*` ones of the onion skin and trails), motion, CPU/GPU agreement on where
//! the root is drawn, and a crowd of 100. FK on the GPU against the CPU: gpu_fk_images.rs.

use crate::common;

use std::path::{Path, PathBuf};

use common::golden;
use common::headless::{always, headless};
use glam::{Vec2, Vec3};
use kinema::camera::OrbitCamera;
use kinema::headless::Headless;
use kinema::pose::{Sampling, Wrap};
use kinema::render::AdapterPreference;
use kinema::render::offscreen::Image;
use kinema::render::text::Label;
use kinema::stage::{BoneStyle, Look, OnionSkin, Spacing, StageOptions, Strobe, Theme, Trails};

fn at_frame(headless: &Headless, frame: usize) -> f64 {
    frame as f64 * headless.stage.characters[0].evaluator.frame_time()
}

fn clamped() -> StageOptions {
    StageOptions {
        wrap: Wrap::Clamp,
        sampling: Sampling::Nearest,
        ..StageOptions::default()
    }
}

/// Display-space positions of the first character's points at `time`, as drawn.
fn display_positions(headless: &Headless, time: f64) -> Vec<Vec3> {
    let character = &headless.stage.characters[0];
    let mut points = Vec::new();
    character.display_positions(
        time,
        Wrap::Clamp,
        Sampling::Nearest,
        &mut character.evaluator.new_pose(),
        &mut points,
    );
    points
}

/// `target/tmp/golden-failures`, where failing tests leave what they rendered.
fn failure_dir() -> PathBuf {
    golden::failure_dir(env!("CARGO_TARGET_TMPDIR"))
}

/// Compares with tests/golden/NAME.png within `common::golden`'s tolerance
/// (`UPDATE_GOLDEN=1` rewrites it; a failure leaves NAME-actual.png and NAME-diff.png in
/// `failure_dir()`).
fn assert_matches_golden(name: &str, actual: &Image) {
    golden::assert_matches_golden(
        name,
        actual.width,
        actual.height,
        &actual.pixels,
        env!("CARGO_TARGET_TMPDIR"),
    );
}

/// The look the first three goldens were made with: before the shadow map.
fn without_shadow_map() -> Look {
    Look {
        shadows: false,
        ..Look::default()
    }
}

/// Renders `file` at `frame` with `look`, framed on that moment, and compares with golden
/// `name`.
fn check_golden_look(file: &Path, frame: usize, name: &str, look: Look) -> (Headless, Image) {
    let options = StageOptions { look, ..clamped() };
    let mut headless = headless(file, options, 320, 180);
    let time = at_frame(&headless, frame);
    headless.fit_moments(&[time]);
    let image = headless.render(time).unwrap();
    assert_matches_golden(name, &image);
    (headless, image)
}

fn check_golden(file: &Path, frame: usize, name: &str) -> Headless {
    check_golden_look(file, frame, name, without_shadow_map()).0
}

#[test]
fn golden_cmu_walk_y_up() {
    let file = common::require_file!("corpus/cmu_01_01_fairmotion.bvh");
    check_golden(&file, 400, "cmu_01_01_frame400");
}

#[test]
fn golden_motorcycle_z_up() {
    let file = common::require_file!("corpus/cmu_new2_motorcycle.bvh");
    let headless = check_golden(&file, 100, "motorcycle_frame100");
    assert_eq!(headless.stage.characters[0].up, kinema::analysis::UpAxis::Z);
}

#[test]
fn golden_crab_in_metres() {
    let file = common::require_file!("corpus/truebones_crab_dance.bvh");
    check_golden(&file, 50, "crab_frame50");
}

#[test]
fn look_golden_shadows() {
    let (headless, image) = check_golden_look(
        &always("cmu_jumping_jacks_animdraw.bvh"),
        30,
        "look_shadows_jumping_jacks_frame30",
        Look::default(),
    );
    // The same frame without the shadow map is lighter on the floor beside the figure.
    let mut plain = headless;
    plain.options.look = without_shadow_map();
    let without = plain.render(at_frame(&plain, 30)).unwrap();
    let darker = image
        .pixels
        .chunks(4)
        .zip(without.pixels.chunks(4))
        .filter(|(a, b)| u32::from(a[1]) + 12 < u32::from(b[1]))
        .count();
    assert!(darker > 200, "only {darker} pixels are darker with shadows");
}

#[test]
fn look_golden_capsules() {
    check_golden_look(
        &always("cmu_jumping_jacks_animdraw.bvh"),
        30,
        "look_capsules_jumping_jacks_frame30",
        Look {
            bones: BoneStyle::Capsule,
            ..Look::default()
        },
    );
}

#[test]
fn look_golden_light_theme() {
    let (_, image) = check_golden_look(
        &always("cmu_12_01_walk_crlf.bvh"),
        200,
        "look_light_walk_frame200",
        Look {
            theme: Theme::Light,
            ..Look::default()
        },
    );
    assert_eq!(
        image.pixel(2, 2),
        [255, 255, 255, 255],
        "a white background"
    );
}

#[test]
fn look_golden_transparent_background() {
    let file = always("cmu_jumping_jacks_animdraw.bvh");
    let (headless, image) = check_golden_look(
        &file,
        30,
        "look_transparent_jumping_jacks_frame30",
        Look {
            transparent: true,
            ..Look::default()
        },
    );
    // Nothing drawn in the corners: alpha 0. The figure is opaque where the root is drawn.
    for (x, y) in [(0, 0), (319, 0)] {
        assert_eq!(image.pixel(x, y)[3], 0, "corner ({x}, {y})");
    }
    let time = at_frame(&headless, 30);
    let root = display_positions(&headless, time)[0];
    let at = headless.project(root, Vec2::new(320.0, 180.0)).unwrap();
    assert_eq!(
        image.pixel(at.x as u32, at.y as u32)[3],
        255,
        "the root at {at}"
    );
    // What reached the PNG reads back with the same alpha.
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("transparent.png");
    image.save_png(&path).unwrap();
    assert_eq!(common::golden::load_png(&path).unwrap(), image);
}

#[test]
fn look_golden_strobe() {
    let options = StageOptions {
        look: Look {
            theme: Theme::Light,
            ..Look::default()
        },
        ..clamped()
    };
    let mut headless = headless(&always("cmu_12_01_walk_crlf.bvh"), options, 320, 180);
    let evaluator = &headless.stage.characters[0].evaluator;
    let end = (evaluator.frame_count() - 1) as f64 * evaluator.frame_time();
    let strobe = Strobe::spread(0.0, end, 6, Vec3::ZERO);
    // From the side of the walk, which then reads left to right.
    headless.camera.yaw = -90f32.to_radians();
    headless.fit_strobe(&strobe);
    headless.label = Some(Label {
        text: "cmu_12_01_walk_crlf.bvh, 6 poses".into(),
        color: Theme::Light.text_color(),
        names: Vec::new(),
    });
    let image = headless.render_strobe(&strobe).unwrap();
    assert_eq!(headless.figures.ghost_joints().len(), 5 * 31);
    assert_matches_golden("look_strobe_walk_6", &image);
}

/// Three ghosts each side, four frames apart, of the jumping jacks at frame 30.
fn onion_skin() -> OnionSkin {
    OnionSkin {
        before: 3,
        after: 3,
        spacing: Spacing::Frames(4),
    }
}

/// Renders `file` at `frame` with `options`, framed on all it shows (ghosts and trails too).
fn render_framed(headless: &mut Headless, frame: usize) -> Image {
    let time = at_frame(headless, frame);
    let shown = headless.stage.times_shown(time, &headless.options);
    headless.fit_moments(&shown);
    headless.render(time).unwrap()
}

#[test]
fn overlay_golden_onion_skin() {
    let options = StageOptions {
        onion: Some(onion_skin()),
        ..clamped()
    };
    let mut headless = headless(&always("cmu_jumping_jacks_animdraw.bvh"), options, 320, 180);
    let image = render_framed(&mut headless, 30);
    assert_eq!(headless.figures.ghost_joints().len(), 6 * 31);
    assert_matches_golden("overlay_onion_jumping_jacks_frame30", &image);
}

#[test]
fn overlay_golden_trails() {
    let options = StageOptions {
        trails: Some(Trails {
            seconds: 1.0,
            points: Vec::new(),
            end_effectors: true,
        }),
        ..clamped()
    };
    let mut headless = headless(&always("cmu_12_01_walk_crlf.bvh"), options, 320, 180);
    // From the side of the walk: the feet's arcs and the hands' swing.
    headless.camera.yaw = -90f32.to_radians();
    let image = render_framed(&mut headless, 260);
    // Every end effector's trail goes through the point where it is drawn.
    let (stage, figures) = (&headless.stage, &headless.figures);
    let shown = figures.shown_positions(0);
    let rig = stage.characters[0].evaluator.rig();
    let ends = kinema::stage::end_effectors(rig);
    assert_eq!(ends.len(), 7);
    for &end in &ends {
        let through = figures
            .lines()
            .iter()
            .filter(|v| Vec3::from(v.position) == shown[end])
            .count();
        // Twice at least: the past's last segment ends there and the future's first starts
        // there (more where the frame drawn, or a planted foot, repeats the point).
        assert!(
            through >= 2,
            "{}: the trail misses the point drawn",
            rig.point_names()[end]
        );
    }
    // About 240 frames a trail, at 120 fps.
    assert!(
        figures.lines().len() > 7 * 2 * 230,
        "{}",
        figures.lines().len()
    );
    assert_matches_golden("overlay_trails_walk_frame260", &image);
}

#[test]
fn overlays_change_the_image_and_leave_it_as_it_was_when_off() {
    let mut headless = headless(
        &always("cmu_jumping_jacks_animdraw.bvh"),
        clamped(),
        240,
        160,
    );
    let time = at_frame(&headless, 30);
    headless.fit_moments(&[time]);
    let plain = headless.render(time).unwrap();
    headless.options.onion = Some(onion_skin());
    let onion = headless.render(time).unwrap();
    headless.options.onion = None;
    headless.options.trails = Some(Trails {
        seconds: 0.5,
        points: vec![(0, 0)],
        end_effectors: true,
    });
    let trails = headless.render(time).unwrap();
    headless.options.trails = None;
    let off = headless.render(time).unwrap();
    let (ghosted, trailed) = (
        differing_pixels(&plain, &onion),
        differing_pixels(&plain, &trails),
    );
    assert!(
        ghosted > 1000,
        "the onion skin changed only {ghosted} pixels"
    );
    assert!(trailed > 300, "the trails changed only {trailed} pixels");
    assert_eq!(
        differing_pixels(&plain, &off),
        0,
        "off again: the plain image"
    );
    // Ghosts are cool before and warm after: both tints are in the image, not in the plain.
    let tinted = |image: &Image, warm: bool| {
        image
            .pixels
            .chunks(4)
            .filter(|p| {
                let (r, g, b) = (i32::from(p[0]), i32::from(p[1]), i32::from(p[2]));
                if warm {
                    r > b + 40 && r > g + 15
                } else {
                    g > r + 40 && g > b
                }
            })
            .count()
    };
    for warm in [false, true] {
        assert!(
            tinted(&onion, warm) > 150 && tinted(&plain, warm) < 20,
            "warm {warm}: {} tinted pixels with the onion skin, {} without",
            tinted(&onion, warm),
            tinted(&plain, warm)
        );
    }
}

fn differing_pixels(a: &Image, b: &Image) -> usize {
    golden::differing_pixels(&a.pixels, &b.pixels)
}

#[test]
fn the_skeleton_moves_between_frames_and_not_within_one() {
    let mut headless = headless(
        &always("cmu_jumping_jacks_animdraw.bvh"),
        clamped(),
        240,
        240,
    );
    let (first, later) = (at_frame(&headless, 0), at_frame(&headless, 30));
    let a = headless.render(first).unwrap();
    let again = headless.render(first).unwrap();
    let b = headless.render(later).unwrap();
    assert_eq!(
        differing_pixels(&a, &again),
        0,
        "the same frame renders the same image"
    );
    let moved = differing_pixels(&a, &b);
    assert!(
        moved > 300,
        "only {moved} pixels changed between frames 0 and 30 of jumping jacks"
    );
}

/// Pixels of the highlight colour (orange): red high, blue low.
fn highlight_centroid(image: &Image) -> Option<Vec2> {
    let mut sum = Vec2::ZERO;
    let mut count = 0.0;
    for y in 0..image.height {
        for x in 0..image.width {
            let [r, g, b, _] = image.pixel(x, y);
            if r > 120 && f32::from(r) > 1.3 * f32::from(g) && f32::from(r) > 2.5 * f32::from(b) {
                sum += Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                count += 1.0;
            }
        }
    }
    (count > 0.0).then(|| sum / count)
}

#[test]
fn the_root_sphere_is_drawn_where_the_camera_projects_the_root() {
    let options = StageOptions {
        show_bones: false,
        selected: Some((0, 0)),
        ..clamped()
    };
    let mut headless = headless(&always("cmu_jumping_jacks_animdraw.bvh"), options, 400, 300);
    headless.show_grid = false;
    // Front on, slightly above: nothing stands between the camera and the hips.
    headless.camera = OrbitCamera {
        yaw: 0.0,
        pitch: 0.15,
        ..headless.camera
    };
    for frame in [0, 40, 90] {
        let time = at_frame(&headless, frame);
        let image = headless.render(time).unwrap();
        let root = display_positions(&headless, time)[0];
        let expected = headless.project(root, Vec2::new(400.0, 300.0)).unwrap();
        let Some(drawn) = highlight_centroid(&image) else {
            let path = failure_dir().join(format!("root_frame{frame}-actual.png"));
            image.save_png(&path).unwrap();
            panic!(
                "frame {frame}: no highlighted root sphere in the image; wrote {}",
                path.display()
            );
        };
        let error = drawn.distance(expected);
        assert!(
            error <= 2.0,
            "frame {frame}: root drawn at {drawn}, projected at {expected} ({error:.2} px apart)"
        );
    }
}

/// 8-connected components of `mask`, counting only those of at least `min_area` pixels.
fn count_blobs(mask: &[bool], width: usize, height: usize, min_area: usize) -> usize {
    let mut seen = vec![false; mask.len()];
    let mut blobs = 0;
    for start in 0..mask.len() {
        if !mask[start] || seen[start] {
            continue;
        }
        let mut stack = vec![start];
        seen[start] = true;
        let mut area = 0;
        while let Some(index) = stack.pop() {
            area += 1;
            let (x, y) = ((index % width) as i64, (index / width) as i64);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx >= 0 && ny >= 0 && (nx as usize) < width && (ny as usize) < height {
                        let next = ny as usize * width + nx as usize;
                        if mask[next] && !seen[next] {
                            seen[next] = true;
                            stack.push(next);
                        }
                    }
                }
            }
        }
        if area >= min_area {
            blobs += 1;
        }
    }
    blobs
}

/// Grows the mask by `radius` pixels so that one figure's bones join into one blob.
fn dilate(mask: &[bool], width: usize, height: usize, radius: i64) -> Vec<bool> {
    let mut grown = vec![false; mask.len()];
    for y in 0..height as i64 {
        for x in 0..width as i64 {
            if !mask[y as usize * width + x as usize] {
                continue;
            }
            for dy in -radius..=radius {
                for dx in -radius..=radius {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx >= 0 && ny >= 0 && nx < width as i64 && ny < height as i64 {
                        grown[ny as usize * width + nx as usize] = true;
                    }
                }
            }
        }
    }
    grown
}

#[test]
fn copies_100_draws_100_characters() {
    let options = StageOptions {
        copies: 100,
        ..clamped()
    };
    let mut headless = headless(&always("cmu_jumping_jacks_animdraw.bvh"), options, 800, 800);
    headless.show_grid = false;
    // Straight down on the crowd.
    let bounds = headless.stage.bounds(100);
    headless.camera.pitch = 1.55;
    headless.camera.yaw = 0.0;
    headless.camera.fit(&bounds, 1.0);
    let image = headless.render(0.5).unwrap();
    let (width, height) = (image.width as usize, image.height as usize);
    // Skeleton pixels: the blue-grey tint, lit; background and shadows are dark and grey.
    let mask: Vec<bool> = image
        .pixels
        .chunks(4)
        .map(|p| p[2] > 70 && i32::from(p[2]) - i32::from(p[0]) > 12)
        .collect();
    let blobs = count_blobs(&dilate(&mask, width, height, 2), width, height, 20);
    if blobs != 100 {
        let path = failure_dir().join("copies_100-actual.png");
        image.save_png(&path).unwrap();
        panic!(
            "counted {blobs} characters, expected 100; wrote {}",
            path.display()
        );
    }
    assert_eq!(headless.figures.joint_instance_count(), 100 * 31);
}

#[test]
fn every_file_renders_in_view() {
    for path in common::valid_files() {
        let name = common::file_name(&path);
        let mut headless = headless(&path, clamped(), 160, 120);
        let time = at_frame(
            &headless,
            headless.stage.characters[0].evaluator.frame_count() / 2,
        );
        headless.fit_moments(&[time]);
        let image = headless.render(time).unwrap();
        // Every joint projects inside the image.
        for point in display_positions(&headless, time) {
            let pixel = headless.project(point, Vec2::new(160.0, 120.0)).unwrap();
            assert!(
                (0.0..=160.0).contains(&pixel.x) && (0.0..=120.0).contains(&pixel.y),
                "{name}: a joint projects outside the image at {pixel}"
            );
        }
        // Something was drawn besides the background.
        let background = image.pixel(0, 0);
        let drawn = image
            .pixels
            .chunks(4)
            .filter(|p| p[..3] != background[..3])
            .count();
        assert!(
            drawn > 200,
            "{name}: only {drawn} pixels differ from the background"
        );
    }
}

#[test]
fn images_are_written_as_png_of_the_requested_size() {
    let mut headless = headless(&always("bvh_anim_test_simple.bvh"), clamped(), 64, 48);
    let image = headless.render(0.0).unwrap();
    let path: &Path = &PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("simple.png");
    image.save_png(path).unwrap();
    assert_eq!(common::golden::load_png(path).unwrap(), image);
}

#[test]
fn a_lost_device_is_recreated_on_the_next_frame() {
    let mut headless = headless(&always("bvh_anim_test_simple.bvh"), clamped(), 64, 48);
    let before = headless.render(0.0).unwrap();
    headless.gpu.device.destroy();
    // Destroying the device fires the device-lost callback; polling delivers it.
    let _ = headless.gpu.device.poll(wgpu::PollType::Poll);
    assert!(headless.gpu.is_lost(), "destroy() reports the device lost");
    let after = headless.render(0.0).expect("a new device draws the frame");
    assert!(!headless.gpu.is_lost());
    assert_eq!(before, after);
}

/// The renderer's room for the next features: translucent ghosts blend over the background
/// and lines draw, from draw data alone (no stage), in the same passes as everything else.
#[test]
fn ghosts_blend_and_lines_draw_from_draw_data() {
    use kinema::render::offscreen::{OFFSCREEN_FORMAT, Offscreen};
    use kinema::render::{DrawData, Gpu, LineVertex, MeshInstance, SceneRenderer, View};
    let gpu = Gpu::headless(AdapterPreference::Software).expect("lavapipe");
    let renderer = SceneRenderer::new(&gpu.device, OFFSCREEN_FORMAT, 1);
    let mut offscreen = Offscreen::new(&gpu, &renderer, 64, 64);
    let camera = OrbitCamera {
        target: Vec3::ZERO,
        distance: 5.0,
        ..OrbitCamera::default()
    };
    let view = View {
        clip_from_world: camera.clip_from_world(1.0, 3.0),
        eye: camera.eye(),
        light_direction: Vec3::Y,
        viewport: None,
    };
    // A white sphere at half opacity on the left, a white line on the right.
    let ghost = MeshInstance::from_columns(
        Vec3::X * 0.6,
        Vec3::Y * 0.6,
        Vec3::Z * 0.6,
        Vec3::new(-0.9, 0.0, 0.0),
        [255, 255, 255, 128],
    );
    let line = [
        LineVertex {
            position: [1.0, -1.0, 0.0],
            color: [255, 255, 255, 255],
        },
        LineVertex {
            position: [1.0, 1.0, 0.0],
            color: [255, 255, 255, 255],
        },
    ];
    let ghosts = [ghost];
    let draw = DrawData {
        view,
        ghost_joints: vec![&ghosts[..]],
        lines: vec![&line[..]],
        ..DrawData::default()
    };
    offscreen.draw(&gpu, &renderer, &draw).unwrap();
    let image = offscreen.read(&gpu).unwrap();
    let project = |p: Vec3| {
        camera
            .project(p, Vec2::new(64.0, 64.0), 3.0)
            .map(|q| (q.x as u32, q.y as u32))
            .unwrap()
    };
    let background = image.pixel(2, 2);
    let (gx, gy) = project(Vec3::new(-0.9, 0.0, 0.0));
    let ghost_pixel = image.pixel(gx, gy);
    assert!(
        ghost_pixel[0] > background[0] + 40 && ghost_pixel[0] < 250,
        "the ghost blends between background {background:?} and white: {ghost_pixel:?}"
    );
    let (lx, ly) = project(Vec3::new(1.0, 0.0, 0.0));
    let near_line = (lx.saturating_sub(1)..=lx + 1).any(|x| image.pixel(x, ly)[0] > 200);
    assert!(near_line, "a line pixel near ({lx}, {ly})");
}

#[test]
fn an_uncaptured_gpu_error_is_recorded_not_a_panic() {
    let gpu = kinema::render::Gpu::headless(AdapterPreference::Software).expect("lavapipe");
    // A mapped-at-creation buffer must be a multiple of 4 bytes: a validation error.
    let _buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("invalid on purpose"),
        size: 3,
        usage: wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: true,
    });
    let _ = gpu.device.poll(wgpu::PollType::Poll);
    let error = gpu.take_error().expect("the error is kept for the caller");
    assert!(error.contains("invalid on purpose"), "{error}");
    assert!(gpu.take_error().is_none(), "taken once");
}

#[test]
fn golden_tolerances_are_the_stated_ones() {
    use common::golden::{differing_pixels, pixels_differ};
    let base = [100u8, 100, 100, 255];
    assert!(!pixels_differ(&base, &[124, 76, 100, 255]));
    assert!(pixels_differ(&base, &[125, 100, 100, 255]));
    // Alpha does not count.
    assert!(!pixels_differ(&base, &[100, 100, 100, 0]));
    assert_eq!(
        differing_pixels(&[base, base].concat(), &[base, [0; 4]].concat()),
        1
    );
}

#[test]
fn the_pipeline_cache_is_kept_on_disk_and_read_back() {
    use kinema::render::pipeline_cache::DiskPipelineCache;
    use kinema::render::{Gpu, SceneRenderer};
    let dir = kinema_testkit::temp_scratch("pipeline-cache");
    let gpu = Gpu::headless(AdapterPreference::Software).expect("lavapipe");
    let kept = DiskPipelineCache::open(&gpu, &dir).expect("Vulkan (lavapipe) has pipeline caches");
    let renderer = |kept: &DiskPipelineCache| {
        SceneRenderer::with_cache(
            &gpu.device,
            Some(&kept.cache),
            kinema::render::offscreen::OFFSCREEN_FORMAT,
            4,
            kinema::render::ShadowMaps::Sampled,
        )
    };
    let _first = renderer(&kept);
    kept.save().unwrap();
    let file = std::fs::read(kept.path()).unwrap();
    assert!(file.starts_with(b"KINPC001"), "written with its header");
    assert!(
        kept.path()
            .file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with("wgpu_pipeline_cache_vulkan"),
        "named after the adapter: {}",
        kept.path().display()
    );
    // The next launch reads it back and makes its pipelines through it.
    let again = DiskPipelineCache::open(&gpu, &dir).unwrap();
    let _second = renderer(&again);
    again.save().unwrap();
    // A damaged file is passed over (an empty cache), and replaced by a whole one.
    std::fs::write(kept.path(), &file[..file.len() / 2]).unwrap();
    let fresh = DiskPipelineCache::open(&gpu, &dir).unwrap();
    let _third = renderer(&fresh);
    fresh.save().unwrap();
    assert!(std::fs::read(fresh.path()).unwrap().len() >= 24);
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .unwrap();
    assert_eq!(gpu.take_error(), None);
    eprintln!("pipeline cache file: {} bytes", file.len());
}
