//! The `--threads` setting: one thread count for every parallel part of a `wivi` process.

/// Sets the thread count of this process: `RAYON_NUM_THREADS` (read by wivi's network
/// kernels and camera filter through `wivi_localizer::threads`, and by candle and rayon),
/// `CANDLE_NUM_THREADS` (candle's own pool) and `LP_NUM_THREADS` (lavapipe's rasterizer).
/// Call it before any thread starts (first thing in `main`): the environment is not
/// synchronized with other threads reading it.
pub fn set_threads(n: usize) {
    let n = n.max(1).to_string();
    for var in [
        wivi_localizer::threads::THREADS_ENV,
        "CANDLE_NUM_THREADS",
        "LP_NUM_THREADS",
    ] {
        std::env::set_var(var, &n);
    }
}
