//! The glitch finder: what a mocap technician checks before delivering a take, frame by frame.
//!
//! | kind | what | class |
//! | --- | --- | --- |
//! | `rotation-pop` | a joint's local rotation jumps between two frames far more than it moves around them (a 180° flip) | error |
//! | `root-pop` | a root's position jumps far more than it moves around that frame | error |
//! | `non-finite` | the file held `nan`/`inf` values (the parser held the previous frame's) | error |
//! | `frozen` | a run of identical rows in moving motion (a dropout or a held take) | warning |
//! | `foot-sliding` | a foot on the floor moving sideways | warning |
//! | `below-floor` | the figure's lowest point well under the floor it stands on | warning |
//! | `bone-length` | a joint with position channels whose bone length changes | warning |
//!
//! How it works: every frame is evaluated once (straight from the values); each check reads
//! the per-frame numbers it needs. Jumps are judged against the motion around them (the median
//! over ±`NEIGHBOURS` frames), so a fast spin is not a pop and a flip in a still pose is.
//! Runs (frozen, sliding, below floor, bone length) are reported once, at their first frame.

use glam::Vec3;
use kinema_bvh::{Bvh, WarningKind};

use super::up_axis::head_and_feet;
use super::{Stature, UpAxis, stature};
use crate::pose::{Rig, TranslationMode};

/// How far each check looks before it speaks; the panel and `--json` show them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    /// A rotation pop turns at least this far in one frame (degrees)…
    pub pop_degrees: f32,
    /// …and this many times the median turn of the frames around it.
    pub pop_ratio: f32,
    /// A root pop moves at least this fraction of the figure's height in one frame (and
    /// `pop_ratio` times its usual step).
    pub root_pop_height_fraction: f32,
    /// A frozen run lasts at least this long (seconds) and this many frames…
    pub frozen_seconds: f64,
    pub frozen_min_frames: usize,
    /// …inside motion whose points move, on average, at least this fraction of the height
    /// per second just before and just after it. A hold in a still pose is no dropout.
    pub frozen_moving_height_per_second: f32,
    /// A foot is on the floor below this fraction of the height above it…
    pub contact_height_fraction: f32,
    /// …for at least this long (seconds), and slides when it travels faster than this
    /// fraction of the height per second over that time.
    pub min_contact_seconds: f64,
    pub sliding_height_per_second: f32,
    /// The lowest point is below the floor by more than this fraction of the height.
    pub below_floor_fraction: f32,
    /// A bone's length changes by more than this fraction of its usual length.
    pub bone_length_fraction: f32,
}

impl Default for Thresholds {
    fn default() -> Thresholds {
        Thresholds {
            pop_degrees: 45.0,
            pop_ratio: 8.0,
            root_pop_height_fraction: 0.1,
            // 12 identical rows at 120 fps in a walk are a dropout a technician must see.
            frozen_seconds: 0.05,
            frozen_min_frames: 3,
            frozen_moving_height_per_second: 0.1,
            contact_height_fraction: 0.03,
            min_contact_seconds: 0.2,
            sliding_height_per_second: 0.2,
            below_floor_fraction: 0.05,
            bone_length_fraction: 0.05,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FindingKind {
    RotationPop,
    RootPop,
    NonFinite,
    Frozen,
    FootSliding,
    BelowFloor,
    BoneLength,
}

impl FindingKind {
    pub const ALL: [FindingKind; 7] = [
        FindingKind::RotationPop,
        FindingKind::RootPop,
        FindingKind::NonFinite,
        FindingKind::Frozen,
        FindingKind::FootSliding,
        FindingKind::BelowFloor,
        FindingKind::BoneLength,
    ];

    pub fn name(self) -> &'static str {
        match self {
            FindingKind::RotationPop => "rotation-pop",
            FindingKind::RootPop => "root-pop",
            FindingKind::NonFinite => "non-finite",
            FindingKind::Frozen => "frozen",
            FindingKind::FootSliding => "foot-sliding",
            FindingKind::BelowFloor => "below-floor",
            FindingKind::BoneLength => "bone-length",
        }
    }

    /// Error-class findings make `kinema lint` exit 1.
    pub fn is_error(self) -> bool {
        matches!(
            self,
            FindingKind::RotationPop | FindingKind::RootPop | FindingKind::NonFinite
        )
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    /// 0-based, as `kinema positions`.
    pub frame: usize,
    /// The last frame it covers: `frame` but for a frozen run, whose last identical row
    /// this is.
    pub last_frame: usize,
    pub time: f64,
    pub joint: String,
    pub kind: FindingKind,
    pub detail: String,
}

/// Frames on each side whose motion a jump is compared with.
const NEIGHBOURS: usize = 5;

/// A foot contact during which the figure turns further than this (degrees) is a turning
/// step, pivoting on the foot, not a slide.
const TURNING_STEP_DEGREES: f32 = 30.0;

/// How much motion on each side of a run of identical rows says whether the figure was
/// moving (seconds).
const FROZEN_NEIGHBOUR_SECONDS: f64 = 0.25;

/// At a clip's start or end a take often holds its first or last pose: a run there is
/// reported only from this long (seconds), as every run was before freezes were judged by
/// the motion around them.
const FROZEN_AT_EDGE_SECONDS: f64 = 0.25;

impl Finding {
    /// Values the parser held for NaN or inf: the whole file's, at no one frame or joint.
    pub fn non_finite(detail: String) -> Finding {
        Finding {
            frame: 0,
            last_frame: 0,
            time: 0.0,
            joint: String::new(),
            kind: FindingKind::NonFinite,
            detail,
        }
    }
}

/// Every finding in `bvh`, in frame order.
pub fn lint(bvh: &Bvh, rig: &Rig, thresholds: &Thresholds) -> Vec<Finding> {
    let motion = bvh.motion();
    let mut findings = Vec::new();
    for warning in bvh.warnings() {
        if let WarningKind::NonFiniteValues { .. } = warning.kind() {
            findings.push(Finding::non_finite(format!(
                "line {}: {}",
                warning.line(),
                warning.kind()
            )));
        }
    }
    if motion.frame_count() < 2 {
        return findings;
    }
    let frames = Frames::evaluate(rig, bvh);
    let context = Context {
        rig,
        frames: &frames,
        frame_time: motion.frame_time(),
        thresholds,
    };
    context.rotation_pops(&mut findings);
    context.root_pops(&mut findings);
    context.frozen_runs(motion.values(), motion.channel_count(), &mut findings);
    context.floor_checks(&mut findings);
    context.bone_lengths(&mut findings);
    findings.sort_by(|a, b| a.frame.cmp(&b.frame).then(a.kind.name().cmp(b.kind.name())));
    findings
}

/// What every check reads, per frame.
struct Frames {
    /// `rotations[frame][joint]`.
    rotations: Vec<Vec<glam::Quat>>,
    /// World positions of every point, `positions[frame][point]`.
    positions: Vec<Vec<Vec3>>,
    /// Local translation of every joint.
    translations: Vec<Vec<Vec3>>,
    up: UpAxis,
    height: f32,
}

impl Frames {
    fn evaluate(rig: &Rig, bvh: &Bvh) -> Frames {
        let motion = bvh.motion();
        let mode = TranslationMode::Auto;
        let mut pose = rig.new_pose();
        let (mut rotations, mut positions, mut translations) = (Vec::new(), Vec::new(), Vec::new());
        for values in motion.frames() {
            rig.evaluate_values(values, mode, &mut pose);
            positions.push(pose.positions().collect());
            rotations.push(
                (0..rig.joint_count())
                    .map(|joint| rig.local_rotation(joint, values))
                    .collect(),
            );
            translations.push(
                (0..rig.joint_count())
                    .map(|joint| rig.local_translation(joint, values, mode))
                    .collect(),
            );
        }
        let Stature { up, height, .. } = stature(rig, motion, mode);
        let height = height.max(1e-6);
        Frames {
            rotations,
            positions,
            translations,
            up,
            height,
        }
    }

    /// The mean distance the points travel from each frame to the next
    /// (`count() - 1` values, file units per frame).
    fn point_speeds(&self) -> Vec<f32> {
        self.positions
            .windows(2)
            .map(|pair| {
                let moved: f32 = pair[0]
                    .iter()
                    .zip(&pair[1])
                    .map(|(a, b)| a.distance(*b))
                    .sum();
                moved / pair[0].len().max(1) as f32
            })
            .collect()
    }

    fn count(&self) -> usize {
        self.positions.len()
    }
}

struct Context<'a> {
    rig: &'a Rig,
    frames: &'a Frames,
    frame_time: f64,
    thresholds: &'a Thresholds,
}

impl Context<'_> {
    fn finding(&self, frame: usize, point: usize, kind: FindingKind, detail: String) -> Finding {
        Finding {
            frame,
            last_frame: frame,
            time: frame as f64 * self.frame_time,
            joint: self.rig.point_names()[point].clone(),
            kind,
            detail,
        }
    }

    /// `steps[f]` (the change from frame f-1 to f) that stand far above the steps around them.
    fn isolated_jumps(&self, steps: &[f32], minimum: f32) -> Vec<usize> {
        let mut jumps = Vec::new();
        for frame in 1..steps.len() {
            let step = steps[frame];
            if step < minimum {
                continue;
            }
            let from = frame.saturating_sub(NEIGHBOURS).max(1);
            let to = (frame + NEIGHBOURS + 1).min(steps.len());
            let mut around: Vec<f32> = (from..to)
                .filter(|&f| f != frame && f != frame + 1 && f + 1 != frame)
                .map(|f| steps[f])
                .collect();
            around.sort_by(f32::total_cmp);
            let usual = around.get(around.len() / 2).copied().unwrap_or(0.0);
            if step > self.thresholds.pop_ratio * usual {
                jumps.push(frame);
            }
        }
        jumps
    }

    fn rotation_pops(&self, findings: &mut Vec<Finding>) {
        let frames = self.frames;
        for joint in 0..self.rig.joint_count() {
            let steps: Vec<f32> = (0..frames.count())
                .map(|f| {
                    if f == 0 {
                        return 0.0;
                    }
                    let (a, b) = (frames.rotations[f - 1][joint], frames.rotations[f][joint]);
                    a.angle_between(b).to_degrees()
                })
                .collect();
            for frame in self.isolated_jumps(&steps, self.thresholds.pop_degrees) {
                findings.push(self.finding(
                    frame,
                    joint,
                    FindingKind::RotationPop,
                    format!("turns {:.0}° from the previous frame", steps[frame]),
                ));
            }
        }
    }

    fn root_pops(&self, findings: &mut Vec<Finding>) {
        let frames = self.frames;
        let minimum = self.thresholds.root_pop_height_fraction * frames.height;
        for root in (0..self.rig.joint_count()).filter(|&j| self.rig.parent(j).is_none()) {
            let steps: Vec<f32> = (0..frames.count())
                .map(|f| {
                    if f == 0 {
                        0.0
                    } else {
                        frames.positions[f][root].distance(frames.positions[f - 1][root])
                    }
                })
                .collect();
            for frame in self.isolated_jumps(&steps, minimum) {
                findings.push(self.finding(
                    frame,
                    root,
                    FindingKind::RootPop,
                    format!("moves {:.3} units in one frame", steps[frame]),
                ));
            }
        }
    }

    /// Runs of identical rows, judged against the motion around them: inside a take they are
    /// a freeze when the figure moves just before and just after (a still pose held is not);
    /// at the clip's start or end, where takes often hold a pose, only a longer run into or
    /// out of motion is.
    fn frozen_runs(&self, values: &[f32], channels: usize, findings: &mut Vec<Finding>) {
        if channels == 0 {
            return;
        }
        let rows: Vec<&[f32]> = values.chunks_exact(channels).collect();
        let frames_for = |seconds: f64| (seconds / self.frame_time).ceil() as usize;
        let inside_min = self
            .thresholds
            .frozen_min_frames
            .max(frames_for(self.thresholds.frozen_seconds));
        let at_edge_min = inside_min.max(frames_for(FROZEN_AT_EDGE_SECONDS));
        let speeds = self.frames.point_speeds();
        let window = frames_for(FROZEN_NEIGHBOUR_SECONDS).max(1);
        // Mean speed over transitions `range` (frame f to f + 1), in heights per second.
        let moving = |range: std::ops::Range<usize>| {
            let range = range.start..range.end.min(speeds.len());
            if range.is_empty() {
                return None;
            }
            let mean = speeds[range.clone()].iter().sum::<f32>() / range.len() as f32;
            let per_second = mean / self.frame_time as f32 / self.frames.height;
            Some(per_second >= self.thresholds.frozen_moving_height_per_second)
        };
        let mut start = 0;
        for frame in 1..=rows.len() {
            if frame < rows.len() && rows[frame] == rows[start] {
                continue;
            }
            let length = frame - start;
            // The transitions into the run and out of it belong to the motion around it.
            let before = (start > 0).then(|| moving(start.saturating_sub(window)..start));
            let after = (frame < rows.len()).then(|| moving(frame - 1..frame - 1 + window));
            let frozen = match (before.flatten(), after.flatten()) {
                (Some(before), Some(after)) => before && after && length >= inside_min,
                (Some(side), None) | (None, Some(side)) => side && length >= at_edge_min,
                (None, None) => false,
            };
            if frozen {
                let mut finding = self.finding(
                    start,
                    0,
                    FindingKind::Frozen,
                    format!(
                        "{length} identical frames ({:.2} s, to frame {}) in moving motion",
                        length as f64 * self.frame_time,
                        frame - 1
                    ),
                );
                finding.last_frame = frame - 1;
                findings.push(finding);
            }
            start = frame;
        }
    }

    /// The floor is where the figure stands most of the time: the median over frames of its
    /// lowest point. Feet near it that move sideways slide; a lowest point well under it is
    /// below the floor.
    fn floor_checks(&self, findings: &mut Vec<Finding>) {
        let frames = self.frames;
        let up = frames.up;
        let height = frames.height;
        let lowest: Vec<(usize, f32)> = frames
            .positions
            .iter()
            .map(|points| {
                points
                    .iter()
                    .enumerate()
                    .map(|(point, &p)| (point, up.height_of(p)))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .unwrap_or((0, 0.0))
            })
            .collect();
        let floor = floor_from_lowest(&mut lowest.iter().map(|(_, h)| *h).collect::<Vec<_>>());

        let below = floor - self.thresholds.below_floor_fraction * height;
        let mut run: Option<usize> = None;
        for frame in 0..=frames.count() {
            let under = frame < frames.count() && lowest[frame].1 < below;
            match (under, run) {
                (true, None) => run = Some(frame),
                (false, Some(start)) => {
                    let (point, depth) = (start..frame)
                        .map(|f| lowest[f])
                        .min_by(|a, b| a.1.total_cmp(&b.1))
                        .unwrap_or(lowest[start]);
                    findings.push(self.finding(
                        start,
                        point,
                        FindingKind::BelowFloor,
                        format!(
                            "{:.3} units under the floor at {floor:.3} ({} frames)",
                            floor - depth,
                            frame - start
                        ),
                    ));
                    run = None;
                }
                _ => {}
            }
        }

        let Some((_, feet)) = head_and_feet(self.rig) else {
            return;
        };
        // A foot is planted while it is near the floor and the lowest of the feet (the swing
        // foot passes low too, but above the one standing), for a while; a planted foot that
        // travels sideways slides.
        let contact = floor + self.thresholds.contact_height_fraction * height;
        let min_frames =
            ((self.thresholds.min_contact_seconds / self.frame_time).ceil() as usize).max(3);
        let lowest_foot: Vec<f32> = frames
            .positions
            .iter()
            .map(|points| {
                feet.iter()
                    .map(|&f| up.height_of(points[f]))
                    .fold(f32::MAX, f32::min)
            })
            .collect();
        let planted = |frame: usize, foot: usize| {
            let foot_height = up.height_of(frames.positions[frame][foot]);
            foot_height < contact && foot_height <= lowest_foot[frame] + 0.01 * height
        };
        for &foot in &feet {
            let mut start: Option<usize> = None;
            for frame in 0..=frames.count() {
                let low = frame < frames.count() && planted(frame, foot);
                match (low, start) {
                    (true, None) => start = Some(frame),
                    (false, Some(first)) => {
                        start = None;
                        if frame - first < min_frames {
                            continue;
                        }
                        // The travel over the contact's middle three fifths: its first and
                        // last frames still carry the landing and the push-off (LAFAN1's
                        // toes come down at 350 cm/s within the contact height), while a
                        // slide lasts the whole contact. Net travel, so jitter cancels.
                        let last = frame - 1;
                        let trim = (last - first) / 5;
                        let (from, to) = (first + trim, last - trim);
                        let mut travel = frames.positions[to][foot] - frames.positions[from][foot];
                        travel[up.index()] = 0.0;
                        let core_seconds = ((to - from) as f64 * self.frame_time).max(1e-9);
                        let speed = travel.length() / core_seconds as f32;
                        let seconds = (last - first) as f64 * self.frame_time;
                        // A turning step pivots on the foot: its toes travel while the
                        // figure turns, and that is no slide.
                        let turned = self.heading_change(self.rig.root_of(foot), first, last);
                        if turned > TURNING_STEP_DEGREES {
                            continue;
                        }
                        if speed > self.thresholds.sliding_height_per_second * height {
                            findings.push(self.finding(
                                first,
                                foot,
                                FindingKind::FootSliding,
                                format!(
                                    "slides {:.3} units in the middle of {seconds:.2} s on the \
                                     floor",
                                    travel.length()
                                ),
                            ));
                        }
                    }
                    _ => {}
                }
            }
        }
    }

    /// How far (degrees) `root` turns about the up axis from frame `from` to frame `to`:
    /// the angle between where its local X axis points, flattened onto the floor.
    fn heading_change(&self, root: usize, from: usize, to: usize) -> f32 {
        let up = self.frames.up.index();
        let heading = |frame: usize| {
            let mut axis = self.frames.rotations[frame][root] * Vec3::X;
            axis[up] = 0.0;
            axis.try_normalize()
        };
        match (heading(from), heading(to)) {
            (Some(a), Some(b)) => a.dot(b).clamp(-1.0, 1.0).acos().to_degrees(),
            // Pointing straight up or down at either end: no heading to compare.
            _ => 0.0,
        }
    }

    fn bone_lengths(&self, findings: &mut Vec<Finding>) {
        let frames = self.frames;
        for (joint, _) in self.rig.translation_rules(TranslationMode::Auto) {
            if self.rig.parent(joint).is_none() {
                continue;
            }
            let mut lengths: Vec<f32> = frames
                .translations
                .iter()
                .map(|t| t[joint].length())
                .collect();
            let per_frame = lengths.clone();
            lengths.sort_by(f32::total_cmp);
            let usual = lengths[lengths.len() / 2];
            let allowed = (self.thresholds.bone_length_fraction * usual).max(0.005 * frames.height);
            let mut run: Option<usize> = None;
            for frame in 0..=per_frame.len() {
                let off = frame < per_frame.len() && (per_frame[frame] - usual).abs() > allowed;
                match (off, run) {
                    (true, None) => run = Some(frame),
                    (false, Some(start)) => {
                        let worst = per_frame[start..frame]
                            .iter()
                            .copied()
                            .max_by(|a, b| (a - usual).abs().total_cmp(&(b - usual).abs()))
                            .unwrap_or(usual);
                        findings.push(self.finding(
                            start,
                            joint,
                            FindingKind::BoneLength,
                            format!(
                                "bone length {worst:.3} where it is usually {usual:.3} ({} frames)",
                                frame - start
                            ),
                        ));
                        run = None;
                    }
                    _ => {}
                }
            }
        }
    }
}

/// The floor a figure stands on: where it is most of the time, the median over frames of
/// its lowest point's height (`lowest`, one per frame, is reordered). Lint's below-floor
/// and foot checks, `--ground`, `--lift` and the foot lock (over the feet alone) stand on
/// this one.
pub fn floor_from_lowest(lowest: &mut [f32]) -> f32 {
    if lowest.is_empty() {
        return 0.0;
    }
    lowest.sort_by(f32::total_cmp);
    lowest[lowest.len() / 2]
}
