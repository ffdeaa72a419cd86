//! The aliasing map as a figure: the floor plan with a line from every survey point to its
//! nearest look-alike, coloured by how far apart they are, far ones thick and on top.

use super::AliasingMap;
use crate::plot::font::FAMILY;
use crate::plot::png::{plot_error, render_png_bytes};
use crate::plot::{FloorPlan, FloorStyle};
use anyhow::Result;
use plotters::prelude::*;
use wivi_sim::{Scene, World};

/// The colours of floor distances: pale to dark blue up to the far distance, then orange
/// through red to dark red on a logarithmic scale up to the scale's end (ColorBrewer's Blues
/// and YlOrRd, Harrower & Brewer 2003), so a far look-alike never shares a colour with a near
/// one and 7 m and 30 m look apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistanceScale {
    /// Where near turns far, in metres.
    pub far_m: f64,
    /// The scale's end (longer distances get its colour), in metres.
    pub max_m: f64,
}

const NEAR_FROM: RGBColor = RGBColor(0xc6, 0xdb, 0xef);
const NEAR_TO: RGBColor = RGBColor(0x21, 0x71, 0xb5);
const FAR_FROM: RGBColor = RGBColor(0xfe, 0xb2, 0x4c);
const FAR_MID: RGBColor = RGBColor(0xe3, 0x1a, 0x1c);
const FAR_TO: RGBColor = RGBColor(0x67, 0x00, 0x0d);
/// Share of the colour bar that the near distances take.
const NEAR_SHARE: f64 = 0.2;

fn mix(a: RGBColor, b: RGBColor, t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let m = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * t).round() as u8;
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

impl DistanceScale {
    /// The scale of a scene: far beyond `far_m`, up to the floor's diagonal rounded up to
    /// 10 m (the same for every light and every version of the scene's content, so maps
    /// compare).
    pub fn for_scene(scene: &Scene, far_m: f64) -> DistanceScale {
        let (lo, hi) = scene.bounds();
        let diagonal = ((hi[0] - lo[0]) as f64).hypot((hi[1] - lo[1]) as f64);
        DistanceScale {
            far_m,
            max_m: ((diagonal / 10.0).ceil() * 10.0).max(2.0 * far_m),
        }
    }

    /// Where floor distance `d_m` lies on the colour bar, 0 (0 m) to 1 (the end): linear up
    /// to the far distance, logarithmic beyond.
    pub fn position(&self, d_m: f64) -> f64 {
        if d_m <= self.far_m {
            NEAR_SHARE * (d_m / self.far_m).max(0.0)
        } else {
            let t = (d_m / self.far_m).ln() / (self.max_m / self.far_m).ln();
            NEAR_SHARE + (1.0 - NEAR_SHARE) * t.min(1.0)
        }
    }

    /// The colour at `position` on the bar.
    fn color_at(&self, position: f64) -> RGBColor {
        if position <= NEAR_SHARE {
            mix(NEAR_FROM, NEAR_TO, position / NEAR_SHARE)
        } else {
            let t = (position - NEAR_SHARE) / (1.0 - NEAR_SHARE);
            if t < 0.5 {
                mix(FAR_FROM, FAR_MID, 2.0 * t)
            } else {
                mix(FAR_MID, FAR_TO, 2.0 * t - 1.0)
            }
        }
    }

    /// The colour of floor distance `d_m`.
    pub fn color(&self, d_m: f64) -> RGBColor {
        self.color_at(self.position(d_m))
    }
}

/// A link on the plan: a point, its nearest look-alike (metres) and their floor distance.
type Link = ((f32, f32), (f32, f32), f64);

/// Pixels per metre of the figure, at least.
const PX_PER_M: f32 = 20.0;
/// Height of the plan, at least, in pixels: room for the legend.
const MIN_PLAN_PX: f32 = 560.0;

/// The figure of `map` (made from `scene`) as PNG bytes: the floor, each point's line to its
/// nearest look-alike, far points ringed, the colour bar at the right.
pub fn draw_png(scene: &Scene, map: &AliasingMap) -> Result<Vec<u8>> {
    let world = World::new(scene);
    let points = scene.survey_points();
    let s = &map.summary;
    let (lo, hi) = scene.bounds();
    let pad_m = FloorStyle::default().pad_m;
    let style = FloorStyle {
        px_per_m: PX_PER_M.max(MIN_PLAN_PX / (hi[1] - lo[1] + 2.0 * pad_m)),
        title: format!("{} — visual look-alikes, {}", map.scene, map.light),
        ..FloorStyle::default()
    };
    let plan = FloorPlan::new(scene, &world, style);
    let scale = DistanceScale::for_scene(scene, s.far_m);
    let at = |index: usize| {
        map.points
            .iter()
            .find(|p| p.point == index)
            .map(|p| (p.x_m as f32, p.y_m as f32))
    };
    // Nearest first, so that the far lines lie on top.
    let mut links: Vec<Link> = map
        .points
        .iter()
        .filter_map(|p| {
            let l = p.look_alikes.first()?;
            Some(((p.x_m as f32, p.y_m as f32), at(l.point)?, l.distance_m))
        })
        .collect();
    links.sort_by(|a, b| a.2.total_cmp(&b.2));
    render_png_bytes(plan.size_px(), |canvas| {
        plan.with_chart(canvas, |chart, legend| {
            plan.draw_building(chart)?;
            for &(a, b, d) in &links {
                let width = if d > s.far_m { 2 } else { 1 };
                chart
                    .draw_series([PathElement::new(
                        arc(a, b),
                        scale.color(d).stroke_width(width),
                    )])
                    .map_err(plot_error)?;
            }
            plan.draw_survey(chart, &points)?;
            chart
                .draw_series(
                    s.far
                        .iter()
                        .filter_map(|&i| at(i))
                        .map(|p| Circle::new(p, 6, FAR_TO.stroke_width(2))),
                )
                .map_err(plot_error)?;
            draw_legend(legend, map, &scale)
        })
    })
}

/// Bulge of a link's arc, as a share of its length: links along one corridor would
/// otherwise lie on top of each other and of the corridor's points.
const ARC_BULGE: f32 = 0.15;

/// Points along an arc from `a` to `b` (metres), a quadratic Bézier curve bulging to the
/// left of the way from the lesser point to the greater, so that the links of a pair
/// coincide.
fn arc(a: (f32, f32), b: (f32, f32)) -> Vec<(f32, f32)> {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let c = (
        0.5 * (a.0 + b.0) - ARC_BULGE * dy,
        0.5 * (a.1 + b.1) + ARC_BULGE * dx,
    );
    (0..=24)
        .map(|i| {
            let t = i as f32 / 24.0;
            let (u, v, w) = ((1.0 - t) * (1.0 - t), 2.0 * t * (1.0 - t), t * t);
            (u * a.0 + v * c.0 + w * b.0, u * a.1 + v * c.1 + w * b.1)
        })
        .collect()
}

/// The legend: what a line is, and the colour bar of floor distances.
fn draw_legend(
    legend: &crate::plot::Canvas,
    map: &AliasingMap,
    scale: &DistanceScale,
) -> Result<()> {
    let text = TextStyle::from((FAMILY, 13).into_font()).color(&BLACK);
    let small = TextStyle::from((FAMILY, 12).into_font()).color(&BLACK);
    let s = &map.summary;
    let mut y = 54;
    for line in [
        format!("{} of {} points: nearest", s.far_points, s.points),
        format!("look-alike more than {} m away", s.far_m),
        format!("({} photos per point)", map.photos_per_point),
    ] {
        legend
            .draw(&Text::new(line, (8, y), text.clone()))
            .map_err(plot_error)?;
        y += 18;
    }
    y += 12;
    for line in [
        "Arc: a survey point to the point",
        "whose photo ring looks most like",
        "its own (visual_nn's distance:",
        "8 × 8 thumbnails, summed squared",
        "differences, same heading).",
        "Colour: metres apart.",
    ] {
        legend
            .draw(&Text::new(line, (8, y), small.clone()))
            .map_err(plot_error)?;
        y += 16;
    }
    y += 8;
    legend
        .draw(&Circle::new((20, y + 6), 6, FAR_TO.stroke_width(2)))
        .map_err(plot_error)?;
    legend
        .draw(&Text::new(
            format!("nearest look-alike > {} m", scale.far_m),
            (34, y),
            small.clone(),
        ))
        .map_err(plot_error)?;
    y += 30;
    legend
        .draw(&Text::new("Metres apart", (8, y), text))
        .map_err(plot_error)?;
    y += 22;
    // The bar: 0 m at the top, the scale's end at the bottom.
    let bar_px = 260;
    for k in 0..bar_px {
        let position = k as f64 / (bar_px - 1) as f64;
        legend
            .draw(&Rectangle::new(
                [(12, y + k), (40, y + k + 1)],
                scale.color_at(position).filled(),
            ))
            .map_err(plot_error)?;
    }
    let mut ticks = vec![0.0, scale.far_m];
    let mut t = 10.0;
    while t < scale.max_m {
        if t > scale.far_m {
            ticks.push(t);
        }
        t *= 2.0;
    }
    ticks.push(scale.max_m);
    for d in ticks {
        let ty = y + (scale.position(d) * (bar_px - 1) as f64).round() as i32;
        legend
            .draw(&PathElement::new(vec![(40, ty), (46, ty)], BLACK))
            .map_err(plot_error)?;
        legend
            .draw(&Text::new(format!("{d} m"), (50, ty - 6), small.clone()))
            .map_err(plot_error)?;
    }
    Ok(())
}
