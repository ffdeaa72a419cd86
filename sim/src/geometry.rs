//! Plane geometry on the floor: polygons and segments, in metres.

/// Whether `p` lies inside the simple polygon `poly` (even-odd rule; either winding).
pub fn point_in_polygon(p: [f32; 2], poly: &[[f32; 2]]) -> bool {
    let mut inside = false;
    let n = poly.len();
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Signed area of a polygon, in square metres (positive when counter-clockwise).
pub fn polygon_signed_area(poly: &[[f32; 2]]) -> f32 {
    let n = poly.len();
    let mut twice = 0.0f64;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        twice += a[0] as f64 * b[1] as f64 - b[0] as f64 * a[1] as f64;
    }
    (twice / 2.0) as f32
}

/// Axis-aligned bounding box of points: `([min_x, min_y], [max_x, max_y])`.
pub fn bounds(points: &[[f32; 2]]) -> ([f32; 2], [f32; 2]) {
    let mut lo = [f32::INFINITY; 2];
    let mut hi = [f32::NEG_INFINITY; 2];
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// Distance from `p` to the segment `a`–`b`, and the segment parameter `t` in [0, 1] of the
/// closest point.
pub fn point_segment_distance(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> (f32, f32) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (cx, cy) = (a[0] + t * dx, a[1] + t * dy);
    (((p[0] - cx).powi(2) + (p[1] - cy).powi(2)).sqrt(), t)
}

/// Euclidean distance between two floor points, in metres.
pub fn distance(a: [f32; 2], b: [f32; 2]) -> f32 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Orientation of `c` relative to the line `a`→`b`: positive to the left, negative to the
/// right, zero on it (twice the signed area of the triangle, in square metres; f64 so that
/// f32 coordinates give exact signs).
fn orient(a: [f32; 2], b: [f32; 2], c: [f32; 2]) -> f64 {
    let (ax, ay) = (a[0] as f64, a[1] as f64);
    (b[0] as f64 - ax) * (c[1] as f64 - ay) - (b[1] as f64 - ay) * (c[0] as f64 - ax)
}

/// Whether `c`, known to lie on the line `a`–`b`, lies within the segment's box.
fn within(a: [f32; 2], b: [f32; 2], c: [f32; 2]) -> bool {
    c[0] >= a[0].min(b[0])
        && c[0] <= a[0].max(b[0])
        && c[1] >= a[1].min(b[1])
        && c[1] <= a[1].max(b[1])
}

/// Whether the segments `p1`–`p2` and `q1`–`q2` share a point (touching counts).
pub fn segments_intersect(p1: [f32; 2], p2: [f32; 2], q1: [f32; 2], q2: [f32; 2]) -> bool {
    let (d1, d2) = (orient(q1, q2, p1), orient(q1, q2, p2));
    let (d3, d4) = (orient(p1, p2, q1), orient(p1, p2, q2));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && within(q1, q2, p1))
        || (d2 == 0.0 && within(q1, q2, p2))
        || (d3 == 0.0 && within(p1, p2, q1))
        || (d4 == 0.0 && within(p1, p2, q2))
}

/// The first pair of edges `(i, j)`, `i < j`, of `poly` that cross or touch where a simple
/// polygon's edges may not: anywhere for edges that are not neighbours, beyond their shared
/// vertex for neighbours (an edge that doubles back on the one before). Edge `i` runs from
/// vertex `i` to vertex `i + 1` (the last back to the first). `None`: the polygon is simple.
pub fn self_intersection(poly: &[[f32; 2]]) -> Option<(usize, usize)> {
    let n = poly.len();
    let edge = |i: usize| (poly[i], poly[(i + 1) % n]);
    for i in 0..n {
        let (a, b) = edge(i);
        for j in i + 1..n {
            let (c, d) = edge(j);
            let neighbours = j == i + 1 || (i == 0 && j == n - 1);
            if !neighbours {
                if segments_intersect(a, b, c, d) {
                    return Some((i, j));
                }
                continue;
            }
            // Neighbours share one vertex; they may not overlap beyond it (a spike), which
            // happens only when they are collinear and the far end of one lies on the other.
            let (shared, far_i, far_j) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
            let collinear = orient(far_i, shared, far_j) == 0.0;
            let back = (far_i[0] - shared[0]) as f64 * (far_j[0] - shared[0]) as f64
                + (far_i[1] - shared[1]) as f64 * (far_j[1] - shared[1]) as f64
                > 0.0;
            if collinear && back {
                return Some((i, j));
            }
        }
    }
    None
}

/// Distance from `p` to the boundary of `poly`, in metres.
pub fn distance_to_boundary(p: [f32; 2], poly: &[[f32; 2]]) -> f32 {
    let n = poly.len();
    (0..n)
        .map(|i| point_segment_distance(p, poly[i], poly[(i + 1) % n]).0)
        .fold(f32::INFINITY, f32::min)
}

/// Whether `p` lies inside `poly` or within `tolerance_m` of its boundary.
pub fn inside_or_on(p: [f32; 2], poly: &[[f32; 2]], tolerance_m: f32) -> bool {
    point_in_polygon(p, poly) || distance_to_boundary(p, poly) <= tolerance_m
}

/// A rectangle on the floor, turned by its axis: a box's footprint, a wall block's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Centre `[x, y]`, in metres.
    pub centre: [f32; 2],
    /// Half the size along the rectangle's own x and y axes, in metres.
    pub half_m: [f32; 2],
    /// Unit vector of the rectangle's own x axis.
    pub axis: [f32; 2],
}

impl Rect {
    /// The footprint of a wall segment `a`–`b` of `thickness_m`.
    pub fn of_segment(a: [f32; 2], b: [f32; 2], thickness_m: f32) -> Rect {
        let len = distance(a, b).max(f32::MIN_POSITIVE);
        Rect {
            centre: [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0],
            half_m: [len / 2.0, thickness_m / 2.0],
            axis: [(b[0] - a[0]) / len, (b[1] - a[1]) / len],
        }
    }

    /// The four corners, counter-clockwise.
    pub fn corners(&self) -> [[f32; 2]; 4] {
        let (u, v) = (self.axis, [-self.axis[1], self.axis[0]]);
        let at = |su: f32, sv: f32| {
            [
                self.centre[0] + u[0] * su * self.half_m[0] + v[0] * sv * self.half_m[1],
                self.centre[1] + u[1] * su * self.half_m[0] + v[1] * sv * self.half_m[1],
            ]
        };
        [at(-1.0, -1.0), at(1.0, -1.0), at(1.0, 1.0), at(-1.0, 1.0)]
    }

    /// Half the rectangle's extent along the unit vector `dir`, in metres.
    fn reach(&self, dir: [f32; 2]) -> f32 {
        let v = [-self.axis[1], self.axis[0]];
        self.half_m[0] * (self.axis[0] * dir[0] + self.axis[1] * dir[1]).abs()
            + self.half_m[1] * (v[0] * dir[0] + v[1] * dir[1]).abs()
    }

    /// Whether `self` and `other` overlap by more than `margin_m` (touching does not count).
    pub fn overlaps(&self, other: &Rect, margin_m: f32) -> bool {
        let d = [
            other.centre[0] - self.centre[0],
            other.centre[1] - self.centre[1],
        ];
        let axes = [
            self.axis,
            [-self.axis[1], self.axis[0]],
            other.axis,
            [-other.axis[1], other.axis[0]],
        ];
        axes.iter().all(|&n| {
            let gap = (d[0] * n[0] + d[1] * n[1]).abs();
            self.reach(n) + other.reach(n) - gap > margin_m
        })
    }

    /// Whether the disc of `radius_m` about `c` overlaps `self` by more than `margin_m`.
    pub fn overlaps_disc(&self, c: [f32; 2], radius_m: f32, margin_m: f32) -> bool {
        let d = [c[0] - self.centre[0], c[1] - self.centre[1]];
        let v = [-self.axis[1], self.axis[0]];
        let local = [
            d[0] * self.axis[0] + d[1] * self.axis[1],
            d[0] * v[0] + d[1] * v[1],
        ];
        let out = [
            (local[0].abs() - self.half_m[0]).max(0.0),
            (local[1].abs() - self.half_m[1]).max(0.0),
        ];
        if out == [0.0, 0.0] {
            return true;
        }
        out[0].hypot(out[1]) < radius_m - margin_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_in_l_shaped_polygon() {
        let l = [
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [0.0, 3.0],
        ];
        assert!(point_in_polygon([0.5, 2.5], &l));
        assert!(point_in_polygon([3.5, 0.5], &l));
        assert!(!point_in_polygon([3.0, 2.0], &l));
        assert!((polygon_signed_area(&l) - 6.0).abs() < 1e-6);
    }

    #[test]
    fn distance_to_segment_clamps_to_its_ends() {
        let (d, t) = point_segment_distance([3.0, 4.0], [0.0, 0.0], [0.0, 1.0]);
        assert!((d - (9.0f32 + 9.0).sqrt()).abs() < 1e-5);
        assert_eq!(t, 1.0);
        let (d, _) = point_segment_distance([1.0, 0.5], [0.0, 0.0], [0.0, 1.0]);
        assert!((d - 1.0).abs() < 1e-6);
    }

    #[test]
    fn a_bow_tie_crosses_itself_and_a_rectangle_does_not() {
        let square = [[0.0, 0.0], [10.0, 0.0], [10.0, 6.0], [0.0, 6.0]];
        assert_eq!(self_intersection(&square), None);
        let bow = [[0.0, 0.0], [10.0, 6.0], [10.0, 0.0], [0.0, 6.0]];
        assert_eq!(self_intersection(&bow), Some((0, 2)));
        // Collinear points in a row are fine; an edge doubling back is not.
        let straight = [[0.0, 0.0], [5.0, 0.0], [10.0, 0.0], [10.0, 6.0], [0.0, 6.0]];
        assert_eq!(self_intersection(&straight), None);
        let spike = [[0.0, 0.0], [10.0, 0.0], [4.0, 0.0], [4.0, 6.0], [0.0, 6.0]];
        assert_eq!(self_intersection(&spike), Some((0, 1)));
    }

    #[test]
    fn rectangles_overlap_only_beyond_the_margin() {
        let a = Rect::of_segment([0.0, 0.0], [4.0, 0.0], 0.2);
        let touching = Rect {
            centre: [2.0, 0.6],
            half_m: [0.5, 0.5],
            axis: [1.0, 0.0],
        };
        assert!(!a.overlaps(&touching, 0.01));
        let into = Rect {
            centre: [2.0, 0.5],
            ..touching
        };
        assert!(into.overlaps(&a, 0.01) && a.overlaps(&into, 0.01));
        let turned = Rect {
            centre: [2.0, 0.8],
            half_m: [0.5, 0.5],
            axis: [
                std::f32::consts::FRAC_1_SQRT_2,
                std::f32::consts::FRAC_1_SQRT_2,
            ],
        };
        // The diamond reaches down to 0.8 − 0.707 = 0.093 m, inside the 0.1 m half thickness.
        assert!(!a.overlaps(&turned, 0.01));
        assert!(a.overlaps_disc([2.0, 0.3], 0.25, 0.01));
        assert!(!a.overlaps_disc([2.0, 0.35], 0.25, 0.01));
    }
}
