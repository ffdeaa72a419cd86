//! The dataset and `model.json` fuzz targets (`fuzz/`) as bounded random-input tests, so that
//! CI runs them on stable: the seed dataset and model in `fuzz/seeds/` are mutated with a
//! seeded generator (byte flips, truncations, insertions, hostile values such as NaN, 1e300,
//! -1, huge counts and empty strings) and every input must read or give one line naming a
//! file of the directory, never a panic. `WIVI_FUZZ_ITERATIONS` sets the iterations per
//! target (default 20,000), `WIVI_FUZZ_SEED` the generator's seed (default 17);
//! `WIVI_FUZZ_TRACE=FILE` writes each input to `FILE.TARGET` before it is read (an abort or
//! a hang escapes `catch_unwind`); `WIVI_WRITE_FUZZ_SEEDS=1` rewrites the seeds from the
//! synthetic test datasets.

#[path = "../../fuzz/shared/mutate.rs"]
mod mutate;

#[path = "../../fuzz/shared/localizer_targets.rs"]
mod targets;

use mutate::{mutate_after, names_file_in_one_line, Rng};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use wivi_localizer::dataset::DatasetWriter;
use wivi_localizer::model::Model;
use wivi_localizer::train::{plan, TrainSettings};
use wivi_localizer::Dataset;
use wivi_test_support::synthetic::{self, Synth};

fn seeds() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/seeds")
}

/// A scratch directory in memory where there is one (`/dev/shm`): on this disk the copies
/// cost 50 times the reading.
fn scratch() -> tempfile::TempDir {
    let shm = Path::new("/dev/shm");
    if shm.is_dir() {
        if let Ok(t) = tempfile::tempdir_in(shm) {
            return t;
        }
    }
    tempfile::tempdir().unwrap()
}

/// The generator's seed: `WIVI_FUZZ_SEED`, or 17.
fn seed() -> u64 {
    std::env::var("WIVI_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(17)
}

fn iterations() -> usize {
    std::env::var("WIVI_FUZZ_ITERATIONS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_000)
}

/// The seed dataset: two cells, K = 4, three scans and two 16×16 photos per record.
fn synth() -> Synth {
    Synth {
        cells: 2,
        k: 4,
        scans: 3,
        photos: 2,
        side: 16,
        ..Default::default()
    }
}

/// Writes the seed dataset and model into `fuzz/seeds/` (run with `WIVI_WRITE_FUZZ_SEEDS=1`
/// after a format change, and commit the result).
fn write_seeds() {
    let root = seeds();
    let _ = std::fs::remove_dir_all(root.join("dataset"));
    let _ = std::fs::remove_dir_all(root.join("model"));
    let data = synthetic::dataset(&synth());
    let mut w = DatasetWriter::create(&root.join("dataset"), data.manifest.clone()).unwrap();
    for r in &data.records {
        w.write(r).unwrap();
    }
    w.finish().unwrap();
    let config = plan(&data, Path::new("survey"), &TrainSettings::default())
        .unwrap()
        .config;
    let mut model = Model::untrained(config, 5).unwrap();
    model.save(&root.join("model")).unwrap();
}

#[test]
fn the_seeds_read_as_they_are() {
    if std::env::var_os("WIVI_WRITE_FUZZ_SEEDS").is_some() {
        write_seeds();
    }
    let d = Dataset::read(&seeds().join("dataset")).unwrap();
    assert_eq!(d.records.len(), 2);
    assert!(d.records[0].photos.is_some());
    Model::load(&seeds().join("model")).unwrap();
    // And through the targets, unchanged.
    let tmp = tempfile::tempdir().unwrap();
    for pick in 0..targets::DATASET_FILES.len() {
        let input = targets::dataset_seed(&seeds().join("dataset"), pick);
        targets::dataset(&seeds().join("dataset"), &tmp.path().join("d"), &input).unwrap();
    }
    let json = std::fs::read(seeds().join("model/model.json")).unwrap();
    targets::model(&seeds().join("model"), &tmp.path().join("m"), &json).unwrap();
}

/// Runs `target` on mutations of `seeds` (their first `keep` bytes kept), panicking with the input that panicked or whose
/// error is not one line naming `work`.
fn fuzz(
    name: &str,
    seeds: &[Vec<u8>],
    keep: usize,
    work: &Path,
    target: impl Fn(&[u8]) -> Result<(), String>,
) {
    let mut rng = Rng::new(seed());
    let (mut ok, mut refused) = (0, 0);
    for i in 0..iterations() {
        let seed = &seeds[i % seeds.len()];
        let input = mutate_after(keep, seed, &mut rng);
        // An abort (out of memory) or a hang escapes catch_unwind: the input is kept.
        if let Some(trace) = std::env::var_os("WIVI_FUZZ_TRACE") {
            let mut trace = std::path::PathBuf::from(trace);
            trace.as_mut_os_string().push(format!(".{name}"));
            std::fs::write(trace, &input).unwrap();
        }
        match catch_unwind(AssertUnwindSafe(|| target(&input))) {
            Ok(Ok(())) => ok += 1,
            Ok(Err(message)) => {
                assert!(
                    names_file_in_one_line(&message, &work.display().to_string()),
                    "{name} iteration {i}: the error is not one line naming the file: {message}\ninput: {:?}",
                    String::from_utf8_lossy(&input)
                );
                refused += 1;
            }
            Err(_) => panic!(
                "{name} iteration {i} panicked on the input {:?}",
                String::from_utf8_lossy(&input)
            ),
        }
    }
    eprintln!("{name}: {ok} read, {refused} refused, no panic");
}

#[test]
fn mutated_datasets_are_read_or_refused_in_one_line_never_a_panic() {
    let base = seeds().join("dataset");
    let tmp = scratch();
    let work = tmp.path().join("d");
    let seeds: Vec<Vec<u8>> = (0..targets::DATASET_FILES.len())
        .map(|pick| targets::dataset_seed(&base, pick))
        .collect();
    fuzz("dataset", &seeds, 1, &work, |input| {
        targets::dataset(&base, &work, input)
    });
}

#[test]
fn mutated_model_json_is_loaded_or_refused_in_one_line_never_a_panic() {
    let base = seeds().join("model");
    let tmp = scratch();
    let work = tmp.path().join("m");
    let seeds = vec![std::fs::read(base.join("model.json")).unwrap()];
    fuzz("model", &seeds, 0, &work, |input| {
        targets::model(&base, &work, input)
    });
}
