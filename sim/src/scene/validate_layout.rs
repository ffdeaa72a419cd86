//! Checks of how a scene's parts sit together on the floor plan: polygons that do not cross
//! themselves, rooms within the outline, each door and window cut into one wall segment and
//! clear of the others' openings, posters on a wall face, furniture inside the outline, clear of
//! the walls and of its own copies. Runs after `validate`, on a scene whose fields are all in
//! range.

use super::layout::{cuts_at, wall_blocks, Cut, Part};
use super::Element;
use super::{Furniture, Scene, SceneError, Shape};
use crate::geometry::{distance, inside_or_on, point_in_polygon, self_intersection, Rect};
use std::path::Path;

/// How far a room's vertex or a piece of furniture may reach beyond the outline, in metres
/// (a centimetre of rounding in hand-written coordinates).
const OUTLINE_TOLERANCE_M: f32 = 0.01;
/// How far a poster may hang off a wall's face, in metres (as a door's centre may lie off a
/// wall's centreline: `layout`'s tolerance).
const FACE_TOLERANCE_M: f32 = 0.05;
/// How deep furniture may reach into a wall or its own copies into each other, in metres: a
/// piece set against a wall touches it.
const OVERLAP_TOLERANCE_M: f32 = 0.02;
/// How much two openings on one wall segment may overlap, in metres.
const OPENING_OVERLAP_M: f32 = 0.01;

/// `[4.52, 3.6]`: a point as people read it, millimetres at most.
fn xy(p: [f32; 2]) -> String {
    let short = |v: f32| {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    format!("[{}, {}]", short(p[0]), short(p[1]))
}

/// `walls[3]`, or `walls[3] ("W12")` when the item has a name.
fn item(list: &str, i: usize, id: Option<&str>) -> String {
    match id {
        Some(id) => format!("{list}[{i}] (\"{id}\")"),
        None => format!("{list}[{i}]"),
    }
}

/// A polygon (the outline, a room) must be simple: no edge may cross or touch another but
/// its neighbours at their shared vertex.
pub(super) fn simple_polygon(
    path: &Path,
    field: &str,
    poly: &[[f32; 2]],
) -> Result<(), SceneError> {
    let Some((i, j)) = self_intersection(poly) else {
        return Ok(());
    };
    let n = poly.len();
    let edge = |k: usize| format!("{} ({} to {})", k, xy(poly[k]), xy(poly[(k + 1) % n]));
    Err(SceneError::new(
        path,
        field,
        format!(
            "crosses itself: edges {} and {} meet (a polygon's edges may meet only at their shared corners)",
            edge(i),
            edge(j)
        ),
    ))
}

/// Validates how the parts of `scene` sit together, naming `path` and the field of the first
/// problem found.
pub(super) fn validate_layout(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    rooms_in_outline(scene, path)?;
    openings(scene, path)?;
    posters_on_walls(scene, path)?;
    let walls = WallFootprints::new(scene);
    for (i, f) in scene.furniture.iter().enumerate() {
        let field = item("furniture", i, f.id.as_deref());
        if let Some((sub, message)) = copies_overlap(f) {
            return Err(SceneError::new(path, format!("{field}.{sub}"), message));
        }
        for (copy, at) in f.centres().into_iter().enumerate() {
            if let Some(message) = walls.placement_problem(scene, f, at) {
                let (sub, message) = if copy == 0 {
                    ("at", message)
                } else {
                    ("repeat", format!("copy {copy} at {}: {message}", xy(at)))
                };
                return Err(SceneError::new(path, format!("{field}.{sub}"), message));
            }
        }
    }
    Ok(())
}

/// What is wrong with piece `index` of `scene` standing where the scene puts it (every copy),
/// if anything: the scenario's furniture moves are held to the scene's own rule.
pub fn furniture_placement_problem(scene: &Scene, index: usize) -> Option<String> {
    let f = scene.furniture.get(index)?;
    let walls = WallFootprints::new(scene);
    f.centres().into_iter().enumerate().find_map(|(copy, at)| {
        walls.placement_problem(scene, f, at).map(|m| match copy {
            0 => m,
            _ => format!("copy {copy} at {}: {m}", xy(at)),
        })
    })
}

/// Every room lies within the outline: its corners and the midpoints of its edges inside or
/// on it, no edge crossing it.
fn rooms_in_outline(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let outline = &scene.outline;
    for (i, r) in scene.rooms.iter().enumerate() {
        let n = r.polygon.len();
        for k in 0..n {
            let (a, b) = (r.polygon[k], r.polygon[(k + 1) % n]);
            let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            for p in [a, mid] {
                if !inside_or_on(p, outline, OUTLINE_TOLERANCE_M) {
                    return Err(SceneError::new(
                        path,
                        format!("{}.polygon", item("rooms", i, Some(&r.name))),
                        format!(
                            "reaches outside the floor outline at {} (a room lies within the outline)",
                            xy(p)
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// An opening of a door or window, for the checks.
struct OpeningAt {
    field: String,
    at: [f32; 2],
    width_m: f32,
    cut: Cut,
}

/// Each door and window is cut into exactly one wall segment, and no two openings on a
/// segment overlap.
fn openings(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    let mut list: Vec<OpeningAt> = Vec::new();
    let all = scene
        .doors
        .iter()
        .enumerate()
        .map(|(i, d)| (item("doors", i, d.id.as_deref()), d.at, d.width_m))
        .chain(
            scene
                .windows
                .iter()
                .enumerate()
                .map(|(i, w)| (item("windows", i, w.id.as_deref()), w.at, w.width_m)),
        );
    let wall_name = |c: &Cut| {
        let w = &scene.walls[c.wall];
        let name = item("walls", c.wall, w.id.as_deref());
        if w.segments().len() > 1 {
            format!("{name} (segment {})", c.segment)
        } else {
            name
        }
    };
    for (field, at, width_m) in all {
        let cuts = cuts_at(scene, at);
        match cuts.as_slice() {
            [] => {
                return Err(SceneError::new(
                    path,
                    format!("{field}.at"),
                    format!(
                        "{} is at the very end of a wall, where no opening is cut (move it along the wall)",
                        xy(at)
                    ),
                ))
            }
            [cut] => list.push(OpeningAt {
                field,
                at,
                width_m,
                cut: *cut,
            }),
            [first, second, ..] => {
                return Err(SceneError::new(
                    path,
                    format!("{field}.at"),
                    format!(
                        "{} lies on {} and on {}, so an opening would be cut into both (move it along its wall, away from the joint)",
                        xy(at),
                        wall_name(first),
                        wall_name(second)
                    ),
                ))
            }
        }
    }
    for (j, b) in list.iter().enumerate() {
        for a in &list[..j] {
            if (a.cut.wall, a.cut.segment) != (b.cut.wall, b.cut.segment) {
                continue;
            }
            let span = |o: &OpeningAt| {
                (
                    (o.cut.s_m - o.width_m / 2.0).max(0.0),
                    (o.cut.s_m + o.width_m / 2.0).min(o.cut.length_m),
                )
            };
            let ((a0, a1), (b0, b1)) = (span(a), span(b));
            if a1.min(b1) - a0.max(b0) > OPENING_OVERLAP_M {
                return Err(SceneError::new(
                    path,
                    format!("{}.at", b.field),
                    format!(
                        "its opening at {} overlaps that of {} at {} in {}",
                        xy(b.at),
                        a.field,
                        xy(a.at),
                        wall_name(&b.cut)
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Every poster hangs on a wall's face (within 5 cm of it, along the wall or its corner
/// extensions), facing away from the wall.
fn posters_on_walls(scene: &Scene, path: &Path) -> Result<(), SceneError> {
    for (i, p) in scene.posters.iter().enumerate() {
        let facing = {
            let a = p.facing_deg.to_radians();
            [a.cos(), a.sin()]
        };
        let mut on_face = false;
        let mut backwards: Option<usize> = None;
        for (wi, w) in scene.walls.iter().enumerate() {
            let segs = w.segments();
            let n = segs.len();
            for (si, &(a, b)) in segs.iter().enumerate() {
                let len = distance(a, b);
                let dir = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
                let d = [p.at[0] - a[0], p.at[1] - a[1]];
                let s = d[0] * dir[0] + d[1] * dir[1];
                let off = -d[0] * dir[1] + d[1] * dir[0];
                let half = w.thickness_m / 2.0;
                let ext0 = if w.closed || si > 0 { half } else { 0.0 };
                let ext1 = if w.closed || si + 1 < n { half } else { 0.0 };
                let along = s >= -ext0 - FACE_TOLERANCE_M && s <= len + ext1 + FACE_TOLERANCE_M;
                if !along || (off.abs() - half).abs() > FACE_TOLERANCE_M {
                    continue;
                }
                // The face's outward normal: to the left of a→b when the poster is there.
                let side = off.signum();
                let normal = [-dir[1] * side, dir[0] * side];
                if normal[0] * facing[0] + normal[1] * facing[1] > 0.0 {
                    on_face = true;
                } else {
                    backwards.get_or_insert(wi);
                }
            }
        }
        if on_face {
            continue;
        }
        let field = item("posters", i, Some(&p.id));
        let message = match backwards {
            Some(wi) => format!(
                "faces into {} at {}: a poster faces away from the wall it hangs on",
                item("walls", wi, scene.walls[wi].id.as_deref()),
                xy(p.at)
            ),
            None => format!(
                "{} is on no wall's face (a poster hangs within {FACE_TOLERANCE_M} m of a wall's face)",
                xy(p.at)
            ),
        };
        let sub = if backwards.is_some() {
            "facing_deg"
        } else {
            "at"
        };
        return Err(SceneError::new(path, format!("{field}.{sub}"), message));
    }
    Ok(())
}

/// A piece's footprint on the floor at `at`.
enum Footprint {
    Rect(Rect),
    Disc { centre: [f32; 2], radius_m: f32 },
}

impl Footprint {
    fn of(f: &Furniture, at: [f32; 2]) -> Option<(Footprint, f32)> {
        Some(match f.geometry()? {
            Shape::Box { size_m } => {
                let a = f.yaw_deg.to_radians();
                (
                    Footprint::Rect(Rect {
                        centre: at,
                        half_m: [size_m[0] / 2.0, size_m[1] / 2.0],
                        axis: [a.cos(), a.sin()],
                    }),
                    size_m[2],
                )
            }
            Shape::Cylinder { radius_m, height_m } => (
                Footprint::Disc {
                    centre: at,
                    radius_m,
                },
                height_m,
            ),
        })
    }

    /// Points of the footprint's edge: a box's corners, eight points round a cylinder.
    fn rim(&self) -> Vec<[f32; 2]> {
        match self {
            Footprint::Rect(r) => r.corners().to_vec(),
            Footprint::Disc { centre, radius_m } => (0..8)
                .map(|k| {
                    let a = k as f32 * std::f32::consts::FRAC_PI_4;
                    [
                        centre[0] + radius_m * a.cos(),
                        centre[1] + radius_m * a.sin(),
                    ]
                })
                .collect(),
        }
    }

    fn overlaps(&self, block: &Rect, margin_m: f32) -> bool {
        match self {
            Footprint::Rect(r) => r.overlaps(block, margin_m),
            Footprint::Disc { centre, radius_m } => {
                block.overlaps_disc(*centre, *radius_m, margin_m)
            }
        }
    }
}

/// Neighbouring copies of a repeated piece may not overlap one another (a step of 0 stacks
/// every copy in one place): the step along each repeated axis is at least the piece's size.
fn copies_overlap(f: &Furniture) -> Option<(&'static str, String)> {
    let rep = f.repeat?;
    let (one, _) = Footprint::of(f, [0.0, 0.0])?;
    let mut offsets: Vec<([f32; 2], String)> = Vec::new();
    if rep.count[0] > 1 {
        offsets.push(([rep.step_m[0], 0.0], "along x".into()));
    }
    if rep.count[1] > 1 {
        offsets.push(([0.0, rep.step_m[1]], "along y".into()));
    }
    if rep.count[0] > 1 && rep.count[1] > 1 {
        offsets.push((rep.step_m, "diagonally".into()));
        offsets.push(([rep.step_m[0], -rep.step_m[1]], "diagonally".into()));
    }
    let copies = rep.count[0] as u64 * rep.count[1] as u64;
    for (d, how) in offsets {
        let overlap = match &one {
            Footprint::Rect(r) => r.overlaps(&Rect { centre: d, ..*r }, OVERLAP_TOLERANCE_M),
            Footprint::Disc { radius_m, .. } => {
                d[0].hypot(d[1]) < 2.0 * radius_m - OVERLAP_TOLERANCE_M
            }
        };
        if overlap {
            return Some((
                "repeat.step_m",
                format!(
                    "stacks its {copies} copies into one another: neighbours {how} are {} m apart, closer than the piece's size (each step must be at least the piece's width or depth)",
                    d[0].hypot(d[1])
                ),
            ));
        }
    }
    None
}

/// The solid footprints of the walls (wall pieces and glazing, not door leaves), with their
/// heights.
struct WallFootprints {
    blocks: Vec<(Rect, f32, f32, Part)>,
}

impl WallFootprints {
    fn new(scene: &Scene) -> WallFootprints {
        let blocks = wall_blocks(scene)
            .into_iter()
            .filter(|b| matches!(b.part, Part::Wall { .. } | Part::Glazing { .. }))
            .filter(|b| b.length_m() > 1e-4)
            .map(|b| {
                (
                    Rect::of_segment(b.a, b.b, b.thickness_m),
                    b.z0_m,
                    b.z1_m,
                    b.part,
                )
            })
            .collect();
        WallFootprints { blocks }
    }

    /// Why piece `f` cannot stand with its footprint centred at `at`: it reaches outside the
    /// outline, or into a wall.
    fn placement_problem(&self, scene: &Scene, f: &Furniture, at: [f32; 2]) -> Option<String> {
        let (foot, height_m) = Footprint::of(f, at)?;
        if let Some(p) = foot
            .rim()
            .into_iter()
            .find(|&p| !inside_or_on(p, &scene.outline, OUTLINE_TOLERANCE_M))
        {
            return Some(format!(
                "the piece reaches outside the floor outline at {}",
                xy(p)
            ));
        }
        if !point_in_polygon(at, &scene.outline) {
            return Some(format!("{} is outside the floor outline", xy(at)));
        }
        let (z0, z1) = (f.elevation_m, f.elevation_m + height_m);
        self.blocks
            .iter()
            .find(|(rect, b0, b1, _)| {
                z1.min(*b1) - z0.max(*b0) > OVERLAP_TOLERANCE_M
                    && foot.overlaps(rect, OVERLAP_TOLERANCE_M)
            })
            .map(|(_, _, _, part)| {
                format!(
                    "the piece stands inside {} (it may touch a wall, not reach into it)",
                    scene.describe(Element::Block(*part))
                )
            })
    }
}
