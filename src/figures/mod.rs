//! The figures of both fronts, drawn with plotters on any `DrawingBackend`: the page's `<canvas>`
//! elements (plotters-canvas, `web::canvas`) and SVG documents ([`Figure::svg`]: the page's SVG
//! export, the CLI's `--svg`), with their numbers as tables ([`tables`]: both fronts' CSV). One file per figure;
//! this file holds what they share: colours, fonts, the sheet a figure draws on (its area, scale
//! and record), title fitting, the house mesh style, curve helpers, and the registry of the texts
//! and plot areas drawn on each canvas (`texts`, `coords`).
//!
//! The page sizes each canvas's backing store to CSS size × devicePixelRatio; plotters thinks in
//! backing pixels, so every font size, margin and line width here is scaled by the sheet's `s`.

pub mod campbell;
pub mod fiber_sweep;
pub mod figure;
pub mod flutter;
pub mod frame;
pub mod hover;
pub mod labels;
pub mod map;
pub mod message;
pub mod mode_shapes;
pub mod modes;
pub mod phase;
pub mod required_damping;
pub mod roots;
pub mod tables;
pub mod teaching;
pub mod units;

#[cfg(test)]
mod tests;

pub use figure::Figure;
pub use hover::{nearest, speed_index_at, FlutterView, Nearest};
pub use roots::{Quantity, XAxis};
pub use tables::{campbell_table, damping_vs_phase_table, fiber_sweep_table, flutter_vs_speed_table, mode_vg_table, modes_table};
pub use units::{Damping, Units};

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::cell::{Cell, RefCell};
use std::collections::HashMap;

pub(crate) type R<T> = std::result::Result<T, String>;
/// A chart on linear axes.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

pub(crate) const INK: RGBColor = RGBColor(0x1a, 0x1a, 0x1a);
pub(crate) const MUTED: RGBColor = RGBColor(0x5c, 0x5c, 0x5c);
pub(crate) const GRID_LIGHT: RGBColor = RGBColor(0xec, 0xec, 0xec);
pub(crate) const GRID_BOLD: RGBColor = RGBColor(0xcf, 0xcf, 0xcf);
pub(crate) const MARKER: RGBColor = RGBColor(0xb2, 0x18, 0x2b);
/// Engine-order lines (light) and their labels (readable).
pub(crate) const ORDER: RGBColor = RGBColor(0xa0, 0xa0, 0xa0);
pub(crate) const ORDER_TEXT: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// The zero line of the damping plots and its note.
pub(crate) const ZERO: RGBColor = RGBColor(0x40, 0x40, 0x40);
/// The selected operating point or phase.
pub(crate) const SELECTED: RGBColor = RGBColor(0x70, 0x70, 0x70);
/// Okabe–Ito based palette (colour-blind safe, all readable on white), with a purple and an olive
/// for the ninth and tenth names (3T came out in 2T's blue).
pub(crate) const PALETTE: [RGBColor; 10] = [
    RGBColor(0x00, 0x72, 0xb2),
    RGBColor(0xd5, 0x5e, 0x00),
    RGBColor(0x00, 0x9e, 0x73),
    RGBColor(0xcc, 0x79, 0xa7),
    RGBColor(0xe6, 0x9f, 0x00),
    RGBColor(0x56, 0xb4, 0xe9),
    RGBColor(0x44, 0x44, 0x44),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0x6a, 0x3d, 0x9a),
    RGBColor(0x80, 0x80, 0x1a),
];
const FONT: &str = "sans-serif";

/// One colour per mode name in every plot (fibre sweep, Campbell, modes at rest, flutter): the
/// common names in order of their usual appearance; other names by curve index.
const NAMED: [&str; 10] = ["1F", "2F", "1L", "1T", "3F", "2T", "4F", "2L", "3T", "5F"];
pub(crate) fn label_color(label: &str, index: usize) -> RGBColor {
    NAMED.iter().position(|l| *l == label).map_or(PALETTE[index % PALETTE.len()], |i| PALETTE[i])
}

pub(crate) fn de<E: std::fmt::Debug>(e: E) -> String {
    format!("plotting failed: {e:?}")
}

pub(crate) fn font(size: f64, s: f64, color: &RGBColor) -> TextStyle<'static> {
    (FONT, size * s).into_font().color(color)
}

pub(crate) fn px(v: f64, s: f64) -> i32 {
    (v * s).round() as i32
}

/// A line width of `w` design pixels at scale `s`, at least one backing pixel.
pub(crate) fn stroke(w: f64, s: f64) -> u32 {
    (w * s).round().max(1.0) as u32
}

// ---- the sheet a figure draws on --------------------------------------------------------------------

/// What one drawing leaves for the page: the texts drawn (titles, axis titles, notes) and the
/// plot area for hover read-outs.
#[derive(Debug, Clone, Default)]
pub struct Record {
    pub texts: Vec<String>,
    pub coords: Option<[f64; 8]>,
}

/// The area a figure draws on, its scale and what the drawing records.
pub struct Sheet<DB: DrawingBackend> {
    pub root: DrawingArea<DB, Shift>,
    /// Backing pixels per design pixel: the pixel ratio times the projector mode's factor.
    pub s: f64,
    /// Backing pixels kept free on each side of a centred title (the page's PNG/CSV buttons).
    pub reserve: f64,
    /// Height [backing px] of the buttons over the top right (0: none over the drawing).
    pub tools_height: f64,
    record: RefCell<Record>,
}

impl<DB: DrawingBackend> Sheet<DB> {
    /// A sheet on `root`, cleared to white: `pixel_ratio` backing pixels per CSS pixel, and the
    /// page's buttons `tools_css` [CSS px] wide over its top right (0: none).
    pub fn new(root: DrawingArea<DB, Shift>, pixel_ratio: f64, tools_css: f64) -> R<Self> {
        root.fill(&WHITE).map_err(de)?;
        let ratio = pixel_ratio.clamp(0.5, 4.0);
        // The projector mode scales every text, line width and margin by the same factor.
        let s = ratio * PRESENTATION.with(|p| p.get());
        let (reserve, tools_height) =
            if tools_css > 0.0 { (tools_css * ratio + 4.0 * s, TOOLS_CSS_HEIGHT * ratio) } else { (4.0 * s, 0.0) };
        Ok(Sheet { root, s, reserve, tools_height, record: RefCell::new(Record::default()) })
    }

    /// Remember a text drawn (titles, axis titles, notes) for `texts`.
    pub fn note(&self, text: impl Into<String>) {
        self.record.borrow_mut().texts.push(text.into());
    }

    /// Keep the plot area of `chart` for hover read-outs (`coords`).
    pub fn remember<X, Y>(&self, chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>)
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let (px_, py_) = chart.plotting_area().get_pixel_range();
        let (xr, yr) = (chart.x_range(), chart.y_range());
        self.record.borrow_mut().coords =
            Some([px_.start as f64, px_.end as f64, py_.start as f64, py_.end as f64, xr.start, xr.end, yr.start, yr.end]);
    }

    /// Finish the drawing: present it and hand back what it recorded.
    pub fn finish(self) -> R<Record> {
        self.root.present().map_err(de)?;
        Ok(self.record.into_inner())
    }

    /// The record so far (for a drawing that failed half-way).
    pub fn take_record(&self) -> Record {
        self.record.take()
    }

    /// The style of a title centred over `area` (`size`), shrunk in half points until it clears
    /// the page's buttons on the right (the same width kept free on the left, as it is centred)
    /// and `margin` pixels each side; notes "title fits: …" or, at `min_size`, "title clipped: …"
    /// for the browser test.
    pub fn fit_title(&self, area: &DrawingArea<DB, Shift>, text: &str, size: f64, min_size: f64, margin: f64) -> R<TextStyle<'static>> {
        let avail = area.dim_in_pixel().0 as f64 - 2.0 * margin.max(self.reserve);
        let mut sz = size;
        loop {
            let w = area.estimate_text_size(text, &font(sz, self.s, &INK)).map_err(de)?.0 as f64;
            if w <= avail {
                self.note(format!("title fits: {text}"));
                return Ok(font(sz, self.s, &INK));
            }
            if sz <= min_size {
                self.note(format!("title clipped: {text}"));
                return Ok(font(sz, self.s, &INK));
            }
            sz -= 0.5;
        }
    }
}

// ---- page settings -----------------------------------------------------------------------------------

/// Width [CSS px] of the page's PNG/CSV buttons at the top right of every canvas.
const TOOLS_CSS_PX: f64 = 86.0;
/// Height [CSS px] the page's PNG/CSV buttons take from the top of a canvas: their top margin and
/// one row of buttons (measured in Chromium: 23.8 px, 28.3 px in the projector mode's larger font).
const TOOLS_CSS_HEIGHT: f64 = 29.0;

thread_local! {
    /// The projector mode's factor on texts, lines and margins (1: normal; `set_presentation`).
    static PRESENTATION: Cell<f64> = const { Cell::new(1.0) };
    /// Width [CSS px] the page's PNG/CSV buttons take over the top right of a canvas (0 when the
    /// page puts them above the canvas, as on a phone; `set_title_reserve`).
    static TITLE_RESERVE: Cell<f64> = const { Cell::new(TOOLS_CSS_PX) };
    static COORDS: RefCell<HashMap<String, [f64; 8]>> = RefCell::new(HashMap::new());
    static TEXTS: RefCell<HashMap<String, Vec<String>>> = RefCell::new(HashMap::new());
}

/// Tell the plots how wide [CSS px] the PNG/CSV buttons over a canvas's top right are.
pub fn set_title_reserve(css_px: f64) {
    TITLE_RESERVE.with(|r| r.set(if css_px.is_finite() { css_px.clamp(0.0, 400.0) } else { TOOLS_CSS_PX }));
}

/// The width [CSS px] of the page's buttons over a canvas (`set_title_reserve`).
pub fn title_reserve() -> f64 {
    TITLE_RESERVE.with(|r| r.get())
}

/// Set the projector mode's factor on texts, lines and margins (clamped to 1 … 2).
pub fn set_presentation(factor: f64) {
    let f = if factor.is_finite() { factor.clamp(1.0, 2.0) } else { 1.0 };
    PRESENTATION.with(|p| p.set(f));
}

// ---- the registry of what each canvas shows ----------------------------------------------------------

/// Keep what a drawing on canvas `id` recorded: its texts, and its plot area (or none).
pub fn keep(id: &str, record: Record) {
    TEXTS.with(|m| m.borrow_mut().insert(id.to_string(), record.texts));
    COORDS.with(|m| match record.coords {
        Some(c) => m.borrow_mut().insert(id.to_string(), c),
        None => m.borrow_mut().remove(id),
    });
}

/// The texts (titles, axis titles, notes, onset labels) of the last drawing on canvas `id`.
pub fn texts(id: &str) -> Vec<String> {
    TEXTS.with(|m| m.borrow().get(id).cloned().unwrap_or_default())
}

/// The plot area of the last drawing on canvas `id`: [left, right, top, bottom] in backing pixels
/// and [x at left, x at right, y at bottom, y at top] in the plot's units.
pub fn coords(id: &str) -> Option<[f64; 8]> {
    COORDS.with(|m| m.borrow().get(id).copied())
}

// ---- the mesh and the curves ---------------------------------------------------------------------------

/// The page's mesh style: labels at `size` and axis titles one point larger (both scaled by `s`),
/// light and bold grid lines, ink axes.
pub(crate) trait HouseStyle {
    fn house_style(&mut self, size: f64, s: f64) -> &mut Self;
}

impl<X: Ranged, Y: Ranged, DB: DrawingBackend> HouseStyle for plotters::chart::MeshStyle<'_, '_, X, Y, DB> {
    fn house_style(&mut self, size: f64, s: f64) -> &mut Self {
        self.label_style(font(size, s, &INK))
            .axis_desc_style(font(size + 1.0, s, &INK))
            .light_line_style(GRID_LIGHT)
            .bold_line_style(GRID_BOLD)
            .axis_style(INK)
    }
}

/// Decimals for tick labels of an axis spanning 0 … `max`.
pub(crate) fn decimals(max: f64) -> usize {
    if !max.is_finite() || max <= 0.0 {
        return 0;
    }
    (2 - max.log10().floor() as i64).clamp(0, 4) as usize
}

/// Upper limit of a frequency axis: 8 % above the largest finite value.
pub(crate) fn y_limit<'a>(values: impl Iterator<Item = &'a f64>) -> f64 {
    let m = values.copied().filter(|v| v.is_finite()).fold(0.0_f64, f64::max);
    if m > 0.0 {
        m * 1.08
    } else {
        1.0
    }
}

/// The range of the finite values `xs`, widened to at least 1 (0 … 1 when there are none).
pub(crate) fn x_range(xs: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut x0, mut x1) = xs.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !(x0.is_finite() && x1.is_finite()) {
        (x0, x1) = (0.0, 1.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    (x0, x1)
}

/// Split a curve at non-finite values so that NaN gaps are not drawn.
pub(crate) fn segments(points: impl Iterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (x, y) in points {
        if x.is_finite() && y.is_finite() {
            out.last_mut().unwrap().push((x, y));
        } else if !out.last().unwrap().is_empty() {
            out.push(Vec::new());
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

/// Draw `points` as solid (or `dashed`) line segments split at NaN gaps; returns the backing-pixel
/// position of the last finite point (where the curve's end label goes).
pub(crate) fn draw_curve<DB: DrawingBackend, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    points: impl Iterator<Item = (f64, f64)>,
    style: ShapeStyle,
    dashed: Option<(i32, i32)>,
) -> R<Option<(i32, i32)>>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let segs = segments(points);
    for seg in &segs {
        match dashed {
            Some((size, spacing)) => chart.draw_series(DashedLineSeries::new(seg.iter().copied(), size, spacing, style)).map_err(de)?,
            None => chart.draw_series(LineSeries::new(seg.iter().copied(), style)).map_err(de)?,
        };
    }
    Ok(segs.last().and_then(|seg| seg.last()).map(|p| chart.backend_coord(p)))
}

/// The natural-frequency curves of the structural figures, one per mode name of `labels` (each
/// noted as "curve …" for the browser test) in the mode's colour, `points(k)` giving curve k;
/// with `dot`, dots of that radius on coarse curves (at most 30 points between gaps). Returns the
/// curves' ends for their labels.
pub(crate) fn mode_curves<DB: DrawingBackend>(
    sheet: &Sheet<DB>,
    chart: &mut Chart<'_, DB>,
    labels: &[String],
    dot: Option<f64>,
    points: impl Fn(usize) -> Vec<(f64, f64)>,
) -> R<Vec<labels::End>> {
    let s = sheet.s;
    for label in labels {
        sheet.note(format!("curve {label}"));
    }
    let mut ends = Vec::new();
    for (k, label) in labels.iter().enumerate() {
        let color = label_color(label, k);
        let pts = points(k);
        if let Some((x, y)) = draw_curve(chart, pts.iter().copied(), color.stroke_width(stroke(2.0, s)), None)? {
            ends.push((x, y, label.clone(), color));
        }
        if let Some(r) = dot {
            for seg in segments(pts.into_iter()).iter().filter(|seg| seg.len() <= 30) {
                chart.draw_series(seg.iter().map(|&p| Circle::new(p, px(r, s), color.filled()))).map_err(de)?;
            }
        }
    }
    Ok(ends)
}

/// Linear interpolation of `ys` over increasing `xs` at `x` (for marker dots only).
pub(crate) fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    for i in 1..xs.len().min(ys.len()) {
        let (x0, x1) = (xs[i - 1], xs[i]);
        if (x0 <= x && x <= x1) || (x1 <= x && x <= x0) {
            let t = if x1 != x0 { (x - x0) / (x1 - x0) } else { 0.0 };
            let y = ys[i - 1] + t * (ys[i] - ys[i - 1]);
            return y.is_finite().then_some(y);
        }
    }
    None
}
