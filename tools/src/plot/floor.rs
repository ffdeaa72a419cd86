//! The floor seen from above: rooms, walls coloured by material, doors with their leaves,
//! windows, furniture, APs and survey points. Maps and report figures (trajectories, error
//! maps) draw on the chart it sets up, in metres.

use super::font::FAMILY;
use super::palette::{category, darken, hex, lighten, room_fill};
use super::png::{plot_error, Canvas};
use anyhow::Result;
use plotters::coord::types::RangedCoordf32;
use plotters::prelude::*;
use wivi_sim::scene::layout::Part;
use wivi_sim::scene::{Scene, SurveyPoint};
use wivi_sim::world::{Element, SolidShape};
use wivi_sim::World;

/// A chart in floor coordinates: x east, y north, metres.
pub type FloorChart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf32, RangedCoordf32>>;

/// Layout of a floor-plan figure.
#[derive(Debug, Clone)]
pub struct FloorStyle {
    /// Scale, in pixels per metre.
    pub px_per_m: f32,
    /// Space left around the outline, in metres.
    pub pad_m: f32,
    /// Width of the legend column at the right, in pixels (0: none).
    pub legend_px: u32,
    /// Title above the plan.
    pub title: String,
}

impl Default for FloorStyle {
    fn default() -> Self {
        FloorStyle {
            px_per_m: 24.0,
            pad_m: 1.0,
            legend_px: 250,
            title: String::new(),
        }
    }
}

/// Pixels of the axis label areas and margins around the plan.
const MARGIN_PX: u32 = 12;
const X_LABELS_PX: u32 = 36;
const Y_LABELS_PX: u32 = 44;
const TITLE_PX: u32 = 34;
/// Highest bottom of a block drawn from above, in metres: lintels over doors are left out so
/// that openings show.
const TOP_VIEW_BELOW_M: f32 = 1.0;

/// What the view from above draws of one wall piece (the PNG plans and the HTML report's
/// SVG alike), in metres.
#[derive(Debug, Clone, PartialEq)]
pub enum WallMark {
    /// A wall's footprint, filled.
    Wall(Vec<[f32; 2]>),
    /// A pane of glass, as a line between its ends.
    Glazing([f32; 2], [f32; 2]),
    /// A door leaf as a line from its hinge, and when the door is open the arc its far end
    /// swept from the closed position (the leaf turned −90° about the hinge).
    Door {
        /// Hinge end and far end.
        leaf: ([f32; 2], [f32; 2]),
        /// The swing arc, for an open door.
        swing: Option<Vec<[f32; 2]>>,
    },
}

/// The marks of the wall pieces of `world` that reach below `TOP_VIEW_BELOW_M` (so that
/// door openings show), each with its material.
pub fn wall_marks(world: &World) -> impl Iterator<Item = (usize, WallMark)> + '_ {
    world.solids().iter().filter_map(|s| {
        let Element::Block(part) = s.element else {
            return None;
        };
        let SolidShape::Box {
            centre_m,
            half_m,
            cos_yaw,
            sin_yaw,
        } = s.shape
        else {
            return None;
        };
        if centre_m[2] - half_m[2] > TOP_VIEW_BELOW_M {
            return None;
        }
        let along = |t: f32| {
            [
                centre_m[0] + cos_yaw * half_m[0] * t,
                centre_m[1] + sin_yaw * half_m[0] * t,
            ]
        };
        let mark = match part {
            Part::Wall { .. } => WallMark::Wall(s.shape.footprint()),
            Part::Glazing { .. } => WallMark::Glazing(along(-1.0), along(1.0)),
            Part::DoorLeaf { open, .. } => {
                let a = along(-1.0);
                let swing = open.then(|| {
                    let r = 2.0 * half_m[0];
                    let lean = sin_yaw.atan2(cos_yaw);
                    (0..=16)
                        .map(|i| {
                            let th = lean - std::f32::consts::FRAC_PI_2 * (1.0 - i as f32 / 16.0);
                            [a[0] + r * th.cos(), a[1] + r * th.sin()]
                        })
                        .collect()
                });
                WallMark::Door {
                    leaf: (a, along(1.0)),
                    swing,
                }
            }
        };
        Some((s.material, mark))
    })
}

/// A scene and its world, ready to draw.
pub struct FloorPlan<'s> {
    /// The scene.
    pub scene: &'s Scene,
    /// Its world (solids with exact shapes).
    pub world: &'s World,
    /// Materials that walls, leaves or glazing are made of, in `world.materials()` order;
    /// their position is their legend colour.
    wall_materials: Vec<usize>,
    /// Layout.
    pub style: FloorStyle,
}

impl<'s> FloorPlan<'s> {
    /// A plan of `scene` drawn in `style`.
    pub fn new(scene: &'s Scene, world: &'s World, style: FloorStyle) -> Self {
        let mut wall_materials: Vec<usize> = world
            .solids()
            .iter()
            .filter(|s| matches!(s.element, Element::Block(_)))
            .map(|s| s.material)
            .collect();
        wall_materials.sort_unstable();
        wall_materials.dedup();
        FloorPlan {
            scene,
            world,
            wall_materials,
            style,
        }
    }

    /// Size of the whole figure, in pixels.
    pub fn size_px(&self) -> (u32, u32) {
        let ((x0, x1), (y0, y1)) = self.ranges();
        let w = ((x1 - x0) * self.style.px_per_m).round() as u32;
        let h = ((y1 - y0) * self.style.px_per_m).round() as u32;
        (
            w + Y_LABELS_PX + 2 * MARGIN_PX + self.style.legend_px,
            h + X_LABELS_PX + TITLE_PX + 2 * MARGIN_PX,
        )
    }

    fn ranges(&self) -> ((f32, f32), (f32, f32)) {
        let (lo, hi) = self.scene.bounds();
        let p = self.style.pad_m;
        ((lo[0] - p, hi[0] + p), (lo[1] - p, hi[1] + p))
    }

    /// Sets up the plan's chart on `canvas` (axes in metres, the legend column at the right)
    /// and calls `draw` with it and the legend's area.
    pub fn with_chart<'b>(
        &self,
        canvas: &Canvas<'b>,
        draw: impl FnOnce(&mut FloorChart<'_, 'b>, &Canvas<'b>) -> Result<()>,
    ) -> Result<()> {
        let (w, _) = canvas.dim_in_pixel();
        let (plan, legend) = canvas.split_horizontally(w.saturating_sub(self.style.legend_px));
        let ((x0, x1), (y0, y1)) = self.ranges();
        let mut chart = ChartBuilder::on(&plan)
            .margin(MARGIN_PX)
            .caption(&self.style.title, (FAMILY, 20))
            .x_label_area_size(X_LABELS_PX)
            .y_label_area_size(Y_LABELS_PX)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style((FAMILY, 12))
            .axis_desc_style((FAMILY, 13))
            .draw()
            .map_err(plot_error)?;
        draw(&mut chart, &legend)
    }

    /// Draws the building: rooms, furniture, walls, windows, doors, room labels.
    pub fn draw_building(&self, chart: &mut FloorChart) -> Result<()> {
        self.draw_rooms(chart)?;
        self.draw_furniture(chart)?;
        self.draw_walls(chart)?;
        self.draw_posters(chart)?;
        self.draw_room_labels(chart)
    }

    /// Fills each room by its kind.
    pub fn draw_rooms(&self, chart: &mut FloorChart) -> Result<()> {
        let outline: Vec<(f32, f32)> = self.scene.outline.iter().map(|p| (p[0], p[1])).collect();
        chart
            .draw_series(std::iter::once(Polygon::new(
                outline,
                RGBColor(0xf7, 0xf7, 0xf5).filled(),
            )))
            .map_err(plot_error)?;
        chart
            .draw_series(self.scene.rooms.iter().map(|r| {
                Polygon::new(
                    r.polygon.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
                    room_fill(r.kind).filled(),
                )
            }))
            .map_err(plot_error)?;
        Ok(())
    }

    /// Colour of material `m` on the plan: its legend colour when walls use it, otherwise a
    /// shade of its appearance.
    pub fn material_color(&self, m: usize) -> RGBColor {
        match self.wall_materials.iter().position(|&x| x == m) {
            Some(i) => category(i),
            None => self
                .world
                .materials()
                .get(m)
                .map_or(RGBColor(0x99, 0x99, 0x99), |(_, mat)| {
                    hex(&mat.appearance.color)
                }),
        }
    }

    /// Furniture footprints in their material's own colour, outlined.
    pub fn draw_furniture(&self, chart: &mut FloorChart) -> Result<()> {
        for s in self.world.solids() {
            if !matches!(s.element, Element::Furniture { .. }) {
                continue;
            }
            let fill = self
                .world
                .materials()
                .get(s.material)
                .map_or(RGBColor(0xcc, 0xcc, 0xcc), |(_, m)| {
                    hex(&m.appearance.color)
                });
            let pts: Vec<(f32, f32)> = s.shape.footprint().iter().map(|p| (p[0], p[1])).collect();
            let mut closed = pts.clone();
            closed.push(pts[0]);
            chart
                .draw_series([Polygon::new(pts, lighten(fill, 0.25).filled())])
                .map_err(plot_error)?;
            chart
                .draw_series([PathElement::new(closed, darken(fill, 0.45).stroke_width(1))])
                .map_err(plot_error)?;
        }
        Ok(())
    }

    /// Walls (the pieces that reach below 1 m, so door openings show), glazing as a pale blue
    /// line, door leaves as thick lines: in the opening when closed, beside it with the swing
    /// arc when open.
    pub fn draw_walls(&self, chart: &mut FloorChart) -> Result<()> {
        let tuple = |p: [f32; 2]| (p[0], p[1]);
        for (material, mark) in wall_marks(self.world) {
            let color = self.material_color(material);
            match mark {
                WallMark::Wall(footprint) => {
                    let pts: Vec<(f32, f32)> = footprint.into_iter().map(tuple).collect();
                    chart
                        .draw_series([Polygon::new(pts, color.filled())])
                        .map_err(plot_error)?;
                }
                WallMark::Glazing(a, b) => {
                    chart
                        .draw_series([PathElement::new(
                            vec![tuple(a), tuple(b)],
                            color.stroke_width(4),
                        )])
                        .map_err(plot_error)?;
                }
                WallMark::Door {
                    leaf: (a, b),
                    swing,
                } => {
                    chart
                        .draw_series([PathElement::new(
                            vec![tuple(a), tuple(b)],
                            color.stroke_width(3),
                        )])
                        .map_err(plot_error)?;
                    if let Some(arc) = swing {
                        chart
                            .draw_series([PathElement::new(
                                arc.into_iter().map(tuple).collect::<Vec<_>>(),
                                RGBColor(0x88, 0x88, 0x88).stroke_width(1),
                            )])
                            .map_err(plot_error)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// Each room's name on a pale tag at the centre of its bounding box (moved down when an
    /// AP hangs there).
    pub fn draw_room_labels(&self, chart: &mut FloorChart) -> Result<()> {
        for r in &self.scene.rooms {
            let (lo, hi) = wivi_sim::geometry::bounds(&r.polygon);
            let mut c = (0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]));
            let near_ap = self
                .scene
                .access_points
                .iter()
                .any(|ap| (ap.at[0] - c.0).abs() < 2.0 && (ap.at[1] - c.1).abs() < 0.8);
            if near_ap {
                c.1 -= 1.1;
            }
            self.draw_tag(chart, &r.name, c, 13, RGBColor(0x33, 0x33, 0x33))?;
        }
        Ok(())
    }

    /// Text centred at `at` (metres) on a white tag, `size_px` high.
    pub fn draw_tag(
        &self,
        chart: &mut FloorChart,
        text: &str,
        at: (f32, f32),
        size_px: u32,
        color: RGBColor,
    ) -> Result<()> {
        // DejaVu Sans averages about 0.6 em per character.
        let half_w =
            0.5 * (text.chars().count() as f32 * 0.6 * size_px as f32 + 6.0) / self.style.px_per_m;
        let half_h = 0.5 * (size_px as f32 + 4.0) / self.style.px_per_m;
        chart
            .draw_series([Rectangle::new(
                [
                    (at.0 - half_w, at.1 - half_h),
                    (at.0 + half_w, at.1 + half_h),
                ],
                WHITE.mix(0.8).filled(),
            )])
            .map_err(plot_error)?;
        let style = TextStyle::from((FAMILY, size_px).into_font())
            .color(&color)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            ));
        chart
            .draw_series([Text::new(text.to_string(), at, style)])
            .map_err(plot_error)?;
        Ok(())
    }

    /// Posters and notices: short purple bars on the wall face they hang on.
    pub fn draw_posters(&self, chart: &mut FloorChart) -> Result<()> {
        let purple = RGBColor(0x8e, 0x3b, 0xb8);
        for p in &self.scene.posters {
            let f = p.facing_deg.to_radians();
            // Along the wall: the facing direction turned 90°.
            let (ux, uy) = (-f.sin(), f.cos());
            let h = 0.5 * p.size_m[0];
            let (nx, ny) = (f.cos() * 0.08, f.sin() * 0.08);
            chart
                .draw_series([PathElement::new(
                    vec![
                        (p.at[0] - ux * h + nx, p.at[1] - uy * h + ny),
                        (p.at[0] + ux * h + nx, p.at[1] + uy * h + ny),
                    ],
                    purple.stroke_width(4),
                )])
                .map_err(plot_error)?;
        }
        Ok(())
    }

    /// APs: a red disc with a white rim and the AP's id beside it.
    pub fn draw_aps(&self, chart: &mut FloorChart) -> Result<()> {
        for ap in &self.scene.access_points {
            let p = (ap.at[0], ap.at[1]);
            chart
                .draw_series([
                    Circle::new(p, 7, WHITE.filled()),
                    Circle::new(p, 5, RGBColor(0xd6, 0x1f, 0x1f).filled()),
                ])
                .map_err(plot_error)?;
            // The tag's left edge 8 px right of the disc, its centre 9 px up.
            let ppm = self.style.px_per_m;
            let half_w = 0.5 * (ap.id.chars().count() as f32 * 0.6 * 11.0 + 6.0);
            let at = (p.0 + (half_w + 8.0) / ppm, p.1 + 9.0 / ppm);
            self.draw_tag(chart, &ap.id, at, 11, RGBColor(0xa0, 0x10, 0x10))?;
        }
        Ok(())
    }

    /// Survey points as small blue dots, every tenth numbered.
    pub fn draw_survey(&self, chart: &mut FloorChart, points: &[SurveyPoint]) -> Result<()> {
        let blue = RGBColor(0x1f, 0x5f, 0xbf);
        chart
            .draw_series(
                points
                    .iter()
                    .map(|p| Circle::new((p.at[0], p.at[1]), 3, blue.filled())),
            )
            .map_err(plot_error)?;
        let label = TextStyle::from((FAMILY, 10).into_font()).color(&blue);
        chart
            .draw_series(points.iter().filter(|p| p.index % 10 == 0).map(|p| {
                Text::new(
                    p.index.to_string(),
                    (p.at[0] + 0.2, p.at[1] - 0.2),
                    label.clone(),
                )
            }))
            .map_err(plot_error)?;
        Ok(())
    }

    /// The legend: wall materials with their 2.4 / 5 GHz loss, then the markers.
    pub fn draw_legend(&self, legend: &Canvas) -> Result<()> {
        let text = TextStyle::from((FAMILY, 13).into_font()).color(&BLACK);
        let mut y = (TITLE_PX + MARGIN_PX + 8) as i32;
        legend
            .draw(&Text::new("Walls, doors, glazing", (8, y), text.clone()))
            .map_err(plot_error)?;
        y += 22;
        let small = TextStyle::from((FAMILY, 12).into_font()).color(&BLACK);
        for &m in &self.wall_materials {
            let (name, mat) = &self.world.materials()[m];
            legend
                .draw(&Rectangle::new(
                    [(10, y), (34, y + 12)],
                    self.material_color(m).filled(),
                ))
                .map_err(plot_error)?;
            legend
                .draw(&Text::new(
                    format!(
                        "{name} ({:.1} / {:.1} dB)",
                        mat.radio.loss_2g4_db, mat.radio.loss_5g_db
                    ),
                    (40, y),
                    small.clone(),
                ))
                .map_err(plot_error)?;
            y += 20;
        }
        legend
            .draw(&Text::new("loss at 2.4 / 5 GHz", (10, y), small.clone()))
            .map_err(plot_error)?;
        y += 30;
        legend
            .draw(&Circle::new((22, y + 6), 7, WHITE.filled()))
            .map_err(plot_error)?;
        legend
            .draw(&Circle::new(
                (22, y + 6),
                5,
                RGBColor(0xd6, 0x1f, 0x1f).filled(),
            ))
            .map_err(plot_error)?;
        legend
            .draw(&Text::new("access point (ceiling)", (40, y), small.clone()))
            .map_err(plot_error)?;
        y += 22;
        legend
            .draw(&Circle::new(
                (22, y + 6),
                3,
                RGBColor(0x1f, 0x5f, 0xbf).filled(),
            ))
            .map_err(plot_error)?;
        legend
            .draw(&Text::new("survey point", (40, y), small.clone()))
            .map_err(plot_error)?;
        y += 22;
        legend
            .draw(&PathElement::new(
                vec![(10, y + 6), (34, y + 6)],
                BLACK.stroke_width(3),
            ))
            .map_err(plot_error)?;
        legend
            .draw(&Text::new("door leaf (arc: open)", (40, y), small.clone()))
            .map_err(plot_error)?;
        y += 22;
        legend
            .draw(&Rectangle::new(
                [(10, y), (34, y + 12)],
                RGBColor(0xd9, 0xc6, 0xa5).filled(),
            ))
            .map_err(plot_error)?;
        legend
            .draw(&Text::new("furniture", (40, y), small.clone()))
            .map_err(plot_error)?;
        y += 22;
        legend
            .draw(&PathElement::new(
                vec![(10, y + 6), (34, y + 6)],
                RGBColor(0x8e, 0x3b, 0xb8).stroke_width(4),
            ))
            .map_err(plot_error)?;
        legend
            .draw(&Text::new("poster or sign", (40, y), small))
            .map_err(plot_error)?;
        Ok(())
    }
}
