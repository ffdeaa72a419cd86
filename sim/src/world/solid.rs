//! The solids of the world: what each collider is part of, its shape, and the analytic
//! segment test that radio queries run on it.

use crate::scene::Element;

/// The exact geometry of a solid, in world coordinates (x east, y north, z up, metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolidShape {
    /// An upright box turned by a yaw about the vertical.
    Box {
        /// Centre `[x, y, z]`, in metres.
        centre_m: [f32; 3],
        /// Half extents along the box's own axes (length, width, height), in metres.
        half_m: [f32; 3],
        /// Cosine of the yaw (the box's own x axis is `[cos, sin, 0]`).
        cos_yaw: f32,
        /// Sine of the yaw.
        sin_yaw: f32,
    },
    /// An upright cylinder.
    Cylinder {
        /// Axis position `[x, y]`, in metres.
        centre_m: [f32; 2],
        /// Radius, in metres.
        radius_m: f32,
        /// Bottom, in metres above the floor.
        z0_m: f32,
        /// Top, in metres above the floor.
        z1_m: f32,
    },
}

/// One solid of the world: a static collider plus what the radio needs to know about it.
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    /// What it is part of.
    pub element: Element,
    /// Index into `World::materials`.
    pub material: usize,
    /// The element's own thickness, in metres: across the centreline for wall blocks, door
    /// leaves and glazing; the smallest horizontal size of a furniture box; a cylinder's
    /// diameter.
    pub thickness_m: f32,
    /// Exact geometry.
    pub shape: SolidShape,
}

impl SolidShape {
    /// The part of the segment `a + t·d`, `t` in [0, 1], inside the solid, as `(t0, t1)`;
    /// `None` when the segment misses it or only touches its surface.
    #[inline]
    pub fn clip_segment(&self, a: [f32; 3], d: [f32; 3]) -> Option<(f32, f32)> {
        match *self {
            SolidShape::Box {
                centre_m: c,
                half_m: h,
                cos_yaw,
                sin_yaw,
            } => {
                // Into the box's frame: rotate by −yaw about z.
                let (px, py) = (a[0] - c[0], a[1] - c[1]);
                let p = [
                    cos_yaw * px + sin_yaw * py,
                    -sin_yaw * px + cos_yaw * py,
                    a[2] - c[2],
                ];
                let v = [
                    cos_yaw * d[0] + sin_yaw * d[1],
                    -sin_yaw * d[0] + cos_yaw * d[1],
                    d[2],
                ];
                let mut t0 = 0.0f32;
                let mut t1 = 1.0f32;
                for k in 0..3 {
                    if !slab(p[k], v[k], h[k], &mut t0, &mut t1) {
                        return None;
                    }
                }
                Some((t0, t1))
            }
            SolidShape::Cylinder {
                centre_m: c,
                radius_m: r,
                z0_m,
                z1_m,
            } => {
                let mut t0 = 0.0f32;
                let mut t1 = 1.0f32;
                let half = 0.5 * (z1_m - z0_m);
                if !slab(a[2] - 0.5 * (z0_m + z1_m), d[2], half, &mut t0, &mut t1) {
                    return None;
                }
                let (px, py) = (a[0] - c[0], a[1] - c[1]);
                let qa = d[0] * d[0] + d[1] * d[1];
                let qc = px * px + py * py - r * r;
                if qa <= f32::EPSILON * f32::EPSILON {
                    // Vertical segment: inside the circle or not at all.
                    return (qc < 0.0 && t1 > t0).then_some((t0, t1));
                }
                let qb = px * d[0] + py * d[1];
                let disc = qb * qb - qa * qc;
                if disc <= 0.0 {
                    return None;
                }
                let root = disc.sqrt();
                t0 = t0.max((-qb - root) / qa);
                t1 = t1.min((-qb + root) / qa);
                (t1 > t0).then_some((t0, t1))
            }
        }
    }

    /// Axis-aligned bounds `(min, max)` of the solid, in metres.
    pub fn aabb(&self) -> ([f32; 3], [f32; 3]) {
        match *self {
            SolidShape::Box {
                centre_m: c,
                half_m: h,
                cos_yaw,
                sin_yaw,
            } => {
                let ex = (cos_yaw * h[0]).abs() + (sin_yaw * h[1]).abs();
                let ey = (sin_yaw * h[0]).abs() + (cos_yaw * h[1]).abs();
                (
                    [c[0] - ex, c[1] - ey, c[2] - h[2]],
                    [c[0] + ex, c[1] + ey, c[2] + h[2]],
                )
            }
            SolidShape::Cylinder {
                centre_m: c,
                radius_m: r,
                z0_m,
                z1_m,
            } => ([c[0] - r, c[1] - r, z0_m], [c[0] + r, c[1] + r, z1_m]),
        }
    }

    /// The footprint outline seen from above, counter-clockwise `[x, y]` in metres: the box's
    /// four corners, or the cylinder's circle as a 24-gon.
    pub fn footprint(&self) -> Vec<[f32; 2]> {
        match *self {
            SolidShape::Box {
                centre_m: c,
                half_m: h,
                cos_yaw,
                sin_yaw,
            } => [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]
                .iter()
                .map(|s| {
                    let (lx, ly) = (s[0] * h[0], s[1] * h[1]);
                    [
                        c[0] + cos_yaw * lx - sin_yaw * ly,
                        c[1] + sin_yaw * lx + cos_yaw * ly,
                    ]
                })
                .collect(),
            SolidShape::Cylinder {
                centre_m: c,
                radius_m: r,
                ..
            } => (0..24)
                .map(|i| {
                    let a = i as f32 * std::f32::consts::TAU / 24.0;
                    [c[0] + r * a.cos(), c[1] + r * a.sin()]
                })
                .collect(),
        }
    }
}

/// Clips `[t0, t1]` to the slab `|p + t·v| ≤ h` of one axis; false when nothing is left.
#[inline(always)]
fn slab(p: f32, v: f32, h: f32, t0: &mut f32, t1: &mut f32) -> bool {
    if v.abs() < 1e-12 {
        return p.abs() < h;
    }
    let inv = 1.0 / v;
    let (mut near, mut far) = ((-h - p) * inv, (h - p) * inv);
    if near > far {
        std::mem::swap(&mut near, &mut far);
    }
    *t0 = t0.max(near);
    *t1 = t1.min(far);
    *t1 > *t0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box(yaw_deg: f32) -> SolidShape {
        let yaw = yaw_deg.to_radians();
        SolidShape::Box {
            centre_m: [0.0, 0.0, 1.0],
            half_m: [2.0, 0.1, 1.0],
            cos_yaw: yaw.cos(),
            sin_yaw: yaw.sin(),
        }
    }

    #[test]
    fn a_segment_through_a_turned_box_is_clipped_to_its_thickness() {
        // A 4 m × 0.2 m wall turned 90°: it now runs along y, 0.2 m thick in x.
        let b = unit_box(90.0);
        let (t0, t1) = b.clip_segment([-5.0, 0.5, 1.0], [10.0, 0.0, 0.0]).unwrap();
        assert!(((t1 - t0) * 10.0 - 0.2).abs() < 1e-5, "{t0} {t1}");
        assert!((t0 * 10.0 - 4.9).abs() < 1e-5);
        // Beyond its 2 m half length it is missed.
        assert!(b.clip_segment([-5.0, 2.5, 1.0], [10.0, 0.0, 0.0]).is_none());
        // Above its 2 m height too.
        assert!(b.clip_segment([-5.0, 0.5, 2.5], [10.0, 0.0, 0.0]).is_none());
    }

    #[test]
    fn a_slanted_segment_through_a_cylinder_gets_its_chord() {
        let c = SolidShape::Cylinder {
            centre_m: [0.0, 0.0],
            radius_m: 0.5,
            z0_m: 0.0,
            z1_m: 1.0,
        };
        // Horizontal through the axis at z = 0.5: chord is the diameter.
        let (t0, t1) = c.clip_segment([-2.0, 0.0, 0.5], [4.0, 0.0, 0.0]).unwrap();
        assert!(((t1 - t0) * 4.0 - 1.0).abs() < 1e-5);
        // Offset by 0.3 m: chord 2·√(0.25 − 0.09) = 0.8 m.
        let (t0, t1) = c.clip_segment([-2.0, 0.3, 0.5], [4.0, 0.0, 0.0]).unwrap();
        assert!(((t1 - t0) * 4.0 - 0.8).abs() < 1e-5);
        // A segment ending inside stops at its end.
        let (t0, t1) = c.clip_segment([-2.0, 0.0, 0.5], [2.0, 0.0, 0.0]).unwrap();
        assert!((t1 - 1.0).abs() < 1e-6 && (t0 - 0.75).abs() < 1e-6);
        // Over the top: missed.
        assert!(c.clip_segment([-2.0, 0.0, 1.5], [4.0, 0.0, 0.0]).is_none());
    }
}
