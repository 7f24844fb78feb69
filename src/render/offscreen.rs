//! Offscreen rendering: the scene into a texture, read back as RGBA8 pixels. Used by
//! `kinema render`, its benchmark and the GPU tests; no display needed.
//!
//! The texture holds colour premultiplied by alpha (the renderer's blending); `read` turns it
//! into straight alpha, as PNG stores it, so a transparent background comes out with real
//! alpha: 0 where nothing was drawn, 255 on the figure, between at soft edges and ghosts.

use std::path::Path;
use std::time::{Duration, Instant};

use super::DrawData;
use super::Gpu;
use super::scene::{FrameBuffers, RenderTargets, SceneRenderer};
use super::text::{Label, TextPainter};

/// The colour format offscreen images are rendered in: sRGB, so the shaders write linear.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// The same bytes without sRGB encoding, for text (see `text`).
pub const TEXT_VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// How long the GPU may take to finish one frame before we call it hung. Lavapipe on two
/// cores takes well under a second for the largest crowds the tests draw.
const GPU_TIMEOUT: Duration = Duration::from_secs(60);

#[derive(Debug, thiserror::Error)]
pub enum OffscreenError {
    #[error("the GPU did not finish the frame: {0}")]
    Poll(#[from] wgpu::PollError),
    #[error("cannot read the image back from the GPU: {0}")]
    Map(String),
    #[error("GPU error: {0}")]
    Gpu(String),
    #[error(transparent)]
    Setup(#[from] super::GpuError),
}

/// Tightly packed RGBA8 pixels, top row first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

impl Image {
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
            self.pixels[i + 3],
        ]
    }

    pub fn save_png(&self, path: &Path) -> std::io::Result<()> {
        let file = std::io::BufWriter::new(std::fs::File::create(path)?);
        let mut encoder = png::Encoder::new(file, self.width, self.height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder.write_header().map_err(std::io::Error::other)?;
        writer
            .write_image_data(&self.pixels)
            .map_err(std::io::Error::other)?;
        writer.finish().map_err(std::io::Error::other)
    }
}

/// Where the time of one frame went.
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameTiming {
    /// Uploading instances and recording commands.
    pub encode: Duration,
    /// From submission until the GPU finished the frame.
    pub gpu: Duration,
}

/// A buffer one image is copied into and mapped from. The export keeps several, so that the
/// GPU draws the next frame while the CPU reads an earlier one; `Offscreen` keeps one of its
/// own for `read`.
pub struct Readback {
    buffer: wgpu::Buffer,
    width: u32,
    height: u32,
    padded_row_bytes: u32,
}

/// A copy into a `Readback` that was submitted and asked to be mapped; `Readback::wait`
/// finishes it.
#[must_use = "a pending read leaves its buffer mapped or mapping until waited for"]
pub struct PendingRead {
    submission: wgpu::SubmissionIndex,
    mapped: std::sync::mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
}

impl Readback {
    pub fn new(gpu: &Gpu, width: u32, height: u32) -> Readback {
        let (width, height) = (width.max(1), height.max(1));
        // Texture-to-buffer copies need rows aligned to 256 bytes; `wait` strips the padding.
        let padded_row_bytes = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("offscreen readback"),
            size: u64::from(padded_row_bytes) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Readback {
            buffer,
            width,
            height,
            padded_row_bytes,
        }
    }

    /// Records the copy of `texture` (of this buffer's size) into the buffer.
    fn record_copy(&self, encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture) {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row_bytes),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
    }

    /// Asks for the buffer to be mapped once `submission` (which copies into it) is done.
    /// Mapping must follow the submit: a buffer pending a map cannot be used by a submission.
    fn begin_map(&self, submission: wgpu::SubmissionIndex) -> PendingRead {
        let (sender, mapped) = std::sync::mpsc::channel();
        self.buffer
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |result| {
                // `wait` holds the receiver until the callback ran or the wait failed; a
                // send to a dropped receiver only means no one wants the pixels any more.
                let _ = sender.send(result);
            });
        PendingRead { submission, mapped }
    }

    /// Waits for `pending` and returns the image, tightly packed, in straight alpha; the
    /// buffer is free again.
    pub fn wait(&self, gpu: &Gpu, pending: PendingRead) -> Result<Image, OffscreenError> {
        self.wait_into(gpu, pending, Vec::new())
    }

    /// `wait`, into `pixels` (cleared first), so that an export can reuse spent frames' buffers.
    pub fn wait_into(
        &self,
        gpu: &Gpu,
        pending: PendingRead,
        mut pixels: Vec<u8>,
    ) -> Result<Image, OffscreenError> {
        gpu.device.poll(wgpu::PollType::Wait {
            submission_index: Some(pending.submission),
            timeout: Some(GPU_TIMEOUT),
        })?;
        match pending.mapped.try_recv() {
            Ok(Ok(())) => {}
            Ok(Err(error)) => return Err(OffscreenError::Map(error.to_string())),
            Err(_) => return Err(OffscreenError::Map("the map callback did not run".into())),
        }
        let row_bytes = (self.width * 4) as usize;
        pixels.clear();
        pixels.reserve(row_bytes * self.height as usize);
        {
            let mapped = self
                .buffer
                .slice(..)
                .get_mapped_range()
                .map_err(|error| OffscreenError::Map(error.to_string()))?;
            for row in mapped
                .chunks(self.padded_row_bytes as usize)
                .take(self.height as usize)
            {
                pixels.extend_from_slice(&row[..row_bytes]);
            }
        }
        self.buffer.unmap();
        unpremultiply(&mut pixels);
        Ok(Image {
            width: self.width,
            height: self.height,
            pixels,
        })
    }
}

/// A colour texture of one size, with what it takes to render into it and read it back.
pub struct Offscreen {
    width: u32,
    height: u32,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    /// `texture` as `TEXT_VIEW_FORMAT`, for labels.
    text_view: wgpu::TextureView,
    targets: RenderTargets,
    buffers: FrameBuffers,
    readback: Readback,
}

impl Offscreen {
    pub fn new(gpu: &Gpu, renderer: &SceneRenderer, width: u32, height: u32) -> Offscreen {
        let (width, height) = (width.max(1), height.max(1));
        let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("offscreen colour"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: renderer.color_format(),
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[TEXT_VIEW_FORMAT],
        });
        let view = texture.create_view(&Default::default());
        let text_view = texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(TEXT_VIEW_FORMAT),
            ..Default::default()
        });
        Offscreen {
            width,
            height,
            texture,
            view,
            text_view,
            targets: RenderTargets::new(&gpu.device, renderer, width, height),
            buffers: renderer.frame_buffers(&gpu.device),
            readback: Readback::new(gpu, width, height),
        }
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }

    /// A readback buffer of this target's size, for `submit`.
    pub fn new_readback(&self, gpu: &Gpu) -> Readback {
        Readback::new(gpu, self.width, self.height)
    }

    /// Uploads `draw` and records its passes, after what `earlier` holds (or into a new
    /// encoder).
    fn record(
        &mut self,
        gpu: &Gpu,
        renderer: &SceneRenderer,
        earlier: Option<wgpu::CommandEncoder>,
        draw: &DrawData,
    ) -> wgpu::CommandEncoder {
        renderer.prepare(&gpu.device, &gpu.queue, draw, &mut self.buffers);
        let mut encoder =
            earlier.unwrap_or_else(|| gpu.device.create_command_encoder(&Default::default()));
        renderer.render(&mut encoder, &self.targets, &self.view, draw, &self.buffers);
        encoder
    }

    /// Draws `draw` and waits for the GPU; the image stays on the GPU (see `read`).
    pub fn draw(
        &mut self,
        gpu: &Gpu,
        renderer: &SceneRenderer,
        draw: &DrawData,
    ) -> Result<FrameTiming, OffscreenError> {
        self.draw_after(gpu, renderer, None, draw)
    }

    /// As `draw`, recorded after what `earlier` holds (the compute pass that writes
    /// `draw.gpu_instances`), in one command buffer.
    pub fn draw_after(
        &mut self,
        gpu: &Gpu,
        renderer: &SceneRenderer,
        earlier: Option<wgpu::CommandEncoder>,
        draw: &DrawData,
    ) -> Result<FrameTiming, OffscreenError> {
        let started = Instant::now();
        let commands = self.record(gpu, renderer, earlier, draw).finish();
        let encoded = Instant::now();
        let submission = gpu.queue.submit([commands]);
        gpu.device.poll(wgpu::PollType::Wait {
            submission_index: Some(submission),
            timeout: Some(GPU_TIMEOUT),
        })?;
        Ok(FrameTiming {
            encode: encoded - started,
            gpu: encoded.elapsed(),
        })
    }

    /// Paints `label` over the last drawn image and waits for the GPU. `painter` must have
    /// been made for `TEXT_VIEW_FORMAT`.
    pub fn draw_label(
        &mut self,
        gpu: &Gpu,
        painter: &mut TextPainter,
        label: &Label,
    ) -> Result<(), OffscreenError> {
        let commands = painter.paint(
            &gpu.device,
            &gpu.queue,
            &self.text_view,
            (self.width, self.height),
            label,
        );
        let submission = gpu.queue.submit([commands]);
        gpu.device.poll(wgpu::PollType::Wait {
            submission_index: Some(submission),
            timeout: Some(GPU_TIMEOUT),
        })?;
        Ok(())
    }

    /// Draws `draw`, paints `label` over it if given (`painter` made for `TEXT_VIEW_FORMAT`),
    /// copies it into `readback` and returns without waiting: the GPU works while the caller
    /// builds the next frame or reads an earlier one. The texture and the instance buffers
    /// are shared by every frame in flight; the queue runs submissions in order, so the next
    /// frame's uploads and passes wait for this frame's copy. The frame is recorded after
    /// what `earlier` holds (the compute pass that writes `draw.gpu_instances`).
    pub fn submit(
        &mut self,
        gpu: &Gpu,
        renderer: &SceneRenderer,
        earlier: Option<wgpu::CommandEncoder>,
        draw: &DrawData,
        label: Option<(&mut TextPainter, &Label)>,
        readback: &Readback,
    ) -> PendingRead {
        let mut commands = vec![self.record(gpu, renderer, earlier, draw).finish()];
        if let Some((painter, label)) = label {
            commands.push(painter.paint(
                &gpu.device,
                &gpu.queue,
                &self.text_view,
                (self.width, self.height),
                label,
            ));
        }
        let mut copy = gpu.device.create_command_encoder(&Default::default());
        readback.record_copy(&mut copy, &self.texture);
        commands.push(copy.finish());
        let submission = gpu.queue.submit(commands);
        readback.begin_map(submission)
    }

    /// Copies the last drawn image back to the CPU, in straight alpha.
    pub fn read(&self, gpu: &Gpu) -> Result<Image, OffscreenError> {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        self.readback.record_copy(&mut encoder, &self.texture);
        let submission = gpu.queue.submit([encoder.finish()]);
        let pending = self.readback.begin_map(submission);
        self.readback.wait(gpu, pending)
    }
}

/// sRGB-encoded colour premultiplied by alpha (in linear light, where the GPU blended it) to
/// straight alpha, in place. Opaque pixels, all of them on an opaque background, are left as
/// they are; fully transparent ones become transparent black.
fn unpremultiply(pixels: &mut [u8]) {
    let to_linear = |v: u8| {
        let c = f32::from(v) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let to_srgb = |c: f32| {
        let c = c.clamp(0.0, 1.0);
        let v = if c <= 0.003_130_8 {
            c * 12.92
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        };
        (v * 255.0).round() as u8
    };
    for pixel in pixels.chunks_exact_mut(4) {
        match pixel[3] {
            255 => {}
            0 => pixel[..3].fill(0),
            alpha => {
                let alpha = f32::from(alpha) / 255.0;
                for channel in &mut pixel[..3] {
                    *channel = to_srgb(to_linear(*channel) / alpha);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::unpremultiply;

    #[test]
    fn premultiplied_pixels_become_straight_alpha() {
        // Opaque stays, transparent is black, half-covered white comes back white.
        let mut pixels = vec![10, 20, 30, 255, 9, 9, 9, 0, 188, 188, 188, 128];
        unpremultiply(&mut pixels);
        assert_eq!(&pixels[..8], &[10, 20, 30, 255, 0, 0, 0, 0]);
        assert!(pixels[8] >= 253, "{pixels:?}");
        assert_eq!(pixels[11], 128);
    }
}
