//! The box filter on the CPU: each `s × s` block of a supersampled view (RGBA8, square roots
//! of linear light) averaged in linear light and encoded to sRGB RGB8. Used when the adapter is itself the CPU
//! (lavapipe, llvmpipe), whose compute shaders do this several times slower.

use super::texture::texels::{linear_to_srgb, sqrt_byte_to_linear};
use std::sync::OnceLock;

/// Square-root byte to linear light in 0–65535.
fn decode() -> &'static [u32; 256] {
    static T: OnceLock<[u32; 256]> = OnceLock::new();
    T.get_or_init(|| {
        std::array::from_fn(|c| (sqrt_byte_to_linear(c as u8) * 65535.0).round() as u32)
    })
}

/// Linear light in 0–65535 to sRGB byte.
fn encode() -> &'static [u8] {
    static T: OnceLock<Vec<u8>> = OnceLock::new();
    T.get_or_init(|| {
        (0..65536u32)
            .map(|l| linear_to_srgb(l as f32 / 65535.0))
            .collect()
    })
}

/// The filter's table from linear light in 0–65535 to sRGB bytes, 65536 entries.
pub fn encode_table() -> &'static [u8] {
    encode()
}

/// The layout of views in a supersampled atlas.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AtlasLayout {
    /// Bytes from one atlas row to the next.
    pub row_bytes: usize,
    /// Views per atlas row.
    pub cols: u32,
    /// Output side of a view, in pixels.
    pub size: u32,
    /// Supersampling factor.
    pub ss: u32,
}

/// Filters views `0..n` of `atlas` (RGBA8 square-root bytes) into sRGB RGB8, view after
/// view, on up to `threads` threads (the result does not depend on how many).
pub fn box_filter(atlas: &[u8], layout: AtlasLayout, n: u32, threads: usize) -> Vec<u8> {
    let per_view = (layout.size * layout.size * 3) as usize;
    let mut out = vec![0u8; per_view * n as usize];
    let threads = threads.clamp(1, (n as usize).max(1));
    let per_thread = (n as usize).div_ceil(threads);
    let filter_part = |t: usize, part: &mut [u8]| {
        for (k, view) in part.chunks_mut(per_view).enumerate() {
            filter_view(atlas, layout, (t * per_thread + k) as u32, view);
        }
    };
    if threads == 1 {
        filter_part(0, &mut out);
        return out;
    }
    std::thread::scope(|scope| {
        for (t, part) in out.chunks_mut(per_thread * per_view).enumerate() {
            scope.spawn(move || filter_part(t, part));
        }
    });
    out
}

fn filter_view(atlas: &[u8], l: AtlasLayout, view: u32, out: &mut [u8]) {
    // A constant factor lets the compiler unroll the block and divide by multiplying.
    match l.ss {
        1 => filter_view_ss::<1>(atlas, l, view, out),
        2 => filter_view_ss::<2>(atlas, l, view, out),
        3 => filter_view_ss::<3>(atlas, l, view, out),
        4 => filter_view_ss::<4>(atlas, l, view, out),
        _ => filter_view_any(atlas, l, view, out),
    }
}

fn filter_view_ss<const S: usize>(atlas: &[u8], l: AtlasLayout, view: u32, out: &mut [u8]) {
    let (dec, enc) = (decode(), encode());
    let size = l.size as usize;
    let tile = size * S;
    let x0 = (view % l.cols) as usize * tile;
    let y0 = (view / l.cols) as usize * tile;
    let count = (S * S) as u32;
    for (y, out_row) in out.chunks_exact_mut(size * 3).enumerate() {
        let rows: [&[u8]; S] = std::array::from_fn(|j| {
            let at = (y0 + y * S + j) * l.row_bytes + x0 * 4;
            &atlas[at..at + tile * 4]
        });
        for (x, o) in out_row.chunks_exact_mut(3).enumerate() {
            let mut acc = [0u32; 3];
            for row in &rows {
                for p in row[x * S * 4..(x + 1) * S * 4].chunks_exact(4) {
                    acc[0] += dec[p[0] as usize];
                    acc[1] += dec[p[1] as usize];
                    acc[2] += dec[p[2] as usize];
                }
            }
            for k in 0..3 {
                o[k] = enc[((acc[k] + count / 2) / count) as usize];
            }
        }
    }
}

fn filter_view_any(atlas: &[u8], l: AtlasLayout, view: u32, out: &mut [u8]) {
    let (dec, enc) = (decode(), encode());
    let tile = (l.size * l.ss) as usize;
    let x0 = (view % l.cols) as usize * tile;
    let y0 = (view / l.cols) as usize * tile;
    let ss = l.ss as usize;
    let count = (ss * ss) as u32;
    for y in 0..l.size as usize {
        for x in 0..l.size as usize {
            let mut acc = [0u32; 3];
            for j in 0..ss {
                let row = (y0 + y * ss + j) * l.row_bytes + (x0 + x * ss) * 4;
                for i in 0..ss {
                    let p = row + i * 4;
                    acc[0] += dec[atlas[p] as usize];
                    acc[1] += dec[atlas[p + 1] as usize];
                    acc[2] += dec[atlas[p + 2] as usize];
                }
            }
            let o = (y * l.size as usize + x) * 3;
            for k in 0..3 {
                out[o + k] = enc[((acc[k] + count / 2) / count) as usize];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_filter_averages_in_linear_light_whatever_the_thread_count() {
        // Two views of 2 × 2 output pixels, supersampled 2×, side by side in a padded atlas.
        let layout = AtlasLayout {
            row_bytes: 4 * 8 + 12,
            cols: 2,
            size: 2,
            ss: 2,
        };
        let mut atlas = vec![0u8; layout.row_bytes * 4];
        for y in 0..4 {
            for x in 0..8 {
                let p = y * layout.row_bytes + x * 4;
                let v = if (x + y) % 2 == 0 { 255 } else { 0 };
                atlas[p..p + 4].copy_from_slice(&[v, (x * 30) as u8, 128, 255]);
            }
        }
        let one = box_filter(&atlas, layout, 2, 1);
        assert_eq!(one, box_filter(&atlas, layout, 2, 3));
        // The unrolled filter and the general one agree.
        let mut general = vec![0u8; one.len() / 2];
        filter_view_any(&atlas, layout, 1, &mut general);
        assert_eq!(general, one[one.len() / 2..]);
        // Half white, half black in linear light: 0.5, which is sRGB 188.
        assert_eq!(one[0], 188);
        // Byte 128 is linear (128/255)² = 0.252, which is sRGB 137.
        assert_eq!(one[2], 137);
        let g = (sqrt_byte_to_linear(0) + sqrt_byte_to_linear(30)) as f64 / 2.0;
        assert_eq!(one[1], linear_to_srgb(g as f32));
        assert_eq!(one.len(), 2 * 2 * 2 * 3);
    }
}
