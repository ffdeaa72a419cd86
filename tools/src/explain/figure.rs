//! The likelihood maps of one query: one floor plan per vector (`p_w`, `p_v`, `p_wv`,
//! `p_wvm`, `final`), each cell a square coloured by its probability on one log₁₀ scale
//! shared by every panel, the true position as a cross and the methods' estimates as lettered
//! rings; the last slot holds the colour bar and which methods each letter stands for.

use super::{MethodEstimate, QueryView};
use crate::plot::font::FAMILY;
use crate::plot::palette::method_color;
use crate::plot::palette::viridis;
use crate::plot::{plot_error, render_png_bytes, Canvas, FloorPlan, FloorStyle};
use anyhow::Result;
use plotters::prelude::*;
use wivi_localizer::evaluation::CellCentre;
use wivi_sim::World;

/// Scale of each panel, in pixels per metre (the trajectory figure's).
const PX_PER_M: f32 = 15.0;
/// Height of the figure's title, in pixels.
const TITLE_PX: u32 = 44;
/// Most decades the colour scale spans: smaller values get its darkest colour.
const MAX_DECADES: i32 = 6;
/// Radius of an estimate's ring, in pixels.
const RING_PX: i32 = 8;
/// Height of an estimate's letter, in pixels.
const TAG_PX: u32 = 15;
/// Side of a cell's square at most, in metres (a sparse survey's cells are far apart).
const MAX_SQUARE_M: f64 = 2.0;

/// What each panel shows: vector, caption, the method that takes its argmax.
const PANELS: [(&str, &str, &str); 5] = [
    ("p_w", "p_w: WiFi network f_w", "wifi"),
    ("p_v", "p_v: visual network f_v", "visual"),
    ("p_wv", "p_wv: joint network f_wv", "first_layer"),
    ("p_wvm", "p_wvm = p_w ⊙ p_v ⊙ p_wv, normalized", "hadamard"),
    (
        "final",
        "final: median of p_wvm, p_w, p_v, normalized",
        "double_layer",
    ),
];

/// The methods whose colour marks an estimate, most telling first.
const MARKED_BY: [&str; 5] = ["double_layer", "hadamard", "first_layer", "visual", "wifi"];

/// The log₁₀ colour scale: decades `lo..=hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogScale {
    /// Lowest decade (values at or below 10^lo get the darkest colour).
    pub lo: i32,
    /// Highest decade.
    pub hi: i32,
}

impl LogScale {
    /// The scale of `vectors`: from the decade above their largest value down to the decade
    /// of their smallest positive one, at most `MAX_DECADES`.
    pub fn of(vectors: &[&[f32]]) -> LogScale {
        let values = || vectors.iter().flat_map(|v| v.iter().copied());
        let max = values().fold(0.0f32, f32::max).max(f32::MIN_POSITIVE) as f64;
        let min = values()
            .filter(|&p| p > 0.0)
            .fold(f32::INFINITY, f32::min)
            .min(max as f32) as f64;
        let hi = max.log10().ceil() as i32;
        let lo = (min.log10().floor() as i32)
            .max(hi - MAX_DECADES)
            .min(hi - 1);
        LogScale { lo, hi }
    }

    /// Where `p` lies on the scale, in [0, 1].
    pub fn position(&self, p: f64) -> f64 {
        let l = if p > 0.0 {
            p.log10()
        } else {
            f64::NEG_INFINITY
        };
        ((l - self.lo as f64) / (self.hi - self.lo) as f64).clamp(0.0, 1.0)
    }
}

/// The text of decade `k`: `1`, `0.1`, `0.01`, then `1e-3` and below.
fn decade(k: i32) -> String {
    match k {
        0 => "1".into(),
        -1 => "0.1".into(),
        -2 => "0.01".into(),
        k => format!("1e{k}"),
    }
}

/// Estimates that fall on the same spot, under one letter.
struct Group<'a> {
    letter: char,
    at: (f64, f64),
    error_m: f64,
    methods: Vec<&'a MethodEstimate>,
    color: RGBColor,
}

/// The estimates grouped by position (to the centimetre), lettered in the order of their
/// first method.
fn groups(estimates: &[MethodEstimate]) -> Vec<Group<'_>> {
    let mut out: Vec<Group> = Vec::new();
    let key = |e: &MethodEstimate| ((e.x_m * 100.0).round(), (e.y_m * 100.0).round());
    for e in estimates {
        match out.iter_mut().find(|g| key(g.methods[0]) == key(e)) {
            Some(g) => g.methods.push(e),
            None => out.push(Group {
                letter: letter(out.len()),
                at: (e.x_m, e.y_m),
                error_m: e.error_m,
                methods: vec![e],
                color: RGBColor(0x33, 0x33, 0x33),
            }),
        }
    }
    for g in &mut out {
        if let Some(m) = MARKED_BY
            .iter()
            .find(|m| g.methods.iter().any(|e| e.name == **m))
        {
            g.color = method_color(m, 0);
        }
    }
    out
}

/// Where each group's letter goes, in metres: beside its ring, on the first of eight sides
/// (up-right first, then round) where it covers no ring, no letter placed before and not the
/// truth's cross; up-right when every side is taken.
fn tag_places(groups: &[Group], truth: (f64, f64)) -> Vec<(f32, f32)> {
    let m = |px: f64| px / PX_PER_M as f64;
    // Half sizes of a letter's tag and of a ring's box, in metres (FloorPlan::draw_tag).
    let (tw, th) = (
        m(0.5 * (0.6 * TAG_PX as f64 + 6.0)),
        m(0.5 * (TAG_PX as f64 + 4.0)),
    );
    let r = m(RING_PX as f64 + 2.0);
    let mut taken: Vec<(f64, f64, f64, f64)> = groups
        .iter()
        .map(|g| (g.at.0, g.at.1, r, r))
        .chain([(truth.0, truth.1, m(9.0), m(9.0))])
        .collect();
    let overlaps = |a: (f64, f64, f64, f64), b: &(f64, f64, f64, f64)| {
        (a.0 - b.0).abs() < a.2 + b.2 && (a.1 - b.1).abs() < a.3 + b.3
    };
    let sides = [
        (1.0, 1.0),
        (1.0, 0.0),
        (1.0, -1.0),
        (0.0, -1.0),
        (-1.0, -1.0),
        (-1.0, 0.0),
        (-1.0, 1.0),
        (0.0, 1.0),
    ];
    let mut out = Vec::with_capacity(groups.len());
    for g in groups {
        let place = |(dx, dy): (f64, f64)| {
            (
                g.at.0 + dx * (r + tw + m(1.0)),
                g.at.1 + dy * (r + th + m(1.0)),
                tw,
                th,
            )
        };
        let best = sides
            .iter()
            .map(|&s| place(s))
            .find(|t| !taken.iter().any(|b| overlaps(*t, b)))
            .unwrap_or_else(|| place(sides[0]));
        taken.push(best);
        out.push((best.0 as f32, best.1 as f32));
    }
    out
}

/// `A`…`Z`, then `a`…`z`, then `*`.
fn letter(i: usize) -> char {
    const LETTERS: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
    LETTERS.get(i).map_or('*', |&b| b as char)
}

/// Side of each cell's square, in metres: the median distance between a cell and its nearest
/// neighbour, a little less so that neighbours stay apart, at most [`MAX_SQUARE_M`].
fn square_m(cells: &[CellCentre]) -> f64 {
    let mut nearest: Vec<f64> = cells
        .iter()
        .enumerate()
        .filter_map(|(i, a)| {
            cells
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, b)| (a.x_m - b.x_m).hypot(a.y_m - b.y_m))
                .filter(|d| *d > 1e-6)
                .reduce(f64::min)
        })
        .collect();
    if nearest.is_empty() {
        return 1.0;
    }
    nearest.sort_by(f64::total_cmp);
    (0.92 * nearest[nearest.len() / 2]).min(MAX_SQUARE_M)
}

/// The figure's size in pixels: two panels a row (the legend in the slot after the last),
/// under the title.
pub fn size_px(view: &QueryView) -> (u32, u32) {
    let world = World::new(view.scene);
    let (pw, ph) = FloorPlan::new(view.scene, &world, style(String::new())).size_px();
    let rows = (panels(view).len() + 1).div_ceil(2) as u32;
    (2 * pw, rows * ph + TITLE_PX)
}

fn style(title: String) -> FloorStyle {
    FloorStyle {
        px_per_m: PX_PER_M,
        pad_m: 1.0,
        legend_px: 0,
        title,
    }
}

/// The panels `view`'s query has: all five, or `p_w` alone for a WiFi-only model.
fn panels<'v>(view: &'v QueryView) -> Vec<(&'static str, &'static str, &'static str, &'v [f32])> {
    PANELS
        .iter()
        .filter_map(|&(name, caption, method)| {
            view.query.vector(name).map(|v| (name, caption, method, v))
        })
        .collect()
}

/// Draws the maps of `view` and returns the PNG's bytes.
pub fn maps_png(view: &QueryView) -> Result<Vec<u8>> {
    let world = World::new(view.scene);
    let panels = panels(view);
    let vectors: Vec<&[f32]> = panels.iter().map(|p| p.3).collect();
    let scale = LogScale::of(&vectors);
    let groups = groups(&view.estimates);
    let side = square_m(view.cells) as f32;
    let tags = tag_places(&groups, (view.truth.x_m, view.truth.y_m));
    render_png_bytes(size_px(view), |root| {
        let body = root.titled(&view.title, (FAMILY, 22)).map_err(plot_error)?;
        let rows = (panels.len() + 1).div_ceil(2);
        let areas = body.split_evenly((rows, 2));
        for (&(_, caption, method, v), area) in panels.iter().zip(areas.iter()) {
            let best = wivi_localizer::fusion::argmax(v).unwrap_or(0);
            let own = groups
                .iter()
                .find(|g| g.methods.iter().any(|e| e.name == method))
                .map_or(String::new(), |g| format!(" ({})", g.letter));
            let title = format!(
                "{caption}; max {:.2} (argmax: {method}{own})",
                v.get(best).copied().unwrap_or(0.0)
            );
            let plan = FloorPlan::new(view.scene, &world, style(title));
            plan.with_chart(area, |chart, _| {
                plan.draw_rooms(chart)?;
                let h = side / 2.0;
                chart
                    .draw_series(view.cells.iter().zip(v.iter()).map(|(c, &p)| {
                        let (x, y) = (c.x_m as f32, c.y_m as f32);
                        let color = viridis(scale.position(p as f64));
                        Rectangle::new([(x - h, y - h), (x + h, y + h)], color.filled())
                    }))
                    .map_err(plot_error)?;
                plan.draw_walls(chart)?;
                for g in &groups {
                    let at = (g.at.0 as f32, g.at.1 as f32);
                    chart
                        .draw_series([
                            Circle::new(at, RING_PX, WHITE.stroke_width(5)),
                            Circle::new(at, RING_PX, g.color.stroke_width(3)),
                        ])
                        .map_err(plot_error)?;
                }
                let (tx, ty) = (view.truth.x_m as f32, view.truth.y_m as f32);
                chart
                    .draw_series([
                        Cross::new((tx, ty), 9, WHITE.stroke_width(7)),
                        Cross::new((tx, ty), 8, BLACK.stroke_width(3)),
                    ])
                    .map_err(plot_error)?;
                for (g, at) in groups.iter().zip(&tags) {
                    plan.draw_tag(chart, &g.letter.to_string(), *at, TAG_PX, g.color)?;
                }
                Ok(())
            })?;
        }
        if let Some(area) = areas.get(panels.len()) {
            legend(area, view, scale, &groups)?;
        }
        Ok(())
    })
}

/// The last slot: the colour bar with its decades, the markers, and each letter's methods.
fn legend(area: &Canvas, view: &QueryView, scale: LogScale, groups: &[Group]) -> Result<()> {
    let (w, _) = area.dim_in_pixel();
    let text = |size: u32| TextStyle::from((FAMILY, size).into_font()).color(&BLACK);
    let x0 = 40i32;
    let mut y = 30i32;
    area.draw(&Text::new(
        format!(
            "Colour: the cell's probability, log₁₀ scale, one scale for every panel \
             (at or below {} the darkest)",
            decade(scale.lo)
        ),
        (x0, y),
        text(15),
    ))
    .map_err(plot_error)?;
    y += 28;
    let bar_w = w as i32 - 2 * x0 - 20;
    let bar_h = 22;
    for i in 0..bar_w {
        let c = viridis(i as f64 / (bar_w - 1).max(1) as f64);
        area.draw(&Rectangle::new(
            [(x0 + i, y), (x0 + i + 1, y + bar_h)],
            c.filled(),
        ))
        .map_err(plot_error)?;
    }
    area.draw(&Rectangle::new(
        [(x0, y), (x0 + bar_w, y + bar_h)],
        BLACK.stroke_width(1),
    ))
    .map_err(plot_error)?;
    let decades = scale.hi - scale.lo;
    for k in scale.lo..=scale.hi {
        let x = x0 + ((k - scale.lo) as f64 / decades as f64 * bar_w as f64).round() as i32;
        area.draw(&PathElement::new(
            vec![(x, y + bar_h), (x, y + bar_h + 6)],
            BLACK.stroke_width(1),
        ))
        .map_err(plot_error)?;
        let label = decade(k);
        let half = (label.chars().count() as f64 * 0.6 * 13.0 / 2.0) as i32;
        area.draw(&Text::new(label, (x - half, y + bar_h + 9), text(13)))
            .map_err(plot_error)?;
    }
    y += bar_h + 40;
    area.draw(&Cross::new((x0 + 10, y + 8), 9, WHITE.stroke_width(7)))
        .map_err(plot_error)?;
    area.draw(&Cross::new((x0 + 10, y + 8), 8, BLACK.stroke_width(3)))
        .map_err(plot_error)?;
    area.draw(&Text::new(
        format!(
            "true position ({:.1}, {:.1}) m",
            view.truth.x_m, view.truth.y_m
        ),
        (x0 + 30, y),
        text(14),
    ))
    .map_err(plot_error)?;
    y += 26;
    area.draw(&Circle::new(
        (x0 + 10, y + 8),
        RING_PX,
        BLACK.stroke_width(3),
    ))
    .map_err(plot_error)?;
    area.draw(&Text::new(
        "an estimate, its letter beside it; the methods there and their error:",
        (x0 + 30, y),
        text(14),
    ))
    .map_err(plot_error)?;
    y += 28;
    // DejaVu Sans at 13 px averages about 7.5 px a character.
    let chars = ((w as i32 - x0 - 60) as f64 / 7.5) as usize;
    for g in groups {
        let names: Vec<&str> = g.methods.iter().map(|e| e.name.as_str()).collect();
        let line = format!(
            "{}: ({:.1}, {:.1}) m, error {:.2} m — {}",
            g.letter,
            g.at.0,
            g.at.1,
            g.error_m,
            names.join(", ")
        );
        for (i, part) in wrap(&line, chars).into_iter().enumerate() {
            let style = TextStyle::from((FAMILY, 13).into_font()).color(&g.color);
            let x = if i == 0 { x0 } else { x0 + 24 };
            area.draw(&Text::new(part, (x, y), style))
                .map_err(plot_error)?;
            y += 18;
        }
        y += 4;
    }
    Ok(())
}

/// `text` cut into lines of at most `width` characters at spaces.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_log_scale_spans_the_values_decades_at_most_six() {
        let a = [0.9f32, 0.05, 0.05];
        let b = [1e-12f32, 0.5, 0.5];
        assert_eq!(LogScale::of(&[&a]), LogScale { lo: -2, hi: 0 });
        assert_eq!(LogScale::of(&[&a, &b]), LogScale { lo: -6, hi: 0 });
        let s = LogScale { lo: -6, hi: 0 };
        assert_eq!(s.position(1.0), 1.0);
        assert_eq!(s.position(1e-3), 0.5);
        assert_eq!(s.position(0.0), 0.0);
        assert_eq!(s.position(1e-9), 0.0);
        // A uniform vector still gets a decade.
        assert_eq!(LogScale::of(&[&[0.25f32; 4]]), LogScale { lo: -1, hi: 0 });
        assert_eq!(decade(-3), "1e-3");
    }

    #[test]
    fn long_lines_wrap_at_spaces() {
        assert_eq!(wrap("aa bb cc dd", 5), vec!["aa bb", "cc dd"]);
        assert_eq!(wrap("abcdefgh x", 4), vec!["abcdefgh", "x"]);
    }
}
