//! The window: winit 0.30's `ApplicationHandler`, the wgpu surface, egui through egui-winit
//! and egui-wgpu on the renderer's device. Each frame the 3D scene is drawn into the part of
//! the window the panels leave free, and egui on top.
//!
//! Idle and paused, the window only redraws on input (no busy loop); playing, it redraws
//! every vsync (Fifo presentation).

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::{Window, WindowId};

use super::document::Document;
use super::{Viewer, panels};
use crate::headless::BACKGROUND;
use crate::render::{AdapterPreference, Gpu, RenderTargets, SceneFrame, SceneRenderer};

/// Wakes the event loop from other threads (a load finished, a file changed on disk).
#[derive(Debug, Clone, Copy)]
pub enum Wake {
    Loaded,
    FileChanged,
}

/// What a background load calls when done: wake the event loop to take the result in.
fn waker(proxy: &EventLoopProxy<Wake>) -> impl Fn() + Clone + Send + 'static {
    let proxy = proxy.clone();
    move || {
        // The event loop may already be gone (the window closed mid-load); nothing to wake.
        let _ = proxy.send_event(Wake::Loaded);
    }
}

/// Opens the window on `files` (none: the embedded sample) and runs until it is closed.
pub fn run(files: Vec<PathBuf>, copies: usize) -> anyhow::Result<()> {
    let launched = Instant::now();
    let event_loop = EventLoop::<Wake>::with_user_event()
        .build()
        .context("cannot open a window: no display?")?;
    let proxy = event_loop.create_proxy();
    let documents = if files.is_empty() {
        vec![Document::sample()]
    } else {
        Vec::new()
    };
    let mut viewer = Viewer::new(documents, copies);
    if !files.is_empty() {
        viewer.open_paths(files, waker(&proxy));
    }
    let mut app = App {
        viewer,
        proxy,
        window: None,
        last_frame: Instant::now(),
        launched,
        first_frame_reported: false,
        watcher: None,
        watched: Vec::new(),
        dropped: Vec::new(),
        failure: None,
        log_frames: std::env::var_os("KINEMA_LOG_FRAMES").is_some(),
        logged_frame: None,
    };
    event_loop
        .run_app(&mut app)
        .context("the window's event loop failed")?;
    match app.failure {
        Some(error) => Err(error),
        None => Ok(()),
    }
}

struct App {
    viewer: Viewer,
    proxy: EventLoopProxy<Wake>,
    window: Option<WindowState>,
    last_frame: Instant,
    launched: Instant,
    first_frame_reported: bool,
    watcher: Option<notify::RecommendedWatcher>,
    watched: Vec<PathBuf>,
    /// Files dropped since the last frame: opened together.
    dropped: Vec<PathBuf>,
    failure: Option<anyhow::Error>,
    /// `KINEMA_LOG_FRAMES`: print `kinema: frame N` when the shown frame changes (the window
    /// test reads it).
    log_frames: bool,
    logged_frame: Option<usize>,
}

struct WindowState {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    gpu: Gpu,
    scene: SceneRenderer,
    targets: RenderTargets,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
}

impl WindowState {
    fn new(event_loop: &ActiveEventLoop, title: &str) -> anyhow::Result<WindowState> {
        let attributes = Window::default_attributes()
            .with_title(title)
            .with_inner_size(winit::dpi::LogicalSize::new(1280.0, 760.0));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .context("cannot create a window")?,
        );
        let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all());
        let mut descriptor = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
            event_loop.owned_display_handle(),
        ));
        descriptor.backends = backends;
        let instance = wgpu::Instance::new(descriptor);
        let surface = instance
            .create_surface(Arc::clone(&window))
            .context("cannot draw into the window")?;
        let gpu = Gpu::with_instance(
            instance,
            backends,
            Some(&surface),
            AdapterPreference::Hardware,
        )?;
        let capabilities = surface.get_capabilities(&gpu.adapter);
        let format = capabilities
            .formats
            .iter()
            .copied()
            .find(wgpu::TextureFormat::is_srgb)
            .or(capabilities.formats.first().copied())
            .context("the window's surface offers no format")?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: capabilities
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &config);
        let samples = gpu.max_msaa_samples(format);
        let scene = SceneRenderer::new(&gpu.device, format, samples);
        let targets = RenderTargets::new(&gpu.device, &scene, config.width, config.height);
        let egui_ctx = egui::Context::default();
        let egui_state = egui_winit::State::new(
            egui_ctx,
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.device.limits().max_texture_dimension_2d as usize),
        );
        let egui_renderer =
            egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions::default());
        Ok(WindowState {
            window,
            surface,
            config,
            gpu,
            scene,
            targets,
            egui_state,
            egui_renderer,
        })
    }

    fn resize(&mut self, width: u32, height: u32) {
        if width == 0 || height == 0 {
            // Minimised: keep the old configuration and draw nothing until restored.
            return;
        }
        self.config.width = width;
        self.config.height = height;
        self.surface.configure(&self.gpu.device, &self.config);
        self.targets = RenderTargets::new(&self.gpu.device, &self.scene, width, height);
    }
}

impl ApplicationHandler<Wake> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        match WindowState::new(event_loop, &self.viewer.title()) {
            Ok(state) => {
                state.window.request_redraw();
                self.window = Some(state);
            }
            Err(error) => {
                self.failure = Some(error);
                event_loop.exit();
            }
        }
    }

    fn user_event(&mut self, _event_loop: &ActiveEventLoop, event: Wake) {
        if let Wake::FileChanged = event {
            let paths = self.viewer.document_paths();
            if !paths.is_empty() && self.viewer.loading.is_empty() {
                self.viewer.open_paths(paths, waker(&self.proxy));
            }
        }
        if let Some(state) = &self.window {
            state.window.request_redraw();
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(state) = &mut self.window else {
            return;
        };
        // A redraw is ours to do, not input for egui (whose answer would ask for another).
        let repaint = !matches!(event, WindowEvent::RedrawRequested)
            && state
                .egui_state
                .on_window_event(&state.window, &event)
                .repaint;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                state.resize(size.width, size.height);
                state.window.request_redraw();
            }
            WindowEvent::DroppedFile(path) => {
                self.dropped.push(path);
                state.window.request_redraw();
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            _ => {}
        }
        if repaint && let Some(state) = &self.window {
            state.window.request_redraw();
        }
    }
}

impl App {
    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let started = Instant::now();
        let elapsed = started - self.last_frame;
        self.last_frame = started;
        if !self.dropped.is_empty() {
            self.viewer
                .open_paths(std::mem::take(&mut self.dropped), waker(&self.proxy));
        }
        if self.viewer.poll_loading() {
            self.watch_files();
        }
        if std::mem::take(&mut self.viewer.open_requested) {
            self.open_dialog();
        }
        let Some(state) = &mut self.window else {
            return;
        };
        state.window.set_title(&self.viewer.title());
        let size = state.window.inner_size();
        if size.width == 0 || size.height == 0 {
            return;
        }

        let raw_input = state.egui_state.take_egui_input(&state.window);
        let ctx = state.egui_state.egui_ctx().clone();
        let viewer = &mut self.viewer;
        let mut output = ctx.run_ui(raw_input, |ui| panels::show(ui, viewer));
        state
            .egui_state
            .handle_platform_output(&state.window, std::mem::take(&mut output.platform_output));
        // Texture changes are applied now, whether or not this frame gets drawn: egui counts on
        // every delta reaching the renderer.
        let mut textures = std::mem::take(&mut output.textures_delta);
        for (id, deltas) in &textures.set {
            for delta in deltas {
                state
                    .egui_renderer
                    .update_texture(&state.gpu.device, &state.gpu.queue, *id, delta);
            }
        }
        let free_after_paint = textures.free.clone();
        textures.clear();
        let keep_going = self.viewer.update(elapsed.min(Duration::from_millis(250)));
        let before_acquire = Instant::now();

        let frame = match state.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame)
            | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => frame,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                // The window changed under us: configure again and draw on the next frame.
                state.surface.configure(&state.gpu.device, &state.config);
                state.window.request_redraw();
                return;
            }
            wgpu::CurrentSurfaceTexture::Timeout
            | wgpu::CurrentSurfaceTexture::Occluded
            | wgpu::CurrentSurfaceTexture::Validation => {
                state.window.request_redraw();
                return;
            }
        };
        let acquired = Instant::now();
        let view = frame.texture.create_view(&Default::default());
        let pixels_per_point = ctx.pixels_per_point();
        let rect = self.viewer.viewport;
        let viewport = [
            rect.min.x * pixels_per_point,
            rect.min.y * pixels_per_point,
            rect.width() * pixels_per_point,
            rect.height() * pixels_per_point,
        ];
        let (bones, joints, shadows) = (
            self.viewer.stage.bones(),
            self.viewer.stage.joints(),
            self.viewer.stage.shadows(),
        );
        let scene_frame = SceneFrame {
            camera: &self.viewer.camera,
            aspect: rect.width() / rect.height().max(1.0),
            scene_radius: self.viewer.scene_radius(),
            floor: self.viewer.stage.floor(self.viewer.copies),
            show_grid: self.viewer.view.grid,
            bones: &bones,
            joints: &joints,
            shadows: &shadows,
            joint_radius: self.viewer.stage.typical_joint_radius(),
            viewport_height: viewport[3] as u32,
            background: BACKGROUND,
        };
        state
            .scene
            .prepare(&state.gpu.device, &state.gpu.queue, &scene_frame);
        let mut encoder = state.gpu.device.create_command_encoder(&Default::default());
        state
            .scene
            .render(&mut encoder, &state.targets, &view, Some(viewport));

        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [state.config.width, state.config.height],
            pixels_per_point,
        };
        let paint_jobs = ctx.tessellate(output.shapes, pixels_per_point);
        let mut commands = state.egui_renderer.update_buffers(
            &state.gpu.device,
            &state.gpu.queue,
            &mut encoder,
            &paint_jobs,
            &screen,
        );
        {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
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
            });
            state
                .egui_renderer
                .render(&mut pass.forget_lifetime(), &paint_jobs, &screen);
        }
        for id in &free_after_paint {
            state.egui_renderer.free_texture(id);
        }
        commands.push(encoder.finish());
        state.gpu.queue.submit(commands);
        state.gpu.queue.present(frame);

        if self.log_frames && !self.viewer.documents.is_empty() {
            let frame = self.viewer.clock.frame();
            if self.logged_frame != Some(frame) {
                self.logged_frame = Some(frame);
                eprintln!("kinema: frame {frame}");
            }
        }
        let cpu = (before_acquire - started) + acquired.elapsed();
        self.viewer.stats.cpu = cpu;
        self.viewer.stats.fps = if elapsed.as_secs_f32() > 0.0 {
            1.0 / elapsed.as_secs_f32()
        } else {
            0.0
        };
        if !self.first_frame_reported
            && !self.viewer.documents.is_empty()
            && self.viewer.loading.is_empty()
        {
            self.first_frame_reported = true;
            if std::env::var_os("KINEMA_REPORT_STARTUP").is_some() {
                eprintln!(
                    "kinema: first frame {:.0} ms after launch",
                    self.launched.elapsed().as_secs_f64() * 1e3
                );
            }
        }
        if state.gpu.is_lost() {
            self.failure = Some(anyhow::anyhow!("the GPU device was lost"));
            event_loop.exit();
            return;
        }
        let egui_wants_more = output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .is_some_and(|v| v.repaint_delay.is_zero());
        if keep_going || egui_wants_more {
            state.window.request_redraw();
            event_loop.set_control_flow(ControlFlow::Poll);
        } else {
            event_loop.set_control_flow(ControlFlow::Wait);
        }
    }

    /// Ctrl+O and the Open button: a native dialog where one can be shown.
    fn open_dialog(&mut self) {
        let has_portal = std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some();
        if !has_portal {
            self.viewer.notice = Some(
                "No file dialog can be shown here (no desktop session bus). Drag .bvh files onto \
                 the window, or name them on the command line."
                    .into(),
            );
            return;
        }
        let picked = rfd::FileDialog::new()
            .add_filter("BVH motion", &["bvh", "BVH"])
            .set_title("Open BVH files")
            .pick_files();
        if let Some(paths) = picked.filter(|p| !p.is_empty()) {
            self.viewer.open_paths(paths, waker(&self.proxy));
        }
    }

    /// Watches the open files so that a change on disk reloads them, keeping the time.
    fn watch_files(&mut self) {
        use notify::Watcher as _;
        let paths = self.viewer.document_paths();
        if paths == self.watched {
            return;
        }
        let proxy = self.proxy.clone();
        let watcher = notify::recommended_watcher(move |event: notify::Result<notify::Event>| {
            if let Ok(event) = event
                && (event.kind.is_modify() || event.kind.is_create())
            {
                let _ = proxy.send_event(Wake::FileChanged);
            }
        });
        let Ok(mut watcher) = watcher else { return };
        for path in &paths {
            // A file that cannot be watched is still shown; it just will not reload.
            let _ = watcher.watch(path, notify::RecursiveMode::NonRecursive);
        }
        self.watcher = Some(watcher);
        self.watched = paths;
    }
}
