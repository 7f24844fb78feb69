//! What the FK kernels share: checking an adapter can run them, bind group layouts of storage
//! (and uniform) buffers, and compute pipelines from a WGSL module's entry points.

use std::time::Duration;

use super::GpuFkError;
use crate::render::Gpu;

/// Lavapipe is slow, and a hang must become an error, not a stuck command.
const GPU_TIMEOUT: Duration = Duration::from_secs(60);

/// Submits `encoder` with a copy of the first `bytes` of `source` (COPY_SRC usage) after its
/// work, waits for it and returns them: for readback (`positions --fk gpu`, tests), not for
/// frames.
pub(super) fn read_back(
    gpu: &Gpu,
    mut encoder: wgpu::CommandEncoder,
    source: &wgpu::Buffer,
    bytes: u64,
) -> Result<Vec<u8>, GpuFkError> {
    let readback = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("fk readback"),
        size: bytes,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    encoder.copy_buffer_to_buffer(source, 0, &readback, 0, bytes);
    let submission = gpu.queue.submit([encoder.finish()]);
    let (sender, mapped) = std::sync::mpsc::channel();
    readback
        .slice(..)
        .map_async(wgpu::MapMode::Read, move |result| {
            // A send to a dropped receiver only means the wait below already gave up.
            let _ = sender.send(result);
        });
    gpu.device
        .poll(wgpu::PollType::Wait {
            submission_index: Some(submission),
            timeout: Some(GPU_TIMEOUT),
        })
        .map_err(|error| GpuFkError::Wait(error.to_string()))?;
    match mapped.try_recv() {
        Ok(Ok(())) => {}
        Ok(Err(error)) => return Err(GpuFkError::Map(error.to_string())),
        Err(_) => return Err(GpuFkError::Map("the map callback did not run".into())),
    }
    // An uncaptured validation error leaves the output unwritten: report it, not zeros.
    if let Some(error) = gpu.take_error() {
        return Err(GpuFkError::Device(error));
    }
    let data = readback
        .slice(..)
        .get_mapped_range()
        .map_err(|error| GpuFkError::Map(error.to_string()))?
        .to_vec();
    readback.unmap();
    Ok(data)
}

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
    layout(device, label, bindings, &[])
}

/// The same with uniform buffers at `uniforms` too.
pub(super) fn layout(
    device: &wgpu::Device,
    label: &str,
    storage: &[(u32, bool)],
    uniforms: &[u32],
) -> wgpu::BindGroupLayout {
    let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let entries: Vec<wgpu::BindGroupLayoutEntry> = storage
        .iter()
        .map(|&(binding, read_only)| entry(binding, wgpu::BufferBindingType::Storage { read_only }))
        .chain(
            uniforms
                .iter()
                .map(|&binding| entry(binding, wgpu::BufferBindingType::Uniform)),
        )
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
