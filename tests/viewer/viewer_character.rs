//! Look ▸ Character… in the viewer, through egui_kittest: the motion shown on a rigged
//! character (its own mesh and colours, in place of the skeleton), the Character window's
//! count and list of unmatched joints, and a fix of the joint map kept for that character.

use crate::common;

use common::ui::viewer;
use egui_kittest::kittest::Queryable;
use kinema_core::retarget::{Side, Slot};

#[test]
fn a_character_takes_the_motion_and_its_window_lists_the_unmatched_joints() {
    // KayKit is vendored (CC0): this test runs on any clone.
    let kaykit = common::character_file("kaykit_mannequin.glb").expect("KayKit is vendored");
    // The joint map is kept beside the settings: here, not in the user's folder.
    let config = common::out_dir("viewer_character", "config");
    let mut viewer = viewer("cmu_jumping_jacks_animdraw.bvh");
    viewer.keep_joint_maps_in(&config.join("characters"));
    viewer.clock_mut().playing = false;
    viewer.set_character(Some(&kaykit));
    assert_eq!(viewer.error(), None);
    let character = &viewer.stage().characters[0];
    assert_eq!(
        character.name(),
        "cmu_jumping_jacks_animdraw.bvh on kaykit_mannequin.glb"
    );
    assert_eq!(
        character.evaluator.rig().joint_count(),
        21,
        "the character's skeleton"
    );
    // Rendered, so that the snapshot holds the character in the 3D view too.
    let mut harness = common::ui::rendered_harness(viewer, egui::vec2(1100.0, 700.0));
    harness.run_steps(3);
    harness.get_by_label("cmu_jumping_jacks_animdraw.bvh: 18 of 21 joints matched");
    harness.get_by_label("Unmatched: root, hand.l, hand.r");
    common::ui::snapshot(&mut harness, "viewer_character_window");
    {
        let viewer = harness.state();
        let (draw, _) = viewer.pane_draw_data(0, kinema::stage::PosedFigures::Cpu, 1.0);
        assert_eq!(draw.bodies.len(), 1, "drawn with its own mesh");
        assert_eq!(draw.bodies[0].color, [255; 4], "in its own colours");
        assert!(
            draw.bones.iter().all(|part| part.is_empty()),
            "no bones over it"
        );
    }

    // The left hand is KayKit's `hand.l`, not its wrist: kept, and retargeted again.
    harness
        .state_mut()
        .fix_slot(true, Slot::Hand(Side::Left), Some("hand.l".into()));
    harness.run_steps(2);
    harness.get_by_label("Unmatched: root, wrist.l, hand.r");
    let saved: Vec<_> = std::fs::read_dir(config.join("characters"))
        .unwrap()
        .collect();
    assert_eq!(saved.len(), 1, "one map kept, for this character");
    let again =
        kinema::on_character::OnCharacter::open(&kaykit, Some(&config.join("characters"))).unwrap();
    assert_eq!(
        again.fixes.character.get(&Slot::Hand(Side::Left)),
        Some(&Some("hand.l".to_owned()))
    );

    // Shown again (the up axis chosen anew, as an edit or undo does): from the motion as
    // opened, not the retargeted one retargeted again.
    harness
        .state_mut()
        .set_up_choice(0, kinema::stage::UpChoice::Auto);
    harness.run_steps(2);
    assert_eq!(
        harness.state().stage().characters[0].name(),
        "cmu_jumping_jacks_animdraw.bvh on kaykit_mannequin.glb"
    );
    harness.get_by_label("Unmatched: root, wrist.l, hand.r");

    // None: back to the motion's own skeleton.
    harness.get_by_label("None").click();
    harness.run_steps(2);
    assert_eq!(
        harness.state().stage().characters[0]
            .evaluator
            .rig()
            .joint_count(),
        31
    );
    assert!(harness.state().character().on.is_none());
}
