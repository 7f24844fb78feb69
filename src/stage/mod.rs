//! The stage: loaded motions turned into what the renderer draws each frame. Shared by the
//! viewer and `kinema render`, so both show the same thing. The `Stage` is the scene (the
//! characters and where they stand); a frame is built from it by reference into a `Figures`
//! value (`built.rs`) the caller keeps from frame to frame and hands to `draw_data`, so
//! nothing is read from the stage in the order it was built.
//!
//! Each motion becomes a `Character`: its evaluator, its up-axis turn, its bone sizes and its
//! bounds over all frames in display space (Y-up, file units). Several characters stand side
//! by side; `copies` repeats each one in a grid on the floor with staggered times (a crowd),
//! still drawn in two instanced draws.
//!
//! A strobe (`build_strobe`) draws several moments in one frame: the last as usual, the
//! earlier ones as translucent ghosts, each optionally shifted sideways. An onion skin
//! (`onion`) adds tinted ghosts before and after the current time through the same ghost
//! lists, and trails (`trails`) the paths of chosen joints as lines.
//!
//! `bounds` is where the figures stand and how far they reach (crowd places, bounds over
//! all frames, the floor). `frame` builds a frame's `DrawData` from the stage and a camera: the one function the
//! window, `kinema render`, the benches and the tests all draw through; `look` is how the
//! figures look (theme, bone style, shadows, background).

mod body;
mod bounds;
mod built;
mod character;
mod figures;
mod frame;
mod ghosts;
mod gpu_figures;
mod look;
mod onion;
mod skeleton;
mod strobe;
mod trails;

pub use body::BodyModel;
pub use built::Figures;
pub use character::{Character, UpChoice};
pub use frame::{FrameSettings, FrameTarget, PosedFigures, clip_from_world, draw_data};
pub use ghosts::BeforeFix;
pub use gpu_figures::{GpuFrame, GpuStage};
pub use look::{BACKGROUND, BoneStyle, Look, Theme};
pub use onion::{Ghost, MAX_GHOSTS, OnionSkin, Side, Spacing};
pub use skeleton::{SkeletonColors, SkeletonDraw, SkeletonStyle, append_instances, heat_color};
pub use strobe::Strobe;
pub use trails::{MAX_SAMPLES, SampleWindow, Trails, end_effectors};

use glam::{Vec3, Vec3A};

use crate::analysis::Bounds;
use crate::figure_rules::PointLook;
use crate::pose::{Pose, Sampling, Wrap};
use crate::render::{BodyDraw, ContactShadow, MeshInstance, SkinMatrix};
use figures::{build_figures, pose_figure};
use ghosts::GhostLook;

/// What to draw besides the pose.
#[derive(Clone, Debug)]
pub struct StageOptions {
    pub copies: usize,
    pub wrap: Wrap,
    pub sampling: Sampling,
    pub show_bones: bool,
    pub show_joints: bool,
    /// (character, point) to highlight.
    pub selected: Option<(usize, usize)>,
    pub look: Look,
    /// Ghosts before and after the current time (`build`; a strobe has none).
    pub onion: Option<OnionSkin>,
    /// Paths of joints around the current time (`build`; a strobe has none).
    pub trails: Option<Trails>,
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
            look: Look::default(),
            onion: None,
            trails: None,
        }
    }
}

/// One thread's share of a frame: its scratch poses and the instances it built.
#[derive(Default)]
struct ThreadOutput {
    poses: Vec<Pose>,
    positions: Vec<Vec3A>,
    bones: Vec<MeshInstance>,
    joints: Vec<MeshInstance>,
    shadows: Vec<ContactShadow>,
    /// World matrices of the joints of the figures drawn as bodies (file space), and which
    /// figure each run is.
    worlds: Vec<SkinMatrix>,
    bodies: Vec<BodyFigure>,
    /// Display-space points of copy 0 of each character this thread built (others stay
    /// empty): what the viewer labels and picks, so it need not evaluate the pose again.
    first_copy_positions: Vec<Vec<Vec3>>,
    /// Where each figure's instances start in `bones`, `joints` and `shadows`, in build
    /// order, with its character: what one view of a single character draws.
    figure_starts: Vec<FigureStart>,
    /// Every figure as its skeleton, never as a body: ghosts (translucent bones, drawn as
    /// capsules where the figure is a body).
    skeletons_only: bool,
    /// The point looks of the figures being built, and (character, selected point) they
    /// were made for.
    looks: Vec<PointLook>,
    looks_of: Option<(usize, Option<usize>)>,
}

impl ThreadOutput {
    /// Forgets the figures built (instances, bodies, where each figure starts).
    fn clear_figures(&mut self) {
        self.bones.clear();
        self.joints.clear();
        self.shadows.clear();
        self.worlds.clear();
        self.bodies.clear();
        self.figure_starts.clear();
    }
}

#[derive(Clone, Copy, Debug)]
struct FigureStart {
    character: usize,
    bones: usize,
    joints: usize,
    shadows: usize,
    bodies: usize,
}

/// One figure drawn as a body: its character, its colour, where it stands (display from
/// file, rows) and where its joints' world matrices start.
#[derive(Clone, Copy, Debug)]
struct BodyFigure {
    character: usize,
    first_world: usize,
    display: [[f32; 4]; 3],
    color: [u8; 4],
}

/// One character's share of the last build's opaque instances and contact shadows (all its
/// copies), in as many pieces as threads built it in.
pub struct CharacterParts<'a> {
    pub bones: Vec<&'a [MeshInstance]>,
    pub joints: Vec<&'a [MeshInstance]>,
    pub shadows: Vec<&'a [ContactShadow]>,
    pub bodies: Vec<BodyDraw<'a>>,
}

/// Below this many characters (all copies counted) a second thread costs more than it saves.
const PARALLEL_MIN_FIGURES: usize = 64;

/// The characters and where they stand: what a frame is built from (`build` and its kin
/// take it by reference and write into a `Figures` the caller keeps).
pub struct Stage {
    pub characters: Vec<Character>,
    /// Unique to this stage: what was uploaded for one (`GpuStage`) is not taken for another.
    id: u64,
    /// The motion a fix replaced, drawn as a ghost over the frames it changed (the viewer).
    pub before_fix: Option<ghosts::BeforeFix>,
}

/// Places the characters side by side along X, in order, a quarter of the tallest figure
/// apart.
fn side_by_side(characters: &mut [Character]) {
    let gap = characters
        .iter()
        .map(|c| c.figure_size.y)
        .fold(0.0, f32::max)
        * 0.25;
    let mut right_edge: Option<f32> = None;
    for character in characters {
        character.placement = Vec3::ZERO;
        if let Some(edge) = right_edge {
            character.placement.x = edge + gap - character.bounds.min.x;
        }
        right_edge = Some(character.placement.x + character.bounds.max.x);
    }
}

/// When and where one build shows its figures: the clip time and a shift in display space.
#[derive(Clone, Copy, Debug)]
struct Moment {
    seconds: f64,
    shift: Vec3,
}

impl Stage {
    /// Places the characters side by side along X, in order.
    pub fn new(mut characters: Vec<Character>) -> Stage {
        side_by_side(&mut characters);
        Stage {
            characters,
            id: crate::unique_id(),
            before_fix: None,
        }
    }

    /// Shows every figure in metres where its units are guessed (`analysis::guess_units`),
    /// and one of unknown units at the median height of the others (or 1.7 m): files of
    /// different units at one size. `false`: each in its own units again.
    pub fn match_sizes(&mut self, on: bool) {
        let file_height = |c: &Character| c.figure_size.y / c.scale();
        let metres: Vec<Option<f64>> = self
            .characters
            .iter()
            .map(|c| crate::analysis::guess_units(file_height(c)).metres())
            .collect();
        let mut known: Vec<f32> = self
            .characters
            .iter()
            .zip(&metres)
            .filter_map(|(c, m)| m.map(|m| file_height(c) * m as f32))
            .collect();
        known.sort_by(f32::total_cmp);
        let typical = known.get(known.len() / 2).copied().unwrap_or(1.7);
        for (character, metres) in self.characters.iter_mut().zip(metres) {
            let scale = match (on, metres) {
                (false, _) => 1.0,
                (true, Some(m)) => m as f32,
                // Unknown units: its largest typical extent at the others' height, so a
                // figure lying flat (a prop, a tail) is not blown up to a giant.
                (true, None) => {
                    let extent = character.figure_size.max_element() / character.scale();
                    typical / extent.max(1e-6)
                }
            };
            character.set_scale(scale);
        }
        side_by_side(&mut self.characters);
    }

    /// Stands `other` where `reference` stands, both in their own data's coordinates (the
    /// compare view's overlay); `None`: everyone side by side again.
    pub fn set_overlay(&mut self, pair: Option<(usize, usize)>) {
        side_by_side(&mut self.characters);
        if let Some((reference, other)) = pair
            && reference != other
            && let Some(placement) = self.characters.get(reference).map(|c| c.placement)
            && let Some(character) = self.characters.get_mut(other)
        {
            character.placement = placement;
        }
    }

    /// Which stage this is: a new one for every `Stage::new`.
    pub fn id(&self) -> u64 {
        self.id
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

    /// The character with the longest clip: the shared timeline's frames and frame time.
    pub fn longest(&self) -> Option<&Character> {
        self.characters
            .iter()
            .max_by(|a, b| a.evaluator.duration().total_cmp(&b.evaluator.duration()))
    }

    /// The longest clip, for a shared timeline.
    pub fn duration(&self) -> f64 {
        self.characters
            .iter()
            .map(|c| c.evaluator.duration())
            .fold(0.0, f64::max)
    }

    /// Evaluates every character (and copy) at `seconds` into `out`'s instance lists,
    /// splitting a large crowd between two threads, with the overlays around them.
    pub fn build(&self, seconds: f64, options: &StageOptions, out: &mut Figures) {
        let moment = Moment {
            seconds,
            shift: Vec3::ZERO,
        };
        self.build_moment(moment, options, out);
        self.build_overlays(seconds, options, out);
    }

    /// What a frame at `seconds` draws around its figures, wherever they are posed: the
    /// onion skin's ghosts, the ghost of a fix and the trails (`build` calls it; a frame
    /// whose figures GPU FK poses calls it beside `build_shown_positions`).
    pub fn build_overlays(&self, seconds: f64, options: &StageOptions, out: &mut Figures) {
        out.adopt(self);
        out.clear_ghosts();
        out.shift_range = (Vec3::ZERO, Vec3::ZERO);
        if let Some(onion) = &options.onion {
            self.append_onion(out, onion, seconds, options);
        }
        self.append_before_fix(out, seconds, options);
        match &options.trails {
            Some(trails) => {
                let Figures {
                    trails: builder,
                    per_thread,
                    copies,
                    split,
                    ..
                } = out;
                let shown = |character| built::shown_in(per_thread, *copies, *split, character);
                builder.build(self, trails, seconds, options, shown);
            }
            None => out.trails.clear(),
        }
    }

    /// What a frame drawn by FK on the GPU (`GpuStage`) needs of the CPU: copy 0 of each
    /// character evaluated at `seconds` for `shown_positions` (what the viewer labels, picks
    /// and follows), and no instances: one pose per character, however many copies.
    pub fn build_shown_positions(&self, seconds: f64, options: &StageOptions, out: &mut Figures) {
        self.build_shown_positions_shifted(seconds, Vec3::ZERO, options, out);
    }

    /// The same for a moment standing `shift` off its place (a strobe's last, as
    /// `build_strobe` shifts it).
    pub fn build_shown_positions_shifted(
        &self,
        seconds: f64,
        shift: Vec3,
        options: &StageOptions,
        out: &mut Figures,
    ) {
        out.adopt(self);
        out.clear();
        out.copies = options.copies.max(1);
        out.split = self.characters.len() * out.copies;
        let copies = out.copies;
        let moment = Moment { seconds, shift };
        let output = &mut out.per_thread[0];
        if output.poses.len() != self.characters.len() {
            output.poses = self
                .characters
                .iter()
                .map(|c| c.evaluator.new_pose())
                .collect();
        }
        output
            .first_copy_positions
            .resize_with(self.characters.len(), Vec::new);
        for (index, character) in self.characters.iter().enumerate() {
            let pose = &mut output.poses[index];
            let display_from_file = pose_figure(character, 0, copies, moment, options, pose);
            let shown = &mut output.first_copy_positions[index];
            shown.clear();
            shown.extend(
                pose.positions()
                    .map(|p| display_from_file.transform_point3(p)),
            );
        }
    }

    /// The moments a frame at `seconds` shows with `options`: the moment itself, its onion
    /// skin's ghosts and the ends of its trails (for fitting a camera around all of them).
    pub fn times_shown(&self, seconds: f64, options: &StageOptions) -> Vec<f64> {
        let mut times = vec![seconds];
        for character in &self.characters {
            let evaluator = &character.evaluator;
            if let Some(onion) = &options.onion {
                let ghosts = onion.ghosts(
                    seconds,
                    evaluator.frame_time(),
                    evaluator.duration(),
                    options.wrap,
                );
                times.extend(ghosts.iter().map(|ghost| ghost.seconds));
            }
        }
        if let Some(trails) = &options.trails {
            // The window's ends and a few moments between, clamped or wrapped as drawn.
            times.extend((-4..=4).map(|i| seconds + trails.seconds * f64::from(i) / 4.0));
        }
        times
    }

    /// Every moment of `strobe` in one frame: the last one opaque, as `build` draws it, the
    /// earlier ones as ghosts, fainter the older they are. Their contact shadows fade alike.
    pub fn build_strobe(&self, strobe: &Strobe, options: &StageOptions, out: &mut Figures) {
        let (seconds, shift) = strobe.last_moment();
        if strobe.times.is_empty() {
            self.build(seconds, options, out);
            return;
        }
        self.build_moment(Moment { seconds, shift }, options, out);
        self.build_strobe_ghosts(strobe, options, out);
    }

    /// The earlier moments of `strobe` as ghosts, wherever its last moment is posed
    /// (`build_strobe` calls it; with FK on the GPU, that moment is the GPU's at
    /// `Strobe::last_moment`).
    pub fn build_strobe_ghosts(&self, strobe: &Strobe, options: &StageOptions, out: &mut Figures) {
        out.adopt(self);
        let earlier = &strobe.times[..strobe.times.len().saturating_sub(1)];
        out.clear_ghosts();
        out.trails.clear();
        let figures = self.characters.len() * options.copies.max(1);
        for (index, &seconds) in earlier.iter().enumerate() {
            let moment = Moment {
                seconds,
                shift: strobe.shift(index),
            };
            let look = GhostLook {
                opacity: strobe.opacity(index),
                tint: None,
                shadows: true,
            };
            self.append_ghosts(out, 0..figures, moment, options, look);
        }
        let shifts = (0..strobe.times.len()).map(|index| strobe.shift(index));
        out.shift_range = shifts.fold((Vec3::ZERO, Vec3::ZERO), |(low, high), shift| {
            (low.min(shift), high.max(shift))
        });
    }

    /// Bounds of what a strobe shows, each moment shifted: framing for a strobe image.
    pub fn strobe_bounds(&self, strobe: &Strobe, options: &StageOptions) -> Bounds {
        let mut all: Option<Bounds> = None;
        for (index, &seconds) in strobe.times.iter().enumerate() {
            let bounds = self.bounds_at(&[seconds], options);
            let shift = strobe.shift(index);
            let bounds = Bounds {
                min: bounds.min + shift,
                max: bounds.max + shift,
            };
            all = Some(all.map_or(bounds, |all| all.union(bounds)));
        }
        all.unwrap_or_else(|| self.bounds(options.copies))
    }

    fn build_moment(&self, moment: Moment, options: &StageOptions, out: &mut Figures) {
        out.adopt(self);
        let copies = options.copies.max(1);
        let figures = self.characters.len() * copies;
        let floor = self.floor_height();
        let characters = &self.characters;
        let parallel = figures >= PARALLEL_MIN_FIGURES
            && std::thread::available_parallelism().is_ok_and(|n| n.get() >= 2);
        out.copies = copies;
        out.split = if parallel { figures / 2 } else { figures };
        let [first, second] = &mut out.per_thread;
        if parallel {
            let half = figures / 2;
            std::thread::scope(|scope| {
                scope.spawn(|| {
                    build_figures(
                        characters,
                        half..figures,
                        copies,
                        moment,
                        floor,
                        options,
                        second,
                    )
                });
                build_figures(characters, 0..half, copies, moment, floor, options, first);
            });
        } else {
            build_figures(
                characters,
                0..figures,
                copies,
                moment,
                floor,
                options,
                first,
            );
            build_figures(characters, 0..0, copies, moment, floor, options, second);
        }
    }
}

/// The shipped sample (CMU jumping jacks: 31 joints, 7 End Sites, 125 frames at 30 fps) as a
/// stage, for the stage's own tests.
#[cfg(test)]
fn sample_stage() -> Stage {
    let bvh = kinema_bvh::parse(include_bytes!("../../assets/sample/jumping_jacks.bvh"))
        .expect("the sample parses");
    let file = crate::motion_file::MotionFile::new(None, "sample".into(), bvh);
    let mode = crate::pose::TranslationMode::Auto;
    Stage::new(vec![
        Character::new(file, 0, UpChoice::Auto, mode).expect("a consistent skeleton"),
    ])
}
