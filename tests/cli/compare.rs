//! `kinema compare`: a file against itself is 0; against a copy with one joint's rotation
//! changed, only that joint's subtree has error; the numbers equal an independent computation
//! from `kinema positions`.

use crate::common;

use std::collections::HashMap;
use std::path::PathBuf;

use kinema_bvh::{Bvh, Motion};

use common::kinema;

fn walk() -> String {
    common::file("corpus/cmu_12_01_walk_crlf.bvh")
        .expect("vendored")
        .to_str()
        .unwrap()
        .to_owned()
}

fn json(args: &[&str]) -> serde_json::Value {
    let output = kinema(args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).unwrap()
}

/// The walk with `LeftArm`'s Z rotation turned 30° further on every frame.
fn bent_copy() -> String {
    let bvh = kinema_bvh::load(walk()).unwrap();
    let column = bvh
        .skeleton()
        .joints()
        .iter()
        .find(|j| j.name() == "LeftArm")
        .unwrap()
        .channels()
        .iter()
        .find(|c| c.kind().name() == "Zrotation")
        .unwrap()
        .motion_index();
    let motion = bvh.motion();
    let mut values = motion.values().to_vec();
    for frame in 0..motion.frame_count() {
        values[frame * motion.channel_count() + column] += 30.0;
    }
    let bent = Bvh::new(
        bvh.skeleton().clone(),
        Motion::new(
            motion.frame_time(),
            motion.frame_count(),
            motion.channel_count(),
            values,
        )
        .unwrap(),
    )
    .unwrap();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("compare");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bent.bvh");
    // Tests run in parallel and each makes this file: written aside and renamed, so none
    // ever reads it half written by another.
    let aside = dir.join(format!("bent.{:?}.tmp", std::thread::current().id()));
    std::fs::write(&aside, kinema_bvh::to_string(&bent).unwrap()).unwrap();
    std::fs::rename(&aside, &path).unwrap();
    path.to_str().unwrap().to_owned()
}

#[test]
fn a_file_against_itself_is_zero() {
    let report = json(&["compare", &walk(), &walk(), "--json"]);
    assert_eq!(report["mean"], 0.0);
    assert_eq!(report["max"], 0.0);
    assert_eq!(report["per_frame"].as_array().unwrap().len(), 524);
    assert!(
        report["per_joint"]
            .as_object()
            .unwrap()
            .values()
            .all(|v| v == 0.0)
    );
}

#[test]
fn one_changed_joint_moves_only_its_subtree() {
    let report = json(&["compare", &walk(), &bent_copy(), "--json"]);
    let subtree = [
        "LeftForeArm",
        "LeftHand",
        "LeftFingerBase",
        "LeftHandIndex1",
        "LThumb",
        "LeftHandIndex1_End",
        "LThumb_End",
    ];
    for (name, mean) in report["per_joint"].as_object().unwrap() {
        let mean = mean.as_f64().unwrap();
        if subtree.contains(&name.as_str()) {
            assert!(mean > 0.1, "{name} is below LeftArm and moved: {mean}");
        } else {
            assert!(mean < 1e-4, "{name} is not below LeftArm: {mean}");
        }
    }
    assert!(report["mean"].as_f64().unwrap() > 0.0);
}

/// `frame → (joint → position)` from `kinema positions --all`.
fn positions(file: &str) -> HashMap<u64, HashMap<String, [f64; 3]>> {
    let output = kinema(&["positions", file, "--all"]);
    let mut frames: HashMap<u64, HashMap<String, [f64; 3]>> = HashMap::new();
    for row in String::from_utf8(output.stdout).unwrap().lines().skip(1) {
        let fields: Vec<&str> = row.split(',').collect();
        let frame: u64 = fields[0].parse().unwrap();
        let xyz = [2, 3, 4].map(|i| fields[i].parse::<f64>().unwrap());
        frames
            .entry(frame)
            .or_default()
            .insert(fields[1].to_owned(), xyz);
    }
    frames
}

#[test]
fn mpjpe_equals_an_independent_computation_from_positions() {
    let bent = bent_copy();
    let (a, b) = (positions(&walk()), positions(&bent));
    let csv = String::from_utf8(kinema(&["compare", &walk(), &bent, "--csv"]).stdout).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("frame,time,mpjpe"));
    let mut rows = 0;
    for line in lines {
        let fields: Vec<&str> = line.split(',').collect();
        let frame: u64 = fields[0].parse().unwrap();
        let reported: f64 = fields[2].parse().unwrap();
        let (pa, pb) = (&a[&frame], &b[&frame]);
        let expected = pa
            .iter()
            .map(|(name, p)| {
                let q = pb[name];
                ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
            })
            .sum::<f64>()
            / pa.len() as f64;
        assert!(
            (reported - expected).abs() < 1e-4,
            "frame {frame}: {reported} vs {expected}"
        );
        rows += 1;
    }
    assert_eq!(rows, 524);
}

#[test]
fn skeletons_with_no_common_joint_are_refused_with_a_reason() {
    let other = common::file("corpus/bvh_anim_test_simple.bvh").unwrap();
    let output = kinema(&["compare", &walk(), other.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("share no joint names"));
}

#[test]
fn auto_offset_finds_where_a_trimmed_copy_starts() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("compare");
    std::fs::create_dir_all(&dir).unwrap();
    let trimmed = dir.join("trimmed.bvh");
    let output = kinema(&[
        "convert",
        &walk(),
        "-o",
        trimmed.to_str().unwrap(),
        "--trim",
        "24..144",
    ]);
    assert!(output.status.success());
    let report = json(&[
        "compare",
        &walk(),
        trimmed.to_str().unwrap(),
        "--offset",
        "auto",
        "--json",
    ]);
    // 24 frames at 120 fps.
    assert!(
        (report["offset"].as_f64().unwrap() - 0.2).abs() < 1e-3,
        "{}",
        report["offset"]
    );
    assert!(report["mean"].as_f64().unwrap() < 1e-4);
}
