//! What a solid of the world is part of, named in the scene's own terms (its lists and
//! indices), and its name for people in error messages.

use super::layout::Part;
use super::Scene;

/// A part of the scene that the world makes a solid of (what a solid is part of).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Element {
    /// A block of the wall layout: a piece of wall, a door leaf or a window's glazing.
    Block(Part),
    /// One copy of a piece of furniture.
    Furniture {
        /// Index into `Scene::furniture`.
        furniture: usize,
        /// Copy of the piece's `repeat` grid, row-major from its first piece (0 when single).
        copy: usize,
    },
}

impl Scene {
    /// A person's name for an element of the scene: `walls[3] ("W-north")`, `the open leaf
    /// of doors[2]`, `furniture[7] ("desks"), copy 5`.
    pub fn describe(&self, element: Element) -> String {
        let named = |list: &str, i: usize, id: Option<&str>| match id {
            Some(id) => format!("{list}[{i}] (\"{id}\")"),
            None => format!("{list}[{i}]"),
        };
        match element {
            Element::Block(Part::Wall { wall }) => named(
                "walls",
                wall,
                self.walls.get(wall).and_then(|w| w.id.as_deref()),
            ),
            Element::Block(Part::DoorLeaf { door, open }) => format!(
                "the {} leaf of {}",
                if open { "open" } else { "closed" },
                named(
                    "doors",
                    door,
                    self.doors.get(door).and_then(|d| d.id.as_deref())
                )
            ),
            Element::Block(Part::Glazing { window }) => format!(
                "the glazing of {}",
                named(
                    "windows",
                    window,
                    self.windows.get(window).and_then(|w| w.id.as_deref())
                )
            ),
            Element::Furniture { furniture, copy } => {
                let f = self.furniture.get(furniture);
                let base = named("furniture", furniture, f.and_then(|f| f.id.as_deref()));
                if f.is_some_and(|f| f.repeat.is_some()) {
                    format!("{base}, copy {copy}")
                } else {
                    base
                }
            }
        }
    }
}
