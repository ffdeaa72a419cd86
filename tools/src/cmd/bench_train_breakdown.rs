//! `wivi bench train --breakdown`: where a training step's time goes, op by op, at the real
//! shapes, for stock candle and the fast kernels. A backward figure is the time of
//! `backward()` through the op on a built graph, less that of the same graph without the op.

use crate::bench::timing::rate;
use anyhow::Result;
use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use std::time::Duration;
use wivi_localizer::bench::lenet::NetSpec;
use wivi_localizer::nets::lenet::{
    feature_side, CONV1_CHANNELS, CONV2_CHANNELS, HIDDEN, INPUT_SIDE,
};
use wivi_localizer::nets::{ops, FusedAdamW};

/// Milliseconds of one run of `f`.
fn ms<T>(min_time: Duration, mut f: impl FnMut() -> candle_core::Result<T>) -> Result<f64> {
    Ok(1e3 / rate(min_time, || f().map(drop).map_err(Into::into))?)
}

fn randn(dims: &[usize]) -> Result<Tensor> {
    // Timing only: these values reach no result, so candle's unseeded generator is fine.
    Ok(Tensor::randn(0f32, 1.0, dims, &Device::Cpu)?)
}

/// One stage of the network: stock and fast versions of the same function of `input`.
type Stage<'a> = Box<dyn Fn(&Tensor) -> candle_core::Result<Tensor> + 'a>;

/// A row of the table: name, input dims, whether the input needs a gradient, the stock op and
/// the fast one (none where the fast path fuses it into the row above).
type Row<'a> = (&'static str, Vec<usize>, bool, Stage<'a>, Option<Stage<'a>>);

/// Forward and backward milliseconds of `stage` on a `[dims]` input that needs a gradient
/// (or not, for the first layer's data input).
fn time_stage(
    min_time: Duration,
    dims: &[usize],
    input_grad: bool,
    stage: &Stage,
) -> Result<(f64, f64)> {
    let x = randn(dims)?;
    let x = if input_grad {
        Var::from_tensor(&x)?.as_tensor().clone()
    } else {
        x
    };
    let forward = ms(min_time, || stage(&x))?;
    let y = stage(&x)?;
    let r = randn(y.dims())?;
    let through = (&y * &r)?.sum_all()?;
    let glue = (Var::from_tensor(&y)?.as_tensor() * &r)?.sum_all()?;
    let backward = ms(min_time, || through.backward())? - ms(min_time, || glue.backward())?;
    Ok((forward, backward))
}

/// Prints the op-by-op times of one training step of `spec` at `batch` on `threads` threads.
pub fn print(
    spec: NetSpec,
    batch: usize,
    classes: usize,
    threads: usize,
    min_time: Duration,
) -> Result<()> {
    let (b, c, s) = (batch, spec.in_channels, INPUT_SIDE);
    let (c1, c2) = (CONV1_CHANNELS, CONV2_CHANNELS);
    let var = |dims: &[usize]| -> Result<Var> { Ok(Var::from_tensor(&randn(dims)?)?) };
    let (w1, b1, w2, b2) = (
        var(&[c1, c, 5, 5])?,
        var(&[c1])?,
        var(&[c2, c1, 5, 5])?,
        var(&[c2])?,
    );
    let stock_conv = |w: &Var, bias: &Var| -> Stage {
        let (w, bias) = (
            w.as_tensor().clone(),
            bias.as_tensor().reshape((1, (), 1, 1)).unwrap(),
        );
        Box::new(move |x| x.conv2d(&w, 0, 1, 1, 1)?.broadcast_add(&bias))
    };
    let fast_stage = |w: &Var, bias: &Var| -> Stage {
        let (w, bias) = (w.as_tensor().clone(), bias.as_tensor().clone());
        Box::new(move |x| ops::conv_relu_pool(x, &w, &bias, threads))
    };
    let stock_pool: Stage = Box::new(|y| {
        let (_, _, h, w) = y.dims4()?;
        y.relu()?
            .narrow(2, 0, h - h % 2)?
            .narrow(3, 0, w - w % 2)?
            .max_pool2d(2)
    });
    let (p1, y2) = (vec![b, c1, 27, 27], vec![b, c2, 23, 23]);
    let rows: [Row; 4] = [
        (
            "conv1 (input: data)",
            vec![b, c, s, s],
            false,
            stock_conv(&w1, &b1),
            Some(fast_stage(&w1, &b1)),
        ),
        (
            "ReLU + pool 1",
            vec![b, c1, 54, 54],
            true,
            Box::new(&stock_pool),
            None,
        ),
        (
            "conv2",
            p1,
            true,
            stock_conv(&w2, &b2),
            Some(fast_stage(&w2, &b2)),
        ),
        (
            "ReLU + crop + pool 2",
            y2,
            true,
            Box::new(&stock_pool),
            None,
        ),
    ];
    println!(
        "{} (C_in {c}), batch {b}, {threads} threads: milliseconds per op",
        spec.name()
    );
    println!("(fast: each conv row is the whole fused stage, conv + bias + ReLU + crop + pool)");
    println!(
        "{:<24} {:>10} {:>10} {:>10} {:>10}",
        "op", "stock fwd", "stock bwd", "fast fwd", "fast bwd"
    );
    for (name, dims, input_grad, stock, fast) in &rows {
        let (sf, sb) = time_stage(min_time, dims, *input_grad, stock)?;
        let fast = match fast {
            Some(f) => {
                let (ff, fb) = time_stage(min_time, dims, *input_grad, f)?;
                format!("{ff:>10.2} {fb:>10.2}")
            }
            None => format!("{:>10} {:>10}", "in stage", "in stage"),
        };
        println!("{name:<24} {sf:>10.2} {sb:>10.2} {fast}");
    }
    let flat = c2 * feature_side(s).pow(2);
    let fc: Vec<(Var, Var)> = [
        (flat, HIDDEN[0]),
        (HIDDEN[0], HIDDEN[1]),
        (HIDDEN[1], classes),
    ]
    .iter()
    .map(|&(i, o)| Ok((var(&[o, i])?, var(&[o])?)))
    .collect::<Result<_>>()?;
    let linears: Stage = Box::new(move |x| {
        fc.iter().try_fold(x.clone(), |x, (w, bias)| {
            x.matmul(&w.t()?)?.broadcast_add(bias)
        })
    });
    let (lf, lb) = time_stage(min_time, &[b, flat], true, &linears)?;
    println!(
        "{:<24} {lf:>10.2} {lb:>10.2} {:>10} {:>10}",
        "fc1..fc3 (candle)", "same", "same"
    );
    let params = [
        c1 * c * 25,
        c1,
        c2 * c1 * 25,
        c2,
        HIDDEN[0] * flat,
        HIDDEN[0],
        HIDDEN[1] * HIDDEN[0],
        HIDDEN[1],
        classes * HIDDEN[1],
        classes,
    ];
    let vars: Vec<Var> = params
        .iter()
        .map(|&n| Var::zeros(n, DType::F32, &Device::Cpu))
        .collect::<candle_core::Result<_>>()?;
    let loss = vars
        .iter()
        .try_fold(Tensor::zeros((), DType::F32, &Device::Cpu)?, |a, v| {
            a.add(&v.sum_all()?)
        })?;
    let grads = loss.backward()?;
    let mut stock = AdamW::new(vars.clone(), ParamsAdamW::default())?;
    let mut fused = FusedAdamW::new(vars.clone(), ParamsAdamW::default())?;
    let adam = ms(min_time, || stock.step(&grads))?;
    let fused = ms(min_time, || fused.step(&grads))?;
    println!(
        "{:<24} {adam:>10.2} {:>10} {fused:>10.2} {:>10}",
        "AdamW step", "", ""
    );
    Ok(())
}
