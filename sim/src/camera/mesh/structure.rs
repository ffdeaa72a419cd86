//! The building itself as meshes: walls from `scene::layout::wall_blocks` (with skirting),
//! door leaves, frames and handles, windows with frames and sills, floors, ceilings, ceiling
//! light panels, and the outdoor backdrop.

use super::builder::{ChunkGrid, Look, MeshBuilder, Pass, CHUNK_M, EXTERIOR_GLASS};
use super::floor::{add_surface, CELL_M};
use super::shapes::{Face, UprightBox, Uv};
use crate::camera::lighting::{ceiling_lights, LIGHT_PANEL_M};
use crate::camera::math::{normalize, Vec3};
use crate::camera::texture::materials::uv_per_m;
use crate::camera::texture::texels::linear_rgb;
use crate::camera::texture::TextureSet;
use crate::geometry::{point_in_polygon, point_segment_distance};
use crate::scene::layout::{Block, Part};
use crate::scene::{parse_hex_color, Scene, Texture};

/// Width of door frames (architraves) and window frames, in metres.
pub const FRAME_W_M: f32 = 0.06;
/// Height of the skirting board along wall bottoms, in metres.
const SKIRTING_M: f32 = 0.1;
/// Colour of steel door frames (painted grey), sRGB.
const FRAME_RGB: [u8; 3] = [0x6e, 0x6e, 0x70];
/// Colour of skirting boards, sRGB.
const SKIRTING_RGB: [u8; 3] = [0x3a, 0x38, 0x36];
/// Colour of aluminium window and glass-door frames, sRGB.
const ALU_RGB: [u8; 3] = [0x9a, 0x9c, 0xa0];
/// Length of the surface cells lighting is baked on, in metres.
pub const WALL_CELL_M: f32 = 2.0;
/// Length of the cells lighting is baked on across furniture, in metres.
pub const FURNITURE_CELL_M: f32 = 1.5;

/// What the builders of the building's parts share.
pub struct Ctx<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// Its texture layers.
    pub tex: &'a TextureSet,
    /// Its walls cut into blocks.
    pub blocks: &'a [Block],
    /// The culling chunks.
    pub grid: ChunkGrid,
    /// Height of the camera above the floor, in metres.
    pub eye_z_m: f32,
}

/// The look of a material and its texture scale.
#[derive(Debug, Clone, Copy)]
pub struct MatLook {
    /// How it looks.
    pub look: Look,
    /// Texture tiles per metre.
    pub uv_per_m: f32,
    /// Whether it is glass.
    pub glass: bool,
}

impl Ctx<'_> {
    /// The look of material `name` (a tinted white when unknown).
    pub fn material(&self, name: &str) -> MatLook {
        match (self.scene.materials.get(name), self.tex.materials.get(name)) {
            (Some(m), Some(&layer)) => MatLook {
                look: Look::layer(layer),
                uv_per_m: uv_per_m(&m.appearance),
                glass: m.appearance.texture == Texture::Glass,
            },
            _ => self.plain(FRAME_RGB),
        }
    }

    /// A plain tinted look of sRGB colour `rgb`.
    pub fn plain(&self, rgb: [u8; 3]) -> MatLook {
        MatLook {
            look: Look::layer(self.tex.white).tinted(linear_rgb(rgb)),
            uv_per_m: 1.0,
            glass: false,
        }
    }

    /// The colour of material `name`, linear RGB.
    pub fn colour(&self, name: &str) -> [f32; 3] {
        let c = self
            .scene
            .materials
            .get(name)
            .and_then(|m| parse_hex_color(&m.appearance.color));
        linear_rgb(c.unwrap_or([187, 187, 187]))
    }

    /// The finish of a wall face of material `wall_material` at `p` facing `n`: the room's
    /// `wall_finish` when it has one.
    pub fn finish(&self, b: &MeshBuilder, wall_material: &str, p: Vec3, n: Vec3) -> MatLook {
        let room = b.room_near(p, n).map(|r| &self.scene.rooms[r]);
        match room.and_then(|r| r.wall_finish.as_deref()) {
            Some(f) => self.material(f),
            None => self.material(wall_material),
        }
    }

    /// The thickness of the wall whose centreline passes through `at`, metres.
    pub fn host_thickness(&self, at: [f32; 2]) -> f32 {
        self.blocks
            .iter()
            .filter(|b| matches!(b.part, Part::Wall { .. }))
            .map(|b| (point_segment_distance(at, b.a, b.b).0, b.thickness_m))
            .min_by(|x, y| x.0.total_cmp(&y.0))
            .map_or(0.2, |(_, t)| t)
    }
}

/// Whether `b` is a glass pane's block: glazing, or a door leaf of glass.
fn glass_leaf(ctx: &Ctx, b: &Block) -> bool {
    ctx.material(&b.material).glass
}

/// Centre of a box face and its normal.
fn face_centre(bx: &UprightBox, face: Face) -> (Vec3, Vec3) {
    let n = bx.normal(face);
    let zc = (bx.z0_m + bx.z1_m) / 2.0;
    let reach = match face {
        Face::PosX | Face::NegX => bx.half_m[0],
        Face::PosY | Face::NegY => bx.half_m[1],
        Face::Top | Face::Bottom => 0.0,
    };
    let z = match face {
        Face::Top => bx.z1_m,
        Face::Bottom => bx.z0_m,
        _ => zc,
    };
    (
        [bx.centre[0] + n[0] * reach, bx.centre[1] + n[1] * reach, z],
        n,
    )
}

/// Adds every wall block: solid wall, door leaves, glazing.
pub fn add_walls(ctx: &Ctx, b: &mut MeshBuilder) {
    let ceiling = ctx.scene.ceiling_height_m;
    for block in ctx.blocks {
        let bx = UprightBox::along(block.a, block.b, block.thickness_m, block.z0_m, block.z1_m);
        match block.part {
            Part::Wall { .. } => {
                let mut faces: Vec<Face> = Face::SIDES.to_vec();
                if block.z1_m < ceiling - 1e-3 {
                    faces.push(Face::Top);
                }
                if block.z0_m > 1e-3 {
                    faces.push(Face::Bottom);
                }
                let styles: Vec<(Face, MatLook)> = faces
                    .iter()
                    .map(|&f| {
                        let (p, n) = face_centre(&bx, f);
                        (f, ctx.finish(b, &block.material, p, n))
                    })
                    .collect();
                let style = |f: Face| {
                    let m = styles
                        .iter()
                        .find(|s| s.0 == f)
                        .map_or(styles[0].1, |s| s.1);
                    (m.look, Uv::World(m.uv_per_m))
                };
                bx.add(b, Pass::Opaque, &faces, WALL_CELL_M, style);
                if block.z0_m < 1e-3 && block.length_m() > 0.05 {
                    add_skirting(ctx, b, &bx);
                }
            }
            Part::DoorLeaf { door, .. } => {
                if glass_leaf(ctx, block) {
                    add_glass_leaf(ctx, b, &bx, ctx.scene.doors[door].exterior);
                } else {
                    let m = ctx.material(&block.material);
                    bx.add(
                        b,
                        Pass::Opaque,
                        &[Face::PosY, Face::NegY, Face::PosX, Face::NegX, Face::Top],
                        WALL_CELL_M,
                        |_| (m.look, Uv::World(m.uv_per_m)),
                    );
                    add_handles(ctx, b, &bx);
                }
            }
            Part::Glazing { window } => {
                add_window(ctx, b, &bx, ctx.scene.windows[window].exterior);
            }
        }
    }
}

/// Skirting boards along both faces of a wall block standing on the floor.
fn add_skirting(ctx: &Ctx, b: &mut MeshBuilder, wall: &UprightBox) {
    let m = ctx.plain(SKIRTING_RGB);
    let board = UprightBox {
        half_m: [wall.half_m[0], wall.half_m[1] + 0.012],
        z0_m: 0.0,
        z1_m: SKIRTING_M,
        ..*wall
    };
    board.add(
        b,
        Pass::Opaque,
        &[Face::PosY, Face::NegY],
        WALL_CELL_M,
        |_| (m.look, Uv::World(1.0)),
    );
}

/// Handles on both faces of an opaque door leaf, near its free end (the block's `b` end).
fn add_handles(ctx: &Ctx, b: &mut MeshBuilder, leaf: &UprightBox) {
    let m = ctx.plain(ALU_RGB);
    let (ax, _) = leaf.axes();
    let along = leaf.half_m[0] - 0.09;
    let handle = UprightBox {
        centre: [
            leaf.centre[0] + ax[0] * along,
            leaf.centre[1] + ax[1] * along,
        ],
        half_m: [0.07, leaf.half_m[1] + 0.035],
        z0_m: 1.0,
        z1_m: 1.03,
        ..*leaf
    };
    handle.add(b, Pass::Opaque, &Face::ALL, 10.0, |_| {
        (m.look, Uv::World(1.0))
    });
}

/// A pane of glass on the box's centreline plane (the glass pass draws both sides).
fn add_pane(ctx: &Ctx, b: &mut MeshBuilder, bx: &UprightBox, exterior: bool) {
    let (ax, _) = bx.axes();
    let h = bx.half_m[0];
    let (p, q) = (
        [bx.centre[0] - ax[0] * h, bx.centre[1] - ax[1] * h],
        [bx.centre[0] + ax[0] * h, bx.centre[1] + ax[1] * h],
    );
    let mut look = Look::layer(ctx.tex.white).tinted([0.85, 0.9, 0.92]);
    if exterior {
        look.layer |= EXTERIOR_GLASS;
    }
    let quad = [
        [p[0], p[1], bx.z0_m],
        [q[0], q[1], bx.z0_m],
        [q[0], q[1], bx.z1_m],
        [p[0], p[1], bx.z1_m],
    ];
    b.quad(Pass::Glass, quad, [[0.0; 2]; 4], &look, WALL_CELL_M);
}

/// Frame members of a glazed opening: stiles, rails, and a mullion when wide.
fn add_frame(
    b: &mut MeshBuilder,
    bx: &UprightBox,
    look: &MatLook,
    depth_m: f32,
    bottom_rail_m: f32,
    top_rail_m: f32,
) {
    let (ax, _) = bx.axes();
    let h = bx.half_m[0];
    let at = |s: f32| [bx.centre[0] + ax[0] * s, bx.centre[1] + ax[1] * s];
    let (z0, z1) = (bx.z0_m, bx.z1_m);
    let mut members = vec![
        UprightBox::along(at(-h), at(-h + FRAME_W_M), depth_m, z0, z1),
        UprightBox::along(at(h - FRAME_W_M), at(h), depth_m, z0, z1),
        UprightBox::along(at(-h), at(h), depth_m, z0, z0 + bottom_rail_m),
        UprightBox::along(at(-h), at(h), depth_m, z1 - top_rail_m, z1),
    ];
    if 2.0 * h > 1.6 {
        members.push(UprightBox::along(
            at(-FRAME_W_M / 2.0),
            at(FRAME_W_M / 2.0),
            depth_m,
            z0,
            z1,
        ));
    }
    for m in members {
        m.add(b, Pass::Opaque, &Face::ALL, WALL_CELL_M, |_| {
            (look.look, Uv::World(look.uv_per_m))
        });
    }
}

/// A window: frame, pane, and a sill board on both faces.
fn add_window(ctx: &Ctx, b: &mut MeshBuilder, bx: &UprightBox, exterior: bool) {
    let alu = ctx.plain(ALU_RGB);
    add_frame(b, bx, &alu, 0.07, FRAME_W_M, FRAME_W_M);
    add_pane(ctx, b, bx, exterior);
    let wall_t = ctx.host_thickness(bx.centre);
    let sill = UprightBox {
        half_m: [bx.half_m[0] + 0.05, wall_t / 2.0 + 0.03],
        z0_m: bx.z0_m - 0.03,
        z1_m: bx.z0_m,
        ..*bx
    };
    let stone = ctx.plain([0xd8, 0xd4, 0xcc]);
    sill.add(
        b,
        Pass::Opaque,
        &[Face::Top, Face::PosY, Face::NegY, Face::PosX, Face::NegX],
        WALL_CELL_M,
        |_| (stone.look, Uv::World(1.0)),
    );
}

/// A glass door leaf: aluminium stiles and rails, a kick plate, a push bar, the pane.
fn add_glass_leaf(ctx: &Ctx, b: &mut MeshBuilder, bx: &UprightBox, exterior: bool) {
    let alu = ctx.plain(ALU_RGB);
    add_frame(b, bx, &alu, 0.05, 0.2, 0.1);
    add_pane(ctx, b, bx, exterior);
    let bar = UprightBox {
        half_m: [bx.half_m[0] - FRAME_W_M, bx.half_m[1] + 0.04],
        z0_m: 0.98,
        z1_m: 1.03,
        ..*bx
    };
    bar.add(b, Pass::Opaque, &Face::ALL, WALL_CELL_M, |_| {
        (alu.look, Uv::World(1.0))
    });
}

/// The wall block above a door (its lintel), spanning the opening.
pub fn door_lintel<'b>(ctx: &'b Ctx, door: usize) -> Option<&'b Block> {
    let d = &ctx.scene.doors[door];
    ctx.blocks.iter().find(|b| {
        matches!(b.part, Part::Wall { .. }) && b.z0_m > 0.01 && b.z0_m <= d.height_m + 1e-3 && {
            let (dist, t) = point_segment_distance(d.at, b.a, b.b);
            dist <= b.thickness_m / 2.0 + 0.05 && t > 0.0 && t < 1.0
        }
    })
}

/// Steel frames (architraves) around every door opening, on both faces of the wall.
pub fn add_door_frames(ctx: &Ctx, b: &mut MeshBuilder) {
    let m = ctx.plain(FRAME_RGB);
    for di in 0..ctx.scene.doors.len() {
        let Some(lintel) = door_lintel(ctx, di) else {
            continue;
        };
        let top = lintel.z0_m;
        let len = lintel.length_m().max(1e-3);
        let dir = [
            (lintel.b[0] - lintel.a[0]) / len,
            (lintel.b[1] - lintel.a[1]) / len,
        ];
        let at = |s: f32| [lintel.a[0] + dir[0] * s, lintel.a[1] + dir[1] * s];
        // The frame is as deep as the wall plus 2 cm proud of each face.
        let depth = lintel.thickness_m + 0.04;
        let members = [
            UprightBox::along(at(-FRAME_W_M), at(0.0), depth, 0.0, top + FRAME_W_M),
            UprightBox::along(at(len), at(len + FRAME_W_M), depth, 0.0, top + FRAME_W_M),
            UprightBox::along(
                at(-FRAME_W_M),
                at(len + FRAME_W_M),
                depth,
                top,
                top + FRAME_W_M,
            ),
        ];
        for (k, mb) in members.iter().enumerate() {
            let faces: &[Face] = if k == 2 {
                &[Face::PosY, Face::NegY, Face::Bottom]
            } else {
                &[Face::PosY, Face::NegY, Face::PosX, Face::NegX]
            };
            mb.add(b, Pass::Opaque, faces, WALL_CELL_M, |_| {
                (m.look, Uv::World(1.0))
            });
        }
    }
}

/// Floors and ceilings of every room, and a plain slab under (and over) the whole outline
/// for the spaces no room covers.
pub fn add_floors_and_ceilings(ctx: &Ctx, b: &mut MeshBuilder) {
    let h = ctx.scene.ceiling_height_m;
    for room in &ctx.scene.rooms {
        let floor = ctx.material(&room.floor);
        add_surface(
            b,
            &room.polygon,
            0.0,
            true,
            &floor.look,
            floor.uv_per_m,
            CELL_M,
        );
        let ceiling = match room.ceiling.as_deref().or(ctx.scene.ceiling.as_deref()) {
            Some(c) => ctx.material(c),
            None => ctx.plain([0xe8, 0xe8, 0xe4]),
        };
        // Ceilings face away from the lights: lit by bounce alone, they need no fine cells.
        add_surface(
            b,
            &room.polygon,
            h,
            false,
            &ceiling.look,
            ceiling.uv_per_m,
            CHUNK_M,
        );
    }
    if rooms_cover_outline(ctx.scene) {
        return;
    }
    // Cut in chunk-sized cells so that culling keeps the pieces in view.
    let slab = ctx.plain([0x80, 0x80, 0x80]);
    add_surface(
        b,
        &ctx.scene.outline,
        -0.004,
        true,
        &slab.look,
        1.0,
        CHUNK_M,
    );
    add_surface(
        b,
        &ctx.scene.outline,
        h + 0.004,
        false,
        &slab.look,
        1.0,
        CHUNK_M,
    );
}

/// Whether every point of the outline (sampled every 0.25 m) lies in a room: then no slab
/// is needed under the rooms' floors.
fn rooms_cover_outline(scene: &Scene) -> bool {
    let (lo, hi) = scene.bounds();
    let step = 0.25;
    let mut y = lo[1] + step / 2.0;
    while y < hi[1] {
        let mut x = lo[0] + step / 2.0;
        while x < hi[0] {
            if point_in_polygon([x, y], &scene.outline) && scene.room_at([x, y]).is_none() {
                return false;
            }
            x += step;
        }
        y += step;
    }
    true
}

/// A recessed light panel under every ceiling light of every lit room.
pub fn add_ceiling_lights(ctx: &Ctx, b: &mut MeshBuilder) {
    let h = ctx.scene.ceiling_height_m;
    let s = LIGHT_PANEL_M / 2.0;
    for room in &ctx.scene.rooms {
        if room.light_level <= 0.0 {
            continue;
        }
        let mut look = Look::layer(ctx.tex.light_panel);
        look.emit_with_lights = (2.4 * room.light_level).min(3.9);
        for l in ceiling_lights(&room.polygon, h) {
            let z = h - 0.006;
            let q = [
                [l[0] - s, l[1] + s, z],
                [l[0] + s, l[1] + s, z],
                [l[0] + s, l[1] - s, z],
                [l[0] - s, l[1] - s, z],
            ];
            b.quad(
                Pass::Opaque,
                q,
                [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]],
                &look,
                10.0,
            );
        }
    }
}

/// The outdoor backdrop: a tall 24-sided drum around the floor, facing in, with caps.
pub fn add_backdrop(ctx: &Ctx, b: &mut MeshBuilder) {
    let (lo, hi) = ctx.scene.bounds();
    let c = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
    let r = ((hi[0] - lo[0]).hypot(hi[1] - lo[1])) / 2.0 + 40.0;
    let (z0, z1) = (-r, r);
    let look = Look::layer(ctx.tex.white);
    let sides = 24;
    let ring: Vec<[f32; 2]> = (0..sides)
        .map(|i| {
            let a = i as f32 / sides as f32 * std::f32::consts::TAU;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect();
    for i in 0..sides {
        let (p, q) = (ring[i], ring[(i + 1) % sides]);
        // Facing in: clockwise seen from outside.
        b.quad(
            Pass::Sky,
            [
                [q[0], q[1], z0],
                [p[0], p[1], z0],
                [p[0], p[1], z1],
                [q[0], q[1], z1],
            ],
            [[0.0; 2]; 4],
            &look,
            1e6,
        );
    }
    let fan = |z: f32| -> Vec<Vec3> { ring.iter().map(|p| [p[0], p[1], z]).collect() };
    let up: Vec<[usize; 3]> = (1..sides - 1).map(|i| [0, i, i + 1]).collect();
    let down: Vec<[usize; 3]> = (1..sides - 1).map(|i| [0, i + 1, i]).collect();
    b.triangles(
        Pass::Sky,
        &fan(z0),
        &up,
        [0.0, 0.0, 1.0],
        |_| [0.0, 0.0],
        &look,
    );
    b.triangles(
        Pass::Sky,
        &fan(z1),
        &down,
        [0.0, 0.0, -1.0],
        |_| [0.0, 0.0],
        &look,
    );
    let _ = normalize;
}
