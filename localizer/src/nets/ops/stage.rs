//! One LeNet stage as one candle op: 5×5 valid convolution + bias, ReLU, crop to even size,
//! 2×2 max pooling: `[B, C, H, W]` → `[B, O, ⌊(H−4)/2⌋, ⌊(W−4)/2⌋]`. The convolution output
//! never becomes a tensor: the forward pools straight from the kernel's scratch and keeps one
//! byte per pooled value (which window entry won, or none when the maximum is not positive);
//! the backward scatters the pooled gradient into the kernels' layout with it. Same kernels,
//! same order, same bytes as `conv2d` followed by `relu_max_pool2`, with far less memory traffic
//! and no full-size intermediate gradients in candle's backprop.

use super::conv_kernels::{grad_stride, weight_grad, Grid, Packed, K};
use super::parallel::{for_each_chunk, sum_chunks};
use super::{dims4, f32_data, Exec};
use candle_core::{CpuStorage, CustomOp2, CustomOp3, Layout, Result, Shape, Tensor};
use std::sync::{Arc, Mutex};

/// `max_pool2(relu(conv(x, w) + b))` on `threads` threads (see the module docs).
pub fn conv_relu_pool(x: &Tensor, w: &Tensor, b: &Tensor, threads: usize) -> Result<Tensor> {
    conv_relu_pool_on(x, w, b, Exec::threads(threads))
}

/// [`conv_relu_pool`] with an explicit [`Exec`].
pub fn conv_relu_pool_on(x: &Tensor, w: &Tensor, b: &Tensor, exec: Exec) -> Result<Tensor> {
    x.apply_op3(
        w,
        b,
        Stage {
            exec,
            winners: Mutex::new(None),
        },
    )
}

/// Code of a window whose maximum is not positive: ReLU passes no gradient.
const NONE: u8 = 4;

/// Shapes of one stage.
#[derive(Debug, Clone, Copy)]
struct StageShape {
    batch: usize,
    grid: Grid,
    out_channels: usize,
}

impl StageShape {
    fn pooled(&self) -> (usize, usize) {
        (self.grid.out_h() / 2, self.grid.out_w() / 2)
    }
    /// Pooled values of one sample.
    fn out_len(&self) -> usize {
        let (ph, pw) = self.pooled();
        self.out_channels * ph * pw
    }
}

/// Which entry of each window won, per pooled value, in `[B, O, ph, pw]` order.
#[derive(Debug)]
struct Winners {
    shape: StageShape,
    codes: Vec<u8>,
}

/// The forward op (input, kernel, bias); keeps the winners for its backward.
struct Stage {
    exec: Exec,
    winners: Mutex<Option<Arc<Winners>>>,
}

/// Pools one sample's wide convolution output (`rows` of `stride`, rows `w` wide) into `out`.
fn pool_wide(wide: &[f32], stride: usize, sh: StageShape, out: &mut [f32], codes: &mut [u8]) {
    let (ph, pw) = sh.pooled();
    let w = sh.grid.w;
    for o in 0..sh.out_channels {
        let plane = &wide[o * stride..];
        for r in 0..ph {
            for c in 0..pw {
                let at = 2 * r * w + 2 * c;
                let cand = [plane[at], plane[at + 1], plane[at + w], plane[at + w + 1]];
                let (mut k, mut m) = (0, cand[0]);
                for (i, &v) in cand.iter().enumerate().skip(1) {
                    if v > m {
                        (k, m) = (i, v);
                    }
                }
                let i = (o * ph + r) * pw + c;
                out[i] = m.max(0.0);
                codes[i] = if m > 0.0 { k as u8 } else { NONE };
            }
        }
    }
}

/// Writes one sample's pooled gradient `g` at its winners into `dst` (cleared first): plane `o`
/// at `o·plane_stride`, rows `row_len` wide, shifted by `pad` rows and columns.
fn scatter(
    g: &[f32],
    codes: &[u8],
    sh: StageShape,
    dst: &mut [f32],
    plane_stride: usize,
    row_len: usize,
    pad: usize,
) {
    dst.fill(0.0);
    let (ph, pw) = sh.pooled();
    for o in 0..sh.out_channels {
        for r in 0..ph {
            for c in 0..pw {
                let i = (o * ph + r) * pw + c;
                let k = codes[i] as usize;
                if k != NONE as usize {
                    let (y, x) = (2 * r + k / 2 + pad, 2 * c + k % 2 + pad);
                    dst[o * plane_stride + y * row_len + x] = g[i];
                }
            }
        }
    }
}

impl CustomOp3 for Stage {
    fn name(&self) -> &'static str {
        "wivi-conv-relu-pool"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
        s3: &CpuStorage,
        l3: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let op = self.name();
        let (batch, c, h, wd) = dims4(l1, op, "input")?;
        let (o, wc, kh, kw) = dims4(l2, op, "kernel")?;
        if wc != c || kh != K || kw != K || h < K + 1 || wd < K + 1 {
            candle_core::bail!("{op}: kernel {:?} does not fit input {:?} (needs [O, {c}, {K}, {K}] and sides over {K})", l2.dims(), l1.dims());
        }
        if l3.dims() != [o] {
            candle_core::bail!("{op}: bias {:?} must be [{o}]", l3.dims());
        }
        let sh = StageShape {
            batch,
            grid: Grid { c, h, w: wd },
            out_channels: o,
        };
        let (x, w, b) = (
            f32_data(s1, l1, op, "input")?,
            f32_data(s2, l2, op, "kernel")?,
            f32_data(s3, l3, op, "bias")?,
        );
        let packed = Packed::new(self.exec.isa, w, Some(b), o, c);
        let stride = packed.wide_stride(sh.grid);
        let per = sh.out_len();
        let mut out = vec![0f32; batch * per];
        let codes = Mutex::new(vec![0u8; batch * per]);
        let in_len = sh.grid.input_len();
        for_each_chunk(
            &mut out,
            per,
            self.exec.threads,
            || (vec![0f32; packed.wide_rows() * stride], vec![0u8; per]),
            |(wide, code), i, out_i| {
                packed.forward_wide(&x[i * in_len..][..in_len], sh.grid, wide);
                pool_wide(wide, stride, sh, out_i, code);
                codes.lock().unwrap_or_else(|e| e.into_inner())[i * per..][..per]
                    .copy_from_slice(code);
            },
        );
        let codes = codes.into_inner().unwrap_or_else(|e| e.into_inner());
        *self.winners.lock().unwrap_or_else(|e| e.into_inner()) =
            Some(Arc::new(Winners { shape: sh, codes }));
        let (ph, pw) = sh.pooled();
        Ok((CpuStorage::F32(out), (batch, o, ph, pw).into()))
    }

    fn bwd(
        &self,
        x: &Tensor,
        w: &Tensor,
        _b: &Tensor,
        _p: &Tensor,
        g: &Tensor,
    ) -> Result<(Option<Tensor>, Option<Tensor>, Option<Tensor>)> {
        let winners = match &*self.winners.lock().unwrap_or_else(|e| e.into_inner()) {
            Some(wn) => wn.clone(),
            None => candle_core::bail!("{}: backward before forward", self.name()),
        };
        let g = g.contiguous()?;
        let grads = x.contiguous()?.apply_op2_no_bwd(
            &g,
            &StageKernelGrad {
                exec: self.exec,
                winners: winners.clone(),
            },
        )?;
        let n_w = w.elem_count();
        let dw = grads.narrow(0, 0, n_w)?.reshape(w.shape())?;
        let db = grads.narrow(0, n_w, w.dim(0)?)?;
        // The first layer's input is data: skip its gradient.
        let dx = if x.track_op() {
            Some(g.apply_op2_no_bwd(
                &w.contiguous()?,
                &StageInputGrad {
                    exec: self.exec,
                    winners,
                },
            )?)
        } else {
            None
        };
        Ok((dx, Some(dw), Some(db)))
    }
}

/// Checks that a pooled gradient has the stage's output shape.
fn check_grad(op: &str, l: &Layout, sh: StageShape) -> Result<()> {
    let (ph, pw) = sh.pooled();
    if l.dims() != [sh.batch, sh.out_channels, ph, pw] {
        candle_core::bail!(
            "{op}: gradient {:?} does not match the stage output [{}, {}, {ph}, {pw}]",
            l.dims(),
            sh.batch,
            sh.out_channels
        );
    }
    Ok(())
}

/// Kernel and bias gradients (input, pooled gradient) → `[O·C·5·5 + O]`, summed per sample
/// then over samples in batch order.
struct StageKernelGrad {
    exec: Exec,
    winners: Arc<Winners>,
}

impl CustomOp2 for StageKernelGrad {
    fn name(&self) -> &'static str {
        "wivi-conv-relu-pool-kernel-grad"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let op = self.name();
        let sh = self.winners.shape;
        check_grad(op, l2, sh)?;
        let (x, g) = (
            f32_data(s1, l1, op, "input")?,
            f32_data(s2, l2, op, "gradient")?,
        );
        let (grid, o) = (sh.grid, sh.out_channels);
        let (oh, ow) = (grid.out_h(), grid.out_w());
        let (n_w, per_out) = (o * grid.c * K * K, sh.out_len());
        let per = n_w + o;
        let stride = grad_stride(grid);
        let mut partial = vec![0f32; sh.batch * per];
        for_each_chunk(
            &mut partial,
            per,
            self.exec.threads,
            || vec![0f32; o * stride],
            |dyw, i, part| {
                let (g_i, codes) = (
                    &g[i * per_out..][..per_out],
                    &self.winners.codes[i * per_out..][..per_out],
                );
                scatter(g_i, codes, sh, dyw, stride, grid.w, 0);
                let x_i = &x[i * grid.input_len()..][..grid.input_len()];
                weight_grad(self.exec.isa, x_i, grid, dyw, o, &mut part[..n_w]);
                // Row by row over the valid outputs: the order `conv2d`'s backward sums in.
                for r in 0..o {
                    part[n_w + r] = (0..oh)
                        .flat_map(|y| &dyw[r * stride + y * grid.w..][..ow])
                        .sum();
                }
            },
        );
        Ok((CpuStorage::F32(sum_chunks(&partial, per)), Shape::from(per)))
    }
}

/// Input gradient (pooled gradient, kernel) → `[B, C, H, W]`.
struct StageInputGrad {
    exec: Exec,
    winners: Arc<Winners>,
}

impl CustomOp2 for StageInputGrad {
    fn name(&self) -> &'static str {
        "wivi-conv-relu-pool-input-grad"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let op = self.name();
        let sh = self.winners.shape;
        check_grad(op, l1, sh)?;
        let (g, w) = (
            f32_data(s1, l1, op, "gradient")?,
            f32_data(s2, l2, op, "kernel")?,
        );
        let (grid, o) = (sh.grid, sh.out_channels);
        let pad = K - 1;
        let padded = Grid {
            c: o,
            h: grid.out_h() + 2 * pad,
            w: grid.out_w() + 2 * pad,
        };
        let packed = Packed::flipped(self.exec.isa, w, o, grid.c);
        let stride = packed.wide_stride(padded);
        let (per_out, in_len) = (sh.out_len(), grid.input_len());
        let mut dx = vec![0f32; sh.batch * in_len];
        for_each_chunk(
            &mut dx,
            in_len,
            self.exec.threads,
            || {
                (
                    vec![0f32; padded.input_len()],
                    vec![0f32; packed.wide_rows() * stride],
                )
            },
            |(dyp, wide), i, dx_i| {
                let (g_i, codes) = (
                    &g[i * per_out..][..per_out],
                    &self.winners.codes[i * per_out..][..per_out],
                );
                scatter(g_i, codes, sh, dyp, padded.h * padded.w, padded.w, pad);
                packed.forward_wide(dyp, padded, wide);
                for r in 0..grid.c {
                    for y in 0..grid.h {
                        dx_i[(r * grid.h + y) * grid.w..][..grid.w]
                            .copy_from_slice(&wide[r * stride + y * padded.w..][..grid.w]);
                    }
                }
            },
        );
        Ok((
            CpuStorage::F32(dx),
            (sh.batch, grid.c, grid.h, grid.w).into(),
        ))
    }
}
