//! Checks of a scene that need its world built: where the robot must fit, where the APs
//! hang. Run by [`World::checked`] on a scene that `Scene::parse` accepted (every field in
//! range), on the world that is then kept.

use super::{World, ROBOT_RADIUS_M};
use crate::geometry::{bounds, distance, point_in_polygon};
use crate::scene::{grid_axis, Scene, SceneError};
use std::path::Path;

/// Closest two survey points may be, in metres: closer, they would be one cell twice.
const MIN_SURVEY_SPACING_M: f32 = 0.05;

/// Validates what needs the world: every survey point leaves room for the robot (and is
/// not another's place); every AP hangs in the air, not inside a wall.
pub(super) fn check_scene(world: &World, scene: &Scene, path: &Path) -> Result<(), SceneError> {
    survey_points_fit(world, scene, path)?;
    aps_hang_free(world, scene, path)
}

/// Every survey point, listed or on an area's grid, leaves room for the robot and is no other
/// point's place; every area's grid has a point, inside the outline.
fn survey_points_fit(world: &World, scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let hits = |p: [f32; 2]| -> Option<String> {
        let hit = world.footprint_hits(p, ROBOT_RADIUS_M);
        let first = *hit.first()?;
        let mut s = scene.describe(world.solids()[first].element);
        if hit.len() > 1 {
            s += &format!(" and {} more", hit.len() - 1);
        }
        Some(s)
    };

    let mut seen: Vec<([f32; 2], String)> = Vec::new();
    let mut check_new = |field: &str, p: [f32; 2]| -> Result<(), SceneError> {
        if let Some((_, other)) = seen
            .iter()
            .find(|(q, _)| distance(p, *q) < MIN_SURVEY_SPACING_M)
        {
            return Err(SceneError::new(
                path,
                field,
                format!("survey point {} is the same place as {other}", xy(p)),
            ));
        }
        seen.push((p, format!("{field} {}", xy(p))));
        Ok(())
    };

    for (i, &p) in scene.survey.points.iter().enumerate() {
        let field = format!("survey.points[{i}]");
        if let Some(what) = hits(p) {
            return Err(SceneError::new(
                path,
                field,
                format!(
                    "the robot (radius {ROBOT_RADIUS_M} m) does not fit at [{}, {}]: it hits {what}",
                    p[0], p[1]
                ),
            ));
        }
        check_new(&field, p)?;
    }
    for (i, area) in scene.survey.areas.iter().enumerate() {
        let field = format!("survey.areas[{i}] (room \"{}\")", area.room);
        let Some(room) = scene.room(&area.room) else {
            continue;
        };
        let (lo, hi) = bounds(&room.polygon);
        let mut any = false;
        for y in grid_axis(lo[1], hi[1], area.spacing_m, area.margin_m) {
            for x in grid_axis(lo[0], hi[0], area.spacing_m, area.margin_m) {
                if !point_in_polygon([x, y], &room.polygon) {
                    continue;
                }
                any = true;
                if let Some(what) = hits([x, y]) {
                    return Err(SceneError::new(
                        path,
                        &field,
                        format!(
                            "the robot (radius {ROBOT_RADIUS_M} m) does not fit at grid point {}: it hits {what}",
                            xy([x, y])
                        ),
                    ));
                }
                if !point_in_polygon([x, y], &scene.outline) {
                    return Err(SceneError::new(
                        path,
                        &field,
                        format!("grid point {} is outside the floor outline", xy([x, y])),
                    ));
                }
                check_new(&field, [x, y])?;
            }
        }
        if !any {
            return Err(SceneError::new(
                path,
                &field,
                format!(
                    "no grid point falls inside the room at spacing {} m and margin {} m",
                    area.spacing_m, area.margin_m
                ),
            ));
        }
    }
    Ok(())
}

/// Every AP hangs in the air, inside no wall, glazing, door leaf or piece of furniture.
pub(super) fn aps_hang_free(world: &World, scene: &Scene, path: &Path) -> Result<(), SceneError> {
    for (i, ap) in scene.access_points.iter().enumerate() {
        let at = [ap.at[0], ap.at[1], ap.height_m];
        // A vertical probe of 2 cm through the antenna: inside a solid, it crosses it.
        let mut out = Vec::new();
        world.segment_crossings(
            [at[0], at[1], at[2] - 0.01],
            [at[0], at[1], at[2] + 0.01],
            &mut out,
        );
        if let Some(c) = out.first() {
            return Err(SceneError::new(
                path,
                format!("access_points[{i}] (\"{}\").at", ap.id),
                format!(
                    "AP at [{}, {}, {} m high] is inside {}",
                    at[0],
                    at[1],
                    at[2],
                    scene.describe(c.part)
                ),
            ));
        }
    }
    Ok(())
}

/// A computed point for people: `[4.52, 3.633]`, millimetres at most.
fn xy(p: [f32; 2]) -> String {
    let short = |v: f32| {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    };
    format!("[{}, {}]", short(p[0]), short(p[1]))
}
