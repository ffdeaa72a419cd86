//! The evaluation's files: `metrics.json` (the end-to-end issue's schema), `estimates.json`
//! (every method's estimate per query, for trajectory and CDF plots), `likelihoods.json` (the
//! likelihood vectors behind them) and the printed table.

use super::{Evaluation, LikelihoodsFile};
use crate::io::write_atomic;
use crate::metrics::{cdf, paper_figures, PaperFigures, Summary};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use wivi_dataset::out_dir::OutputKind;

/// An evaluation (`wivi test --out`, a run's `results/DAY/` and `report/`): a `metrics.json`
/// that reads as wivi's metrics file.
pub const EVALUATION: OutputKind = OutputKind {
    name: "evaluation",
    is_own: |d| {
        std::fs::read(d.join("metrics.json"))
            .ok()
            .and_then(|b| serde_json::from_slice::<super::MetricsFile>(&b).ok())
            .is_some()
    },
    writes: &[
        "metrics.json",
        "estimates.json",
        "likelihoods.json",
        "report.md",
    ],
};

/// `metrics.json`: `{"scenario", "seed", "n_test", "methods": {NAME: Summary}, "paper"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricsFile {
    /// Scenario (simulated data) or campaign (real data) of the query dataset.
    pub scenario: String,
    /// The scenario's seed; `null` for real data, which has none.
    pub seed: Option<u64>,
    /// Number of test queries.
    pub n_test: usize,
    /// Figures per method name.
    pub methods: BTreeMap<String, Summary>,
    /// The paper's figures, to put beside these.
    pub paper: PaperFigures,
}

impl MetricsFile {
    /// The metrics of `e` for a run of `scenario` with `seed`.
    pub fn new(scenario: &str, seed: Option<u64>, e: &Evaluation) -> MetricsFile {
        MetricsFile {
            scenario: scenario.to_string(),
            seed,
            n_test: e.n_test,
            methods: e
                .methods
                .iter()
                .map(|m| (m.name.clone(), m.summary))
                .collect(),
            paper: paper_figures(),
        }
    }
}

/// Ground truth per query, column by column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TruthColumns {
    /// Record id of each query in the query dataset.
    pub record_id: Vec<usize>,
    /// True x, in metres.
    pub x_m: Vec<f64>,
    /// True y, in metres.
    pub y_m: Vec<f64>,
    /// Time of the query, in seconds.
    pub t_s: Vec<f64>,
    /// True area (floor), when known.
    pub area: Vec<Option<String>>,
}

/// One method's estimates per query, column by column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodEstimates {
    /// Estimated x, in metres.
    pub x_m: Vec<f64>,
    /// Estimated y, in metres.
    pub y_m: Vec<f64>,
    /// Estimated cell index (into the model's cells), where the estimate is a cell.
    pub cell: Vec<Option<usize>>,
    /// Estimated area (floor), when known.
    pub area: Vec<Option<String>>,
    /// Error distance, in metres.
    pub error_m: Vec<f64>,
    /// The errors sorted ascending: the empirical CDF (the i-th of N at share (i+1)/N).
    pub cdf_m: Vec<f64>,
    /// Share of queries with the right area, where both are known.
    pub area_hit: Option<f64>,
}

/// `estimates.json`: the truth and every method's per-query estimates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EstimatesFile {
    /// Number of test queries.
    pub n_test: usize,
    /// Method names in report order.
    pub order: Vec<String>,
    /// Ground truth.
    pub truth: TruthColumns,
    /// Estimates per method name.
    pub methods: BTreeMap<String, MethodEstimates>,
}

impl EstimatesFile {
    /// The per-query estimates of `e`, whose queries are records `record_ids`.
    pub fn new(e: &Evaluation, record_ids: Vec<usize>) -> EstimatesFile {
        let methods = e
            .methods
            .iter()
            .map(|m| {
                let est = MethodEstimates {
                    x_m: m.estimates.iter().map(|x| x.position.x_m).collect(),
                    y_m: m.estimates.iter().map(|x| x.position.y_m).collect(),
                    cell: m.estimates.iter().map(|x| x.cell).collect(),
                    area: m.estimates.iter().map(|x| x.area.clone()).collect(),
                    error_m: m.errors_m.clone(),
                    cdf_m: cdf(&m.errors_m),
                    area_hit: m.area_hit,
                };
                (m.name.clone(), est)
            })
            .collect();
        EstimatesFile {
            n_test: e.n_test,
            order: e.methods.iter().map(|m| m.name.clone()).collect(),
            truth: TruthColumns {
                record_id: record_ids,
                x_m: e.truth.iter().map(|p| p.x_m).collect(),
                y_m: e.truth.iter().map(|p| p.y_m).collect(),
                t_s: e.times_s.clone(),
                area: e.truth_area.clone(),
            },
            methods,
        }
    }
}

/// Writes `metrics.json` (indented, for people) and `estimates.json` (compact: columns of
/// thousands of numbers, for plots) into `dir` (created if missing), atomically; refuses a
/// `dir` that is neither new, empty nor an evaluation of wivi's ([`wivi_dataset::out_dir`]).
pub fn write_report(
    dir: &Path,
    metrics: &MetricsFile,
    estimates: &EstimatesFile,
) -> std::io::Result<()> {
    wivi_dataset::out_dir::check_out_dir(dir, &EVALUATION)
        .map_err(|m| std::io::Error::other(format!("{}: {m}", dir.display())))?;
    std::fs::create_dir_all(dir)?;
    let json = |bytes: serde_json::Result<Vec<u8>>| {
        let mut out = bytes.expect("report types always serialize");
        out.push(b'\n');
        out
    };
    write_atomic(
        &dir.join("metrics.json"),
        &json(serde_json::to_vec_pretty(metrics)),
    )?;
    write_atomic(
        &dir.join("estimates.json"),
        &json(serde_json::to_vec(estimates)),
    )
}

/// Name of the likelihood vectors' file beside `estimates.json` ([`LikelihoodsFile`]).
pub const LIKELIHOODS_FILE: &str = "likelihoods.json";

/// [`write_report`], then `likelihoods.json` (compact) when the evaluation used a model. An
/// older `likelihoods.json` is removed first, so that a crash or a k-NN-only evaluation never
/// leaves one beside estimates of another evaluation: the file is there only when it matches.
pub fn write_evaluation(
    dir: &Path,
    metrics: &MetricsFile,
    estimates: &EstimatesFile,
    likelihoods: Option<&LikelihoodsFile>,
) -> std::io::Result<()> {
    wivi_dataset::out_dir::check_out_dir(dir, &EVALUATION)
        .map_err(|m| std::io::Error::other(format!("{}: {m}", dir.display())))?;
    let path = dir.join(LIKELIHOODS_FILE);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
        _ => {}
    }
    write_report(dir, metrics, estimates)?;
    if let Some(l) = likelihoods {
        let mut bytes = serde_json::to_vec(l).expect("likelihoods always serialize");
        bytes.push(b'\n');
        write_atomic(&path, &bytes)?;
    }
    Ok(())
}

/// The table of methods × figures, one line per method in evaluation order. The floor
/// column appears when some method knows its estimate's area.
pub fn format_table(e: &Evaluation) -> String {
    let with_area = e.methods.iter().any(|m| m.area_hit.is_some());
    let width = e
        .methods
        .iter()
        .map(|m| m.name.len())
        .max()
        .unwrap_or(6)
        .max(6);
    let mut out = format!(
        "{:<width$}  {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>5} {:>5} {:>5}",
        "method", "RMSE", "MAE", "STD", "mean", "median", "p90", "max", "≤1m", "≤2m", "≤3m"
    );
    if with_area {
        out.push_str(&format!(" {:>6}", "floor"));
    }
    out.push_str(&format!("   (m; {} queries)\n", e.n_test));
    for m in &e.methods {
        let s = &m.summary;
        out.push_str(&format!(
            "{:<width$}  {:>6.2} {:>6.2} {:>6.2} {:>6.2} {:>6.2} {:>6.2} {:>6.2} {:>4.0}% {:>4.0}% {:>4.0}%",
            m.name,
            s.rmse_m,
            s.mae_m,
            s.std_m,
            s.mean_m,
            s.median_m,
            s.p90_m,
            s.max_m,
            100.0 * s.under_1m,
            100.0 * s.under_2m,
            100.0 * s.under_3m
        ));
        if with_area {
            match m.area_hit {
                Some(h) => out.push_str(&format!(" {:>5.1}%", 100.0 * h)),
                None => out.push_str(&format!(" {:>6}", "-")),
            }
        }
        out.push('\n');
    }
    out
}
