//! Robustness sweeps (`wivi sweep`): the models of a run trained once (or kept), then the
//! main test day changed in one of two ways, its test run recorded and every method
//! evaluated at each point.
//!
//! **The share sweep** (`--ap-change 0,0.25,…`): for each share of the APs and each seed,
//! that share reconfigured at random (the radio's `random_reconfiguration`: each drawn AP
//! removed, moved, replaced or re-powered by ±3 or ±6 dB). The sweep day is the main test day
//! with its explicit AP changes replaced by the random reconfiguration; its light, people,
//! furniture and posters stay. Seed `s` draws the reconfiguration (the `changes` seed) and
//! the day's fading and missed scans (the `radio_measurement` seed), both derived from the
//! scenario's by the name `sweep/s`; the photos are the same for every point. `sweep.png`
//! draws RMSE against the share, mean ± standard deviation over the seeds.
//!
//! **The kind sweeps** (one factor at a time; any of `--remove`, `--move`, `--replace`,
//! `--power`, `--light`, `--people`, each with its own levels): each kind swept alone from a
//! base day, the main test day without its own AP changes, light, people, furniture and
//! posters kept but for the one swept (module [`kinds`]).
//! - `--remove N,…`: N physical APs switched off; `--move N,…`: N APs moved to a random free
//!   spot up to `--max-move-m` away; `--replace N,…`: N APs replaced by new hardware (new
//!   BSSIDs, never seen by the model). The APs are drawn per seed; for one seed a larger N
//!   changes a superset of the APs of a smaller one.
//! - `--power DB,…`: a transmit power step of DB decibels, up or down (the sign drawn per AP
//!   and seed, the same at every level), on both bands of `--power-aps` APs drawn per seed
//!   (default: a quarter of the physical APs, rounded). Enterprise transmit power control
//!   moves in 3 dB steps: each Cisco power level is "approximately a 50% (or 3 dBm)
//!   reduction in transmit power from the previous power level" (Cisco WLAN Controller Web
//!   Interface User Guide, OL-7416-04, "Configuring Tx Power Levels"; RRM's TPC assigns
//!   these levels), so 3, 6 and 10 dB are one, two and about three levels.
//! - `--light day,night,off`: the day's light condition (the camera's `Light`).
//! - `--people N,…`: N people walking the floor (the day's `people.count`).
//!
//! The AP kinds change only the radio: their photos are the base day's. Light and people
//! change the photos, which are recorded anew with camera and people seeds of their own per
//! seed. Seeds are named `sweep/KIND/i`, the same at every level of a kind.
//! `sweep.json` gains `kinds`, one entry per kind swept: its levels, every point (level,
//! seed, the AP changes drawn, the day's light and people, every method's figures) and per
//! method and level the RMSE mean, standard deviation, minimum and maximum and the mean and
//! standard deviation of the share of errors ≤ 2 m over the seeds. `sweep-kinds.png` draws
//! one column per kind: RMSE (top) and the ≤ 2 m share (bottom), mean ± standard deviation.
//!
//! With a kind flag the share sweep runs only when `--ap-change` is given too; without one
//! it runs with its default shares.
//!
//! **Shards** (`--shard I/N`, then `wivi sweep merge`): the sweep's points in one fixed order
//! (module [`jobs`]), shard I running every N-th, each resumable; the merge writes the
//! `sweep.json` and figures an unsharded run writes, byte for byte (module [`shard`]).

pub mod jobs;
pub mod kinds;
pub mod kinds_plot;
pub mod plot;
pub mod shard;
pub mod stats;
pub mod table;

pub use stats::summarize;
pub use table::{format_kinds, format_sweep};

use crate::experiment::{Console, Experiment, Trained};
use anyhow::{bail, Context, Result};
use jobs::{assemble, run_job, SweepKey};
use kinds::{default_power_aps, KindLevels, KindSweep};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use wivi_localizer::io::write_atomic;
use wivi_localizer::metrics::Summary;
use wivi_sim::radio::ApChange;
use wivi_sim::scenario::{RandomAps, Scenario};
use wivi_sim::seeds::sub_seed;

/// What a sweep varies.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Shares of the physical APs reconfigured, each in [0, 1].
    pub fractions: Vec<f32>,
    /// Seeds per share.
    pub seeds: usize,
    /// Farthest a moved AP goes, in metres.
    pub max_move_m: f32,
    /// The kinds swept one at a time, each with its levels (none: no kind sweep).
    pub kinds: Vec<KindLevels>,
    /// APs whose power a power sweep steps; default: a quarter of the physical APs, rounded.
    pub power_aps: Option<usize>,
}

/// One point of a sweep: a share, a seed, what changed and every method's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// Share of the physical APs reconfigured.
    pub fraction: f32,
    /// The seed's index, 0-based.
    pub seed_index: usize,
    /// The AP changes drawn, as scenario data.
    pub changes: Vec<ApChange>,
    /// Number of test queries.
    pub n_test: usize,
    /// Figures per method.
    pub methods: BTreeMap<String, Summary>,
}

/// RMSE of one method at one share over the seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SweepStat {
    /// Share of the APs reconfigured.
    pub fraction: f32,
    /// Mean RMSE over the seeds, in metres.
    pub rmse_mean_m: f64,
    /// Population standard deviation of the RMSE over the seeds, in metres.
    pub rmse_std_m: f64,
    /// Smallest RMSE, in metres.
    pub rmse_min_m: f64,
    /// Largest RMSE, in metres.
    pub rmse_max_m: f64,
    /// Number of seeds.
    pub runs: usize,
}

/// `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepFile {
    /// The scenario's name.
    pub scenario: String,
    /// Its master seed.
    pub seed: u64,
    /// The test day swept.
    pub day: String,
    /// Physical APs of the scene.
    pub n_aps: usize,
    /// Farthest a moved AP goes, in metres.
    pub max_move_m: f32,
    /// Shares swept, in order.
    pub fractions: Vec<f32>,
    /// Seeds per share.
    pub seeds: usize,
    /// Every point, share by share, seed by seed.
    pub points: Vec<SweepPoint>,
    /// Per method, its RMSE at each share.
    pub summary: BTreeMap<String, Vec<SweepStat>>,
    /// The kind sweeps, one kind at a time (absent when none ran).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub kinds: Vec<KindSweep>,
    /// Set only by `wivi sweep merge --partial` when shards were missing: which ones.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub partial: Option<Partial>,
}

/// What a partial merge lacks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Partial {
    /// The sweep's number of shards.
    pub shards: usize,
    /// The shards missing or unfinished, 1-based.
    pub missing_shards: Vec<usize>,
    /// Points of the sweep missing from this file.
    pub missing_points: usize,
    /// Points of the whole sweep.
    pub total_points: usize,
}

impl Partial {
    /// For figure titles and the terminal: "PARTIAL: 6 of 12 points, shards 2, 4 of 4 missing".
    pub fn label(&self) -> String {
        let list: Vec<String> = self.missing_shards.iter().map(|i| i.to_string()).collect();
        format!(
            "PARTIAL: {} of {} points, shard(s) {} of {} missing",
            self.total_points - self.missing_points,
            self.total_points,
            list.join(", "),
            self.shards
        )
    }
}

/// The scenario of one sweep point: `day` with its explicit AP changes replaced by a random
/// reconfiguration of `fraction`, seeds derived for `seed_index`.
pub fn variant(
    scenario: &Scenario,
    day: &str,
    fraction: f32,
    max_move_m: f32,
    seed_index: usize,
) -> Result<Scenario> {
    let mut f = scenario.file.clone();
    let Some(d) = f.days.iter_mut().find(|d| d.name == day) else {
        bail!("{}: has no day \"{day}\"", scenario.path.display());
    };
    d.changes.aps.clear();
    d.changes.random_aps = Some(RandomAps {
        fraction,
        max_move_m,
    });
    let label = format!("sweep/{seed_index}");
    f.seeds.changes = Some(sub_seed(scenario.seeds.changes, &label));
    f.seeds.radio_measurement = Some(sub_seed(scenario.seeds.radio_measurement, &label));
    let text = toml::to_string(&f).context("cannot write the sweep's scenario")?;
    Ok(crate::training_table::parse_scenario(
        &text,
        &scenario.path,
    )?)
}

/// Directory name of a sweep point.
pub fn point_dir(day: &str, fraction: f32, seed_index: usize) -> String {
    format!("{day}-ap{fraction:.2}-seed{seed_index}")
}

/// Checks `spec` against a scene of `n_aps` physical APs: the number of APs a power sweep
/// steps, or a message naming the flag.
fn check(spec: &SweepSpec, n_aps: usize) -> Result<usize> {
    if spec.seeds == 0 {
        bail!("--seeds: a sweep needs at least one seed");
    }
    if spec.fractions.is_empty() && spec.kinds.is_empty() {
        bail!("a sweep needs --ap-change or one of --remove, --move, --replace, --power, --light, --people");
    }
    if let Some(f) = spec.fractions.iter().find(|f| !(0.0..=1.0).contains(*f)) {
        bail!("--ap-change: {f} is not a share in [0, 1]");
    }
    if !(spec.max_move_m.is_finite() && spec.max_move_m >= 0.0) {
        bail!("--max-move-m must be a distance ≥ 0");
    }
    let power_aps = spec.power_aps.unwrap_or_else(|| default_power_aps(n_aps));
    for k in &spec.kinds {
        k.check(n_aps, power_aps)?;
    }
    Ok(power_aps)
}

/// Runs the sweep `spec` on the main test day of `exp`, training (or reusing) its model first;
/// writes `sweep.json`, and `sweep.png` (the share sweep) and `sweep-kinds.png` (the kind
/// sweeps) for the parts that ran, into the run's `sweep/`.
pub fn run_sweep(exp: &Experiment, spec: &SweepSpec, console: &Console) -> Result<SweepFile> {
    let key = SweepKey::new(exp, spec)?;
    let mut times = Default::default();
    let trained: Trained = exp.train(console, &mut times)?;
    let results = key
        .jobs()
        .iter()
        .map(|job| run_job((exp, &trained), &key, job, console).map(Some))
        .collect::<Result<Vec<_>>>()?;
    let file = assemble(&key, &results, None);
    write_sweep(&exp.layout.sweep(), &file)?;
    Ok(file)
}

/// Writes `file` into the sweep directory `dir`: `sweep.json`, and the figures of the parts
/// it has (a figure of a part it lacks, left by an earlier sweep, is removed).
pub fn write_sweep(dir: &Path, file: &SweepFile) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut json = serde_json::to_vec_pretty(file).context("cannot encode sweep.json")?;
    json.push(b'\n');
    let path = dir.join("sweep.json");
    write_atomic(&path, &json).with_context(|| format!("cannot write {}", path.display()))?;
    draw_or_remove(&dir.join(SHARE_FIGURE), !file.fractions.is_empty(), |p| {
        plot::sweep_figure(p, file)
    })?;
    draw_or_remove(&dir.join(KINDS_FIGURE), !file.kinds.is_empty(), |p| {
        kinds_plot::kinds_figure(p, file)
    })
}

/// The share sweep's figure in the sweep directory.
pub const SHARE_FIGURE: &str = "sweep.png";

/// The kind sweeps' figure in the sweep directory.
pub const KINDS_FIGURE: &str = "sweep-kinds.png";

/// Draws the figure at `path` when its part of the sweep ran (`made`), else removes one left
/// by an earlier sweep: it would not match `sweep.json`.
fn draw_or_remove(path: &Path, made: bool, draw: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    if made {
        draw(path)
    } else if path.exists() {
        std::fs::remove_file(path)
            .with_context(|| format!("cannot remove the stale {}", path.display()))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod variant_tests {
    use super::*;
    use std::path::PathBuf;
    use wivi_sim::radio::{apply_ap_changes, random_reconfiguration};
    use wivi_sim::scenario::Seeds;

    #[test]
    fn a_sweep_day_has_exactly_the_changes_the_sweep_records() {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/quick.toml");
        let s = crate::training_table::load_scenario(&path).unwrap();
        let n = s.scene.access_points.len();
        for (fraction, seed_index) in [(0.0, 0), (0.5, 0), (0.5, 1), (1.0, 2)] {
            let v = variant(&s, "day90", fraction, 10.0, seed_index).unwrap();
            let day = v.day("day90").unwrap();
            assert!(day.changes.aps.is_empty());
            let seed = Seeds::for_day(v.seeds.changes, "day90");
            let changes = random_reconfiguration(&s.scene, fraction, 10.0, seed);
            assert_eq!(changes.len(), (fraction * n as f32).round() as usize);
            let expected = apply_ap_changes(&s.scene, &changes, seed).unwrap();
            let got = v.day_scene(day).unwrap();
            assert_eq!(got.access_points, expected.access_points);
            // The rest of the day (furniture, posters) and the survey day are as in the file.
            assert_eq!(
                got.furniture,
                s.day_scene(s.day("day90").unwrap()).unwrap().furniture
            );
            assert_eq!(v.survey_day(), s.survey_day());
        }
        let a = variant(&s, "day90", 0.5, 10.0, 0).unwrap();
        let b = variant(&s, "day90", 0.5, 10.0, 1).unwrap();
        assert_ne!(a.seeds.changes, b.seeds.changes);
        assert_ne!(a.seeds.radio_measurement, b.seeds.radio_measurement);
        assert_eq!(a.seeds.camera, s.seeds.camera);
        assert!(variant(&s, "day7", 0.5, 10.0, 0).is_err());
    }
}
