//! The world built from a small scene: what segments cross, where the robot fits.

mod common;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;
use wivi_sim::scene::layout::Part;
use wivi_sim::world::{Crossing, Element};
use wivi_sim::{Scene, World};

/// A 10 m × 6 m box of 0.2 m concrete, split at y = 3 by a plasterboard partition with a
/// closed wood door at x = 3 and an open one at x = 7; a bank of lockers, a pillar and a
/// whiteboard on the wall.
const SCENE: &str = r##"
name = "two rooms"
outline = [[0, 0], [10, 0], [10, 6], [0, 6]]
ceiling_height_m = 3.0
[materials.concrete]
radio = { loss_2g4_db = 12, loss_5g_db = 17 }
[materials.plasterboard]
radio = { loss_2g4_db = 3, loss_5g_db = 4 }
[materials.wood]
radio = { loss_2g4_db = 3, loss_5g_db = 4 }
[materials.metal]
radio = { loss_2g4_db = 20, loss_5g_db = 25 }
[[walls]]
id = "outer"
points = [[0, 0], [10, 0], [10, 6], [0, 6]]
closed = true
thickness_m = 0.2
material = "concrete"
[[walls]]
id = "partition"
points = [[0, 3], [10, 3]]
thickness_m = 0.1
material = "plasterboard"
[[doors]]
id = "closed-door"
at = [3, 3]
width_m = 1.0
leaf = "wood"
state = "closed"
[[doors]]
id = "open-door"
at = [7, 3]
width_m = 1.0
leaf = "wood"
state = "open"
[[furniture]]
id = "lockers"
kind = "locker"
shape = "box"
at = [2, 1]
size_m = [0.5, 0.5, 1.8]
material = "metal"
repeat = { count = [3, 1], step_m = [1.0, 0] }
[[furniture]]
id = "pillar"
kind = "pillar"
shape = "cylinder"
at = [8, 1.5]
radius_m = 0.3
height_m = 3.0
material = "concrete"
[[furniture]]
id = "board"
kind = "whiteboard"
shape = "box"
at = [5, 5.85]
size_m = [2.0, 0.05, 1.0]
elevation_m = 1.2
material = "wood"
"##;

fn world() -> (Scene, World) {
    let scene = Scene::parse(SCENE, Path::new("two-rooms.toml")).unwrap();
    let world = World::new(&scene);
    (scene, world)
}

fn crossings(w: &World, a: [f32; 3], b: [f32; 3]) -> Vec<Crossing> {
    let mut out = vec![];
    w.segment_crossings(a, b, &mut out);
    out
}

fn material<'a>(w: &'a World, c: &Crossing) -> &'a str {
    &w.materials()[c.material].0
}

#[test]
fn a_segment_through_a_closed_door_crosses_its_leaf_and_nothing_else() {
    let (_, w) = world();
    let c = crossings(&w, [3.0, 1.5, 1.0], [3.0, 4.5, 1.0]);
    assert_eq!(c.len(), 1, "{c:?}");
    assert_eq!(
        c[0].part,
        Element::Block(Part::DoorLeaf {
            door: 0,
            open: false
        })
    );
    assert_eq!(material(&w, &c[0]), "wood");
    // The leaf is 45 mm thick, centred on y = 3.
    assert!((c[0].length_m - 0.045).abs() < 1e-4, "{c:?}");
    assert!((c[0].entry_m - (1.5 - 0.0225)).abs() < 1e-4);
    assert!((c[0].thickness_m - 0.045).abs() < 1e-6);
}

#[test]
fn a_segment_through_an_open_doorway_crosses_nothing_but_above_it_hits_the_lintel() {
    let (_, w) = world();
    assert!(crossings(&w, [7.2, 1.5, 1.0], [7.2, 4.5, 1.0]).is_empty());
    assert!(w.line_of_sight([7.2, 1.5, 1.0], [7.2, 4.5, 1.0]));
    let c = crossings(&w, [7.2, 1.5, 2.5], [7.2, 4.5, 2.5]);
    assert_eq!(c.len(), 1);
    assert_eq!(c[0].part, Element::Block(Part::Wall { wall: 1 }));
    assert!((c[0].length_m - 0.1).abs() < 1e-4);
}

#[test]
fn a_long_slanted_segment_lists_every_solid_in_order_with_its_crossing_length() {
    let (_, w) = world();
    // From outside the west wall, at AP height, to the east room at 1 m, along y = 4.5.
    let a = [-1.0, 4.5, 2.7];
    let b = [11.0, 4.5, 1.0];
    let c = crossings(&w, a, b);
    let names: Vec<&str> = c.iter().map(|c| material(&w, c)).collect();
    assert_eq!(names, ["concrete", "concrete"], "{c:?}");
    assert!(c[0].entry_m < c[1].entry_m);
    // The segment's slope stretches the 0.2 m wall: 0.2 · |ab| / |ab_x|.
    let len = ((12.0f32).powi(2) + 1.7f32.powi(2)).sqrt();
    let expect = 0.2 * len / 12.0;
    assert!((c[0].length_m - expect).abs() < 1e-4, "{c:?}");
    assert!((c[0].entry_m - 0.9 * len / 12.0).abs() < 1e-3);
}

#[test]
fn every_copy_of_repeated_furniture_is_solid_and_a_cylinder_gets_its_chord() {
    let (_, w) = world();
    let c = crossings(&w, [0.5, 1.0, 1.0], [9.5, 1.0, 1.0]);
    let lockers: Vec<usize> = c
        .iter()
        .filter_map(|c| match c.part {
            Element::Furniture { furniture: 0, copy } => Some(copy),
            _ => None,
        })
        .collect();
    assert_eq!(lockers, [0, 1, 2]);
    for l in c.iter().filter(|c| material(&w, c) == "metal") {
        assert!((l.length_m - 0.5).abs() < 1e-4);
    }
    // The pillar at (8, 1.5), r = 0.3: the line y = 1 passes 0.5 m from its axis, missing it;
    // y = 1.5 passes through its axis.
    assert!(!c
        .iter()
        .any(|c| matches!(c.part, Element::Furniture { furniture: 1, .. })));
    let c = crossings(&w, [6.5, 1.5, 1.0], [9.5, 1.5, 1.0]);
    assert_eq!(c.len(), 1);
    assert!((c[0].length_m - 0.6).abs() < 1e-4);
}

#[test]
fn a_wall_mounted_board_is_crossed_only_at_its_height() {
    let (_, w) = world();
    let below = crossings(&w, [5.0, 4.5, 0.8], [5.0, 7.0, 0.8]);
    assert!(below
        .iter()
        .all(|c| !matches!(c.part, Element::Furniture { furniture: 2, .. })));
    let at = crossings(&w, [5.0, 4.5, 1.7], [5.0, 7.0, 1.7]);
    assert!(at
        .iter()
        .any(|c| matches!(c.part, Element::Furniture { furniture: 2, .. })));
}

#[test]
fn the_robot_fits_in_rooms_and_doorways_but_not_in_walls_closed_doors_or_furniture() {
    let (_, w) = world();
    let r = 0.27;
    assert!(w.footprint_fits([5.0, 1.5], r));
    assert!(w.footprint_fits([7.0, 3.0], r), "open doorway");
    assert!(!w.footprint_fits([3.0, 3.0], r), "closed door");
    assert!(!w.footprint_fits([5.0, 3.0], r), "partition");
    assert!(!w.footprint_fits([5.0, 0.2], r), "outer wall");
    assert!(!w.footprint_fits([3.0, 1.0], r), "lockers");
    assert!(!w.footprint_fits([8.4, 1.5], r), "pillar");
    assert!(!w.footprint_fits([12.0, 1.5], r), "outside");
    // 0.27 m from the partition's face is clear, 0.2 m is not.
    assert!(w.footprint_fits([5.0, 3.0 - 0.05 - 0.28], r));
    assert!(!w.footprint_fits([5.0, 3.0 - 0.05 - 0.2], r));
}

#[test]
fn free_positions_are_seeded_and_always_fit() {
    let (_, w) = world();
    let draw = |seed| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..50)
            .map(|_| w.sample_free_position(&mut rng, 0.27).unwrap())
            .collect::<Vec<_>>()
    };
    let a = draw(7);
    assert_eq!(a, draw(7));
    assert_ne!(a, draw(8));
    assert!(a.iter().all(|&p| w.footprint_fits(p, 0.27)));
}

#[test]
fn the_world_can_be_shared_between_threads() {
    fn shared<T: Send + Sync>() {}
    shared::<World>();
}

#[test]
fn a_kinematic_robot_stops_at_a_wall_and_does_not_change_radio_queries() {
    use rapier3d::control::KinematicCharacterController;
    use rapier3d::prelude::*;
    let (_, mut w) = world();
    let before = crossings(&w, [1.0, 1.5, 1.0], [1.0, 4.5, 1.0]);
    let body = w.physics.insert_body(
        RigidBodyBuilder::kinematic_position_based().translation(Vector::new(1.0, 1.5, 0.0)),
    );
    let shape = SharedShape::cylinder(0.5, 0.27);
    let upright = Pose::new(
        Vector::new(0.0, 0.0, 0.55),
        Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0),
    );
    w.physics.insert_collider(
        ColliderBuilder::new(shape.clone()).position(upright),
        Some(body),
    );
    w.physics.step();
    let controller = KinematicCharacterController {
        up: Vector::Z,
        ..Default::default()
    };
    // Drive north towards the partition at y = 3 (face at 2.95) in 5 cm steps.
    for _ in 0..60 {
        let t = w.physics.bodies[body].translation();
        let pose = Pose::new(
            t + Vector::new(0.0, 0.0, 0.55),
            upright.rotation.to_scaled_axis(),
        );
        let moved = {
            let queries = w
                .physics
                .query_pipeline_with_filter(QueryFilter::only_fixed());
            controller.move_shape(
                1.0 / 20.0,
                &queries,
                &*shape,
                &pose,
                Vector::new(0.0, 0.05, 0.0),
                |_| {},
            )
        };
        w.physics.bodies[body].set_next_kinematic_translation(t + moved.translation);
        w.physics.step();
    }
    let y = w.physics.bodies[body].translation().y;
    assert!(
        y > 2.5 && y < 2.95 - 0.27 + 0.01,
        "robot stopped at y = {y}"
    );
    assert_eq!(before, crossings(&w, [1.0, 1.5, 1.0], [1.0, 4.5, 1.0]));
}

/// Random segments over the teaching building, AP height to receiver height and beyond.
fn random_segments(scene: &Scene, n: usize, seed: u64) -> Vec<([f32; 3], [f32; 3])> {
    use rand::Rng;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = scene.bounds();
    let mut p = || {
        [
            rng.random_range(lo[0] - 1.0..hi[0] + 1.0),
            rng.random_range(lo[1] - 1.0..hi[1] + 1.0),
            rng.random_range(0.1..2.9),
        ]
    };
    (0..n).map(|_| (p(), p())).collect()
}

#[test]
fn segment_queries_find_exactly_what_testing_every_solid_finds() {
    let scene = common::building();
    let w = World::new(&scene);
    let mut total = 0;
    for (a, b) in random_segments(&scene, 1500, 11) {
        let got: Vec<usize> = crossings(&w, a, b).iter().map(|c| c.solid).collect();
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let mut want: Vec<(f32, usize)> = w
            .solids()
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.shape.clip_segment(a, d).map(|(t0, _)| (t0, i)))
            .collect();
        want.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        let want: Vec<usize> = want.into_iter().map(|x| x.1).collect();
        assert_eq!(got, want, "segment {a:?} → {b:?}");
        assert_eq!(w.line_of_sight(a, b), want.is_empty());
        total += want.len();
    }
    // The segments must cross things, or the comparison proves little.
    assert!(total > 3000, "{total}");
}

#[test]
fn entry_distances_agree_with_rapiers_own_ray_casts() {
    use rapier3d::prelude::{QueryFilter, Ray, Vector};
    let scene = common::building();
    let w = World::new(&scene);
    let queries = w
        .physics
        .query_pipeline_with_filter(QueryFilter::only_fixed());
    let mut checked = 0;
    for (a, b) in random_segments(&scene, 400, 12) {
        let d = Vector::new(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
        let len = d.length();
        let ray = Ray::new(Vector::new(a[0], a[1], a[2]), d / len);
        let mut rapier: Vec<(usize, f32)> = queries
            .intersect_ray(ray, len, true)
            .filter_map(|(h, _, hit)| w.solid_of(h).map(|s| (s, hit.time_of_impact)))
            .collect();
        rapier.sort_by_key(|x| x.0);
        let mut ours: Vec<(usize, f32)> = crossings(&w, a, b)
            .iter()
            .map(|c| (c.solid, c.entry_m))
            .collect();
        ours.sort_by_key(|x| x.0);
        // Grazing contacts (a face touched, length ~0) may be counted by one and not the
        // other; compare the solids crossed by more than a millimetre.
        let solid_inside = |s: usize| {
            crossings(&w, a, b)
                .iter()
                .any(|c| c.solid == s && c.length_m > 1e-3)
        };
        for (s, t) in &ours {
            if !solid_inside(*s) {
                continue;
            }
            let r = rapier.iter().find(|x| x.0 == *s);
            let r = r.unwrap_or_else(|| panic!("rapier misses solid {s} on {a:?} → {b:?}"));
            assert!((r.1 - t).abs() < 2e-3, "solid {s}: rapier {} ours {t}", r.1);
            checked += 1;
        }
    }
    assert!(checked > 500, "{checked}");
}

#[test]
fn a_pile_of_identical_copies_is_answered_copy_by_copy() {
    // 2000 copies of one box stacked in one place: a degenerate tree for any BVH builder. A
    // scene file may not stack copies (the loader refuses a step of 0), so the pile is made
    // after loading: the world must still answer it.
    assert!(SCENE.contains("repeat = { count = [3, 1], step_m = [1.0, 0] }"));
    let mut scene = Scene::parse(SCENE, Path::new("pile.toml")).unwrap();
    scene.furniture[0].repeat = Some(wivi_sim::scene::Repeat {
        count: [2000, 1],
        step_m: [0.0, 0.0],
    });
    let w = World::new(&scene);
    let c = crossings(&w, [0.5, 1.0, 1.0], [4.0, 1.0, 1.0]);
    let copies: Vec<usize> = c
        .iter()
        .filter_map(|c| match c.part {
            Element::Furniture { furniture: 0, copy } => Some(copy),
            _ => None,
        })
        .collect();
    assert_eq!(copies, (0..2000).collect::<Vec<_>>());
    assert!(!w.line_of_sight([0.5, 1.0, 1.0], [4.0, 1.0, 1.0]));
}
