//! The stage's figures posed and turned into instances on the GPU (`--fk gpu`): the same
//! figures `build` makes on the CPU — every copy of every character, each at its own time,
//! standing where `copy_placement` puts it, sized and coloured by its `SkeletonStyle` — but
//! per frame the CPU writes only one clock per character (where it is in its clip, in
//! frames), however many copies it has.
//!
//! How it works: `GpuStage::new` uploads every character's motion and rig once
//! (`gpu_fk::MotionTables`, under the character's translation mode); a stage changed since
//! (library tiles arriving, filtered, sorted) only uploads the characters not seen before,
//! appended to the tables on the GPU. `update` lays the
//! figures out (`gpu_fk::GpuFigures::set_figures`: display transforms, point looks, floor)
//! only when what decides that layout changes (copies, theme, shadows, placements, scales),
//! then writes the clocks and submits the compute dispatches (place, FK, instances). `instances` is
//! what `DrawData::gpu_instances` takes. It draws what `build` draws of the figures: the
//! selected joint, compare's per-joint colours, capsules, a figure drawn as a body without its
//! bones; the ghosts and trails around them the CPU builds beside it (`Stage::build_overlays`).

use std::collections::HashMap;

use glam::{Mat4, Vec3};

use super::character::Character;
use super::look::{BoneStyle, Theme};
use super::{PosedFigures, Stage, StageOptions};
use crate::figure_rules::CONTACT_SHADOW_WITH_MAP;
use crate::gpu_fk::{
    FigureLayout, FigurePipeline, FkPipeline, GpuFigures, GpuFkError, GpuMotion, SkeletonId,
    fk_data::{
        CLOCK_LOOP, CLOCK_NEAREST, CLOCK_STILL, Clock, FIGURE_BONES, FIGURE_CAPSULES,
        FIGURE_JOINTS, PointLook,
    },
};
use crate::motion_file::ChannelValues;
use crate::pose::{Sampling, TranslationMode, Wrap};
use crate::render::{BodyDraw, BodyWorlds, Gpu};

/// What the figure layout was made from; a change lays the figures out again.
#[derive(Clone, Debug, PartialEq)]
struct LayoutKey {
    copies: usize,
    theme: Theme,
    shadows: bool,
    bones: BoneStyle,
    show_bones: bool,
    show_joints: bool,
    selected: Option<(usize, usize)>,
    characters: Vec<CharacterKey>,
    floor: f32,
    /// Where the moment drawn stands off its place (a strobe's last moment).
    shift: Vec3,
    only: Option<usize>,
}

/// What a character's figures are laid out from: display_from_file, placement and its
/// joints' own colours.
type CharacterKey = (Mat4, Vec3, Option<Vec<[u8; 4]>>);

/// One frame for `GpuStage::update` to pose.
#[derive(Clone, Copy)]
pub struct GpuFrame<'a> {
    pub seconds: f64,
    /// Where the moment stands off the figures' places (a strobe's last moment).
    pub shift: Vec3,
    pub options: &'a StageOptions,
    /// Only this character's figures (compare's two views pose one each).
    pub only: Option<usize>,
    /// The clip_from_world the frame is drawn with: figures wholly out of it write no
    /// instances (`None` draws every one).
    pub view: Option<Mat4>,
}

impl<'a> GpuFrame<'a> {
    /// Every figure at `seconds`, unshifted, none culled.
    pub fn at(seconds: f64, options: &'a StageOptions) -> GpuFrame<'a> {
        GpuFrame {
            seconds,
            shift: Vec3::ZERO,
            options,
            only: None,
            view: None,
        }
    }
}

/// What one upload of a character's motion and rig was made from.
type UploadKey = (u64, TranslationMode);

fn upload_key(character: &Character) -> UploadKey {
    (character.id, character.evaluator.translation_mode())
}

pub struct GpuStage {
    fk: FkPipeline,
    pipeline: FigurePipeline,
    motion: GpuMotion,
    /// Every character uploaded so far, under a translation mode, and its skeleton in the
    /// tables: a character that comes back (a library tile shown again) is not uploaded again.
    uploaded: HashMap<UploadKey, SkeletonId>,
    /// The page size the tables were made with, to start over with.
    page_values: usize,
    /// The characters of the stage last synced, in its order, and each one's skeleton.
    synced: Vec<UploadKey>,
    skeletons: Vec<SkeletonId>,
    figures: GpuFigures,
    layout: Option<LayoutKey>,
    /// This frame's clock per character, kept to reuse its allocation.
    clocks: Vec<Clock>,
    /// Per figure of the layout: its character, where its points start in FK's output and
    /// where it stands, for the bodies drawn from it.
    body_figures: Vec<BodyFigure>,
}

#[derive(Clone, Copy, Debug)]
struct BodyFigure {
    character: usize,
    first_world: u32,
    display: [[f32; 4]; 3],
}

/// How far a figure's shadow may fall from it, in figure heights (the key light is at least
/// about 40° up, so a shadow is at most about 1.2 heights long): a figure this close to the
/// view is drawn, and casts its shadow into it, though it is itself outside.
const SHADOW_REACH: f32 = 1.25;

impl GpuStage {
    /// Uploads the motions and rigs of `stage`'s characters.
    pub fn new(gpu: &Gpu, stage: &Stage) -> Result<GpuStage, GpuFkError> {
        GpuStage::with_page_values(gpu, stage, usize::MAX)
    }

    /// The same with pages of at most `page_values` motion values (the GPU's binding limit
    /// caps it): the tests draw from many pages with it.
    #[doc(hidden)]
    pub fn with_page_values(
        gpu: &Gpu,
        stage: &Stage,
        page_values: usize,
    ) -> Result<GpuStage, GpuFkError> {
        let mut gpu_stage = GpuStage {
            fk: FkPipeline::new(gpu)?,
            pipeline: FigurePipeline::new(gpu)?,
            motion: GpuMotion::empty(gpu, page_values),
            uploaded: HashMap::new(),
            page_values,
            synced: Vec::new(),
            skeletons: Vec::new(),
            figures: GpuFigures::new(&gpu.device),
            layout: None,
            clocks: Vec::new(),
            body_figures: Vec::new(),
        };
        gpu_stage.sync(gpu, stage)?;
        Ok(gpu_stage)
    }

    /// Follows `stage`'s characters (`update` calls it): uploads those not on the GPU yet,
    /// after what is there. A character's channel values go up as they are; one whose values
    /// were let go (a library tile) goes up as its evaluator's rotations and translations.
    fn sync(&mut self, gpu: &Gpu, stage: &Stage) -> Result<(), GpuFkError> {
        let unchanged = self.synced.len() == stage.characters.len()
            && self
                .synced
                .iter()
                .zip(&stage.characters)
                .all(|(key, character)| *key == upload_key(character));
        if unchanged {
            return Ok(());
        }
        self.synced.clear();
        self.skeletons.clear();
        self.layout = None;
        if !self.uploaded.is_empty()
            && !stage
                .characters
                .iter()
                .any(|character| self.uploaded.contains_key(&upload_key(character)))
        {
            // Nothing held is shown any more (another translation mode, every file reloaded):
            // start over rather than keep it all beside what comes.
            self.motion = GpuMotion::empty(gpu, self.page_values);
            self.uploaded.clear();
        }
        let mut tables = self.motion.next_tables();
        let mut added = Vec::new();
        for character in &stage.characters {
            let key = upload_key(character);
            let skeleton = match self.uploaded.get(&key) {
                Some(&skeleton) => skeleton,
                None => {
                    let evaluator = &character.evaluator;
                    let skeleton = if character.file.values == ChannelValues::LetGo {
                        tables.add_evaluated(evaluator)?
                    } else {
                        let slot = tables.add_motion(character.file.bvh.motion())?;
                        tables.add_skeleton(evaluator.rig(), evaluator.translation_mode(), slot)?
                    };
                    added.push((key, skeleton));
                    skeleton
                }
            };
            self.synced.push(key);
            self.skeletons.push(skeleton);
        }
        self.motion.append(gpu, &tables)?;
        self.uploaded.extend(added);
        Ok(())
    }

    /// Bytes of motion and rig tables on the GPU.
    pub fn uploaded_bytes(&self) -> u64 {
        self.motion.bytes()
    }

    /// Pages the motion values take on the GPU (one FK dispatch each).
    pub fn page_count(&self) -> usize {
        self.motion.page_count()
    }

    /// Writes this frame's clocks and records into `encoder` the pass that poses every
    /// figure at `seconds` and writes its instances: record the frame that draws
    /// `instances` after it. `view`: the clip_from_world the frame is drawn with, so that
    /// figures out of it write none (`None` draws every one).
    pub fn update(
        &mut self,
        gpu: &Gpu,
        stage: &Stage,
        frame: &GpuFrame,
        encoder: &mut wgpu::CommandEncoder,
    ) -> Result<(), GpuFkError> {
        let GpuFrame {
            seconds,
            shift,
            options,
            only,
            view,
        } = *frame;
        // As `gpu_fk::evaluate`: nothing is uploaded to a lost device.
        if gpu.is_lost() {
            return Err(GpuFkError::DeviceLost);
        }
        if let Err(error) = self.sync(gpu, stage) {
            // Half-synced: start again from nothing next time.
            self.synced.clear();
            return Err(error);
        }
        let copies = options.copies.max(1);
        let key = LayoutKey {
            copies,
            theme: options.look.theme,
            shadows: options.look.shadows,
            bones: options.look.bones,
            show_bones: options.show_bones,
            show_joints: options.show_joints,
            selected: options.selected,
            characters: stage
                .characters
                .iter()
                .map(|c| (c.display_from_file, c.placement, c.joint_colors.clone()))
                .collect(),
            floor: stage.floor_height(),
            shift,
            only,
        };
        if self.layout.as_ref() != Some(&key) {
            self.lay_out(gpu, stage, &key, options)?;
            self.layout = Some(key);
        }
        self.clocks.clear();
        self.clocks.extend(
            stage
                .characters
                .iter()
                .map(|character| clock(character, seconds, options)),
        );
        self.figures.set_clocks(gpu, &self.clocks);
        self.figures.set_cull(gpu, view);
        self.figures.record(encoder, &self.fk, &self.pipeline);
        Ok(())
    }

    fn lay_out(
        &mut self,
        gpu: &Gpu,
        stage: &Stage,
        key: &LayoutKey,
        options: &StageOptions,
    ) -> Result<(), GpuFkError> {
        let (copies, shift) = (key.copies, key.shift);
        let floor = stage.floor_height();
        let shadow_scale = if options.look.shadows {
            CONTACT_SHADOW_WITH_MAP
        } else {
            1.0
        };
        let mut looks: Vec<PointLook> = Vec::new();
        let mut figures = Vec::with_capacity(stage.characters.len() * copies);
        self.body_figures.clear();
        let mut first_world = 0u32;
        for (clock_index, (character, &skeleton)) in
            (0u32..).zip(stage.characters.iter().zip(&self.skeletons))
        {
            if key.only.is_some_and(|only| only != clock_index as usize) {
                continue;
            }
            let (rig, colors) = (
                character.evaluator.rig(),
                character.colors_in(options.look.theme),
            );
            let joint_colors = character.joint_colors.as_deref();
            let first_look = looks.len() as u32;
            character
                .style
                .point_looks(rig, &colors, joint_colors, None, &mut looks);
            // The selection shows on the first copy only, as `build` draws it: that copy
            // reads a second set of looks.
            let index = clock_index as usize;
            let selected_look = (options.selected)
                .filter(|(selected, _)| *selected == index)
                .map(|(_, point)| {
                    let first = looks.len() as u32;
                    character.style.point_looks(
                        rig,
                        &colors,
                        joint_colors,
                        Some(point),
                        &mut looks,
                    );
                    first
                });
            let as_body = character.draws_as_body(options.look.bones);
            let mut flags = 0;
            if options.show_bones && !as_body {
                flags |= FIGURE_BONES;
            }
            if options.show_joints && !as_body {
                flags |= FIGURE_JOINTS;
            }
            if options.look.bones != BoneStyle::Octahedron {
                flags |= FIGURE_CAPSULES;
            }
            let thickest = looks[first_look as usize..]
                .iter()
                .map(|look| look.bone_radius.max(look.joint_radius))
                .fold(0.0f32, f32::max);
            let cull_margin = thickest + character.figure_size.y * SHADOW_REACH;
            let evaluator = &character.evaluator;
            let frames_per_clip = evaluator.duration() / evaluator.frame_time();
            for copy in 0..copies {
                let (offset, fraction) = Stage::copy_placement(character, copy, copies);
                let display = Mat4::from_translation(character.placement + offset + shift)
                    * character.display_from_file;
                let rows = display.transpose();
                self.body_figures.push(BodyFigure {
                    character: clock_index as usize,
                    first_world,
                    display: [
                        rows.x_axis.to_array(),
                        rows.y_axis.to_array(),
                        rows.z_axis.to_array(),
                    ],
                });
                first_world += character.evaluator.rig().point_count() as u32;
                figures.push(FigureLayout {
                    skeleton,
                    rows: [
                        rows.x_axis.to_array(),
                        rows.y_axis.to_array(),
                        rows.z_axis.to_array(),
                    ],
                    first_look: match selected_look {
                        Some(selected) if copy == 0 => selected,
                        _ => first_look,
                    },
                    floor,
                    figure_height: character.figure_size.y,
                    shadow_scale,
                    clock: clock_index,
                    copy_frames: (fraction * frames_per_clip) as f32,
                    cull_margin,
                    flags,
                });
            }
        }
        self.figures.set_figures(
            gpu,
            &self.fk,
            &self.pipeline,
            &self.motion,
            &figures,
            &looks,
        )
    }

    /// What the last `update` posed, for `draw_data`: the instances it wrote (each figure's
    /// as its layout says: none where it is drawn as a body) and its bodies.
    pub fn posed<'a>(&'a self, stage: &'a Stage, options: &StageOptions) -> PosedFigures<'a> {
        PosedFigures::Gpu {
            instances: self.figures.instances(),
            bodies: self.bodies(stage, options),
        }
    }

    /// The bodies of the figures the last `update` posed: skinned from FK's world matrices
    /// where it wrote them.
    fn bodies<'a>(&'a self, stage: &'a Stage, options: &StageOptions) -> Vec<BodyDraw<'a>> {
        (self.body_figures.iter())
            .filter_map(|figure| {
                let character = stage.characters.get(figure.character)?;
                if !character.draws_as_body(options.look.bones) {
                    return None;
                }
                let body = character.body();
                let color = body.color(character.colors_in(options.look.theme).bone);
                Some(body.draw(figure.display, BodyWorlds::OnGpu(figure.first_world), color))
            })
            .collect()
    }

    /// Bones and joints the last pass submitted wrote: those of the figures in view
    /// (`GpuFigures::read_drawn`; waits for the GPU).
    pub fn drawn_counts(&self, gpu: &Gpu) -> Result<[u32; 2], GpuFkError> {
        self.figures.read_drawn(gpu)
    }

    /// Figures laid out by the last `update`.
    pub fn figure_count(&self) -> usize {
        self.figures.figure_count()
    }
}

/// Where `character` is in its clip at `seconds`, in frames, for the GPU's `place` kernel,
/// which adds each copy's lead and then wraps or clamps and blends as
/// `FramePosition::at_time` and `sampled` do. The CPU works in f64 and sends the result
/// wrapped into the clip (or, held at its ends, limited to just past them), so that f32 holds
/// it to a small fraction of a frame.
fn clock(character: &Character, seconds: f64, options: &StageOptions) -> Clock {
    let evaluator = &character.evaluator;
    let mut flags = 0;
    if options.wrap == Wrap::Loop {
        flags |= CLOCK_LOOP;
    }
    if options.sampling == Sampling::Nearest {
        flags |= CLOCK_NEAREST;
    }
    let time = seconds - character.time_offset;
    if !time.is_finite() {
        return Clock {
            frames: 0.0,
            flags: flags | CLOCK_STILL,
        };
    }
    let last = evaluator.frame_count().saturating_sub(1).max(1) as f64;
    let frames = time / evaluator.frame_time();
    let frames = match options.wrap {
        Wrap::Loop => frames.rem_euclid(last),
        // A copy leads by less than a clip: beyond these limits the sum clamps the same.
        Wrap::Clamp => frames.clamp(-(last + 2.0), last),
    };
    Clock {
        frames: frames as f32,
        flags,
    }
}
