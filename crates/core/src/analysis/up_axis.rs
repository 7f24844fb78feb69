//! Which way is up: Y (the BVH norm) or Z (Blender, MakeHuman, CMU's original ASF exports).
//!
//! How it works: a figure's up direction is the one from its feet to its head, so where the
//! skeleton names them (`Head`, `LeftFoot`, `r_ankle`, `toe1-1.R`, …) the guess is the axis
//! that vector points along, summed over sampled frames. That is not fooled by a prop held out
//! at arm's length (Xsens' `Prop1`) or by a T-pose's arm span. Skeletons without those names
//! (a crab, a chain of test bones) fall back to the figure's typical extent.

use glam::Vec3;
use kinema_bvh::Motion;

use crate::pose::{Rig, TranslationMode};

use super::{for_sampled_poses, typical_pose_size};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpAxis {
    Y,
    Z,
}

impl UpAxis {
    pub fn name(self) -> &'static str {
        match self {
            UpAxis::Y => "Y",
            UpAxis::Z => "Z",
        }
    }

    pub fn index(self) -> usize {
        match self {
            UpAxis::Y => 1,
            UpAxis::Z => 2,
        }
    }
}

/// The up axis of a motion: from feet to head where the skeleton names them, else from its
/// typical extent.
pub fn guess_up_axis(rig: &Rig, motion: &Motion, mode: TranslationMode) -> UpAxis {
    if let Some(up) = body_up_direction(rig, motion, mode) {
        let up = up.abs();
        if up.y >= up.x && up.y >= up.z {
            return UpAxis::Y;
        }
        if up.z >= up.x && up.z >= up.y {
            return UpAxis::Z;
        }
        // Head and feet side by side along X: a figure lying down in its own file. Its
        // extent says more than its body chain here.
    }
    guess_up_axis_from_size(typical_pose_size(rig, motion, mode))
}

/// Y-up unless the figure is clearly taller along Z than along Y and at least as long along Z
/// as along X (so a flat, wide creature stays Y-up).
pub fn guess_up_axis_from_size(typical_size: Vec3) -> UpAxis {
    if typical_size.z > 1.2 * typical_size.y && typical_size.z >= typical_size.x {
        UpAxis::Z
    } else {
        UpAxis::Y
    }
}

/// The sum over sampled frames of the unit vector from the mean of the feet to the head, or
/// `None` when the skeleton names no head or no foot.
fn body_up_direction(rig: &Rig, motion: &Motion, mode: TranslationMode) -> Option<Vec3> {
    let (head, feet) = head_and_feet(rig)?;
    let mut sum = Vec3::ZERO;
    for_sampled_poses(rig, motion, mode, |pose| {
        let feet_center =
            feet.iter().map(|&foot| pose.position(foot)).sum::<Vec3>() / feet.len() as f32;
        sum += (pose.position(head) - feet_center).normalize_or_zero();
    });
    (sum != Vec3::ZERO).then_some(sum)
}

/// The shallowest joint named like a head, and every joint named like a foot, ankle or toe.
pub(crate) fn head_and_feet(rig: &Rig) -> Option<(usize, Vec<usize>)> {
    let names = &rig.point_names()[..rig.joint_count()];
    let mut depth = vec![0usize; names.len()];
    for joint in 0..names.len() {
        depth[joint] = rig.parent(joint).map_or(0, |parent| depth[parent] + 1);
    }
    let lower: Vec<String> = names.iter().map(|name| name.to_lowercase()).collect();
    let head = (0..names.len())
        .filter(|&joint| lower[joint].contains("head"))
        .min_by_key(|&joint| depth[joint])?;
    let feet: Vec<usize> = (0..names.len())
        .filter(|&joint| {
            let name = &lower[joint];
            name.contains("foot") || name.contains("ankle") || name.contains("toe")
        })
        .collect();
    (!feet.is_empty()).then_some((head, feet))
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

    #[test]
    fn head_above_feet_decides_even_with_a_far_prop() {
        // Extent alone would call both of these X-long figures Y-up.
        let (rig, motion) = rig_and_motion(&figure("0 0 80", "0 0 -90", "400 0 0"));
        assert_eq!(
            guess_up_axis(&rig, &motion, TranslationMode::Auto),
            UpAxis::Z
        );
        let (rig, motion) = rig_and_motion(&figure("0 80 0", "0 -90 0", "0 0 400"));
        assert_eq!(
            guess_up_axis(&rig, &motion, TranslationMode::Auto),
            UpAxis::Y
        );
    }

    #[test]
    fn without_body_names_the_extent_decides() {
        let text = "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n End Site\n {\n  OFFSET 1 2 30\n }\n}\n\
                    MOTION\nFrames: 0\nFrame Time: 0.1\n";
        let (rig, motion) = rig_and_motion(text);
        assert_eq!(
            guess_up_axis(&rig, &motion, TranslationMode::Auto),
            UpAxis::Z
        );
    }
}
