//! Motion B against a reference A: joints matched by name, both evaluated on A's time base,
//! and the per-frame MPJPE (mean per-joint position error) with per-joint means.
//!
//! How it works: names are compared without namespace prefixes (`mixamorig:`, `Model_`,
//! anything up to a `:` or `|`) and case, End Sites by their reported name. For each frame of
//! A inside the overlap (B shifted by `offset` seconds), both poses are evaluated at their own
//! time (B slerped between its frames, so frame rates may differ), B is optionally aligned to
//! A (root position; root position and facing about the up axis), and the distances of the
//! matched points averaged. `best_offset` searches the offset that minimises the mean.

use glam::{Quat, Vec3};

use crate::pose::{Pose, PoseEvaluator, Sampling, Wrap};

use super::UpAxis;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Align {
    /// Positions as they are.
    #[default]
    None,
    /// B's root moved onto A's, per frame.
    Root,
    /// And turned about the up axis to face where A's root faces.
    Yaw,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Matched points: (index in A, index in B, A's name).
    pub matched: Vec<(usize, usize, String)>,
    /// A's points with no match in B, and B's with none in A.
    pub unmatched_a: Vec<String>,
    pub unmatched_b: Vec<String>,
    /// (time in A's clip, MPJPE) per compared frame of A.
    pub per_frame: Vec<(usize, f64, f32)>,
    /// Mean error per matched point, in `matched` order.
    pub per_joint: Vec<f32>,
    pub mean: f32,
    pub max: f32,
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CompareError {
    #[error("the two skeletons share no joint names (A has {a}, B has {b}); nothing to compare")]
    NoCommonJoints { a: String, b: String },
    #[error("with an offset of {offset} s the clips do not overlap")]
    NoOverlap { offset: f64 },
}

/// A name as compared: without a namespace prefix, lowercase.
pub fn normalized(name: &str) -> String {
    let after_namespace = name.rsplit([':', '|']).next().unwrap_or(name);
    let lower = after_namespace.to_lowercase();
    for prefix in ["mixamorig", "model_", "bip01_", "bip01 "] {
        if let Some(rest) = lower.strip_prefix(prefix)
            && !rest.is_empty()
        {
            return rest.trim_start_matches(['_', ' ']).to_owned();
        }
    }
    lower
}

/// Points of A and B paired by name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Matching {
    /// (index in A, index in B, A's name).
    pub matched: Vec<(usize, usize, String)>,
    pub unmatched_a: Vec<String>,
    pub unmatched_b: Vec<String>,
}

/// Pairs of points with the same normalised name (the first of each name in B).
pub fn match_points(a: &[String], b: &[String]) -> Matching {
    let b_names: Vec<String> = b.iter().map(|n| normalized(n)).collect();
    let mut used = vec![false; b.len()];
    let mut matched = Vec::new();
    let mut unmatched_a = Vec::new();
    for (i, name) in a.iter().enumerate() {
        let key = normalized(name);
        match (0..b.len()).find(|&j| !used[j] && b_names[j] == key) {
            Some(j) => {
                used[j] = true;
                matched.push((i, j, name.clone()));
            }
            None => unmatched_a.push(name.clone()),
        }
    }
    let unmatched_b = b
        .iter()
        .zip(&used)
        .filter(|(_, used)| !**used)
        .map(|(name, _)| name.clone())
        .collect();
    Matching {
        matched,
        unmatched_a,
        unmatched_b,
    }
}

/// The comparison of `b` (shifted by `offset` seconds: B's time = A's time − offset) with `a`.
pub fn compare(
    a: &PoseEvaluator,
    b: &PoseEvaluator,
    up: UpAxis,
    align: Align,
    offset: f64,
) -> Result<Comparison, CompareError> {
    compare_every(a, b, up, align, offset, 1)
}

/// `compare` over every `stride`-th frame of A only.
fn compare_every(
    a: &PoseEvaluator,
    b: &PoseEvaluator,
    up: UpAxis,
    align: Align,
    offset: f64,
    stride: usize,
) -> Result<Comparison, CompareError> {
    let Matching {
        matched,
        unmatched_a,
        unmatched_b,
    } = match_points(a.rig().point_names(), b.rig().point_names());
    if matched.is_empty() {
        let list = |names: &[String]| names.iter().take(4).cloned().collect::<Vec<_>>().join(", ");
        return Err(CompareError::NoCommonJoints {
            a: list(a.rig().point_names()),
            b: list(b.rig().point_names()),
        });
    }
    let (mut pose_a, mut pose_b) = (a.new_pose(), b.new_pose());
    let mut per_frame = Vec::new();
    let mut sums = vec![0.0f64; matched.len()];
    for frame in (0..a.frame_count().max(1)).step_by(stride.max(1)) {
        let time = frame as f64 * a.frame_time();
        let time_b = time - offset;
        if time_b < -1e-9 || time_b > b.duration() + 1e-9 {
            continue;
        }
        a.evaluate_time(time, Wrap::Clamp, Sampling::Interpolate, &mut pose_a);
        b.evaluate_time(time_b, Wrap::Clamp, Sampling::Interpolate, &mut pose_b);
        let place = aligner(&pose_a, &pose_b, up, align);
        let mut total = 0.0f64;
        for (slot, (i, j, _)) in matched.iter().enumerate() {
            let error = pose_a.position(*i).distance(place(pose_b.position(*j)));
            sums[slot] += f64::from(error);
            total += f64::from(error);
        }
        per_frame.push((frame, time, (total / matched.len() as f64) as f32));
    }
    if per_frame.is_empty() {
        return Err(CompareError::NoOverlap { offset });
    }
    let count = per_frame.len() as f64;
    let per_joint = sums.iter().map(|sum| (sum / count) as f32).collect();
    let mean = (per_frame.iter().map(|(_, _, e)| f64::from(*e)).sum::<f64>() / count) as f32;
    let max = per_frame.iter().map(|(_, _, e)| *e).fold(0.0, f32::max);
    Ok(Comparison {
        matched,
        unmatched_a,
        unmatched_b,
        per_frame,
        per_joint,
        mean,
        max,
    })
}

/// Where a point of B goes to be compared with A at this frame.
fn aligner(a: &Pose, b: &Pose, up: UpAxis, align: Align) -> impl Fn(Vec3) -> Vec3 {
    let (root_a, root_b) = (a.position(0), b.position(0));
    let turn = match align {
        Align::Yaw => {
            let axis = up.vector();
            let facing = |pose: &Pose| {
                let forward = Vec3::from(pose.world_from_point[0].matrix3.z_axis);
                (forward - axis * forward.dot(axis)).normalize_or_zero()
            };
            let (fa, fb) = (facing(a), facing(b));
            if fa == Vec3::ZERO || fb == Vec3::ZERO {
                Quat::IDENTITY
            } else {
                let angle = fb.cross(fa).dot(axis).atan2(fb.dot(fa));
                Quat::from_axis_angle(axis, angle)
            }
        }
        _ => Quat::IDENTITY,
    };
    move |point| match align {
        Align::None => point,
        Align::Root | Align::Yaw => root_a + turn * (point - root_b),
    }
}

/// The offset (seconds, a whole number of A's frames within ±`range`) at which B matches A
/// best: the smallest mean MPJPE, over frames sampled for speed.
pub fn best_offset(
    a: &PoseEvaluator,
    b: &PoseEvaluator,
    up: UpAxis,
    align: Align,
    range: f64,
) -> f64 {
    let steps = (range / a.frame_time()).round() as i64;
    let mut best = (f32::MAX, 0.0);
    for step in -steps..=steps {
        let offset = step as f64 * a.frame_time();
        // About 240 frames of A per offset tried: the best offset of a long capture is
        // found in a fraction of a second, not one full comparison per step.
        let stride = (a.frame_count() / 240).max(1);
        if let Ok(result) = compare_every(a, b, up, align, offset, stride) {
            // Prefer overlaps that cover at least half of the shorter clip.
            let shorter = a.frame_count().min(b.frame_count()).max(1);
            if result.per_frame.len() * stride * 2 >= shorter && result.mean < best.0 {
                best = (result.mean, offset);
            }
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_match_across_prefixes_and_case() {
        assert_eq!(normalized("mixamorig:LeftArm"), "leftarm");
        assert_eq!(normalized("Model_LeftArm"), "leftarm");
        assert_eq!(normalized("LEFTARM"), "leftarm");
        let a = ["Hips".to_owned(), "LeftArm".to_owned(), "Tail".to_owned()];
        let b = ["mixamorig:hips".to_owned(), "mixamorig:LeftArm".to_owned()];
        let matching = match_points(&a, &b);
        assert_eq!(matching.matched.len(), 2);
        assert_eq!(matching.unmatched_a, ["Tail"]);
        assert!(matching.unmatched_b.is_empty());
    }
}
