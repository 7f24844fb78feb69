//! The GPU context: instance, adapter, device and queue, for a window surface or headless.
//!
//! Adapter choice honours `WGPU_BACKEND` (e.g. `vulkan`, `gl`) and `WGPU_ADAPTER_NAME` (a
//! substring of the adapter's name, e.g. `llvmpipe`), prefers hardware, and falls back to a
//! software adapter (Mesa's lavapipe). When there is none, the error says which backends were
//! tried and which package provides a Vulkan driver.

use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error("{0}")]
    NoAdapter(NoAdapter),
    #[error("cannot draw into the window: {0}")]
    Surface(#[from] wgpu::CreateSurfaceError),
    #[error("the GPU adapter `{adapter}` refused a device: {source}")]
    Device {
        adapter: String,
        source: wgpu::RequestDeviceError,
    },
}

/// Why no adapter was found, with what was tried.
#[derive(Debug)]
pub struct NoAdapter {
    pub backends: wgpu::Backends,
    pub name_filter: Option<String>,
    /// Adapters that exist but were ruled out (by name, or unable to draw to the window).
    pub rejected: Vec<String>,
}

impl fmt::Display for NoAdapter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "no usable GPU adapter found (backends tried: {:?}",
            self.backends
        )?;
        if let Some(name) = &self.name_filter {
            write!(f, "; WGPU_ADAPTER_NAME={name}")?;
        }
        f.write_str(")")?;
        if !self.rejected.is_empty() {
            write!(f, "; ruled out: {}", self.rejected.join(", "))?;
        }
        f.write_str(
            ". Install a Vulkan driver: on Debian or Ubuntu `apt install mesa-vulkan-drivers` \
             (it includes lavapipe, a software renderer), or set WGPU_BACKEND=gl to try OpenGL.",
        )
    }
}

/// Runs `attempt` with the backends `WGPU_BACKEND` names or, without it, with Vulkan, Metal
/// and DX12, and with OpenGL only where they offer no adapter: creating a GL instance wakes
/// EGL and its display-server probing and loads a second driver (Mesa's GL one, tens of
/// milliseconds of a launch) for nothing when another backend works.
pub fn in_backend_order<T>(
    mut attempt: impl FnMut(wgpu::Backends) -> Result<T, GpuError>,
) -> Result<T, GpuError> {
    if let Some(backends) = wgpu::Backends::from_env() {
        return attempt(backends);
    }
    match attempt(wgpu::Backends::PRIMARY) {
        Err(GpuError::NoAdapter(primary)) => {
            attempt(wgpu::Backends::GL).map_err(|error| match error {
                GpuError::NoAdapter(mut gl) => {
                    gl.backends |= primary.backends;
                    gl.rejected.extend(primary.rejected);
                    GpuError::NoAdapter(gl)
                }
                other => other,
            })
        }
        other => other,
    }
}

/// Which adapter to prefer when several qualify.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AdapterPreference {
    /// A discrete or integrated GPU first, software last (the viewer, `kinema render`).
    #[default]
    Hardware,
    /// Software first, so images are identical on every machine (golden tests).
    Software,
}

pub struct Gpu {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    health: Arc<Health>,
}

/// What the device's callbacks report, read by whoever owns the `Gpu`.
#[derive(Default)]
struct Health {
    lost: AtomicBool,
    last_error: Mutex<Option<String>>,
}

impl Gpu {
    /// A context with no surface, for offscreen rendering. Without `WGPU_BACKEND`, Vulkan,
    /// Metal or DX12 are tried first and OpenGL only if they offer nothing: creating a GL
    /// instance wakes EGL and its display-server probing for no reason.
    pub fn headless(preference: AdapterPreference) -> Result<Gpu, GpuError> {
        in_backend_order(|backends| {
            let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
            descriptor.backends = backends;
            Gpu::with_instance(wgpu::Instance::new(descriptor), backends, None, preference)
        })
    }

    /// A context from `instance` (created for `backends`) whose adapter can present to
    /// `surface`, if one is given.
    pub fn with_instance(
        instance: wgpu::Instance,
        backends: wgpu::Backends,
        surface: Option<&wgpu::Surface<'_>>,
        preference: AdapterPreference,
    ) -> Result<Gpu, GpuError> {
        let name_filter = std::env::var("WGPU_ADAPTER_NAME")
            .ok()
            .filter(|name| !name.is_empty());
        let adapters = pollster::block_on(instance.enumerate_adapters(backends));
        let mut rejected = Vec::new();
        let mut candidates = Vec::new();
        for adapter in adapters {
            let info = adapter.get_info();
            let label = format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type);
            let name_matches = name_filter
                .as_ref()
                .is_none_or(|name| info.name.to_lowercase().contains(&name.to_lowercase()));
            let presents = surface.is_none_or(|surface| adapter.is_surface_supported(surface));
            if name_matches && presents {
                candidates.push(adapter);
            } else {
                rejected.push(label);
            }
        }
        candidates.sort_by_key(|adapter| rank(adapter.get_info().device_type, preference));
        let Some(adapter) = candidates.into_iter().next() else {
            return Err(GpuError::NoAdapter(NoAdapter {
                backends,
                name_filter,
                rejected,
            }));
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("kinema"),
            // A pipeline cache where the backend has one (`pipeline_cache`).
            required_features: adapter.features() & wgpu::Features::PIPELINE_CACHE,
            // The adapter's own limits, so big crowds can use big buffers where allowed.
            required_limits: adapter.limits(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|source| GpuError::Device {
            adapter: adapter.get_info().name,
            source,
        })?;
        // wgpu's default handler panics on any uncaptured error; record it instead, so the
        // caller can report it, and mark the device lost so the caller can recreate it.
        let health = Arc::new(Health::default());
        let lost = Arc::clone(&health);
        device.set_device_lost_callback(move |reason, message| {
            log::error!("the GPU device was lost ({reason:?}): {message}");
            lost.lost.store(true, Ordering::SeqCst);
        });
        let errors = Arc::clone(&health);
        device.on_uncaptured_error(Arc::new(move |error| {
            let text = error.to_string();
            log::error!("GPU error: {text}");
            if let Ok(mut last) = errors.last_error.lock() {
                *last = Some(text);
            }
        }));
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
            health,
        })
    }

    /// Whether the device is gone (driver reset, GPU removed): recreate the `Gpu` then.
    pub fn is_lost(&self) -> bool {
        self.health.lost.load(Ordering::SeqCst)
    }

    /// The last GPU error no one captured, if any, clearing it.
    pub fn take_error(&self) -> Option<String> {
        self.health
            .last_error
            .lock()
            .ok()
            .and_then(|mut last| last.take())
    }

    /// One line for logs: name, backend, type and driver.
    pub fn describe(&self) -> String {
        let info = self.adapter.get_info();
        format!(
            "{} ({:?}, {:?}, driver {} {})",
            info.name, info.backend, info.device_type, info.driver, info.driver_info
        )
    }

    /// Highest sample count up to 4 that `format` supports for rendering here.
    pub fn max_msaa_samples(&self, format: wgpu::TextureFormat) -> u32 {
        let flags = self.adapter.get_texture_format_features(format).flags;
        if flags.sample_count_supported(4) {
            4
        } else {
            1
        }
    }
}

fn rank(device_type: wgpu::DeviceType, preference: AdapterPreference) -> u8 {
    use wgpu::DeviceType::*;
    let hardware_rank = match device_type {
        DiscreteGpu => 0,
        IntegratedGpu => 1,
        VirtualGpu => 2,
        Other => 3,
        Cpu => 4,
    };
    match preference {
        AdapterPreference::Hardware => hardware_rank,
        AdapterPreference::Software if device_type == Cpu => 0,
        AdapterPreference::Software => hardware_rank + 1,
    }
}
