//! Every real file in ../shared/corpus (or, without it, the vendored tests/data) parses as
//! its MANIFEST.tsv describes; every file in ../shared/malformed fails with the right line;
//! writing and reading back is exact.

use kinema_bvh::{LoadError, WarningKind};
use kinema_testkit::manifest::{corpus, manifest};
use kinema_testkit::shared_or_skip;

#[test]
fn every_corpus_file_matches_the_manifest() {
    let rows = corpus();
    let expected = if shared_or_skip("the whole corpus").is_some() {
        29
    } else {
        12
    };
    assert!(
        rows.len() >= expected,
        "expected at least {expected} files, found {}",
        rows.len()
    );
    for row in rows {
        let bvh = kinema_bvh::load(row.path()).unwrap_or_else(|e| panic!("{}: {e}", row.file));
        assert_eq!(
            bvh.skeleton().joints().len(),
            row.joints,
            "{}: joints",
            row.file
        );
        assert_eq!(
            bvh.skeleton().end_sites().len(),
            row.end_sites,
            "{}: End Sites",
            row.file
        );
        assert_eq!(
            Some(bvh.motion().frame_count()),
            row.data_rows,
            "{}: frames",
            row.file
        );
        if let Some(frame_time) = row.frame_time {
            assert!(
                (bvh.motion().frame_time() - frame_time).abs() < 1e-9,
                "{}: frame time",
                row.file
            );
        }
        assert_eq!(
            bvh.motion().values().len(),
            bvh.motion().frame_count() * bvh.motion().channel_count()
        );
        assert_eq!(bvh.motion().channel_count(), bvh.skeleton().channel_count());
    }
}

#[test]
fn the_truncated_capture_loads_as_a_skeleton_with_a_warning() {
    let Some(shared) = shared_or_skip("the_truncated_capture_loads_as_a_skeleton_with_a_warning")
    else {
        return;
    };
    let path = shared.join("corpus/bvhio_bar_truncated.bvh");
    let bvh = kinema_bvh::load(path).unwrap();
    assert_eq!(bvh.motion().frame_count(), 0);
    assert_eq!(
        bvh.warnings().iter().map(|w| w.kind()).collect::<Vec<_>>(),
        [&WarningKind::FrameCountMismatch {
            declared: 3066,
            found: 0
        }]
    );
}

#[test]
fn clean_corpus_files_give_no_warnings() {
    for row in corpus()
        .iter()
        .filter(|row| row.file != "bvhio_bar_truncated.bvh")
    {
        let bvh = kinema_bvh::load(row.path()).unwrap();
        assert!(
            bvh.warnings().is_empty(),
            "{}: {:?}",
            row.file,
            bvh.warnings()
        );
    }
}

#[test]
fn every_malformed_file_fails_at_the_right_line() {
    let Some(shared) = shared_or_skip("every_malformed_file_fails_at_the_right_line") else {
        return;
    };
    let expected = [
        (
            "bvhio_a_motion_only.bvh",
            1,
            1,
            "expected `HIERARCHY`, found `0`",
        ),
        (
            "fairmotion_01_01_merge_conflict.bvh",
            2939,
            1,
            "expected a number, found `<<<<<<<`",
        ),
        (
            "wojtek_sword_attack_annotated.bvh",
            2,
            1,
            "expected `ROOT`, found `0`",
        ),
    ];
    let malformed: Vec<_> = manifest()
        .into_iter()
        .filter(|row| row.dir == "malformed")
        .collect();
    assert_eq!(
        malformed.len(),
        expected.len(),
        "a malformed file has no expectation here"
    );
    for (file, line, column, message) in expected {
        let path = shared.join("malformed").join(file);
        match kinema_bvh::load(&path) {
            Err(LoadError::Parse(error)) => {
                assert_eq!(
                    (error.line(), error.column()),
                    (line, column),
                    "{file}: {error}"
                );
                assert_eq!(error.kind().to_string(), message, "{file}");
            }
            other => panic!("{file}: expected a parse error, got {other:?}"),
        }
    }
}

#[test]
fn streaming_and_in_memory_parses_agree_whatever_the_chunk_size() {
    for row in corpus() {
        let bytes = std::fs::read(row.path()).unwrap();
        let whole = kinema_bvh::parse(&bytes).unwrap();
        for (first, motion) in [(1, 1), (7, 13), (64, 4096), (1000, 100_000)] {
            let streamed =
                kinema_bvh::read_in_chunks(&bytes[..], Some(bytes.len() as u64), first, motion)
                    .unwrap_or_else(|e| panic!("{} in chunks of {first}/{motion}: {e}", row.file));
            assert!(
                streamed == whole,
                "{} in chunks of {first}/{motion} differs",
                row.file
            );
        }
        // Loaded on one thread, as a library's workers do (two for a file over 1 MB else).
        let alone = kinema_bvh::load_on_this_thread(row.path()).unwrap();
        assert!(alone == whole, "{} loaded on one thread differs", row.file);
    }
}

#[test]
fn streaming_reports_the_same_error_lines() {
    let Some(shared) = shared_or_skip("streaming_reports_the_same_error_lines") else {
        return;
    };
    for name in [
        "fairmotion_01_01_merge_conflict.bvh",
        "wojtek_sword_attack_annotated.bvh",
    ] {
        let bytes = std::fs::read(shared.join("malformed").join(name)).unwrap();
        let whole = kinema_bvh::parse(&bytes).unwrap_err();
        for motion in [3, 4096, 65_536] {
            match kinema_bvh::read_in_chunks(&bytes[..], None, 512, motion) {
                Err(LoadError::Parse(error)) => assert_eq!(error, whole, "{name} chunk {motion}"),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}

#[test]
fn writing_and_parsing_back_gives_the_same_skeleton_and_motion() {
    for row in corpus() {
        let original = kinema_bvh::load(row.path()).unwrap();
        let text = kinema_bvh::to_string(&original).unwrap();
        let reparsed = kinema_bvh::parse(text.as_bytes())
            .unwrap_or_else(|e| panic!("{}: written file does not parse: {e}", row.file));
        assert!(
            reparsed.skeleton() == original.skeleton(),
            "{}: skeleton differs",
            row.file
        );
        let same_values = reparsed.motion().values().len() == original.motion().values().len()
            && reparsed
                .motion()
                .values()
                .iter()
                .zip(original.motion().values())
                .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(same_values, "{}: motion values differ", row.file);
        assert_eq!(
            reparsed.motion().frame_time(),
            original.motion().frame_time(),
            "{}",
            row.file
        );
        assert_eq!(
            reparsed.motion().frame_count(),
            original.motion().frame_count(),
            "{}",
            row.file
        );
    }
}
