//! `model.json` → `Model::load` (what `wivi test` and `wivi run` call): the fuzzed bytes
//! replace the `model.json` of a scratch copy of `fuzz/seeds/model` under `/dev/shm` (or the
//! temporary directory), beside its real weights. Errors are fine, a panic is a finding.
#![no_main]

#[path = "../shared/mutate.rs"]
mod mutate;
#[path = "../shared/mutator.rs"]
mod mutator;
#[path = "../shared/localizer_targets.rs"]
mod targets;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// This process's scratch copy of the seed model.
fn work() -> &'static PathBuf {
    static WORK: OnceLock<PathBuf> = OnceLock::new();
    WORK.get_or_init(|| {
        let shm = Path::new("/dev/shm");
        let root = if shm.is_dir() {
            shm.to_path_buf()
        } else {
            std::env::temp_dir()
        };
        root.join(format!("wivi-fuzz-model-{}", std::process::id()))
    })
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("seeds/model");
    let _ = targets::model(&base, work(), data);
});

libfuzzer_sys::fuzz_mutator!(|data: &mut [u8], size: usize, max_size: usize, seed: u32| {
    mutator::mutate(data, size, max_size, seed, 0)
});
