//! Floors and ceilings: each room's outline cut along a square grid (so lighting baked per
//! vertex varies across the room), each piece triangulated.

use super::builder::{Look, MeshBuilder, Pass};
use crate::camera::math::Vec3;
use crate::geometry::{bounds, point_in_polygon, polygon_signed_area};

/// Side of a floor and ceiling cell, in metres.
pub const CELL_M: f32 = 1.0;

/// `poly` clipped to the axis-aligned rectangle `lo`–`hi` (Sutherland–Hodgman).
pub fn clip_to_rect(poly: &[[f32; 2]], lo: [f32; 2], hi: [f32; 2]) -> Vec<[f32; 2]> {
    let mut out: Vec<[f32; 2]> = poly.to_vec();
    // Each edge: axis, bound, keep side (true: keep ≥ bound).
    for (axis, bound, keep_above) in [
        (0, lo[0], true),
        (0, hi[0], false),
        (1, lo[1], true),
        (1, hi[1], false),
    ] {
        let input = std::mem::take(&mut out);
        let n = input.len();
        let inside = |p: [f32; 2]| {
            if keep_above {
                p[axis] >= bound
            } else {
                p[axis] <= bound
            }
        };
        for i in 0..n {
            let (cur, prev) = (input[i], input[(i + n - 1) % n]);
            let cross_at = |a: [f32; 2], b: [f32; 2]| {
                let t = (bound - a[axis]) / (b[axis] - a[axis]);
                [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
            };
            match (inside(prev), inside(cur)) {
                (true, true) => out.push(cur),
                (true, false) => out.push(cross_at(prev, cur)),
                (false, true) => {
                    out.push(cross_at(prev, cur));
                    out.push(cur);
                }
                (false, false) => {}
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out.dedup_by(|a, b| (a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6);
    out
}

/// Triangles of the simple polygon `poly` (ear clipping), counter-clockwise.
pub fn triangulate(poly: &[[f32; 2]]) -> Vec<[usize; 3]> {
    let n = poly.len();
    if n < 3 {
        return Vec::new();
    }
    let mut idx: Vec<usize> = (0..n).collect();
    if polygon_signed_area(poly) < 0.0 {
        idx.reverse();
    }
    let cross = |a: [f32; 2], b: [f32; 2], c: [f32; 2]| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let mut out = Vec::new();
    let mut guard = 0;
    while idx.len() > 3 && guard < 10 * n {
        guard += 1;
        let m = idx.len();
        let mut clipped = false;
        for i in 0..m {
            let (ia, ib, ic) = (idx[(i + m - 1) % m], idx[i], idx[(i + 1) % m]);
            let (a, b, c) = (poly[ia], poly[ib], poly[ic]);
            if cross(a, b, c) <= 1e-9 {
                continue;
            }
            let blocked = idx.iter().any(|&j| {
                j != ia && j != ib && j != ic && {
                    let p = poly[j];
                    cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
                }
            });
            if !blocked {
                out.push([ia, ib, ic]);
                idx.remove(i);
                clipped = true;
                break;
            }
        }
        if !clipped {
            // Degenerate remainder (collinear points): drop the flattest vertex.
            idx.remove(0);
        }
    }
    if idx.len() == 3 && cross(poly[idx[0]], poly[idx[1]], poly[idx[2]]) > 1e-9 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

/// Adds the horizontal surface of `poly` at height `z_m` cut into cells of `cell_m`, facing up
/// (floors) or down (ceilings), with world-mapped texture coordinates `uv_per_m`.
pub fn add_surface(
    b: &mut MeshBuilder,
    poly: &[[f32; 2]],
    z_m: f32,
    up: bool,
    look: &Look,
    uv_per_m: f32,
    cell_m: f32,
) {
    let (lo, hi) = bounds(poly);
    // Cells on a world grid (a multiple of the cell from the origin): they tile the chunks.
    let lo = [
        (lo[0] / cell_m).floor() * cell_m,
        (lo[1] / cell_m).floor() * cell_m,
    ];
    let nx = ((hi[0] - lo[0]) / cell_m).ceil().max(1.0) as usize;
    let ny = ((hi[1] - lo[1]) / cell_m).ceil().max(1.0) as usize;
    for j in 0..ny {
        for i in 0..nx {
            let c0 = [lo[0] + i as f32 * cell_m, lo[1] + j as f32 * cell_m];
            let c1 = [(c0[0] + cell_m).min(hi[0]), (c0[1] + cell_m).min(hi[1])];
            let centre = [(c0[0] + c1[0]) / 2.0, (c0[1] + c1[1]) / 2.0];
            let whole = [c0, [c1[0], c0[1]], c1, [c0[0], c1[1]]]
                .iter()
                .all(|&p| point_in_polygon_or_edge(p, poly))
                && point_in_polygon(centre, poly);
            let piece = if whole {
                vec![c0, [c1[0], c0[1]], c1, [c0[0], c1[1]]]
            } else {
                clip_to_rect(poly, c0, c1)
            };
            if piece.len() < 3 || polygon_signed_area(&piece).abs() < 1e-4 {
                continue;
            }
            let mut tris = triangulate(&piece);
            let points: Vec<Vec3> = piece.iter().map(|p| [p[0], p[1], z_m]).collect();
            if !up {
                for t in &mut tris {
                    t.swap(1, 2);
                }
            }
            let n = if up {
                [0.0, 0.0, 1.0]
            } else {
                [0.0, 0.0, -1.0]
            };
            b.triangles(
                Pass::Opaque,
                &points,
                &tris,
                n,
                |p| [p[0] * uv_per_m, p[1] * uv_per_m],
                look,
            );
        }
    }
}

/// Whether `p` is inside `poly` or within a millimetre of it (cell corners on the outline).
fn point_in_polygon_or_edge(p: [f32; 2], poly: &[[f32; 2]]) -> bool {
    if point_in_polygon(p, poly) {
        return true;
    }
    let n = poly.len();
    (0..n).any(|i| crate::geometry::point_segment_distance(p, poly[i], poly[(i + 1) % n]).0 < 1e-3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_l_shaped_room_is_cut_and_triangulated_without_losing_area() {
        let l = [
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [0.0, 3.0],
        ];
        let tris = triangulate(&l);
        assert_eq!(tris.len(), 4);
        let area: f32 = tris
            .iter()
            .map(|t| polygon_signed_area(&[l[t[0]], l[t[1]], l[t[2]]]))
            .sum();
        assert!((area - 6.0).abs() < 1e-5, "{area}");
        let piece = clip_to_rect(&l, [0.5, 0.5], [1.5, 1.5]);
        assert!((polygon_signed_area(&piece).abs() - 0.75).abs() < 1e-5);
    }
}
