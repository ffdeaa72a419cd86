//! Camera views at a few test points: each request's photos (the query) beside the survey's
//! photos of the same cell nearest in heading, upscaled so that people can see them.

use crate::plot::font::FAMILY;
use crate::plot::{plot_error, render_png};
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;
use wivi_localizer::dataset::{Photos, Record};
use wivi_localizer::evaluation::MethodResult;
use wivi_localizer::Dataset;

/// Upscaling of each 58×58 photo (nearest neighbour: the pixels the networks see).
const SCALE: u32 = 3;
/// Space between photos, in pixels.
const GAP_PX: i32 = 8;
/// Height of a test point's caption line, in pixels.
const CAPTION_PX: i32 = 26;
/// Height of the heading line under the photos, in pixels.
const HEADING_PX: i32 = 20;

/// `count` test points spread evenly over `n` (first and last included).
pub fn spread(n: usize, count: usize) -> Vec<usize> {
    let k = count.min(n);
    match k {
        0 => Vec::new(),
        1 => vec![0],
        _ => (0..k)
            .map(|i| ((i * (n - 1)) as f64 / (k - 1) as f64).round() as usize)
            .collect(),
    }
}

/// Photo `i` of `photos`, upscaled, as RGB bytes.
fn upscaled(photos: &Photos, i: usize) -> (u32, u32, Vec<u8>) {
    let (w, h) = (photos.width, photos.height);
    let src = photos.photo(i);
    let (ow, oh) = (w * SCALE, h * SCALE);
    let mut out = vec![0u8; (ow * oh * 3) as usize];
    for y in 0..oh {
        for x in 0..ow {
            let s = (((y / SCALE) * w + x / SCALE) * 3) as usize;
            let d = ((y * ow + x) * 3) as usize;
            out[d..d + 3].copy_from_slice(&src[s..s + 3]);
        }
    }
    (ow, oh, out)
}

/// Angle between two headings, in radians, in [0, π].
fn angle_between(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

/// For each photo of `query`, the photo of `survey_record` nearest in heading.
pub(crate) fn nearest_headings(query: &Record, survey_record: &Record) -> Vec<usize> {
    query
        .photo_yaw_rad
        .iter()
        .map(|&q| {
            (0..survey_record.photo_yaw_rad.len())
                .min_by(|&a, &b| {
                    angle_between(survey_record.photo_yaw_rad[a], q)
                        .total_cmp(&angle_between(survey_record.photo_yaw_rad[b], q))
                })
                .unwrap_or(0)
        })
        .collect()
}

/// Writes the figure for test points `picks` of `queries`; captions give `method`'s error.
/// `query_day` and `survey_day` name the two days. Test points without photos are skipped.
pub fn views_figure(
    path: &Path,
    title: &str,
    queries: &Dataset,
    survey: &Dataset,
    picks: &[usize],
    method: &MethodResult,
    (query_day, survey_day): (&str, &str),
) -> Result<()> {
    let rows: Vec<(&Record, Option<&Record>)> = picks
        .iter()
        .filter_map(|&i| queries.records.get(i))
        .filter(|r| r.photos.as_ref().is_some_and(|p| p.count > 0))
        .map(|r| {
            let cell = r.cell;
            let s = survey
                .records
                .iter()
                .find(|s| cell.is_some() && s.cell == cell);
            (r, s.filter(|s| s.photos.is_some()))
        })
        .collect();
    let per = rows
        .first()
        .and_then(|(r, _)| r.photos.as_ref())
        .map_or(4, |p| p.count) as i32;
    let side = queries.manifest.image.map_or(58, |s| s.width) as i32 * SCALE as i32;
    let half_w = per * (side + GAP_PX);
    let block_h = CAPTION_PX + side + HEADING_PX + 14;
    let title_px = 44;
    let width = (2 * half_w + 3 * GAP_PX + 24).max(800) as u32;
    let height = (title_px + 24 + block_h * rows.len().max(1) as i32) as u32;
    render_png(path, (width, height), |root| {
        let caption = TextStyle::from((FAMILY, 15).into_font()).color(&BLACK);
        let small = TextStyle::from((FAMILY, 12).into_font()).color(&RGBColor(0x44, 0x44, 0x44));
        root.draw(&Text::new(
            title.to_string(),
            (12, 12),
            (FAMILY, 20).into_font(),
        ))
        .map_err(plot_error)?;
        root.draw(&Text::new(
            format!(
                "left: the request's photos on {query_day}; right: the survey's photos of the nearest cell on {survey_day}, nearest in heading"
            ),
            (12, 36),
            small.clone(),
        ))
        .map_err(plot_error)?;
        for (row, (q, s)) in rows.iter().enumerate() {
            let y0 = title_px + 24 + row as i32 * block_h;
            let cell = q
                .cell
                .and_then(|c| queries.manifest.cells.get(c))
                .map_or("?".to_string(), |c| c.id.clone());
            let err = method.errors_m.get(q.id).copied().unwrap_or(f64::NAN);
            root.draw(&Text::new(
                format!(
                    "test point {} at ({:.1}, {:.1}) m, nearest cell {cell}: {} error {:.2} m",
                    q.id + 1,
                    q.pose.x_m,
                    q.pose.y_m,
                    method.name,
                    err
                ),
                (12, y0),
                caption.clone(),
            ))
            .map_err(plot_error)?;
            let draw_row = |rec: &Record, which: &[usize], x0: i32| -> Result<()> {
                let Some(photos) = rec.photos.as_ref() else {
                    return Ok(());
                };
                for (k, &i) in which.iter().enumerate() {
                    let (w, h, buf) = upscaled(photos, i);
                    let x = x0 + k as i32 * (side + GAP_PX);
                    let y = y0 + CAPTION_PX;
                    if let Some(img) = BitMapElement::with_owned_buffer((x, y), (w, h), buf) {
                        root.draw(&img).map_err(plot_error)?;
                    }
                    let yaw = rec.photo_yaw_rad.get(i).copied().unwrap_or(0.0);
                    root.draw(&Text::new(
                        format!("{:.0}°", yaw.to_degrees().rem_euclid(360.0)),
                        (x + side / 2 - 12, y + side + 3),
                        small.clone(),
                    ))
                    .map_err(plot_error)?;
                }
                Ok(())
            };
            let own: Vec<usize> = (0..q.photos.as_ref().map_or(0, |p| p.count)).collect();
            draw_row(q, &own, 12)?;
            if let Some(s) = s {
                draw_row(s, &nearest_headings(q, s), 12 + half_w + 3 * GAP_PX)?;
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picks_spread_from_first_to_last() {
        assert_eq!(spread(97, 6), vec![0, 19, 38, 58, 77, 96]);
        assert_eq!(spread(3, 6), vec![0, 1, 2]);
        assert_eq!(spread(1, 6), vec![0]);
        assert!(spread(0, 6).is_empty());
    }

    #[test]
    fn headings_wrap_around_the_circle() {
        let a = angle_between(0.1, std::f64::consts::TAU - 0.1);
        assert!((a - 0.2).abs() < 1e-12, "{a}");
    }
}
