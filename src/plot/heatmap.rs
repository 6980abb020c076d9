//! Heat maps: a value over a regular x × y grid of cells, drawn under the chart's series.
//!
//! [`HeatMap`] (the `heatmap` field of a [`ChartSpec`](super::ChartSpec)) gives the cell centres
//! in x and y (strictly increasing, finite), the values row-major y-major
//! (`values[iy · nx + ix]`), the value's label with its unit (`"p [MPa]"`), an optional colour
//! range, and marker points with labels ("optimum ★", "design load"; each on a box of white or
//! ink, whichever has the larger WCAG contrast with the point's cell). A missing or non-finite
//! value (`None`, JSON `null`, NaN) is drawn as a hatched grey cell, never as a colour. The
//! `flagged` cells (e.g. a design map's constraint violations) keep their colour under a
//! cross-hatch the other way (white under dark lines, so it reads on every colour). The
//! colour scale (viridis, 9 stops of matplotlib's table, linear between them) is drawn as a bar at
//! the right of the plot area with its range and the value's label above it. Cell edges lie
//! halfway between centres; the outer cells extend by half their neighbour's spacing, and the axes
//! span exactly the cells (no padding).

use super::{draw_err, PlotError, INK, MUTED};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

/// A marked point on a heat map (in data coordinates), drawn as a ringed dot with a label.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
#[cfg_attr(target_arch = "wasm32", tsify(rename = "HeatMapPoint"))]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct HeatPoint {
    pub x: f64,
    pub y: f64,
    pub label: String,
    /// A free tag returned with the placed marker (`"optimum"`, `"design"`).
    pub kind: Option<String>,
}

/// The grid of a heat-map chart (see the module docs).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct HeatMap {
    /// Cell centres in x (strictly increasing, finite), nx ≥ 1.
    #[cfg_attr(target_arch = "wasm32", tsify(type = "ArrayLike<number>"))]
    pub x: Vec<f64>,
    /// Cell centres in y (strictly increasing, finite), ny ≥ 1.
    #[cfg_attr(target_arch = "wasm32", tsify(type = "ArrayLike<number>"))]
    pub y: Vec<f64>,
    /// nx · ny values, y-major (`values[iy · nx + ix]`); `null`/NaN = missing (hatched).
    #[cfg_attr(target_arch = "wasm32", tsify(type = "ArrayLike<number | null>"))]
    pub values: Vec<Option<f64>>,
    /// The value's label with its unit in brackets (`"line load [N/mm]"`).
    pub value_label: String,
    /// The colour range `[lo, hi]` (default: the finite values' range).
    pub range: Option<[f64; 2]>,
    #[cfg_attr(target_arch = "wasm32", tsify(type = "HeatMapPoint[]"))]
    pub points: Vec<HeatPoint>,
    /// Empty (no cell flagged) or nx · ny flags, y-major: a flagged cell with a value is drawn in
    /// its colour under a cross-hatch (a missing cell stays grey-hatched).
    #[cfg_attr(target_arch = "wasm32", tsify(type = "ArrayLike<boolean>"))]
    pub flagged: Vec<bool>,
}

/// A heat map as drawn (in the chart frame).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(target_arch = "wasm32", tsify(rename = "HeatMapFrame"))]
pub struct HeatFrame {
    pub nx: usize,
    pub ny: usize,
    /// Cells drawn in colour / hatched (missing or non-finite).
    pub cells_drawn: usize,
    pub cells_missing: usize,
    /// Cells drawn in colour under the cross-hatch of `flagged`.
    pub cells_flagged: usize,
    /// The colour range `[lo, hi]` in the value's unit.
    pub value_range: [f64; 2],
    pub value_label: String,
    pub value_unit: String,
    /// The colour bar in CSS px.
    pub bar: super::Rect,
}

/// The cell under the cursor.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(target_arch = "wasm32", tsify(rename = "HeatMapCell"))]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct Cell {
    pub ix: usize,
    pub iy: usize,
    /// The cell's centre.
    pub x: f64,
    pub y: f64,
    /// `None` for a missing cell.
    pub value: Option<f64>,
    /// The cell is flagged (`HeatMap::flagged`).
    pub flagged: bool,
    pub value_label: String,
    pub unit: String,
}

/// The checked grid: centres, edges, values.
pub(super) struct Grid {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub xe: Vec<f64>,
    pub ye: Vec<f64>,
    pub values: Vec<Option<f64>>,
    pub flagged: Vec<bool>,
    pub label: String,
    pub lo: f64,
    pub hi: f64,
    pub points: Vec<HeatPoint>,
}

/// Width of the colour bar and the room right of the plot it takes (CSS px).
pub(super) const BAR_W: f64 = 14.0;
pub(super) const BAR_ROOM: f64 = 78.0;

fn edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    if n == 1 {
        let h = if c[0] == 0.0 { 0.5 } else { 0.05 * c[0].abs() };
        return vec![c[0] - h, c[0] + h];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    for w in c.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}

fn check_axis(c: &[f64], name: &str) -> Result<(), PlotError> {
    if c.is_empty() {
        return Err(PlotError::Invalid {
            name: format!("heatmap.{name}"),
            message: "needs at least one cell centre".into(),
        });
    }
    if let Some(k) = c.iter().position(|v| !v.is_finite()) {
        return Err(PlotError::Invalid {
            name: format!("heatmap.{name}[{k}]"),
            message: format!("must be finite (got {})", c[k]),
        });
    }
    if let Some(k) = c.windows(2).position(|w| w[1] <= w[0]) {
        return Err(PlotError::Invalid {
            name: format!("heatmap.{name}[{}]", k + 1),
            message: format!(
                "cell centres must be strictly increasing ({} after {})",
                c[k + 1],
                c[k]
            ),
        });
    }
    Ok(())
}

impl Grid {
    pub(super) fn new(h: HeatMap) -> Result<Grid, PlotError> {
        check_axis(&h.x, "x")?;
        check_axis(&h.y, "y")?;
        let n = h.x.len() * h.y.len();
        if h.values.len() != n {
            return Err(PlotError::Invalid {
                name: "heatmap.values".into(),
                message: format!(
                    "has {} values, the grid {} × {} = {n} cells",
                    h.values.len(),
                    h.x.len(),
                    h.y.len()
                ),
            });
        }
        if !(h.flagged.is_empty() || h.flagged.len() == n) {
            return Err(PlotError::Invalid {
                name: "heatmap.flagged".into(),
                message: format!(
                    "has {} flags, the grid {n} cells (or none)",
                    h.flagged.len()
                ),
            });
        }
        let values: Vec<Option<f64>> = h
            .values
            .into_iter()
            .map(|v| v.filter(|v| v.is_finite()))
            .collect();
        let (lo, hi) = match h.range {
            Some([a, b]) => {
                if !(a.is_finite() && b.is_finite() && b > a) {
                    return Err(PlotError::Invalid {
                        name: "heatmap.range".into(),
                        message: format!("must be finite with lo < hi (got [{a}, {b}])"),
                    });
                }
                (a, b)
            }
            None => {
                let (a, b) = values
                    .iter()
                    .flatten()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                        (a.min(v), b.max(v))
                    });
                if !a.is_finite() {
                    (0.0, 1.0)
                } else if b - a <= f64::EPSILON * a.abs().max(1e-300) {
                    let d = if a == 0.0 { 1.0 } else { 0.05 * a.abs() };
                    (a - d, b + d)
                } else {
                    (a, b)
                }
            }
        };
        for (k, p) in h.points.iter().enumerate() {
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(PlotError::Invalid {
                    name: format!("heatmap.points[{k}]"),
                    message: format!("must be finite (got ({}, {}))", p.x, p.y),
                });
            }
        }
        Ok(Grid {
            xe: edges(&h.x),
            ye: edges(&h.y),
            x: h.x,
            y: h.y,
            values,
            flagged: h.flagged,
            label: h.value_label,
            lo,
            hi,
            points: h.points,
        })
    }

    pub(super) fn x_range(&self) -> (f64, f64) {
        (self.xe[0], self.xe[self.xe.len() - 1])
    }

    pub(super) fn y_range(&self) -> (f64, f64) {
        (self.ye[0], self.ye[self.ye.len() - 1])
    }

    /// The colour drawn at (x, y): its cell's viridis colour, the missing cells' grey.
    pub(super) fn colour_at(&self, x: f64, y: f64) -> RGBColor {
        match self.cell_at(x, y).and_then(|c| c.value) {
            Some(v) => viridis((v - self.lo) / (self.hi - self.lo)),
            None => MISSING_BG,
        }
    }

    fn is_flagged(&self, i: usize) -> bool {
        self.flagged.get(i).copied().unwrap_or(false)
    }

    /// The cell holding (x, y), if any.
    pub(super) fn cell_at(&self, x: f64, y: f64) -> Option<Cell> {
        let find = |e: &[f64], v: f64| {
            if !(v >= e[0] && v <= e[e.len() - 1]) {
                return None;
            }
            Some(e.partition_point(|b| *b <= v).clamp(1, e.len() - 1) - 1)
        };
        let ix = find(&self.xe, x)?;
        let iy = find(&self.ye, y)?;
        Some(Cell {
            ix,
            iy,
            x: self.x[ix],
            y: self.y[iy],
            value: self.values[iy * self.x.len() + ix],
            flagged: self.is_flagged(iy * self.x.len() + ix),
            value_label: self.label.clone(),
            unit: super::unit_of(&self.label),
        })
    }
}

/// matplotlib's viridis at 0, 1/8, …, 1 (`_viridis_data` rows 0, 32, …, 255).
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The colour of `t` ∈ [0, 1] (clamped).
pub fn viridis(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = t * 8.0;
    let k = (f.floor() as usize).min(7);
    let r = f - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    let mix = |p: u8, q: u8| (p as f64 + r * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// WCAG 2.x relative luminance of an sRGB colour (0 black … 1 white).
fn luminance(c: RGBColor) -> f64 {
    let lin = |u: u8| {
        let v = u as f64 / 255.0;
        if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    0.2126 * lin(c.0) + 0.7152 * lin(c.1) + 0.0722 * lin(c.2)
}

/// WCAG contrast ratio of two colours (1 … 21).
fn contrast(a: RGBColor, b: RGBColor) -> f64 {
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

/// A point label's (box, text) colours over a cell of colour `cell`: white under ink where white
/// stands out more from the cell (the dark end of viridis), ink under white where the ink does.
pub fn label_colours(cell: RGBColor) -> (RGBColor, RGBColor) {
    if contrast(WHITE, cell) >= contrast(INK, cell) {
        (WHITE, INK)
    } else {
        (INK, WHITE)
    }
}

const MISSING_BG: RGBColor = RGBColor(236, 236, 236);
const HATCH: RGBColor = RGBColor(150, 150, 150);
const FLAG_INK: RGBColor = RGBColor(40, 40, 40);

/// 45° hatch lines over the pixel rectangle (x0, y0)–(x1, y1), `d` px apart.
fn hatch_lines(x0: i32, y0: i32, x1: i32, y1: i32, d: i32) -> Vec<[(i32, i32); 2]> {
    let (w, h) = (x1 - x0, y1 - y0);
    let mut out = vec![];
    if w <= 0 || h <= 0 {
        return out;
    }
    // Lines x − x0 + (y − y0) = c for c = d, 2d, … < w + h, clipped to the rectangle.
    let mut c = d;
    while c < w + h {
        let (ax, ay) = if c <= w {
            (x0 + c, y0)
        } else {
            (x1, y0 + c - w)
        };
        let (bx, by) = if c <= h {
            (x0, y0 + c)
        } else {
            (x0 + c - h, y1)
        };
        out.push([(ax, ay), (bx, by)]);
        c += d;
    }
    out
}

impl Grid {
    /// Draw the cells (under the series) on the plotting area; `to_px` maps data to its pixels.
    /// Returns (cells drawn, cells missing, cells flagged).
    pub(super) fn draw_cells<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        to_px: &dyn Fn(f64, f64) -> (i32, i32),
        s: f64,
    ) -> Result<(usize, usize, usize), PlotError> {
        let nx = self.x.len();
        let span = self.hi - self.lo;
        let (mut drawn, mut missing, mut flagged) = (0, 0, 0);
        let under = ShapeStyle::from(WHITE).stroke_width((2.0 * s).round().max(2.0) as u32);
        let over = ShapeStyle::from(FLAG_INK).stroke_width(s.round().max(1.0) as u32);
        let hatch = ShapeStyle::from(HATCH).stroke_width(s.round().max(1.0) as u32);
        for iy in 0..self.y.len() {
            for ix in 0..nx {
                let (ax, ay) = to_px(self.xe[ix], self.ye[iy + 1]);
                let (bx, by) = to_px(self.xe[ix + 1], self.ye[iy]);
                let (x0, x1) = (ax.min(bx), ax.max(bx));
                let (y0, y1) = (ay.min(by), ay.max(by));
                match self.values[iy * nx + ix] {
                    Some(v) => {
                        let c = viridis((v - self.lo) / span);
                        area.draw(&Rectangle::new([(x0, y0), (x1, y1)], c.filled()))
                            .map_err(draw_err)?;
                        drawn += 1;
                        if self.is_flagged(iy * nx + ix) {
                            // the other diagonal: mirror the 45° lines about the cell's centre
                            let d = (7.0 * s).round().max(4.0) as i32;
                            for seg in hatch_lines(x0, y0, x1, y1, d) {
                                let m: Vec<(i32, i32)> =
                                    seg.iter().map(|&(x, y)| (x0 + x1 - x, y)).collect();
                                area.draw(&PathElement::new(m.clone(), under))
                                    .map_err(draw_err)?;
                                area.draw(&PathElement::new(m, over)).map_err(draw_err)?;
                            }
                            flagged += 1;
                        }
                    }
                    None => {
                        area.draw(&Rectangle::new([(x0, y0), (x1, y1)], MISSING_BG.filled()))
                            .map_err(draw_err)?;
                        let d = (6.0 * s).round().max(2.0) as i32;
                        for seg in hatch_lines(x0, y0, x1, y1, d) {
                            area.draw(&PathElement::new(seg.to_vec(), hatch))
                                .map_err(draw_err)?;
                        }
                        missing += 1;
                    }
                }
            }
        }
        Ok((drawn, missing, flagged))
    }

    /// Draw the marked points (over the series) with their labels; returns the labels placed.
    pub(super) fn draw_points<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        to_px: &dyn Fn(f64, f64) -> (i32, i32),
        s: f64,
        kind: super::backend::Kind,
        m: &dyn super::backend::Measure,
    ) -> Result<Vec<super::PlacedLabel>, PlotError> {
        let (ax, ay) = {
            let (xr, yr) = area.get_pixel_range();
            (xr.start, yr.start)
        };
        let mut labels = vec![];
        let (xr, yr) = (self.x_range(), self.y_range());
        for p in &self.points {
            if p.x < xr.0 || p.x > xr.1 || p.y < yr.0 || p.y > yr.1 {
                continue;
            }
            let c = to_px(p.x, p.y);
            let r = (5.0 * s).round() as i32;
            area.draw(&Circle::new(c, r, WHITE.filled()))
                .map_err(draw_err)?;
            area.draw(&Circle::new(
                c,
                r,
                ShapeStyle::from(INK).stroke_width((2.0 * s).round().max(1.0) as u32),
            ))
            .map_err(draw_err)?;
            if !p.label.is_empty() {
                // On a box in the colour that stands out most from the point's cell, the text in
                // the other colour (a halo alone is lost on viridis's dark end).
                let (bg, fg) = label_colours(self.colour_at(p.x, p.y));
                let (tw, th) = m.text_size(&p.label, 11.0 * s, false);
                let ty = c.1 - (8.0 * s) as i32;
                let (padx, pady) = ((3.0 * s).round() as i32, (1.0 * s).round() as i32);
                let half = (tw / 2.0).ceil() as i32;
                area.draw(&Rectangle::new(
                    [
                        (c.0 - half - padx, ty - th.ceil() as i32 - pady),
                        (c.0 + half + padx, ty + pady),
                    ],
                    bg.filled(),
                ))
                .map_err(draw_err)?;
                let ink = TextStyle::from((super::FAMILY, kind.font_size(11.0 * s)))
                    .pos(Pos::new(HPos::Center, VPos::Bottom))
                    .color(&fg);
                area.draw_text(&p.label, &ink, (c.0, ty))
                    .map_err(draw_err)?;
                labels.push(super::PlacedLabel {
                    text: p.label.clone(),
                    x_px: (c.0 + ax) as f64 / s,
                    y_px: (ty + ay) as f64 / s,
                    width_px: m.text_size(&p.label, 11.0, false).0,
                    color: super::hex(fg),
                    background: Some(super::hex(bg)),
                    series: None,
                    kind: p.kind.clone().or_else(|| Some("point".into())),
                });
            }
        }
        Ok(labels)
    }

    /// The colour bar right of the plot area (backend corners `plot_px`), drawn on `area` (the
    /// chart's whole region: the bar lies outside the plotting area), with 5 ticks and the
    /// value's label above it. Returns the bar's rectangle in CSS px.
    pub(super) fn draw_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        plot_px: ((i32, i32), (i32, i32)),
        s: f64,
        kind: super::backend::Kind,
    ) -> Result<super::Rect, PlotError> {
        let (ox, oy) = {
            let (xr, yr) = area.get_pixel_range();
            (xr.start, yr.start)
        };
        let ((_, top), (right, bottom)) = plot_px;
        let (top, right, bottom) = (top - oy, right - ox, bottom - oy);
        let span = self.hi - self.lo;
        let bx0 = right + (12.0 * s).round() as i32;
        let bx1 = bx0 + (BAR_W * s).round() as i32;
        let steps = 32;
        for k in 0..steps {
            let h = (bottom - top) as f64;
            let ya = bottom - (h * (k + 1) as f64 / steps as f64).round() as i32;
            let yb = bottom - (h * k as f64 / steps as f64).round() as i32;
            let c = viridis((k as f64 + 0.5) / steps as f64);
            area.draw(&Rectangle::new([(bx0, ya), (bx1, yb)], c.filled()))
                .map_err(draw_err)?;
        }
        let thin =
            ShapeStyle::from(RGBColor(120, 120, 120)).stroke_width(s.round().max(1.0) as u32);
        area.draw(&Rectangle::new([(bx0, top), (bx1, bottom)], thin))
            .map_err(draw_err)?;
        let tick_style = TextStyle::from((super::FAMILY, kind.font_size(11.0 * s)))
            .pos(Pos::new(HPos::Left, VPos::Center))
            .color(&INK);
        let fmt = super::tick_formatter(span / 2.0);
        for k in 0..=4 {
            let v = self.lo + span * k as f64 / 4.0;
            let y = bottom - ((bottom - top) as f64 * k as f64 / 4.0).round() as i32;
            area.draw(&PathElement::new(
                vec![(bx1, y), (bx1 + (3.0 * s) as i32, y)],
                ShapeStyle::from(INK).stroke_width(s.round().max(1.0) as u32),
            ))
            .map_err(draw_err)?;
            area.draw_text(&fmt(v), &tick_style, (bx1 + (5.0 * s) as i32, y))
                .map_err(draw_err)?;
        }
        if !self.label.is_empty() {
            let st = TextStyle::from((super::FAMILY, kind.font_size(11.0 * s)))
                .pos(Pos::new(HPos::Right, VPos::Bottom))
                .color(&MUTED);
            area.draw_text(
                &self.label,
                &st,
                (bx1 + (50.0 * s) as i32, top - (9.0 * s) as i32),
            )
            .map_err(draw_err)?;
        }
        Ok(super::Rect {
            left_px: (bx0 + ox) as f64 / s,
            top_px: (top + oy) as f64 / s,
            right_px: (bx1 + ox) as f64 / s,
            bottom_px: (bottom + oy) as f64 / s,
        })
    }
}
