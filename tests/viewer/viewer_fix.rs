//! Fixing in the viewer through its real UI (egui_kittest): a flip written into a real take
//! shows in the Glitches list, its Fix button bridges it, Undo and Redo (buttons and keys)
//! step back and forth, and Save as… writes the fixed motion beside the file.

use crate::common;

use egui_kittest::kittest::Queryable;
use kinema::motion_file::MotionFile;
use kinema::viewer::Viewer;

use common::ui::harness;

const FLIP_FRAME: usize = 40;

/// The jumping jacks with LeftElbow's Zrotation turned 180° at one frame, as a file.
fn flipped_take(dir: &std::path::Path) -> (std::path::PathBuf, usize) {
    let path = common::file("corpus/cmu_jumping_jacks_animdraw.bvh").unwrap();
    let clean = kinema_bvh::load(&path).unwrap();
    let column = common::column(&clean, "LeftElbow", "Zrotation");
    let broken = common::with_values(&clean, |values, width| {
        values[FLIP_FRAME * width + column] += 180.0;
    });
    let file = dir.join("flipped.bvh");
    std::fs::write(&file, kinema_bvh::to_string(&broken).unwrap()).unwrap();
    (file, column)
}

fn value(viewer: &Viewer, column: usize) -> f32 {
    viewer.stage().characters[0]
        .file
        .bvh
        .motion()
        .frame(FLIP_FRAME)
        .unwrap()[column]
}

#[test]
fn fix_undo_redo_and_save_as_through_the_ui() {
    let dir = common::out_dir("viewer_fix", "ui");
    let (file, column) = flipped_take(&dir);
    let bvh = kinema_bvh::load(&file).unwrap();
    let broken = bvh.motion().frame(FLIP_FRAME).unwrap()[column];
    let mut harness = harness(Viewer::new(
        vec![MotionFile::from_path(file.clone(), bvh)],
        1,
    ));
    harness.set_size(egui::vec2(1280.0, 900.0));
    harness.run_steps(3);
    harness.get_by_label("Fix all 2 (rotation-pop)");
    harness
        .get_all_by_label("Fix")
        .next()
        .expect("a Fix button per finding")
        .click();
    harness.run_steps(3);
    let fixed = value(harness.state(), column);
    assert!(
        (fixed - broken).abs() > 90.0,
        "frame {FLIP_FRAME} bridged: {broken} → {fixed}"
    );
    harness.get_by_label("nothing found");
    assert!(harness.state().edits().edited(0));
    // The motion before the fix shows as a ghost over the frames it changed, not elsewhere.
    let ghosts_at = |harness: &mut egui_kittest::Harness<'static, Viewer>, frame: usize| {
        harness.state_mut().clock_mut().playing = false;
        harness.state_mut().clock_mut().seek_frame(frame);
        harness.run_steps(2);
        harness.state().figures().ghost_bones().len()
    };
    assert!(
        ghosts_at(&mut harness, FLIP_FRAME) > 0,
        "the flip as a ghost"
    );
    assert_eq!(ghosts_at(&mut harness, 10), 0, "no ghost far from the fix");
    assert!(
        harness
            .state()
            .notice()
            .is_some_and(|n| n.contains("fixed"))
    );

    harness.get_by_label("Undo").click();
    harness.run_steps(3);
    assert_eq!(
        value(harness.state(), column),
        broken,
        "Undo restores the flip"
    );
    assert!(
        harness.state().stage().before_fix.is_none(),
        "no ghost once undone"
    );
    harness.get_by_label("Redo").click();
    harness.run_steps(3);
    assert_eq!(value(harness.state(), column), fixed, "Redo fixes it again");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run_steps(2);
    assert_eq!(value(harness.state(), column), broken, "Ctrl+Z");
    harness.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    harness.run_steps(2);
    assert_eq!(value(harness.state(), column), fixed, "Ctrl+Shift+Z");

    // Save as…: beside the file, `_fixed` added; the original stays as it was.
    harness.get_by_label("Save as…").click();
    harness.run_steps(2);
    harness.get_by_label("Save").click();
    harness.run_steps(2);
    let saved = dir.join("flipped_fixed.bvh");
    let written = kinema_bvh::load(&saved).unwrap();
    assert_eq!(written.motion().frame(FLIP_FRAME).unwrap()[column], fixed);
    let original = kinema_bvh::load(&file).unwrap();
    assert_eq!(original.motion().frame(FLIP_FRAME).unwrap()[column], broken);
    // Again: the file now exists, and is not written over without Overwrite.
    harness.get_by_label("Save as…").click();
    harness.run_steps(2);
    harness.get_by_label("Save").click();
    harness.run_steps(2);
    harness.get_by_label_contains("tick Overwrite");
}

#[test]
fn snapshot_of_the_glitch_list_with_its_fix_buttons() {
    let dir = common::out_dir("viewer_fix", "snapshot");
    let (file, _) = flipped_take(&dir);
    let bvh = kinema_bvh::load(&file).unwrap();
    let viewer = Viewer::new(vec![MotionFile::from_path(file, bvh)], 1);
    let mut harness = common::ui::rendered_harness(viewer, egui::vec2(1100.0, 700.0));
    harness.state_mut().clock_mut().playing = false;
    harness.state_mut().clock_mut().seek_frame(FLIP_FRAME);
    harness.run_steps(3);
    common::ui::snapshot(&mut harness, "viewer_fix_glitches");
    // Fixed: the flip stays in view as a red ghost beside the bridged arm.
    harness.get_all_by_label("Fix").next().unwrap().click();
    harness.run_steps(3);
    harness.state_mut().clock_mut().seek_frame(FLIP_FRAME);
    harness.run_steps(3);
    common::ui::snapshot(&mut harness, "viewer_fix_ghost");
}

#[test]
fn the_curves_show_the_fix_beside_the_motion_before_it() {
    let dir = common::out_dir("viewer_fix", "curves");
    let (file, column) = flipped_take(&dir);
    let bvh = kinema_bvh::load(&file).unwrap();
    let elbow = (bvh.skeleton().joints().iter())
        .position(|joint| joint.name() == "LeftElbow")
        .unwrap();
    let mut viewer = Viewer::new(vec![MotionFile::from_path(file, bvh)], 1);
    viewer.select(Some((0, elbow)));
    viewer.curves_mut().open = true;
    let mut harness = common::ui::rendered_harness(viewer, egui::vec2(1100.0, 800.0));
    harness.state_mut().clock_mut().playing = false;
    harness.state_mut().clock_mut().seek_frame(FLIP_FRAME);
    harness.run_steps(3);
    assert!(harness.state().curves().before().is_none(), "no fix yet");
    harness.get_all_by_label("Fix").next().unwrap().click();
    harness.run_steps(3);
    let before = harness
        .state()
        .curves()
        .before()
        .expect("the curves before the fix");
    let flipped = before
        .curves
        .iter()
        .find(|c| c.name == "Zrotation")
        .unwrap();
    let now = harness.state().curves().set().unwrap();
    let fixed = now.curves.iter().find(|c| c.name == "Zrotation").unwrap();
    assert!(
        (flipped.value(FLIP_FRAME).unwrap() - fixed.value(FLIP_FRAME).unwrap()).abs() > 90.0,
        "column {column}: the flip before, bridged now"
    );
    harness.get_by_label("before fix");
    common::ui::snapshot(&mut harness, "viewer_fix_curves");
    // Undone, there is no fix to show.
    harness.get_by_label("Undo").click();
    harness.run_steps(3);
    assert!(harness.state().curves().before().is_none());
}
