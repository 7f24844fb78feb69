//! The stage: loaded motions turned into what the renderer draws each frame. Shared by the
//! viewer and `kinema render`, so both show the same thing.
//!
//! Each motion becomes a `Character`: its evaluator, its up-axis turn, its bone sizes and its
//! bounds over all frames in display space (Y-up, file units). Several characters stand side
//! by side; `copies` repeats each one in a grid on the floor with staggered times (a crowd),
//! still drawn in two instanced draws.

use glam::{Mat4, Vec3, Vec3A};
use kinema_bvh::Bvh;

use crate::analysis::{Bounds, UpAxis, guess_up_axis, motion_notes, typical_pose_size};
use crate::camera::{display_from_file, transform_bounds};
use crate::pose::{Pose, PoseEvaluator, RigError, Sampling, TranslationMode, Wrap};
use crate::render::instances::{
    MeshInstance, SkeletonColors, SkeletonDraw, SkeletonStyle, append_instances,
};
use crate::render::{ContactShadow, Floor};

/// How the up axis is chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum UpChoice {
    #[default]
    Auto,
    Fixed(UpAxis),
}

pub struct Character {
    pub name: String,
    pub evaluator: PoseEvaluator,
    pub up: UpAxis,
    style: SkeletonStyle,
    pub colors: SkeletonColors,
    display_from_file: Mat4,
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
}

impl Character {
    pub fn new(
        name: String,
        bvh: &Bvh,
        index: usize,
        up: UpChoice,
        mode: TranslationMode,
    ) -> Result<Character, RigError> {
        let evaluator = PoseEvaluator::new(&bvh.skeleton, &bvh.motion, mode)?;
        let file_size = typical_pose_size(evaluator.rig(), &bvh.motion, mode);
        let up = match up {
            UpChoice::Auto => guess_up_axis(evaluator.rig(), &bvh.motion, mode),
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
        let (file_bounds, widest_file_pose) = bounds_over_frames(&evaluator, &mut pose);
        let bounds = transform_bounds(&file_bounds, display_from_file);
        let widest_pose = transform_bounds(
            &Bounds {
                min: Vec3::ZERO,
                max: widest_file_pose,
            },
            display_from_file,
        )
        .size();
        let notes = motion_notes(evaluator.rig(), &bvh.motion);
        Ok(Character {
            name,
            evaluator,
            up,
            style,
            colors: SkeletonColors::for_skeleton(index),
            display_from_file,
            bounds,
            figure_size,
            widest_pose,
            placement: Vec3::ZERO,
            motion_notes: notes,
        })
    }

    pub fn set_translation_mode(&mut self, mode: TranslationMode) {
        self.evaluator.set_translation_mode(mode);
        let mut pose = self.evaluator.new_pose();
        let (file_bounds, _) = bounds_over_frames(&self.evaluator, &mut pose);
        self.bounds = transform_bounds(&file_bounds, self.display_from_file);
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

/// Bounds of every point over every frame, and the largest single-frame extent per axis,
/// from the evaluator's cache.
fn bounds_over_frames(evaluator: &PoseEvaluator, pose: &mut Pose) -> (Bounds, Vec3) {
    let mut bounds: Option<Bounds> = None;
    let mut widest = Vec3::ZERO;
    for frame in 0..evaluator.frame_count().max(1) {
        evaluator.evaluate_frame(frame, pose);
        if let Some(frame_bounds) = Bounds::of_points(pose.positions()) {
            widest = widest.max(frame_bounds.size());
            bounds = Some(bounds.map_or(frame_bounds, |all| all.union(frame_bounds)));
        }
    }
    let bounds = bounds.unwrap_or(Bounds {
        min: Vec3::ZERO,
        max: Vec3::ZERO,
    });
    (bounds, widest)
}

/// What to draw besides the pose.
#[derive(Clone, Copy, Debug)]
pub struct StageOptions {
    pub copies: usize,
    pub wrap: Wrap,
    pub sampling: Sampling,
    pub show_bones: bool,
    pub show_joints: bool,
    /// (character, point) to highlight.
    pub selected: Option<(usize, usize)>,
}

impl Default for StageOptions {
    fn default() -> StageOptions {
        StageOptions {
            copies: 1,
            wrap: Wrap::Loop,
            sampling: Sampling::Interpolate,
            show_bones: true,
            show_joints: true,
            selected: None,
        }
    }
}

/// One thread's share of a frame: its scratch poses and the instances it built.
#[derive(Default)]
struct Worker {
    poses: Vec<Pose>,
    positions: Vec<Vec3A>,
    bones: Vec<MeshInstance>,
    joints: Vec<MeshInstance>,
    shadows: Vec<ContactShadow>,
}

/// Below this many characters (all copies counted) a second thread costs more than it saves.
const PARALLEL_MIN_FIGURES: usize = 64;

/// Characters plus the per-frame buffers built from them, reused every frame.
pub struct Stage {
    pub characters: Vec<Character>,
    /// Two halves of the crowd, built on two threads; drawn in order, as if one list.
    workers: [Worker; 2],
}

impl Stage {
    /// Places the characters side by side along X, in order.
    pub fn new(mut characters: Vec<Character>) -> Stage {
        let gap = characters
            .iter()
            .map(|c| c.figure_size.y)
            .fold(0.0, f32::max)
            * 0.25;
        let mut right_edge: Option<f32> = None;
        for character in &mut characters {
            if let Some(edge) = right_edge {
                character.placement.x = edge + gap - character.bounds.min.x;
            }
            right_edge = Some(character.placement.x + character.bounds.max.x);
        }
        Stage {
            characters,
            workers: Default::default(),
        }
    }

    /// The instances built by the last `build`, in draw order (one slice per thread).
    pub fn bones(&self) -> [&[MeshInstance]; 2] {
        [&self.workers[0].bones, &self.workers[1].bones]
    }

    pub fn joints(&self) -> [&[MeshInstance]; 2] {
        [&self.workers[0].joints, &self.workers[1].joints]
    }

    pub fn shadows(&self) -> [&[ContactShadow]; 2] {
        [&self.workers[0].shadows, &self.workers[1].shadows]
    }

    pub fn joint_count(&self) -> usize {
        self.workers.iter().map(|w| w.joints.len()).sum()
    }

    pub fn bone_count(&self) -> usize {
        self.workers.iter().map(|w| w.bones.len()).sum()
    }

    /// The first joint instance of the last build (character 0, copy 0, its root).
    pub fn first_joint(&self) -> Option<&MeshInstance> {
        self.workers.iter().find_map(|w| w.joints.first())
    }

    /// The median joint radius of the largest character, for choosing sphere detail.
    pub fn typical_joint_radius(&self) -> f32 {
        self.characters
            .iter()
            .map(|c| c.style.typical_joint_radius())
            .fold(0.0, f32::max)
    }

    /// The tallest figure: the scale everything else (grid, framing) follows.
    pub fn figure_height(&self) -> f32 {
        self.characters
            .iter()
            .map(|c| c.figure_size.y)
            .fold(0.0, f32::max)
            .max(1e-6)
    }

    /// Where copy `copy` of `copies` stands, relative to the character, and its time offset
    /// as a fraction of the clip: a square grid centred on the original, times spread evenly.
    fn copy_placement(character: &Character, copy: usize, copies: usize) -> (Vec3, f64) {
        if copies <= 1 {
            return (Vec3::ZERO, 0.0);
        }
        let columns = (copies as f64).sqrt().ceil() as usize;
        let rows = copies.div_ceil(columns);
        // Room for the widest pose plus a gap, so neighbours never touch.
        let widest = character.widest_pose;
        let spacing = widest.x.max(widest.z).max(character.figure_size.y * 0.5) * 1.15
            + character.figure_size.y * 0.1;
        let (column, row) = (copy % columns, copy / columns);
        let x = (column as f32 - (columns - 1) as f32 * 0.5) * spacing;
        let z = (row as f32 - (rows - 1) as f32 * 0.5) * spacing;
        (Vec3::new(x, 0.0, z), copy as f64 / copies as f64)
    }

    /// Bounds of everything the stage can show over all frames, copies included.
    pub fn bounds(&self, copies: usize) -> Bounds {
        let mut all: Option<Bounds> = None;
        for character in &self.characters {
            let (first, _) = Self::copy_placement(character, 0, copies);
            let (last, _) = Self::copy_placement(character, copies.saturating_sub(1), copies);
            let corner_min = first.min(last) + character.placement;
            let corner_max = first.max(last) + character.placement;
            let bounds = Bounds {
                min: character.bounds.min + corner_min,
                max: character.bounds.max + corner_max,
            };
            all = Some(all.map_or(bounds, |all| all.union(bounds)));
        }
        all.unwrap_or(Bounds {
            min: Vec3::ZERO,
            max: Vec3::ONE,
        })
    }

    /// Bounds of what is shown at each of `times` (seconds), copies included: framing for
    /// images of particular moments, so a figure that walks far is not shown tiny.
    pub fn bounds_at(&self, times: &[f64], options: &StageOptions) -> Bounds {
        let copies = options.copies.max(1);
        let mut all: Option<Bounds> = None;
        for character in &self.characters {
            let mut pose = character.evaluator.new_pose();
            let duration = character.evaluator.duration();
            for copy in 0..copies {
                let (offset, time_fraction) = Self::copy_placement(character, copy, copies);
                let display = Mat4::from_translation(character.placement + offset)
                    * character.display_from_file;
                for &seconds in times {
                    let time = seconds + time_fraction * duration;
                    character.evaluator.evaluate_time(
                        time,
                        options.wrap,
                        options.sampling,
                        &mut pose,
                    );
                    let points = pose.positions().map(|p| display.transform_point3(p));
                    if let Some(bounds) = Bounds::of_points(points) {
                        all = Some(all.map_or(bounds, |all| all.union(bounds)));
                    }
                }
            }
        }
        let Some(mut bounds) = all else {
            return self.bounds(copies);
        };
        // Keep the floor under the figure in view.
        bounds.min.y = bounds.min.y.min(self.floor_height());
        bounds
    }

    /// The lowest point any character reaches: where the floor goes.
    pub fn floor_height(&self) -> f32 {
        self.characters
            .iter()
            .map(|c| c.bounds.min.y)
            .fold(f32::MAX, f32::min)
            .min(1e30)
    }

    pub fn floor(&self, copies: usize) -> Floor {
        let bounds = self.bounds(copies);
        let center = bounds.center();
        Floor::around(
            self.floor_height(),
            self.figure_height(),
            [center.x, center.z],
            bounds.size().length() * 0.5,
        )
    }

    /// The longest clip, for a shared timeline.
    pub fn duration(&self) -> f64 {
        self.characters
            .iter()
            .map(|c| c.evaluator.duration())
            .fold(0.0, f64::max)
    }

    /// Evaluates every character (and copy) at `seconds` and rebuilds the instance lists,
    /// splitting a large crowd between two threads.
    pub fn build(&mut self, seconds: f64, options: &StageOptions) {
        let copies = options.copies.max(1);
        let figures = self.characters.len() * copies;
        let floor = self.floor_height();
        let characters = &self.characters;
        let [first, second] = &mut self.workers;
        let parallel = figures >= PARALLEL_MIN_FIGURES
            && std::thread::available_parallelism().is_ok_and(|n| n.get() >= 2);
        if parallel {
            let half = figures / 2;
            std::thread::scope(|scope| {
                scope.spawn(|| {
                    build_figures(
                        characters,
                        half..figures,
                        copies,
                        seconds,
                        floor,
                        options,
                        second,
                    )
                });
                build_figures(characters, 0..half, copies, seconds, floor, options, first);
            });
        } else {
            build_figures(
                characters,
                0..figures,
                copies,
                seconds,
                floor,
                options,
                first,
            );
            build_figures(characters, 0..0, copies, seconds, floor, options, second);
        }
    }
}

/// Builds figures `range` (character-major: figure = character * copies + copy) into `worker`.
fn build_figures(
    characters: &[Character],
    range: std::ops::Range<usize>,
    copies: usize,
    seconds: f64,
    floor: f32,
    options: &StageOptions,
    worker: &mut Worker,
) {
    worker.bones.clear();
    worker.joints.clear();
    worker.shadows.clear();
    if worker.poses.len() != characters.len() {
        worker.poses = characters.iter().map(|c| c.evaluator.new_pose()).collect();
    }
    for figure in range {
        let (index, copy) = (figure / copies, figure % copies);
        let character = &characters[index];
        let pose = &mut worker.poses[index];
        let (offset, time_fraction) = Stage::copy_placement(character, copy, copies);
        let time = seconds + time_fraction * character.evaluator.duration();
        character
            .evaluator
            .evaluate_time(time, options.wrap, options.sampling, pose);
        let display_from_file =
            Mat4::from_translation(character.placement + offset) * character.display_from_file;
        let selected = options
            .selected
            .filter(|(c, _)| *c == index && copy == 0)
            .map(|(_, point)| point);
        append_instances(
            &SkeletonDraw {
                rig: character.evaluator.rig(),
                style: &character.style,
                pose,
                display_from_file,
                colors: character.colors,
                selected,
                show_bones: options.show_bones,
                show_joints: options.show_joints,
            },
            &mut worker.positions,
            &mut worker.bones,
            &mut worker.joints,
        );
        worker.shadows.push(contact_shadow(
            &worker.positions,
            floor,
            character.figure_size.y,
        ));
    }
}

/// A soft disc under the figure, darker when its lowest point is near the floor. `points`
/// are the figure's display-space positions.
fn contact_shadow(points: &[Vec3A], floor: f32, height: f32) -> ContactShadow {
    let mut sum = Vec3A::ZERO;
    let mut min = Vec3A::splat(f32::MAX);
    let mut max = Vec3A::splat(f32::MIN);
    for &p in points {
        sum += p;
        min = min.min(p);
        max = max.max(p);
    }
    let center = sum / (points.len().max(1) as f32);
    let spread = (max.x - min.x).max(max.z - min.z);
    let lift = ((min.y - floor) / (0.5 * height)).clamp(0.0, 1.0);
    ContactShadow {
        center_xz: [center.x, center.z],
        radius: (spread * 0.6).max(height * 0.22),
        strength: 0.5 * (1.0 - 0.7 * lift),
    }
}
