//! The scene and scenario fuzz targets (`fuzz/`) as bounded random-input tests, so that CI
//! runs them on stable: the repository's scenes and scenarios (the seed corpus of
//! `fuzz/run.sh`) are mutated with a seeded generator (byte flips, truncations, insertions,
//! hostile values such as NaN, 1e300, -1, huge counts and empty strings) and every input must
//! parse or give one line naming the file, never a panic. `WIVI_FUZZ_ITERATIONS` sets the
//! iterations per target (defaults: 4,000 scenes, 1,000 scenarios), `WIVI_FUZZ_SEED` the
//! generator's seed (default 17); with `WIVI_FUZZ_TRACE=FILE` each input is written to
//! `FILE.TARGET` before it is read, to catch one that aborts or hangs.

#[path = "../../fuzz/shared/mutate.rs"]
mod mutate;

#[path = "../../fuzz/shared/sim_targets.rs"]
mod targets;

use mutate::{mutate_some, names_file_in_one_line, Rng};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The generator's seed: `WIVI_FUZZ_SEED`, or 17.
fn seed() -> u64 {
    std::env::var("WIVI_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(17)
}

fn iterations(default: usize) -> usize {
    std::env::var("WIVI_FUZZ_ITERATIONS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// The `.toml` files of the directories `dirs` (relative to the repository), sorted.
fn seeds(dirs: &[&str]) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for d in dirs {
        let mut files: Vec<PathBuf> = std::fs::read_dir(repo().join(d))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        for f in files {
            out.push((
                format!("{d}/{}", f.file_name().unwrap().to_string_lossy()),
                std::fs::read(&f).unwrap(),
            ));
        }
    }
    assert!(!out.is_empty());
    out
}

/// Runs `target` on `iterations` mutations of `seeds`, panicking with the input that panicked
/// or whose error is not one line naming `file`.
fn fuzz(
    name: &str,
    seeds: &[(String, Vec<u8>)],
    iterations: usize,
    file: &str,
    target: impl Fn(&[u8]) -> Result<(), String>,
) {
    let mut rng = Rng::new(seed());
    let (mut ok, mut refused) = (0, 0);
    for i in 0..iterations {
        let (seed_name, seed) = &seeds[i % seeds.len()];
        let input = mutate_some(seed, &mut rng);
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
                    names_file_in_one_line(&message, file),
                    "{name} iteration {i} (seed {seed_name}): the error is not one line naming {file}: {message}\ninput:\n{}",
                    String::from_utf8_lossy(&input)
                );
                refused += 1;
            }
            Err(_) => panic!(
                "{name} iteration {i} (seed {seed_name}) panicked on the input:\n{}",
                String::from_utf8_lossy(&input)
            ),
        }
    }
    eprintln!("{name}: {ok} parsed, {refused} refused, no panic");
}

#[test]
fn mutated_scenes_are_parsed_or_refused_in_one_line_never_a_panic() {
    let seeds = seeds(&[
        "scenes",
        "sim/tests/fixtures",
        "sim/tests/fixtures/scenes",
        "tools/tests/fixtures",
    ]);
    fuzz(
        "scene",
        &seeds,
        iterations(4000),
        "scene.toml",
        targets::scene,
    );
}

#[test]
fn mutated_scenarios_are_parsed_or_refused_in_one_line_never_a_panic() {
    let seeds = seeds(&["scenarios"]);
    let dir = repo().join("scenarios");
    fuzz(
        "scenario",
        &seeds,
        iterations(1000),
        "fuzzed.toml",
        |input| targets::scenario(&dir, input),
    );
}
