//! A motion on a rigged character: `kinema --character hero.glb motion.bvh`, Look ▸
//! Character… and `convert motion.bvh --onto hero.glb -o out.glb`.
//!
//! The rules (docs/retarget.md):
//! 1. Joints are matched by what their names say (`names`), across the common conventions;
//!    the user's fixes, per slot, come first.
//! 2. Both skeletons stand in one space: the motion converted to metres and Y up as the glTF
//!    export converts it, the character as its file has it.
//! 3. Rest poses are aligned by bone directions: for each matched joint, the turn that lays
//!    the character's bone along the motion's at rest (a T-pose against an A-pose), the hips
//!    and chest by their up and side directions together.
//! 4. Each frame, a matched joint turns in the world as the motion's turns from its rest;
//!    an unmatched one keeps its rest turn against its parent.
//! 5. The root travels as the motion's hips do, scaled by the ratio of leg lengths; the feet
//!    stay on the floor: the clip is lifted so that its lowest joint stands, in the median
//!    frame, where it stands at rest.

mod character;
mod solve;
mod write;

pub use crate::joint_names::{Side, Slot, all_slots, side_in_name};
pub use character::RiggedCharacter;
pub use solve::{Retargeted, retarget, retarget_from};
pub use write::write_onto;

use std::collections::BTreeMap;

use crate::gltf::GltfError;
use crate::pose::RigError;

#[derive(Debug, thiserror::Error)]
pub enum RetargetError {
    #[error("not a character kinema can read: {0}")]
    Read(String),
    #[error(
        "no joint of the character matches one of the motion's: the character has {}; the motion has {}",
        .character.join(", "),
        .motion.join(", ")
    )]
    NoMatch {
        character: Vec<String>,
        motion: Vec<String>,
    },
    #[error("inconsistent skeleton: {0}")]
    Rig(#[from] RigError),
    #[error(transparent)]
    Gltf(#[from] GltfError),
    #[error("{0}")]
    Write(String),
}

/// The user's fixes to the joint map, per slot: which joint of the character and of the
/// motion fills it (`None`: leave the slot empty), over what the names say.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MapFixes {
    pub character: BTreeMap<Slot, Option<String>>,
    pub motion: BTreeMap<Slot, Option<String>>,
}

/// Which joint of the motion (source) drives which joint of the character (target).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct JointMap {
    /// (slot, source joint, target joint), in slot order.
    pub pairs: Vec<(Slot, usize, usize)>,
    /// Slots of each side, found by name or fixed (with the joint filling them).
    pub source_slots: BTreeMap<Slot, usize>,
    pub target_slots: BTreeMap<Slot, usize>,
}

impl JointMap {
    pub fn new(
        source: (&[String], &[Option<usize>]),
        target: (&[String], &[Option<usize>]),
        fixes: &MapFixes,
    ) -> JointMap {
        let source_slots = slot_table(source, &fixes.motion);
        let target_slots = slot_table(target, &fixes.character);
        let pairs = (source_slots.iter())
            .filter_map(|(slot, &s)| target_slots.get(slot).map(|&t| (*slot, s, t)))
            .collect();
        JointMap {
            pairs,
            source_slots,
            target_slots,
        }
    }

    /// The character's joints no slot pair drives.
    pub fn unmapped_targets(&self, joint_count: usize) -> Vec<usize> {
        (0..joint_count)
            .filter(|joint| !self.pairs.iter().any(|(_, _, t)| t == joint))
            .collect()
    }
}

fn slot_table(
    (names, parents): (&[String], &[Option<usize>]),
    fixes: &BTreeMap<Slot, Option<String>>,
) -> BTreeMap<Slot, usize> {
    let mut table: BTreeMap<Slot, usize> = crate::joint_names::slots(names, parents)
        .into_iter()
        .enumerate()
        .filter_map(|(joint, slot)| slot.map(|slot| (slot, joint)))
        .collect();
    for (slot, name) in fixes {
        let joint = name
            .as_ref()
            .and_then(|name| names.iter().position(|n| n == name));
        // A joint fixed into this slot leaves the one it had.
        if let Some(joint) = joint {
            table.retain(|_, j| *j != joint);
        }
        match joint {
            Some(joint) => table.insert(*slot, joint),
            None => table.remove(slot),
        };
    }
    table
}
