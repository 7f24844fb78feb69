//! Skinned bodies: the pipelines that draw them (lit and shadowed as the bones are, through
//! shaders/body.wgsl) and each view's GPU copy of them.
//!
//! How it works: a body's mesh is uploaded once, kept under its `BodyDraw::key` for as long
//! as frames draw it (dropped the first frame that does not). Every frame uploads all bodies'
//! skin matrices into one storage buffer and one `BodyInstance` per body (its colour and
//! where its matrices start); each run of bodies with one mesh (a crowd of one skeleton) is
//! then one instanced draw.

use std::collections::HashMap;

use wgpu::util::DeviceExt;

use super::buffers::GrowingBuffer;
use super::draw_data::BodyDraw;
use super::gpu_data::{BodyInstance, BodyVertex, SkinMatrix};
use super::pipelines::{PipelineSpec, scene_pipeline};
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
        scene_layout: &wgpu::BindGroupLayout,
        shadow_pass: &ShadowPass,
        sample_count: u32,
        color_format: wgpu::TextureFormat,
    ) -> BodyPipelines {
        let skin_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("skin matrices"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: true },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("body.wgsl"),
            source: wgpu::ShaderSource::Wgsl(super::BODY_WGSL.into()),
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
            &layout,
            sample_count,
            PipelineSpec {
                label: "bodies",
                module: &module,
                entry: ("vs_body", "fs_mesh"),
                buffers: &buffers,
                primitive: wgpu::PrimitiveState {
                    cull_mode: Some(wgpu::Face::Back),
                    ..Default::default()
                },
                depth_write: true,
                target: Some(color_format.into()),
            },
        );
        let shadow_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("body shadows"),
            bind_group_layouts: &[Some(scene_layout), None, Some(&skin_layout)],
            immediate_size: 0,
        });
        let shadow_pipeline =
            caster_pipeline(device, &shadow_layout, &module, "vs_body_shadow", &buffers);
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
    skins: GrowingBuffer,
    instances: GrowingBuffer,
    /// Group 2, rebuilt when `skins` grows.
    bind_group: Option<wgpu::BindGroup>,
    /// This frame's draws: a mesh and its run of instances.
    drawn: Vec<(u64, std::ops::Range<u32>)>,
    skin_scratch: Vec<SkinMatrix>,
}

impl BodyBuffers {
    pub(super) fn new(device: &wgpu::Device) -> BodyBuffers {
        let matrix = std::mem::size_of::<SkinMatrix>() as u64;
        BodyBuffers {
            meshes: HashMap::new(),
            skins: GrowingBuffer::with_usage(
                device,
                "skin matrices",
                64 * matrix,
                wgpu::BufferUsages::STORAGE,
            ),
            instances: GrowingBuffer::new(
                device,
                "body instances",
                16 * std::mem::size_of::<BodyInstance>() as u64,
            ),
            bind_group: None,
            drawn: Vec::new(),
            skin_scratch: Vec::new(),
        }
    }

    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipelines: &BodyPipelines,
        bodies: &[BodyDraw],
    ) {
        self.meshes
            .retain(|key, _| bodies.iter().any(|body| body.key == *key));
        self.drawn.clear();
        let drawn: Vec<&BodyDraw> = (bodies.iter())
            .filter(|body| !body.mesh.indices.is_empty())
            .collect();
        let mut instances = Vec::with_capacity(drawn.len());
        let mut first_matrix = 0u32;
        for body in &drawn {
            self.meshes
                .entry(body.key)
                .or_insert_with(|| upload(device, body.mesh));
            instances.push(BodyInstance {
                color: body.color,
                first_matrix,
            });
            first_matrix += body.skin.len() as u32;
            let instance = instances.len() as u32 - 1;
            match self.drawn.last_mut() {
                Some((key, run)) if *key == body.key => run.end = instance + 1,
                _ => self.drawn.push((body.key, instance..instance + 1)),
            }
        }
        // One upload of every body's matrices: a queue write per body costs more than the copy.
        self.skin_scratch.clear();
        for body in &drawn {
            self.skin_scratch.extend_from_slice(body.skin);
        }
        let grown = self.skins.write(device, queue, &[&self.skin_scratch[..]]);
        self.instances.write(device, queue, &[&instances[..]]);
        if grown || self.bind_group.is_none() {
            self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("skin matrices"),
                layout: &pipelines.skin_layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.skins.buffer.as_entire_binding(),
                }],
            }));
        }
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
