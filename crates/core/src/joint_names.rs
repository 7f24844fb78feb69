//! Which joint is which, across the naming conventions of mocap and rigs: Mixamo
//! (`mixamorig:LeftUpLeg`), UE (`thigh_l`), Unity humanoid (`LeftUpperLeg`), CMU and HumanIK
//! (`LeftUpLeg`, `LeftShoulder` the collarbone), Biovision (`LeftHip`, `LeftShoulder` the
//! upper arm), SMPL (`left_hip`, `left_collar`), Rokoko (`LeftThigh`), Blender (`thigh.L`,
//! `upperarm.l`), 3ds Max (`Bip01 L Thigh`), `Model_` prefixes and any case.
//!
//! How it works: a name loses its namespace or prefix, its side (left/right, `L`/`R` before
//! or after a separator) and its separators and digits at either end; what is left ("upleg",
//! "forearm", "spine") names a part. Along each limb, a part already taken by a joint above
//! moves the next one down the chain (Biovision's and SMPL's `LeftShoulder` below a collar is
//! the upper arm; KayKit's `hand.l` below `wrist.l` has no slot). The spine is structural:
//! the first joint above the hips on the way to the neck is the spine, the last the chest.

use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Side {
    Left,
    Right,
}

/// A place in a humanoid skeleton that two skeletons are matched by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Slot {
    Hips,
    Spine,
    Chest,
    Neck,
    Head,
    Shoulder(Side),
    UpperArm(Side),
    LowerArm(Side),
    Hand(Side),
    UpperLeg(Side),
    LowerLeg(Side),
    Foot(Side),
    Toes(Side),
}

impl fmt::Display for Slot {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (part, side) = match self {
            Slot::Hips => ("hips", None),
            Slot::Spine => ("spine", None),
            Slot::Chest => ("chest", None),
            Slot::Neck => ("neck", None),
            Slot::Head => ("head", None),
            Slot::Shoulder(side) => ("shoulder", Some(side)),
            Slot::UpperArm(side) => ("upper arm", Some(side)),
            Slot::LowerArm(side) => ("forearm", Some(side)),
            Slot::Hand(side) => ("hand", Some(side)),
            Slot::UpperLeg(side) => ("thigh", Some(side)),
            Slot::LowerLeg(side) => ("shin", Some(side)),
            Slot::Foot(side) => ("foot", Some(side)),
            Slot::Toes(side) => ("toes", Some(side)),
        };
        match side {
            Some(Side::Left) => write!(formatter, "left {part}"),
            Some(Side::Right) => write!(formatter, "right {part}"),
            None => formatter.write_str(part),
        }
    }
}

/// Every slot, in the order a map lists them.
pub fn all_slots() -> Vec<Slot> {
    let mut slots = vec![Slot::Hips, Slot::Spine, Slot::Chest, Slot::Neck, Slot::Head];
    for side in [Side::Left, Side::Right] {
        slots.extend(ARM.iter().chain(LEG).map(|part| part(side)));
    }
    slots
}

const ARM: &[fn(Side) -> Slot] = &[Slot::Shoulder, Slot::UpperArm, Slot::LowerArm, Slot::Hand];
const LEG: &[fn(Side) -> Slot] = &[Slot::UpperLeg, Slot::LowerLeg, Slot::Foot, Slot::Toes];

/// What a name says: a limb part on a side, a central part, or nothing known.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Part {
    Limb(Slot),
    Hips,
    SpineLike,
    Neck,
    Head,
}

/// The name without namespace, prefix, side, separators and trailing digits, and its side.
fn parse(name: &str) -> (String, Option<Side>) {
    let word = name.rsplit([':', '|']).next().unwrap_or(name);
    let lower = word.to_ascii_lowercase();
    let mut rest = lower.as_str();
    for prefix in [
        "mixamorig",
        "model_",
        "model",
        "bip001",
        "bip01",
        "cc_base_",
        "def-",
        "def_",
        "j_bip_",
    ] {
        if let Some(stripped) = rest.strip_prefix(prefix) {
            rest = stripped.trim_start_matches([' ', '_', '-', '.']);
        }
    }
    let mut side = None;
    let mut core = rest.to_owned();
    for (word, found) in [("left", Side::Left), ("right", Side::Right)] {
        if let Some(at) = core.find(word) {
            side = Some(found);
            core.replace_range(at..at + word.len(), "");
            break;
        }
    }
    if side.is_none() {
        // `L`/`R` standing alone: `hip.l`, `thigh_l`, `l_hip`, `Bip01 L Thigh`, `upperarm.L`.
        let tokens: Vec<&str> = core.split([' ', '_', '.', '-']).collect();
        if let Some(index) = tokens.iter().position(|t| *t == "l" || *t == "r") {
            side = Some(if tokens[index] == "l" {
                Side::Left
            } else {
                Side::Right
            });
            core = (tokens.iter().enumerate())
                .filter(|(i, _)| *i != index)
                .map(|(_, t)| *t)
                .collect();
        } else {
            // `LHipJoint`, `RShoulder`, `lShldr`: a capital L or R before a capital letter, in
            // the name as written (its case), past the prefix taken off. `to_ascii_lowercase`
            // keeps every byte where it was, so one offset serves both.
            let cased = &word.as_bytes()[lower.len() - rest.len()..];
            if let Some(at) = cased.iter().position(u8::is_ascii_alphabetic)
                && cased.len() > at + 2
                && matches!(cased[at], b'L' | b'R' | b'l' | b'r')
                && cased[at + 1].is_ascii_uppercase()
            {
                side = Some(if cased[at].eq_ignore_ascii_case(&b'l') {
                    Side::Left
                } else {
                    Side::Right
                });
                // An ASCII letter: a character boundary on both sides.
                core.remove(at);
            }
        }
    }
    let core: String = core.chars().filter(|c| c.is_ascii_alphanumeric()).collect();
    let core = core.trim_matches(|c: char| c.is_ascii_digit()).to_owned();
    (core, side)
}

/// The side a joint's name says, if any.
pub fn side_in_name(name: &str) -> Option<Side> {
    parse(name).1
}

fn part_of(name: &str) -> Option<Part> {
    let (core, side) = parse(name);
    let limb = |part: fn(Side) -> Slot| side.map(|side| Part::Limb(part(side)));
    match core.as_str() {
        "hips" | "pelvis" | "hip" if side.is_none() => Some(Part::Hips),
        "spine" | "chest" | "upperchest" | "abdomen" | "torso" | "back" | "lowerback"
        | "upperback" | "waist" | "spin" | "torsojoint"
            if side.is_none() =>
        {
            Some(Part::SpineLike)
        }
        "neck" | "neckjoint" if side.is_none() => Some(Part::Neck),
        "head" if side.is_none() => Some(Part::Head),
        "shoulder" | "clavicle" | "collar" | "shldr" => limb(Slot::Shoulder),
        "arm" | "upperarm" | "uparm" | "humerus" => limb(Slot::UpperArm),
        "forearm" | "lowerarm" | "lowarm" | "elbow" => limb(Slot::LowerArm),
        "hand" | "wrist" => limb(Slot::Hand),
        "upleg" | "upperleg" | "thigh" | "hip" | "femur" => limb(Slot::UpperLeg),
        "leg" | "lowerleg" | "lowleg" | "calf" | "shin" | "knee" => limb(Slot::LowerLeg),
        "foot" | "ankle" => limb(Slot::Foot),
        "toe" | "toes" | "toebase" | "ball" => limb(Slot::Toes),
        _ => None,
    }
}

/// The slot of every joint of a skeleton (`parents` before children), by name and place.
pub fn slots(names: &[String], parents: &[Option<usize>]) -> Vec<Option<Slot>> {
    let parts: Vec<Option<Part>> = names.iter().map(|name| part_of(name)).collect();
    let mut slots: Vec<Option<Slot>> = vec![None; names.len()];
    let taken_above = |slots: &[Option<Slot>], mut joint: usize, slot: Slot| {
        while let Some(parent) = parents[joint] {
            if slots[parent] == Some(slot) {
                return true;
            }
            joint = parent;
        }
        false
    };
    for joint in 0..names.len() {
        let Some(Part::Limb(slot)) = parts[joint] else {
            continue;
        };
        let chain = if ARM.iter().any(|part| part(side_of(slot)) == slot) {
            ARM
        } else {
            LEG
        };
        let side = side_of(slot);
        let start = chain
            .iter()
            .position(|part| part(side) == slot)
            .unwrap_or(0);
        slots[joint] = chain[start..]
            .iter()
            .map(|part| part(side))
            .find(|candidate| !taken_above(&slots, joint, *candidate));
    }
    // Limb slots appear once: the first joint (in file order) keeps it.
    dedupe(&mut slots);

    let hips = (0..names.len())
        .find(|&j| parts[j] == Some(Part::Hips))
        .or_else(|| {
            // No name says hips: the joint both thighs hang from.
            let thigh = |side| slots.iter().position(|s| *s == Some(Slot::UpperLeg(side)));
            let (left, right) = (thigh(Side::Left)?, thigh(Side::Right)?);
            common_ancestor(parents, left, right)
        });
    let Some(hips) = hips else { return slots };
    slots[hips] = Some(Slot::Hips);
    let neck = (0..names.len()).find(|&j| parts[j] == Some(Part::Neck));
    let head = (0..names.len()).find(|&j| parts[j] == Some(Part::Head));
    if let Some(neck) = neck {
        slots[neck] = Some(Slot::Neck);
    }
    if let Some(head) = head {
        slots[head] = Some(Slot::Head);
    }
    // The spine: the joints between the hips and the neck (or head, or the arms' root).
    let top = neck.or(head).or_else(|| {
        let arm = |side| {
            slots.iter().position(
                |s| matches!(s, Some(Slot::Shoulder(x) | Slot::UpperArm(x)) if *x == side),
            )
        };
        // The arms' common ancestor is the chest itself: the path ends past it.
        common_ancestor(parents, arm(Side::Left)?, arm(Side::Right)?)
    });
    if let Some(top) = top {
        let mut path = Vec::new();
        let mut joint = if Some(top) == neck.or(head) {
            parents[top]
        } else {
            Some(top)
        };
        while let Some(j) = joint {
            if j == hips {
                break;
            }
            path.push(j);
            joint = parents[j];
        }
        if joint == Some(hips) && !path.is_empty() {
            // `path` runs from the top down. The chest is where the arms branch off, when
            // that is on it (CMU's `thorax` under `lowerneck`), else its top.
            let arm = |side| {
                slots.iter().position(
                    |s| matches!(s, Some(Slot::Shoulder(x) | Slot::UpperArm(x)) if *x == side),
                )
            };
            let branch = arm(Side::Left)
                .zip(arm(Side::Right))
                .and_then(|(left, right)| common_ancestor(parents, left, right))
                .and_then(|ancestor| path.iter().position(|&j| j == ancestor));
            let chest = branch.unwrap_or(0);
            slots[path[chest]] = Some(Slot::Chest);
            if path.len() > chest + 1 {
                slots[*path.last().unwrap_or(&path[0])] = Some(Slot::Spine);
            }
        }
    }
    slots
}

fn side_of(slot: Slot) -> Side {
    match slot {
        Slot::Shoulder(side)
        | Slot::UpperArm(side)
        | Slot::LowerArm(side)
        | Slot::Hand(side)
        | Slot::UpperLeg(side)
        | Slot::LowerLeg(side)
        | Slot::Foot(side)
        | Slot::Toes(side) => side,
        _ => Side::Left,
    }
}

fn dedupe(slots: &mut [Option<Slot>]) {
    let mut seen = std::collections::BTreeSet::new();
    for slot in slots.iter_mut() {
        if let Some(s) = *slot
            && !seen.insert(s)
        {
            *slot = None;
        }
    }
}

fn common_ancestor(parents: &[Option<usize>], a: usize, b: usize) -> Option<usize> {
    let mut above_a = Vec::new();
    let mut joint = parents[a];
    while let Some(j) = joint {
        above_a.push(j);
        joint = parents[j];
    }
    let mut joint = parents[b];
    while let Some(j) = joint {
        if above_a.contains(&j) {
            return Some(j);
        }
        joint = parents[j];
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slot_of(names: &[&str], parents: &[Option<usize>], name: &str) -> Option<Slot> {
        let names: Vec<String> = names.iter().map(|n| n.to_string()).collect();
        let slots = slots(&names, parents);
        slots[names.iter().position(|n| n == name).unwrap()]
    }

    #[test]
    fn limb_names_of_every_convention_say_their_part_and_side() {
        use Side::*;
        for (name, slot) in [
            ("mixamorig:LeftUpLeg", Slot::UpperLeg(Left)),
            ("mixamorig:RightForeArm", Slot::LowerArm(Right)),
            ("thigh_l", Slot::UpperLeg(Left)),
            ("calf_r", Slot::LowerLeg(Right)),
            ("LeftUpperLeg", Slot::UpperLeg(Left)),
            ("RightLowerArm", Slot::LowerArm(Right)),
            ("upperarm.l", Slot::UpperArm(Left)),
            ("UpperArm.R", Slot::UpperArm(Right)),
            ("Bip01 L Thigh", Slot::UpperLeg(Left)),
            ("Model_LeftFoot", Slot::Foot(Left)),
            ("LeftThigh", Slot::UpperLeg(Left)),
            ("RightShin", Slot::LowerLeg(Right)),
            ("left_knee", Slot::LowerLeg(Left)),
            ("lShldr", Slot::Shoulder(Left)),
            ("LeftToeBase", Slot::Toes(Left)),
            ("ball_r", Slot::Toes(Right)),
        ] {
            assert_eq!(part_of(name), Some(Part::Limb(slot)), "{name}");
        }
        assert_eq!(
            part_of("LHipJoint"),
            None,
            "CMU's pelvis side bone is no slot"
        );
        assert_eq!(
            part_of("Model_LThigh"),
            Some(Part::Limb(Slot::UpperLeg(Side::Left)))
        );
        // Not ASCII, or a digit first: no panic, and no letter lost from the wrong place.
        assert_eq!(
            part_of("éLArm"),
            Some(Part::Limb(Slot::UpperArm(Side::Left)))
        );
        assert_eq!(
            part_of("1LThigh"),
            Some(Part::Limb(Slot::UpperLeg(Side::Left)))
        );
        assert_eq!(part_of("Hips"), Some(Part::Hips));
        assert_eq!(part_of("pelvis"), Some(Part::Hips));
    }

    #[test]
    fn a_part_taken_above_moves_the_next_down_the_chain() {
        // Biovision: collar, shoulder (the upper arm), elbow, wrist.
        let names = [
            "Hips",
            "Chest",
            "LeftCollar",
            "LeftShoulder",
            "LeftElbow",
            "LeftWrist",
        ];
        let parents = [None, Some(0), Some(1), Some(2), Some(3), Some(4)];
        assert_eq!(
            slot_of(&names, &parents, "LeftShoulder"),
            Some(Slot::UpperArm(Side::Left))
        );
        assert_eq!(
            slot_of(&names, &parents, "LeftWrist"),
            Some(Slot::Hand(Side::Left))
        );
        // KayKit: wrist then hand; SMPL: ankle then foot (the toes).
        let names = [
            "hips",
            "lowerarm.l",
            "wrist.l",
            "hand.l",
            "left_ankle",
            "left_foot",
        ];
        let parents = [None, Some(0), Some(1), Some(2), Some(0), Some(4)];
        assert_eq!(
            slot_of(&names, &parents, "wrist.l"),
            Some(Slot::Hand(Side::Left))
        );
        assert_eq!(slot_of(&names, &parents, "hand.l"), None);
        assert_eq!(
            slot_of(&names, &parents, "left_foot"),
            Some(Slot::Toes(Side::Left))
        );
    }

    #[test]
    fn the_chest_is_where_the_arms_branch_off() {
        // CMU's ASF names: the collars hang from `thorax`, below two neck joints.
        let names = [
            "hips",
            "lowerback",
            "upperback",
            "thorax",
            "lowerneck",
            "Neck",
            "Head",
            "LeftCollar",
            "RightCollar",
        ];
        let parents = [
            None,
            Some(0),
            Some(1),
            Some(2),
            Some(3),
            Some(4),
            Some(5),
            Some(3),
            Some(3),
        ];
        assert_eq!(slot_of(&names, &parents, "thorax"), Some(Slot::Chest));
        assert_eq!(slot_of(&names, &parents, "lowerback"), Some(Slot::Spine));
        assert_eq!(slot_of(&names, &parents, "lowerneck"), None);
    }

    #[test]
    fn the_spine_runs_from_above_the_hips_to_below_the_neck() {
        let names = ["Hips", "Spine", "Spine1", "Spine2", "Neck", "Head"];
        let parents = [None, Some(0), Some(1), Some(2), Some(3), Some(4)];
        assert_eq!(slot_of(&names, &parents, "Spine"), Some(Slot::Spine));
        assert_eq!(slot_of(&names, &parents, "Spine1"), None);
        assert_eq!(slot_of(&names, &parents, "Spine2"), Some(Slot::Chest));
        // RobotExpressive: Hips, Abdomen, Torso; KayKit: spine, chest, and no neck.
        let names = ["hips", "spine", "chest", "head"];
        let parents = [None, Some(0), Some(1), Some(2)];
        assert_eq!(slot_of(&names, &parents, "spine"), Some(Slot::Spine));
        assert_eq!(slot_of(&names, &parents, "chest"), Some(Slot::Chest));
        assert_eq!(slot_of(&names, &parents, "head"), Some(Slot::Head));
    }
}
