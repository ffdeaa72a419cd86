//! Opening a headless wgpu device: Vulkan first (a GPU, or Mesa's lavapipe on the CPU), then
//! GL on EGL (Mesa's llvmpipe); no window, no display.

use crate::camera::params::BackendChoice;
use crate::camera::CameraError;
use std::sync::{Arc, Mutex};

/// An open device and its queue, with what it is and the first error it reported.
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The adapter's description (name, backend, CPU or GPU).
    pub info: wgpu::AdapterInfo,
    /// The limits the device was opened with.
    pub limits: wgpu::Limits,
    /// The first uncaptured wgpu error, if any (validation, out of memory, device lost).
    pub error: Arc<Mutex<Option<String>>>,
}

impl Gpu {
    /// Opens the first adapter of the preferred backends.
    pub fn open(choice: BackendChoice) -> Result<Gpu, CameraError> {
        let order: &[(wgpu::Backends, &str)] = match choice {
            BackendChoice::Auto => &[
                (wgpu::Backends::VULKAN, "Vulkan"),
                (wgpu::Backends::GL, "GL"),
            ],
            BackendChoice::Vulkan => &[(wgpu::Backends::VULKAN, "Vulkan")],
            BackendChoice::Gl => &[(wgpu::Backends::GL, "GL")],
        };
        let mut tried = Vec::new();
        for &(backends, name) in order {
            tried.push(name);
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
            desc.backends = backends;
            desc.flags = wgpu::InstanceFlags::empty().with_env();
            let instance = wgpu::Instance::new(desc);
            let options = wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: None,
                apply_limit_buckets: false,
            };
            let Ok(adapter) = pollster::block_on(instance.request_adapter(&options)) else {
                continue;
            };
            let info = adapter.get_info();
            let limits = adapter.limits();
            let desc = wgpu::DeviceDescriptor {
                label: Some("wivi camera"),
                required_features: wgpu::Features::empty(),
                required_limits: limits.clone(),
                experimental_features: wgpu::ExperimentalFeatures::disabled(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            };
            let (device, queue) =
                pollster::block_on(adapter.request_device(&desc)).map_err(|e| {
                    CameraError::Device {
                        adapter: format!("{} ({:?})", info.name, info.backend),
                        message: e.to_string(),
                    }
                })?;
            let error = Arc::new(Mutex::new(None));
            let sink = error.clone();
            device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
                if let Ok(mut slot) = sink.lock() {
                    slot.get_or_insert_with(|| e.to_string());
                }
            }));
            return Ok(Gpu {
                device,
                queue,
                info,
                limits,
                error,
            });
        }
        Err(CameraError::NoAdapter {
            tried: tried.join(", "),
        })
    }

    /// The adapter in words: `llvmpipe (LLVM 15.0.6, 256 bits), Vulkan, CPU`.
    pub fn describe(&self) -> String {
        let kind = match self.info.device_type {
            wgpu::DeviceType::Cpu => "CPU",
            wgpu::DeviceType::DiscreteGpu => "discrete GPU",
            wgpu::DeviceType::IntegratedGpu => "integrated GPU",
            wgpu::DeviceType::VirtualGpu => "virtual GPU",
            wgpu::DeviceType::Other => "other",
        };
        format!("{}, {:?}, {}", self.info.name, self.info.backend, kind)
    }

    /// Takes the first error the device reported since the last call.
    pub fn take_error(&self) -> Option<String> {
        self.error.lock().ok().and_then(|mut e| e.take())
    }
}
