//! The up axis guessed for every real file, each checked by rendering it and looking: all stand
//! on the floor. Props (Xsens' `Prop1`) and T-poses (MakeHuman) must not fool the guess.

mod common;

use kinema::analysis::{UpAxis, guess_up_axis};
use kinema::pose::{Rig, TranslationMode};

/// Every file of ../shared (corpus and wild) and of the vendored set, with the axis it stands
/// along. A new file must be added here, after looking at its render.
const EXPECTED: &[(&str, UpAxis)] = &[
    ("bandai1_dash_normal_001.bvh", UpAxis::Y),
    ("bandai2_wave_left_hand_active_011.bvh", UpAxis::Y),
    ("bvh_anim_test_simple.bvh", UpAxis::Z),
    ("bvh_python_test_mocapbank_crlf.bvh", UpAxis::Y),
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
