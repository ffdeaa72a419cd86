//! The report's likelihood maps ([`crate::explain`]): for every test day evaluated with a
//! model, the test points where `double_layer` errs most and a few drawn at random
//! ([`report_queries`]), one PNG each, and the section of `report.md` that links them.

use crate::experiment::{DayResult, Experiment};
use crate::explain::{
    maps_png, query_view, reference_method, report_queries, Pick, REPORT_MAP_SEED, REPORT_RANDOM,
    REPORT_WORST,
};
use anyhow::{Context, Result};
use std::fmt::Write;
use std::path::Path;

/// File name of the maps of query `i` of `day`.
pub fn map_file(day: &str, i: usize) -> String {
    format!("likelihoods_{day}_query_{i}.png")
}

/// Writes the maps of every day of `results` into `dir` and returns the `report.md` section
/// that links them (empty when no day has likelihoods: a k-NN-only evaluation).
pub fn write_maps(exp: &Experiment, results: &[DayResult], dir: &Path) -> Result<String> {
    let scenario = &exp.scenario;
    remove_old_maps(dir);
    let mut days = String::new();
    for r in results {
        let (Some(l), e) = (&r.outcome.likelihoods, &r.outcome.estimates) else {
            continue;
        };
        let scene = scenario.day_scene(scenario.day(&r.day)?)?;
        let reference = reference_method(e).unwrap_or("double_layer");
        let _ = write!(
            days,
            "\n### Day \"{}\"\n\n| test point | record | picked as | `{reference}` error | maps |\n\
             |---:|---:|---|---:|---|\n",
            r.day
        );
        for (i, pick) in report_queries(e) {
            let view = query_view((&scenario.file.name, &r.day), &scene, l, e, i);
            let file = map_file(&r.day, i);
            let path = dir.join(&file);
            let png = maps_png(&view)?;
            wivi_localizer::io::write_atomic(&path, &png)
                .with_context(|| format!("cannot write {}", path.display()))?;
            let why = match pick {
                Pick::Worst(1) => "the worst".to_string(),
                Pick::Worst(n) => format!("{} worst", ordinal(n)),
                Pick::Random => "at random".to_string(),
            };
            let error = e.methods.get(reference).map_or(f64::NAN, |m| m.error_m[i]);
            let _ = writeln!(
                days,
                "| {i} | {} | {why} | {error:.2} m | [{file}]({file}) |",
                e.truth.record_id[i]
            );
        }
    }
    if days.is_empty() {
        return Ok(String::new());
    }
    Ok(format!(
        "\n## Likelihood maps\n\nWhy a method wins or loses at one test point: on the floor plan, \
         every cell coloured by its probability under p_w, p_v and p_wv (the networks), their \
         Hadamard product p_wvm and the double layer's final vector after the median step, on \
         one log₁₀ colour scale for all panels; the true position as a cross and every method's \
         estimate as a lettered ring (the legend says which methods each letter stands for). \
         For each test day: the {REPORT_WORST} test points where the method named below errs \
         most, and {REPORT_RANDOM} drawn at random among the others (seed {REPORT_MAP_SEED:#x}: \
         the same points on every day where they are not among the worst). `wivi explain \
         --run OUT --day DAY --query N --out FILE.png` draws any other; the vectors are in `results/DAY/likelihoods.json`.\n{days}"
    ))
}

/// Removes the maps an earlier report left in `dir` (whose points may not be picked again).
fn remove_old_maps(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        if name.starts_with("likelihoods_") && name.contains("_query_") && name.ends_with(".png") {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// `2nd`, `3rd`, `4th`…
fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (1, 11) | (2, 12) | (3, 13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}
