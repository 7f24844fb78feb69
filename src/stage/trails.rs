//! Trails: the display-space path of chosen joints (or of every end effector) over a window of
//! seconds around the current time, as line segments for the renderer's line pass. The past
//! is drawn in the onion skin's cool tint, the future in its warm one, both fading towards
//! the window's edges, so arcs and spacing read at a glance.
//!
//! How it works: samples sit on a fixed grid of the character's own frames (every `stride`-th
//! frame, the stride chosen so that a window holds at most `MAX_SAMPLES`), so consecutive
//! frames of playback share almost all of them: each character keeps its samples (file-space
//! positions) in a queue and evaluates only the frames the window gained, and nothing at all
//! while paused. Between the two samples around the current time the trail goes through the
//! point exactly where the stage drew it (`Stage::shown_positions`), so the trail and the
//! figure always meet. With `Wrap::Clamp` the trail stops at the clip's ends; with
//! `Wrap::Loop` it wraps, broken where the clip starts again (no line across the jump), and
//! reaches at most half a clip each way.

use std::collections::VecDeque;

use glam::{Affine3A, Mat4, Vec3};

use super::onion::Side;
use super::{Stage, StageOptions};
use crate::pose::{Pose, PoseEvaluator, Rig, TranslationMode, Wrap};
use crate::render::LineVertex;

/// The most samples of one point's trail over the whole window.
pub const MAX_SAMPLES: usize = 2000;
/// Opacity of the trail at the current time; it falls to 0 at the window's edges.
const NEAREST_ALPHA: f32 = 0.95;

/// Which paths to draw and over how long.
#[derive(Clone, Debug, PartialEq)]
pub struct Trails {
    /// Seconds shown on each side of the current time.
    pub seconds: f64,
    /// (character, point) whose paths are drawn (points as `Rig` numbers them: joints, then
    /// End Sites).
    pub points: Vec<(usize, usize)>,
    /// Also the path of every end effector (End Sites, and joints without children) of
    /// every character.
    pub end_effectors: bool,
}

impl Trails {
    /// The points of character `character` whose paths are drawn, ascending.
    pub fn points_of(&self, character: usize, rig: &Rig) -> Vec<usize> {
        let mut points: Vec<usize> = self
            .points
            .iter()
            .filter(|(c, point)| *c == character && *point < rig.point_count())
            .map(|&(_, point)| point)
            .collect();
        if self.end_effectors {
            points.extend(end_effectors(rig));
        }
        points.sort_unstable();
        points.dedup();
        points
    }
}

/// The points no other point hangs from: End Sites, and joints without children.
pub fn end_effectors(rig: &Rig) -> Vec<usize> {
    let mut has_child = vec![false; rig.point_count()];
    for point in 0..rig.point_count() {
        if let Some(parent) = rig.parent(point) {
            has_child[parent] = true;
        }
    }
    (0..rig.point_count()).filter(|&p| !has_child[p]).collect()
}

/// The samples a window holds: sample `k` shows frame `k * stride` of the unwrapped timeline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleWindow {
    pub first: i64,
    /// Included; below `first` when the window holds no sample.
    pub last: i64,
    pub stride: i64,
    /// The current time in frames on the same unwrapped timeline.
    pub now_frames: f64,
}

impl SampleWindow {
    /// The window of `seconds` each side of `now` in a motion of `frame_count` frames.
    /// `None` when there is no path to draw (one frame, no window).
    pub fn new(
        now: f64,
        seconds: f64,
        frame_time: f64,
        frame_count: usize,
        wrap: Wrap,
    ) -> Option<SampleWindow> {
        let valid = now.is_finite() && seconds.is_finite() && seconds > 0.0 && frame_time > 0.0;
        if frame_count < 2 || !valid {
            return None;
        }
        let last = (frame_count - 1) as f64;
        let reach = seconds / frame_time;
        let (now_frames, reach) = match wrap {
            Wrap::Clamp => ((now / frame_time).clamp(0.0, last), reach),
            Wrap::Loop => (now / frame_time, reach.min(last * 0.5)),
        };
        // At most MAX_SAMPLES samples in 2 * reach frames, ends included.
        let stride = (2.0 * reach / (MAX_SAMPLES - 1) as f64).ceil().max(1.0);
        let (mut low, mut high) = (now_frames - reach, now_frames + reach);
        if wrap == Wrap::Clamp {
            (low, high) = (low.max(0.0), high.min(last));
        }
        Some(SampleWindow {
            first: (low / stride).ceil() as i64,
            last: (high / stride).floor() as i64,
            stride: stride as i64,
            now_frames,
        })
    }

    pub fn len(&self) -> usize {
        usize::try_from(self.last - self.first + 1).unwrap_or(0)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The frame sample `k` shows and which repeat of the clip it is in (0 unless looping).
    pub fn frame(&self, k: i64, frame_count: usize, wrap: Wrap) -> (usize, i64) {
        let last = frame_count.saturating_sub(1).max(1) as i64;
        let unwrapped = k.saturating_mul(self.stride);
        match wrap {
            Wrap::Clamp => (unwrapped.clamp(0, last) as usize, 0),
            Wrap::Loop => (
                unwrapped.rem_euclid(last) as usize,
                unwrapped.div_euclid(last),
            ),
        }
    }
}

/// What a character's cached samples were made for.
#[derive(Clone, Debug, PartialEq)]
struct CacheKey {
    points: Vec<usize>,
    mode: TranslationMode,
    wrap: Wrap,
    stride: i64,
}

/// One character's samples, kept between frames.
#[derive(Default)]
struct CharacterSamples {
    key: Option<CacheKey>,
    /// The sample number of the first run in `positions`.
    first: i64,
    /// File-space positions, `points.len()` per sample, from sample `first` on.
    positions: VecDeque<Vec3>,
    pose: Pose,
}

impl CharacterSamples {
    fn count(&self, points: usize) -> i64 {
        (self.positions.len() / points.max(1)) as i64
    }

    /// Makes the samples those of `window` for `key`, evaluating only frames not already
    /// held. Returns how many it evaluated.
    fn update(
        &mut self,
        evaluator: &PoseEvaluator,
        key: CacheKey,
        window: &SampleWindow,
        wrap: Wrap,
    ) -> usize {
        let n = key.points.len();
        let held_end = self.first + self.count(n);
        let reusable = self.key.as_ref() == Some(&key)
            && !self.positions.is_empty()
            && window.first < held_end
            && window.last >= self.first;
        if !reusable {
            self.positions.clear();
            self.key = Some(key);
        }
        if self.pose.world_from_point.len() != evaluator.rig().point_count() {
            self.pose = evaluator.new_pose();
        }
        // Drop what left the window.
        while self.first < window.first && !self.positions.is_empty() {
            self.positions.drain(..n);
            self.first += 1;
        }
        while !self.positions.is_empty() && self.first + self.count(n) - 1 > window.last {
            self.positions.truncate(self.positions.len() - n);
        }
        if self.positions.is_empty() {
            self.first = window.first;
        }
        let Some(key) = &self.key else {
            return 0;
        };
        let frames = evaluator.frame_count();
        let mut evaluated = 0;
        // What the window gained before and after what is held.
        for k in (window.first..self.first).rev() {
            evaluator.evaluate_frame(window.frame(k, frames, wrap).0, &mut self.pose);
            for &point in key.points.iter().rev() {
                self.positions.push_front(self.pose.position(point));
            }
            evaluated += 1;
        }
        self.first = self.first.min(window.first);
        for k in self.first + self.count(n)..=window.last {
            evaluator.evaluate_frame(window.frame(k, frames, wrap).0, &mut self.pose);
            self.positions
                .extend(key.points.iter().map(|&p| self.pose.position(p)));
            evaluated += 1;
        }
        evaluated
    }
}

/// The trails of the last build and the samples they were made from.
#[derive(Default)]
pub(super) struct TrailBuilder {
    lines: Vec<LineVertex>,
    characters: Vec<CharacterSamples>,
    /// Frames evaluated by the last build, for the tests of the cache.
    evaluated: usize,
}

impl TrailBuilder {
    pub(super) fn lines(&self) -> &[LineVertex] {
        &self.lines
    }

    pub(super) fn evaluated(&self) -> usize {
        self.evaluated
    }

    /// No lines (the samples stay for the next build).
    pub(super) fn clear(&mut self) {
        self.lines.clear();
        self.evaluated = 0;
    }

    /// The trails of `stage`, built at `seconds`, whose copy 0 positions are those shown.
    /// `shown`: copy 0's points of a character at `seconds` (the trails' present moment).
    pub(super) fn build<'a>(
        &mut self,
        stage: &Stage,
        trails: &Trails,
        seconds: f64,
        options: &StageOptions,
        shown: impl Fn(usize) -> &'a [Vec3],
    ) {
        self.clear();
        self.characters
            .resize_with(stage.characters.len(), CharacterSamples::default);
        let copies = options.copies.max(1);
        let theme = options.look.theme;
        for (index, character) in stage.characters.iter().enumerate() {
            let samples = &mut self.characters[index];
            let evaluator = &character.evaluator;
            let points = trails.points_of(index, evaluator.rig());
            let window = SampleWindow::new(
                seconds,
                trails.seconds,
                evaluator.frame_time(),
                evaluator.frame_count(),
                options.wrap,
            );
            let Some(window) = window.filter(|_| !points.is_empty()) else {
                continue;
            };
            let key = CacheKey {
                points,
                mode: evaluator.translation_mode(),
                wrap: options.wrap,
                stride: window.stride,
            };
            self.evaluated += samples.update(evaluator, key, &window, options.wrap);
            let (offset, _) = Stage::copy_placement(character, 0, copies);
            let display = Affine3A::from_mat4(
                Mat4::from_translation(character.placement + offset) * character.display_from_file,
            );
            let path = Path {
                window: &window,
                samples,
                frame_count: evaluator.frame_count(),
                wrap: options.wrap,
                display,
                reach_frames: trails.seconds / evaluator.frame_time(),
                colors: [Side::Before.tint(theme), Side::After.tint(theme)],
            };
            let shown = shown(index);
            let Some(CacheKey { points, .. }) = &samples.key else {
                continue;
            };
            for (slot, &point) in points.iter().enumerate() {
                path.append(slot, shown.get(point).copied(), &mut self.lines);
            }
        }
    }
}

/// One character's samples, ready to become line segments.
struct Path<'a> {
    window: &'a SampleWindow,
    samples: &'a CharacterSamples,
    frame_count: usize,
    wrap: Wrap,
    display: Affine3A,
    reach_frames: f64,
    /// Linear RGB of the past and of the future.
    colors: [Vec3; 2],
}

/// A point of a trail: where, when (unwrapped frames) and in which repeat of the clip.
#[derive(Clone, Copy)]
struct TrailPoint {
    position: Vec3,
    frames: f64,
    period: i64,
}

impl Path<'_> {
    /// The segments of the trail of the point in `slot`; `current` is where it is drawn now.
    fn append(&self, slot: usize, current: Option<Vec3>, lines: &mut Vec<LineVertex>) {
        let n = self.samples.key.as_ref().map_or(1, |key| key.points.len());
        let now = self.window.now_frames;
        let last = self.frame_count.saturating_sub(1).max(1) as f64;
        let now_period = match self.wrap {
            Wrap::Clamp => 0,
            Wrap::Loop => (now / last).floor() as i64,
        };
        let samples = (0..self.samples.count(n)).map(|i| {
            let k = self.samples.first + i;
            let position = self.samples.positions[i as usize * n + slot];
            TrailPoint {
                position: self.display.transform_point3(position),
                frames: (k * self.window.stride) as f64,
                period: self.window.frame(k, self.frame_count, self.wrap).1,
            }
        });
        let mut current = current.map(|position| TrailPoint {
            position,
            frames: now,
            period: now_period,
        });
        // Samples in time order with the current point where it falls; no segment joins
        // points of two repeats of the clip.
        let mut previous: Option<TrailPoint> = None;
        let mut step = |point: TrailPoint| {
            if let Some(before) = previous.filter(|b| b.period == point.period) {
                let side = usize::from(point.frames > now);
                lines.push(self.vertex(&before, side));
                lines.push(self.vertex(&point, side));
            }
            previous = Some(point);
        };
        for sample in samples {
            if sample.frames > now
                && let Some(point) = current.take()
            {
                step(point);
            }
            step(sample);
        }
        if let Some(point) = current {
            step(point);
        }
    }

    fn vertex(&self, point: &TrailPoint, side: usize) -> LineVertex {
        let distance = ((point.frames - self.window.now_frames).abs() / self.reach_frames.max(1e-9))
            .clamp(0.0, 1.0) as f32;
        let alpha = NEAREST_ALPHA * (1.0 - distance).powf(1.5);
        let color = self.colors[side].clamp(Vec3::ZERO, Vec3::ONE) * 255.0;
        LineVertex {
            position: point.position.into(),
            color: [
                color.x.round() as u8,
                color.y.round() as u8,
                color.z.round() as u8,
                (alpha * 255.0).round() as u8,
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::Sampling;

    fn window(now: f64, seconds: f64, frames: usize, wrap: Wrap) -> SampleWindow {
        SampleWindow::new(now, seconds, 0.01, frames, wrap).unwrap()
    }

    #[test]
    fn the_window_is_every_frame_capped_clamped_or_wrapped() {
        // ±1 s at 100 fps, well inside a 10 s clip: every frame, 201 samples.
        let inside = window(5.0, 1.0, 1001, Wrap::Clamp);
        assert_eq!((inside.first, inside.last, inside.stride), (400, 600, 1));
        assert_eq!(inside.now_frames, 500.0);
        // A long window takes every n-th frame, never more than MAX_SAMPLES.
        let long = window(500.0, 100.0, 100_001, Wrap::Clamp);
        assert!(long.stride > 1 && long.len() <= MAX_SAMPLES, "{long:?}");
        assert!(long.len() > MAX_SAMPLES * 9 / 10, "{long:?}");
        // Clamped: nothing before the first frame or after the last.
        let start = window(0.2, 1.0, 1001, Wrap::Clamp);
        assert_eq!((start.first, start.last), (0, 120));
        let past_end = window(30.0, 1.0, 1001, Wrap::Clamp);
        assert_eq!((past_end.first, past_end.last), (900, 1000));
        assert_eq!(past_end.now_frames, 1000.0);
        // Looping: the window runs on into the clip's end, which its samples show.
        let looped = window(0.2, 1.0, 1001, Wrap::Loop);
        assert_eq!((looped.first, looped.last), (-80, 120));
        assert_eq!(looped.frame(-80, 1001, Wrap::Loop), (920, -1));
        assert_eq!(looped.frame(0, 1001, Wrap::Loop), (0, 0));
        assert_eq!(looped.frame(1000, 1001, Wrap::Loop), (0, 1));
        // …at most half a clip each way.
        let short = window(0.2, 1.0, 51, Wrap::Loop);
        assert_eq!((short.first, short.last), (-5, 45));
        for (now, seconds, frames) in [(0.0, 1.0, 1), (0.0, 0.0, 100), (f64::NAN, 1.0, 100)] {
            assert!(SampleWindow::new(now, seconds, 0.01, frames, Wrap::Loop).is_none());
        }
    }

    #[test]
    fn the_end_effectors_are_the_points_nothing_hangs_from() {
        let stage = super::super::sample_stage();
        let rig = stage.characters[0].evaluator.rig();
        let ends = end_effectors(rig);
        assert_eq!(ends.len(), 7, "the sample's End Sites");
        assert!(ends.iter().all(|&p| p >= rig.joint_count()));
        let trails = Trails {
            seconds: 1.0,
            points: vec![(0, 0), (0, 999), (1, 2), (0, 0)],
            end_effectors: true,
        };
        let points = trails.points_of(0, rig);
        assert_eq!(
            points.len(),
            8,
            "the root once, the ends, no stale or other point"
        );
        assert_eq!(points[0], 0);
    }

    fn options(wrap: Wrap, points: Vec<(usize, usize)>, seconds: f64) -> StageOptions {
        StageOptions {
            wrap,
            sampling: Sampling::Interpolate,
            trails: Some(Trails {
                seconds,
                points,
                end_effectors: false,
            }),
            ..StageOptions::default()
        }
    }

    /// The point of the sample highest at frame 0 (the head's End Site).
    fn top_point(figures: &super::super::Figures) -> usize {
        let shown = figures.shown_positions(0);
        (0..shown.len())
            .max_by(|&a, &b| shown[a].y.total_cmp(&shown[b].y))
            .unwrap()
    }

    #[test]
    fn the_trail_passes_through_the_drawn_point_along_the_poses_of_its_frames() {
        let (stage, mut figures) = (
            super::super::sample_stage(),
            super::super::Figures::default(),
        );
        stage.build(0.0, &StageOptions::default(), &mut figures);
        let top = top_point(&figures);
        let frame_time = stage.characters[0].evaluator.frame_time();
        // Between frames 60 and 61, ±0.5 s (a hair over 15 frames): frames 46 to 75 and the
        // current time, so 30 segments of one polyline.
        let now = 60.4 * frame_time;
        let options = options(Wrap::Clamp, vec![(0, top)], 0.5);
        stage.build(now, &options, &mut figures);
        let lines = figures.lines();
        let drawn = figures.shown_positions(0)[top];
        assert_eq!(lines.len(), 2 * 30, "one segment per frame gap");
        let at = |v: &LineVertex| Vec3::from(v.position);
        for pair in lines.chunks(2).collect::<Vec<_>>().windows(2) {
            assert_eq!(at(&pair[0][1]), at(&pair[1][0]), "one unbroken path");
        }
        // Past segments end at the drawn point, future ones start there.
        let through: Vec<usize> = (0..lines.len())
            .filter(|&i| at(&lines[i]) == drawn)
            .collect();
        assert_eq!(through.len(), 2, "{through:?}");
        let past = lines[through[0]].color;
        let future = lines[through[1]].color;
        assert_ne!(past[..3], future[..3], "past and future differ");
        assert!(
            past[2] > past[0] && future[0] > future[2],
            "cool past, warm future"
        );
        // The other vertices are the point at frames 46..=75, placed as the stage places it.
        let character = &stage.characters[0];
        let mut pose = character.evaluator.new_pose();
        let mut points = Vec::new();
        for (index, frame) in (46..=75).enumerate() {
            character.display_positions(
                frame as f64 * frame_time,
                Wrap::Clamp,
                Sampling::Nearest,
                &mut pose,
                &mut points,
            );
            let vertex = lines[if index < 15 { 2 * index } else { 2 * index + 1 }];
            assert!(
                at(&vertex).distance(points[top]) < 1e-3,
                "frame {frame}: {} against {}",
                at(&vertex),
                points[top]
            );
        }
        // Faint at the window's edges, strongest at the current time.
        let alpha: Vec<u8> = lines.iter().map(|v| v.color[3]).collect();
        assert!(alpha[0] < 10 && alpha[alpha.len() - 1] < 10, "{alpha:?}");
        assert!(alpha[through[0]] > 230);
        assert!(alpha[..through[0]].windows(2).all(|w| w[0] <= w[1]));
        assert!(alpha[through[1]..].windows(2).all(|w| w[0] >= w[1]));
    }

    #[test]
    fn looping_wraps_the_trail_and_breaks_it_where_the_clip_restarts() {
        let (stage, mut figures) = (
            super::super::sample_stage(),
            super::super::Figures::default(),
        );
        let frame_time = stage.characters[0].evaluator.frame_time();
        let now = 3.0 * frame_time;
        // ±15 frames around frame 3: clamped, frames 0 to 18 and the current time in one
        // piece; looped, frames -12 to 18 (the clip's end, then its start) in two.
        for (wrap, segments) in [(Wrap::Clamp, 19), (Wrap::Loop, 30)] {
            stage.build(now, &options(wrap, vec![(0, 0)], 0.5), &mut figures);
            assert_eq!(figures.lines().len(), 2 * segments, "{wrap:?}");
        }
    }

    #[test]
    fn samples_are_kept_between_frames_and_match_a_fresh_build() {
        let (stage, mut figures) = (
            super::super::sample_stage(),
            super::super::Figures::default(),
        );
        let frame_time = stage.characters[0].evaluator.frame_time();
        let options = StageOptions {
            trails: Some(Trails {
                seconds: 1.0,
                points: Vec::new(),
                end_effectors: true,
            }),
            ..StageOptions::default()
        };
        stage.build(2.0, &options, &mut figures);
        // Frames 31 to 90 (±30 frames and a hair around frame 60).
        assert_eq!(figures.trail_frames_evaluated(), 60);
        stage.build(2.0, &options, &mut figures);
        assert_eq!(
            figures.trail_frames_evaluated(),
            0,
            "paused: nothing evaluated"
        );
        let later = 2.0 + 1.5 * frame_time;
        stage.build(later, &options, &mut figures);
        assert!(figures.trail_frames_evaluated() <= 2);
        let (fresh, mut fresh_figures) = (
            super::super::sample_stage(),
            super::super::Figures::default(),
        );
        fresh.build(later, &options, &mut fresh_figures);
        assert_eq!(figures.lines(), fresh_figures.lines());
        // Backwards too, and a change of points starts again.
        stage.build(1.9, &options, &mut figures);
        fresh.build(1.9, &options, &mut fresh_figures);
        assert_eq!(figures.lines(), fresh_figures.lines());
        stage.build(1.9, &StageOptions::default(), &mut figures);
        assert!(figures.lines().is_empty(), "trails off: no lines");
    }
}
