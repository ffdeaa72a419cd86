//! A scenario's `[train]` table read as the localizer's training settings. The simulator
//! parses the table ([`TrainingSpec`]) without knowing the localizer; this module, which
//! knows both, checks its names and ranges and turns it into [`TrainSettings`]. Every
//! command that loads a scenario loads it through [`load_scenario`], so a bad `[train]`
//! field is refused up front, naming the file and `train.FIELD`, as any other field is.

use std::path::Path;
use wivi_localizer::features::{Padding, Standardize};
use wivi_localizer::train::{LrSchedule, Recipe, RecipeOverrides, Selection, TrainSettings};
use wivi_sim::scenario::{PairCount, Scenario, ScenarioError, Seeds, TestSettings, TrainingSpec};

/// Reads, parses and validates a scenario file, its scene and its `[train]` table.
pub fn load_scenario(path: &Path) -> Result<Scenario, ScenarioError> {
    checked(Scenario::load(path)?)
}

/// Parses and validates scenario TOML (`path` names it and anchors the scene), with its
/// `[train]` table.
pub fn parse_scenario(source: &str, path: &Path) -> Result<Scenario, ScenarioError> {
    checked(Scenario::parse(source, path)?)
}

fn checked(scenario: Scenario) -> Result<Scenario, ScenarioError> {
    check(&scenario.file.train)
        .map_err(|(field, m)| ScenarioError::new(&scenario.path, format!("train.{field}"), m))?;
    Ok(scenario)
}

/// The localizer's training settings of an end-to-end run of `scenario`
/// ([`settings_of`] its `[train]`, `[test]`, survey and seeds).
pub fn train_settings(scenario: &Scenario) -> TrainSettings {
    let f = &scenario.file;
    settings_of(
        &f.train,
        &f.test,
        f.survey.photos_per_point,
        &scenario.seeds,
    )
}

/// A snake_case choice of the localizer's (`per_query`) as its enum, if it names one.
fn named<T: serde::de::DeserializeOwned>(name: &str) -> Option<T> {
    toml::Value::String(name.to_string()).try_into().ok()
}

/// A named choice of the table: its field, its value, whether a name is one of the
/// choices, and what the value must be (for the sentence).
type Choice<'a> = (&'a str, &'a Option<String>, fn(&str) -> bool, &'a str);

/// The field that is out of range and why, if any (names relative to `[train]`).
pub fn check(spec: &TrainingSpec) -> Result<(), (String, String)> {
    let bad = |f: &str, m: String| Err((f.to_string(), m));
    // Each named choice: its field, its value, whether a name is one, and what it must be.
    let choices: [Choice; 5] = [
        (
            "recipe",
            &spec.recipe,
            |r| Recipe::from_name(r).is_some(),
            "a recipe (recipes: \"robust\", \"paper\")",
        ),
        (
            "selection",
            &spec.selection,
            |r| Selection::from_name(r).is_some(),
            "a selection rule (rules: \"val_error\", \"val_loss\", \"last\")",
        ),
        (
            "lr_schedule",
            &spec.lr_schedule,
            |r| LrSchedule::from_name(r).is_some(),
            "a schedule (schedules: \"cosine\", \"constant\")",
        ),
        (
            "standardize",
            &spec.standardize,
            |r| named::<Standardize>(r).is_some(),
            "a choice (choices: \"per_query\", \"survey\", \"pooled\")",
        ),
        (
            "padding",
            &spec.padding,
            |r| named::<Padding>(r).is_some(),
            "a choice (choices: \"zero_rows\", \"zero_before_dft\")",
        ),
    ];
    for (field, value, known, what) in choices {
        if let Some(r) = value.as_deref().filter(|r| !known(r)) {
            return bad(field, format!("\"{r}\" is not {what}"));
        }
    }
    if let Some(PairCount::Word(w)) = &spec.pairs_per_point {
        if w != "all" {
            return bad(
                "pairs_per_point",
                format!("must be a count or \"all\", is \"{w}\""),
            );
        }
    }
    // Every range as the localizer checks a model's settings; its field names are this
    // table's, but the photo noise.
    apply(spec, TrainSettings::default())
        .check()
        .map_err(|(f, m)| {
            let f = if f == "noise" {
                "photo_noise".into()
            } else {
                f
            };
            (f, m)
        })
}

/// The recipe's settings with this table's fields set on them (M, S, the seed and the
/// WiFi-only choice are the caller's).
fn apply(spec: &TrainingSpec, base: TrainSettings) -> TrainSettings {
    let recipe = spec
        .recipe
        .as_deref()
        .and_then(Recipe::from_name)
        .unwrap_or(base.recipe);
    let mut s = TrainSettings {
        threads: base.threads,
        ..TrainSettings::for_recipe(recipe)
    };
    let set = |dst: &mut usize, v: Option<usize>| {
        if let Some(v) = v {
            *dst = v;
        }
    };
    set(&mut s.epochs, spec.epochs);
    set(&mut s.batch_size, spec.batch_size);
    set(&mut s.patience, spec.patience);
    set(&mut s.max_aps, spec.max_aps);
    match &spec.pairs_per_point {
        Some(PairCount::Count(n)) => s.pairs_per_point = Some(*n),
        Some(PairCount::Word(_)) => s.pairs_per_point = None,
        None => {}
    }
    let setf = |dst: &mut f64, v: Option<f64>| {
        if let Some(v) = v {
            *dst = v;
        }
    };
    setf(&mut s.learning_rate, spec.learning_rate);
    setf(&mut s.weight_decay, spec.weight_decay);
    RecipeOverrides {
        val_fraction: spec.val_fraction,
        selection: spec.selection.as_deref().and_then(Selection::from_name),
        calibrate: spec.calibrate,
        warmup_epochs: spec.warmup_epochs,
        lr_schedule: spec.lr_schedule.as_deref().and_then(LrSchedule::from_name),
        ap_vanish_max: spec.ap_vanish_max,
        ap_offset_db: spec.ap_offset_db,
        scan_noise_db: spec.scan_noise_db,
        missed_reading: spec.missed_reading,
        ap_move_max: spec.ap_move_max,
        ap_move_m: spec.ap_move_m,
        exposure_stops: spec.exposure_stops,
        white_balance_stops: spec.white_balance_stops,
        contrast: spec.contrast,
        photo_noise: spec.photo_noise,
        shift_px: spec.shift_px,
        occlusion: spec.occlusion,
        blur_px: spec.blur_px,
        shade: spec.shade,
        photo_order_from_deg: spec.photo_order_from_deg,
        viewpoint_m: spec.viewpoint_m,
        label_spread_m: spec.label_spread_m,
        visual_members: spec.visual_members,
        wifi_members: spec.wifi_members,
        member_folds: spec.member_folds,
        average_epochs: spec.average_epochs,
    }
    .apply(&mut s);
    s.features.floor_dbm = spec.floor_dbm.unwrap_or(s.features.floor_dbm);
    if let Some(v) = spec.standardize.as_deref().and_then(named) {
        s.features.standardize = v;
    }
    if let Some(v) = spec.padding.as_deref().and_then(named) {
        s.features.padding = v;
    }
    s
}

/// The localizer's settings: the defaults with this table's fields, M and S of the test
/// protocol, the training seed; WiFi only when the survey or the test takes no photos.
pub fn settings_of(
    spec: &TrainingSpec,
    test: &TestSettings,
    photos_per_point: usize,
    seeds: &Seeds,
) -> TrainSettings {
    let mut s = apply(spec, TrainSettings::default());
    s.seed = seeds.training;
    s.scans_per_query = test.scans_per_request;
    if test.photos_per_request > 0 {
        s.photos_per_query = test.photos_per_request;
    }
    s.wifi_only = test.photos_per_request == 0 || photos_per_point == 0;
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use wivi_sim::scenario::SeedSpec;

    #[test]
    fn fields_left_out_keep_the_localizer_defaults_and_m_s_come_from_the_test() {
        let spec: TrainingSpec = toml::from_str("epochs = 7\npairs_per_point = \"all\"").unwrap();
        let test = TestSettings {
            scans_per_request: 12,
            photos_per_request: 3,
            ..TestSettings::default()
        };
        let seeds = SeedSpec {
            master: 5,
            ..SeedSpec::default()
        }
        .resolve();
        let s = settings_of(&spec, &test, 100, &seeds);
        let d = TrainSettings::default();
        assert_eq!((s.epochs, s.pairs_per_point), (7, None));
        assert_eq!((s.batch_size, s.patience), (d.batch_size, d.patience));
        assert_eq!((s.scans_per_query, s.photos_per_query), (12, 3));
        assert_eq!(s.seed, seeds.training);
        assert!(!s.wifi_only);
        assert!(settings_of(&spec, &test, 0, &seeds).wifi_only);
        assert_eq!(s.average_epochs, d.average_epochs);
        // A field given reaches the settings.
        let spec: TrainingSpec = toml::from_str("average_epochs = 0").unwrap();
        assert_eq!(settings_of(&spec, &test, 100, &seeds).average_epochs, 0);
        assert!(toml::from_str::<TrainingSpec>("average_epochs = -1").is_err());
        let spec: TrainingSpec = toml::from_str("standardize = \"pooled\"").unwrap();
        assert!(check(&spec).is_ok());
        assert_eq!(
            settings_of(&spec, &test, 100, &seeds).features.standardize,
            Standardize::Pooled
        );
    }

    #[test]
    fn out_of_range_fields_are_named() {
        let field = |text: &str| {
            toml::from_str::<TrainingSpec>(text)
                .map(|spec| check(&spec))
                .unwrap()
                .unwrap_err()
                .0
        };
        assert_eq!(field("epochs = 0"), "epochs");
        assert_eq!(field("pairs_per_point = \"most\""), "pairs_per_point");
        assert_eq!(field("val_fraction = 1.0"), "val_fraction");
        assert_eq!(field("learning_rate = 0.0"), "learning_rate");
        assert_eq!(field("recipe = \"fast\""), "recipe");
        assert_eq!(field("selection = \"best\""), "selection");
        assert_eq!(field("lr_schedule = \"step\""), "lr_schedule");
        assert_eq!(field("ap_vanish_max = -0.1"), "ap_vanish_max");
        assert_eq!(field("missed_reading = 1.0"), "missed_reading");
        assert_eq!(field("ap_move_max = -0.1"), "ap_move_max");
        assert_eq!(field("ap_move_m = 2000"), "ap_move_m");
        assert_eq!(field("ap_offset_db = nan"), "ap_offset_db");
        assert_eq!(field("photo_noise = -1.0"), "photo_noise");
        assert_eq!(field("shift_px = 20"), "shift_px");
        assert_eq!(field("learning_rate = nan"), "learning_rate");
        assert_eq!(field("learning_rate = -1.0"), "learning_rate");
        assert_eq!(field("weight_decay = nan"), "weight_decay");
        assert_eq!(field("floor_dbm = 500.0"), "floor_dbm");
        assert_eq!(field("max_aps = 0"), "max_aps");
        assert_eq!(field("blur_px = 1e9"), "blur_px");
        assert_eq!(field("shade = 1.0"), "shade");
        assert_eq!(field("visual_members = 0"), "visual_members");
        assert_eq!(field("visual_members = 9"), "visual_members");
        assert_eq!(field("wifi_members = 0"), "wifi_members");
        assert_eq!(field("wifi_members = 9"), "wifi_members");
        assert_eq!(field("batch_size = 100000"), "batch_size");
        assert_eq!(field("epochs = 3\nwarmup_epochs = 4"), "warmup_epochs");
        assert_eq!(
            field("photo_order_from_deg = 400.0"),
            "photo_order_from_deg"
        );
        assert_eq!(field("label_spread_m = -1.0"), "label_spread_m");
        assert_eq!(field("standardize = \"global\""), "standardize");
        assert_eq!(field("padding = \"mirror\""), "padding");
        assert!(toml::from_str::<TrainingSpec>("epoch = 3").is_err());
    }

    #[test]
    fn an_unknown_choice_names_the_choices() {
        let message = |text: &str| check(&toml::from_str(text).unwrap()).unwrap_err().1;
        for (text, expected) in [
            (
                "recipe = \"fast\"",
                "\"fast\" is not a recipe (recipes: \"robust\", \"paper\")",
            ),
            (
                "selection = \"best\"",
                "\"best\" is not a selection rule (rules: \"val_error\", \"val_loss\", \"last\")",
            ),
            (
                "lr_schedule = \"step\"",
                "\"step\" is not a schedule (schedules: \"cosine\", \"constant\")",
            ),
            (
                "standardize = \"global\"",
                "\"global\" is not a choice (choices: \"per_query\", \"survey\", \"pooled\")",
            ),
            (
                "padding = \"mirror\"",
                "\"mirror\" is not a choice (choices: \"zero_rows\", \"zero_before_dft\")",
            ),
        ] {
            assert_eq!(message(text), expected, "{text}");
        }
    }

    #[test]
    fn the_recipe_sets_the_defaults_and_fields_override_them() {
        let test = TestSettings::default();
        let seeds = SeedSpec::default().resolve();
        let robust: TrainingSpec = toml::from_str("").unwrap();
        let s = settings_of(&robust, &test, 100, &seeds);
        assert_eq!(s.recipe, Recipe::Robust);
        assert!(s.calibrate && s.val_fraction > 0.0 && s.wifi_augment.is_active());
        assert_eq!(s.photo_order_from_deg, -45.0);
        let paper: TrainingSpec =
            toml::from_str("recipe = \"paper\"\nap_vanish_max = 0.2").unwrap();
        let p = settings_of(&paper, &test, 100, &seeds);
        assert_eq!(p.recipe, Recipe::Paper);
        assert_eq!((p.val_fraction, p.calibrate), (0.0, false));
        assert_eq!(p.selection, Selection::Last);
        assert_eq!(p.wifi_augment.ap_vanish_max, 0.2);
        assert_eq!(p.photo_order_from_deg, 0.0);
        assert!(!p.photo_augment.is_active());
    }
}
