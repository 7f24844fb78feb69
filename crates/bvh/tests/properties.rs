//! Property tests: nothing panics on any input, and writing then parsing is exact.

use kinema_bvh::{Bvh, Channel, ChannelKind, EndSite, Joint, Motion, Skeleton};
use kinema_fuzzing::bvh::{assert_round_trip, check_parse};
use std::sync::OnceLock;

use proptest::prelude::*;

fn small_corpus_files() -> Vec<Vec<u8>> {
    let Some(shared) = kinema_testkit::shared_or_skip("mutated_corpus_files_never_panic") else {
        return Vec::new();
    };
    [
        "bvh_anim_test_simple.bvh",
        "bvhio_example.bvh",
        "pybvh_rotation_first_root.bvh",
        "fairmotion_sinusoidal.bvh",
    ]
    .iter()
    .map(|name| std::fs::read(shared.join("corpus").join(name)).unwrap())
    .collect()
}

/// The small corpus files, and every wild file (the valid and the malformed) cut to its
/// first `WILD_PREFIX` bytes at a line break, so that each case stays quick: the hierarchy
/// and some rows are where the dialects differ. Read once.
fn real_files() -> &'static [Vec<u8>] {
    const WILD_PREFIX: usize = 24 * 1024;
    static FILES: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    FILES.get_or_init(|| {
        if kinema_testkit::shared_or_skip("mutated_real_files_round_trip").is_none() {
            return Vec::new();
        }
        let mut files = small_corpus_files();
        // Seeds for the exporter breaks the parser reads past (tests/exporter_breaks.rs), so
        // that mutations explore around them too.
        let broken: Vec<Vec<u8>> = files
            .iter()
            .flat_map(|file| exporter_breaks(file))
            .collect();
        files.extend(broken);
        for row in kinema_testkit::manifest::wild_manifest() {
            let mut bytes = std::fs::read(row.path()).unwrap();
            if bytes.len() > WILD_PREFIX {
                let cut = bytes[..WILD_PREFIX]
                    .iter()
                    .rposition(|&b| b == b'\n' || b == b'\r')
                    .map_or(WILD_PREFIX, |i| i + 1);
                bytes.truncate(cut);
            }
            files.push(bytes);
        }
        files
    })
}

/// A file's four exporter breaks: the hierarchy's last `}` dropped, the `MOTION` line
/// dropped, the `Frame Time:` line dropped, and the file cut after `MOTION`.
fn exporter_breaks(file: &[u8]) -> Vec<Vec<u8>> {
    let text = String::from_utf8_lossy(file);
    let Some(motion) = text.find("MOTION") else {
        return Vec::new();
    };
    let line_after = |at: usize| at + text[at..].find('\n').map_or(text.len() - at, |n| n + 1);
    let mut breaks = Vec::new();
    if let Some(brace) = text[..motion].rfind('}') {
        breaks.push(format!("{}{}", &text[..brace], &text[brace + 1..]));
    }
    breaks.push(format!(
        "{}{}",
        &text[..motion],
        &text[line_after(motion)..]
    ));
    if let Some(time) = text.find("Frame Time") {
        breaks.push(format!("{}{}", &text[..time], &text[line_after(time)..]));
    }
    breaks.push(text[..line_after(motion)].to_owned());
    breaks.into_iter().map(String::into_bytes).collect()
}

/// Edits by whole lines and tokens, where the lenient rules look: mostly in the hierarchy
/// (`in_hierarchy`), else among the motion rows.
#[derive(Debug, Clone)]
enum LineEdit {
    Delete {
        in_hierarchy: bool,
        line: usize,
    },
    Duplicate {
        in_hierarchy: bool,
        line: usize,
    },
    InsertLine {
        in_hierarchy: bool,
        line: usize,
        text: &'static str,
    },
    ReplaceToken {
        in_hierarchy: bool,
        line: usize,
        token: usize,
        text: &'static str,
    },
    AppendLines {
        text: &'static str,
        times: usize,
    },
    /// After the `channels`th CHANNELS line, a second OFFSET + CHANNELS 1 pair, and one more
    /// value on every motion line, so that one-row-per-line files prove it.
    SecondDeclaration {
        channels: usize,
    },
    Flip {
        at: usize,
        byte: u8,
    },
}

fn line_edit() -> impl Strategy<Value = LineEdit> {
    // Mostly lines a lenient rule accepts, so that many cases parse and round trip.
    let lines = || {
        prop::sample::select(vec![
            "ROT 1 2",
            "\tROT 0.68 0 0 0.72",
            "\trot -1",
            "Scale 1e39",
            "OFFSET 1 2 3",
            "8 1 9 39 59 74 84 89 99",
            "7 9 39 59",
            "nan inf -Infinity 1e39",
            "",
            "CHANNELS 1 Xposition",
            "JOINT LeftHandIndex2{ {",
            "}",
        ])
    };
    let tokens = prop::sample::select(vec![
        "{", "}", "{ {", "nan", "-inf", "1e39", "ROT 1 2", "\n", "0", "-0", "1 2",
    ]);
    let region = || prop::bool::weighted(0.75);
    prop_oneof![
        1 => (region(), any::<usize>())
            .prop_map(|(in_hierarchy, line)| LineEdit::Delete { in_hierarchy, line }),
        1 => (region(), any::<usize>())
            .prop_map(|(in_hierarchy, line)| LineEdit::Duplicate { in_hierarchy, line }),
        2 => (region(), any::<usize>(), lines()).prop_map(|(in_hierarchy, line, text)| {
            LineEdit::InsertLine { in_hierarchy, line, text }
        }),
        2 => (region(), any::<usize>(), any::<usize>(), tokens).prop_map(
            |(in_hierarchy, line, token, text)| LineEdit::ReplaceToken { in_hierarchy, line, token, text }
        ),
        1 => (lines(), 1usize..30).prop_map(|(text, times)| LineEdit::AppendLines { text, times }),
        1 => any::<usize>().prop_map(|channels| LineEdit::SecondDeclaration { channels }),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| LineEdit::Flip { at, byte }),
    ]
}

fn apply_line_edit(bytes: &mut Vec<u8>, edit: &LineEdit) {
    // Where each line starts, and how many lines come before the MOTION line.
    let mut starts = vec![0];
    starts.extend(
        bytes
            .iter()
            .enumerate()
            .filter(|(_, b)| **b == b'\n')
            .map(|(i, _)| i + 1),
    );
    let hierarchy_lines = starts
        .iter()
        .position(|&start| bytes[start..].starts_with(b"MOTION"))
        .unwrap_or(starts.len())
        .max(1);
    let line_range = |in_hierarchy: bool, line: usize| {
        let n = if in_hierarchy || hierarchy_lines >= starts.len() {
            line % hierarchy_lines
        } else {
            hierarchy_lines + line % (starts.len() - hierarchy_lines)
        };
        let end = starts.get(n + 1).copied().unwrap_or(bytes.len());
        starts[n]..end
    };
    match *edit {
        LineEdit::Delete { in_hierarchy, line } => {
            let range = line_range(in_hierarchy, line);
            bytes.drain(range);
        }
        LineEdit::Duplicate { in_hierarchy, line } => {
            let range = line_range(in_hierarchy, line);
            let copy = bytes[range.clone()].to_vec();
            bytes.splice(range.end..range.end, copy);
        }
        LineEdit::InsertLine {
            in_hierarchy,
            line,
            text,
        } => {
            let at = line_range(in_hierarchy, line).start;
            bytes.splice(at..at, format!("{text}\n").into_bytes());
        }
        LineEdit::ReplaceToken {
            in_hierarchy,
            line,
            token,
            text,
        } => {
            let range = line_range(in_hierarchy, line);
            let tokens: Vec<(usize, usize)> = {
                let line = &bytes[range.clone()];
                let mut found = Vec::new();
                let mut i = 0;
                while i < line.len() {
                    if line[i].is_ascii_whitespace() {
                        i += 1;
                        continue;
                    }
                    let start = i;
                    while i < line.len() && !line[i].is_ascii_whitespace() {
                        i += 1;
                    }
                    found.push((range.start + start, range.start + i));
                }
                found
            };
            if !tokens.is_empty() {
                let (start, end) = tokens[token % tokens.len()];
                bytes.splice(start..end, text.bytes());
            }
        }
        LineEdit::AppendLines { text, times } => {
            if !bytes.ends_with(b"\n") {
                bytes.push(b'\n');
            }
            for _ in 0..times {
                bytes.extend_from_slice(text.as_bytes());
                bytes.push(b'\n');
            }
        }
        LineEdit::SecondDeclaration { channels } => {
            let declarations: Vec<usize> = (0..hierarchy_lines)
                .filter(|&n| {
                    let line = bytes[starts[n]..].trim_ascii_start();
                    line.len() >= 8 && line[..8].eq_ignore_ascii_case(b"CHANNELS")
                })
                .collect();
            if declarations.is_empty() {
                return;
            }
            let n = declarations[channels % declarations.len()];
            let mut edited = Vec::with_capacity(bytes.len() + 64);
            for (index, &start) in starts.iter().enumerate() {
                let end = starts.get(index + 1).copied().unwrap_or(bytes.len());
                let line = &bytes[start..end];
                let body = line.trim_ascii_end();
                let in_motion = index > hierarchy_lines + 2 && !body.is_empty();
                if in_motion {
                    edited.extend_from_slice(body);
                    edited.extend_from_slice(b" 0");
                    edited.extend_from_slice(&line[body.len()..]);
                } else {
                    edited.extend_from_slice(line);
                }
                if index == n {
                    edited.extend_from_slice(b"OFFSET 1 2 3\nCHANNELS 1 Zrotation\n");
                }
            }
            *bytes = edited;
        }
        LineEdit::Flip { at, byte } => {
            if !bytes.is_empty() {
                let at = at % bytes.len();
                bytes[at] = byte;
            }
        }
    }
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
    let mut joints: Vec<Joint> = Vec::new();
    let mut end_sites: Vec<EndSite> = Vec::new();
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
                        Channel::new(kind, next_column - 1)
                    })
                    .collect();
                joints.push(Joint::new(name.clone(), parent, *offset, channels));
                open_path.push(joints.len() - 1);
            }
            Step::EndSite { under, offset } => {
                if open_path.is_empty() {
                    continue;
                }
                let depth = under % open_path.len();
                open_path.truncate(depth + 1);
                end_sites.push(EndSite::new(open_path[depth], *offset, joints.len()));
            }
        }
    }
    let channel_count = next_column;
    let values = (0..frame_count * channel_count)
        .map(|i| seed_values[i % seed_values.len()])
        .collect();
    let skeleton = Skeleton::new(joints, end_sites).expect("steps build parents first");
    let motion = Motion::new(frame_time, frame_count, channel_count, values)
        .expect("a positive frame time and whole frames");
    Bvh::new(skeleton, motion).expect("one column per channel")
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
        file in 0usize..20, // the small corpus files and their exporter breaks
        mutations in prop::collection::vec(mutation(), 1..6),
    ) {
        let Some(bytes) = real_files().get(file) else {
            return Ok(());
        };
        let mut bytes = bytes.clone();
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

proptest! {
    // Cheap cases (the files are cut short), and most mutants fail to parse: many cases, so
    // that a few hundred parse and round trip. About a second in the dev profile.
    #![proptest_config(ProptestConfig { cases: 2048, ..ProptestConfig::default() })]

    /// Corpus and wild files with lines deleted, duplicated or inserted (unknown keywords,
    /// second declarations, keyframe lists, nan) and tokens or bytes changed: whatever
    /// parses writes back to the same data, and the streaming reader agrees.
    #[test]
    fn mutated_real_files_round_trip(
        file in any::<prop::sample::Index>(),
        edits in prop::collection::vec(line_edit(), 1..4),
    ) {
        let files = real_files();
        if files.is_empty() {
            return Ok(());
        }
        let mut bytes = files[file.index(files.len())].clone();
        for edit in &edits {
            apply_line_edit(&mut bytes, edit);
        }
        check_parse(&bytes);
    }
}
