//! Room signs beside doors, exit signs over exterior doors, and posters: flat plates on wall
//! faces that make places recognizable.

use super::builder::{Look, MeshBuilder, Pass};
use super::structure::{door_lintel, Ctx, FRAME_W_M};
use crate::camera::math::Vec3;
use crate::camera::texture::{EXIT_SIZE_M, SIGN_SIZE_M};
use crate::geometry::point_in_polygon;
use crate::scene::Poster;

/// Height of a room sign's centre above the floor, in metres (about eye level, as
/// accessibility guidance asks: 1.4–1.7 m).
const SIGN_CENTRE_M: f32 = 1.55;

/// A plate of `size` on a wall face: centre `c`, facing `n` (horizontal unit), `uv_v` the
/// design's height as a fraction of its texture.
fn plate(b: &mut MeshBuilder, c: Vec3, n: [f32; 2], size: [f32; 2], look: &Look, uv_v: f32) {
    let r = [-n[1], n[0]];
    let (hw, hh) = (size[0] / 2.0, size[1] / 2.0);
    let p = |s: f32, z: f32| [c[0] + r[0] * s, c[1] + r[1] * s, c[2] + z];
    let q = [p(-hw, -hh), p(hw, -hh), p(hw, hh), p(-hw, hh)];
    b.quad(
        Pass::Opaque,
        q,
        [[0.0, uv_v], [1.0, uv_v], [1.0, 0.0], [0.0, 0.0]],
        look,
        10.0,
    );
}

/// The index of the room containing `p`.
fn room_index(ctx: &Ctx, p: [f32; 2]) -> Option<usize> {
    ctx.scene
        .rooms
        .iter()
        .position(|r| point_in_polygon(p, &r.polygon))
}

/// Room signs beside every door of a room with a sign (on the face away from the room), and
/// exit signs above exterior doors (on the face inside).
pub fn add_door_signs(ctx: &Ctx, b: &mut MeshBuilder) {
    for (di, door) in ctx.scene.doors.iter().enumerate() {
        let Some(lintel) = door_lintel(ctx, di) else {
            continue;
        };
        let len = lintel.length_m().max(1e-3);
        let dir = [
            (lintel.b[0] - lintel.a[0]) / len,
            (lintel.b[1] - lintel.a[1]) / len,
        ];
        let left = [-dir[1], dir[0]];
        let half_t = lintel.thickness_m / 2.0;
        let mid = [
            (lintel.a[0] + lintel.b[0]) / 2.0,
            (lintel.a[1] + lintel.b[1]) / 2.0,
        ];
        let side_room = |s: f32| {
            room_index(
                ctx,
                [
                    mid[0] + left[0] * s * (half_t + 0.35),
                    mid[1] + left[1] * s * (half_t + 0.35),
                ],
            )
        };
        let rooms = [side_room(1.0), side_room(-1.0)];
        for (k, s) in [1.0f32, -1.0].into_iter().enumerate() {
            // The sign of the room on side `s` hangs on the other side's face.
            let (own, other) = (rooms[k], rooms[1 - k]);
            let Some(r) = own else { continue };
            if other == own {
                continue;
            }
            let Some(text) = &ctx.scene.rooms[r].sign else {
                continue;
            };
            let Some(&layer) = ctx.tex.signs.get(text) else {
                continue;
            };
            let n = [-left[0] * s, -left[1] * s];
            let along = len / 2.0 + FRAME_W_M + 0.06 + SIGN_SIZE_M[0] / 2.0;
            let off = half_t + 0.012;
            let c = [
                mid[0] + dir[0] * along + n[0] * off,
                mid[1] + dir[1] * along + n[1] * off,
                SIGN_CENTRE_M,
            ];
            plate(
                b,
                c,
                n,
                SIGN_SIZE_M,
                &Look::layer(layer),
                SIGN_SIZE_M[1] / SIGN_SIZE_M[0],
            );
        }
        if door.exterior {
            let z = lintel.z0_m + FRAME_W_M + 0.05 + EXIT_SIZE_M[1] / 2.0;
            if z + EXIT_SIZE_M[1] / 2.0 > lintel.z1_m {
                continue;
            }
            for (k, s) in [1.0f32, -1.0].into_iter().enumerate() {
                if rooms[k].is_none() {
                    continue;
                }
                let n = [left[0] * s, left[1] * s];
                let off = half_t + 0.012;
                let c = [mid[0] + n[0] * off, mid[1] + n[1] * off, z];
                let mut look = Look::layer(ctx.tex.exit_sign);
                look.emit_always = 1.5;
                plate(b, c, n, EXIT_SIZE_M, &look, EXIT_SIZE_M[1] / EXIT_SIZE_M[0]);
            }
        }
    }
}

/// Every poster, each on its own texture layer.
pub fn add_posters(ctx: &Ctx, b: &mut MeshBuilder, posters: &[Poster]) {
    for (i, p) in posters.iter().enumerate() {
        let a = p.facing_deg.to_radians();
        let n = [a.cos(), a.sin()];
        let c = [
            p.at[0] + n[0] * 0.01,
            p.at[1] + n[1] * 0.01,
            p.centre_height_m,
        ];
        plate(b, c, n, p.size_m, &Look::layer(ctx.tex.posters[i]), 1.0);
    }
}
