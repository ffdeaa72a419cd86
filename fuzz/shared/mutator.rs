//! The fuzz targets' custom mutator: half the time libFuzzer's own mutations, half the time
//! [`crate::mutate::mutate_some`] (the TOML- and JSON-aware value swaps the `cargo test`
//! versions use), keeping the first `KEEP` bytes (the dataset target's file selector).

/// Mutates `data[..size]` in place within `max_size`, returning the new size.
pub fn mutate(data: &mut [u8], size: usize, max_size: usize, seed: u32, keep: usize) -> usize {
    if seed % 2 == 0 {
        return libfuzzer_sys::fuzzer_mutate(data, size, max_size);
    }
    let mut rng = crate::mutate::Rng::new(seed as u64);
    let mut out = crate::mutate::mutate_after(keep, &data[..size], &mut rng);
    out.truncate(max_size);
    data[..out.len()].copy_from_slice(&out);
    out.len()
}
