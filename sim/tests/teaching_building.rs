//! The default scene is the floor the issue asks for: a teaching building with classrooms,
//! offices, corridors, 58 logical APs and a survey along its halls and corridors.

mod common;

use wivi_sim::scene::{Band, FurnitureKind, RoomKind};
use wivi_sim::world::Element;
use wivi_sim::World;

#[test]
fn it_has_the_rooms_of_a_teaching_building() {
    let s = common::building();
    let count = |k: RoomKind| s.rooms.iter().filter(|r| r.kind == k).count();
    assert!(count(RoomKind::Classroom) >= 12);
    assert!(count(RoomKind::Corridor) >= 2);
    assert!(count(RoomKind::Office) >= 3);
    for k in [
        RoomKind::Hall,
        RoomKind::Toilet,
        RoomKind::Stairwell,
        RoomKind::Cafeteria,
    ] {
        assert!(count(k) >= 1, "{k:?}");
    }
    let (lo, hi) = s.bounds();
    assert_eq!((hi[0] - lo[0], hi[1] - lo[1]), (60.0, 30.0));
    // The entrance: exterior glass doors.
    assert!(
        s.doors
            .iter()
            .filter(|d| d.exterior && d.leaf == "glass_door")
            .count()
            >= 2
    );
}

#[test]
fn twenty_ceiling_aps_broadcast_58_logical_aps_on_valid_channels() {
    let s = common::building();
    assert_eq!(s.access_points.len(), 20);
    assert_eq!(s.logical_aps().len(), 58);
    for ap in &s.access_points {
        assert_eq!(ap.height_m, 2.7, "{}", ap.id);
        assert!((2..=3).contains(&ap.bssids.len()));
        for b in &ap.bssids {
            let ch = b.channel.unwrap();
            match b.band {
                Band::Ghz2_4 => assert!([1, 6, 11].contains(&ch), "{} {ch}", ap.id),
                Band::Ghz5 => assert!((36..=144).contains(&ch) && ch % 4 == 0, "{} {ch}", ap.id),
            }
        }
    }
}

#[test]
fn the_survey_runs_along_halls_and_corridors_every_one_and_a_half_to_two_metres() {
    let s = common::building();
    let points = s.survey_points();
    assert!((90..=110).contains(&points.len()), "{}", points.len());
    for p in &points {
        let room = s.room(p.room.as_deref().unwrap()).unwrap();
        assert!(
            matches!(room.kind, RoomKind::Hall | RoomKind::Corridor),
            "{p:?}"
        );
        let nearest = points
            .iter()
            .filter(|q| q.index != p.index)
            .map(|q| ((q.at[0] - p.at[0]).powi(2) + (q.at[1] - p.at[1]).powi(2)).sqrt())
            .fold(f32::INFINITY, f32::min);
        assert!((1.4..=2.05).contains(&nearest), "{p:?}: nearest {nearest}");
    }
}

#[test]
fn every_radio_material_in_use_cites_its_source() {
    let s = common::building();
    let world = World::new(&s);
    for solid in world.solids() {
        let (name, m) = &world.materials()[solid.material];
        assert!(!m.radio.source.is_empty(), "{name}");
        assert!(
            m.radio.loss_2g4_db > 0.0 && m.radio.loss_5g_db >= m.radio.loss_2g4_db,
            "{name}"
        );
    }
}

#[test]
fn corridor_b_east_of_the_cafeteria_is_a_look_alike_stretch_and_corridor_a_west_is_distinctive() {
    let s = common::building();
    let in_box = |p: [f32; 2], x0: f32, x1: f32, y0: f32, y1: f32| {
        (x0..=x1).contains(&p[0]) && (y0..=y1).contains(&p[1])
    };
    let b_east = s
        .posters
        .iter()
        .filter(|p| in_box(p.at, 27.0, 52.0, 19.0, 22.0));
    assert_eq!(b_east.count(), 0);
    let a_west = s
        .posters
        .iter()
        .filter(|p| in_box(p.at, 0.0, 16.0, 8.0, 11.0));
    assert!(a_west.count() >= 5);
    // The same locker banks repeat along the stretch (x = 27 to 52; beyond it C114's bank by
    // the exit is shorter).
    let banks: Vec<_> = s
        .furniture
        .iter()
        .filter(|f| {
            (27.0..52.0).contains(&f.at[0])
                && (19.0..22.0).contains(&f.at[1])
                && f.material == "metal_locker"
        })
        .collect();
    assert!(banks.len() >= 3);
    assert!(banks
        .windows(2)
        .all(|w| w[0].size_m == w[1].size_m && w[0].repeat == w[1].repeat));
}

#[test]
fn the_wings_differ_as_a_real_buildings_do_outside_the_look_alike_stretches() {
    // Corridor A and B are painted differently (wings colour-coded), the west wing's lockers
    // differ from the east wing's, and boards hang only outside the look-alike stretches
    // (scenes/README.md, "Content of the default building against aliasing").
    let s = common::building();
    let finish = |name: &str| s.room(name).unwrap().wall_finish.clone().unwrap();
    assert_ne!(finish("Corridor A"), finish("Corridor B"));
    let bank = |id: &str| {
        s.furniture
            .iter()
            .find(|f| f.id.as_deref() == Some(id))
            .unwrap()
            .material
            .clone()
    };
    assert_ne!(bank("lockers-A-C102"), bank("lockers-A-C105"));
    let boards: Vec<_> = s
        .furniture
        .iter()
        .filter(|f| f.kind == FurnitureKind::Noticeboard && (8.0..22.0).contains(&f.at[1]))
        .collect();
    assert!(boards.len() >= 8, "{}", boards.len());
    for b in boards {
        let in_b = (19.0..22.0).contains(&b.at[1]) && (27.0..52.0).contains(&b.at[0]);
        let in_a = (8.0..11.0).contains(&b.at[1]) && (44.0..54.0).contains(&b.at[0]);
        assert!(!in_a && !in_b, "{:?} in a look-alike stretch", b.id);
    }
}

#[test]
fn a_path_from_corridor_a_to_corridor_b_crosses_the_concrete_spine_walls() {
    let s = common::building();
    let world = World::new(&s);
    let mut out = Vec::new();
    // AP-02 at (20, 9.5, 2.7 m) to a receiver in Corridor B at (20, 20.5, 1 m): through the
    // spine wall y = 11, office O02/O04's partition y = 15 and the spine wall y = 19.
    world.segment_crossings([20.0, 9.5, 2.7], [20.0, 20.5, 1.0], &mut out);
    let names: Vec<&str> = out
        .iter()
        .map(|c| world.materials()[c.material].0.as_str())
        .collect();
    assert_eq!(
        names.iter().filter(|n| **n == "concrete_painted").count(),
        2,
        "{names:?}"
    );
    assert!(names.contains(&"plasterboard"), "{names:?}");
    assert!(out.iter().all(|c| c.length_m > 0.0 && c.length_m < 2.0));
    assert!(out.windows(2).all(|w| w[0].entry_m <= w[1].entry_m));
    // Along Corridor A at head height the line of sight is clear through the open fire door;
    // from the ceiling down it meets the fire door's lintel (2.1 m) at x = 16.
    assert!(world.line_of_sight([6.0, 9.5, 1.5], [40.0, 9.5, 1.0]));
    assert!(!world.line_of_sight([6.0, 9.5, 2.7], [40.0, 9.5, 1.0]));
    assert!(out
        .iter()
        .all(|c| !matches!(c.part, Element::Furniture { .. }) || c.entry_m > 0.0));
}
