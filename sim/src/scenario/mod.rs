//! Scenarios: one experiment as data (TOML through serde). Which scene, which seeds, which
//! robot, the survey day and the test days with what changed between them, and the settings
//! of the paper's two protocols. `scenarios/README.md` documents every field.

mod day;
mod error;
mod name;
mod protocol;
mod seeds;
pub mod size;
mod training;

pub use day::{parse_clock, Changes, Day, RandomAps, DAY_S};
pub use error::ScenarioError;
pub use name::{is_plain_name, MAX_NAME_CHARS};
pub use protocol::{SurveySettings, TestSettings, MIN_REQUEST_EVERY_M};
pub use seeds::{SeedSpec, Seeds};
pub use training::{PairCount, TrainingSpec};

use crate::agent::{Place, RobotParams};
use crate::scene::toml_error;
use crate::scene::{Scene, SceneError, SurveyPoint};
use crate::world::World;
use serde::{Deserialize, Serialize};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use wivi_dataset::Cell;

/// A scenario file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Short name of the experiment (recorded in every dataset it makes).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The scene file, relative to the scenario file.
    pub scene: PathBuf,
    /// Seeds.
    #[serde(default)]
    pub seeds: SeedSpec,
    /// The robot: base, WiFi card, camera.
    #[serde(default)]
    pub robot: RobotParams,
    /// The survey protocol.
    #[serde(default)]
    pub survey: SurveySettings,
    /// The test protocol.
    #[serde(default)]
    pub test: TestSettings,
    /// How an end-to-end run trains the localizer.
    #[serde(default)]
    pub train: TrainingSpec,
    /// The days of the experiment.
    pub days: Vec<Day>,
}

/// Scenes parsed and checked by [`Scenario::parse_cached`], one per scene file: a program
/// that reads many scenarios of one scene (the scenario fuzzer) parses it and builds its
/// world once. A scene that fails its checks is not kept.
#[derive(Debug, Default)]
pub struct SceneCache {
    scenes: HashMap<PathBuf, (String, Scene)>,
}

impl SceneCache {
    /// The scene of `path` whose file holds `source`: the kept one if its bytes are these,
    /// else parsed and checked with the checks that need its world (each day builds its
    /// own, [`Scenario::day_scene`]).
    fn scene(&mut self, path: &Path, source: &str) -> Result<Scene, SceneError> {
        if let Some((kept, scene)) = self.scenes.get(path) {
            if kept == source {
                return Ok(scene.clone());
            }
        }
        let scene = Scene::parse(source, path)?;
        World::checked(&scene, path)?;
        self.scenes
            .insert(path.to_path_buf(), (source.to_string(), scene.clone()));
        Ok(scene)
    }
}

/// A loaded, validated scenario with its scene.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file's content.
    pub file: ScenarioFile,
    /// Where the scenario was read from.
    pub path: PathBuf,
    /// The scene file, resolved against the scenario's directory.
    pub scene_path: PathBuf,
    /// The scene as the file describes it (before any day's changes).
    pub scene: Scene,
    /// Every seed, resolved.
    pub seeds: Seeds,
    /// The scenario file's bytes (copied beside each dataset it makes).
    pub source: String,
    /// The scene file's bytes (copied beside each dataset it makes, with the scenario's).
    pub scene_source: String,
}

impl Scenario {
    /// Reads, parses and validates a scenario file and its scene.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let source = wivi_dataset::io::read_text(path, crate::scene::MAX_FILE_BYTES)
            .map_err(|m| ScenarioError::new(path, "", m))?;
        Scenario::parse(&source, path)
    }

    /// Parses and validates scenario TOML; `path` names the source and anchors the scene.
    pub fn parse(source: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        Scenario::parse_cached(source, path, &mut SceneCache::default())
    }

    /// [`Scenario::parse`], taking the scene from `cache` when the scene file holds the
    /// bytes the cache parsed and checked before (the file is read every time).
    pub fn parse_cached(
        source: &str,
        path: &Path,
        cache: &mut SceneCache,
    ) -> Result<Scenario, ScenarioError> {
        let file: ScenarioFile =
            toml::from_str(source).map_err(|e| toml_error(path, source, &e))?;
        let err = |field: &str, message: String| ScenarioError::new(path, field, message);
        if let Some(problem) = name::name_problem(&file.name) {
            return Err(err("name", problem));
        }
        let base = path.parent().unwrap_or(Path::new("."));
        let scene_path = base.join(&file.scene);
        let scene_source = wivi_dataset::io::read_text(&scene_path, crate::scene::MAX_FILE_BYTES)
            .map_err(|m| err("scene", format!("{}: {m}", scene_path.display())))?;
        let scene = cache
            .scene(&scene_path, &scene_source)
            .map_err(|e| err("scene", e.to_string()).with_source(e))?;
        let scenario = Scenario {
            seeds: file.seeds.resolve(),
            file,
            path: path.to_path_buf(),
            scene_path,
            scene,
            source: source.to_string(),
            scene_source,
        };
        scenario.validate()?;
        Ok(scenario)
    }

    fn err(&self, field: impl Into<String>, message: impl Into<String>) -> ScenarioError {
        ScenarioError::new(&self.path, field, message)
    }

    fn validate(&self) -> Result<(), ScenarioError> {
        let f = &self.file;
        f.robot
            .check()
            .map_err(|e| self.err(format!("robot.{}", e.field), e.message))?;
        if f.days.is_empty() {
            return Err(self.err("days", "lists no day: add a [[days]] table"));
        }
        let mut names = HashSet::new();
        for (i, d) in f.days.iter().enumerate() {
            let field = |s: &str| format!("days[{i}].{s}");
            if let Some(problem) = name::name_problem(&d.name) {
                return Err(self.err(field("name"), problem));
            }
            if !names.insert(d.name.as_str()) {
                return Err(self.err(field("name"), format!("day \"{}\" is listed twice", d.name)));
            }
            if d.start_s().is_none() {
                return Err(self.err(
                    field("start_time"),
                    format!(
                        "must be a time of day HH:MM or HH:MM:SS, is \"{}\"",
                        d.start_time
                    ),
                ));
            }
            d.people
                .check()
                .map_err(|(f, m)| self.err(field(&format!("people.{f}")), m))?;
            self.day_scene(d)?;
        }
        if let Some(name) = &f.survey.day {
            self.day(name).map_err(|e| e.at("survey.day"))?;
        }
        let s = &f.survey;
        if s.scans_per_point == 0 {
            return Err(self.err("survey.scans_per_point", "must be at least 1"));
        }
        if s.every == 0 {
            return Err(self.err("survey.every", "must be at least 1 (1: every point)"));
        }
        for (i, r) in s.rooms.iter().enumerate() {
            if self.scene.room(r).is_none() {
                return Err(self.err(
                    format!("survey.rooms[{i}]"),
                    format!("the scene has no room \"{r}\""),
                ));
            }
        }
        if let Some(Place::Room(r)) = &s.start {
            if self.scene.room(r).is_none() {
                return Err(self.err("survey.start", format!("the scene has no room \"{r}\"")));
            }
        }
        if !s.start_yaw_deg.is_finite() {
            return Err(self.err("survey.start_yaw_deg", "must be a number"));
        }
        if self.survey_points().is_empty() {
            return Err(self.err(
                "survey",
                "selects no survey point of the scene (check every and rooms)",
            ));
        }
        let survey_size = self.survey_size(self.survey_points().len(), self.survey_day())?;
        let at = format!("each of {} points", survey_size.records);
        if let Some(problem) = survey_size.memory_problem(&at) {
            let field = if survey_size.scans_dominate() {
                "survey.scans_per_point"
            } else {
                "survey.photos_per_point"
            };
            return Err(self.err(field, problem));
        }
        let t = &f.test;
        // The number of requests is known once the route is driven (`wivi scenario check`);
        // one request alone must fit.
        let one = self.test_size(1, self.survey_day())?;
        if let Some(problem) = one.memory_problem("one request") {
            let field = if one.scans_dominate() {
                "test.scans_per_request"
            } else {
                "test.photos_per_request"
            };
            return Err(self.err(field, problem));
        }
        for (i, p) in t.route.iter().enumerate() {
            match p {
                Place::Room(r) if self.scene.room(r).is_none() => {
                    return Err(self.err(
                        format!("test.route[{i}]"),
                        format!("the scene has no room \"{r}\""),
                    ));
                }
                Place::Point(q) if !(q[0].is_finite() && q[1].is_finite()) => {
                    return Err(self.err(format!("test.route[{i}]"), "must be finite numbers"));
                }
                _ => {}
            }
        }
        for (name, v) in [
            ("request_every_m", t.request_every_m),
            ("request_every_s", t.request_every_s),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(self.err(
                    format!("test.{name}"),
                    format!("must be a number ≥ 0, is {v}"),
                ));
            }
        }
        if t.request_every_m > 0.0 && t.request_every_m < protocol::MIN_REQUEST_EVERY_M {
            return Err(self.err(
                "test.request_every_m",
                format!(
                    "must be 0 (no distance trigger) or at least {} m, is {}",
                    protocol::MIN_REQUEST_EVERY_M,
                    t.request_every_m
                ),
            ));
        }
        if t.request_every_m == 0.0 && t.request_every_s == 0.0 && !t.request_at_end {
            return Err(self.err(
                "test",
                "asks for no localization request: set request_every_m, request_every_s or request_at_end",
            ));
        }
        if t.scans_per_request == 0 {
            return Err(self.err("test.scans_per_request", "must be at least 1"));
        }
        if !t.start_yaw_deg.is_finite() {
            return Err(self.err("test.start_yaw_deg", "must be a number"));
        }
        Ok(())
    }

    /// The size of a survey of `records` points on `day` ([`size`]).
    pub fn survey_size(&self, records: usize, day: &Day) -> Result<size::RunSize, ScenarioError> {
        let s = &self.file.survey;
        self.run_size(records, s.scans_per_point, s.photos_per_point, day)
    }

    /// The size of a test run of `records` requests on `day` ([`size`]).
    pub fn test_size(&self, records: usize, day: &Day) -> Result<size::RunSize, ScenarioError> {
        let t = &self.file.test;
        self.run_size(records, t.scans_per_request, t.photos_per_request, day)
    }

    fn run_size(
        &self,
        records: usize,
        scans: usize,
        photos: usize,
        day: &Day,
    ) -> Result<size::RunSize, ScenarioError> {
        Ok(size::RunSize {
            records: records as f64,
            scans_per_record: scans as f64,
            photos_per_record: photos as f64,
            k: self.day_scene(day)?.logical_aps().len() as f64,
            image_px: self.file.robot.camera.size_px as f64,
        })
    }

    /// The days a test run is recorded on: every day but the survey's, in file order.
    pub fn test_days(&self) -> Vec<&Day> {
        let survey = &self.survey_day().name;
        self.file
            .days
            .iter()
            .filter(|d| &d.name != survey)
            .collect()
    }

    /// The day named `name`.
    pub fn day(&self, name: &str) -> Result<&Day, ScenarioError> {
        self.file
            .days
            .iter()
            .find(|d| d.name == name)
            .ok_or_else(|| {
                let known: Vec<&str> = self.file.days.iter().map(|d| d.name.as_str()).collect();
                self.err(
                    "days",
                    format!("has no day \"{name}\" (days: {})", known.join(", ")),
                )
            })
    }

    /// The day the survey runs on.
    pub fn survey_day(&self) -> &Day {
        self.file
            .survey
            .day
            .as_deref()
            .and_then(|n| self.file.days.iter().find(|d| d.name == n))
            .unwrap_or(&self.file.days[0])
    }

    /// Index of `day` in the file's list (for field names in errors).
    fn day_index(&self, day: &Day) -> usize {
        self.file
            .days
            .iter()
            .position(|d| d.name == day.name)
            .unwrap_or(0)
    }

    /// The scene as it is on `day` (its changes applied).
    pub fn day_scene(&self, day: &Day) -> Result<Scene, ScenarioError> {
        let i = self.day_index(day);
        day.scene(&self.scene, Seeds::for_day(self.seeds.changes, &day.name))
            .map_err(|(f, m)| self.err(format!("days[{i}].{f}"), m))
    }

    /// The surveyed points: the scene's survey points in the survey rooms, every n-th.
    pub fn survey_points(&self) -> Vec<SurveyPoint> {
        let s = &self.file.survey;
        self.scene
            .survey_points()
            .into_iter()
            .filter(|p| s.rooms.is_empty() || p.room.as_ref().is_some_and(|r| s.rooms.contains(r)))
            .step_by(s.every.max(1))
            .collect()
    }

    /// The localization cells: one per surveyed point, named after its scene index
    /// (`P017`), with its room as the area.
    pub fn cells(&self) -> Vec<Cell> {
        self.survey_points()
            .iter()
            .map(|p| Cell {
                id: format!("P{:03}", p.index),
                x_m: p.at[0] as f64,
                y_m: p.at[1] as f64,
                area: p.room.clone(),
            })
            .collect()
    }
}
