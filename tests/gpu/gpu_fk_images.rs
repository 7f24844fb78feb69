//! FK on the GPU draws what FK on the CPU draws, image against image on lavapipe within the
//! golden tolerance: the plain figure between frames, crowds, other files, tiles from many
//! pages of motion; and everything the CPU draws around or on a figure (a selected joint,
//! capsules, compare's heat colours, an onion skin, trails, a strobe), so that nothing shown
//! is a reason to pose on the CPU (`kinema::posing`). Each comparison also checks that the
//! GPU really posed (no quiet fall back to the CPU) and that another moment's image differs,
//! so that a wrong pose could not pass.

use crate::common;

use std::path::Path;

use common::golden;
use common::headless::{always, headless};
use kinema::camera::OrbitCamera;
use kinema::headless::Headless;
use kinema::pose::{Sampling, Wrap};
use kinema::render::AdapterPreference;
use kinema::render::offscreen::Image;
use kinema::stage::{
    BoneStyle, Look, OnionSkin, Spacing, Stage, StageOptions, Strobe, Theme, Trails,
};

fn failure_dir() -> std::path::PathBuf {
    golden::failure_dir(env!("CARGO_TARGET_TMPDIR"))
}

fn differing_pixels(a: &Image, b: &Image) -> usize {
    golden::differing_pixels(&a.pixels, &b.pixels)
}

fn clamped() -> StageOptions {
    StageOptions {
        wrap: Wrap::Clamp,
        sampling: Sampling::Nearest,
        ..StageOptions::default()
    }
}

/// The look the first goldens were made with: before the shadow map.
fn without_shadow_map() -> Look {
    Look {
        shadows: false,
        ..Look::default()
    }
}

/// Renders `file` at `time` with FK and instances on the CPU, then on the GPU
/// (`Headless::fk_on_gpu`, as `kinema render --fk gpu`), and checks the two images agree
/// within the golden tolerance; and, so that the comparison can fail, that the GPU's image at
/// `other_time` does not agree with the CPU's.
fn check_gpu_fk_matches_cpu(file: &Path, name: &str, options: StageOptions, time: f64, other: f64) {
    let copies = options.copies;
    let mut headless = headless(file, options, 320, 180);
    headless.fit_moments(&[time]);
    if copies > 1 {
        let bounds = headless.stage.bounds(copies);
        headless.camera.fit(&bounds, 320.0 / 180.0);
    }
    let cpu = headless.render(time).unwrap();
    headless.fk_on_gpu = true;
    let gpu = headless.render(time).unwrap();
    assert!(
        headless.posing().on_gpu(),
        "{name}: the GPU posed ({})",
        headless.posing()
    );
    assert_eq!(
        headless.figures.joint_instance_count(),
        0,
        "{name}: no CPU figures"
    );
    let elsewhere = headless.render(other).unwrap();
    compare(name, &cpu, &gpu, &elsewhere, other);
}

/// `gpu` agrees with `cpu` within the golden tolerance (else both are left in
/// `failure_dir()`), and `elsewhere` (another moment, on the GPU) does not.
fn compare(name: &str, cpu: &Image, gpu: &Image, elsewhere: &Image, other: f64) {
    let pixels = (cpu.width * cpu.height) as f64;
    let allowed = (pixels * golden::PIXEL_FRACTION_TOLERANCE) as usize;
    let differing = differing_pixels(cpu, gpu);
    let moved = differing_pixels(cpu, elsewhere);
    let any = any_difference(cpu, gpu);
    eprintln!(
        "{name}: GPU FK differs from CPU FK in {differing} pixels beyond the tolerance (allowed \
         {allowed}), {any} at all; at {other} s in {moved}"
    );
    if differing > allowed {
        let dir = failure_dir();
        cpu.save_png(&dir.join(format!("{name}-cpu.png"))).unwrap();
        gpu.save_png(&dir.join(format!("{name}-gpu.png"))).unwrap();
        panic!(
            "{name}: the GPU-FK image differs from the CPU-FK image in {differing} pixels (at most {allowed}); both in {}",
            dir.display()
        );
    }
    assert!(
        moved > allowed,
        "{name}: the image at {other} s differs in only {moved} pixels: the check would not notice a wrong pose"
    );
}

/// Pixels that differ at all between `a` and `b`.
fn any_difference(a: &Image, b: &Image) -> usize {
    (a.pixels.chunks(4).zip(b.pixels.chunks(4)))
        .filter(|(a, b)| a != b)
        .count()
}

/// A feature drawn on or around the figure (set by `on`, taken off by `off`): GPU FK's image
/// with it agrees with CPU FK's (`compare`), and the feature shows. Without it the image
/// differs from the CPU's in at least ten times as many pixels as the two paths' images
/// differ in at all: a GPU path that left the feature out would differ from the CPU's by the
/// whole feature, and fail. (A selected sphere is too small for the golden tolerance alone.)
fn check_feature(
    name: &str,
    options: StageOptions,
    (time, other): (f64, f64),
    on: impl Fn(&mut Headless),
    off: impl Fn(&mut Headless),
) {
    let jacks = always("cmu_jumping_jacks_animdraw.bvh");
    let mut headless = headless(&jacks, options, 320, 180);
    on(&mut headless);
    headless.fit_moments(&[time]);
    let cpu = headless.render(time).unwrap();
    headless.fk_on_gpu = true;
    let gpu = headless.render(time).unwrap();
    assert!(headless.posing().on_gpu(), "{name}: {}", headless.posing());
    assert_eq!(
        headless.figures.joint_instance_count(),
        0,
        "{name}: no CPU figures"
    );
    let elsewhere = headless.render(other).unwrap();
    compare(name, &cpu, &gpu, &elsewhere, other);
    off(&mut headless);
    let without = headless.render(time).unwrap();
    let (footprint, apart) = (any_difference(&cpu, &without), any_difference(&cpu, &gpu));
    eprintln!("{name}: the feature covers {footprint} pixels; the paths differ in {apart}");
    if footprint < 10 * apart.max(1) {
        let dir = failure_dir();
        gpu.save_png(&dir.join(format!("{name}-gpu.png"))).unwrap();
        without
            .save_png(&dir.join(format!("{name}-without.png")))
            .unwrap();
        panic!("{name}: the feature shows in {footprint} pixels, the paths differ in {apart}");
    }
}

/// Everything drawn on or around a figure, on both paths: the selected joint (its sphere and
/// bone), capsules, compare's per-joint heat, an onion skin, trails, and the figure drawn as
/// a body among ghosts.
#[test]
fn gpu_fk_draws_the_selection_capsules_heat_and_overlays_as_cpu_fk_does() {
    let between = StageOptions {
        wrap: Wrap::Clamp,
        sampling: Sampling::Interpolate,
        ..StageOptions::default()
    };
    let set = |change: fn(&mut StageOptions)| move |h: &mut Headless| change(&mut h.options);
    // The right knee, on the first of three copies: a large orange sphere and an orange
    // thigh.
    let crowd = StageOptions {
        copies: 3,
        ..between.clone()
    };
    check_feature(
        "gpu_fk_selection",
        crowd,
        (1.37, 0.5),
        set(|o| o.selected = Some((0, 8))),
        set(|o| o.selected = None),
    );
    check_feature(
        "gpu_fk_capsules",
        between.clone(),
        (1.37, 0.5),
        set(|o| o.look.bones = BoneStyle::Capsule),
        set(|o| o.look.bones = BoneStyle::Octahedron),
    );
    let light = StageOptions {
        look: Look {
            theme: Theme::Light,
            shadows: false,
            ..Look::default()
        },
        ..between.clone()
    };
    check_feature(
        "gpu_fk_capsules_selected_light",
        light,
        (2.1, 0.4),
        set(|o| (o.look.bones, o.selected) = (BoneStyle::Capsule, Some((0, 19)))),
        set(|o| (o.look.bones, o.selected) = (BoneStyle::Octahedron, None)),
    );
    // Compare's heat: every joint its own colour, from cold to hot.
    check_feature(
        "gpu_fk_heat",
        between.clone(),
        (1.0, 2.5),
        |h| {
            let joints = h.stage.characters[0].evaluator.rig().joint_count();
            let heat = (0..joints)
                .map(|joint| kinema::stage::heat_color(joint as f32 / joints as f32))
                .collect();
            h.stage.characters[0].joint_colors = Some(heat);
        },
        |h| h.stage.characters[0].joint_colors = None,
    );
    check_feature(
        "gpu_fk_onion_skin",
        between.clone(),
        (1.5, 3.0),
        set(|o| {
            o.onion = Some(OnionSkin {
                before: 2,
                after: 2,
                spacing: Spacing::Seconds(0.25),
            })
        }),
        set(|o| o.onion = None),
    );
    check_feature(
        "gpu_fk_trails",
        between.clone(),
        (1.5, 3.0),
        set(|o| {
            o.trails = Some(Trails {
                seconds: 0.8,
                points: Vec::new(),
                end_effectors: true,
            })
        }),
        set(|o| o.trails = None),
    );
    let body = StageOptions {
        look: Look {
            bones: BoneStyle::Body,
            ..Look::default()
        },
        ..between.clone()
    };
    check_feature(
        "gpu_fk_body_onion",
        body,
        (1.5, 3.0),
        set(|o| o.onion = Some(OnionSkin::default())),
        set(|o| o.onion = None),
    );
}

/// A strobe: the last moment posed on the GPU (shifted as the CPU shifts it), the earlier
/// ones the CPU's ghosts.
#[test]
fn gpu_fk_draws_a_strobe_as_cpu_fk_does() {
    let jacks = always("cmu_jumping_jacks_animdraw.bvh");
    let mut headless = headless(&jacks, clamped(), 480, 200);
    let strobe =
        |start: f64| Strobe::spread(start, start + 2.0, 5, glam::Vec3::new(14.0, 0.0, 0.0));
    headless.fit_strobe(&strobe(0.5));
    let cpu = headless.render_strobe(&strobe(0.5)).unwrap();
    headless.fk_on_gpu = true;
    let gpu = headless.render_strobe(&strobe(0.5)).unwrap();
    assert!(headless.posing().on_gpu(), "{}", headless.posing());
    assert_eq!(headless.figures.joint_instance_count(), 0, "no CPU figures");
    let elsewhere = headless.render_strobe(&strobe(1.5)).unwrap();
    compare("gpu_fk_strobe", &cpu, &gpu, &elsewhere, 1.5);
}

#[test]
fn gpu_fk_draws_what_cpu_fk_draws() {
    let between = StageOptions {
        wrap: Wrap::Clamp,
        sampling: Sampling::Interpolate,
        ..StageOptions::default()
    };
    let jacks = always("cmu_jumping_jacks_animdraw.bvh");
    // Between frames (slerp), with the shadow map.
    check_gpu_fk_matches_cpu(&jacks, "gpu_fk_jumping_jacks", between.clone(), 1.37, 0.5);
    let flat = StageOptions {
        look: without_shadow_map(),
        ..clamped()
    };
    check_gpu_fk_matches_cpu(&jacks, "gpu_fk_jumping_jacks_flat", flat, 2.0, 0.4);
    let light = StageOptions {
        look: Look {
            theme: Theme::Light,
            ..Look::default()
        },
        ..between.clone()
    };
    check_gpu_fk_matches_cpu(&jacks, "gpu_fk_jumping_jacks_light", light, 0.8, 2.4);
    let crowd = StageOptions {
        copies: 100,
        ..between.clone()
    };
    check_gpu_fk_matches_cpu(&jacks, "gpu_fk_crowd_100", crowd, 0.5, 1.5);
    // Looping: copies whose lead takes them past the end start again (the GPU's clock wraps).
    let looping = StageOptions {
        copies: 25,
        wrap: Wrap::Loop,
        ..between.clone()
    };
    check_gpu_fk_matches_cpu(&jacks, "gpu_fk_crowd_looping", looping, 3.9, 1.1);
    // Z up (the turn upright on the GPU), and a file in metres, where the full set has them.
    for (name, file, time, other) in [
        (
            "gpu_fk_motorcycle",
            "corpus/cmu_new2_motorcycle.bvh",
            0.9,
            0.2,
        ),
        ("gpu_fk_crab", "corpus/truebones_crab_dance.bvh", 1.7, 0.3),
        ("gpu_fk_walk", "corpus/cmu_01_01_fairmotion.bvh", 3.33, 1.0),
    ] {
        match common::file(file) {
            Some(path) => check_gpu_fk_matches_cpu(&path, name, between.clone(), time, other),
            None => eprintln!("skipped: {file} is only in ../shared"),
        }
    }
}

#[test]
fn gpu_fk_draws_every_file_as_cpu_fk_does() {
    let allowed = (160.0 * 90.0 * golden::PIXEL_FRACTION_TOLERANCE) as usize;
    let mut failures = Vec::new();
    for path in common::valid_files() {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let options = StageOptions {
            wrap: Wrap::Loop,
            sampling: Sampling::Interpolate,
            ..StageOptions::default()
        };
        let mut headless = headless(&path, options, 160, 90);
        // A moment between frames, a third of the way into the clip.
        let time = headless.stage.duration() * 0.337 + 0.0011;
        headless.fit_moments(&[time]);
        let cpu = headless.render(time).unwrap();
        headless.fk_on_gpu = true;
        let gpu = headless.render(time).unwrap();
        let differing = differing_pixels(&cpu, &gpu);
        if differing > allowed {
            let dir = failure_dir();
            cpu.save_png(&dir.join(format!("gpu_fk_{name}-cpu.png")))
                .unwrap();
            gpu.save_png(&dir.join(format!("gpu_fk_{name}-gpu.png")))
                .unwrap();
            failures.push(format!("{name}: {differing} pixels (at most {allowed})"));
        }
    }
    assert!(
        failures.is_empty(),
        "GPU-FK images differ from CPU-FK images (both in {}):\n{}",
        failure_dir().display(),
        failures.join("\n")
    );
}

/// Culling in the compute pass: a crowd seen from close up, most of it out of view. The
/// figures out of view write no instances (read back: far fewer joints than the crowd has),
/// and nothing in view is lost (the image is the CPU's, which culls nothing), at the edges
/// too, and for the shadows that figures just outside cast into the view.
#[test]
fn gpu_fk_culls_the_figures_out_of_view_and_only_those() {
    let jacks = always("cmu_jumping_jacks_animdraw.bvh");
    let options = StageOptions {
        copies: 400,
        wrap: Wrap::Loop,
        ..StageOptions::default()
    };
    let mut headless = headless(&jacks, options, 320, 180);
    let bounds = headless.stage.bounds(400);
    headless.camera.fit(&bounds, 320.0 / 180.0);
    let whole_crowd = headless.camera.distance;
    let joints_per_figure = headless.stage.characters[0].evaluator.rig().joint_count() as u32;
    let all_joints = 400 * joints_per_figure;
    let allowed = (320.0 * 180.0 * golden::PIXEL_FRACTION_TOLERANCE) as usize;
    for (name, distance_fraction, pitch) in [
        ("whole", 1.0, 0.5),
        ("close", 0.12, 0.35),
        ("closer_low", 0.06, 0.1),
    ] {
        headless.camera.distance = whole_crowd * distance_fraction;
        headless.camera.pitch = pitch;
        headless.fk_on_gpu = false;
        let cpu = headless.render(1.2).unwrap();
        headless.fk_on_gpu = true;
        let gpu = headless.render(1.2).unwrap();
        let [_, joints] = headless.gpu_drawn_counts().expect("counts read back");
        let differing = differing_pixels(&cpu, &gpu);
        eprintln!(
            "{name}: {joints} of {all_joints} joints drawn ({} figures); {differing} pixels differ",
            joints / joints_per_figure
        );
        if differing > allowed {
            let dir = failure_dir();
            cpu.save_png(&dir.join(format!("gpu_fk_cull_{name}-cpu.png")))
                .unwrap();
            gpu.save_png(&dir.join(format!("gpu_fk_cull_{name}-gpu.png")))
                .unwrap();
            panic!("{name}: culled image differs in {differing} pixels (at most {allowed})");
        }
        assert_eq!(joints % joints_per_figure, 0, "whole figures");
        if distance_fraction == 1.0 {
            assert_eq!(joints, all_joints, "{name}: the whole crowd is in view");
        } else {
            assert!(
                joints > 0 && joints < all_joints / 2,
                "{name}: {joints} of {all_joints} joints drawn"
            );
        }
    }
}

/// A library's tiles from several pages of motion values (pages made small here; a GPU binds
/// 128 MB or so per buffer, less than a big library's motions): each FK dispatch poses its
/// page's tiles, and the grid is the CPU's picture.
#[test]
fn gpu_fk_draws_tiles_from_many_pages_of_motion_values() {
    use kinema::render::offscreen::{OFFSCREEN_FORMAT, Offscreen};
    use kinema::render::{Gpu, SceneRenderer};
    use kinema::stage::{
        Figures, FrameSettings, FrameTarget, GpuFrame, GpuStage, PosedFigures, clip_from_world,
        draw_data,
    };
    let dir = kinema_testkit::vendored_dir();
    let mut tiles = Vec::new();
    for name in kinema_testkit::file_names(&dir) {
        if !name.ends_with(".bvh") || name.contains("truncated") {
            continue;
        }
        if let Ok(tile) = kinema::library::load::load_tile(&dir.join(&name), tiles.len()) {
            tiles.push(tile);
        }
    }
    assert!(tiles.len() >= 8, "{} tiles", tiles.len());
    let largest = tiles
        .iter()
        .map(|c| {
            let e = &c.evaluator;
            e.frame_count() * (4 * e.rig().joint_count() + 3 * e.translated_count())
        })
        .max()
        .unwrap();
    let mut stage = Stage::new(tiles);
    kinema::library::grid::arrange(&mut stage, 0);
    let options = StageOptions {
        wrap: Wrap::Loop,
        ..StageOptions::default()
    };
    let (width, height) = (320, 180);
    let mut camera = OrbitCamera {
        pitch: 32f32.to_radians(),
        ..OrbitCamera::default()
    };
    camera.fit(&stage.bounds(1), width as f32 / height as f32);
    let gpu = Gpu::headless(AdapterPreference::Software).expect("lavapipe");
    let renderer = SceneRenderer::new(&gpu.device, OFFSCREEN_FORMAT, 1);
    let target = FrameTarget::whole(width, height);
    let settings = FrameSettings::default();
    let seconds = 0.7;

    let mut built = Figures::default();
    stage.build(seconds, &options, &mut built);
    let mut offscreen = Offscreen::new(&gpu, &renderer, width, height);
    let cpu = PosedFigures::Cpu;
    offscreen
        .draw(
            &gpu,
            &renderer,
            &draw_data(&stage, &built, cpu, &camera, target, &settings),
        )
        .unwrap();
    let cpu = offscreen.read(&gpu).unwrap();

    built.clear();
    let mut figures = GpuStage::with_page_values(&gpu, &stage, largest).unwrap();
    assert!(figures.page_count() >= 3, "{} pages", figures.page_count());
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    let view = clip_from_world(&stage, &camera, &target, 1);
    let frame = GpuFrame {
        view: Some(view),
        ..GpuFrame::at(seconds, &options)
    };
    figures.update(&gpu, &stage, &frame, &mut encoder).unwrap();
    gpu.queue.submit([encoder.finish()]);
    let posed = figures.posed(&stage, &options);
    let draw = draw_data(&stage, &built, posed, &camera, target, &settings);
    offscreen.draw(&gpu, &renderer, &draw).unwrap();
    let on_gpu = offscreen.read(&gpu).unwrap();
    let allowed = (f64::from(width * height) * golden::PIXEL_FRACTION_TOLERANCE) as usize;
    let differing = differing_pixels(&cpu, &on_gpu);
    if differing > allowed {
        let dir = failure_dir();
        cpu.save_png(&dir.join("gpu_fk_pages-cpu.png")).unwrap();
        on_gpu.save_png(&dir.join("gpu_fk_pages-gpu.png")).unwrap();
        panic!("tiles from pages differ in {differing} pixels (at most {allowed})");
    }
    // Every tile is drawn: as many joints as the tiles have.
    let joints: usize = stage
        .characters
        .iter()
        .map(|c| c.evaluator.rig().joint_count())
        .sum();
    let [_, drawn_joints] = figures.drawn_counts(&gpu).unwrap();
    assert_eq!(drawn_joints as usize, joints);
}
