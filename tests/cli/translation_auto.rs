//! `--translation auto` (the default) on real files: MakeHuman's deltas are added, every
//! other exporter's repeated OFFSETs replace, and `kinema info` says which joint does which.

use crate::common;

use std::path::Path;
use std::process::Command;

use kinema::pose::{PoseEvaluator, TranslationMode, TranslationRule};

fn evaluator(path: &Path, mode: TranslationMode) -> PoseEvaluator {
    let bvh = kinema_bvh::load(path).unwrap();
    PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode).unwrap()
}

/// The worst ratio, over every point with a non-zero OFFSET, of the drawn bone length at
/// frame 0 to the OFFSET's length, as |ratio - 1|, and the point it happens at.
fn worst_bone_length_error(path: &Path, mode: TranslationMode) -> (f32, String) {
    let bvh = kinema_bvh::load(path).unwrap();
    let evaluator = PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode).unwrap();
    let rig = evaluator.rig();
    let mut pose = evaluator.new_pose();
    evaluator.evaluate_frame(0, &mut pose);
    let offsets: Vec<[f32; 3]> = bvh
        .skeleton()
        .joints()
        .iter()
        .map(|joint| joint.offset())
        .chain(bvh.skeleton().end_sites().iter().map(|site| site.offset()))
        .collect();
    let longest = offsets
        .iter()
        .map(|offset| glam::Vec3::from(*offset).length())
        .fold(0.0, f32::max);
    let mut worst = (0.0f32, String::new());
    for (point, offset) in offsets.iter().enumerate() {
        let Some(parent) = rig.parent(point) else {
            continue;
        };
        let expected = glam::Vec3::from(*offset).length();
        if expected < 1e-3 * longest {
            continue;
        }
        let drawn = pose.position(point).distance(pose.position(parent));
        let error = (drawn / expected - 1.0).abs();
        if error > worst.0 {
            worst = (error, rig.point_names()[point].clone());
        }
    }
    worst
}

#[test]
fn makehuman_t_pose_keeps_every_bone_within_1_percent_of_its_offset() {
    let path = common::require_file!("wild/makehuman_tpose_mixed_3_6ch.bvh");
    let (error, point) = worst_bone_length_error(&path, TranslationMode::Auto);
    assert!(
        error < 0.01,
        "auto: {point} is off by {:.2}%",
        error * 100.0
    );
    // Replacing is the spiky mess the issue shows: the test can tell the two apart.
    let (error, point) = worst_bone_length_error(&path, TranslationMode::Replace);
    assert!(
        error > 0.5,
        "replace should collapse bones; worst {point} {error}"
    );
}

#[test]
fn deltas_near_zero_are_added_and_repeated_offsets_replace() {
    let path = common::file("corpus/synthetic_add_deltas.bvh").expect("vendored");
    let evaluator = evaluator(&path, TranslationMode::Auto);
    let rig = evaluator.rig();
    let rules: Vec<(String, TranslationRule)> = rig
        .translation_rules(TranslationMode::Auto)
        .map(|(joint, rule)| (rig.point_names()[joint].clone(), rule))
        .collect();
    assert_eq!(rules[0], ("Hips".to_owned(), TranslationRule::Replace));
    assert!(
        rules[1..]
            .iter()
            .all(|(_, rule)| *rule == TranslationRule::Add),
        "{rules:?}"
    );
    let (error, point) = worst_bone_length_error(&path, TranslationMode::Auto);
    assert!(error < 0.01, "{point}: {error}");
    let (error, _) = worst_bone_length_error(&path, TranslationMode::Replace);
    assert!(error > 0.5, "replace collapses the deltas' bones: {error}");
}

/// Files whose six-channel joints repeat OFFSET (Bandai-Namco, Truebones, Mixamo
/// conversions) and every other file of the first corpus: auto must replace everywhere, so
/// that they look exactly as they did (their golden images are unchanged).
#[test]
fn auto_replaces_on_every_file_but_makehuman_and_the_synthetic_deltas() {
    let adds_expected = [
        "makehuman_tpose_mixed_3_6ch.bvh",
        "synthetic_add_deltas.bvh",
    ];
    for path in common::valid_files() {
        let name = common::file_name(&path);
        let evaluator = evaluator(&path, TranslationMode::Auto);
        let rig = evaluator.rig();
        let added: Vec<&str> = rig
            .translation_rules(TranslationMode::Auto)
            .filter(|(_, rule)| *rule == TranslationRule::Add)
            .map(|(joint, _)| rig.point_names()[joint].as_str())
            .collect();
        if adds_expected.contains(&name.as_str()) {
            assert!(!added.is_empty(), "{name}: nothing added");
        } else {
            assert!(added.is_empty(), "{name}: auto adds on {added:?}");
        }
    }
}

#[test]
fn info_says_which_joints_replace_and_which_add() {
    let path = common::file("corpus/synthetic_add_deltas.bvh").expect("vendored");
    let output = Command::new(env!("CARGO_BIN_EXE_kinema"))
        .args(["info", "--json", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(output.status.success());
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(json["translation"]["mode"], "auto");
    assert_eq!(json["translation"]["replace"], serde_json::json!(["Hips"]));
    assert_eq!(json["translation"]["add"].as_array().unwrap().len(), 7);

    let output = Command::new(env!("CARGO_BIN_EXE_kinema"))
        .args(["info", path.to_str().unwrap(), "--translation", "replace"])
        .output()
        .unwrap();
    let text = String::from_utf8(output.stdout).unwrap();
    assert!(
        text.contains(
            "translation: replace (replace: 8 joints (Hips, Spine, LeftUpLeg, LeftLeg, …))"
        ),
        "{text}"
    );
}

#[test]
fn world_space_position_channels_are_warned_about() {
    let path = common::require_file!("corpus/cmu_new2_motorcycle.bvh");
    let output = Command::new(env!("CARGO_BIN_EXE_kinema"))
        .args(["info", "--json", path.to_str().unwrap()])
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let warnings: Vec<&str> = json["motion_warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|warning| warning.as_str().unwrap())
        .collect();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings[0].starts_with("`thorax`: its position channels follow the root `pelvis`'s"));
    assert!(warnings[1].starts_with("`head`:"));
}
