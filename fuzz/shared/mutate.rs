//! Input mutation shared by the cargo-fuzz targets (`fuzz/fuzz_targets/`) and the bounded
//! random-input tests under `cargo test` (`sim/tests/fuzz_readers.rs`,
//! `localizer/tests/fuzz_readers.rs`), which include this file with `#[path]`. Std only, so
//! every crate can include it; seeded, so a failing input is reproduced from its iteration.
#![allow(dead_code)]

/// A small deterministic generator (SplitMix64): no dependency, same numbers everywhere.
pub struct Rng(u64);

impl Rng {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (`n` > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// Values that break careless readers: not-a-numbers, huge and negative numbers, huge
/// counts, empty and odd strings, wrong types.
pub const HOSTILE_VALUES: &[&str] = &[
    "nan",
    "-nan",
    "inf",
    "-inf",
    "NaN",
    "1e300",
    "-1e300",
    "1e-300",
    "-1",
    "0",
    "-0.0",
    "4294967296",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "1000000000",
    "100000000",
    "65536",
    "\"\"",
    "\"../../escape\"",
    "\"/dev/zero\"",
    "\"a\\u0000b\"",
    "[]",
    "{}",
    "[1e300, -1e300]",
    "true",
    "null",
];

/// One random mutation of `input`: a byte flip, a truncation, an insertion of random bytes
/// or of a hostile value, a deleted or duplicated span, or (the common case) a value of the
/// TOML or JSON text swapped for one of [`HOSTILE_VALUES`].
pub fn mutate(input: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut out = input.to_vec();
    let len = out.len();
    match rng.below(8) {
        0 if len > 0 => {
            let i = rng.below(len);
            out[i] ^= 1 << rng.below(8);
        }
        1 if len > 0 => out.truncate(rng.below(len)),
        2 => {
            let i = rng.below(len + 1);
            let n = 1 + rng.below(8);
            let bytes: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
            out.splice(i..i, bytes);
        }
        3 => {
            let i = rng.below(len + 1);
            let v = HOSTILE_VALUES[rng.below(HOSTILE_VALUES.len())];
            out.splice(i..i, v.bytes());
        }
        4 if len > 0 => {
            let a = rng.below(len);
            let b = (a + 1 + rng.below(64)).min(len);
            if rng.below(2) == 0 {
                out.drain(a..b);
            } else {
                let span = out[a..b].to_vec();
                out.splice(b..b, span);
            }
        }
        _ => {
            if !swap_value(&mut out, rng) && len > 0 {
                let i = rng.below(len);
                out[i] = rng.next_u64() as u8;
            }
        }
    }
    out
}

/// Replaces the value after a random `=` (TOML) or `:` (JSON) with a hostile one, up to the
/// end of the line or the next `,`; false if the text has neither.
fn swap_value(out: &mut Vec<u8>, rng: &mut Rng) -> bool {
    let seps: Vec<usize> = out
        .iter()
        .enumerate()
        .filter(|(_, &b)| b == b'=' || b == b':')
        .map(|(i, _)| i)
        .collect();
    if seps.is_empty() {
        return false;
    }
    let at = seps[rng.below(seps.len())] + 1;
    let end = out[at..]
        .iter()
        .position(|&b| b == b'\n' || b == b',' || b == b'}' || b == b']')
        .map_or(out.len(), |p| at + p);
    let v = HOSTILE_VALUES[rng.below(HOSTILE_VALUES.len())];
    let mut value = b" ".to_vec();
    value.extend_from_slice(v.as_bytes());
    out.splice(at..end, value);
    true
}

/// Mostly one mutation, sometimes two to four stacked, so that one input can carry two faults.
pub fn mutate_some(input: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut out = mutate(input, rng);
    let more = if rng.below(4) == 0 {
        1 + rng.below(3)
    } else {
        0
    };
    for _ in 0..more {
        out = mutate(&out, rng);
    }
    out
}

/// Whether `message` is one line that names `file` (a file name such as `scene.toml`): the
/// form every wivi error takes.
pub fn names_file_in_one_line(message: &str, file: &str) -> bool {
    !message.contains('\n') && message.contains(file)
}

/// [`mutate_some`] on `input` past its first `keep` bytes (a selector byte, say), which stay.
pub fn mutate_after(keep: usize, input: &[u8], rng: &mut Rng) -> Vec<u8> {
    let keep = keep.min(input.len());
    let mut out = input[..keep].to_vec();
    out.extend(mutate_some(&input[keep..], rng));
    out
}
