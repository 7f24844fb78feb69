//! Skinned bodies: the pipelines that draw them (lit and shadowed as the bones are, through
//! render/body.wgsl) and each view's GPU copy of them.
//!
//! How it works: a body's mesh is uploaded once, kept under its `BodyDraw::key` for as long
//! as frames draw it (dropped the first frame that does not). Every frame uploads the world
//! matrices of the bodies the CPU posed (GPU FK's stay where it wrote them), each mesh's bind
//! matrices once, and one `BodyInstance` per body (its colour, where it stands, where its
//! matrices start); each run of bodies with one mesh (a crowd of one skeleton) is then one
//! instanced draw. The shader skins with display · world · bind: the one rule for both.

use std::collections::HashMap;

use wgpu::util::DeviceExt;

use super::buffers::GrowingBuffer;
use super::draw_data::{BodyDraw, BodyWorlds};
use super::gpu_data::{BodyInstance, BodyVertex, SkinMatrix};
use super::pipelines::{PipelineSpec, ShadowMaps, scene_pipeline};
use super::shadow::{ShadowPass, caster_pipeline};

/// Made once with the `SceneRenderer`.
pub(super) struct BodyPipelines {
    /// Group 2: the frame's skin matrices.
    skin_layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    shadow_pipeline: wgpu::RenderPipeline,
}

impl BodyPipelines {
    pub(super) fn new(
        device: &wgpu::Device,
        cache: Option<&wgpu::PipelineCache>,
        scene_layout: &wgpu::BindGroupLayout,
        shadow_pass: &ShadowPass,
        sample_count: u32,
        color_format: wgpu::TextureFormat,
        shadow_maps: ShadowMaps,
    ) -> BodyPipelines {
        let matrices = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: true },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let skin_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("body matrices"),
            entries: &[matrices(0), matrices(1)],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("body.wgsl"),
            source: wgpu::ShaderSource::Wgsl(super::scene_shaders::BODY.source.as_str().into()),
        });
        let buffers = [
            Some(BodyVertex::buffer_layout()),
            Some(BodyInstance::buffer_layout()),
        ];
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("bodies"),
            bind_group_layouts: &[
                Some(scene_layout),
                Some(shadow_pass.layout()),
                Some(&skin_layout),
            ],
            immediate_size: 0,
        });
        let pipeline = scene_pipeline(
            device,
            cache,
            &layout,
            sample_count,
            PipelineSpec {
                label: "bodies",
                module: &module,
                entry: ("vs_body", "fs_mesh"),
                buffers: &buffers,
                // Both faces: a character's double-sided parts (hair, capes) and its mirrored
                // rigid parts (their winding turned inside out) show as its file means them.
                primitive: wgpu::PrimitiveState::default(),
                depth_write: true,
                target: Some(color_format.into()),
                shadow_maps,
            },
        );
        let shadow_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("body shadows"),
            bind_group_layouts: &[Some(scene_layout), None, Some(&skin_layout)],
            immediate_size: 0,
        });
        let shadow_pipeline = caster_pipeline(
            device,
            cache,
            &shadow_layout,
            &module,
            "vs_body_shadow",
            &buffers,
        );
        BodyPipelines {
            skin_layout,
            pipeline,
            shadow_pipeline,
        }
    }

    pub(super) fn pipeline(&self) -> &wgpu::RenderPipeline {
        &self.pipeline
    }

    pub(super) fn shadow_pipeline(&self) -> &wgpu::RenderPipeline {
        &self.shadow_pipeline
    }
}

struct GpuBody {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// One view's bodies on the GPU.
pub(super) struct BodyBuffers {
    meshes: HashMap<u64, GpuBody>,
    /// This frame's world matrices (of bodies posed on the CPU) and bind matrices (each
    /// mesh's once).
    worlds: GrowingBuffer,
    binds: GrowingBuffer,
    instances: GrowingBuffer,
    /// Group 2: the world matrices (the list above or GPU FK's output) and the binds.
    bind_group: Option<wgpu::BindGroup>,
    /// This frame's draws: a mesh and its run of instances.
    drawn: Vec<(u64, std::ops::Range<u32>)>,
    world_scratch: Vec<SkinMatrix>,
    bind_scratch: Vec<SkinMatrix>,
}

impl BodyBuffers {
    pub(super) fn new(device: &wgpu::Device) -> BodyBuffers {
        let matrix = std::mem::size_of::<SkinMatrix>() as u64;
        let storage = |label| {
            GrowingBuffer::with_usage(device, label, 64 * matrix, wgpu::BufferUsages::STORAGE)
        };
        BodyBuffers {
            meshes: HashMap::new(),
            worlds: storage("body world matrices"),
            binds: storage("body bind matrices"),
            instances: GrowingBuffer::new(
                device,
                "body instances",
                16 * std::mem::size_of::<BodyInstance>() as u64,
            ),
            bind_group: None,
            drawn: Vec::new(),
            world_scratch: Vec::new(),
            bind_scratch: Vec::new(),
        }
    }

    /// Uploads `bodies`; those posed by GPU FK read `gpu_worlds`.
    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipelines: &BodyPipelines,
        bodies: &[BodyDraw],
        gpu_worlds: Option<&wgpu::Buffer>,
    ) {
        self.meshes
            .retain(|key, _| bodies.iter().any(|body| body.key == *key));
        self.drawn.clear();
        self.world_scratch.clear();
        self.bind_scratch.clear();
        let mut first_binds: HashMap<u64, u32> = HashMap::new();
        let mut instances = Vec::with_capacity(bodies.len());
        for body in bodies.iter().filter(|body| !body.mesh.indices.is_empty()) {
            let first_world = match body.worlds {
                // One frame's bodies are posed one way (the stage's one posing decision):
                // the world matrices bound are the CPU's list or GPU FK's, never both.
                BodyWorlds::Listed(_) if gpu_worlds.is_some() => {
                    debug_assert!(false, "bodies posed on the CPU and the GPU in one frame");
                    continue;
                }
                BodyWorlds::Listed(worlds) => {
                    let first = self.world_scratch.len() as u32;
                    self.world_scratch.extend_from_slice(worlds);
                    first
                }
                BodyWorlds::OnGpu(first) if gpu_worlds.is_some() => first,
                // Posed on a GPU whose matrices this frame does not hold: not drawn.
                BodyWorlds::OnGpu(_) => continue,
            };
            self.meshes
                .entry(body.key)
                .or_insert_with(|| upload(device, body.mesh));
            let scratch = &mut self.bind_scratch;
            let first_bind = *first_binds.entry(body.key).or_insert_with(|| {
                let first = scratch.len() as u32;
                scratch.extend_from_slice(body.binds);
                first
            });
            instances.push(BodyInstance {
                color: body.color,
                first_world,
                first_bind,
                display: body.display,
            });
            let instance = instances.len() as u32 - 1;
            match self.drawn.last_mut() {
                Some((key, run)) if *key == body.key => run.end = instance + 1,
                _ => self.drawn.push((body.key, instance..instance + 1)),
            }
        }
        if self.drawn.is_empty() {
            // No bodies this frame (every frame drawn as bones): nothing to upload or bind,
            // and `draw` draws nothing.
            return;
        }
        // One upload of each list: a queue write per body costs more than the copy.
        self.worlds.write(device, queue, &[&self.world_scratch[..]]);
        self.binds.write(device, queue, &[&self.bind_scratch[..]]);
        self.instances.write(device, queue, &[&instances[..]]);
        // Made anew each frame: the buffers grow, and GPU FK's comes and goes.
        let worlds = gpu_worlds.unwrap_or(&self.worlds.buffer);
        self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("body matrices"),
            layout: &pipelines.skin_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: worlds.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: self.binds.buffer.as_entire_binding(),
                },
            ],
        }));
    }

    /// Draws this frame's bodies with `pipeline` (the colour pass's or the shadow pass's).
    pub(super) fn draw(&self, pass: &mut wgpu::RenderPass, pipeline: &wgpu::RenderPipeline) {
        let Some(bind_group) = self.bind_group.as_ref().filter(|_| !self.drawn.is_empty()) else {
            return;
        };
        pass.set_pipeline(pipeline);
        pass.set_bind_group(2, bind_group, &[]);
        pass.set_vertex_buffer(1, self.instances.buffer.slice(..));
        for (key, instances) in &self.drawn {
            let Some(mesh) = self.meshes.get(key) else {
                continue;
            };
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.index_count, 0, instances.clone());
        }
    }
}

fn upload(device: &wgpu::Device, mesh: &kinema_core::body::BodyMesh) -> GpuBody {
    let vertices: Vec<BodyVertex> = (0..mesh.vertex_count())
        .map(|v| BodyVertex {
            position: mesh.positions[v],
            normal: mesh.normals[v],
            joints: mesh.joints[v],
            weights: mesh.weights[v],
            color: mesh.colors.get(v).copied().unwrap_or([255; 4]),
        })
        .collect();
    GpuBody {
        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("body mesh"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("body mesh"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        index_count: mesh.indices.len() as u32,
    }
}
