//! The scene: one building floor as data (TOML through serde), and the validation of what
//! needs no geometry built (references, ranges, the layout's rules). What needs the world
//! built (the robot fits at every survey point, every AP hangs free) is checked where the
//! world is built: [`crate::World::checked`].
//!
//! Coordinates: x east, y north, z up, metres, origin at the floor's south-west corner;
//! angles counter-clockwise from +x. `scenes/README.md` documents every field.

mod access_point;
mod element;
mod error;
mod furniture;
pub mod layout;
mod material;
pub mod radio;
mod room;
mod survey;
mod validate;
mod validate_layout;
mod wall;

pub use access_point::{AccessPoint, Band, Bssid, LogicalAp};
pub use element::Element;
pub(crate) use error::toml_error;
pub use error::SceneError;
pub use furniture::{Furniture, FurnitureKind, Repeat, Shape, ShapeKind};
pub use material::{parse_hex_color, Appearance, Material, RadioLoss, Texture};
pub use radio::RadioParams;
pub use room::{Poster, Room, RoomKind};
pub use survey::{grid_axis, SurveyArea, SurveyPoint, SurveySpec};
pub use validate_layout::furniture_placement_problem;
pub use wall::{Door, DoorState, Wall, Window};

use crate::geometry::{bounds, point_in_polygon};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// One building floor: outline, walls, doors, windows, rooms, furniture, APs, survey points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name of the floor.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Outline of the floor `[x, y]`, in metres: a simple polygon.
    pub outline: Vec<[f32; 2]>,
    /// Floor-to-ceiling height, in metres.
    #[serde(default = "default_ceiling_height")]
    pub ceiling_height_m: f32,
    /// Default ceiling finish (material key).
    #[serde(default)]
    pub ceiling: Option<String>,
    /// Radio propagation settings.
    #[serde(default)]
    pub radio: RadioParams,
    /// Material table: radio losses and appearance, by name.
    pub materials: BTreeMap<String, Material>,
    /// Walls.
    #[serde(default)]
    pub walls: Vec<Wall>,
    /// Doors cut into walls.
    #[serde(default)]
    pub doors: Vec<Door>,
    /// Windows cut into walls.
    #[serde(default)]
    pub windows: Vec<Window>,
    /// Named rooms.
    #[serde(default)]
    pub rooms: Vec<Room>,
    /// Posters and notices on wall faces.
    #[serde(default)]
    pub posters: Vec<Poster>,
    /// Furniture.
    #[serde(default)]
    pub furniture: Vec<Furniture>,
    /// Physical access points.
    #[serde(default)]
    pub access_points: Vec<AccessPoint>,
    /// Survey points.
    #[serde(default)]
    pub survey: SurveySpec,
}

/// Largest scene or scenario file read, in bytes: the teaching building's is 62 kB.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

fn default_ceiling_height() -> f32 {
    3.0
}

impl Scene {
    /// Reads, parses and validates a scene file (all but the checks that need the world:
    /// [`crate::World::checked`], or [`crate::World::load`] for both at once).
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = wivi_dataset::io::read_text(path, MAX_FILE_BYTES)
            .map_err(|m| SceneError::new(path, "", m))?;
        Scene::parse(&text, path)
    }

    /// The checks of [`Scene::parse`] on the access points alone (ids, positions inside the
    /// outline and under the ceiling, powers, BSSIDs): what a change of the APs alone can
    /// break in a scene that passed them all.
    pub fn check_access_points(&self, path: &Path) -> Result<(), SceneError> {
        validate::access_points(self, path)
    }

    /// Parses and validates scene TOML; `path` names the source in errors. The checks that
    /// need the world built are [`crate::World::checked`]'s.
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let scene: Scene = toml::from_str(text).map_err(|e| toml_error(path, text, &e))?;
        validate::validate(&scene, path)?;
        validate_layout::validate_layout(&scene, path)?;
        Ok(scene)
    }

    /// The logical APs (one per BSSID), in scene order: AP by AP, BSSID by BSSID.
    /// This order is the K axis of every RSSI matrix.
    pub fn logical_aps(&self) -> Vec<LogicalAp> {
        let mut out = Vec::new();
        for (physical, ap) in self.access_points.iter().enumerate() {
            for b in &ap.bssids {
                out.push(LogicalAp {
                    bssid: b.bssid.clone(),
                    band: b.band,
                    physical,
                });
            }
        }
        out
    }

    /// The room containing `p`, if any (the first listed when rooms overlap).
    pub fn room_at(&self, p: [f32; 2]) -> Option<&Room> {
        self.rooms.iter().find(|r| point_in_polygon(p, &r.polygon))
    }

    /// A room by name.
    pub fn room(&self, name: &str) -> Option<&Room> {
        self.rooms.iter().find(|r| r.name == name)
    }

    /// The survey points: the explicit list, then each area's grid (points inside the room's
    /// polygon), in file order.
    pub fn survey_points(&self) -> Vec<SurveyPoint> {
        let mut at: Vec<[f32; 2]> = self.survey.points.clone();
        for area in &self.survey.areas {
            let Some(room) = self.room(&area.room) else {
                continue;
            };
            let (lo, hi) = bounds(&room.polygon);
            let ys = grid_axis(lo[1], hi[1], area.spacing_m, area.margin_m);
            let xs = grid_axis(lo[0], hi[0], area.spacing_m, area.margin_m);
            for &y in &ys {
                for &x in &xs {
                    if point_in_polygon([x, y], &room.polygon) {
                        at.push([x, y]);
                    }
                }
            }
        }
        at.into_iter()
            .enumerate()
            .map(|(index, p)| SurveyPoint {
                index,
                at: p,
                room: self.room_at(p).map(|r| r.name.clone()),
            })
            .collect()
    }

    /// Bounding box of the outline: `([min_x, min_y], [max_x, max_y])`, in metres.
    pub fn bounds(&self) -> ([f32; 2], [f32; 2]) {
        bounds(&self.outline)
    }

    /// Height of a wall, in metres (its own or the ceiling's).
    pub fn wall_height(&self, wall: &Wall) -> f32 {
        wall.height_m.unwrap_or(self.ceiling_height_m)
    }
}
