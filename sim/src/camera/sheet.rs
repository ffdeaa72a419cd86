//! Pictures for people: one view as an RGB image, and contact sheets of many views upscaled
//! (nearest neighbour) with a label under each.

use super::texture::font;
use super::View;
use crate::geometry::{bounds, point_in_polygon};
use crate::Scene;

/// An RGB8 image, row-major from the top-left.
#[derive(Debug, Clone, PartialEq)]
pub struct RgbImage {
    /// Width, in pixels.
    pub width: u32,
    /// Height, in pixels.
    pub height: u32,
    /// Three bytes per pixel.
    pub pixels: Vec<u8>,
}

impl RgbImage {
    /// The image as PNG bytes.
    pub fn png(&self) -> Vec<u8> {
        let mut out = Vec::new();
        let enc = image::codecs::png::PngEncoder::new(&mut out);
        // Encoding into memory fails only on a size mismatch, which the fields rule out.
        let _ = image::ImageEncoder::write_image(
            enc,
            &self.pixels,
            self.width,
            self.height,
            image::ExtendedColorType::Rgb8,
        );
        out
    }

    /// Decodes a PNG (any colour type) into RGB8.
    pub fn from_png(bytes: &[u8]) -> Result<RgbImage, image::ImageError> {
        let img = image::load_from_memory_with_format(bytes, image::ImageFormat::Png)?.to_rgb8();
        Ok(RgbImage {
            width: img.width(),
            height: img.height(),
            pixels: img.into_raw(),
        })
    }
}

/// A labelled view for a contact sheet.
#[derive(Debug, Clone, PartialEq)]
pub struct SheetView {
    /// The pose.
    pub view: View,
    /// Caption under the tile.
    pub label: String,
}

/// Views for a contact sheet: `points` survey points spread over the survey order, four
/// headings each (east, north, west, south), captioned `P<index> <room> <heading>`; then
/// every room without a survey point seen from both ends of its longer axis, captioned
/// `<room> <heading>`.
pub fn sheet_views(scene: &Scene, points: usize) -> Vec<SheetView> {
    let all = scene.survey_points();
    let mut out = Vec::new();
    let n = points.min(all.len());
    for i in 0..n {
        let k = if n == 1 {
            0
        } else {
            (i * (all.len() - 1) + (n - 1) / 2) / (n - 1)
        };
        let p = &all[k];
        for deg in [0u32, 90, 180, 270] {
            out.push(SheetView {
                view: View {
                    x: p.at[0],
                    y: p.at[1],
                    yaw_rad: (deg as f32).to_radians(),
                },
                label: format!("P{} {} {deg}", p.index, p.room.as_deref().unwrap_or("-")),
            });
        }
    }
    for room in &scene.rooms {
        if all
            .iter()
            .any(|p| p.room.as_deref() == Some(room.name.as_str()))
        {
            continue;
        }
        let (lo, hi) = bounds(&room.polygon);
        let c = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
        let along_x = hi[0] - lo[0] >= hi[1] - lo[1];
        // 15 % of the way in from each end, looking at the other end.
        for (t, deg) in [(0.15f32, 0u32), (0.85, 180)] {
            let (at, deg) = if along_x {
                ([lo[0] + (hi[0] - lo[0]) * t, c[1]], deg)
            } else {
                ([c[0], lo[1] + (hi[1] - lo[1]) * t], deg + 90)
            };
            if !point_in_polygon(at, &room.polygon) {
                continue;
            }
            out.push(SheetView {
                view: View {
                    x: at[0],
                    y: at[1],
                    yaw_rad: (deg as f32).to_radians(),
                },
                label: format!("{} {deg}", room.name),
            });
        }
    }
    out
}

/// Height of the caption strip under each tile, in output pixels.
const CAPTION_PX: u32 = 16;

/// A grid of views (`pixels`: `size × size × 3` bytes each, view after view), `cols` per row,
/// each upscaled `scale` times, captioned.
pub fn contact_sheet(
    pixels: &[u8],
    size: u32,
    labels: &[String],
    cols: u32,
    scale: u32,
) -> RgbImage {
    let n = labels.len() as u32;
    let cols = cols.clamp(1, n.max(1));
    let rows = n.div_ceil(cols).max(1);
    let (tw, th) = (size * scale, size * scale + CAPTION_PX);
    let gap = 4;
    let width = cols * (tw + gap) + gap;
    let height = rows * (th + gap) + gap;
    let mut img = RgbImage {
        width,
        height,
        pixels: vec![24; (width * height * 3) as usize],
    };
    let per = (size * size * 3) as usize;
    for (k, label) in labels.iter().enumerate() {
        let k = k as u32;
        let (x0, y0) = (gap + (k % cols) * (tw + gap), gap + (k / cols) * (th + gap));
        let Some(view) = pixels.get(k as usize * per..(k as usize + 1) * per) else {
            break;
        };
        for y in 0..size * scale {
            for x in 0..size * scale {
                let s = (((y / scale) * size + x / scale) * 3) as usize;
                let d = (((y0 + y) * width + x0 + x) * 3) as usize;
                img.pixels[d..d + 3].copy_from_slice(&view[s..s + 3]);
            }
        }
        text(
            &mut img,
            label,
            x0 + 2,
            y0 + size * scale + 2,
            2,
            [230, 230, 230],
        );
    }
    img
}

/// Writes `s` at (`x0`, `y0`) with font pixels `px` wide, clipped to the image.
fn text(img: &mut RgbImage, s: &str, x0: u32, y0: u32, px: u32, rgb: [u8; 3]) {
    for (i, c) in s.chars().enumerate() {
        for col in 0..font::GLYPH_W as u32 {
            for row in 0..font::GLYPH_H as u32 {
                if !font::ink(c, col as usize, row as usize) {
                    continue;
                }
                for dy in 0..px {
                    for dx in 0..px {
                        let x = x0 + (i as u32 * font::ADVANCE as u32 + col) * px + dx;
                        let y = y0 + row * px + dy;
                        if x < img.width && y < img.height {
                            let d = ((y * img.width + x) * 3) as usize;
                            img.pixels[d..d + 3].copy_from_slice(&rgb);
                        }
                    }
                }
            }
        }
    }
}
