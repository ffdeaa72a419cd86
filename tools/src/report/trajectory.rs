//! The trajectory figure (the paper's "Trajectory comparison"): one floor plan per method,
//! the true trajectory in black, the method's estimates in its colour joined in request
//! order, a grey segment from each true position to its estimate.

use super::charts::Line;
use crate::plot::font::FAMILY;
use crate::plot::{plot_error, render_png, FloorPlan, FloorStyle};
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;
use wivi_localizer::dataset::Cell;
use wivi_localizer::metrics::Point;
use wivi_sim::{Scene, World};

/// Scale of each panel, in pixels per metre.
const PX_PER_M: f32 = 15.0;

/// Writes the figure: panels two per row, one per method of `lines`, on the plan of `scene`
/// (the test day's), with the model's `cells` as grey dots and the true positions `truth`.
pub fn trajectory_figure(
    path: &Path,
    title: &str,
    scene: &Scene,
    cells: &[Cell],
    truth: &[Point],
    lines: &[Line],
) -> Result<()> {
    let world = World::new(scene);
    let panel_style = |name: String| FloorStyle {
        px_per_m: PX_PER_M,
        pad_m: 1.0,
        legend_px: 0,
        title: name,
    };
    let (pw, ph) = FloorPlan::new(scene, &world, panel_style(String::new())).size_px();
    let cols = lines.len().clamp(1, 2);
    let rows = lines.len().div_ceil(cols).max(1);
    let title_px = 44;
    let size = (pw * cols as u32, ph * rows as u32 + title_px);
    render_png(path, size, |root| {
        let body = root.titled(title, (FAMILY, 22)).map_err(plot_error)?;
        let panels = body.split_evenly((rows, cols));
        for (l, area) in lines.iter().zip(panels.iter()) {
            let s = &l.method.summary;
            let plan = FloorPlan::new(
                scene,
                &world,
                panel_style(format!(
                    "{}: RMSE {:.2} m, median {:.2} m, max {:.1} m (black: truth)",
                    l.method.name, s.rmse_m, s.median_m, s.max_m
                )),
            );
            plan.with_chart(area, |chart, _| {
                plan.draw_rooms(chart)?;
                plan.draw_walls(chart)?;
                let grey = RGBColor(0x9a, 0x9a, 0x9a);
                chart
                    .draw_series(
                        cells
                            .iter()
                            .map(|c| Circle::new((c.x_m as f32, c.y_m as f32), 2, grey.filled())),
                    )
                    .map_err(plot_error)?;
                let at = |p: &Point| (p.x_m as f32, p.y_m as f32);
                let est: Vec<(f32, f32)> =
                    l.method.estimates.iter().map(|e| at(&e.position)).collect();
                let tru: Vec<(f32, f32)> = truth.iter().map(at).collect();
                chart
                    .draw_series(tru.iter().zip(&est).map(|(&t, &e)| {
                        PathElement::new(vec![t, e], RGBColor(0x70, 0x70, 0x70).stroke_width(1))
                    }))
                    .map_err(plot_error)?;
                chart
                    .draw_series([PathElement::new(tru.clone(), BLACK.stroke_width(2))])
                    .map_err(plot_error)?;
                chart
                    .draw_series(tru.iter().map(|&p| Circle::new(p, 3, BLACK.filled())))
                    .map_err(plot_error)?;
                let c = l.color;
                chart
                    .draw_series([PathElement::new(est.clone(), c.mix(0.7).stroke_width(2))])
                    .map_err(plot_error)?;
                chart
                    .draw_series(est.iter().map(|&p| Circle::new(p, 5, c.filled())))
                    .map_err(plot_error)?;
                Ok(())
            })?;
        }
        Ok(())
    })
}
