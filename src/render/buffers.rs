//! GPU buffers the renderer keeps: lists that grow when a frame needs more room and are
//! otherwise reused (so a frame creates no buffers), and meshes uploaded once.

use bytemuck::Pod;
use wgpu::util::DeviceExt;

use super::mesh::Mesh;

/// A buffer of `size` bytes, filled later by the queue (GPU FK's buffers too).
pub(crate) fn unmapped_buffer(
    device: &wgpu::Device,
    label: &str,
    size: u64,
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage,
        mapped_at_creation: false,
    })
}

/// A vertex buffer that grows when a frame needs more room and is otherwise reused.
pub(super) struct GrowingBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    pub(super) buffer: wgpu::Buffer,
    capacity: u64,
    /// Items in the last upload.
    pub(super) len: u32,
}

impl GrowingBuffer {
    /// A vertex buffer.
    pub(super) fn new(
        device: &wgpu::Device,
        label: &'static str,
        initial_bytes: u64,
    ) -> GrowingBuffer {
        GrowingBuffer::with_usage(device, label, initial_bytes, wgpu::BufferUsages::VERTEX)
    }

    pub(super) fn with_usage(
        device: &wgpu::Device,
        label: &'static str,
        initial_bytes: u64,
        usage: wgpu::BufferUsages,
    ) -> GrowingBuffer {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        GrowingBuffer {
            label,
            usage,
            buffer: unmapped_buffer(device, label, initial_bytes, usage),
            capacity: initial_bytes,
            len: 0,
        }
    }

    /// Uploads `parts` back to back, as one list. Returns whether the buffer was made anew
    /// (bind groups holding it must be too).
    pub(super) fn write<T: Pod>(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        parts: &[&[T]],
    ) -> bool {
        let item_size = std::mem::size_of::<T>() as u64;
        let count: usize = parts.iter().map(|part| part.len()).sum();
        let needed = count as u64 * item_size;
        let grown = needed > self.capacity;
        if grown {
            self.capacity = needed.next_power_of_two().max(self.capacity * 2);
            self.buffer = unmapped_buffer(device, self.label, self.capacity, self.usage);
        }
        let mut offset = 0;
        for part in parts.iter().filter(|part| !part.is_empty()) {
            queue.write_buffer(&self.buffer, offset, bytemuck::cast_slice(part));
            offset += part.len() as u64 * item_size;
        }
        self.len = count as u32;
        grown
    }
}

pub(super) struct GpuMesh {
    pub(super) vertices: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
    pub(super) index_count: u32,
}

impl GpuMesh {
    pub(super) fn new(device: &wgpu::Device, label: &str, mesh: &Mesh) -> GpuMesh {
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
