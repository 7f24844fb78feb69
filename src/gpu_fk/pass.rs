//! The FK compute pass: a pipeline made once per device, and `evaluate`, which runs it for a
//! list of characters and reads their world transforms back.
//!
//! `evaluate` makes its character and output buffers per call: it serves readback (`kinema
//! positions --fk gpu`, the tests), where the copy back dominates. A drawing path keeps its
//! output on the GPU and builds instances from it instead.

use wgpu::util::DeviceExt;

use super::GpuFkError;
use super::fk_data::{FkCharacter, WorldTransform};
use super::motion_buffers::{GpuMotion, check_binding_size};
use super::tables::SkeletonId;
use crate::pose::FramePosition;
use crate::render::Gpu;

/// Invocations per workgroup; keep in sync with `@workgroup_size` in gpu_fk/fk.wgsl.
pub(super) const WORKGROUP_SIZE: u32 = 64;

/// One character to pose: a skeleton of the uploaded tables at a frame position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CharacterAt {
    pub skeleton: SkeletonId,
    pub at: FramePosition,
}

/// The compiled shader and its bind group layout; immutable once made.
pub struct FkPipeline {
    pub(super) layout: wgpu::BindGroupLayout,
    pub(super) pipeline: wgpu::ComputePipeline,
}

/// Storage buffers the pass binds at once (motion values, skeletons, points, characters,
/// output): more than the 4 that downlevel (GL, WebGL) adapters may offer.
const STORAGE_BUFFERS: u32 = 5;

impl FkPipeline {
    /// The pipeline on `gpu`, or why this adapter cannot run it (then FK stays on the CPU).
    pub fn new(gpu: &Gpu) -> Result<FkPipeline, GpuFkError> {
        super::compute::check_adapter(gpu, STORAGE_BUFFERS)?;
        Ok(FkPipeline::on_device(&gpu.device))
    }

    fn on_device(device: &wgpu::Device) -> FkPipeline {
        let layout = super::compute::layout(
            device,
            "fk",
            &[(0, true), (1, true), (2, true), (3, true), (4, false)],
            &[5],
        );
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("fk.wgsl"),
            source: wgpu::ShaderSource::Wgsl(super::fk_shaders::FK.source.as_str().into()),
        });
        let pipeline = super::compute::pipeline(device, &module, &layout, "evaluate");
        FkPipeline { layout, pipeline }
    }

    /// A bind group per page of `motion`'s values, each with `characters` and `output`:
    /// FK dispatches once with each, and each dispatch poses the characters of its page.
    pub(super) fn page_groups(
        &self,
        device: &wgpu::Device,
        motion: &GpuMotion,
        characters: wgpu::BindingResource<'_>,
        output: wgpu::BindingResource<'_>,
    ) -> Vec<wgpu::BindGroup> {
        motion
            .pages
            .iter()
            .map(|page| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("fk page"),
                    layout: &self.layout,
                    entries: &[
                        entry(0, &page.values),
                        entry(1, &motion.skeletons),
                        entry(2, &motion.points),
                        wgpu::BindGroupEntry {
                            binding: 3,
                            resource: characters.clone(),
                        },
                        wgpu::BindGroupEntry {
                            binding: 4,
                            resource: output.clone(),
                        },
                        entry(5, &page.number),
                    ],
                })
            })
            .collect()
    }
}

/// World transforms of every point of every character, in the order they were asked for.
#[derive(Clone, Debug, Default)]
pub struct Evaluated {
    transforms: Vec<WorldTransform>,
    /// Where each character's points start in `transforms`, and one past the last.
    starts: Vec<usize>,
}

impl Evaluated {
    pub fn character_count(&self) -> usize {
        self.starts.len().saturating_sub(1)
    }

    /// Character `index`'s points: joints, then End Sites, in `Rig` order.
    pub fn character(&self, index: usize) -> &[WorldTransform] {
        &self.transforms[self.starts[index]..self.starts[index + 1]]
    }
}

/// Poses `characters` on the GPU and reads the result back.
pub fn evaluate(
    gpu: &Gpu,
    pipeline: &FkPipeline,
    motion: &GpuMotion,
    characters: &[CharacterAt],
) -> Result<Evaluated, GpuFkError> {
    // A lost device is not asked: wgpu's buffer helpers panic on one.
    if gpu.is_lost() {
        return Err(GpuFkError::DeviceLost);
    }
    let mut starts = Vec::with_capacity(characters.len() + 1);
    let mut rows = Vec::with_capacity(characters.len());
    let mut total_points = 0usize;
    for (index, character) in characters.iter().enumerate() {
        let skeleton = character.skeleton.0 as usize;
        let (Some(&points), Some(&frames)) = (
            motion.point_counts.get(skeleton),
            motion.frame_counts.get(skeleton),
        ) else {
            return Err(GpuFkError::UnknownSkeleton {
                skeleton: character.skeleton.0,
            });
        };
        // Out-of-range frames would read another motion's values: refuse them here.
        let last = frames.saturating_sub(1) as usize;
        if character.at.frame > last || character.at.next > last {
            return Err(GpuFkError::FrameOutOfRange {
                character: index,
                frame: character.at.frame.max(character.at.next),
                frame_count: frames as usize,
            });
        }
        starts.push(total_points);
        rows.push(FkCharacter {
            skeleton: character.skeleton.0,
            frame: character.at.frame as u32,
            next: character.at.next as u32,
            blend: character.at.blend,
            first_output: u32::try_from(total_points).map_err(|_| GpuFkError::TooManyPoints {
                points: total_points,
            })?,
        });
        total_points += points as usize;
    }
    starts.push(total_points);
    if characters.is_empty() || total_points == 0 {
        return Ok(Evaluated {
            transforms: vec![WorldTransform::default(); total_points],
            starts,
        });
    }
    let workgroups = (characters.len() as u64).div_ceil(u64::from(WORKGROUP_SIZE));
    let max_workgroups = gpu.device.limits().max_compute_workgroups_per_dimension;
    if workgroups > u64::from(max_workgroups) {
        return Err(GpuFkError::TooManyCharacters {
            characters: characters.len(),
            limit: max_workgroups as usize * WORKGROUP_SIZE as usize,
        });
    }
    let output_bytes = (total_points * size_of::<WorldTransform>()) as u64;
    check_binding_size(gpu, "fk output", output_bytes)?;
    check_binding_size(gpu, "fk characters", size_of_val(&rows[..]) as u64)?;

    let device = &gpu.device;
    let character_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("fk characters"),
        contents: bytemuck::cast_slice(&rows),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("fk world_from_point"),
        size: output_bytes,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let groups = pipeline.page_groups(
        device,
        motion,
        character_buffer.as_entire_binding(),
        output.as_entire_binding(),
    );
    let mut encoder =
        device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("fk") });
    {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("fk"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&pipeline.pipeline);
        for group in &groups {
            pass.set_bind_group(0, group, &[]);
            pass.dispatch_workgroups(workgroups as u32, 1, 1);
        }
    }
    let bytes = super::compute::read_back(gpu, encoder, &output, output_bytes)?;
    // Copies whatever the bytes' alignment: it need not suit `WorldTransform`.
    let transforms = bytemuck::pod_collect_to_vec(&bytes);
    Ok(Evaluated { transforms, starts })
}

fn entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: buffer.as_entire_binding(),
    }
}
