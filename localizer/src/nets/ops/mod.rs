//! Fast CPU kernels for the LeNet's convolution stages, as candle custom ops with their own
//! backward passes: the 5×5 valid convolution (`conv2d`: forward, kernel and bias gradients,
//! input gradient only where the input needs one), ReLU fused with even-cropped 2×2 max pooling
//! (`relu_max_pool2`), and both as one LeNet stage (`conv_relu_pool`, what `LeNet` runs).
//! Samples of a batch run on a few threads; results are the same bytes for any thread count
//! and on any instruction set (see `simd`).

mod conv;
mod conv_kernels;
mod parallel;
mod pool;
mod simd;
mod stage;

pub use conv::{conv2d, conv2d_on};
pub use pool::{relu_max_pool2, relu_max_pool2_on};
pub use simd::Isa;
pub use stage::{conv_relu_pool, conv_relu_pool_on};

use candle_core::backend::BackendStorage;
use candle_core::{CpuStorage, Layout, Result};

/// How a fast op runs: on how many threads and with which instruction set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Exec {
    /// Threads per call (at least 1).
    pub threads: usize,
    /// Instruction set; one this CPU lacks falls back to `Isa::Portable`.
    pub isa: Isa,
}

impl Exec {
    /// `threads` threads on the best instruction set of this CPU.
    pub fn threads(threads: usize) -> Exec {
        Exec {
            threads: threads.max(1),
            isa: Isa::best(),
        }
    }
}

/// Threads the fast kernels use by default: wivi's one thread setting
/// ([`crate::threads::thread_count`]).
pub fn default_threads() -> usize {
    crate::threads::thread_count()
}

/// The f32 contents of a contiguous CPU tensor, or an error naming the op and the operand.
fn f32_data<'a>(s: &'a CpuStorage, l: &Layout, op: &str, what: &str) -> Result<&'a [f32]> {
    let data = match s {
        CpuStorage::F32(v) => v.as_slice(),
        other => candle_core::bail!("{op}: {what} must be f32, got {:?}", other.dtype()),
    };
    match l.contiguous_offsets() {
        Some((start, end)) => Ok(&data[start..end]),
        None => candle_core::bail!("{op}: {what} must be contiguous"),
    }
}

/// The four dimensions of a rank-4 operand, or an error naming the op and the operand.
fn dims4(l: &Layout, op: &str, what: &str) -> Result<(usize, usize, usize, usize)> {
    match l.dims() {
        &[a, b, c, d] => Ok((a, b, c, d)),
        other => candle_core::bail!("{op}: {what} must have 4 dimensions, got {other:?}"),
    }
}

#[cfg(test)]
mod tests;
