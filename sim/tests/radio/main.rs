//! The radio model against the numbers the issue asks for, in small scenes written here: an
//! open hall, and the same hall split by one concrete wall.

mod changes;
mod propagation;

use std::path::Path;
use wivi_sim::radio::{RadioSeeds, RadioSim, WifiCard};
use wivi_sim::{Scene, World};

/// Seeds of every radio test.
pub const SEEDS: RadioSeeds = RadioSeeds {
    environment: 11,
    measurement: 12,
};

/// A 100 m × 100 m hall, `walls` and `radio` (TOML) added, one AP at `ap` with a 2.4 GHz and a
/// 5 GHz BSSID, and two more APs in corners.
pub fn hall(radio: &str, walls: &str, ap: [f32; 2]) -> Scene {
    let text = format!(
        r##"
name = "hall"
outline = [[0, 0], [100, 0], [100, 100], [0, 100]]
[radio]
{radio}
[materials.concrete]
radio = {{ loss_2g4_db = 12, loss_5g_db = 17 }}
[materials.nothing]
radio = {{ loss_2g4_db = 0, loss_5g_db = 0 }}
{walls}
[[access_points]]
id = "AP-1"
at = [{}, {}]
bssids = [{{ bssid = "00:00:00:00:01:01", band = "2.4GHz" }}, {{ bssid = "00:00:00:00:01:02", band = "5GHz" }}]
[[access_points]]
id = "AP-2"
at = [5, 5]
bssids = [{{ bssid = "00:00:00:00:02:01", band = "2.4GHz" }}, {{ bssid = "00:00:00:00:02:02", band = "5GHz" }}]
[[access_points]]
id = "AP-3"
at = [95, 95]
bssids = [{{ bssid = "00:00:00:00:03:01", band = "2.4GHz" }}]
"##,
        ap[0], ap[1]
    );
    Scene::parse(&text, Path::new("hall.toml")).unwrap()
}

/// One wall of `material` across the hall at x = 50, 0.2 m thick.
pub fn wall(material: &str) -> String {
    format!(
        "[[walls]]\npoints = [[50, 0], [50, 100]]\nthickness_m = 0.2\nmaterial = \"{material}\"\n"
    )
}

/// The world and radio of `scene` on `day`.
pub fn sim(scene: &Scene, day: u32) -> (World, RadioSim) {
    let world = World::new(scene);
    let sim = RadioSim::new(scene, &world, &WifiCard::default(), SEEDS, day).unwrap();
    (world, sim)
}

/// `n` scans one card period apart from `t0`, as (rows × K) readings.
pub fn series(sim: &RadioSim, world: &World, at: [f32; 2], t0: f64, n: usize) -> Vec<i16> {
    let links = sim.links_at(world, [at[0], at[1], sim.card().antenna_height_m]);
    let mut out = vec![0i16; n * links.links.len()];
    sim.scan_series(&links, t0, n, 0.0, &[], &mut out);
    out
}

/// Heard readings of column `col` of a (rows × k) matrix.
pub fn column(values: &[i16], k: usize, col: usize, not_heard: i16) -> Vec<f64> {
    values
        .iter()
        .skip(col)
        .step_by(k)
        .filter(|&&v| v != not_heard)
        .map(|&v| v as f64)
        .collect()
}

/// Mean of `v`.
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Population standard deviation of `v`.
pub fn sd(v: &[f64]) -> f64 {
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

/// Mean of readings in the linear domain (mW), back in dBm.
pub fn linear_mean_dbm(v: &[f64]) -> f64 {
    10.0 * mean(&v.iter().map(|x| 10f64.powf(x / 10.0)).collect::<Vec<_>>()).log10()
}
