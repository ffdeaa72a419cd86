//! Camera settings: where the head camera sits, what it sees, how it is rendered.

use super::{CameraError, ExposureParams};
use serde::{Deserialize, Serialize};

/// Which wgpu backend renders.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BackendChoice {
    /// Vulkan (a GPU's driver or Mesa's lavapipe), then GL on EGL if Vulkan has no adapter.
    #[default]
    Auto,
    /// Vulkan only.
    Vulkan,
    /// OpenGL / GLES on EGL only (Mesa's llvmpipe without a GPU).
    Gl,
}

/// Where the box filter runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterSide {
    /// On the CPU when the adapter is a CPU rasterizer (faster there), else on the GPU.
    #[default]
    Auto,
    /// In a compute pass; only the output pixels are read back.
    Gpu,
    /// On the CPU; the supersampled views are read back.
    Cpu,
}

/// Sensor noise and exposure variation, drawn from seeded generators.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorNoise {
    /// Standard deviation of additive Gaussian read noise per channel at unit gain, in 8-bit
    /// digital numbers (with auto exposure, times the photo's analogue gain); 0 turns it off.
    #[serde(default)]
    pub read_noise_dn: f32,
    /// Standard deviation of the per-photo exposure error (auto-exposure jitter), in EV
    /// (stops); 0 turns it off.
    #[serde(default)]
    pub exposure_jitter_ev: f32,
    /// Seed of the noise generator.
    #[serde(default)]
    pub seed: u64,
}

impl Default for SensorNoise {
    fn default() -> Self {
        SensorNoise {
            read_noise_dn: 0.0,
            exposure_jitter_ev: 0.0,
            seed: 0,
        }
    }
}

/// The head camera and how its images are made.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraParams {
    /// Height of the optical centre above the floor, in metres. Default 1.25 m: PAL Robotics'
    /// TIAGo datasheet gives a robot height of 110–145 cm (torso lift 35 cm), the head camera
    /// sits about 10 cm below the top of the head; 1.25 m is the torso half raised.
    #[serde(default = "default_height")]
    pub height_m: f32,
    /// Head tilt, in degrees; positive looks up, negative down (TIAGo's head tilts about
    /// −75°…+45°, datasheet).
    #[serde(default)]
    pub tilt_deg: f32,
    /// Horizontal (and, the image being square, vertical) field of view, in degrees. Default
    /// 60°: the RGB camera of TIAGo's head (Orbbec Astra S) covers 60° × 49.5°.
    #[serde(default = "default_fov")]
    pub hfov_deg: f32,
    /// Side of the square output image, in pixels (the paper's LeNet input: 58).
    #[serde(default = "default_size")]
    pub size_px: u32,
    /// Supersampling: each output pixel is the box-filtered mean of `s × s` rendered pixels.
    #[serde(default = "default_supersample")]
    pub supersample: u32,
    /// Exposure compensation, in EV (stops); 0 is the nominal exposure: with auto exposure
    /// it scales the target, with a fixed one the base exposure.
    #[serde(default)]
    pub exposure_ev: f32,
    /// Auto exposure and white balance (`[camera.exposure]`).
    #[serde(default)]
    pub exposure: ExposureParams,
    /// Sensor noise and exposure jitter.
    #[serde(default)]
    pub noise: SensorNoise,
    /// Backend preference.
    #[serde(default)]
    pub backend: BackendChoice,
    /// Where the box filter runs.
    #[serde(default)]
    pub filter: FilterSide,
    /// Most views rendered in one submit (one atlas, one readback).
    #[serde(default = "default_batch")]
    pub max_views_per_submit: u32,
    /// Whether geometry hidden behind walls, and triangles facing away or outside the view,
    /// are culled on the CPU before drawing (the same pixels, less work; off only to check
    /// that: then every chunk in the view frustum is drawn whole).
    #[serde(default = "default_true")]
    pub occlusion_culling: bool,
    /// Devices that render the views of one call side by side, each from its own thread,
    /// when the adapter is Vulkan on the CPU (lavapipe: each device runs its vertex work
    /// and setup on one thread of its own); 0: the thread count (`--threads`), at most 8.
    /// A GPU and the GL backend (where a second llvmpipe device was measured to cost more
    /// CPU for no speed) always render with one. The bytes do not depend on it.
    #[serde(default)]
    pub devices: u32,
}

fn default_true() -> bool {
    true
}

fn default_height() -> f32 {
    1.25
}
fn default_fov() -> f32 {
    60.0
}
fn default_size() -> u32 {
    58
}
fn default_supersample() -> u32 {
    2
}
fn default_batch() -> u32 {
    128
}

impl Default for CameraParams {
    fn default() -> Self {
        CameraParams {
            height_m: default_height(),
            tilt_deg: 0.0,
            hfov_deg: default_fov(),
            size_px: default_size(),
            supersample: default_supersample(),
            exposure_ev: 0.0,
            exposure: ExposureParams::default(),
            noise: SensorNoise::default(),
            backend: BackendChoice::Auto,
            filter: FilterSide::Auto,
            max_views_per_submit: default_batch(),
            occlusion_culling: true,
            devices: 0,
        }
    }
}

impl CameraParams {
    /// Checks every setting's range.
    pub fn validate(&self) -> Result<(), CameraError> {
        let bad = |field: &'static str, message: String| Err(CameraError::Param { field, message });
        if !(self.height_m.is_finite() && self.height_m > 0.05 && self.height_m < 10.0) {
            return bad(
                "height_m",
                format!("must lie in 0.05–10 m, is {}", self.height_m),
            );
        }
        if !(self.tilt_deg.is_finite() && self.tilt_deg.abs() <= 89.0) {
            return bad(
                "tilt_deg",
                format!("must lie in −89°…89°, is {}", self.tilt_deg),
            );
        }
        if !(self.hfov_deg.is_finite() && self.hfov_deg >= 5.0 && self.hfov_deg <= 150.0) {
            return bad(
                "hfov_deg",
                format!("must lie in 5°–150°, is {}", self.hfov_deg),
            );
        }
        if !(8..=512).contains(&self.size_px) {
            return bad("size_px", format!("must lie in 8–512, is {}", self.size_px));
        }
        if !(1..=4).contains(&self.supersample) {
            return bad(
                "supersample",
                format!("must be 1, 2, 3 or 4, is {}", self.supersample),
            );
        }
        if !(self.exposure_ev.is_finite() && self.exposure_ev.abs() <= 10.0) {
            return bad(
                "exposure_ev",
                format!("must lie in −10…10 EV, is {}", self.exposure_ev),
            );
        }
        self.exposure.validate()?;
        let n = &self.noise;
        if !(n.read_noise_dn.is_finite() && (0.0..=100.0).contains(&n.read_noise_dn)) {
            return bad(
                "noise.read_noise_dn",
                format!("must lie in 0–100, is {}", n.read_noise_dn),
            );
        }
        if !(n.exposure_jitter_ev.is_finite() && (0.0..=4.0).contains(&n.exposure_jitter_ev)) {
            return bad(
                "noise.exposure_jitter_ev",
                format!("must lie in 0–4 EV, is {}", n.exposure_jitter_ev),
            );
        }
        if !(1..=4096).contains(&self.max_views_per_submit) {
            return bad(
                "max_views_per_submit",
                format!("must lie in 1–4096, is {}", self.max_views_per_submit),
            );
        }
        if self.devices > MAX_DEVICES {
            return bad(
                "devices",
                format!("must lie in 0–{MAX_DEVICES}, is {}", self.devices),
            );
        }
        Ok(())
    }

    /// Devices that render side by side on `adapter`, with `threads` threads.
    pub fn devices_for(&self, adapter: &wgpu::AdapterInfo, threads: usize) -> usize {
        if adapter.device_type != wgpu::DeviceType::Cpu || adapter.backend != wgpu::Backend::Vulkan
        {
            return 1;
        }
        match self.devices {
            0 => threads.clamp(1, MAX_DEVICES as usize),
            n => n as usize,
        }
    }
}

/// Most devices a camera renders with side by side.
pub const MAX_DEVICES: u32 = 8;
