//! The floor plan as SVG for the HTML report's maps: rooms, furniture, walls coloured by
//! material, glazing, door leaves (with the swing arc when open) and room names, as
//! [`crate::plot::floor`] draws them in the PNG figures. Coordinates are metres with y
//! negated (SVG's y points down, the scene's up), to two decimals.

use crate::plot::floor::{wall_marks, WallMark};
use crate::plot::palette::{darken, hex, lighten, room_fill};
use crate::plot::{FloorPlan, FloorStyle};
use plotters::style::RGBColor;
use std::fmt::Write;
use wivi_sim::world::Element;
use wivi_sim::{Scene, World};

/// A colour as CSS `#rrggbb`.
pub fn css(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// `points` as an SVG `points` attribute, y negated.
fn points(pts: impl IntoIterator<Item = [f32; 2]>) -> String {
    let mut s = String::new();
    for p in pts {
        let _ = write!(s, "{:.2},{:.2} ", p[0], -p[1]);
    }
    s.pop();
    s
}

/// The building of `scene` as two SVG groups for a `<defs>` block: `<g id="ID">` (rooms,
/// furniture, walls, doors) and `<g id="ID-labels">` (room names), to be drawn with `<use>`.
pub fn floor_groups(scene: &Scene, id: &str) -> String {
    let world = World::new(scene);
    let plan = FloorPlan::new(scene, &world, FloorStyle::default());
    let mut s = format!("<g id=\"{id}\">");
    let _ = write!(
        s,
        "<polygon points=\"{}\" fill=\"#f7f7f5\"/>",
        points(scene.outline.iter().copied())
    );
    for r in &scene.rooms {
        let _ = write!(
            s,
            "<polygon points=\"{}\" fill=\"{}\"/>",
            points(r.polygon.iter().copied()),
            css(room_fill(r.kind))
        );
    }
    for solid in world.solids() {
        if !matches!(solid.element, Element::Furniture { .. }) {
            continue;
        }
        let fill = world
            .materials()
            .get(solid.material)
            .map_or(RGBColor(0xcc, 0xcc, 0xcc), |(_, m)| {
                hex(&m.appearance.color)
            });
        let _ = write!(
            s,
            "<polygon points=\"{}\" fill=\"{}\" stroke=\"{}\" stroke-width=\"0.04\"/>",
            points(solid.shape.footprint()),
            css(lighten(fill, 0.25)),
            css(darken(fill, 0.45))
        );
    }
    let line = |s: &mut String, a: [f32; 2], b: [f32; 2], color: &str, width: f32| {
        let _ = write!(
            s,
            "<line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"{color}\" stroke-width=\"{width}\"/>",
            a[0], -a[1], b[0], -b[1]
        );
    };
    for (material, mark) in wall_marks(&world) {
        let color = css(plan.material_color(material));
        match mark {
            WallMark::Wall(footprint) => {
                let _ = write!(
                    s,
                    "<polygon points=\"{}\" fill=\"{color}\"/>",
                    points(footprint)
                );
            }
            WallMark::Glazing(a, b) => line(&mut s, a, b, &color, 0.16),
            WallMark::Door {
                leaf: (a, b),
                swing,
            } => {
                line(&mut s, a, b, &color, 0.12);
                if let Some(arc) = swing {
                    let _ = write!(
                        s,
                        "<polyline points=\"{}\" fill=\"none\" stroke=\"#888888\" stroke-width=\"0.04\"/>",
                        points(arc)
                    );
                }
            }
        }
    }
    let _ = write!(
        s,
        "</g><g id=\"{id}-labels\" font-size=\"0.55\" text-anchor=\"middle\" fill=\"#333333\">"
    );
    for r in &scene.rooms {
        let (lo, hi) = wivi_sim::geometry::bounds(&r.polygon);
        let _ = write!(
            s,
            "<text x=\"{:.2}\" y=\"{:.2}\" dy=\"0.2\">{}</text>",
            0.5 * (lo[0] + hi[0]),
            -0.5 * (lo[1] + hi[1]),
            escape(&r.name)
        );
    }
    s.push_str("</g>");
    s
}

/// `text` with the characters that HTML and SVG give a meaning escaped.
pub fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&#39;"),
            c => s.push(c),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_negate_y_and_round_to_centimetres() {
        assert_eq!(points([[1.0, 2.0], [3.456, -4.0]]), "1.00,-2.00 3.46,4.00");
    }

    #[test]
    fn markup_characters_are_escaped() {
        assert_eq!(escape("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
    }
}
