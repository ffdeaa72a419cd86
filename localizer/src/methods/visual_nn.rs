//! `visual_nn`: the classical visual baseline, nearest neighbour on downsampled photos. What
//! the photos allow without learning: each query photo is compared with the survey photo of
//! the nearest heading in each cell, on thumbnails block-averaged to `blocks × blocks` per
//! colour channel (the "tiny images" of Torralba et al., PAMI 2008, used for place
//! recognition), by the sum of squared differences; the estimate is the centre of the cell
//! whose photos are nearest in total.

use super::Estimate;
use crate::dataset::{Cell, Dataset, Record};
use crate::features::resample::AreaResampler;
use crate::metrics::Point;

/// Default side of the thumbnails, in blocks: 8 × 8 (Torralba et al. found places
/// recognizable from 32 × 32 images; 58-pixel photos at 8 × 8 keep the room-scale layout and
/// drop the texture that changes between two visits).
pub const DEFAULT_BLOCKS: usize = 8;

/// One photo as `visual_nn` compares it: its heading and its thumbnail.
#[derive(Debug, Clone, PartialEq)]
pub struct Thumb {
    /// Heading of the photo, counter-clockwise from east, in radians.
    pub yaw_rad: f64,
    /// The `3 × blocks × blocks` thumbnail: channel planes, values in [0, 1].
    pub values: Vec<f32>,
}

impl Thumb {
    /// The thumbnail of one RGB8 photo `rgb` (`side × side × 3` bytes, row-major) taken at
    /// heading `yaw_rad`, block-averaged by `resampler` (from `side` to the blocks).
    pub fn of_photo(rgb: &[u8], yaw_rad: f64, resampler: &mut AreaResampler) -> Thumb {
        let mut values = Vec::new();
        thumbnail(rgb, resampler, &mut values);
        Thumb { yaw_rad, values }
    }
}

/// The `visual_nn` distance of a ring of photos to another: the sum over `queries` of the
/// squared thumbnail difference to the photo of `ring` of the nearest heading (the first of
/// equally near ones). `ring` must not be empty.
pub fn ring_distance(queries: &[Thumb], ring: &[Thumb]) -> f64 {
    queries
        .iter()
        .map(|q| {
            let t = ring
                .iter()
                .min_by(|a, b| {
                    heading_gap(a.yaw_rad, q.yaw_rad).total_cmp(&heading_gap(b.yaw_rad, q.yaw_rad))
                })
                .expect("a ring with thumbnails");
            q.values
                .iter()
                .zip(&t.values)
                .map(|(a, b)| ((a - b) as f64).powi(2))
                .sum::<f64>()
        })
        .sum()
}

/// The thumbnails of a survey's photos, cell by cell.
#[derive(Debug, Clone)]
pub struct PhotoIndex {
    blocks: usize,
    side: usize,
    cells: Vec<Cell>,
    per_cell: Vec<Vec<Thumb>>,
}

/// `3 × blocks × blocks` thumbnail of the `side × side` RGB8 photo `px` (channel planes,
/// values in [0, 1]).
fn thumbnail(px: &[u8], resampler: &mut AreaResampler, out: &mut Vec<f32>) {
    let b = resampler.to();
    let mut plane = vec![0f32; px.len() / 3];
    let mut small = vec![0f32; b * b];
    out.clear();
    for ch in 0..3 {
        for (p, rgb) in plane.iter_mut().zip(px.chunks_exact(3)) {
            *p = rgb[ch] as f32 / 255.0;
        }
        resampler.apply(&plane, &mut small);
        out.extend_from_slice(&small);
    }
}

/// Smallest angle between two headings, in radians.
fn heading_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

impl PhotoIndex {
    /// The thumbnails of every photo of `survey` with a cell; `None` when the survey has no
    /// square photos.
    pub fn new(survey: &Dataset, blocks: usize) -> Option<PhotoIndex> {
        let spec = survey.manifest.image?;
        if spec.width != spec.height || spec.width == 0 || blocks == 0 {
            return None;
        }
        let side = spec.width as usize;
        let mut resampler = AreaResampler::new(side, blocks);
        let cells = survey.manifest.cells.clone();
        let mut per_cell: Vec<Vec<Thumb>> = vec![Vec::new(); cells.len()];
        for r in &survey.records {
            let (Some(c), Some(p)) = (r.cell, r.photos.as_ref()) else {
                continue;
            };
            for (i, &yaw_rad) in r.photo_yaw_rad.iter().enumerate().take(p.count) {
                per_cell[c].push(Thumb::of_photo(p.photo(i), yaw_rad, &mut resampler));
            }
        }
        per_cell
            .iter()
            .any(|t| !t.is_empty())
            .then_some(PhotoIndex {
                blocks,
                side,
                cells,
                per_cell,
            })
    }

    /// The survey's cells.
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// For a query `record`, each cell's distance: the sum over the query's photos of the
    /// squared thumbnail difference to the cell's photo of the nearest heading (`None` for a
    /// cell without photos); `None` when the record has no photos of the survey's size.
    pub fn distances(&self, record: &Record) -> Option<Vec<Option<f64>>> {
        let p = record.photos.as_ref()?;
        if p.width as usize != self.side || p.height as usize != self.side || p.count == 0 {
            return None;
        }
        let mut resampler = AreaResampler::new(self.side, self.blocks);
        let queries: Vec<Thumb> = (0..p.count)
            .map(|i| {
                let yaw = record.photo_yaw_rad.get(i).copied().unwrap_or(0.0);
                Thumb::of_photo(p.photo(i), yaw, &mut resampler)
            })
            .collect();
        Some(
            self.per_cell
                .iter()
                .map(|thumbs| (!thumbs.is_empty()).then(|| ring_distance(&queries, thumbs)))
                .collect(),
        )
    }

    /// The `visual_nn` estimate for `record`: the centre of the nearest cell (the first of
    /// equal ones); `None` when the record has no photos of the survey's size.
    pub fn locate(&self, record: &Record) -> Option<Estimate> {
        let d = self.distances(record)?;
        let best = d
            .iter()
            .enumerate()
            .filter_map(|(c, v)| v.map(|v| (c, v)))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))?
            .0;
        let c = &self.cells[best];
        Some(Estimate {
            position: Point {
                x_m: c.x_m,
                y_m: c.y_m,
            },
            cell: Some(best),
            area: c.area.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headings_wrap_around() {
        let gap = |a: f64, b: f64| heading_gap(a.to_radians(), b.to_radians()).to_degrees();
        assert!((gap(350.0, 10.0) - 20.0).abs() < 1e-9);
        assert!((gap(-90.0, 270.0)).abs() < 1e-9);
        assert!((gap(0.0, 180.0) - 180.0).abs() < 1e-9);
    }
}
