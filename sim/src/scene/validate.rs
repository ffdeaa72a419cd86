//! Checks a parsed scene for what serde cannot: references, ranges, geometry.

use super::*;
use crate::geometry::{point_segment_distance, polygon_signed_area};
use std::collections::HashSet;

/// Shortest wall segment accepted, in metres.
const MIN_SEGMENT_M: f32 = 0.01;
/// Largest coordinate or length accepted, in metres: one building floor fits in a kilometre.
const MAX_COORDINATE_M: f32 = 1000.0;
/// Most copies one piece of furniture's `repeat` may make.
const MAX_COPIES: u64 = 10_000;
/// Most pieces of furniture a scene may hold, copies included.
const MAX_PIECES: u64 = 100_000;
/// Closest spacing of a survey grid, in metres.
const MIN_SURVEY_SPACING_M: f32 = 0.1;
/// Most grid points one survey area may make.
const MAX_AREA_POINTS: f32 = 100_000.0;

/// Validates `scene`, naming `path` and the field in the first problem found. The checks run
/// type by type, always in this order (outline, materials, walls, doors, windows, rooms,
/// posters, furniture, APs, survey), so a scene with several problems is always refused for
/// the same one.
pub(super) fn validate(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    outline(scene, path)?;
    materials(scene, path)?;
    if let Some(c) = &scene.ceiling {
        known_material(scene, path, "ceiling".into(), c)?;
    }
    walls(scene, path)?;
    doors(scene, path)?;
    windows(scene, path)?;
    rooms(scene, path)?;
    posters(scene, path)?;
    furniture(scene, path)?;
    access_points(scene, path)?;
    survey(scene, path)
}

/// The floor outline (a simple polygon enclosing some area), the ceiling height and the
/// radio settings.
fn outline(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let err = |field: String, msg: String| Err(SceneError::new(path, field, msg));
    if scene.outline.len() < 3 {
        return err(
            "outline".into(),
            format!("needs at least 3 points, has {}", scene.outline.len()),
        );
    }
    check_points(path, "outline", &scene.outline)?;
    super::validate_layout::simple_polygon(path, "outline", &scene.outline)?;
    if polygon_signed_area(&scene.outline).abs() < 1.0 {
        return err("outline".into(), "encloses no area".into());
    }
    positive(path, "ceiling_height_m", scene.ceiling_height_m)?;
    if let Err(e) = scene.radio.check() {
        return err(format!("radio.{}", e.field), e.message);
    }
    Ok(())
}

/// Every material's radio losses and appearance.
fn materials(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let err = |field: String, msg: String| Err(SceneError::new(path, field, msg));
    for (name, m) in &scene.materials {
        let field = format!("materials.{name}");
        for (band, v) in [
            ("loss_2g4_db", m.radio.loss_2g4_db),
            ("loss_5g_db", m.radio.loss_5g_db),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return err(
                    format!("{field}.radio.{band}"),
                    format!("must be a loss of 0 dB or more, is {v}"),
                );
            }
        }
        if let Some(t) = m.radio.reference_thickness_m {
            positive(path, &format!("{field}.radio.reference_thickness_m"), t)?;
        }
        if parse_hex_color(&m.appearance.color).is_none() {
            return err(
                format!("{field}.appearance.color"),
                format!("must be a colour #rrggbb, is \"{}\"", m.appearance.color),
            );
        }
        positive(
            path,
            &format!("{field}.appearance.pattern_m"),
            m.appearance.pattern_m,
        )?;
    }
    Ok(())
}

/// `key` names a material of the scene's table, or an error naming `field`.
fn known_material(scene: &Scene, path: &Path, field: String, key: &str) -> Result<(), SceneError> {
    if scene.materials.contains_key(key) {
        Ok(())
    } else {
        Err(SceneError::new(
            path,
            field,
            format!("unknown material \"{key}\""),
        ))
    }
}

/// Every wall: its points (no segment of zero length), thickness, height and material.
fn walls(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let err = |field: String, msg: String| Err(SceneError::new(path, field, msg));
    for (i, w) in scene.walls.iter().enumerate() {
        let field = item("walls", i, w.id.as_deref());
        if w.points.len() < 2 {
            return err(
                format!("{field}.points"),
                format!("needs at least 2 points, has {}", w.points.len()),
            );
        }
        check_points(path, &format!("{field}.points"), &w.points)?;
        for (a, b) in w.segments() {
            let len = crate::geometry::distance(a, b);
            if len < MIN_SEGMENT_M {
                return err(
                    format!("{field}.points"),
                    format!("wall has a segment of zero length at [{}, {}]", a[0], a[1]),
                );
            }
        }
        positive(path, &format!("{field}.thickness_m"), w.thickness_m)?;
        if let Some(h) = w.height_m {
            positive(path, &format!("{field}.height_m"), h)?;
            if h > scene.ceiling_height_m {
                return err(
                    format!("{field}.height_m"),
                    format!(
                        "a wall of {h} m is higher than the {} m ceiling",
                        scene.ceiling_height_m
                    ),
                );
            }
        }
        known_material(scene, path, format!("{field}.material"), &w.material)?;
    }
    Ok(())
}

/// Every door: on a wall long enough for it, its size and its leaf's material.
fn doors(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    for (i, d) in scene.doors.iter().enumerate() {
        let field = item("doors", i, d.id.as_deref());
        check_points(path, &format!("{field}.at"), &[d.at])?;
        positive(path, &format!("{field}.width_m"), d.width_m)?;
        positive(path, &format!("{field}.height_m"), d.height_m)?;
        known_material(scene, path, format!("{field}.leaf"), &d.leaf)?;
        on_a_wall(scene, path, &field, d.at, d.width_m)?;
    }
    Ok(())
}

/// Every window: on a wall long enough for it, its size, sill and material.
fn windows(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let err = |field: String, msg: String| Err(SceneError::new(path, field, msg));
    for (i, w) in scene.windows.iter().enumerate() {
        let field = item("windows", i, w.id.as_deref());
        check_points(path, &format!("{field}.at"), &[w.at])?;
        positive(path, &format!("{field}.width_m"), w.width_m)?;
        positive(path, &format!("{field}.height_m"), w.height_m)?;
        if !(w.sill_m.is_finite() && w.sill_m >= 0.0) {
            return err(
                format!("{field}.sill_m"),
                format!("must be 0 m or more, is {}", w.sill_m),
            );
        }
        known_material(scene, path, format!("{field}.material"), &w.material)?;
        on_a_wall(scene, path, &field, w.at, w.width_m)?;
    }
    Ok(())
}

/// Every room: a name used once, a simple polygon, its finishes and light level.
fn rooms(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let err = |field: String, msg: String| Err(SceneError::new(path, field, msg));
    let mut names = HashSet::new();
    for (i, r) in scene.rooms.iter().enumerate() {
        let field = item("rooms", i, Some(&r.name));
        if !names.insert(r.name.as_str()) {
            return err(
                format!("{field}.name"),
                format!("room name \"{}\" is used twice", r.name),
            );
        }
        if r.polygon.len() < 3 {
            return err(
                format!("{field}.polygon"),
                format!("needs at least 3 points, has {}", r.polygon.len()),
            );
        }
        check_points(path, &format!("{field}.polygon"), &r.polygon)?;
        super::validate_layout::simple_polygon(path, &format!("{field}.polygon"), &r.polygon)?;
        known_material(scene, path, format!("{field}.floor"), &r.floor)?;
        if let Some(m) = &r.wall_finish {
            known_material(scene, path, format!("{field}.wall_finish"), m)?;
        }
        if let Some(m) = &r.ceiling {
            known_material(scene, path, format!("{field}.ceiling"), m)?;
        }
        if !(r.light_level.is_finite() && r.light_level >= 0.0) {
            return err(
                format!("{field}.light_level"),
                format!("must be 0 or more, is {}", r.light_level),
            );
        }
    }
    Ok(())
}

/// Every poster: an id used once, where it hangs, its size and facing.
fn posters(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let err = |field: String, msg: String| Err(SceneError::new(path, field, msg));
    let mut ids = HashSet::new();
    for (i, p) in scene.posters.iter().enumerate() {
        let field = item("posters", i, Some(&p.id));
        if !ids.insert(p.id.as_str()) {
            return err(
                format!("{field}.id"),
                format!("poster id \"{}\" is used twice", p.id),
            );
        }
        check_points(path, &format!("{field}.at"), &[p.at])?;
        positive(
            path,
            &format!("{field}.size_m"),
            p.size_m[0].min(p.size_m[1]),
        )?;
        positive(
            path,
            &format!("{field}.size_m"),
            p.size_m[0].max(p.size_m[1]),
        )?;
        finite(
            path,
            &format!("{field}.facing_deg"),
            p.facing_deg,
            "degrees",
        )?;
        positive(path, &format!("{field}.centre_height_m"), p.centre_height_m)?;
    }
    Ok(())
}

/// Every piece of furniture (shape, size, material, yaw, elevation, repeat) and the number
/// of pieces in all.
fn furniture(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let err = |field: String, msg: String| Err(SceneError::new(path, field, msg));
    for (i, f) in scene.furniture.iter().enumerate() {
        let field = item("furniture", i, f.id.as_deref());
        check_points(path, &format!("{field}.at"), &[f.at])?;
        match f.geometry() {
            None => {
                let need = match f.shape {
                    ShapeKind::Box => "size_m",
                    ShapeKind::Cylinder => "radius_m and height_m",
                };
                return err(
                    format!("{field}.shape"),
                    format!("a {:?} needs {need}", f.shape).to_lowercase(),
                );
            }
            Some(Shape::Box { size_m }) => positive(
                path,
                &format!("{field}.size_m"),
                size_m[0].min(size_m[1]).min(size_m[2]),
            )?,
            Some(Shape::Cylinder { radius_m, height_m }) => {
                positive(path, &format!("{field}.radius_m"), radius_m)?;
                positive(path, &format!("{field}.height_m"), height_m)?;
            }
        }
        known_material(scene, path, format!("{field}.material"), &f.material)?;
        finite(path, &format!("{field}.yaw_deg"), f.yaw_deg, "degrees")?;
        if !(f.elevation_m.is_finite() && (0.0..=MAX_COORDINATE_M).contains(&f.elevation_m)) {
            return err(
                format!("{field}.elevation_m"),
                format!("must be 0 m or more, is {}", f.elevation_m),
            );
        }
        if let Some(rep) = f.repeat {
            if rep.count[0] == 0 || rep.count[1] == 0 {
                return err(
                    format!("{field}.repeat.count"),
                    "must be at least 1 along each axis".into(),
                );
            }
            let copies = rep.count[0] as u64 * rep.count[1] as u64;
            if copies > MAX_COPIES {
                return err(
                    format!("{field}.repeat.count"),
                    format!("makes {copies} copies, more than {MAX_COPIES}"),
                );
            }
            for (axis, step) in ["x", "y"].iter().zip(rep.step_m) {
                if !(step.is_finite() && step.abs() <= MAX_COORDINATE_M) {
                    return err(
                        format!("{field}.repeat.step_m"),
                        format!("the step along {axis} must be a length in metres, is {step}"),
                    );
                }
            }
            let last = [
                f.at[0] + (rep.count[0] - 1) as f32 * rep.step_m[0],
                f.at[1] + (rep.count[1] - 1) as f32 * rep.step_m[1],
            ];
            check_points(path, &format!("{field}.repeat"), &[last])?;
        }
    }

    let pieces: u64 = scene
        .furniture
        .iter()
        .map(|f| {
            f.repeat
                .map_or(1, |r| r.count[0] as u64 * r.count[1] as u64)
        })
        .sum();
    if pieces > MAX_PIECES {
        return err(
            "furniture".into(),
            format!("makes {pieces} pieces with their copies, more than {MAX_PIECES}"),
        );
    }
    Ok(())
}

/// Every AP: an id used once, inside the outline and under the ceiling, its powers and its
/// BSSIDs (well formed, each used once in the scene).
pub(super) fn access_points(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let err = |field: String, msg: String| Err(SceneError::new(path, field, msg));
    let mut ap_ids = HashSet::new();
    let mut bssids = HashSet::new();
    for (i, ap) in scene.access_points.iter().enumerate() {
        let field = item("access_points", i, Some(&ap.id));
        if !ap_ids.insert(ap.id.as_str()) {
            return err(
                format!("{field}.id"),
                format!("AP id \"{}\" is used twice", ap.id),
            );
        }
        check_points(path, &format!("{field}.at"), &[ap.at])?;
        if !point_in_polygon(ap.at, &scene.outline) {
            return err(
                format!("{field}.at"),
                format!(
                    "AP at [{}, {}] is outside the floor outline",
                    ap.at[0], ap.at[1]
                ),
            );
        }
        positive(path, &format!("{field}.height_m"), ap.height_m)?;
        if ap.height_m > scene.ceiling_height_m {
            return err(
                format!("{field}.height_m"),
                format!(
                    "AP at {} m is above the {} m ceiling",
                    ap.height_m, scene.ceiling_height_m
                ),
            );
        }
        for (name, v) in [("tx_2g4_dbm", ap.tx_2g4_dbm), ("tx_5g_dbm", ap.tx_5g_dbm)] {
            if !v.is_finite() {
                return err(
                    format!("{field}.{name}"),
                    format!("must be a number, is {v}"),
                );
            }
        }
        if ap.bssids.is_empty() {
            return err(
                format!("{field}.bssids"),
                "an AP must broadcast at least one BSSID".into(),
            );
        }
        for (j, b) in ap.bssids.iter().enumerate() {
            let bf = format!("{field}.bssids[{j}].bssid");
            if !is_mac(&b.bssid) {
                return err(
                    bf,
                    format!(
                        "\"{}\" is not a BSSID of the form aa:bb:cc:dd:ee:ff",
                        b.bssid
                    ),
                );
            }
            if !bssids.insert(b.bssid.to_ascii_lowercase()) {
                return err(bf, format!("duplicate BSSID {}", b.bssid));
            }
        }
    }
    Ok(())
}

/// The survey: listed points inside the outline, areas in known rooms with a spacing that
/// makes a bounded grid.
fn survey(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let err = |field: String, msg: String| Err(SceneError::new(path, field, msg));
    for (i, p) in scene.survey.points.iter().enumerate() {
        let field = format!("survey.points[{i}]");
        check_points(path, &field, &[*p])?;
        if !point_in_polygon(*p, &scene.outline) {
            return err(
                field,
                format!("point [{}, {}] is outside the floor outline", p[0], p[1]),
            );
        }
    }
    for (i, a) in scene.survey.areas.iter().enumerate() {
        let field = format!("survey.areas[{i}]");
        if scene.room(&a.room).is_none() {
            return err(
                format!("{field}.room"),
                format!("unknown room \"{}\"", a.room),
            );
        }
        positive(path, &format!("{field}.spacing_m"), a.spacing_m)?;
        if a.spacing_m < MIN_SURVEY_SPACING_M {
            return err(
                format!("{field}.spacing_m"),
                format!(
                    "must be at least {MIN_SURVEY_SPACING_M} m, is {}",
                    a.spacing_m
                ),
            );
        }
        if !(a.margin_m.is_finite() && (0.0..=MAX_COORDINATE_M).contains(&a.margin_m)) {
            return err(
                format!("{field}.margin_m"),
                format!("must be 0 m or more, is {}", a.margin_m),
            );
        }
        if let Some(room) = scene.room(&a.room) {
            let (lo, hi) = bounds(&room.polygon);
            let cells =
                ((hi[0] - lo[0]) / a.spacing_m + 1.0) * ((hi[1] - lo[1]) / a.spacing_m + 1.0);
            if cells > MAX_AREA_POINTS {
                return err(
                    format!("{field}.spacing_m"),
                    format!(
                        "a spacing of {} m puts about {cells:.0} points in room \"{}\", more than {MAX_AREA_POINTS}",
                        a.spacing_m, a.room
                    ),
                );
            }
        }
    }
    Ok(())
}

/// `walls[3]`, or `walls[3] ("W12")` when the item has a name.
fn item(list: &str, i: usize, id: Option<&str>) -> String {
    match id {
        Some(id) => format!("{list}[{i}] (\"{id}\")"),
        None => format!("{list}[{i}]"),
    }
}

fn positive(path: &Path, field: &str, v: f32) -> Result<(), SceneError> {
    if !(v.is_finite() && v > 0.0) {
        Err(SceneError::new(
            path,
            field,
            format!("must be a positive length, is {v}"),
        ))
    } else if v > MAX_COORDINATE_M {
        Err(SceneError::new(
            path,
            field,
            format!("is {v} m, more than the {MAX_COORDINATE_M} m a floor can span"),
        ))
    } else {
        Ok(())
    }
}

/// A finite number (an angle, a height), or an error naming the field.
fn finite(path: &Path, field: &str, v: f32, unit: &str) -> Result<(), SceneError> {
    if v.is_finite() && v.abs() <= MAX_COORDINATE_M * 360.0 {
        Ok(())
    } else {
        Err(SceneError::new(
            path,
            field,
            format!("must be a number of {unit}, is {v}"),
        ))
    }
}

fn check_points(path: &Path, field: &str, points: &[[f32; 2]]) -> Result<(), SceneError> {
    if let Some(p) = points
        .iter()
        .find(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(SceneError::new(
            path,
            field,
            format!("coordinates must be numbers, found [{}, {}]", p[0], p[1]),
        ));
    }
    match points
        .iter()
        .find(|p| p[0].abs() > MAX_COORDINATE_M || p[1].abs() > MAX_COORDINATE_M)
    {
        Some(p) => Err(SceneError::new(
            path,
            field,
            format!(
                "[{}, {}] is more than {MAX_COORDINATE_M} m from the origin",
                p[0], p[1]
            ),
        )),
        None => Ok(()),
    }
}

/// A door or window must sit on some wall's centreline, and fit within that segment.
fn on_a_wall(
    scene: &Scene,
    path: &Path,
    field: &str,
    at: [f32; 2],
    width_m: f32,
) -> Result<(), SceneError> {
    for w in &scene.walls {
        for (a, b) in w.segments() {
            let (d, t) = point_segment_distance(at, a, b);
            let len = crate::geometry::distance(a, b);
            let along = t * len;
            if d <= w.thickness_m / 2.0 + 0.05
                && along >= width_m / 2.0 - 0.05
                && len - along >= width_m / 2.0 - 0.05
            {
                return Ok(());
            }
        }
    }
    Err(SceneError::new(
        path,
        format!("{field}.at"),
        format!(
            "[{}, {}] is not on a wall long enough for an opening {width_m} m wide",
            at[0], at[1]
        ),
    ))
}

fn is_mac(s: &str) -> bool {
    let parts: Vec<&str> = s.split(':').collect();
    parts.len() == 6
        && parts
            .iter()
            .all(|p| p.len() == 2 && p.chars().all(|c| c.is_ascii_hexdigit()))
}
