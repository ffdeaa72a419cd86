//! `wivi render`: one 58 × 58 view from a survey point or a position, or a contact sheet of
//! views from around the floor, as PNG.

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};
use wivi_localizer::io::write_atomic;
use wivi_sim::camera::{
    contact_sheet, sheet_views, BackendChoice, Camera, CameraParams, Conditions, ControlMode,
    ExposureParams, FilterSide, Light, RgbImage, View,
};
use wivi_sim::World;

/// Light condition on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LightArg {
    /// Daylight outside, ceiling lights on.
    Day,
    /// Dark outside, ceiling lights on.
    Night,
    /// Daylight outside, ceiling lights off.
    Off,
}

impl From<LightArg> for Light {
    fn from(l: LightArg) -> Light {
        match l {
            LightArg::Day => Light::Day,
            LightArg::Night => Light::Night,
            LightArg::Off => Light::Off,
        }
    }
}

/// Backend on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BackendArg {
    /// Vulkan, then GL.
    Auto,
    /// Vulkan only (lavapipe without a GPU).
    Vulkan,
    /// GL on EGL only (llvmpipe without a GPU).
    Gl,
}

impl From<BackendArg> for BackendChoice {
    fn from(b: BackendArg) -> BackendChoice {
        match b {
            BackendArg::Auto => BackendChoice::Auto,
            BackendArg::Vulkan => BackendChoice::Vulkan,
            BackendArg::Gl => BackendChoice::Gl,
        }
    }
}

/// Where the box filter runs, on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FilterArg {
    /// On the CPU for a CPU rasterizer, else on the GPU.
    Auto,
    /// In a compute pass.
    Gpu,
    /// On the CPU.
    Cpu,
}

impl From<FilterArg> for FilterSide {
    fn from(f: FilterArg) -> FilterSide {
        match f {
            FilterArg::Auto => FilterSide::Auto,
            FilterArg::Gpu => FilterSide::Gpu,
            FilterArg::Cpu => FilterSide::Cpu,
        }
    }
}

/// Exposure and white balance on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExposureArg {
    /// Auto exposure and auto white balance (the robot's camera).
    Auto,
    /// Fixed: the base exposure at unit gain, no white balance (the unmetered images).
    Fixed,
}

/// Camera settings shared by `render` and `bench render`.
#[derive(Debug, Clone, Args)]
pub struct CameraArgs {
    /// Camera height above the floor, in metres (TIAGo head camera).
    #[arg(long, default_value_t = 1.25)]
    pub height: f32,
    /// Head tilt, in degrees (positive up).
    #[arg(long, default_value_t = 0.0)]
    pub tilt: f32,
    /// Horizontal field of view, in degrees.
    #[arg(long, default_value_t = 60.0)]
    pub fov: f32,
    /// Side of the output image, in pixels (the paper's networks take 58).
    #[arg(long, default_value_t = 58)]
    pub size: u32,
    /// Supersampling factor (rendered pixels per output pixel, each way).
    #[arg(long, default_value_t = 2)]
    pub supersample: u32,
    /// Graphics backend.
    #[arg(long, value_enum, default_value_t = BackendArg::Auto)]
    pub backend: BackendArg,
    /// Where the box filter runs.
    #[arg(long, value_enum, default_value_t = FilterArg::Auto)]
    pub filter: FilterArg,
    /// Draw every chunk in the view frustum whole, also what walls hide and faces turned
    /// away (the same pixels, slower).
    #[arg(long)]
    pub no_culling: bool,
    /// Devices rendering side by side on lavapipe (Vulkan on the CPU), each from its own
    /// thread; 0: the thread count (--threads), at most 8. The same pixels.
    #[arg(long, default_value_t = 0)]
    pub devices: u32,
    /// Exposure and white balance: metered per photo (a call's views as one session in
    /// order, the first settled) or fixed.
    #[arg(long, value_enum, default_value_t = ExposureArg::Auto)]
    pub exposure: ExposureArg,
}

impl CameraArgs {
    /// The camera settings these arguments give.
    pub fn params(&self) -> CameraParams {
        CameraParams {
            height_m: self.height,
            tilt_deg: self.tilt,
            hfov_deg: self.fov,
            size_px: self.size,
            supersample: self.supersample,
            backend: self.backend.into(),
            filter: self.filter.into(),
            occlusion_culling: !self.no_culling,
            devices: self.devices,
            exposure: match self.exposure {
                ExposureArg::Auto => ExposureParams::default(),
                ExposureArg::Fixed => ExposureParams::fixed(),
            },
            ..CameraParams::default()
        }
    }
}

/// Arguments of `wivi render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The scene file (TOML).
    #[arg(long)]
    pub scene: PathBuf,
    /// Survey point to render from (its index in the scene's survey order).
    #[arg(long, conflicts_with_all = ["x", "y"])]
    pub point: Option<usize>,
    /// Position east, in metres (with --y, instead of --point).
    #[arg(long, requires = "y", allow_negative_numbers = true)]
    pub x: Option<f32>,
    /// Position north, in metres (with --x).
    #[arg(long, requires = "x", allow_negative_numbers = true)]
    pub y: Option<f32>,
    /// Heading, in degrees counter-clockwise from east.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub yaw: f32,
    /// Light condition (overrides the conditions file's).
    #[arg(long, value_enum)]
    pub light: Option<LightArg>,
    /// Conditions file (TOML): light, people, moved furniture, changed posters.
    #[arg(long)]
    pub conditions: Option<PathBuf>,
    /// Render a contact sheet of views from around the floor instead of one view.
    #[arg(long)]
    pub contact_sheet: bool,
    /// Survey points on the contact sheet (four headings each).
    #[arg(long, default_value_t = 16)]
    pub points: usize,
    /// Upscaling of the contact sheet's tiles (nearest neighbour).
    #[arg(long, default_value_t = 4)]
    pub scale: u32,
    /// Camera settings.
    #[command(flatten)]
    pub camera: CameraArgs,
    /// Output PNG.
    #[arg(long)]
    pub out: PathBuf,
}

/// Reads a conditions file.
pub fn read_conditions(path: &Path) -> Result<Conditions> {
    let text = wivi_localizer::io::read_text(path, wivi_sim::scene::MAX_FILE_BYTES)
        .map_err(|m| anyhow::anyhow!("{} {m}", path.display()))?;
    Ok(Conditions::from_toml(&text, path)?)
}

/// Runs `wivi render`.
pub fn run(a: RenderArgs) -> Result<()> {
    // The camera needs no world: it is built for its checks alone.
    let (scene, _) = World::load(&a.scene)?;
    let mut conditions = match &a.conditions {
        Some(p) => read_conditions(p)?,
        None => Conditions::default(),
    };
    if let Some(l) = a.light {
        conditions.light = l.into();
    }
    let params = a.camera.params();
    let mut camera = Camera::new(&scene, params).context("cannot start the camera")?;
    let size = params.size_px;
    let image = if a.contact_sheet {
        let views = sheet_views(&scene, a.points);
        if views.is_empty() {
            bail!(
                "{} has no survey points to take a contact sheet from",
                a.scene.display()
            );
        }
        let poses: Vec<View> = views.iter().map(|v| v.view).collect();
        // Each tile a settled photo of its own, not one session through the building.
        let mut pixels = camera.render_raw(&poses, &conditions)?;
        let per = (size * size * 3) as usize;
        for (img, v) in pixels.chunks_mut(per).zip(&poses) {
            camera.expose(img, std::slice::from_ref(v), conditions.frame_seed)?;
        }
        let labels: Vec<String> = views.into_iter().map(|v| v.label).collect();
        contact_sheet(&pixels, size, &labels, 8, a.scale.clamp(1, 16))
    } else {
        let (x, y) = match (a.point, a.x, a.y) {
            (Some(n), _, _) => {
                let points = scene.survey_points();
                let Some(p) = points.get(n) else {
                    bail!(
                        "--point {n}: {} has {} survey points (0 to {})",
                        a.scene.display(),
                        points.len(),
                        points.len().saturating_sub(1)
                    );
                };
                (p.at[0], p.at[1])
            }
            (None, Some(x), Some(y)) => (x, y),
            _ => bail!("give --point N, or --x X --y Y, or --contact-sheet"),
        };
        let view = View {
            x,
            y,
            yaw_rad: a.yaw.to_radians(),
        };
        let mut pixels = camera.render_raw(&[view], &conditions)?;
        let set = camera.expose(&mut pixels, &[view], conditions.frame_seed)?[0];
        match params.exposure.mode {
            ControlMode::Auto => println!(
                "exposure {:.2} ms, gain {:.2}×, white balance {:.3} {:.3} {:.3}",
                set.exposure_ms,
                set.gain,
                set.white_balance[0],
                set.white_balance[1],
                set.white_balance[2]
            ),
            ControlMode::Fixed => println!(
                "exposure fixed ({:.2} ms, gain 1×), white balance {:.3} {:.3} {:.3}",
                set.exposure_ms, set.white_balance[0], set.white_balance[1], set.white_balance[2]
            ),
        }
        RgbImage {
            width: size,
            height: size,
            pixels,
        }
    };
    write_atomic(&a.out, &image.png())
        .with_context(|| format!("cannot write {}", a.out.display()))?;
    println!(
        "{}: {} × {} px ({})",
        a.out.display(),
        image.width,
        image.height,
        camera.adapter()
    );
    Ok(())
}
