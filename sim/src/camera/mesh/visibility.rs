//! Occlusion culling on the floor plan: which chunks of the meshes can be seen from where.
//!
//! Full-height walls and closed opaque door leaves are occluders (their centrelines, as
//! `scene::layout::wall_blocks` cuts them); glazing, open doors, lintels and sills are not.
//! For a camera cell (1 m square) rays are cast every half degree from five points of the
//! cell; every chunk a ray crosses before it meets an occluder is potentially visible, and
//! a ray that leaves the floor's grid unblocked sees the outdoor backdrop in its direction.
//! The sets are computed on first use and kept.

use super::builder::ChunkGrid;
use crate::scene::layout::{Block, Part};
use crate::scene::{Scene, Texture};
use std::collections::HashMap;

/// Side of a camera cell, in metres.
pub const CAMERA_CELL_M: f32 = 1.0;
/// Rays cast per sample point.
const RAYS: usize = 720;
/// How much wider than a view's own azimuth range the directions are in which the cell's
/// sample points must see out before the backdrop is drawn: a camera anywhere in the cell
/// stands within 0.45 m of a sample point, so it sees an opening at least 0.9 m away within
/// 30° of the direction that sample point sees it in (asin(0.45 / 0.9)); nearer openings
/// span more than that.
const PARALLAX_MARGIN_RAD: f32 = std::f32::consts::FRAC_PI_6;

/// What can be seen from anywhere in a camera cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Sight {
    /// The potentially visible chunks, as a bit set.
    pub chunks: Vec<u64>,
    /// The ray directions (`RAYS` of them, counter-clockwise from east) in which some sample
    /// point of the cell sees out of the floor, as a bit set.
    outward: Vec<u64>,
}

impl Sight {
    /// Whether the outdoors may be seen by a view spanning azimuths `lo_rad` to `hi_rad`
    /// (counter-clockwise from east, `lo_rad ≤ hi_rad`).
    pub fn sees_out(&self, lo_rad: f32, hi_rad: f32) -> bool {
        let (lo, hi) = (lo_rad - PARALLAX_MARGIN_RAD, hi_rad + PARALLAX_MARGIN_RAD);
        if hi - lo >= std::f32::consts::TAU {
            return self.outward.iter().any(|&w| w != 0);
        }
        let per = std::f32::consts::TAU / RAYS as f32;
        // Rays k whose direction (k + 0.5)·per lies in [lo, hi], modulo a turn.
        let first = (lo / per - 0.5).ceil() as i64;
        let last = (hi / per - 0.5).floor() as i64;
        (first..=last).any(|k| has(&self.outward, k.rem_euclid(RAYS as i64) as u32))
    }
}

/// The potentially visible chunks of every camera cell visited so far.
pub struct Visibility {
    grid: ChunkGrid,
    occluders: Vec<([f32; 2], [f32; 2])>,
    buckets: Vec<Vec<u32>>,
    cache: HashMap<(i32, i32), Sight>,
}

/// Whether chunk `id` is set in bit set `bits`.
pub fn has(bits: &[u64], id: u32) -> bool {
    bits.get(id as usize / 64)
        .is_some_and(|w| w >> (id % 64) & 1 == 1)
}

impl Visibility {
    /// The occluders of `scene` (walls cut into `blocks`) on chunk grid `grid`.
    pub fn new(scene: &Scene, blocks: &[Block], grid: ChunkGrid) -> Visibility {
        let full = scene.ceiling_height_m - 0.01;
        let occluders: Vec<([f32; 2], [f32; 2])> = blocks
            .iter()
            .filter(|b| match b.part {
                Part::Wall { .. } => b.z0_m < 0.01 && b.z1_m >= full.min(2.9),
                Part::DoorLeaf { open: false, .. } => scene
                    .materials
                    .get(&b.material)
                    .is_some_and(|m| m.appearance.texture != Texture::Glass),
                _ => false,
            })
            .map(|b| (b.a, b.b))
            .collect();
        let mut buckets = vec![Vec::new(); grid.len()];
        for (i, (a, b)) in occluders.iter().enumerate() {
            let (lo, hi) = (
                [a[0].min(b[0]), a[1].min(b[1])],
                [a[0].max(b[0]), a[1].max(b[1])],
            );
            let (c0, r0) = grid.cell_of(lo);
            let (c1, r1) = grid.cell_of(hi);
            for r in r0..=r1 {
                for c in c0..=c1 {
                    buckets[(r * grid.cols + c) as usize].push(i as u32);
                }
            }
        }
        Visibility {
            grid,
            occluders,
            buckets,
            cache: HashMap::new(),
        }
    }

    /// What may be seen from anywhere in the camera cell of `p`.
    pub fn sight_from(&mut self, p: [f32; 2]) -> &Sight {
        let key = (
            (p[0] / CAMERA_CELL_M).floor() as i32,
            (p[1] / CAMERA_CELL_M).floor() as i32,
        );
        if !self.cache.contains_key(&key) {
            let sight = self.cast_from(key);
            self.cache.insert(key, sight);
        }
        &self.cache[&key]
    }

    fn cast_from(&self, key: (i32, i32)) -> Sight {
        let mut bits = vec![0u64; self.grid.len().div_ceil(64)];
        let mut outward = vec![0u64; RAYS.div_ceil(64)];
        let c = [
            (key.0 as f32 + 0.5) * CAMERA_CELL_M,
            (key.1 as f32 + 0.5) * CAMERA_CELL_M,
        ];
        let h = 0.45 * CAMERA_CELL_M;
        for o in [
            c,
            [c[0] - h, c[1] - h],
            [c[0] + h, c[1] - h],
            [c[0] + h, c[1] + h],
            [c[0] - h, c[1] + h],
        ] {
            for k in 0..RAYS {
                let a = (k as f32 + 0.5) / RAYS as f32 * std::f32::consts::TAU;
                if self.cast(o, [a.cos(), a.sin()], &mut bits) {
                    outward[k / 64] |= 1 << (k % 64);
                }
            }
        }
        Sight {
            chunks: bits,
            outward,
        }
    }

    /// Marks the chunks along the ray from `o` along unit `d` up to the first occluder;
    /// whether the ray left the grid without meeting one.
    fn cast(&self, o: [f32; 2], d: [f32; 2], bits: &mut [u64]) -> bool {
        let g = &self.grid;
        let (mut c, mut r) = g.cell_of(o);
        let local = [
            (o[0] - g.origin[0]) / g.size_m,
            (o[1] - g.origin[1]) / g.size_m,
        ];
        let step = [
            if d[0] >= 0.0 { 1i64 } else { -1 },
            if d[1] >= 0.0 { 1i64 } else { -1 },
        ];
        let inv = [1.0 / d[0].abs().max(1e-9), 1.0 / d[1].abs().max(1e-9)];
        let frac = [local[0] - local[0].floor(), local[1] - local[1].floor()];
        let mut t_max = [
            if d[0] >= 0.0 { 1.0 - frac[0] } else { frac[0] } * inv[0] * g.size_m,
            if d[1] >= 0.0 { 1.0 - frac[1] } else { frac[1] } * inv[1] * g.size_m,
        ];
        let t_delta = [inv[0] * g.size_m, inv[1] * g.size_m];
        loop {
            let id = r * g.cols + c;
            bits[id as usize / 64] |= 1 << (id % 64);
            let t_exit = t_max[0].min(t_max[1]);
            let blocked = self.buckets[id as usize].iter().any(|&k| {
                let (a, b) = self.occluders[k as usize];
                hit(o, d, a, b).is_some_and(|t| t <= t_exit + 1e-4)
            });
            if blocked {
                return false;
            }
            let axis = if t_max[0] < t_max[1] { 0 } else { 1 };
            t_max[axis] += t_delta[axis];
            if axis == 0 {
                let n = c as i64 + step[0];
                if n < 0 || n >= g.cols as i64 {
                    return true;
                }
                c = n as u32;
            } else {
                let n = r as i64 + step[1];
                if n < 0 || n >= g.rows as i64 {
                    return true;
                }
                r = n as u32;
            }
        }
    }
}

/// Distance along the ray `o + t·d` (t ≥ 0) to segment `a`–`b`, if it meets it.
fn hit(o: [f32; 2], d: [f32; 2], a: [f32; 2], b: [f32; 2]) -> Option<f32> {
    let e = [b[0] - a[0], b[1] - a[1]];
    let den = d[0] * e[1] - d[1] * e[0];
    if den.abs() < 1e-9 {
        return None;
    }
    let w = [a[0] - o[0], a[1] - o[1]];
    let t = (w[0] * e[1] - w[1] * e[0]) / den;
    let s = (w[0] * d[1] - w[1] * d[0]) / den;
    (t >= 0.0 && (-1e-4..=1.0 + 1e-4).contains(&s)).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_meets_a_segment_across_it_and_not_one_behind() {
        assert_eq!(
            hit([0.0, 0.0], [1.0, 0.0], [2.0, -1.0], [2.0, 1.0]),
            Some(2.0)
        );
        assert_eq!(hit([0.0, 0.0], [1.0, 0.0], [-2.0, -1.0], [-2.0, 1.0]), None);
        assert_eq!(hit([0.0, 0.0], [1.0, 0.0], [2.0, 0.5], [2.0, 1.0]), None);
    }

    #[test]
    fn the_outdoors_is_seen_only_in_directions_where_rays_leave_the_floor() {
        // Rays escaping eastwards only (directions 0 and 719 straddle east).
        let mut outward = vec![0u64; RAYS.div_ceil(64)];
        for k in [0usize, 1, 718, 719] {
            outward[k / 64] |= 1 << (k % 64);
        }
        let s = Sight {
            chunks: Vec::new(),
            outward,
        };
        let deg = |d: f32| d.to_radians();
        // Looking east, and looking north with the margin just reaching east.
        assert!(s.sees_out(deg(-30.0), deg(30.0)));
        assert!(s.sees_out(deg(30.5), deg(150.0)));
        assert!(!s.sees_out(deg(31.0), deg(150.0)));
        // Looking north or west.
        assert!(!s.sees_out(deg(61.0), deg(121.0)));
        assert!(!s.sees_out(deg(150.0), deg(210.0)));
        // Across the turn: from 300° to 400° (40°).
        assert!(s.sees_out(deg(300.0), deg(400.0)));
        // All round, if anything escapes.
        assert!(s.sees_out(0.0, deg(360.0)));
        let blind = Sight {
            chunks: Vec::new(),
            outward: vec![0; RAYS.div_ceil(64)],
        };
        assert!(!blind.sees_out(0.0, deg(360.0)));
    }
}
