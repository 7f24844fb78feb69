//! The real-world BVH dialects the parser accepts, each in a small hand-made file.

use kinema_bvh::{ChannelKind, WarningKind, parse};

const BASE: &str = "HIERARCHY
ROOT Hips
{
\tOFFSET 0 0 0
\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
\tJOINT Chest
\t{
\t\tOFFSET 0 10 0
\t\tCHANNELS 3 Zrotation Xrotation Yrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 0 5 0
\t\t}
\t}
}
MOTION
Frames: 2
Frame Time: 0.033333
1 2 3 4 5 6 7 8 9
10 20 30 40 50 60 70 80 90
";

fn frames(text: &str) -> Vec<Vec<f32>> {
    let bvh = parse(text.as_bytes()).unwrap_or_else(|e| panic!("{e}\n{text}"));
    bvh.motion().frames().map(<[f32]>::to_vec).collect()
}

#[test]
fn line_endings_lf_crlf_and_cr_parse_alike() {
    let expected = parse(BASE.as_bytes()).unwrap();
    for ending in ["\r\n", "\r"] {
        let text = BASE.replace('\n', ending);
        let bvh = parse(text.as_bytes()).unwrap();
        assert_eq!(bvh, expected, "{ending:?}");
    }
}

#[test]
fn bom_blank_lines_spaces_and_tabs_are_whitespace() {
    let text = format!(
        "\u{feff}\n\n{}",
        BASE.replace('\t', "  \t ")
            .replace("MOTION\n", "\nMOTION\n\n")
    );
    assert_eq!(
        parse(text.as_bytes()).unwrap(),
        parse(BASE.as_bytes()).unwrap()
    );
}

#[test]
fn keywords_and_channel_names_in_any_case() {
    let text = BASE
        .replace("HIERARCHY", "hierarchy")
        .replace("ROOT", "Root")
        .replace("OFFSET", "offset")
        .replace("CHANNELS", "Channels")
        .replace("JOINT", "joint")
        .replace("End Site", "END SITE")
        .replace("Xposition", "XPOSITION")
        .replace("Zrotation", "zrotation")
        .replace("MOTION", "Motion")
        .replace("Frames:", "FRAMES:")
        .replace("Frame Time:", "frame time:");
    assert_eq!(
        parse(text.as_bytes()).unwrap(),
        parse(BASE.as_bytes()).unwrap()
    );
}

#[test]
fn frame_header_spacing_variants() {
    for (frames, time) in [
        ("Frames:2", "Frame Time:0.033333"),
        ("Frames:\t2", "Frame Time:\t0.033333"),
        ("Frames : 2", "Frame Time : 0.033333"),
        ("Frames:  2  ", "FrameTime: 0.033333"),
        ("Frames: 2", "Frame  Time:   .033333"),
    ] {
        let text = BASE
            .replace("Frames: 2", frames)
            .replace("Frame Time: 0.033333", time);
        let bvh = parse(text.as_bytes()).unwrap_or_else(|e| panic!("{frames} / {time}: {e}"));
        assert_eq!(bvh.motion().frame_count(), 2);
        assert!(
            (bvh.motion().frame_time() - 0.033333).abs() < 1e-12,
            "{time}"
        );
    }
}

#[test]
fn number_spellings() {
    let text = BASE.replace(
        "1 2 3 4 5 6 7 8 9",
        "1e0 +2 3. .4e1 5E+00 6.000 -0 8e-0 9.0000000000000000000001",
    );
    let rows = frames(&text);
    assert_eq!(rows[0], [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, -0.0, 8.0, 9.0]);
    assert!(rows[0][6].is_sign_negative(), "-0 keeps its sign");
}

#[test]
fn rows_may_wrap_across_lines() {
    let text = BASE.replace("1 2 3 4 5 6 7 8 9\n", "1 2 3\n4 5 6 7\n8\n9 ");
    assert_eq!(frames(&text), frames(BASE));
}

#[test]
fn names_with_spaces_colons_dots_and_dashes() {
    let text = BASE
        .replace("ROOT Hips", "ROOT mixamorig:Hips")
        .replace("JOINT Chest", "JOINT Left Upper.Arm-2 ");
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton().joints()[0].name(), "mixamorig:Hips");
    assert_eq!(bvh.skeleton().joints()[1].name(), "Left Upper.Arm-2");
    assert_eq!(bvh.skeleton().end_site_names(), ["Left Upper.Arm-2_End"]);
}

#[test]
fn opening_brace_on_the_name_line() {
    let text = BASE
        .replace("ROOT Hips\n{", "ROOT Hips {")
        .replace("JOINT Chest\n\t{", "JOINT Chest{");
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton(), parse(BASE.as_bytes()).unwrap().skeleton());
}

#[test]
fn any_channel_subset_and_order_maps_to_motion_columns() {
    let text = BASE.replace(
        "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
        "CHANNELS 2 Yrotation Zposition",
    );
    let text = text.replace("CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 0");
    let text = text.replace(
        "1 2 3 4 5 6 7 8 9\n10 20 30 40 50 60 70 80 90\n",
        "1 2\n3 4\n",
    );
    let bvh = parse(text.as_bytes()).unwrap();
    let hips = &bvh.skeleton().joints()[0];
    assert_eq!(hips.channels()[0].kind(), ChannelKind::Yrotation);
    assert_eq!(hips.channels()[1].kind(), ChannelKind::Zposition);
    assert_eq!(
        (
            hips.channels()[0].motion_index(),
            hips.channels()[1].motion_index()
        ),
        (0, 1)
    );
    assert!(bvh.skeleton().joints()[1].channels().is_empty());
    assert_eq!(bvh.motion().frame(1).unwrap(), [3.0, 4.0]);
}

#[test]
fn frame_count_disagreeing_with_rows_warns_and_keeps_complete_rows() {
    let text = BASE
        .replace("Frames: 2", "Frames: 5")
        .replace("70 80 90\n", "70 80 90\n1 2 3\n");
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.motion().frame_count(), 2);
    let kinds: Vec<_> = bvh.warnings().iter().map(|w| w.kind().clone()).collect();
    assert_eq!(
        kinds,
        [
            WarningKind::IncompleteLastRow {
                values: 3,
                expected: 9
            },
            WarningKind::FrameCountMismatch {
                declared: 5,
                found: 2
            },
        ]
    );
    assert_eq!(
        bvh.warnings()[1].line(),
        17,
        "the warning points at the Frames: line"
    );
}

#[test]
fn huge_declared_frame_count_reserves_nothing_for_it() {
    let text = BASE.replace("Frames: 2", "Frames: 99999999999");
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.motion().frame_count(), 2);
    let capacity = |bvh: kinema_bvh::Bvh| bvh.into_parts().1.into_values().capacity();
    let parsed = capacity(bvh);
    assert!(parsed < 1000, "capacity {parsed}");
    let streamed = kinema_bvh::read(text.as_bytes(), Some(text.len() as u64)).unwrap();
    assert!(capacity(streamed) < 1000);
}

#[test]
fn no_motion_section_gives_the_skeleton_with_zero_frames() {
    let text = &BASE[..BASE.find("MOTION").unwrap()];
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton().joints().len(), 2);
    assert_eq!(bvh.motion().frame_count(), 0);
    assert_eq!(bvh.motion().channel_count(), 9);
    assert_eq!(bvh.warnings()[0].kind(), &WarningKind::NoMotionSection);
}

#[test]
fn several_roots_and_several_end_sites_under_one_joint() {
    let text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nEnd Site\n{\nOFFSET 1 0 0\n}\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\nROOT B\n{\nOFFSET 0 0 0\nCHANNELS 1 Yrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n1 2 3 4\n";
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton().roots().collect::<Vec<_>>(), [0, 1]);
    assert_eq!(bvh.skeleton().end_site_names(), ["A_End", "A_End2"]);
    assert_eq!(bvh.skeleton().joints()[1].channels()[0].motion_index(), 3);
}

#[test]
fn a_joint_named_end_is_a_joint() {
    let text = BASE.replace("JOINT Chest", "JOINT End");
    assert_eq!(
        parse(text.as_bytes()).unwrap().skeleton().joints()[1].name(),
        "End"
    );
}

#[test]
fn hundred_thousand_deep_hierarchy_parses_and_writes_without_recursion() {
    const DEPTH: usize = 100_000;
    let mut text = String::from("HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n");
    for depth in 1..DEPTH {
        text.push_str(&format!(
            "JOINT J{depth}\n{{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n"
        ));
    }
    text.push_str("End Site\n{\nOFFSET 0 1 0\n}\n");
    text.push_str(&"}\n".repeat(DEPTH));
    text.push_str("MOTION\nFrames: 1\nFrame Time: 0.1\n");
    text.push_str(&"0 ".repeat(DEPTH));
    text.push('\n');
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton().joints().len(), DEPTH);
    assert_eq!(bvh.skeleton().joints()[DEPTH - 1].parent(), Some(DEPTH - 2));
    let written = kinema_bvh::to_string(&bvh).unwrap();
    assert!(
        written.len() < 100 * text.len(),
        "indentation must not grow without bound"
    );
    assert_eq!(
        parse(written.as_bytes()).unwrap().skeleton(),
        bvh.skeleton()
    );
}

#[test]
fn zero_or_negative_frame_time_warns_and_uses_30_fps() {
    let text = BASE.replace("Frame Time: 0.033333", "Frame Time: 0");
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.motion().frame_time(), 1.0 / 30.0);
    assert!(matches!(
        bvh.warnings()[0].kind(),
        &WarningKind::InvalidFrameTime { .. }
    ));
}

#[test]
fn missing_offset_warns_and_uses_zero() {
    let text = BASE.replace("\t\tOFFSET 0 10 0\n", "");
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton().joints()[1].offset(), [0.0; 3]);
    assert_eq!(
        bvh.warnings()[0].kind(),
        &WarningKind::MissingOffset {
            joint: "Chest".into()
        }
    );
    assert_eq!(
        (bvh.warnings()[0].line(), bvh.warnings()[0].column()),
        (6, 2)
    );
}

/// Parses `text` in memory and streaming (at odd chunk sizes); both must agree.
fn parse_both_ways(text: &str) -> kinema_bvh::Bvh {
    let bvh = parse(text.as_bytes()).unwrap_or_else(|e| panic!("{e}\n{text}"));
    for (first, motion) in [(1, 1), (5, 17), (13, 7), (64, 3)] {
        let streamed = kinema_bvh::read_in_chunks(text.as_bytes(), None, first, motion)
            .unwrap_or_else(|e| panic!("chunks {first}/{motion}: {e}"));
        assert!(
            streamed == bvh,
            "streaming in chunks of {first}/{motion} differs"
        );
    }
    bvh
}

fn printed(bvh: &kinema_bvh::Bvh) -> Vec<String> {
    bvh.warnings().iter().map(|w| w.to_string()).collect()
}

/// Writing the parse and reading it back gives the same skeleton and motion, cleanly.
fn assert_writes_back(bvh: &kinema_bvh::Bvh) {
    let text = kinema_bvh::to_string(bvh).unwrap();
    let back = parse(text.as_bytes()).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(back.skeleton(), bvh.skeleton(), "{text}");
    assert_eq!(back.motion(), bvh.motion(), "{text}");
    assert!(back.warnings().is_empty(), "{:?}", back.warnings());
}

#[test]
fn unknown_keyword_lines_of_numbers_are_skipped_with_one_warning_per_keyword() {
    let text = BASE
        .replace(
            "\tOFFSET 0 0 0\n",
            "\tOFFSET 0 0 0\n\tROT 0.68 0 0 0.72\n\tScale 1\n",
        )
        .replace(
            "\t\tOFFSET 0 10 0\n",
            "\t\tOFFSET 0 10 0\n\t\trot -1 2e3 nan 4\n",
        )
        .replace(
            "\t\t\tOFFSET 0 5 0\n",
            "\t\t\tROT 1 2 3 4\n\t\t\tOFFSET 0 5 0\n",
        );
    let bvh = parse_both_ways(&text);
    let clean = parse(BASE.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton(), clean.skeleton());
    assert_eq!(bvh.motion(), clean.motion());
    assert_eq!(
        printed(&bvh),
        [
            "5:2: `ROT` is not a BVH keyword: skipped 3 lines that start with it and hold only \
             numbers (the first is here)",
            "6:2: `Scale` is not a BVH keyword: skipped 1 line that start with it and hold \
             only numbers (the first is here)",
        ]
    );
}

#[test]
fn a_second_offset_and_channels_pair_is_a_nested_joint_when_the_rows_hold_both() {
    let text = BASE
        .replace(
            "Yrotation\n\tJOINT Chest",
            "Yrotation\n\n\tOFFSET 1 2 3\n\tCHANNELS 2 Yrotation Xrotation\n\tJOINT Chest",
        )
        .replace("7 8 9\n", "7 8 9 -1 -2\n")
        .replace("80 90\n", "80 90 -10 -20\n");
    let bvh = parse_both_ways(&text);
    let joints = bvh.skeleton().joints();
    let names: Vec<_> = joints.iter().map(|j| j.name()).collect();
    assert_eq!(names, ["Hips", "Hips.2", "Chest"]);
    assert_eq!(joints[1].parent(), Some(0));
    assert_eq!(joints[1].offset(), [1.0, 2.0, 3.0]);
    assert_eq!(joints[1].channels()[0].kind(), ChannelKind::Yrotation);
    assert_eq!(joints[1].channels()[0].motion_index(), 6);
    // The rest of the block hangs from the implicit joint; motion columns follow file order.
    assert_eq!(joints[2].parent(), Some(1));
    assert_eq!(joints[2].channels()[0].motion_index(), 8);
    assert_eq!(bvh.skeleton().end_sites()[0].parent(), 2);
    // Columns are in file order: the implicit joint's are the row's 7th and 8th values.
    assert_eq!(bvh.motion().frame(1).unwrap()[6..8], [70.0, 80.0]);
    assert_eq!(bvh.motion().frame(1).unwrap()[8..], [90.0, -10.0, -20.0]);
    assert_eq!(
        printed(&bvh),
        [
            "7:2: `Hips` declares OFFSET and CHANNELS a second time: read as joint `Hips.2` \
             nested in `Hips`: the motion rows hold both declarations' 8 channels"
        ]
    );
    assert_writes_back(&bvh);
}

#[test]
fn a_second_channels_line_alone_nests_a_joint_at_zero_offset_and_avoids_taken_names() {
    // Frames: 3 but 2 rows: only the first line proves the second declaration.
    let text = BASE
        .replace(
            "Yrotation\n\tJOINT Chest",
            "Yrotation\n\tCHANNELS 1 Zrotation\n\tJOINT Chest",
        )
        .replace("JOINT Chest", "JOINT Hips.2")
        .replace("Frames: 2", "Frames: 3")
        .replace("7 8 9\n", "7 8 9 -1\n")
        .replace("80 90\n", "80 90 -10\n");
    let bvh = parse_both_ways(&text);
    let joints = bvh.skeleton().joints();
    assert_eq!(joints[1].name(), "Hips.3");
    assert_eq!(joints[1].offset(), [0.0; 3]);
    assert_eq!(joints[2].name(), "Hips.2");
    let kinds: Vec<_> = bvh.warnings().iter().map(|w| w.kind()).collect();
    assert_eq!(
        kinds,
        [
            &WarningKind::ImplicitJoint {
                joint: "Hips".into(),
                implicit: "Hips.3".into(),
                channels: 7,
                second_offset: false
            },
            &WarningKind::FrameCountMismatch {
                declared: 3,
                found: 2
            }
        ]
    );
    assert_eq!(
        (bvh.warnings()[0].line(), bvh.warnings()[0].column()),
        (6, 2)
    );
    assert_writes_back(&bvh);
}

#[test]
fn a_second_offset_without_a_second_channels_line_replaces_the_first() {
    let text = BASE.replace(
        "Yrotation\n\tJOINT Chest",
        "Yrotation\n\tOFFSET 4 5 6\n\tJOINT Chest",
    );
    let bvh = parse_both_ways(&text);
    assert_eq!(bvh.skeleton().joints().len(), 2);
    assert_eq!(bvh.skeleton().joints()[0].offset(), [4.0, 5.0, 6.0]);
    assert_eq!(
        printed(&bvh),
        [
            "6:2: `Hips` has a second OFFSET line and no second CHANNELS line; the last OFFSET is used"
        ]
    );
}

#[test]
fn values_past_the_declared_frames_shaped_like_rows_are_frames() {
    let text = BASE
        .replace("Frames: 2", "Frames: 1")
        .replace("70 80 90\n", "70 80 90\n-1 -2 -3 -4 -5 -6 -7 -8 -9\n");
    let bvh = parse_both_ways(&text);
    assert_eq!(bvh.motion().frame_count(), 3);
    assert_eq!(
        bvh.warnings().iter().map(|w| w.kind()).collect::<Vec<_>>(),
        [&WarningKind::FrameCountMismatch {
            declared: 1,
            found: 3
        }]
    );
}

#[test]
fn values_past_the_declared_frames_of_another_shape_are_ignored() {
    let text = BASE.replace("70 80 90\n", "70 80 90\n8 1 9 39 59\n7 9 39\n");
    let bvh = parse_both_ways(&text);
    assert_eq!(bvh.motion(), parse(BASE.as_bytes()).unwrap().motion());
    assert_eq!(
        printed(&bvh),
        [
            "21:1: 2 lines (8 values) follow the 2 frames but are not shaped like motion rows; ignored"
        ]
    );
    assert_writes_back(&bvh);
}

#[test]
fn wrapped_rows_set_the_shape_that_extra_lines_are_compared_with() {
    let wrapped = BASE
        .replace("1 2 3 4 5 6 7 8 9\n", "1 2 3 4 5\n6 7 8 9\n")
        .replace(
            "10 20 30 40 50 60 70 80 90\n",
            "10 20 30 40 50\n60 70 80 90\n",
        );
    // One more row, wrapped alike: a frame.
    let more = wrapped.replace("60 70 80 90\n", "60 70 80 90\n1 1 1 1 1\n2 2 2 2\n");
    let bvh = parse_both_ways(&more);
    assert_eq!(bvh.motion().frame_count(), 3);
    // The same nine values as one line: not the file's shape.
    let other = wrapped.replace("60 70 80 90\n", "60 70 80 90\n1 1 1 1 1 2 2 2 2\n");
    let bvh = parse_both_ways(&other);
    assert_eq!(bvh.motion().frame_count(), 2);
    let [warning] = bvh.warnings() else {
        panic!("one warning expected: {:?}", bvh.warnings());
    };
    assert_eq!((warning.line(), warning.column()), (23, 1));
    assert_eq!(
        warning.kind(),
        &WarningKind::TrailingData {
            frames: 2,
            lines: 1,
            values: 9
        }
    );
}

#[test]
fn nan_inf_and_out_of_range_motion_values_hold_the_previous_frame() {
    let text = BASE
        .replace("Frames: 2", "Frames: 3")
        .replace("1 2 3 4 5 6 7 8 9\n", "1 2 NaN 4 5 6 7 8 9\n")
        .replace(
            "10 20 30 40 50 60 70 80 90\n",
            "10 20 -inf 40 +Infinity 60 70 80 1e39\n11 21 31 41 51 61 71 81 nan\n",
        );
    let bvh = parse_both_ways(&text);
    assert_eq!(
        bvh.motion().frame(0).unwrap(),
        [1.0, 2.0, 0.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    );
    assert_eq!(
        bvh.motion().frame(1).unwrap(),
        [10.0, 20.0, 0.0, 40.0, 5.0, 60.0, 70.0, 80.0, 9.0]
    );
    assert_eq!(
        bvh.motion().frame(2).unwrap()[8],
        9.0,
        "a run holds the last real value"
    );
    assert_eq!(
        printed(&bvh),
        [
            "19:5: 5 motion values are not a finite 32-bit number (the first is `NaN`); each \
             was replaced by its channel's value in the previous frame (0 in the first frame)"
        ]
    );
    assert_writes_back(&bvh);
}

/// `BASE` with 80,000 rows of `1 2 … 9` (over a mebibyte), `token` at each (row, column).
fn large_file_with(at: &[(usize, usize)], token: &str) -> String {
    let body: String = (0..80_000)
        .map(|i| {
            let mut row: Vec<&str> = "1 2 3 4 5 6 7 8 9".split(' ').collect();
            for &(_, column) in at.iter().filter(|(r, _)| *r == i) {
                row[column] = token;
            }
            row.join(" ") + "\n"
        })
        .collect();
    let header_end = BASE.find("1 2 3").unwrap();
    format!("{}{body}", &BASE[..header_end]).replace("Frames: 2", "Frames: 80000")
}

#[test]
fn the_first_non_finite_value_is_found_by_both_scanner_threads_and_every_chunking() {
    // Over a mebibyte of rows, so that `parse` splits the motion between two threads (near
    // row 40,000); once with a non-finite value in each half, once only in the second.
    for (specials, first_row, first_column, first) in [
        (&[(10_000, 0), (60_000, 7)][..], 10_000, 1, "nan"),
        (&[(60_000, 7), (70_000, 0)][..], 60_000, 15, "nan"),
    ] {
        let text = large_file_with(specials, "nan");
        let bvh = parse(text.as_bytes()).unwrap();
        assert_eq!(
            bvh,
            kinema_bvh::parse_single_threaded(text.as_bytes()).unwrap()
        );
        for (first_read, motion_read) in [(100, 4099), (1 << 16, 1 << 20)] {
            let streamed =
                kinema_bvh::read_in_chunks(text.as_bytes(), None, first_read, motion_read).unwrap();
            assert!(streamed == bvh, "chunks {first_read}/{motion_read}");
        }
        let first_row_line = 19;
        let warning = &bvh.warnings()[0];
        assert_eq!(
            (warning.line(), warning.column()),
            (first_row_line + first_row, first_column)
        );
        assert_eq!(
            warning.kind(),
            &WarningKind::NonFiniteValues {
                count: 2,
                first: first.into(),
                held: specials
                    .iter()
                    .map(|&(row, column)| row * 9 + column)
                    .collect(),
            }
        );
        for &(row, column) in specials {
            let expected = (column + 1) as f32;
            assert_eq!(
                bvh.motion().frame(row).unwrap()[column],
                expected,
                "held from the row before"
            );
        }
    }
}

#[test]
fn a_name_ending_in_a_brace_writes_back() {
    let text = BASE.replace("JOINT Chest\n\t{", "JOINT LeftHandIndex2{ {");
    let bvh = parse_both_ways(&text);
    assert_eq!(bvh.skeleton().joints()[1].name(), "LeftHandIndex2{");
    assert_writes_back(&bvh);
}

#[test]
fn a_bad_value_in_either_half_of_a_large_file_has_its_own_line_and_column() {
    // As above, over a mebibyte so that `parse` scans two halves on two threads, each into
    // its own run of the values sized by a count of its tokens.
    for (bad_row, bad_column) in [(10_000, 4), (39_999, 8), (60_000, 0), (79_999, 3)] {
        let text = large_file_with(&[(bad_row, bad_column)], "1.#IND");
        let both = parse(text.as_bytes()).unwrap_err();
        let one = kinema_bvh::parse_single_threaded(text.as_bytes()).unwrap_err();
        assert_eq!(both, one, "row {bad_row}");
        let first_row_line = 19;
        assert_eq!(
            (both.line(), both.column()),
            (first_row_line + bad_row, 1 + 2 * bad_column),
            "row {bad_row}"
        );
    }
}
