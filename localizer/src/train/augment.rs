//! Augmentation: each training sample's WiFi matrix and photos perturbed afresh, from a
//! generator of its own (seeded by the training seed, the network, the epoch and the sample),
//! so a batch is the same whichever thread makes which sample.

use super::recipe::{PhotoAugment, WifiAugment};

/// A small, fast generator for one sample's perturbations (SplitMix64, Steele et al.,
/// "Fast splittable pseudorandom number generators", OOPSLA 2014): statistically sound for
/// this, and seeded from a key so that no state passes between samples.
#[derive(Debug, Clone)]
pub struct SampleRng(u64);

/// SplitMix64's output function.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// SplitMix64's increment (the golden ratio in 64 bits).
const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// The key of one sample's generator: the training seed, a stream (network, split), an
/// epoch and the sample's index, mixed so that neighbouring keys give unrelated streams.
pub fn sample_key(seed: u64, stream: u64, epoch: u64, sample: u64) -> u64 {
    let mut k = mix(seed ^ GOLDEN);
    for part in [stream, epoch, sample] {
        k = mix(k ^ part.wrapping_mul(GOLDEN));
    }
    k
}

impl SampleRng {
    /// The generator of key `key` (see [`sample_key`]).
    pub fn new(key: u64) -> Self {
        SampleRng(key)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(GOLDEN);
        mix(self.0)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// A whole number uniform in [−n, n].
    pub fn int_within(&mut self, n: usize) -> isize {
        (self.next_u64() % (2 * n as u64 + 1)) as isize - n as isize
    }

    /// An approximately standard normal value from one draw: the Irwin–Hall sum of four
    /// 16-bit uniforms, scaled to unit variance (cheap enough for per-pixel noise; its tails
    /// end at ±3.5σ).
    fn fast_normal(&mut self) -> f32 {
        // A sum of four U(0, 1) has mean 2 and variance 1/3.
        const SCALE: f32 = 1.732_050_8 / 65536.0;
        let r = self.next_u64();
        let s: u32 = (0..4).map(|j| ((r >> (16 * j)) & 0xffff) as u32).sum();
        (s as f32 - 2.0 * 65536.0) * SCALE
    }
}

/// Perturbs an M × K RSSI matrix (`rssi`, row-major, integer dBm, `not_heard` where not
/// heard) by `a`: some APs vanish, each AP gets an offset, each reading noise (rounded to the
/// card's 1 dB) or a miss; a reading pushed below `floor_dbm` is not heard.
pub fn perturb_wifi(
    rssi: &mut [i16],
    k: usize,
    not_heard: i16,
    floor_dbm: f32,
    a: &WifiAugment,
    rng: &mut SampleRng,
) {
    if !a.is_active() || k == 0 {
        return;
    }
    let share = a.ap_vanish_max * rng.uniform();
    let columns: Vec<(bool, f64)> = (0..k)
        .map(|_| (rng.uniform() < share, a.ap_offset_db * rng.normal()))
        .collect();
    let lowest = floor_dbm.ceil() as f64;
    for row in rssi.chunks_exact_mut(k) {
        for (v, &(vanish, offset)) in row.iter_mut().zip(&columns) {
            if *v == not_heard {
                continue;
            }
            if vanish || (a.missed_reading > 0.0 && rng.uniform() < a.missed_reading) {
                *v = not_heard;
                continue;
            }
            let noise = if a.scan_noise_db > 0.0 {
                a.scan_noise_db * rng.normal()
            } else {
                0.0
            };
            let dbm = (*v as f64 + offset + noise).round();
            *v = if dbm < lowest {
                not_heard
            } else {
                dbm.min(0.0) as i16
            };
        }
    }
}

/// Moves a drawn share of the APs of one sample (`rssi`, M × K, row-major) as
/// [`WifiAugment::ap_move_max`] describes: each moved AP's M readings become its readings in
/// a scan group drawn from `from` (the training scan groups of the cells nearby; their rows
/// in the model's K columns are `aligned[record]`). Draws nothing without moves, so that the
/// other perturbations are the same as before moves existed.
pub fn move_aps(
    rssi: &mut [i16],
    k: usize,
    from: &[super::association::ScanGroup],
    aligned: &[Vec<i16>],
    a: &WifiAugment,
    rng: &mut SampleRng,
) {
    if a.ap_move_max <= 0.0 || from.is_empty() || k == 0 {
        return;
    }
    let m = rssi.len() / k;
    let share = a.ap_move_max * rng.uniform();
    for j in 0..k {
        if rng.uniform() >= share {
            continue;
        }
        let pick = ((rng.uniform() * from.len() as f64) as usize).min(from.len() - 1);
        let g = from[pick];
        let src = &aligned[g.record];
        for i in 0..m {
            rssi[i * k + j] = src[(g.start + i) * k + j];
        }
    }
}

pub use crate::settings::recipe::VIEW_DEPTH_M;

/// Horizontal field of view the viewpoint perturbation assumes, in degrees: the RGB camera
/// of TIAGo's head (Orbbec Astra S, 60° × 49.5°), the simulator's default.
pub const VIEW_HFOV_DEG: f64 = 60.0;

/// Perturbs `count` photos stored as planes (R, G, B of `side × side` each, photo after
/// photo, values in [0, 1]) by `a`: one shift for all of them (the robot's heading and the
/// camera's pitch are off together), one displacement of the robot for all of them (with
/// `viewpoint_m`: each photo is magnified or shifted sideways as the view from that
/// displacement would be, for a scene at [`VIEW_DEPTH_M`]; the photos are `count` equal
/// heading steps apart), then per photo its own occlusion, blur and shaded region (with
/// `occlusion`, `blur_px`, `shade`), exposure, white balance, contrast and sensor noise
/// (each photo is metered on its own), clamped to [0, 1].
pub fn perturb_photos(
    planes: &mut [f32],
    side: usize,
    count: usize,
    a: &PhotoAugment,
    rng: &mut SampleRng,
    scratch: &mut Vec<f32>,
) {
    if !a.is_active() {
        return;
    }
    let plane = side * side;
    assert_eq!(
        planes.len(),
        3 * plane * count,
        "planes are not 3·count × side²"
    );
    let (dx, dy) = (rng.int_within(a.shift_px), rng.int_within(a.shift_px));
    // The robot's displacement from the surveyed spot, uniform in a disc: distance and
    // direction relative to the first photo's heading.
    let moved = (a.viewpoint_m > 0.0).then(|| {
        let r = a.viewpoint_m * rng.uniform().sqrt();
        (r, std::f64::consts::TAU * rng.uniform())
    });
    for (k, photo) in planes.chunks_exact_mut(3 * plane).enumerate() {
        let warp = moved.map(|(r, alpha)| {
            let rel = alpha - std::f64::consts::TAU * k as f64 / count as f64;
            View::displaced(r * rel.cos(), r * rel.sin(), side, dx, dy)
        });
        let exposure = (a.exposure_stops * rng.normal()).exp2();
        let contrast = (1.0 + a.contrast * rng.normal()).clamp(0.5, 1.5) as f32;
        let sigma_px = if a.blur_px > 0.0 {
            a.blur_px * rng.uniform()
        } else {
            0.0
        };
        let kernel = gaussian_kernel(sigma_px);
        // A person-sized patch (an adult at 1.5–4 m fills a third to all of the 58-pixel
        // height of a 60° view, a sixth to a third of its width), drawn before the channels
        // so that all three share it.
        let patch = (a.occlusion > 0.0 && rng.uniform() < a.occlusion).then(|| {
            let h = ((0.35 + 0.65 * rng.uniform()) * side as f64)
                .round()
                .max(1.0) as usize;
            let w = ((0.15 + 0.2 * rng.uniform()) * side as f64)
                .round()
                .max(1.0) as usize;
            let x0 = (rng.next_u64() % (side - w.min(side) + 1) as u64) as usize;
            let y0 = side - h.min(side);
            let colour = [
                rng.uniform() as f32,
                rng.uniform() as f32,
                rng.uniform() as f32,
            ];
            (x0, y0, w.min(side), colour)
        });
        // A window-sized region darkened, shared by the three channels (see
        // [`PhotoAugment::shade`]).
        let shaded = (a.shade > 0.0 && rng.uniform() < a.shade).then(|| {
            let span = |lo: f64, hi: f64, rng: &mut SampleRng| {
                let n = (((lo + (hi - lo) * rng.uniform()) * side as f64).round() as usize)
                    .clamp(1, side);
                let start = (rng.next_u64() % (side - n + 1) as u64) as usize;
                start..start + n
            };
            let cols = span(1.0 / 6.0, 0.5, rng);
            let rows = span(0.25, 0.75, rng);
            let factor = (0.1 + 0.5 * rng.uniform()) as f32;
            (cols, rows, factor)
        });
        for (c, ch) in photo.chunks_exact_mut(plane).enumerate() {
            if let Some((x0, y0, w, colour)) = patch {
                for row in ch.chunks_exact_mut(side).skip(y0) {
                    row[x0..x0 + w].fill(colour[c]);
                }
            }
            let gain = (exposure * (a.white_balance_stops * rng.normal()).exp2()) as f32;
            if let Some(w) = &warp {
                w.apply(ch, side, scratch);
            } else if dx != 0 || dy != 0 {
                shift(ch, side, dx, dy, scratch);
            }
            if sigma_px > 0.05 {
                blur(ch, side, &kernel, scratch);
            }
            if let Some((cols, rows, factor)) = &shaded {
                for row in ch.chunks_exact_mut(side).skip(rows.start).take(rows.len()) {
                    row[cols.clone()].iter_mut().for_each(|v| *v *= factor);
                }
            }
            let mean = ch.iter().sum::<f32>() / plane as f32 * gain;
            let sigma = a.noise as f32;
            for v in ch.iter_mut() {
                let n = if sigma > 0.0 { rng.fast_normal() } else { 0.0 };
                *v = ((*v * gain - mean) * contrast + mean + sigma * n).clamp(0.0, 1.0);
            }
        }
    }
}

/// A normalized Gaussian kernel of standard deviation `sigma_px`, radius ⌈2σ⌉ (one tap for
/// σ ≈ 0).
fn gaussian_kernel(sigma_px: f64) -> Vec<f32> {
    if sigma_px <= 0.05 {
        return vec![1.0];
    }
    let r = (2.0 * sigma_px).ceil() as isize;
    let w: Vec<f64> = (-r..=r)
        .map(|i| (-(i * i) as f64 / (2.0 * sigma_px * sigma_px)).exp())
        .collect();
    let sum: f64 = w.iter().sum();
    w.iter().map(|v| (v / sum) as f32).collect()
}

/// Blurs one `side × side` plane by the separable `kernel`, repeating the edge pixels.
fn blur(ch: &mut [f32], side: usize, kernel: &[f32], scratch: &mut Vec<f32>) {
    let r = (kernel.len() / 2) as isize;
    let last = side as isize - 1;
    for pass in 0..2 {
        scratch.clear();
        scratch.extend_from_slice(ch);
        for y in 0..side {
            for x in 0..side {
                let mut acc = 0.0;
                for (k, w) in kernel.iter().enumerate() {
                    let o = k as isize - r;
                    let (sx, sy) = if pass == 0 {
                        ((x as isize + o).clamp(0, last) as usize, y)
                    } else {
                        (x, (y as isize + o).clamp(0, last) as usize)
                    };
                    acc += w * scratch[sy * side + sx];
                }
                ch[y * side + x] = acc;
            }
        }
    }
}

/// How a photo changes when the camera moves `forward_m` along its axis and `left_m` to its
/// left, for a scene at [`VIEW_DEPTH_M`]: magnified by D / (D − forward) about the centre,
/// shifted right by left · f / D pixels (f the focal length in pixels), plus a whole-pixel
/// shift.
#[derive(Debug, Clone, Copy, PartialEq)]
struct View {
    scale: f64,
    shift_x: f64,
    shift_y: f64,
}

impl View {
    fn displaced(forward_m: f64, left_m: f64, side: usize, dx: isize, dy: isize) -> View {
        let focal_px = side as f64 / 2.0 / (VIEW_HFOV_DEG.to_radians() / 2.0).tan();
        let d = VIEW_DEPTH_M;
        View {
            scale: d / (d - forward_m.min(0.5 * d)),
            shift_x: left_m * focal_px / d + dx as f64,
            shift_y: dy as f64,
        }
    }

    /// Resamples one `side × side` plane (bilinear, edge pixels repeated).
    fn apply(&self, ch: &mut [f32], side: usize, scratch: &mut Vec<f32>) {
        scratch.clear();
        scratch.extend_from_slice(ch);
        // The two source pixels and the weight of the second, per output column and row
        // (the same for every row and column: computed once).
        let taps = |shift: f64| -> Vec<(usize, usize, f32)> {
            let c = (side as f64 - 1.0) / 2.0;
            (0..side)
                .map(|i| {
                    let v = ((i as f64 - c - shift) / self.scale + c).clamp(0.0, side as f64 - 1.0);
                    let i0 = v.floor() as usize;
                    (i0, (i0 + 1).min(side - 1), (v - v.floor()) as f32)
                })
                .collect()
        };
        let (cols, rows) = (taps(self.shift_x), taps(self.shift_y));
        let at = |x: usize, y: usize| scratch[y * side + x];
        for (y, &(y0, y1, fy)) in rows.iter().enumerate() {
            for (x, &(x0, x1, fx)) in cols.iter().enumerate() {
                let top = at(x0, y0) + fx * (at(x1, y0) - at(x0, y0));
                let bottom = at(x0, y1) + fx * (at(x1, y1) - at(x0, y1));
                ch[y * side + x] = top + fy * (bottom - top);
            }
        }
    }
}

/// Shifts one `side × side` plane by (`dx`, `dy`) pixels, repeating the edge pixels: row
/// by row, the source row's run copied whole and its edge pixel repeated over the rest.
fn shift(ch: &mut [f32], side: usize, dx: isize, dy: isize, scratch: &mut Vec<f32>) {
    scratch.clear();
    scratch.extend_from_slice(ch);
    let last = side as isize - 1;
    let d = dx.unsigned_abs().min(side);
    for (y, dst) in ch.chunks_exact_mut(side).enumerate() {
        let sy = (y as isize - dy).clamp(0, last) as usize;
        let src = &scratch[sy * side..(sy + 1) * side];
        if dx >= 0 {
            dst[..d].fill(src[0]);
            dst[d..].copy_from_slice(&src[..side - d]);
        } else {
            dst[..side - d].copy_from_slice(&src[d..]);
            dst[side - d..].fill(src[side - 1]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_key_gives_the_same_perturbation_and_another_key_another() {
        let a = WifiAugment::default();
        let base: Vec<i16> = (0..10 * 20).map(|i| -40 - (i % 50) as i16).collect();
        let run = |key| {
            let mut v = base.clone();
            perturb_wifi(&mut v, 20, i16::MIN, -100.0, &a, &mut SampleRng::new(key));
            v
        };
        assert_eq!(run(sample_key(1, 0, 3, 7)), run(sample_key(1, 0, 3, 7)));
        assert_ne!(run(sample_key(1, 0, 3, 7)), run(sample_key(1, 0, 3, 8)));
        assert_ne!(run(sample_key(1, 0, 3, 7)), run(sample_key(1, 0, 4, 7)));
    }

    #[test]
    fn a_moved_ap_takes_its_whole_column_from_one_donor_scan_group_and_no_move_draws_nothing() {
        use crate::train::association::ScanGroup;
        let (k, m) = (40, 3);
        // The sample: AP j reads -40 - j. Two donor records of 6 scans: record r, scan i, AP
        // j reads -(200 + 300 r + 40 i + j), distinct per record, scan and AP (not levels a
        // card reads: only where each comes from matters here).
        let sample: Vec<i16> = (0..m * k).map(|i| -40 - (i % k) as i16).collect();
        let donor = |r: usize| -> Vec<i16> {
            (0..6 * k)
                .map(|i| -((200 + 300 * r + 40 * (i / k) + i % k) as i16))
                .collect()
        };
        let aligned = vec![donor(0), donor(1)];
        let from = [
            ScanGroup {
                record: 0,
                start: 2,
            },
            ScanGroup {
                record: 1,
                start: 3,
            },
        ];
        let a = WifiAugment {
            ap_move_max: 0.9,
            ap_move_m: 10.0,
            ..WifiAugment::NONE
        };
        let mut moved = 0;
        for key in 0..20 {
            let mut v = sample.clone();
            move_aps(&mut v, k, &from, &aligned, &a, &mut SampleRng::new(key));
            for j in 0..k {
                let column: Vec<i16> = (0..m).map(|i| v[i * k + j]).collect();
                if column == (0..m).map(|i| sample[i * k + j]).collect::<Vec<_>>() {
                    continue;
                }
                // A moved AP reads, scan by scan, what it read in one donor group.
                let from_group = from.iter().any(|g| {
                    column
                        == (0..m)
                            .map(|i| aligned[g.record][(g.start + i) * k + j])
                            .collect::<Vec<_>>()
                });
                assert!(from_group, "key {key}, AP {j}: {column:?}");
                moved += 1;
            }
        }
        // On average 0.45 of the 40 APs in each of 20 samples: about 360.
        assert!((250..=470).contains(&moved), "{moved} moves");
        // Without moves (or donors) nothing changes and the generator is not drawn from.
        let (mut r1, mut r2) = (SampleRng::new(5), SampleRng::new(5));
        let mut v = sample.clone();
        let still = WifiAugment {
            ap_move_max: 0.0,
            ..WifiAugment::default()
        };
        move_aps(&mut v, k, &from, &aligned, &still, &mut r1);
        move_aps(&mut v, k, &[], &aligned, &a, &mut r1);
        assert_eq!(v, sample);
        assert_eq!(r1.next_u64(), r2.next_u64());
        // A distance alone perturbs nothing; a share does.
        let distance_only = WifiAugment {
            ap_move_m: 10.0,
            ..WifiAugment::NONE
        };
        assert!(!distance_only.is_active() && a.is_active());
    }

    #[test]
    fn vanished_aps_are_whole_columns_and_offsets_follow_their_sigma() {
        let k = 50;
        let a = WifiAugment {
            ap_vanish_max: 0.6,
            ..WifiAugment::NONE
        };
        let (mut vanished, mut samples) = (0usize, 0usize);
        for s in 0..400 {
            let mut v = vec![-60i16; 10 * k];
            perturb_wifi(&mut v, k, i16::MIN, -100.0, &a, &mut SampleRng::new(s));
            for j in 0..k {
                let col: Vec<i16> = (0..10).map(|r| v[r * k + j]).collect();
                // A column vanishes whole or not at all, and is otherwise untouched.
                assert!(col.iter().all(|&x| x == i16::MIN) || col.iter().all(|&x| x == -60));
                vanished += usize::from(col[0] == i16::MIN);
            }
            samples += k;
        }
        // Shares uniform in [0, 0.6]: 30 % of the APs on average.
        let share = vanished as f64 / samples as f64;
        assert!((share - 0.3).abs() < 0.03, "{share}");

        let a = WifiAugment {
            ap_offset_db: 3.0,
            ..WifiAugment::NONE
        };
        let mut offsets = Vec::new();
        for s in 0..200 {
            let mut v = vec![-60i16; 4 * k];
            perturb_wifi(&mut v, k, i16::MIN, -100.0, &a, &mut SampleRng::new(s));
            for j in 0..k {
                // One offset per AP: every scan of a column moves together.
                assert!((0..4).all(|r| v[r * k + j] == v[j]));
                offsets.push(v[j] as f64 + 60.0);
            }
        }
        let n = offsets.len() as f64;
        let mean = offsets.iter().sum::<f64>() / n;
        let sd = (offsets.iter().map(|o| (o - mean).powi(2)).sum::<f64>() / n).sqrt();
        assert!(mean.abs() < 0.15 && (sd - 3.0).abs() < 0.2, "{mean} {sd}");
    }

    #[test]
    fn readings_below_the_floor_are_not_heard_and_none_come_back() {
        let a = WifiAugment {
            scan_noise_db: 4.0,
            ..WifiAugment::NONE
        };
        let mut v = vec![-99i16, i16::MIN, -99, i16::MIN];
        let mut lost = 0;
        for s in 0..100 {
            let mut w = v.clone();
            perturb_wifi(&mut w, 2, i16::MIN, -100.0, &a, &mut SampleRng::new(s));
            assert_eq!((w[1], w[3]), (i16::MIN, i16::MIN));
            assert!(w.iter().all(|&x| x == i16::MIN || (-100..=0).contains(&x)));
            lost += w.iter().filter(|&&x| x == i16::MIN).count() - 2;
        }
        assert!(lost > 50, "{lost}");
        // Nothing configured: nothing changes.
        let before = v.clone();
        perturb_wifi(
            &mut v,
            2,
            i16::MIN,
            -100.0,
            &WifiAugment::NONE,
            &mut SampleRng::new(1),
        );
        assert_eq!(v, before);
    }

    #[test]
    fn a_shift_repeats_the_edge_pixels_for_every_offset() {
        let side = 7;
        let orig: Vec<f32> = (0..side * side).map(|i| i as f32).collect();
        let mut scratch = Vec::new();
        for dy in -8..=8isize {
            for dx in -8..=8isize {
                let mut ch = orig.clone();
                shift(&mut ch, side, dx, dy, &mut scratch);
                let last = side as isize - 1;
                for y in 0..side {
                    for x in 0..side {
                        let sy = (y as isize - dy).clamp(0, last) as usize;
                        let sx = (x as isize - dx).clamp(0, last) as usize;
                        assert_eq!(ch[y * side + x], orig[sy * side + sx], "{dx} {dy} {x} {y}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_shift_moves_the_photo_and_exposure_scales_it() {
        let side = 8;
        let mut p: Vec<f32> = (0..3 * side * side)
            .map(|i| (i % side) as f32 / 10.0)
            .collect();
        let a = PhotoAugment {
            shift_px: 1,
            ..PhotoAugment::NONE
        };
        let mut scratch = Vec::new();
        // Find a key whose shift is (1, 0) and check the columns moved right by one.
        let key = (0..100)
            .find(|&k| {
                let mut r = SampleRng::new(k);
                (r.int_within(1), r.int_within(1)) == (1, 0)
            })
            .unwrap();
        let orig = p.clone();
        perturb_photos(&mut p, side, 1, &a, &mut SampleRng::new(key), &mut scratch);
        // (Up to rounding: the photometric step runs with gain 1 and contrast 1.)
        let same = |a: f32, b: f32| (a - b).abs() < 1e-6;
        for y in 0..side {
            assert!(same(p[y * side], orig[y * side]));
            for x in 1..side {
                assert!(same(p[y * side + x], orig[y * side + x - 1]), "{x} {y}");
            }
        }
        let a = PhotoAugment {
            exposure_stops: 1.0,
            ..PhotoAugment::NONE
        };
        let mut q = vec![0.25f32; 3 * side * side];
        perturb_photos(&mut q, side, 1, &a, &mut SampleRng::new(3), &mut scratch);
        // One gain for the whole photo, every channel.
        assert!(q.iter().all(|&v| (v - q[0]).abs() < 1e-6) && (q[0] - 0.25).abs() > 1e-3);
    }

    /// One photo perturbed once, and the pixels of its first channel that changed (beyond
    /// rounding: the photometric step runs with gain 1 and contrast 1).
    struct Perturbed {
        before: Vec<f32>,
        after: Vec<f32>,
        changed: Vec<usize>,
        /// Top row, width and height of the changed pixels' bounding box.
        top: usize,
        width: usize,
        height: usize,
    }

    /// A `side × side` photo (a pattern of period `period` in every channel) perturbed by
    /// `a` with the generator of `key`; `None` if no pixel changed.
    fn perturbed(a: &PhotoAugment, side: usize, period: usize, key: u64) -> Option<Perturbed> {
        let before: Vec<f32> = (0..3 * side * side)
            .map(|i| (i % period) as f32 / period as f32 + 0.05)
            .collect();
        let mut after = before.clone();
        let mut rng = SampleRng::new(key);
        perturb_photos(&mut after, side, 1, a, &mut rng, &mut Vec::new());
        let changed: Vec<usize> = (0..side * side)
            .filter(|&i| (after[i] - before[i]).abs() > 1e-5)
            .collect();
        let (xs, ys): (Vec<usize>, Vec<usize>) =
            changed.iter().map(|&i| (i % side, i / side)).unzip();
        let (left, top) = (*xs.iter().min()?, *ys.iter().min()?);
        Some(Perturbed {
            width: xs.iter().max()? - left + 1,
            height: ys.iter().max()? - top + 1,
            top,
            before,
            after,
            changed,
        })
    }

    #[test]
    fn an_occlusion_is_one_flat_person_sized_patch_standing_on_the_bottom_edge() {
        let side = 58;
        let a = PhotoAugment {
            occlusion: 0.999,
            ..PhotoAugment::NONE
        };
        let mut seen = 0;
        for key in 0..20 {
            let Some(Perturbed {
                after: q,
                changed,
                top: y0,
                width: w,
                height: h,
                ..
            }) = perturbed(&a, side, 7, key)
            else {
                continue;
            };
            seen += 1;
            // A rectangle: every pixel inside changed, standing on the bottom row, taller
            // than wide, a third to all of the height.
            assert_eq!(changed.len(), w * h, "key {key}");
            assert_eq!(y0 + h, side);
            assert!(h > w && h * 3 >= side && w * 8 >= side, "{w}×{h}");
            // One flat colour per channel, at the same place in every channel.
            for c in 0..3 {
                let plane = &q[c * side * side..(c + 1) * side * side];
                assert!(changed.iter().all(|&i| plane[i] == plane[changed[0]]));
            }
        }
        assert!(seen >= 18, "{seen}");
        // Probability 0: nothing erased.
        let mut q = vec![0.3f32; 3 * side * side];
        perturb_photos(
            &mut q,
            side,
            1,
            &PhotoAugment {
                noise: 0.0,
                ..PhotoAugment::NONE
            },
            &mut SampleRng::new(1),
            &mut Vec::new(),
        );
        assert!(q.iter().all(|&v| v == 0.3));
    }

    #[test]
    fn a_shade_darkens_one_window_sized_rectangle_by_one_factor_in_every_channel() {
        let side = 58;
        let a = PhotoAugment {
            shade: 0.999,
            ..PhotoAugment::NONE
        };
        let (mut seen, mut factors) = (0, Vec::new());
        for key in 0..20 {
            let Some(Perturbed {
                before: orig,
                after: q,
                changed,
                width: w,
                height: h,
                ..
            }) = perturbed(&a, side, 11, key)
            else {
                continue;
            };
            seen += 1;
            // A rectangle a sixth to a half of the width, a quarter to three quarters of
            // the height (rounded to whole pixels).
            assert_eq!(changed.len(), w * h, "key {key}");
            assert!((side / 6..=side / 2 + 1).contains(&w), "{w}");
            assert!((side / 4..=3 * side / 4 + 1).contains(&h), "{h}");
            // Darkened by one factor in [0.1, 0.6], the same in all three channels; the
            // structure under it kept (a factor, not a flat patch).
            let f = q[changed[0]] / orig[changed[0]];
            assert!((0.1..=0.6).contains(&f), "{f}");
            for c in 0..3 {
                let o = c * side * side;
                assert!(changed
                    .iter()
                    .all(|&i| (q[o + i] - f * orig[o + i]).abs() < 1e-5));
            }
            factors.push(f);
        }
        assert!(seen >= 18, "{seen}");
        // The factor is drawn per photo, not fixed.
        assert!(factors.iter().any(|&f| (f - factors[0]).abs() > 0.05));
    }

    #[test]
    fn a_blur_keeps_the_mean_and_softens_an_edge() {
        let k = gaussian_kernel(1.0);
        assert_eq!(k.len(), 5);
        assert!((k.iter().sum::<f32>() - 1.0).abs() < 1e-6 && k[2] > k[1] && k[1] > k[0]);
        assert_eq!(gaussian_kernel(0.0), vec![1.0]);
        let side = 16;
        // A vertical edge: left half 0, right half 1.
        let mut ch: Vec<f32> = (0..side * side)
            .map(|i| f32::from(u8::from(i % side >= 8)))
            .collect();
        let mean = ch.iter().sum::<f32>();
        blur(&mut ch, side, &k, &mut Vec::new());
        assert!((ch.iter().sum::<f32>() - mean).abs() < 1e-3);
        // The step is spread over a few pixels, each row alike, monotonic.
        let row = &ch[3 * side..4 * side];
        assert!(
            row[7] > 0.05 && row[7] < 0.5 && row[8] > 0.5 && row[8] < 0.95,
            "{row:?}"
        );
        assert!(row.windows(2).all(|w| w[0] <= w[1] + 1e-6));
        assert_eq!(&ch[..side], row);
    }

    #[test]
    fn pixel_noise_has_the_asked_deviation() {
        let side = 58;
        let a = PhotoAugment {
            noise: 0.02,
            ..PhotoAugment::NONE
        };
        let mut q = vec![0.5f32; 3 * side * side];
        perturb_photos(&mut q, side, 1, &a, &mut SampleRng::new(9), &mut Vec::new());
        let n = q.len() as f64;
        let mean = q.iter().map(|&v| v as f64).sum::<f64>() / n;
        let sd = (q.iter().map(|&v| (v as f64 - mean).powi(2)).sum::<f64>() / n).sqrt();
        assert!(
            (mean - 0.5).abs() < 0.002 && (sd - 0.02).abs() < 0.002,
            "{mean} {sd}"
        );
    }

    /// A bright centred square of side `half · 2` in a dark 58-pixel plane.
    fn square(side: usize, half: usize) -> Vec<f32> {
        let c = side / 2;
        (0..side * side)
            .map(|i| {
                let (x, y) = (i % side, i / side);
                (x.abs_diff(c) < half && y.abs_diff(c) < half) as u8 as f32
            })
            .collect()
    }

    fn centroid_x(ch: &[f32], side: usize) -> f64 {
        let (mut m, mut w) = (0.0, 0.0);
        for (i, &v) in ch.iter().enumerate() {
            m += (i % side) as f64 * v as f64;
            w += v as f64;
        }
        m / w
    }

    #[test]
    fn stepping_forward_magnifies_a_view_and_stepping_left_shifts_it_right() {
        let side = 58;
        let orig = square(side, 10);
        let area = |ch: &[f32]| ch.iter().map(|&v| v as f64).sum::<f64>();
        // 0.6 m forward at 3 m: magnified by 3 / 2.4 = 1.25, the area by 1.5625.
        let mut ch = orig.clone();
        View::displaced(0.6, 0.0, side, 0, 0).apply(&mut ch, side, &mut Vec::new());
        let ratio = area(&ch) / area(&orig);
        assert!((ratio - 1.5625).abs() < 0.08, "{ratio}");
        // Backward: smaller.
        let mut ch = orig.clone();
        View::displaced(-0.6, 0.0, side, 0, 0).apply(&mut ch, side, &mut Vec::new());
        assert!(area(&ch) / area(&orig) < 0.8);
        // 0.3 m to the left: the scene moves right by 0.3 · f / 3 = 5.0 px (f = 29 / tan 30°).
        let mut ch = orig.clone();
        View::displaced(0.0, 0.3, side, 0, 0).apply(&mut ch, side, &mut Vec::new());
        let moved = centroid_x(&ch, side) - centroid_x(&orig, side);
        assert!((moved - 5.02).abs() < 0.1, "{moved}");
    }

    #[test]
    fn one_displacement_moves_opposite_photos_of_a_ring_oppositely() {
        // Four photos 90° apart, each the same square: for any draw, the photo facing the
        // way the robot moved grows where the one facing back shrinks, and the two side
        // photos shift in opposite directions.
        let side = 58;
        let a = PhotoAugment {
            viewpoint_m: 0.5,
            ..PhotoAugment::NONE
        };
        let one = square(side, 10);
        let area = |ch: &[f32]| ch.iter().map(|&v| v as f64).sum::<f64>();
        let a0 = area(&one);
        let mut changed = 0;
        for key in 0..20 {
            let mut p: Vec<f32> = (0..12).flat_map(|_| one.clone()).collect();
            perturb_photos(
                &mut p,
                side,
                4,
                &a,
                &mut SampleRng::new(key),
                &mut Vec::new(),
            );
            let plane = |k: usize| &p[3 * k * side * side..(3 * k + 1) * side * side];
            let (g0, g2) = (area(plane(0)) - a0, area(plane(2)) - a0);
            assert!(g0 * g2 <= 1e-3, "key {key}: {g0} {g2}");
            let (s1, s3) = (
                centroid_x(plane(1), side) - 28.5,
                centroid_x(plane(3), side) - 28.5,
            );
            assert!(s1 * s3 <= 1e-3, "key {key}: {s1} {s3}");
            changed += (g0.abs() > 5.0) as usize;
        }
        assert!(changed > 10, "{changed} of 20 draws moved the robot");
    }
}
