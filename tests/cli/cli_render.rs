//! `kinema render` as a user runs it: PNGs, frame sequences, strobes, overlays, views, a
//! library's contact sheet and video, and `--fk gpu` against `--fk cpu`. The other commands:
//! cli.rs.

use crate::common;

use common::{kinema, kinema_ok, render_png, vendored_library};

/// A test file's path as an argument: the vendored copy or the one in ../shared; the test
/// returns early (skipped, with a line on stderr) when neither has it.
macro_rules! shared {
    ($path:expr) => {
        common::require_file!($path).to_str().unwrap().to_owned()
    };
}

#[test]
fn render_writes_a_png_of_the_requested_size() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-render");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("walk.png");
    let output = kinema(&[
        "render",
        &shared!("corpus/cmu_12_01_walk_crlf.bvh"),
        "--frame",
        "10",
        "--size",
        "200x100",
        "--msaa",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let image = common::golden::load_png(&out).unwrap();
    assert_eq!((image.width, image.height), (200, 100));
}

#[test]
fn render_frames_writes_one_numbered_png_per_frame() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-render-frames");
    let _ = std::fs::remove_dir_all(&dir);
    let output = kinema(&[
        "render",
        &shared!("corpus/bvhio_example.bvh"),
        "--frames",
        "0..=1",
        "--size",
        "64x64",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["frame_00000.png", "frame_00001.png"]);
}

#[test]
fn render_strobe_writes_one_transparent_labelled_png() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-render-strobe");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("strobe.png");
    let _ = std::fs::remove_file(&out);
    let walk = shared!("corpus/cmu_12_01_walk_crlf.bvh");
    let render = |extra: &[&str]| {
        let mut args = vec![
            "render",
            &walk,
            "--strobe",
            "4",
            "--frames",
            "0..200",
            "--strobe-spacing",
            "0.5",
            "--theme",
            "light",
            "--bones",
            "capsule",
            "--background",
            "transparent",
            "--size",
            "240x120",
            "--msaa",
            "1",
            "-o",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        render_png(&args, &out)
    };
    let plain = render(&[]);
    assert_eq!((plain.width, plain.height), (240, 120));
    assert_eq!(plain.pixel(0, 0)[3], 0, "nothing drawn in the corner");
    let opaque = plain.pixels.chunks(4).filter(|p| p[3] == 255).count();
    assert!(opaque > 100, "the last pose is opaque: {opaque} pixels");
    // The label is drawn top left, where the plain image is empty.
    let labelled = render(&["--label", "Walk"]);
    let changed = (0..40)
        .flat_map(|x| (0..20).map(move |y| (x, y)))
        .filter(|&(x, y)| plain.pixel(x, y) != labelled.pixel(x, y))
        .count();
    assert!(changed > 20, "only {changed} label pixels");
}

#[test]
fn render_of_a_bad_file_exits_1_with_the_parser_position() {
    let bad = shared!("malformed/fairmotion_01_01_merge_conflict.bvh");
    let output = kinema(&["render", &bad, "-o", "/tmp/never-written.png"]);
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&output.stderr).trim(),
        format!("{bad}:2939:1: error: expected a number, found `<<<<<<<`")
    );
    let output = kinema(&[
        "render",
        &shared!("corpus/bvhio_example.bvh"),
        "--frame",
        "9",
        "-o",
        "/tmp/never-written.png",
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&output.stderr)
            .contains("frame 9 does not exist: the motion has 2 frames")
    );
}

#[test]
fn render_rejects_malformed_options() {
    let file = shared!("corpus/bvhio_example.bvh");
    for args in [
        ["--size", "0x10"],
        ["--size", "wide"],
        ["--camera", "1,2"],
        ["--frames", "5..5"],
        ["--strobe", "1"],
        ["--strobe-spacing", "1"],
        ["--theme", "sepia"],
        ["--shadows", "maybe"],
    ] {
        let output = kinema(&[
            "render",
            &file,
            args[0],
            args[1],
            "-o",
            "/tmp/never-written.png",
        ]);
        assert_eq!(
            output.status.code(),
            Some(2),
            "{args:?}: clap reports usage errors with 2"
        );
    }
}

#[test]
fn render_onion_and_trails_draw_and_bad_values_are_refused() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-render-overlays");
    std::fs::create_dir_all(&dir).unwrap();
    let walk = shared!("corpus/cmu_12_01_walk_crlf.bvh");
    let render = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = vec![
            "render", &walk, "--frame", "200", "--size", "160x90", "--msaa", "1",
        ];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["-o", out.to_str().unwrap()]);
        render_png(&args, &out)
    };
    let plain = render("plain.png", &[]);
    for extra in [
        &["--onion", "2", "--onion-step", "12"][..],
        &["--onion", "3,0", "--onion-step", "0.2s"],
        &["--trails", "1"],
        &[
            "--trails",
            "0.5",
            "--trail-joints",
            "LeftHand,rightfoot,Head_End",
        ],
    ] {
        let image = render("overlay.png", extra);
        let changed = plain
            .pixels
            .chunks(4)
            .zip(image.pixels.chunks(4))
            .filter(|(a, b)| a != b)
            .count();
        assert!(changed > 50, "{extra:?} changed only {changed} pixels");
    }
    for extra in [
        &["--onion", "0"][..],
        &["--onion", "2,x"],
        &["--onion", "2", "--onion-step", "0"],
        &["--onion", "2", "--onion-step", "-1s"],
        &["--onion-step", "4"],
        &["--trail-joints", "ends"],
        &["--trails", "1", "--strobe", "3"],
    ] {
        let mut args = vec!["render", &walk];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["-o", "/tmp/never-written.png"]);
        assert_eq!(kinema(&args).status.code(), Some(2), "{extra:?}");
    }
    let output = kinema(&[
        "render",
        &walk,
        "--trails",
        "1",
        "--trail-joints",
        "Tail",
        "-o",
        "/tmp/never-written.png",
    ]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("--trail-joints: no joint or End Site named `Tail`"),
        "{stderr}"
    );
}

#[test]
fn render_views_are_orthographic_framed_and_differ() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-render-views");
    std::fs::create_dir_all(&dir).unwrap();
    let walk = shared!("corpus/cmu_12_01_walk_crlf.bvh");
    let render = |view: &str| {
        let out = dir.join(format!("{view}.png"));
        let args = [
            "render",
            &walk,
            "--frame",
            "100",
            "--size",
            "320x180",
            "--msaa",
            "1",
            "--shadows",
            "off",
            "--view",
            view,
            "-o",
        ];
        let mut args = args.to_vec();
        let out_text = out.display().to_string();
        args.push(&out_text);
        render_png(&args, &out)
    };
    let images: Vec<_> = ["front", "right", "top"]
        .iter()
        .map(|v| render(v))
        .collect();
    for (view, image) in ["front", "right", "top"].iter().zip(&images) {
        // Framed: the figure is there, and none of it touches the image's border. Its bones
        // are steel blue; the floor's grid (seen from the top) is grey.
        let drawn = |x: u32, y: u32| {
            let [r, _, b, _] = image.pixel(x, y);
            b > 90 && b > r.saturating_add(25)
        };
        let count = (0..image.height)
            .flat_map(|y| (0..image.width).map(move |x| (x, y)))
            .filter(|&(x, y)| drawn(x, y))
            .count();
        assert!(count > 300, "{view}: the figure is drawn ({count} pixels)");
        for x in 0..image.width {
            assert!(
                !drawn(x, 0) && !drawn(x, image.height - 1),
                "{view}: cut at the top or bottom"
            );
        }
        for y in 0..image.height {
            assert!(
                !drawn(0, y) && !drawn(image.width - 1, y),
                "{view}: cut at a side"
            );
        }
    }
    assert_ne!(images[0].pixels, images[1].pixels, "front and right differ");
    assert_ne!(images[1].pixels, images[2].pixels, "right and top differ");
    let conflict = kinema(&[
        "render", &walk, "--view", "top", "--camera", "0,0,5", "-o", "x.png",
    ]);
    assert_eq!(
        conflict.status.code(),
        Some(2),
        "--view and --camera conflict"
    );
}

#[test]
fn render_grid_draws_a_library_contact_sheet() {
    let dir = vendored_library("cli-contact-sheet");
    let out = dir.join("sheet.png");
    let args = [
        "render",
        dir.to_str().unwrap(),
        "--grid",
        "--time",
        "0.5",
        "--size",
        "320x180",
        "--msaa",
        "1",
        "--shadows",
        "off",
        "-o",
        out.to_str().unwrap(),
    ];
    let output = kinema_ok(&args);
    let stderr = String::from_utf8_lossy(&output.stderr);
    // The broken file is named with its error; the others are in the sheet.
    assert!(stderr.contains("bvhio_a_motion_only.bvh:"), "{stderr}");
    assert!(stderr.contains("13 clips, 1 left out"), "{stderr}");
    let image = common::golden::load_png(&out).unwrap();
    common::golden::assert_matches_golden(
        "library_contact_sheet",
        image.width,
        image.height,
        &image.pixels,
        env!("CARGO_TARGET_TMPDIR"),
    );
    // A folder without BVH files, and a video, are refused clearly.
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let refused = kinema(&["render", empty.to_str().unwrap(), "--grid", "-o", "x.png"]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&refused.stderr).contains("no motion files (.bvh, .fbx) under")
    );
    let other = kinema(&["render", dir.to_str().unwrap(), "--grid", "-o", "x.txt"]);
    assert_eq!(other.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&other.stderr).contains("SHEET.png, .mp4"));
}

/// `--grid -o sheet.gif` (or .mp4, .webm): the library playing, through the export, every
/// tile on one clock; with `--fk gpu` too, frame for frame the same.
#[test]
fn render_grid_plays_the_library_as_a_video() {
    let dir = vendored_library("cli-contact-video");
    let frames_of = |fk: &str| {
        let out = dir.join(format!("sheet-{fk}.gif"));
        let args = [
            "render",
            dir.to_str().unwrap(),
            "--grid",
            "--end",
            "0.6",
            "--fps",
            "10",
            "--size",
            "240x136",
            "--msaa",
            "1",
            "--fk",
            fk,
            "-o",
            out.to_str().unwrap(),
        ];
        kinema_ok(&args);
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options
            .read_info(std::fs::File::open(&out).unwrap())
            .unwrap();
        assert_eq!((decoder.width(), decoder.height()), (240, 136));
        let mut frames = Vec::new();
        while let Some(frame) = decoder.read_next_frame().unwrap() {
            // Each frame is whole here: the export writes full frames.
            frames.push(frame.buffer.to_vec());
        }
        frames
    };
    let cpu = frames_of("cpu");
    assert_eq!(cpu.len(), 6, "0.6 s at 10 fps");
    let allowed = (240.0 * 136.0 * common::golden::PIXEL_FRACTION_TOLERANCE) as usize;
    let moved = common::golden::differing_pixels(&cpu[0], &cpu[5]);
    assert!(moved > allowed, "the tiles play: {moved} pixels changed");
    let gpu = frames_of("gpu");
    assert_eq!(gpu.len(), cpu.len());
    for (index, (a, b)) in cpu.iter().zip(&gpu).enumerate() {
        let differing = common::golden::differing_pixels(a, b);
        assert!(
            differing <= allowed,
            "frame {index}: --fk gpu differs in {differing} pixels"
        );
    }
}

#[test]
fn render_fk_gpu_draws_the_image_fk_cpu_draws() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-render-fk");
    std::fs::create_dir_all(&dir).unwrap();
    let walk = shared!("corpus/cmu_12_01_walk_crlf.bvh");
    let render = |fk: &str, copies: &str, time: &str| {
        let out = dir.join(format!("walk-{fk}-{copies}-{time}.png"));
        let _ = std::fs::remove_file(&out);
        let args = [
            "render", &walk, "--time", time, "--copies", copies, "--size", "240x135", "--msaa",
            "1", "--fk", fk, "-o",
        ];
        render_png(&[&args[..], &[out.to_str().unwrap()]].concat(), &out)
    };
    let allowed = (240.0 * 135.0 * common::golden::PIXEL_FRACTION_TOLERANCE) as usize;
    for copies in ["1", "100"] {
        let cpu = render("cpu", copies, "1.25");
        let gpu = render("gpu", copies, "1.25");
        let differing = common::golden::differing_pixels(&cpu.pixels, &gpu.pixels);
        assert!(
            differing <= allowed,
            "--copies {copies}: --fk gpu differs from --fk cpu in {differing} pixels (at most {allowed})"
        );
        // The comparison notices a different pose.
        let later = render("gpu", copies, "2.5");
        let moved = common::golden::differing_pixels(&cpu.pixels, &later.pixels);
        assert!(
            moved > allowed,
            "--copies {copies}: only {moved} pixels moved"
        );
    }
    // What the CPU draws on and around a figure, the GPU draws too, with no fall back to the
    // CPU: capsule bones and a strobe here (the strobe's last moment posed on the GPU).
    let looks = |fk: &str| {
        let out = dir.join(format!("walk-capsule-strobe-{fk}.png"));
        let _ = std::fs::remove_file(&out);
        let output = kinema(&[
            "render",
            &walk,
            "--fk",
            fk,
            "--bones",
            "capsule",
            "--strobe",
            "4",
            "--size",
            "240x135",
            "--msaa",
            "1",
            "-o",
            out.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "--fk {fk}: {stderr}");
        assert!(!stderr.contains("instead"), "--fk {fk} fell back: {stderr}");
        common::golden::load_png(&out).unwrap()
    };
    let differing = common::golden::differing_pixels(&looks("cpu").pixels, &looks("gpu").pixels);
    assert!(
        differing <= allowed,
        "capsules in a strobe: --fk gpu differs from --fk cpu in {differing} pixels"
    );
}

#[test]
fn a_frame_sequence_with_fk_gpu_matches_fk_cpu_frame_by_frame() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-sequence-fk");
    let walk = shared!("corpus/cmu_12_01_walk_crlf.bvh");
    let sequence = |fk: &str| {
        let out = kinema_testkit::fresh_dir(dir.join(fk));
        let args = [
            "render", &walk, "--frames", "40..44", "--copies", "12", "--size", "240x135", "--msaa",
            "1", "--fk", fk, "-o",
        ];
        let output = kinema(&[&args[..], &[out.to_str().unwrap()]].concat());
        assert!(
            output.status.success(),
            "--fk {fk}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let names = kinema_testkit::file_names(&out);
        assert_eq!(names.len(), 4, "--fk {fk}: {names:?}");
        names
            .iter()
            .map(|name| common::golden::load_png(&out.join(name)).unwrap())
            .collect::<Vec<_>>()
    };
    let (cpu, gpu) = (sequence("cpu"), sequence("gpu"));
    let allowed = (240.0 * 135.0 * common::golden::PIXEL_FRACTION_TOLERANCE) as usize;
    for (index, (cpu, gpu)) in cpu.iter().zip(&gpu).enumerate() {
        let differing = common::golden::differing_pixels(&cpu.pixels, &gpu.pixels);
        assert!(
            differing <= allowed,
            "frame {index}: --fk gpu differs from --fk cpu in {differing} pixels (at most {allowed})"
        );
    }
    // Each frame is its own moment on the GPU too, not the first one repeated.
    let moved = common::golden::differing_pixels(&gpu[0].pixels, &gpu[3].pixels);
    assert!(moved > allowed, "only {moved} pixels moved over 3 frames");
}
