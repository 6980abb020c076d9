//! Finished line charts drawn with plotters from a plain-data spec.
//!
//! [`ChartSpec`] is what the page (or a test) sends: series with their colour, dash, width,
//! markers, fill and paint order; annotations on samples (minima, peak labels); a scale bar; axis
//! labels with their units in brackets (`"L [mm]"`); a linear, log or dB y axis. [`Chart::new`]
//! checks it (a typed [`PlotError`], never a panic) and drops non-finite points. The chart is
//! drawn on any plotters backend — the SVG backend for exports and native tests, the HTML canvas
//! backend on the page (`canvas.rs`, wasm32) — and every draw returns its [`Frame`]: the plot
//! area in pixels, the axis ranges, the series' resolved styles (for an HTML legend) and the
//! labels placed, so the page can map the cursor to data ([`Chart::readout`]).
//!
//! Layout: the legend is never inside the data. On the page it is HTML (from `Frame::series`);
//! in a figure (exports) it is drawn below the plot, with a caption above and a footer below,
//! wrapped to the width with the same text metrics the drawing uses (backend.rs).

pub mod backend;
#[cfg(target_arch = "wasm32")]
pub mod canvas;
pub mod heatmap;

use backend::{Kind, Measure, Measured, FAMILY};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

pub use heatmap::{Cell, HeatFrame, HeatMap, HeatPoint};

/// A chart that cannot be drawn as asked (a malformed spec); `name` is the field's path in it.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize)]
#[serde(tag = "kind")]
pub enum PlotError {
    #[error("chart.series[{series}]: x has {x_len} values, y has {y_len}")]
    LengthMismatch {
        series: usize,
        x_len: usize,
        y_len: usize,
    },
    #[error("chart.{name}: {message}")]
    Invalid { name: String, message: String },
    #[error("chart: drawing failed: {message}")]
    Draw { message: String },
}

impl PlotError {
    /// The spec field the error is about (`chart.series[1].color`).
    pub fn name(&self) -> String {
        match self {
            PlotError::LengthMismatch { series, .. } => format!("chart.series[{series}].y"),
            PlotError::Invalid { name, .. } => format!("chart.{name}"),
            PlotError::Draw { .. } => "chart".into(),
        }
    }
}

fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw {
        message: e.to_string(),
    }
}

/// `[on, off]` dash lengths in px (one value: on = off).
fn dash_pair(v: &[f64]) -> Option<(f64, f64)> {
    let ok = |a: f64| a.is_finite() && a > 0.0;
    match *v {
        [a] if ok(a) => Some((a, a)),
        [a, b, ..] if ok(a) && ok(b) => Some((a, b)),
        _ => None,
    }
}

/// A marker drawn on every point of a series.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    #[default]
    Circle,
    None,
}

/// How the hover readout shows a series' value: `(y − offset) · factor` in `unit`.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct ReadoutScale {
    #[serde(default)]
    pub offset: f64,
    #[serde(default = "one")]
    pub factor: f64,
    #[serde(default)]
    pub unit: Option<String>,
}

fn one() -> f64 {
    1.0
}

/// One line of a chart. Non-finite points are dropped, never drawn.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
#[cfg_attr(target_arch = "wasm32", tsify(rename = "ChartSeries"))]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct Series {
    pub name: String,
    /// (The page sends JSON's `null`s as NaN.)
    #[cfg_attr(target_arch = "wasm32", tsify(type = "ArrayLike<number>"))]
    pub x: Vec<f64>,
    #[cfg_attr(target_arch = "wasm32", tsify(type = "ArrayLike<number>"))]
    pub y: Vec<f64>,
    /// `#rrggbb` or `#rgb`; default: the palette colour of the series' index.
    pub color: Option<String>,
    /// `[on, off]` px.
    pub dash: Option<Vec<f64>>,
    /// Line width in px (default 2).
    pub width: Option<f64>,
    /// A marker on every point (`marker_size` = its radius in px, default 3).
    pub marker: Option<Shape>,
    pub marker_size: Option<f64>,
    /// Painted after the other series (`z = 1`).
    pub front: Option<bool>,
    /// Paint order: higher later (in front); equal keeps the series order.
    pub z: Option<i32>,
    /// In the legend (default: yes when it has a name).
    pub legend: Option<bool>,
    /// Fill the area between the line and `y = fill_to` with this colour (a waterfall's
    /// hidden-line fill).
    pub fill: Option<String>,
    pub fill_to: Option<f64>,
    pub readout: Option<ReadoutScale>,
}

/// An annotation on one sample: a circle (`shape`) and/or a text label above it. `kind` is a
/// free tag returned with the placed label (`"argmin"`, `"peak"`).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
#[cfg_attr(target_arch = "wasm32", tsify(rename = "ChartMark"))]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct Mark {
    pub series: usize,
    /// Index of the sample in the series as sent (before non-finite points are dropped).
    pub index: usize,
    pub label: Option<String>,
    pub shape: Shape,
    /// Radius in px (default 4.5).
    pub r: Option<f64>,
    pub kind: Option<String>,
    /// Fill of the circle (default white).
    pub fill: Option<String>,
    pub text_color: Option<String>,
}

/// A vertical scale bar in data coordinates (x default: 4 % in from the right end), with a label
/// to its left (a waterfall's amplitude scale).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, Deserialize)]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct ScaleBar {
    #[serde(default)]
    pub x: Option<f64>,
    pub y0: f64,
    pub y1: f64,
    #[serde(default)]
    pub label: String,
}

#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum YScale {
    #[default]
    Linear,
    /// Logarithmic; points with y ≤ 0 are dropped.
    Log,
}

/// y = 20·log10(|value| / reference), floored `range_db` below the chart's largest value (every
/// series shares the floor; a zero value would be −∞).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct DbScale {
    pub reference: f64,
    #[serde(default = "default_db_range")]
    pub range_db: f64,
}

fn default_db_range() -> f64 {
    100.0
}

/// A chart specification (what the page sends). Labels carry their units, e.g. `"L(t) [mm]"`.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, Deserialize)]
#[serde(default)]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct ChartSpec {
    pub x_label: String,
    pub y_label: String,
    #[cfg_attr(target_arch = "wasm32", tsify(type = "ChartSeries[]"))]
    pub series: Vec<Series>,
    /// Plot size in CSS px (the figure adds caption, legend and footer rows below/above).
    pub width: f64,
    pub height: f64,
    /// Start the y axis at zero (lengths, stiffnesses, amplitudes).
    pub y_from_zero: bool,
    pub y_scale: YScale,
    pub y_db: Option<DbScale>,
    #[cfg_attr(target_arch = "wasm32", tsify(type = "ChartMark[]"))]
    pub marks: Vec<Mark>,
    pub scale_bar: Option<ScaleBar>,
    /// A heat map under the series (a value over an x × y grid; linear axes only).
    pub heatmap: Option<HeatMap>,
}

impl Default for ChartSpec {
    fn default() -> Self {
        ChartSpec {
            x_label: String::new(),
            y_label: String::new(),
            series: Vec::new(),
            width: 640.0,
            height: 320.0,
            y_from_zero: false,
            y_scale: YScale::Linear,
            y_db: None,
            marks: Vec::new(),
            scale_bar: None,
            heatmap: None,
        }
    }
}

/// What goes around the plot: the device-pixel scale, the legend below it (exports; the page
/// draws an HTML legend), a caption above and a footer below, both wrapped to the width; and
/// for SVG, a `<metadata id="geardyn-provenance">` text.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct FigureOptions {
    /// Device pixels per CSS px (devicePixelRatio on the page, 2 for a PNG); default 1.
    pub scale: Option<f64>,
    pub legend: bool,
    pub caption: String,
    pub footer: String,
    pub metadata: Option<String>,
}

/// A plot-area rectangle in CSS px from the figure's top left.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Rect {
    pub left_px: f64,
    pub top_px: f64,
    pub right_px: f64,
    pub bottom_px: f64,
}

/// A series as drawn: its resolved style (an HTML legend is built from these).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct SeriesKey {
    pub name: String,
    pub color: String,
    pub dash: Option<[f64; 2]>,
    pub width: f64,
    pub legend: bool,
    /// Finite points drawn.
    pub points: usize,
    /// Paint position (0 = painted first).
    pub paint_order: usize,
}

/// A text placed on the chart (peak and minimum labels, the scale bar's), in CSS px.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct PlacedLabel {
    pub text: String,
    pub x_px: f64,
    pub y_px: f64,
    pub width_px: f64,
    pub color: String,
    /// The box drawn behind the text (`#RRGGBB`), where there is one (heat-map point labels).
    pub background: Option<String>,
    pub series: Option<usize>,
    pub kind: Option<String>,
}

/// A circle drawn by a mark, in CSS px.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct PlacedMarker {
    pub series: usize,
    pub index: usize,
    pub x_px: f64,
    pub y_px: f64,
    pub kind: Option<String>,
}

/// The geometry of a drawn chart: `plot` maps `x_range` (left → right) and `y_range` (bottom →
/// top; logarithmic when `y_log`).
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(target_arch = "wasm32", tsify(rename = "ChartFrame"))]
#[cfg_attr(target_arch = "wasm32", tsify(missing_as_null))]
pub struct Frame {
    pub width_px: f64,
    pub height_px: f64,
    pub scale: f64,
    pub plot: Rect,
    pub x_range: [f64; 2],
    pub y_range: [f64; 2],
    pub y_log: bool,
    pub x_label: String,
    pub y_label: String,
    /// The units in the labels' last brackets (`"t [ms]"` → `"ms"`).
    pub x_unit: String,
    pub y_unit: String,
    pub series: Vec<SeriesKey>,
    pub labels: Vec<PlacedLabel>,
    pub markers: Vec<PlacedMarker>,
    /// Legend entries drawn in the figure (0 on the page).
    pub legend_entries: usize,
    /// The heat map as drawn (heat-map charts only).
    #[cfg_attr(target_arch = "wasm32", tsify(type = "HeatMapFrame | null"))]
    pub heatmap: Option<HeatFrame>,
}

/// One series' sample nearest the cursor.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(target_arch = "wasm32", tsify(rename = "ChartSample"))]
pub struct Sample {
    pub series: usize,
    pub name: String,
    pub color: String,
    /// Index in the series as sent.
    pub index: usize,
    pub x: f64,
    /// As plotted (dB on a dB chart).
    pub y: f64,
    /// As the readout shows it (`ReadoutScale`), in `unit`.
    pub value: f64,
    pub unit: String,
    pub x_px: f64,
    pub y_px: f64,
}

/// The values under the cursor.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify))]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(target_arch = "wasm32", tsify(rename = "ChartReadout"))]
pub struct Readout {
    pub x: f64,
    pub x_unit: String,
    #[cfg_attr(target_arch = "wasm32", tsify(type = "ChartSample[]"))]
    pub samples: Vec<Sample>,
    /// The heat-map cell under the cursor (heat maps, when the cursor's y is given).
    #[cfg_attr(target_arch = "wasm32", tsify(type = "HeatMapCell | null"))]
    pub cell: Option<Cell>,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(90, 90, 90),
];
const INK: RGBColor = RGBColor(27, 36, 48);
const MUTED: RGBColor = RGBColor(91, 102, 115);

fn parse_color(s: &str) -> Option<RGBColor> {
    let h = s.trim().strip_prefix('#')?;
    let v = |a: &str| u8::from_str_radix(a, 16).ok();
    match h.len() {
        6 => Some(RGBColor(v(&h[0..2])?, v(&h[2..4])?, v(&h[4..6])?)),
        3 => {
            let d = |i: usize| v(&h[i..i + 1]).map(|x| x * 17);
            Some(RGBColor(d(0)?, d(1)?, d(2)?))
        }
        _ => None,
    }
}

fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// The unit in the last `[…]` of a label.
pub fn unit_of(label: &str) -> String {
    match (label.rfind('['), label.rfind(']')) {
        (Some(a), Some(b)) if b > a => label[a + 1..b].trim().to_string(),
        _ => String::new(),
    }
}

struct Line {
    name: String,
    color: RGBColor,
    dash: Option<(f64, f64)>,
    width: f64,
    marker: Option<(Shape, f64)>,
    legend: bool,
    fill: Option<(RGBColor, f64)>,
    readout: Option<ReadoutScale>,
    z: i32,
    /// (x, y as plotted, index as sent), finite only.
    pts: Vec<(f64, f64, usize)>,
    x_sorted: bool,
}

/// A checked chart, ready to draw (any number of times, on any backend).
pub struct Chart {
    spec_x_label: String,
    spec_y_label: String,
    width: f64,
    height: f64,
    y_log: bool,
    lines: Vec<Line>,
    order: Vec<usize>,
    marks: Vec<Mark>,
    scale_bar: Option<ScaleBar>,
    grid: Option<heatmap::Grid>,
    x_range: (f64, f64),
    y_range: (f64, f64),
    frame: Option<Frame>,
}

/// A range that is never empty nor inverted.
fn padded_range(lo: f64, hi: f64, pad_frac: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= f64::EPSILON * hi.abs().max(lo.abs()).max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        return (lo - d, hi + d);
    }
    (lo - pad_frac * span, hi + pad_frac * span)
}

impl Chart {
    pub fn new(spec: ChartSpec) -> Result<Chart, PlotError> {
        let ChartSpec {
            x_label,
            y_label,
            series,
            width,
            height,
            y_from_zero,
            y_scale,
            y_db,
            marks,
            scale_bar,
            heatmap,
        } = spec;
        let y_log = y_scale == YScale::Log;
        let grid = match heatmap {
            None => None,
            Some(h) => {
                if y_log || y_db.is_some() {
                    return Err(PlotError::Invalid {
                        name: "y_scale".into(),
                        message: "a heat map has linear axes (no log or dB y axis)".into(),
                    });
                }
                Some(heatmap::Grid::new(h)?)
            }
        };
        if let Some(db) = &y_db {
            if !(db.reference.is_finite() && db.reference > 0.0) {
                return Err(PlotError::Invalid {
                    name: "y_db.reference".into(),
                    message: format!("must be a finite number > 0 (got {})", db.reference),
                });
            }
            if !(db.range_db.is_finite() && db.range_db > 0.0) {
                return Err(PlotError::Invalid {
                    name: "y_db.range_db".into(),
                    message: format!("must be a finite number > 0 (got {})", db.range_db),
                });
            }
        }
        // dB: one floor for every series, `range_db` below the largest magnitude of the chart.
        let db_floor = y_db.map(|db| {
            let top = series
                .iter()
                .flat_map(|s| s.y.iter())
                .filter(|v| v.is_finite())
                .fold(0.0_f64, |m, v| m.max(v.abs()));
            let f = if top > 0.0 {
                20.0 * (top / db.reference).log10() - db.range_db
            } else {
                -db.range_db
            };
            (db.reference, f)
        });
        let mut lines = Vec::with_capacity(series.len());
        for (i, s) in series.into_iter().enumerate() {
            if s.x.len() != s.y.len() {
                return Err(PlotError::LengthMismatch {
                    series: i,
                    x_len: s.x.len(),
                    y_len: s.y.len(),
                });
            }
            let color_of =
                |c: &Option<String>, field: &str| -> Result<Option<RGBColor>, PlotError> {
                    match c {
                        None => Ok(None),
                        Some(t) => parse_color(t).map(Some).ok_or_else(|| PlotError::Invalid {
                            name: format!("series[{i}].{field}"),
                            message: format!("not a #rrggbb colour: {t:?}"),
                        }),
                    }
                };
            let color = color_of(&s.color, "color")?.unwrap_or(PALETTE[i % PALETTE.len()]);
            let fill = match (color_of(&s.fill, "fill")?, s.fill_to) {
                (Some(c), Some(y)) if y.is_finite() => Some((c, y)),
                _ => None,
            };
            let map_y = |y: f64| match db_floor {
                Some((r, floor)) => {
                    let a = y.abs();
                    if a > 0.0 {
                        (20.0 * (a / r).log10()).max(floor)
                    } else {
                        floor
                    }
                }
                None => y,
            };
            let pts: Vec<(f64, f64, usize)> =
                s.x.iter()
                    .zip(&s.y)
                    .enumerate()
                    .filter(|(_, (x, y))| x.is_finite() && y.is_finite())
                    .map(|(k, (&x, &y))| (x, map_y(y), k))
                    .filter(|&(_, y, _)| !y_log || y > 0.0)
                    // A log axis is drawn as a linear axis of log10(y) (one code path, labelled 10ⁿ).
                    .map(|(x, y, k)| (x, if y_log { y.log10() } else { y }, k))
                    .collect();
            let x_sorted = pts.windows(2).all(|w| w[0].0 <= w[1].0);
            let width = s.width.filter(|w| w.is_finite() && *w > 0.0).unwrap_or(2.0);
            lines.push(Line {
                legend: s.legend.unwrap_or(true) && !s.name.trim().is_empty(),
                name: s.name,
                color,
                dash: s.dash.as_deref().and_then(dash_pair),
                width: width.min(20.0),
                marker: s.marker.filter(|m| *m != Shape::None).map(|m| {
                    (
                        m,
                        s.marker_size
                            .filter(|r| r.is_finite() && *r > 0.0)
                            .unwrap_or(3.0)
                            .min(20.0),
                    )
                }),
                fill,
                readout: s.readout,
                z: s.z.unwrap_or(if s.front == Some(true) { 1 } else { 0 }),
                pts,
                x_sorted,
            });
        }
        for (k, m) in marks.iter().enumerate() {
            if m.series >= lines.len() {
                return Err(PlotError::Invalid {
                    name: format!("marks[{k}].series"),
                    message: format!("no series {} (the chart has {})", m.series, lines.len()),
                });
            }
            for (field, c) in [("fill", &m.fill), ("text_color", &m.text_color)] {
                if let Some(t) = c {
                    if parse_color(t).is_none() {
                        return Err(PlotError::Invalid {
                            name: format!("marks[{k}].{field}"),
                            message: format!("not a #rrggbb colour: {t:?}"),
                        });
                    }
                }
            }
        }
        // Paint order by z, stable (an insertion sort: a few series; no sort code in the wasm).
        let mut order: Vec<usize> = Vec::with_capacity(lines.len());
        for i in 0..lines.len() {
            let at = order
                .iter()
                .position(|&j| lines[j].z > lines[i].z)
                .unwrap_or(order.len());
            order.insert(at, i);
        }

        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y, _) in lines.iter().flat_map(|l| l.pts.iter()) {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if let Some(b) = &scale_bar {
            for y in [b.y0, b.y1] {
                if y.is_finite() && x0.is_finite() && (!y_log || y > 0.0) {
                    let y = if y_log { y.log10() } else { y };
                    y0 = y0.min(y);
                    y1 = y1.max(y);
                }
            }
        }
        let (x_range, y_range) = if let Some(g) = &grid {
            // A heat map's axes span exactly its cells.
            (g.x_range(), g.y_range())
        } else if y_log {
            // Decades: log10 of the data, padded 4 %, at least ±0.3 (a factor of 2) around one value.
            let (lo, hi) = if y0.is_finite() && y1.is_finite() {
                (y0, y1)
            } else {
                (0.0, 1.0)
            };
            let (lo, hi) = if hi - lo < 1e-9 {
                (lo - 0.3, hi + 0.3)
            } else {
                padded_range(lo, hi, 0.04)
            };
            (padded_range(x0, x1, 0.0), (lo, hi))
        } else {
            let y_from_zero = y_from_zero && y_db.is_none();
            if y_from_zero && y0 > 0.0 {
                y0 = 0.0;
            }
            let (y0p, y1p) = padded_range(y0, y1, 0.06);
            // An axis asked to start at zero starts exactly there (no padding below).
            let y0p = if y_from_zero && y0 == 0.0 && y1p > 0.0 {
                0.0
            } else {
                y0p
            };
            (padded_range(x0, x1, 0.0), (y0p, y1p))
        };
        Ok(Chart {
            spec_x_label: x_label,
            spec_y_label: y_label,
            width: if width.is_finite() {
                width.round().clamp(120.0, 4000.0)
            } else {
                640.0
            },
            height: if height.is_finite() {
                height.round().clamp(100.0, 4000.0)
            } else {
                320.0
            },
            y_log,
            lines,
            order,
            marks,
            scale_bar,
            grid,
            x_range,
            y_range,
            frame: None,
        })
    }

    /// The frame of the last draw.
    pub fn frame(&self) -> Option<&Frame> {
        self.frame.as_ref()
    }

    /// The plot size in CSS px (from the spec, clamped).
    pub fn size(&self) -> (f64, f64) {
        (self.width, self.height)
    }

    fn layout(&self, opts: &FigureOptions, m: &dyn Measure) -> Layout {
        let w = self.width;
        let cap_lines = if opts.caption.trim().is_empty() {
            vec![]
        } else {
            wrap(&opts.caption, w - 20.0, 13.0, true, m)
        };
        let foot_lines = if opts.footer.trim().is_empty() {
            vec![]
        } else {
            wrap(&opts.footer, w - 20.0, 10.0, false, m)
        };
        let mut rows: Vec<Vec<(usize, f64)>> = vec![];
        if opts.legend {
            let mut row = vec![];
            let mut used = 0.0;
            for (i, l) in self.lines.iter().enumerate().filter(|(_, l)| l.legend) {
                let iw = 22.0 + 5.0 + m.text_size(&l.name, 11.5, false).0 + 14.0;
                if !row.is_empty() && used + iw > w - 20.0 {
                    rows.push(std::mem::take(&mut row));
                    used = 0.0;
                }
                row.push((i, 10.0 + used));
                used += iw;
            }
            if !row.is_empty() {
                rows.push(row);
            }
        }
        let top = if cap_lines.is_empty() {
            0.0
        } else {
            cap_lines.len() as f64 * 17.0 + 4.0
        };
        let legend_h = if rows.is_empty() {
            0.0
        } else {
            rows.len() as f64 * 17.0 + 4.0
        };
        let foot_h = if foot_lines.is_empty() {
            0.0
        } else {
            foot_lines.len() as f64 * 13.0 + 5.0
        };
        Layout {
            cap_lines,
            foot_lines,
            rows,
            top,
            bottom: legend_h + foot_h,
            legend_h,
        }
    }

    /// The figure size in CSS px for these options (plot + caption, legend, footer).
    pub fn figure_size(&self, opts: &FigureOptions, m: &dyn Measure) -> (f64, f64) {
        let l = self.layout(opts, m);
        (self.width, l.top + self.height + l.bottom)
    }

    /// Draw the figure on `area` and keep its frame for [`Chart::readout`] (the chart on the page).
    pub fn draw<DB: DrawingBackend>(
        &mut self,
        area: &DrawingArea<DB, Shift>,
        kind: Kind,
        m: &dyn Measure,
        opts: &FigureOptions,
    ) -> Result<Frame, PlotError> {
        let f = self.draw_figure(area, kind, m, opts)?;
        self.frame = Some(f.clone());
        Ok(f)
    }

    /// Draw the figure on `area` (which must be `figure_size × scale` device pixels) without
    /// replacing the frame the readout uses (exports).
    pub fn draw_figure<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        kind: Kind,
        m: &dyn Measure,
        opts: &FigureOptions,
    ) -> Result<Frame, PlotError> {
        let s = opts
            .scale
            .filter(|s| s.is_finite())
            .unwrap_or(1.0)
            .clamp(0.5, 4.0);
        let lay = self.layout(opts, m);
        let px = |v: f64| (v * s).round() as i32;
        let font = |size: f64| (FAMILY, kind.font_size(size * s));
        area.fill(&WHITE).map_err(draw_err)?;
        for (i, line) in lay.cap_lines.iter().enumerate() {
            area.draw_text(
                line,
                &font(13.0).into_font().style(FontStyle::Bold).color(&INK),
                (px(10.0), px(3.0 + 17.0 * i as f64)),
            )
            .map_err(draw_err)?;
        }
        let (_, rest) = area.split_vertically(px(lay.top));
        let (plot_area, _) = rest.split_vertically(px(self.height));
        let (x0, x1) = self.x_range;
        let (y0, y1) = self.y_range;
        let xfmt = tick_formatter(x1 - x0);
        let yfmt = tick_formatter(y1 - y0);
        let y_log = self.y_log;
        let ylab = |v: f64| if y_log { fmt_decade(v) } else { yfmt(v) };
        // The y label area fits the widest tick label (ends and middle are the candidates).
        let tick_w = [y0, y1, 0.5 * (y0 + y1), y0 + 0.9 * (y1 - y0)]
            .iter()
            .map(|&v| m.text_size(&ylab(v), 12.0, false).0)
            .fold(0.0_f64, f64::max);
        let y_area = (tick_w + 14.0 + 20.0).max(48.0);
        let x_labels = ((self.width - y_area) / 80.0).floor().clamp(2.0, 12.0) as usize;
        let y_labels = (self.height / 45.0).floor().clamp(3.0, 10.0) as usize;
        let mut b = ChartBuilder::on(&plot_area);
        let heat = self.grid.is_some();
        b.margin_top(px(if heat { 24.0 } else { 10.0 }))
            .margin_right(px(if heat { heatmap::BAR_ROOM } else { 16.0 }))
            .margin_left(px(4.0))
            .margin_bottom(px(4.0))
            .x_label_area_size(px(40.0))
            .y_label_area_size(px(y_area));
        let mut ctx = b.build_cartesian_2d(x0..x1, y0..y1).map_err(draw_err)?;
        let ylabf = |v: &f64| ylab(*v);
        let xlabf = |v: &f64| xfmt(*v);
        ctx.configure_mesh()
            .x_desc(&self.spec_x_label)
            .y_desc(&self.spec_y_label)
            .x_labels(x_labels)
            .y_labels(y_labels)
            .x_label_formatter(&xlabf)
            .y_label_formatter(&ylabf)
            .label_style(font(12.0))
            .axis_desc_style(font(13.0))
            .light_line_style(RGBColor(238, 238, 238))
            .bold_line_style(RGBColor(222, 222, 222))
            .axis_style(
                ShapeStyle::from(RGBColor(120, 120, 120)).stroke_width(px(1.0).max(1) as u32),
            )
            .set_all_tick_mark_size(px(4.0))
            .draw()
            .map_err(draw_err)?;
        let corners = (ctx.backend_coord(&(x0, y1)), ctx.backend_coord(&(x1, y0)));
        let frame = self.draw_body(&ctx, corners, s, kind, m)?;
        let mut frame = frame;
        if let (Some(g), Some(hf)) = (&self.grid, frame.heatmap.as_mut()) {
            hf.bar = g.draw_bar(&plot_area, corners, s, kind)?;
        }
        // Legend below the plot (figures), then the footer.
        let base = lay.top + self.height;
        for (r, row) in lay.rows.iter().enumerate() {
            let y = base + 12.0 + 17.0 * r as f64;
            for &(i, x) in row {
                let l = &self.lines[i];
                let st =
                    ShapeStyle::from(l.color).stroke_width((l.width * s).round().max(1.0) as u32);
                path(
                    area,
                    vec![(px(x), px(y - 4.0)), (px(x + 22.0), px(y - 4.0))],
                    l.dash,
                    st,
                    s,
                )?;
                area.draw_text(
                    &l.name,
                    &TextStyle::from(font(11.5))
                        .pos(Pos::new(HPos::Left, VPos::Center))
                        .color(&INK),
                    (px(x + 27.0), px(y - 4.0)),
                )
                .map_err(draw_err)?;
            }
        }
        for (i, line) in lay.foot_lines.iter().enumerate() {
            let y = base + lay.legend_h + 13.0 * (i as f64) + 2.0;
            area.draw_text(
                line,
                &font(10.0).into_font().color(&MUTED),
                (px(10.0), px(y)),
            )
            .map_err(draw_err)?;
        }
        frame.width_px = self.width;
        frame.height_px = lay.top + self.height + lay.bottom;
        frame.scale = s;
        frame.legend_entries = lay.rows.iter().map(Vec::len).sum();
        area.present().map_err(draw_err)?;
        Ok(frame)
    }

    fn draw_body<DB: DrawingBackend>(
        &self,
        ctx: &ChartContext<'_, DB, Xy>,
        corners: ((i32, i32), (i32, i32)),
        s: f64,
        kind: Kind,
        m: &dyn Measure,
    ) -> Result<Frame, PlotError> {
        // Everything is drawn in pixels on the plot area (one instantiation of each element type:
        // a smaller wasm), at the positions plotters' coordinates give.
        let area = ctx.plotting_area().strip_coord_spec();
        let (ax, ay) = {
            let (xr, yr) = area.get_pixel_range();
            (xr.start, yr.start)
        };
        let to_px = |x: f64, y: f64| {
            let (bx, by) = ctx.backend_coord(&(x, y));
            (bx - ax, by - ay)
        };
        let stroke = |l: &Line| {
            ShapeStyle::from(l.color).stroke_width((l.width * s).round().max(1.0) as u32)
        };
        let cells = match &self.grid {
            Some(g) => Some(g.draw_cells(&area, &to_px, s)?),
            None => None,
        };
        for &i in &self.order {
            let l = &self.lines[i];
            let pts: Vec<(i32, i32)> = l.pts.iter().map(|&(x, y, _)| to_px(x, y)).collect();
            if let Some((c, base)) = l.fill {
                if pts.len() >= 2 {
                    let (lo, hi) = self.y_range;
                    let base = if self.y_log {
                        if base > 0.0 {
                            base.log10()
                        } else {
                            lo
                        }
                    } else {
                        base
                    };
                    let b = to_px(0.0, base.clamp(lo, hi)).1;
                    let mut poly = pts.clone();
                    poly.push((pts[pts.len() - 1].0, b));
                    poly.push((pts[0].0, b));
                    area.draw(&Polygon::new(poly, c.filled()))
                        .map_err(draw_err)?;
                }
            }
            path(&area, pts.clone(), l.dash, stroke(l), s)?;
            if let Some((_, r)) = l.marker {
                let r = (r * s).round().max(1.0) as i32;
                for &p in &pts {
                    area.draw(&Circle::new(p, r, l.color.filled()))
                        .map_err(draw_err)?;
                }
            }
        }
        let ((left, top), (right, bottom)) = corners;
        let to_css = |v: i32| v as f64 / s;
        let mut labels: Vec<PlacedLabel> = vec![];
        let mut markers = vec![];
        for mk in &self.marks {
            let l = &self.lines[mk.series];
            let Ok(k) = l.pts.binary_search_by_key(&mk.index, |p| p.2) else {
                continue;
            };
            let (x, y, _) = l.pts[k];
            let (bx, by) = ctx.backend_coord(&(x, y));
            if mk.shape == Shape::Circle {
                let r = (mk
                    .r
                    .filter(|r| r.is_finite() && *r > 0.0)
                    .unwrap_or(4.5)
                    .min(20.0)
                    * s)
                    .round() as i32;
                let fill = mk.fill.as_deref().and_then(parse_color).unwrap_or(WHITE);
                draw_circle_px(&area, (bx - ax, by - ay), r, fill, l.color, s)?;
                markers.push(PlacedMarker {
                    series: mk.series,
                    index: mk.index,
                    x_px: to_css(bx),
                    y_px: to_css(by),
                    kind: mk.kind.clone(),
                });
            }
            if let Some(text) = mk.label.as_deref().filter(|t| !t.is_empty()) {
                // A label that would sit on one already placed goes up a line (up to three), else
                // it is left out (the peak lists name every peak).
                let (cx, cy) = (to_css(bx), to_css(by));
                let tw = m.text_size(text, 10.5, false).0;
                let hits = |ty: f64, placed: &[PlacedLabel]| {
                    placed.iter().any(|p| {
                        (p.x_px - cx).abs() < (p.width_px + tw) / 2.0 + 4.0
                            && (p.y_px - ty).abs() < 12.0
                    })
                };
                let mut ty = cy - 8.0;
                for _ in 0..3 {
                    if !hits(ty, &labels) {
                        break;
                    }
                    let lowest = labels
                        .iter()
                        .filter(|p| {
                            (p.x_px - cx).abs() < (p.width_px + tw) / 2.0 + 4.0
                                && (p.y_px - ty).abs() < 12.0
                        })
                        .map(|p| p.y_px)
                        .fold(f64::INFINITY, f64::min);
                    ty = lowest - 12.0;
                }
                if ty >= to_css(top) + 9.0 && !hits(ty, &labels) {
                    let color = mk
                        .text_color
                        .as_deref()
                        .and_then(parse_color)
                        .unwrap_or(l.color);
                    halo_text(
                        ctx,
                        text,
                        (px_i(cx, s), px_i(ty, s)),
                        kind.font_size(10.5 * s),
                        color,
                        s,
                    )?;
                    labels.push(PlacedLabel {
                        text: text.to_string(),
                        x_px: cx,
                        y_px: ty,
                        width_px: tw,
                        color: hex(color),
                        background: None,
                        series: Some(mk.series),
                        kind: mk.kind.clone(),
                    });
                }
            }
        }
        if let Some(bar) = &self.scale_bar {
            let (x0, x1) = self.x_range;
            let x = bar
                .x
                .filter(|x| x.is_finite())
                .unwrap_or(x1 - 0.04 * (x1 - x0));
            if bar.y0.is_finite()
                && bar.y1.is_finite()
                && (!self.y_log || bar.y0 > 0.0 && bar.y1 > 0.0)
            {
                let ty = |y: f64| if self.y_log { y.log10() } else { y };
                let (bx, b0) = ctx.backend_coord(&(x, ty(bar.y0)));
                let (_, b1) = ctx.backend_coord(&(x, ty(bar.y1)));
                let root = ctx.plotting_area().strip_coord_spec();
                let (ax, ay) = {
                    let (xr, yr) = root.get_pixel_range();
                    (xr.start, yr.start)
                };
                let ink2 = ShapeStyle::from(INK).stroke_width((2.0 * s).round() as u32);
                let ink1 = ShapeStyle::from(INK).stroke_width((1.5 * s).round().max(1.0) as u32);
                let c = (4.0 * s).round() as i32;
                let rel = |p: (i32, i32)| (p.0 - ax, p.1 - ay);
                path(&root, vec![rel((bx, b0)), rel((bx, b1))], None, ink2, s)?;
                for yy in [b0, b1] {
                    path(
                        &root,
                        vec![rel((bx - c, yy)), rel((bx + c, yy))],
                        None,
                        ink1,
                        s,
                    )?;
                }
                if !bar.label.is_empty() {
                    let ly = (b0 + b1) / 2;
                    let tw = m.text_size(&bar.label, 11.0, false).0;
                    halo_text_anchored(
                        ctx,
                        &bar.label,
                        (bx - (7.0 * s) as i32, ly),
                        kind.font_size(11.0 * s),
                        INK,
                        s,
                        HPos::Right,
                    )?;
                    labels.push(PlacedLabel {
                        text: bar.label.clone(),
                        x_px: to_css(bx) - 7.0 - tw / 2.0,
                        y_px: to_css(ly),
                        width_px: tw,
                        color: hex(INK),
                        background: None,
                        series: None,
                        kind: Some("scale_bar".into()),
                    });
                }
            }
        }
        let heat = match (&self.grid, cells) {
            (Some(g), Some((drawn, missing, flagged))) => {
                labels.extend(g.draw_points(&area, &to_px, s, kind, m)?);
                Some(HeatFrame {
                    nx: g.x.len(),
                    ny: g.y.len(),
                    cells_drawn: drawn,
                    cells_missing: missing,
                    cells_flagged: flagged,
                    value_range: [g.lo, g.hi],
                    value_label: g.label.clone(),
                    value_unit: unit_of(&g.label),
                    bar: Rect::default(),
                })
            }
            _ => None,
        };
        let mut paint = vec![0; self.lines.len()];
        for (rank, &i) in self.order.iter().enumerate() {
            paint[i] = rank;
        }
        Ok(Frame {
            width_px: self.width,
            height_px: self.height,
            scale: s,
            plot: Rect {
                left_px: to_css(left),
                top_px: to_css(top),
                right_px: to_css(right),
                bottom_px: to_css(bottom),
            },
            x_range: [self.x_range.0, self.x_range.1],
            y_range: if self.y_log {
                [10f64.powf(self.y_range.0), 10f64.powf(self.y_range.1)]
            } else {
                [self.y_range.0, self.y_range.1]
            },
            y_log: self.y_log,
            x_label: self.spec_x_label.clone(),
            y_label: self.spec_y_label.clone(),
            x_unit: unit_of(&self.spec_x_label),
            y_unit: unit_of(&self.spec_y_label),
            series: self
                .lines
                .iter()
                .enumerate()
                .map(|(i, l)| SeriesKey {
                    name: l.name.clone(),
                    color: hex(l.color),
                    dash: l.dash.map(|(a, b)| [a, b]),
                    width: l.width,
                    legend: l.legend,
                    points: l.pts.len(),
                    paint_order: paint[i],
                })
                .collect(),
            labels,
            markers,
            legend_entries: 0,
            heatmap: heat,
        })
    }

    /// The sample of every series nearest (in x) to the cursor at `x_px` (CSS px from the
    /// figure's left edge), after a draw; `None` before the first draw or off the plot area.
    pub fn readout(&self, x_px: f64) -> Option<Readout> {
        self.readout_at(x_px, None)
    }

    /// As [`Chart::readout`], and on a heat map with the cursor's `y_px` (CSS px from the figure's
    /// top) also the cell under the cursor (`None` off the cells).
    pub fn readout_at(&self, x_px: f64, cursor_y_px: Option<f64>) -> Option<Readout> {
        let f = self.frame.as_ref()?;
        let p = f.plot;
        if !(x_px.is_finite() && p.right_px > p.left_px)
            || x_px < p.left_px - 4.0
            || x_px > p.right_px + 4.0
        {
            return None;
        }
        let (x0, x1) = self.x_range;
        let x = x0 + (x_px - p.left_px) / (p.right_px - p.left_px) * (x1 - x0);
        let (y0, y1) = self.y_range;
        let y_px = |y: f64| p.bottom_px + (y - y0) / (y1 - y0) * (p.top_px - p.bottom_px);
        let x_to_px = |v: f64| p.left_px + (v - x0) / (x1 - x0) * (p.right_px - p.left_px);
        let samples = self
            .lines
            .iter()
            .enumerate()
            .filter_map(|(i, l)| {
                let k = nearest(&l.pts, x, l.x_sorted)?;
                let (sx, sy_drawn, idx) = l.pts[k];
                let sy = if self.y_log {
                    10f64.powf(sy_drawn)
                } else {
                    sy_drawn
                };
                let (value, unit) = match &l.readout {
                    Some(r) => (
                        (sy - r.offset) * r.factor,
                        r.unit.clone().unwrap_or_else(|| f.y_unit.clone()),
                    ),
                    None => (sy, f.y_unit.clone()),
                };
                Some(Sample {
                    series: i,
                    name: l.name.clone(),
                    color: hex(l.color),
                    index: idx,
                    x: sx,
                    y: sy,
                    value,
                    unit,
                    x_px: x_to_px(sx),
                    y_px: y_px(sy_drawn),
                })
            })
            .collect();
        let cell = match (&self.grid, cursor_y_px) {
            (Some(g), Some(yp)) if yp.is_finite() && p.bottom_px > p.top_px => {
                let yv = y0 + (p.bottom_px - yp) / (p.bottom_px - p.top_px) * (y1 - y0);
                g.cell_at(x, yv)
            }
            _ => None,
        };
        Some(Readout {
            x,
            x_unit: f.x_unit.clone(),
            samples,
            cell,
        })
    }

    /// The figure as an SVG document (SVG backend), and its frame.
    pub fn svg(&self, opts: &FigureOptions, m: &dyn Measure) -> Result<(String, Frame), PlotError> {
        let s = opts
            .scale
            .filter(|s| s.is_finite())
            .unwrap_or(1.0)
            .clamp(0.5, 4.0);
        let (w, h) = self.figure_size(opts, m);
        let mut buf = String::new();
        let frame = {
            let backend = Measured {
                inner: backend::Inner::Svg(SVGBackend::with_string(
                    &mut buf,
                    ((w * s).round() as u32, (h * s).round() as u32),
                )),
                measure: m,
                kind: Kind::Svg,
            };
            let root = backend.into_drawing_area();
            self.draw_figure(&root, Kind::Svg, m, opts)?
        };
        if let Some(meta) = &opts.metadata {
            if let Some(end) = buf.find('>') {
                buf.insert_str(
                    end + 1,
                    &format!(
                        "\n<metadata id=\"geardyn-provenance\">{}</metadata>",
                        xml_escape(meta)
                    ),
                );
            }
        }
        Ok((buf, frame))
    }
}

type Xy =
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>;

struct Layout {
    cap_lines: Vec<String>,
    foot_lines: Vec<String>,
    rows: Vec<Vec<(usize, f64)>>,
    top: f64,
    bottom: f64,
    legend_h: f64,
}

use plotters::style::text_anchor::{HPos, Pos, VPos};

fn px_i(v: f64, s: f64) -> i32 {
    (v * s).round() as i32
}

fn xml_escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Nearest point in x (binary search when the series is sorted in x).
fn nearest(pts: &[(f64, f64, usize)], x: f64, sorted: bool) -> Option<usize> {
    if pts.is_empty() {
        return None;
    }
    if sorted {
        let k = pts.partition_point(|p| p.0 < x);
        return Some(match k {
            0 => 0,
            k if k >= pts.len() => pts.len() - 1,
            k => {
                if (pts[k].0 - x).abs() < (x - pts[k - 1].0).abs() {
                    k
                } else {
                    k - 1
                }
            }
        });
    }
    (0..pts.len()).min_by(|&a, &b| (pts[a].0 - x).abs().total_cmp(&(pts[b].0 - x).abs()))
}

/// Tick labels with as many decimals as the tick step needs (plotters' default prints "1500.0").
fn tick_formatter(span: f64) -> impl Fn(f64) -> String {
    let step = if span.is_finite() && span > 0.0 {
        span / 8.0
    } else {
        1.0
    };
    let dec = ((-step.log10()).ceil() + 1.0).clamp(0.0, 10.0) as usize;
    move |v: f64| {
        let t = format!("{v:.dec$}");
        let t = if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        };
        if t == "-0" {
            "0".into()
        } else {
            t
        }
    }
}

/// A log axis tick at exponent `e`: `10ⁿ` values at whole decades, nothing between.
fn fmt_decade(e: f64) -> String {
    if !e.is_finite() || (e - e.round()).abs() > 1e-6 {
        return String::new();
    }
    let v = 10f64.powi(e.round() as i32);
    if (1e-3..1e5).contains(&v) {
        let dec = (-e.floor()).max(0.0) as usize;
        format!("{v:.dec$}")
    } else {
        format!("1e{}", e.round() as i32)
    }
}

/// Greedy word wrap to `max_w` px of `size` text, at spaces.
fn wrap(text: &str, max_w: f64, size: f64, bold: bool, m: &dyn Measure) -> Vec<String> {
    let mut lines: Vec<String> = vec![];
    let mut cur = String::new();
    for w in text.split(' ').filter(|w| !w.is_empty()) {
        let cand = if cur.is_empty() {
            w.to_string()
        } else {
            format!("{cur} {w}")
        };
        if cur.is_empty() || m.text_size(&cand, size, bold).0 <= max_w {
            cur = cand;
        } else {
            lines.push(std::mem::replace(&mut cur, w.to_string()));
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

/// A polyline in pixels, solid or dashed `(on, off)` px.
fn path<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pts: Vec<(i32, i32)>,
    dash: Option<(f64, f64)>,
    st: ShapeStyle,
    s: f64,
) -> Result<(), PlotError> {
    match dash {
        Some((on, off)) => area.draw(&DashedPathElement::new(
            pts,
            (on * s).max(1.0),
            (off * s).max(1.0),
            st,
        )),
        None => area.draw(&PathElement::new(pts, st)),
    }
    .map_err(draw_err)
}

/// A white-filled circle with a coloured ring at backend pixel `c`.
fn draw_circle_px<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    rel: (i32, i32),
    r: i32,
    fill: RGBColor,
    ring: RGBColor,
    s: f64,
) -> Result<(), PlotError> {
    root.draw(&Circle::new(rel, r, fill.filled()))
        .map_err(draw_err)?;
    root.draw(&Circle::new(
        rel,
        r,
        ShapeStyle::from(ring).stroke_width((2.0 * s).round().max(1.0) as u32),
    ))
    .map_err(draw_err)
}

fn halo_text<DB: DrawingBackend>(
    ctx: &ChartContext<'_, DB, Xy>,
    text: &str,
    pos: (i32, i32),
    size: f64,
    color: RGBColor,
    s: f64,
) -> Result<(), PlotError> {
    halo_text_anchored(ctx, text, (pos.0, pos.1), size, color, s, HPos::Center)
}

/// Text with a white halo (drawn offset in white first: backends have no text stroke), anchored
/// at its baseline-ish bottom (`VPos::Bottom`) or centre for right-anchored scale labels.
fn halo_text_anchored<DB: DrawingBackend>(
    ctx: &ChartContext<'_, DB, Xy>,
    text: &str,
    pos: (i32, i32),
    size: f64,
    color: RGBColor,
    s: f64,
    h: HPos,
) -> Result<(), PlotError> {
    let root = ctx.plotting_area().strip_coord_spec();
    let (xr, yr) = root.get_pixel_range();
    let p = (pos.0 - xr.start, pos.1 - yr.start);
    let v = if matches!(h, HPos::Center) {
        VPos::Bottom
    } else {
        VPos::Center
    };
    let d = (1.5 * s).round().max(1.0) as i32;
    let halo = TextStyle::from((FAMILY, size))
        .pos(Pos::new(h, v))
        .color(&WHITE);
    let ink = TextStyle::from((FAMILY, size))
        .pos(Pos::new(h, v))
        .color(&color);
    for (dx, dy) in [
        (-d, 0),
        (d, 0),
        (0, -d),
        (0, d),
        (-d, -d),
        (d, d),
        (-d, d),
        (d, -d),
    ] {
        root.draw_text(text, &halo, (p.0 + dx, p.1 + dy))
            .map_err(draw_err)?;
    }
    root.draw_text(text, &ink, p).map_err(draw_err)
}

/// Draw `spec` as an SVG figure with the table text metrics (native; tests, the CLI).
pub fn svg(spec: ChartSpec, opts: &FigureOptions) -> Result<(String, Frame), PlotError> {
    Chart::new(spec)?.svg(opts, &backend::TableMeasure)
}

#[cfg(test)]
mod tests;
