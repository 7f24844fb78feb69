//! What the hierarchy reader tolerates beyond the format, each case with a warning:
//!
//! - a line that starts with a word BVH does not define and holds only numbers after it
//!   (Kinect's `ROT qx qy qz qw` in every joint block) is skipped;
//! - a second OFFSET + CHANNELS pair in one joint block (MocapNET's `head`) is read as an
//!   implicit joint nested in the first, provided the motion rows hold both channel lists.
//!
//! How it works: the header loop asks `skip_unknown_line` before it reports an unknown word,
//! and records each implicit joint here with the error it replaces. The joint is built at once
//! (so the joint list stays a pre-order), but it stands only if the motion proves it
//! (`implicit_joints_proven`); otherwise that `RepeatedChannels` error is the file's error,
//! exactly as before this leniency existed.

use std::collections::{HashMap, HashSet};

use crate::cursor::{Cursor, Token};
use crate::model::Skeleton;
use crate::number::{Scanned, is_space, parse_f32_token, token_end};
use crate::warning::{Warning, WarningKind};

/// Words that mean something in BVH: a line starting with one of them is never skipped, so
/// a misplaced `CHANNELS 0` in an End Site stays an error.
const KEYWORDS: [&str; 8] = [
    "HIERARCHY",
    "ROOT",
    "JOINT",
    "End",
    "Site",
    "OFFSET",
    "CHANNELS",
    "MOTION",
];

#[derive(Default)]
pub(crate) struct Lenient {
    /// Lower-cased skipped keyword → index of its warning, so each word warns once.
    skipped: HashMap<Vec<u8>, usize>,
    implicit: Vec<ImplicitJoint>,
}

struct ImplicitJoint {
    /// Index of the implicit joint in `Skeleton::joints`.
    joint: usize,
    /// Index of the joint whose block held the second declaration.
    owner: usize,
    /// Index of its `ImplicitJoint` warning, whose name is filled in by `finish`.
    warning: usize,
}

impl Lenient {
    /// If `word` starts a line of the form `WORD number...` where WORD is no BVH keyword,
    /// consumes the rest of that line, counts it in its keyword's warning and returns true.
    /// Otherwise leaves the cursor alone: the caller reports `word` as unexpected.
    pub fn skip_unknown_line(
        &mut self,
        cursor: &mut Cursor,
        word: Token,
        warnings: &mut Vec<Warning>,
    ) -> bool {
        let bytes = cursor.bytes;
        let looks_like_a_word = word
            .text
            .first()
            .is_some_and(|b| b.is_ascii_alphabetic() || *b == b'_')
            && word
                .text
                .iter()
                .all(|b| b.is_ascii_alphanumeric() || *b == b'_');
        let starts_its_line = bytes[word.line_start..word.start]
            .iter()
            .all(|&b| is_space(b));
        if !looks_like_a_word || !starts_its_line || KEYWORDS.iter().any(|k| word.is(k)) {
            return false;
        }
        let mut probe = cursor.clone();
        let rest = probe.rest_of_line().text;
        if rest.is_empty() || !all_numbers(rest) {
            return false;
        }
        *cursor = probe;
        let key = word.text.to_ascii_lowercase();
        if let Some(&index) = self.skipped.get(&key) {
            if let WarningKind::UnknownLinesSkipped { lines, .. } = &mut warnings[index].kind {
                *lines += 1;
            }
        } else {
            self.skipped.insert(key, warnings.len());
            warnings.push(Warning {
                line: word.line,
                column: word.column(bytes),
                kind: WarningKind::UnknownLinesSkipped {
                    keyword: String::from_utf8_lossy(word.text).into_owned(),
                    lines: 1,
                },
            });
        }
        true
    }

    /// Records the implicit joint `joint` read from `owner`'s second declaration, whose
    /// warning is `warning`.
    pub fn add_implicit_joint(&mut self, joint: usize, owner: usize, warning: usize) {
        self.implicit.push(ImplicitJoint {
            joint,
            owner,
            warning,
        });
    }

    /// Names each implicit joint `<owner>.2` (`.3`, ... when taken by any joint of the file)
    /// and puts the name into its warning. Runs once the whole hierarchy is known, so a later
    /// joint that happens to be called `head.2` is not shadowed.
    pub fn finish(self, skeleton: &mut Skeleton, warnings: &mut [Warning]) {
        if self.implicit.is_empty() {
            return;
        }
        let implicit: HashSet<usize> = self.implicit.iter().map(|i| i.joint).collect();
        let mut taken: HashSet<String> = skeleton
            .joints
            .iter()
            .enumerate()
            .filter(|(index, _)| !implicit.contains(index))
            .map(|(_, joint)| joint.name.clone())
            .collect();
        for joint in &self.implicit {
            let owner = &skeleton.joints[joint.owner].name;
            let name = (2u64..)
                .map(|n| format!("{owner}.{n}"))
                .find(|name| !taken.contains(name))
                // A u64 of suffixes cannot all be taken by a finite file.
                .unwrap_or_default();
            taken.insert(name.clone());
            if let WarningKind::ImplicitJoint { implicit, .. } = &mut warnings[joint.warning].kind {
                implicit.clone_from(&name);
            }
            skeleton.joints[joint.joint].name = name;
        }
    }
}

/// Whether every token of `text` is a number (`nan` and `1e39` included: they are number
/// shaped, and this only decides that the line is data, not what it holds).
fn all_numbers(text: &[u8]) -> bool {
    let mut i = 0;
    while i < text.len() {
        if is_space(text[i]) {
            i += 1;
            continue;
        }
        let end = token_end(text, i);
        if parse_f32_token(&text[i..end]) == Scanned::NotANumber {
            return false;
        }
        i = end;
    }
    true
}

/// The motion proves the implicit joints when the rows hold both declarations' channels:
/// all the values make exactly `declared_frames` rows of `channel_count`, or the first
/// motion line holds exactly one such row.
pub(crate) fn implicit_joints_proven(
    channel_count: usize,
    declared_frames: u64,
    total_values: Option<usize>,
    first_line_values: Option<usize>,
) -> bool {
    let declared_values = declared_frames.checked_mul(channel_count as u64);
    let total_fits = total_values.is_some_and(|total| declared_values == Some(total as u64));
    total_fits || first_line_values == Some(channel_count)
}
