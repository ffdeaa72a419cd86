//! `report/report.html`: the report as one self-contained page, to open from disk and share.
//! Every test day's methods × figures table (sortable), its trajectory map drawn over the
//! floor plan, and per test point a detail view: its photos, the survey photos of its nearest
//! cell, every method's estimate and error, and its likelihood maps (p_w, p_v, p_wv, their
//! product and the final vector, from `results/DAY/likelihoods.json`) on one colour scale.
//! The page's style, script, floor plans (SVG), photos and figures (PNG as `data:` URIs) are
//! all inline, and its Content-Security-Policy forbids every request: it works offline and
//! fetches nothing. The same run gives the same bytes.

mod data;
mod floor;
mod photos;

use crate::experiment::{DayResult, Experiment, Trained};
use anyhow::{Context, Result};
use std::fmt::Write;
use std::path::Path;

/// The page's style sheet.
const STYLE: &str = include_str!("page.css");
/// The page's script: draws the tables, maps and detail view from the page's data.
const SCRIPT: &str = include_str!("page.js");
/// The file name, in the report directory.
pub const FILE: &str = "report.html";

/// Writes `dir/report.html` for `results` (the main day `results[main]`), with each day's
/// likelihood vectors (those its `likelihoods.json` holds) and the figures already written in
/// `dir`.
pub fn write(
    exp: &Experiment,
    trained: &Trained,
    results: &[DayResult],
    main: usize,
    dir: &Path,
) -> Result<()> {
    let data = data::page_data(exp, trained, results, main)?;
    let mut floors = String::new();
    for (d, r) in results.iter().enumerate() {
        let scene = exp.scenario.day_scene(exp.scenario.day(&r.day)?)?;
        floors.push_str(&floor::floor_groups(&scene, &format!("floor-{d}")));
    }
    let mut figures = String::new();
    for (file, caption) in crate::report::FIGURES {
        let path = dir.join(file);
        let Ok(bytes) = std::fs::read(&path) else {
            continue;
        };
        let _ = writeln!(
            figures,
            "<figure><img loading=\"lazy\" alt=\"{c}\" src=\"{}\"><figcaption>{c} \
             (<code>{file}</code>)</figcaption></figure>",
            photos::data_uri(&bytes),
            c = floor::escape(caption),
        );
    }
    let json = serde_json::to_string(&data).context("cannot encode the report's data")?;
    let page = page(&data, &floors, &figures, &json.replace("</", "<\\/"));
    let path = dir.join(FILE);
    wivi_localizer::io::write_atomic(&path, page.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))
}

/// The page around its parts.
fn page(data: &data::PageData, floors: &str, figures: &str, json: &str) -> String {
    let title = format!(
        "wivi report: {}, seed {}",
        floor::escape(&data.scenario),
        data.seed
    );
    format!(
        "<!DOCTYPE html>
<html lang=\"en\">
<head>
<meta charset=\"utf-8\">
<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">
<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'\">
<title>{title}</title>
<style>
{STYLE}</style>
</head>
<body>
<header>
<h1>{title}</h1>
<p>Survey on day “{survey}”. Pick a test day, sort the table by a column, pick a method to draw
on the map, and click a test point for its photos, every method's estimate and its likelihood
maps. The same figures as <code>report.md</code>, which says how the run was made.</p>
<nav id=\"days\" aria-label=\"test days\"></nav>
</header>
<main>
<section id=\"table-section\">
<h2 id=\"table-title\">Every method</h2>
<p class=\"note\">Errors in metres; MAE is the paper's L1 figure (mean of |x̂−x| + |ŷ−y|); shares are of test
points. Click a header to sort, a row to draw that method on the map.</p>
<table id=\"methods\"></table>
</section>
<section id=\"map-section\">
<h2 id=\"map-title\">Trajectory</h2>
<p class=\"note\"><label>Method drawn: <select id=\"method-select\"></select></label>
<span id=\"map-legend\"></span></p>
<svg id=\"map\" role=\"img\" aria-label=\"trajectory map\"></svg>
</section>
<section id=\"figures\">
<h2>Figures of the main test day</h2>
<details><summary>The report's figures (PNG)</summary>
{figures}</details>
</section>
</main>
<div id=\"detail\" hidden>
<div class=\"panel\" role=\"dialog\" aria-modal=\"true\" aria-labelledby=\"detail-title\">
<button type=\"button\" id=\"detail-close\" aria-label=\"close\">×</button>
<h2 id=\"detail-title\"></h2>
<p id=\"detail-where\"></p>
<div class=\"columns\">
<section id=\"detail-photos\"></section>
<section><h3>Every method's estimate, best first</h3><div class=\"methods-box\"><table id=\"detail-methods\"></table></div></section>
</div>
<section><h3>Likelihood maps</h3>
<p class=\"note\" id=\"lk-note\"></p>
<div id=\"lk-scale\"></div>
<div id=\"lk-maps\"></div>
</section>
</div>
</div>
<svg width=\"0\" height=\"0\" style=\"position:absolute\" aria-hidden=\"true\"><defs>{floors}</defs></svg>
<script type=\"application/json\" id=\"wivi-data\">{json}</script>
<script>
{SCRIPT}</script>
</body>
</html>
",
        survey = floor::escape(&data.survey_day),
    )
}
