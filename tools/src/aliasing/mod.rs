//! The visual aliasing map of a scene: for every survey point, which other survey points its
//! ring of photos looks most like, and how far away they are.
//!
//! The image distance is `visual_nn`'s ([`wivi_localizer::methods::ring_distance`]), so the
//! map explains that baseline: every photo is block-averaged to an 8 × 8 thumbnail per colour
//! channel (values 0–1), and the distance of point A to point B is the sum over A's photos of
//! the squared thumbnail difference to B's photo of the nearest heading. Every ring is taken
//! at the same headings (photo `i` of `n` at `i · 360° / n` from east), so nearest heading is
//! same heading and the distance is symmetric. A point's *look-alikes* are the other points
//! nearest to it by that distance; a *far* look-alike is a nearest one more than
//! [`AliasingSettings::far_m`] away on the floor, a place `visual_nn` would take for another.

mod figure;

pub use figure::{draw_png, DistanceScale};

use anyhow::{bail, Context, Result};
use serde::Serialize;
use wivi_localizer::features::resample::AreaResampler;
use wivi_localizer::methods::{ring_distance, Thumb, DEFAULT_BLOCKS};
use wivi_sim::camera::{Camera, Conditions, Light, View};
use wivi_sim::scene::SurveyPoint;
use wivi_sim::Scene;

/// Settings of an aliasing map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AliasingSettings {
    /// Photos in each point's ring, evenly spaced from east (a survey takes 100).
    pub photos_per_point: usize,
    /// Look-alikes listed per point.
    pub look_alikes: usize,
    /// Floor distance beyond which a nearest look-alike counts as far, in metres.
    pub far_m: f64,
    /// Side of the thumbnails, in blocks (`visual_nn`'s default: 8).
    pub blocks: usize,
}

impl Default for AliasingSettings {
    fn default() -> Self {
        AliasingSettings {
            photos_per_point: 100,
            look_alikes: 3,
            far_m: 5.0,
            blocks: DEFAULT_BLOCKS,
        }
    }
}

/// How the image distance is computed, as written into the JSON file.
pub const IMAGE_DISTANCE: &str = "visual_nn's: each photo block-averaged to blocks x blocks per \
RGB channel (values 0-1); the distance of point A to point B is the sum over A's photos of the \
squared thumbnail difference to B's photo of the nearest heading (every ring at the same \
headings, so the same heading)";

/// One look-alike of a survey point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LookAlike {
    /// The look-alike's index in the scene's survey order.
    pub point: usize,
    /// Its room, if any.
    pub room: Option<String>,
    /// Floor distance between the two points, in metres.
    pub distance_m: f64,
    /// Image distance between their rings (see [`IMAGE_DISTANCE`]).
    pub image_distance: f64,
}

/// A survey point and its look-alikes, nearest first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointLookAlikes {
    /// Index in the scene's survey order.
    pub point: usize,
    /// Position east, in metres.
    pub x_m: f64,
    /// Position north, in metres.
    pub y_m: f64,
    /// Its room, if any.
    pub room: Option<String>,
    /// The other points whose rings are nearest to this one's, nearest first (the first of
    /// equal ones by index).
    pub look_alikes: Vec<LookAlike>,
    /// The most alike of the points within the far distance (its neighbours), to weigh a far
    /// look-alike against: `None` when no point is that near.
    pub nearest_near: Option<LookAlike>,
}

/// Points joined by far nearest look-alikes (each point to its nearest look-alike when that
/// is far; the groups are the connected parts).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FarGroup {
    /// The points, by index.
    pub points: Vec<usize>,
    /// Their rooms, each once, in the order of the points.
    pub rooms: Vec<String>,
    /// Largest floor distance between two of the points, in metres.
    pub span_m: f64,
}

/// What the map finds, in figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AliasingSummary {
    /// Survey points.
    pub points: usize,
    /// The floor distance beyond which a nearest look-alike is far, in metres.
    pub far_m: f64,
    /// Points whose nearest look-alike is far.
    pub far_points: usize,
    /// Those points, by index.
    pub far: Vec<usize>,
    /// The groups they form, by their first point.
    pub groups: Vec<FarGroup>,
}

/// The aliasing map of a scene under one light.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AliasingMap {
    /// The scene's name.
    pub scene: String,
    /// The light condition (`day`, `night`, `off`).
    pub light: String,
    /// Photos in each point's ring.
    pub photos_per_point: usize,
    /// Side of the thumbnails, in blocks.
    pub blocks: usize,
    /// How the image distance is computed.
    pub image_distance: String,
    /// The figures.
    pub summary: AliasingSummary,
    /// Every survey point with its look-alikes, in survey order.
    pub points: Vec<PointLookAlikes>,
}

impl AliasingMap {
    /// The map as pretty JSON with a final newline: the same bytes for the same map.
    pub fn to_json(&self) -> Result<Vec<u8>> {
        let mut json = serde_json::to_vec_pretty(self).context("cannot encode the map as JSON")?;
        json.push(b'\n');
        Ok(json)
    }
}

/// A light condition by its name (`day`, `night`, `off`).
pub fn parse_light(name: &str) -> Result<Light> {
    match Light::ALL.iter().find(|l| l.name() == name) {
        Some(&l) => Ok(l),
        None => bail!("--light \"{name}\" is not a light condition (day, night or off)"),
    }
}

/// The headings of a ring of `n` photos: photo `i` at `i · 360° / n` from east, in radians.
pub fn ring_headings(n: usize) -> Vec<f32> {
    (0..n)
        .map(|i| (i as f64 * std::f64::consts::TAU / n as f64) as f32)
        .collect()
}

/// Rings rendered per camera call (100 photos each: about 10 MB of pixels at 58 × 58).
const RINGS_PER_CALL: usize = 10;

/// Renders the ring of every point of `points` with `camera` under `conditions` and returns
/// each ring's thumbnails. Each ring is one session of the camera: auto exposure settles on
/// its first photo and carries over from one photo to the next, as at a survey point.
pub fn render_rings(
    camera: &mut Camera,
    conditions: &Conditions,
    points: &[SurveyPoint],
    settings: &AliasingSettings,
) -> Result<Vec<Vec<Thumb>>> {
    let n = settings.photos_per_point;
    if n == 0 || settings.blocks == 0 {
        bail!("a ring needs at least one photo and thumbnails of at least one block");
    }
    let side = camera.params().size_px as usize;
    let per = side * side * 3;
    let headings = ring_headings(n);
    let mut resampler = AreaResampler::new(side, settings.blocks);
    let mut rings = Vec::with_capacity(points.len());
    for chunk in points.chunks(RINGS_PER_CALL) {
        let views: Vec<View> = chunk
            .iter()
            .flat_map(|p| {
                headings.iter().map(|&yaw_rad| View {
                    x: p.at[0],
                    y: p.at[1],
                    yaw_rad,
                })
            })
            .collect();
        let mut pixels = camera
            .render_raw(&views, conditions)
            .context("cannot render the photo rings")?;
        for (ring_px, ring_views) in pixels.chunks_mut(n * per).zip(views.chunks(n)) {
            camera.expose(ring_px, ring_views, conditions.frame_seed)?;
            rings.push(
                ring_px
                    .chunks(per)
                    .zip(ring_views)
                    .map(|(px, v)| Thumb::of_photo(px, v.yaw_rad as f64, &mut resampler))
                    .collect(),
            );
        }
    }
    Ok(rings)
}

/// Floor distance between two points, in metres.
fn floor_distance(a: [f32; 2], b: [f32; 2]) -> f64 {
    let (dx, dy) = ((a[0] - b[0]) as f64, (a[1] - b[1]) as f64);
    dx.hypot(dy)
}

/// Rounds `v` to `decimals` places, for files people read (the ranking uses the exact
/// values).
fn round(v: f64, decimals: i32) -> f64 {
    let s = 10f64.powi(decimals);
    (v * s).round() / s
}

/// The aliasing map of the survey `points` of the scene named `scene` from their `rings`
/// (one per point, from [`render_rings`]) under `light`.
pub fn map_from_rings(
    scene: &str,
    light: Light,
    points: &[SurveyPoint],
    rings: &[Vec<Thumb>],
    settings: &AliasingSettings,
) -> Result<AliasingMap> {
    if rings.len() != points.len() || rings.iter().any(|r| r.is_empty()) {
        bail!(
            "{} rings for {} points (each needs at least one photo)",
            rings.len(),
            points.len()
        );
    }
    let n = points.len();
    let mut entries = Vec::with_capacity(n);
    for (i, p) in points.iter().enumerate() {
        let mut others: Vec<(usize, f64)> = (0..n)
            .filter(|&j| j != i)
            .map(|j| (j, ring_distance(&rings[i], &rings[j])))
            .collect();
        others.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        let look_alike = |&(j, d): &(usize, f64)| LookAlike {
            point: points[j].index,
            room: points[j].room.clone(),
            distance_m: round(floor_distance(p.at, points[j].at), 3),
            image_distance: round(d, 4),
        };
        let look_alikes = others
            .iter()
            .take(settings.look_alikes.max(1))
            .map(look_alike)
            .collect();
        let nearest_near = others
            .iter()
            .find(|&&(j, _)| floor_distance(p.at, points[j].at) <= settings.far_m)
            .map(look_alike);
        entries.push(PointLookAlikes {
            point: p.index,
            x_m: round(p.at[0] as f64, 3),
            y_m: round(p.at[1] as f64, 3),
            room: p.room.clone(),
            look_alikes,
            nearest_near,
        });
    }
    let summary = summarize(points, &entries, settings.far_m);
    Ok(AliasingMap {
        scene: scene.to_string(),
        light: light.name().to_string(),
        photos_per_point: rings[0].len(),
        blocks: settings.blocks,
        image_distance: IMAGE_DISTANCE.to_string(),
        summary,
        points: entries,
    })
}

/// The far points of `entries` (their nearest look-alike more than `far_m` away) and the
/// groups the far links join.
fn summarize(points: &[SurveyPoint], entries: &[PointLookAlikes], far_m: f64) -> AliasingSummary {
    let n = entries.len();
    let position = |index: usize| points.iter().position(|p| p.index == index);
    // Union-find over the far links, each root the smallest position of its part.
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut far = Vec::new();
    let mut linked = vec![false; n];
    for (i, e) in entries.iter().enumerate() {
        let Some(first) = e.look_alikes.first() else {
            continue;
        };
        if first.distance_m <= far_m {
            continue;
        }
        far.push(e.point);
        let Some(j) = position(first.point) else {
            continue;
        };
        linked[i] = true;
        linked[j] = true;
        let (a, b) = (root(&mut parent, i), root(&mut parent, j));
        parent[a.max(b)] = a.min(b);
    }
    let mut groups: Vec<(usize, Vec<usize>)> = Vec::new();
    for i in (0..n).filter(|&i| linked[i]) {
        let r = root(&mut parent, i);
        match groups.iter_mut().find(|(g, _)| *g == r) {
            Some((_, members)) => members.push(i),
            None => groups.push((r, vec![i])),
        }
    }
    let groups = groups
        .into_iter()
        .map(|(_, members)| {
            let mut rooms: Vec<String> = Vec::new();
            for &m in &members {
                if let Some(r) = &points[m].room {
                    if !rooms.contains(r) {
                        rooms.push(r.clone());
                    }
                }
            }
            let span_m = members
                .iter()
                .flat_map(|&a| {
                    members
                        .iter()
                        .map(move |&b| floor_distance(points[a].at, points[b].at))
                })
                .fold(0.0, f64::max);
            FarGroup {
                points: members.iter().map(|&m| points[m].index).collect(),
                rooms,
                span_m: round(span_m, 3),
            }
        })
        .collect();
    AliasingSummary {
        points: n,
        far_m,
        far_points: far.len(),
        far,
        groups,
    }
}

/// Renders every survey point's ring of `scene` with `camera` under `light` (no people) and
/// returns the aliasing map.
pub fn aliasing_map(
    scene: &Scene,
    camera: &mut Camera,
    light: Light,
    settings: &AliasingSettings,
) -> Result<AliasingMap> {
    let points = scene.survey_points();
    if points.len() < 2 {
        bail!(
            "the scene has {} survey points; a map needs at least 2",
            points.len()
        );
    }
    let conditions = Conditions::with_light(light);
    let rings = render_rings(camera, &conditions, &points, settings)?;
    map_from_rings(&scene.name, light, &points, &rings, settings)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(index: usize, x: f32, room: &str) -> SurveyPoint {
        SurveyPoint {
            index,
            at: [x, 1.0],
            room: Some(room.to_string()),
        }
    }

    fn ring(level: f32) -> Vec<Thumb> {
        ring_headings(4)
            .into_iter()
            .map(|y| Thumb {
                yaw_rad: y as f64,
                values: vec![level; 12],
            })
            .collect()
    }

    #[test]
    fn twins_far_apart_are_each_others_far_look_alikes() {
        // Points 0 and 3 look the same, 24 m apart; 1 and 2 are alike and near each other.
        let points = vec![
            point(0, 3.0, "West"),
            point(1, 12.0, "Middle"),
            point(2, 13.0, "Middle"),
            point(3, 27.0, "East"),
        ];
        let rings = vec![ring(0.2), ring(0.6), ring(0.62), ring(0.2)];
        let settings = AliasingSettings {
            look_alikes: 2,
            ..AliasingSettings::default()
        };
        let map = map_from_rings("t", Light::Day, &points, &rings, &settings).unwrap();
        let first = |i: usize| &map.points[i].look_alikes[0];
        assert_eq!((first(0).point, first(0).distance_m), (3, 24.0));
        assert_eq!((first(3).point, first(3).distance_m), (0, 24.0));
        assert_eq!(first(0).image_distance, 0.0);
        assert_eq!(first(1).point, 2);
        // (0.62 − 0.6)² × 12 values × 4 photos.
        assert!((first(1).image_distance - 0.0192).abs() < 1e-6);
        assert_eq!(map.points[0].look_alikes.len(), 2);
        // The twins have no neighbour within 5 m; the middle points have each other.
        assert_eq!(map.points[0].nearest_near, None);
        assert_eq!(
            map.points[1].nearest_near.as_ref().map(|l| l.point),
            Some(2)
        );
        assert_eq!(map.summary.far, vec![0, 3]);
        assert_eq!(map.summary.far_points, 2);
        assert_eq!(
            map.summary.groups,
            vec![FarGroup {
                points: vec![0, 3],
                rooms: vec!["West".into(), "East".into()],
                span_m: 24.0,
            }]
        );
    }

    #[test]
    fn light_names_are_the_conditions_names() {
        assert_eq!(parse_light("night").unwrap(), Light::Night);
        let e = parse_light("dusk").unwrap_err().to_string();
        assert!(
            e.contains("\"dusk\"") && e.contains("day, night or off"),
            "{e}"
        );
    }
}
