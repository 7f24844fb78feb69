//! The window's GPU, started on a thread while the window system connects: on lavapipe the
//! display connection takes about 80 ms and the instance, adapter and device about 70 ms,
//! one after the other; side by side, the launch is that much shorter. The scene's pipelines
//! are made there too.
//!
//! Why it can start before the window: a Vulkan, Metal or DX12 instance needs no display
//! handle (wgpu: "currently unused" there), so the device is made first and the window's
//! surface comes from the same instance later. GL needs the display to present, so where
//! only GL is asked for nothing starts early; and if the early adapter cannot present to the
//! window, the window starts its GPU the old way (`app::WindowState::new`).

use std::thread::JoinHandle;

use super::scene_view::SceneView;
use crate::render::{AdapterPreference, Gpu};

/// What the thread made: the GPU, the multisampling the views use, the first 3D view.
pub struct Ready {
    pub gpu: Gpu,
    pub samples: u32,
    pub scene: SceneView,
}

pub struct EarlyGpu {
    thread: Option<JoinHandle<Option<Ready>>>,
}

impl EarlyGpu {
    /// Starts the GPU on a thread, unless only GL is asked for (`WGPU_BACKEND=gl`) or
    /// `KINEMA_GPU_AFTER_WINDOW` is set (the old order, for comparing launches:
    /// `scripts/bench-launch` measures both).
    pub fn start() -> EarlyGpu {
        let asked = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
        let backends = asked & !wgpu::Backends::GL;
        if backends.is_empty() || std::env::var_os("KINEMA_GPU_AFTER_WINDOW").is_some() {
            return EarlyGpu { thread: None };
        }
        let thread = std::thread::Builder::new()
            .name("kinema-gpu-start".into())
            .spawn(move || {
                let mut descriptor =
                    wgpu::InstanceDescriptor::new_without_display_handle_from_env();
                descriptor.backends = backends;
                let instance = wgpu::Instance::new(descriptor);
                let gpu = Gpu::with_instance(instance, backends, None, AdapterPreference::Hardware)
                    .map_err(|error| log::info!("no GPU started early: {error}"))
                    .ok()?;
                let samples = gpu.max_msaa_samples(crate::render::offscreen::OFFSCREEN_FORMAT);
                let scene = SceneView::new(&gpu.device, samples);
                Some(Ready {
                    gpu,
                    samples,
                    scene,
                })
            })
            .ok();
        EarlyGpu { thread }
    }

    /// What the thread made, waiting for it to finish; `None` if it made nothing.
    pub fn take(&mut self) -> Option<Ready> {
        self.thread.take()?.join().ok().flatten()
    }
}

/// `ready`'s GPU drawing into `window`, if its adapter can present there: the surface, from
/// the early instance.
pub fn surface_for(
    ready: &Ready,
    window: &std::sync::Arc<winit::window::Window>,
) -> Option<wgpu::Surface<'static>> {
    let surface = ready
        .gpu
        .instance
        .create_surface(std::sync::Arc::clone(window))
        .map_err(|error| log::info!("the early GPU has no surface for the window: {error}"))
        .ok()?;
    ready
        .gpu
        .adapter
        .is_surface_supported(&surface)
        .then_some(surface)
}
