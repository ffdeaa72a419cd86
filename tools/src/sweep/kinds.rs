//! Sweeps over one kind of change at a time (`--remove`, `--move`, `--replace`, `--power`,
//! `--light`, `--people`): each kind swept alone over its levels from one base day, the
//! scenario's main test day without its own AP changes (its light, people, furniture and
//! posters kept but for the one swept).
//!
//! Seed index `i` of kind `k` derives every seed it changes by the name `sweep/k/i`, the
//! same at every level: the AP changes (`changes`: which APs, where a moved one goes, a power
//! step's sign, a replacement's BSSIDs) and the test run's fading and missed scans
//! (`radio_measurement`) for every kind; for light and people, which change the photos, also
//! the camera's noise (`camera`) and the walkers (`people`). The AP kinds leave the photos'
//! seeds alone, so their photos are those of the base day. For one seed a larger count
//! changes a superset of the APs of a smaller one (sim's `changes_of_kind`), so the levels of
//! one seed differ only by the change swept.

use super::stats::{method_names, stats};
use crate::experiment::{stages, Console, Experiment, Trained};
use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use wivi_localizer::metrics::Summary;
use wivi_sim::camera::Light;
use wivi_sim::radio::changes::{changes_of_kind, KindOfChange};
use wivi_sim::radio::ApChange;
use wivi_sim::scenario::{Scenario, Seeds};
use wivi_sim::seeds::sub_seed;

/// A kind of change a sweep varies alone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChangeKind {
    /// Physical APs switched off.
    Remove,
    /// APs moved to a free spot within `max_move_m`.
    Move,
    /// APs replaced by new hardware: BSSIDs the model never saw.
    Replace,
    /// APs' transmit power stepped up or down.
    Power,
    /// The day's light condition.
    Light,
    /// People walking the floor.
    People,
}

impl ChangeKind {
    /// Every kind, in the order a sweep runs and draws them.
    pub const ALL: [ChangeKind; 6] = [
        ChangeKind::Remove,
        ChangeKind::Move,
        ChangeKind::Replace,
        ChangeKind::Power,
        ChangeKind::Light,
        ChangeKind::People,
    ];

    /// The kind's name, as in `sweep.json` and its command-line flag (`--remove`).
    pub fn name(self) -> &'static str {
        match self {
            ChangeKind::Remove => "remove",
            ChangeKind::Move => "move",
            ChangeKind::Replace => "replace",
            ChangeKind::Power => "power",
            ChangeKind::Light => "light",
            ChangeKind::People => "people",
        }
    }

    /// Whether the kind changes only the radio (the photos stay the base day's).
    pub fn radio_only(self) -> bool {
        !matches!(self, ChangeKind::Light | ChangeKind::People)
    }

    /// What a level of the kind is, for tables and figures.
    pub fn what(self) -> &'static str {
        match self {
            ChangeKind::Remove => "physical APs removed",
            ChangeKind::Move => "APs moved",
            ChangeKind::Replace => "APs replaced (new BSSIDs)",
            ChangeKind::Power => "power step (dB, ± per AP)",
            ChangeKind::Light => "light condition",
            ChangeKind::People => "people walking",
        }
    }
}

/// One level of a kind sweep: a count (APs or people), a power step or a light condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Level {
    /// Number of APs changed (remove, move, replace) or of people walking.
    Count(usize),
    /// Power step, in dB.
    Db(f32),
    /// Light condition.
    Light(Light),
}

impl Level {
    /// The level as tables and figures print it: `2`, `3 dB`, `night`.
    pub fn label(&self) -> String {
        match self {
            Level::Count(n) => n.to_string(),
            Level::Db(db) => format!("{db} dB"),
            Level::Light(l) => l.name().to_string(),
        }
    }

    /// The level in a directory name: `2`, `3dB`, `-night`.
    fn slug(&self) -> String {
        match self {
            Level::Count(n) => n.to_string(),
            Level::Db(db) => format!("{db}dB"),
            Level::Light(l) => format!("-{}", l.name()),
        }
    }
}

/// One kind and the levels it is swept over, in order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KindLevels {
    /// The kind.
    pub kind: ChangeKind,
    /// Its levels, distinct, in the order given.
    pub levels: Vec<Level>,
}

impl KindLevels {
    /// The levels of `kind` from the comma-separated pieces of its flag; `Err` is one sentence
    /// naming the flag and the bad piece.
    pub fn parse(kind: ChangeKind, pieces: &[String]) -> Result<KindLevels> {
        let flag = format!("--{}", kind.name());
        if pieces.is_empty() || pieces.iter().all(|p| p.trim().is_empty()) {
            bail!(
                "{flag}: no level given (levels are comma-separated, e.g. {flag} {})",
                example(kind)
            );
        }
        let mut levels = Vec::new();
        for piece in pieces {
            let p = piece.trim();
            let level = match kind {
                ChangeKind::Power => match p.parse::<f32>() {
                    Ok(db) if db.is_finite() && db >= 0.0 => Level::Db(db),
                    _ => bail!("{flag}: \"{p}\" is not a power step in dB (a number ≥ 0)"),
                },
                ChangeKind::Light => match Light::ALL.iter().find(|l| l.name() == p) {
                    Some(l) => Level::Light(*l),
                    None => bail!("{flag}: \"{p}\" is not a light condition (day, night or off)"),
                },
                _ => match p.parse::<usize>() {
                    Ok(n) => Level::Count(n),
                    Err(_) => bail!("{flag}: \"{p}\" is not a count (a whole number ≥ 0)"),
                },
            };
            if levels.contains(&level) {
                bail!("{flag}: level {} is given twice", level.label());
            }
            levels.push(level);
        }
        Ok(KindLevels { kind, levels })
    }

    /// Refuses counts of APs that the scene does not have.
    pub fn check(&self, n_aps: usize, power_aps: usize) -> Result<()> {
        let flag = format!("--{}", self.kind.name());
        for level in &self.levels {
            if let (Level::Count(n), true) = (level, self.kind.radio_only()) {
                if *n > n_aps {
                    bail!("{flag}: {n} APs asked for, the scene has {n_aps} physical APs");
                }
            }
        }
        if self.kind == ChangeKind::Power && !(1..=n_aps).contains(&power_aps) {
            bail!("--power-aps: {power_aps} APs asked for, the scene has {n_aps} physical APs (give 1 to {n_aps})");
        }
        Ok(())
    }
}

/// An example of levels for `kind`, for messages.
fn example(kind: ChangeKind) -> &'static str {
    match kind {
        ChangeKind::Power => "0,3,6,10",
        ChangeKind::Light => "day,night,off",
        ChangeKind::People => "0,10,30",
        _ => "0,1,2,4",
    }
}

/// The APs whose power a `--power` sweep steps by default: a quarter of the physical APs,
/// rounded (at least one).
pub fn default_power_aps(n_aps: usize) -> usize {
    ((n_aps as f64 / 4.0).round() as usize).max(1)
}

/// One point of a kind sweep: a level, a seed, what the day was and every method's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KindPoint {
    /// The level.
    pub level: Level,
    /// The seed's index, 0-based.
    pub seed_index: usize,
    /// The AP changes drawn, as scenario data (none for light and people).
    pub changes: Vec<ApChange>,
    /// The day's light condition.
    pub light: Light,
    /// People walking the floor.
    pub people: usize,
    /// Number of test queries.
    pub n_test: usize,
    /// Figures per method.
    pub methods: BTreeMap<String, Summary>,
}

/// One method at one level of a kind sweep, over the seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KindStat {
    /// The level.
    pub level: Level,
    /// Mean RMSE over the seeds, in metres.
    pub rmse_mean_m: f64,
    /// Population standard deviation of the RMSE over the seeds, in metres.
    pub rmse_std_m: f64,
    /// Smallest RMSE, in metres.
    pub rmse_min_m: f64,
    /// Largest RMSE, in metres.
    pub rmse_max_m: f64,
    /// Mean over the seeds of the share of errors of at most 2 m, in [0, 1].
    pub under_2m_mean: f64,
    /// Population standard deviation of that share over the seeds.
    pub under_2m_std: f64,
    /// Number of seeds.
    pub runs: usize,
}

/// One kind's sweep in `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KindSweep {
    /// The kind.
    pub kind: ChangeKind,
    /// Its levels, in order.
    pub levels: Vec<Level>,
    /// APs whose power is stepped (power sweeps only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power_aps: Option<usize>,
    /// Every point, level by level, seed by seed.
    pub points: Vec<KindPoint>,
    /// Per method, its figures at each level.
    pub summary: BTreeMap<String, Vec<KindStat>>,
}

/// What a kind sweep's points share besides their kind and level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointSettings {
    /// Seeds per level.
    pub seeds: usize,
    /// Farthest a moved AP goes, in metres.
    pub max_move_m: f32,
    /// APs whose power a power sweep steps.
    pub power_aps: usize,
}

/// The scenario of one kind-sweep point and the AP changes it draws: `day` without its
/// explicit or random AP changes, then `level` of `kind` applied, seeds derived for
/// `seed_index`; `settings` bounds moves and says how many APs a power step changes.
pub fn kind_variant(
    scenario: &Scenario,
    day: &str,
    (kind, level): (ChangeKind, Level),
    seed_index: usize,
    settings: &PointSettings,
) -> Result<(Scenario, Vec<ApChange>)> {
    let PointSettings {
        max_move_m,
        power_aps,
        ..
    } = *settings;
    let mut f = scenario.file.clone();
    let Some(d) = f.days.iter_mut().find(|d| d.name == day) else {
        bail!("{}: has no day \"{day}\"", scenario.path.display());
    };
    d.changes.aps.clear();
    d.changes.random_aps = None;
    let label = format!("sweep/{}/{seed_index}", kind.name());
    let s = &scenario.seeds;
    let changes_seed = sub_seed(s.changes, &label);
    f.seeds.changes = Some(changes_seed);
    f.seeds.radio_measurement = Some(sub_seed(s.radio_measurement, &label));
    if !kind.radio_only() {
        f.seeds.camera = Some(sub_seed(s.camera, &label));
        f.seeds.people = Some(sub_seed(s.people, &label));
    }
    let draw = |what| {
        changes_of_kind(&scenario.scene, what, Seeds::for_day(changes_seed, day))
            .map_err(|e| anyhow::anyhow!("--{}: {e}", kind.name()))
    };
    let changes = match (kind, level) {
        (ChangeKind::Remove, Level::Count(count)) => draw(KindOfChange::Remove { count })?,
        (ChangeKind::Move, Level::Count(count)) => draw(KindOfChange::Move { count, max_move_m })?,
        (ChangeKind::Replace, Level::Count(count)) => draw(KindOfChange::Replace { count })?,
        (ChangeKind::Power, Level::Db(step_db)) => draw(KindOfChange::Power {
            count: power_aps,
            step_db,
        })?,
        (ChangeKind::Light, Level::Light(light)) => {
            d.light = light;
            Vec::new()
        }
        (ChangeKind::People, Level::Count(count)) => {
            d.people.count = count;
            Vec::new()
        }
        (k, l) => bail!("--{}: {} is not a level of this kind", k.name(), l.label()),
    };
    d.changes.aps = changes.clone();
    let text = toml::to_string(&f).context("cannot write the sweep's scenario")?;
    Ok((
        crate::training_table::parse_scenario(&text, &scenario.path)?,
        changes,
    ))
}

/// Directory name of a kind-sweep point: `day90-remove2-seed0`, `day90-light-night-seed1`.
pub fn point_dir(day: &str, kind: ChangeKind, level: Level, seed_index: usize) -> String {
    format!("{day}-{}{}-seed{seed_index}", kind.name(), level.slug())
}

/// One point of a kind sweep on `day` of `exp` with `trained`: `level` of `kind` at
/// `seed_index`, its test run recorded (or kept) under `dir`.
pub fn kind_point(
    (exp, trained): (&Experiment, &Trained),
    (day, dir): (&str, &Path),
    (kind, level): (ChangeKind, Level),
    seed_index: usize,
    settings: &PointSettings,
    console: &Console,
) -> Result<KindPoint> {
    let (v, changes) = kind_variant(&exp.scenario, day, (kind, level), seed_index, settings)?;
    let qdir = dir.join(point_dir(day, kind, level, seed_index));
    let queries = stages::query(&v, day, &qdir, console)?;
    let outcome = exp.evaluate(trained, &queries, &qdir)?;
    let d = v.day(day)?;
    Ok(KindPoint {
        level,
        seed_index,
        changes,
        light: d.light,
        people: d.people.count,
        n_test: outcome.evaluation.n_test,
        methods: outcome.metrics.methods,
    })
}

/// The sweep of `sweep.kind` from its `points` (level by level, seed by seed; a partial
/// sweep may lack some); `power_aps` is recorded for a power sweep.
pub fn kind_sweep(sweep: &KindLevels, power_aps: usize, points: Vec<KindPoint>) -> KindSweep {
    let kind = sweep.kind;
    KindSweep {
        kind,
        levels: sweep.levels.clone(),
        power_aps: (kind == ChangeKind::Power).then_some(power_aps),
        summary: summarize_kind(&sweep.levels, &points),
        points,
    }
}

/// Per method, the RMSE and ≤ 2 m statistics at each level of a kind sweep's `points`.
pub fn summarize_kind(levels: &[Level], points: &[KindPoint]) -> BTreeMap<String, Vec<KindStat>> {
    let mut out: BTreeMap<String, Vec<KindStat>> = BTreeMap::new();
    for name in method_names(points.first().map(|p| &p.methods)) {
        let per: Vec<KindStat> = levels
            .iter()
            .filter_map(|&level| {
                let of_level: Vec<&Summary> = points
                    .iter()
                    .filter(|p| p.level == level)
                    .filter_map(|p| p.methods.get(&name))
                    .collect();
                (!of_level.is_empty()).then(|| {
                    let rmse: Vec<f64> = of_level.iter().map(|s| s.rmse_m).collect();
                    let under: Vec<f64> = of_level.iter().map(|s| s.under_2m).collect();
                    let (mean, std, min, max) = stats(&rmse);
                    let (u_mean, u_std, _, _) = stats(&under);
                    KindStat {
                        level,
                        rmse_mean_m: mean,
                        rmse_std_m: std,
                        rmse_min_m: min,
                        rmse_max_m: max,
                        under_2m_mean: u_mean,
                        under_2m_std: u_std,
                        runs: of_level.len(),
                    }
                })
            })
            .collect();
        out.insert(name, per);
    }
    out
}

#[cfg(test)]
#[path = "kinds_tests.rs"]
mod tests;
