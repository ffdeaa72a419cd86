//! The report of a run (`OUT/report/`): `metrics.json` and `estimates.json` of the main test
//! day (the schema: `docs/metrics.md`), `report.md`, the paper's figures made from wivi's
//! data (PNG), likelihood maps of a few test points of every test day ([`maps`]), and
//! `report.html` (all of it in one page, with each test point's detail). Every file is a pure
//! function of the run's datasets and model: the same run gives the same bytes.

pub mod charts;
pub mod html;
pub mod maps;
mod markdown;
pub mod trajectory;
pub mod views;

use crate::experiment::{DayResult, Experiment, Trained};
use crate::plot::palette::method_color;
use anyhow::{Context, Result};
use charts::Line;
use std::path::Path;
use wivi_localizer::evaluation::{write_report, MethodResult};

/// The paper's four methods of its trajectory and error figures, in its order.
pub const MAIN_METHODS: [&str; 4] = ["wifi", "visual", "first_layer", "double_layer"];

/// The families of hard-fusion baselines the paper compares with double layer in its CDF
/// figures: (file stem, title, name prefix of the variants).
pub const FAMILIES: [(&str, &str, &str); 3] = [
    (
        "cdf_distance_threshold",
        "distance threshold d around the WiFi estimate",
        "distance_threshold_",
    ),
    (
        "cdf_probability_threshold",
        "probability threshold γ on the WiFi likelihood",
        "probability_threshold_",
    ),
    ("cdf_top_k", "top-K WiFi candidates", "top_k_"),
];

/// The other methods set against double layer in one more CDF figure.
pub const OTHERS: [&str; 6] = [
    "hadamard",
    "double_layer_trajectory",
    "double_layer_knn",
    "tang",
    "knn_scans",
    "visual_nn",
];

/// Every figure the report holds, with what it shows (file, caption).
pub const FIGURES: [(&str, &str); 9] = [
    (
        "trajectory.png",
        "Trajectory comparison: the true trajectory and each main method's estimates",
    ),
    (
        "errors.png",
        "Localization error at each test point, main methods",
    ),
    ("cdf.png", "CDF of the error, main methods"),
    (
        "cdf_distance_threshold.png",
        "CDF: double layer against the distance thresholds d",
    ),
    (
        "cdf_probability_threshold.png",
        "CDF: double layer against the probability thresholds γ",
    ),
    ("cdf_top_k.png", "CDF: double layer against top-K"),
    (
        "cdf_others.png",
        "CDF: double layer against the other methods",
    ),
    ("metrics.png", "RMSE, MAE and STD of every method"),
    (
        "views.png",
        "Camera views at a few test points, beside the survey's",
    ),
];

fn find<'a>(methods: &'a [MethodResult], name: &str) -> Option<&'a MethodResult> {
    methods.iter().find(|m| m.name == name)
}

/// The lines of `names` that the evaluation has, double layer drawn bolder.
fn lines<'a>(methods: &'a [MethodResult], names: &[&str]) -> Vec<Line<'a>> {
    names
        .iter()
        .enumerate()
        .filter_map(|(i, n)| find(methods, n).map(|m| (i, m)))
        .map(|(i, m)| Line {
            method: m,
            color: method_color(&m.name, i),
            width: if m.name == "double_layer" { 3 } else { 2 },
        })
        .collect()
}

/// Writes the report of `results[main]` (and a summary of the other test days) into `dir`.
pub fn write(
    exp: &Experiment,
    trained: &Trained,
    results: &[DayResult],
    main: usize,
    dir: &Path,
) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let r = &results[main];
    let o = &r.outcome;
    write_report(dir, &o.metrics, &o.estimates)
        .with_context(|| format!("cannot write the metrics into {}", dir.display()))?;
    let methods = &o.evaluation.methods;
    let scenario = &exp.scenario;
    let day = scenario.day(&r.day)?;
    let scene = scenario.day_scene(day)?;
    let head = format!("{}, day \"{}\"", scenario.file.name, r.day);
    trajectory::trajectory_figure(
        &dir.join("trajectory.png"),
        &format!(
            "Trajectory comparison — {head}, {} test points",
            o.evaluation.n_test
        ),
        &scene,
        &trained.model.config.cells,
        &o.evaluation.truth,
        &lines(methods, &MAIN_METHODS),
    )?;
    let main_lines = lines(methods, &MAIN_METHODS);
    charts::errors_per_point(
        &dir.join("errors.png"),
        &format!("Localization error at each test point — {head}"),
        &main_lines,
    )?;
    charts::cdf(
        &dir.join("cdf.png"),
        &format!("CDF of the localization error — {head}"),
        &main_lines,
        charts::cdf_range_m(&main_lines),
    )?;
    for (stem, what, prefix) in FAMILIES {
        let mut names: Vec<&str> = methods
            .iter()
            .filter(|m| m.name.starts_with(prefix))
            .map(|m| m.name.as_str())
            .collect();
        names.push("double_layer");
        let l = lines(methods, &names);
        charts::cdf(
            &dir.join(format!("{stem}.png")),
            &format!("Double layer against {what} — {head}"),
            &l,
            charts::cdf_range_m(&l),
        )?;
    }
    let mut others: Vec<&str> = OTHERS.to_vec();
    others.push("double_layer");
    let l = lines(methods, &others);
    charts::cdf(
        &dir.join("cdf_others.png"),
        &format!("Double layer against the other methods — {head}"),
        &l,
        charts::cdf_range_m(&l),
    )?;
    charts::metric_bars(
        &dir.join("metrics.png"),
        &format!("RMSE, MAE (L1) and STD of the error per method — {head}"),
        methods,
    )?;
    if let Some(dl) = find(methods, "double_layer").or(methods.first()) {
        views::views_figure(
            &dir.join("views.png"),
            &format!("Camera views at test points — {head}"),
            &r.queries,
            &trained.survey,
            &views::spread(r.queries.records.len(), 6),
            dl,
            (&r.day, &scenario.survey_day().name),
        )?;
    }
    let mut text = markdown::report_md(exp, trained, results, main);
    text.push_str(&maps::write_maps(exp, results, dir)?);
    wivi_localizer::io::write_atomic(&dir.join("report.md"), text.as_bytes())
        .with_context(|| format!("cannot write {}", dir.join("report.md").display()))?;
    html::write(exp, trained, results, main, dir)
}
