//! `wivi scene`: check a scene file, draw its map.

use crate::plot::{render_png, FloorPlan, FloorStyle};
use anyhow::Result;
use clap::Subcommand;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use wivi_sim::scene::DoorState;
use wivi_sim::{Scene, World};

/// Scene subcommands.
#[derive(Subcommand)]
pub enum SceneCmd {
    /// Validate a scene and print a summary; exits non-zero on a bad scene.
    Check {
        /// The scene file (TOML).
        file: PathBuf,
    },
    /// Draw the floor from above as a PNG: walls by material, doors, windows, rooms,
    /// furniture, APs and survey points.
    Map {
        /// The scene file (TOML).
        file: PathBuf,
        /// The PNG to write.
        #[arg(long, default_value = "map.png")]
        out: PathBuf,
        /// Scale, in pixels per metre.
        #[arg(long, default_value_t = 24.0)]
        px_per_m: f32,
    },
}

/// Runs a scene subcommand.
pub fn run(cmd: SceneCmd) -> Result<()> {
    match cmd {
        SceneCmd::Check { file } => {
            // The world is built for its checks (the robot fits, the APs hang free).
            let (scene, _) = World::load(&file)?;
            println!("{}", summary(&file, &scene));
            Ok(())
        }
        SceneCmd::Map {
            file,
            out,
            px_per_m,
        } => {
            let (scene, world) = World::load(&file)?;
            map(&scene, &world, &out, px_per_m)?;
            println!("{}: map written to {}", file.display(), out.display());
            Ok(())
        }
    }
}

/// A scene's summary for people: size, rooms by kind, walls, doors, windows, furniture, APs,
/// survey points.
pub fn summary(file: &Path, scene: &Scene) -> String {
    let (lo, hi) = scene.bounds();
    let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
    for r in &scene.rooms {
        *kinds.entry(r.kind.name()).or_default() += 1;
    }
    let rooms: Vec<String> = kinds
        .iter()
        .map(|(k, n)| format!("{n} {}", plural(k, *n)))
        .collect();
    let closed = scene
        .doors
        .iter()
        .filter(|d| d.state == DoorState::Closed)
        .count();
    let pieces: usize = scene.furniture.iter().map(|f| f.centres().len()).sum();
    let aps = scene.logical_aps();
    let b24 = aps
        .iter()
        .filter(|a| a.band == wivi_sim::scene::Band::Ghz2_4)
        .count();
    format!(
        "{}: {} — {:.1} m × {:.1} m\n  rooms: {} ({})\n  walls: {}, doors: {} ({} open, {} closed), windows: {}\n  \
         furniture: {} pieces in {} entries, posters: {}\n  access points: {} physical, {} logical \
         ({} on 2.4 GHz, {} on 5 GHz)\n  survey points: {}",
        file.display(),
        scene.name,
        hi[0] - lo[0],
        hi[1] - lo[1],
        scene.rooms.len(),
        rooms.join(", "),
        scene.walls.len(),
        scene.doors.len(),
        scene.doors.len() - closed,
        closed,
        scene.windows.len(),
        pieces,
        scene.furniture.len(),
        scene.posters.len(),
        scene.access_points.len(),
        aps.len(),
        b24,
        aps.len() - b24,
        scene.survey_points().len()
    )
}

/// `classroom` → `classrooms` when `n` ≠ 1 (`study` → `study areas`).
fn plural(kind: &str, n: usize) -> String {
    let base = match kind {
        "study" => "study area",
        "hall" => "hall",
        other => other,
    };
    if n == 1 {
        base.to_string()
    } else {
        format!("{base}s")
    }
}

/// Largest map drawn, in pixels (about 300 MB of RGB in memory).
const MAX_MAP_PIXELS: u64 = 100_000_000;

/// Draws the map of `scene` (its world `world`) into `out`.
pub fn map(scene: &Scene, world: &World, out: &Path, px_per_m: f32) -> Result<()> {
    if !(px_per_m.is_finite() && (2.0..=200.0).contains(&px_per_m)) {
        anyhow::bail!("--px-per-m must be between 2 and 200, is {px_per_m}");
    }
    let points = scene.survey_points();
    let style = FloorStyle {
        px_per_m,
        title: format!(
            "{} — {} rooms, {} APs ({} BSSIDs), {} survey points",
            scene.name,
            scene.rooms.len(),
            scene.access_points.len(),
            scene.logical_aps().len(),
            points.len()
        ),
        ..FloorStyle::default()
    };
    let plan = FloorPlan::new(scene, world, style);
    let (w, h) = plan.size_px();
    if w as u64 * h as u64 > MAX_MAP_PIXELS {
        anyhow::bail!(
            "the map would be {w} × {h} pixels, more than {MAX_MAP_PIXELS}; lower --px-per-m"
        );
    }
    render_png(out, (w, h), |canvas| {
        plan.with_chart(canvas, |chart, legend| {
            plan.draw_building(chart)?;
            plan.draw_survey(chart, &points)?;
            plan.draw_aps(chart)?;
            plan.draw_legend(legend)
        })
    })
}
