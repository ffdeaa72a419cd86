//! The robot: it stops at walls, keeps its speed and turn limits, and follows planned paths
//! through doorways and across the teaching building.

mod common;

use std::path::Path;
use wivi_sim::agent::{Drive, Place, Planner, Robot, RobotParams};
use wivi_sim::{Scene, World};

/// A 10 m × 6 m box split at y = 3 by a partition with a closed door at x = 3 and an open
/// one at x = 7.
const TWO_ROOMS: &str = r##"
name = "two rooms"
outline = [[0, 0], [10, 0], [10, 6], [0, 6]]
[materials.concrete]
radio = { loss_2g4_db = 12, loss_5g_db = 17 }
[materials.plasterboard]
radio = { loss_2g4_db = 3, loss_5g_db = 4 }
[materials.wood]
radio = { loss_2g4_db = 3, loss_5g_db = 4 }
[[walls]]
points = [[0, 0], [10, 0], [10, 6], [0, 6]]
closed = true
thickness_m = 0.2
material = "concrete"
[[walls]]
points = [[0, 3], [10, 3]]
thickness_m = 0.1
material = "plasterboard"
[[doors]]
at = [3, 3]
width_m = 1.0
leaf = "wood"
state = "closed"
[[doors]]
at = [7, 3]
width_m = 1.0
leaf = "wood"
state = "open"
[[rooms]]
name = "South"
kind = "office"
polygon = [[0.1, 0.1], [9.9, 0.1], [9.9, 2.95], [0.1, 2.95]]
floor = "wood"
[[rooms]]
name = "North"
kind = "office"
polygon = [[0.1, 3.05], [9.9, 3.05], [9.9, 5.9], [0.1, 5.9]]
floor = "wood"
"##;

fn two_rooms() -> (Scene, World) {
    let scene = Scene::parse(TWO_ROOMS, Path::new("two-rooms.toml")).unwrap();
    let world = World::new(&scene);
    (scene, world)
}

fn planner(scene: &Scene) -> Planner {
    let params = RobotParams::default();
    Planner::new(
        scene,
        params.radius_m,
        params.planning_radius_m(),
        params.grid_resolution_m,
    )
}

#[test]
fn driving_into_a_wall_stops_the_base_at_the_wall() {
    let (_, mut world) = two_rooms();
    let params = RobotParams::default();
    let mut robot = Robot::spawn(&mut world, params.clone(), [5.0, 1.5], 0.0, 0.0).unwrap();
    // Straight north through the partition (its face at y = 2.95).
    let end = robot.drive_to(&mut world, [5.0, 4.5], |_| false);
    assert_eq!(end, Drive::Blocked);
    let p = robot.pose();
    assert!((p.x_m - 5.0).abs() < 1e-3, "{p:?}");
    let face = 2.95 - params.radius_m;
    assert!(
        p.y_m <= face && p.y_m > face - 0.05,
        "stopped at y = {}",
        p.y_m
    );
    // The rapier body stands where the robot says.
    let body = &world.physics.bodies[robot.body()];
    assert!((body.translation().y - p.y_m).abs() < 1e-4);
}

#[test]
fn turns_and_drives_take_the_time_their_limits_allow() {
    let (_, mut world) = two_rooms();
    let params = RobotParams::default();
    let mut robot = Robot::spawn(&mut world, params, [1.0, 1.5], 0.0, 100.0).unwrap();
    // Half a turn at 120°/s and 120°/s²: 1 s up to speed (60°), 0.5 s at speed, 1 s down.
    robot.turn_by(&mut world, std::f64::consts::PI);
    assert!((robot.time_s() - 102.5).abs() < 1e-9, "{}", robot.time_s());
    assert!((robot.pose().yaw_rad.abs() - std::f32::consts::PI).abs() < 1e-5);
    // 8 m east: turn back (2.5 s), then 1 s up (0.5 m), 7 s at 1 m/s, 1 s down: 11.5 s.
    let end = robot.drive_to(&mut world, [9.0, 1.5], |_| false);
    assert_eq!(end, Drive::Arrived);
    assert_eq!(robot.pose().at(), [9.0, 1.5]);
    let took = robot.time_s() - 102.5;
    assert!((took - 11.5).abs() < 0.15, "took {took} s");
    assert!((robot.odometer_m() - 8.0).abs() < 1e-3);
}

#[test]
fn an_interrupted_drive_brakes_at_its_limit_and_resumes() {
    let (_, mut world) = two_rooms();
    let mut robot = Robot::spawn(&mut world, RobotParams::default(), [1.0, 1.5], 0.0, 0.0).unwrap();
    let end = robot.drive_to(&mut world, [9.0, 1.5], |r| r.odometer_m() >= 3.0);
    assert_eq!(end, Drive::Interrupted);
    // At 1 m/s, braking at 1 m/s² takes 0.5 m.
    let x = robot.pose().x_m;
    assert!((x - 4.5).abs() < 0.06, "stopped at x = {x}");
    assert_eq!(
        robot.drive_to(&mut world, [9.0, 1.5], |_| false),
        Drive::Arrived
    );
    assert!((robot.odometer_m() - 8.0).abs() < 1e-3);
}

#[test]
fn a_planned_path_goes_through_the_open_door_and_is_followed() {
    let (scene, mut world) = two_rooms();
    let params = RobotParams::default();
    let mut planner = planner(&scene);
    let (from, to) = ([2.0, 1.5], [2.0, 4.5]);
    let path = planner.plan(&world, from, to).unwrap();
    assert_eq!(path.first(), Some(&from));
    assert_eq!(path.last(), Some(&to));
    // It crosses the partition (y = 3) only within the open doorway, x in 6.5–7.5.
    let crossing = path
        .windows(2)
        .find_map(|w| {
            let (a, b) = (w[0], w[1]);
            ((a[1] - 3.0) * (b[1] - 3.0) <= 0.0 && a[1] != b[1]).then(|| {
                let t = (3.0 - a[1]) / (b[1] - a[1]);
                a[0] + t * (b[0] - a[0])
            })
        })
        .unwrap();
    assert!(
        (6.5 + 0.27..7.5 - 0.27).contains(&crossing),
        "crossed at x = {crossing}"
    );
    // String pulling leaves a handful of segments, each one sweepable.
    assert!(path.len() <= 6, "{path:?}");
    for w in path.windows(2) {
        assert!(planner.segment_free(&world, w[0], w[1], params.radius_m));
    }
    let mut robot = Robot::spawn(&mut world, params, from, 0.0, 0.0).unwrap();
    robot.follow(&mut world, &path).unwrap();
    assert_eq!(robot.pose().at(), to);
    // The walk is longer than the 3 m straight line through the closed door.
    assert!(robot.odometer_m() > 8.0, "{}", robot.odometer_m());
}

#[test]
fn rooms_resolve_to_a_reachable_spot_and_unknown_rooms_are_named() {
    let (scene, world) = two_rooms();
    let mut planner = planner(&scene);
    let p = Place::Room("North".into())
        .resolve(&scene, &world, &mut planner, [2.0, 1.5])
        .unwrap();
    // The grid cell nearest the centroid (5, 4.475).
    assert!(
        (p[0] - 5.0).abs() < 0.06 && (p[1] - 4.475).abs() < 0.06,
        "{p:?}"
    );
    let e = Place::Room("Attic".into())
        .resolve(&scene, &world, &mut planner, [2.0, 1.5])
        .unwrap_err();
    assert_eq!(e.to_string(), "the scene has no room \"Attic\"");
}

#[test]
fn the_robot_drives_from_the_entrance_hall_to_room_c112() {
    let scene = common::building();
    let mut world = World::new(&scene);
    let params = RobotParams::default();
    let mut planner = planner(&scene);
    let hall = [30.0, 4.0];
    let from = Place::Room("Entrance Hall".into())
        .resolve(&scene, &world, &mut planner, hall)
        .unwrap();
    let to = Place::Room("C112".into())
        .resolve(&scene, &world, &mut planner, hall)
        .unwrap();
    let route = planner.plan(&world, from, to).unwrap();
    let mut robot = Robot::spawn(&mut world, params, from, 0.0, 0.0).unwrap();
    robot.follow(&mut world, &route).unwrap();
    assert_eq!(scene.room_at(robot.pose().at()).unwrap().name, "C112");
    // Hall (30, 4) → corridor A → corridor C → corridor B → C112 (41, 25): at least the
    // Manhattan distance, and not a wild detour.
    let d = robot.odometer_m();
    assert!(
        (30.0..45.0).contains(&d),
        "drove {d} m over {} waypoints",
        route.len()
    );
}
