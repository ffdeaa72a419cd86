//! Work over the samples of a batch on a few threads. Each sample is computed alone into its
//! own slice, so the bytes out do not depend on the thread count or on who took which sample.

use std::sync::Mutex;

/// Runs `f(scratch, i, chunk)` for every `chunk_len`-long chunk `i` of `out`, on up to
/// `threads` threads (the caller's among them), each with its own scratch from `init`.
pub fn for_each_chunk<S, I, F>(out: &mut [f32], chunk_len: usize, threads: usize, init: I, f: F)
where
    I: Fn() -> S + Sync,
    F: Fn(&mut S, usize, &mut [f32]) + Sync,
{
    if chunk_len == 0 || out.is_empty() {
        return;
    }
    let chunks = out.len() / chunk_len;
    let threads = threads.clamp(1, chunks);
    if threads == 1 {
        let mut scratch = init();
        for (i, chunk) in out.chunks_mut(chunk_len).enumerate() {
            f(&mut scratch, i, chunk);
        }
        return;
    }
    let work = Mutex::new(out.chunks_mut(chunk_len).enumerate());
    let worker = || {
        let mut scratch = init();
        loop {
            // A poisoned lock means another worker panicked; its panic reaches the caller
            // through the scope, so the remaining chunks may still be handed out.
            let next = work.lock().unwrap_or_else(|e| e.into_inner()).next();
            match next {
                Some((i, chunk)) => f(&mut scratch, i, chunk),
                None => break,
            }
        }
    };
    std::thread::scope(|scope| {
        for _ in 1..threads {
            scope.spawn(worker);
        }
        worker();
    });
}

/// The element-wise sum of the `len`-long chunks of `partial`, added in chunk order (batch
/// order: the same bytes whatever thread computed which chunk).
pub fn sum_chunks(partial: &[f32], len: usize) -> Vec<f32> {
    let mut out = vec![0f32; len];
    for part in partial.chunks_exact(len) {
        for (s, &v) in out.iter_mut().zip(part) {
            *s += v;
        }
    }
    out
}
