//! What a recording depends on, and the copies of it that a dataset keeps beside its data:
//! `scenario.toml` (the scenario file's bytes) and `scene.toml` (the scene file's bytes). A
//! recording interrupted (or, in `wivi run`, finished) in a directory is taken up again only
//! when both copies describe the same recording as the scenario at hand: the same parts of
//! the scenario file that the day's recording depends on, and the same scene as parsed (so
//! comments, layout and the free-text descriptions do not count; a number does).

use crate::scenario::{Scenario, ScenarioFile, TrainingSpec};
use crate::scene::Scene;
use std::path::Path;
use wivi_dataset::DatasetError;

/// File beside the dataset that holds a copy of the scenario it was made from.
pub const SCENARIO_COPY: &str = "scenario.toml";

/// File beside the dataset that holds a copy of the scene it was made on.
pub const SCENE_COPY: &str = "scene.toml";

/// The parts of a scenario file that a recording of `day` depends on: everything but the
/// training table, the description, the scene's path (its content is compared apart), the
/// other days and, for the survey, the test protocol.
fn recording_inputs(file: &ScenarioFile, day: &str, survey: bool) -> ScenarioFile {
    let mut f = file.clone();
    // The scene counts by its content (`scene.toml`), not by where it lies.
    f.scene = Default::default();
    f.train = TrainingSpec::default();
    f.description.clear();
    f.days.retain(|d| d.name == day);
    if survey {
        f.survey.day = Some(day.to_string());
        f.test = Default::default();
    } else if f.survey.day.is_none() {
        f.survey.day = file.days.first().map(|d| d.name.clone());
    }
    f
}

/// Whether the scenario copy `copy` (the text of a dataset's `scenario.toml`) describes the
/// same recording of `day` as `scenario` does (`survey`: the survey, else a test run).
pub fn same_recording(copy: &str, scenario: &Scenario, day: &str, survey: bool) -> bool {
    recording_difference(copy, scenario, day, survey).is_none()
}

/// Where the scenario copy `copy` and `scenario` differ for the recording of `day`: the
/// first field that differs (`survey.scans_per_point`), `""` when the copy does not parse;
/// `None` when they describe the same recording.
fn recording_difference(
    copy: &str,
    scenario: &Scenario,
    day: &str,
    survey: bool,
) -> Option<String> {
    let Ok(old) = toml::from_str::<ScenarioFile>(copy) else {
        return Some(String::new());
    };
    let (old, new) = (
        recording_inputs(&old, day, survey),
        recording_inputs(&scenario.file, day, survey),
    );
    if old == new {
        return None;
    }
    let field = match (toml::Value::try_from(&old), toml::Value::try_from(&new)) {
        (Ok(a), Ok(b)) => first_difference(&a, &b, ""),
        _ => String::new(),
    };
    // The copy's one day is the scenario's `days[i]`.
    let i = scenario.file.days.iter().position(|d| d.name == day);
    Some(match (field.strip_prefix("days[0]"), i) {
        (Some(rest), Some(i)) => format!("days[{i}]{rest}"),
        _ if field.is_empty() => "setting".to_string(),
        _ => field,
    })
}

/// The dotted path of the first field where `a` and `b` differ (`days[0].people.count`).
fn first_difference(a: &toml::Value, b: &toml::Value, at: &str) -> String {
    use toml::Value;
    let join = |key: &str| match at {
        "" => key.to_string(),
        _ => format!("{at}.{key}"),
    };
    match (a, b) {
        (Value::Table(x), Value::Table(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                match (x.get(k), y.get(k)) {
                    (Some(p), Some(q)) if p == q => {}
                    (Some(p), Some(q)) => return first_difference(p, q, &join(k)),
                    _ => return join(k),
                }
            }
            at.to_string()
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find(|(_, (p, q))| p != q)
            .map_or(at.to_string(), |(i, (p, q))| {
                first_difference(p, q, &format!("{at}[{i}]"))
            }),
        _ => at.to_string(),
    }
}

/// Whether the scene copy `copy` (the text of a dataset's `scene.toml`) is the scene `scene`,
/// but for its description.
pub fn same_scene(copy: &str, scene: &Scene) -> bool {
    let plain = |s: &Scene| Scene {
        description: String::new(),
        ..s.clone()
    };
    toml::from_str::<Scene>(copy).is_ok_and(|old| plain(&old) == plain(scene))
}

/// Refuses the recording in `dir` (finished or interrupted) unless its copies describe the
/// recording of `day` (`survey`: the survey, else a test run) that `scenario` makes: one
/// sentence naming the copy at fault.
pub fn check_recording(
    dir: &Path,
    scenario: &Scenario,
    day: &str,
    survey: bool,
) -> Result<(), DatasetError> {
    let advice = format!("remove {} or choose another --out", dir.display());
    let read = |name: &str, missing: &str| {
        let path = dir.join(name);
        if !path.exists() {
            return Err(DatasetError::new(&path, "", format!("{missing}; {advice}")));
        }
        wivi_dataset::io::read_text(&path, crate::scene::MAX_FILE_BYTES)
            .map_err(|m| DatasetError::new(&path, "", format!("{m}; {advice}")))
    };
    let path = dir.join(SCENARIO_COPY);
    let copy = read(
        SCENARIO_COPY,
        "is missing, so which scenario made this recording is unknown",
    )?;
    if let Some(field) = recording_difference(&copy, scenario, day, survey) {
        let what = match field.as_str() {
            "" => "does not read as a scenario".to_string(),
            f => format!("has another {f} than {}", scenario.path.display()),
        };
        return Err(DatasetError::new(
            &path,
            "",
            format!(
                "{what}, so this is another recording of day \"{day}\" and adding to it \
                 would mix the two; {advice}"
            ),
        ));
    }
    let path = dir.join(SCENE_COPY);
    let copy = read(
        SCENE_COPY,
        "is missing (a wivi older than the scene copy made this recording), so whether the \
         scene has changed since is unknown",
    )?;
    if !same_scene(&copy, &scenario.scene) {
        return Err(DatasetError::new(
            &path,
            "",
            format!(
                "is another scene than {} (an AP, a wall or a setting differs), and adding to \
                 this recording would mix the two; {advice}",
                scenario.scene_path.display()
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn quick() -> Scenario {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/quick.toml");
        Scenario::load(&path).unwrap()
    }

    #[test]
    fn a_recording_is_kept_across_edits_that_do_not_change_it() {
        let s = quick();
        let text = s.source.clone();
        assert!(same_recording(&text, &s, "day0", true));
        assert!(same_recording(&text, &s, "day90", false));
        // Training settings and the description are not part of any recording.
        let edited = text
            .replace("epochs = 10", "epochs = 3")
            .replace("description = \"", "description = \"edited: ");
        assert!(same_recording(&edited, &s, "day0", true));
        assert!(same_recording(&edited, &s, "day90", false));
        // A test-day change leaves the survey but not the test run.
        let moved = text.replace("remove = \"AP-07\"", "remove = \"AP-08\"");
        assert!(same_recording(&moved, &s, "day0", true));
        assert!(!same_recording(&moved, &s, "day90", false));
        // The test protocol is not part of the survey; the survey's size is part of both.
        let denser = text.replace("request_every_m = 3.0", "request_every_m = 2.0");
        assert!(same_recording(&denser, &s, "day0", true));
        assert!(!same_recording(&denser, &s, "day90", false));
        let more = text.replace("scans_per_point = 200", "scans_per_point = 300");
        assert!(!same_recording(&more, &s, "day0", true));
        assert!(!same_recording(&more, &s, "day90", false));
        assert!(!same_recording("not toml [", &s, "day0", true));
        // The scene counts by its content, not by its path.
        let elsewhere = text.replace("../scenes/", "../../wivi/scenes/");
        assert_ne!(elsewhere, text);
        assert!(same_recording(&elsewhere, &s, "day0", true));
        // The refusal names the field.
        assert_eq!(
            recording_difference(&more, &s, "day0", true).as_deref(),
            Some("survey.scans_per_point")
        );
        let people = text.replace("count = 10", "count = 11");
        assert_eq!(
            recording_difference(&people, &s, "day90", false).as_deref(),
            Some("days[1].people.count")
        );
    }

    #[test]
    fn a_scene_copy_differs_by_its_numbers_not_by_its_comments() {
        let s = quick();
        let text = s.scene_source.clone();
        assert!(same_scene(&text, &s.scene));
        assert!(same_scene(&format!("# a comment\n{text}"), &s.scene));
        let power = text.replacen("tx_2g4_dbm = ", "tx_2g4_dbm = 1", 1);
        assert_ne!(power, text);
        assert!(!same_scene(&power, &s.scene));
        assert!(!same_scene("not toml [", &s.scene));
    }
}
