//! The up axis guessed for every real file, each checked by rendering it and looking: all stand
//! on the floor. Props (Xsens' `Prop1`) and T-poses (MakeHuman) must not fool the guess.

use crate::common;

use kinema::analysis::{UpAxis, guess_up_axis};
use kinema::pose::{Rig, TranslationMode};

/// Every file of ../shared (corpus and wild) and of the vendored set, with the axis it stands
/// along. A new file must be added here, after looking at its render.
const EXPECTED: &[(&str, UpAxis)] = &[
    ("bandai1_dash_normal_001.bvh", UpAxis::Y),
    ("bandai2_wave_left_hand_active_011.bvh", UpAxis::Y),
    ("bvh_anim_test_simple.bvh", UpAxis::Z),
    ("bvh_python_test_mocapbank_crlf.bvh", UpAxis::Y),
    // No frames, and a folded rest pose (legs and spine both along +X, which bvhio_example's
    // motion unfolds): not a figure along X, so its extent decides, as the file lies.
    ("bvhio_bar_truncated.bvh", UpAxis::Y),
    ("bvhio_example.bvh", UpAxis::Y),
    ("cmu_01_01_fairmotion.bvh", UpAxis::Y),
    ("cmu_12_01_walk_crlf.bvh", UpAxis::Y),
    ("cmu_14_14_animdraw.bvh", UpAxis::Y),
    ("cmu_jumping_jacks_animdraw.bvh", UpAxis::Y),
    ("cmu_new2_motorcycle.bvh", UpAxis::Z),
    ("custom_avatar_boxing.bvh", UpAxis::Y),
    ("fair1_dab.bvh", UpAxis::Z),
    ("fairmotion_pfnn_hierarchy.bvh", UpAxis::Y),
    ("fairmotion_sinusoidal.bvh", UpAxis::Y),
    ("ganimator_joe_keyframes.bvh", UpAxis::Y),
    ("mixamo_freebvh_bvhpython.bvh", UpAxis::Y),
    ("mixamo_gangnam_style.bvh", UpAxis::Y),
    ("mixamo_standard_walk.bvh", UpAxis::Y),
    ("pybvh_bvh_example.bvh", UpAxis::Z),
    ("pybvh_full_precision_frame_time.bvh", UpAxis::Y),
    ("pybvh_rotation_first_root.bvh", UpAxis::Y),
    ("pymo_av_8walk_meredith.bvh", UpAxis::Y),
    ("rokoko_jesse_dance.bvh", UpAxis::Y),
    ("tcd_natural_talking_100.bvh", UpAxis::Y),
    ("three_pirouette.bvh", UpAxis::Y),
    ("truebones_crab_dance.bvh", UpAxis::Y),
    ("truebones_elephant_idle1.bvh", UpAxis::Y),
    ("wojtek_sword_attack.bvh", UpAxis::Y),
    ("biovision_example1_tabs.bvh", UpAxis::Y),
    ("blender_cmu_mixed_3_6ch.bvh", UpAxis::Z),
    ("bvhtoolbox_walk01_sci_notation.bvh", UpAxis::Y),
    ("cmu_cgspeed_mixed_eol_120fps.bvh", UpAxis::Y),
    ("kinect2_spinebase_test.bvh", UpAxis::Z),
    ("lafan1_walk4_subject1.bvh", UpAxis::Y),
    ("makehuman_tpose_mixed_3_6ch.bvh", UpAxis::Z),
    ("makehuman_zombiewalk_xyz_24fps.bvh", UpAxis::Z),
    ("mblab_running_blender_all_6ch.bvh", UpAxis::Y),
    ("mixamo_model_prefix_left_turn_90.bvh", UpAxis::Y),
    ("mocapnet_gesture_help_165j.bvh", UpAxis::Y),
    ("noitom_axis_neuron_milad_crlf.bvh", UpAxis::Y),
    ("openni_mae_hash_names_mm.bvh", UpAxis::Y),
    ("optitrack_arena_louise_crlf_100fps.bvh", UpAxis::Y),
    ("perfume_A_test.bvh", UpAxis::Y),
    ("sl_avastar_stiffneck_6ch_neck.bvh", UpAxis::Y),
    ("sl_bento_tower_69j.bvh", UpAxis::Y),
    ("sl_pose_frametime_1.bvh", UpAxis::Y),
    ("sl_qavimator_run_cr_only.bvh", UpAxis::Y),
    ("truebones_chicken_walk_crlf_6ch.bvh", UpAxis::Y),
    ("video2bvh_cxk_long_frametime.bvh", UpAxis::Z),
    ("xia_angry_13_000_120fps.bvh", UpAxis::Y),
    ("xsens_mvn_240fps.bvh", UpAxis::Y),
    ("xsens_mvn_boxlift_prop1_60fps.bvh", UpAxis::Y),
    ("zeggs_067_speech_2_75j.bvh", UpAxis::Y),
    ("synthetic_add_deltas.bvh", UpAxis::Y),
    // The embedded sample, which the vendored set uses as cmu_jumping_jacks_animdraw.bvh.
    ("jumping_jacks.bvh", UpAxis::Y),
];

#[test]
fn every_file_gets_the_up_axis_it_stands_along() {
    for path in common::valid_files() {
        let name = common::file_name(&path);
        let expected = EXPECTED
            .iter()
            .find(|(file, _)| *file == name)
            .map(|(_, axis)| *axis)
            .unwrap_or_else(|| panic!("{name} is not listed: render it, look, and add it"));
        let bvh = kinema_bvh::load(&path).unwrap();
        let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
        let guessed = guess_up_axis(&rig, bvh.motion(), TranslationMode::Auto);
        assert_eq!(guessed, expected, "{name}");
    }
}

#[test]
fn a_prop_held_far_out_does_not_lay_the_figure_down() {
    let path = common::require_file!("wild/xsens_mvn_boxlift_prop1_60fps.bvh");
    let bvh = kinema_bvh::load(&path).unwrap();
    let rig = Rig::new(bvh.skeleton(), bvh.motion()).unwrap();
    assert!(rig.point_names().iter().any(|name| name == "Prop1"));
    assert_eq!(
        guess_up_axis(&rig, bvh.motion(), TranslationMode::Auto),
        UpAxis::Y
    );
}

/// Stands `relative` each way `turns` lists (with `kinema convert --up`'s code) and checks
/// that each turn stands up: its guess names the turn, its positions are the original's
/// turned, and its display space (where the floor, the grid, the orbit camera and the
/// library live) holds exactly what the original's holds, feet on the same floor.
fn each_turn_stands_up(path: &std::path::Path, turns: &[UpAxis]) {
    use kinema::camera::display_from_file;
    use kinema::edit::{ConvertOptions, convert};
    let name = common::file_name(path);
    let original = kinema_bvh::load(path).unwrap();
    let rig = Rig::new(original.skeleton(), original.motion()).unwrap();
    let from = guess_up_axis(&rig, original.motion(), TranslationMode::Auto);
    let height = kinema::analysis::stature(&rig, original.motion(), TranslationMode::Auto).height;
    for &to in turns {
        let options = ConvertOptions {
            up: Some(to),
            ..ConvertOptions::default()
        };
        let turned = convert(&original, &options).unwrap();
        // Read back from the text the user gets, not the in-memory result.
        let turned = kinema_bvh::parse(turned.text.as_bytes()).unwrap();
        let turned_rig = Rig::new(turned.skeleton(), turned.motion()).unwrap();
        let guessed = guess_up_axis(&turned_rig, turned.motion(), TranslationMode::Auto);
        assert_eq!(guessed, to, "{name} turned {from} to {to}");
        let turn = glam::Mat3::from_quat(from.turn_to(to).as_quat());
        let (mut a, mut b) = (rig.new_pose(), turned_rig.new_pose());
        let frames = original.motion().frame_count();
        for frame in (0..frames).step_by((frames / 7).max(1)) {
            let values = original.motion().frame(frame).unwrap();
            rig.evaluate_values(values, TranslationMode::Auto, &mut a);
            let values = turned.motion().frame(frame).unwrap();
            turned_rig.evaluate_values(values, TranslationMode::Auto, &mut b);
            for (point, (p, q)) in a.positions().zip(b.positions()).enumerate() {
                let tolerance = 1e-4 * height;
                assert!(
                    (turn * p).distance(q) < tolerance,
                    "{name} {to}: frame {frame} point {point}: {q} is not {p} turned"
                );
                let shown = display_from_file(from).transform_point3(p);
                let shown_turned = display_from_file(guessed).transform_point3(q);
                assert!(
                    shown.distance(shown_turned) < tolerance,
                    "{name} {to}: frame {frame} point {point} shows at {shown_turned}, not {shown}"
                );
            }
        }
    }
}

#[test]
fn a_figure_turned_any_of_six_ways_stands_up() {
    // Y-up with Head and feet (the names decide), and Z-up MakeHuman.
    let walk = common::require_file!("corpus/mixamo_standard_walk.bvh");
    each_turn_stands_up(&walk, &UpAxis::ALL);
    let zombie = common::require_file!("wild/makehuman_zombiewalk_xyz_24fps.bvh");
    each_turn_stands_up(&zombie, &UpAxis::ALL);
}

#[test]
fn a_figure_without_body_names_turned_upside_down_stands_up() {
    // No head or foot in its names: the extent gives Y or Z, the floor contacts the sign.
    let crab = common::require_file!("corpus/truebones_crab_dance.bvh");
    // Flatter than wide, it is told up from down along Y only (`guess_up_axis`).
    each_turn_stands_up(&crab, &[UpAxis::Y, UpAxis::NegY]);
}
