//! FK against values worked out by hand (docs/fk.md).

use super::*;
use glam::{DMat3, DVec3};

fn evaluator(text: &str, mode: TranslationMode) -> PoseEvaluator {
    let bvh = kinema_bvh::parse(text.as_bytes()).expect("test BVH parses");
    PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode).expect("rig builds")
}

fn positions_at(evaluator: &PoseEvaluator, frame: usize) -> Vec<Vec3> {
    let mut pose = evaluator.new_pose();
    evaluator.evaluate_frame(frame, &mut pose);
    pose.positions().collect()
}

fn assert_close(got: Vec3, expected: DVec3, what: &str) {
    let error = (got.as_dvec3() - expected).length();
    assert!(
        error < 1e-4,
        "{what}: got {got}, expected {expected} (error {error})"
    );
}

fn rotation(axis: char, degrees: f64) -> DMat3 {
    let (s, c) = degrees.to_radians().sin_cos();
    match axis {
        'X' => DMat3::from_cols(
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, c, s),
            DVec3::new(0.0, -s, c),
        ),
        'Y' => DMat3::from_cols(
            DVec3::new(c, 0.0, -s),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(s, 0.0, c),
        ),
        'Z' => DMat3::from_cols(
            DVec3::new(c, s, 0.0),
            DVec3::new(-s, c, 0.0),
            DVec3::new(0.0, 0.0, 1.0),
        ),
        _ => unreachable!(),
    }
}

#[test]
fn two_link_arm_matches_the_lecture() {
    let (l1, l2) = (2.0, 1.5);
    let text = format!(
        "HIERARCHY\nROOT Shoulder\n{{\n OFFSET 0 0 0\n CHANNELS 1 Zrotation\n JOINT Elbow\n {{\n  OFFSET {l1} 0 0\n  CHANNELS 1 Zrotation\n  End Site\n  {{\n   OFFSET {l2} 0 0\n  }}\n }}\n}}\nMOTION\nFrames: 3\nFrame Time: 0.1\n0 0\n30 45\n-120 200\n"
    );
    let evaluator = evaluator(&text, TranslationMode::Replace);
    for (frame, (t1, t2)) in [(0.0f64, 0.0f64), (30.0, 45.0), (-120.0, 200.0)]
        .into_iter()
        .enumerate()
    {
        let (t1, t12) = (t1.to_radians(), (t1 + t2).to_radians());
        let positions = positions_at(&evaluator, frame);
        let elbow = DVec3::new(l1 * t1.cos(), l1 * t1.sin(), 0.0);
        let hand = elbow + DVec3::new(l2 * t12.cos(), l2 * t12.sin(), 0.0);
        assert_close(positions[1], elbow, "elbow");
        assert_close(positions[2], hand, "hand");
    }
}

#[test]
fn all_six_rotation_orders_multiply_in_listed_order() {
    let angles = [25.0, -40.0, 70.0];
    for order in ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"] {
        let channels: Vec<String> = order
            .chars()
            .map(|axis| format!("{axis}rotation"))
            .collect();
        let text = format!(
            "HIERARCHY\nROOT R\n{{\n OFFSET 0 0 0\n CHANNELS 3 {}\n End Site\n {{\n  OFFSET 1 2 3\n }}\n}}\nMOTION\nFrames: 1\nFrame Time: 0.1\n{} {} {}\n",
            channels.join(" "),
            angles[0],
            angles[1],
            angles[2]
        );
        let axes: Vec<char> = order.chars().collect();
        let matrix = rotation(axes[0], angles[0])
            * rotation(axes[1], angles[1])
            * rotation(axes[2], angles[2]);
        let expected = matrix * DVec3::new(1.0, 2.0, 3.0);
        let positions = positions_at(&evaluator(&text, TranslationMode::Replace), 0);
        assert_close(positions[1], expected, order);
    }
}

#[test]
fn rotations_listed_before_positions_still_translate_first() {
    let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 5 5 5\n CHANNELS 6 Zrotation Xrotation Yrotation Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n90 0 0 10 20 30\n";
    let positions = positions_at(&evaluator(text, TranslationMode::Replace), 0);
    assert_close(
        positions[0],
        DVec3::new(10.0, 20.0, 30.0),
        "root replaces OFFSET",
    );
    // Z by 90°: local +Y points along world -X.
    assert_close(positions[1], DVec3::new(9.0, 20.0, 30.0), "end site");
}

const SIX_CHANNEL_CHILD: &str = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n JOINT Spine\n {\n  OFFSET 0 10 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 5 0\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 0 10 0 0 0 90\n";

#[test]
fn six_channel_child_replaces_offset_by_default() {
    let positions = positions_at(&evaluator(SIX_CHANNEL_CHILD, TranslationMode::Replace), 0);
    assert_close(positions[1], DVec3::new(1.0, 12.0, 3.0), "spine");
    assert_close(
        positions[2],
        DVec3::new(1.0, 17.0, 3.0),
        "spine end (Y rotation keeps +Y)",
    );
}

#[test]
fn six_channel_child_adds_offset_in_add_mode() {
    let mut evaluator = evaluator(SIX_CHANNEL_CHILD, TranslationMode::Add);
    let positions = positions_at(&evaluator, 0);
    assert_close(positions[1], DVec3::new(1.0, 22.0, 3.0), "spine");
    evaluator.set_translation_mode(TranslationMode::Replace);
    assert_close(
        positions_at(&evaluator, 0)[1],
        DVec3::new(1.0, 12.0, 3.0),
        "after toggling back",
    );
}

#[test]
fn auto_mode_picks_the_rule_each_joint_shows() {
    // Spine's channels (0 10 0 … then 0 10.2 0) repeat its OFFSET: replace.
    let repeated = SIX_CHANNEL_CHILD.replace(
        "Frames: 1\nFrame Time: 0.1\n1 2 3 0 10 0 0 0 90\n",
        "Frames: 2\nFrame Time: 0.1\n1 2 3 0 10 0 0 0 90\n1 2 3 0 10.2 0 0 0 90\n",
    );
    let replacing = evaluator(&repeated, TranslationMode::Auto);
    assert_close(
        positions_at(&replacing, 0)[1],
        DVec3::new(1.0, 12.0, 3.0),
        "replace",
    );
    // Deltas near zero (MakeHuman's convention): added to OFFSET.
    let deltas = SIX_CHANNEL_CHILD.replace("1 2 3 0 10 0 0 0 90", "1 2 3 0.01 -0.02 0 0 0 90");
    let adding = evaluator(&deltas, TranslationMode::Auto);
    assert_close(
        positions_at(&adding, 0)[1],
        DVec3::new(1.01, 11.98, 3.0),
        "add",
    );
    let rules: Vec<_> = adding
        .rig()
        .translation_rules(TranslationMode::Auto)
        .collect();
    // Hips has OFFSET 0: indistinguishable, so replace.
    assert_eq!(
        rules,
        [(0, TranslationRule::Replace), (1, TranslationRule::Add)]
    );
}

#[test]
fn partial_position_channels_take_missing_axes_from_offset() {
    let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 7 8 9\n CHANNELS 1 Yposition\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n100\n";
    assert_close(
        positions_at(&evaluator(text, TranslationMode::Replace), 0)[0],
        DVec3::new(7.0, 100.0, 9.0),
        "replace",
    );
    assert_close(
        positions_at(&evaluator(text, TranslationMode::Add), 0)[0],
        DVec3::new(7.0, 108.0, 9.0),
        "add",
    );
}

#[test]
fn two_roots_are_two_trees_reading_channels_in_file_order() {
    let text = "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nROOT B\n{\n OFFSET 0 0 0\n CHANNELS 4 Xposition Yposition Zposition Zrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 0 0 5 0 0 -90\n";
    let evaluator = evaluator(text, TranslationMode::Replace);
    assert_eq!(evaluator.rig().point_names(), ["A", "B", "A_End", "B_End"]);
    let positions = positions_at(&evaluator, 0);
    assert_close(positions[0], DVec3::new(1.0, 0.0, 0.0), "A");
    assert_close(positions[1], DVec3::new(5.0, 0.0, 0.0), "B");
    assert_close(positions[2], DVec3::new(1.0, 1.0, 0.0), "A_End");
    assert_close(
        positions[3],
        DVec3::new(6.0, 0.0, 0.0),
        "B_End rotated by -90° about Z",
    );
}

#[test]
fn several_end_sites_under_one_joint_are_numbered() {
    let text = "HIERARCHY\nROOT Hand\n{\n OFFSET 0 0 0\n CHANNELS 0\n End Site\n {\n  OFFSET 1 0 0\n }\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n\n";
    let evaluator = evaluator(text, TranslationMode::Replace);
    assert_eq!(
        evaluator.rig().point_names(),
        ["Hand", "Hand_End", "Hand_End2"]
    );
    let positions = positions_at(&evaluator, 0);
    assert_close(positions[2], DVec3::new(0.0, 1.0, 0.0), "second end site");
}

const SWING: &str = "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 4 Xposition Yposition Zposition Zrotation\n End Site\n {\n  OFFSET 1 0 0\n }\n}\nMOTION\nFrames: 3\nFrame Time: 0.5\n0 0 0 0\n10 0 0 90\n20 0 0 90\n";

#[test]
fn between_frames_rotations_slerp_and_translations_lerp() {
    let evaluator = evaluator(SWING, TranslationMode::Replace);
    let mut pose = evaluator.new_pose();
    evaluator.evaluate_time(0.25, Wrap::Clamp, Sampling::Interpolate, &mut pose);
    let half = 45f64.to_radians();
    assert_close(pose.position(0), DVec3::new(5.0, 0.0, 0.0), "lerped root");
    assert_close(
        pose.position(1),
        DVec3::new(5.0 + half.cos(), half.sin(), 0.0),
        "slerped tip",
    );
    evaluator.evaluate_time(0.25, Wrap::Clamp, Sampling::Nearest, &mut pose);
    assert_close(
        pose.position(0),
        DVec3::new(10.0, 0.0, 0.0),
        "nearest frame rounds half up",
    );
}

#[test]
fn time_clamps_or_loops() {
    let evaluator = evaluator(SWING, TranslationMode::Replace);
    assert_eq!(evaluator.duration(), 1.0);
    let clamped = evaluator.frame_position(7.0, Wrap::Clamp);
    assert_eq!((clamped.frame, clamped.blend), (2, 0.0));
    let looped = evaluator.frame_position(1.25, Wrap::Loop);
    assert_eq!((looped.frame, looped.next), (0, 1));
    assert!((looped.blend - 0.5).abs() < 1e-6);
    let before = evaluator.frame_position(-0.25, Wrap::Loop);
    assert_eq!(before.frame, 1);
}

#[test]
fn a_skeleton_without_frames_evaluates_its_rest_pose() {
    let text = "HIERARCHY\nROOT R\n{\n OFFSET 1 2 3\n CHANNELS 3 Zrotation Xrotation Yrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n";
    let evaluator = evaluator(text, TranslationMode::Replace);
    let mut pose = evaluator.new_pose();
    evaluator.evaluate_time(3.0, Wrap::Loop, Sampling::Interpolate, &mut pose);
    assert_close(
        pose.position(1),
        DVec3::new(1.0, 3.0, 3.0),
        "end site of the rest pose",
    );
}
