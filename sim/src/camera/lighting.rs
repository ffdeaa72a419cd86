//! Baked lighting: irradiance at a surface point from its room's ceiling lights and from
//! daylight through the room's exterior windows and glass doors, with an ambient term for
//! light bounced off the room's surfaces. Evaluated once per vertex when meshes are built;
//! the light condition only weighs the two parts (see [`super::Light`]).

use super::math::{dot, normalize, sub, Vec3};
use crate::geometry::{bounds, point_in_polygon, polygon_signed_area};
use crate::scene::layout::{Block, Part};
use crate::scene::{grid_axis, Scene, Texture};

/// Distance between ceiling lights, in metres: 600 × 600 mm panels on a 2.4 m grid, a common
/// layout for 500 lx in classrooms at 3 m ceilings (EN 12464-1 asks 300–500 lx there).
pub const LIGHT_SPACING_M: f32 = 2.4;
/// Side of a ceiling light panel, in metres.
pub const LIGHT_PANEL_M: f32 = 0.6;
/// Intensity of one ceiling light at light level 1 (relative units: a white floor right
/// under a light of a lit room shows about full scale).
const LIGHT_INTENSITY: f32 = 3.6;
/// Bounced light in a room, as a share of its light level.
const AMBIENT_ARTIFICIAL: f32 = 0.28;
/// Luminance of the daylit sky seen through a window, relative to the ceiling lights.
const SKY_RADIANCE: f32 = 5.0;
/// Colour of the ceiling lights (neutral white, 4000 K), linear RGB.
pub const LIGHT_COLOUR: [f32; 3] = [1.0, 0.96, 0.9];
/// Colour of daylight (overcast sky, 6500 K), linear RGB.
pub const DAY_COLOUR: [f32; 3] = [0.92, 0.97, 1.06];
/// Lights farther than this do not light a point, in metres.
const LIGHT_REACH_M: f32 = 9.0;

/// A glazed opening letting daylight in, seen from one room.
struct Pane {
    /// Sample points over the opening, metres.
    samples: Vec<Vec3>,
    /// Normal pointing into the room.
    normal: Vec3,
    /// Area each sample stands for, square metres.
    area_per_sample: f32,
}

/// The light sources of one room.
struct RoomLights {
    level: f32,
    lights: Vec<Vec3>,
    panes: Vec<Pane>,
    ambient_day: f32,
}

/// Every light source of the floor, by room.
pub struct LightField {
    polygons: Vec<Vec<[f32; 2]>>,
    rooms: Vec<RoomLights>,
    outside_level: f32,
}

/// The positions of the ceiling lights of a room with outline `polygon` under a ceiling at
/// `ceiling_m`: a [`LIGHT_SPACING_M`] grid inside the outline (one row in a corridor).
pub fn ceiling_lights(polygon: &[[f32; 2]], ceiling_m: f32) -> Vec<Vec3> {
    let (lo, hi) = bounds(polygon);
    let half = LIGHT_SPACING_M / 2.0;
    let mut out = Vec::new();
    for y in grid_axis(
        lo[1],
        hi[1],
        LIGHT_SPACING_M,
        half.min((hi[1] - lo[1]) / 2.0),
    ) {
        for x in grid_axis(
            lo[0],
            hi[0],
            LIGHT_SPACING_M,
            half.min((hi[0] - lo[0]) / 2.0),
        ) {
            if point_in_polygon([x, y], polygon) {
                out.push([x, y, ceiling_m - 0.01]);
            }
        }
    }
    out
}

/// Whether a block is glazing that lets daylight in: exterior windows, closed exterior
/// glass door leaves.
pub fn is_daylight_pane(scene: &Scene, block: &Block) -> bool {
    match block.part {
        Part::Glazing { window } => scene.windows[window].exterior,
        Part::DoorLeaf { door, open: false } => {
            scene.doors[door].exterior
                && scene
                    .materials
                    .get(&block.material)
                    .is_some_and(|m| m.appearance.texture == Texture::Glass)
        }
        _ => false,
    }
}

impl LightField {
    /// The lights of `scene` whose walls are cut into `blocks`.
    pub fn new(scene: &Scene, blocks: &[Block]) -> LightField {
        let polygons: Vec<Vec<[f32; 2]>> = scene.rooms.iter().map(|r| r.polygon.clone()).collect();
        let mut rooms: Vec<RoomLights> = scene
            .rooms
            .iter()
            .map(|r| RoomLights {
                level: r.light_level.max(0.0),
                lights: if r.light_level > 0.0 {
                    ceiling_lights(&r.polygon, scene.ceiling_height_m)
                } else {
                    Vec::new()
                },
                panes: Vec::new(),
                ambient_day: 0.0,
            })
            .collect();
        let mut field = LightField {
            polygons,
            rooms: Vec::new(),
            outside_level: 0.0,
        };
        for b in blocks.iter().filter(|b| is_daylight_pane(scene, b)) {
            let len = b.length_m().max(1e-3);
            let dir = [(b.b[0] - b.a[0]) / len, (b.b[1] - b.a[1]) / len];
            let left = [-dir[1], dir[0]];
            let mid = [(b.a[0] + b.b[0]) / 2.0, (b.a[1] + b.b[1]) / 2.0];
            for side in [1.0f32, -1.0] {
                let probe = [
                    mid[0] + side * left[0] * 0.35,
                    mid[1] + side * left[1] * 0.35,
                ];
                let Some(r) = field.room_at(probe) else {
                    continue;
                };
                let (nu, nv) = (3usize, 2usize);
                let mut samples = Vec::new();
                for j in 0..nv {
                    for i in 0..nu {
                        let s = (i as f32 + 0.5) / nu as f32;
                        let z = b.z0_m + (b.z1_m - b.z0_m) * (j as f32 + 0.5) / nv as f32;
                        samples.push([
                            b.a[0] + (b.b[0] - b.a[0]) * s,
                            b.a[1] + (b.b[1] - b.a[1]) * s,
                            z,
                        ]);
                    }
                }
                let area = len * (b.z1_m - b.z0_m);
                rooms[r].panes.push(Pane {
                    samples,
                    normal: [side * left[0], side * left[1], 0.0],
                    area_per_sample: area / (nu * nv) as f32,
                });
                rooms[r].ambient_day += area;
            }
        }
        for (room, lights) in scene.rooms.iter().zip(rooms.iter_mut()) {
            let floor = polygon_signed_area(&room.polygon).abs().max(1.0);
            // Daylight factor: bounced daylight grows with the glazed share of the floor area.
            lights.ambient_day = (lights.ambient_day / floor * 1.6).min(0.45);
        }
        let mean_level = if rooms.is_empty() {
            1.0
        } else {
            rooms.iter().map(|r| r.level).sum::<f32>() / rooms.len() as f32
        };
        field.rooms = rooms;
        field.outside_level = mean_level;
        field
    }

    /// The room containing floor point `p`.
    pub fn room_at(&self, p: [f32; 2]) -> Option<usize> {
        self.polygons
            .iter()
            .position(|poly| point_in_polygon(p, poly))
    }

    /// The room a surface at `p` facing `n` lies in: probed a little in front of it.
    pub fn room_near(&self, p: Vec3, n: Vec3) -> Option<usize> {
        for d in [0.05, 0.3] {
            if let Some(r) = self.room_at([p[0] + n[0] * d, p[1] + n[1] * d]) {
                return Some(r);
            }
        }
        self.room_at([p[0], p[1]])
    }

    /// Irradiance at `p` with normal `n` in `room`: (ceiling lights, daylight), linear RGB.
    pub fn irradiance(&self, room: Option<usize>, p: Vec3, n: Vec3) -> ([f32; 3], [f32; 3]) {
        let Some(r) = room.and_then(|r| self.rooms.get(r)) else {
            let a = AMBIENT_ARTIFICIAL * self.outside_level;
            return (LIGHT_COLOUR.map(|c| c * a), [0.0; 3]);
        };
        // Bounced light: surfaces facing up see more of it (from the lit floor and walls
        // around them) than walls, and walls more than the ceiling.
        let up = n[2].clamp(-1.0, 1.0);
        let facing = if up >= 0.0 {
            0.8 + 0.2 * up
        } else {
            0.8 + 0.1 * up
        };
        let mut art = AMBIENT_ARTIFICIAL * r.level * facing;
        for &l in &r.lights {
            let v = sub(l, p);
            let d2 = dot(v, v);
            if d2 > LIGHT_REACH_M * LIGHT_REACH_M {
                continue;
            }
            let dir = normalize(v);
            let cos_s = dot(n, dir).max(0.0);
            let cos_l = (-dir[2]).max(0.0);
            art += LIGHT_INTENSITY * r.level * cos_s * cos_l / (d2 + 0.3);
        }
        let mut day = r.ambient_day;
        for pane in &r.panes {
            for &s in &pane.samples {
                let v = sub(s, p);
                let d2 = dot(v, v);
                let dir = normalize(v);
                let cos_s = dot(n, dir).max(0.0);
                let cos_w = -dot(pane.normal, dir);
                if cos_w <= 0.0 {
                    continue;
                }
                day += SKY_RADIANCE * pane.area_per_sample * cos_w * cos_s
                    / (std::f32::consts::PI * (d2 + 0.2));
            }
        }
        (LIGHT_COLOUR.map(|c| c * art), DAY_COLOUR.map(|c| c * day))
    }
}
