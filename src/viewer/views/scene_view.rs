//! The 3D view as an egui widget: the scene is rendered (with depth and MSAA, as headless)
//! into a texture of its own, registered with egui as a native texture, and `show` lays that
//! out like any image. Several views can share a window, each with its own `SceneView`; the
//! window and the UI tests (egui_kittest's wgpu renderer) paint it the same way.
//!
//! Per frame, in this order: egui runs the UI (which decides the view's rectangle and shows
//! last frame's texture id there), `SceneView::paint` renders this frame's scene into the
//! texture at that size, then egui paints; the texture is ready because its commands are
//! submitted first.
//!
//! On a software adapter (lavapipe, llvmpipe) the first frames are drawn quickly: with one
//! sample and no shadow map, while the view's own renderer (MSAA) is built on a thread. Such
//! an adapter compiles a pipeline's shaders when it first draws with it, not when it is
//! created, so the launch's first frame would otherwise wait for the MSAA and shadow
//! pipelines to compile and rasterise, the larger part of its time (docs/performance.md,
//! "Launch, phase by phase"). A GPU compiles at creation, and draws the full look at once.

use crate::render::offscreen::OFFSCREEN_FORMAT;
use crate::render::{DrawData, FrameBuffers, RenderTargets, SceneRenderer, ShadowMaps};

/// `OFFSCREEN_FORMAT` (sRGB) without the sRGB decoding.
const EGUI_VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The GPU side of one 3D view.
pub struct SceneView {
    renderer: SceneRenderer,
    buffers: FrameBuffers,
    target: Option<ViewTexture>,
    texture_id: Option<egui::TextureId>,
    coming: Coming,
}

/// The renderer a view started quickly is to draw with.
enum Coming {
    /// None: the view draws with its own renderer already.
    Nothing,
    /// Built once the first frame is painted, at this many samples, through this cache.
    After(u32, Option<wgpu::PipelineCache>),
    Building(std::thread::JoinHandle<SceneRenderer>),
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
        SceneView::with_renderer(
            device,
            SceneRenderer::new(device, OFFSCREEN_FORMAT, samples),
        )
    }

    /// A view drawing at `samples` where `adapter` compiles as it creates pipelines; where it
    /// compiles at first draw (a software adapter), a view whose first frames are drawn with
    /// one sample and no shadow map while its renderer at `samples` is built on a thread.
    pub fn quick_to_start(
        device: &wgpu::Device,
        adapter: &wgpu::Adapter,
        samples: u32,
        cache: Option<wgpu::PipelineCache>,
    ) -> SceneView {
        let compiles_at_first_draw = adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let renderer = |samples, shadow_maps| {
            SceneRenderer::with_cache(
                device,
                cache.as_ref(),
                OFFSCREEN_FORMAT,
                samples,
                shadow_maps,
            )
        };
        if !compiles_at_first_draw {
            return SceneView::with_renderer(device, renderer(samples, ShadowMaps::Sampled));
        }
        // Its quick frames have no shadow map, so its pipelines go without the sampling:
        // less to compile even where the view draws at one sample anyway.
        SceneView {
            coming: Coming::After(samples, cache.clone()),
            ..SceneView::with_renderer(device, renderer(1, ShadowMaps::CompiledOut))
        }
    }

    fn with_renderer(device: &wgpu::Device, renderer: SceneRenderer) -> SceneView {
        let buffers = renderer.frame_buffers(device);
        SceneView {
            renderer,
            buffers,
            target: None,
            texture_id: None,
            coming: Coming::Nothing,
        }
    }

    /// Whether this view still draws with the quick renderer of `quick_to_start`.
    pub fn is_quick(&self) -> bool {
        !matches!(self.coming, Coming::Nothing)
    }

    /// Waits for the renderer of `quick_to_start` and draws with it from the next frame on
    /// (at once where it is not asked for yet): for tests and screenshots.
    pub fn finish_starting(&mut self, device: &wgpu::Device) {
        if let Coming::After(samples, cache) = &self.coming {
            self.coming = Coming::Building(build_on_thread(device, *samples, cache.clone()));
        }
        if let Coming::Building(building) = std::mem::replace(&mut self.coming, Coming::Nothing) {
            self.adopt(device, building);
        }
    }

    /// Swaps in the renderer built on a thread once it is done; starts building it from the
    /// second frame on (the first is painted without a thread beside it).
    fn advance_start(&mut self, device: &wgpu::Device) {
        match std::mem::replace(&mut self.coming, Coming::Nothing) {
            Coming::After(samples, cache) if self.target.is_some() => {
                self.coming = Coming::Building(build_on_thread(device, samples, cache));
            }
            Coming::Building(building) if building.is_finished() => self.adopt(device, building),
            other => self.coming = other,
        }
    }

    fn adopt(&mut self, device: &wgpu::Device, building: std::thread::JoinHandle<SceneRenderer>) {
        match building.join() {
            Ok(renderer) => {
                self.buffers = renderer.frame_buffers(device);
                self.renderer = renderer;
                // Its targets have its sample count; the texture id egui shows stays.
                self.target = None;
            }
            // The quick renderer draws on; the panic was printed where it happened.
            Err(_) => log::error!("building the 3D view's renderer failed"),
        }
    }

    /// The scene renderer (offscreen format), for screenshots on the same device.
    pub fn renderer(&self) -> &SceneRenderer {
        &self.renderer
    }

    /// Shows the view's image under `id`, a texture id registered before the view was made
    /// (`window::placeholder_texture`); a view that has its own keeps it.
    pub fn show_as(&mut self, id: egui::TextureId) {
        // Its image is made (and `id` pointed at it) when it first paints.
        self.texture_id.get_or_insert(id);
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
        // The quick renderer passes over `draw`'s shadow map itself (`ShadowMaps::CompiledOut`).
        self.advance_start(device);
        self.fit_texture(device, egui_renderer, size);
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

    /// Gives the view a texture of `size` pixels registered with egui (its id kept when it
    /// is made again at another size), unless it has one of that size.
    fn fit_texture(
        &mut self,
        device: &wgpu::Device,
        egui_renderer: &mut egui_wgpu::Renderer,
        size: (u32, u32),
    ) {
        let size = (size.0.max(1), size.1.max(1));
        if self
            .target
            .as_ref()
            .is_some_and(|target| target.size == size)
        {
            return;
        }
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

/// The view's renderer at `samples`, built on a thread of its own.
fn build_on_thread(
    device: &wgpu::Device,
    samples: u32,
    cache: Option<wgpu::PipelineCache>,
) -> std::thread::JoinHandle<SceneRenderer> {
    let device = device.clone();
    std::thread::spawn(move || {
        SceneRenderer::with_cache(
            &device,
            cache.as_ref(),
            OFFSCREEN_FORMAT,
            samples,
            ShadowMaps::Sampled,
        )
    })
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
