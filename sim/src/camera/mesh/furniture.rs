//! Furniture as recognizable shapes: desks and tables on legs, chairs with backs, shelves of
//! books, locker banks, vending machines, boards, sofas, plants, bins, stairs. The scene's
//! box or cylinder is the piece's envelope (what the robot collides with).

use super::builder::{Look, MeshBuilder, Pass};
use super::shapes::{add_ellipsoid, add_prism, Face, UprightBox, Uv};
use super::structure::{Ctx, MatLook, FURNITURE_CELL_M};
use crate::camera::texture::texels::linear_rgb;
use crate::camera::texture::{BOOK_VARIANTS, NOTICE_VARIANTS};
use crate::geometry::point_segment_distance;
use crate::scene::layout::Part;
use crate::scene::{Furniture, FurnitureKind, Shape};

/// Width of one locker door, in metres (300 mm, the common locker module).
const LOCKER_DOOR_M: f32 = 0.3;
/// Height of one bookshelf in the book texture, in metres.
const BOOK_SHELF_M: f32 = 0.36;
/// Colour of steel legs and frames, sRGB.
const STEEL_RGB: [u8; 3] = [0x55, 0x57, 0x5c];

/// Adds every piece of `furniture`.
pub fn add_furniture(ctx: &Ctx, b: &mut MeshBuilder, furniture: &[Furniture]) {
    let mut serial = 0u32;
    for f in furniture {
        let Some(shape) = f.geometry() else { continue };
        let m = ctx.material(&f.material);
        for at in f.centres() {
            serial += 1;
            let yaw = f.yaw_deg.to_radians();
            match shape {
                Shape::Box { size_m } => {
                    let bx = UprightBox {
                        centre: at,
                        yaw_rad: yaw,
                        half_m: [size_m[0] / 2.0, size_m[1] / 2.0],
                        z0_m: f.elevation_m,
                        z1_m: f.elevation_m + size_m[2],
                    };
                    add_box_piece(ctx, b, f, &bx, &m, serial);
                }
                Shape::Cylinder { radius_m, height_m } => {
                    add_cylinder_piece(
                        ctx,
                        b,
                        f.kind,
                        at,
                        radius_m,
                        f.elevation_m,
                        f.elevation_m + height_m,
                        &m,
                    );
                }
            }
        }
    }
}

fn steel(ctx: &Ctx) -> MatLook {
    ctx.plain(STEEL_RGB)
}

fn solid(b: &mut MeshBuilder, bx: &UprightBox, m: &MatLook) {
    let faces: &[Face] = if bx.z0_m > 1e-3 {
        &Face::ALL
    } else {
        &[Face::PosX, Face::NegX, Face::PosY, Face::NegY, Face::Top]
    };
    bx.add(b, Pass::Opaque, faces, FURNITURE_CELL_M, |_| {
        (m.look, Uv::World(m.uv_per_m))
    });
}

/// A sub-box of `bx` in its local frame: x and y from/to (metres from the centre), z range.
fn part(bx: &UprightBox, x: [f32; 2], y: [f32; 2], z: [f32; 2]) -> UprightBox {
    let (ax, ay) = bx.axes();
    let (cx, cy) = ((x[0] + x[1]) / 2.0, (y[0] + y[1]) / 2.0);
    UprightBox {
        centre: [
            bx.centre[0] + ax[0] * cx + ay[0] * cy,
            bx.centre[1] + ax[1] * cx + ay[1] * cy,
        ],
        yaw_rad: bx.yaw_rad,
        half_m: [(x[1] - x[0]).abs() / 2.0, (y[1] - y[0]).abs() / 2.0],
        z0_m: z[0],
        z1_m: z[1],
    }
}

/// Four legs under a top at `z_top`, inset `inset` from the corners.
fn legs(b: &mut MeshBuilder, bx: &UprightBox, z_top: f32, side_m: f32, inset: f32, m: &MatLook) {
    b.set_detail(true);
    let (hx, hy) = (bx.half_m[0] - inset, bx.half_m[1] - inset);
    for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        let (x, y) = (sx * (hx - side_m / 2.0), sy * (hy - side_m / 2.0));
        let leg = part(
            bx,
            [x - side_m / 2.0, x + side_m / 2.0],
            [y - side_m / 2.0, y + side_m / 2.0],
            [bx.z0_m, z_top],
        );
        leg.add(b, Pass::Opaque, &Face::SIDES, 10.0, |_| {
            (m.look, Uv::World(m.uv_per_m))
        });
    }
    b.set_detail(false);
}

/// Which of the box's ±y faces is its front: the one facing away from the nearest walls.
fn front_face(ctx: &Ctx, bx: &UprightBox) -> Face {
    let clearance = |face: Face| {
        let n = bx.normal(face);
        let p = [
            bx.centre[0] + n[0] * (bx.half_m[1] + 0.4),
            bx.centre[1] + n[1] * (bx.half_m[1] + 0.4),
        ];
        ctx.blocks
            .iter()
            .filter(|b| matches!(b.part, Part::Wall { .. }))
            .map(|b| point_segment_distance(p, b.a, b.b).0 - b.thickness_m / 2.0)
            .fold(f32::INFINITY, f32::min)
    };
    if clearance(Face::NegY) > clearance(Face::PosY) {
        Face::NegY
    } else {
        Face::PosY
    }
}

/// A box with one detailed face (`detail` layer mapped `uv` on `front`).
fn detailed(b: &mut MeshBuilder, bx: &UprightBox, m: &MatLook, front: Face, detail: Look, uv: Uv) {
    let faces: &[Face] = if bx.z0_m > 1e-3 {
        &Face::ALL
    } else {
        &[Face::PosX, Face::NegX, Face::PosY, Face::NegY, Face::Top]
    };
    bx.add(b, Pass::Opaque, faces, FURNITURE_CELL_M, |f| {
        if f == front {
            (detail, uv)
        } else {
            (m.look, Uv::World(m.uv_per_m))
        }
    });
}

/// One box-shaped piece, drawn as its kind looks; `serial` picks its pattern (books, notices).
fn add_box_piece(
    ctx: &Ctx,
    b: &mut MeshBuilder,
    f: &Furniture,
    bx: &UprightBox,
    m: &MatLook,
    serial: u32,
) {
    match f.kind {
        FurnitureKind::Desk | FurnitureKind::Table => add_table(ctx, b, bx, m, f.kind),
        FurnitureKind::Chair => add_chair(ctx, b, bx, m),
        FurnitureKind::Bench => add_bench(ctx, b, bx, m),
        FurnitureKind::Shelf => add_shelf(ctx, b, bx, m, serial),
        FurnitureKind::Locker => add_locker(ctx, b, f, bx, m),
        FurnitureKind::VendingMachine => add_vending_machine(ctx, b, f, bx, m),
        FurnitureKind::Whiteboard | FurnitureKind::Noticeboard => {
            add_board(ctx, b, f.kind, bx, serial)
        }
        FurnitureKind::Counter => add_counter(ctx, b, bx, m),
        FurnitureKind::Sofa => add_sofa(b, bx, m),
        FurnitureKind::Stairs => add_stairs(b, bx, m),
        FurnitureKind::Plant => {
            let r = bx.half_m[0].min(bx.half_m[1]);
            add_plant(ctx, b, bx.centre, r, bx.z0_m, bx.z1_m, m);
        }
        FurnitureKind::Bin | FurnitureKind::Pillar | FurnitureKind::Other => solid(b, bx, m),
    }
}

/// A desk or table: a top on four steel legs; a desk has a modesty panel along its back.
fn add_table(ctx: &Ctx, b: &mut MeshBuilder, bx: &UprightBox, m: &MatLook, kind: FurnitureKind) {
    let (hx, hy) = (bx.half_m[0], bx.half_m[1]);
    let (z0, z1) = (bx.z0_m, bx.z1_m);
    let top = part(bx, [-hx, hx], [-hy, hy], [z1 - 0.03, z1]);
    top.add(b, Pass::Opaque, &Face::ALL, FURNITURE_CELL_M, |_| {
        (m.look, Uv::World(m.uv_per_m))
    });
    legs(b, bx, z1 - 0.03, 0.04, 0.03, &steel(ctx));
    if kind == FurnitureKind::Desk {
        // Modesty panel along the back.
        let panel = part(
            bx,
            [-hx + 0.05, hx - 0.05],
            [-hy + 0.04, -hy + 0.06],
            [z0 + 0.3, z1 - 0.03],
        );
        solid(b, &panel, m);
    }
}

/// A chair: seat on steel legs and, when the envelope is tall enough, a back on two posts.
fn add_chair(ctx: &Ctx, b: &mut MeshBuilder, bx: &UprightBox, m: &MatLook) {
    let (hx, hy) = (bx.half_m[0], bx.half_m[1]);
    let (z0, z1) = (bx.z0_m, bx.z1_m);
    let h = z1 - z0;
    // A chair faces local +y: the back rises along its −y edge.
    let seat_z = if h >= 0.6 {
        z0 + (0.45f32).min(h * 0.55)
    } else {
        z1
    };
    let seat = part(bx, [-hx, hx], [-hy, hy], [seat_z - 0.04, seat_z]);
    solid(b, &seat, m);
    legs(
        b,
        &part(bx, [-hx, hx], [-hy, hy], [z0, seat_z]),
        seat_z - 0.04,
        0.025,
        0.02,
        &steel(ctx),
    );
    if h >= 0.6 {
        let back = part(bx, [-hx, hx], [-hy, -hy + 0.04], [seat_z + 0.12, z1]);
        solid(b, &back, m);
        let posts = steel(ctx);
        b.set_detail(true);
        for x in [-hx + 0.02, hx - 0.04] {
            part(
                bx,
                [x, x + 0.02],
                [-hy, -hy + 0.02],
                [seat_z, seat_z + 0.12],
            )
            .add(b, Pass::Opaque, &Face::SIDES, 10.0, |_| {
                (posts.look, Uv::World(1.0))
            });
        }
        b.set_detail(false);
    }
}

/// A bench: a board on two steel frames.
fn add_bench(ctx: &Ctx, b: &mut MeshBuilder, bx: &UprightBox, m: &MatLook) {
    let (hx, hy) = (bx.half_m[0], bx.half_m[1]);
    let (z0, z1) = (bx.z0_m, bx.z1_m);
    solid(b, &part(bx, [-hx, hx], [-hy, hy], [z1 - 0.05, z1]), m);
    let st = steel(ctx);
    for x in [-hx + 0.05, hx - 0.1] {
        solid(
            b,
            &part(bx, [x, x + 0.05], [-hy + 0.03, hy - 0.03], [z0, z1 - 0.05]),
            &st,
        );
    }
}

/// A shelf: books (one of the book patterns, by `serial`) on its front face.
fn add_shelf(ctx: &Ctx, b: &mut MeshBuilder, bx: &UprightBox, m: &MatLook, serial: u32) {
    let h = bx.z1_m - bx.z0_m;
    let front = front_face(ctx, bx);
    let w = bx.face_width_m(front);
    detailed(
        b,
        bx,
        m,
        front,
        Look::layer(ctx.tex.books + serial % BOOK_VARIANTS),
        Uv::Face(w, h / (5.0 * BOOK_SHELF_M)),
    );
}

/// A locker bank: locker doors, tinted by its material, across its front face.
fn add_locker(ctx: &Ctx, b: &mut MeshBuilder, f: &Furniture, bx: &UprightBox, m: &MatLook) {
    let front = front_face(ctx, bx);
    let w = bx.face_width_m(front);
    let tint = ctx.colour(&f.material);
    detailed(
        b,
        bx,
        m,
        front,
        Look::layer(ctx.tex.locker).tinted(tint),
        Uv::Face((w / LOCKER_DOOR_M).round().max(1.0), 1.0),
    );
}

/// A vending machine: its lit product window (by body material) on its front face.
fn add_vending_machine(
    ctx: &Ctx,
    b: &mut MeshBuilder,
    f: &Furniture,
    bx: &UprightBox,
    m: &MatLook,
) {
    let front = front_face(ctx, bx);
    let layer = ctx
        .tex
        .vending
        .get(&f.material)
        .copied()
        .unwrap_or(ctx.tex.white);
    let mut look = Look::layer(layer);
    look.emit_always = 0.5;
    detailed(b, bx, m, front, look, Uv::Face(1.0, 1.0));
}

/// A whiteboard or notice board (one of the notice patterns, by `serial`): the board on both
/// broad faces, a grey frame on the edges.
fn add_board(ctx: &Ctx, b: &mut MeshBuilder, kind: FurnitureKind, bx: &UprightBox, serial: u32) {
    let layer = if kind == FurnitureKind::Whiteboard {
        ctx.tex.whiteboard
    } else {
        ctx.tex.notice + serial % NOTICE_VARIANTS
    };
    let faces: &[Face] = &Face::ALL;
    let frame = ctx.plain([0x9a, 0x9c, 0xa0]);
    // The board is the thin box; both broad faces show it.
    let broad = if bx.half_m[0] >= bx.half_m[1] {
        [Face::PosY, Face::NegY]
    } else {
        [Face::PosX, Face::NegX]
    };
    bx.add(b, Pass::Opaque, faces, FURNITURE_CELL_M, |face| {
        if broad.contains(&face) {
            (Look::layer(layer), Uv::Face(1.0, 1.0))
        } else {
            (frame.look, Uv::World(1.0))
        }
    });
}

/// A counter: its body under a light top that overhangs it by 3 cm.
fn add_counter(ctx: &Ctx, b: &mut MeshBuilder, bx: &UprightBox, m: &MatLook) {
    let (hx, hy) = (bx.half_m[0], bx.half_m[1]);
    let (z0, z1) = (bx.z0_m, bx.z1_m);
    solid(b, &part(bx, [-hx, hx], [-hy, hy], [z0, z1 - 0.04]), m);
    let top = ctx.plain([0xd9, 0xd4, 0xc7]);
    solid(
        b,
        &part(
            bx,
            [-hx - 0.03, hx + 0.03],
            [-hy - 0.03, hy + 0.03],
            [z1 - 0.04, z1],
        ),
        &top,
    );
}

/// A sofa facing local +y: seat, back along −y, arms at both ends.
fn add_sofa(b: &mut MeshBuilder, bx: &UprightBox, m: &MatLook) {
    let (hx, hy) = (bx.half_m[0], bx.half_m[1]);
    let (z0, z1) = (bx.z0_m, bx.z1_m);
    let h = z1 - z0;
    let seat_h = (0.45f32).min(h * 0.6);
    solid(b, &part(bx, [-hx, hx], [-hy, hy], [z0, z0 + seat_h]), m);
    solid(
        b,
        &part(bx, [-hx, hx], [-hy, -hy + 0.22], [z0 + seat_h, z1]),
        m,
    );
    for x in [-hx, hx - 0.16] {
        solid(
            b,
            &part(
                bx,
                [x, x + 0.16],
                [-hy + 0.22, hy],
                [z0 + seat_h, z0 + seat_h + 0.2],
            ),
            m,
        );
    }
}

/// Stairs rising along local +y, a rise of about 0.17 m each (building codes: ≤ 0.18 m).
fn add_stairs(b: &mut MeshBuilder, bx: &UprightBox, m: &MatLook) {
    let (hx, hy) = (bx.half_m[0], bx.half_m[1]);
    let (z0, z1) = (bx.z0_m, bx.z1_m);
    let h = z1 - z0;
    let n = ((h / 0.17).round() as usize).max(1);
    for i in 0..n {
        let y0 = -hy + 2.0 * hy * i as f32 / n as f32;
        let step = part(
            bx,
            [-hx, hx],
            [y0, hy],
            [z0, z0 + h * (i + 1) as f32 / n as f32],
        );
        step.add(
            b,
            Pass::Opaque,
            &[Face::NegY, Face::Top, Face::PosX, Face::NegX],
            FURNITURE_CELL_M,
            |_| (m.look, Uv::World(m.uv_per_m)),
        );
    }
}

fn add_plant(ctx: &Ctx, b: &mut MeshBuilder, at: [f32; 2], r: f32, z0: f32, z1: f32, m: &MatLook) {
    let h = z1 - z0;
    let pot = ctx.plain([0xa8, 0x5a, 0x3c]);
    add_prism(
        b,
        at,
        0.0,
        r * 0.6,
        r * 0.6,
        z0,
        z0 + h * 0.3,
        8,
        true,
        false,
        &pot.look,
        1.0,
    );
    let leaves = Look {
        tint: linear_rgb([0x4a, 0x7a, 0x3a]),
        ..m.look
    };
    let leaves = if m.glass {
        leaves
    } else {
        Look::layer(ctx.tex.white).tinted(leaves.tint)
    };
    add_ellipsoid(
        b,
        [at[0], at[1], z0 + h * 0.65],
        [r, r, h * 0.35],
        4,
        8,
        &leaves,
    );
}

#[allow(clippy::too_many_arguments)]
fn add_cylinder_piece(
    ctx: &Ctx,
    b: &mut MeshBuilder,
    kind: FurnitureKind,
    at: [f32; 2],
    r: f32,
    z0: f32,
    z1: f32,
    m: &MatLook,
) {
    match kind {
        FurnitureKind::Plant => add_plant(ctx, b, at, r, z0, z1, m),
        FurnitureKind::Bin => {
            add_prism(
                b, at, 0.0, r, r, z0, z1, 10, false, false, &m.look, m.uv_per_m,
            );
            let inside = ctx.plain([0x20, 0x20, 0x20]);
            b.set_detail(true);
            add_prism(
                b,
                at,
                0.0,
                r * 0.92,
                r * 0.92,
                z1 - 0.05,
                z1 - 0.04,
                10,
                true,
                false,
                &inside.look,
                1.0,
            );
            b.set_detail(false);
        }
        FurnitureKind::Table | FurnitureKind::Desk => {
            add_prism(
                b,
                at,
                0.0,
                r,
                r,
                z1 - 0.03,
                z1,
                16,
                true,
                true,
                &m.look,
                m.uv_per_m,
            );
            let st = steel(ctx);
            add_prism(
                b,
                at,
                0.0,
                0.04,
                0.04,
                z0,
                z1 - 0.03,
                6,
                false,
                false,
                &st.look,
                1.0,
            );
        }
        _ => add_prism(
            b,
            at,
            0.0,
            r,
            r,
            z0,
            z1,
            12,
            true,
            z0 > 1e-3,
            &m.look,
            m.uv_per_m,
        ),
    }
}
