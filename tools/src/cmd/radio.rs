//! `wivi radio`: a heat map of one logical AP's mean RSSI, and summary statistics of
//! simulated scans at the survey points.

use crate::plot::font::FAMILY;
use crate::plot::{plot_error, render_png, FloorPlan, FloorStyle};
use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use wivi_sim::radio::{scan_stats, RadioSeeds, RadioSim, ScanStats, WifiCard};
use wivi_sim::{Scene, World};

/// Radio subcommands.
#[derive(Subcommand)]
pub enum RadioCmd {
    /// Heat map of the mean RSSI of one logical AP over the floor, walls drawn on top.
    Map {
        /// The scene file (TOML).
        #[arg(long)]
        scene: PathBuf,
        /// The logical AP: its column index (0-based, in the scene's AP and BSSID order).
        #[arg(long)]
        ap: usize,
        /// Where to write the PNG.
        #[arg(long, default_value = "rssi.png")]
        out: PathBuf,
        /// Size of a map cell, in metres.
        #[arg(long, default_value_t = 0.125)]
        cell_m: f32,
        /// Scale, in pixels per metre.
        #[arg(long, default_value_t = 24.0)]
        px_per_m: f32,
        /// The radio settings and seeds.
        #[command(flatten)]
        sim: SimArgs,
    },
    /// Mean APs heard per scan, temporal spread at the survey points, share of LOS links.
    Stats {
        /// The scene file (TOML).
        #[arg(long)]
        scene: PathBuf,
        /// Scans at each survey point, one scan period apart.
        #[arg(long, default_value_t = 100)]
        scans: usize,
        /// The radio settings and seeds.
        #[command(flatten)]
        sim: SimArgs,
    },
}

/// What picks one realization of the radio.
#[derive(Args, Clone)]
pub struct SimArgs {
    /// Seed of the building's radio (shadowing, drift).
    #[arg(long, default_value_t = 1)]
    pub environment_seed: u64,
    /// Seed of the measurement noise (fading, missed scans).
    #[arg(long, default_value_t = 1)]
    pub measurement_seed: u64,
    /// Day of the experiment (0 = the first).
    #[arg(long, default_value_t = 0)]
    pub day: u32,
}

impl SimArgs {
    fn build(&self, scene: &Scene, world: &World) -> Result<RadioSim> {
        let seeds = RadioSeeds {
            environment: self.environment_seed,
            measurement: self.measurement_seed,
        };
        Ok(RadioSim::new(
            scene,
            world,
            &WifiCard::default(),
            seeds,
            self.day,
        )?)
    }
}

/// Runs a radio subcommand.
pub fn run(cmd: RadioCmd) -> Result<()> {
    match cmd {
        RadioCmd::Map {
            scene,
            ap,
            out,
            cell_m,
            px_per_m,
            sim,
        } => {
            let (s, world) = World::load(&scene)?;
            let (lo, hi) = map(&s, &world, &sim, ap, cell_m, px_per_m, &out)
                .with_context(|| format!("{}", scene.display()))?;
            println!(
                "{}: mean RSSI of logical AP {ap} from {lo:.1} to {hi:.1} dBm, map written to {}",
                scene.display(),
                out.display()
            );
            Ok(())
        }
        RadioCmd::Stats { scene, scans, sim } => {
            if !(2..=100_000).contains(&scans) {
                bail!("--scans must be between 2 and 100000, is {scans}");
            }
            let (s, world) = World::load(&scene)?;
            let radio = sim.build(&s, &world)?;
            let points: Vec<[f32; 2]> = s.survey_points().iter().map(|p| p.at).collect();
            let t0 = sim.day as f64 * 86_400.0 + 9.0 * 3600.0;
            let st = scan_stats(&radio, &world, &points, scans, t0);
            print!("{}", describe(&scene, &st));
            Ok(())
        }
    }
}

/// The statistics as the command prints them.
pub fn describe(scene: &Path, st: &ScanStats) -> String {
    format!(
        "{}: {} logical APs, {} survey points × {} scans\n\
         APs heard per scan: {:.2} (of {}); (point, AP) pairs ever heard: {:.1} %\n\
         temporal σ at a point (APs heard in 90 % of its scans, {} pairs): median {:.2} dB, mean {:.2} dB\n\
         line of sight: {:.1} % of all links, {:.1} % of heard links\n\
         scans missing an AP 10 dB above the sensitivity: {:.1} %\n",
        scene.display(),
        st.logical_aps,
        st.points,
        st.scans_per_point,
        st.heard_per_scan,
        st.logical_aps,
        100.0 * st.pairs_heard_share,
        st.temporal_pairs,
        st.temporal_sigma_median_db,
        st.temporal_sigma_mean_db,
        100.0 * st.los_share,
        100.0 * st.los_share_heard,
        100.0 * st.strong_missing_share
    )
}

/// Viridis (matplotlib's default map; van der Walt & Smith, 2015) at five anchors.
const VIRIDIS: [(f64, [u8; 3]); 5] = [
    (0.0, [68, 1, 84]),
    (0.25, [59, 82, 139]),
    (0.5, [33, 145, 140]),
    (0.75, [94, 201, 98]),
    (1.0, [253, 231, 37]),
];

/// Colour of `t` in [0, 1] on the heat scale.
fn heat(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let i = VIRIDIS
        .iter()
        .rposition(|(x, _)| *x <= t)
        .unwrap_or(0)
        .min(3);
    let (x0, c0) = VIRIDIS[i];
    let (x1, c1) = VIRIDIS[i + 1];
    let u = (t - x0) / (x1 - x0);
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * u).round() as u8;
    RGBColor(mix(c0[0], c1[0]), mix(c0[1], c1[1]), mix(c0[2], c1[2]))
}

/// Cells `[x, y]` (centres, metres) covering the floor's outline at `cell_m`.
fn cells(scene: &Scene, cell_m: f32) -> Vec<[f32; 2]> {
    let (lo, hi) = scene.bounds();
    let nx = ((hi[0] - lo[0]) / cell_m).ceil() as usize;
    let ny = ((hi[1] - lo[1]) / cell_m).ceil() as usize;
    let mut out = Vec::with_capacity(nx * ny);
    for iy in 0..ny {
        for ix in 0..nx {
            let p = [
                lo[0] + (ix as f32 + 0.5) * cell_m,
                lo[1] + (iy as f32 + 0.5) * cell_m,
            ];
            if wivi_sim::geometry::point_in_polygon(p, &scene.outline) {
                out.push(p);
            }
        }
    }
    out
}

/// Draws the mean RSSI of logical AP `ap` of `scene` (its world `world`) into `out`: the
/// lowest and highest mean, in dBm.
pub fn map(
    scene: &Scene,
    world: &World,
    sim: &SimArgs,
    ap: usize,
    cell_m: f32,
    px_per_m: f32,
    out: &Path,
) -> Result<(f32, f32)> {
    if !(cell_m.is_finite() && (0.02..=5.0).contains(&cell_m)) {
        bail!("--cell-m must be between 0.02 and 5 m, is {cell_m}");
    }
    if !(px_per_m.is_finite() && (2.0..=200.0).contains(&px_per_m)) {
        bail!("--px-per-m must be between 2 and 200, is {px_per_m}");
    }
    let logical = scene.logical_aps();
    let Some(target) = logical.get(ap) else {
        bail!(
            "--ap must be a logical AP index from 0 to {}, is {ap}",
            logical.len().saturating_sub(1)
        );
    };
    let radio = sim.build(scene, world)?;
    let h = radio.card().antenna_height_m;
    let sensitivity = radio.card().sensitivity_dbm;
    let mut crossings = Vec::new();
    let grid: Vec<([f32; 2], f32)> = cells(scene, cell_m)
        .into_iter()
        .map(|p| {
            let l = radio.link(world, [p[0], p[1], h], ap, &mut crossings);
            (p, l.mean_dbm)
        })
        .collect();
    let lo = grid.iter().map(|c| c.1).fold(f32::INFINITY, f32::min);
    let hi = grid.iter().map(|c| c.1).fold(f32::NEG_INFINITY, f32::max);
    // Scale from the sensitivity to the strongest mean, rounded out to 5 dB.
    let s0 = (sensitivity / 5.0).floor() * 5.0;
    let s1 = ((hi / 5.0).ceil() * 5.0).max(s0 + 10.0);
    let device = &scene.access_points[target.physical];
    let style = FloorStyle {
        px_per_m,
        legend_px: 200,
        title: format!(
            "{} {}: mean RSSI at {h:.1} m",
            device.id,
            target.band.name()
        ),
        ..FloorStyle::default()
    };
    let plan = FloorPlan::new(scene, world, style);
    let half = 0.5 * cell_m;
    render_png(out, plan.size_px(), |canvas| {
        plan.with_chart(canvas, |chart, legend| {
            chart
                .draw_series(grid.iter().map(|&(p, v)| {
                    let color = if v < sensitivity {
                        RGBColor(0xd8, 0xd8, 0xd8)
                    } else {
                        heat(((v - s0) / (s1 - s0)) as f64)
                    };
                    Rectangle::new(
                        [(p[0] - half, p[1] - half), (p[0] + half, p[1] + half)],
                        color.filled(),
                    )
                }))
                .map_err(plot_error)?;
            plan.draw_walls(chart)?;
            let at = (device.at[0], device.at[1]);
            chart
                .draw_series([
                    Circle::new(at, 8, WHITE.filled()),
                    Circle::new(at, 6, RGBColor(0xd6, 0x1f, 0x1f).filled()),
                ])
                .map_err(plot_error)?;
            plan.draw_tag(
                chart,
                &device.id,
                (at.0 + 1.2, at.1 + 0.6),
                12,
                RGBColor(0xa0, 0x10, 0x10),
            )?;
            let caption = [
                format!("{} (column {ap})", target.bssid),
                format!("{}, day {}", scene.name, sim.day),
            ];
            colour_bar(legend, s0, s1, sensitivity, &caption)
        })
    })?;
    Ok((lo, hi))
}

/// The heat scale's legend under `caption`: a vertical bar from `s0` (bottom) to `s1` dBm,
/// ticks every 10 dB, as tall as the legend's column allows.
fn colour_bar(
    legend: &crate::plot::Canvas,
    s0: f32,
    s1: f32,
    sensitivity: f32,
    caption: &[String],
) -> Result<()> {
    let text = TextStyle::from((FAMILY, 13).into_font()).color(&BLACK);
    let small = TextStyle::from((FAMILY, 12).into_font()).color(&BLACK);
    let mut y = 40;
    for line in caption {
        legend
            .draw(&Text::new(line.clone(), (10, y), small.clone()))
            .map_err(plot_error)?;
        y += 18;
    }
    legend
        .draw(&Text::new("mean RSSI (dBm)", (10, y + 10), text))
        .map_err(plot_error)?;
    let top = y + 36;
    let (_, legend_h) = legend.dim_in_pixel();
    let height = (legend_h as i32 - top - 70).clamp(60, 360);
    for i in 0..height {
        let t = 1.0 - i as f64 / (height - 1) as f64;
        legend
            .draw(&Rectangle::new(
                [(14, top + i), (40, top + i + 1)],
                heat(t).filled(),
            ))
            .map_err(plot_error)?;
    }
    let mut v = (s0 / 10.0).ceil() * 10.0;
    while v <= s1 {
        let y = top + ((1.0 - (v - s0) / (s1 - s0)) * (height - 1) as f32).round() as i32;
        legend
            .draw(&PathElement::new(
                vec![(40, y), (46, y)],
                BLACK.stroke_width(1),
            ))
            .map_err(plot_error)?;
        legend
            .draw(&Text::new(format!("{v:.0}"), (50, y - 6), small.clone()))
            .map_err(plot_error)?;
        v += 10.0;
    }
    let y = top + height + 24;
    legend
        .draw(&Rectangle::new(
            [(14, y), (40, y + 14)],
            RGBColor(0xd8, 0xd8, 0xd8).filled(),
        ))
        .map_err(plot_error)?;
    legend
        .draw(&Text::new(
            format!("below {sensitivity:.0} dBm:"),
            (48, y),
            small.clone(),
        ))
        .map_err(plot_error)?;
    legend
        .draw(&Text::new("not heard", (48, y + 16), small))
        .map_err(plot_error)?;
    Ok(())
}
