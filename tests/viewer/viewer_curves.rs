//! The viewer's curves, glitch list and view keys through egui_kittest: a joint's curves,
//! seeking, an A–B range, zooming and panning along time, the glitch timeline, numpad views.

use crate::common;

use egui_kittest::kittest::Queryable;
use kinema::motion_file::MotionFile;

use kinema::viewer::Viewer;

use common::ui::{click_at, drag_with, harness, select_in_tree, viewer, wheel};

#[test]
fn selecting_a_joint_shows_its_curves_and_clicking_a_plot_seeks() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    assert!(
        harness.state().curves().plot_rects.is_empty(),
        "no joint selected: no curves"
    );
    let plots = select_in_tree(&mut harness, "Hips");
    harness.get_by_label("Curves: Hips");
    // Hips: rotation channels, position channels and world position.
    assert_eq!(plots.len(), 3, "{plots:?}");
    let names: Vec<String> = harness.state().curves().set().unwrap().curves[..6]
        .iter()
        .map(|c| c.name.clone())
        .collect();
    assert!(names.contains(&"Zrotation".to_owned()) && names.contains(&"Xposition".to_owned()));
    let duration = harness.state().clock().duration();
    let plot = plots[0];
    harness.get_by_label("Pause").click();
    harness.run_steps(1);
    let at = egui::pos2(plot.left() + plot.width() * 0.75, plot.center().y);
    click_at(&mut harness, at);
    let time = harness.state().clock().time();
    assert!(
        (time - duration * 0.75).abs() < duration * 0.01,
        "clicked at 75% of {duration} s, the time is {time}"
    );
    // Dragging scrubs.
    let to = egui::pos2(plot.left() + plot.width() * 0.25, plot.center().y);
    drag_with(&mut harness, egui::PointerButton::Primary, at, to);
    let time = harness.state().clock().time();
    assert!(
        (time - duration * 0.25).abs() < duration * 0.01,
        "dragged to 25% of {duration} s, the time is {time}"
    );
    assert!(!harness.state().clock().playing, "seeking in a plot pauses");
    // G hides the panel, and shows it again.
    harness.key_press(egui::Key::G);
    harness.run_steps(2);
    assert!(harness.query_by_label("Curves: Hips").is_none());
    harness.key_press(egui::Key::G);
    harness.run_steps(2);
    harness.get_by_label("Curves: Hips");
}

#[test]
fn a_range_dragged_in_the_curves_is_an_a_b_loop_that_plays_only_that_range() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    let plot = select_in_tree(&mut harness, "LeftHip")[0];
    let duration = harness.state().clock().duration();
    let x = |fraction: f32| egui::pos2(plot.left() + plot.width() * fraction, plot.center().y);
    drag_with(&mut harness, egui::PointerButton::Secondary, x(0.2), x(0.5));
    let (a, b) = harness
        .state()
        .clock()
        .range()
        .expect("a range was selected");
    assert!(
        (a - duration * 0.2).abs() < duration * 0.01
            && (b - duration * 0.5).abs() < duration * 0.01,
        "selected 20%–50% of {duration} s, got {a}–{b}"
    );
    // The timeline shows the loop (its label clears it) and playing stays inside it.
    let label = format!("{a:.2}–{b:.2} s ×");
    harness.get_by_label(&label);
    harness.state_mut().clock_mut().playing = true;
    let mut seen = (f64::MAX, f64::MIN);
    for _ in 0..120 {
        harness.run_steps(1);
        let t = harness.state().clock().time();
        seen = (seen.0.min(t), seen.1.max(t));
    }
    assert!(seen.0 >= a - 1e-9 && seen.1 <= b + 1e-9, "played {seen:?}");
    assert!(seen.1 - seen.0 > (b - a) * 0.8, "and all of it: {seen:?}");
    harness.get_by_label(&label).click();
    harness.run_steps(1);
    assert_eq!(harness.state().clock().range(), None, "the label clears it");
    // The keys set it too: A at the current time, B later.
    harness.key_press(egui::Key::Space);
    harness.run_steps(1);
    harness.state_mut().clock_mut().seek(1.0);
    harness.key_press(egui::Key::A);
    harness.run_steps(1);
    harness.state_mut().clock_mut().seek(2.0);
    harness.key_press(egui::Key::B);
    harness.run_steps(1);
    assert_eq!(harness.state().clock().range(), Some((1.0, 2.0)));
    harness.key_press(egui::Key::X);
    harness.run_steps(1);
    assert_eq!(harness.state().clock().range(), None);
}

#[test]
fn the_wheel_zooms_and_pans_the_curves_along_time() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    let plot = select_in_tree(&mut harness, "Hips")[0];
    harness.hover_at(plot.center());
    harness.run_steps(1);
    harness.event(egui::Event::Zoom(2.0));
    harness.run_steps(2);
    let duration = harness.state().clock().duration();
    let (start, end) = harness.state().curves().span.expect("zoomed in");
    assert!(
        ((end - start) - duration / 2.0).abs() < duration * 0.02,
        "zoom 2× shows half the clip: {start}–{end} of {duration}"
    );
    wheel(&mut harness, -200.0);
    harness.run_steps(10);
    let (panned, _) = harness.state().curves().span.unwrap();
    assert!(panned > start, "the wheel pans later: {start} → {panned}");
    harness.get_by_label("Whole clip").click();
    harness.run_steps(1);
    assert_eq!(harness.state().curves().span, None);
}

#[test]
fn the_glitch_list_and_timeline_show_an_injected_flip_and_a_click_jumps_there() {
    let path = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let original = kinema_bvh::load(&path).unwrap();
    let flip = common::column(&original, "LeftShoulder", "Zrotation");
    let glitched = common::with_values(&original, |values, channels| {
        values[60 * channels + flip] += 180.0;
    });
    let mut harness = harness(Viewer::new(
        vec![MotionFile::new(None, "flipped.bvh".into(), glitched)],
        1,
    ));
    harness.run_steps(2);
    // The timeline marks it: an error-class mark at frame 60's time.
    let frame_time = harness.state().clock().frame_time();
    let viewer = harness.state_mut();
    let marks = viewer.glitch_marks();
    assert!(
        marks
            .iter()
            .any(|&(t, error)| error && (t - 60.0 * frame_time).abs() < 1e-6),
        "{marks:?}"
    );
    harness.get_by_label("Pause").click();
    harness.run_steps(1);
    harness
        .get_by_label("60 · 2.00 s · LeftShoulder · rotation-pop")
        .click();
    harness.run_steps(2);
    let state = harness.state();
    assert_eq!(state.clock().frame(), 60, "the click jumps to the frame");
    let shoulder = state.stage().characters[0]
        .file
        .bvh
        .skeleton()
        .joints()
        .iter()
        .position(|j| j.name() == "LeftShoulder")
        .unwrap();
    assert_eq!(
        state.selected(),
        Some((0, shoulder)),
        "and selects the joint"
    );
    harness.get_by_label("Curves: LeftShoulder");
    // A stricter pop threshold than the flip hides it.
    harness.state_mut().glitches_mut().thresholds.pop_degrees = 190.0;
    harness.state_mut().glitches_mut().invalidate();
    harness.run_steps(2);
    let viewer = harness.state_mut();
    let marks = viewer.glitch_marks();
    assert!(
        !marks
            .iter()
            .any(|&(t, error)| error && (t - 60.0 * frame_time).abs() < 1e-6),
        "{marks:?}"
    );
}

#[test]
fn numpad_keys_choose_front_side_and_top_views_and_5_toggles_orthographic() {
    use std::f32::consts::FRAC_PI_2;
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.run_steps(2);
    assert!(
        !harness.state().camera().orthographic,
        "perspective at first"
    );
    for (key, yaw, pitch) in [
        (egui::Key::Num1, 0.0, 0.0),
        (egui::Key::Num3, FRAC_PI_2, 0.0),
        (egui::Key::Num7, 0.0, FRAC_PI_2),
    ] {
        harness.key_press(key);
        harness.run_steps(1);
        let camera = harness.state().camera();
        assert!(camera.orthographic, "{key:?} looks orthographic");
        assert!(
            (camera.yaw - yaw).abs() < 1e-6 && (camera.pitch - pitch).abs() < 1e-6,
            "{key:?}: yaw {} pitch {}",
            camera.yaw,
            camera.pitch
        );
    }
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Num1);
    harness.run_steps(1);
    assert!(
        (harness.state().camera().yaw - std::f32::consts::PI).abs() < 1e-6,
        "Ctrl+1: back"
    );
    harness.key_press(egui::Key::Num5);
    harness.run_steps(1);
    assert!(
        !harness.state().camera().orthographic,
        "5 toggles perspective"
    );
    // The View menu does the same.
    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label("Right").click();
    harness.run_steps(1);
    let camera = harness.state().camera();
    assert!(camera.orthographic && (camera.yaw - FRAC_PI_2).abs() < 1e-6);
}
