//! Drawing from GPU FK: the FK pass and a second kernel (gpu_fk/fk_draw.wgsl) that turns its
//! world transforms into bone and joint `MeshInstance`s and contact shadows, in buffers the
//! renderer draws from directly (`render::GpuInstances`). Nothing is read back.
//!
//! `GpuFigures` keeps every buffer between frames: `set_figures` lays the figures out (which
//! skeleton, where each stands, its instance slots) when they change, growing buffers only
//! when they need more room; per frame `set_clocks` writes one `Clock` per character (where it
//! is in its clip, in frames) with `queue.write_buffer`, and `record` dispatches the three
//! kernels: `place` (each figure's frames and blend, from its character's clock and its copy's
//! lead), FK, and `instances`.
//! A figure wholly outside the frame's view (`set_cull`) writes no instances and a contact
//! shadow of no size; the others' joints and bones are packed as they are written (roots and
//! bones too short to draw have none) and counted on the GPU, and the renderer draws them with
//! indirect draws that read those counts.

use std::num::NonZeroU64;

use wgpu::util::DeviceExt;

use std::mem::offset_of;

use super::GpuFkError;
use super::fk_data::{
    Clock, Cull, DrawFigure, Drawn, FIGURE_CAPSULES, FigureClock, FkCharacter, PointLook,
    WorldTransform,
};
use super::motion_buffers::{GpuMotion, check_binding_size};
use super::pass::{FkPipeline, WORKGROUP_SIZE};
use super::tables::SkeletonId;
use crate::render::gpu_data::FloorInstance;
use crate::render::{Gpu, GpuInstances, InstanceCount, MeshInstance, unmapped_buffer};

/// The instance kernel, made once per device.
pub struct FigurePipeline {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
    /// `place`: clocks to the frames FK blends.
    place_layout: wgpu::BindGroupLayout,
    place: wgpu::ComputePipeline,
}

/// Storage buffers the instance kernel binds at once.
const STORAGE_BUFFERS: u32 = 8;

impl FigurePipeline {
    /// The pipeline on `gpu`, or why this adapter cannot run it (`FkPipeline::new` checks
    /// compute support).
    pub fn new(gpu: &Gpu) -> Result<FigurePipeline, GpuFkError> {
        super::compute::check_adapter(gpu, STORAGE_BUFFERS)?;
        Ok(FigurePipeline::on_device(&gpu.device))
    }

    fn on_device(device: &wgpu::Device) -> FigurePipeline {
        let layout = super::compute::layout(
            device,
            "fk draw",
            &[
                (0, true),
                (1, true),
                (2, true),
                (3, true),
                (4, false),
                (5, false),
                (6, false),
                (10, false),
            ],
            &[11],
        );
        let place_layout = super::compute::storage_layout(
            device,
            "fk place",
            &[(7, true), (8, true), (9, false), (10, false)],
        );
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("fk_draw.wgsl"),
            source: wgpu::ShaderSource::Wgsl(super::fk_shaders::FK_DRAW.source.as_str().into()),
        });
        FigurePipeline {
            pipeline: super::compute::pipeline(device, &module, &layout, "instances"),
            place: super::compute::pipeline(device, &module, &place_layout, "place"),
            layout,
            place_layout,
        }
    }
}

/// One figure to draw: a skeleton of the uploaded tables, where it stands and how it looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureLayout {
    pub skeleton: SkeletonId,
    /// Display from file with the figure's placement, as rows (translation in `w`).
    pub rows: [[f32; 4]; 3],
    /// Its skeleton's first row in the `PointLook` table given with it.
    pub first_look: u32,
    pub floor: f32,
    pub figure_height: f32,
    pub shadow_scale: f32,
    /// Which clock (of those `set_clocks` writes) it runs on, and how many frames ahead.
    pub clock: u32,
    pub copy_frames: f32,
    /// How far outside the view its box may be and it still shows (`DrawFigure::cull_margin`).
    pub cull_margin: f32,
    /// What it draws (`DrawFigure::flags`).
    pub flags: u32,
}

/// A buffer that grows (doubling) when asked for more than it holds.
struct Grown {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: wgpu::Buffer,
}

impl Grown {
    fn new(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages) -> Grown {
        Grown {
            label,
            usage,
            buffer: unmapped_buffer(device, label, 256, usage),
        }
    }

    /// Room for `bytes` (the buffer starts at 256: empty bindings are not allowed).
    fn reserve(&mut self, gpu: &Gpu, bytes: u64) -> Result<(), GpuFkError> {
        check_binding_size(gpu, self.label, bytes)?;
        if bytes <= self.buffer.size() {
            return Ok(());
        }
        let size = super::motion_buffers::grown_size(gpu, self.buffer.size(), bytes);
        self.buffer = unmapped_buffer(&gpu.device, self.label, size, self.usage);
        Ok(())
    }

    /// The first `bytes` (at least 4) as a binding.
    fn binding(&self, binding: u32, bytes: u64) -> wgpu::BindGroupEntry<'_> {
        wgpu::BindGroupEntry {
            binding,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: &self.buffer,
                offset: 0,
                size: NonZeroU64::new(bytes.max(4)),
            }),
        }
    }
}

/// Every buffer of a set of figures, kept from frame to frame.
pub struct GpuFigures {
    figure_clocks: Grown,
    clocks: Grown,
    characters: Grown,
    world: Grown,
    figures: Grown,
    looks: Grown,
    bones: Grown,
    joints: Grown,
    shadows: Grown,
    /// How many bones and joints `instances` wrote this frame (two u32s): the indirect
    /// draws' counts.
    drawn: wgpu::Buffer,
    /// The view figures are culled against (`Cull`), and what it holds (written only when
    /// the view changes).
    cull: wgpu::Buffer,
    cull_written: Cull,
    figure_count: usize,
    clock_count: usize,
    joint_count: u32,
    bind_groups: Option<FigureGroups>,
}

/// The bind groups of a layout: place, FK (one per page of motion values) and instances.
struct FigureGroups {
    place: wgpu::BindGroup,
    fk_pages: Vec<wgpu::BindGroup>,
    draw: wgpu::BindGroup,
}

impl GpuFigures {
    pub fn new(device: &wgpu::Device) -> GpuFigures {
        use wgpu::BufferUsages as U;
        let drawn = U::STORAGE | U::VERTEX;
        GpuFigures {
            figure_clocks: Grown::new(device, "fk figure clocks", U::STORAGE | U::COPY_DST),
            clocks: Grown::new(device, "fk clocks", U::STORAGE | U::COPY_DST),
            characters: Grown::new(device, "fk draw characters", U::STORAGE),
            world: Grown::new(device, "fk draw world_from_point", U::STORAGE),
            figures: Grown::new(device, "fk draw figures", U::STORAGE | U::COPY_DST),
            looks: Grown::new(device, "fk draw point looks", U::STORAGE | U::COPY_DST),
            bones: Grown::new(device, "gpu bone instances", drawn),
            joints: Grown::new(device, "gpu joint instances", drawn),
            shadows: Grown::new(device, "gpu contact shadows", drawn),
            drawn: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("gpu bones and joints drawn"),
                size: size_of::<Drawn>() as u64,
                usage: U::STORAGE | U::COPY_SRC | U::COPY_DST,
                mapped_at_creation: false,
            }),
            cull: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("fk draw cull"),
                contents: bytemuck::bytes_of(&Cull::default()),
                usage: U::UNIFORM | U::COPY_DST,
            }),
            cull_written: Cull::default(),
            figure_count: 0,
            clock_count: 0,
            joint_count: 0,
            bind_groups: None,
        }
    }

    /// Lays out `figures` (their point looks in `looks`) for `motion`'s skeletons. Call it
    /// when the figures change, not every frame.
    pub fn set_figures(
        &mut self,
        gpu: &Gpu,
        fk: &FkPipeline,
        pipeline: &FigurePipeline,
        motion: &GpuMotion,
        figures: &[FigureLayout],
        looks: &[PointLook],
    ) -> Result<(), GpuFkError> {
        let workgroups = (figures.len() as u64).div_ceil(u64::from(WORKGROUP_SIZE));
        let max_workgroups = gpu.device.limits().max_compute_workgroups_per_dimension;
        if workgroups > u64::from(max_workgroups) {
            return Err(GpuFkError::TooManyCharacters {
                characters: figures.len(),
                limit: max_workgroups as usize * WORKGROUP_SIZE as usize,
            });
        }
        let mut rows = Vec::with_capacity(figures.len());
        let mut table = Vec::with_capacity(figures.len());
        let mut clock_count = 0;
        let (mut points, mut joints) = (0u64, 0u64);
        for figure in figures {
            let skeleton = figure.skeleton.0 as usize;
            let (Some(&point_count), Some(&joint_count), Some(&frames)) = (
                motion.point_counts.get(skeleton),
                motion.joint_counts.get(skeleton),
                motion.frame_counts.get(skeleton),
            ) else {
                return Err(GpuFkError::UnknownSkeleton {
                    skeleton: figure.skeleton.0,
                });
            };
            let too_many = || GpuFkError::TooManyPoints {
                points: (points + u64::from(point_count)) as usize,
            };
            let first = u32::try_from(points).map_err(|_| too_many())?;
            u32::try_from(points + u64::from(point_count)).map_err(|_| too_many())?;
            rows.push(FigureClock {
                skeleton: figure.skeleton.0,
                first_output: first,
                clock: figure.clock,
                frame_count: frames,
                copy_frames: figure.copy_frames,
            });
            clock_count = clock_count.max(figure.clock as usize + 1);
            table.push(DrawFigure {
                rows: figure.rows,
                first_look: figure.first_look,
                joint_count,
                point_count,
                cull_margin: figure.cull_margin,
                floor: figure.floor,
                figure_height: figure.figure_height,
                shadow_scale: figure.shadow_scale,
                flags: figure.flags,
            });
            points += u64::from(point_count);
            // Room for every joint's sphere, and for capsules a sphere at each bone's ends.
            joints += u64::from(joint_count);
            if figure.flags & FIGURE_CAPSULES != 0 {
                joints += 2 * u64::from(point_count);
            }
        }
        let instance = size_of::<MeshInstance>() as u64;
        let sizes = Sizes::of(figures.len() as u64, points, looks.len() as u64);
        let clock_bytes = (clock_count * size_of::<Clock>()) as u64;
        self.figure_clocks.reserve(gpu, sizes.figure_clocks)?;
        self.clocks.reserve(gpu, clock_bytes)?;
        self.characters.reserve(gpu, sizes.characters)?;
        self.world.reserve(gpu, sizes.world)?;
        self.figures.reserve(gpu, sizes.figures)?;
        self.looks.reserve(gpu, sizes.looks)?;
        self.bones.reserve(gpu, points * instance)?;
        self.joints.reserve(gpu, joints * instance)?;
        self.shadows.reserve(gpu, sizes.shadows)?;
        gpu.queue
            .write_buffer(&self.figure_clocks.buffer, 0, bytemuck::cast_slice(&rows));
        gpu.queue
            .write_buffer(&self.figures.buffer, 0, bytemuck::cast_slice(&table));
        gpu.queue
            .write_buffer(&self.looks.buffer, 0, bytemuck::cast_slice(looks));
        // Bindings are exactly as long as their tables: the kernels count figures with
        // `arrayLength`.
        let device = &gpu.device;
        let place_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("fk place"),
            layout: &pipeline.place_layout,
            entries: &[
                self.figure_clocks.binding(7, sizes.figure_clocks),
                self.clocks.binding(8, clock_bytes),
                self.characters.binding(9, sizes.characters),
                whole(10, &self.drawn),
            ],
        });
        let fk_groups = fk.page_groups(
            device,
            motion,
            self.characters.binding(3, sizes.characters).resource,
            self.world.binding(4, sizes.world).resource,
        );
        let draw_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("fk draw"),
            layout: &pipeline.layout,
            entries: &[
                self.world.binding(0, sizes.world),
                self.characters.binding(1, sizes.characters),
                self.figures.binding(2, sizes.figures),
                self.looks.binding(3, sizes.looks),
                self.bones.binding(4, points * instance),
                self.joints.binding(5, joints * instance),
                self.shadows.binding(6, sizes.shadows),
                whole(10, &self.drawn),
                whole(11, &self.cull),
            ],
        });
        self.bind_groups = (!figures.is_empty()).then_some(FigureGroups {
            place: place_group,
            fk_pages: fk_groups,
            draw: draw_group,
        });
        self.figure_count = figures.len();
        self.clock_count = clock_count;
        self.joint_count = joints as u32;
        Ok(())
    }

    /// How many figures `set_figures` laid out.
    pub fn figure_count(&self) -> usize {
        self.figure_count
    }

    /// Each clock this frame (`FigureLayout::clock` indexes them): the only upload per
    /// frame, one per character however many copies it has.
    pub fn set_clocks(&mut self, gpu: &Gpu, clocks: &[Clock]) {
        // A clock per character; figures of only some (one view of two) read the first few.
        debug_assert!(clocks.len() >= self.clock_count, "a clock per character");
        let clocks = &clocks[..clocks.len().min(self.clock_count)];
        if !clocks.is_empty() {
            gpu.queue
                .write_buffer(&self.clocks.buffer, 0, bytemuck::cast_slice(clocks));
        }
    }

    /// The view this frame is drawn with (`clip_from_world`): figures wholly outside it
    /// write no instances. `None` draws them all.
    pub fn set_cull(&mut self, gpu: &Gpu, clip_from_world: Option<glam::Mat4>) {
        let cull = Cull {
            clip_from_world: clip_from_world.unwrap_or_default().to_cols_array_2d(),
            enabled: u32::from(clip_from_world.is_some()),
            padding: [0; 3],
        };
        if cull != self.cull_written {
            gpu.queue
                .write_buffer(&self.cull, 0, bytemuck::bytes_of(&cull));
            self.cull_written = cull;
        }
    }

    /// Places, poses and writes the instances of every figure: three dispatches in turn.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        fk: &FkPipeline,
        pipeline: &FigurePipeline,
    ) {
        let Some(groups) = &self.bind_groups else {
            return;
        };
        let workgroups = (self.figure_count as u32).div_ceil(WORKGROUP_SIZE);
        // One pass (`place` zeroes the counts `instances` adds to): wgpu orders the dispatches with a barrier wherever a buffer goes from
        // written to read, as each one reads what the one before wrote.
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("fk place, pose, instances"),
            timestamp_writes: None,
        });
        let dispatches = std::iter::once((&pipeline.place, &groups.place))
            .chain(groups.fk_pages.iter().map(|group| (&fk.pipeline, group)))
            .chain(std::iter::once((&pipeline.pipeline, &groups.draw)));
        for (compute, group) in dispatches {
            pass.set_pipeline(compute);
            pass.set_bind_group(0, group, &[]);
            pass.dispatch_workgroups(workgroups, 1, 1);
        }
    }

    /// How many bones and joints the last submitted pass wrote (those of figures in view):
    /// read back and waited for, for tests and benchmarks, not per frame.
    pub fn read_drawn(&self, gpu: &Gpu) -> Result<[u32; 2], GpuFkError> {
        let encoder = gpu.device.create_command_encoder(&Default::default());
        let size = size_of::<Drawn>() as u64;
        let bytes = super::compute::read_back(gpu, encoder, &self.drawn, size)?;
        let drawn: Drawn = bytemuck::pod_read_unaligned(&bytes);
        Ok([drawn.bones, drawn.joints])
    }

    /// What the renderer draws: what each figure's flags let the kernel write.
    pub fn instances(&self) -> GpuInstances<'_> {
        GpuInstances {
            bones: &self.bones.buffer,
            bone_count: if self.figure_count > 0 {
                InstanceCount::OnGpu {
                    buffer: &self.drawn,
                    offset: offset_of!(Drawn, bones) as u64,
                }
            } else {
                InstanceCount::Known(0)
            },
            joints: &self.joints.buffer,
            joint_count: if self.figure_count > 0 && self.joint_count > 0 {
                InstanceCount::OnGpu {
                    buffer: &self.drawn,
                    offset: offset_of!(Drawn, joints) as u64,
                }
            } else {
                InstanceCount::Known(0)
            },
            shadows: &self.shadows.buffer,
            shadow_count: self.figure_count as u32,
            worlds: &self.world.buffer,
        }
    }
}

/// Bytes of each table for a layout.
struct Sizes {
    figure_clocks: u64,
    characters: u64,
    world: u64,
    figures: u64,
    looks: u64,
    shadows: u64,
}

impl Sizes {
    fn of(figures: u64, points: u64, looks: u64) -> Sizes {
        Sizes {
            figure_clocks: figures * size_of::<FigureClock>() as u64,
            characters: figures * size_of::<FkCharacter>() as u64,
            world: points * size_of::<WorldTransform>() as u64,
            figures: figures * size_of::<DrawFigure>() as u64,
            looks: looks * size_of::<PointLook>() as u64,
            shadows: figures * size_of::<FloorInstance>() as u64,
        }
    }
}

fn whole(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: buffer.as_entire_binding(),
    }
}
