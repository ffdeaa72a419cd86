//! A scenario day: when it is, its light and people, and what changed since the survey.

use crate::camera::{FurnitureMove, Light, PosterChange};
use crate::geometry::point_in_polygon;
use crate::people::PeopleSpec;
use crate::radio::{apply_ap_changes, random_reconfiguration, ApChange};
use crate::scene::{furniture_placement_problem, Scene};
use serde::{Deserialize, Serialize};

/// Seconds in a day.
pub const DAY_S: f64 = 86_400.0;

/// One day of the experiment (`[[days]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Day {
    /// Name of the day, unique in the scenario: `day0`, `day90`.
    pub name: String,
    /// Days after the first day of the experiment (the survey's is usually 0).
    pub day: u32,
    /// Time of day the robot starts, `HH:MM` or `HH:MM:SS`, 24-hour clock.
    #[serde(default = "default_start")]
    pub start_time: String,
    /// The light condition (the camera's [`Light`]: `day`, `night`, `off`).
    #[serde(default)]
    pub light: Light,
    /// The people walking the floor.
    #[serde(default)]
    pub people: PeopleSpec,
    /// What differs from the scene file on this day.
    #[serde(default)]
    pub changes: Changes,
}

fn default_start() -> String {
    "09:00".into()
}

/// Changes to the scene on a day, each relative to the scene file (not to another day).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Changes {
    /// AP changes, applied in order (the radio's [`ApChange`]).
    pub aps: Vec<ApChange>,
    /// A random reconfiguration of a share of the APs, applied after `aps`.
    pub random_aps: Option<RandomAps>,
    /// Furniture moved (the camera's [`FurnitureMove`]); the world and the radio see it too.
    pub furniture: Vec<FurnitureMove>,
    /// Posters replaced (the camera's [`PosterChange`]).
    pub posters: Vec<PosterChange>,
}

/// A seeded random reconfiguration (see [`random_reconfiguration`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomAps {
    /// Share of the physical APs changed, in [0, 1].
    pub fraction: f32,
    /// Farthest an AP is moved, in metres.
    #[serde(default = "default_move")]
    pub max_move_m: f32,
}

fn default_move() -> f32 {
    10.0
}

impl Day {
    /// Seconds since the epoch (day 0, 00:00) at which the day's run starts; `None` when
    /// `start_time` is malformed.
    pub fn start_s(&self) -> Option<f64> {
        Some(self.day as f64 * DAY_S + parse_clock(&self.start_time)?)
    }

    /// The scene as it is on this day: AP changes (explicit, then random from `seed`),
    /// moved furniture and changed posters. `Err((field, message))` names the field relative
    /// to the day.
    pub fn scene(&self, scene: &Scene, seed: u64) -> Result<Scene, (String, String)> {
        let c = &self.changes;
        let mut out = apply_ap_changes(scene, &c.aps, seed)
            .map_err(|e| (format!("changes.aps[{}].{}", e.index, e.field), e.message))?;
        if let Some(r) = c.random_aps {
            if !(r.fraction.is_finite() && (0.0..=1.0).contains(&r.fraction)) {
                return Err((
                    "changes.random_aps.fraction".into(),
                    format!("must be a share in [0, 1], is {}", r.fraction),
                ));
            }
            if !(r.max_move_m.is_finite() && r.max_move_m >= 0.0) {
                return Err((
                    "changes.random_aps.max_move_m".into(),
                    format!("must be a distance ≥ 0, is {}", r.max_move_m),
                ));
            }
            let random = random_reconfiguration(&out, r.fraction, r.max_move_m, seed);
            out = apply_ap_changes(&out, &random, seed).map_err(|e| {
                (
                    "changes.random_aps".into(),
                    format!("drew a change that cannot be applied ({e})"),
                )
            })?;
        }
        for (i, m) in c.furniture.iter().enumerate() {
            let field = |f: &str| format!("changes.furniture[{i}].{f}");
            let Some(index) = out
                .furniture
                .iter()
                .position(|f| f.id.as_deref() == Some(m.id.as_str()))
            else {
                return Err((
                    field("id"),
                    format!("the scene has no furniture \"{}\"", m.id),
                ));
            };
            if !(m.at[0].is_finite() && m.at[1].is_finite() && m.yaw_deg.is_finite()) {
                return Err((field("at"), "must be finite numbers".into()));
            }
            if !point_in_polygon(m.at, &scene.outline) {
                return Err((
                    field("at"),
                    format!("[{}, {}] is outside the floor outline", m.at[0], m.at[1]),
                ));
            }
            let f = &mut out.furniture[index];
            f.at = m.at;
            f.yaw_deg = m.yaw_deg;
            // Held to the scene's own rule: inside the outline, clear of the walls.
            if let Some(problem) = furniture_placement_problem(&out, index) {
                return Err((
                    field("at"),
                    format!(
                        "puts \"{}\" at [{}, {}], where {problem}",
                        m.id, m.at[0], m.at[1]
                    ),
                ));
            }
        }
        for (i, p) in c.posters.iter().enumerate() {
            let Some(poster) = out.posters.iter_mut().find(|q| q.id == p.id) else {
                return Err((
                    format!("changes.posters[{i}].id"),
                    format!("the scene has no poster \"{}\"", p.id),
                ));
            };
            poster.design = p.design;
            if let Some(t) = &p.title {
                poster.title = t.clone();
            }
        }
        Ok(out)
    }
}

/// Seconds after midnight of `HH:MM` or `HH:MM:SS`.
pub fn parse_clock(text: &str) -> Option<f64> {
    let parts: Vec<&str> = text.split(':').collect();
    if !(2..=3).contains(&parts.len()) || parts.iter().any(|p| p.len() != 2) {
        return None;
    }
    let n: Vec<u32> = parts
        .iter()
        .map(|p| p.parse().ok())
        .collect::<Option<_>>()?;
    let (h, m, s) = (n[0], n[1], n.get(2).copied().unwrap_or(0));
    (h < 24 && m < 60 && s < 60).then(|| (h * 3600 + m * 60 + s) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_times_parse_strictly() {
        assert_eq!(parse_clock("09:00"), Some(32_400.0));
        assert_eq!(parse_clock("23:59:30"), Some(86_370.0));
        assert_eq!(parse_clock("24:00"), None);
        assert_eq!(parse_clock("9:00"), None);
        assert_eq!(parse_clock("09:60"), None);
        assert_eq!(parse_clock("noon"), None);
    }
}
