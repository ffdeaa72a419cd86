//! `wivi bench render`: how fast the camera renders, batched and one view at a time.

use super::render::{CameraArgs, LightArg};
use crate::bench::timing::process_cpu_s;
use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;
use wivi_sim::bench::render::{render_batched, survey_views};
use wivi_sim::camera::{Camera, CameraParams, Conditions};
use wivi_sim::World;

/// Arguments of `wivi bench render`.
#[derive(Debug, Args)]
pub struct BenchRenderArgs {
    /// The scene file (TOML).
    #[arg(long, default_value = "scenes/teaching-building.toml")]
    pub scene: PathBuf,
    /// Views rendered for the batched figure (from all survey points, 100 headings each, in
    /// survey order, cycled).
    #[arg(long, default_value_t = 4096)]
    pub views: usize,
    /// Views per submit.
    #[arg(long, default_value_t = 256)]
    pub batch: u32,
    /// Single views rendered for the latency figure.
    #[arg(long, default_value_t = 50)]
    pub singles: usize,
    /// Light condition.
    #[arg(long, value_enum, default_value_t = LightArg::Day)]
    pub light: LightArg,
    /// Camera settings.
    #[command(flatten)]
    pub camera: CameraArgs,
}

/// Runs the benchmark and prints its figures.
pub fn run(a: BenchRenderArgs) -> Result<()> {
    if a.views == 0 {
        bail!("--views must be at least 1");
    }
    // The camera needs no world: it is built for its checks alone.
    let (scene, _) = World::load(&a.scene)?;
    let points = scene.survey_points();
    if points.is_empty() {
        bail!("{} has no survey points to render from", a.scene.display());
    }
    let params = CameraParams {
        max_views_per_submit: a.batch,
        ..a.camera.params()
    };
    let t0 = Instant::now();
    let mut camera = Camera::new(&scene, params).context("cannot start the camera")?;
    let setup_s = t0.elapsed().as_secs_f64();
    let conditions = Conditions::with_light(a.light.into());
    let views = survey_views(&points, a.views);
    let stats = camera.stats();
    println!("adapter: {}", camera.adapter());
    println!(
        "scene: {} — building {} triangles ({} chunks), furniture and posters {} triangles, {} texture layers; camera set up in {:.2} s",
        a.scene.display(),
        stats.building_triangles,
        stats.chunks,
        stats.movable_triangles,
        stats.texture_layers,
        setup_s
    );
    // Warm up: shader compilation, first allocations.
    camera.render(
        &views[..views.len().min(camera.batch_capacity() as usize)],
        &conditions,
    )?;
    let cap = camera.batch_capacity() as usize;
    let cpu0 = process_cpu_s();
    let t = Instant::now();
    let triangles = render_batched(&mut camera, &views, &conditions)?;
    let batched_s = t.elapsed().as_secs_f64();
    let cpu_s = process_cpu_s().zip(cpu0).map(|(b, a)| b - a);
    println!(
        "batched: {} views of {}×{} (supersampled {}×) in {:.3} s = {:.0} views/s, {} views per submit, {:.0} triangles drawn per view",
        views.len(),
        params.size_px,
        params.size_px,
        params.supersample,
        batched_s,
        views.len() as f64 / batched_s,
        cap,
        triangles as f64 / views.len() as f64
    );
    if let Some(cpu) = cpu_s {
        println!(
            "batched: {:.1} ms of CPU time (all threads) per 1000 views, {:.0} views per CPU-second",
            cpu / views.len() as f64 * 1e6,
            views.len() as f64 / cpu
        );
    }
    let mut lat = Vec::with_capacity(a.singles);
    for v in views.iter().take(a.singles.max(1)) {
        let t = Instant::now();
        camera.render(std::slice::from_ref(v), &conditions)?;
        lat.push(t.elapsed().as_secs_f64() * 1e3);
    }
    lat.sort_by(f64::total_cmp);
    println!(
        "single view: median {:.2} ms, min {:.2} ms, max {:.2} ms over {} views",
        lat[lat.len() / 2],
        lat[0],
        lat[lat.len() - 1],
        lat.len()
    );
    Ok(())
}
