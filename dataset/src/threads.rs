//! How many threads wivi's parallel parts use: one setting for all of them, `WIVI_THREADS`
//! (what `wivi` sets from `--threads` or `RAYON_NUM_THREADS`), else the `RAYON_NUM_THREADS`
//! environment variable, else the cores this process may run on. Results never depend on
//! it: every parallel part computes each item alone and combines them in a fixed order.

/// Environment variable holding wivi's own thread count.
pub const WIVI_THREADS_ENV: &str = "WIVI_THREADS";
/// Environment variable read when `WIVI_THREADS` is not set (rayon's and candle's).
pub const THREADS_ENV: &str = "RAYON_NUM_THREADS";

/// Threads to use: `WIVI_THREADS`, else `RAYON_NUM_THREADS`, when a positive number, else the
/// available cores.
pub fn thread_count() -> usize {
    let from = |var: &str| {
        std::env::var(var)
            .ok()
            .and_then(|s| s.trim().parse::<usize>().ok())
            .filter(|&n| n > 0)
    };
    from(WIVI_THREADS_ENV)
        .or_else(|| from(THREADS_ENV))
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}
