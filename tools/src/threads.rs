//! The `--threads` setting: one thread count for every parallel part of a `wivi` process.

/// Sets the thread count of this process to `n`: `WIVI_THREADS` (read by wivi's network
/// kernels, input making and camera filter through `wivi_localizer::threads`) and
/// `LP_NUM_THREADS` (lavapipe's rasterizer). Candle's own pools get `candle_threads`:
/// `RAYON_NUM_THREADS` (its matrix products) and `CANDLE_NUM_THREADS` (its element-wise ops).
/// Call it before any thread starts (first thing in `main`): the environment is not
/// synchronized with other threads reading it.
pub fn set_threads(n: usize, candle_threads: usize) {
    let (n, candle) = (n.max(1).to_string(), candle_threads.max(1).to_string());
    for (var, v) in [
        (wivi_localizer::threads::WIVI_THREADS_ENV, &n),
        ("LP_NUM_THREADS", &n),
        (wivi_localizer::threads::THREADS_ENV, &candle),
        ("CANDLE_NUM_THREADS", &candle),
    ] {
        std::env::set_var(var, v);
    }
}
