//! Where `--out` may point: a new or empty directory, or wivi's own output of the same kind.
//! A directory of the user's that happens to hold a file of wivi's name is refused in one
//! sentence naming it, and left as it was; so is an `--out` that overlaps the input.

mod cli;

use cli::{one_line_error, repo, wivi};
use std::path::{Path, PathBuf};
use wivi_localizer::dataset::DatasetKind;
use wivi_test_support::synthetic::{self, Synth};

/// A small synthetic survey and query dataset under `root`.
fn datasets(root: &Path) -> (PathBuf, PathBuf) {
    let survey = Synth {
        cells: 3,
        k: 8,
        scans: 20,
        ..Default::default()
    };
    let query = Synth {
        scans: 10,
        kind: DatasetKind::Query,
        seed: 2,
        ..survey
    };
    let (s, q) = (root.join("survey"), root.join("query"));
    synthetic::dataset(&survey).write(&s).unwrap();
    synthetic::dataset(&query).write(&q).unwrap();
    (s, q)
}

/// A directory of the user's holding `file` (relative) with some bytes of theirs.
fn users_dir(root: &Path, name: &str, file: &str) -> PathBuf {
    let dir = root.join(name);
    let p = dir.join(file);
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    std::fs::write(&p, b"the user's own bytes").unwrap();
    dir
}

fn untouched(dir: &Path, file: &str) {
    assert_eq!(
        std::fs::read(dir.join(file)).unwrap(),
        b"the user's own bytes",
        "{file} was written over"
    );
}

/// The paths as `wivi` prints them.
fn shown(p: &Path) -> String {
    p.display().to_string()
}

#[test]
fn survey_train_and_test_refuse_a_users_directory_naming_the_file_they_would_replace() {
    let tmp = tempfile::tempdir().unwrap();
    let (survey, query) = datasets(tmp.path());

    let mine = users_dir(tmp.path(), "photos", "rssi/000000.i16");
    let out = wivi()
        .args(["survey", "--quiet", "--scenario"])
        .arg(repo().join("scenarios/quick.toml"))
        .arg("--out")
        .arg(&mine)
        .output()
        .unwrap();
    let line = one_line_error(&out);
    assert!(
        line.contains(&format!(
            "{}: is neither empty nor a wivi dataset, and writing one there would replace its \
             rssi/000000.i16",
            shown(&mine)
        )),
        "{line}"
    );
    untouched(&mine, "rssi/000000.i16");
    assert!(!mine.join("scenario.toml").exists());

    let models = users_dir(tmp.path(), "models", "f_w.safetensors");
    let line = one_line_error(
        &wivi()
            .args(["train", "--wifi-only", "--epochs", "1", "--data"])
            .arg(&survey)
            .arg("--out")
            .arg(&models)
            .output()
            .unwrap(),
    );
    assert!(
        line.contains(&format!(
            "{}: is neither empty nor a wivi model, and writing one there would replace its \
             f_w.safetensors",
            shown(&models)
        )),
        "{line}"
    );
    untouched(&models, "f_w.safetensors");

    let results = users_dir(tmp.path(), "results", "metrics.json");
    let test = |out: &Path| {
        wivi()
            .args(["test", "--data"])
            .arg(&query)
            .arg("--survey")
            .arg(&survey)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap()
    };
    let line = one_line_error(&test(&results));
    assert!(
        line.contains(&format!(
            "{}: is neither empty nor a wivi evaluation, and writing one there would replace \
             its metrics.json",
            shown(&results)
        )),
        "{line}"
    );
    untouched(&results, "metrics.json");
    // A new directory, and then the same again: wivi's own evaluation is written over.
    let eval = tmp.path().join("eval");
    for _ in 0..2 {
        let out = test(&eval);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    assert!(eval.join("metrics.json").exists());

    // A user's directory without a clash is still not wivi's: the first file is named.
    let notes = users_dir(tmp.path(), "notes", "todo.txt");
    let line = one_line_error(
        &wivi()
            .args(["run", "--quick", "--quiet", "--out"])
            .arg(&notes)
            .current_dir(repo())
            .output()
            .unwrap(),
    );
    assert!(
        line.contains(&format!(
            "{}: is neither empty nor a wivi run directory (it holds todo.txt)",
            shown(&notes)
        )),
        "{line}"
    );
    let entries: Vec<_> = std::fs::read_dir(&notes).unwrap().collect();
    assert_eq!(entries.len(), 1, "the run wrote into {}", notes.display());
}

#[test]
fn an_out_equal_to_inside_or_around_the_input_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let (survey, query) = datasets(tmp.path());
    let records = std::fs::read(survey.join("records.json")).unwrap();
    for (out, how) in [
        (survey.clone(), "is"),
        (survey.join("model"), "is inside"),
        (tmp.path().to_path_buf(), "contains"),
    ] {
        let line = one_line_error(
            &wivi()
                .args(["train", "--wifi-only", "--epochs", "1", "--data"])
                .arg(&survey)
                .arg("--out")
                .arg(&out)
                .output()
                .unwrap(),
        );
        assert!(
            line.contains(&format!(
                "--out {} {how} the survey dataset {}",
                shown(&out),
                shown(&survey)
            )),
            "{line}"
        );
    }
    assert!(!survey.join("model").exists());
    assert!(!survey.join("model.json").exists());
    assert_eq!(std::fs::read(survey.join("records.json")).unwrap(), records);
    let line = one_line_error(
        &wivi()
            .args(["test", "--data"])
            .arg(&query)
            .arg("--survey")
            .arg(&survey)
            .arg("--out")
            .arg(&query)
            .output()
            .unwrap(),
    );
    assert!(
        line.contains(&format!(
            "--out {} is the query dataset {}",
            shown(&query),
            shown(&query)
        )),
        "{line}"
    );
    assert!(!query.join("metrics.json").exists());
}
