//! The scene's render pipelines and the bind group layout they share, as `SceneRenderer`
//! makes them once: each pass differs only in its shader entry points, vertex buffers,
//! primitive, depth writes and blending.

/// The colour pass's depth buffer (the scene's and the bodies' pipelines test against it).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Group 0 of every scene pipeline: the frame's uniforms (scene.wgsl's `SceneUniforms`).
pub(super) fn scene_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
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
    })
}

/// Whether a renderer's pipelines sample the key light's shadow map, or have that compiled
/// out (`SHADOW_MAP` in scene.wgsl) for a renderer that never draws one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShadowMaps {
    Sampled,
    CompiledOut,
}

impl ShadowMaps {
    /// The fragment stage's pipeline-overridable constants.
    fn constants(self) -> &'static [(&'static str, f64)] {
        match self {
            ShadowMaps::Sampled => &[],
            ShadowMaps::CompiledOut => &[("SHADOW_MAP", 0.0)],
        }
    }
}

/// What sets one scene pipeline apart from the others.
pub(super) struct PipelineSpec<'a> {
    pub label: &'static str,
    pub module: &'a wgpu::ShaderModule,
    /// Vertex and fragment entry points.
    pub entry: (&'static str, &'static str),
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    pub primitive: wgpu::PrimitiveState,
    pub depth_write: bool,
    pub target: Option<wgpu::ColorTargetState>,
    pub shadow_maps: ShadowMaps,
}

/// A pipeline of `layout`, drawing at `sample_count` samples, depth-tested; made through
/// `cache` where there is one (`pipeline_cache`).
pub(super) fn scene_pipeline(
    device: &wgpu::Device,
    cache: Option<&wgpu::PipelineCache>,
    layout: &wgpu::PipelineLayout,
    sample_count: u32,
    spec: PipelineSpec,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: spec.module,
            entry_point: Some(spec.entry.0),
            compilation_options: Default::default(),
            buffers: spec.buffers,
        },
        primitive: spec.primitive,
        depth_stencil: Some(depth_test(spec.depth_write)),
        multisample: wgpu::MultisampleState {
            count: sample_count,
            mask: !0,
            alpha_to_coverage_enabled: false,
        },
        fragment: Some(wgpu::FragmentState {
            module: spec.module,
            entry_point: Some(spec.entry.1),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: spec.shadow_maps.constants(),
                ..Default::default()
            },
            targets: &[spec.target],
        }),
        multiview_mask: None,
        cache,
    })
}

/// Depth tested with `Less`; written only by opaque geometry.
pub(super) fn depth_test(write: bool) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(wgpu::CompareFunction::Less),
        stencil: Default::default(),
        bias: Default::default(),
    }
}
