//! Compare in the viewer through egui_kittest: the error curve, heat colours, worst joints,
//! the three layouts (two views drawn by FK on the GPU too), and files of different units
//! matched in size.

use crate::common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use kinema::motion_file::MotionFile;
use kinema::stage::PosedFigures;

use kinema::viewer::Viewer;

use common::ui::{click_at, gpu_views_match_cpu, harness, open_together, rendered_harness};

#[test]
#[allow(
    clippy::too_many_lines,
    reason = "one story through the compare panel, step by step"
)]
fn compare_shows_the_error_curve_heat_and_worst_joints_of_the_changed_subtree() {
    let path = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let original = kinema_bvh::load(&path).unwrap();
    let elbow = common::column(&original, "LeftElbow", "Zrotation");
    let changed = common::with_values(&original, |values, channels| {
        for row in values.chunks_mut(channels) {
            row[elbow] += 30.0;
        }
    });
    let mut harness = harness(Viewer::new(
        vec![
            MotionFile::new(None, "captured.bvh".into(), original),
            MotionFile::new(None, "changed.bvh".into(), changed),
        ],
        1,
    ));
    // Tall enough for the whole side panel: the error curve is clicked where it is drawn.
    harness.set_size(egui::vec2(1100.0, 1500.0));
    harness.run_steps(2);
    harness.get_by_label("Pause").click();
    // accesskit's click: the side panel may have scrolled the checkbox out of the window.
    harness.get_by_label("Compare B with A").click_accesskit();
    harness.run_steps(3);
    let state = harness.state();
    assert!(state.compare().enabled, "the checkbox turns compare on");
    let result = state.compare().result().unwrap().as_ref().unwrap();
    // Only the elbow's subtree moved: the elbow itself stays where it was.
    let rig = state.stage().characters[0].evaluator.rig();
    let elbow_point = rig
        .point_names()
        .iter()
        .position(|n| n == "LeftElbow")
        .unwrap();
    let below_elbow = |mut point: usize| {
        while let Some(parent) = rig.parent(point) {
            if parent == elbow_point {
                return true;
            }
            point = parent;
        }
        false
    };
    for ((a, _, name), &error) in result.matched.iter().zip(&result.per_joint) {
        assert_eq!(error > 1e-3, below_elbow(*a), "{name}: {error}");
    }
    assert!(result.mean > 0.0 && result.per_frame.len() == 125);
    // The numbers, the worst joint, the curve and the heat are shown.
    harness.get_by_label_contains("MPJPE mean");
    let worst = result
        .matched
        .iter()
        .zip(&result.per_joint)
        .max_by(|x, y| x.1.total_cmp(y.1))
        .unwrap()
        .0
        .2
        .clone();
    harness.get_by_label_contains(&format!("{worst}: "));
    let heat = state.stage().characters[1]
        .joint_colors
        .clone()
        .expect("heat on B");
    let b_rig = state.stage().characters[1].evaluator.rig();
    let shoulder = b_rig
        .point_names()
        .iter()
        .position(|n| n == "LeftShoulder")
        .unwrap();
    let wrist = b_rig
        .point_names()
        .iter()
        .position(|n| n == "LeftWrist")
        .unwrap();
    assert_ne!(
        heat[shoulder], heat[wrist],
        "the wrist is hotter than the shoulder"
    );
    assert!(
        state.stage().characters[0].joint_colors.is_none(),
        "A keeps its colours"
    );
    harness.get_by_label_contains("MPJPE mean").scroll_to_me();
    harness.run_steps(3);
    let state = harness.state();
    let plot = state.compare().plot_rect.expect("the error curve is drawn");
    let duration = state.clock().duration();
    let at = egui::pos2(plot.left() + plot.width() * 0.6, plot.center().y);
    click_at(&mut harness, at);
    let time = harness.state().clock().time();
    assert!(
        (time - duration * 0.6).abs() < duration * 0.02,
        "seeked to {time}"
    );
    // Overlay stands B where A stands.
    harness.get_by_label("Overlay").click_accesskit();
    harness.run_steps(2);
    let state = harness.state();
    assert_eq!(
        state.stage().characters[0].placement,
        state.stage().characters[1].placement
    );
    let (a, b) = (state.pose_positions(0), state.pose_positions(1));
    assert!(
        (a[0] - b[0]).length() < 1e-4,
        "the roots coincide: {} {}",
        a[0],
        b[0]
    );
    // The offset moves what is drawn, not only the numbers: B shows A's time − offset.
    harness.state_mut().compare_mut().offset = 0.5;
    harness.run_steps(2);
    let state = harness.state();
    let time = state.clock().time();
    let a = &state.stage().characters[0];
    let (mut pose, mut earlier) = (a.evaluator.new_pose(), Vec::new());
    let sampling = state.clock().sampling;
    a.display_positions(
        time - 0.5,
        state.clock().wrap(),
        sampling,
        &mut pose,
        &mut earlier,
    );
    let b_root = state.pose_positions(1)[0];
    assert!(
        (earlier[0] - b_root).length() < 1e-4,
        "{} vs {b_root}",
        earlier[0]
    );
    harness.state_mut().compare_mut().offset = 0.0;
    harness.run_steps(2);
    harness.get_by_label("Beside").click_accesskit();
    harness.run_steps(2);
    assert_ne!(
        harness.state().stage().characters[0].placement,
        harness.state().stage().characters[1].placement,
        "side by side again"
    );
    // Two views: A alone on the left, B alone on the right, seen alike, one timeline.
    harness.get_by_label("Two views").click_accesskit();
    harness.run_steps(2);
    let state = harness.state();
    assert_eq!(state.panes().len(), 2, "a second view");
    let second = state.panes()[1].rect;
    assert!(state.viewport().right() <= second.left() && state.viewport().width() > 100.0);
    let count = |draw: &kinema::render::DrawData| -> usize {
        draw.joints.iter().map(|part| part.len()).sum()
    };
    let joints = state.stage().characters[0].evaluator.rig().joint_count();
    let (first, _) = state.pane_draw_data(0, PosedFigures::Cpu, 1.0);
    let (second_draw, _) = state.pane_draw_data(1, PosedFigures::Cpu, 1.0);
    assert_eq!(count(&first), joints, "A alone in the first view");
    assert_eq!(count(&second_draw), joints, "B alone in the second");
    let a_root = first.joints[0][0];
    let b_root = second_draw.joints[0][0];
    assert_ne!(a_root.color, b_root.color, "B's, not A's (its heat colour)");
    // B's root lands where A's does in its own view: the same camera, moved by B's place.
    let project = |clip: glam::Mat4, instance: &kinema::render::MeshInstance| {
        let [x, y, z] = [0, 1, 2].map(|row| instance.rows[row][3]);
        let p = clip * glam::Vec4::new(x, y, z, 1.0);
        glam::Vec2::new(p.x / p.w, p.y / p.w)
    };
    let a_at = project(first.view.clip_from_world, &a_root);
    let b_at = project(second_draw.view.clip_from_world, &b_root);
    assert!((a_at - b_at).length() < 1e-3, "{a_at} vs {b_at}");
    // FK on the GPU draws both views as the CPU does: A alone, B alone in its heat colours.
    gpu_views_match_cpu(&mut harness, "compare_two_views");
    // A click on B's root in the second view selects it there.
    let b_root_at = {
        let state = harness.state();
        state
            .project_for(1, state.pose_positions(1)[0])
            .expect("B is in the second view")
    };
    assert!(harness.state().panes()[1].rect.contains(b_root_at));
    click_at(&mut harness, b_root_at);
    assert_eq!(
        harness.state().selected(),
        Some((1, 0)),
        "B's root, picked in B's view"
    );
    harness.get_by_label("Beside").click_accesskit();
    harness.run_steps(2);
    assert_eq!(harness.state().panes().len(), 1, "one view again");
}

#[test]
fn compare_says_so_when_the_skeletons_share_no_joint_names() {
    let mut harness = harness(open_together(&[
        "cmu_jumping_jacks_animdraw.bvh",
        "fairmotion_sinusoidal.bvh",
    ]));
    harness.run_steps(2);
    // accesskit's click: the side panel may have scrolled the checkbox out of the window.
    harness.get_by_label("Compare B with A").click_accesskit();
    harness.run_steps(3);
    harness.get_by_label_contains("share no joint names");
    assert!(harness.state().compare().plot_rect.is_none());
}

#[test]
fn snapshot_of_compare_in_two_views_with_error_heat() {
    let path = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let original = kinema_bvh::load(&path).unwrap();
    let elbow = common::column(&original, "LeftElbow", "Zrotation");
    let changed = common::with_values(&original, |values, channels| {
        for (frame, row) in values.chunks_mut(channels).enumerate() {
            row[elbow] += 40.0 * (frame as f32 / 20.0).sin();
        }
    });
    let mut viewer = Viewer::new(
        vec![
            MotionFile::new(None, "captured.bvh".into(), original),
            MotionFile::new(None, "generated.bvh".into(), changed),
        ],
        1,
    );
    viewer.clock_mut().playing = false;
    viewer.clock_mut().seek_frame(30);
    viewer.compare_mut().enabled = true;
    viewer.compare_mut().layout = kinema::viewer::panels::compare_panel::CompareLayout::TwoViews;
    let mut harness = rendered_harness(viewer, egui::vec2(1100.0, 1250.0));
    harness.run_steps(3);
    // Framed on A, as F does; B's view follows.
    harness.state_mut().frame(kinema::viewer::Framing::Figure);
    harness.run_steps(3);
    common::ui::snapshot(&mut harness, "viewer_compare");
}

#[test]
fn match_sizes_shows_files_of_different_units_at_their_height_in_metres() {
    // Centimetres (1.74 m), metres (1.35 m), and CMU's unknown units.
    let mut harness = harness(open_together(&[
        "mixamo_freebvh_bvhpython.bvh",
        "fairmotion_pfnn_hierarchy.bvh",
        "cmu_jumping_jacks_animdraw.bvh",
    ]));
    harness.run_steps(2);
    let heights = |harness: &Harness<'static, Viewer>| -> Vec<f32> {
        harness
            .state()
            .stage()
            .characters
            .iter()
            .map(|c| c.figure_size.y)
            .collect()
    };
    let own = heights(&harness);
    assert!(own[0] > 100.0 && own[1] < 2.0, "{own:?}");
    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label("Match sizes").click();
    harness.run_steps(3);
    let matched = heights(&harness);
    assert!(
        (matched[0] - own[0] * 0.01).abs() < 1e-3,
        "cm to m: {matched:?}"
    );
    assert!(
        (matched[1] - own[1]).abs() < 1e-4,
        "metres stay: {matched:?}"
    );
    // The upper median of the known heights (1.35, 1.74 m): the Mixamo figure's.
    assert!(
        (matched[2] - matched[0]).abs() < 1e-3,
        "unknown units: at the others' typical height: {matched:?}"
    );
    // Drawn at that size: the bounds of what is shown shrink with the figures, and they
    // still stand side by side without overlapping.
    let state = harness.state();
    let [a, b] = [&state.stage().characters[0], &state.stage().characters[1]];
    assert!(a.placement.x + a.bounds.max.x <= b.placement.x + b.bounds.min.x + 1e-4);
    let head = state
        .pose_positions(0)
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    assert!(
        head < 2.5,
        "the cm figure is drawn in metres: top at {head}"
    );
    // Off again: each in its own units.
    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label("Match sizes").click();
    harness.run_steps(3);
    let back = heights(&harness);
    for (x, y) in back.iter().zip(&own) {
        assert!((x - y).abs() < y * 1e-4, "{back:?} vs {own:?}");
    }
}
