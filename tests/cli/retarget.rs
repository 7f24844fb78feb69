//! Retargeting onto a rigged character: the three characters of ../shared/characters and
//! characters made here from other skeletons (exported with the mannequin, renamed to another
//! convention) are driven by motions of other names and proportions; every matched bone
//! points where the motion's does, the feet stay on the floor, `convert --onto` writes a file
//! the Khronos validator passes, and what cannot be matched says so.

use crate::common;

use std::path::{Path, PathBuf};

use common::kinema;
use glam::{Quat, Vec3};
use kinema_core::gltf::{self, GltfOptions};
use kinema_core::retarget::{MapFixes, Retargeted, RiggedCharacter, Side, Slot, retarget};

fn out_dir(name: &str) -> PathBuf {
    common::out_dir("retarget", name)
}

fn character(path: &Path) -> RiggedCharacter {
    RiggedCharacter::from_bytes(std::fs::read(path).unwrap()).unwrap()
}

/// The motion's joints in the character's space (metres, Y up, as the glTF export puts them)
/// at every frame.
fn source_world(motion: &kinema_bvh::Bvh) -> Vec<Vec<Vec3>> {
    let exported = gltf::export(motion, &GltfOptions::default(), "source").unwrap();
    let (document, buffers, _) = ::gltf::import_slice(&exported.bytes).unwrap();
    let scene = gltf::Scene::new(&document, &buffers).unwrap();
    let joints = motion.skeleton().joints().len();
    let mut world = Vec::new();
    (0..motion.motion().frame_count())
        .map(|frame| {
            scene.world_at(
                (frame as f64 * motion.motion().frame_time()) as f32,
                &mut world,
            );
            world[..joints]
                .iter()
                .map(|w| Vec3::from(w.translation))
                .collect()
        })
        .collect()
}

/// The largest angle, over frames and matched bones, between a bone of the character and
/// the motion's bone it follows.
fn worst_bone_angle(motion: &kinema_bvh::Bvh, retargeted: &Retargeted) -> (f32, String) {
    let source = source_world(motion);
    let map = &retargeted.map;
    type Part = fn(Side) -> Slot;
    let bones: [(Part, Part); 4] = [
        (Slot::UpperArm, Slot::LowerArm),
        (Slot::LowerArm, Slot::Hand),
        (Slot::UpperLeg, Slot::LowerLeg),
        (Slot::LowerLeg, Slot::Foot),
    ];
    let mut worst = (0.0f32, String::new());
    for side in [
        kinema_core::retarget::Side::Left,
        kinema_core::retarget::Side::Right,
    ] {
        for (from, to) in bones {
            let (from, to) = (from(side), to(side));
            let (Some(&sf), Some(&st), Some(&tf), Some(&tt)) = (
                map.source_slots.get(&from),
                map.source_slots.get(&to),
                map.target_slots.get(&from),
                map.target_slots.get(&to),
            ) else {
                continue;
            };
            for (frame, (source, target)) in source.iter().zip(&retargeted.frames).enumerate() {
                let want = (source[st] - source[sf]).normalize();
                let have = (target[tt].0 - target[tf].0).normalize();
                let angle = want.angle_between(have).to_degrees();
                if angle > worst.0 {
                    worst = (angle, format!("{from} at frame {frame}"));
                }
            }
        }
    }
    worst
}

fn lowest_median(frames: &[Vec<(Vec3, Quat)>]) -> f32 {
    let mut lowest: Vec<f32> = frames
        .iter()
        .map(|f| f.iter().map(|(p, _)| p.y).fold(f32::MAX, f32::min))
        .collect();
    lowest.sort_by(f32::total_cmp);
    lowest[lowest.len() / 2]
}

#[test]
fn the_shared_characters_walk_with_every_matched_bone_along_the_motions() {
    let walk = kinema_bvh::load(common::require_file!("corpus/cmu_12_01_walk_crlf.bvh")).unwrap();
    for (name, matched) in [("kaykit_mannequin", 18), ("robot_expressive", 17)] {
        // KayKit is vendored; RobotExpressive comes from ../shared when it is there.
        let Some(path) = common::character_file(&format!("{name}.glb")) else {
            eprintln!("{name}: not in this set, skipped");
            continue;
        };
        let character = character(&path);
        let retargeted = retarget(&walk, &character, &MapFixes::default()).unwrap();
        assert_eq!(
            retargeted.map.pairs.len(),
            matched,
            "{name}: matched joints"
        );
        let (angle, where_) = worst_bone_angle(&walk, &retargeted);
        assert!(angle < 3.0, "{name}: {where_} is {angle}° off the motion's");
        // Feet on the floor: the lowest joint stands, in the median frame, where it stands
        // at rest.
        let rest_lowest = character
            .rest_joints()
            .iter()
            .map(|(p, _)| p.y)
            .fold(f32::MAX, f32::min);
        let floor = lowest_median(&retargeted.frames);
        assert!(
            (floor - rest_lowest).abs() < 1e-4,
            "{name}: lowest joint at {floor}, {rest_lowest} at rest"
        );
    }
}

/// `bvh` renamed joint by joint (`renames`: from, to), exported with the mannequin: a rigged
/// character of that skeleton in another convention.
fn character_from(bvh: &kinema_bvh::Bvh, renames: &[(&str, &str)]) -> RiggedCharacter {
    // Matched after any namespace (`mixamorig:Hips` is renamed by `Hips`).
    let renames = (bvh.skeleton().joints().iter())
        .filter_map(|joint| {
            let name = joint.name();
            let bare = name.rsplit(':').next().unwrap_or(name);
            let (_, to) = renames.iter().find(|(from, _)| *from == bare)?;
            Some((name.to_owned(), to.to_string()))
        })
        .collect();
    let options = GltfOptions {
        renames,
        // Its rest pose only, as a character file has.
        trim: Some(0..1),
        ..GltfOptions::default()
    };
    let exported = gltf::export(bvh, &options, "character").unwrap();
    RiggedCharacter::from_bytes(exported.bytes).unwrap()
}

const MIXAMO_TO_UE: &[(&str, &str)] = &[
    ("Hips", "pelvis"),
    ("Spine", "spine_01"),
    ("Spine1", "spine_02"),
    ("Spine2", "spine_03"),
    ("Neck", "neck_01"),
    ("Head", "head"),
    ("LeftShoulder", "clavicle_l"),
    ("LeftArm", "upperarm_l"),
    ("LeftForeArm", "lowerarm_l"),
    ("LeftHand", "hand_l"),
    ("RightShoulder", "clavicle_r"),
    ("RightArm", "upperarm_r"),
    ("RightForeArm", "lowerarm_r"),
    ("RightHand", "hand_r"),
    ("LeftUpLeg", "thigh_l"),
    ("LeftLeg", "calf_l"),
    ("LeftFoot", "foot_l"),
    ("LeftToeBase", "ball_l"),
    ("RightUpLeg", "thigh_r"),
    ("RightLeg", "calf_r"),
    ("RightFoot", "foot_r"),
    ("RightToeBase", "ball_r"),
];

const CMU_TO_BLENDER: &[(&str, &str)] = &[
    ("LeftUpLeg", "thigh.L"),
    ("LeftLeg", "shin.L"),
    ("LeftFoot", "foot.L"),
    ("LeftToeBase", "toe.L"),
    ("RightUpLeg", "thigh.R"),
    ("RightLeg", "shin.R"),
    ("RightFoot", "foot.R"),
    ("RightToeBase", "toe.R"),
    ("LeftShoulder", "shoulder.L"),
    ("LeftArm", "upper_arm.L"),
    ("LeftForeArm", "forearm.L"),
    ("LeftHand", "hand.L"),
    ("RightShoulder", "shoulder.R"),
    ("RightArm", "upper_arm.R"),
    ("RightForeArm", "forearm.R"),
    ("RightHand", "hand.R"),
];

#[test]
fn characters_of_other_skeletons_follow_motions_of_other_names_and_proportions() {
    let mixamo =
        kinema_bvh::load(common::require_file!("corpus/mixamo_freebvh_bvhpython.bvh")).unwrap();
    let cmu = kinema_bvh::load(common::require_file!("corpus/cmu_12_01_walk_crlf.bvh")).unwrap();
    // A Mixamo skeleton in UE's names, walked by CMU; a CMU skeleton in Blender's, danced
    // by Mixamo.
    for (what, character, motion, at_least) in [
        (
            "UE-named Mixamo figure, CMU walk",
            character_from(&mixamo, MIXAMO_TO_UE),
            &cmu,
            20,
        ),
        (
            "Blender-named CMU figure, Mixamo motion",
            character_from(&cmu, CMU_TO_BLENDER),
            &mixamo,
            20,
        ),
    ] {
        let retargeted = retarget(motion, &character, &MapFixes::default()).unwrap();
        assert!(
            retargeted.map.pairs.len() >= at_least,
            "{what}: {:?}",
            retargeted.map.pairs
        );
        let (angle, where_) = worst_bone_angle(motion, &retargeted);
        assert!(angle < 3.0, "{what}: {where_} is {angle}° off the motion's");
    }
}

#[test]
fn convert_onto_writes_the_character_with_the_motion_and_the_validator_passes() {
    let dir = out_dir("onto");
    let walk = common::require_file!("corpus/cmu_12_01_walk_crlf.bvh");
    let mut written = Vec::new();
    for name in ["kaykit_mannequin", "robot_expressive"] {
        let Some(hero) = common::character_file(&format!("{name}.glb")) else {
            eprintln!("{name}: not in this set, skipped");
            continue;
        };
        let out = dir.join(format!("walk_{name}.glb"));
        let output = kinema(&[
            "convert",
            walk.to_str().unwrap(),
            "--onto",
            hero.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "{stderr}");
        assert!(
            stderr.contains("unmatched:"),
            "the unmatched joints are listed: {stderr}"
        );
        let (document, _, _) = ::gltf::import(&out).unwrap();
        let animation = document.animations().next().unwrap();
        assert_eq!(animation.name(), Some("cmu_12_01_walk_crlf"));
        assert_eq!(
            document.meshes().count(),
            ::gltf::import(&hero).unwrap().0.meshes().count(),
            "the character's meshes kept"
        );
        written.push(out);
    }
    // The characters' own files warn that their skinned meshes sit under other nodes and
    // leave objects unused; the motion adds nothing the validator objects to.
    common::validator::assert_valid(
        &written,
        &[
            "NODE_SKINNED_MESH_NON_ROOT",
            "NODE_SKINNED_MESH_LOCAL_TRANSFORMS",
            "UNUSED_OBJECT",
        ],
    );
}

#[test]
fn a_character_with_no_matching_joint_names_them_and_fixes_match_them() {
    let Some(shared) = kinema_testkit::shared_or_skip("CesiumMan's numbered joints") else {
        return;
    };
    let walk = kinema_bvh::load(common::require_file!("corpus/cmu_12_01_walk_crlf.bvh")).unwrap();
    let cesium = character(&shared.join("characters/cesium_man.glb"));
    let error = retarget(&walk, &cesium, &MapFixes::default())
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("leg_joint_L_1") && error.contains("LeftUpLeg"),
        "both skeletons' names are listed: {error}"
    );
    // COLLADA-style numbers: the user says which is which.
    let mut fixes = MapFixes::default();
    for (slot, character, motion) in [
        (Slot::Hips, "Skeleton_torso_joint_1", "Hips"),
        (Slot::Chest, "torso_joint_3", "Spine1"),
        (Slot::UpperLeg(Side::Left), "leg_joint_L_1", "LeftUpLeg"),
        (Slot::LowerLeg(Side::Left), "leg_joint_L_2", "LeftLeg"),
        (Slot::Foot(Side::Left), "leg_joint_L_3", "LeftFoot"),
        (Slot::UpperLeg(Side::Right), "leg_joint_R_1", "RightUpLeg"),
        (Slot::LowerLeg(Side::Right), "leg_joint_R_2", "RightLeg"),
        (Slot::Foot(Side::Right), "leg_joint_R_3", "RightFoot"),
    ] {
        fixes.character.insert(slot, Some(character.to_owned()));
        fixes.motion.insert(slot, Some(motion.to_owned()));
    }
    let retargeted = retarget(&walk, &cesium, &fixes).unwrap();
    assert_eq!(retargeted.map.pairs.len(), 8);
    let (angle, where_) = worst_bone_angle(&walk, &retargeted);
    assert!(angle < 3.0, "{where_} is {angle}° off the motion's");
    // A slot fixed empty leaves it out.
    fixes.character.insert(Slot::Foot(Side::Left), None);
    let fewer = retarget(&walk, &cesium, &fixes).unwrap();
    assert_eq!(fewer.map.pairs.len(), 7);
}

#[test]
fn nan_in_the_motion_leaves_no_nan_on_the_character() {
    let walk = kinema_bvh::load(common::require_file!("corpus/cmu_12_01_walk_crlf.bvh")).unwrap();
    let column = common::column(&walk, "LeftArm", "Xrotation");
    let broken = common::with_values(&walk, |values, channels| {
        values[3 * channels + column] = f32::NAN
    });
    let mixamo =
        kinema_bvh::load(common::require_file!("corpus/mixamo_freebvh_bvhpython.bvh")).unwrap();
    let character = character_from(&mixamo, MIXAMO_TO_UE);
    match retarget(&broken, &character, &MapFixes::default()) {
        // Refused, with where…
        Err(error) => assert!(!error.to_string().is_empty()),
        // …or drawn without NaN.
        Ok(retargeted) => {
            assert!(
                retargeted
                    .frames
                    .iter()
                    .flatten()
                    .all(|(p, q)| p.is_finite() && q.is_finite())
            );
        }
    }
}

/// A long clip retargeted reads back frame for frame: its keys, f32 seconds that far from zero
/// round to steps from 0.033318 to 0.033349 s, are taken for the 1/30 s grid they are on.
#[test]
fn a_long_clip_onto_a_character_reads_back_frame_for_frame() {
    let Some(walk) = kinema_testkit::file("wild/lafan1_walk4_subject1.bvh") else {
        println!("skipped: the LAFAN1 walk is only in ../shared");
        return;
    };
    let Some(hero) = common::character_file("kaykit_mannequin.glb") else {
        return;
    };
    let out = out_dir("onto_long").join("walk_kaykit.glb");
    common::kinema_ok(&[
        "convert",
        walk.to_str().unwrap(),
        "--onto",
        hero.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    let info = |path: &std::path::Path| -> serde_json::Value {
        let output = common::kinema_ok(&["info", path.to_str().unwrap(), "--json"]);
        serde_json::from_slice(&output.stdout).unwrap()
    };
    let (source, back) = (info(&walk), info(&out));
    assert_eq!(back["frames"], source["frames"], "4,918 frames, not 4,919");
    let (want, have) = (
        source["frame_time"].as_f64().unwrap(),
        back["frame_time"].as_f64().unwrap(),
    );
    assert!((want - have).abs() < 1e-8, "{have} s a frame, not {want}");
}
