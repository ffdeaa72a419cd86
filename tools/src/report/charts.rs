//! The report's charts: the error at each test point (the paper's "Localization error
//! comparison"), the CDF of the errors (its CDF figures), and RMSE, MAE and STD per method
//! (its "RMSE comparison").

use crate::plot::font::FAMILY;
use crate::plot::palette::category;
use crate::plot::{plot_error, render_png};
use anyhow::Result;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;
use wivi_localizer::evaluation::MethodResult;

/// One method drawn in a chart: its results, colour and line width in pixels.
#[derive(Clone, Copy)]
pub struct Line<'a> {
    /// The method's results.
    pub method: &'a MethodResult,
    /// Its colour.
    pub color: RGBColor,
    /// Line width, in pixels.
    pub width: u32,
}

/// A chart in metres (or shares) on both axes.
type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn legend_box<'b>(chart: &mut Chart<'b, 'b>, position: SeriesLabelPosition) -> Result<()> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.5))
        .label_font((FAMILY, 14))
        .draw()
        .map_err(plot_error)
}

/// Error distance at each test point, in request order, one line per method.
pub fn errors_per_point(path: &Path, title: &str, lines: &[Line]) -> Result<()> {
    let n = lines.first().map_or(0, |l| l.method.errors_m.len());
    let top = lines
        .iter()
        .flat_map(|l| l.method.errors_m.iter().copied())
        .fold(1.0f64, f64::max)
        * 1.05;
    render_png(path, (1400, 560), |root| {
        let mut chart = ChartBuilder::on(root)
            .margin(16)
            .caption(title, (FAMILY, 20))
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(0.5f64..n as f64 + 0.5, 0.0f64..top)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("test point (request order)")
            .y_desc("error distance (m)")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .light_line_style(BLACK.mix(0.06))
            .bold_line_style(BLACK.mix(0.15))
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 14))
            .draw()
            .map_err(plot_error)?;
        for l in lines {
            let pts: Vec<(f64, f64)> = l
                .method
                .errors_m
                .iter()
                .enumerate()
                .map(|(i, &e)| ((i + 1) as f64, e))
                .collect();
            let c = l.color;
            let label = format!("{} (RMSE {:.2} m)", l.method.name, l.method.summary.rmse_m);
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(l.width)))
                .map_err(plot_error)?
                .label(label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], c.stroke_width(3)));
            chart
                .draw_series(
                    pts.iter()
                        .map(|&p| Circle::new(p, 2 + l.width / 2, c.filled())),
                )
                .map_err(plot_error)?;
        }
        legend_box(&mut chart, SeriesLabelPosition::UpperRight)
    })
}

/// The x range a CDF figure shows: the largest 90th percentile of its methods with room
/// to spare, at least 5 m, at most the largest error.
pub fn cdf_range_m(lines: &[Line]) -> f64 {
    let p90 = lines
        .iter()
        .map(|l| l.method.summary.p90_m)
        .fold(0.0, f64::max);
    let max = lines
        .iter()
        .map(|l| l.method.summary.max_m)
        .fold(0.0, f64::max);
    (1.25 * p90).max(5.0).min(max.max(5.0)).ceil()
}

/// The empirical CDF of each method's error distances, as steps, up to `range_m`.
pub fn cdf(path: &Path, title: &str, lines: &[Line], range_m: f64) -> Result<()> {
    render_png(path, (1000, 640), |root| {
        let mut chart = ChartBuilder::on(root)
            .margin(16)
            .caption(title, (FAMILY, 20))
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0f64..range_m, 0.0f64..1.02)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc(format!(
                "error distance (m), axis cut at {range_m:.0} m: each curve reaches 1 at its largest error"
            ))
            .y_desc("share of test points")
            .light_line_style(BLACK.mix(0.06))
            .bold_line_style(BLACK.mix(0.15))
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 14))
            .draw()
            .map_err(plot_error)?;
        for l in lines {
            let mut sorted = l.method.errors_m.clone();
            sorted.sort_by(f64::total_cmp);
            let n = sorted.len().max(1) as f64;
            let mut pts = vec![(0.0, 0.0)];
            for (i, &e) in sorted.iter().enumerate() {
                let x = e.min(range_m);
                pts.push((x, i as f64 / n));
                pts.push((x, (i + 1) as f64 / n));
            }
            pts.push((range_m, pts.last().map_or(0.0, |p| p.1)));
            let c = l.color;
            let s = &l.method.summary;
            let label = format!(
                "{} (≤2 m: {:.0}%, RMSE {:.2} m)",
                l.method.name,
                100.0 * s.under_2m,
                s.rmse_m
            );
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(l.width)))
                .map_err(plot_error)?
                .label(label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], c.stroke_width(3)));
        }
        legend_box(&mut chart, SeriesLabelPosition::LowerRight)
    })
}

/// RMSE, MAE and STD of every method, as horizontal bars, one group per method.
pub fn metric_bars(path: &Path, title: &str, methods: &[MethodResult]) -> Result<()> {
    let n = methods.len();
    let row_px = 40u32;
    let height = 110 + row_px * n as u32;
    let top = methods
        .iter()
        .map(|m| m.summary.rmse_m.max(m.summary.mae_m).max(m.summary.std_m))
        .fold(1.0, f64::max)
        * 1.12;
    let names_px = 14 + 8 * methods.iter().map(|m| m.name.len()).max().unwrap_or(6) as u32;
    render_png(path, (1200, height), |root| {
        let mut chart = ChartBuilder::on(root)
            .margin(16)
            .caption(title, (FAMILY, 20))
            .x_label_area_size(40)
            .y_label_area_size(names_px)
            .build_cartesian_2d(0.0f64..top, 0.0f64..n as f64)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(0)
            .x_desc("metres")
            .light_line_style(BLACK.mix(0.06))
            .bold_line_style(BLACK.mix(0.15))
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 14))
            .draw()
            .map_err(plot_error)?;
        type Figure = fn(&MethodResult) -> f64;
        let figures: [(&str, Figure); 3] = [
            ("RMSE", |m| m.summary.rmse_m),
            ("MAE (L1)", |m| m.summary.mae_m),
            ("STD", |m| m.summary.std_m),
        ];
        let label = TextStyle::from((FAMILY, 11).into_font()).color(&BLACK);
        for (f, (name, value)) in figures.iter().enumerate() {
            let c = category([0, 1, 4][f]);
            // Method 0 at the top; its three bars top to bottom in the order above.
            let bar = |i: usize| {
                let y1 = (n - i) as f64 - 0.12 - 0.26 * f as f64;
                (y1 - 0.24, y1)
            };
            chart
                .draw_series(methods.iter().enumerate().map(|(i, m)| {
                    let (y0, y1) = bar(i);
                    Rectangle::new([(0.0, y0), (value(m), y1)], c.filled())
                }))
                .map_err(plot_error)?
                .label(*name)
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 18, y + 6)], c.filled()));
            chart
                .draw_series(methods.iter().enumerate().map(|(i, m)| {
                    let (y0, y1) = bar(i);
                    Text::new(
                        format!("{:.2}", value(m)),
                        (value(m) + top * 0.005, 0.5 * (y0 + y1) + 0.1),
                        label.clone(),
                    )
                }))
                .map_err(plot_error)?;
        }
        // Method names left of their group, in the label area.
        let names = TextStyle::from((FAMILY, 14).into_font()).color(&BLACK).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Right,
                plotters::style::text_anchor::VPos::Center,
            ),
        );
        for (i, m) in methods.iter().enumerate() {
            let (x, y) = chart.backend_coord(&(0.0, (n - i) as f64 - 0.5));
            root.draw(&Text::new(m.name.clone(), (x - 8, y), names.clone()))
                .map_err(plot_error)?;
        }
        legend_box(&mut chart, SeriesLabelPosition::LowerRight)
    })
}
