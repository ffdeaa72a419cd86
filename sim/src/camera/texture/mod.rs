//! Every texture layer a scene needs, built once: one per material, one per design (locker
//! fronts, bookshelves, vending machines, boards, light panels, signs), one per poster.
//!
//! The parts: [`texels`] (the linear-light image a texture is painted on, its mip chain and
//! the byte encodings of light), [`materials`] (the procedural tiling materials), [`designs`]
//! (lockers, books, boards, signs, posters), [`font`] (the bitmap font of signs and titles).

pub mod designs;
pub mod font;
pub mod materials;
pub mod texels;

use super::conditions::PosterChange;
use crate::scene::{parse_hex_color, FurnitureKind, Poster, Scene};
use materials::material_texels;
use std::collections::BTreeMap;
use texels::{linear_rgb, Texels};

/// Size of a room sign plate (width, height), in metres.
pub const SIGN_SIZE_M: [f32; 2] = [0.36, 0.18];
/// Size of an exit sign (width, height), in metres.
pub const EXIT_SIZE_M: [f32; 2] = [0.4, 0.15];
/// Book patterns for shelves.
pub const BOOK_VARIANTS: u32 = 3;
/// Notice board patterns.
pub const NOTICE_VARIANTS: u32 = 4;

/// The texture layers and where each thing's layer is.
pub struct TextureSet {
    /// The layers, in array order.
    pub layers: Vec<Texels>,
    /// Layer of each material.
    pub materials: BTreeMap<String, u32>,
    /// A white layer, for tinted plain surfaces.
    pub white: u32,
    /// Locker door front.
    pub locker: u32,
    /// First of [`BOOK_VARIANTS`] bookshelf fronts.
    pub books: u32,
    /// Vending machine front per body material.
    pub vending: BTreeMap<String, u32>,
    /// Whiteboard.
    pub whiteboard: u32,
    /// First of [`NOTICE_VARIANTS`] notice boards.
    pub notice: u32,
    /// Ceiling light panel.
    pub light_panel: u32,
    /// Exit sign.
    pub exit_sign: u32,
    /// Room sign per text.
    pub signs: BTreeMap<String, u32>,
    /// Layer of each poster, in scene order.
    pub posters: Vec<u32>,
}

impl TextureSet {
    /// All layers of `scene`, posters as the scene has them.
    pub fn new(scene: &Scene) -> TextureSet {
        let mut layers = Vec::new();
        let mut push = |t: Texels| {
            layers.push(t);
            layers.len() as u32 - 1
        };
        let white = push(Texels::filled(designs_size(), [1.0; 3]));
        let materials: BTreeMap<String, u32> = scene
            .materials
            .iter()
            .map(|(name, m)| (name.clone(), push(material_texels(name, &m.appearance))))
            .collect();
        let locker = push(designs::locker_front());
        let books = push(designs::bookshelf_front(1));
        for k in 1..BOOK_VARIANTS {
            push(designs::bookshelf_front(1 + k as u64));
        }
        let mut vending = BTreeMap::new();
        for f in &scene.furniture {
            if f.kind == FurnitureKind::VendingMachine && !vending.contains_key(&f.material) {
                let body = scene
                    .materials
                    .get(&f.material)
                    .and_then(|m| parse_hex_color(&m.appearance.color))
                    .map(linear_rgb)
                    .unwrap_or([0.5, 0.05, 0.05]);
                vending.insert(f.material.clone(), push(designs::vending_front(body)));
            }
        }
        let whiteboard = push(designs::whiteboard(3));
        let notice = push(designs::noticeboard(11));
        for k in 1..NOTICE_VARIANTS {
            push(designs::noticeboard(11 + k as u64));
        }
        let light_panel = push(designs::light_panel());
        let exit_sign = push(designs::exit_sign(EXIT_SIZE_M[1] / EXIT_SIZE_M[0]));
        let mut signs = BTreeMap::new();
        for r in &scene.rooms {
            if let Some(text) = &r.sign {
                if !signs.contains_key(text) {
                    signs.insert(
                        text.clone(),
                        push(designs::room_sign(text, SIGN_SIZE_M[1] / SIGN_SIZE_M[0])),
                    );
                }
            }
        }
        let posters = scene
            .posters
            .iter()
            .map(|p| push(poster_texels(p, None)))
            .collect();
        TextureSet {
            layers,
            materials,
            white,
            locker,
            books,
            vending,
            whiteboard,
            notice,
            light_panel,
            exit_sign,
            signs,
            posters,
        }
    }
}

fn designs_size() -> usize {
    materials::LAYER_PX
}

/// The texture of `poster`, changed by `change` if any.
pub fn poster_texels(poster: &Poster, change: Option<&PosterChange>) -> Texels {
    let design = change.map_or(poster.design, |c| c.design);
    let title = change
        .and_then(|c| c.title.as_deref())
        .unwrap_or(&poster.title);
    let aspect = poster.size_m[0] / poster.size_m[1].max(0.01);
    designs::poster(design, title, aspect)
}
