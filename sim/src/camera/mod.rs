//! The robot's head camera: the scene rendered headless with wgpu (Vulkan, or GL on EGL; on
//! a machine without GPU through Mesa's lavapipe / llvmpipe), supersampled and box-filtered
//! down to the paper's 58 × 58 RGB photos, many views per submit, then exposed as the
//! robot's camera would: auto exposure and auto white balance settling over one session's
//! photos (`exposure.rs`; `[camera.exposure] mode = "fixed"` turns them off).
//!
//! ```no_run
//! # use wivi_sim::camera::{Camera, CameraParams, Conditions, Light, View};
//! # let scene = wivi_sim::Scene::load(std::path::Path::new("scenes/teaching-building.toml")).unwrap();
//! let mut camera = Camera::new(&scene, CameraParams::default())?;
//! let views: Vec<View> = (0..100)
//!     .map(|i| View { x: 12.0, y: 4.5, yaw_rad: i as f32 * 3.6f32.to_radians() })
//!     .collect();
//! let rgb = camera.render(&views, &Conditions::with_light(Light::Night))?;
//! assert_eq!(rgb.len(), 100 * 58 * 58 * 3);
//! # Ok::<(), wivi_sim::camera::CameraError>(())
//! ```
//!
//! `README.md` beside this file describes the look, the light model and the TOML form of
//! [`Conditions`]. The parts: `gpu/` (the wgpu device, pipelines, renderer and its targets),
//! `mesh/` (the scene as triangle meshes, occlusion culling), `texture/` (the texture
//! layers), and beside them the camera model (settings, conditions, exposure, box filter).

mod box_filter;
mod conditions;
mod error;
mod exposure;
mod gpu;
mod lighting;
pub mod math;
mod mesh;
mod params;
mod sheet;
mod texture;

pub use conditions::{Conditions, FurnitureMove, Light, Person, PosterChange};
pub use error::CameraError;
pub use exposure::{ControlMode, ExposureParams, Metering, PhotoExposure};
pub use params::{BackendChoice, CameraParams, FilterSide, SensorNoise};
pub use sheet::{contact_sheet, sheet_views, RgbImage, SheetView};
pub use texture::font;

use gpu::device::Gpu;
use gpu::renderer::{Renderer, ViewSetup};
use gpu::uniform::ViewUniform;
use gpu::workers::{render_pieces, Worker};
use lighting::LightField;
use math::{frustum_planes, look_to, mul, perspective};
use mesh::builder::{ChunkGrid, Mesh};
use mesh::structure::Ctx;
use mesh::visibility::Visibility;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use texture::{poster_texels, TextureSet};

use crate::scene::layout::{wall_blocks, Block};
use crate::Scene;

/// A camera pose on the floor: where the robot stands and where its head looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Position east, in metres.
    pub x: f32,
    /// Position north, in metres.
    pub y: f32,
    /// Heading, counter-clockwise from +x (east), in radians.
    pub yaw_rad: f32,
}

/// Counts that describe what a camera draws, for profiling.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MeshStats {
    /// Triangles of the building (opaque, glass, backdrop).
    pub building_triangles: usize,
    /// Triangles of furniture and posters.
    pub movable_triangles: usize,
    /// Culling chunks of the building's opaque mesh.
    pub chunks: usize,
    /// Texture layers.
    pub texture_layers: usize,
}

/// The head camera of the robot in one scene.
pub struct Camera {
    scene: Scene,
    params: CameraParams,
    blocks: Vec<Block>,
    light: LightField,
    tex: TextureSet,
    grid: ChunkGrid,
    visibility: Visibility,
    /// The devices rendering, the first opened by `new`, the others by the first call with
    /// views for them.
    workers: Vec<Worker>,
    /// Devices wanted (1 on a GPU).
    devices: usize,
    /// The building's meshes by pass, the movables (near, far) and the people, kept to
    /// upload to devices opened later.
    meshes: [Mesh; 3],
    movable: (Mesh, Mesh),
    people: Mesh,
    state: (Vec<FurnitureMove>, Vec<PosterChange>, Vec<Person>),
    stats: MeshStats,
}

impl Camera {
    /// Builds the meshes and textures of `scene` and opens a GPU device (Vulkan, else GL).
    pub fn new(scene: &Scene, params: CameraParams) -> Result<Camera, CameraError> {
        params.validate()?;
        let blocks = wall_blocks(scene);
        let light = LightField::new(scene, &blocks);
        let tex = TextureSet::new(scene);
        let gpu = Gpu::open(params.backend)?;
        let devices = params.devices_for(&gpu.info, wivi_dataset::threads::thread_count());
        let renderer = Self::renderer(gpu, &params, &tex, devices)?;
        let (lo, hi) = scene.bounds();
        let grid = ChunkGrid::new(lo, hi);
        let visibility = Visibility::new(scene, &blocks, grid);
        let ctx = Ctx {
            scene,
            tex: &tex,
            blocks: &blocks,
            grid,
            eye_z_m: params.height_m,
        };
        let meshes = mesh::building(&ctx, &light);
        let movable = mesh::movables(&ctx, &light, &[]);
        let people = mesh::people(&ctx, &light, &[]);
        let stats = MeshStats {
            building_triangles: meshes.iter().map(Mesh::triangles).sum(),
            movable_triangles: movable.0.triangles(),
            chunks: meshes[0].chunks.len(),
            texture_layers: tex.layers.len(),
        };
        let worker = Worker::new(renderer, &meshes, &movable, &people);
        Ok(Camera {
            scene: scene.clone(),
            params,
            blocks,
            light,
            tex,
            grid,
            visibility,
            workers: vec![worker],
            devices,
            meshes,
            movable,
            people,
            state: (Vec::new(), Vec::new(), Vec::new()),
            stats,
        })
    }

    /// The pipelines, textures and targets of one device, its box filter on its share of
    /// the threads.
    fn renderer(
        gpu: Gpu,
        params: &CameraParams,
        tex: &TextureSet,
        devices: usize,
    ) -> Result<Renderer, CameraError> {
        let mut r = Renderer::new(
            gpu,
            &tex.layers,
            params.size_px,
            params.supersample,
            params.max_views_per_submit,
            params.filter,
        )?;
        r.filter_threads = (wivi_dataset::threads::thread_count() / devices).clamp(1, 8);
        Ok(r)
    }

    /// Opens the devices wanted for `views` views not opened yet, uploading what the
    /// current conditions show. A device that fails to open, or opens on another adapter,
    /// leaves the camera with those it has (they give the same bytes, only slower).
    fn open_workers(&mut self, views: usize) {
        let wanted = self.devices.min(views.div_ceil(PIECE_VIEWS)).max(1);
        while self.workers.len() < wanted {
            // Only the first device's adapter gives the first device's bytes.
            let first = &self.workers[0].renderer.gpu.info;
            let opened = Gpu::open(self.params.backend)
                .ok()
                .filter(|gpu| gpu.info == *first)
                .map(|gpu| Self::renderer(gpu, &self.params, &self.tex, self.devices));
            let Some(Ok(renderer)) = opened else {
                self.devices = self.workers.len();
                return;
            };
            for (i, p) in self.scene.posters.iter().enumerate() {
                if let Some(change) = effective_change(&self.state.1, &p.id) {
                    renderer.write_layer(self.tex.posters[i], &poster_texels(p, Some(&change)));
                }
            }
            let w = Worker::new(renderer, &self.meshes, &self.movable, &self.people);
            self.workers.push(w);
        }
    }

    /// The settings the camera was built with.
    pub fn params(&self) -> &CameraParams {
        &self.params
    }

    /// The adapter rendering, in words (`llvmpipe (LLVM 15.0.6, 256 bits), Vulkan, CPU`).
    pub fn adapter(&self) -> String {
        let d = self.workers[0].renderer.gpu.describe();
        match self.devices {
            1 => d,
            n => format!("{d} ({n} devices side by side)"),
        }
    }

    /// Mesh and texture counts.
    pub fn stats(&self) -> MeshStats {
        self.stats
    }

    /// Triangles drawn (after culling) by the last `render` call, all its views together.
    pub fn last_triangles(&self) -> u64 {
        self.workers.iter().map(|w| w.triangles).sum()
    }

    /// Devices opened so far (more open as calls bring views for them, up to the setting).
    pub fn devices_open(&self) -> usize {
        self.workers.len()
    }

    /// Most views rendered per submit.
    pub fn batch_capacity(&self) -> u32 {
        self.workers[0].renderer.capacity
    }

    /// Renders `views` under `conditions`, the photos of one session in the order taken:
    /// `size_px × size_px × 3` bytes per view, RGB8 (sRGB), row-major from the top-left, view
    /// after view, on lavapipe by several devices side by side (`CameraParams::devices`).
    /// With auto exposure or white balance each photo starts from the settings of the one
    /// before ([`Camera::expose`]). Same scene, poses, conditions and settings give the same
    /// bytes on the same backend, whatever the devices and threads.
    pub fn render(
        &mut self,
        views: &[View],
        conditions: &Conditions,
    ) -> Result<Vec<u8>, CameraError> {
        let mut pixels = self.render_raw(views, conditions)?;
        self.expose(&mut pixels, views, conditions.frame_seed)?;
        Ok(pixels)
    }

    /// Renders `views` under `conditions` as the sensor sees them before the camera's auto
    /// controls: with every control fixed the photos themselves (noise included), else at the
    /// base exposure without white balance or noise, for [`Camera::expose`] to finish. Each
    /// view's bytes depend on it alone, not on the others of the call.
    pub fn render_raw(
        &mut self,
        views: &[View],
        conditions: &Conditions,
    ) -> Result<Vec<u8>, CameraError> {
        conditions.validate(&self.scene)?;
        for (i, v) in views.iter().enumerate() {
            if !(v.x.is_finite() && v.y.is_finite() && v.yaw_rad.is_finite()) {
                return Err(CameraError::Param {
                    field: "view",
                    message: format!(
                        "{i} has a non-finite pose ({}, {}, {})",
                        v.x, v.y, v.yaw_rad
                    ),
                });
            }
        }
        self.apply(conditions);
        let mut setups: Vec<(ViewSetup, ChaCha8Rng)> =
            views.iter().map(|v| self.setup(v, conditions)).collect();
        if self.params.occlusion_culling {
            let p = &self.params;
            for ((s, _), v) in setups.iter_mut().zip(views) {
                let sight = self.visibility.sight_from([v.x, v.y]);
                s.visible = Some(sight.chunks.clone());
                let (lo, hi) =
                    azimuth_span(v.yaw_rad, p.tilt_deg.to_radians(), p.hfov_deg.to_radians());
                s.sees_out = sight.sees_out(lo, hi);
            }
        }
        let size = self.params.size_px as usize;
        let per_view = size * size * 3;
        let mut out = vec![0u8; views.len() * per_view];
        let (setups, mut rngs): (Vec<ViewSetup>, Vec<ChaCha8Rng>) = setups.into_iter().unzip();
        self.open_workers(views.len());
        // Small pieces, taken by the devices as they finish: they share the call evenly.
        let cap = self.batch_capacity() as usize;
        let piece = match self.workers.len() {
            1 => cap,
            _ => PIECE_VIEWS.min(cap),
        };
        // With auto controls the noise comes after the gain (`expose`).
        let sd = match self.params.exposure.is_fixed() {
            true => self.params.noise.read_noise_dn,
            false => 0.0,
        };
        render_pieces(
            &mut self.workers,
            &setups,
            &mut rngs,
            &mut out,
            per_view,
            piece,
            &|img, rng| add_noise(sd, img, rng),
        )?;
        Ok(out)
    }

    /// Finishes the raw photos `pixels` of `views` (from [`Camera::render_raw`]), one
    /// session's in the order taken, with `frame_seed` the conditions' seed: meters each, runs
    /// auto exposure and white balance over them in order (the first settled on its own
    /// metering), applies each photo's gains and then its read noise, times its analogue gain.
    /// Nothing to do when every control is fixed. Returns each photo's settings.
    pub fn expose(
        &self,
        pixels: &mut [u8],
        views: &[View],
        frame_seed: u64,
    ) -> Result<Vec<PhotoExposure>, CameraError> {
        self.expose_at(pixels, views, None, frame_seed)
    }

    /// [`Camera::expose`] for photos taken at `times_s` (seconds, one per view): auto
    /// exposure follows the frames streamed between them
    /// ([`ExposureParams::settle_timed`]).
    pub fn expose_timed(
        &self,
        pixels: &mut [u8],
        views: &[View],
        times_s: &[f64],
        frame_seed: u64,
    ) -> Result<Vec<PhotoExposure>, CameraError> {
        if times_s.len() != views.len() {
            return Err(CameraError::Param {
                field: "times_s",
                message: format!("hold {} times for {} views", times_s.len(), views.len()),
            });
        }
        self.expose_at(pixels, views, Some(times_s), frame_seed)
    }

    fn expose_at(
        &self,
        pixels: &mut [u8],
        views: &[View],
        times_s: Option<&[f64]>,
        frame_seed: u64,
    ) -> Result<Vec<PhotoExposure>, CameraError> {
        let size = self.params.size_px as usize;
        let per_view = size * size * 3;
        if pixels.len() != views.len() * per_view {
            return Err(CameraError::Param {
                field: "pixels",
                message: format!(
                    "hold {} bytes, {} views need {}",
                    pixels.len(),
                    views.len(),
                    views.len() * per_view
                ),
            });
        }
        let p = &self.params;
        if p.exposure.is_fixed() {
            return Ok(vec![p.exposure.base(); views.len()]);
        }
        let threads = wivi_dataset::threads::thread_count();
        let mut meters = vec![Metering { rgb: [0.0; 3] }; views.len()];
        for_each_view(threads, pixels, per_view, &mut meters, &|img, _, m| {
            *m = exposure::meter(img)
        });
        let mut settings = match times_s {
            Some(t) => p.exposure.settle_timed(&meters, t, p.exposure_ev),
            None => p.exposure.settle(&meters, p.exposure_ev),
        };
        let auto = p.exposure.mode == ControlMode::Auto;
        for_each_view(threads, pixels, per_view, &mut settings, &|img, i, s| {
            let (mut rng, jitter_ev) = self.view_rng(&views[i], frame_seed);
            // A fixed exposure's compensation and jitter were rendered in (`setup`).
            let e = match auto {
                true => s.exposure_ms * s.gain / p.exposure.base_exposure_ms * 2f32.powf(jitter_ev),
                false => 1.0,
            };
            exposure::apply_gains(img, s.white_balance.map(|w| w * e));
            add_noise(p.noise.read_noise_dn * s.gain, img, &mut rng);
        });
        Ok(settings)
    }

    /// Rebuilds what the day's changes touch: moved furniture, changed posters, people.
    fn apply(&mut self, c: &Conditions) {
        let ctx = Ctx {
            scene: &self.scene,
            tex: &self.tex,
            blocks: &self.blocks,
            grid: self.grid,
            eye_z_m: self.params.height_m,
        };
        if self.state.0 != c.furniture_moves {
            self.movable = mesh::movables(&ctx, &self.light, &c.furniture_moves);
            for w in &mut self.workers {
                w.upload_movables(&self.movable);
            }
            self.state.0 = c.furniture_moves.clone();
        }
        if self.state.1 != c.poster_changes {
            for (i, p) in self.scene.posters.iter().enumerate() {
                let (old, new) = (
                    effective_change(&self.state.1, &p.id),
                    effective_change(&c.poster_changes, &p.id),
                );
                if old != new {
                    let texels = poster_texels(p, new.as_ref());
                    for w in &self.workers {
                        w.renderer.write_layer(self.tex.posters[i], &texels);
                    }
                }
            }
            self.state.1 = c.poster_changes.clone();
        }
        if self.state.2 != c.people {
            self.people = mesh::people(&ctx, &self.light, &c.people);
            for w in &mut self.workers {
                w.upload_people(&self.people);
            }
            self.state.2 = c.people.clone();
        }
    }

    /// The generator of one view's sensor noise, after its exposure jitter (in EV) was drawn.
    fn view_rng(&self, v: &View, frame_seed: u64) -> (ChaCha8Rng, f32) {
        let p = &self.params;
        let seed = [
            p.noise.seed,
            frame_seed,
            v.x.to_bits() as u64,
            v.y.to_bits() as u64,
            v.yaw_rad.to_bits() as u64,
        ]
        .iter()
        .fold(0x9e37_79b9_7f4a_7c15u64, |h, &x| splitmix(h ^ x));
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let jitter_ev = if p.noise.exposure_jitter_ev > 0.0 {
            Normal::new(0.0, p.noise.exposure_jitter_ev).map_or(0.0, |n| n.sample(&mut rng))
        } else {
            0.0
        };
        (rng, jitter_ev)
    }

    /// The uniform and frustum of one view, and the generator of its sensor noise.
    fn setup(&self, v: &View, c: &Conditions) -> (ViewSetup, ChaCha8Rng) {
        let p = &self.params;
        let (rng, jitter_ev) = self.view_rng(v, c.frame_seed);
        // Auto exposure renders at the base exposure and scales after metering (`expose`).
        let gain = match p.exposure.mode {
            ControlMode::Fixed => 2f32.powf(p.exposure_ev + jitter_ev),
            ControlMode::Auto => 1.0,
        };
        let tilt = p.tilt_deg.to_radians();
        let eye = [v.x, v.y, p.height_m];
        let forward = [
            v.yaw_rad.cos() * tilt.cos(),
            v.yaw_rad.sin() * tilt.cos(),
            tilt.sin(),
        ];
        let (lo, hi) = self.scene.bounds();
        let far = 4.0 * ((hi[0] - lo[0]).hypot(hi[1] - lo[1]) + 40.0);
        let view_proj = mul(
            &perspective(p.hfov_deg.to_radians(), 0.05, far),
            &look_to(eye, forward),
        );
        let light = c.light;
        let (ext_glass, backdrop) = match light {
            Light::Night => (0.8, 0.03),
            Light::Day | Light::Off => (0.2, 1.6),
        };
        let uniform = ViewUniform {
            view_proj,
            eye: [eye[0], eye[1], eye[2], gain],
            light: [
                light.artificial(),
                light.daylight(),
                ext_glass,
                p.supersample as f32,
            ],
            misc: [self.scene.ceiling_height_m, backdrop, 0.0, 0.3],
        };
        let planes = frustum_planes(&view_proj);
        (
            ViewSetup {
                uniform,
                planes,
                unit_planes: planes.map(|p| {
                    let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt().max(1e-12);
                    p.map(|v| v / l)
                }),
                visible: None,
                cull_triangles: p.occlusion_culling,
                sees_out: true,
            },
            rng,
        )
    }
}

/// Views per submit when several devices render side by side: 16 rendered faster than 64
/// or 32 (`wivi bench render`, BENCHMARKS.md, camera round 3), and a call of fewer views
/// keeps to one device.
const PIECE_VIEWS: usize = 16;

/// The change in force for poster `id`: the last of `changes` naming it.
fn effective_change(changes: &[PosterChange], id: &str) -> Option<PosterChange> {
    changes.iter().rev().find(|ch| ch.id == id).cloned()
}

/// Calls `f(image, index, item)` for each view's `per_view` bytes of `pixels` with its item of
/// `items`, on up to `threads` threads for calls of many views (each view on its own: the
/// result does not depend on the thread count).
fn for_each_view<T: Send>(
    threads: usize,
    pixels: &mut [u8],
    per_view: usize,
    items: &mut [T],
    f: &(dyn Fn(&mut [u8], usize, &mut T) + Sync),
) {
    let n = items.len();
    // Below some 64 views a thread costs more than it saves (about 10 µs a view).
    let threads = threads.clamp(1, 8).min(n / 32).max(1);
    let per_thread = n.div_ceil(threads).max(1);
    let part = |t: usize, px: &mut [u8], it: &mut [T]| {
        for (k, (img, item)) in px.chunks_mut(per_view).zip(it.iter_mut()).enumerate() {
            f(img, t * per_thread + k, item);
        }
    };
    if threads == 1 {
        part(0, pixels, items);
        return;
    }
    std::thread::scope(|scope| {
        for (t, (px, it)) in pixels
            .chunks_mut(per_thread * per_view)
            .zip(items.chunks_mut(per_thread))
            .enumerate()
        {
            scope.spawn(move || part(t, px, it));
        }
    });
}

/// Adds Gaussian read noise of `sd` DN (none when 0) to `img` from `rng`.
fn add_noise(sd: f32, img: &mut [u8], rng: &mut ChaCha8Rng) {
    if sd <= 0.0 {
        return;
    }
    let Ok(normal) = Normal::new(0.0f32, sd) else {
        return;
    };
    for px in img.iter_mut() {
        *px = (*px as f32 + normal.sample(rng)).round().clamp(0.0, 255.0) as u8;
    }
}

/// The azimuths (counter-clockwise from east, radians, `lo ≤ hi`) a square view of field of
/// view `fov_rad` at heading `yaw_rad` and tilt `tilt_rad` spans: those of its corner rays,
/// or all round when it takes in the zenith or the nadir.
fn azimuth_span(yaw_rad: f32, tilt_rad: f32, fov_rad: f32) -> (f32, f32) {
    let half = fov_rad / 2.0;
    if tilt_rad.abs() + half >= std::f32::consts::FRAC_PI_2 - 1e-3 {
        return (
            yaw_rad - std::f32::consts::PI,
            yaw_rad + std::f32::consts::PI,
        );
    }
    // A corner ray in camera axes (forward, right, up), turned into heading offsets.
    let t = half.tan();
    let mut span = 0.0f32;
    for (r, u) in [(t, t), (t, -t)] {
        let forward = tilt_rad.cos() - u * tilt_rad.sin();
        span = span.max(r.atan2(forward));
    }
    (yaw_rad - span, yaw_rad + span)
}

/// One round of SplitMix64: a well-mixed 64-bit hash step.
fn splitmix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}
