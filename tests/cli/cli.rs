//! The command line as a user runs it: exit codes, compiler-style diagnostics, JSON.

use crate::common;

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
    assert!(
        stderr.contains("no motion files (.bvh, .fbx) under"),
        "{stderr}"
    );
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
