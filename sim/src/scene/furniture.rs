//! Furniture: boxes and cylinders standing on the floor.

use serde::{Deserialize, Serialize};

/// What a piece of furniture is (its look and its role in the scene).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FurnitureKind {
    /// Student or office desk.
    Desk,
    /// Table (cafeteria, study area).
    Table,
    /// Chair or stool.
    Chair,
    /// Bench.
    Bench,
    /// Shelf or bookcase.
    Shelf,
    /// Locker bank.
    Locker,
    /// Vending machine.
    VendingMachine,
    /// Counter (reception, cafeteria).
    Counter,
    /// Sofa.
    Sofa,
    /// Potted plant.
    Plant,
    /// Waste bin.
    Bin,
    /// Whiteboard or blackboard on its stand.
    Whiteboard,
    /// Notice board.
    Noticeboard,
    /// Structural pillar.
    Pillar,
    /// Flight of stairs (a solid block for the robot).
    Stairs,
    /// Anything else.
    Other,
}

/// Geometry of a piece of furniture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Axis-aligned box before the yaw: width (x), depth (y), height (z), in metres.
    Box {
        /// Width, depth and height, in metres.
        size_m: [f32; 3],
    },
    /// Upright cylinder: radius and height, in metres.
    Cylinder {
        /// Radius, in metres.
        radius_m: f32,
        /// Height, in metres.
        height_m: f32,
    },
}

/// Which primitive a piece of furniture is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    /// A box: needs `size_m`.
    Box,
    /// A cylinder: needs `radius_m` and `height_m`.
    Cylinder,
}

/// A piece (or a regular grid of pieces) of furniture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Furniture {
    /// Optional name, used in error messages and by scenario changes (`move F12`).
    #[serde(default)]
    pub id: Option<String>,
    /// What the piece is.
    pub kind: FurnitureKind,
    /// Box or cylinder.
    pub shape: ShapeKind,
    /// Centre of the footprint `[x, y]`, in metres (the first piece when repeated).
    pub at: [f32; 2],
    /// Box size: width, depth, height, in metres.
    #[serde(default)]
    pub size_m: Option<[f32; 3]>,
    /// Cylinder radius, in metres.
    #[serde(default)]
    pub radius_m: Option<f32>,
    /// Cylinder height, in metres.
    #[serde(default)]
    pub height_m: Option<f32>,
    /// Height of the underside above the floor, in metres (wall-mounted boards).
    #[serde(default)]
    pub elevation_m: f32,
    /// Rotation about the vertical, counter-clockwise, in degrees.
    #[serde(default)]
    pub yaw_deg: f32,
    /// Key into the material table.
    pub material: String,
    /// Repeat the piece on a grid (rows of desks).
    #[serde(default)]
    pub repeat: Option<Repeat>,
}

/// A regular grid of copies of one piece.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Repeat {
    /// Number of copies along x and along y.
    pub count: [u32; 2],
    /// Spacing between copies along x and along y, in metres.
    pub step_m: [f32; 2],
}

impl Furniture {
    /// The piece's shape; `None` when the fields its `shape` needs are missing.
    pub fn geometry(&self) -> Option<Shape> {
        match self.shape {
            ShapeKind::Box => self.size_m.map(|size_m| Shape::Box { size_m }),
            ShapeKind::Cylinder => match (self.radius_m, self.height_m) {
                (Some(radius_m), Some(height_m)) => Some(Shape::Cylinder { radius_m, height_m }),
                _ => None,
            },
        }
    }

    /// Footprint centres of every copy, in metres.
    pub fn centres(&self) -> Vec<[f32; 2]> {
        let Some(rep) = self.repeat else {
            return vec![self.at];
        };
        let mut out = Vec::with_capacity((rep.count[0] * rep.count[1]) as usize);
        for j in 0..rep.count[1] {
            for i in 0..rep.count[0] {
                out.push([
                    self.at[0] + i as f32 * rep.step_m[0],
                    self.at[1] + j as f32 * rep.step_m[1],
                ]);
            }
        }
        out
    }
}
