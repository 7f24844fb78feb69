//! The tables on the GPU: storage buffers made from `MotionTables` and read by every dispatch
//! of the FK pass. `upload` makes them once; `append` adds more tables after them (a library
//! whose files arrive over time), growing a buffer, with what it holds copied, when it is full.

use super::GpuFkError;
use super::tables::{Bases, MotionTables};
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
    /// Values, skeletons and points held.
    lengths: Bases,
}

const USAGE: wgpu::BufferUsages = wgpu::BufferUsages::STORAGE
    .union(wgpu::BufferUsages::COPY_DST)
    .union(wgpu::BufferUsages::COPY_SRC);

/// An empty binding is not allowed: a table with nothing in it still gets this many bytes.
const MIN_BYTES: u64 = 256;

fn buffer(gpu: &Gpu, label: &str, size: u64) -> wgpu::Buffer {
    gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(MIN_BYTES),
        usage: USAGE,
        mapped_at_creation: false,
    })
}

impl GpuMotion {
    pub fn upload(gpu: &Gpu, tables: &MotionTables) -> Result<GpuMotion, GpuFkError> {
        let mut motion = GpuMotion {
            values: buffer(
                gpu,
                "fk motion values",
                size_of_val(&tables.values[..]) as u64,
            ),
            skeletons: buffer(
                gpu,
                "fk skeletons",
                size_of_val(&tables.skeletons[..]) as u64,
            ),
            points: buffer(gpu, "fk points", size_of_val(&tables.points[..]) as u64),
            point_counts: Vec::new(),
            joint_counts: Vec::new(),
            frame_counts: Vec::new(),
            lengths: Bases::default(),
        };
        motion.append(gpu, tables)?;
        Ok(motion)
    }

    /// Empty tables to fill and `append`: their indices go on from these.
    pub fn next_tables(&self) -> MotionTables {
        MotionTables::after(self.lengths)
    }

    /// Adds `tables` (from `next_tables`, or `MotionTables::new` on empty tables) after what
    /// is held. Bind groups made before may name buffers this replaced: make them again.
    pub fn append(&mut self, gpu: &Gpu, tables: &MotionTables) -> Result<(), GpuFkError> {
        if tables.bases != self.lengths {
            // Indices made for other tables would read the wrong rows: a bug, not input.
            return Err(GpuFkError::Device(format!(
                "tables made after {:?} appended after {:?}",
                tables.bases, self.lengths
            )));
        }
        let lengths = Bases {
            values: self.lengths.values + tables.values.len(),
            skeletons: self.lengths.skeletons + tables.skeletons.len(),
            points: self.lengths.points + tables.points.len(),
        };
        let held = self.lengths;
        append_bytes(
            gpu,
            "fk motion values",
            &mut self.values,
            bytes_of(&tables.values, held.values),
        )?;
        append_bytes(
            gpu,
            "fk skeletons",
            &mut self.skeletons,
            bytes_of(&tables.skeletons, held.skeletons),
        )?;
        append_bytes(
            gpu,
            "fk points",
            &mut self.points,
            bytes_of(&tables.points, held.points),
        )?;
        self.point_counts
            .extend(tables.skeletons.iter().map(|s| s.point_count));
        self.joint_counts
            .extend(tables.skeletons.iter().map(|s| s.joint_count));
        self.frame_counts
            .extend(tables.skeletons.iter().map(|s| s.frame_count));
        self.lengths = lengths;
        Ok(())
    }

    /// Bytes of every table held.
    pub fn bytes(&self) -> u64 {
        (self.lengths.values * size_of::<f32>()
            + self.lengths.skeletons * size_of::<super::gpu_data::FkSkeleton>()
            + self.lengths.points * size_of::<super::gpu_data::FkPoint>()) as u64
    }
}

/// Rows to append and the byte offset they go at, after `held` rows of the same type.
struct Appended<'a> {
    offset: u64,
    bytes: &'a [u8],
}

fn bytes_of<T: bytemuck::Pod>(rows: &[T], held: usize) -> Appended<'_> {
    Appended {
        offset: (held * size_of::<T>()) as u64,
        bytes: bytemuck::cast_slice(rows),
    }
}

/// Writes `appended` into `buffer` at its offset, first moving what `buffer` holds into a
/// buffer twice as large (or as large as needed) when it does not fit.
fn append_bytes(
    gpu: &Gpu,
    label: &str,
    buffer: &mut wgpu::Buffer,
    appended: Appended<'_>,
) -> Result<(), GpuFkError> {
    let end = appended.offset + appended.bytes.len() as u64;
    check_binding_size(gpu, label, end)?;
    if end > buffer.size() {
        let limits = gpu.device.limits();
        let limit = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        let size = (buffer.size() * 2).max(end).min(limit);
        let grown = self::buffer(gpu, label, size);
        if appended.offset > 0 {
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            encoder.copy_buffer_to_buffer(buffer, 0, &grown, 0, appended.offset);
            gpu.queue.submit([encoder.finish()]);
        }
        *buffer = grown;
    }
    if !appended.bytes.is_empty() {
        gpu.queue
            .write_buffer(buffer, appended.offset, appended.bytes);
    }
    Ok(())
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
