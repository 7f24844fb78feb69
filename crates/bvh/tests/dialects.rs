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
    (0..bvh.motion.frame_count)
        .map(|f| bvh.motion.frame(f).to_vec())
        .collect()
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
        assert_eq!(bvh.motion.frame_count, 2);
        assert!((bvh.motion.frame_time - 0.033333).abs() < 1e-12, "{time}");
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
    assert_eq!(bvh.skeleton.joints[0].name, "mixamorig:Hips");
    assert_eq!(bvh.skeleton.joints[1].name, "Left Upper.Arm-2");
    assert_eq!(bvh.skeleton.end_site_names(), ["Left Upper.Arm-2_End"]);
}

#[test]
fn opening_brace_on_the_name_line() {
    let text = BASE
        .replace("ROOT Hips\n{", "ROOT Hips {")
        .replace("JOINT Chest\n\t{", "JOINT Chest{");
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton, parse(BASE.as_bytes()).unwrap().skeleton);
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
    let hips = &bvh.skeleton.joints[0];
    assert_eq!(hips.channels[0].kind, ChannelKind::Yrotation);
    assert_eq!(hips.channels[1].kind, ChannelKind::Zposition);
    assert_eq!(
        (hips.channels[0].motion_index, hips.channels[1].motion_index),
        (0, 1)
    );
    assert!(bvh.skeleton.joints[1].channels.is_empty());
    assert_eq!(bvh.motion.frame(1), [3.0, 4.0]);
}

#[test]
fn frame_count_disagreeing_with_rows_warns_and_keeps_complete_rows() {
    let text = BASE
        .replace("Frames: 2", "Frames: 5")
        .replace("70 80 90\n", "70 80 90\n1 2 3\n");
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.motion.frame_count, 2);
    let kinds: Vec<_> = bvh.warnings.iter().map(|w| w.kind.clone()).collect();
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
        bvh.warnings[1].line, 17,
        "the warning points at the Frames: line"
    );
}

#[test]
fn huge_declared_frame_count_reserves_nothing_for_it() {
    let text = BASE.replace("Frames: 2", "Frames: 99999999999");
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.motion.frame_count, 2);
    assert!(
        bvh.motion.values.capacity() < 1000,
        "capacity {}",
        bvh.motion.values.capacity()
    );
    let streamed = kinema_bvh::read(text.as_bytes(), Some(text.len() as u64)).unwrap();
    assert!(streamed.motion.values.capacity() < 1000);
}

#[test]
fn no_motion_section_gives_the_skeleton_with_zero_frames() {
    let text = &BASE[..BASE.find("MOTION").unwrap()];
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton.joints.len(), 2);
    assert_eq!(bvh.motion.frame_count, 0);
    assert_eq!(bvh.motion.channel_count, 9);
    assert_eq!(bvh.warnings[0].kind, WarningKind::NoMotionSection);
}

#[test]
fn several_roots_and_several_end_sites_under_one_joint() {
    let text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nEnd Site\n{\nOFFSET 1 0 0\n}\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\nROOT B\n{\nOFFSET 0 0 0\nCHANNELS 1 Yrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n1 2 3 4\n";
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton.roots().collect::<Vec<_>>(), [0, 1]);
    assert_eq!(bvh.skeleton.end_site_names(), ["A_End", "A_End2"]);
    assert_eq!(bvh.skeleton.joints[1].channels[0].motion_index, 3);
}

#[test]
fn a_joint_named_end_is_a_joint() {
    let text = BASE.replace("JOINT Chest", "JOINT End");
    assert_eq!(
        parse(text.as_bytes()).unwrap().skeleton.joints[1].name,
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
    assert_eq!(bvh.skeleton.joints.len(), DEPTH);
    assert_eq!(bvh.skeleton.joints[DEPTH - 1].parent, Some(DEPTH - 2));
    let written = kinema_bvh::to_string(&bvh);
    assert!(
        written.len() < 100 * text.len(),
        "indentation must not grow without bound"
    );
    assert_eq!(parse(written.as_bytes()).unwrap().skeleton, bvh.skeleton);
}

#[test]
fn zero_or_negative_frame_time_warns_and_uses_30_fps() {
    let text = BASE.replace("Frame Time: 0.033333", "Frame Time: 0");
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.motion.frame_time, 1.0 / 30.0);
    assert!(matches!(
        bvh.warnings[0].kind,
        WarningKind::InvalidFrameTime { .. }
    ));
}

#[test]
fn missing_offset_warns_and_uses_zero() {
    let text = BASE.replace("\t\tOFFSET 0 10 0\n", "");
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton.joints[1].offset, [0.0; 3]);
    assert_eq!(
        bvh.warnings[0].kind,
        WarningKind::MissingOffset {
            joint: "Chest".into()
        }
    );
    assert_eq!((bvh.warnings[0].line, bvh.warnings[0].column), (6, 2));
}
