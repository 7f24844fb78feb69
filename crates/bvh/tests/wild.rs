//! Files from other exporters (../shared/wild): the 25 valid ones parse as MANIFEST.tsv
//! describes, and the 5 broken ones in wild/malformed give the recoveries the parser
//! documents for them (src/lenient.rs, src/trailing.rs, src/motion.rs), the same way in
//! memory and streaming. Skipped, with a line saying so, when ../shared is absent.

mod common;

use common::assert_streaming_agrees;
use kinema_bvh::{Bvh, WarningKind};
use kinema_testkit::manifest::wild_manifest;
use kinema_testkit::shared_or_skip;

fn load(file: &str) -> Bvh {
    // Every test that loads a wild file has found the full set with `shared_or_skip`.
    let shared = kinema_testkit::shared_dir().expect("the full set");
    let path = shared.join("wild").join(file);
    kinema_bvh::load(&path).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// Warnings as `line:column: message`, the way `kinema check` prints them.
fn printed(bvh: &Bvh) -> Vec<String> {
    bvh.warnings().iter().map(|w| w.to_string()).collect()
}

#[test]
fn every_valid_wild_file_matches_the_manifest() {
    if shared_or_skip("every_valid_wild_file_matches_the_manifest").is_none() {
        return;
    }
    let rows: Vec<_> = wild_manifest()
        .into_iter()
        .filter(|row| !row.is_malformed())
        .collect();
    assert_eq!(rows.len(), 25, "the wild folder holds 25 valid files");
    for row in rows {
        let bvh = load(&row.file);
        if let Some(joints) = row.joints {
            // The manifest counts ROOT and JOINT lines; End Sites are not joints here either.
            assert_eq!(
                bvh.skeleton().joints().len(),
                joints,
                "{}: joints",
                row.file
            );
        }
        if let Some(frames) = row.frames {
            assert_eq!(bvh.motion().frame_count(), frames, "{}: frames", row.file);
        }
        if let Some(frame_time) = row.frame_time {
            assert!(
                (bvh.motion().frame_time() - frame_time).abs() < 1e-9,
                "{}: frame time",
                row.file
            );
        }
        assert!(
            bvh.warnings().is_empty(),
            "{}: {:?}",
            row.file,
            printed(&bvh)
        );
        assert_eq!(
            bvh.motion().values().len(),
            bvh.motion().frame_count() * bvh.motion().channel_count()
        );
    }
}

#[test]
fn wild_files_stream_like_they_parse_whatever_the_chunk_size() {
    if shared_or_skip("wild_files_stream_like_they_parse_whatever_the_chunk_size").is_none() {
        return;
    }
    for row in wild_manifest() {
        let bytes = std::fs::read(row.path()).unwrap();
        assert_streaming_agrees(&row.file, &bytes);
        // Two threads and one find the same values and the same first non-finite value.
        assert_eq!(
            kinema_bvh::parse(&bytes),
            kinema_bvh::parse_single_threaded(&bytes),
            "{}",
            row.file
        );
    }
}

#[test]
fn wild_files_write_and_read_back_the_same() {
    if shared_or_skip("wild_files_write_and_read_back_the_same").is_none() {
        return;
    }
    for row in wild_manifest() {
        let original = load(&row.file);
        let text = kinema_bvh::to_string(&original).unwrap();
        let back = kinema_bvh::parse(text.as_bytes())
            .unwrap_or_else(|e| panic!("{}: written file does not parse: {e}", row.file));
        assert!(back.skeleton() == original.skeleton(), "{}", row.file);
        assert!(back.motion() == original.motion(), "{}", row.file);
        assert!(
            back.warnings().is_empty(),
            "{}: {:?}",
            row.file,
            printed(&back)
        );
    }
}

#[test]
fn boxing_with_one_row_more_than_declared_keeps_it() {
    if shared_or_skip("boxing_with_one_row_more_than_declared_keeps_it").is_none() {
        return;
    }
    let bvh = load("malformed/boxing_toes_frames_off_by_one.bvh");
    assert_eq!(bvh.skeleton().joints().len(), 21);
    assert_eq!(bvh.motion().frame_count(), 3070);
    assert_eq!(
        printed(&bvh),
        ["128:1: `Frames: 3069` but the file holds 3070 complete rows; using 3070"]
    );
}

#[test]
fn truncated_file_gives_its_one_row() {
    if shared_or_skip("truncated_file_gives_its_one_row").is_none() {
        return;
    }
    let bvh = load("malformed/frames_250_but_1_row.bvh");
    assert_eq!(bvh.skeleton().joints().len(), 69);
    assert_eq!(bvh.motion().frame_count(), 1);
    assert_eq!(
        printed(&bvh),
        ["400:1: `Frames: 250` but the file holds 1 complete rows; using 1"]
    );
}

#[test]
fn kinect_rot_lines_are_skipped_with_one_warning() {
    if shared_or_skip("kinect_rot_lines_are_skipped_with_one_warning").is_none() {
        return;
    }
    let bvh = load("malformed/kinect2_rot_quaternion_keyword.bvh");
    assert_eq!(bvh.skeleton().joints().len(), 25);
    assert_eq!(bvh.motion().frame_count(), 250);
    assert_eq!(bvh.motion().channel_count(), 81);
    assert_eq!(
        bvh.warnings()[0].kind(),
        &WarningKind::UnknownLinesSkipped {
            keyword: "ROT".into(),
            lines: 25
        }
    );
    assert_eq!(
        printed(&bvh),
        [
            "5:2: `ROT` is not a BVH keyword: skipped 25 lines that start with it and hold \
             only numbers (the first is here)"
        ]
    );
    // HipRight has 6 channels, HipLeft 3, as the file declares.
    let channels = |name: &str| {
        let joint = bvh
            .skeleton()
            .joints()
            .iter()
            .find(|j| j.name() == name)
            .unwrap();
        joint.channels().len()
    };
    assert_eq!((channels("HipLeft"), channels("HipRight")), (3, 6));
}

#[test]
fn mocapnet_head_second_declaration_is_a_nested_joint() {
    if shared_or_skip("mocapnet_head_second_declaration_is_a_nested_joint").is_none() {
        return;
    }
    let bvh = load("malformed/mocapnet_head_duplicate_offset_channels.bvh");
    let joints = bvh.skeleton().joints();
    // 71 ROOT/JOINT lines and the implicit `head.2`.
    assert_eq!(joints.len(), 72);
    assert_eq!(bvh.motion().frame_count(), 1);
    assert_eq!(bvh.motion().channel_count(), 219);
    assert_eq!((joints[0].name(), joints[0].channels().len()), ("head", 6));
    let implicit = &joints[1];
    assert_eq!(implicit.name(), "head.2");
    assert_eq!(implicit.parent(), Some(0));
    assert_eq!(implicit.offset(), [0.0, 4.821005, 1.598501]);
    let columns: Vec<_> = implicit
        .channels()
        .iter()
        .map(|c| c.motion_index())
        .collect();
    assert_eq!(columns, [6, 7, 8]);
    // What followed in the block hangs from the implicit joint.
    assert_eq!((joints[2].name(), joints[2].parent()), ("__jaw", Some(1)));
    assert!(joints.iter().skip(1).all(|j| j.parent().is_some()));
    assert_eq!(
        printed(&bvh),
        [
            "7:8: `head` declares OFFSET and CHANNELS a second time: read as joint `head.2` \
             nested in `head`: the motion rows hold both declarations' 9 channels"
        ]
    );
}

#[test]
fn qavimator_keyframe_lists_after_the_frames_are_ignored() {
    if shared_or_skip("qavimator_keyframe_lists_after_the_frames_are_ignored").is_none() {
        return;
    }
    let bvh = load("malformed/sl_qavimator_trailing_keyframe_lists.bvh");
    assert_eq!(bvh.skeleton().joints().len(), 19);
    assert_eq!(bvh.motion().frame_count(), 100);
    assert_eq!(bvh.motion().channel_count(), 60);
    assert_eq!(
        printed(&bvh),
        [
            "220:1: 24 lines (211 values) follow the 100 frames but are not shaped like \
             motion rows; ignored"
        ]
    );
}

#[test]
fn every_wild_malformed_file_has_an_expectation_here() {
    if shared_or_skip("every_wild_malformed_file_has_an_expectation_here").is_none() {
        return;
    }
    let mut malformed: Vec<_> = wild_manifest()
        .into_iter()
        .filter(|row| row.is_malformed())
        .map(|row| row.file)
        .collect();
    malformed.sort();
    assert_eq!(
        malformed,
        [
            "malformed/boxing_toes_frames_off_by_one.bvh",
            "malformed/frames_250_but_1_row.bvh",
            "malformed/kinect2_rot_quaternion_keyword.bvh",
            "malformed/mocapnet_head_duplicate_offset_channels.bvh",
            "malformed/sl_qavimator_trailing_keyframe_lists.bvh",
        ]
    );
}
