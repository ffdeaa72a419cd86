//! People as simple figures: legs, a torso, arms, a neck and a head with hair, in their
//! clothing colours.

use super::builder::{Look, MeshBuilder, Pass};
use super::shapes::{add_ellipsoid, add_prism, Face, UprightBox, Uv};
use crate::camera::conditions::Person;
use crate::camera::texture::texels::linear_rgb;
use crate::scene::parse_hex_color;

/// Shoulder breadth of an adult, in metres (about 0.40 m; ISO 7250-1 body measures, adult
/// means).
const SHOULDER_M: f32 = 0.4;

/// Adds the figure of `p`, lit as anything else in its room; `white` is the white layer.
pub fn add_person(b: &mut MeshBuilder, p: &Person, white: u32) {
    let colour = |hex: &str, fallback: [u8; 3]| {
        Look::layer(white).tinted(linear_rgb(parse_hex_color(hex).unwrap_or(fallback)))
    };
    let (shirt, trousers) = (
        colour(&p.shirt, [0x3a, 0x5f, 0x9a]),
        colour(&p.trousers, [0x2b, 0x2b, 0x33]),
    );
    let (skin, hair) = (
        colour(&p.skin, [0xd7, 0xa9, 0x8a]),
        colour(&p.hair, [0x3b, 0x2a, 0x1e]),
    );
    let h = p.height_m;
    let yaw = p.facing_deg.to_radians();
    let (s, c) = yaw.sin_cos();
    // Local frame: x forward, y to the left.
    let at = |x: f32, y: f32| [p.at[0] + x * c - y * s, p.at[1] + x * s + y * c];
    let limb =
        |b: &mut MeshBuilder, x: f32, y: f32, half: [f32; 2], z0: f32, z1: f32, look: &Look| {
            let bx = UprightBox {
                centre: at(x, y),
                yaw_rad: yaw,
                half_m: half,
                z0_m: z0,
                z1_m: z1,
            };
            bx.add(
                b,
                Pass::Opaque,
                &[
                    Face::PosX,
                    Face::NegX,
                    Face::PosY,
                    Face::NegY,
                    Face::Top,
                    Face::Bottom,
                ],
                10.0,
                |_| (*look, Uv::World(1.0)),
            );
        };
    let hip = 0.47 * h;
    let shoulder = 0.82 * h;
    let half_w = SHOULDER_M / 2.0;
    for y in [-0.1, 0.1] {
        limb(b, 0.0, y, [0.07, 0.065], 0.0, hip, &trousers);
    }
    limb(b, 0.05, 0.0, [0.06, 0.04], 0.0, 0.05, &trousers);
    add_prism(
        b,
        p.at,
        yaw,
        0.12,
        half_w - 0.02,
        hip,
        shoulder,
        8,
        true,
        true,
        &shirt,
        1.0,
    );
    for y in [-(half_w + 0.03), half_w + 0.03] {
        limb(
            b,
            0.0,
            y,
            [0.045, 0.04],
            hip - 0.02,
            shoulder - 0.02,
            &shirt,
        );
    }
    add_prism(
        b,
        p.at,
        yaw,
        0.05,
        0.05,
        shoulder,
        0.87 * h,
        6,
        false,
        false,
        &skin,
        1.0,
    );
    let head = [p.at[0], p.at[1], 0.93 * h];
    add_ellipsoid(b, head, [0.1, 0.085, 0.115], 5, 8, &skin);
    let back = at(-0.02, 0.0);
    add_ellipsoid(
        b,
        [back[0], back[1], 0.95 * h],
        [0.1, 0.09, 0.1],
        4,
        8,
        &hair,
    );
}
