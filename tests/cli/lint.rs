//! `kinema lint` finds glitches injected into a real capture at the frames they were put, and
//! stays quiet where there are none.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{column, with_values};
use kinema_bvh::Bvh;

fn kinema(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kinema"))
        .args(args)
        .output()
        .unwrap()
}

fn walk() -> PathBuf {
    common::file("corpus/cmu_12_01_walk_crlf.bvh").expect("vendored")
}

/// The findings `kinema lint --json` gives for `path`: (frame, joint, kind).
fn findings(path: &Path) -> (Option<i32>, Vec<(u64, String, String)>) {
    let output = kinema(&["lint", "--json", path.to_str().unwrap()]);
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let list = json
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            for key in ["frame", "time", "joint", "kind", "detail"] {
                assert!(f.get(key).is_some(), "{key} in {f}");
            }
            (
                f["frame"].as_u64().unwrap(),
                f["joint"].as_str().unwrap().to_owned(),
                f["kind"].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    (output.status.code(), list)
}

fn save(bvh: &Bvh, name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("lint");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, kinema_bvh::to_string(bvh).unwrap()).unwrap();
    path
}

fn has(list: &[(u64, String, String)], frame: u64, joint: &str, kind: &str) -> bool {
    list.iter()
        .any(|(f, j, k)| *f == frame && (joint.is_empty() || j == joint) && k == kind)
}

#[test]
fn injected_glitches_are_found_at_their_frames() {
    let original = kinema_bvh::load(walk()).unwrap();
    let flip = column(&original, "LeftArm", "Zrotation");
    let root_x = column(&original, "Hips", "Xposition");
    let root_y = column(&original, "Hips", "Yposition");
    let glitched = with_values(&original, |values, channels| {
        // A 180° flip of one joint on one frame.
        values[200 * channels + flip] += 180.0;
        // A frozen run: frames 300..340 repeat frame 300.
        let held = values[300 * channels..301 * channels].to_vec();
        for frame in 301..340 {
            values[frame * channels..(frame + 1) * channels].copy_from_slice(&held);
        }
        // A root pop on frame 400.
        values[400 * channels + root_x] += 8.0;
        // The figure sinks under the floor around frame 460, smoothly.
        for frame in 445..476 {
            let bump = ((frame - 445) as f32 / 30.0 * std::f32::consts::PI).sin();
            values[frame * channels + root_y] -= 6.0 * bump;
        }
    });
    let path = save(&glitched, "walk_glitched.bvh");
    let (code, list) = findings(&path);
    assert_eq!(code, Some(1), "error-class findings make lint exit 1");
    assert!(has(&list, 200, "LeftArm", "rotation-pop"), "{list:?}");
    assert!(has(&list, 300, "", "frozen"), "{list:?}");
    assert!(has(&list, 400, "Hips", "root-pop"), "{list:?}");
    assert!(
        list.iter()
            .any(|(f, _, k)| k == "below-floor" && (445..=462).contains(f)),
        "{list:?}"
    );
    // The text form says the same, one line per finding.
    let text = String::from_utf8(kinema(&["lint", path.to_str().unwrap()]).stdout).unwrap();
    assert!(
        text.lines().any(|l| l
            .ends_with("LeftArm: rotation-pop: turns 180° from the previous frame")
            && l.contains(": frame 200 (1.667 s): ")),
        "{text}"
    );
    assert_eq!(text.lines().count(), list.len());
}

#[test]
fn the_untouched_capture_has_no_injected_kinds() {
    let (_, list) = findings(&walk());
    // What the clean take has (frame 1 of this CMU export is a different pose; see docs/cli.md, lint).
    assert!(
        !list
            .iter()
            .any(|(_, _, k)| k == "frozen" || k == "root-pop"),
        "{list:?}"
    );
    assert!(
        list.len() <= 8,
        "a clean take does not drown in findings: {list:?}"
    );
}

#[test]
fn a_motionless_file_has_nothing_to_report() {
    let path = common::file("corpus/bvhio_bar_truncated.bvh").expect("vendored");
    let output = kinema(&["lint", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0));
    assert!(output.stdout.is_empty());
}

#[test]
fn a_short_freeze_inside_a_walk_is_found() {
    let original = kinema_bvh::load(walk()).unwrap();
    // 12 identical rows at 120 fps: a 0.1 s dropout mid-stride.
    let glitched = with_values(&original, |values, channels| {
        let held = values[100 * channels..101 * channels].to_vec();
        for frame in 101..112 {
            values[frame * channels..(frame + 1) * channels].copy_from_slice(&held);
        }
    });
    let (_, list) = findings(&save(&glitched, "walk_short_freeze.bvh"));
    assert!(has(&list, 100, "", "frozen"), "{list:?}");
    assert_eq!(
        list.iter().filter(|(_, _, k)| k == "frozen").count(),
        1,
        "{list:?}"
    );
}

#[test]
fn a_hold_in_a_still_pose_is_not_a_freeze() {
    let original = kinema_bvh::load(walk()).unwrap();
    // The walk's first pose, standing with a mocap tremor (hundredths of a degree and of a
    // unit), and in the middle half a second of identical rows: the same hold as a dropout,
    // but nothing around it moves.
    let still = with_values(&original, |values, channels| {
        let pose = values[..channels].to_vec();
        for frame in 0..values.len() / channels {
            for (column, value) in values[frame * channels..(frame + 1) * channels]
                .iter_mut()
                .enumerate()
            {
                let held = (200..260).contains(&frame);
                let phase = if held { 200 } else { frame };
                *value = pose[column] + 0.01 * (phase as f32 * 1.7 + column as f32).sin();
            }
        }
    });
    let (_, list) = findings(&save(&still, "still_hold.bvh"));
    assert!(
        !list.iter().any(|(_, _, k)| k == "frozen"),
        "a still pose held is no dropout: {list:?}"
    );
    // The same rows held inside the walk are one.
    let held_in_walk = with_values(&original, |values, channels| {
        let held = values[200 * channels..201 * channels].to_vec();
        for frame in 201..260 {
            values[frame * channels..(frame + 1) * channels].copy_from_slice(&held);
        }
    });
    let (_, list) = findings(&save(&held_in_walk, "walk_hold.bvh"));
    assert!(has(&list, 200, "", "frozen"), "{list:?}");
}
