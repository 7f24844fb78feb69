//! Text over a finished image: the `--label` of `kinema render`. egui lays it out and
//! rasterises it with epaint's default font (egui is here for the window anyway, so images
//! need no font of their own), and egui_wgpu paints it into the image's texture after the
//! scene pass, keeping what is there.
//!
//! egui blends in gamma space and expects a target that does not encode sRGB, so the texture
//! is painted through a plain-unorm view of its bytes (`offscreen::TEXT_VIEW_FORMAT`), as the
//! window's egui shows the 3D view.

use egui::{Align2, Color32, FontId, Pos2, Rect, Vec2};

/// Text height as a fraction of the image's height, and its bounds in pixels: small beside
/// the figure, yet legible in a 180-pixel thumbnail and not huge in a 4K still.
const TEXT_HEIGHT: f32 = 0.024;
const MIN_TEXT_PIXELS: f32 = 11.0;
const MAX_TEXT_PIXELS: f32 = 48.0;
/// The font size in points; the scale factor makes it the wanted pixel height.
const FONT_POINTS: f32 = 13.0;

/// One line of text in the top-left corner (may be empty), and names placed over the image
/// (a contact sheet's, each under its cell).
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    pub text: String,
    /// sRGB, not premultiplied.
    pub color: [u8; 4],
    pub names: Vec<PlacedName>,
}

/// A name centred under `at` (pixels from the top left), cut with an ellipsis to `width`
/// pixels, its size following that width.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedName {
    pub text: String,
    pub at: [f32; 2],
    pub width: f32,
}

/// egui's context and renderer, kept so the font atlas is uploaded once.
pub struct TextPainter {
    context: egui::Context,
    renderer: egui_wgpu::Renderer,
}

impl TextPainter {
    /// For targets viewed as `format` (not sRGB: see the module notes).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> TextPainter {
        TextPainter {
            context: egui::Context::default(),
            renderer: egui_wgpu::Renderer::new(
                device,
                format,
                egui_wgpu::RendererOptions::PREDICTABLE,
            ),
        }
    }

    /// Records `label` painted over `target` (`size` pixels).
    pub fn paint(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &wgpu::TextureView,
        size: (u32, u32),
        label: &Label,
    ) -> wgpu::CommandBuffer {
        let (width, height) = (size.0.max(1), size.1.max(1));
        let text_pixels = (height as f32 * TEXT_HEIGHT).clamp(MIN_TEXT_PIXELS, MAX_TEXT_PIXELS);
        let pixels_per_point = text_pixels / FONT_POINTS;
        let screen_points = Vec2::new(width as f32, height as f32) / pixels_per_point;
        let mut input = egui::RawInput {
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, screen_points)),
            ..Default::default()
        };
        input
            .viewports
            .entry(egui::ViewportId::ROOT)
            .or_default()
            .native_pixels_per_point = Some(pixels_per_point);
        let [r, g, b, a] = label.color;
        let mut output = self.context.run_pass(input, |context| {
            let margin = FONT_POINTS * 0.6;
            let painter = context.layer_painter(egui::LayerId::background());
            let color = Color32::from_rgba_unmultiplied(r, g, b, a);
            painter.text(
                Pos2::new(margin, margin),
                Align2::LEFT_TOP,
                &label.text,
                FontId::proportional(FONT_POINTS),
                color,
            );
            for name in &label.names {
                let width = name.width / pixels_per_point;
                let points = (name.width / 11.0).clamp(9.0, 16.0) / pixels_per_point;
                let mut job = egui::text::LayoutJob::single_section(
                    name.text.clone(),
                    egui::TextFormat::simple(FontId::proportional(points), color),
                );
                job.wrap = egui::text::TextWrapping::truncate_at_width(width);
                let galley = painter.layout_job(job);
                let at = Pos2::new(name.at[0], name.at[1]) / pixels_per_point;
                painter.galley(at - Vec2::new(galley.size().x * 0.5, 0.0), galley, color);
            }
        });
        for (id, deltas) in &output.textures_delta.set {
            for delta in deltas {
                self.renderer.update_texture(device, queue, *id, delta);
            }
        }
        let shapes = std::mem::take(&mut output.shapes);
        let jobs = self.context.tessellate(shapes, output.pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [width, height],
            pixels_per_point: output.pixels_per_point,
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("label"),
        });
        // Paint callbacks would return command buffers of their own; a label has none.
        let _ = self
            .renderer
            .update_buffers(device, queue, &mut encoder, &jobs, &screen);
        {
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("label"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: target,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Load,
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                })
                .forget_lifetime();
            self.renderer.render(&mut pass, &jobs, &screen);
        }
        for id in &output.textures_delta.free {
            self.renderer.free_texture(id);
        }
        // Applied above; epaint checks that none is dropped unapplied.
        output.textures_delta.clear();
        encoder.finish()
    }
}
