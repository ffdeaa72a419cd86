//! Walking people: a pure function of time, at walking speed, on the free floor.

mod common;

use wivi_sim::people::{Crowd, PeopleSpec, PersonAt, PERSON_CLEARANCE_M};
use wivi_sim::{Scene, World};

fn building() -> (Scene, World) {
    let scene = common::building();
    let world = World::new(&scene);
    (scene, world)
}

const HALL: [f32; 2] = [30.0, 4.0];

#[test]
fn people_walk_at_their_speed_on_free_floor_and_any_instant_stands_alone() {
    let (scene, world) = building();
    let spec = PeopleSpec {
        count: 6,
        places: 8,
        ..PeopleSpec::default()
    };
    let t0 = 9.0 * 3600.0;
    let crowd = Crowd::new(&scene, &world, &spec, 42, t0, HALL).unwrap();
    assert_eq!(crowd.len(), 6);
    // Sampled every 0.5 s over an hour: never faster than the walking speed, mostly on the
    // move some of the time, always where a person fits.
    let dt = 0.5;
    let mut prev: Vec<PersonAt> = Vec::new();
    let mut now = Vec::new();
    let (mut moving, mut samples) = (0usize, 0usize);
    for step in 0..7200 {
        let t = t0 + step as f64 * dt;
        crowd.at(t, &mut now);
        for (a, b) in prev.iter().zip(&now) {
            let d = (b.at[0] - a.at[0]).hypot(b.at[1] - a.at[1]);
            assert!(
                d <= spec.speed_m_s * dt as f32 + 1e-3,
                "person {} jumped {d} m at t = {t}",
                b.person
            );
            moving += (d > 0.01) as usize;
            samples += 1;
        }
        if step % 97 == 0 {
            for p in &now {
                assert!(
                    world.footprint_fits(p.at, PERSON_CLEARANCE_M - 0.06),
                    "{p:?} at t = {t}"
                );
            }
        }
        prev = now.clone();
    }
    let share = moving as f64 / samples as f64;
    assert!(
        (0.05..0.9).contains(&share),
        "moving {share:.2} of the time"
    );
    // Evaluated alone, out of order, an instant gives the same positions.
    let t = t0 + 1234.5;
    crowd.at(t, &mut now);
    let fresh = Crowd::new(&scene, &world, &spec, 42, t0, HALL).unwrap();
    let mut again = Vec::new();
    fresh.at(t, &mut again);
    assert_eq!(now, again);
    // Another seed, other people.
    let other = Crowd::new(&scene, &world, &spec, 43, t0, HALL).unwrap();
    other.at(t, &mut again);
    assert_ne!(now, again);
}

#[test]
fn people_step_round_the_robot_instead_of_walking_through_it() {
    use wivi_sim::people::step_aside;
    let mut people = vec![
        PersonAt {
            person: 0,
            at: [10.2, 5.0],
            heading_rad: 0.0,
        },
        PersonAt {
            person: 1,
            at: [10.0, 5.0],
            heading_rad: 0.0,
        },
        PersonAt {
            person: 2,
            at: [12.0, 5.0],
            heading_rad: 0.0,
        },
    ];
    step_aside(&mut people, [10.0, 5.0], 0.77);
    assert!((people[0].at[0] - 10.77).abs() < 1e-5 && people[0].at[1] == 5.0);
    // Dead centre, walking east: steps to the right (south).
    assert!(
        (people[1].at[1] - (5.0 - 0.77)).abs() < 1e-5,
        "{:?}",
        people[1]
    );
    assert_eq!(people[2].at, [12.0, 5.0]);
}
