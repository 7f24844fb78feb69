//! Which way is up, with its sign: +Y (the BVH norm), +Z (Blender, MakeHuman, CMU's original
//! ASF exports), −Y (Azure Kinect body tracking, video trackers writing camera coordinates), or
//! any other of the six axis directions.
//!
//! How it works: a figure's up direction is the one from its feet to its head, so where the
//! skeleton names them (`Head`, `LeftFoot`, `r_ankle`, `toe1-1.R`, …) the guess is the axis
//! direction that vector points along, summed over sampled frames. That is not fooled by a prop
//! held out at arm's length (Xsens' `Prop1`) or by a T-pose's arm span. Skeletons without those
//! names (a crab, a chain of test bones) fall back to the figure's typical extent for the axis
//! (Y or Z), and to the side its floor contacts are on for the sign.

use glam::{DMat3, DQuat, DVec3, Vec3};
use kinema_bvh::Motion;

use crate::pose::{Rig, TranslationMode};

use super::{for_sampled_poses, typical_pose_size};

/// One of the six axis directions a file can stand along.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UpAxis {
    X,
    NegX,
    Y,
    NegY,
    Z,
    NegZ,
}

impl UpAxis {
    pub const ALL: [UpAxis; 6] = [
        UpAxis::X,
        UpAxis::NegX,
        UpAxis::Y,
        UpAxis::NegY,
        UpAxis::Z,
        UpAxis::NegZ,
    ];

    /// The spelling of the command line, `info --json` and Python: `y`, `-y`, `x`, ….
    pub fn name(self) -> &'static str {
        match self {
            UpAxis::X => "x",
            UpAxis::NegX => "-x",
            UpAxis::Y => "y",
            UpAxis::NegY => "-y",
            UpAxis::Z => "z",
            UpAxis::NegZ => "-z",
        }
    }

    /// Reads `name`'s spelling; `+y` and upper case are taken too.
    pub fn from_name(name: &str) -> Option<UpAxis> {
        let name = name.trim().to_ascii_lowercase();
        let name = name.strip_prefix('+').unwrap_or(&name);
        UpAxis::ALL.into_iter().find(|axis| axis.name() == name)
    }

    /// The coordinate (0 = X, 1 = Y, 2 = Z) that holds height, whatever its sign.
    pub fn index(self) -> usize {
        match self {
            UpAxis::X | UpAxis::NegX => 0,
            UpAxis::Y | UpAxis::NegY => 1,
            UpAxis::Z | UpAxis::NegZ => 2,
        }
    }

    /// +1 where height grows with the coordinate, −1 where it shrinks.
    pub fn sign(self) -> f32 {
        match self {
            UpAxis::X | UpAxis::Y | UpAxis::Z => 1.0,
            UpAxis::NegX | UpAxis::NegY | UpAxis::NegZ => -1.0,
        }
    }

    /// The unit vector pointing up, in file coordinates.
    pub fn vector(self) -> Vec3 {
        let mut up = Vec3::ZERO;
        up[self.index()] = self.sign();
        up
    }

    /// How high `point` (file coordinates) is.
    pub fn height_of(self, point: Vec3) -> f32 {
        point[self.index()] * self.sign()
    }

    /// The axis direction nearest to `direction` (its largest component, with that sign).
    pub fn nearest(direction: Vec3) -> UpAxis {
        let size = direction.abs();
        let (index, negative) = if size.y >= size.x && size.y >= size.z {
            (1, direction.y < 0.0)
        } else if size.z >= size.x {
            (2, direction.z < 0.0)
        } else {
            (0, direction.x < 0.0)
        };
        UpAxis::along(index, negative)
    }

    /// The direction along coordinate `index` (0 = X, 1 = Y, 2 = Z), negative or not.
    pub fn along(index: usize, negative: bool) -> UpAxis {
        [
            [UpAxis::X, UpAxis::NegX],
            [UpAxis::Y, UpAxis::NegY],
            [UpAxis::Z, UpAxis::NegZ],
        ][index.min(2)][usize::from(negative)]
    }

    /// The turn that stands a figure of this file Y-up: the one rule the display, the floor,
    /// `convert --up` and the library all use. Exact (its entries are 0 and ±1):
    /// Z-up turns a quarter about X (+Z becomes +Y, +Y becomes −Z); −Y-up (camera
    /// coordinates) turns half about X, so the figure also faces the other way along Z, as
    /// it faced the camera; ±X-up turns a quarter about Z.
    pub fn y_up_from_file(self) -> DMat3 {
        let (x, y, z) = (DVec3::X, DVec3::Y, DVec3::Z);
        // Columns: where file X, Y and Z go.
        let [cx, cy, cz] = match self {
            UpAxis::Y => [x, y, z],
            UpAxis::NegY => [x, -y, -z],
            UpAxis::Z => [x, -z, y],
            UpAxis::NegZ => [x, z, -y],
            UpAxis::X => [y, -x, z],
            UpAxis::NegX => [-y, x, z],
        };
        DMat3::from_cols(cx, cy, cz)
    }

    /// The turn from a figure standing along `self` to one standing along `to`.
    pub fn turn_to(self, to: UpAxis) -> DQuat {
        DQuat::from_mat3(&(to.y_up_from_file().transpose() * self.y_up_from_file()))
    }
}

impl std::fmt::Display for UpAxis {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.write_str(self.name())
    }
}

/// The up axis of a motion: from feet to head where the skeleton names them, else from its
/// typical extent and floor contacts.
pub fn guess_up_axis(rig: &Rig, motion: &Motion, mode: TranslationMode) -> UpAxis {
    guess_up_axis_with_size(rig, motion, mode, || typical_pose_size(rig, motion, mode))
}

/// As `guess_up_axis`, with the typical pose size computed only when the names do not decide
/// (`super::stature` has it already).
pub(super) fn guess_up_axis_with_size(
    rig: &Rig,
    motion: &Motion,
    mode: TranslationMode,
    typical_size: impl FnOnce() -> Vec3,
) -> UpAxis {
    let (body, body_length) = match body_up_direction(rig, motion, mode) {
        Some((direction, length)) => (Some(direction), length),
        None => (None, 0.0),
    };
    if let Some(up) = body.map(UpAxis::nearest)
        && up.index() != 0
    {
        return up;
    }
    let typical_size = typical_size();
    if let Some(body) = body {
        // Head and feet apart along X: a figure standing along X points there squarely, is
        // longest along X, and its feet-to-head span is much of that length. An elephant's
        // head is as far ahead of its feet as above them, and bvhio's folded rest pose (legs
        // and spine both along +X) spans a tenth of its length: their extent says more than
        // their body chain.
        let squarely = body.x.abs() >= 0.9 * body.length();
        let longest = typical_size.x >= typical_size.y && typical_size.x >= typical_size.z;
        if squarely && longest && body_length >= 0.5 * typical_size.x {
            return UpAxis::nearest(body);
        }
    }
    let index = axis_from_size(typical_size);
    let negative = match body {
        // Head well above or below the feet along the axis chosen (an elephant's, up and
        // ahead): the body tells up from down. Nearly level (a figure lying down), it does
        // not, and the floor contacts do.
        Some(body) if body[index].abs() > 0.5 * body.length() => body[index] < 0.0,
        _ => floor_is_on_the_high_side(rig, motion, mode, index),
    };
    UpAxis::along(index, negative)
}

/// Y unless the figure is clearly taller along Z than along Y and at least as long along Z
/// as along X (so a flat, wide creature stays Y-up). X is never guessed from extent alone: a
/// wide creature and a figure lying along X look alike. So a figure without body names
/// that is flatter than it is wide (a crab) is told up from down along Y only.
fn axis_from_size(typical_size: Vec3) -> usize {
    if typical_size.z > 1.2 * typical_size.y && typical_size.z >= typical_size.x {
        2
    } else {
        1
    }
}

/// Whether clearly more points (twice as many) sit at the top of the extent along `axis`
/// than at its bottom, over sampled frames. Feet, toes and their End Sites crowd the floor;
/// one head, or a crab's two eyes, reach the top. A chain of test bones, as many at each end,
/// stays the right way up.
fn floor_is_on_the_high_side(
    rig: &Rig,
    motion: &Motion,
    mode: TranslationMode,
    axis: usize,
) -> bool {
    let (mut low, mut high) = (0usize, 0usize);
    for_sampled_poses(rig, motion, mode, |pose| {
        let (min, max) = pose
            .positions()
            .fold((f32::MAX, f32::MIN), |(min, max), p| {
                (min.min(p[axis]), max.max(p[axis]))
            });
        // Within 5% of the extent of either end counts as touching it.
        let near = 0.05 * (max - min);
        if near > 0.0 {
            for p in pose.positions() {
                low += usize::from(p[axis] <= min + near);
                high += usize::from(p[axis] >= max - near);
            }
        }
    });
    high >= 2 * low.max(1)
}

/// The sum over sampled frames of the unit vector from the feet to the head (from the mean of
/// the feet to the head where both are named, from the root to the head or from the feet to
/// the root where only one is), and the mean distance between them. `None` when neither is
/// named.
fn body_up_direction(rig: &Rig, motion: &Motion, mode: TranslationMode) -> Option<(Vec3, f32)> {
    let (head, feet) = named_head_and_feet(rig);
    if head.is_none() && feet.is_empty() {
        return None;
    }
    let (mut sum, mut length, mut samples) = (Vec3::ZERO, 0.0, 0);
    for_sampled_poses(rig, motion, mode, |pose| {
        let root = pose.position(0);
        let top = head.map_or(root, |head| pose.position(head));
        let bottom = if feet.is_empty() {
            root
        } else {
            feet.iter().map(|&foot| pose.position(foot)).sum::<Vec3>() / feet.len() as f32
        };
        sum += (top - bottom).normalize_or_zero();
        length += top.distance(bottom);
        samples += 1;
    });
    (sum != Vec3::ZERO).then_some((sum, length / samples.max(1) as f32))
}

/// The shallowest joint named like a head, and every joint named like a foot, ankle or toe.
fn named_head_and_feet(rig: &Rig) -> (Option<usize>, Vec<usize>) {
    let names = &rig.point_names()[..rig.joint_count()];
    let mut depth = vec![0usize; names.len()];
    for joint in 0..names.len() {
        depth[joint] = rig.parent(joint).map_or(0, |parent| depth[parent] + 1);
    }
    let lower: Vec<String> = names.iter().map(|name| name.to_lowercase()).collect();
    let head = (0..names.len())
        .filter(|&joint| lower[joint].contains("head"))
        .min_by_key(|&joint| depth[joint]);
    let feet: Vec<usize> = (0..names.len())
        .filter(|&joint| {
            let name = &lower[joint];
            name.contains("foot") || name.contains("ankle") || name.contains("toe")
        })
        .collect();
    (head, feet)
}

/// The head and the feet, where the skeleton names both.
pub(crate) fn head_and_feet(rig: &Rig) -> Option<(usize, Vec<usize>)> {
    match named_head_and_feet(rig) {
        (Some(head), feet) if !feet.is_empty() => Some((head, feet)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rig_and_motion(text: &str) -> (Rig, Motion) {
        let bvh = kinema_bvh::parse(text.as_bytes()).expect("test BVH parses");
        let rig = Rig::new(bvh.skeleton(), bvh.motion()).expect("rig builds");
        let (_, motion, _) = bvh.into_parts();
        (rig, motion)
    }

    /// A stick figure standing along `up`, holding a prop far out along X.
    fn figure(head: &str, foot: &str, prop: &str) -> String {
        format!(
            "HIERARCHY\nROOT Hips\n{{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n \
             JOINT Head\n {{\n  OFFSET {head}\n  End Site\n  {{\n   OFFSET 0 0 0\n  }}\n }}\n \
             JOINT LeftFoot\n {{\n  OFFSET {foot}\n  End Site\n  {{\n   OFFSET 0 0 0\n  }}\n }}\n \
             JOINT Prop1\n {{\n  OFFSET {prop}\n  End Site\n  {{\n   OFFSET 0 0 0\n  }}\n }}\n\
             }}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n"
        )
    }

    fn guess(text: &str) -> UpAxis {
        let (rig, motion) = rig_and_motion(text);
        guess_up_axis(&rig, &motion, TranslationMode::Auto)
    }

    #[test]
    fn head_above_feet_decides_even_with_a_far_prop() {
        // Extent alone would call both of these X-long figures Y-up.
        assert_eq!(guess(&figure("0 0 80", "0 0 -90", "400 0 0")), UpAxis::Z);
        assert_eq!(guess(&figure("0 80 0", "0 -90 0", "0 0 400")), UpAxis::Y);
    }

    #[test]
    fn head_below_feet_is_a_negative_axis() {
        assert_eq!(guess(&figure("0 -80 0", "0 90 0", "0 0 400")), UpAxis::NegY);
        assert_eq!(guess(&figure("0 0 -80", "0 0 90", "400 0 0")), UpAxis::NegZ);
        assert_eq!(guess(&figure("-80 0 0", "90 0 0", "0 0 40")), UpAxis::NegX);
        assert_eq!(guess(&figure("80 0 0", "-90 0 0", "0 0 40")), UpAxis::X);
    }

    #[test]
    fn without_body_names_the_extent_decides() {
        let text = "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n End Site\n {\n  OFFSET 1 2 30\n }\n}\n\
                    MOTION\nFrames: 0\nFrame Time: 0.1\n";
        assert_eq!(guess(text), UpAxis::Z);
    }

    #[test]
    fn without_body_names_the_floor_contacts_give_the_sign() {
        // A tripod: three legs reach down to the floor from a body with one antenna.
        let tripod = |sign: f32| {
            let leg = |name: &str, x: f32, z: f32| {
                format!(
                    " JOINT {name}\n {{\n  OFFSET {x} {} {z}\n  End Site\n  {{\n   OFFSET 0 {} 0\n  }}\n }}\n",
                    -5.0 * sign,
                    -5.0 * sign
                )
            };
            format!(
                "HIERARCHY\nROOT body\n{{\n OFFSET 0 0 0\n{}{}{} JOINT antenna\n {{\n  OFFSET 0 \
                 {} 0\n  End Site\n  {{\n   OFFSET 0 {} 0\n  }}\n }}\n}}\nMOTION\nFrames: 0\n\
                 Frame Time: 0.1\n",
                leg("leg1", 3.0, 0.0),
                leg("leg2", -3.0, 1.0),
                leg("leg3", 0.0, -3.0),
                2.0 * sign,
                2.0 * sign
            )
        };
        assert_eq!(guess(&tripod(1.0)), UpAxis::Y);
        assert_eq!(guess(&tripod(-1.0)), UpAxis::NegY);
    }

    #[test]
    fn names_read_back_and_turns_are_exact() {
        for axis in UpAxis::ALL {
            assert_eq!(UpAxis::from_name(axis.name()), Some(axis));
            let up = axis.y_up_from_file() * axis.vector().as_dvec3();
            assert_eq!(up, DVec3::Y, "{axis}");
            assert!(
                (axis.y_up_from_file().determinant() - 1.0).abs() < 1e-12,
                "{axis}"
            );
            for to in UpAxis::ALL {
                let turned = axis.turn_to(to) * axis.vector().as_dvec3();
                assert!(
                    turned.distance(to.vector().as_dvec3()) < 1e-12,
                    "{axis} to {to}"
                );
            }
        }
        assert_eq!(UpAxis::from_name("+Z"), Some(UpAxis::Z));
        assert_eq!(UpAxis::from_name("up"), None);
    }
}
