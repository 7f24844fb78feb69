//! The stage's figures posed and turned into instances on the GPU (`--fk gpu`): the same
//! figures `build` makes on the CPU — every copy of every character, each at its own time,
//! standing where `copy_placement` puts it, sized and coloured by its `SkeletonStyle` — but
//! the CPU only writes each figure's frame position per frame.
//!
//! How it works: `GpuStage::new` uploads every character's motion and rig once
//! (`gpu_fk::MotionTables`, under the character's translation mode). `update` lays the
//! figures out (`gpu_fk::GpuFigures::set_figures`: display transforms, point looks, floor)
//! only when what decides that layout changes (copies, theme, shadows, placements, scales),
//! then writes the frame positions and submits the two compute dispatches. `instances` is
//! what `DrawData::gpu_instances` takes. What the GPU path does not draw (a selection,
//! per-joint colours, capsule bones, ghosts, trails) is refused by `unsupported`.

use glam::{Mat4, Vec3};

use super::look::{BoneStyle, Theme};
use super::{CONTACT_SHADOW_WITH_MAP, Stage, StageOptions};
use crate::gpu_fk::{
    FigureLayout, FigurePipeline, FkPipeline, GpuFigures, GpuFkError, GpuMotion, MotionTables,
    SkeletonId, gpu_data::PointLook,
};
use crate::render::{Gpu, GpuInstances};

/// What the figure layout was made from; a change lays the figures out again.
#[derive(Clone, Debug, PartialEq)]
struct LayoutKey {
    copies: usize,
    theme: Theme,
    shadows: bool,
    /// Per character: display_from_file and placement.
    characters: Vec<(Mat4, Vec3)>,
    floor: f32,
}

pub struct GpuStage {
    fk: FkPipeline,
    pipeline: FigurePipeline,
    motion: GpuMotion,
    /// Per character, its skeleton in the tables.
    skeletons: Vec<SkeletonId>,
    figures: GpuFigures,
    layout: Option<LayoutKey>,
}

/// Why `options` cannot be drawn by the GPU path, if they cannot.
pub fn unsupported(stage: &Stage, options: &StageOptions) -> Option<&'static str> {
    if options.look.bones != BoneStyle::Octahedron {
        Some("capsule bones")
    } else if options.selected.is_some() {
        Some("a selected joint")
    } else if options.onion.is_some() {
        Some("an onion skin")
    } else if options.trails.is_some() {
        Some("trails")
    } else if stage.characters.iter().any(|c| c.joint_colors.is_some()) {
        Some("per-joint colours")
    } else {
        None
    }
}

impl GpuStage {
    /// Uploads the motions and rigs of `stage`'s characters.
    pub fn new(gpu: &Gpu, stage: &Stage) -> Result<GpuStage, GpuFkError> {
        let fk = FkPipeline::new(gpu)?;
        let pipeline = FigurePipeline::new(gpu)?;
        let mut tables = MotionTables::new();
        let mut skeletons = Vec::with_capacity(stage.characters.len());
        for character in &stage.characters {
            let slot = tables.add_motion(character.file.bvh.motion())?;
            let evaluator = &character.evaluator;
            skeletons.push(tables.add_skeleton(
                evaluator.rig(),
                evaluator.translation_mode(),
                slot,
            )?);
        }
        Ok(GpuStage {
            fk,
            pipeline,
            motion: GpuMotion::upload(gpu, &tables)?,
            skeletons,
            figures: GpuFigures::new(&gpu.device),
            layout: None,
        })
    }

    /// Poses every figure at `seconds` on the GPU and writes its instances (submitted; the
    /// frame drawn next sees them).
    pub fn update(
        &mut self,
        gpu: &Gpu,
        stage: &Stage,
        seconds: f64,
        options: &StageOptions,
    ) -> Result<(), GpuFkError> {
        let copies = options.copies.max(1);
        let key = LayoutKey {
            copies,
            theme: options.look.theme,
            shadows: options.look.shadows,
            characters: stage
                .characters
                .iter()
                .map(|c| (c.display_from_file, c.placement))
                .collect(),
            floor: stage.floor_height(),
        };
        if self.layout.as_ref() != Some(&key) {
            self.lay_out(gpu, stage, options, copies)?;
            self.layout = Some(key);
        }
        let positions = stage.characters.iter().flat_map(|character| {
            let evaluator = &character.evaluator;
            let duration = evaluator.duration();
            (0..copies).map(move |copy| {
                let (_, fraction) = Stage::copy_placement(character, copy, copies);
                let time = seconds - character.time_offset + fraction * duration;
                evaluator
                    .frame_position(time, options.wrap)
                    .sampled(options.sampling)
            })
        });
        self.figures.set_times(gpu, positions)?;
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("gpu figures"),
            });
        self.figures.record(&mut encoder, &self.fk, &self.pipeline);
        gpu.queue.submit([encoder.finish()]);
        Ok(())
    }

    fn lay_out(
        &mut self,
        gpu: &Gpu,
        stage: &Stage,
        options: &StageOptions,
        copies: usize,
    ) -> Result<(), GpuFkError> {
        let floor = stage.floor_height();
        let shadow_scale = if options.look.shadows {
            CONTACT_SHADOW_WITH_MAP
        } else {
            1.0
        };
        let mut looks: Vec<PointLook> = Vec::new();
        let mut figures = Vec::with_capacity(stage.characters.len() * copies);
        for (character, &skeleton) in stage.characters.iter().zip(&self.skeletons) {
            let first_look = looks.len() as u32;
            looks.extend(character.style.point_looks(
                character.evaluator.rig(),
                &character.colors_in(options.look.theme),
            ));
            for copy in 0..copies {
                let (offset, _) = Stage::copy_placement(character, copy, copies);
                let display = Mat4::from_translation(character.placement + offset)
                    * character.display_from_file;
                let rows = display.transpose();
                figures.push(FigureLayout {
                    skeleton,
                    rows: [
                        rows.x_axis.to_array(),
                        rows.y_axis.to_array(),
                        rows.z_axis.to_array(),
                    ],
                    first_look,
                    floor,
                    figure_height: character.figure_size.y,
                    shadow_scale,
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

    /// The instances the last `update` wrote, for `DrawData::gpu_instances`.
    pub fn instances(&self, options: &StageOptions) -> GpuInstances<'_> {
        self.figures
            .instances(options.show_bones, options.show_joints)
    }

    /// Figures laid out by the last `update`.
    pub fn figure_count(&self) -> usize {
        self.figures.figure_count()
    }
}
