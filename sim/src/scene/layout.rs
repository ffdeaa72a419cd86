//! The walls of a scene cut into solid blocks around their doors and windows: the one
//! decomposition that the world's colliders, the radio's wall losses and the camera's meshes
//! all build on.

use super::{DoorState, Scene};
use crate::geometry::{distance, point_segment_distance};

/// Thickness of a door leaf, in metres (a solid-core door leaf is 40–54 mm, EN 14220).
pub const DOOR_LEAF_THICKNESS_M: f32 = 0.045;
/// Thickness of glazing, in metres (a double-glazed unit, 4-16-4 mm: 24 mm).
pub const GLAZING_THICKNESS_M: f32 = 0.024;

/// What a block is part of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// Solid wall (also the pieces above doors and below and above windows).
    Wall {
        /// Index into `Scene::walls`.
        wall: usize,
    },
    /// A door leaf, closed in its opening or open against the wall.
    DoorLeaf {
        /// Index into `Scene::doors`.
        door: usize,
        /// Whether the leaf stands open (swung 90°, beside the opening).
        open: bool,
    },
    /// The glazing of a window.
    Glazing {
        /// Index into `Scene::windows`.
        window: usize,
    },
}

/// An upright box along a centreline segment: the unit of wall geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// Start of the centreline `[x, y]`, in metres.
    pub a: [f32; 2],
    /// End of the centreline `[x, y]`, in metres.
    pub b: [f32; 2],
    /// Full thickness across the centreline, in metres.
    pub thickness_m: f32,
    /// Bottom, in metres above the floor.
    pub z0_m: f32,
    /// Top, in metres above the floor.
    pub z1_m: f32,
    /// Material key.
    pub material: String,
    /// What the block is part of.
    pub part: Part,
}

impl Block {
    /// Length of the centreline, in metres.
    pub fn length_m(&self) -> f32 {
        distance(self.a, self.b)
    }
}

/// An opening on one wall segment, as a span along it.
struct Opening {
    s0: f32,
    s1: f32,
    kind: OpeningKind,
}

enum OpeningKind {
    Door(usize),
    Window(usize),
}

/// How far a door or window centre may lie from a wall's centreline, beyond half its thickness.
const ON_WALL_TOLERANCE_M: f32 = 0.05;

/// Cuts every wall of `scene` into blocks: solid pieces, lintels, sills, door leaves, glazing.
pub fn wall_blocks(scene: &Scene) -> Vec<Block> {
    let mut out = Vec::new();
    for (wi, wall) in scene.walls.iter().enumerate() {
        let height = scene.wall_height(wall);
        let segs = wall.segments();
        let n = segs.len();
        for (si, &(a, b)) in segs.iter().enumerate() {
            let len = distance(a, b);
            let dir = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
            let at = |s: f32| [a[0] + dir[0] * s, a[1] + dir[1] * s];
            // Fill the outside of corners: extend at joints with the polyline's next segment.
            let joined_start = wall.closed || si > 0;
            let joined_end = wall.closed || si + 1 < n;
            let ext0 = if joined_start {
                wall.thickness_m / 2.0
            } else {
                0.0
            };
            let ext1 = if joined_end {
                wall.thickness_m / 2.0
            } else {
                0.0
            };

            let mut openings = openings_on(scene, a, b, wall.thickness_m);
            openings.sort_by(|x, y| x.s0.total_cmp(&y.s0));
            let solid = |s0: f32, s1: f32, z0: f32, z1: f32, out: &mut Vec<Block>| {
                if s1 - s0 > 1e-4 && z1 - z0 > 1e-4 {
                    out.push(Block {
                        a: at(s0),
                        b: at(s1),
                        thickness_m: wall.thickness_m,
                        z0_m: z0,
                        z1_m: z1,
                        material: wall.material.clone(),
                        part: Part::Wall { wall: wi },
                    });
                }
            };
            let mut cursor = -ext0;
            for o in &openings {
                solid(cursor, o.s0, 0.0, height, &mut out);
                match o.kind {
                    OpeningKind::Door(di) => {
                        let d = &scene.doors[di];
                        let top = d.height_m.min(height);
                        solid(o.s0, o.s1, top, height, &mut out);
                        let leaf = |a: [f32; 2], b: [f32; 2], open: bool| Block {
                            a,
                            b,
                            thickness_m: DOOR_LEAF_THICKNESS_M,
                            z0_m: 0.0,
                            z1_m: top,
                            material: d.leaf.clone(),
                            part: Part::DoorLeaf { door: di, open },
                        };
                        match d.state {
                            DoorState::Closed => out.push(leaf(at(o.s0), at(o.s1), false)),
                            DoorState::Open => {
                                // Hinged at the opening's start, swung 90° to the left of a→b.
                                let hinge = at(o.s0);
                                let normal = [-dir[1], dir[0]];
                                let off = wall.thickness_m / 2.0 + DOOR_LEAF_THICKNESS_M / 2.0;
                                let base = [hinge[0] + normal[0] * off, hinge[1] + normal[1] * off];
                                let w = o.s1 - o.s0;
                                let tip = [base[0] + normal[0] * w, base[1] + normal[1] * w];
                                let h = [
                                    base[0] + dir[0] * DOOR_LEAF_THICKNESS_M / 2.0,
                                    base[1] + dir[1] * DOOR_LEAF_THICKNESS_M / 2.0,
                                ];
                                let t = [
                                    tip[0] + dir[0] * DOOR_LEAF_THICKNESS_M / 2.0,
                                    tip[1] + dir[1] * DOOR_LEAF_THICKNESS_M / 2.0,
                                ];
                                out.push(leaf(h, t, true));
                            }
                        }
                    }
                    OpeningKind::Window(wj) => {
                        let w = &scene.windows[wj];
                        let z0 = w.sill_m.min(height);
                        let z1 = (w.sill_m + w.height_m).min(height);
                        solid(o.s0, o.s1, 0.0, z0, &mut out);
                        solid(o.s0, o.s1, z1, height, &mut out);
                        out.push(Block {
                            a: at(o.s0),
                            b: at(o.s1),
                            thickness_m: GLAZING_THICKNESS_M,
                            z0_m: z0,
                            z1_m: z1,
                            material: w.material.clone(),
                            part: Part::Glazing { window: wj },
                        });
                    }
                }
                cursor = cursor.max(o.s1);
            }
            solid(cursor, len + ext1, 0.0, height, &mut out);
        }
    }
    out
}

/// The doors and windows whose centre lies on segment `a`–`b` of a wall `thickness_m` thick,
/// as spans along it (metres from `a`), clipped to the segment.
fn openings_on(scene: &Scene, a: [f32; 2], b: [f32; 2], thickness_m: f32) -> Vec<Opening> {
    let len = distance(a, b);
    let mut out = Vec::new();
    let mut add = |at: [f32; 2], width: f32, kind: OpeningKind| {
        if let Some(s) = cut_at(at, a, b, thickness_m) {
            out.push(Opening {
                s0: (s - width / 2.0).max(0.0),
                s1: (s + width / 2.0).min(len),
                kind,
            });
        }
    };
    for (i, d) in scene.doors.iter().enumerate() {
        add(d.at, d.width_m, OpeningKind::Door(i));
    }
    for (i, w) in scene.windows.iter().enumerate() {
        add(w.at, w.width_m, OpeningKind::Window(i));
    }
    out
}

/// Where an opening centred at `at` cuts the segment `a`–`b` of a wall `thickness_m` thick,
/// in metres from `a`: `None` when its centre is not on the segment.
fn cut_at(at: [f32; 2], a: [f32; 2], b: [f32; 2], thickness_m: f32) -> Option<f32> {
    let (d, t) = point_segment_distance(at, a, b);
    (d <= thickness_m / 2.0 + ON_WALL_TOLERANCE_M && t > 0.0 && t < 1.0).then(|| t * distance(a, b))
}

/// A wall segment an opening is cut into.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cut {
    /// Index into `Scene::walls`.
    pub wall: usize,
    /// Index into that wall's `segments()`.
    pub segment: usize,
    /// Where the opening's centre falls along the segment, in metres from its start.
    pub s_m: f32,
    /// Length of the segment, in metres.
    pub length_m: f32,
}

/// Every wall segment that an opening centred at `at` is cut into, by the rule
/// [`wall_blocks`] cuts with (one for a well-placed door or window).
pub fn cuts_at(scene: &Scene, at: [f32; 2]) -> Vec<Cut> {
    let mut out = Vec::new();
    for (wall, w) in scene.walls.iter().enumerate() {
        for (segment, (a, b)) in w.segments().into_iter().enumerate() {
            if let Some(s_m) = cut_at(at, a, b, w.thickness_m) {
                out.push(Cut {
                    wall,
                    segment,
                    s_m,
                    length_m: distance(a, b),
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    const SCENE: &str = r##"
name = "t"
outline = [[0, 0], [10, 0], [10, 5], [0, 5]]
[materials.concrete]
radio = { loss_2g4_db = 12, loss_5g_db = 17 }
[materials.wood]
[materials.glass]
[[walls]]
points = [[0, 2], [10, 2]]
thickness_m = 0.2
material = "concrete"
[[doors]]
at = [3, 2]
width_m = 1.0
leaf = "wood"
state = "closed"
[[windows]]
at = [7, 2]
width_m = 2.0
"##;

    #[test]
    fn a_wall_with_a_door_and_a_window_is_cut_into_its_pieces() {
        let scene = Scene::parse(SCENE, Path::new("t.toml")).unwrap();
        let blocks = wall_blocks(&scene);
        let full: Vec<_> = blocks
            .iter()
            .filter(|b| matches!(b.part, Part::Wall { .. }) && b.z0_m == 0.0 && b.z1_m == 3.0)
            .collect();
        // Solid: 0–2.5, 3.5–6, 8–10.
        let mut lens: Vec<f32> = full.iter().map(|b| b.length_m()).collect();
        lens.sort_by(f32::total_cmp);
        assert_eq!(lens.len(), 3);
        assert!(
            (lens[0] - 2.0).abs() < 1e-4
                && (lens[1] - 2.5).abs() < 1e-4
                && (lens[2] - 2.5).abs() < 1e-4,
            "{lens:?}"
        );
        let leaf = blocks
            .iter()
            .find(|b| matches!(b.part, Part::DoorLeaf { open: false, .. }))
            .unwrap();
        assert!((leaf.length_m() - 1.0).abs() < 1e-4 && (leaf.z1_m - 2.1).abs() < 1e-6);
        let glass = blocks
            .iter()
            .find(|b| matches!(b.part, Part::Glazing { .. }))
            .unwrap();
        assert!((glass.z0_m - 0.9).abs() < 1e-6 && (glass.z1_m - 2.3).abs() < 1e-6);
        // Lintel above the door, sill and head of the window.
        assert_eq!(
            blocks
                .iter()
                .filter(|b| matches!(b.part, Part::Wall { .. }))
                .count(),
            6
        );
    }
}
