//! Files broken the way real exporters break them, made here from real files (the batch that
//! found them is not in ../shared): each reads with one warning that names its line, and
//! with everything else of the original: its skeleton and its frames, so its positions.
//!
//! - the last `}` missing before `MOTION` (a one-joint JSON converter);
//! - no `MOTION` line, `Frames:` straight after the hierarchy (amc2bvh);
//! - no `Frame Time:` line (30 fps is assumed);
//! - the file ending right after `MOTION`, or after `Frames:` (the rest pose, 0 frames).
//!
//! What stays an error: a Python list as OFFSET, two tokens glued together.

mod common;

use common::assert_streaming_agrees;
use kinema_bvh::{Bvh, WarningKind, parse};

/// Real files of several dialects (the vendored ones, so the test runs in every clone): a
/// CMU walk with CRLF, a mixed 3/6-channel file, one with End Sites under the root.
const FILES: [&str; 3] = [
    "cmu_12_01_walk_crlf.bvh",
    "pybvh_rotation_first_root.bvh",
    "bvh_anim_test_simple.bvh",
];

fn original(name: &str) -> (String, Bvh) {
    let path = kinema_testkit::vendored_dir().join(name);
    let text = String::from_utf8(std::fs::read(&path).unwrap()).unwrap();
    let bvh = parse(text.as_bytes()).unwrap_or_else(|e| panic!("{name}: {e}"));
    (text, bvh)
}

/// The 1-based line where `needle` starts in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text.find(needle).unwrap_or_else(|| panic!("no {needle:?}"));
    text[..at].matches('\n').count() + 1
}

/// Parses `broken`, in memory and streaming, and checks that it has one more warning than
/// the original, of the kind `is_kind`, on `line`; returns what it read.
fn read_with_one_warning(
    name: &str,
    original: &Bvh,
    broken: &str,
    line: usize,
    is_kind: impl Fn(&WarningKind) -> bool,
) -> Bvh {
    assert_streaming_agrees(name, broken.as_bytes());
    let bvh = parse(broken.as_bytes()).unwrap_or_else(|e| panic!("{name}: {e}"));
    let new: Vec<_> = bvh
        .warnings()
        .iter()
        .filter(|warning| !original.warnings().contains(warning))
        .collect();
    assert_eq!(new.len(), 1, "{name}: {:?}", bvh.warnings());
    assert!(is_kind(new[0].kind()), "{name}: {}", new[0]);
    assert_eq!(new[0].line(), line, "{name}: {}", new[0]);
    bvh
}

/// Where the hierarchy's last `}` stands: the last one before `MOTION`.
fn last_brace(text: &str) -> usize {
    text[..text.find("MOTION").unwrap()].rfind('}').unwrap()
}

#[test]
fn the_last_brace_missing_before_motion_is_closed_there() {
    for name in FILES {
        let (text, bvh) = original(name);
        let at = last_brace(&text);
        let broken = format!("{}{}", &text[..at], &text[at + 1..]);
        let read = read_with_one_warning(
            name,
            &bvh,
            &broken,
            line_of(&broken, "MOTION"),
            |k| matches!(k, WarningKind::UnclosedAtMotion { blocks } if blocks.len() == 1),
        );
        assert_eq!(read.skeleton(), bvh.skeleton(), "{name}");
        assert_eq!(read.motion(), bvh.motion(), "{name}");
    }
}

#[test]
fn two_missing_braces_name_both_blocks() {
    let (text, bvh) = original("bvh_anim_test_simple.bvh");
    let mut broken = text.clone();
    for _ in 0..2 {
        let at = last_brace(&broken);
        broken.replace_range(at..=at, "");
    }
    let read = read_with_one_warning(
        "two braces",
        &bvh,
        &broken,
        line_of(&broken, "MOTION"),
        |k| matches!(k, WarningKind::UnclosedAtMotion { blocks } if blocks.len() == 2),
    );
    assert_eq!(read.skeleton(), bvh.skeleton());
    let message = read.warnings().last().unwrap().to_string();
    assert!(
        message.contains("`MOTION` before the `}` closing"),
        "{message}"
    );
}

#[test]
fn frames_without_the_motion_keyword_is_the_motion_section() {
    for name in FILES {
        let (text, bvh) = original(name);
        let motion = text.find("MOTION").unwrap();
        let next_line = motion + text[motion..].find('\n').unwrap() + 1;
        let broken = format!("{}{}", &text[..motion], &text[next_line..]);
        let read = read_with_one_warning(name, &bvh, &broken, line_of(&broken, "Frames"), |k| {
            matches!(k, WarningKind::MissingMotionKeyword)
        });
        assert_eq!(read.skeleton(), bvh.skeleton(), "{name}");
        assert_eq!(read.motion(), bvh.motion(), "{name}");
    }
}

#[test]
fn a_missing_frame_time_assumes_30_fps() {
    for name in FILES {
        let (text, bvh) = original(name);
        let time = text.find("Frame Time").unwrap();
        let next_line = time + text[time..].find('\n').unwrap() + 1;
        let broken = format!("{}{}", &text[..time], &text[next_line..]);
        let read = read_with_one_warning(name, &bvh, &broken, line_of(&text, "Frame Time"), |k| {
            matches!(k, WarningKind::MissingFrameTime)
        });
        assert_eq!(read.skeleton(), bvh.skeleton(), "{name}");
        assert_eq!(read.motion().values(), bvh.motion().values(), "{name}");
        assert_eq!(read.motion().frame_count(), bvh.motion().frame_count());
        assert!((read.motion().frame_time() - 1.0 / 30.0).abs() < 1e-12);
    }
}

#[test]
fn a_file_ending_after_motion_or_frames_is_the_rest_pose() {
    for name in FILES {
        let (text, bvh) = original(name);
        for (cut_after, after) in [("MOTION", "MOTION"), ("Frames", "Frames:")] {
            let at = text.find(cut_after).unwrap();
            let end = at + text[at..].find('\n').unwrap() + 1;
            let broken = &text[..end];
            let read = read_with_one_warning(
                name,
                &bvh,
                broken,
                line_of(&text, cut_after) + 1,
                |k| matches!(k, WarningKind::MotionHeaderCut { after: a } if *a == after),
            );
            assert_eq!(read.skeleton(), bvh.skeleton(), "{name} cut after {after}");
            assert_eq!(read.motion().frame_count(), 0, "{name} cut after {after}");
            // Without its line break, too.
            let bare = broken.trim_end();
            assert!(
                parse(bare.as_bytes()).is_ok(),
                "{name} cut after {after}, no line break"
            );
        }
    }
}

#[test]
fn a_python_list_offset_and_glued_tokens_stay_errors_with_their_place() {
    let (text, _) = original("bvh_anim_test_simple.bvh");
    let offset = text.find("OFFSET").unwrap();
    let line_end = offset + text[offset..].find('\n').unwrap();
    let line = line_of(&text, "OFFSET");
    let listed = format!("{}OFFSET [0, 0, 0]{}", &text[..offset], &text[line_end..]);
    let error = parse(listed.as_bytes()).unwrap_err();
    assert_eq!(error.line(), line, "{error}");
    assert!(error.to_string().contains("[0,"), "{error}");
    let glued = format!("{}10{}", &text[..offset], &text[offset..]);
    let error = parse(glued.as_bytes()).unwrap_err();
    assert_eq!(error.line(), line, "{error}");
    assert!(error.to_string().contains("10OFFSET"), "{error}");
}
