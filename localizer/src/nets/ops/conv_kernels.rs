//! CPU kernels of the 5×5 valid convolution on one sample, on the "wide" grid: the output
//! position `p = i·W + j` runs over every input column `j`, so each kernel tap `(c, ky, kx)`
//! reads one contiguous, shifted run of the input (`x[c·H·W + p + ky·W + kx]`). The
//! `W − W'` columns past the valid ones are garbage the callers drop (forward) or zero (weight
//! gradient). Each output lane is one fused multiply-add chain in a fixed tap order, so the
//! result does not depend on the tile shape or the instruction set.

use super::simd::{lane_sum, Isa, Portable, LANES, V16};

/// Kernel side of every convolution these kernels run (LeNet-5's 5×5).
pub const K: usize = 5;
/// Taps of one kernel plane.
const KK: usize = K * K;

/// Geometry of one sample's input: `c` planes of `h × w`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Grid {
    /// Input channels.
    pub c: usize,
    /// Input height, in pixels.
    pub h: usize,
    /// Input width, in pixels.
    pub w: usize,
}

impl Grid {
    /// Output height of the valid convolution.
    pub fn out_h(&self) -> usize {
        self.h + 1 - K
    }
    /// Output width of the valid convolution.
    pub fn out_w(&self) -> usize {
        self.w + 1 - K
    }
    /// Wide positions up to and including the last valid output.
    pub fn wide_len(&self) -> usize {
        (self.out_h() - 1) * self.w + self.out_w()
    }
    /// Floats of one sample's input.
    pub fn input_len(&self) -> usize {
        self.c * self.h * self.w
    }
}

/// Output channels per tile and vectors per tile for the forward kernel on `isa`.
fn forward_tile(isa: Isa, out_channels: usize) -> (usize, usize) {
    match isa {
        Isa::Avx512 if out_channels.is_multiple_of(8) => (8, 3),
        Isa::Avx512 => (6, 4),
        Isa::Avx2 => (6, 1),
        Isa::Portable => (2, 1),
    }
}

/// Convolution weights packed for the forward kernel: per tile of output channels, the taps
/// in `(c, ky, kx)` order, each with the tile's channels side by side (zero past the last).
#[derive(Debug, Clone)]
pub struct Packed {
    isa: Isa,
    tile_o: usize,
    tile_v: usize,
    groups: usize,
    in_channels: usize,
    taps: Vec<f32>,
    bias: Vec<f32>,
}

impl Packed {
    /// Packs `w[o][c][ky][kx]` (`out_channels × in_channels × 5 × 5`) and an optional bias.
    pub fn new(
        isa: Isa,
        w: &[f32],
        bias: Option<&[f32]>,
        out_channels: usize,
        in_channels: usize,
    ) -> Packed {
        Packed::from_fn(isa, out_channels, in_channels, bias, |o, c, t| {
            w[(o * in_channels + c) * KK + t]
        })
    }

    /// Packs the kernel of the input gradient: `w'[c][o][ky][kx] = w[o][c][4 − ky][4 − kx]`,
    /// a valid convolution over the output gradient padded by 4 (its input channels are `w`'s
    /// outputs), without bias.
    pub fn flipped(isa: Isa, w: &[f32], out_channels: usize, in_channels: usize) -> Packed {
        Packed::from_fn(isa, in_channels, out_channels, None, |c, o, t| {
            w[(o * in_channels + c) * KK + (KK - 1 - t)]
        })
    }

    fn from_fn(
        isa: Isa,
        out_channels: usize,
        in_channels: usize,
        bias: Option<&[f32]>,
        tap: impl Fn(usize, usize, usize) -> f32,
    ) -> Packed {
        let isa = if isa.available() { isa } else { Isa::Portable };
        let (tile_o, tile_v) = forward_tile(isa, out_channels);
        let groups = out_channels.div_ceil(tile_o);
        let mut taps = vec![0.0; groups * in_channels * KK * tile_o];
        let mut bias_p = vec![0.0; groups * tile_o];
        for o in 0..out_channels {
            let (g, j) = (o / tile_o, o % tile_o);
            for c in 0..in_channels {
                for t in 0..KK {
                    taps[((g * in_channels + c) * KK + t) * tile_o + j] = tap(o, c, t);
                }
            }
            bias_p[o] = bias.map_or(0.0, |b| b[o]);
        }
        Packed {
            isa,
            tile_o,
            tile_v,
            groups,
            in_channels,
            taps,
            bias: bias_p,
        }
    }

    /// Row stride of the wide output for `grid`: whole tiles, so every store is in bounds.
    pub fn wide_stride(&self, grid: Grid) -> usize {
        grid.wide_len().next_multiple_of(LANES * self.tile_v)
    }

    /// Rows of the wide output (channels rounded up to whole tiles).
    pub fn wide_rows(&self) -> usize {
        self.groups * self.tile_o
    }

    /// `out[o][p] = bias[o] + Σ w[o][c][ky][kx] · x[c·H·W + p + ky·W + kx]` for the wide
    /// positions `p` of `grid`; `out` has `wide_rows()` rows of `wide_stride(grid)`.
    pub fn forward_wide(&self, x: &[f32], grid: Grid, out: &mut [f32]) {
        let stride = self.wide_stride(grid);
        assert!(grid.h >= K && grid.w >= K && grid.c == self.in_channels);
        assert!(x.len() >= grid.input_len());
        assert!(out.len() >= self.wide_rows() * stride);
        let (x, out) = (x.as_ptr(), out.as_mut_ptr());
        // SAFETY: the asserts above bound every access (see `forward_generic`), and the
        // instruction set of each arm is the one `self.isa` was checked to be available for.
        unsafe {
            match (self.isa, self.tile_o, self.tile_v) {
                #[cfg(target_arch = "x86_64")]
                (Isa::Avx512, 8, 3) => x86::forward_avx512_8x3(self, x, grid, out, stride),
                #[cfg(target_arch = "x86_64")]
                (Isa::Avx512, 6, 4) => x86::forward_avx512_6x4(self, x, grid, out, stride),
                #[cfg(target_arch = "x86_64")]
                (Isa::Avx2, 6, 1) => x86::forward_avx2_6x1(self, x, grid, out, stride),
                _ => forward_generic::<Portable, 2, 1>(self, x, grid, out, stride),
            }
        }
    }
}

/// Forward over all wide positions, `NV` vectors of positions by `OT` channels per tile.
///
/// Bounds: a position `p < wide_len` reads `x` up to `(C−1)·H·W + p + 4·W + 4 ≤ C·H·W − 1`;
/// the last, partial run of positions loads only lanes below `wide_len`.
#[inline(always)]
unsafe fn forward_generic<V: V16, const OT: usize, const NV: usize>(
    pk: &Packed,
    x: *const f32,
    g: Grid,
    out: *mut f32,
    stride: usize,
) {
    unsafe {
        debug_assert!(pk.tile_o == OT && pk.tile_v == NV || pk.isa == Isa::Portable);
        let step = LANES * NV;
        let n = g.wide_len();
        let group_taps = g.c * KK * OT;
        let mut p0 = 0;
        while p0 < n {
            let len = (n - p0).min(step);
            for grp in 0..pk.groups {
                let taps = pk.taps.as_ptr().add(grp * group_taps);
                let bias = pk.bias.as_ptr().add(grp * OT);
                let out = out.add(grp * OT * stride + p0);
                if len == step {
                    forward_tile_run::<V, OT, NV, true>(taps, bias, x.add(p0), g, len, out, stride);
                } else {
                    forward_tile_run::<V, OT, NV, false>(
                        taps,
                        bias,
                        x.add(p0),
                        g,
                        len,
                        out,
                        stride,
                    );
                }
            }
            p0 += step;
        }
    }
}

/// One tile: `OT` channels × `NV·16` positions starting at `x`, accumulated in registers.
#[inline(always)]
unsafe fn forward_tile_run<V: V16, const OT: usize, const NV: usize, const FULL: bool>(
    mut taps: *const f32,
    bias: *const f32,
    x: *const f32,
    g: Grid,
    len: usize,
    out: *mut f32,
    stride: usize,
) {
    unsafe {
        let mut acc = [[V::zero(); NV]; OT];
        for (o, row) in acc.iter_mut().enumerate() {
            let b = V::splat(*bias.add(o));
            for a in row.iter_mut() {
                *a = b;
            }
        }
        let plane = g.h * g.w;
        for c in 0..g.c {
            for ky in 0..K {
                let xr = x.add(c * plane + ky * g.w);
                for kx in 0..K {
                    let xp = xr.add(kx);
                    let mut xv = [V::zero(); NV];
                    for (v, xv) in xv.iter_mut().enumerate() {
                        *xv = if FULL {
                            V::load(xp.add(v * LANES))
                        } else {
                            V::load_first(xp.add(v * LANES), len.saturating_sub(v * LANES))
                        };
                    }
                    for (o, row) in acc.iter_mut().enumerate() {
                        let wb = V::splat(*taps.add(o));
                        for (a, xv) in row.iter_mut().zip(xv.iter()) {
                            *a = wb.mul_add(*xv, *a);
                        }
                    }
                    taps = taps.add(OT);
                }
            }
        }
        for (o, row) in acc.iter().enumerate() {
            for (v, a) in row.iter().enumerate() {
                a.store(out.add(o * stride + v * LANES));
            }
        }
    }
}

/// Output channels per weight-gradient tile on `isa` (a divisor of `out_channels`).
fn weight_grad_tile(isa: Isa, out_channels: usize) -> usize {
    let max = match isa {
        Isa::Avx512 => 4,
        Isa::Avx2 | Isa::Portable => 1,
    };
    (1..=max)
        .rev()
        .find(|&t| out_channels.is_multiple_of(t))
        .unwrap_or(1)
}

/// Row stride the weight gradient wants for the wide output gradient of `grid`.
pub fn grad_stride(grid: Grid) -> usize {
    grid.wide_len().next_multiple_of(LANES)
}

/// One sample's kernel gradient: `dw[o][c][ky][kx] = Σ_p dy[o][p] · x[c·H·W + p + ky·W + kx]`
/// over the wide positions `p`, where `dy` (`out_channels` rows of `grad_stride(grid)`) holds
/// the output gradient on the wide grid with zeros in the garbage columns and past the end.
/// Each tap is summed in 16 lanes over runs of positions in order, then over the lanes in order.
pub fn weight_grad(
    isa: Isa,
    x: &[f32],
    grid: Grid,
    dy: &[f32],
    out_channels: usize,
    dw: &mut [f32],
) {
    let stride = grad_stride(grid);
    assert!(grid.h >= K && grid.w >= K);
    assert!(x.len() >= grid.input_len());
    assert!(dy.len() >= out_channels * stride);
    assert!(dw.len() >= out_channels * grid.c * KK);
    let (x, dy, dw) = (x.as_ptr(), dy.as_ptr(), dw.as_mut_ptr());
    let isa = if isa.available() { isa } else { Isa::Portable };
    let tile = weight_grad_tile(isa, out_channels);
    // SAFETY: the asserts bound every access (see `weight_grad_generic`); each arm runs only
    // where its instruction set is available (`Isa` values come from `Isa::available`).
    unsafe {
        match (isa, tile) {
            #[cfg(target_arch = "x86_64")]
            (Isa::Avx512, 4) => x86::wgrad_avx512::<4>(x, grid, dy, stride, out_channels, dw),
            #[cfg(target_arch = "x86_64")]
            (Isa::Avx512, 3) => x86::wgrad_avx512::<3>(x, grid, dy, stride, out_channels, dw),
            #[cfg(target_arch = "x86_64")]
            (Isa::Avx512, 2) => x86::wgrad_avx512::<2>(x, grid, dy, stride, out_channels, dw),
            #[cfg(target_arch = "x86_64")]
            (Isa::Avx512, _) => x86::wgrad_avx512::<1>(x, grid, dy, stride, out_channels, dw),
            #[cfg(target_arch = "x86_64")]
            (Isa::Avx2, _) => x86::wgrad_avx2(x, grid, dy, stride, out_channels, dw),
            _ => weight_grad_generic::<Portable, 1>(x, grid, dy, stride, out_channels, dw),
        }
    }
}

/// Bounds: full runs read `x` below `c·H·W + wide_len + 4·W + 4 − 16 + 16`, i.e. positions
/// below `wide_len`; the last run loads only its lanes below `wide_len`.
#[inline(always)]
unsafe fn weight_grad_generic<V: V16, const OT: usize>(
    x: *const f32,
    g: Grid,
    dy: *const f32,
    stride: usize,
    out_channels: usize,
    dw: *mut f32,
) {
    unsafe {
        let n = g.wide_len();
        let full_runs = n / LANES;
        let plane = g.h * g.w;
        for c in 0..g.c {
            for ky in 0..K {
                let xr = x.add(c * plane + ky * g.w);
                for o0 in (0..out_channels).step_by(OT) {
                    let dyo = dy.add(o0 * stride);
                    let mut acc = [[V::zero(); K]; OT];
                    for r in 0..full_runs {
                        wgrad_run::<V, OT, true>(&mut acc, xr, dyo, stride, r * LANES, LANES);
                    }
                    if !n.is_multiple_of(LANES) {
                        let p0 = full_runs * LANES;
                        wgrad_run::<V, OT, false>(&mut acc, xr, dyo, stride, p0, n - p0);
                    }
                    for (j, row) in acc.iter().enumerate() {
                        let base = ((o0 + j) * g.c + c) * KK + ky * K;
                        for (kx, a) in row.iter().enumerate() {
                            *dw.add(base + kx) = lane_sum(a.to_array());
                        }
                    }
                }
            }
        }
    }
}

/// One run of 16 positions from `p0` into the `OT × 5` tap accumulators.
#[inline(always)]
unsafe fn wgrad_run<V: V16, const OT: usize, const FULL: bool>(
    acc: &mut [[V; K]; OT],
    xr: *const f32,
    dy: *const f32,
    stride: usize,
    p0: usize,
    len: usize,
) {
    unsafe {
        let mut dv = [V::zero(); OT];
        for (j, d) in dv.iter_mut().enumerate() {
            *d = V::load(dy.add(j * stride + p0));
        }
        for kx in 0..K {
            let xp = xr.add(p0 + kx);
            let xv = if FULL {
                V::load(xp)
            } else {
                V::load_first(xp, len)
            };
            for (row, d) in acc.iter_mut().zip(dv.iter()) {
                row[kx] = d.mul_add(xv, row[kx]);
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    //! The generic kernels compiled with the instruction set enabled, so that the `V16`
    //! methods inline to single instructions.
    use super::super::simd::{Avx2, Avx512};
    use super::*;

    #[target_feature(enable = "avx512f")]
    pub unsafe fn forward_avx512_8x3(p: &Packed, x: *const f32, g: Grid, o: *mut f32, s: usize) {
        unsafe { forward_generic::<Avx512, 8, 3>(p, x, g, o, s) }
    }
    #[target_feature(enable = "avx512f")]
    pub unsafe fn forward_avx512_6x4(p: &Packed, x: *const f32, g: Grid, o: *mut f32, s: usize) {
        unsafe { forward_generic::<Avx512, 6, 4>(p, x, g, o, s) }
    }
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn forward_avx2_6x1(p: &Packed, x: *const f32, g: Grid, o: *mut f32, s: usize) {
        unsafe { forward_generic::<Avx2, 6, 1>(p, x, g, o, s) }
    }
    #[target_feature(enable = "avx512f")]
    pub unsafe fn wgrad_avx512<const OT: usize>(
        x: *const f32,
        g: Grid,
        dy: *const f32,
        s: usize,
        o: usize,
        dw: *mut f32,
    ) {
        unsafe { weight_grad_generic::<Avx512, OT>(x, g, dy, s, o, dw) }
    }
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn wgrad_avx2(
        x: *const f32,
        g: Grid,
        dy: *const f32,
        s: usize,
        o: usize,
        dw: *mut f32,
    ) {
        unsafe { weight_grad_generic::<Avx2, 1>(x, g, dy, s, o, dw) }
    }
}
