//! Primitive solids on the mesh builder: upright boxes and prisms (cylinders), with
//! world-mapped or face-mapped texture coordinates.

use super::builder::{Look, MeshBuilder, Pass};
use crate::camera::math::{add, scale, Vec3};

/// A face of an upright box, in its own frame (before its yaw).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    /// Facing local +x.
    PosX,
    /// Facing local −x.
    NegX,
    /// Facing local +y.
    PosY,
    /// Facing local −y.
    NegY,
    /// Facing up.
    Top,
    /// Facing down.
    Bottom,
}

impl Face {
    /// All six faces.
    pub const ALL: [Face; 6] = [
        Face::PosX,
        Face::NegX,
        Face::PosY,
        Face::NegY,
        Face::Top,
        Face::Bottom,
    ];
    /// The four side faces.
    pub const SIDES: [Face; 4] = [Face::PosX, Face::NegX, Face::PosY, Face::NegY];
}

/// How texture coordinates are laid on a face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Uv {
    /// From world position, this many texture tiles per metre (textures continue across
    /// neighbouring faces and blocks).
    World(f32),
    /// The face spans `[0, u_max] × [0, v_max]`, u left to right seen from the front,
    /// v top to bottom.
    Face(f32, f32),
}

/// An upright box: footprint centre, yaw, half extents along its local axes, bottom and top.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UprightBox {
    /// Footprint centre `[x, y]`, metres.
    pub centre: [f32; 2],
    /// Rotation about the vertical, counter-clockwise, radians.
    pub yaw_rad: f32,
    /// Half width along local x and half depth along local y, metres.
    pub half_m: [f32; 2],
    /// Bottom, metres above the floor.
    pub z0_m: f32,
    /// Top, metres above the floor.
    pub z1_m: f32,
}

impl UprightBox {
    /// The box between centreline points `a` and `b`, `thickness_m` across, `z0`–`z1`.
    pub fn along(a: [f32; 2], b: [f32; 2], thickness_m: f32, z0_m: f32, z1_m: f32) -> UprightBox {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        UprightBox {
            centre: [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0],
            yaw_rad: dy.atan2(dx),
            half_m: [(dx * dx + dy * dy).sqrt() / 2.0, thickness_m / 2.0],
            z0_m,
            z1_m,
        }
    }

    /// Local unit axes in world: (x axis, y axis).
    pub fn axes(&self) -> ([f32; 2], [f32; 2]) {
        let (s, c) = self.yaw_rad.sin_cos();
        ([c, s], [-s, c])
    }

    /// World outward normal of a side face.
    pub fn normal(&self, face: Face) -> Vec3 {
        let (ax, ay) = self.axes();
        match face {
            Face::PosX => [ax[0], ax[1], 0.0],
            Face::NegX => [-ax[0], -ax[1], 0.0],
            Face::PosY => [ay[0], ay[1], 0.0],
            Face::NegY => [-ay[0], -ay[1], 0.0],
            Face::Top => [0.0, 0.0, 1.0],
            Face::Bottom => [0.0, 0.0, -1.0],
        }
    }

    /// Width of a face seen from the front, metres.
    pub fn face_width_m(&self, face: Face) -> f32 {
        match face {
            Face::PosX | Face::NegX => 2.0 * self.half_m[1],
            _ => 2.0 * self.half_m[0],
        }
    }

    /// Adds the faces `faces` with the look and texture mapping `style(face)` gives.
    pub fn add(
        &self,
        b: &mut MeshBuilder,
        pass: Pass,
        faces: &[Face],
        cell_m: f32,
        style: impl Fn(Face) -> (Look, Uv),
    ) {
        let (ax, ay) = self.axes();
        let c = self.centre;
        let corner = |sx: f32, sy: f32, z: f32| -> Vec3 {
            [
                c[0] + ax[0] * self.half_m[0] * sx + ay[0] * self.half_m[1] * sy,
                c[1] + ax[1] * self.half_m[0] * sx + ay[1] * self.half_m[1] * sy,
                z,
            ]
        };
        let (z0, z1) = (self.z0_m, self.z1_m);
        for &face in faces {
            // Corners counter-clockwise seen from outside: bottom-left, bottom-right,
            // top-right, top-left (for the top, "bottom" is local −y; for the bottom, +y).
            let q = match face {
                Face::PosX => [
                    corner(1.0, -1.0, z0),
                    corner(1.0, 1.0, z0),
                    corner(1.0, 1.0, z1),
                    corner(1.0, -1.0, z1),
                ],
                Face::NegX => [
                    corner(-1.0, 1.0, z0),
                    corner(-1.0, -1.0, z0),
                    corner(-1.0, -1.0, z1),
                    corner(-1.0, 1.0, z1),
                ],
                Face::PosY => [
                    corner(1.0, 1.0, z0),
                    corner(-1.0, 1.0, z0),
                    corner(-1.0, 1.0, z1),
                    corner(1.0, 1.0, z1),
                ],
                Face::NegY => [
                    corner(-1.0, -1.0, z0),
                    corner(1.0, -1.0, z0),
                    corner(1.0, -1.0, z1),
                    corner(-1.0, -1.0, z1),
                ],
                Face::Top => [
                    corner(-1.0, -1.0, z1),
                    corner(1.0, -1.0, z1),
                    corner(1.0, 1.0, z1),
                    corner(-1.0, 1.0, z1),
                ],
                Face::Bottom => [
                    corner(-1.0, 1.0, z0),
                    corner(1.0, 1.0, z0),
                    corner(1.0, -1.0, z0),
                    corner(-1.0, -1.0, z0),
                ],
            };
            let (look, uv) = style(face);
            let uvs = face_uv(q, face, uv);
            b.quad(pass, q, uvs, &look, cell_m);
        }
    }
}

/// Texture coordinates of quad `q` of `face`.
fn face_uv(q: [Vec3; 4], face: Face, uv: Uv) -> [[f32; 2]; 4] {
    match uv {
        Uv::Face(u, v) => [[0.0, v], [u, v], [u, 0.0], [0.0, 0.0]],
        Uv::World(k) => match face {
            Face::Top | Face::Bottom => q.map(|p| [p[0] * k, p[1] * k]),
            _ => {
                // Along the face's horizontal, left to right seen from the front.
                let e = [q[1][0] - q[0][0], q[1][1] - q[0][1]];
                let l = (e[0] * e[0] + e[1] * e[1]).sqrt().max(1e-6);
                let r = [e[0] / l, e[1] / l];
                q.map(|p| [(p[0] * r[0] + p[1] * r[1]) * k, -p[2] * k])
            }
        },
    }
}

/// Adds an upright prism of `sides` sides (a cylinder when many) around `centre`, radii
/// `rx`, `ry` along the local axes of yaw `yaw_rad`, from `z0` to `z1`, with caps as asked.
#[allow(clippy::too_many_arguments)]
pub fn add_prism(
    b: &mut MeshBuilder,
    centre: [f32; 2],
    yaw_rad: f32,
    rx: f32,
    ry: f32,
    z0: f32,
    z1: f32,
    sides: usize,
    top: bool,
    bottom: bool,
    look: &Look,
    uv_per_m: f32,
) {
    let (s, c) = yaw_rad.sin_cos();
    let ring: Vec<[f32; 2]> = (0..sides)
        .map(|i| {
            let a = i as f32 / sides as f32 * std::f32::consts::TAU;
            let (lx, ly) = (a.cos() * rx, a.sin() * ry);
            [centre[0] + lx * c - ly * s, centre[1] + lx * s + ly * c]
        })
        .collect();
    let perimeter = 2.0 * std::f32::consts::PI * ((rx + ry) / 2.0);
    for i in 0..sides {
        let (p, q) = (ring[i], ring[(i + 1) % sides]);
        let u0 = i as f32 / sides as f32 * perimeter * uv_per_m;
        let u1 = (i + 1) as f32 / sides as f32 * perimeter * uv_per_m;
        let quad = [
            [p[0], p[1], z0],
            [q[0], q[1], z0],
            [q[0], q[1], z1],
            [p[0], p[1], z1],
        ];
        b.quad(
            Pass::Opaque,
            quad,
            [
                [u0, -z0 * uv_per_m],
                [u1, -z0 * uv_per_m],
                [u1, -z1 * uv_per_m],
                [u0, -z1 * uv_per_m],
            ],
            look,
            10.0,
        );
    }
    let cap = |b: &mut MeshBuilder, z: f32, up: bool| {
        let points: Vec<Vec3> = ring.iter().map(|p| [p[0], p[1], z]).collect();
        let tris: Vec<[usize; 3]> = (1..sides - 1)
            .map(|i| if up { [0, i, i + 1] } else { [0, i + 1, i] })
            .collect();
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
    };
    if top {
        cap(b, z1, true);
    }
    if bottom {
        cap(b, z0, false);
    }
}

/// Adds a low-polygon ellipsoid (`rings` × `segments`) centred at `c` with radii `r`.
pub fn add_ellipsoid(
    b: &mut MeshBuilder,
    c: Vec3,
    r: Vec3,
    rings: usize,
    segments: usize,
    look: &Look,
) {
    let point = |i: usize, j: usize| -> Vec3 {
        let th = i as f32 / rings as f32 * std::f32::consts::PI;
        let ph = j as f32 / segments as f32 * std::f32::consts::TAU;
        add(
            c,
            [
                r[0] * th.sin() * ph.cos(),
                r[1] * th.sin() * ph.sin(),
                r[2] * th.cos(),
            ],
        )
    };
    for i in 0..rings {
        for j in 0..segments {
            let (p00, p01, p10, p11) = (
                point(i, j),
                point(i, j + 1),
                point(i + 1, j),
                point(i + 1, j + 1),
            );
            // Counter-clockwise seen from outside: down the meridian, then east.
            let q = [p10, p11, p01, p00];
            b.quad(
                Pass::Opaque,
                q,
                [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]],
                look,
                10.0,
            );
        }
    }
    let _ = scale;
}
