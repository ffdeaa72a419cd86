//! The 5×5 valid convolution with bias as a candle op: `[B, C, H, W] ⊛ [O, C, 5, 5] + [O]`
//! → `[B, O, H − 4, W − 4]`, with its backward pass.

use super::conv_kernels::{grad_stride, weight_grad, Grid, Packed, K};
use super::parallel::{for_each_chunk, sum_chunks};
use super::{dims4, f32_data, Exec};
use candle_core::{CpuStorage, CustomOp2, CustomOp3, Layout, Result, Shape, Tensor};

/// `conv(x, w) + b` on `threads` threads: valid 5×5, stride 1, no dilation, NCHW.
pub fn conv2d(x: &Tensor, w: &Tensor, b: &Tensor, threads: usize) -> Result<Tensor> {
    conv2d_on(x, w, b, Exec::threads(threads))
}

/// [`conv2d`] with an explicit [`Exec`].
pub fn conv2d_on(x: &Tensor, w: &Tensor, b: &Tensor, exec: Exec) -> Result<Tensor> {
    x.apply_op3(w, b, Conv2d { exec })
}

/// Checked shapes of one convolution: batch, input grid, output channels.
struct ConvShape {
    batch: usize,
    grid: Grid,
    out_channels: usize,
}

impl ConvShape {
    fn from_layouts(op: &str, x: &Layout, w: &Layout) -> Result<ConvShape> {
        let (batch, c, h, wd) = dims4(x, op, "input")?;
        let (o, wc, kh, kw) = dims4(w, op, "kernel")?;
        if wc != c || kh != K || kw != K {
            candle_core::bail!(
                "{op}: kernel {:?} does not fit input {:?} (needs [O, {c}, {K}, {K}])",
                w.dims(),
                x.dims()
            );
        }
        if h < K || wd < K {
            candle_core::bail!(
                "{op}: input {:?} is smaller than the {K}×{K} kernel",
                x.dims()
            );
        }
        Ok(ConvShape {
            batch,
            grid: Grid { c, h, w: wd },
            out_channels: o,
        })
    }

    /// Floats of one sample's output.
    fn out_len(&self) -> usize {
        self.out_channels * self.grid.out_h() * self.grid.out_w()
    }
}

/// Copies the valid columns of a wide result (`rows` rows of `stride`) into a dense
/// `rows × out_h × out_w` sample.
fn compact(wide: &[f32], stride: usize, grid: Grid, rows: usize, out: &mut [f32]) {
    let (oh, ow) = (grid.out_h(), grid.out_w());
    for r in 0..rows {
        for i in 0..oh {
            let src = &wide[r * stride + i * grid.w..][..ow];
            out[(r * oh + i) * ow..][..ow].copy_from_slice(src);
        }
    }
}

/// The forward op (input, kernel, bias).
struct Conv2d {
    exec: Exec,
}

impl CustomOp3 for Conv2d {
    fn name(&self) -> &'static str {
        "wivi-conv2d"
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
        let sh = ConvShape::from_layouts(op, l1, l2)?;
        if l3.dims() != [sh.out_channels] {
            candle_core::bail!("{op}: bias {:?} must be [{}]", l3.dims(), sh.out_channels);
        }
        let (x, w, b) = (
            f32_data(s1, l1, op, "input")?,
            f32_data(s2, l2, op, "kernel")?,
            f32_data(s3, l3, op, "bias")?,
        );
        let packed = Packed::new(self.exec.isa, w, Some(b), sh.out_channels, sh.grid.c);
        let stride = packed.wide_stride(sh.grid);
        let mut out = vec![0f32; sh.batch * sh.out_len()];
        let in_len = sh.grid.input_len();
        for_each_chunk(
            &mut out,
            sh.out_len(),
            self.exec.threads,
            || vec![0f32; packed.wide_rows() * stride],
            |wide, i, out_i| {
                packed.forward_wide(&x[i * in_len..][..in_len], sh.grid, wide);
                compact(wide, stride, sh.grid, sh.out_channels, out_i);
            },
        );
        let shape = (sh.batch, sh.out_channels, sh.grid.out_h(), sh.grid.out_w());
        Ok((CpuStorage::F32(out), shape.into()))
    }

    fn bwd(
        &self,
        x: &Tensor,
        w: &Tensor,
        _b: &Tensor,
        _y: &Tensor,
        dy: &Tensor,
    ) -> Result<(Option<Tensor>, Option<Tensor>, Option<Tensor>)> {
        let dy = dy.contiguous()?;
        let grads = x
            .contiguous()?
            .apply_op2_no_bwd(&dy, &KernelGrad { exec: self.exec })?;
        let n_w = w.elem_count();
        let dw = grads.narrow(0, 0, n_w)?.reshape(w.shape())?;
        let db = grads.narrow(0, n_w, w.dim(0)?)?;
        // The first layer's input is data: skip its gradient, the costliest of the three.
        let dx = if x.track_op() {
            Some(dy.apply_op2_no_bwd(&w.contiguous()?, &InputGrad { exec: self.exec })?)
        } else {
            None
        };
        Ok((dx, Some(dw), Some(db)))
    }
}

/// Kernel and bias gradients (input, output gradient) → `[O·C·5·5 + O]`: the kernel gradient
/// flattened, then the bias gradient. Summed per sample, then over samples in batch order.
struct KernelGrad {
    exec: Exec,
}

impl CustomOp2 for KernelGrad {
    fn name(&self) -> &'static str {
        "wivi-conv2d-kernel-grad"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let op = self.name();
        let (batch, c, h, wd) = dims4(l1, op, "input")?;
        let grid = Grid { c, h, w: wd };
        let (gb, o, oh, ow) = dims4(l2, op, "output gradient")?;
        if h < K || wd < K || gb != batch || oh != grid.out_h() || ow != grid.out_w() {
            candle_core::bail!(
                "{op}: output gradient {:?} does not match input {:?}",
                l2.dims(),
                l1.dims()
            );
        }
        let (x, dy) = (
            f32_data(s1, l1, op, "input")?,
            f32_data(s2, l2, op, "output gradient")?,
        );
        let (n_w, plane) = (o * c * K * K, oh * ow);
        let per = n_w + o;
        let stride = grad_stride(grid);
        let mut partial = vec![0f32; batch * per];
        for_each_chunk(
            &mut partial,
            per,
            self.exec.threads,
            // Garbage columns and the tail stay zero: only valid columns are ever written.
            || vec![0f32; o * stride],
            |dyw, i, part| {
                let dy_i = &dy[i * o * plane..][..o * plane];
                for r in 0..o {
                    for y in 0..oh {
                        let src = &dy_i[(r * oh + y) * ow..][..ow];
                        dyw[r * stride + y * grid.w..][..ow].copy_from_slice(src);
                    }
                }
                let x_i = &x[i * grid.input_len()..][..grid.input_len()];
                weight_grad(self.exec.isa, x_i, grid, dyw, o, &mut part[..n_w]);
                for r in 0..o {
                    part[n_w + r] = dy_i[r * plane..][..plane].iter().sum();
                }
            },
        );
        Ok((CpuStorage::F32(sum_chunks(&partial, per)), Shape::from(per)))
    }
}

/// Input gradient (output gradient, kernel) → `[B, C, H, W]`: the output gradient padded by 4
/// convolved with the flipped, transposed kernel.
struct InputGrad {
    exec: Exec,
}

impl CustomOp2 for InputGrad {
    fn name(&self) -> &'static str {
        "wivi-conv2d-input-grad"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let op = self.name();
        let (batch, o, oh, ow) = dims4(l1, op, "output gradient")?;
        let (wo, c, kh, kw) = dims4(l2, op, "kernel")?;
        if wo != o || kh != K || kw != K {
            candle_core::bail!(
                "{op}: kernel {:?} does not match output gradient {:?}",
                l2.dims(),
                l1.dims()
            );
        }
        let (dy, w) = (
            f32_data(s1, l1, op, "output gradient")?,
            f32_data(s2, l2, op, "kernel")?,
        );
        let pad = K - 1;
        let padded = Grid {
            c: o,
            h: oh + 2 * pad,
            w: ow + 2 * pad,
        };
        let (h, wd) = (padded.out_h(), padded.out_w());
        let packed = Packed::flipped(self.exec.isa, w, o, c);
        let stride = packed.wide_stride(padded);
        let mut dx = vec![0f32; batch * c * h * wd];
        for_each_chunk(
            &mut dx,
            c * h * wd,
            self.exec.threads,
            // The border of the padded gradient stays zero: only the interior is written.
            || {
                (
                    vec![0f32; padded.input_len()],
                    vec![0f32; packed.wide_rows() * stride],
                )
            },
            |(dyp, wide), i, dx_i| {
                let dy_i = &dy[i * o * oh * ow..][..o * oh * ow];
                for r in 0..o {
                    for y in 0..oh {
                        let dst = (r * padded.h + y + pad) * padded.w + pad;
                        dyp[dst..][..ow].copy_from_slice(&dy_i[(r * oh + y) * ow..][..ow]);
                    }
                }
                packed.forward_wide(dyp, padded, wide);
                compact(wide, stride, padded, c, dx_i);
            },
        );
        Ok((CpuStorage::F32(dx), (batch, c, h, wd).into()))
    }
}
