//! A small linear-light RGB image that textures are painted on, and its conversion to the
//! mip chain the GPU samples; the byte encodings of light (sRGB for photos, the square root
//! for what the GPU stores).

use super::font;

/// A square image in linear RGB (0–1), `size × size`, row-major from the top-left.
#[derive(Debug, Clone, PartialEq)]
pub struct Texels {
    /// Side, in texels.
    pub size: usize,
    /// Linear RGB per texel.
    pub rgb: Vec<[f32; 3]>,
}

/// An sRGB byte (0–255) in linear light.
pub fn srgb_to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear light (clamped to 0–1) as an sRGB byte.
pub fn linear_to_srgb(c: f32) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

/// Linear light (clamped to 0–1) as the byte of its square root: the encoding of the GPU's
/// textures and render targets (like sRGB finer in the darks, but one square root to encode
/// and one product to decode, far cheaper than sRGB's powers in a CPU rasterizer).
pub fn linear_to_sqrt_byte(c: f32) -> u8 {
    (c.clamp(0.0, 1.0).sqrt() * 255.0 + 0.5) as u8
}

/// A square-root byte (see [`linear_to_sqrt_byte`]) in linear light.
pub fn sqrt_byte_to_linear(b: u8) -> f32 {
    let s = b as f32 / 255.0;
    s * s
}

/// An sRGB colour in linear light.
pub fn linear_rgb(c: [u8; 3]) -> [f32; 3] {
    [
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
    ]
}

impl Texels {
    /// An image filled with `rgb`.
    pub fn filled(size: usize, rgb: [f32; 3]) -> Texels {
        Texels {
            size,
            rgb: vec![rgb; size * size],
        }
    }

    /// An image whose texel at column `x`, row `y` (both as fractions 0–1 of the side, at the
    /// texel centre) is `f(u, v)`, anti-aliased with 2 × 2 samples per texel.
    pub fn paint(size: usize, f: impl Fn(f32, f32) -> [f32; 3]) -> Texels {
        let mut rgb = Vec::with_capacity(size * size);
        let inv = 1.0 / size as f32;
        for y in 0..size {
            for x in 0..size {
                let mut acc = [0.0f32; 3];
                for (dx, dy) in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)] {
                    let c = f((x as f32 + dx) * inv, (y as f32 + dy) * inv);
                    for k in 0..3 {
                        acc[k] += c[k] * 0.25;
                    }
                }
                rgb.push(acc);
            }
        }
        Texels { size, rgb }
    }

    /// Fills the rectangle of fractional corners `(u0, v0)`–`(u1, v1)` with `rgb`.
    pub fn rect(&mut self, u0: f32, v0: f32, u1: f32, v1: f32, rgb: [f32; 3]) {
        let s = self.size as f32;
        let x0 = (u0 * s).round().clamp(0.0, s) as usize;
        let x1 = (u1 * s).round().clamp(0.0, s) as usize;
        let y0 = (v0 * s).round().clamp(0.0, s) as usize;
        let y1 = (v1 * s).round().clamp(0.0, s) as usize;
        for y in y0..y1 {
            for x in x0..x1 {
                self.rgb[y * self.size + x] = rgb;
            }
        }
    }

    /// Writes `text` with its top-left at texel (`x0`, `y0`), each font pixel `px_w × px_h`
    /// texels, in `rgb`; what falls outside is dropped.
    pub fn text(
        &mut self,
        text: &str,
        x0: usize,
        y0: usize,
        px_w: usize,
        px_h: usize,
        rgb: [f32; 3],
    ) {
        for (i, c) in text.chars().enumerate() {
            for col in 0..font::GLYPH_W {
                for row in 0..font::GLYPH_H {
                    if !font::ink(c, col, row) {
                        continue;
                    }
                    for dy in 0..px_h {
                        for dx in 0..px_w {
                            let x = x0 + (i * font::ADVANCE + col) * px_w + dx;
                            let y = y0 + row * px_h + dy;
                            if x < self.size && y < self.size {
                                self.rgb[y * self.size + x] = rgb;
                            }
                        }
                    }
                }
            }
        }
    }

    /// Writes `text` centred in the band of rows `y0..y1`, as large as fits in
    /// `width_frac` of the side (font pixels at most `max_px` texels), with font pixels
    /// `aspect` times as tall as wide.
    #[allow(clippy::too_many_arguments)]
    pub fn text_centred(
        &mut self,
        text: &str,
        y0: usize,
        y1: usize,
        width_frac: f32,
        max_px: usize,
        aspect: f32,
        rgb: [f32; 3],
    ) {
        let w = font::text_width(text).max(1);
        let avail = (self.size as f32 * width_frac) as usize;
        let band = y1.saturating_sub(y0);
        let by_height = (band as f32 / (font::GLYPH_H as f32 * aspect)) as usize;
        let px = (avail / w).min(max_px).min(by_height).max(1);
        let px_h = ((px as f32 * aspect).round() as usize).max(1);
        let x0 = self.size.saturating_sub(w * px) / 2;
        let y = y0 + band.saturating_sub(font::GLYPH_H * px_h) / 2;
        self.text(text, x0, y, px, px_h, rgb);
    }

    /// The mip chain down to 1 × 1 (box filter in linear light), each level as RGBA8 bytes
    /// of the square root of linear light ([`linear_to_sqrt_byte`]).
    pub fn mips(&self) -> Vec<Vec<u8>> {
        let mut levels = Vec::new();
        let mut cur = self.clone();
        loop {
            levels.push(
                cur.rgb
                    .iter()
                    .flat_map(|c| {
                        [
                            linear_to_sqrt_byte(c[0]),
                            linear_to_sqrt_byte(c[1]),
                            linear_to_sqrt_byte(c[2]),
                            255,
                        ]
                    })
                    .collect(),
            );
            if cur.size == 1 {
                break;
            }
            let half = cur.size / 2;
            let mut rgb = Vec::with_capacity(half * half);
            for y in 0..half {
                for x in 0..half {
                    let mut acc = [0.0f32; 3];
                    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let c = cur.rgb[(2 * y + dy) * cur.size + 2 * x + dx];
                        for k in 0..3 {
                            acc[k] += c[k] * 0.25;
                        }
                    }
                    rgb.push(acc);
                }
            }
            cur = Texels { size: half, rgb };
        }
        levels
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_encodings_round_trip_and_mips_keep_the_mean() {
        for c in [0u8, 1, 17, 128, 200, 255] {
            assert_eq!(linear_to_srgb(srgb_to_linear(c)), c);
            assert_eq!(linear_to_sqrt_byte(sqrt_byte_to_linear(c)), c);
        }
        // Half of linear light is byte 180 (√0.5 · 255 = 180.3).
        assert_eq!(linear_to_sqrt_byte(0.5), 180);
        let mut t = Texels::filled(8, [0.0; 3]);
        t.rect(0.0, 0.0, 0.5, 1.0, [1.0; 3]);
        let mips = t.mips();
        assert_eq!(mips.len(), 4);
        assert_eq!(mips[3], vec![180, 180, 180, 255]);
    }
}
