//! The key light's shadow map: an orthographic projection from the light fitted around
//! everything that casts, and the filter and bias the shaders sample it with.
//!
//! How it works: the caller gives the light's direction and a box holding every caster (the
//! stage passes its bounds over all frames, so the map stays put while a motion plays and
//! edges do not shimmer). The box's eight corners, seen from the light, give the projection's
//! extent and depth range, with a margin so that the soft filter never reads past the map's
//! edge. Receivers outside the box need no room in the map: beside it nothing casts, below it
//! (the floor far from the figure) a receiver is behind every caster, and the shaders compare
//! such points as if on the far plane (`key_light_visibility` in render/scene.wgsl).
//! The shadow pass culls front faces, so the map holds the casters' far sides: a lit face is
//! well in front of the depth stored for it, and only a texel-sized normal offset and bias
//! are needed against acne, too little to detach a shadow from its caster.
//!
//! On the GPU: `ShadowPass` (in `SceneRenderer`, made once) holds the depth-only pipeline and
//! the layout and sampler the colour pass reads the map through; `ShadowTarget` (in each
//! view's `FrameBuffers`) is that view's map and its bind group.

use glam::{Mat4, Vec2, Vec3};

use super::pipelines::depth_test;

/// Texels along each side of the shadow map on a real GPU.
pub const SHADOW_MAP_SIZE: u32 = 2048;

/// The same on a software rasteriser (lavapipe on servers, CI and VMs), which fills every
/// texel of the depth pass on the CPU: a quarter of the texels, the same penumbra width (the
/// filter step follows the softness, not the texel), the depth pass about four times cheaper.
pub const SOFTWARE_SHADOW_MAP_SIZE: u32 = 1024;

/// The shadow map's size for an adapter of `device_type`.
pub fn shadow_map_size_for(device_type: wgpu::DeviceType) -> u32 {
    match device_type {
        wgpu::DeviceType::Cpu => SOFTWARE_SHADOW_MAP_SIZE,
        _ => SHADOW_MAP_SIZE,
    }
}

pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// How the frame's shadow map is projected and sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowMap {
    /// World to the light's clip space (orthographic, depth 0..1).
    pub clip_from_world: Mat4,
    /// The map's width and height in world units, and the depth range it covers.
    pub extent: Vec2,
    pub depth_range: f32,
    /// The penumbrae's width, in world units.
    pub softness: f32,
    /// How dark a fully shadowed floor gets (the opacity of black laid over it).
    pub floor_darkness: f32,
}

/// How a map of a given size is sampled: what depends on its texels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowSampling {
    /// The step between PCF taps, in shadow-map uv (5 × 5 taps: the soft edge is about four
    /// steps wide).
    pub filter_step_uv: Vec2,
    /// How far receivers move along their normal before the lookup, in world units.
    pub normal_offset: f32,
    /// Subtracted from a receiver's light depth before comparing (clip units).
    pub depth_bias: f32,
}

impl ShadowMap {
    /// A map from the light towards `-light_direction` covering the box `min`..`max` (world
    /// units), with penumbrae about `softness` wide (world units).
    pub fn fitted(light_direction: Vec3, min: Vec3, max: Vec3, softness: f32) -> ShadowMap {
        let towards_light = light_direction.normalize_or(Vec3::Y);
        let center = (min + max) * 0.5;
        let radius = ((max - min).length() * 0.5).max(1e-6);
        // Any up that is not parallel to the light's direction.
        let up = if towards_light.y.abs() > 0.99 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        let light_from_world = Mat4::look_at_rh(center + towards_light * radius * 2.0, center, up);
        let (mut low, mut high) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            );
            let p = light_from_world.transform_point3(corner);
            low = low.min(p);
            high = high.max(p);
        }
        // Room for the filter beyond the casters, so the map's edge never shows.
        let margin = softness.max(radius * 0.02) * 2.0;
        let (low, high) = (low - Vec3::splat(margin), high + Vec3::splat(margin));
        // The camera looks down -z: depth runs from -high.z (near) to -low.z (far).
        let clip_from_light = Mat4::orthographic_rh(low.x, high.x, low.y, high.y, -high.z, -low.z);
        ShadowMap {
            clip_from_world: clip_from_light * light_from_world,
            extent: (high - low).truncate().max(Vec2::splat(1e-6)),
            depth_range: (high.z - low.z).max(1e-6),
            softness,
            floor_darkness: 0.6,
        }
    }

    /// The sampling of this map drawn at `map_size` texels a side.
    pub fn sampling(&self, map_size: u32) -> ShadowSampling {
        let texel = self.extent / map_size as f32;
        ShadowSampling {
            // Five taps over the softness, never closer than a texel (bilinear fills between).
            filter_step_uv: (Vec2::splat(self.softness * 0.25).max(texel)) / self.extent,
            normal_offset: texel.max_element() * 1.5,
            depth_bias: texel.max_element() / self.depth_range,
        }
    }
}

/// The shadow pass's long-lived parts.
pub(super) struct ShadowPass {
    /// Group 1 of the colour pass: the map and its comparison sampler.
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    pipeline: wgpu::RenderPipeline,
    /// Texels along each side of every view's map, for this device.
    map_size: u32,
}

/// One view's shadow map, and the bind group that reads it in the colour pass.
pub(super) struct ShadowTarget {
    view: wgpu::TextureView,
    bind_group: wgpu::BindGroup,
}

impl ShadowTarget {
    pub(super) fn bind_group(&self) -> &wgpu::BindGroup {
        &self.bind_group
    }
}

impl ShadowPass {
    /// `shader` is skeleton.wgsl (its `vs_shadow`), `mesh_buffers` the mesh and instance
    /// layouts the colour pass draws bones and joints with.
    pub(super) fn new(
        device: &wgpu::Device,
        cache: Option<&wgpu::PipelineCache>,
        scene_layout: &wgpu::BindGroupLayout,
        shader: &wgpu::ShaderModule,
        mesh_buffers: &[Option<wgpu::VertexBufferLayout>],
    ) -> ShadowPass {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow map"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    count: None,
                },
            ],
        });
        // Bilinear comparison: each tap of the shaders' PCF is itself a 2x2 filter.
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow map"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        // The pass writes the texture group 1 holds, so it cannot have group 1 bound.
        let pass_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadow pass"),
            bind_group_layouts: &[Some(scene_layout)],
            immediate_size: 0,
        });
        let pipeline = caster_pipeline(
            device,
            cache,
            &pass_layout,
            shader,
            "vs_shadow",
            mesh_buffers,
        );
        ShadowPass {
            layout,
            sampler,
            pipeline,
            map_size: shadow_map_size_for(device.adapter_info().device_type),
        }
    }

    pub(super) fn layout(&self) -> &wgpu::BindGroupLayout {
        &self.layout
    }

    pub(super) fn map_size(&self) -> u32 {
        self.map_size
    }

    /// A shadow map for one view (16 MB at 2048², 4 MB at 1024²).
    pub(super) fn target(&self, device: &wgpu::Device) -> ShadowTarget {
        let view = device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("shadow map"),
                size: wgpu::Extent3d {
                    width: self.map_size,
                    height: self.map_size,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: SHADOW_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            })
            .create_view(&Default::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow map"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        ShadowTarget { view, bind_group }
    }

    /// Clears `target` and records the casters, which `draw` issues with the pass's pipeline
    /// (group 0, the scene uniforms, bound).
    pub(super) fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &ShadowTarget,
        scene: &wgpu::BindGroup,
        draw: impl FnOnce(&mut wgpu::RenderPass, &wgpu::RenderPipeline),
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("shadow map"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, scene, &[]);
        draw(&mut pass, &self.pipeline);
    }
}

/// A depth-only pipeline drawing casters into a shadow map with `entry` (its vertex stage),
/// for the bones and joints and for skinned bodies alike. Front faces culled: the map holds
/// the casters' far sides (see above). `layout` must leave group 1 empty: the pass writes
/// the texture that group holds.
pub(super) fn caster_pipeline(
    device: &wgpu::Device,
    cache: Option<&wgpu::PipelineCache>,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    entry: &'static str,
    buffers: &[Option<wgpu::VertexBufferLayout>],
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("shadow pass"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            buffers,
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: Some(wgpu::Face::Front),
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: SHADOW_FORMAT,
            ..depth_test(true)
        }),
        multisample: Default::default(),
        fragment: None,
        multiview_mask: None,
        cache,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corners(min: Vec3, max: Vec3) -> impl Iterator<Item = Vec3> {
        (0..8).map(move |i| {
            Vec3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            )
        })
    }

    #[test]
    fn every_caster_lands_inside_the_map() {
        let (min, max) = (Vec3::new(-3.0, 0.0, -1.0), Vec3::new(5.0, 1.8, 0.5));
        for light in [Vec3::Y, Vec3::new(0.3, 1.0, 0.5), Vec3::new(-0.8, 0.4, 0.1)] {
            let map = ShadowMap::fitted(light, min, max, 0.02);
            for corner in corners(min, max) {
                let clip = map.clip_from_world.project_point3(corner);
                assert!(
                    clip.x.abs() < 1.0 && clip.y.abs() < 1.0 && (0.0..=1.0).contains(&clip.z),
                    "{corner} lands at {clip} for light {light}"
                );
            }
        }
    }

    #[test]
    fn a_software_adapter_draws_a_smaller_map_with_the_same_penumbrae() {
        assert_eq!(shadow_map_size_for(wgpu::DeviceType::Cpu), 1024);
        for gpu in [
            wgpu::DeviceType::DiscreteGpu,
            wgpu::DeviceType::IntegratedGpu,
            wgpu::DeviceType::VirtualGpu,
            wgpu::DeviceType::Other,
        ] {
            assert_eq!(shadow_map_size_for(gpu), SHADOW_MAP_SIZE);
        }
        // A figure's scene: the softness, not the texel, sets the filter step at both sizes.
        let map = ShadowMap::fitted(Vec3::Y, Vec3::new(-1.0, 0.0, -1.0), Vec3::ONE, 0.05);
        let (hardware, software) = (map.sampling(2048), map.sampling(1024));
        assert_eq!(hardware.filter_step_uv, software.filter_step_uv);
        // What depends on the texel follows it.
        assert!((software.normal_offset / hardware.normal_offset - 2.0).abs() < 1e-5);
        assert!((software.depth_bias / hardware.depth_bias - 2.0).abs() < 1e-5);
    }

    #[test]
    fn nearer_the_light_is_smaller_depth() {
        let light = Vec3::new(0.2, 1.0, 0.3).normalize();
        let map = ShadowMap::fitted(light, Vec3::splat(-1.0), Vec3::splat(1.0), 0.05);
        let near = map.clip_from_world.project_point3(light * 0.5);
        let far = map.clip_from_world.project_point3(-light * 0.5);
        assert!(near.z < far.z, "{near} vs {far}");
        // Straight along the light, the point stays put in the map.
        assert!((near.truncate() - far.truncate()).length() < 1e-4);
    }
}
