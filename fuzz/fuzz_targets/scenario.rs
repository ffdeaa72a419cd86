//! Scenario TOML text → `Scenario::parse` as `scenarios/fuzzed.toml` (what `wivi scenario
//! check` and `wivi run` call first), its scene resolved against `scenarios/`: errors are
//! fine, a panic is a finding.
#![no_main]

#[path = "../shared/mutate.rs"]
mod mutate;
#[path = "../shared/mutator.rs"]
mod mutator;
#[path = "../shared/sim_targets.rs"]
mod targets;

use std::path::Path;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let _ = targets::scenario(&dir, data);
});

libfuzzer_sys::fuzz_mutator!(|data: &mut [u8], size: usize, max_size: usize, seed: u32| {
    mutator::mutate(data, size, max_size, seed, 0)
});
