//! The camera a user gets without touching it (egui_kittest, as the window runs the UI): a
//! figure framed at a readable size, followed when its motion travels further than it is
//! tall, the whole clip one key away, and Follow root as the user's remembered override.

use crate::common;

use common::ui::{harness, viewer};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use kinema::motion_file::MotionFile;
use kinema::viewer::Viewer;
use kinema::viewer::settings::Settings;

/// The first figure's height on screen and its middle, as fractions of the 3D view's height
/// and of its size from the top left.
fn figure_on_screen(viewer: &Viewer) -> (f32, egui::Vec2) {
    let points: Vec<egui::Pos2> = viewer
        .figures()
        .shown_positions(0)
        .iter()
        .filter_map(|&p| viewer.project(p))
        .collect();
    assert!(!points.is_empty(), "the figure is somewhere on screen");
    let (top, bottom) = points
        .iter()
        .fold((f32::MAX, f32::MIN), |(t, b), p| (t.min(p.y), b.max(p.y)));
    let middle = points
        .iter()
        .fold(egui::Vec2::ZERO, |sum, p| sum + p.to_vec2())
        / points.len() as f32;
    let view = viewer.viewport();
    (
        (bottom - top) / view.height(),
        (middle - view.min.to_vec2()) / view.size(),
    )
}

fn walk_across_a_room() -> Option<Harness<'static, Viewer>> {
    let path = kinema_testkit::file("wild/lafan1_walk4_subject1.bvh")?;
    let bvh = kinema_bvh::load(&path).unwrap();
    let viewer = Viewer::new(vec![MotionFile::from_path(path, bvh)], 1);
    let mut harness = harness(viewer);
    harness.set_size(egui::vec2(1280.0, 760.0));
    harness.run_steps(3);
    Some(harness)
}

#[test]
fn a_walk_across_a_room_is_framed_at_the_figure_s_height_and_followed() {
    let Some(mut harness) = walk_across_a_room() else {
        eprintln!("skipped: wild/lafan1_walk4_subject1.bvh is only in ../shared");
        return;
    };
    let viewer = harness.state();
    assert!(viewer.stage().travels(1), "163 s of walking travels");
    assert!(viewer.follows_root(), "followed without asking");
    let (height, middle) = figure_on_screen(viewer);
    eprintln!(
        "LAFAN1 walk at 1280x760: the figure is {:.0}% of the 3D view's {:.0} points",
        height * 100.0,
        viewer.viewport().height()
    );
    assert!(
        height > 0.4,
        "the figure is {:.0}% of the view's height, not readable",
        height * 100.0
    );
    assert!((middle.x - 0.5).abs() < 0.15, "centred: {middle:?}");
    // A minute later it is metres away from where it started, and still in the middle.
    harness.state_mut().clock_mut().playing = false;
    harness.state_mut().clock_mut().seek(60.0);
    harness.run_steps(2);
    let (later_height, later_middle) = figure_on_screen(harness.state());
    assert!(later_height > 0.3, "{later_height}");
    assert!(
        (later_middle - egui::vec2(0.5, 0.5)).length() < 0.2,
        "followed: {later_middle:?}"
    );

    // Shift+F: the whole clip, from a still camera: the figure is small, and stays put.
    harness.key_press_modifiers(egui::Modifiers::SHIFT, egui::Key::F);
    harness.run_steps(2);
    let (whole_height, _) = figure_on_screen(harness.state());
    eprintln!(
        "a minute in, followed: {:.0}%; the whole clip (Shift+F): {:.0}%",
        later_height * 100.0,
        whole_height * 100.0
    );
    assert!(!harness.state().follows_root());
    assert!(
        whole_height < later_height * 0.6,
        "the whole room: {whole_height} against {later_height}"
    );
    // F: back to the figure, followed again.
    harness.key_press(egui::Key::F);
    harness.run_steps(2);
    assert!(harness.state().follows_root());
    assert!(figure_on_screen(harness.state()).0 > 0.3);
}

#[test]
fn follow_root_is_the_user_s_remembered_override() {
    let Some(mut harness) = walk_across_a_room() else {
        eprintln!("skipped: wild/lafan1_walk4_subject1.bvh is only in ../shared");
        return;
    };
    assert_eq!(harness.state().toggles().follow_override, None);
    harness.get_by_label("Follow root (auto)").click();
    harness.run_steps(2);
    assert_eq!(harness.state().toggles().follow_override, Some(false));
    assert!(!harness.state().follows_root(), "the user turned it off");
    let mut settings = Settings::default();
    harness.state().store_settings(&mut settings);
    assert_eq!(settings.view.follow_override, Some(false));
    // The next session remembers it, on a clip that would have been followed.
    let mut next = Viewer::new(Vec::new(), 1);
    next.apply_settings(&settings);
    assert!(!next.follows_root());
}

#[test]
fn a_motion_in_place_is_framed_whole_and_held_still() {
    let mut harness = harness(viewer("cmu_jumping_jacks_animdraw.bvh"));
    harness.set_size(egui::vec2(1280.0, 760.0));
    harness.run_steps(3);
    let viewer = harness.state();
    assert!(!viewer.stage().travels(1));
    assert!(!viewer.follows_root());
    let (height, middle) = figure_on_screen(viewer);
    assert!(height > 0.4, "{height}");
    assert!((middle.x - 0.5).abs() < 0.15, "{middle:?}");
}
