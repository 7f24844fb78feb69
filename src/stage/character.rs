//! One loaded motion as everything shows it: the file it came from (path, parsed data,
//! warnings), its evaluator, its up-axis turn, its bone sizes and its bounds over all frames in
//! display space (Y-up, file units). The viewer's panels, the 3D view and `kinema render` all
//! read this one type.

use std::sync::{Arc, OnceLock};

use glam::{Mat4, Vec3};

use super::body::BodyModel;
use super::look::{BoneStyle, Theme};
use super::skeleton::{SkeletonColors, SkeletonStyle};
use crate::analysis::{Bounds, UpAxis, guess_up_axis, motion_notes, typical_pose_size};
use crate::camera::{display_from_file, transform_bounds};
use crate::motion_file::MotionFile;
use crate::pose::{Pose, PoseEvaluator, RigError, Sampling, TranslationMode, Wrap};

/// How the up axis is chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum UpChoice {
    #[default]
    Auto,
    Fixed(UpAxis),
}

pub struct Character {
    /// Unique to this character (made by `new`): what GPU FK uploaded of it is found again
    /// by it, wherever the character moves (a library tile between its entry and the stage).
    pub id: u64,
    /// The file: path, name, the parsed skeleton and motion (the joint tree and channel
    /// values in the side panel), the parser's warnings.
    pub file: MotionFile,
    pub evaluator: PoseEvaluator,
    pub up: UpAxis,
    /// How `up` was chosen: guessed, or set (`--up`, the side panel's Up axis).
    pub up_choice: UpChoice,
    pub(super) style: SkeletonStyle,
    /// Its colours on the dark theme, and on the light one.
    pub colors: SkeletonColors,
    pub(super) light_colors: SkeletonColors,
    pub(super) display_from_file: Mat4,
    /// Bounds over all frames, display space, before any placement offset.
    pub bounds: Bounds,
    /// The figure's height (display Y) and footprint (display X and Z) without its travel:
    /// the median over frames.
    pub figure_size: Vec3,
    /// The largest extent any one frame reaches along each display axis (arms flung out).
    pub widest_pose: Vec3,
    /// Where this character stands relative to its own data (side by side with others).
    pub placement: Vec3,
    /// What FK found odd in the motion (`analysis::motion_notes`), for the side panel.
    pub motion_notes: Vec<String>,
    /// Per joint, a colour that replaces the skeleton's: the compare view's error heat.
    pub joint_colors: Option<Vec<[u8; 4]>>,
    /// Display units per file unit: 1, or what "match sizes" chose (`set_scale`).
    scale: f32,
    /// Seconds this character lags the shared clock: it shows `time − time_offset` (compare's
    /// offset of B against A).
    pub time_offset: f64,
    /// Its body, made the first time it is drawn as one.
    body: OnceLock<Arc<BodyModel>>,
}

impl Character {
    /// Another character the same in every way (its posing data, look, place and size)
    /// but its own `id`: what an export draws on its own thread. A library tile's file
    /// holds no channel values (its evaluator does), so it cannot be made again from the
    /// file.
    pub fn duplicate(&self) -> Character {
        Character {
            id: crate::unique_id(),
            file: self.file.clone(),
            evaluator: self.evaluator.clone(),
            up: self.up,
            up_choice: self.up_choice,
            style: self.style.clone(),
            colors: self.colors,
            light_colors: self.light_colors,
            display_from_file: self.display_from_file,
            bounds: self.bounds,
            figure_size: self.figure_size,
            widest_pose: self.widest_pose,
            placement: self.placement,
            motion_notes: self.motion_notes.clone(),
            joint_colors: self.joint_colors.clone(),
            scale: self.scale,
            time_offset: self.time_offset,
            body: self.body.clone(),
        }
    }

    /// `index`: its place among the characters shown, which picks its colour.
    pub fn new(
        file: MotionFile,
        index: usize,
        up: UpChoice,
        mode: TranslationMode,
    ) -> Result<Character, RigError> {
        Character::bounded(file, index, up, mode, 1)
    }

    /// As `new`, for a library tile: its bounds (the tile's framing and floor) from its pose
    /// every 1/30 s (every frame of a file at 30 fps or slower, every fourth at 120) and the
    /// frames around the extremes those find, not every frame: that FK over every frame was a
    /// ninth of opening a library. Where a point is at its furthest it turns back along that
    /// axis, so the samples alone miss at most about a·t²/8 (2.2 cm for a hand spun at 2 turns
    /// a second: the corpus's pirouette fell 2.4% of its height short); with the frames around
    /// the extremes, the bounds equal every frame's in every corpus and wild file. A clip
    /// opened on its own is bounded over every frame.
    pub fn for_tile(
        file: MotionFile,
        index: usize,
        up: UpChoice,
        mode: TranslationMode,
    ) -> Result<Character, RigError> {
        let frame_time = file.bvh.motion().frame_time();
        let step = if frame_time > 0.0 {
            ((1.0 / 30.0) / frame_time + 1e-6).floor().max(1.0) as usize
        } else {
            1
        };
        Character::bounded(file, index, up, mode, step)
    }

    /// `new`, its bounds from every `step`-th frame (and the last).
    fn bounded(
        file: MotionFile,
        index: usize,
        up: UpChoice,
        mode: TranslationMode,
        step: usize,
    ) -> Result<Character, RigError> {
        let bvh = &file.bvh;
        let evaluator = PoseEvaluator::new(bvh.skeleton(), bvh.motion(), mode)?;
        let file_size = typical_pose_size(evaluator.rig(), bvh.motion(), mode);
        let up_choice = up;
        let up = match up {
            UpChoice::Auto => guess_up_axis(evaluator.rig(), bvh.motion(), mode),
            UpChoice::Fixed(axis) => axis,
        };
        let display_from_file = display_from_file(up);
        let figure_size = transform_bounds(
            &Bounds {
                min: Vec3::ZERO,
                max: file_size,
            },
            display_from_file,
        )
        .size();
        let mut pose = evaluator.new_pose();
        evaluator.evaluate_frame(0, &mut pose);
        let style = SkeletonStyle::new(evaluator.rig(), &pose, figure_size.y);
        let (file_bounds, widest_file_pose) = bounds_over_frames(&evaluator, &mut pose, step);
        let bounds = transform_bounds(&file_bounds, display_from_file);
        let widest_pose = transform_bounds(
            &Bounds {
                min: Vec3::ZERO,
                max: widest_file_pose,
            },
            display_from_file,
        )
        .size();
        let notes = motion_notes(evaluator.rig(), bvh.motion());
        Ok(Character {
            id: crate::unique_id(),
            file,
            evaluator,
            up,
            up_choice,
            style,
            colors: SkeletonColors::for_skeleton(index),
            light_colors: SkeletonColors::for_skeleton_in(index, Theme::Light),
            display_from_file,
            bounds,
            figure_size,
            widest_pose,
            placement: Vec3::ZERO,
            motion_notes: notes,
            joint_colors: None,
            scale: 1.0,
            time_offset: 0.0,
            body: OnceLock::new(),
        })
    }

    /// This character drawn with `body` (a rigged character's mesh) rather than bones or
    /// the mannequin, whatever the bone style.
    pub fn with_body(self, body: Arc<BodyModel>) -> Character {
        // Framed around the mesh, not only its joints (display space is the file's here:
        // a character's motion stands Y up in metres).
        let bounds = Bounds {
            min: self.bounds.min + body.reach.0,
            max: self.bounds.max + body.reach.1,
        };
        Character {
            bounds,
            body: OnceLock::from(body),
            ..self
        }
    }

    /// How far its mesh reaches beyond its joints (a character's own; none otherwise).
    pub fn reach(&self) -> (Vec3, Vec3) {
        match self.body.get() {
            Some(body) if body.own_colors => body.reach,
            _ => (Vec3::ZERO, Vec3::ZERO),
        }
    }

    /// Whether it is drawn as a body with `style`: always when it has a character's own.
    pub fn draws_as_body(&self, style: BoneStyle) -> bool {
        style == BoneStyle::Body || self.body.get().is_some_and(|body| body.own_colors)
    }

    /// The mannequin of its skeleton, made on first use (a library of skeletons drawn as
    /// bones never makes one), or the character's mesh it was given.
    pub fn body(&self) -> &BodyModel {
        self.body
            .get_or_init(|| super::body::shared(self.evaluator.rig()))
    }

    /// The name shown for it (the file name, or the sample's).
    pub fn name(&self) -> &str {
        &self.file.name
    }

    pub fn set_translation_mode(&mut self, mode: TranslationMode) {
        self.evaluator.set_translation_mode(mode);
        let mut pose = self.evaluator.new_pose();
        let (file_bounds, _) = bounds_over_frames(&self.evaluator, &mut pose, 1);
        self.bounds = transform_bounds(&file_bounds, self.display_from_file);
    }

    /// Display units per file unit.
    pub fn scale(&self) -> f32 {
        self.scale
    }

    /// Draws the figure `scale` display units per file unit (files in different units shown
    /// together at one size): its turn upright, bounds, sizes and bone radii follow.
    pub fn set_scale(&mut self, scale: f32) {
        if !(scale.is_finite() && scale > 0.0) || scale == self.scale {
            return;
        }
        let factor = scale / self.scale;
        self.display_from_file = Mat4::from_scale(Vec3::splat(factor)) * self.display_from_file;
        self.bounds = Bounds {
            min: self.bounds.min * factor,
            max: self.bounds.max * factor,
        };
        self.figure_size *= factor;
        self.widest_pose *= factor;
        self.style = self.style.scaled(factor);
        self.scale = scale;
    }

    /// Its colours on `theme`.
    pub fn colors_in(&self, theme: Theme) -> SkeletonColors {
        match theme {
            Theme::Dark => self.colors,
            Theme::Light => self.light_colors,
        }
    }

    pub fn display_from_file(&self) -> Mat4 {
        self.display_from_file
    }

    /// Where every point of this character (its first copy) is at `seconds`, in display space
    /// with its placement: what picking, joint names and the tests compare against.
    pub fn display_positions(
        &self,
        seconds: f64,
        wrap: Wrap,
        sampling: Sampling,
        pose: &mut Pose,
        out: &mut Vec<Vec3>,
    ) {
        self.evaluator.evaluate_time(seconds, wrap, sampling, pose);
        let display = Mat4::from_translation(self.placement) * self.display_from_file;
        out.clear();
        out.extend(pose.positions().map(|p| display.transform_point3(p)));
    }
}

/// Bounds of every point over every `step`-th frame and the last (every frame for 1), and
/// the largest single-frame extent per axis, from the evaluator's cache. With a step, the
/// frames around each extreme found are looked at too: a bound's true extreme is nearly
/// always in the turn the samples found (a foot's lowest point in the step where the lowest
/// sample is), so the bounds come out exact in nearly every clip, and short of the true ones
/// by a·t²/8 at most otherwise.
fn bounds_over_frames(evaluator: &PoseEvaluator, pose: &mut Pose, step: usize) -> (Bounds, Vec3) {
    let last = evaluator.frame_count().max(1) - 1;
    let step = step.max(1);
    let mut extremes = Extremes::default();
    let frames = (0..=last)
        .step_by(step)
        .chain((!last.is_multiple_of(step)).then_some(last));
    for frame in frames {
        extremes.include(evaluator, pose, frame);
    }
    if step > 1 {
        // Several bounds often fall on one frame: its neighbours are looked at once.
        let mut found: Vec<usize> = extremes.frames.into_iter().flatten().collect();
        found.sort_unstable();
        found.dedup();
        for frame in found {
            let near = frame.saturating_sub(step - 1)..=(frame + step - 1).min(last);
            for neighbour in near.filter(|&k| k % step != 0 && k != last) {
                extremes.include(evaluator, pose, neighbour);
            }
        }
    }
    let bounds = extremes.bounds.unwrap_or(Bounds {
        min: Vec3::ZERO,
        max: Vec3::ZERO,
    });
    (bounds, extremes.widest)
}

/// Bounds over the frames seen so far, the widest single-frame extent, and the frame of each
/// of the six bounds (min x, y, z, then max x, y, z).
#[derive(Default)]
struct Extremes {
    bounds: Option<Bounds>,
    widest: Vec3,
    frames: [Option<usize>; 6],
}

impl Extremes {
    fn include(&mut self, evaluator: &PoseEvaluator, pose: &mut Pose, frame: usize) {
        evaluator.evaluate_frame(frame, pose);
        let Some(seen) = Bounds::of_points(pose.positions()) else {
            return;
        };
        self.widest = self.widest.max(seen.size());
        let Some(all) = &mut self.bounds else {
            self.bounds = Some(seen);
            self.frames = [Some(frame); 6];
            return;
        };
        for axis in 0..3 {
            if seen.min[axis] < all.min[axis] {
                all.min[axis] = seen.min[axis];
                self.frames[axis] = Some(frame);
            }
            if seen.max[axis] > all.max[axis] {
                all.max[axis] = seen.max[axis];
                self.frames[3 + axis] = Some(frame);
            }
        }
    }
}
