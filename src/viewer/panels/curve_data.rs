//! The series the curves panel plots for one joint — its channels over the whole clip, its
//! world position and speed — and their reduction to what a plot's pixels can show: at most
//! one (min, max) pair per pixel column, so a 100,000-frame motion costs what a short one does.

use crate::pose::PoseEvaluator;

/// Frames per precomputed (min, max) block: a column spanning many frames reads whole
/// blocks and scans only the frames at its two ends.
const BLOCK: usize = 32;

/// Values beyond this are drawn as gaps: a plot of 1e30 next to degrees shows nothing useful,
/// and screen coordinates of such values overflow f32.
const ABSURD: f32 = 1e9;

/// Which plot a series goes in: values of one kind share an axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CurveGroup {
    Rotation,
    Position,
    World,
    Speed,
}

impl CurveGroup {
    pub const ALL: [CurveGroup; 4] = [
        CurveGroup::Rotation,
        CurveGroup::Position,
        CurveGroup::World,
        CurveGroup::Speed,
    ];
}

/// One value per frame.
#[derive(Clone, Debug)]
pub struct Curve {
    pub name: String,
    pub group: CurveGroup,
    /// The axis (0, 1, 2) for colouring; 3 for a curve of no axis (speed).
    pub axis: usize,
    values: Vec<f32>,
    /// Per `BLOCK` frames: the smallest and largest drawable value (`None`: none drawable).
    blocks: Vec<Option<(f32, f32)>>,
}

fn drawable(value: f32) -> bool {
    value.is_finite() && value.abs() <= ABSURD
}

fn widen(range: Option<(f32, f32)>, value: f32) -> Option<(f32, f32)> {
    if !drawable(value) {
        return range;
    }
    Some(range.map_or((value, value), |(lo, hi)| (lo.min(value), hi.max(value))))
}

fn join(a: Option<(f32, f32)>, b: Option<(f32, f32)>) -> Option<(f32, f32)> {
    match (a, b) {
        (Some((a0, a1)), Some((b0, b1))) => Some((a0.min(b0), a1.max(b1))),
        (a, None) => a,
        (None, b) => b,
    }
}

impl Curve {
    pub fn new(name: String, group: CurveGroup, axis: usize, values: Vec<f32>) -> Curve {
        let blocks = values
            .chunks(BLOCK)
            .map(|chunk| chunk.iter().fold(None, |range, &v| widen(range, v)))
            .collect();
        Curve {
            name,
            group,
            axis,
            values,
            blocks,
        }
    }

    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    pub fn value(&self, frame: usize) -> Option<f32> {
        self.values.get(frame).copied().filter(|&v| drawable(v))
    }

    /// Smallest and largest drawable value of frames `start..end`.
    pub fn range_of(&self, start: usize, end: usize) -> Option<(f32, f32)> {
        let end = end.min(self.values.len());
        if start >= end {
            return None;
        }
        let first_block = start.div_ceil(BLOCK);
        let last_block = end / BLOCK;
        if first_block >= last_block {
            return self.values[start..end]
                .iter()
                .fold(None, |range, &v| widen(range, v));
        }
        let head = self.values[start..first_block * BLOCK]
            .iter()
            .fold(None, |range, &v| widen(range, v));
        let middle = self.blocks[first_block..last_block]
            .iter()
            .fold(None, |range, &block| join(range, block));
        let tail = self.values[last_block * BLOCK..end]
            .iter()
            .fold(None, |range, &v| widen(range, v));
        join(join(head, middle), tail)
    }

    /// The value at `seconds`, linear between frames `frame_time` apart from t = 0; `None`
    /// outside the clip or next to a value that cannot be drawn.
    pub fn value_at(&self, frame_time: f64, seconds: f64) -> Option<f32> {
        let position = seconds / frame_time;
        // NaN compares false: it falls out here too.
        if position.is_nan() || position < 0.0 || self.values.is_empty() {
            return None;
        }
        let last = self.values.len() - 1;
        let frame = position.floor() as usize;
        if frame >= last {
            return (position <= last as f64 + 1e-9).then(|| self.value(last))?;
        }
        let t = (position - frame as f64) as f32;
        Some(self.value(frame)? * (1.0 - t) + self.value(frame + 1)? * t)
    }

    /// What a line through every frame covers in each of `columns` equal slices of the time
    /// span `start..=end` (seconds; frames `frame_time` apart from t = 0), into `out`: the
    /// smallest and largest value of the frames inside the slice and of the line where it
    /// crosses the slice's edges — exactly the pixels a line would light in that column,
    /// however many frames it holds. `None` where nothing can be drawn (outside the clip,
    /// NaN, absurd values). Returns the y range over all columns.
    pub fn columns(
        &self,
        frame_time: f64,
        start: f64,
        end: f64,
        columns: usize,
        out: &mut Vec<Option<(f32, f32)>>,
    ) -> Option<(f32, f32)> {
        out.clear();
        let valid = frame_time > 0.0 && end > start;
        if self.values.is_empty() || !valid {
            return None;
        }
        let columns = columns.max(1);
        let step = (end - start) / columns as f64;
        let mut all = None;
        let mut left_edge = self.value_at(frame_time, start);
        for column in 0..columns {
            let t0 = start + step * column as f64;
            let t1 = t0 + step;
            let right_edge = self.value_at(frame_time, t1);
            let inside_from = (t0 / frame_time).ceil().max(0.0) as usize;
            let inside_to = ((t1 / frame_time).floor().max(-1.0) + 1.0) as usize;
            let mut range = self.range_of(inside_from, inside_to);
            for edge in [left_edge, right_edge].into_iter().flatten() {
                range = widen(range, edge);
            }
            all = join(all, range);
            out.push(range);
            left_edge = right_edge;
        }
        all
    }
}

/// Which joint's curves, under which position-channel rule: when this changes, the curves
/// are computed again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveKey {
    pub character: usize,
    pub joint: usize,
    pub translation: crate::pose::TranslationMode,
}

/// Every curve of one joint.
#[derive(Clone, Debug)]
pub struct CurveSet {
    pub key: CurveKey,
    pub joint_name: String,
    pub frame_time: f64,
    pub curves: Vec<Curve>,
}

impl CurveSet {
    /// The joint's channels as the file holds them, its world position (file axes and units,
    /// as `kinema positions` writes them) and its speed, over every frame.
    pub fn new(key: CurveKey, bvh: &kinema_bvh::Bvh, evaluator: &PoseEvaluator) -> CurveSet {
        let motion = bvh.motion();
        let frames = motion.frame_count();
        let joint = &bvh.skeleton().joints()[key.joint];
        let mut curves = Vec::new();
        for channel in joint.channels() {
            let kind = channel.kind();
            let values = (0..frames)
                .map(|f| {
                    motion
                        .frame(f)
                        .map_or(f32::NAN, |row| row[channel.motion_index()])
                })
                .collect();
            let group = if kind.is_rotation() {
                CurveGroup::Rotation
            } else {
                CurveGroup::Position
            };
            curves.push(Curve::new(
                kind.name().to_owned(),
                group,
                kind.axis() as usize,
                values,
            ));
        }
        let mut pose = evaluator.new_pose();
        let mut world = [
            Vec::with_capacity(frames),
            Vec::with_capacity(frames),
            Vec::with_capacity(frames),
        ];
        for frame in 0..frames {
            evaluator.evaluate_frame(frame, &mut pose);
            let p = pose.position(key.joint);
            for (axis, series) in world.iter_mut().enumerate() {
                series.push(p[axis]);
            }
        }
        let frame_time = evaluator.frame_time();
        let speed = (0..frames)
            .map(|f| {
                let (a, b) = if f == 0 {
                    (0, 1.min(frames - 1))
                } else {
                    (f - 1, f)
                };
                let step = glam::Vec3::from_array([0, 1, 2].map(|axis| world[axis][b]))
                    - glam::Vec3::from_array([0, 1, 2].map(|axis| world[axis][a]));
                step.length() / frame_time as f32
            })
            .collect();
        for (axis, values) in world.into_iter().enumerate() {
            let name = format!("world {}", ["x", "y", "z"][axis]);
            curves.push(Curve::new(name, CurveGroup::World, axis, values));
        }
        curves.push(Curve::new("speed".into(), CurveGroup::Speed, 3, speed));
        CurveSet {
            key,
            joint_name: joint.name().to_owned(),
            frame_time,
            curves,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(frames: usize) -> Curve {
        Curve::new(
            "ramp".into(),
            CurveGroup::Rotation,
            0,
            (0..frames).map(|f| f as f32).collect(),
        )
    }

    #[test]
    fn ranges_read_blocks_and_ends_alike() {
        let values: Vec<f32> = (0..1000).map(|f| ((f * 7919) % 1013) as f32).collect();
        let curve = Curve::new("x".into(), CurveGroup::Position, 1, values.clone());
        for (start, end) in [(0, 1000), (3, 997), (31, 33), (32, 64), (100, 101), (5, 5)] {
            let expected = values[start..end].iter().fold(None, |r, &v| widen(r, v));
            assert_eq!(curve.range_of(start, end), expected, "{start}..{end}");
        }
    }

    #[test]
    fn columns_cover_what_a_line_through_the_frames_covers() {
        // Sparse: 10 frames over 100 columns, a ramp 0..9: each column spans a tenth of a
        // frame step, from the line's value at its left edge to its right edge.
        let curve = ramp(10);
        let mut out = Vec::new();
        let range = curve.columns(0.1, 0.0, 0.9, 90, &mut out);
        assert_eq!(range, Some((0.0, 9.0)));
        assert_eq!(out.len(), 90);
        for (column, range) in out.iter().enumerate() {
            let (lo, hi) = range.unwrap();
            let (a, b) = (column as f32 * 0.1, (column + 1) as f32 * 0.1);
            assert!(
                (lo - a).abs() < 1e-4 && (hi - b).abs() < 1e-4,
                "{column}: {lo} {hi}"
            );
        }
        // Dense: 100,000 frames over 500 columns; every column holds its frames' extremes.
        let long = ramp(100_000);
        let range = long.columns(0.01, 0.0, 999.99, 500, &mut out);
        assert_eq!(range, Some((0.0, 99_999.0)), "no extreme is lost");
        assert_eq!(out.len(), 500);
        assert!(
            out.windows(2)
                .all(|w| w[0].unwrap().1 <= w[1].unwrap().1 + 1e-3)
        );
        // Outside the clip: nothing.
        let range = ramp(10).columns(0.1, 2.0, 3.0, 10, &mut out);
        assert_eq!(range, None);
        assert!(out.iter().all(Option::is_none));
    }

    #[test]
    fn a_one_frame_spike_survives_decimation() {
        let mut values = vec![0.0; 50_000];
        values[31_234] = 180.0;
        values[7] = -90.0;
        let curve = Curve::new("flip".into(), CurveGroup::Rotation, 0, values);
        let mut out = Vec::new();
        let range = curve.columns(1.0 / 30.0, 0.0, 49_999.0 / 30.0, 300, &mut out);
        assert_eq!(range, Some((-90.0, 180.0)));
        assert!(out.iter().flatten().any(|r| r.1 == 180.0));
        assert!(out.iter().flatten().any(|r| r.0 == -90.0));
    }

    #[test]
    fn nan_and_absurd_values_leave_gaps_not_crashes() {
        let curve = Curve::new(
            "bad".into(),
            CurveGroup::Rotation,
            0,
            vec![1.0, f32::NAN, f32::INFINITY, 3e30, -2.0, f32::NAN],
        );
        let mut out = Vec::new();
        assert_eq!(curve.columns(0.1, 0.0, 0.5, 5, &mut out), Some((-2.0, 1.0)));
        assert_eq!(out[0], Some((1.0, 1.0)), "the column before the gap");
        assert_eq!(out[1..3], [None, None], "the gap: {out:?}");
        assert_eq!(out[3], Some((-2.0, -2.0)), "3e30 is left out, -2 drawn");
        let nothing = Curve::new("nan".into(), CurveGroup::Speed, 3, vec![f32::NAN; 1000]);
        assert_eq!(nothing.columns(0.1, 0.0, 100.0, 10, &mut out), None);
        assert_eq!(ramp(10).columns(0.0, 0.0, 1.0, 10, &mut out), None);
        assert_eq!(ramp(10).columns(0.1, 1.0, f64::NAN, 10, &mut out), None);
    }
}
