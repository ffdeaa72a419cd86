//! The paper's in-field test: the robot drives a trajectory through halls and corridors and,
//! at each localization request, stops, takes M scans and S photos turning in place, and
//! records its ground-truth pose.

use super::{standing_session, RecordPlan, RunError, RunPlan};
use crate::agent::{AgentError, Drive, Planner, Robot};
use crate::scenario::{Day, Scenario};
use crate::scene::Scene;
use crate::world::World;
use wivi_dataset::Cell;

/// Least distance from the last request for the route's end to get one of its own, in metres.
const END_REQUEST_MIN_M: f64 = 0.01;

/// Drives the test route of `scenario` on `day` through `world` (the day's `scene`; the robot
/// is added to it) and returns what to record: one plan per localization request, cell = the
/// nearest of `cells`.
pub fn plan_test(
    scenario: &Scenario,
    day: &Day,
    scene: &Scene,
    world: &mut World,
    cells: &[Cell],
) -> Result<RunPlan, RunError> {
    let t = &scenario.file.test;
    let params = scenario.file.robot.clone();
    if t.route.is_empty() {
        return Err(scenario_error(
            scenario,
            "test.route",
            "lists no place to drive through",
        ));
    }
    let t0 = day.start_s().unwrap_or(0.0);
    let mut planner = Planner::new(
        scene,
        params.radius_m,
        params.planning_radius_m(),
        params.grid_resolution_m,
    );
    // The floor the survey covers is the one the robot serves: rooms resolve within it.
    let anchor = scenario.survey_points()[0].at;
    let mut places = Vec::with_capacity(t.route.len());
    for (i, p) in t.route.iter().enumerate() {
        let at = p
            .resolve(scene, world, &mut planner, anchor)
            .map_err(|e| RunError::agent(format!("test.route[{i}] ({})", p.describe()), e))?;
        places.push(at);
    }
    let mut robot = Robot::spawn(
        world,
        params.clone(),
        places[0],
        t.start_yaw_deg.to_radians(),
        t0,
    )
    .map_err(|e| RunError::agent(format!("test.route[0] ({})", t.route[0].describe()), e))?;
    let mut records = Vec::new();
    let mut track = vec![(places[0], t0)];
    // Distance driven since the last request, and when it ended.
    let (mut since_m, mut last_s) = (0.0f64, t0);
    let (every_m, every_s) = (t.request_every_m, t.request_every_s);
    let request = |robot: &mut Robot, world: &mut World, records: &mut Vec<RecordPlan>| {
        let at = robot.pose().at();
        let yaw = robot.pose().yaw_rad as f64;
        let session = standing_session(
            &params,
            robot.time_s(),
            yaw,
            t.scans_per_request,
            t.photos_per_request,
        );
        records.push(RecordPlan {
            cell: nearest_cell(cells, at),
            at,
            yaw_rad: yaw,
            t_s: robot.time_s(),
            scans: session.scans,
            photos: session.photos,
        });
        robot.hold(world, session.end_s, session.end_yaw_rad);
    };
    for (i, &goal) in places.iter().enumerate().skip(1) {
        let context = format!("test.route[{i}] ({})", t.route[i].describe());
        let path = planner
            .plan(world, robot.pose().at(), goal)
            .map_err(|e| RunError::agent(&context, e))?;
        for &w in &path[1..] {
            loop {
                // The next stop: the waypoint, or the point the request distance falls on.
                let p = robot.pose().at();
                let left = ((w[0] - p[0]) as f64).hypot((w[1] - p[1]) as f64);
                let stop_here = every_m > 0.0 && since_m + left >= every_m - 1e-9;
                let target = if stop_here && left > 0.0 {
                    let f = ((every_m - since_m) / left).clamp(0.0, 1.0) as f32;
                    [p[0] + f * (w[0] - p[0]), p[1] + f * (w[1] - p[1])]
                } else {
                    w
                };
                let before_m = robot.odometer_m();
                let due = |r: &Robot| every_s > 0.0 && r.time_s() - last_s >= every_s;
                let end = robot.drive_to(world, target, due);
                since_m += robot.odometer_m() - before_m;
                match end {
                    Drive::Arrived if !stop_here => break,
                    Drive::Arrived | Drive::Interrupted => {
                        track.push((robot.pose().at(), robot.time_s()));
                        request(&mut robot, world, &mut records);
                        (since_m, last_s) = (0.0, robot.time_s());
                    }
                    Drive::Blocked => {
                        return Err(RunError::agent(
                            &context,
                            AgentError::Blocked {
                                at: robot.pose().at(),
                                to: target,
                            },
                        ))
                    }
                }
            }
            track.push((robot.pose().at(), robot.time_s()));
        }
    }
    if t.request_at_end && (records.is_empty() || since_m >= END_REQUEST_MIN_M) {
        request(&mut robot, world, &mut records);
    }
    Ok(RunPlan {
        records,
        track,
        driven_m: robot.odometer_m(),
        end_s: robot.time_s(),
    })
}

/// Index of the cell whose centre is nearest `p` (the first on ties).
pub fn nearest_cell(cells: &[Cell], p: [f32; 2]) -> Option<usize> {
    let d2 = |c: &Cell| (c.x_m - p[0] as f64).powi(2) + (c.y_m - p[1] as f64).powi(2);
    (0..cells.len()).min_by(|&a, &b| d2(&cells[a]).total_cmp(&d2(&cells[b])))
}

fn scenario_error(s: &Scenario, field: &str, message: &str) -> RunError {
    RunError::File(crate::scenario::ScenarioError::new(&s.path, field, message))
}
