//! `wivi camera`: what the camera's photos tell apart, as files (the aliasing map).

use super::render::CameraArgs;
use crate::aliasing::{aliasing_map, draw_png, parse_light, AliasingSettings};
use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};
use std::path::PathBuf;
use wivi_localizer::io::write_atomic;
use wivi_sim::camera::Camera;
use wivi_sim::World;

/// Camera subcommands.
#[derive(Subcommand)]
pub enum CameraCmd {
    /// The visual aliasing map: for every survey point, the points whose photo rings look
    /// most like its own (visual_nn's image distance) and how far away they are, as
    /// DIR/aliasing-LIGHT.json and DIR/aliasing-LIGHT.png.
    Aliasing(AliasingArgs),
}

/// Arguments of `wivi camera aliasing`.
#[derive(Debug, Args)]
pub struct AliasingArgs {
    /// The scene file (TOML).
    #[arg(long)]
    pub scene: PathBuf,
    /// Light condition: day, night or off.
    #[arg(long, default_value = "day")]
    pub light: String,
    /// Photos in each point's ring, evenly spaced from east (a survey's: 100).
    #[arg(long, default_value_t = 100)]
    pub photos: usize,
    /// Look-alikes listed per point in the JSON file.
    #[arg(long, default_value_t = 3)]
    pub top: usize,
    /// Floor distance beyond which a nearest look-alike counts as far, in metres.
    #[arg(long, default_value_t = 5.0)]
    pub far_m: f64,
    /// Camera settings.
    #[command(flatten)]
    pub camera: CameraArgs,
    /// The directory to write aliasing-LIGHT.json and aliasing-LIGHT.png into (made if
    /// missing).
    #[arg(long, default_value = "aliasing")]
    pub out: PathBuf,
}

/// Runs a camera subcommand.
pub fn run(cmd: CameraCmd) -> Result<()> {
    match cmd {
        CameraCmd::Aliasing(a) => aliasing(a),
    }
}

fn aliasing(a: AliasingArgs) -> Result<()> {
    let light = parse_light(&a.light)?;
    if !(1..=3600).contains(&a.photos) {
        bail!("--photos must be between 1 and 3600, is {}", a.photos);
    }
    if a.top == 0 {
        bail!("--top must be at least 1");
    }
    if !(a.far_m.is_finite() && a.far_m > 0.0) {
        bail!(
            "--far-m must be a positive number of metres, is {}",
            a.far_m
        );
    }
    // The camera needs no world: it is built for its checks alone.
    let (scene, _) = World::load(&a.scene)?;
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create the directory {}", a.out.display()))?;
    let settings = AliasingSettings {
        photos_per_point: a.photos,
        look_alikes: a.top,
        far_m: a.far_m,
        ..AliasingSettings::default()
    };
    let mut camera = Camera::new(&scene, a.camera.params()).context("cannot start the camera")?;
    let map = aliasing_map(&scene, &mut camera, light, &settings)
        .with_context(|| a.scene.display().to_string())?;
    let json = a.out.join(format!("aliasing-{}.json", light.name()));
    let png = a.out.join(format!("aliasing-{}.png", light.name()));
    write_atomic(&json, &map.to_json()?)
        .with_context(|| format!("cannot write {}", json.display()))?;
    write_atomic(&png, &draw_png(&scene, &map)?)
        .with_context(|| format!("cannot write {}", png.display()))?;
    let s = &map.summary;
    println!(
        "{} ({}): {} of {} survey points have their nearest look-alike more than {} m away, in {} groups",
        a.scene.display(),
        light.name(),
        s.far_points,
        s.points,
        s.far_m,
        s.groups.len()
    );
    for g in &s.groups {
        let ids: Vec<String> = g.points.iter().map(|p| p.to_string()).collect();
        println!(
            "  points {} ({}), {:.1} m across",
            ids.join(", "),
            g.rooms.join(", "),
            g.span_m
        );
    }
    println!("{}\n{}", json.display(), png.display());
    Ok(())
}
