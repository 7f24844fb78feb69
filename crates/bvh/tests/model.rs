//! The model's constructors check the invariants the types state, and the accessors give
//! what the parser read without panicking.

use kinema_bvh::{Bvh, Channel, ChannelKind, EndSite, Joint, ModelError, Motion, Skeleton, parse};

const TWO_FRAMES: &str = "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 2 Xposition Zrotation\n\
                          JOINT Chest\n{\nOFFSET 0 1 0\nCHANNELS 1 Yrotation\nEnd Site\n{\n\
                          OFFSET 0 2 0\n}\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.5\n\
                          1 2 3\n4 5 6\n";

#[test]
fn accessors_give_what_the_file_holds() {
    let bvh = parse(TWO_FRAMES.as_bytes()).unwrap();
    let skeleton = bvh.skeleton();
    assert_eq!(skeleton.joints().len(), 2);
    let chest = skeleton.joint(1).unwrap();
    assert_eq!(chest.name(), "Chest");
    assert_eq!(chest.parent(), Some(0));
    assert_eq!(chest.offset(), [0.0, 1.0, 0.0]);
    assert_eq!(chest.channels(), [Channel::new(ChannelKind::Yrotation, 2)]);
    assert_eq!(skeleton.joint(2), None);
    let site = &skeleton.end_sites()[0];
    assert_eq!(
        (site.parent(), site.offset(), site.joints_before()),
        (1, [0.0, 2.0, 0.0], 2)
    );
    assert_eq!(skeleton.roots().collect::<Vec<_>>(), [0]);
    assert_eq!(skeleton.depths(), [0, 1]);

    let motion = bvh.motion();
    assert_eq!(
        (
            motion.frame_time(),
            motion.frame_count(),
            motion.channel_count()
        ),
        (0.5, 2, 3)
    );
    assert_eq!(motion.values(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    assert_eq!(motion.frame(1).unwrap(), [4.0, 5.0, 6.0]);
    assert_eq!(motion.frame(2), None);
    assert_eq!(motion.frame(usize::MAX), None);
    let frames = motion.frames();
    assert_eq!(frames.len(), 2);
    assert_eq!(
        frames.rev().collect::<Vec<_>>(),
        [[4.0, 5.0, 6.0], [1.0, 2.0, 3.0]]
    );
    assert_eq!(motion.frames_per_second(), 2.0);
    assert_eq!(motion.duration_seconds(), 0.5);

    let (skeleton, motion, warnings) = bvh.clone().into_parts();
    assert!(warnings.is_empty());
    assert_eq!(Bvh::new(skeleton, motion), Ok(bvh));
}

#[test]
fn frames_without_channels_are_empty_but_counted() {
    let text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 3\n\
                Frame Time: 1\n\n\n\n";
    let bvh = parse(text.as_bytes()).unwrap();
    let motion = bvh.motion();
    assert_eq!(motion.frame_count(), 3);
    assert_eq!(motion.frames().len(), 3);
    assert!(motion.frames().all(<[f32]>::is_empty));
    assert_eq!(motion.frame(2), Some(&[][..]));
    assert_eq!(motion.frame(3), None);
    let built = Motion::new(1.0, 3, 0, Vec::new()).unwrap();
    assert_eq!(built, *motion);
    assert_eq!(Motion::empty(4).frames().len(), 0);
}

#[test]
fn skeleton_new_checks_parents_end_sites_and_columns() {
    let joint = |parent, columns: &[usize]| {
        let channels = columns
            .iter()
            .map(|&column| Channel::new(ChannelKind::Xrotation, column))
            .collect();
        Joint::new("j", parent, [0.0; 3], channels)
    };
    assert!(Skeleton::new(vec![joint(None, &[1]), joint(Some(0), &[0])], vec![]).is_ok());
    assert_eq!(
        Skeleton::new(vec![joint(None, &[]), joint(Some(1), &[])], vec![]),
        Err(ModelError::ParentNotBefore {
            joint: 1,
            parent: 1
        })
    );
    let error = Skeleton::new(vec![joint(None, &[0]), joint(Some(0), &[2])], vec![]).unwrap_err();
    assert_eq!(
        error,
        ModelError::MotionIndex {
            joint: 1,
            motion_index: 2,
            channel_count: 2
        }
    );
    assert_eq!(
        error.to_string(),
        "joint 1 has a channel in motion column 2, but the skeleton has 2 channels"
    );
    let error = Skeleton::new(
        vec![joint(None, &[])],
        vec![EndSite::new(0, [0.0; 3], 1), EndSite::new(1, [0.0; 3], 1)],
    )
    .unwrap_err();
    assert_eq!(
        error.to_string(),
        "End Site 1 has parent 1, but the skeleton has 1 joints"
    );
}

#[test]
fn motion_and_bvh_new_check_sizes_and_time() {
    for frame_time in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Motion::new(frame_time, 1, 1, vec![0.0]),
            Err(ModelError::FrameTime(_))
        ));
    }
    assert_eq!(
        Motion::new(1.0, usize::MAX, 2, vec![]),
        Err(ModelError::MotionSize {
            values: 0,
            frames: usize::MAX,
            channels: 2
        })
    );
    // Non-finite values build (the writer is what refuses them).
    let motion = Motion::new(1.0, 1, 1, vec![f32::NAN]).unwrap();
    let error = Bvh::new(Skeleton::default(), motion).unwrap_err();
    assert_eq!(
        error.to_string(),
        "the skeleton has 0 channels but the motion 1"
    );
}
