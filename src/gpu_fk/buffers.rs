//! The tables on the GPU: storage buffers made once from `MotionTables` and read by every
//! dispatch of the FK pass.

use wgpu::util::DeviceExt;

use super::GpuFkError;
use super::tables::MotionTables;
use crate::render::Gpu;

/// Motion values, skeletons and points, resident on the GPU.
pub struct GpuMotion {
    pub(crate) values: wgpu::Buffer,
    pub(crate) skeletons: wgpu::Buffer,
    pub(crate) points: wgpu::Buffer,
    /// Kept from the tables: how many outputs (and of them joints) each skeleton writes, and
    /// how many frames its motion has, to check dispatches on the CPU.
    pub(crate) point_counts: Vec<u32>,
    pub(crate) joint_counts: Vec<u32>,
    pub(crate) frame_counts: Vec<u32>,
}

impl GpuMotion {
    pub fn upload(gpu: &Gpu, tables: &MotionTables) -> Result<GpuMotion, GpuFkError> {
        let storage = |label: &str, contents: &[u8]| -> Result<wgpu::Buffer, GpuFkError> {
            check_binding_size(gpu, label, contents.len() as u64)?;
            // An empty binding is not allowed: a table with nothing in it still gets 4 bytes.
            let contents = if contents.is_empty() {
                &[0u8; 4][..]
            } else {
                contents
            };
            Ok(gpu
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage: wgpu::BufferUsages::STORAGE,
                }))
        };
        Ok(GpuMotion {
            values: storage("fk motion values", bytemuck::cast_slice(&tables.values))?,
            skeletons: storage("fk skeletons", bytemuck::cast_slice(&tables.skeletons))?,
            points: storage("fk points", bytemuck::cast_slice(&tables.points))?,
            point_counts: tables.skeletons.iter().map(|s| s.point_count).collect(),
            joint_counts: tables.skeletons.iter().map(|s| s.joint_count).collect(),
            frame_counts: tables.skeletons.iter().map(|s| s.frame_count).collect(),
        })
    }
}

/// A storage binding larger than the device allows fails at bind time with a validation
/// error; say so before, with the sizes.
pub(crate) fn check_binding_size(gpu: &Gpu, what: &str, bytes: u64) -> Result<(), GpuFkError> {
    let limits = gpu.device.limits();
    let limit = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size);
    if bytes > limit {
        return Err(GpuFkError::BufferTooLarge {
            what: what.to_owned(),
            bytes,
            limit,
        });
    }
    Ok(())
}
