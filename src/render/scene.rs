//! `SceneRenderer`: long-lived pipelines and meshes, immutable once made; `FrameBuffers`: the
//! GPU copy of one frame's draw data, reused from frame to frame.
//!
//! How it works: `prepare` uploads a `DrawData` (uniforms and instance lists) into a
//! `FrameBuffers`; `render` records the passes that draw it into any `&wgpu::TextureView` (a
//! window's surface, an egui texture, an offscreen image), through the same code. Every
//! skeleton is drawn in exactly two instanced draws (bones, joints) however many joints or
//! characters there are, plus one for the floor (grid and contact shadows), two for
//! translucent ghosts and one for lines. Instance buffers grow (doubling) when a frame needs
//! more room and are otherwise reused, so a frame creates no buffers.
//!
//! With a shadow map in the draw data, a depth-only pass from the key light draws the opaque
//! bones and joints again into the view's shadow texture first (see `shadow`); the colour
//! pass reads it through bind group 1. Every blended pass writes colour premultiplied by
//! alpha, so over a transparent background the image keeps true coverage (`offscreen` turns
//! it back into straight alpha for PNG).

use super::scene_shaders;
use crate::wgsl::Shader;
use glam::{Mat4, Vec4};

use super::body_draw::{BodyBuffers, BodyPipelines};
use super::buffers::{GpuMesh, GrowingBuffer};
use super::draw_data::{BoneMesh, DrawData, GpuInstances, InstanceCount};
use super::gpu_data::{
    FLOOR_CONTACT_SHADOW, FLOOR_GRID, FLOOR_SHADOW_ONLY, FloorInstance, LineVertex, MeshInstance,
    SceneUniforms, Vertex,
};
use super::mesh;
pub use super::pipelines::ShadowMaps;
use super::pipelines::{PipelineSpec, scene_layout, scene_pipeline};
use super::shadow::{ShadowMap, ShadowPass, ShadowTarget};

pub use super::pipelines::DEPTH_FORMAT;

/// Pipelines, meshes and layouts: made once per device and colour format, never changed.
pub struct SceneRenderer {
    color_format: wgpu::TextureFormat,
    sample_count: u32,
    scene_layout: wgpu::BindGroupLayout,
    mesh_pipeline: wgpu::RenderPipeline,
    ghost_pipeline: wgpu::RenderPipeline,
    floor_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    /// Depth only, from the key light, into a `FrameBuffers`' shadow texture; its bind
    /// group layout is the colour pass's group 1.
    shadow_pass: ShadowPass,
    bone_mesh: GpuMesh,
    cylinder_mesh: GpuMesh,
    /// Icospheres of 20, 80 and 320 triangles, by `SphereDetail`.
    joint_meshes: [GpuMesh; 3],
    bodies: BodyPipelines,
    /// `CompiledOut`: frames are drawn as if their draw data had no shadow map.
    shadow_maps: ShadowMaps,
}

/// One frame's draw data on the GPU. Each view (a window, an offscreen target, one of several
/// 3D views) keeps its own, so views never overwrite each other's frames.
pub struct FrameBuffers {
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// The view's shadow map (depth from the key light) and the bind group that reads it.
    shadow: ShadowTarget,
    bones: GrowingBuffer,
    joints: GrowingBuffer,
    ghost_bones: GrowingBuffer,
    ghost_joints: GrowingBuffer,
    floor: GrowingBuffer,
    lines: GrowingBuffer,
    /// `DrawIndexedIndirect` arguments of GPU-counted instances, at `INDIRECT_BONES`,
    /// `INDIRECT_JOINTS` and `INDIRECT_SHADOW_JOINTS` (the shadow map draws the coarsest
    /// sphere): the mesh's part written by `prepare`, the instance count copied from the
    /// GPU's counter by `render`.
    indirect: wgpu::Buffer,
    /// The index counts `indirect` holds, written only when they change.
    indirect_index_counts: Option<[u32; 3]>,
    bodies: BodyBuffers,
}

const INDIRECT_ARGS: u64 = std::mem::size_of::<wgpu::util::DrawIndexedIndirectArgs>() as u64;
const INDIRECT_BONES: u64 = 0;
const INDIRECT_JOINTS: u64 = INDIRECT_ARGS;
const INDIRECT_SHADOW_JOINTS: u64 = 2 * INDIRECT_ARGS;
/// Where `instance_count` is in the arguments.
const INSTANCE_COUNT_OFFSET: u64 = 4;

impl SceneRenderer {
    /// `sample_count` is 1 or 4 (see `Gpu::max_msaa_samples`).
    pub fn new(
        device: &wgpu::Device,
        color_format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> SceneRenderer {
        SceneRenderer::with_cache(
            device,
            None,
            color_format,
            sample_count,
            ShadowMaps::Sampled,
        )
    }

    /// As `new`, its pipelines made through `cache` (`pipeline_cache::DiskPipelineCache`).
    pub fn with_cache(
        device: &wgpu::Device,
        cache: Option<&wgpu::PipelineCache>,
        color_format: wgpu::TextureFormat,
        sample_count: u32,
        shadow_maps: ShadowMaps,
    ) -> SceneRenderer {
        let scene_layout = scene_layout(device);
        let shader = |shader: &Shader| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(shader.own.name),
                source: wgpu::ShaderSource::Wgsl(shader.source.as_str().into()),
            })
        };
        let skeleton_shader = shader(&scene_shaders::SKELETON);
        let mesh_buffers = [
            Some(Vertex::buffer_layout()),
            Some(MeshInstance::buffer_layout()),
        ];
        let shadow_pass = ShadowPass::new(
            device,
            cache,
            &scene_layout,
            &skeleton_shader,
            &mesh_buffers,
        );
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&scene_layout), Some(shadow_pass.layout())],
            immediate_size: 0,
        });
        let grid_shader = shader(&scene_shaders::GRID);
        let line_shader = shader(&scene_shaders::LINES);
        let blended = Some(wgpu::ColorTargetState {
            format: color_format,
            blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
            write_mask: wgpu::ColorWrites::ALL,
        });
        let pipeline = |label,
                        module: &wgpu::ShaderModule,
                        entry: (&'static str, &'static str),
                        buffers: &[Option<wgpu::VertexBufferLayout>],
                        primitive: wgpu::PrimitiveState,
                        depth_write: bool,
                        target: Option<wgpu::ColorTargetState>| {
            let spec = PipelineSpec {
                label,
                module,
                entry,
                buffers,
                primitive,
                depth_write,
                target,
                shadow_maps,
            };
            scene_pipeline(device, cache, &layout, sample_count, spec)
        };
        let back_faces_culled = wgpu::PrimitiveState {
            cull_mode: Some(wgpu::Face::Back),
            ..Default::default()
        };
        let mesh_pipeline = pipeline(
            "bones and joints",
            &skeleton_shader,
            ("vs_mesh", "fs_mesh"),
            &mesh_buffers,
            back_faces_culled,
            true,
            Some(color_format.into()),
        );
        // Ghosts are tested against the skeletons but write no depth, so that overlapping
        // ghosts all show and none hides the current pose.
        let ghost_pipeline = pipeline(
            "ghosts",
            &skeleton_shader,
            ("vs_mesh", "fs_mesh"),
            &mesh_buffers,
            back_faces_culled,
            false,
            blended.clone(),
        );
        // Tested against the skeletons, never hiding them.
        let floor_pipeline = pipeline(
            "floor",
            &grid_shader,
            ("vs_floor", "fs_floor"),
            &[Some(FloorInstance::buffer_layout())],
            wgpu::PrimitiveState::default(),
            false,
            blended.clone(),
        );
        let line_pipeline = pipeline(
            "lines",
            &line_shader,
            ("vs_line", "fs_line"),
            &[Some(LineVertex::buffer_layout())],
            wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::LineList,
                ..Default::default()
            },
            false,
            blended,
        );
        let bodies = BodyPipelines::new(
            device,
            cache,
            &scene_layout,
            &shadow_pass,
            sample_count,
            color_format,
            shadow_maps,
        );
        SceneRenderer {
            color_format,
            sample_count,
            bodies,
            scene_layout,
            mesh_pipeline,
            ghost_pipeline,
            floor_pipeline,
            line_pipeline,
            shadow_pass,
            bone_mesh: GpuMesh::new(device, "bone mesh", &mesh::bone()),
            cylinder_mesh: GpuMesh::new(device, "cylinder mesh", &mesh::cylinder()),
            joint_meshes: [0, 1, 2].map(|subdivisions| {
                GpuMesh::new(device, "joint mesh", &mesh::sphere(subdivisions))
            }),
            shadow_maps,
        }
    }

    /// `draw`'s shadow map, unless this renderer has shadow sampling compiled out.
    fn shadow_map<'d>(&self, draw: &'d DrawData) -> Option<&'d ShadowMap> {
        draw.shadow_map
            .as_ref()
            .filter(|_| self.shadow_maps == ShadowMaps::Sampled)
    }

    pub fn color_format(&self) -> wgpu::TextureFormat {
        self.color_format
    }

    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Buffers for one view's frames, sized small; they grow as frames need.
    pub fn frame_buffers(&self, device: &wgpu::Device) -> FrameBuffers {
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("scene uniforms"),
            size: std::mem::size_of::<SceneUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &self.scene_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        let mesh_bytes = 64 * std::mem::size_of::<MeshInstance>() as u64;
        FrameBuffers {
            uniforms,
            bind_group,
            // Made with the buffers, whether or not frames use it: the bind group must hold
            // a texture, and a view's frames toggle shadows without recreating anything.
            shadow: self.shadow_pass.target(device),
            bones: GrowingBuffer::new(device, "bone instances", mesh_bytes),
            joints: GrowingBuffer::new(device, "joint instances", mesh_bytes),
            ghost_bones: GrowingBuffer::new(device, "ghost bone instances", mesh_bytes),
            ghost_joints: GrowingBuffer::new(device, "ghost joint instances", mesh_bytes),
            floor: GrowingBuffer::new(
                device,
                "floor instances",
                16 * std::mem::size_of::<FloorInstance>() as u64,
            ),
            lines: GrowingBuffer::new(
                device,
                "line vertices",
                256 * std::mem::size_of::<LineVertex>() as u64,
            ),
            indirect: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("gpu instances indirect"),
                size: 3 * INDIRECT_ARGS,
                usage: wgpu::BufferUsages::INDIRECT | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            indirect_index_counts: None,
            bodies: BodyBuffers::new(device),
        }
    }

    /// Uploads `draw` into `buffers`.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        draw: &DrawData,
        buffers: &mut FrameBuffers,
    ) {
        let view = &draw.view;
        let floor = draw.floor;
        let (light_clip_from_world, shadow, shadow_bias) = match self.shadow_map(draw) {
            Some(map) => {
                let sampling = map.sampling(self.shadow_pass.map_size());
                let step = sampling.filter_step_uv;
                (
                    map.clip_from_world,
                    [1.0, map.floor_darkness, step.x, step.y],
                    [sampling.normal_offset, sampling.depth_bias, 0.0, 0.0],
                )
            }
            None => (Mat4::IDENTITY, [0.0; 4], [0.0; 4]),
        };
        let uniforms = SceneUniforms {
            clip_from_world: view.clip_from_world.to_cols_array_2d(),
            eye: view.eye.extend(1.0).to_array(),
            light_direction: view.light_direction.extend(0.0).to_array(),
            key_color: [0.85, 0.82, 0.76, 1.0],
            sky_color: [0.30, 0.33, 0.38, 1.0],
            ground_color: [0.09, 0.085, 0.08, 1.0],
            floor: [floor.height, floor.spacing, floor.fade_distance, 0.0],
            grid_center: Vec4::new(floor.center_xz[0], 0.0, floor.center_xz[1], 0.0).to_array(),
            floor_tone: floor.tone.to_array(),
            floor_line: floor.line.extend(1.0).to_array(),
            light_clip_from_world: light_clip_from_world.to_cols_array_2d(),
            shadow,
            shadow_bias,
        };
        queue.write_buffer(&buffers.uniforms, 0, bytemuck::bytes_of(&uniforms));
        let index_counts = [
            self.bone_mesh(draw.bone_mesh).index_count,
            self.joint_meshes[draw.sphere_detail.index()].index_count,
            self.joint_meshes[0].index_count,
        ];
        if draw.gpu_instances.is_some() && buffers.indirect_index_counts != Some(index_counts) {
            // The instance counts are 0 here; `render` copies the GPU's in every frame.
            buffers.indirect_index_counts = Some(index_counts);
            for (index_count, offset) in index_counts.into_iter().zip([
                INDIRECT_BONES,
                INDIRECT_JOINTS,
                INDIRECT_SHADOW_JOINTS,
            ]) {
                let args = wgpu::util::DrawIndexedIndirectArgs {
                    index_count,
                    instance_count: 0,
                    first_index: 0,
                    base_vertex: 0,
                    first_instance: 0,
                };
                queue.write_buffer(&buffers.indirect, offset, args.as_bytes());
            }
        }
        buffers.bones.write(device, queue, &draw.bones);
        buffers.joints.write(device, queue, &draw.joints);
        buffers.ghost_bones.write(device, queue, &draw.ghost_bones);
        buffers
            .ghost_joints
            .write(device, queue, &draw.ghost_joints);
        buffers.lines.write(device, queue, &draw.lines);
        let gpu_worlds = draw.gpu_instances.as_ref().map(|gpu| gpu.worlds);
        (buffers.bodies).prepare(device, queue, &self.bodies, &draw.bodies, gpu_worlds);
        let shadow_count: usize = draw.shadows.iter().map(|part| part.len()).sum();
        let mut floor_items = Vec::with_capacity(shadow_count + 1);
        // The grid, or without it (and with a shadow map) the bare floor that catches shadows.
        let floor_kind = if draw.show_grid {
            Some(FLOOR_GRID)
        } else {
            self.shadow_map(draw).is_some().then_some(FLOOR_SHADOW_ONLY)
        };
        if let Some(kind) = floor_kind {
            floor_items.push(FloorInstance {
                center_size_kind: [
                    floor.center_xz[0],
                    floor.center_xz[1],
                    floor.fade_distance,
                    kind,
                ],
                strength: 0.0,
            });
        }
        floor_items.extend(
            draw.shadows
                .iter()
                .flat_map(|part| part.iter())
                .map(|shadow| FloorInstance {
                    center_size_kind: [
                        shadow.center_xz[0],
                        shadow.center_xz[1],
                        shadow.radius,
                        FLOOR_CONTACT_SHADOW,
                    ],
                    strength: shadow.strength,
                }),
        );
        buffers.floor.write(device, queue, &[&floor_items[..]]);
    }

    /// Records the frame `buffers` holds (uploaded from `draw` by `prepare`) into `encoder`:
    /// clears `targets`, draws, and resolves into `output`.
    pub fn render(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &RenderTargets,
        output: &wgpu::TextureView,
        draw: &DrawData,
        buffers: &FrameBuffers,
    ) {
        let (view, resolve_target) = match &targets.msaa_color {
            Some(msaa) => (msaa, Some(output)),
            None => (output, None),
        };
        if let Some(gpu) = &draw.gpu_instances {
            let counted = [
                (gpu.bone_count, INDIRECT_BONES),
                (gpu.joint_count, INDIRECT_JOINTS),
                (gpu.joint_count, INDIRECT_SHADOW_JOINTS),
            ];
            for (count, args) in counted {
                if let InstanceCount::OnGpu { buffer, offset } = count {
                    encoder.copy_buffer_to_buffer(
                        buffer,
                        offset,
                        &buffers.indirect,
                        args + INSTANCE_COUNT_OFFSET,
                        4,
                    );
                }
            }
        }
        if self.shadow_map(draw).is_some() {
            self.render_shadow_map(encoder, draw, buffers);
        }
        // Premultiplied like everything blended over it: a transparent background is
        // transparent black whatever its colour, or blending would mix that colour in.
        let background = draw.background.truncate() * draw.background.w;
        let background = background.extend(draw.background.w);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: f64::from(background.x),
                        g: f64::from(background.y),
                        b: f64::from(background.z),
                        a: f64::from(background.w),
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if let Some([x, y, width, height]) = draw.view.viewport {
            let (target_width, target_height) = (targets.size.0 as f32, targets.size.1 as f32);
            let (x, y) = (
                x.clamp(0.0, target_width - 1.0),
                y.clamp(0.0, target_height - 1.0),
            );
            let (width, height) = (
                width.clamp(1.0, target_width - x),
                height.clamp(1.0, target_height - y),
            );
            pass.set_viewport(x, y, width, height, 0.0, 1.0);
            pass.set_scissor_rect(x as u32, y as u32, width as u32, height as u32);
        }
        pass.set_bind_group(0, &buffers.bind_group, &[]);
        pass.set_bind_group(1, buffers.shadow.bind_group(), &[]);
        let joint_mesh = &self.joint_meshes[draw.sphere_detail.index()];
        let bone_mesh = self.bone_mesh(draw.bone_mesh);
        let gpu = draw.gpu_instances.as_ref();
        draw_opaque(
            &mut pass,
            &self.mesh_pipeline,
            (bone_mesh, joint_mesh),
            buffers,
            gpu.map(|gpu| (gpu, INDIRECT_JOINTS)),
        );
        buffers.bodies.draw(&mut pass, self.bodies.pipeline());
        // Blended passes after everything opaque, nearest last: the floor (under all), the
        // ghosts, then lines on top of the ghosts.
        if buffers.floor.len > 0 {
            pass.set_pipeline(&self.floor_pipeline);
            pass.set_vertex_buffer(0, buffers.floor.buffer.slice(..));
            pass.draw(0..6, 0..buffers.floor.len);
        }
        if let Some(gpu) = gpu.filter(|gpu| gpu.shadow_count > 0) {
            // After the grid, as the CPU's contact shadows follow it in `buffers.floor`.
            pass.set_pipeline(&self.floor_pipeline);
            pass.set_vertex_buffer(0, gpu.shadows.slice(..));
            pass.draw(0..6, 0..gpu.shadow_count);
        }
        if buffers.ghost_bones.len + buffers.ghost_joints.len > 0 {
            draw_meshes(
                &mut pass,
                &self.ghost_pipeline,
                [
                    (
                        bone_mesh,
                        &buffers.ghost_bones.buffer,
                        buffers.ghost_bones.len,
                    ),
                    (
                        joint_mesh,
                        &buffers.ghost_joints.buffer,
                        buffers.ghost_joints.len,
                    ),
                ],
            );
        }
        if buffers.lines.len > 0 {
            pass.set_pipeline(&self.line_pipeline);
            pass.set_vertex_buffer(0, buffers.lines.buffer.slice(..));
            pass.draw(0..buffers.lines.len, 0..1);
        }
    }
}

impl SceneRenderer {
    fn bone_mesh(&self, kind: BoneMesh) -> &GpuMesh {
        match kind {
            BoneMesh::Octahedron => &self.bone_mesh,
            BoneMesh::Cylinder => &self.cylinder_mesh,
        }
    }

    /// The depth pass from the key light: the opaque bones and joints into the shadow map.
    /// Joints use the coarsest sphere: a shadow's outline is soft anyway.
    fn render_shadow_map(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        draw: &DrawData,
        buffers: &FrameBuffers,
    ) {
        self.shadow_pass.record(
            encoder,
            &buffers.shadow,
            &buffers.bind_group,
            |pass, pipeline| {
                draw_opaque(
                    pass,
                    pipeline,
                    (self.bone_mesh(draw.bone_mesh), &self.joint_meshes[0]),
                    buffers,
                    draw.gpu_instances
                        .as_ref()
                        .map(|gpu| (gpu, INDIRECT_SHADOW_JOINTS)),
                );
                buffers.bodies.draw(pass, self.bodies.shadow_pipeline());
            },
        );
    }
}

/// One instanced draw per (mesh, instance buffer, count) that has instances.
fn draw_meshes<const N: usize>(
    pass: &mut wgpu::RenderPass,
    pipeline: &wgpu::RenderPipeline,
    draws: [(&GpuMesh, &wgpu::Buffer, u32); N],
) {
    pass.set_pipeline(pipeline);
    for (mesh, instances, count) in draws {
        if count == 0 {
            continue;
        }
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        pass.set_vertex_buffer(1, instances.slice(..));
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint16);
        pass.draw_indexed(0..mesh.index_count, 0, 0..count);
    }
}

/// The opaque bones and joints of `buffers` and of `gpu`, drawn with `bone_mesh` and
/// `joint_mesh`; GPU-counted ones through `buffers.indirect` (filled by `render`), the joints'
/// arguments at `joint_args` (those of `joint_mesh`).
fn draw_opaque(
    pass: &mut wgpu::RenderPass,
    pipeline: &wgpu::RenderPipeline,
    (bone_mesh, joint_mesh): (&GpuMesh, &GpuMesh),
    buffers: &FrameBuffers,
    gpu: Option<(&GpuInstances, u64)>,
) {
    let known = |mesh, instances, count: InstanceCount| match count {
        InstanceCount::Known(count) => (mesh, instances, count),
        InstanceCount::OnGpu { .. } => (mesh, instances, 0),
    };
    let (gpu_bones, gpu_joints) = match gpu {
        Some((gpu, _)) => (
            known(bone_mesh, gpu.bones, gpu.bone_count),
            known(joint_mesh, gpu.joints, gpu.joint_count),
        ),
        None => (
            (bone_mesh, &buffers.bones.buffer, 0),
            (joint_mesh, &buffers.joints.buffer, 0),
        ),
    };
    draw_meshes(
        pass,
        pipeline,
        [
            (bone_mesh, &buffers.bones.buffer, buffers.bones.len),
            (joint_mesh, &buffers.joints.buffer, buffers.joints.len),
            gpu_bones,
            gpu_joints,
        ],
    );
    let Some((gpu, joint_args)) = gpu else { return };
    for (mesh, instances, count, args) in [
        (bone_mesh, gpu.bones, gpu.bone_count, INDIRECT_BONES),
        (joint_mesh, gpu.joints, gpu.joint_count, joint_args),
    ] {
        if let InstanceCount::OnGpu { .. } = count {
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_vertex_buffer(1, instances.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint16);
            pass.draw_indexed_indirect(&buffers.indirect, args);
        }
    }
}

/// Depth and (with MSAA) multisampled colour textures for one output size.
pub struct RenderTargets {
    pub size: (u32, u32),
    pub depth: wgpu::TextureView,
    pub msaa_color: Option<wgpu::TextureView>,
}

impl RenderTargets {
    pub fn new(
        device: &wgpu::Device,
        renderer: &SceneRenderer,
        width: u32,
        height: u32,
    ) -> RenderTargets {
        let size = wgpu::Extent3d {
            width: width.max(1),
            height: height.max(1),
            depth_or_array_layers: 1,
        };
        let texture = |label, format| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: renderer.sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        RenderTargets {
            size: (size.width, size.height),
            depth: texture("depth", DEPTH_FORMAT),
            msaa_color: (renderer.sample_count > 1)
                .then(|| texture("msaa colour", renderer.color_format)),
        }
    }
}
