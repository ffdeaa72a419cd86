//! The scene's meshes, in three groups rebuilt at different times: the building (once), the
//! furniture and posters (when the day's changes move or replace them), the people (per
//! render).
//!
//! The parts: [`builder`] (the vertex, the mesh builder that cuts surfaces for baked light,
//! chunks), [`shapes`] (boxes, prisms, ellipsoids), [`structure`] and [`floor`] (walls,
//! openings, floors, ceilings, lights, backdrop), [`furniture`], [`signage`] (signs and
//! posters), [`people`], and [`visibility`] (which chunks can be seen from where).

pub mod builder;
pub mod floor;
pub mod furniture;
pub mod people;
pub mod shapes;
pub mod signage;
pub mod structure;
pub mod visibility;

use super::conditions::{FurnitureMove, Person};
use super::lighting::LightField;
use crate::scene::Furniture;
use builder::{Mesh, MeshBuilder};
use furniture::add_furniture;
use people::add_person;
use signage::{add_door_signs, add_posters};
use structure::{
    add_backdrop, add_ceiling_lights, add_door_frames, add_floors_and_ceilings, add_walls, Ctx,
};

fn new_builder<'a>(ctx: &Ctx, light: &'a LightField) -> MeshBuilder<'a> {
    MeshBuilder::new(light, ctx.grid, ctx.eye_z_m)
}

/// The building: walls, doors, windows, floors, ceilings, lights, signs, backdrop.
/// Returns the opaque, glass and backdrop meshes.
pub fn building(ctx: &Ctx, light: &LightField) -> [Mesh; 3] {
    let mut b = new_builder(ctx, light);
    add_walls(ctx, &mut b);
    add_door_frames(ctx, &mut b);
    add_floors_and_ceilings(ctx, &mut b);
    add_ceiling_lights(ctx, &mut b);
    add_door_signs(ctx, &mut b);
    add_backdrop(ctx, &mut b);
    let [opaque, glass, sky, _] = b.finish();
    [opaque, glass, sky]
}

/// The scene's furniture with `moves` applied.
pub fn moved_furniture(furniture: &[Furniture], moves: &[FurnitureMove]) -> Vec<Furniture> {
    furniture
        .iter()
        .map(|f| {
            let mut f = f.clone();
            if let Some(m) = moves
                .iter()
                .rev()
                .find(|m| f.id.as_deref() == Some(m.id.as_str()))
            {
                f.at = m.at;
                f.yaw_deg = m.yaw_deg;
            }
            f
        })
        .collect()
}

/// Furniture and posters (opaque): in full, and without detail (legs, handles) for the
/// chunks far from the camera.
pub fn movables(ctx: &Ctx, light: &LightField, moves: &[FurnitureMove]) -> (Mesh, Mesh) {
    let mut b = new_builder(ctx, light);
    add_furniture(ctx, &mut b, &moved_furniture(&ctx.scene.furniture, moves));
    add_posters(ctx, &mut b, &ctx.scene.posters);
    let [near, _, _, far] = b.finish();
    (near, far)
}

/// People (opaque).
pub fn people(ctx: &Ctx, light: &LightField, people: &[Person]) -> Mesh {
    let mut b = new_builder(ctx, light);
    for p in people {
        add_person(&mut b, p, ctx.tex.white);
    }
    let [opaque, _, _, _] = b.finish();
    opaque
}
