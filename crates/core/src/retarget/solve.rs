//! The retargeting itself (the rules in `retarget`'s header): the motion's world turns
//! carried onto the character's joints through the rest-pose alignment, frame by frame.

use glam::{Mat3, Quat, Vec3};
use kinema_bvh::Bvh;

use super::{JointMap, MapFixes, RetargetError, RiggedCharacter};
use crate::analysis::UpAxis;
use crate::analysis::lint::floor_from_lowest;
use crate::gltf::{GltfError, SourceLengths, conversion, placed};
use crate::joint_names::{Side, Slot};
use crate::pose::{Rig, TranslationMode};
use crate::world_motion::check as check_bvh_against;

/// The motion on the character's skeleton.
#[derive(Debug)]
pub struct Retargeted {
    /// The character's skeleton (its joints in hierarchy order) with the motion, in metres,
    /// Y up: what the viewer draws with the character's own mesh.
    pub bvh: Bvh,
    pub map: JointMap,
    /// Every character joint's world position and turn at every frame.
    pub frames: Vec<Vec<(Vec3, Quat)>>,
    pub frame_time: f64,
    /// Character leg length over the motion's: how the root's travel was scaled.
    pub travel_scale: f32,
}

/// Where a bone of `slot` points: to the first of these that both skeletons fill.
fn bone_ends(slot: Slot) -> Vec<Slot> {
    use Slot::*;
    match slot {
        Hips => vec![Spine, Chest, Neck, Head],
        Spine => vec![Chest, Neck, Head],
        Chest => vec![Neck, Head],
        Neck => vec![Head],
        Shoulder(side) => vec![UpperArm(side)],
        UpperArm(side) => vec![LowerArm(side)],
        LowerArm(side) => vec![Hand(side)],
        UpperLeg(side) => vec![LowerLeg(side)],
        LowerLeg(side) => vec![Foot(side)],
        Foot(side) => vec![Toes(side)],
        Head | Hand(_) | Toes(_) => Vec::new(),
    }
}

/// The slot a joint of `slot` hangs from in a humanoid (for rigs whose feet or hands are
/// not children of the shin or forearm: IK rigs).
fn limb_parent(slot: Slot) -> Option<Slot> {
    use Slot::*;
    match slot {
        LowerArm(side) => Some(UpperArm(side)),
        Hand(side) => Some(LowerArm(side)),
        LowerLeg(side) => Some(UpperLeg(side)),
        Foot(side) => Some(LowerLeg(side)),
        Toes(side) => Some(Foot(side)),
        _ => None,
    }
}

/// The pair whose left-to-right direction fixes a joint's facing: the thighs for the hips,
/// the shoulders (or upper arms) for the chest.
fn side_pair(slot: Slot) -> Vec<(Slot, Slot)> {
    use Slot::*;
    let pair = |part: fn(Side) -> Slot| (part(Side::Left), part(Side::Right));
    match slot {
        Hips | Spine => vec![pair(UpperLeg)],
        Chest => vec![pair(Shoulder), pair(UpperArm)],
        _ => Vec::new(),
    }
}

/// A frame from an up direction and a left direction (made perpendicular to it).
fn frame(up: Vec3, left: Vec3) -> Option<Mat3> {
    let up = up.try_normalize()?;
    let left = (left - up * left.dot(up)).try_normalize()?;
    Some(Mat3::from_cols(left, up, left.cross(up)))
}

/// `motion` on `character`, its units and up axis guessed.
pub fn retarget(
    motion: &Bvh,
    character: &RiggedCharacter,
    fixes: &MapFixes,
) -> Result<Retargeted, RetargetError> {
    retarget_from(motion, (SourceLengths::Guess, None), character, fixes)
}

/// `motion`, in the units and with the up axis given (`None`: guessed), on `character`.
pub fn retarget_from(
    motion: &Bvh,
    (lengths, up): (SourceLengths, Option<UpAxis>),
    character: &RiggedCharacter,
    fixes: &MapFixes,
) -> Result<Retargeted, RetargetError> {
    let rig = Rig::new(motion.skeleton(), motion.motion())?;
    let source_names = &rig.point_names()[..rig.joint_count()];
    let source_parents: Vec<Option<usize>> =
        (0..rig.joint_count()).map(|j| rig.parent(j)).collect();
    let map = JointMap::new(
        (source_names, &source_parents),
        (&character.names, character.parents()),
        fixes,
    );
    if map.pairs.is_empty() {
        return Err(RetargetError::NoMatch {
            character: character.names.clone(),
            motion: source_names.to_vec(),
        });
    }
    // The motion in the character's space: metres, Y up, as the glTF export has it.
    let mode = TranslationMode::Auto;
    let conversion = conversion(&rig, motion.motion(), mode, lengths, up)?;
    let turn = conversion.source_up.turn_to(UpAxis::Y).as_quat();
    let scale = conversion.scale;
    let mut pose = rig.new_pose();
    let mut source_at = |values: &[f32]| -> Vec<(Vec3, Quat)> {
        rig.evaluate_values(values, mode, &mut pose);
        pose.world_from_point[..rig.joint_count()]
            .iter()
            .map(|world| {
                let (translation, rotation) = placed(world);
                (turn * (scale * translation), (turn * rotation).normalize())
            })
            .collect()
    };
    let source_rest = source_at(&[]);
    let target_rest = character.rest_joints();

    let alignments = alignments(
        &map,
        (&source_rest, &source_parents),
        (&target_rest, character.parents()),
    );
    let travel_scale = leg_length(&map.target_slots, &target_rest)
        .zip(leg_length(&map.source_slots, &source_rest))
        .map_or(1.0, |(target, source)| target / source);

    let solver = Solver {
        character,
        map: &map,
        target_rest: &target_rest,
        alignments: &alignments,
    };
    let frame_count = motion.motion().frame_count();
    let mut frames: Vec<Vec<(Vec3, Quat)>> = (0..frame_count.max(1))
        .map(|frame| {
            let source = source_at(motion.motion().frame(frame).unwrap_or(&[]));
            solver.frame(&source, &source_rest, travel_scale)
        })
        .collect();
    keep_feet_on_the_floor(&mut frames, &target_rest);

    let rest_nodes = character.rest_placed_nodes();
    let frame_time = motion.motion().frame_time();
    let bvh = character
        .hierarchy
        .to_bvh(
            &character.scene,
            &rest_nodes,
            &target_rest,
            &frames,
            frame_time,
        )
        .map_err(GltfError::from)?;
    check_bvh_against(&bvh, &frames).map_err(GltfError::from)?;
    Ok(Retargeted {
        bvh,
        map,
        frames,
        frame_time,
        travel_scale,
    })
}

/// Per matched slot, the world turn that lays the character's rest bone on the motion's.
fn alignments(
    map: &JointMap,
    (source_rest, source_parents): (&[(Vec3, Quat)], &[Option<usize>]),
    (target_rest, target_parents): (&[(Vec3, Quat)], &[Option<usize>]),
) -> std::collections::BTreeMap<Slot, Quat> {
    let mut aligned = std::collections::BTreeMap::new();
    let direction =
        |slots: &std::collections::BTreeMap<Slot, usize>,
         rest: &[(Vec3, Quat)],
         from: Slot,
         to: Slot| { Some(rest[*slots.get(&to)?].0 - rest[*slots.get(&from)?].0) };
    // Towards a joint's first child: a bone's direction where only one side fills the slot
    // it ends at (RobotExpressive's forearm ends at its palms, not at a hand joint).
    let first_child = |parents: &[Option<usize>], rest: &[(Vec3, Quat)], joint: usize| {
        let child = parents.iter().position(|p| *p == Some(joint))?;
        Some(rest[child].0 - rest[joint].0)
    };
    for &(slot, source, target) in &map.pairs {
        let ends = bone_ends(slot);
        let end = (ends.iter())
            .find(|end| map.source_slots.contains_key(end) && map.target_slots.contains_key(end));
        let (source_up, target_up) = match end {
            Some(&end) => (
                direction(&map.source_slots, source_rest, slot, end),
                direction(&map.target_slots, target_rest, slot, end),
            ),
            None if !ends.is_empty() => {
                let towards = |slots: &std::collections::BTreeMap<Slot, usize>,
                               rest: &[(Vec3, Quat)],
                               parents: &[Option<usize>],
                               joint: usize| {
                    (ends
                        .iter()
                        .find_map(|end| direction(slots, rest, slot, *end)))
                    .or_else(|| first_child(parents, rest, joint))
                };
                (
                    towards(&map.source_slots, source_rest, source_parents, source),
                    towards(&map.target_slots, target_rest, target_parents, target),
                )
            }
            None => continue,
        };
        let (Some(source_up), Some(target_up)) = (source_up, target_up) else {
            continue;
        };
        let sides = side_pair(slot).into_iter().find_map(|(left, right)| {
            let source = direction(&map.source_slots, source_rest, right, left)?;
            let target = direction(&map.target_slots, target_rest, right, left)?;
            Some((source, target))
        });
        let turn = match sides.and_then(|(source, target)| {
            Some((frame(source_up, source)?, frame(target_up, target)?))
        }) {
            Some((source, target)) => Quat::from_mat3(&(source * target.transpose())),
            None => Quat::from_rotation_arc(
                target_up.normalize_or(Vec3::Y),
                source_up.normalize_or(Vec3::Y),
            ),
        };
        aligned.insert(slot, turn.normalize());
    }
    // End joints (head, hands, toes) and any without a matched bone turn as the bone
    // they hang from.
    for &(slot, _, _) in &map.pairs {
        if aligned.contains_key(&slot) {
            continue;
        }
        let mut above = limb_parent(slot).or(match slot {
            Slot::Head => Some(Slot::Neck),
            Slot::Neck => Some(Slot::Chest),
            Slot::Chest | Slot::Spine => Some(Slot::Hips),
            _ => None,
        });
        let mut turn = Quat::IDENTITY;
        while let Some(parent) = above {
            if let Some(found) = aligned.get(&parent) {
                turn = *found;
                break;
            }
            above = limb_parent(parent).or(match parent {
                Slot::Neck => Some(Slot::Chest),
                Slot::Chest | Slot::Spine => Some(Slot::Hips),
                _ => None,
            });
        }
        aligned.insert(slot, turn);
    }
    aligned
}

/// Hip to ankle, averaged over the skeleton's legs that have all three joints.
fn leg_length(
    slots: &std::collections::BTreeMap<Slot, usize>,
    rest: &[(Vec3, Quat)],
) -> Option<f32> {
    let mut lengths = Vec::new();
    for side in [Side::Left, Side::Right] {
        let chain = [Slot::UpperLeg(side), Slot::LowerLeg(side), Slot::Foot(side)];
        let joints: Option<Vec<usize>> = chain.iter().map(|s| slots.get(s).copied()).collect();
        if let Some(joints) = joints {
            lengths.push(
                rest[joints[0]].0.distance(rest[joints[1]].0)
                    + rest[joints[1]].0.distance(rest[joints[2]].0),
            );
        }
    }
    let length = lengths.iter().sum::<f32>() / lengths.len().max(1) as f32;
    (length > 1e-6).then_some(length)
}

struct Solver<'a> {
    character: &'a RiggedCharacter,
    map: &'a JointMap,
    target_rest: &'a [(Vec3, Quat)],
    alignments: &'a std::collections::BTreeMap<Slot, Quat>,
}

impl Solver<'_> {
    /// The character's joints in the world for one frame of the motion.
    fn frame(
        &self,
        source: &[(Vec3, Quat)],
        source_rest: &[(Vec3, Quat)],
        travel_scale: f32,
    ) -> Vec<(Vec3, Quat)> {
        let parents = self.character.parents();
        let rest = self.target_rest;
        let slot_of = |joint: usize| self.map.pairs.iter().find(|(_, _, t)| *t == joint);
        let mut world: Vec<(Vec3, Quat)> = Vec::with_capacity(rest.len());
        for joint in 0..rest.len() {
            let rotation = match slot_of(joint) {
                Some(&(slot, s, _)) => {
                    let align = self
                        .alignments
                        .get(&slot)
                        .copied()
                        .unwrap_or(Quat::IDENTITY);
                    source[s].1 * source_rest[s].1.inverse() * align * rest[joint].1
                }
                None => match parents[joint] {
                    Some(parent) => world[parent].1 * (rest[parent].1.inverse() * rest[joint].1),
                    None => rest[joint].1,
                },
            };
            let position = match parents[joint] {
                Some(parent) => {
                    world[parent].0 + hanging(world[parent], rest[parent], rest[joint].0)
                }
                None => rest[joint].0,
            };
            world.push((position, rotation.normalize()));
        }
        // Hands and feet whose joints are not children of the forearm or shin (IK rigs)
        // are put at its end, with what hangs from them.
        for &(slot, _, joint) in &self.map.pairs {
            let Some(parent) =
                limb_parent(slot).and_then(|p| self.map.target_slots.get(&p).copied())
            else {
                continue;
            };
            if parents[joint] == Some(parent) {
                continue;
            }
            let moved = world[parent].0 + hanging(world[parent], rest[parent], rest[joint].0)
                - world[joint].0;
            for (other, (position, _)) in world.iter_mut().enumerate().skip(joint) {
                if other == joint || is_below(parents, other, joint) {
                    *position += moved;
                }
            }
        }
        // The root travels as the motion's hips, scaled.
        if let (Some(&s), Some(&t)) = (
            self.map.source_slots.get(&Slot::Hips),
            self.map.target_slots.get(&Slot::Hips),
        ) {
            let moved = source[s].0 * travel_scale - world[t].0;
            for (position, _) in &mut world {
                *position += moved;
            }
        }
        world
    }
}

/// Where a point at `point_rest` hangs from a joint now at `joint`, that was at
/// `joint_rest`: its rest offset, turned as the joint has turned.
fn hanging(joint: (Vec3, Quat), joint_rest: (Vec3, Quat), point_rest: Vec3) -> Vec3 {
    joint.1 * (joint_rest.1.inverse() * (point_rest - joint_rest.0))
}

fn is_below(parents: &[Option<usize>], mut joint: usize, ancestor: usize) -> bool {
    while let Some(parent) = parents[joint] {
        if parent == ancestor {
            return true;
        }
        joint = parent;
    }
    false
}

/// Lifts (or lowers) the whole clip so that its lowest joint stands, in the median frame,
/// where the character's lowest joint stands at rest.
fn keep_feet_on_the_floor(frames: &mut [Vec<(Vec3, Quat)>], rest: &[(Vec3, Quat)]) {
    let rest_lowest = rest.iter().map(|(p, _)| p.y).fold(f32::INFINITY, f32::min);
    let mut lowest: Vec<f32> = frames
        .iter()
        .map(|frame| frame.iter().map(|(p, _)| p.y).fold(f32::INFINITY, f32::min))
        .filter(|y| y.is_finite())
        .collect();
    if lowest.is_empty() || !rest_lowest.is_finite() {
        return;
    }
    let lift = rest_lowest - floor_from_lowest(&mut lowest);
    for frame in frames {
        for (position, _) in frame {
            position.y += lift;
        }
    }
}
