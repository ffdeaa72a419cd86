//! How many threads wivi's parallel parts use: one setting for all of them, the
//! `RAYON_NUM_THREADS` environment variable that candle's own matrix products and rayon read
//! (`wivi --threads N` sets it), else the cores this process may run on. Results never depend
//! on it: every parallel part computes each item alone and combines them in a fixed order.

/// Environment variable holding the thread count.
pub const THREADS_ENV: &str = "RAYON_NUM_THREADS";

/// Threads to use: `RAYON_NUM_THREADS` when it is a positive number, else the available cores.
pub fn thread_count() -> usize {
    std::env::var(THREADS_ENV)
        .ok()
        .and_then(|s| s.trim().parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}
