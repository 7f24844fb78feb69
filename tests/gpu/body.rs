//! The body (Look ▸ Body, `render --bones body`): golden images in both themes from the front
//! and the side on lavapipe, the body covering the skeleton it is skinned to at any frame, a
//! crowd sharing one mesh, and bones of zero length or NaN that draw no NaN.

use crate::common;

use std::path::{Path, PathBuf};

use common::golden;
use kinema::camera::ViewPreset;
use kinema::headless::Headless;
use kinema::motion_file::MotionFile;
use kinema::pose::{Sampling, TranslationMode, Wrap};
use kinema::render::AdapterPreference;
use kinema::render::offscreen::Image;
use kinema::stage::{BoneStyle, Character, Look, Stage, StageOptions, Theme, UpChoice};

fn stage(path: &Path) -> Stage {
    let bvh = kinema_bvh::load(path).unwrap();
    let file = MotionFile::from_path(path.to_owned(), bvh);
    let character = Character::new(file, 0, UpChoice::Auto, TranslationMode::Auto).unwrap();
    Stage::new(vec![character])
}

fn always(name: &str) -> PathBuf {
    common::file(&format!("corpus/{name}")).unwrap_or_else(|| panic!("{name} is vendored"))
}

/// Single-sample, software adapter: the same pixels on every machine with this Mesa.
fn headless(file: &Path, look: Look, view: Option<ViewPreset>, size: (u32, u32)) -> Headless {
    let options = StageOptions {
        look,
        wrap: Wrap::Clamp,
        sampling: Sampling::Nearest,
        ..StageOptions::default()
    };
    let mut headless = Headless::new(
        AdapterPreference::Software,
        stage(file),
        options,
        size.0,
        size.1,
        1,
    )
    .expect("a Vulkan adapter: the test command installs mesa-vulkan-drivers (lavapipe)");
    if let Some(view) = view {
        headless.camera.set_view(view);
    }
    headless
}

fn render_at(headless: &mut Headless, frame: usize) -> Image {
    let time = frame as f64 * headless.stage.characters[0].evaluator.frame_time();
    headless.fit_moments(&[time]);
    headless.render(time).unwrap()
}

fn body(theme: Theme) -> Look {
    Look {
        theme,
        bones: BoneStyle::Body,
        ..Look::default()
    }
}

/// Compares with tests/golden/NAME.png within `common::golden`'s tolerance
/// (`UPDATE_GOLDEN=1` rewrites it; a failure leaves NAME-actual.png and NAME-diff.png in
/// target/tmp/golden-failures).
fn assert_matches_golden(name: &str, image: &Image) {
    golden::assert_matches_golden(
        name,
        image.width,
        image.height,
        &image.pixels,
        env!("CARGO_TARGET_TMPDIR"),
    );
}

#[test]
fn golden_body_dark_front_and_light_side() {
    let jacks = always("cmu_jumping_jacks_animdraw.bvh");
    let mut front = headless(&jacks, body(Theme::Dark), None, (320, 240));
    assert_matches_golden(
        "body_dark_jumping_jacks_frame30",
        &render_at(&mut front, 30),
    );
    let walk = always("cmu_12_01_walk_crlf.bvh");
    let mut side = headless(
        &walk,
        body(Theme::Light),
        Some(ViewPreset::Right),
        (320, 240),
    );
    assert_matches_golden("body_light_side_walk_frame200", &render_at(&mut side, 200));
}

/// Pixels that are not the background (its colour at the corner).
fn figure_pixels(image: &Image) -> Vec<(u32, u32)> {
    let background = image.pixel(1, 1);
    let mut pixels = Vec::new();
    for y in 0..image.height {
        for x in 0..image.width {
            let p = image.pixel(x, y);
            let differs = (0..3).any(|c| p[c].abs_diff(background[c]) > 40);
            if differs {
                pixels.push((x, y));
            }
        }
    }
    pixels
}

#[test]
fn the_body_covers_the_skeleton_it_is_skinned_to_at_every_frame_shown() {
    // No grid and no shadows: what differs from the background is the figure.
    let file = always("cmu_jumping_jacks_animdraw.bvh");
    for frame in [0, 30, 60, 100] {
        let mut images = Vec::new();
        for bones in [BoneStyle::Octahedron, BoneStyle::Body] {
            let look = Look {
                bones,
                shadows: false,
                ..Look::default()
            };
            let mut headless = headless(&file, look, Some(ViewPreset::Front), (240, 240));
            headless.show_grid = false;
            images.push(render_at(&mut headless, frame));
        }
        let (skeleton, body) = (figure_pixels(&images[0]), figure_pixels(&images[1]));
        assert!(
            body.len() > skeleton.len() * 2,
            "frame {frame}: the body is fuller"
        );
        let body_set: std::collections::HashSet<_> = body.iter().copied().collect();
        let covered = skeleton.iter().filter(|p| body_set.contains(p)).count();
        assert!(
            covered as f64 > 0.9 * skeleton.len() as f64,
            "frame {frame}: the body covers {covered} of the skeleton's {} pixels",
            skeleton.len()
        );
    }
}

#[test]
fn a_crowd_of_one_skeleton_shares_one_mesh() {
    let file = always("cmu_12_01_walk_crlf.bvh");
    let mut headless = headless(&file, body(Theme::Dark), None, (160, 120));
    headless.options.copies = 25;
    let image = render_at(&mut headless, 10);
    assert!(!figure_pixels(&image).is_empty());
    let bodies = headless.figures.bodies(&headless.stage);
    assert_eq!(bodies.len(), 25, "one body per copy");
    assert!(
        bodies
            .iter()
            .all(|b| b.key == bodies[0].key && std::ptr::eq(b.mesh, bodies[0].mesh))
    );
    let joints = headless.stage.characters[0].evaluator.rig().joint_count();
    assert!(
        bodies
            .iter()
            .all(|b| listed(b).len() == joints && b.binds.len() == joints),
        "a world and a bind matrix per joint"
    );
    assert_eq!(
        headless.figures.bone_instance_count(),
        0,
        "no bones under the bodies"
    );
}

/// The world matrices of a body posed on the CPU.
fn listed<'a>(body: &kinema::render::BodyDraw<'a>) -> &'a [kinema::render::SkinMatrix] {
    match body.worlds {
        kinema::render::BodyWorlds::Listed(worlds) => worlds,
        kinema::render::BodyWorlds::OnGpu(_) => panic!("posed on the CPU"),
    }
}

#[test]
fn zero_length_and_nan_bones_draw_no_nan() {
    let walk = kinema_bvh::load(always("cmu_12_01_walk_crlf.bvh")).unwrap();
    let column = common::column(&walk, "LeftForeArm", "Zrotation");
    let broken = common::with_values(&walk, |values, channels| {
        for frame in 0..20 {
            values[frame * channels + column] = f32::NAN;
        }
    });
    let file = MotionFile::new(None, "broken".into(), broken);
    let character = Character::new(file, 0, UpChoice::Auto, TranslationMode::Auto).unwrap();
    let stage = Stage::new(vec![character]);
    let options = StageOptions {
        look: body(Theme::Dark),
        ..StageOptions::default()
    };
    let mut headless =
        Headless::new(AdapterPreference::Software, stage, options, 160, 120, 1).unwrap();
    headless.fit_moments(&[0.5]);
    let image = headless.render(5.0 / 120.0).unwrap();
    for body in headless.figures.bodies(&headless.stage) {
        assert!(body.mesh.positions.iter().flatten().all(|v| v.is_finite()));
        assert!(
            listed(&body)
                .iter()
                .flat_map(|m| m.rows)
                .flatten()
                .all(|v| v.is_finite())
        );
    }
    assert!(
        !figure_pixels(&image).is_empty(),
        "the rest of the figure is drawn"
    );
}

/// KayKit's mannequin (vendored, CC0) doing the sample's jumping jacks.
fn kaykit_doing_jacks() -> Character {
    let kaykit = common::character_file("kaykit_mannequin.glb").expect("KayKit is vendored");
    let on = kinema::on_character::OnCharacter::open(&kaykit, None).unwrap();
    let path = always("cmu_jumping_jacks_animdraw.bvh");
    let file = MotionFile::from_path(path.clone(), kinema_bvh::load(&path).unwrap());
    on.retarget(&file, 0, UpChoice::Auto, TranslationMode::Auto)
        .unwrap()
        .0
}

#[test]
fn golden_retargeted_character() {
    // Arms out, at frame 20.
    let character = kaykit_doing_jacks();
    let options = StageOptions {
        wrap: Wrap::Clamp,
        sampling: Sampling::Nearest,
        ..StageOptions::default()
    };
    let mut headless = Headless::new(
        AdapterPreference::Software,
        Stage::new(vec![character]),
        options,
        320,
        240,
        1,
    )
    .unwrap();
    assert_matches_golden(
        "character_kaykit_jumping_jacks_frame20",
        &render_at(&mut headless, 20),
    );
}

/// Pixels of `a` and `b` that differ by more than the golden tolerance in a channel.
fn differing(a: &Image, b: &Image) -> usize {
    (a.pixels.chunks(4).zip(b.pixels.chunks(4)))
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > golden::CHANNEL_TOLERANCE))
        .count()
}

#[test]
fn bodies_posed_by_gpu_fk_are_drawn_as_the_cpu_draws_them() {
    let path = always("cmu_jumping_jacks_animdraw.bvh");
    let mannequins = || stage(&path);
    let character = || Stage::new(vec![kaykit_doing_jacks()]);
    for (what, make, copies) in [
        ("9 mannequins", &mannequins as &dyn Fn() -> Stage, 9),
        ("a retargeted character", &character, 1),
    ] {
        let mut images = Vec::new();
        for fk_on_gpu in [false, true] {
            let options = StageOptions {
                look: body(Theme::Dark),
                copies,
                wrap: Wrap::Clamp,
                sampling: Sampling::Nearest,
                ..StageOptions::default()
            };
            let mut headless =
                Headless::new(AdapterPreference::Software, make(), options, 240, 180, 1).unwrap();
            headless.fk_on_gpu = fk_on_gpu;
            images.push(render_at(&mut headless, 20));
            if fk_on_gpu {
                assert_eq!(
                    headless.figures.bodies(&headless.stage).len(),
                    0,
                    "{what}: nothing posed on the CPU"
                );
            }
        }
        let allowed = (240.0 * 180.0 * golden::PIXEL_FRACTION_TOLERANCE) as usize;
        let differ = differing(&images[0], &images[1]);
        assert!(
            !figure_pixels(&images[1]).is_empty(),
            "{what}: drawn on the GPU path"
        );
        assert!(
            differ <= allowed,
            "{what}: {differ} pixels differ between CPU and GPU FK (at most {allowed})"
        );
    }
}

#[test]
fn a_characters_onion_skin_is_its_skeleton() {
    let character = kaykit_doing_jacks();
    let stage = Stage::new(vec![character]);
    let options = StageOptions {
        onion: Some(kinema::stage::OnionSkin::default()),
        ..StageOptions::default()
    };
    let mut figures = kinema::stage::Figures::default();
    stage.build(1.0, &options, &mut figures);
    assert_eq!(
        figures.bodies(&stage).len(),
        1,
        "the character itself, with its mesh"
    );
    assert!(
        !figures.ghost_bones().is_empty(),
        "its ghosts: translucent bones"
    );
}
