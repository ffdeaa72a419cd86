//! The paper's protocols as the robot carries them out: where it stands, when it scans and
//! photographs, how long it takes.

use std::f64::consts::TAU;
use wivi_sim::agent::wrap_angle;
use wivi_sim::scenario::Scenario;
use wivi_sim::survey::{nearest_cell, plan_survey, plan_test};
use wivi_sim::World;

fn scenario(name: &str) -> Scenario {
    let dir = wivi_test_support::repo().join("scenarios");
    Scenario::load(&dir.join(name)).unwrap()
}

#[test]
fn the_papers_survey_visits_every_point_in_order_and_takes_hours_of_robot_time() {
    let s = scenario("three-months.toml");
    let day = s.survey_day();
    let scene = s.day_scene(day).unwrap();
    let mut world = World::new(&scene);
    let plan = plan_survey(&s, &scene, &mut world).unwrap();
    let points = s.survey_points();
    assert_eq!(plan.records.len(), 100);
    let t0 = 8.0 * 3600.0;
    let mut last_end = t0;
    for (i, r) in plan.records.iter().enumerate() {
        assert_eq!(r.cell, Some(i));
        assert_eq!(r.at, points[i].at);
        assert_eq!((r.scans.len(), r.photos.len()), (1000, 100));
        assert!(r.t_s >= last_end, "record {i} starts before the last ended");
        // Scans one card period apart; a photo with every tenth scan, 3.6° further round.
        assert!(r
            .scans
            .windows(2)
            .all(|w| (w[1].t_s - w[0].t_s - 1.0).abs() < 1e-9));
        for (p, ph) in r.photos.iter().enumerate() {
            assert_eq!(ph.t_s, r.scans[10 * p].t_s);
            let want = wrap_angle(r.yaw_rad + p as f64 * TAU / 100.0);
            assert!((wrap_angle(ph.yaw_rad - want)).abs() < 1e-9);
        }
        last_end = r.scans[999].t_s + 1.0;
    }
    // 100 × 1000 s standing, plus the drives: a bit under 28 hours of robot time.
    let hours = (plan.end_s - t0) / 3600.0;
    assert!((27.8..28.2).contains(&hours), "{hours} h");
    // Corridor A, the hall, corridor C, corridor B: about 250 m of driving.
    assert!(
        (200.0..320.0).contains(&plan.driven_m),
        "{} m",
        plan.driven_m
    );
}

#[test]
fn the_test_run_stops_every_request_distance_and_labels_the_nearest_cell() {
    let s = scenario("three-months.toml");
    let day = s.day("day90").unwrap();
    let scene = s.day_scene(day).unwrap();
    let mut world = World::new(&scene);
    let cells = s.cells();
    let plan = plan_test(&s, day, &scene, &mut world, &cells).unwrap();
    let n = plan.records.len();
    // About 165 m of route at one request per 1.7 m: about the paper's 98 test points.
    assert!(
        (90..=105).contains(&n),
        "{n} requests over {} m",
        plan.driven_m
    );
    for (i, r) in plan.records.iter().enumerate() {
        assert_eq!(r.cell, nearest_cell(&cells, r.at));
        assert_eq!((r.scans.len(), r.photos.len()), (10, 4));
        // Four photos a quarter turn apart, turning in place.
        for (p, ph) in r.photos.iter().enumerate() {
            let want = wrap_angle(r.yaw_rad + p as f64 * TAU / 4.0);
            assert!(
                wrap_angle(ph.yaw_rad - want).abs() < 1e-9,
                "request {i} photo {p}"
            );
        }
        assert!(world.footprint_fits(r.at, 0.27));
        assert!(r.t_s >= 90.0 * 86_400.0 + 17.5 * 3600.0);
    }
    // The robot stops exactly the request distance further along its path: 1.7 m apart in
    // a straight line, less where the path turns between two requests.
    let gaps: Vec<f32> = plan
        .records
        .windows(2)
        .map(|w| (w[1].at[0] - w[0].at[0]).hypot(w[1].at[1] - w[0].at[1]))
        .collect();
    let straight = gaps.iter().filter(|&&g| (g - 1.7).abs() < 1e-3).count();
    assert!(straight as f64 > 0.85 * gaps.len() as f64, "{gaps:?}");
    assert!(gaps.iter().all(|&g| g < 1.7 + 1e-3), "{gaps:?}");
    // It passes through halls and corridors only.
    for r in &plan.records {
        let room = scene.room_at(r.at).map(|r| r.kind.name());
        assert!(
            matches!(room, Some("hall" | "corridor")),
            "{:?} in {room:?}",
            r.at
        );
    }
}
