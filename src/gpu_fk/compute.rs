//! What the FK kernels share: checking an adapter can run them, bind group layouts of storage
//! buffers, and compute pipelines from a WGSL module's entry points.

use super::GpuFkError;
use crate::render::Gpu;

/// Whether `gpu` runs compute shaders that bind `needed` storage buffers.
pub(super) fn check_adapter(gpu: &Gpu, needed: u32) -> Result<(), GpuFkError> {
    let adapter = || gpu.adapter.get_info().name;
    let downlevel = gpu.adapter.get_downlevel_capabilities();
    if !downlevel
        .flags
        .contains(wgpu::DownlevelFlags::COMPUTE_SHADERS)
    {
        return Err(GpuFkError::NoCompute { adapter: adapter() });
    }
    let available = gpu.device.limits().max_storage_buffers_per_shader_stage;
    if available < needed {
        return Err(GpuFkError::TooFewStorageBuffers {
            adapter: adapter(),
            available,
            needed,
        });
    }
    Ok(())
}

/// A layout of storage buffers at these (binding, read-only) slots, for compute.
pub(super) fn storage_layout(
    device: &wgpu::Device,
    label: &str,
    bindings: &[(u32, bool)],
) -> wgpu::BindGroupLayout {
    let entries: Vec<wgpu::BindGroupLayoutEntry> = bindings
        .iter()
        .map(|&(binding, read_only)| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        })
        .collect();
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &entries,
    })
}

/// The compute pipeline of `entry` in `module`, over one bind group of `layout`.
pub(super) fn pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::BindGroupLayout,
    entry: &str,
) -> wgpu::ComputePipeline {
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(entry),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: Some(&pipeline_layout),
        module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    })
}
