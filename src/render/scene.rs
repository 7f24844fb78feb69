//! `SceneRenderer`: long-lived pipelines and meshes, and the per-frame buffers they draw from.
//!
//! Every skeleton is drawn in exactly two instanced draws (bones, joints) plus one for the
//! floor (grid and contact shadows), however many joints or characters there are. Instance
//! buffers grow (doubling) when a frame needs more room and are otherwise reused, so a frame
//! creates no buffers. It renders into any `&wgpu::TextureView`: a window's surface texture
//! or an offscreen one, through the same code.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3, Vec4};
use wgpu::util::DeviceExt;

use super::instances::MeshInstance;
use super::mesh::{self, Mesh, Vertex};
use crate::camera::OrbitCamera;

pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Keep in sync with `Scene` in shaders/scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct SceneUniforms {
    clip_from_world: [[f32; 4]; 4],
    eye: [f32; 4],
    light_direction: [f32; 4],
    key_color: [f32; 4],
    sky_color: [f32; 4],
    ground_color: [f32; 4],
    floor: [f32; 4],
    grid_center: [f32; 4],
}

/// Keep in sync with `FloorIn` in shaders/grid.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct FloorInstance {
    /// x, z: centre; half size (grid) or radius (shadow); kind: 0 grid, 1 shadow.
    pub center_size_kind: [f32; 4],
    pub strength: f32,
}

impl FloorInstance {
    const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32];

    fn buffer_layout() -> wgpu::VertexBufferLayout<'static> {
        wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<FloorInstance>() as wgpu::BufferAddress,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &Self::ATTRIBUTES,
        }
    }
}

/// A soft dark disc on the floor under one character.
#[derive(Clone, Copy, Debug)]
pub struct ContactShadow {
    pub center_xz: [f32; 2],
    pub radius: f32,
    pub strength: f32,
}

/// The floor: where it is and how its grid is spaced.
#[derive(Clone, Copy, Debug)]
pub struct Floor {
    pub height: f32,
    pub spacing: f32,
    /// Distance from `center_xz` at which the grid has faded out.
    pub fade_distance: f32,
    pub center_xz: [f32; 2],
}

impl Floor {
    /// A grid in round numbers of the file's units (1, 10, 100…), about a quarter of the
    /// figure's height, reaching well past the motion.
    pub fn around(
        height: f32,
        figure_height: f32,
        center_xz: [f32; 2],
        scene_radius: f32,
    ) -> Floor {
        let spacing = 10f32.powf((figure_height.max(1e-6) / 4.0).log10().round());
        Floor {
            height,
            spacing,
            fade_distance: (scene_radius * 2.5).max(figure_height * 3.0),
            center_xz,
        }
    }
}

/// Everything one frame draws.
pub struct SceneFrame<'a> {
    pub camera: &'a OrbitCamera,
    pub aspect: f32,
    /// Radius of the scene around the camera target, for the depth range.
    pub scene_radius: f32,
    pub floor: Floor,
    pub show_grid: bool,
    /// Instances in draw order, in as many pieces as they were built in.
    pub bones: &'a [&'a [MeshInstance]],
    pub joints: &'a [&'a [MeshInstance]],
    pub shadows: &'a [&'a [ContactShadow]],
    /// A typical joint radius (display units) and the image height in pixels: together they
    /// decide how many triangles a sphere needs to look round.
    pub joint_radius: f32,
    pub viewport_height: u32,
    /// Linear RGB.
    pub background: Vec3,
}

/// A vertex buffer that grows when a frame needs more room and is otherwise reused.
struct GrowingBuffer {
    label: &'static str,
    buffer: wgpu::Buffer,
    capacity: u64,
    len: u32,
}

impl GrowingBuffer {
    fn new(device: &wgpu::Device, label: &'static str, initial_bytes: u64) -> GrowingBuffer {
        GrowingBuffer {
            label,
            buffer: Self::create(device, label, initial_bytes),
            capacity: initial_bytes,
            len: 0,
        }
    }

    fn create(device: &wgpu::Device, label: &'static str, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Uploads `parts` back to back, as one list.
    fn write<T: Pod>(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, parts: &[&[T]]) {
        let item_size = std::mem::size_of::<T>() as u64;
        let count: usize = parts.iter().map(|part| part.len()).sum();
        let needed = count as u64 * item_size;
        if needed > self.capacity {
            self.capacity = needed.next_power_of_two().max(self.capacity * 2);
            self.buffer = Self::create(device, self.label, self.capacity);
        }
        let mut offset = 0;
        for part in parts.iter().filter(|part| !part.is_empty()) {
            queue.write_buffer(&self.buffer, offset, bytemuck::cast_slice(part));
            offset += part.len() as u64 * item_size;
        }
        self.len = count as u32;
    }
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

impl GpuMesh {
    fn new(device: &wgpu::Device, label: &str, mesh: &Mesh) -> GpuMesh {
        GpuMesh {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&mesh.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&mesh.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            index_count: mesh.indices.len() as u32,
        }
    }
}

pub struct SceneRenderer {
    color_format: wgpu::TextureFormat,
    sample_count: u32,
    mesh_pipeline: wgpu::RenderPipeline,
    floor_pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    bone_mesh: GpuMesh,
    /// Icospheres of 20, 80 and 320 triangles; `joint_detail` picks one per frame.
    joint_meshes: [GpuMesh; 3],
    joint_detail: usize,
    bone_instances: GrowingBuffer,
    joint_instances: GrowingBuffer,
    floor_instances: GrowingBuffer,
    background: wgpu::Color,
}

impl SceneRenderer {
    /// `sample_count` is 1 or 4 (see `Gpu::max_msaa_samples`).
    pub fn new(
        device: &wgpu::Device,
        color_format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> SceneRenderer {
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("scene uniforms"),
            size: std::mem::size_of::<SceneUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let skeleton_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("skeleton.wgsl"),
            source: wgpu::ShaderSource::Wgsl(super::SKELETON_WGSL.into()),
        });
        let grid_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("grid.wgsl"),
            source: wgpu::ShaderSource::Wgsl(super::GRID_WGSL.into()),
        });
        let multisample = wgpu::MultisampleState {
            count: sample_count,
            mask: !0,
            alpha_to_coverage_enabled: false,
        };
        let mesh_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("bones and joints"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &skeleton_shader,
                entry_point: Some("vs_mesh"),
                compilation_options: Default::default(),
                buffers: &[
                    Some(Vertex::buffer_layout()),
                    Some(MeshInstance::buffer_layout()),
                ],
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: Some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: Some(depth_test(true)),
            multisample,
            fragment: Some(wgpu::FragmentState {
                module: &skeleton_shader,
                entry_point: Some("fs_mesh"),
                compilation_options: Default::default(),
                targets: &[Some(color_format.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let floor_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("floor"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &grid_shader,
                entry_point: Some("vs_floor"),
                compilation_options: Default::default(),
                buffers: &[Some(FloorInstance::buffer_layout())],
            },
            primitive: wgpu::PrimitiveState::default(),
            // Tested against the skeletons, never hiding them.
            depth_stencil: Some(depth_test(false)),
            multisample,
            fragment: Some(wgpu::FragmentState {
                module: &grid_shader,
                entry_point: Some("fs_floor"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: color_format,
                    blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let instance_size = std::mem::size_of::<MeshInstance>() as u64;
        SceneRenderer {
            color_format,
            sample_count,
            mesh_pipeline,
            floor_pipeline,
            uniforms,
            bind_group,
            bone_mesh: GpuMesh::new(device, "bone mesh", &mesh::bone()),
            joint_meshes: [0, 1, 2].map(|subdivisions| {
                GpuMesh::new(device, "joint mesh", &mesh::sphere(subdivisions))
            }),
            joint_detail: 1,
            bone_instances: GrowingBuffer::new(device, "bone instances", 64 * instance_size),
            joint_instances: GrowingBuffer::new(device, "joint instances", 64 * instance_size),
            floor_instances: GrowingBuffer::new(
                device,
                "floor instances",
                16 * std::mem::size_of::<FloorInstance>() as u64,
            ),
            background: wgpu::Color::BLACK,
        }
    }

    pub fn color_format(&self) -> wgpu::TextureFormat {
        self.color_format
    }

    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Uploads this frame's uniforms and instances.
    pub fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, frame: &SceneFrame) {
        let camera = frame.camera;
        let clip_from_world: Mat4 = camera.clip_from_world(frame.aspect, frame.scene_radius);
        // Key light from above, front-left of the camera, so faces towards the viewer are lit.
        let view_right = Vec3::new(camera.yaw.cos(), 0.0, -camera.yaw.sin());
        let toward_camera = (camera.eye() - camera.target).normalize_or(Vec3::Z);
        let light = (toward_camera * 0.6 + Vec3::Y * 1.0 - view_right * 0.45).normalize();
        let floor = frame.floor;
        let uniforms = SceneUniforms {
            clip_from_world: clip_from_world.to_cols_array_2d(),
            eye: camera.eye().extend(1.0).to_array(),
            light_direction: light.extend(0.0).to_array(),
            key_color: [0.85, 0.82, 0.76, 1.0],
            sky_color: [0.30, 0.33, 0.38, 1.0],
            ground_color: [0.09, 0.085, 0.08, 1.0],
            floor: [floor.height, floor.spacing, floor.fade_distance, 0.0],
            grid_center: Vec4::new(floor.center_xz[0], 0.0, floor.center_xz[1], 0.0).to_array(),
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        self.bone_instances.write(device, queue, frame.bones);
        self.joint_instances.write(device, queue, frame.joints);
        // Sphere detail from the on-screen radius: a crowd's joints are a few pixels across
        // and need no more than an icosahedron; a close-up gets 320 triangles.
        let distance = (camera.eye() - camera.target).length().max(1e-6);
        let pixels_per_unit =
            frame.viewport_height as f32 * 0.5 / (distance * (camera.fov_y * 0.5).tan());
        let radius_pixels = frame.joint_radius * pixels_per_unit;
        self.joint_detail = if radius_pixels < 3.0 {
            0
        } else if radius_pixels < 12.0 {
            1
        } else {
            2
        };
        let shadow_count: usize = frame.shadows.iter().map(|part| part.len()).sum();
        let mut floor_items = Vec::with_capacity(shadow_count + 1);
        if frame.show_grid {
            floor_items.push(FloorInstance {
                center_size_kind: [
                    floor.center_xz[0],
                    floor.center_xz[1],
                    floor.fade_distance,
                    0.0,
                ],
                strength: 0.0,
            });
        }
        floor_items.extend(
            frame
                .shadows
                .iter()
                .flat_map(|part| part.iter())
                .map(|shadow| FloorInstance {
                    center_size_kind: [
                        shadow.center_xz[0],
                        shadow.center_xz[1],
                        shadow.radius,
                        1.0,
                    ],
                    strength: shadow.strength,
                }),
        );
        self.floor_instances.write(device, queue, &[&floor_items]);
        let b = frame.background;
        self.background = wgpu::Color {
            r: f64::from(b.x),
            g: f64::from(b.y),
            b: f64::from(b.z),
            a: 1.0,
        };
    }

    /// Records the frame into `encoder`: clears `targets`, draws, and resolves into `output`.
    /// `viewport` (x, y, width, height in pixels) limits the 3D view to part of the target,
    /// as under the viewer's panels; `None` uses all of it.
    pub fn render(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &RenderTargets,
        output: &wgpu::TextureView,
        viewport: Option<[f32; 4]>,
    ) {
        let (view, resolve_target) = match &targets.msaa_color {
            Some(msaa) => (msaa, Some(output)),
            None => (output, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(self.background),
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
        if let Some([x, y, width, height]) = viewport {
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
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_pipeline(&self.mesh_pipeline);
        let joint_mesh = &self.joint_meshes[self.joint_detail];
        for (mesh, instances) in [
            (&self.bone_mesh, &self.bone_instances),
            (joint_mesh, &self.joint_instances),
        ] {
            if instances.len == 0 {
                continue;
            }
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_vertex_buffer(1, instances.buffer.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint16);
            pass.draw_indexed(0..mesh.index_count, 0, 0..instances.len);
        }
        if self.floor_instances.len > 0 {
            pass.set_pipeline(&self.floor_pipeline);
            pass.set_vertex_buffer(0, self.floor_instances.buffer.slice(..));
            pass.draw(0..6, 0..self.floor_instances.len);
        }
    }
}

/// Depth tested with `Less`; written only by opaque geometry.
fn depth_test(write: bool) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(wgpu::CompareFunction::Less),
        stencil: Default::default(),
        bias: Default::default(),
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
