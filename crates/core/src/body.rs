//! A smooth mannequin made from the skeleton itself, for the glTF export (glTF viewers show
//! nothing for a bare skeleton): one tapered capsule per bone, skinned so that each joint
//! bends smoothly. Limbs' radii follow their bones' lengths; where the joint names say which
//! is which, the torso (central spine, chest and pelvis joints) is broad, the head round,
//! the neck, hands, fingers and feet their own sizes (`Role`). Other skeletons (animals,
//! hands, robots) get the length rule throughout.
//!
//! Skinning rule (linear blend): a capsule from joint `p` to point `c` follows `p`; over its
//! last quarter it blends towards `c` (half and half at `c`), over its first quarter towards
//! `p`'s parent (half and half at `p`). Two capsules meeting at a joint therefore carry the
//! same weights there, and the surface stays closed when the joint bends.

use glam::Vec3;

/// A skinned triangle mesh in the skeleton's rest pose (its bind pose).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BodyMesh {
    pub positions: Vec<[f32; 3]>,
    /// Unit length.
    pub normals: Vec<[f32; 3]>,
    /// Joint indices (into the skeleton's joints); unused slots are 0 with weight 0.
    pub joints: Vec<[u16; 4]>,
    /// Sum to 1.
    pub weights: Vec<[f32; 4]>,
    /// Each vertex's colour, linear RGB as unorm8 (a rigged character's own); empty: the
    /// whole body takes the colour it is drawn in.
    pub colors: Vec<[u8; 4]>,
    /// Counter-clockwise triangles seen from outside.
    pub indices: Vec<u32>,
}

impl BodyMesh {
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }
}

/// Points around a capsule's axis.
const AROUND: usize = 12;
/// Rings in each end cap, the pole excluded.
const CAP_RINGS: usize = 3;
/// Rings along the capsule's side, both ends included.
const SIDE_RINGS: usize = 5;

/// The mannequin of a skeleton at rest: every point's name and parent (joints first, End
/// Sites after), `joint_count` of them joints, and every point's rest position in the world.
/// Bones shorter than a thousandth of the figure, or with a position that is not finite,
/// get no capsule: a zero-length or NaN bone never makes a NaN vertex.
pub fn mannequin(
    names: &[String],
    parents: &[Option<usize>],
    joint_count: usize,
    rest: &[Vec3],
) -> BodyMesh {
    let figure = figure_size(rest);
    let mut body = BodyMesh::default();
    if figure <= 0.0 {
        return body;
    }
    let length_of = |point: usize, parent: usize| rest[parent].distance(rest[point]);
    // The head is one ball, along its longest bone (to its top, not to the eyes).
    let mut longest_from = vec![0.0f32; parents.len()];
    for (point, parent) in parents.iter().enumerate() {
        if let Some(parent) = *parent {
            longest_from[parent] = longest_from[parent].max(length_of(point, parent));
        }
    }
    for (point, parent) in parents.iter().enumerate() {
        let Some(parent) = *parent else { continue };
        let (start, end) = (rest[parent], rest[point]);
        let length = length_of(point, parent);
        if !length.is_finite() || length < 1e-3 * figure {
            continue;
        }
        let role = Role::of(&names[parent]);
        if role == Role::Hidden || (role == Role::Head && length < longest_from[parent]) {
            continue;
        }
        // The torso narrows into a leg or an arm (hips to thigh, chest to collarbone), and
        // into the neck, so that the chest does not end in a dome beside the head.
        let taper = match role {
            Role::Torso if is_sided(&names[point]) => 0.5,
            Role::Torso if matches!(Role::of(&names[point]), Role::Neck | Role::Head) => 0.4,
            role => role.taper(),
        };
        // The head is a ball around the middle of its bone, not a capsule along all of it.
        let (from, to) = if role == Role::Head {
            (0.3, 0.7)
        } else {
            (0.0, 1.0)
        };
        let bone = Bone {
            start: start.lerp(end, from),
            end: start.lerp(end, to),
            along_bone: (from, to),
            radius: role.radius(length, figure),
            taper,
            follows: parent as u16,
            towards_end: (point < joint_count).then_some(point as u16),
            towards_start: parents[parent].map(|grandparent| grandparent as u16),
        };
        bone.append_to(&mut body);
    }
    body
}

/// The largest extent of the rest pose along any axis, over finite points.
fn figure_size(rest: &[Vec3]) -> f32 {
    let finite = rest.iter().filter(|point| point.is_finite());
    let (low, high) = finite.fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(low, high), p| {
        (low.min(*p), high.max(*p))
    });
    let size = (high - low).max_element();
    if size.is_finite() { size } else { 0.0 }
}

/// What a bone is, from the name of the joint it follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// A central spine, chest or pelvis joint: its bones (to the next vertebra, the hips,
    /// the shoulders) make the torso.
    Torso,
    Neck,
    Head,
    Hand,
    Finger,
    Foot,
    /// Anything else: arms, legs, tails, an animal's or a robot's parts.
    Limb,
    /// Inside another part, or a marker past its end (eyes, a jaw, `HeadTop_End`, 3ds Max's
    /// `Nub`s): no capsule, or it would stick out of the head or the fingertips.
    Hidden,
}

impl Role {
    fn of(name: &str) -> Role {
        let lower = name.to_ascii_lowercase();
        // The part after a namespace or prefix (`mixamorig:Spine`, `Bip01 Spine`).
        let word = lower.rsplit([':', ' ', '|']).next().unwrap_or(&lower);
        let has = |parts: &[&str]| parts.iter().any(|part| word.contains(part));
        if has(&[
            "eye", "jaw", "nub", "headtop", "head_top", "headend", "head_end",
        ]) || word.ends_with("_end")
        {
            Role::Hidden
        } else if has(&["head"]) {
            Role::Head
        } else if has(&["neck"]) {
            Role::Neck
        } else if has(&[
            "finger", "thumb", "index", "middle", "ring", "pinky", "little",
        ]) {
            Role::Finger
        } else if has(&["hand", "wrist", "palm"]) {
            Role::Hand
        } else if has(&["foot", "ankle", "toe", "heel"]) {
            Role::Foot
        } else if has(&[
            "hip", "pelvis", "spine", "chest", "torso", "abdomen", "back", "waist",
        ]) && !is_sided(name)
        {
            Role::Torso
        } else {
            Role::Limb
        }
    }

    /// The radius at a bone's start, from its length and the figure's size.
    fn radius(self, length: f32, figure: f32) -> f32 {
        let limb = (0.16 * length).clamp(0.006 * figure, 0.05 * figure);
        match self {
            Role::Torso => 0.075 * figure,
            Role::Neck => 0.03 * figure,
            Role::Head => (0.35 * length).clamp(0.035 * figure, 0.06 * figure),
            Role::Hand => limb.min(0.025 * figure),
            Role::Finger => limb.min(0.007 * figure),
            Role::Foot => limb.min(0.028 * figure),
            Role::Limb | Role::Hidden => limb,
        }
    }

    /// The end radius over the start radius: limbs taper, the torso and head do not.
    fn taper(self) -> f32 {
        match self {
            Role::Torso | Role::Head => 1.0,
            _ => 0.8,
        }
    }
}

/// Whether a name says left or right (`LeftHip`, `LHipJoint`, `hip.l`, `R_Hip`,
/// `Bip01 L Thigh`): sided hips and shoulders are legs' and arms' joints, not the torso's.
/// The retargeting's reading of a name decides it, so the two never disagree.
fn is_sided(name: &str) -> bool {
    crate::joint_names::side_in_name(name).is_some()
}

struct Bone {
    start: Vec3,
    end: Vec3,
    /// Where the capsule starts and ends along the skeleton's bone (0 at the joint it
    /// follows, 1 at the next point): the skinning weights follow the skeleton's bone.
    along_bone: (f32, f32),
    radius: f32,
    /// The end's radius over the start's.
    taper: f32,
    follows: u16,
    /// The joint at the end, when the end is a joint (an End Site moves with `follows`).
    towards_end: Option<u16>,
    /// `follows`'s parent, when it has one.
    towards_start: Option<u16>,
}

impl Bone {
    fn append_to(&self, body: &mut BodyMesh) {
        let axis = self.end - self.start;
        let length = axis.length();
        let along = axis / length;
        let side = along.any_orthonormal_vector();
        let up = along.cross(side);
        let end_radius = self.taper * self.radius;
        let first = body.positions.len() as u32;

        // Rings from the start pole to the end pole: (distance along, radius, normal's
        // share along the axis and around it).
        let mut rings: Vec<(f32, f32, f32, f32)> = Vec::new();
        for ring in 1..=CAP_RINGS {
            let angle = std::f32::consts::FRAC_PI_2 * (1.0 - ring as f32 / CAP_RINGS as f32);
            let (sin, cos) = angle.sin_cos();
            rings.push((-self.radius * sin, self.radius * cos, -sin, cos));
        }
        for ring in 1..SIDE_RINGS - 1 {
            let t = ring as f32 / (SIDE_RINGS - 1) as f32;
            let radius = self.radius + (end_radius - self.radius) * t;
            rings.push((length * t, radius, 0.0, 1.0));
        }
        for ring in 0..CAP_RINGS {
            let angle = std::f32::consts::FRAC_PI_2 * ring as f32 / CAP_RINGS as f32;
            let (sin, cos) = angle.sin_cos();
            rings.push((length + end_radius * sin, end_radius * cos, sin, cos));
        }

        self.push_vertex(body, self.start - along * self.radius, -along, 0.0);
        for &(distance, radius, axial, radial) in &rings {
            for step in 0..AROUND {
                let angle = std::f32::consts::TAU * step as f32 / AROUND as f32;
                let (sin, cos) = angle.sin_cos();
                let outwards = side * cos + up * sin;
                let position = self.start + along * distance + outwards * radius;
                let normal = (along * axial + outwards * radial).normalize();
                self.push_vertex(body, position, normal, distance / length);
            }
        }
        self.push_vertex(body, self.end + along * end_radius, along, 1.0);

        let ring_count = rings.len() as u32;
        let around = AROUND as u32;
        let ring_start = |ring: u32| first + 1 + ring * around;
        let last = first + 1 + ring_count * around;
        for step in 0..around {
            let next = (step + 1) % around;
            // Start cap fan: the pole looks along −axis, so the ring runs the other way.
            body.indices
                .extend([first, ring_start(0) + next, ring_start(0) + step]);
            for ring in 0..ring_count - 1 {
                let (a, b) = (ring_start(ring), ring_start(ring + 1));
                body.indices.extend([a + step, a + next, b + step]);
                body.indices.extend([a + next, b + next, b + step]);
            }
            let top = ring_start(ring_count - 1);
            body.indices.extend([top + step, top + next, last]);
        }
    }

    /// `t`: how far along the capsule, 0 at the start and 1 at the end (clamped).
    fn push_vertex(&self, body: &mut BodyMesh, position: Vec3, normal: Vec3, t: f32) {
        let (from, to) = self.along_bone;
        let t = from + (to - from) * t.clamp(0.0, 1.0);
        let to_end = self
            .towards_end
            .map_or(0.0, |_| 0.5 * smoothstep(0.75, 1.0, t));
        let to_start = (self.towards_start).map_or(0.0, |_| 0.5 * (1.0 - smoothstep(0.0, 0.25, t)));
        let mut joints = [self.follows, 0, 0, 0];
        let mut weights = [1.0 - to_end - to_start, 0.0, 0.0, 0.0];
        let mut slot = 1;
        for (joint, weight) in [(self.towards_end, to_end), (self.towards_start, to_start)] {
            if let Some(joint) = joint
                && weight > 0.0
            {
                joints[slot] = joint;
                weights[slot] = weight;
                slot += 1;
            }
        }
        body.positions.push(position.to_array());
        body.normals.push(normal.to_array());
        body.joints.push(joints);
        body.weights.push(weights);
    }
}

fn smoothstep(from: f32, to: f32, x: f32) -> f32 {
    let t = ((x - from) / (to - from)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A leg: hip at 1 m, knee at 0.5 m, ankle at the floor, toe End Site in front.
    fn leg() -> (Vec<Option<usize>>, Vec<Vec3>) {
        let parents = vec![None, Some(0), Some(1), Some(2)];
        let rest = vec![
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, 0.5, 0.0),
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 0.15),
        ];
        (parents, rest)
    }

    #[test]
    fn every_vertex_is_finite_with_unit_normals_and_weights_summing_to_one() {
        let (parents, rest) = leg();
        let body = mannequin(&names(4), &parents, 3, &rest);
        assert_eq!(
            body.vertex_count(),
            3 * (2 + AROUND * (2 * CAP_RINGS + SIDE_RINGS - 2))
        );
        for ((position, normal), weights) in
            body.positions.iter().zip(&body.normals).zip(&body.weights)
        {
            assert!(position.iter().all(|v| v.is_finite()));
            assert!((Vec3::from(*normal).length() - 1.0).abs() < 1e-5);
            assert!((weights.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        }
        assert!(
            body.indices
                .iter()
                .all(|&index| (index as usize) < body.vertex_count())
        );
        assert!(body.joints.iter().flatten().all(|&joint| joint < 3));
    }

    #[test]
    fn triangles_face_outwards() {
        let (parents, rest) = leg();
        let body = mannequin(&names(4), &parents, 3, &rest);
        let vertex = |index: u32| Vec3::from(body.positions[index as usize]);
        for triangle in body.indices.chunks(3) {
            let [a, b, c] = [
                vertex(triangle[0]),
                vertex(triangle[1]),
                vertex(triangle[2]),
            ];
            let face_normal = (b - a).cross(c - a);
            let vertex_normals: Vec3 = triangle
                .iter()
                .map(|&index| Vec3::from(body.normals[index as usize]))
                .sum();
            assert!(
                face_normal.dot(vertex_normals) > 0.0,
                "{triangle:?} faces inwards"
            );
        }
    }

    #[test]
    fn the_knee_is_shared_half_and_half() {
        let (parents, rest) = leg();
        let body = mannequin(&names(4), &parents, 3, &rest);
        let knee = rest[1];
        let at_knee: Vec<usize> = (0..body.vertex_count())
            .filter(|&v| {
                let p = Vec3::from(body.positions[v]);
                (p.y - knee.y).abs() < 1e-4 && p.distance(knee) > 0.01
            })
            .collect();
        assert!(!at_knee.is_empty());
        for vertex in at_knee {
            let weight_of = |joint: u16| -> f32 {
                (body.joints[vertex].iter().zip(body.weights[vertex]))
                    .filter(|(j, _)| **j == joint)
                    .map(|(_, w)| w)
                    .sum()
            };
            assert!((weight_of(0) - 0.5).abs() < 1e-5, "hip weight at the knee");
            assert!((weight_of(1) - 0.5).abs() < 1e-5, "knee weight at the knee");
        }
    }

    #[test]
    fn zero_length_and_nan_bones_make_no_vertices() {
        let parents = vec![None, Some(0), Some(1), Some(0)];
        let rest = vec![
            Vec3::ZERO,
            Vec3::ZERO,
            Vec3::new(f32::NAN, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        let body = mannequin(&names(4), &parents, 3, &rest);
        assert_eq!(
            body.vertex_count(),
            2 + AROUND * (2 * CAP_RINGS + SIDE_RINGS - 2)
        );
        assert!(body.positions.iter().flatten().all(|v| v.is_finite()));
        assert_eq!(
            mannequin(&names(1), &[None], 1, &[Vec3::ZERO]),
            BodyMesh::default()
        );
    }

    #[test]
    fn names_say_which_part_is_which() {
        let cases = [
            ("Hips", Role::Torso),
            ("mixamorig:Spine1", Role::Torso),
            ("Bip01 Pelvis", Role::Torso),
            ("LowerBack", Role::Torso),
            ("LeftHip", Role::Limb),
            ("LHipJoint", Role::Limb),
            ("hip.l", Role::Limb),
            ("R_Hip", Role::Limb),
            ("Neck1", Role::Neck),
            ("Head", Role::Head),
            ("mixamorig:HeadTop_End", Role::Hidden),
            ("LeftEye", Role::Hidden),
            ("Bip01 R Finger0Nub", Role::Hidden),
            ("LeftHandIndex1", Role::Finger),
            ("RightHand", Role::Hand),
            ("LeftToeBase", Role::Foot),
            ("LeftForeArm", Role::Limb),
            ("Tail2", Role::Limb),
        ];
        for (name, role) in cases {
            assert_eq!(Role::of(name), role, "{name}");
        }
    }

    /// Joints with no part's name: the length rule throughout.
    fn names(count: usize) -> Vec<String> {
        (0..count).map(|point| format!("j{point}")).collect()
    }
}
