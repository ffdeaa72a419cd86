//! Colours of figures: a categorical palette, room fills, and scene colours.

use plotters::style::RGBColor;
use wivi_sim::scene::{parse_hex_color, RoomKind};

/// Ten well-separated colours for categories (Tableau 10, Tableau Software, 2016).
pub const CATEGORY: [RGBColor; 10] = [
    RGBColor(0x4e, 0x79, 0xa7),
    RGBColor(0xf2, 0x8e, 0x2b),
    RGBColor(0xe1, 0x57, 0x59),
    RGBColor(0x76, 0xb7, 0xb2),
    RGBColor(0x59, 0xa1, 0x4f),
    RGBColor(0xed, 0xc9, 0x48),
    RGBColor(0xb0, 0x7a, 0xa1),
    RGBColor(0xff, 0x9d, 0xa7),
    RGBColor(0x9c, 0x75, 0x5f),
    RGBColor(0xba, 0xb0, 0xac),
];

/// Category colour `i` (the palette repeats after ten).
pub fn category(i: usize) -> RGBColor {
    CATEGORY[i % CATEGORY.len()]
}

/// A scene colour `#rrggbb`, or mid grey when malformed.
pub fn hex(text: &str) -> RGBColor {
    let [r, g, b] = parse_hex_color(text).unwrap_or([0x99, 0x99, 0x99]);
    RGBColor(r, g, b)
}

/// `c` mixed with white: `t` = 0 gives `c`, 1 gives white.
pub fn lighten(c: RGBColor, t: f64) -> RGBColor {
    let m = |v: u8| (v as f64 + (255.0 - v as f64) * t).round() as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

/// `c` mixed with black: `t` = 0 gives `c`, 1 gives black.
pub fn darken(c: RGBColor, t: f64) -> RGBColor {
    let m = |v: u8| (v as f64 * (1.0 - t)).round() as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

/// Pale fill of a room on a floor plan, by what it is used for.
pub fn room_fill(kind: RoomKind) -> RGBColor {
    match kind {
        RoomKind::Hall => RGBColor(0xfb, 0xe8, 0xc8),
        RoomKind::Corridor => RGBColor(0xee, 0xee, 0xea),
        RoomKind::Classroom => RGBColor(0xfd, 0xfa, 0xe6),
        RoomKind::Office => RGBColor(0xe6, 0xef, 0xf8),
        RoomKind::Toilet => RGBColor(0xe4, 0xf4, 0xf4),
        RoomKind::Stairwell => RGBColor(0xe2, 0xdf, 0xdc),
        RoomKind::Cafeteria => RGBColor(0xfc, 0xe2, 0xd4),
        RoomKind::Study => RGBColor(0xe6, 0xf3, 0xe2),
        RoomKind::Lab => RGBColor(0xf1, 0xe6, 0xf3),
        RoomKind::Storage => RGBColor(0xea, 0xe6, 0xe0),
    }
}

/// Viridis at tenths (van der Walt and Smith, matplotlib 2.0, 2015): perceptually uniform,
/// readable in grey and by the colour-blind; dark purple for 0, yellow for 1.
const VIRIDIS: [(u8, u8, u8); 11] = [
    (0x44, 0x01, 0x54),
    (0x48, 0x24, 0x75),
    (0x41, 0x44, 0x87),
    (0x35, 0x5f, 0x8d),
    (0x2a, 0x78, 0x8e),
    (0x21, 0x91, 0x8c),
    (0x22, 0xa8, 0x84),
    (0x44, 0xbf, 0x70),
    (0x7a, 0xd1, 0x51),
    (0xbd, 0xdf, 0x26),
    (0xfd, 0xe7, 0x25),
];

/// The viridis colour of `t` in [0, 1] (clamped), linear between its tenths.
pub fn viridis(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + (q as f64 - p as f64) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Colour of a method in every figure: the main four and double layer always the same.
pub fn method_color(name: &str, fallback: usize) -> RGBColor {
    match name {
        "wifi" => category(0),
        "visual" => category(1),
        "first_layer" => category(4),
        "double_layer" => RGBColor(0xc0, 0x10, 0x10),
        _ => OTHER_COLORS[fallback % OTHER_COLORS.len()],
    }
}

/// Colours of the other methods, none of them the main four's: the rest of Tableau 10 but
/// its red (too near double layer's), then four from ColorBrewer's Dark2 (Brewer, 2002).
const OTHER_COLORS: [RGBColor; 10] = [
    CATEGORY[3],
    CATEGORY[6],
    CATEGORY[8],
    CATEGORY[5],
    CATEGORY[9],
    CATEGORY[7],
    RGBColor(0x1b, 0x9e, 0x77),
    RGBColor(0x75, 0x70, 0xb3),
    RGBColor(0x66, 0x66, 0x66),
    RGBColor(0xa6, 0x76, 0x1d),
];
