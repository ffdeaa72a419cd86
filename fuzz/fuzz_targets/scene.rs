//! Scene TOML text → `Scene::parse`, then `World::checked` on what it accepts (what `wivi
//! scene check` and every loader call): errors are fine, a panic is a finding.
#![no_main]

#[path = "../shared/mutate.rs"]
mod mutate;
#[path = "../shared/mutator.rs"]
mod mutator;
#[path = "../shared/sim_targets.rs"]
mod targets;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = targets::scene(data);
});

libfuzzer_sys::fuzz_mutator!(|data: &mut [u8], size: usize, max_size: usize, seed: u32| {
    mutator::mutate(data, size, max_size, seed, 0)
});
