//! The tables on the GPU: storage buffers made from `MotionTables` and read by every dispatch
//! of the FK pass. `upload` makes them once; `append` adds more tables after them (a library
//! whose files arrive over time), growing a buffer, with what it holds copied, when it is full.
//! Motion values are in pages no larger than one binding may be (`MotionTables`); each page
//! has a small uniform with its number, which the FK kernel compares with each skeleton's.

use wgpu::util::DeviceExt;

use super::GpuFkError;
use super::fk_data::{FkPage, FkPoint, FkSkeleton};
use super::tables::{Bases, MotionTables};
use crate::render::Gpu;

/// One page of motion values and the uniform that names it.
pub(crate) struct Page {
    pub values: wgpu::Buffer,
    pub number: wgpu::Buffer,
}

/// Motion values, skeletons and points, resident on the GPU.
pub struct GpuMotion {
    pub(crate) pages: Vec<Page>,
    pub(crate) skeletons: wgpu::Buffer,
    pub(crate) points: wgpu::Buffer,
    /// Kept from the tables: how many outputs (and of them joints) each skeleton writes, and
    /// how many frames its motion has, to check dispatches on the CPU.
    pub(crate) point_counts: Vec<u32>,
    pub(crate) joint_counts: Vec<u32>,
    pub(crate) frame_counts: Vec<u32>,
    /// The last page and the values it holds; skeletons and points held.
    lengths: Bases,
    /// Values each page holds (a page a motion did not fit in is left part-filled).
    page_fills: Vec<usize>,
    /// Values a page holds at most: what one storage binding of this GPU reaches.
    page_values: usize,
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

/// The size a buffer of `current` bytes grows to when it must hold `needed`: twice as large,
/// or as large as needed, but no larger than one binding (`check_binding_size` refused more).
pub(super) fn grown_size(gpu: &Gpu, current: u64, needed: u64) -> u64 {
    (current * 2).max(needed).min(binding_limit(gpu))
}

/// The most bytes one storage binding of `gpu` covers, rounded down to a multiple of 256: a
/// driver may report 2^32 - 1, and a storage binding's size must be a multiple of 4.
fn binding_limit(gpu: &Gpu) -> u64 {
    let limits = gpu.device.limits();
    limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size)
        & !255
}

impl GpuMotion {
    /// Uploads `tables` (from `MotionTables::new`) as the first tables.
    pub fn upload(gpu: &Gpu, tables: &MotionTables) -> Result<GpuMotion, GpuFkError> {
        let values = binding_limit(gpu) as usize / size_of::<f32>();
        let mut motion = GpuMotion::empty(gpu, values);
        motion.append(gpu, tables)?;
        Ok(motion)
    }

    /// No tables yet, in pages of at most `page_values` values (fewer than the GPU binds:
    /// the tests make small ones to have many).
    #[doc(hidden)]
    pub fn empty(gpu: &Gpu, page_values: usize) -> GpuMotion {
        let most = binding_limit(gpu) as usize / size_of::<f32>();
        GpuMotion {
            pages: Vec::new(),
            skeletons: buffer(gpu, "fk skeletons", MIN_BYTES),
            points: buffer(gpu, "fk points", MIN_BYTES),
            point_counts: Vec::new(),
            joint_counts: Vec::new(),
            frame_counts: Vec::new(),
            lengths: Bases::default(),
            page_fills: Vec::new(),
            page_values: page_values.clamp(1, most.max(1)),
        }
    }

    /// Empty tables to fill and `append`: their indices go on from these, in pages this GPU
    /// can bind.
    pub fn next_tables(&self) -> MotionTables {
        MotionTables::after(self.lengths, self.page_values)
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
        let mut lengths = self.lengths;
        for (index, segment) in tables.segments.iter().enumerate() {
            let end = tables
                .segments
                .get(index + 1)
                .map_or(tables.values.len(), |next| next.start);
            let values = &tables.values[segment.start..end];
            let page_end = segment.page_offset + values.len();
            if page_end > self.page_values {
                return Err(GpuFkError::BufferTooLarge {
                    what: "a page of motion values".into(),
                    bytes: (page_end * size_of::<f32>()) as u64,
                    limit: (self.page_values * size_of::<f32>()) as u64,
                });
            }
            let page = segment.page as usize;
            while self.pages.len() <= page {
                let number = self.pages.len() as u32;
                self.pages.push(Page {
                    values: buffer(gpu, "fk motion values", MIN_BYTES),
                    number: gpu
                        .device
                        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                            label: Some("fk page number"),
                            contents: bytemuck::bytes_of(&FkPage {
                                number: [number, 0, 0, 0],
                            }),
                            usage: wgpu::BufferUsages::UNIFORM,
                        }),
                });
            }
            append_bytes(
                gpu,
                "fk motion values",
                &mut self.pages[page].values,
                bytes_of(values, segment.page_offset),
            )?;
            lengths.page = segment.page;
            lengths.values = page_end;
            self.page_fills.resize(self.pages.len(), 0);
            self.page_fills[page] = page_end;
        }
        append_bytes(
            gpu,
            "fk skeletons",
            &mut self.skeletons,
            bytes_of(&tables.skeletons, self.lengths.skeletons),
        )?;
        append_bytes(
            gpu,
            "fk points",
            &mut self.points,
            bytes_of(&tables.points, self.lengths.points),
        )?;
        lengths.skeletons += tables.skeletons.len();
        lengths.points += tables.points.len();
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
        let values: usize = self.page_fills.iter().sum();
        (values * size_of::<f32>()
            + self.lengths.skeletons * size_of::<FkSkeleton>()
            + self.lengths.points * size_of::<FkPoint>()) as u64
    }

    /// Pages of motion values held: FK dispatches once per page.
    pub fn page_count(&self) -> usize {
        self.pages.len()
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
        let grown = self::buffer(gpu, label, grown_size(gpu, buffer.size(), end));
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
    let limit = binding_limit(gpu);
    if bytes > limit {
        return Err(GpuFkError::BufferTooLarge {
            what: what.to_owned(),
            bytes,
            limit,
        });
    }
    Ok(())
}
