//! `wivi scenario check`: a scenario checked as recording would check it, without recording.
//! It applies every day's changes, drives the survey and every test run (the robot's motion
//! only: no radio, no camera), and estimates what the recording writes and needs. A drive
//! that cannot be completed is reported in the scenario's terms: the route point or survey
//! point it failed at, the day, and, when a day's furniture move causes the block, that move.

use super::{plan_survey, plan_test, RunError, RunPlan};
use crate::scenario::size::RunSize;
use crate::scenario::{Changes, Day, Scenario, ScenarioError};
use crate::world::World;

/// What checking one run found.
#[derive(Debug, Clone, PartialEq)]
pub struct RunCheck {
    /// The day's name.
    pub day: String,
    /// Records the run would write (surveyed points, localization requests).
    pub records: usize,
    /// Distance the robot would drive, in metres.
    pub driven_m: f64,
    /// Robot time from the day's start to the run's end, in seconds.
    pub robot_time_s: f64,
    /// The run's size.
    pub size: RunSize,
}

/// What checking a whole scenario found.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioCheck {
    /// The survey, on the survey day.
    pub survey: RunCheck,
    /// The test run of each test day, in file order.
    pub tests: Vec<RunCheck>,
}

impl ScenarioCheck {
    /// Bytes every run together writes (estimated).
    pub fn disk_bytes(&self) -> f64 {
        std::iter::once(&self.survey)
            .chain(&self.tests)
            .map(|r| r.size.disk_bytes())
            .sum()
    }

    /// Memory the largest run's recording needs, in bytes (runs record one at a time).
    pub fn memory_bytes(&self) -> f64 {
        std::iter::once(&self.survey)
            .chain(&self.tests)
            .map(|r| r.size.memory_bytes())
            .fold(0.0, f64::max)
    }
}

/// Which run a plan is for.
#[derive(Clone, Copy)]
enum Run {
    Survey,
    Test,
}

/// Checks `scenario` (already loaded and validated): plans the survey and every test day's
/// run, and checks each run's size. The first problem is one [`ScenarioError`] naming the
/// field at fault: the furniture move that blocks the robot, else the route or survey
/// setting where it is blocked.
pub fn check_scenario(scenario: &Scenario) -> Result<ScenarioCheck, ScenarioError> {
    let survey_day = scenario.survey_day();
    let plan = plan_day(scenario, survey_day, Run::Survey)?;
    let survey = run_check(scenario, survey_day, &plan, Run::Survey)?;
    let mut tests = Vec::new();
    for day in scenario.test_days() {
        let plan = plan_day(scenario, day, Run::Test)?;
        tests.push(run_check(scenario, day, &plan, Run::Test)?);
    }
    Ok(ScenarioCheck { survey, tests })
}

fn run_check(
    scenario: &Scenario,
    day: &Day,
    plan: &RunPlan,
    run: Run,
) -> Result<RunCheck, ScenarioError> {
    let n = plan.records.len();
    let (size, at, fields) = match run {
        Run::Survey => (
            scenario.survey_size(n, day)?,
            format!("each of {n} points"),
            ("survey.scans_per_point", "survey.photos_per_point"),
        ),
        Run::Test => (
            scenario.test_size(n, day)?,
            format!("each of the {n} requests on day \"{}\"", day.name),
            ("test.scans_per_request", "test.photos_per_request"),
        ),
    };
    if let Some(problem) = size.memory_problem(&at) {
        let field = if size.scans_dominate() {
            fields.0
        } else {
            fields.1
        };
        return Err(ScenarioError::new(&scenario.path, field, problem));
    }
    Ok(RunCheck {
        day: day.name.clone(),
        records: n,
        driven_m: plan.driven_m,
        robot_time_s: plan.end_s - day.start_s().unwrap_or(0.0),
        size,
    })
}

/// Drives `run` on `day` with `changes` in place of the day's own.
fn drive(scenario: &Scenario, day: &Day, changes: &Changes, run: Run) -> Result<RunPlan, RunError> {
    let day = Day {
        changes: changes.clone(),
        ..day.clone()
    };
    let scene = scenario.day_scene(&day)?;
    let mut world = World::new(&scene);
    match run {
        Run::Survey => plan_survey(scenario, &scene, &mut world),
        Run::Test => plan_test(scenario, &day, &scene, &mut world, &scenario.cells()),
    }
}

/// Plans `run` on `day`; a drive that fails is explained in the scenario's terms.
fn plan_day(scenario: &Scenario, day: &Day, run: Run) -> Result<RunPlan, ScenarioError> {
    match drive(scenario, day, &day.changes, run) {
        Ok(plan) => Ok(plan),
        Err(e) => Err(explain(scenario, day, run, e)),
    }
}

/// The one-sentence error of a drive that failed with `error` on `day`: the day's furniture
/// move that first makes it fail (its moves applied one more at a time), else the place it
/// fails at.
pub fn explain_run_error(
    scenario: &Scenario,
    day: &Day,
    survey: bool,
    error: RunError,
) -> RunError {
    let run = if survey { Run::Survey } else { Run::Test };
    RunError::File(explain(scenario, day, run, error))
}

fn explain(scenario: &Scenario, day: &Day, run: Run, error: RunError) -> ScenarioError {
    let (context, agent) = match error {
        RunError::File(e) => return e,
        RunError::Agent { context, error } => (context, error),
        other => {
            return ScenarioError::new(&scenario.path, "", other.to_string());
        }
    };
    let place_field = match context.strip_prefix("test.route[") {
        Some(rest) => format!("test.route[{}]", rest.split(']').next().unwrap_or("")),
        None if context.starts_with("survey start") => "survey.start".to_string(),
        None => "survey".to_string(),
    };
    let day_index = scenario
        .file
        .days
        .iter()
        .position(|d| d.name == day.name)
        .unwrap_or(0);
    let moves = &day.changes.furniture;
    if !moves.is_empty() {
        let mut changes = Changes {
            furniture: Vec::new(),
            ..day.changes.clone()
        };
        // Without any move: if the drive fails too, the scene or the route is at fault.
        let culprit = if drive(scenario, day, &changes, run).is_err() {
            None
        } else {
            moves.iter().enumerate().find_map(|(i, m)| {
                changes.furniture.push(m.clone());
                drive(scenario, day, &changes, run).is_err().then_some(i)
            })
        };
        if let Some(i) = culprit {
            return ScenarioError::new(
                &scenario.path,
                format!(
                    "days[{day_index}].changes.furniture[{i}] (\"{}\")",
                    moves[i].id
                ),
                format!("blocks {context} on day \"{}\": {agent}", day.name),
            );
        }
    }
    let message = if place_field == "survey" {
        format!("on day \"{}\", at {context}: {agent}", day.name)
    } else {
        format!("on day \"{}\": {agent}", day.name)
    };
    ScenarioError::new(&scenario.path, place_field, message)
}
