//! The window's side of a frame: its surface, GPU and egui (`WindowState`), the UI pass that
//! lays the panels out (`run_ui`) and the paint of the 3D views and egui into the surface
//! (`paint`). The event loop around it is `app`'s.

use std::sync::Arc;

use anyhow::Context as _;

use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use super::gpu_posing::GpuPosing;
use super::startup::Startup;
use super::surface::WindowSurface;
use crate::render::pipeline_cache::{DiskPipelineCache, default_dir};
use crate::render::{AdapterPreference, Gpu};
use crate::stage::PosedFigures;
use crate::viewer::Viewer;
use crate::viewer::views::scene_view::SceneView;

pub(super) struct WindowState {
    pub(super) window: Arc<Window>,
    pub(super) surface: WindowSurface,
    pub(super) gpu: Gpu,
    /// One per 3D view (`Viewer::panes`), made when first shown: compare's second view's
    /// with it. The first is built on a thread while egui starts and runs the first UI
    /// pass, and joined when the first frame paints (`scenes`).
    pub(super) scenes: Vec<SceneView>,
    first_scene: Option<std::thread::JoinHandle<SceneView>>,
    /// The texture id the first view shows, registered before that view exists so that the
    /// first UI pass lays it out (the view's image replaces the placeholder when it paints).
    first_texture: egui::TextureId,
    /// The multisampling both views render with.
    pub(super) samples: u32,
    pub(super) egui_state: egui_winit::State,
    pub(super) egui_renderer: egui_wgpu::Renderer,
    /// The figures posed on the GPU (`Viewer::posing`), made when first needed.
    pub(super) gpu_posing: GpuPosing,
    /// The pipelines the last launch made, where the backend keeps them; written again once
    /// the first view has all of its own (`keep_pipeline_cache`).
    pipeline_cache: Option<DiskPipelineCache>,
}

/// The UI's output for one frame, ready to paint.
pub(super) struct UiFrame {
    pub(super) shapes: Vec<egui::epaint::ClippedShape>,
    pub(super) pixels_per_point: f32,
    pub(super) free_after_paint: Vec<egui::TextureId>,
    pub(super) wants_repaint: bool,
}

/// The window's GPU: an instance with the display's handle (which GL needs to present), and
/// an adapter that can present to the window.
fn window_gpu(
    event_loop: &ActiveEventLoop,
    window: &Arc<Window>,
) -> anyhow::Result<(Gpu, wgpu::Surface<'static>)> {
    Ok(crate::render::gpu::in_backend_order(|backends| {
        let mut descriptor = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
            event_loop.owned_display_handle(),
        ));
        descriptor.backends = backends;
        let instance = wgpu::Instance::new(descriptor);
        let surface = instance.create_surface(Arc::clone(window))?;
        let gpu = Gpu::with_instance(
            instance,
            backends,
            Some(&surface),
            AdapterPreference::Hardware,
        )?;
        Ok((gpu, surface))
    })?)
}

impl WindowState {
    pub(super) fn new(
        event_loop: &ActiveEventLoop,
        title: &str,
        size: Option<[u32; 2]>,
        startup: &mut Startup,
    ) -> anyhow::Result<WindowState> {
        let [width, height] = size.unwrap_or([1280, 760]);
        let attributes = Window::default_attributes()
            .with_title(title)
            .with_inner_size(winit::dpi::LogicalSize::new(width, height));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .context("cannot create a window")?,
        );
        startup.mark("window created");
        let (gpu, surface) = window_gpu(event_loop, &window)?;
        startup.mark("instance, adapter and device");
        let inner = window.inner_size();
        let surface = WindowSurface::new(surface, &gpu, (inner.width, inner.height))?;
        startup.mark("surface configured");
        let samples = gpu.max_msaa_samples(crate::render::offscreen::OFFSCREEN_FORMAT);
        let pipeline_cache = default_dir().and_then(|dir| DiskPipelineCache::open(&gpu, &dir));
        // Its pipelines take tens of milliseconds to create (on a software adapter,
        // translating every shader): on a second core while egui starts.
        let first_scene = {
            let (device, adapter) = (gpu.device.clone(), gpu.adapter.clone());
            let cache = pipeline_cache.as_ref().map(|kept| kept.cache.clone());
            std::thread::spawn(move || SceneView::quick_to_start(&device, &adapter, samples, cache))
        };
        let egui_state = egui_winit::State::new(
            egui::Context::default(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.device.limits().max_texture_dimension_2d as usize),
        );
        let mut egui_renderer = egui_wgpu::Renderer::new(
            &gpu.device,
            surface.format(),
            egui_wgpu::RendererOptions::default(),
        );
        let first_texture = placeholder_texture(&gpu.device, &mut egui_renderer);
        startup.mark("egui renderer");
        Ok(WindowState {
            window,
            surface,
            gpu,
            scenes: Vec::new(),
            first_scene: Some(first_scene),
            first_texture,
            samples,
            egui_state,
            egui_renderer,
            gpu_posing: GpuPosing::default(),
            pipeline_cache,
        })
    }

    /// Writes the pipeline cache once, when the first view draws with its own renderer
    /// (every pipeline the launch makes is made by then).
    pub(super) fn keep_pipeline_cache(&mut self) {
        if self.scenes.first().is_some_and(|scene| !scene.is_quick())
            && let Some(kept) = self.pipeline_cache.take()
        {
            kept.save_in_background();
        }
    }

    /// The panes' views, the first one joined from its thread on the first call.
    pub(super) fn scenes(&mut self) -> &mut Vec<SceneView> {
        if let Some(building) = self.first_scene.take() {
            match building.join() {
                Ok(mut scene) => {
                    scene.show_as(self.first_texture);
                    self.scenes.insert(0, scene);
                }
                // Panicked (and printed why): the panes make their own views as they paint.
                Err(_) => log::error!("building the 3D view failed"),
            }
        }
        &mut self.scenes
    }

    /// Runs the UI, hands its platform output to the window and applies its texture
    /// changes now, whether or not this frame gets drawn: egui counts on every delta reaching
    /// the renderer.
    pub(super) fn run_ui(&mut self, viewer: &mut Viewer) -> UiFrame {
        // Every view made has its texture id: the first under `first_texture`, the others
        // registered as they first paint.
        let first_still_building = self
            .first_scene
            .is_some()
            .then_some(Some(self.first_texture));
        viewer.set_pane_textures(
            first_still_building
                .into_iter()
                .chain(self.scenes.iter().map(SceneView::texture_id)),
        );
        let raw_input = self.egui_state.take_egui_input(&self.window);
        let ctx = self.egui_state.egui_ctx().clone();
        let mut output = ctx.run_ui(raw_input, |ui| crate::viewer::ui::show(ui, viewer));
        self.egui_state
            .handle_platform_output(&self.window, std::mem::take(&mut output.platform_output));
        let mut textures = std::mem::take(&mut output.textures_delta);
        for (id, deltas) in &textures.set {
            for delta in deltas {
                self.egui_renderer
                    .update_texture(&self.gpu.device, &self.gpu.queue, *id, delta);
            }
        }
        let free_after_paint: Vec<egui::TextureId> = textures.free.iter().copied().collect();
        textures.clear();
        UiFrame {
            shapes: output.shapes,
            pixels_per_point: ctx.pixels_per_point(),
            free_after_paint,
            wants_repaint: output
                .viewport_output
                .get(&egui::ViewportId::ROOT)
                .is_some_and(|v| v.repaint_delay.is_zero()),
        }
    }

    /// Paints the 3D view into its texture, then egui into the surface, and presents.
    /// Returns false when there was no surface texture to draw into this time.
    /// `posed`: the GPU FK pass of this frame (`GpuPosing::pose`), run before the scene.
    pub(super) fn paint(
        &mut self,
        viewer: &Viewer,
        ui: UiFrame,
        posed: Option<wgpu::CommandBuffer>,
    ) -> bool {
        self.scenes();
        // The GPU's figures when its pass posed them this frame, else the stage's.
        let on_gpu = posed.is_some();
        let mut commands: Vec<wgpu::CommandBuffer> = posed.into_iter().collect();
        let Some(frame) = self.surface.next_texture(&self.gpu.device) else {
            // The figures posed are submitted all the same: the next frame's pass overwrites
            // them.
            self.gpu.queue.submit(commands);
            self.window.request_redraw();
            return false;
        };
        let view = frame.texture.create_view(&Default::default());
        for pane in 0..viewer.panes().len() {
            let figures = match on_gpu {
                true => self.gpu_posing.posed(viewer, pane),
                false => PosedFigures::Cpu,
            };
            let (draw, size) = viewer.pane_draw_data(pane, figures, ui.pixels_per_point);
            if self.scenes.len() <= pane {
                self.scenes
                    .push(SceneView::new(&self.gpu.device, self.samples));
            }
            commands.push(self.scenes[pane].paint(
                &self.gpu.device,
                &self.gpu.queue,
                &mut self.egui_renderer,
                size,
                &draw,
            ));
        }
        let (width, height) = self.surface.size();
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [width, height],
            pixels_per_point: ui.pixels_per_point,
        };
        let ctx = self.egui_state.egui_ctx();
        let paint_jobs = ctx.tessellate(ui.shapes, ui.pixels_per_point);
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        commands.extend(self.egui_renderer.update_buffers(
            &self.gpu.device,
            &self.gpu.queue,
            &mut encoder,
            &paint_jobs,
            &screen,
        ));
        {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.egui_renderer
                .render(&mut pass.forget_lifetime(), &paint_jobs, &screen);
        }
        for id in &ui.free_after_paint {
            self.egui_renderer.free_texture(id);
        }
        commands.push(encoder.finish());
        self.gpu.queue.submit(commands);
        self.gpu.queue.present(frame);
        true
    }
}

/// A texture id for egui to lay out before the image it names exists: a 1×1 texture the
/// first view's own replaces (`SceneView::show_as`) before egui ever draws it.
fn placeholder_texture(
    device: &wgpu::Device,
    egui_renderer: &mut egui_wgpu::Renderer,
) -> egui::TextureId {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("3D view placeholder"),
        size: wgpu::Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    egui_renderer.register_native_texture(device, &view, wgpu::FilterMode::Linear)
}
