//! Robustness sweeps (`wivi sweep`): the models of a run trained once, then for each share
//! of the APs and each seed, that share reconfigured at random on the main test day (the
//! radio's `random_reconfiguration`: removals, moves, replacements, power changes), the test
//! run recorded and every method evaluated. `sweep.json` holds every point; `sweep.png`
//! draws RMSE against the share, mean ± standard deviation over the seeds.
//!
//! A sweep day is the scenario's main test day with its explicit AP changes replaced by the
//! random reconfiguration; its light, people, furniture and posters stay. Seed `s` draws the
//! reconfiguration (the `changes` seed) and the day's fading and missed scans (the
//! `radio_measurement` seed), both derived from the scenario's by the name `sweep/s`; the
//! photos are the same for every point.

pub mod plot;

use crate::experiment::{stages, Console, Experiment, Trained};
use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use wivi_localizer::io::write_atomic;
use wivi_localizer::metrics::Summary;
use wivi_sim::radio::{random_reconfiguration, ApChange};
use wivi_sim::scenario::{RandomAps, Scenario, Seeds};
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
    Ok(Scenario::parse(&text, &scenario.path)?)
}

/// Directory name of a sweep point.
fn point_dir(day: &str, fraction: f32, seed_index: usize) -> String {
    format!("{day}-ap{fraction:.2}-seed{seed_index}")
}

/// Mean, population standard deviation, minimum and maximum of `v` (not empty).
fn stats(v: &[f64]) -> (f64, f64, f64, f64) {
    let n = v.len().max(1) as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (mean, var.sqrt(), min, max)
}

/// Per method, the RMSE statistics at each share of `points`.
pub fn summarize(fractions: &[f32], points: &[SweepPoint]) -> BTreeMap<String, Vec<SweepStat>> {
    let mut out: BTreeMap<String, Vec<SweepStat>> = BTreeMap::new();
    let names: Vec<String> = points
        .first()
        .map(|p| p.methods.keys().cloned().collect())
        .unwrap_or_default();
    for name in names {
        let per: Vec<SweepStat> = fractions
            .iter()
            .filter_map(|&f| {
                let v: Vec<f64> = points
                    .iter()
                    .filter(|p| p.fraction == f)
                    .filter_map(|p| p.methods.get(&name).map(|s| s.rmse_m))
                    .collect();
                (!v.is_empty()).then(|| {
                    let (mean, std, min, max) = stats(&v);
                    SweepStat {
                        fraction: f,
                        rmse_mean_m: mean,
                        rmse_std_m: std,
                        rmse_min_m: min,
                        rmse_max_m: max,
                        runs: v.len(),
                    }
                })
            })
            .collect();
        out.insert(name, per);
    }
    out
}

/// Runs the sweep `spec` on the main test day of `exp`, training (or reusing) its model first;
/// writes `sweep.json` and `sweep.png` into the run's `sweep/`.
pub fn run_sweep(exp: &Experiment, spec: &SweepSpec, console: &Console) -> Result<SweepFile> {
    if spec.fractions.is_empty() || spec.seeds == 0 {
        bail!("a sweep needs at least one share of APs and one seed");
    }
    if let Some(f) = spec.fractions.iter().find(|f| !(0.0..=1.0).contains(*f)) {
        bail!("--ap-change: {f} is not a share in [0, 1]");
    }
    if !(spec.max_move_m.is_finite() && spec.max_move_m >= 0.0) {
        bail!("--max-move-m must be a distance ≥ 0");
    }
    let day = exp.main_test_day()?;
    let mut times = Default::default();
    let trained: Trained = exp.train(console, &mut times)?;
    let dir = exp.layout.sweep();
    let sc = &exp.scenario;
    let mut points = Vec::new();
    for &fraction in &spec.fractions {
        for seed_index in 0..spec.seeds {
            let v = variant(sc, &day, fraction, spec.max_move_m, seed_index)?;
            let qdir = dir.join(point_dir(&day, fraction, seed_index));
            let queries = stages::query(&v, &day, &qdir, console)?;
            let outcome = exp.evaluate(&trained, &queries, &qdir)?;
            let changes = random_reconfiguration(
                &sc.scene,
                fraction,
                spec.max_move_m,
                Seeds::for_day(v.seeds.changes, &day),
            );
            points.push(SweepPoint {
                fraction,
                seed_index,
                changes,
                n_test: outcome.evaluation.n_test,
                methods: outcome.metrics.methods,
            });
        }
    }
    let file = SweepFile {
        scenario: sc.file.name.clone(),
        seed: sc.seeds.master,
        day: day.clone(),
        n_aps: sc.scene.access_points.len(),
        max_move_m: spec.max_move_m,
        fractions: spec.fractions.clone(),
        seeds: spec.seeds,
        summary: summarize(&spec.fractions, &points),
        points,
    };
    let mut json = serde_json::to_vec_pretty(&file).context("cannot encode sweep.json")?;
    json.push(b'\n');
    let path = dir.join("sweep.json");
    write_atomic(&path, &json).with_context(|| format!("cannot write {}", path.display()))?;
    plot::sweep_figure(&dir.join("sweep.png"), &file)?;
    Ok(file)
}

/// The sweep's table: one line per method, mean ± std RMSE at each share.
pub fn format_sweep(file: &SweepFile, names: &[&str]) -> String {
    let mut s = format!("{:<24}", "RMSE (m), mean ± std");
    for f in &file.fractions {
        s.push_str(&format!(" {:>13}", format!("{:.0}% APs", 100.0 * f)));
    }
    s.push('\n');
    for name in names {
        let Some(stats) = file.summary.get(*name) else {
            continue;
        };
        s.push_str(&format!("{name:<24}"));
        for st in stats {
            s.push_str(&format!(
                " {:>13}",
                format!("{:.2} ± {:.2}", st.rmse_mean_m, st.rmse_std_m)
            ));
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(fraction: f32, rmse_m: f64) -> SweepPoint {
        let s = Summary {
            rmse_m,
            mae_m: 0.0,
            std_m: 0.0,
            mean_m: 0.0,
            median_m: 0.0,
            p90_m: 0.0,
            max_m: 0.0,
            under_1m: 0.0,
            under_2m: 0.0,
            under_3m: 0.0,
        };
        SweepPoint {
            fraction,
            seed_index: 0,
            changes: Vec::new(),
            n_test: 1,
            methods: BTreeMap::from([("wifi".to_string(), s)]),
        }
    }

    #[test]
    fn rmse_statistics_are_taken_per_share_over_the_seeds() {
        let pts = [point(0.0, 1.0), point(0.0, 3.0), point(0.5, 4.0)];
        let s = &summarize(&[0.0, 0.5], &pts)["wifi"];
        assert_eq!(s.len(), 2);
        assert_eq!(
            (s[0].rmse_mean_m, s[0].rmse_std_m, s[0].runs),
            (2.0, 1.0, 2)
        );
        assert_eq!((s[0].rmse_min_m, s[0].rmse_max_m), (1.0, 3.0));
        assert_eq!(
            (s[1].rmse_mean_m, s[1].rmse_std_m, s[1].runs),
            (4.0, 0.0, 1)
        );
    }
}

#[cfg(test)]
mod variant_tests {
    use super::*;
    use std::path::PathBuf;
    use wivi_sim::radio::apply_ap_changes;

    #[test]
    fn a_sweep_day_has_exactly_the_changes_the_sweep_records() {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/quick.toml");
        let s = Scenario::load(&path).unwrap();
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
