//! The writer puts back every name and shape the parser can produce, and refuses, before
//! writing anything, data that would read back different.

use kinema_bvh::{
    Bvh, Channel, ChannelKind, EndSite, Joint, Motion, Skeleton, WriteError, parse, to_string,
};

fn joint(name: &str, parent: Option<usize>, kinds: &[ChannelKind], first_column: usize) -> Joint {
    Joint {
        name: name.to_owned(),
        parent,
        offset: [0.0, 1.0, 0.0],
        channels: kinds
            .iter()
            .enumerate()
            .map(|(n, &kind)| Channel {
                kind,
                motion_index: first_column + n,
            })
            .collect(),
    }
}

/// Hips (2 channels) → Chest (1 channel) → End Site; two frames.
fn two_joints() -> Bvh {
    let skeleton = Skeleton {
        joints: vec![
            joint(
                "Hips",
                None,
                &[ChannelKind::Xposition, ChannelKind::Zrotation],
                0,
            ),
            joint("Chest", Some(0), &[ChannelKind::Yrotation], 2),
        ],
        end_sites: vec![EndSite {
            parent: 1,
            offset: [0.0, 2.0, 0.0],
            joints_before: 2,
        }],
    };
    Bvh {
        skeleton,
        motion: Motion {
            frame_time: 0.5,
            frame_count: 2,
            channel_count: 3,
            values: vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
        },
        warnings: Vec::new(),
    }
}

fn round_trip(bvh: &Bvh) -> Bvh {
    let text = to_string(bvh).unwrap();
    parse(text.as_bytes()).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

#[test]
fn every_name_the_parser_reads_writes_back() {
    for (line, name) in [
        ("JOINT LeftHandIndex2{ {", "LeftHandIndex2{"),
        ("JOINT { {", "{"),
        ("JOINT a { {", "a {"),
        ("JOINT {{", "{"),
        ("JOINT }\n{", "}"),
        ("JOINT {x\n{", "{x"),
        ("JOINT x}\n{", "x}"),
        ("JOINT Left Upper.Arm\t2\n{", "Left Upper.Arm\t2"),
        ("JOINT mixamorig:Hand#\n{", "mixamorig:Hand#"),
        ("JOINT x\u{b}{", "x"),
        ("JOINT Hüfte\u{a0}\n{", "Hüfte\u{a0}"),
    ] {
        let text = format!(
            "HIERARCHY\nROOT Hips\n{{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n{line}\nOFFSET 0 1 0\n\
             CHANNELS 1 Yrotation\n}}\n}}\nMOTION\nFrames: 1\nFrame Time: 1\n1 2\n"
        );
        let bvh = parse(text.as_bytes()).unwrap_or_else(|e| panic!("{line:?}: {e}"));
        assert_eq!(bvh.skeleton.joints[1].name, name, "{line:?}");
        assert_eq!(round_trip(&bvh).skeleton, bvh.skeleton, "{line:?}");
    }
}

#[test]
fn names_that_cannot_be_written_are_refused_naming_the_joint() {
    for (name, message) in [
        ("", "joint 1 has an empty name"),
        (
            "Left\nArm",
            "joint 1 `Left\nArm` has a line break in its name",
        ),
        ("Arm\r", "joint 1 `Arm\r` has a line break in its name"),
        (
            " Arm",
            "joint 1 ` Arm` starts or ends with whitespace, which a reader drops from names",
        ),
        (
            "Arm\t",
            "joint 1 `Arm\t` starts or ends with whitespace, which a reader drops from names",
        ),
    ] {
        let mut bvh = two_joints();
        bvh.skeleton.joints[1].name = name.to_owned();
        let error = to_string(&bvh).unwrap_err();
        assert_eq!(error.to_string(), message);
        // `write` refuses too, as InvalidInput, and writes nothing.
        let mut out = Vec::new();
        let error = kinema_bvh::write(&bvh, &mut out).unwrap_err();
        assert_eq!(error.kind(), std::io::ErrorKind::InvalidInput);
        assert_eq!(error.to_string(), message);
        assert!(out.is_empty());
    }
}

#[test]
fn a_hierarchy_out_of_pre_order_is_refused() {
    let mut bvh = two_joints();
    bvh.skeleton.joints[0].parent = Some(1);
    assert!(matches!(
        to_string(&bvh),
        Err(WriteError::OutOfOrder { index: 0, .. })
    ));

    // A third joint under Hips, then one under Chest, whose subtree has closed.
    let mut bvh = two_joints();
    bvh.skeleton.end_sites.clear();
    bvh.skeleton
        .joints
        .push(joint("Neck", Some(0), &[], bvh.motion.channel_count));
    bvh.skeleton
        .joints
        .push(joint("Late", Some(1), &[], bvh.motion.channel_count));
    assert!(matches!(
        to_string(&bvh),
        Err(WriteError::OutOfOrder { index: 3, .. })
    ));

    for (parent, joints_before) in [(5, 2), (1, 0), (1, 3)] {
        let mut bvh = two_joints();
        bvh.skeleton.end_sites[0] = EndSite {
            parent,
            offset: [0.0; 3],
            joints_before,
        };
        assert!(
            matches!(
                to_string(&bvh),
                Err(WriteError::EndSiteOutOfPlace { index: 0, .. })
            ),
            "parent {parent}, joints_before {joints_before}"
        );
    }
}

#[test]
fn end_sites_go_back_where_they_stood() {
    let text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0\nEnd Site\n{\nOFFSET 1 0 0\n}\n\
                JOINT B\n{\nOFFSET 0 0 0\nCHANNELS 0\nEnd Site\n{\nOFFSET 2 0 0\n}\n}\n\
                End Site\n{\nOFFSET 3 0 0\n}\n}\nMOTION\nFrames: 0\nFrame Time: 1\n";
    let bvh = parse(text.as_bytes()).unwrap();
    assert_eq!(bvh.skeleton.end_site_names(), ["A_End", "B_End", "A_End2"]);
    assert_eq!(round_trip(&bvh).skeleton, bvh.skeleton);
}

#[test]
fn bad_channels_motion_and_numbers_are_refused() {
    let mut bvh = two_joints();
    let again = bvh.skeleton.joints[1].channels[0];
    bvh.skeleton.joints[1].channels.push(again);
    assert!(matches!(
        to_string(&bvh),
        Err(WriteError::DuplicateChannel { .. })
    ));

    let mut bvh = two_joints();
    bvh.motion.values.pop();
    assert_eq!(
        to_string(&bvh).unwrap_err().to_string(),
        "the motion holds 5 values, not 2 frames of 3"
    );

    let mut bvh = two_joints();
    bvh.motion.values[4] = f32::NAN;
    assert_eq!(
        to_string(&bvh).unwrap_err().to_string(),
        "frame 1, motion column 1 is NaN, not a finite number"
    );

    let mut bvh = two_joints();
    bvh.skeleton.end_sites[0].offset[1] = f32::INFINITY;
    assert_eq!(
        to_string(&bvh).unwrap_err().to_string(),
        "`Chest_End` has a non-finite OFFSET"
    );

    let mut bvh = two_joints();
    bvh.motion.frame_time = 0.0;
    assert!(matches!(to_string(&bvh), Err(WriteError::FrameTime(_))));

    let mut bvh = two_joints();
    bvh.skeleton.joints[1].channels[0].motion_index = 0;
    assert!(matches!(
        to_string(&bvh),
        Err(WriteError::MotionColumns { .. })
    ));
}

#[test]
fn motion_columns_in_another_order_are_written_in_file_order() {
    let mut bvh = two_joints();
    // Chest's channel in column 0, Hips's two in columns 1 and 2.
    bvh.skeleton.joints[0].channels[0].motion_index = 1;
    bvh.skeleton.joints[0].channels[1].motion_index = 2;
    bvh.skeleton.joints[1].channels[0].motion_index = 0;
    let back = round_trip(&bvh);
    assert_eq!(back.motion.frame(0), [2.0, 3.0, 1.0]);
    assert_eq!(back.motion.frame(1), [5.0, 6.0, 4.0]);
}
