//! How a joint's position channels combine with its OFFSET, decided per joint from the data.
//!
//! BVH never said. Most exporters (Bandai-Namco, Mixamo conversions, Truebones, every root
//! with a non-zero OFFSET in our corpus) write the whole local translation, repeating OFFSET
//! in the channels: they mean **replace**. MakeHuman writes small deltas to be **added**. One
//! global rule is wrong for one of them, so `Auto` looks at each joint's values over the clip:
//! nearer OFFSET than zero → replace, nearer zero → add, and replace whenever the data cannot
//! tell (OFFSET ≈ 0, or the two distances are close). See docs/fk.md.

use glam::Vec3;
use kinema_bvh::Motion;

/// What the user asks for: decide per joint (`Auto`), or force one rule on every joint.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TranslationMode {
    /// Per joint, the rule its data shows ([`TranslationRule`]).
    #[default]
    Auto,
    /// Position channels are the whole local translation; missing axes come from OFFSET.
    Replace,
    /// The textbook sum `OFFSET + channels`.
    Add,
}

impl TranslationMode {
    pub const ALL: [TranslationMode; 3] = [
        TranslationMode::Auto,
        TranslationMode::Replace,
        TranslationMode::Add,
    ];

    pub fn name(self) -> &'static str {
        match self {
            TranslationMode::Auto => "auto",
            TranslationMode::Replace => "replace",
            TranslationMode::Add => "add",
        }
    }
}

/// The rule one joint's position channels follow.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TranslationRule {
    #[default]
    Replace,
    Add,
}

impl TranslationRule {
    pub fn name(self) -> &'static str {
        match self {
            TranslationRule::Replace => "replace",
            TranslationRule::Add => "add",
        }
    }

    /// The rule `mode` gives a joint whose data alone would pick `auto`.
    pub fn under(mode: TranslationMode, auto: TranslationRule) -> TranslationRule {
        match mode {
            TranslationMode::Auto => auto,
            TranslationMode::Replace => TranslationRule::Replace,
            TranslationMode::Add => TranslationRule::Add,
        }
    }
}

/// Frames looked at per joint: enough to see a clip's character, bounded so that deciding
/// costs microseconds even on a million-frame file.
const SAMPLED_FRAMES: usize = 512;

/// Below this fraction of the largest OFFSET in the skeleton, an OFFSET counts as zero and
/// the two rules give the same pose.
const ZERO_OFFSET_FRACTION: f32 = 1e-3;

/// An axis votes for add only when its values are clearly nearer zero than its OFFSET: their
/// mean distance to zero is below this fraction of their mean distance to OFFSET.
const ADD_MARGIN: f32 = 0.5;

/// Mean distances of one joint's position values (on the axes it has channels for) to its
/// OFFSET and to zero.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct PositionSpread {
    pub to_offset: f32,
    pub to_zero: f32,
}

/// Columns of a joint's X, Y and Z position channels, where present.
pub(crate) type PositionColumns = [Option<u32>; 3];

/// The evenly spaced frames the decision samples.
pub(crate) fn sampled_frames(motion: &Motion) -> impl Iterator<Item = &[f32]> {
    let frame_count = motion.frame_count();
    let step = frame_count.div_ceil(SAMPLED_FRAMES).max(1);
    // Every index is below frame_count: `frame` gives each.
    (0..frame_count)
        .step_by(step)
        .filter_map(|frame| motion.frame(frame))
}

pub(crate) fn position_spread(
    offset: Vec3,
    columns: &PositionColumns,
    motion: &Motion,
) -> PositionSpread {
    let mut spread = PositionSpread::default();
    let mut samples = 0usize;
    for values in sampled_frames(motion) {
        let (mut to_offset, mut to_zero) = (0.0f32, 0.0f32);
        for (axis, column) in columns.iter().enumerate() {
            if let Some(column) = column {
                let value = values[*column as usize];
                to_offset += (value - offset[axis]).powi(2);
                to_zero += value * value;
            }
        }
        spread.to_offset += to_offset.sqrt();
        spread.to_zero += to_zero.sqrt();
        samples += 1;
    }
    if samples > 0 {
        spread.to_offset /= samples as f32;
        spread.to_zero /= samples as f32;
    }
    spread
}

/// Mean distance between two joints' position values on the axes both have channels for.
pub(crate) fn distance_between_columns(
    a: &PositionColumns,
    b: &PositionColumns,
    motion: &Motion,
) -> f32 {
    let mut total = 0.0f32;
    let mut samples = 0usize;
    for values in sampled_frames(motion) {
        let squared: f32 = a
            .iter()
            .zip(b)
            .filter_map(|(a, b)| Some(values[(*a)? as usize] - values[(*b)? as usize]))
            .map(|difference| difference * difference)
            .sum();
        total += squared.sqrt();
        samples += 1;
    }
    if samples == 0 {
        0.0
    } else {
        total / samples as f32
    }
}

/// The rule a joint's data shows. `largest_offset` is the longest OFFSET in the skeleton, the
/// scale below which an OFFSET component is zero.
///
/// Add only when every animated axis that has a real OFFSET component holds values clearly
/// nearer zero than that component. One axis that repeats its OFFSET settles it as replace:
/// Bandai-Namco's `Hips` has OFFSET `4.6 91.5 -427` and channels near `1 90 0`: its height
/// repeats OFFSET (adding would put the hips at twice their height), while its Z only looks
/// like a delta because the OFFSET holds a starting position.
pub(crate) fn decide(
    offset: Vec3,
    columns: &PositionColumns,
    motion: &Motion,
    largest_offset: f32,
) -> TranslationRule {
    if motion.frame_count() == 0 {
        return TranslationRule::Replace;
    }
    let mut voting_axes = 0;
    for (axis, column) in columns.iter().enumerate() {
        let Some(column) = column else { continue };
        if offset[axis].abs() <= ZERO_OFFSET_FRACTION * largest_offset {
            continue;
        }
        voting_axes += 1;
        let single = {
            let mut single: PositionColumns = [None; 3];
            single[axis] = Some(*column);
            single
        };
        let spread = position_spread(offset, &single, motion);
        if spread.to_zero >= ADD_MARGIN * spread.to_offset {
            return TranslationRule::Replace;
        }
    }
    if voting_axes == 0 {
        // OFFSET is zero where the channels are: both rules give the same pose.
        TranslationRule::Replace
    } else {
        TranslationRule::Add
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motion(rows: &[[f32; 3]]) -> Motion {
        Motion::new(
            1.0 / 30.0,
            rows.len(),
            3,
            rows.iter().flatten().copied().collect(),
        )
        .expect("whole rows of three")
    }

    const XYZ: PositionColumns = [Some(0), Some(1), Some(2)];

    #[test]
    fn values_that_repeat_offset_replace_it() {
        let offset = Vec3::new(0.0, 10.0, 2.0);
        let clip = motion(&[[0.1, 10.0, 2.0], [0.2, 9.9, 2.1]]);
        assert_eq!(decide(offset, &XYZ, &clip, 10.0), TranslationRule::Replace);
    }

    #[test]
    fn values_near_zero_are_added() {
        let offset = Vec3::new(0.0, 10.0, 2.0);
        let clip = motion(&[[0.0, 0.01, 0.0], [0.0, -0.02, 0.01]]);
        assert_eq!(decide(offset, &XYZ, &clip, 10.0), TranslationRule::Add);
    }

    #[test]
    fn a_zero_offset_or_no_frames_replaces() {
        let clip = motion(&[[0.0, 0.0, 0.0]]);
        assert_eq!(
            decide(Vec3::ZERO, &XYZ, &clip, 10.0),
            TranslationRule::Replace
        );
        let empty = motion(&[]);
        let offset = Vec3::new(0.0, 10.0, 0.0);
        assert_eq!(decide(offset, &XYZ, &empty, 10.0), TranslationRule::Replace);
    }

    #[test]
    fn one_axis_that_repeats_offset_makes_it_replace() {
        // Bandai-Namco's Hips: Y repeats OFFSET, Z looks like a delta from a start position.
        let offset = Vec3::new(4.6, 91.5, -427.2);
        let clip = motion(&[[-0.4, 82.3, -0.2], [1.9, 86.5, 0.6], [2.4, 90.8, -0.5]]);
        assert_eq!(decide(offset, &XYZ, &clip, 427.0), TranslationRule::Replace);
    }

    #[test]
    fn a_travelling_root_replaces() {
        // Far along X and Z (no OFFSET there, so they do not vote); its height repeats OFFSET.
        let offset = Vec3::new(0.0, 90.0, 0.0);
        let rows: Vec<[f32; 3]> = (0..100).map(|i| [i as f32 * 10.0, 88.0, 300.0]).collect();
        assert_eq!(
            decide(offset, &XYZ, &motion(&rows), 90.0),
            TranslationRule::Replace
        );
    }

    #[test]
    fn only_the_animated_axes_count() {
        // OFFSET is large on X, which has no channel; the Y channel holds Y's OFFSET.
        let offset = Vec3::new(50.0, 3.0, 0.0);
        let clip = Motion::new(1.0, 2, 1, vec![3.0, 3.1]).unwrap();
        let columns = [None, Some(0), None];
        assert_eq!(
            decide(offset, &columns, &clip, 50.0),
            TranslationRule::Replace
        );
    }
}
