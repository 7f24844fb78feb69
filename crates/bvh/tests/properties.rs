//! Property tests: nothing panics on any input, and writing then parsing is exact.

mod common;

use kinema_bvh::{Bvh, Channel, ChannelKind, EndSite, Joint, Motion, Skeleton, parse};
use proptest::prelude::*;

fn small_corpus_files() -> Vec<Vec<u8>> {
    [
        "bvh_anim_test_simple.bvh",
        "bvhio_example.bvh",
        "pybvh_rotation_first_root.bvh",
        "fairmotion_sinusoidal.bvh",
    ]
    .iter()
    .map(|name| std::fs::read(common::shared_dir().join("corpus").join(name)).unwrap())
    .collect()
}

#[derive(Debug, Clone)]
enum Mutation {
    Flip { at: usize, byte: u8 },
    Insert { at: usize, text: String },
    Delete { at: usize, len: usize },
    Truncate { at: usize },
    Duplicate { at: usize, len: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Mutation::Flip { at, byte }),
        (
            any::<usize>(),
            prop::sample::select(vec![
                "{",
                "}",
                " ",
                "\n",
                "\r",
                "-",
                ".",
                "e",
                "9",
                "JOINT X\n",
                "End Site",
                "CHANNELS 6",
                "MOTION\n",
                "Frames: 1e9",
                "nan",
                "\u{feff}"
            ])
        )
            .prop_map(|(at, text)| Mutation::Insert {
                at,
                text: text.to_owned()
            }),
        (any::<usize>(), 1usize..64).prop_map(|(at, len)| Mutation::Delete { at, len }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        (any::<usize>(), 1usize..256).prop_map(|(at, len)| Mutation::Duplicate { at, len }),
    ]
}

fn apply(bytes: &mut Vec<u8>, mutation: &Mutation) {
    let len = bytes.len().max(1);
    match mutation {
        Mutation::Flip { at, byte } => {
            if !bytes.is_empty() {
                bytes[at % len] = *byte;
            }
        }
        Mutation::Insert { at, text } => {
            let at = at % (bytes.len() + 1);
            bytes.splice(at..at, text.bytes());
        }
        Mutation::Delete { at, len: n } => {
            let at = at % len;
            let end = (at + n).min(bytes.len());
            bytes.drain(at.min(end)..end);
        }
        Mutation::Truncate { at } => bytes.truncate(at % len),
        Mutation::Duplicate { at, len: n } => {
            let at = at % len;
            let end = (at + n).min(bytes.len());
            let copy = bytes[at.min(end)..end].to_vec();
            bytes.splice(end..end, copy);
        }
    }
}

/// Parses every way the crate offers and checks they agree; a parse that succeeds must
/// survive a round trip.
fn check_parse(bytes: &[u8]) {
    let whole = parse(bytes);
    let streamed = kinema_bvh::read_in_chunks(bytes, None, 5, 17);
    match (&whole, &streamed) {
        (Ok(a), Ok(b)) => assert!(a == b, "in-memory and streaming parses differ"),
        (Err(a), Err(kinema_bvh::LoadError::Parse(b))) => assert_eq!(a, b),
        (a, b) => panic!("in-memory {a:?} but streaming {b:?}"),
    }
    if let Ok(bvh) = whole {
        assert_round_trip(&bvh);
    }
}

fn assert_round_trip(bvh: &Bvh) {
    let text = kinema_bvh::to_string(bvh);
    let back = parse(text.as_bytes()).unwrap_or_else(|e| panic!("written text fails: {e}\n{text}"));
    assert!(
        back.skeleton == bvh.skeleton,
        "skeleton differs after round trip:\n{text}"
    );
    assert_eq!(back.motion.frame_count, bvh.motion.frame_count);
    assert_eq!(back.motion.frame_time, bvh.motion.frame_time);
    let bits = |m: &Motion| m.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&back.motion), bits(&bvh.motion));
}

/// One step of building a skeleton in file (pre-)order: a joint or End Site under a node of
/// the currently open path, or a new root.
#[derive(Debug, Clone)]
enum Step {
    Joint {
        under: Option<usize>,
        name: String,
        offset: [f32; 3],
        channels: Vec<ChannelKind>,
    },
    EndSite {
        under: usize,
        offset: [f32; 3],
    },
}

fn finite() -> impl Strategy<Value = f32> {
    any::<f32>().prop_filter("finite", |v| v.is_finite())
}

fn step() -> impl Strategy<Value = Step> {
    let name = "[A-Za-z_][A-Za-z0-9_:. -]{0,12}[A-Za-z0-9]";
    let channels = Just(ChannelKind::ALL.to_vec())
        .prop_shuffle()
        .prop_flat_map(|all| (0usize..=6).prop_map(move |n| all[..n].to_vec()));
    prop_oneof![
        4 => (prop::option::weighted(0.9, any::<usize>()), name, [finite(), finite(), finite()], channels)
            .prop_map(|(under, name, offset, channels)| Step::Joint { under, name, offset, channels }),
        1 => (any::<usize>(), [finite(), finite(), finite()]).prop_map(|(under, offset)| Step::EndSite { under, offset }),
    ]
}

fn build(steps: &[Step], frame_time: f64, frame_count: usize, seed_values: &[f32]) -> Bvh {
    let mut skeleton = Skeleton::default();
    let mut open_path: Vec<usize> = Vec::new();
    let mut next_column = 0;
    for step in steps {
        match step {
            Step::Joint {
                under,
                name,
                offset,
                channels,
            } => {
                let parent = match (under, open_path.is_empty()) {
                    (Some(pick), false) => {
                        let depth = pick % open_path.len();
                        open_path.truncate(depth + 1);
                        Some(open_path[depth])
                    }
                    _ => {
                        open_path.clear();
                        None
                    }
                };
                let channels = channels
                    .iter()
                    .map(|&kind| {
                        next_column += 1;
                        Channel {
                            kind,
                            motion_index: next_column - 1,
                        }
                    })
                    .collect();
                skeleton.joints.push(Joint {
                    name: name.clone(),
                    parent,
                    offset: *offset,
                    channels,
                });
                open_path.push(skeleton.joints.len() - 1);
            }
            Step::EndSite { under, offset } => {
                if open_path.is_empty() {
                    continue;
                }
                let depth = under % open_path.len();
                open_path.truncate(depth + 1);
                skeleton.end_sites.push(EndSite {
                    parent: open_path[depth],
                    offset: *offset,
                    joints_before: skeleton.joints.len(),
                });
            }
        }
    }
    let channel_count = next_column;
    let values = (0..frame_count * channel_count)
        .map(|i| seed_values[i % seed_values.len()])
        .collect();
    Bvh {
        skeleton,
        motion: Motion {
            frame_time,
            frame_count,
            channel_count,
            values,
        },
        warnings: Vec::new(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..2048)) {
        check_parse(&bytes);
    }

    #[test]
    fn random_text_with_bvh_words_never_panics(
        words in prop::collection::vec(prop::sample::select(vec![
            "HIERARCHY", "ROOT", "JOINT", "End", "Site", "{", "}", "OFFSET", "CHANNELS", "3", "6",
            "Xrotation", "Yposition", "MOTION", "Frames:", "Frame", "Time:", "0.1", "-1e3", "\n", "\r\n", "\t",
        ]), 0..200)
    ) {
        check_parse(words.join(" ").as_bytes());
    }

    #[test]
    fn mutated_corpus_files_never_panic(
        file in 0usize..4,
        mutations in prop::collection::vec(mutation(), 1..6),
    ) {
        let mut bytes = small_corpus_files()[file].clone();
        for mutation in &mutations {
            apply(&mut bytes, mutation);
        }
        check_parse(&bytes);
    }

    #[test]
    fn generated_files_round_trip(
        first in (prop::sample::select(vec!["Hips", "mixamorig:Hips", "Root Node"]), [finite(), finite(), finite()]),
        steps in prop::collection::vec(step(), 0..30),
        frame_time in (1e-6f64..10.0),
        frame_count in 0usize..6,
        seed_values in prop::collection::vec(finite(), 1..50),
    ) {
        let mut all = vec![Step::Joint { under: None, name: first.0.to_owned(), offset: first.1, channels: ChannelKind::ALL.to_vec() }];
        all.extend(steps);
        let bvh = build(&all, frame_time, frame_count, &seed_values);
        assert_round_trip(&bvh);
    }
}
