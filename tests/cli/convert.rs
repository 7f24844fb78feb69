//! `kinema convert`: each edit round trips, checked from outside against the positions of the
//! original (`kinema positions` on both files), and bad requests write nothing.

use crate::common;

use std::path::{Path, PathBuf};

use common::kinema;

fn out_dir(name: &str) -> PathBuf {
    common::out_dir("convert", name)
}

fn vendored(name: &str) -> String {
    common::file(&format!("corpus/{name}"))
        .unwrap_or_else(|| panic!("{name} is vendored"))
        .to_str()
        .unwrap()
        .to_owned()
}

fn convert(input: &str, output: &Path, extra: &[&str]) {
    let mut args = vec!["convert", input, "-o", output.to_str().unwrap()];
    args.extend_from_slice(extra);
    let result = kinema(&args);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
}

/// Positions per point of one frame, as `kinema positions` prints them.
fn positions(file: &str, frame: usize, mode: &str) -> Vec<[f32; 3]> {
    let output = kinema(&[
        "positions",
        file,
        "--frame",
        &frame.to_string(),
        "--translation",
        mode,
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout)
        .unwrap()
        .lines()
        .skip(1)
        .map(|row| {
            let fields: Vec<f32> = row
                .rsplitn(4, ',')
                .take(3)
                .map(|v| v.parse().unwrap())
                .collect();
            [fields[2], fields[1], fields[0]]
        })
        .collect()
}

fn frame_count(file: &str) -> u64 {
    let json: serde_json::Value =
        serde_json::from_slice(&kinema(&["info", "--json", file]).stdout).unwrap();
    json["frames"].as_u64().unwrap()
}

fn assert_close(a: &[[f32; 3]], b: &[[f32; 3]], tolerance: f32, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: point count");
    for (point, (p, q)) in a.iter().zip(b).enumerate() {
        for axis in 0..3 {
            assert!(
                (p[axis] - q[axis]).abs() <= tolerance,
                "{what}: point {point}: {p:?} vs {q:?}"
            );
        }
    }
}

#[test]
fn trim_keeps_exactly_the_range() {
    let input = vendored("cmu_12_01_walk_crlf.bvh");
    let out = out_dir("trim").join("walk.bvh");
    convert(&input, &out, &["--trim", "100..=159"]);
    let out = out.to_str().unwrap();
    assert_eq!(frame_count(out), 60);
    for k in [0, 31, 59] {
        assert_close(
            &positions(out, k, "auto"),
            &positions(&input, 100 + k, "auto"),
            1e-4,
            "trim",
        );
    }
}

#[test]
fn resampling_to_30_fps_shows_what_playback_shows_at_those_times() {
    // 120 fps: output frame k at 30 fps is source frame 4k.
    let input = vendored("cmu_12_01_walk_crlf.bvh");
    let out = out_dir("fps").join("walk30.bvh");
    convert(&input, &out, &["--fps", "30"]);
    let out = out.to_str().unwrap();
    let json: serde_json::Value =
        serde_json::from_slice(&kinema(&["info", "--json", out]).stdout).unwrap();
    assert!((json["fps"].as_f64().unwrap() - 30.0).abs() < 1e-3);
    assert_eq!(
        frame_count(out),
        131,
        "523 frames / 120 fps = 4.358 s: 131 frames at 30 fps"
    );
    for k in [0, 17, 130] {
        assert_close(
            &positions(out, k, "auto"),
            &positions(&input, 4 * k, "auto"),
            2e-3,
            "fps",
        );
    }
    // Between source frames too: 48 fps puts frame 1 at source frame 2.5.
    let between = out_dir("fps48").join("walk48.bvh");
    convert(&input, &between, &["--fps", "48", "--trim", "0..9"]);
    let a = positions(&input, 2, "auto");
    let b = positions(&input, 3, "auto");
    let mid: Vec<[f32; 3]> = a
        .iter()
        .zip(&b)
        .map(|(p, q)| [0, 1, 2].map(|i| (p[i] + q[i]) / 2.0))
        .collect();
    // Slerp and lerp at t = 0.5 of close frames: near the midpoint of the two poses.
    assert_close(
        &positions(between.to_str().unwrap(), 1, "auto"),
        &mid,
        0.05,
        "fps48",
    );
}

#[test]
fn units_and_scale_multiply_every_length() {
    let input = vendored("mixamo_freebvh_bvhpython.bvh");
    let metres = out_dir("units").join("metres.bvh");
    convert(&input, &metres, &["--units", "m"]);
    let original = positions(&input, 10, "auto");
    let scaled: Vec<[f32; 3]> = original.iter().map(|p| p.map(|v| v * 0.01)).collect();
    assert_close(
        &positions(metres.to_str().unwrap(), 10, "auto"),
        &scaled,
        1e-4,
        "units m",
    );
    let json: serde_json::Value =
        serde_json::from_slice(&kinema(&["info", "--json", metres.to_str().unwrap()]).stdout)
            .unwrap();
    assert_eq!(json["units_guess"], "m");
}

#[test]
fn up_y_stands_a_z_up_file_upright() {
    let input = vendored("bvh_anim_test_simple.bvh");
    let out = out_dir("up").join("simple_y.bvh");
    convert(&input, &out, &["--up", "y"]);
    // A quarter turn about X: (x, y, z) → (x, z, -y).
    let turned: Vec<[f32; 3]> = positions(&input, 1, "auto")
        .iter()
        .map(|&[x, y, z]| [x, z, -y])
        .collect();
    assert_close(
        &positions(out.to_str().unwrap(), 1, "auto"),
        &turned,
        1e-3,
        "up",
    );
    let json: serde_json::Value =
        serde_json::from_slice(&kinema(&["info", "--json", out.to_str().unwrap()]).stdout).unwrap();
    assert_eq!(json["up_axis_guess"], "y");
}

#[test]
fn translation_rewrites_deltas_as_whole_translations_and_back() {
    let input = vendored("synthetic_add_deltas.bvh");
    let dir = out_dir("translation");
    let replaced = dir.join("replaced.bvh");
    convert(&input, &replaced, &["--translation", "replace"]);
    let original = positions(&input, 2, "auto");
    assert_close(
        &positions(replaced.to_str().unwrap(), 2, "replace"),
        &original,
        1e-4,
        "replace",
    );
    let added = dir.join("added.bvh");
    convert(
        replaced.to_str().unwrap(),
        &added,
        &["--translation", "add"],
    );
    assert_close(
        &positions(added.to_str().unwrap(), 2, "add"),
        &original,
        1e-4,
        "add",
    );
}

#[test]
fn rename_changes_one_name_and_refuses_what_it_cannot_do() {
    let input = vendored("synthetic_add_deltas.bvh");
    let dir = out_dir("rename");
    let out = dir.join("renamed.bvh");
    convert(&input, &out, &["--rename", "Hips=Pelvis"]);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("ROOT Pelvis") && !text.contains("Hips"));
    for (bad, message) in [
        ("Nope=X", "no joint is named `Nope`"),
        ("Hips=Spine", "already named `Spine`"),
        ("Hips", "expected FROM=TO"),
    ] {
        let target = dir.join("bad.bvh");
        let result = kinema(&[
            "convert",
            &input,
            "-o",
            target.to_str().unwrap(),
            "--rename",
            bad,
        ]);
        assert_eq!(result.status.code(), Some(1), "{bad}");
        assert!(
            String::from_utf8_lossy(&result.stderr).contains(message),
            "{bad}"
        );
        assert!(!target.exists(), "nothing written for {bad}");
    }
}

#[test]
fn bad_requests_write_nothing() {
    let input = vendored("cmu_12_01_walk_crlf.bvh");
    let dir = out_dir("bad");
    let target = dir.join("out.bvh");
    let target = target.to_str().unwrap();
    for (args, code) in [
        (vec!["--trim", "5..5"], 2),
        (vec!["--trim", "0..99999"], 1),
        (vec!["--fps", "0"], 1),
        (vec!["--scale=-1"], 1),
        (vec!["--translation", "auto"], 1),
    ] {
        let mut all = vec!["convert", input.as_str(), "-o", target];
        all.extend(args.iter().copied());
        assert_eq!(kinema(&all).status.code(), Some(code), "{args:?}");
        assert!(!Path::new(target).exists(), "{args:?}");
    }
    let unwritable = "/nonexistent-dir/out.bvh";
    let result = kinema(&["convert", &input, "-o", unwritable]);
    assert_eq!(result.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&result.stderr).contains("cannot write"));
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "no temporary file left"
    );
}

/// Upside down, the way Azure Kinect and video trackers write Y: `--up -y` turns the file
/// half about X, `info` says `-y`, and `positions --up y` reads it back as the original.
#[test]
fn up_takes_a_sign_in_convert_info_and_positions() {
    let input = vendored("mixamo_freebvh_bvhpython.bvh");
    let out = out_dir("up_signed").join("upside_down.bvh");
    convert(&input, &out, &["--up", "-y"]);
    let out = out.to_str().unwrap();
    let original = positions(&input, 5, "auto");
    let upside_down: Vec<[f32; 3]> = original.iter().map(|&[x, y, z]| [x, -y, -z]).collect();
    assert_close(&positions(out, 5, "auto"), &upside_down, 1e-3, "-y");
    let json: serde_json::Value =
        serde_json::from_slice(&kinema(&["info", "--json", out]).stdout).unwrap();
    assert_eq!(json["up_axis_guess"], "-y");
    let stood_up = kinema(&["positions", out, "--frame", "5", "--up", "y"]);
    assert!(stood_up.status.success());
    let stood_up = kinema(&[
        "positions",
        out,
        "--frame",
        "5",
        "--up=y",
        "--format",
        "json",
    ]);
    let json: serde_json::Value = serde_json::from_slice(&stood_up.stdout).unwrap();
    let points: Vec<[f32; 3]> =
        serde_json::from_value(json["frames"][0]["positions"].clone()).unwrap();
    assert_close(&points, &original, 1e-3, "positions --up y");
    for (axis, up_index) in [("x", 0), ("-z", 2)] {
        let turned = kinema(&[
            "positions",
            &input,
            "--frame",
            "5",
            "--up",
            axis,
            "--format",
            "json",
        ]);
        let json: serde_json::Value = serde_json::from_slice(&turned.stdout).unwrap();
        let points: Vec<[f32; 3]> =
            serde_json::from_value(json["frames"][0]["positions"].clone()).unwrap();
        let sign = if axis.starts_with('-') { -1.0 } else { 1.0 };
        // Heights (original Y) come out along the axis asked for.
        for (point, turned) in original.iter().zip(&points) {
            assert!(
                (turned[up_index] * sign - point[1]).abs() < 1e-3,
                "--up {axis}"
            );
        }
    }
    let refused = kinema(&["convert", &input, "-o", out, "--up", "w"]);
    assert!(!refused.status.success());
    assert!(
        String::from_utf8_lossy(&refused.stderr).contains("x, -x, y, -y, z, -z"),
        "{}",
        String::from_utf8_lossy(&refused.stderr)
    );
}
