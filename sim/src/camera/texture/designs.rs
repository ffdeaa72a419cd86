//! Painted designs that are not tiling materials: locker fronts, bookshelves, vending
//! machines, whiteboards, notice boards, ceiling light panels, exit signs, room signs and
//! posters. Each is one texture layer; what makes a place recognizable.

use super::materials::{Lattice, LAYER_PX};
use super::texels::{linear_rgb, Texels};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const N: usize = LAYER_PX;

fn hex(c: u32) -> [f32; 3] {
    linear_rgb([(c >> 16) as u8, (c >> 8) as u8, c as u8])
}

fn scaled(c: [f32; 3], s: f32) -> [f32; 3] {
    [c[0] * s, c[1] * s, c[2] * s]
}

/// Bright poster and paper colours.
const PALETTE: [u32; 14] = [
    0xf4e409, 0xee4266, 0x3bceac, 0x0ead69, 0x540d6e, 0xffd23f, 0x1982c4, 0xff595e, 0xf1faee,
    0x264653, 0xe76f51, 0xffffff, 0x8ac926, 0x6a4c93,
];

fn pick(rng: &mut ChaCha8Rng) -> [f32; 3] {
    hex(PALETTE[rng.random_range(0..PALETTE.len())])
}

/// One locker door, full height, as a grey modulation to be tinted by the locker's colour:
/// gaps, vent slits top and bottom, a handle, a number plate.
pub fn locker_front() -> Texels {
    Texels::paint(N, |u, v| {
        let g = if !(0.035..=0.965).contains(&u) || !(0.01..=0.99).contains(&v) {
            0.2
        } else if (0.05..0.15).contains(&v) || (0.85..0.95).contains(&v) {
            if (0.25..0.75).contains(&u) && (v * 100.0).fract() < 0.45 {
                0.35
            } else {
                1.0
            }
        } else if (0.78..0.88).contains(&u) && (0.45..0.53).contains(&v) {
            0.3
        } else if (0.38..0.62).contains(&u) && (0.19..0.23).contains(&v) {
            1.5
        } else {
            1.0
        };
        [g, g, g]
    })
}

/// Bookshelf front: five shelves of books of random colours and heights, seeded.
pub fn bookshelf_front(seed: u64) -> Texels {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut t = Texels::filled(N, [0.02, 0.015, 0.01]);
    let board = hex(0x8b6b4a);
    let shelves = 5;
    for s in 0..shelves {
        let v0 = s as f32 / shelves as f32;
        let band = 1.0 / shelves as f32;
        t.rect(0.0, v0, 1.0, v0 + band * 0.08, board);
        let mut u = 0.02;
        while u < 0.98 {
            let w = rng.random_range(0.018..0.05);
            if rng.random_range(0.0..1.0) < 0.12 {
                u += w;
                continue;
            }
            let h = rng.random_range(0.55..0.9) * band * 0.92;
            let c = scaled(pick(&mut rng), rng.random_range(0.35..0.8));
            t.rect(u, v0 + band - h, (u + w).min(0.98), v0 + band, c);
            u += w + 0.003;
        }
    }
    t.rect(0.0, 0.0, 0.02, 1.0, board);
    t.rect(0.98, 0.0, 1.0, 1.0, board);
    t
}

/// Vending machine front in the machine's colour `body`: a lit window of products, a
/// button panel, the delivery slot.
pub fn vending_front(body: [f32; 3]) -> Texels {
    let mut rng = ChaCha8Rng::seed_from_u64(0x7e4d);
    let mut t = Texels::filled(N, body);
    t.rect(0.06, 0.05, 0.68, 0.64, [0.75, 0.78, 0.8]);
    for row in 0..5 {
        let v0 = 0.07 + row as f32 * 0.114;
        t.rect(0.07, v0 + 0.085, 0.67, v0 + 0.1, [0.3, 0.3, 0.32]);
        for col in 0..6 {
            let u0 = 0.085 + col as f32 * 0.097;
            let c = pick(&mut rng);
            t.rect(u0, v0 + 0.02, u0 + 0.065, v0 + 0.085, c);
        }
    }
    t.rect(0.74, 0.1, 0.94, 0.5, [0.08, 0.08, 0.09]);
    for k in 0..6 {
        let v0 = 0.13 + k as f32 * 0.06;
        t.rect(0.77, v0, 0.83, v0 + 0.035, [0.7, 0.7, 0.7]);
        t.rect(0.86, v0, 0.91, v0 + 0.035, [0.7, 0.7, 0.7]);
    }
    t.rect(0.1, 0.74, 0.62, 0.86, [0.03, 0.03, 0.03]);
    t
}

/// A whiteboard: aluminium frame, white surface with a few marker strokes, seeded.
pub fn whiteboard(seed: u64) -> Texels {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut t = Texels::filled(N, [0.45, 0.46, 0.48]);
    t.rect(0.025, 0.04, 0.975, 0.96, [0.82, 0.83, 0.84]);
    let inks = [hex(0x1f3a93), hex(0xc0392b), hex(0x222222), hex(0x1e8449)];
    for _ in 0..5 {
        let c = inks[rng.random_range(0..inks.len())];
        let (u0, v0): (f32, f32) = (rng.random_range(0.08..0.6), rng.random_range(0.1..0.85));
        let len: f32 = rng.random_range(0.1..0.35);
        let mut u = u0;
        while u < u0 + len {
            let v = v0 + 0.02 * (u * 60.0).sin();
            t.rect(u, v, u + 0.012, v + 0.02, c);
            u += 0.01;
        }
    }
    t
}

/// A notice board: cork with pinned papers, seeded.
pub fn noticeboard(seed: u64) -> Texels {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let grain = Lattice::new(&mut rng, 64);
    let cork = hex(0xa0703c);
    let mut t = Texels::paint(N, |u, v| scaled(cork, 1.0 + 0.2 * grain.at(u, v)));
    let frame = hex(0x6b4a2b);
    t.rect(0.0, 0.0, 1.0, 0.03, frame);
    t.rect(0.0, 0.97, 1.0, 1.0, frame);
    t.rect(0.0, 0.0, 0.02, 1.0, frame);
    t.rect(0.98, 0.0, 1.0, 1.0, frame);
    for _ in 0..rng.random_range(4..8) {
        let (w, h) = (rng.random_range(0.12..0.25), rng.random_range(0.15..0.32));
        let (u0, v0) = (
            rng.random_range(0.04..0.96 - w),
            rng.random_range(0.05..0.95 - h),
        );
        let paper = if rng.random_range(0.0..1.0) < 0.6 {
            [0.9, 0.9, 0.88]
        } else {
            scaled(pick(&mut rng), 0.9)
        };
        t.rect(u0, v0, u0 + w, v0 + h, paper);
        let mut v = v0 + 0.03;
        while v < v0 + h - 0.03 {
            t.rect(
                u0 + 0.02,
                v,
                u0 + w * rng.random_range(0.5..0.9),
                v + 0.008,
                [0.25, 0.25, 0.25],
            );
            v += 0.025;
        }
    }
    t
}

/// A recessed ceiling light panel (600 × 600 mm): white diffuser, grey frame.
pub fn light_panel() -> Texels {
    Texels::paint(N, |u, v| {
        let edge = u.min(v).min(1.0 - u).min(1.0 - v);
        let g = if edge < 0.06 { 0.35 } else { 1.0 };
        [g, g, g]
    })
}

/// An emergency exit sign (ISO 7010 green) on the top `aspect` fraction of the tile.
pub fn exit_sign(aspect: f32) -> Texels {
    let green = hex(0x00853f);
    let mut t = Texels::filled(N, green);
    let rows = ((aspect * N as f32) as usize).min(N);
    t.rect(0.0, 0.0, 1.0, 0.04 * aspect, [0.9; 3]);
    t.rect(0.0, aspect - 0.04 * aspect, 1.0, aspect, [0.9; 3]);
    t.text_centred(
        "EXIT >",
        rows / 6,
        rows - rows / 6,
        0.85,
        6,
        1.0,
        [1.0, 1.0, 1.0],
    );
    t
}

/// A room sign with `text` (the room number) on the top `aspect` fraction of the tile:
/// white letters on a dark blue plate.
pub fn room_sign(text: &str, aspect: f32) -> Texels {
    let plate = hex(0x233c5e);
    let mut t = Texels::filled(N, plate);
    let rows = ((aspect * N as f32) as usize).min(N);
    t.rect(0.0, 0.0, 1.0, 0.05 * aspect, [0.75; 3]);
    t.rect(0.0, aspect * 0.95, 1.0, aspect, [0.75; 3]);
    t.text_centred(
        text,
        rows / 8,
        rows - rows / 8,
        0.9,
        5,
        1.0,
        [1.0, 1.0, 1.0],
    );
    t
}

/// A poster of design `seed` with `title`, for a poster `aspect` = width / height.
pub fn poster(seed: u64, title: &str, aspect: f32) -> Texels {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_0f90_57e5);
    let bg = pick(&mut rng);
    let mut accent = pick(&mut rng);
    if accent == bg {
        accent = [1.0, 1.0, 1.0];
    }
    let ink = if bg.iter().sum::<f32>() > 1.2 {
        [0.03; 3]
    } else {
        [1.0; 3]
    };
    // Font pixels about square on the poster: rows are `1/aspect` times as long as columns.
    let glyph_aspect = aspect.clamp(0.3, 3.0);
    let layout = rng.random_range(0..4);
    let mut t;
    match layout {
        0 => {
            // Event: a big disc, title on top, lines of text below.
            let (cu, cv, r) = (
                rng.random_range(0.35..0.65),
                rng.random_range(0.4..0.6),
                rng.random_range(0.2..0.32),
            );
            let disc = Texels::paint(N, |u, v| {
                let d = ((u - cu).powi(2) + ((v - cv) / glyph_aspect).powi(2)).sqrt();
                if d < r {
                    accent
                } else {
                    bg
                }
            });
            t = disc;
            t.text_centred(title, 4, 28, 0.9, 4, 1.0 / glyph_aspect, ink);
            for k in 0..3 {
                let v = 0.8 + k as f32 * 0.05;
                t.rect(0.15, v, 0.85 - 0.1 * k as f32, v + 0.02, ink);
            }
        }
        1 => {
            // Photo: a landscape picture with a sun, title below.
            let sky = pick(&mut rng);
            let ground = scaled(pick(&mut rng), 0.6);
            let horizon = rng.random_range(0.4..0.55);
            let sun = (rng.random_range(0.2..0.8), rng.random_range(0.12..0.3));
            let photo = Texels::paint(N, |u, v| {
                if !(0.08..0.92).contains(&u) || !(0.06..0.68).contains(&v) {
                    return [0.95, 0.95, 0.93];
                }
                let hill = horizon + 0.06 * (u * 9.0 + sun.0 * 5.0).sin();
                if v > hill {
                    ground
                } else if (u - sun.0).powi(2) + ((v - sun.1) / glyph_aspect).powi(2) < 0.006 {
                    [1.0, 0.9, 0.4]
                } else {
                    sky
                }
            });
            t = photo;
            t.text_centred(title, 92, 118, 0.9, 4, 1.0 / glyph_aspect, [0.05; 3]);
        }
        2 => {
            // Stripes: bands of two colours, title in a white box.
            let w = rng.random_range(0.08..0.2);
            t = Texels::paint(N, |u, v| {
                if ((u + v * 0.6) / w).floor() as i32 % 2 == 0 {
                    bg
                } else {
                    accent
                }
            });
            t.rect(0.06, 0.36, 0.94, 0.62, [0.97; 3]);
            t.text_centred(title, 48, 78, 0.84, 4, 1.0 / glyph_aspect, [0.05; 3]);
        }
        _ => {
            // Notice: white paper, coloured heading and title, text lines, a logo.
            t = Texels::filled(N, [0.92, 0.92, 0.9]);
            t.rect(0.0, 0.0, 1.0, 0.2, accent);
            let head_ink = if accent.iter().sum::<f32>() > 1.2 {
                [0.03; 3]
            } else {
                [1.0; 3]
            };
            t.text_centred(title, 3, 24, 0.9, 4, 1.0 / glyph_aspect, head_ink);
            let mut v = 0.27;
            while v < 0.86 {
                t.rect(0.1, v, rng.random_range(0.55..0.9), v + 0.018, [0.3; 3]);
                v += 0.05;
            }
            t.rect(0.72, 0.86, 0.9, 0.96, bg);
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn posters_differ_by_design_and_are_deterministic() {
        let a = poster(1, "OPEN DAY", 0.7);
        assert_eq!(a, poster(1, "OPEN DAY", 0.7));
        assert_ne!(a, poster(2, "OPEN DAY", 0.7));
        assert_ne!(room_sign("C104", 0.5), room_sign("C105", 0.5));
    }
}
