//! The 3D view as an egui widget: the scene is rendered (with depth and MSAA, as headless)
//! into a texture of its own, registered with egui as a native texture, and `show` lays that
//! out like any image. Several views can share a window, each with its own `SceneView`; the
//! window and the UI tests (egui_kittest's wgpu renderer) paint it the same way.
//!
//! Per frame, in this order: egui runs the UI (which decides the view's rectangle and shows
//! last frame's texture id there), `SceneView::paint` renders this frame's scene into the
//! texture at that size, then egui paints; the texture is ready because its commands are
//! submitted first.

use crate::render::offscreen::OFFSCREEN_FORMAT;
use crate::render::{DrawData, FrameBuffers, RenderTargets, SceneRenderer};

/// `OFFSCREEN_FORMAT` (sRGB) without the sRGB decoding.
const EGUI_VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The GPU side of one 3D view.
pub struct SceneView {
    renderer: SceneRenderer,
    buffers: FrameBuffers,
    target: Option<ViewTexture>,
    texture_id: Option<egui::TextureId>,
}

struct ViewTexture {
    size: (u32, u32),
    /// Keeps the texture alive as long as egui may sample it.
    _texture: wgpu::Texture,
    /// The sRGB view the scene renders into (the hardware encodes its linear output).
    view: wgpu::TextureView,
    /// The same bytes read as plain unorm, for egui, which expects textures that are not
    /// sRGB-aware and treats what it samples as gamma-encoded.
    egui_view: wgpu::TextureView,
    targets: RenderTargets,
}

impl SceneView {
    /// `samples`: 4 for MSAA where the device has it, 1 for exact, repeatable images.
    pub fn new(device: &wgpu::Device, samples: u32) -> SceneView {
        let renderer = SceneRenderer::new(device, OFFSCREEN_FORMAT, samples);
        let buffers = renderer.frame_buffers(device);
        SceneView {
            renderer,
            buffers,
            target: None,
            texture_id: None,
        }
    }

    /// The scene renderer (offscreen format), for screenshots on the same device.
    pub fn renderer(&self) -> &SceneRenderer {
        &self.renderer
    }

    /// The texture egui shows for this view, once the first frame is painted.
    pub fn texture_id(&self) -> Option<egui::TextureId> {
        self.texture_id
    }

    /// Renders `draw` into the view's texture of `size` pixels, (re)creating and registering
    /// the texture when the size changed. Returns the commands to submit before egui's.
    pub fn paint(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        egui_renderer: &mut egui_wgpu::Renderer,
        size: (u32, u32),
        draw: &DrawData,
    ) -> wgpu::CommandBuffer {
        let size = (size.0.max(1), size.1.max(1));
        if self
            .target
            .as_ref()
            .is_none_or(|target| target.size != size)
        {
            let target = self.create_target(device, size);
            match self.texture_id {
                Some(id) => egui_renderer.update_egui_texture_from_wgpu_texture(
                    device,
                    &target.egui_view,
                    wgpu::FilterMode::Linear,
                    id,
                ),
                None => {
                    self.texture_id = Some(egui_renderer.register_native_texture(
                        device,
                        &target.egui_view,
                        wgpu::FilterMode::Linear,
                    ))
                }
            }
            self.target = Some(target);
        }
        let target = self.target.as_ref().expect("created above");
        self.renderer
            .prepare(device, queue, draw, &mut self.buffers);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("3D view"),
        });
        self.renderer.render(
            &mut encoder,
            &target.targets,
            &target.view,
            draw,
            &self.buffers,
        );
        encoder.finish()
    }

    fn create_target(&self, device: &wgpu::Device, size: (u32, u32)) -> ViewTexture {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("3D view colour"),
            size: wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: OFFSCREEN_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[EGUI_VIEW_FORMAT],
        });
        let view = texture.create_view(&Default::default());
        let egui_view = texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(EGUI_VIEW_FORMAT),
            ..Default::default()
        });
        ViewTexture {
            size,
            targets: RenderTargets::new(device, &self.renderer, size.0, size.1),
            _texture: texture,
            view,
            egui_view,
        }
    }
}

/// Shows the view's texture filling `rect` (the 3D view's place in the layout); before the
/// first frame is painted, the background colour of `theme`.
pub fn show(
    ui: &mut egui::Ui,
    rect: egui::Rect,
    texture: Option<egui::TextureId>,
    theme: crate::stage::Theme,
) {
    match texture {
        Some(id) => {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            ui.painter().image(id, rect, uv, egui::Color32::WHITE);
        }
        None => {
            let [r, g, b] = theme.background().to_array();
            ui.painter()
                .rect_filled(rect, 0.0, egui::Rgba::from_rgb(r, g, b));
        }
    }
}
