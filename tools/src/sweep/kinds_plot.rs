//! `sweep-kinds.png`: one column per kind swept; the top row each method's RMSE at each
//! level, the bottom row its share of errors ≤ 2 m, both mean ± standard deviation over the
//! seeds (error bars).

use super::kinds::KindSweep;
use super::table::heading;
use super::SweepFile;
use crate::plot::font::FAMILY;
use crate::plot::palette::method_color;
use crate::plot::{plot_error, render_png, Canvas};
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;

/// Methods the kind sweeps' figure and table show, when the sweep has them.
pub const KIND_METHODS: [&str; 7] = [
    "wifi",
    "visual",
    "double_layer",
    "knn_scans",
    "knn",
    "visual_nn",
    "double_layer_knn",
];

/// Width of one kind's column, in pixels.
const COLUMN_PX: u32 = 460;

/// The methods of `KIND_METHODS` that `file` has, with their colours.
fn drawn(file: &SweepFile) -> Vec<(&'static str, RGBColor)> {
    KIND_METHODS
        .iter()
        .enumerate()
        .filter(|(_, n)| file.kinds.iter().any(|k| k.summary.contains_key(**n)))
        .map(|(i, n)| (*n, method_color(n, i)))
        .collect()
}

/// Writes the figure of `file`'s kind sweeps to `path`.
pub fn kinds_figure(path: &Path, file: &SweepFile) -> Result<()> {
    let methods = drawn(file);
    let cols = file.kinds.len().max(1);
    let width = (COLUMN_PX * cols as u32).max(900);
    let title = format!(
        "One change at a time from day \"{}\" without its AP changes — {}, {} physical APs, \
         {} seed(s) per level",
        file.day, file.scenario, file.n_aps, file.seeds
    ) + &super::plot::partial_suffix(file);
    render_png(path, (width, 860), |root| {
        let area = root.titled(&title, (FAMILY, 19)).map_err(plot_error)?;
        let (legend, body) = area.split_vertically(36);
        draw_legend(&legend, &methods)?;
        let panels = body.split_evenly((2, cols));
        for (c, k) in file.kinds.iter().enumerate() {
            let caption = heading(file, k);
            let caption = caption
                .split(", day")
                .next()
                .unwrap_or(&caption)
                .to_string();
            panel(&panels[c], k, &methods, &caption, true)?;
            panel(&panels[cols + c], k, &methods, "", false)?;
        }
        Ok(())
    })
}

/// One row of methods' names and line samples across the top.
fn draw_legend(area: &Canvas, methods: &[(&str, RGBColor)]) -> Result<()> {
    let mut x = 24;
    for (name, c) in methods {
        area.draw(&PathElement::new(
            [(x, 18), (x + 26, 18)],
            c.stroke_width(3),
        ))
        .map_err(plot_error)?;
        area.draw(&Circle::new((x + 13, 18), 4, c.filled()))
            .map_err(plot_error)?;
        area.draw(&Text::new(*name, (x + 32, 10), (FAMILY, 15)))
            .map_err(plot_error)?;
        x += 44 + 9 * name.len() as i32;
    }
    Ok(())
}

/// One panel: RMSE (`rmse`) or the ≤ 2 m share of every method at each level of `k`.
fn panel(
    area: &Canvas,
    k: &KindSweep,
    methods: &[(&str, RGBColor)],
    caption: &str,
    rmse: bool,
) -> Result<()> {
    let levels = k.levels.len();
    // (mean, std) of a statistic, in metres or percent.
    let value = |s: &super::kinds::KindStat| {
        if rmse {
            (s.rmse_mean_m, s.rmse_std_m)
        } else {
            (100.0 * s.under_2m_mean, 100.0 * s.under_2m_std)
        }
    };
    let top = if rmse {
        methods
            .iter()
            .filter_map(|(n, _)| k.summary.get(*n))
            .flatten()
            .map(|s| s.rmse_mean_m + s.rmse_std_m)
            .fold(1.0, f64::max)
            * 1.1
    } else {
        105.0
    };
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(52);
    if !caption.is_empty() {
        builder.caption(caption, (FAMILY, 16));
    }
    let mut chart = builder
        .build_cartesian_2d(-0.5f64..levels as f64 - 0.5, 0.0f64..top)
        .map_err(plot_error)?;
    let labels: Vec<String> = k.levels.iter().map(|l| l.label()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        // One label a level: asked for one more than the levels, plotters steps by 1.
        .x_labels(levels + 1)
        .x_label_formatter(&|v| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
                labels[i as usize].clone()
            } else {
                String::new()
            }
        })
        .x_desc(k.kind.what())
        .y_desc(if rmse {
            "RMSE (m), mean ± std"
        } else {
            "errors ≤ 2 m, mean ± std"
        })
        .y_label_formatter(&|v| {
            if rmse {
                format!("{v:.0}")
            } else {
                format!("{v:.0}%")
            }
        })
        .light_line_style(BLACK.mix(0.05))
        .bold_line_style(BLACK.mix(0.15))
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 14))
        .draw()
        .map_err(plot_error)?;
    let n = methods.len().max(1) as f64;
    for (i, (name, c)) in methods.iter().enumerate() {
        let Some(stats) = k.summary.get(*name) else {
            continue;
        };
        // Methods side by side around each level so that the bars do not hide each other.
        let dx = (i as f64 - 0.5 * (n - 1.0)) * 0.045;
        let pts: Vec<(f64, f64, f64)> = stats
            .iter()
            .filter_map(|s| {
                let x = k.levels.iter().position(|l| *l == s.level)? as f64 + dx;
                let (m, sd) = value(s);
                Some((x, m, sd))
            })
            .collect();
        let width = if *name == "double_layer" { 3 } else { 2 };
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|&(x, m, _)| (x, m)),
                c.stroke_width(width),
            ))
            .map_err(plot_error)?;
        chart
            .draw_series(pts.iter().map(|&(x, m, sd)| {
                ErrorBar::new_vertical(x, (m - sd).max(0.0), m, m + sd, c.stroke_width(2), 8)
            }))
            .map_err(plot_error)?;
        chart
            .draw_series(
                pts.iter()
                    .map(|&(x, m, _)| Circle::new((x, m), 4, c.filled())),
            )
            .map_err(plot_error)?;
    }
    Ok(())
}
