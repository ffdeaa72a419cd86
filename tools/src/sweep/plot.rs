//! `sweep.png`: RMSE of each method against the share of APs reconfigured, mean ± standard
//! deviation over the seeds.

use super::SweepFile;
use crate::plot::font::FAMILY;
use crate::plot::palette::method_color;
use crate::plot::{plot_error, render_png};
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;

/// Methods the sweep figure draws, when the sweep has them.
pub const SWEEP_METHODS: [&str; 8] = [
    "wifi",
    "visual",
    "first_layer",
    "double_layer",
    "hadamard",
    "tang",
    "knn",
    "knn_scans",
];

/// Writes the figure of `file` to `path`.
pub fn sweep_figure(path: &Path, file: &SweepFile) -> Result<()> {
    let drawn: Vec<(&str, &Vec<super::SweepStat>)> = SWEEP_METHODS
        .iter()
        .filter_map(|n| file.summary.get(*n).map(|s| (*n, s)))
        .collect();
    let top = drawn
        .iter()
        .flat_map(|(_, s)| s.iter().map(|x| x.rmse_mean_m + x.rmse_std_m))
        .fold(1.0, f64::max)
        * 1.08;
    let title = format!(
        "RMSE against the share of the {} APs reconfigured — {}, day \"{}\", {} seed(s) per share",
        file.n_aps, file.scenario, file.day, file.seeds
    ) + &partial_suffix(file);
    render_png(path, (1200, 700), |root| {
        let mut chart = ChartBuilder::on(root)
            .margin(16)
            .caption(&title, (FAMILY, 19))
            .x_label_area_size(44)
            .y_label_area_size(56)
            .build_cartesian_2d(-0.05f64..1.05, 0.0f64..top)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("share of the physical APs removed, moved, replaced or re-powered")
            .y_desc("RMSE (m), mean ± std over the seeds")
            .x_label_formatter(&|v| format!("{:.0}%", 100.0 * v))
            .light_line_style(BLACK.mix(0.06))
            .bold_line_style(BLACK.mix(0.15))
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 14))
            .draw()
            .map_err(plot_error)?;
        let k = drawn.len().max(1) as f64;
        for (i, (name, stats)) in drawn.iter().enumerate() {
            let c = method_color(name, i);
            // Methods side by side around each share so that the bars do not hide each other.
            let dx = (i as f64 - 0.5 * (k - 1.0)) * 0.006;
            let pts: Vec<(f64, f64)> = stats
                .iter()
                .map(|s| (s.fraction as f64 + dx, s.rmse_mean_m))
                .collect();
            let width = if *name == "double_layer" { 3 } else { 2 };
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(width)))
                .map_err(plot_error)?
                .label(*name)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], c.stroke_width(3)));
            chart
                .draw_series(stats.iter().map(|s| {
                    let x = s.fraction as f64 + dx;
                    ErrorBar::new_vertical(
                        x,
                        (s.rmse_mean_m - s.rmse_std_m).max(0.0),
                        s.rmse_mean_m,
                        s.rmse_mean_m + s.rmse_std_m,
                        c.stroke_width(2),
                        8,
                    )
                }))
                .map_err(plot_error)?;
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))
                .map_err(plot_error)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.5))
            .label_font((FAMILY, 14))
            .draw()
            .map_err(plot_error)
    })
}

/// " — PARTIAL: …" after a figure's title when `file` is a partial merge, else nothing.
pub fn partial_suffix(file: &SweepFile) -> String {
    file.partial
        .as_ref()
        .map_or(String::new(), |p| format!(" — {}", p.label()))
}
