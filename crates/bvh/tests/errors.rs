//! Broken input: each case gives a line, a column, what was expected and what was found.

use kinema_bvh::parse;

const GOOD: &str = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3\n";

fn error_of(text: &str) -> (usize, usize, String) {
    match parse(text.as_bytes()) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(error) => (error.line(), error.column(), error.kind().to_string()),
    }
}

#[test]
#[allow(
    clippy::too_many_lines,
    reason = "one table of broken inputs and their messages"
)]
fn each_broken_input_points_at_the_problem() {
    let cases: Vec<(String, (usize, usize, &str))> = vec![
        (
            String::new(),
            (1, 1, "expected `HIERARCHY`, found end of file"),
        ),
        (
            "HIERARCHY\n".into(),
            (2, 1, "expected `ROOT`, found end of file"),
        ),
        (
            GOOD.replace("ROOT Hips", "ROOT"),
            (2, 5, "expected a joint name, found end of line"),
        ),
        (
            GOOD.replace("OFFSET 0 0 0", "OFFSET 0 zero 0"),
            (4, 12, "expected a number, found `zero`"),
        ),
        (
            GOOD.replace("OFFSET 0 0 0", "OFFSET 0 0"),
            (5, 3, "expected a number, found `CHANNELS`"),
        ),
        (
            GOOD.replace("CHANNELS 3", "CHANNELS 9"),
            (5, 12, "expected a channel count from 0 to 6, found `9`"),
        ),
        (
            GOOD.replace("CHANNELS 3", "CHANNELS -1"),
            (5, 12, "expected a channel count from 0 to 6, found `-1`"),
        ),
        (
            GOOD.replace("Yposition", "Yspin"),
            (
                5,
                24,
                "expected a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation), found `Yspin`",
            ),
        ),
        (
            GOOD.replace("Zposition", "Xposition"),
            (5, 34, "channel Xposition is listed twice for `Hips`"),
        ),
        (
            GOOD.replace("  End Site", "  CHANNELS 1 Xrotation\n  End Site"),
            (
                6,
                3,
                "`Hips` has a second CHANNELS line; expected one per joint",
            ),
        ),
        (
            GOOD.replace("  End Site\n  {", "  End Site\n  ["),
            (7, 3, "expected `{`, found `[`"),
        ),
        (
            GOOD.replace("End Site", "End Point"),
            (6, 7, "expected `Site` after `End`, found `Point`"),
        ),
        (
            GOOD.replace("  End Site", "  Bone X"),
            (
                6,
                3,
                "expected OFFSET, CHANNELS, JOINT, End Site or `}`, found `Bone`",
            ),
        ),
        (
            GOOD.replace("    OFFSET 0 1 0\n", "    CHANNELS 0\n"),
            (
                8,
                5,
                "expected OFFSET or `}` in an End Site, found `CHANNELS`",
            ),
        ),
        (
            GOOD[..GOOD.find("}\nMOTION").unwrap()].to_owned(),
            (
                10,
                1,
                "expected `}` closing `Hips` (opened at line 2), found end of file",
            ),
        ),
        (
            GOOD.replace("}\nMOTION", "}\n}\nMOTION"),
            (11, 1, "expected `ROOT` or `MOTION`, found `}`"),
        ),
        (
            GOOD.replace("Frames: 1", "Frames: many"),
            (
                12,
                9,
                "expected a frame count after `Frames:`, found `many`",
            ),
        ),
        (
            GOOD.replace("Frames: 1", "Frames:"),
            (
                12,
                8,
                "expected a frame count after `Frames:`, found end of line",
            ),
        ),
        (
            GOOD.replace("Frames: 1", "Rows: 1"),
            (12, 1, "expected `Frames: N`, found `Rows:`"),
        ),
        (
            GOOD.replace("Frame Time: 0.5", "Frame Time: fast"),
            (13, 13, "expected seconds after `Frame Time:`, found `fast`"),
        ),
        // No `Frame Time:` line at all reads, with a warning (exporter_breaks.rs).
        (
            GOOD.replace("1 2 3\n", "1 2,5 3\n"),
            (14, 3, "expected a number, found `2,5`"),
        ),
        // In MOTION rows such values are held from the previous frame (dialects.rs); in an
        // OFFSET they stay errors.
        (
            GOOD.replace("OFFSET 0 1 0", "OFFSET 0 1 1e39"),
            (
                8,
                16,
                "expected a finite number that fits in 32 bits, found `1e39`",
            ),
        ),
        (
            GOOD.replace("OFFSET 0 0 0", "OFFSET 0 nan 0"),
            (
                4,
                12,
                "expected a finite number that fits in 32 bits, found `nan`",
            ),
        ),
        (
            GOOD.replace("1 2 3\n", "1 2 3\n\u{0}\n"),
            (15, 1, "expected a number, found `\\u{0}`"),
        ),
        (
            GOOD.replace("Frames: 1", "Frames: 1\r\n")
                .replace('\n', "\r\n")
                .replace("1 2 3", "1 2 x"),
            (16, 5, "expected a number, found `x`"),
        ),
        (
            GOOD.replace("ROOT Hips", "ROOT Hüfte\n{ OFFSET 0 0 zé"),
            (3, 14, "expected a number, found `zé`"),
        ),
    ];
    for (text, (line, column, message)) in cases {
        let got = error_of(&text);
        assert_eq!(
            got,
            (line, column, message.to_owned()),
            "for input:\n{text}"
        );
    }
}

#[test]
fn long_or_binary_tokens_are_shortened_and_escaped() {
    let junk = format!("{}\u{1b}[31m", "x".repeat(100));
    let (_, _, message) = error_of(&GOOD.replace("1 2 3", &junk));
    assert!(message.len() < 120, "{message}");
    assert!(
        message.contains('…') && !message.contains('\u{1b}'),
        "{message}"
    );
}

#[test]
fn display_is_line_colon_column_then_message() {
    let error = parse(b"HIERARCHY\nJOINT X\n").unwrap_err();
    assert_eq!(error.to_string(), "2:1: expected `ROOT`, found `JOINT`");
}

/// The error of `text`, which the streaming reader must give too.
fn error_both_ways(text: &str) -> (usize, usize, String) {
    let error = error_of(text);
    for (first, motion) in [(1, 1), (5, 17), (64, 3)] {
        match kinema_bvh::read_in_chunks(text.as_bytes(), None, first, motion) {
            Err(kinema_bvh::LoadError::Parse(e)) => assert_eq!(
                (e.line(), e.column(), e.kind().to_string()),
                error,
                "chunks {first}/{motion}"
            ),
            other => panic!("chunks {first}/{motion}: {other:?}\n{text}"),
        }
    }
    error
}

#[test]
fn what_the_lenient_rules_do_not_cover_stays_an_error() {
    const IN_JOINT: &str = "expected OFFSET, CHANNELS, JOINT, End Site or `}`, found `ROT`";
    const SECOND_CHANNELS: &str = "`Hips` has a second CHANNELS line; expected one per joint";
    let second_channels = "  CHANNELS 1 Xrotation\n  End Site";
    let cases: Vec<(String, (usize, usize, &str))> = vec![
        // An unknown word not followed by numbers only.
        (
            GOOD.replace("  End Site", "  ROT\n  End Site"),
            (6, 3, IN_JOINT),
        ),
        (
            GOOD.replace("  End Site", "  ROT 1 x\n  End Site"),
            (6, 3, IN_JOINT),
        ),
        // Not at the start of its line.
        (
            GOOD.replace("OFFSET 0 0 0", "OFFSET 0 0 0 ROT 1"),
            (4, 16, IN_JOINT),
        ),
        (
            GOOD.replace("    OFFSET 0 1 0", "    OFFSET 0 1 0\n    ROT"),
            (9, 5, "expected OFFSET or `}` in an End Site, found `ROT`"),
        ),
        // A BVH keyword is never skipped, numbers or not.
        (
            GOOD.replace("  End Site", "  ROOT 1 2\n  End Site"),
            (
                6,
                3,
                "expected OFFSET, CHANNELS, JOINT, End Site or `}`, found `ROOT`",
            ),
        ),
        // A second declaration after a child of the block.
        (
            GOOD.replace("  }\n}", "  }\n  CHANNELS 1 Xrotation\n}")
                .replace("1 2 3\n", "1 2 3 4\n"),
            (10, 3, SECOND_CHANNELS),
        ),
        // A second declaration the rows do not prove: the error points at its CHANNELS.
        (
            GOOD.replace(
                "  End Site",
                "  OFFSET 1 1 1\n  CHANNELS 1 Xrotation\n  End Site",
            ),
            (7, 3, SECOND_CHANNELS),
        ),
        // ... even when the header or the motion fails later, or there is no motion.
        (
            GOOD.replace("  End Site", second_channels)
                .replace("Frames: 1", "Frames: x"),
            (6, 3, SECOND_CHANNELS),
        ),
        (
            GOOD.replace("  End Site", second_channels)
                .replace("1 2 3\n", "1 2 3\n4 5 x\n"),
            (6, 3, SECOND_CHANNELS),
        ),
        (
            GOOD[..GOOD.find("MOTION").unwrap()].replace("  End Site", second_channels),
            (6, 3, SECOND_CHANNELS),
        ),
        // Proven by the first line: the later motion error stands.
        (
            GOOD.replace("  End Site", second_channels)
                .replace("1 2 3\n", "1 2 3 4\n5 6 x\n"),
            (16, 5, "expected a number, found `x`"),
        ),
        // A third CHANNELS line fails the header, so the second one is unproven and, being
        // first in the file, is the error (as it was before second declarations were read).
        (
            GOOD.replace(
                "  End Site",
                "  CHANNELS 1 Xrotation\n  CHANNELS 1 Yrotation\n  End Site",
            )
            .replace("1 2 3\n", "1 2 3 4 5\n"),
            (6, 3, SECOND_CHANNELS),
        ),
    ];
    for (text, (line, column, message)) in cases {
        assert_eq!(
            error_both_ways(&text),
            (line, column, message.to_owned()),
            "for input:\n{text}"
        );
    }
}

#[test]
fn channels_after_a_child_are_refused_at_the_channels_line() {
    let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n JOINT Leg\n {\n  OFFSET 0 -1 0\n  CHANNELS 1 Xrotation\n }\n CHANNELS 1 Yrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2\n";
    let error = kinema_bvh::parse(text.as_bytes()).unwrap_err();
    assert_eq!((error.line(), error.column()), (10, 2));
    assert_eq!(
        error.kind().to_string(),
        "`Hips` lists its CHANNELS after a child JOINT or End Site; expected CHANNELS before the joint's children"
    );
}
