//! Procedural material textures: brick, plaster, tiles, carpet, wood, glass, metal, concrete,
//! linoleum. Each is a seamless tile covering [`REPEATS`] pattern repeats (bricks, tiles,
//! planks) each way, tinted by the material's colour, seeded from the material's name.

use super::texels::{linear_rgb, Texels};
use crate::scene::{parse_hex_color, Appearance, Texture};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Side of every texture layer, in texels.
pub const LAYER_PX: usize = 128;
/// Pattern repeats across one texture tile, each way.
pub const REPEATS: f32 = 4.0;

/// A stable 64-bit hash of a name (FNV-1a): the seed of its texture.
pub fn name_seed(name: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Seamless value noise on a `period × period` lattice of seeded random values.
pub struct Lattice {
    period: usize,
    values: Vec<f32>,
}

impl Lattice {
    /// A lattice of `period × period` values uniform in [−1, 1) drawn from `rng`.
    pub fn new(rng: &mut ChaCha8Rng, period: usize) -> Lattice {
        let values = (0..period * period)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect();
        Lattice { period, values }
    }

    /// Smoothly interpolated value at `(u, v)`, the tile being [0, 1)², wrapping.
    pub fn at(&self, u: f32, v: f32) -> f32 {
        let p = self.period as f32;
        let (x, y) = (u.rem_euclid(1.0) * p, v.rem_euclid(1.0) * p);
        let (x0, y0) = (
            x.floor() as usize % self.period,
            y.floor() as usize % self.period,
        );
        let (x1, y1) = ((x0 + 1) % self.period, (y0 + 1) % self.period);
        let s = |t: f32| t * t * (3.0 - 2.0 * t);
        let (fx, fy) = (s(x.fract()), s(y.fract()));
        let g = |i: usize, j: usize| self.values[j * self.period + i];
        let a = g(x0, y0) + (g(x1, y0) - g(x0, y0)) * fx;
        let b = g(x0, y1) + (g(x1, y1) - g(x0, y1)) * fx;
        a + (b - a) * fy
    }
}

/// Fractal noise: octaves of seamless value noise, periods doubling from `base_period`.
pub struct Fbm {
    octaves: Vec<Lattice>,
}

impl Fbm {
    /// `n` octaves from period `base_period`.
    pub fn new(rng: &mut ChaCha8Rng, base_period: usize, n: usize) -> Fbm {
        Fbm {
            octaves: (0..n)
                .map(|i| Lattice::new(rng, base_period << i))
                .collect(),
        }
    }

    /// Value at `(u, v)`, roughly in [−1, 1].
    pub fn at(&self, u: f32, v: f32) -> f32 {
        let mut sum = 0.0;
        let mut amp = 0.5;
        for o in &self.octaves {
            sum += o.at(u, v) * amp;
            amp *= 0.5;
        }
        sum * 1.0 / (1.0 - amp * 2.0).max(0.5)
    }
}

fn mul(c: [f32; 3], s: f32) -> [f32; 3] {
    [c[0] * s, c[1] * s, c[2] * s]
}

fn mix(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

/// Distance of `x` (in cell units) from the nearest integer, in cell units.
fn line_dist(x: f32) -> f32 {
    (x - x.round()).abs()
}

/// The texture tile of a material named `name` with look `app`.
pub fn material_texels(name: &str, app: &Appearance) -> Texels {
    let base = linear_rgb(parse_hex_color(&app.color).unwrap_or([187, 187, 187]));
    let mut rng = ChaCha8Rng::seed_from_u64(name_seed(name));
    let n = REPEATS;
    match app.texture {
        Texture::Plain => {
            let f = Fbm::new(&mut rng, 4, 2);
            Texels::paint(LAYER_PX, |u, v| mul(base, 1.0 + 0.02 * f.at(u, v)))
        }
        Texture::Plaster => {
            let f = Fbm::new(&mut rng, 4, 4);
            let fine = Lattice::new(&mut rng, 64);
            Texels::paint(LAYER_PX, |u, v| {
                mul(base, 1.0 + 0.05 * f.at(u, v) + 0.025 * fine.at(u, v))
            })
        }
        Texture::Concrete => {
            let f = Fbm::new(&mut rng, 4, 5);
            let fine = Lattice::new(&mut rng, 128);
            Texels::paint(LAYER_PX, |u, v| {
                let joint = line_dist(u * n / 2.0).min(line_dist(v * n));
                let hole = {
                    let (cu, cv) = ((u * n).fract() - 0.5, (v * n).fract() - 0.5);
                    cu * cu + cv * cv < 0.0025
                };
                let mut s = 1.0 + 0.09 * f.at(u, v) + 0.05 * fine.at(u, v);
                if joint < 0.008 {
                    s *= 0.72;
                }
                if hole {
                    s *= 0.5;
                }
                mul(base, s)
            })
        }
        Texture::Brick => {
            // A brick 215 × 65 mm with 10 mm joints (BS EN 771-1 work size): 3.3 courses per
            // brick length; a tile has REPEATS lengths and 13 courses.
            let rows = 13.0;
            let tones: Vec<f32> = (0..(rows as usize * 8))
                .map(|_| rng.random_range(0.78..1.18))
                .collect();
            let f = Fbm::new(&mut rng, 8, 3);
            let fine = Lattice::new(&mut rng, 128);
            let mortar = linear_rgb([196, 191, 181]);
            Texels::paint(LAYER_PX, |u, v| {
                let row = (v * rows).floor();
                let shift = if row as i32 % 2 == 1 { 0.5 } else { 0.0 };
                let col = (u * n + shift).floor();
                let in_row = (v * rows).fract();
                let in_col = (u * n + shift).fract();
                let joint_v = 0.135; // 10 mm of a 75 mm course
                let joint_u = 0.044; // 10 mm of a 225 mm brick
                if in_row < joint_v || in_col < joint_u {
                    return mul(mortar, 1.0 + 0.05 * fine.at(u, v));
                }
                let k = ((row as usize) * 8 + (col as usize % 8)) % tones.len();
                mul(
                    base,
                    tones[k] * (1.0 + 0.08 * f.at(u, v) + 0.06 * fine.at(u, v)),
                )
            })
        }
        Texture::Tiles => {
            let tones: Vec<f32> = (0..16).map(|_| rng.random_range(0.93..1.07)).collect();
            let fine = Lattice::new(&mut rng, 64);
            let grout = mul(base, 0.55);
            Texels::paint(LAYER_PX, |u, v| {
                if line_dist(u * n) < 0.03 || line_dist(v * n) < 0.03 {
                    return grout;
                }
                let k = ((v * n) as usize % 4) * 4 + (u * n) as usize % 4;
                mul(base, tones[k] * (1.0 + 0.02 * fine.at(u, v)))
            })
        }
        Texture::Carpet => {
            let f = Fbm::new(&mut rng, 4, 3);
            let fine = Lattice::new(&mut rng, 128);
            let fleck = Lattice::new(&mut rng, 64);
            Texels::paint(LAYER_PX, |u, v| {
                let mut c = mul(base, 1.0 + 0.08 * f.at(u, v) + 0.18 * fine.at(u, v));
                if fleck.at(u, v) > 0.8 {
                    c = mul(c, 1.35);
                }
                c
            })
        }
        Texture::Linoleum => {
            let f = Fbm::new(&mut rng, 2, 4);
            let fleck = Lattice::new(&mut rng, 128);
            Texels::paint(LAYER_PX, |u, v| {
                let mut c = mul(base, 1.0 + 0.06 * f.at(u, v));
                let k = fleck.at(u, v);
                if k > 0.85 {
                    c = mul(c, 0.7);
                } else if k < -0.88 {
                    c = mul(c, 1.25);
                }
                c
            })
        }
        Texture::Wood => {
            // Planks one pattern wide along u, staggered end joints.
            let tones: Vec<f32> = (0..8).map(|_| rng.random_range(0.82..1.15)).collect();
            let offsets: Vec<f32> = (0..8).map(|_| rng.random_range(0.0..1.0)).collect();
            let warp = Fbm::new(&mut rng, 4, 3);
            let fine = Lattice::new(&mut rng, 128);
            Texels::paint(LAYER_PX, |u, v| {
                let plank = (v * n).floor() as usize % 4;
                let in_plank = (v * n).fract();
                let along = (u + offsets[plank]).rem_euclid(1.0);
                if in_plank < 0.03 || along < 0.006 {
                    return mul(base, 0.55);
                }
                let grain = ((v * n * 9.0 + warp.at(u, v) * 3.0 + plank as f32)
                    * std::f32::consts::TAU)
                    .sin();
                mul(
                    base,
                    tones[plank + 4 * (along > 0.5) as usize % 8]
                        * (1.0 + 0.08 * grain + 0.04 * fine.at(u, v)),
                )
            })
        }
        Texture::Glass => {
            let f = Fbm::new(&mut rng, 2, 2);
            Texels::paint(LAYER_PX, |u, v| mul(base, 1.0 + 0.03 * f.at(u, v)))
        }
        Texture::Metal => {
            let streak = Fbm::new(&mut rng, 2, 3);
            let fine = Lattice::new(&mut rng, 128);
            Texels::paint(LAYER_PX, |u, v| {
                // Brushed along u: noise stretched 32× along the brushing.
                let s = 1.0 + 0.05 * streak.at(u / 32.0, v) + 0.04 * fine.at(u / 16.0, v);
                mix(mul(base, s), mul(base, 1.1), 0.1 * (1.0 - v))
            })
        }
    }
}

/// The texture coordinate per metre of a material: one tile is `REPEATS × pattern_m`.
pub fn uv_per_m(app: &Appearance) -> f32 {
    1.0 / (REPEATS * app.pattern_m.max(0.01))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn look(texture: Texture) -> Appearance {
        Appearance {
            texture,
            color: "#a0522d".into(),
            pattern_m: 0.25,
        }
    }

    #[test]
    fn every_texture_is_seeded_by_name_and_patterned_ones_vary() {
        for t in [
            Texture::Plain,
            Texture::Plaster,
            Texture::Concrete,
            Texture::Brick,
            Texture::Tiles,
            Texture::Carpet,
            Texture::Linoleum,
            Texture::Wood,
            Texture::Glass,
            Texture::Metal,
        ] {
            let a = material_texels("m", &look(t));
            assert_eq!(a, material_texels("m", &look(t)), "{t:?} not deterministic");
            let lum: Vec<f32> = a.rgb.iter().map(|c| c[0] + c[1] + c[2]).collect();
            let mean = lum.iter().sum::<f32>() / lum.len() as f32;
            let sd =
                (lum.iter().map(|l| (l - mean).powi(2)).sum::<f32>() / lum.len() as f32).sqrt();
            let min_sd = match t {
                Texture::Plain | Texture::Glass => 0.0,
                _ => 0.01 * mean,
            };
            assert!(sd >= min_sd, "{t:?}: sd {sd} mean {mean}");
        }
        let brick = material_texels("wall-brick", &look(Texture::Brick));
        assert_ne!(brick, material_texels("other-brick", &look(Texture::Brick)));
    }
}
