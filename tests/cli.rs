//! The command line as a user runs it: exit codes, compiler-style diagnostics, JSON.

mod common;

use std::process::{Command, Output};
use std::time::Instant;

use common::kinema;

fn stdout(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).unwrap()
}

/// A test file's path as an argument: the vendored copy or the one in ../shared; the test
/// returns early (skipped, with a line on stderr) when neither has it.
macro_rules! shared {
    ($path:expr) => {
        common::require_file!($path).to_str().unwrap().to_owned()
    };
}

#[test]
fn check_prints_one_error_line_per_malformed_file_and_exits_1() {
    let files = [
        shared!("malformed/bvhio_a_motion_only.bvh"),
        shared!("malformed/fairmotion_01_01_merge_conflict.bvh"),
        shared!("malformed/wojtek_sword_attack_annotated.bvh"),
    ];
    let started = Instant::now();
    let output = kinema(&["check", &files[0], &files[1], &files[2]]);
    let elapsed = started.elapsed();
    assert_eq!(output.status.code(), Some(1));
    let text = stdout(&output);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines,
        [
            format!("{}:1:1: error: expected `HIERARCHY`, found `0`", files[0]),
            format!(
                "{}:2939:1: error: expected a number, found `<<<<<<<`",
                files[1]
            ),
            format!("{}:2:1: error: expected `ROOT`, found `0`", files[2]),
        ]
    );
    // A generous bound for a debug build on a loaded machine; release takes ~10 ms.
    assert!(elapsed.as_secs_f64() < 5.0, "check took {elapsed:?}");
}

#[test]
fn check_accepts_the_whole_corpus_with_a_summary_per_file() {
    let files: Vec<String> = common::valid_files()
        .iter()
        .map(|p| p.to_str().unwrap().to_owned())
        .collect();
    let args: Vec<&str> = std::iter::once("check")
        .chain(files.iter().map(String::as_str))
        .collect();
    let output = kinema(&args);
    assert_eq!(output.status.code(), Some(0), "{}", stdout(&output));
    let text = stdout(&output);
    for file in &files {
        assert!(
            text.contains(&format!("{file}: ok: ")),
            "no summary for {file}"
        );
    }
    assert!(text.contains(
        "bvhio_bar_truncated.bvh:133:1: warning: `Frames: 3066` but the file holds 0 complete rows"
    ));
    let cmu = shared!("corpus/cmu_01_01_fairmotion.bvh");
    assert!(
        text.contains(&format!(
            "{cmu}: ok: 31 joints, 7 End Sites, 96 channels, 2752 frames at 120.0"
        )),
        "{text}"
    );
}

#[test]
fn check_strict_makes_warnings_errors() {
    let output = kinema(&[
        "check",
        "--strict",
        &shared!("corpus/bvhio_bar_truncated.bvh"),
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stdout(&output).contains(":133:1: error: `Frames: 3066`"),
        "{}",
        stdout(&output)
    );
}

#[test]
fn check_reports_a_missing_file() {
    let output = kinema(&["check", "/nonexistent/walk.bvh"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(stdout(&output).starts_with("/nonexistent/walk.bvh: error: cannot read: "));
}

#[test]
fn info_json_describes_the_file() {
    let output = kinema(&["info", "--json", &shared!("corpus/cmu_new2_motorcycle.bvh")]);
    assert!(output.status.success());
    let info: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(info["joints"], 19);
    assert_eq!(info["end_sites"], 0);
    assert_eq!(info["channels"], 66);
    assert_eq!(info["frames"], 291);
    assert_eq!(info["roots"], serde_json::json!(["pelvis"]));
    assert_eq!(
        info["up_axis_guess"], "z",
        "the manifest calls this file Z-up"
    );
    assert!((info["fps"].as_f64().unwrap() - 120.0).abs() < 0.01);
    assert!((info["duration_seconds"].as_f64().unwrap() - 290.0 * 0.008333).abs() < 1e-6);
    let min = info["bounds"]["min"].as_array().unwrap();
    let max = info["bounds"]["max"].as_array().unwrap();
    assert!(max[2].as_f64().unwrap() - min[2].as_f64().unwrap() > 80.0);
    assert_eq!(info["warnings"], serde_json::json!([]));
}

#[test]
fn info_guesses_units_and_up_axis() {
    for (file, units, up) in [
        ("corpus/mixamo_standard_walk.bvh", "cm", "y"),
        ("corpus/truebones_elephant_idle1.bvh", "m", "y"),
        ("corpus/bvhio_example.bvh", "in", "y"),
        ("corpus/pybvh_bvh_example.bvh", "in", "z"),
        ("corpus/cmu_01_01_fairmotion.bvh", "unknown", "y"),
    ] {
        let output = kinema(&["info", "--json", &shared!(file)]);
        let info: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        assert_eq!(
            (
                info["units_guess"].as_str().unwrap(),
                info["up_axis_guess"].as_str().unwrap()
            ),
            (units, up),
            "{file}"
        );
    }
}

#[test]
fn info_text_lists_warnings_and_bad_files_fail_with_a_position() {
    let output = kinema(&["info", &shared!("corpus/bvhio_bar_truncated.bvh")]);
    assert!(output.status.success());
    let text = stdout(&output);
    assert!(text.contains("joints:      22 (5 End Sites)"), "{text}");
    assert!(
        text.contains("133:1: `Frames: 3066` but the file holds 0 complete rows"),
        "{text}"
    );

    let bad = shared!("malformed/wojtek_sword_attack_annotated.bvh");
    let output = kinema(&["info", &bad]);
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&output.stderr).trim(),
        format!("{bad}:2:1: error: expected `ROOT`, found `0`")
    );
}

#[test]
fn positions_json_and_frame_range_errors() {
    let file = shared!("corpus/bvh_anim_test_simple.bvh");
    let output = kinema(&["positions", &file, "--all", "--format", "json"]);
    assert!(output.status.success());
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(
        json["joints"],
        serde_json::json!(["Base", "End", "End_End"])
    );
    assert_eq!(json["frames"].as_array().unwrap().len(), 2);
    assert_eq!(json["frames"][1]["frame"], 1);
    assert_eq!(json["frames"][1]["positions"].as_array().unwrap().len(), 3);

    let output = kinema(&["positions", &file, "--frame", "2"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&output.stderr)
            .contains("frame 2 does not exist: the motion has 2 frames (0 to 1)")
    );
}

#[test]
fn positions_translation_add_moves_six_channel_joints() {
    let file = shared!("corpus/bandai1_dash_normal_001.bvh");
    let replace = stdout(&kinema(&["positions", &file]));
    let add = stdout(&kinema(&["positions", &file, "--translation", "add"]));
    let row = |csv: &str, joint: &str| -> Vec<f64> {
        let line = csv
            .lines()
            .find(|l| l.split(',').nth(1) == Some(joint))
            .unwrap()
            .to_owned();
        line.split(',')
            .skip(2)
            .map(|v| v.parse().unwrap())
            .collect()
    };
    let (hips_r, hips_a) = (row(&replace, "Hips"), row(&add, "Hips"));
    let (spine_r, spine_a) = (row(&replace, "Spine"), row(&add, "Spine"));
    let length = |a: &[f64], b: &[f64]| (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
    // Bandai's position channels repeat OFFSET, so adding doubles the bone.
    let ratio = length(&spine_a, &hips_a) / length(&spine_r, &hips_r);
    assert!((ratio - 2.0).abs() < 0.05, "bone length ratio {ratio}");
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

/// Runs kinema with `args` (a `render` writing `out`) and reads the PNG it wrote.
/// `kinema ARGS`, which must succeed (else its stderr is the failure).
fn kinema_ok(args: &[&str]) -> std::process::Output {
    let output = kinema(args);
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

fn render_png(args: &[&str], out: &std::path::Path) -> kinema::render::offscreen::Image {
    let output = kinema(args);
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    common::golden::load_png(out).unwrap()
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

/// Reads a float32 C-order NPY file: its shape and values.
fn read_npy(path: &std::path::Path) -> (Vec<usize>, Vec<f32>) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00", "NPY v1.0 magic");
    let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
    assert!(header.contains("'descr': '<f4'") && header.contains("'fortran_order': False"));
    let shape_text = header
        .split("'shape': (")
        .nth(1)
        .unwrap()
        .split(')')
        .next()
        .unwrap();
    let shape: Vec<usize> = shape_text
        .split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| s.trim().parse().unwrap())
        .collect();
    let values = bytes[10 + header_len..]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    (shape, values)
}

#[test]
fn positions_npy_has_the_shape_and_the_values_of_the_csv() {
    let file = shared!("corpus/pybvh_bvh_example.bvh");
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("npy");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("walk.npy");
    let _ = std::fs::remove_file(&out);
    let output = kinema(&[
        "positions",
        &file,
        "--format",
        "npy",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (shape, values) = read_npy(&out);
    let names: Vec<String> =
        serde_json::from_slice(&std::fs::read(dir.join("walk.json")).unwrap()).unwrap();
    let csv = stdout(&kinema(&["positions", &file, "--all"]));
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(shape, [75, names.len(), 3], "every frame, every point");
    assert_eq!(rows.len(), 75 * names.len());
    for (row, xyz) in rows.iter().zip(values.chunks_exact(3)) {
        let fields: Vec<f32> = row
            .rsplitn(4, ',')
            .take(3)
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!([fields[2], fields[1], fields[0]], xyz, "{row}");
    }
    assert!(
        kinema_testkit::file_names(&dir)
            .iter()
            .all(|name| !name.ends_with(".partial")),
        "nothing partial left"
    );
    // Selected frames only, and no -o is an error.
    let two = dir.join("two.npy");
    let output = kinema(&[
        "positions",
        &file,
        "--format",
        "npy",
        "--frame",
        "3",
        "--frame",
        "9",
        "-o",
        two.to_str().unwrap(),
    ]);
    assert!(output.status.success());
    assert_eq!(read_npy(&two).0, [2, names.len(), 3]);
    let output = kinema(&["positions", &file, "--format", "npy"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("needs -o"));
}

#[test]
fn info_describes_every_real_file() {
    for path in common::valid_files() {
        let name = common::file_name(&path);
        let output = kinema(&["info", "--json", path.to_str().unwrap()]);
        assert!(
            output.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        assert!(json["joints"].as_u64().unwrap() > 0, "{name}");
        assert!(json["height"].as_f64().unwrap().is_finite(), "{name}");
        assert!(
            ["x", "-x", "y", "-y", "z", "-z"].contains(&json["up_axis_guess"].as_str().unwrap()),
            "{name}"
        );
        assert_eq!(json["translation"]["mode"], "auto", "{name}");
    }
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

/// The vendored files (all of them, valid and broken), in nested folders.
fn vendored_library(name: &str) -> std::path::PathBuf {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let vendored = kinema_testkit::vendored_dir();
    // The .bvh files by name, dealt into three folders in turn: the same folders whatever
    // else tests/data holds and whatever order the file system lists it in.
    let mut files: Vec<std::path::PathBuf> = [vendored.clone(), vendored.join("malformed")]
        .iter()
        .flat_map(|folder| std::fs::read_dir(folder).unwrap())
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "bvh"))
        .collect();
    files.sort_by_key(|path| path.file_name().map(|name| name.to_owned()));
    for (i, source) in files.iter().enumerate() {
        let folder = dir.join(format!("part{}", i % 3));
        std::fs::create_dir_all(&folder).unwrap();
        std::fs::copy(source, folder.join(source.file_name().unwrap())).unwrap();
    }
    dir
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
    assert!(String::from_utf8_lossy(&refused.stderr).contains("no .bvh files under"));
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

#[test]
fn the_viewer_on_a_folder_without_bvh_files_says_so_before_any_window() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-empty-library");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), "not a motion").unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_kinema"))
        .arg(&dir)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("no .bvh files under"), "{stderr}");
}

#[test]
fn outputs_refuse_an_extension_they_do_not_write() {
    let file = shared!("corpus/pybvh_bvh_example.bvh");
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("extensions");
    std::fs::create_dir_all(&dir).unwrap();
    for (args, name, expected) in [
        (vec!["convert", &file], "out.fbx", "it writes .bvh"),
        (vec!["convert", &file], "out.txt", "it writes .bvh"),
        (
            vec!["convert", &file],
            "out",
            "no extension; it writes .bvh",
        ),
        (
            vec!["positions", &file],
            "points.txt",
            "it writes .csv, .json, .npy",
        ),
        (
            vec!["positions", &file, "--format", "csv"],
            "points.json",
            "it writes .csv",
        ),
    ] {
        let target = dir.join(name);
        let _ = std::fs::remove_file(&target);
        let mut all = args.clone();
        all.extend(["-o", target.to_str().unwrap()]);
        let output = kinema(&all);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "{all:?}: {stderr}");
        assert!(stderr.contains(expected), "{all:?}: {stderr}");
        assert!(!target.exists(), "{all:?} wrote {name}");
    }
    // Without --format, the extension says which format to write.
    let npy = dir.join("points.npy");
    let output = kinema(&["positions", &file, "-o", npy.to_str().unwrap()]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(&std::fs::read(&npy).unwrap()[..6], b"\x93NUMPY");
    let json = dir.join("points.json");
    let output = kinema(&["positions", &file, "-o", json.to_str().unwrap()]);
    assert!(output.status.success());
    let parsed: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert!(parsed.is_object() || parsed.is_array());
}
