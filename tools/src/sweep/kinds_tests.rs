//! Tests of the kind sweeps' scenarios, levels and files.

use super::*;
use std::path::PathBuf;

const SETTINGS: PointSettings = PointSettings {
    seeds: 2,
    max_move_m: 10.0,
    power_aps: 5,
};

fn quick() -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/quick.toml");
    crate::training_table::load_scenario(&path).unwrap()
}

fn pieces(text: &str) -> Vec<String> {
    text.split(',').map(str::to_string).collect()
}

#[test]
fn remove_two_removes_exactly_the_two_aps_its_point_names() {
    let s = quick();
    let n = s.scene.access_points.len();
    let base = s.day("day90").unwrap();
    for seed_index in 0..3 {
        let (v, changes) = kind_variant(
            &s,
            "day90",
            (ChangeKind::Remove, Level::Count(2)),
            seed_index,
            &SETTINGS,
        )
        .unwrap();
        assert_eq!(changes.len(), 2);
        let day = v.day("day90").unwrap();
        assert_eq!(
            day.changes.aps, changes,
            "the day has exactly the recorded changes"
        );
        let scene = v.day_scene(day).unwrap();
        assert_eq!(scene.access_points.len(), n - 2);
        for c in &changes {
            let ApChange::Remove(id) = c else {
                panic!("{c:?}")
            };
            assert!(s.scene.access_points.iter().any(|a| &a.id == id));
            assert!(
                !scene.access_points.iter().any(|a| &a.id == id),
                "{id} is still there"
            );
        }
        // Everything else of the day stays: light, people, furniture, posters.
        assert_eq!((day.light, &day.people), (base.light, &base.people));
        assert_eq!(day.changes.furniture, base.changes.furniture);
        assert_eq!(day.changes.posters, base.changes.posters);
        // One removal of the same seed is one of the two.
        let (_, one) = kind_variant(
            &s,
            "day90",
            (ChangeKind::Remove, Level::Count(1)),
            seed_index,
            &SETTINGS,
        )
        .unwrap();
        assert_eq!(one[..], changes[..1]);
    }
    let draw = |i| {
        kind_variant(
            &s,
            "day90",
            (ChangeKind::Remove, Level::Count(4)),
            i,
            &SETTINGS,
        )
    };
    assert_ne!(
        draw(0).unwrap().1,
        draw(1).unwrap().1,
        "seeds draw other APs"
    );
    // Level 0 is the base day: the main test day without its own AP changes.
    let (v, none) = kind_variant(
        &s,
        "day90",
        (ChangeKind::Remove, Level::Count(0)),
        0,
        &SETTINGS,
    )
    .unwrap();
    assert!(none.is_empty());
    assert_eq!(
        v.day_scene(v.day("day90").unwrap()).unwrap().access_points,
        s.scene.access_points
    );
}

#[test]
fn the_ap_kinds_leave_the_photos_seeds_alone_and_light_and_people_do_not() {
    let s = quick();
    let levels = [
        (ChangeKind::Remove, Level::Count(1)),
        (ChangeKind::Move, Level::Count(2)),
        (ChangeKind::Replace, Level::Count(2)),
        (ChangeKind::Power, Level::Db(3.0)),
        (ChangeKind::Light, Level::Light(Light::Off)),
        (ChangeKind::People, Level::Count(30)),
    ];
    for (kind, level) in levels {
        let (a, _) = kind_variant(&s, "day90", (kind, level), 0, &SETTINGS).unwrap();
        let (b, _) = kind_variant(&s, "day90", (kind, level), 1, &SETTINGS).unwrap();
        assert_ne!(
            a.seeds.radio_measurement, b.seeds.radio_measurement,
            "{kind:?}"
        );
        // The survey's and the model's seeds stay: the sweep tests the run's model.
        assert_eq!(a.seeds.radio_environment, s.seeds.radio_environment);
        assert_eq!(a.seeds.training, s.seeds.training);
        if kind.radio_only() {
            assert_eq!(
                (a.seeds.camera, a.seeds.people),
                (s.seeds.camera, s.seeds.people)
            );
            assert_eq!(
                (b.seeds.camera, b.seeds.people),
                (s.seeds.camera, s.seeds.people)
            );
        } else {
            assert_ne!(a.seeds.camera, b.seeds.camera, "{kind:?}");
            assert_ne!(a.seeds.people, b.seeds.people, "{kind:?}");
        }
    }
}

#[test]
fn a_light_level_changes_the_days_light_and_nothing_else() {
    let s = quick();
    let mut base = s.day("day90").unwrap().clone();
    base.changes.aps.clear();
    assert_eq!(base.light, Light::Night);
    for light in Light::ALL {
        let level = Level::Light(light);
        let (v, changes) =
            kind_variant(&s, "day90", (ChangeKind::Light, level), 1, &SETTINGS).unwrap();
        assert!(changes.is_empty());
        let mut day = v.day("day90").unwrap().clone();
        assert_eq!(day.light, light);
        day.light = base.light;
        assert_eq!(day, base);
        assert_eq!(v.survey_day(), s.survey_day());
    }
    // The seeds of one seed index are the same at every level.
    let seeds = |level| {
        kind_variant(&s, "day90", (ChangeKind::Light, level), 1, &SETTINGS)
            .unwrap()
            .0
            .seeds
    };
    assert_eq!(
        seeds(Level::Light(Light::Day)),
        seeds(Level::Light(Light::Off))
    );
}

#[test]
fn people_and_power_levels_set_the_count_and_the_step() {
    let s = quick();
    let (v, _) = kind_variant(
        &s,
        "day90",
        (ChangeKind::People, Level::Count(30)),
        0,
        &SETTINGS,
    )
    .unwrap();
    let day = v.day("day90").unwrap();
    assert_eq!(day.people.count, 30);
    assert_eq!(day.light, s.day("day90").unwrap().light);
    let (_, changes) = kind_variant(
        &s,
        "day90",
        (ChangeKind::Power, Level::Db(6.0)),
        0,
        &SETTINGS,
    )
    .unwrap();
    assert_eq!(changes.len(), 5);
    for c in &changes {
        let ApChange::SetPower { ap, tx_2g4_dbm, .. } = c else {
            panic!("{c:?}")
        };
        let a = s.scene.access_points.iter().find(|a| &a.id == ap).unwrap();
        assert_eq!((tx_2g4_dbm.unwrap() - a.tx_2g4_dbm).abs(), 6.0);
    }
}

#[test]
fn bad_levels_are_refused_in_one_sentence_naming_the_flag() {
    let err = |kind, text: &str| {
        KindLevels::parse(kind, &pieces(text))
            .unwrap_err()
            .to_string()
    };
    assert!(err(ChangeKind::Remove, "0,-1").contains("--remove: \"-1\" is not a count"));
    assert!(err(ChangeKind::Move, "1.5").contains("--move: \"1.5\" is not a count"));
    assert!(err(ChangeKind::Power, "3,NaN").contains("--power: \"NaN\" is not a power step"));
    assert!(err(ChangeKind::Power, "-3").contains("a number ≥ 0"));
    assert!(err(ChangeKind::Light, "day,dusk")
        .contains("\"dusk\" is not a light condition (day, night or off)"));
    assert!(err(ChangeKind::People, "").contains("--people: no level given"));
    assert!(KindLevels::parse(ChangeKind::Replace, &[])
        .unwrap_err()
        .to_string()
        .contains("no level given"));
    assert!(err(ChangeKind::Remove, "1,2,1").contains("level 1 is given twice"));
    let ok = KindLevels::parse(ChangeKind::Power, &pieces("0, 3,10")).unwrap();
    assert_eq!(ok.levels, [Level::Db(0.0), Level::Db(3.0), Level::Db(10.0)]);
    let too_many = KindLevels::parse(ChangeKind::Replace, &pieces("0,21")).unwrap();
    let e = too_many.check(20, 5).unwrap_err().to_string();
    assert_eq!(
        e,
        "--replace: 21 APs asked for, the scene has 20 physical APs"
    );
    // People are not APs: 30 people on a floor of 20 APs is fine.
    KindLevels::parse(ChangeKind::People, &pieces("30"))
        .unwrap()
        .check(20, 5)
        .unwrap();
    let power = KindLevels::parse(ChangeKind::Power, &pieces("3")).unwrap();
    assert!(power
        .check(20, 21)
        .unwrap_err()
        .to_string()
        .starts_with("--power-aps: 21 APs"));
    assert!(power.check(20, 0).is_err());
    assert_eq!(
        (
            default_power_aps(20),
            default_power_aps(2),
            default_power_aps(1)
        ),
        (5, 1, 1)
    );
}

#[test]
fn levels_and_points_round_trip_through_json() {
    let levels = [
        Level::Count(2),
        Level::Db(3.0),
        Level::Db(1.5),
        Level::Light(Light::Night),
    ];
    let text = serde_json::to_string(&levels).unwrap();
    assert_eq!(text, r#"[2,3.0,1.5,"night"]"#);
    assert_eq!(serde_json::from_str::<Vec<Level>>(&text).unwrap(), levels);
    assert_eq!(
        point_dir("day90", ChangeKind::Light, levels[3], 1),
        "day90-light-night-seed1"
    );
    assert_eq!(
        point_dir("day90", ChangeKind::Power, levels[1], 0),
        "day90-power3dB-seed0"
    );
}

#[test]
fn kind_statistics_are_taken_per_level_over_the_seeds() {
    let p = |level, seed_index, rmse, under| KindPoint {
        level,
        seed_index,
        changes: Vec::new(),
        light: Light::Day,
        people: 0,
        n_test: 4,
        methods: BTreeMap::from([(
            "visual".to_string(),
            super::super::stats::summary(rmse, under),
        )]),
    };
    let (day, night) = (Level::Light(Light::Day), Level::Light(Light::Night));
    let pts = [
        p(day, 0, 1.0, 0.5),
        p(day, 1, 2.0, 1.0),
        p(night, 0, 5.0, 0.25),
        p(night, 1, 1.0, 0.75),
        p(night, 2, 3.0, 0.5),
    ];
    let s = &summarize_kind(&[day, night], &pts)["visual"];
    assert_eq!(s.len(), 2);
    assert_eq!((s[0].level, s[0].runs), (day, 2));
    assert_eq!((s[0].rmse_mean_m, s[0].rmse_std_m), (1.5, 0.5));
    assert_eq!((s[0].under_2m_mean, s[0].under_2m_std), (0.75, 0.25));
    assert_eq!((s[1].rmse_min_m, s[1].rmse_max_m, s[1].runs), (1.0, 5.0, 3));
    assert_eq!(s[1].rmse_mean_m, 3.0);
    assert!((s[1].rmse_std_m - (8.0f64 / 3.0).sqrt()).abs() < 1e-12);
    assert_eq!(s[1].under_2m_mean, 0.5);
}
