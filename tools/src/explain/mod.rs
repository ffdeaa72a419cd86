//! Likelihood maps: why a method won or lost at one query. The vectors the paper argues
//! with — `p_w`, `p_v`, `p_wv`, their Hadamard product `p_wvm` and the double layer's
//! `final` vector after the median step — drawn on the floor plan from the `likelihoods.json`
//! that `wivi test` writes, with the true position and every method's estimate from
//! `estimates.json`. `wivi explain` draws one query of a run; the report draws the worst
//! queries of `double_layer` and a few drawn at random ([`report_queries`]).

mod figure;

pub use figure::{maps_png, size_px, LogScale};

use anyhow::{anyhow, bail, Result};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use std::path::{Path, PathBuf};
use wivi_localizer::dataset::Cell;
use wivi_localizer::evaluation::{
    CellCentre, EstimatesFile, LikelihoodsFile, QueryLikelihoods, LIKELIHOODS_FILE,
};
use wivi_localizer::metrics::Point;
use wivi_localizer::model::ModelConfig;
use wivi_sim::scenario::{ScenarioFile, Seeds};
use wivi_sim::survey::{SCENARIO_COPY, SCENE_COPY};
use wivi_sim::{Scene, World};

/// One method's estimate at the query shown.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodEstimate {
    /// The method's name.
    pub name: String,
    /// Estimated x, in metres.
    pub x_m: f64,
    /// Estimated y, in metres.
    pub y_m: f64,
    /// Error distance, in metres.
    pub error_m: f64,
}

/// Everything the maps of one query show.
pub struct QueryView<'a> {
    /// The figure's title.
    pub title: String,
    /// The floor plan (the test day's scene).
    pub scene: &'a Scene,
    /// The model's cells, in the order of the vectors.
    pub cells: &'a [CellCentre],
    /// The query's vectors.
    pub query: &'a QueryLikelihoods,
    /// The true position.
    pub truth: Point,
    /// Every method's estimate, in report order.
    pub estimates: Vec<MethodEstimate>,
}

/// Every method's estimate at query `i` of `e`, in `e.order` (checked by [`check_estimates`]).
pub fn method_estimates(e: &EstimatesFile, i: usize) -> Vec<MethodEstimate> {
    e.order
        .iter()
        .filter_map(|name| {
            let m = e.methods.get(name)?;
            Some(MethodEstimate {
                name: name.clone(),
                x_m: *m.x_m.get(i)?,
                y_m: *m.y_m.get(i)?,
                error_m: *m.error_m.get(i)?,
            })
        })
        .collect()
}

/// The view of query `i` (in range) on `scene`, titled after `scenario` and `day`.
pub fn query_view<'a>(
    (scenario, day): (&str, &str),
    scene: &'a Scene,
    l: &'a LikelihoodsFile,
    e: &EstimatesFile,
    i: usize,
) -> QueryView<'a> {
    let estimates = method_estimates(e, i);
    let headline = ["double_layer", "wifi"]
        .iter()
        .find_map(|n| estimates.iter().find(|m| m.name == *n))
        .map_or(String::new(), |m| {
            format!(": {} error {:.2} m", m.name, m.error_m)
        });
    QueryView {
        title: format!(
            "Likelihood maps — {scenario}, day \"{day}\", query {i} of {} (record {}, {}){headline}",
            e.n_test,
            e.truth.record_id[i],
            clock(e.truth.t_s[i])
        ),
        scene,
        cells: &l.cells,
        query: &l.queries[i],
        truth: Point {
            x_m: e.truth.x_m[i],
            y_m: e.truth.y_m[i],
        },
        estimates,
    }
}

/// A time in seconds since the epoch as `day D HH:MM:SS`.
fn clock(t_s: f64) -> String {
    if !t_s.is_finite() {
        return format!("t = {t_s} s");
    }
    let day = (t_s / 86_400.0).floor();
    let s = (t_s - day * 86_400.0).round() as u64;
    format!("day {day} {:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// What makes `e` unusable for maps, as `field: problem`: columns of another length than
/// `n_test`, a method in `order` without estimates.
pub fn check_estimates(e: &EstimatesFile) -> Option<String> {
    let n = e.n_test;
    let t = &e.truth;
    for (field, len) in [
        ("record_id", t.record_id.len()),
        ("x_m", t.x_m.len()),
        ("y_m", t.y_m.len()),
        ("t_s", t.t_s.len()),
    ] {
        if len != n {
            return Some(format!("truth.{field}: has {len} values for n_test {n}"));
        }
    }
    for name in &e.order {
        let Some(m) = e.methods.get(name) else {
            return Some(format!("order: names {name}, which methods lacks"));
        };
        for (field, len) in [
            ("x_m", m.x_m.len()),
            ("y_m", m.y_m.len()),
            ("error_m", m.error_m.len()),
            ("cell", m.cell.len()),
        ] {
            if len != n {
                return Some(format!(
                    "methods.{name}.{field}: has {len} values for n_test {n}"
                ));
            }
        }
    }
    None
}

/// Where the likelihoods `l` (sound by [`LikelihoodsFile::problem`]) and the estimates `e`
/// (called `estimates`, a path) disagree, as `field: problem` of `l`: another query count,
/// another record at a place, a `final` whose argmax is not `double_layer`'s cell.
pub fn mismatch(l: &LikelihoodsFile, e: &EstimatesFile, estimates: &str) -> Option<String> {
    if l.queries.len() != e.n_test {
        return Some(format!(
            "queries: has {} entries, and {estimates}: n_test is {}",
            l.queries.len(),
            e.n_test
        ));
    }
    for (i, q) in l.queries.iter().enumerate() {
        let r = e.truth.record_id[i];
        if q.record != r {
            return Some(format!(
                "queries[{i}].record: is {}, and {estimates}: truth.record_id[{i}] is {r}",
                q.record
            ));
        }
        let dl = e.methods.get("double_layer").and_then(|m| m.cell[i]);
        let best = q.final_.as_deref().and_then(wivi_localizer::fusion::argmax);
        if let (Some(dl), Some(best)) = (dl, best) {
            if dl != best {
                return Some(format!(
                    "queries[{i}].final: is largest at cell {best}, and {estimates}: \
                     methods.double_layer.cell[{i}] is {dl}"
                ));
            }
        }
    }
    None
}

/// Where the likelihoods' cells and the model's (`model`, a path) disagree, as `field:
/// problem` of the likelihoods.
pub fn cells_mismatch(l: &[CellCentre], cells: &[Cell], model: &str) -> Option<String> {
    if l.len() != cells.len() {
        return Some(format!(
            "cells: has {} cells, and {model}: cells has {}",
            l.len(),
            cells.len()
        ));
    }
    for (i, (a, b)) in l.iter().zip(cells).enumerate() {
        if (a.x_m - b.x_m).abs() > 1e-9 || (a.y_m - b.y_m).abs() > 1e-9 || a.area != b.area {
            return Some(format!(
                "cells[{i}]: is at ({}, {}), and {model}: cells[{i}] ({}) at ({}, {})",
                a.x_m, a.y_m, b.id, b.x_m, b.y_m
            ));
        }
    }
    None
}

/// Largest `estimates.json`, `likelihoods.json` or `model.json` read, in bytes.
const MAX_JSON_BYTES: u64 = 1 << 31;

/// `path` parsed as JSON of type `T` (`what` names the schema), in one sentence on failure.
fn read_json<T: serde::de::DeserializeOwned>(path: &Path, what: &str) -> Result<T> {
    let text = wivi_localizer::io::read_text(path, MAX_JSON_BYTES)
        .map_err(|m| anyhow!("{}: {m}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| {
        anyhow!(
            "{}: does not read as {what} (line {}: {e})",
            path.display(),
            e.line()
        )
    })
}

/// One test day of a run, ready for maps.
pub struct RunDay {
    /// The scenario's name.
    pub scenario: String,
    /// The day's scene.
    pub scene: Scene,
    /// `results/DAY/estimates.json`.
    pub estimates: EstimatesFile,
    /// `results/DAY/likelihoods.json`.
    pub likelihoods: LikelihoodsFile,
}

/// The test days evaluated in `run` (directories of `results/` holding an `estimates.json`),
/// sorted; an error naming the run when it has none.
pub fn run_days(run: &Path) -> Result<Vec<String>> {
    if !run.is_dir() {
        bail!(
            "{}: is not a run directory (it does not exist or is a file)",
            run.display()
        );
    }
    let results = run.join("results");
    let entries = std::fs::read_dir(&results).map_err(|_| {
        anyhow!(
            "{}: has no results/ directory, so no test day was evaluated there; run `wivi run \
             --out {}` first",
            run.display(),
            run.display()
        )
    })?;
    let mut days: Vec<String> = entries
        .flatten()
        .filter(|e| e.path().join("estimates.json").is_file())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    days.sort();
    if days.is_empty() {
        bail!(
            "{}: holds no evaluated test day (no DAY/estimates.json); run `wivi run --out {}` \
             first",
            results.display(),
            run.display()
        );
    }
    Ok(days)
}

/// Reads test day `day` of `run`: its estimates and likelihoods, checked against each other
/// and against the run's model, and the day's floor plan.
pub fn load_day(run: &Path, day: &str) -> Result<RunDay> {
    let days = run_days(run)?;
    if !days.iter().any(|d| d == day) {
        bail!(
            "{}: has no day \"{day}\"; the days there are {}",
            run.join("results").display(),
            days.join(", ")
        );
    }
    let dir = run.join("results").join(day);
    let ep = dir.join("estimates.json");
    let estimates: EstimatesFile = read_json(&ep, "wivi's estimates")?;
    if let Some(p) = check_estimates(&estimates) {
        bail!("{}: {p}", ep.display());
    }
    let lp = dir.join(LIKELIHOODS_FILE);
    if !lp.exists() {
        bail!(
            "{}: is missing: day \"{day}\" was evaluated without a model (k-NN only) or by a \
             wivi older than likelihood maps; run `wivi run --out {}` again to write it",
            lp.display(),
            run.display()
        );
    }
    let likelihoods: LikelihoodsFile = read_json(&lp, "wivi's likelihoods")?;
    if let Some(p) = likelihoods.problem() {
        bail!("{}: {p}", lp.display());
    }
    if let Some(p) = mismatch(&likelihoods, &estimates, &ep.display().to_string()) {
        bail!("{}: {p}", lp.display());
    }
    let mp = run.join("model").join(wivi_localizer::model::CONFIG_FILE);
    if mp.is_file() {
        let model: ModelConfig = read_json(&mp, "a wivi model")?;
        if let Some(p) = cells_mismatch(&likelihoods.cells, &model.cells, &mp.display().to_string())
        {
            bail!("{}: {p}", lp.display());
        }
    }
    let (scene, scenario) = day_scene(&run.join("test").join(day), day)?;
    Ok(RunDay {
        scenario,
        scene,
        estimates,
        likelihoods,
    })
}

/// The scene of `day` as the query dataset in `dir` recorded it (its `scene.toml` copy with
/// the day's changes of its `scenario.toml` copy), and the scenario's name.
fn day_scene(dir: &Path, day: &str) -> Result<(Scene, String)> {
    let read = |name: &str| -> Result<(PathBuf, String)> {
        let path = dir.join(name);
        if !path.is_file() {
            bail!(
                "{}: is missing, so the floor plan of day \"{day}\" is unknown",
                path.display()
            );
        }
        let text = wivi_localizer::io::read_text(&path, wivi_sim::scene::MAX_FILE_BYTES)
            .map_err(|m| anyhow!("{}: {m}", path.display()))?;
        Ok((path, text))
    };
    let (path, text) = read(SCENE_COPY)?;
    let scene = Scene::parse(&text, &path)?;
    World::checked(&scene, &path)?;
    let (path, text) = read(SCENARIO_COPY)?;
    let file: ScenarioFile = toml::from_str(&text).map_err(|e| {
        anyhow!(
            "{}: does not read as a scenario ({})",
            path.display(),
            e.message()
        )
    })?;
    let changes = file.seeds.resolve().changes;
    let scene = match file.days.iter().position(|d| d.name == day) {
        Some(i) => file.days[i]
            .scene(&scene, Seeds::for_day(changes, day))
            .map_err(|(f, m)| anyhow!("{}: days[{i}].{f}: {m}", path.display()))?,
        None => scene,
    };
    Ok((scene, file.name))
}

/// `wivi explain`: the maps of query `query` of test day `day` of `run`, written to `out` as
/// a PNG.
pub fn explain(run: &Path, day: &str, query: usize, out: &Path) -> Result<()> {
    let d = load_day(run, day)?;
    let n = d.estimates.n_test;
    if query >= n {
        bail!(
            "--query {query} is out of range: day \"{day}\" has {n} queries ({}: n_test), \
             numbered 0 to {}",
            run.join("results")
                .join(day)
                .join("estimates.json")
                .display(),
            n.saturating_sub(1)
        );
    }
    let view = query_view(
        (&d.scenario, day),
        &d.scene,
        &d.likelihoods,
        &d.estimates,
        query,
    );
    let png = maps_png(&view)?;
    wivi_localizer::io::write_atomic(out, &png)
        .map_err(|e| anyhow!("{}: cannot be written ({e})", out.display()))
}

/// Seed of the queries the report draws at random for its maps (the same on every day, so
/// that days of one route are compared at the same requests).
pub const REPORT_MAP_SEED: u64 = 0x5eed_0014;
/// How many of the worst `double_layer` queries the report maps, per test day.
pub const REPORT_WORST: usize = 3;
/// How many queries drawn at random the report maps, per test day.
pub const REPORT_RANDOM: usize = 3;

/// Why the report maps a query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pick {
    /// The n-th largest error of the reference method (1: the worst).
    Worst(usize),
    /// Drawn at random with [`REPORT_MAP_SEED`].
    Random,
}

/// The method whose worst queries the report maps: `double_layer`, else `wifi` (a WiFi-only
/// model), else the first.
pub fn reference_method(e: &EstimatesFile) -> Option<&str> {
    ["double_layer", "wifi"]
        .into_iter()
        .find(|n| e.methods.contains_key(*n))
        .or_else(|| e.order.first().map(String::as_str))
}

/// The queries the report maps for a day: the [`REPORT_WORST`] largest errors of
/// `double_layer` (`wifi` for a WiFi-only model; ties by query order), then
/// [`REPORT_RANDOM`] of the others drawn with [`REPORT_MAP_SEED`] (the first of a seeded
/// permutation of all queries that are not among the worst), in query order.
pub fn report_queries(e: &EstimatesFile) -> Vec<(usize, Pick)> {
    let Some(m) = reference_method(e).and_then(|n| e.methods.get(n)) else {
        return Vec::new();
    };
    let mut order: Vec<usize> = (0..m.error_m.len()).collect();
    order.sort_by(|&a, &b| m.error_m[b].total_cmp(&m.error_m[a]).then(a.cmp(&b)));
    let worst: Vec<usize> = order.iter().copied().take(REPORT_WORST).collect();
    let mut out: Vec<(usize, Pick)> = worst
        .iter()
        .enumerate()
        .map(|(rank, &i)| (i, Pick::Worst(rank + 1)))
        .collect();
    // A permutation of every query, so that a query drawn on one day is drawn on every day
    // where it is not among the worst.
    let mut all: Vec<usize> = (0..m.error_m.len()).collect();
    all.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(REPORT_MAP_SEED));
    let mut drawn: Vec<usize> = all
        .into_iter()
        .filter(|i| !worst.contains(i))
        .take(REPORT_RANDOM)
        .collect();
    drawn.sort_unstable();
    out.extend(drawn.into_iter().map(|i| (i, Pick::Random)));
    out
}
