//! FBX in, against the truth: every file of ../shared/fbx opens, and the three that Blender
//! made from corpus BVH files play their source's joints, frame by frame, up to Blender's
//! axis and unit conversion (one fitted rotation and scale). The comparison with ufbx's own
//! evaluation of every file is a unit test beside the importer (`import::fbx_motion`).

use std::path::{Path, PathBuf};

use glam::{Mat3, Vec3};
use kinema_bvh::Bvh;
use kinema_core::import::{self, Format, ImportError, Reading};
use kinema_core::pose::{Rig, TranslationMode};

fn fbx_files() -> Option<Vec<PathBuf>> {
    let files = kinema_testkit::fbx_files("fbx import")?;
    assert_eq!(files.len(), 14, "the 14 files of ../shared/fbx");
    Some(files)
}

/// Every joint's world position at every frame, as kinema's FK has it, by joint name.
fn joint_positions(bvh: &Bvh) -> (Vec<String>, Vec<Vec<Vec3>>) {
    let rig = Rig::new(bvh.skeleton(), bvh.motion()).expect("a consistent skeleton");
    let mut pose = rig.new_pose();
    let joints = rig.joint_count();
    let frames = (0..bvh.motion().frame_count())
        .map(|frame| {
            let values = bvh.motion().frame(frame).unwrap_or(&[]);
            rig.evaluate_values(values, TranslationMode::Auto, &mut pose);
            pose.positions().take(joints).collect()
        })
        .collect();
    (rig.point_names()[..joints].to_vec(), frames)
}

#[test]
fn every_fbx_file_opens_with_its_skeleton_and_its_first_take() {
    let Some(files) = fbx_files() else { return };
    for path in &files {
        let imported = import::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(imported.format, Format::Fbx);
        let bvh = &imported.bvh;
        let joints = bvh.skeleton().joints().len();
        let frames = bvh.motion().frame_count();
        println!(
            "{}: {joints} joints, {frames} frames at {:.1} fps, takes {:?} (playing {:?}), {:?}",
            path.file_name().unwrap().to_string_lossy(),
            1.0 / bvh.motion().frame_time(),
            imported.takes,
            imported.take,
            imported.source,
        );
        assert!(joints >= 2, "{}: {joints} joints", path.display());
        if imported.takes.is_empty() {
            assert_eq!(frames, 0);
            assert!(!imported.notes.is_empty(), "no animation is said");
        } else {
            assert_eq!(imported.take, Some(0), "the first take plays by default");
            assert!(frames >= 1, "{}", path.display());
        }
        assert!(imported.source.metres_per_unit.is_some() && imported.source.up.is_some());
    }
}

/// The 24 turns that take axes to axes.
fn axis_turns() -> Vec<Mat3> {
    let axes = [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z];
    let mut turns = Vec::new();
    for x in axes {
        for y in axes {
            let turn = Mat3::from_cols(x, y, x.cross(y));
            if x.dot(y) == 0.0 {
                turns.push(turn);
            }
        }
    }
    turns
}

/// How far `fbx` is from `truth` after the axis turn and scale that fit them best, as a
/// fraction of the figure's height, and at which frame and joint.
fn worst_after_fit(fbx: &[Vec<Vec3>], truth: &[Vec<Vec3>], height: f32) -> (f32, usize, usize) {
    let pairs = || fbx.iter().zip(truth).flat_map(|(a, b)| a.iter().zip(b));
    let (turn, scale) = axis_turns()
        .into_iter()
        .map(|turn| {
            let along: f32 = pairs().map(|(a, b)| (turn * *a).dot(*b)).sum();
            let square: f32 = pairs().map(|(a, _)| a.length_squared()).sum();
            let scale = along / square;
            let miss: f32 = pairs()
                .map(|(a, b)| (turn * *a * scale).distance_squared(*b))
                .sum();
            (turn, scale, miss)
        })
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(turn, scale, _)| (turn, scale))
        .unwrap();
    let mut worst = (0.0f32, 0, 0);
    for (frame, (a, b)) in fbx.iter().zip(truth).enumerate() {
        for (joint, (a, b)) in a.iter().zip(b).enumerate() {
            let miss = (turn * *a * scale).distance(*b) / height;
            if miss > worst.0 {
                worst = (miss, frame, joint);
            }
        }
    }
    worst
}

fn height_at_first_frame(positions: &[Vec<Vec3>]) -> f32 {
    let first = &positions[0];
    let min = first.iter().copied().fold(Vec3::INFINITY, Vec3::min);
    let max = first.iter().copied().fold(Vec3::NEG_INFINITY, Vec3::max);
    (max - min).max_element()
}

#[test]
fn the_files_blender_made_from_corpus_bvh_play_their_source_within_1e_4_of_the_height() {
    let Some(files) = fbx_files() else { return };
    let sources = [
        (
            "blender34_cmu_jumping_jacks",
            "cmu_jumping_jacks_animdraw.bvh",
        ),
        ("blender34_cmu_14_14", "cmu_14_14_animdraw.bvh"),
        ("blender34_cmu_01_01", "cmu_01_01_fairmotion.bvh"),
    ];
    for (prefix, source) in sources {
        let fbx_path = (files.iter())
            .find(|p| p.file_name().unwrap().to_string_lossy().starts_with(prefix))
            .expect("the Blender file");
        let source_path = kinema_testkit::file(&format!("corpus/{source}")).expect("its source");
        let fbx = import::open(fbx_path).unwrap().bvh;
        let truth = kinema_bvh::load(&source_path).unwrap();
        let (fbx_names, fbx_positions) = joint_positions(&fbx);
        let (truth_names, truth_positions) = joint_positions(&truth);
        assert_eq!(
            fbx_positions.len(),
            truth_positions.len(),
            "{prefix}: frame for frame"
        );
        // By name: every source joint is an FBX bone (Blender wrote no leaf bones).
        let order: Vec<usize> = (truth_names.iter())
            .map(|name| {
                (fbx_names.iter().position(|n| n == name))
                    .unwrap_or_else(|| panic!("{prefix}: no bone {name} in {fbx_names:?}"))
            })
            .collect();
        let fbx_positions: Vec<Vec<Vec3>> = (fbx_positions.iter())
            .map(|frame| order.iter().map(|&j| frame[j]).collect())
            .collect();
        let height = height_at_first_frame(&truth_positions);
        let (worst, frame, joint) = worst_after_fit(&fbx_positions, &truth_positions, height);
        println!(
            "{prefix}: {} frames, {} joints, worst {worst:.2e} of the height ({}, frame {frame})",
            truth_positions.len(),
            truth_names.len(),
            truth_names[joint]
        );
        assert!(
            worst <= 1e-4,
            "{prefix}: {} at frame {frame} is {worst:.2e} of the height off",
            truth_names[joint]
        );
    }
}

#[test]
fn takes_are_listed_and_chosen_by_name_or_index() {
    let Some(shared) = kinema_testkit::shared_or_skip("fbx takes") else {
        return;
    };
    let path = shared.join("fbx/ufbx_blender279_sausage_skin_takes_6100_ascii.fbx");
    let first = import::open(&path).unwrap();
    assert_eq!(first.takes.len(), 4, "four takes: {:?}", first.takes);
    let open_take = |take: &str| {
        import::open_reading(
            &path,
            Reading {
                take: Some(take),
                ..Reading::default()
            },
        )
    };
    let name = first.takes[2].clone();
    let by_name = open_take(&name).unwrap();
    let by_index = open_take("2").unwrap();
    assert_eq!((by_name.take, by_index.take), (Some(2), Some(2)));
    assert_eq!(
        by_name.bvh.motion().frame_count(),
        by_index.bvh.motion().frame_count()
    );
    let (_, shown_first) = joint_positions(&first.bvh);
    let (_, shown_third) = joint_positions(&by_name.bvh);
    let last = shown_first.len().min(shown_third.len()) - 1;
    assert_ne!(
        shown_first[last], shown_third[last],
        "another take moves otherwise"
    );
    let error = open_take("no such take").unwrap_err().to_string();
    assert!(
        error.starts_with("no take \"no such take\": the file's takes are 0 "),
        "{error}"
    );
}

fn bytes_error(bytes: &[u8]) -> String {
    match import::from_bytes(bytes) {
        Ok(imported) => panic!("read {imported:?}"),
        Err(error) => error.to_string(),
    }
}

#[test]
fn bad_fbx_files_are_refused_with_what_ufbx_says() {
    let Some(shared) = kinema_testkit::shared_or_skip("bad fbx") else {
        return;
    };
    let whole =
        std::fs::read(shared.join("fbx/ufbx_max2020_transformed_skin_anim_7500_binary.fbx"))
            .unwrap();
    // Truncated: the header's magic is there, the rest is not.
    let truncated = bytes_error(&whole[..whole.len() / 3]);
    assert!(
        truncated.starts_with("not a readable FBX file: "),
        "{truncated}"
    );
    // Corrupt: a stretch of the file overwritten.
    let mut corrupt = whole.clone();
    for byte in &mut corrupt[200..4000] {
        *byte = 0xA5;
    }
    match import::from_bytes(&corrupt) {
        Err(ImportError::Fbx(_)) => {}
        other => panic!("a corrupt FBX: {other:?}"),
    }
    // The text form with nothing of a scene in it.
    let text = bytes_error(b"; FBX 7.4.0 project file\nFBXHeaderExtension:  {\n}\n");
    assert!(
        text.contains("no skeleton") || text.starts_with("not a readable FBX file"),
        "{text}"
    );
}

#[test]
fn a_file_without_a_skeleton_says_so_by_path() {
    let dir = std::env::temp_dir().join(format!("kinema-fbx-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("empty_scene.fbx");
    // A minimal FBX 7.4 text file: a scene of one mesh-less null, no bones.
    std::fs::write(&path, EMPTY_SCENE).unwrap();
    let error = import::open(&path).unwrap_err().to_string();
    assert!(error.contains("no skeleton"), "{error}");
    std::fs::remove_dir_all(&dir).ok();
    assert!(Path::new(&path).extension().is_some());
}

#[test]
fn a_file_without_animation_opens_at_rest_with_0_frames_and_says_so() {
    let path = kinema_testkit::repo_dir().join("tests/data/fbx/rest_only.fbx");
    let imported = import::open(&path).unwrap();
    assert_eq!(imported.bvh.motion().frame_count(), 0);
    assert!(imported.takes.is_empty() && imported.take.is_none());
    assert_eq!(
        imported.notes,
        ["the file has no animation: its skeleton at rest, 0 frames"]
    );
    let names: Vec<&str> = (imported.bvh.skeleton().joints().iter())
        .map(|joint| joint.name())
        .collect();
    assert_eq!(names, ["Hips", "Spine"]);
    assert_eq!(
        imported.bvh.skeleton().joints()[1].offset(),
        [0.0, 20.0, 0.0]
    );
}

const EMPTY_SCENE: &str = r#"; FBX 7.4.0 project file
FBXHeaderExtension:  {
	FBXHeaderVersion: 1003
	FBXVersion: 7400
}
GlobalSettings:  {
	Version: 1000
	Properties70:  {
		P: "UpAxis", "int", "Integer", "",1
		P: "UnitScaleFactor", "double", "Number", "",1
	}
}
Objects:  {
	Model: 1000, "Model::Empty", "Null" {
		Version: 232
	}
}
Connections:  {
	C: "OO",1000,0
}
"#;
