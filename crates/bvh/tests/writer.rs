//! The writer puts back every name and shape the parser can produce, and refuses, before
//! writing anything, data that would read back different.

use kinema_bvh::{
    Bvh, Channel, ChannelKind, EndSite, Joint, ModelError, Motion, Skeleton, WriteError, parse,
    to_string,
};

/// A joint as plain data, for tests to edit before building.
#[derive(Clone)]
struct JointData {
    name: String,
    parent: Option<usize>,
    offset: [f32; 3],
    /// Kind and motion column of each channel.
    channels: Vec<(ChannelKind, usize)>,
}

/// A whole `Bvh` as plain data: each test edits it, then builds it through the checked
/// constructors, as any user of the crate must.
#[derive(Clone)]
struct Parts {
    joints: Vec<JointData>,
    /// Parent, offset and joints before, of each End Site.
    end_sites: Vec<(usize, [f32; 3], usize)>,
    frame_time: f64,
    frame_count: usize,
    values: Vec<f32>,
}

impl Parts {
    fn build(&self) -> Result<Bvh, ModelError> {
        let joints = self
            .joints
            .iter()
            .map(|joint| {
                let channels = (joint.channels.iter())
                    .map(|&(kind, column)| Channel::new(kind, column))
                    .collect();
                Joint::new(joint.name.clone(), joint.parent, joint.offset, channels)
            })
            .collect();
        let end_sites = (self.end_sites.iter())
            .map(|&(parent, offset, joints_before)| EndSite::new(parent, offset, joints_before))
            .collect();
        let skeleton = Skeleton::new(joints, end_sites)?;
        let motion = Motion::new(
            self.frame_time,
            self.frame_count,
            skeleton.channel_count(),
            self.values.clone(),
        )?;
        Bvh::new(skeleton, motion)
    }

    fn bvh(&self) -> Bvh {
        self.build().unwrap()
    }
}

fn joint(
    name: &str,
    parent: Option<usize>,
    kinds: &[ChannelKind],
    first_column: usize,
) -> JointData {
    JointData {
        name: name.to_owned(),
        parent,
        offset: [0.0, 1.0, 0.0],
        channels: kinds
            .iter()
            .enumerate()
            .map(|(n, &kind)| (kind, first_column + n))
            .collect(),
    }
}

/// Hips (2 channels) → Chest (1 channel) → End Site; two frames.
fn two_joints() -> Parts {
    Parts {
        joints: vec![
            joint(
                "Hips",
                None,
                &[ChannelKind::Xposition, ChannelKind::Zrotation],
                0,
            ),
            joint("Chest", Some(0), &[ChannelKind::Yrotation], 2),
        ],
        end_sites: vec![(1, [0.0, 2.0, 0.0], 2)],
        frame_time: 0.5,
        frame_count: 2,
        values: vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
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
        assert_eq!(bvh.skeleton().joints()[1].name(), name, "{line:?}");
        assert_eq!(round_trip(&bvh).skeleton(), bvh.skeleton(), "{line:?}");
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
        let mut parts = two_joints();
        parts.joints[1].name = name.to_owned();
        let bvh = parts.bvh();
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
    // A parent after its child cannot even be built: parents come first in a `Skeleton`.
    let mut parts = two_joints();
    parts.joints[0].parent = Some(1);
    assert_eq!(
        parts.build(),
        Err(ModelError::ParentNotBefore {
            joint: 0,
            parent: 1
        })
    );
    assert_eq!(
        parts.build().unwrap_err().to_string(),
        "joint 0 has parent 1, which does not come before it"
    );

    // A third joint under Hips, then one under Chest, whose subtree has closed.
    let mut parts = two_joints();
    parts.end_sites.clear();
    parts.joints.push(joint("Neck", Some(0), &[], 3));
    parts.joints.push(joint("Late", Some(1), &[], 3));
    assert!(matches!(
        to_string(&parts.bvh()),
        Err(WriteError::OutOfOrder { index: 3, .. })
    ));

    // An End Site under a joint that does not exist cannot be built either.
    let mut parts = two_joints();
    parts.end_sites[0] = (5, [0.0; 3], 2);
    assert_eq!(
        parts.build(),
        Err(ModelError::EndSiteParent {
            end_site: 0,
            parent: 5,
            joint_count: 2
        })
    );
    for (parent, joints_before) in [(1, 0), (1, 3)] {
        let mut parts = two_joints();
        parts.end_sites[0] = (parent, [0.0; 3], joints_before);
        assert!(
            matches!(
                to_string(&parts.bvh()),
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
    assert_eq!(
        bvh.skeleton().end_site_names(),
        ["A_End", "B_End", "A_End2"]
    );
    assert_eq!(round_trip(&bvh).skeleton(), bvh.skeleton());
}

#[test]
fn bad_channels_motion_and_numbers_are_refused() {
    // Yrotation twice in Chest: the second in a column of its own, so the motion has four.
    let mut parts = two_joints();
    parts.joints[1].channels.push((ChannelKind::Yrotation, 3));
    parts.values = vec![1.0, 2.0, 3.0, 3.5, 4.0, 5.0, 6.0, 6.5];
    assert!(matches!(
        to_string(&parts.bvh()),
        Err(WriteError::DuplicateChannel { .. })
    ));

    // Values that are not whole frames, and a frame time that is no time, cannot be built.
    let mut parts = two_joints();
    parts.values.pop();
    assert_eq!(
        parts.build().unwrap_err().to_string(),
        "the motion holds 5 values, not 2 frames of 3"
    );

    let mut parts = two_joints();
    parts.values[4] = f32::NAN;
    assert_eq!(
        to_string(&parts.bvh()).unwrap_err().to_string(),
        "frame 1, motion column 1 is NaN, not a finite number"
    );

    let mut parts = two_joints();
    parts.end_sites[0].1[1] = f32::INFINITY;
    assert_eq!(
        to_string(&parts.bvh()).unwrap_err().to_string(),
        "`Chest_End` has a non-finite OFFSET"
    );

    let mut parts = two_joints();
    parts.frame_time = 0.0;
    assert!(matches!(parts.build(), Err(ModelError::FrameTime(_))));

    let mut parts = two_joints();
    parts.joints[1].channels[0].1 = 0;
    assert!(matches!(
        to_string(&parts.bvh()),
        Err(WriteError::MotionColumns { .. })
    ));
}

#[test]
fn motion_columns_in_another_order_are_written_in_file_order() {
    let mut parts = two_joints();
    // Chest's channel in column 0, Hips's two in columns 1 and 2.
    parts.joints[0].channels[0].1 = 1;
    parts.joints[0].channels[1].1 = 2;
    parts.joints[1].channels[0].1 = 0;
    let back = round_trip(&parts.bvh());
    assert_eq!(back.motion().frame(0).unwrap(), [2.0, 3.0, 1.0]);
    assert_eq!(back.motion().frame(1).unwrap(), [5.0, 6.0, 4.0]);
}
