//! Drawing the studies' results with plotters on `<canvas>` elements (plotters-canvas).
//!
//! The page sizes each canvas's backing store to CSS size × devicePixelRatio; plotters thinks in
//! backing pixels, so every font size, margin and line width here is scaled by that ratio.

use super::{LiftDeficiencyData, ModeShapesData, SectionData, Solution, SolutionOnset, SolutionRoot, TailoringRowData, XAxis};
use std::cell::RefCell;
use std::collections::HashMap;
use crate::studies::{Campbell, FiberSweep, ModesReport};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::JsCast;
use web_sys::HtmlCanvasElement;

type R<T> = std::result::Result<T, String>;
type Area = DrawingArea<CanvasBackend, Shift>;

const INK: RGBColor = RGBColor(0x1a, 0x1a, 0x1a);
const MUTED: RGBColor = RGBColor(0x5c, 0x5c, 0x5c);
const GRID_LIGHT: RGBColor = RGBColor(0xec, 0xec, 0xec);
const GRID_BOLD: RGBColor = RGBColor(0xcf, 0xcf, 0xcf);
const MARKER: RGBColor = RGBColor(0xb2, 0x18, 0x2b);
/// Engine-order lines (light) and their labels (readable).
const ORDER: RGBColor = RGBColor(0xa0, 0xa0, 0xa0);
const ORDER_TEXT: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// Okabe–Ito based palette (colour-blind safe, all readable on white).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0x00, 0x72, 0xb2),
    RGBColor(0xd5, 0x5e, 0x00),
    RGBColor(0x00, 0x9e, 0x73),
    RGBColor(0xcc, 0x79, 0xa7),
    RGBColor(0xe6, 0x9f, 0x00),
    RGBColor(0x56, 0xb4, 0xe9),
    RGBColor(0x44, 0x44, 0x44),
    RGBColor(0x8c, 0x56, 0x4b),
];
const FONT: &str = "sans-serif";

/// One colour per mode name in every plot (fibre sweep, Campbell, modes at rest, flutter): the
/// common names in order of their usual appearance; other names by curve index.
const NAMED: [&str; 8] = ["1F", "2F", "1L", "1T", "3F", "2T", "4F", "2L"];
fn label_color(label: &str, index: usize) -> RGBColor {
    NAMED.iter().position(|l| *l == label).map_or(PALETTE[index % PALETTE.len()], |i| PALETTE[i])
}
/// Highest engine order drawn in the Campbell diagram.
const MAX_ORDER: u32 = 12;

fn de<E: std::fmt::Debug>(e: E) -> String {
    format!("plotting failed: {e:?}")
}

/// The canvas `id` as a plotters drawing area, and the backing-pixel scale (devicePixelRatio).
fn open(id: &str) -> R<(Area, f64)> {
    let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
    let element = document.get_element_by_id(id).ok_or_else(|| format!("no element #{id} in the page"))?;
    let canvas: HtmlCanvasElement = element.dyn_into().map_err(|_| format!("#{id} is not a <canvas>"))?;
    let css_width = canvas.client_width();
    let s = if css_width > 0 { canvas.width() as f64 / css_width as f64 } else { 1.0 };
    let backend = CanvasBackend::with_canvas_object(canvas).ok_or_else(|| format!("#{id}: no 2d context"))?;
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(de)?;
    TEXTS.with(|m| m.borrow_mut().remove(id));
    let s = s.clamp(0.5, 4.0);
    PIXEL_SCALE.with(|p| p.set(s));
    // The projector mode scales every text, line width and margin by the same factor.
    Ok((root, s * PRESENTATION.with(|p| p.get())))
}

thread_local! {
    /// The projector mode's factor on texts, lines and margins (1: normal; `set_presentation`).
    static PRESENTATION: std::cell::Cell<f64> = const { std::cell::Cell::new(1.0) };
    /// Backing pixels per CSS pixel of the canvas being drawn (the page's buttons are CSS-sized).
    static PIXEL_SCALE: std::cell::Cell<f64> = const { std::cell::Cell::new(1.0) };
    /// Width [CSS px] the page's PNG/CSV buttons take over the top right of a canvas (0 when the
    /// page puts them above the canvas, as on a phone; `set_title_reserve`).
    static TITLE_RESERVE: std::cell::Cell<f64> = const { std::cell::Cell::new(TOOLS_CSS_PX) };
}

/// Tell the plots how wide [CSS px] the PNG/CSV buttons over a canvas's top right are.
pub fn set_title_reserve(css_px: f64) {
    TITLE_RESERVE.with(|r| r.set(if css_px.is_finite() { css_px.clamp(0.0, 400.0) } else { TOOLS_CSS_PX }));
}

/// Backing pixels kept free on each side of a centred title (the buttons' width).
fn title_reserve(s: f64) -> f64 {
    let css = TITLE_RESERVE.with(|r| r.get());
    if css > 0.0 {
        css * PIXEL_SCALE.with(|p| p.get()) + 4.0 * s
    } else {
        4.0 * s
    }
}

/// Set the projector mode's factor on texts, lines and margins (clamped to 1 … 2).
pub fn set_presentation(factor: f64) {
    let f = if factor.is_finite() { factor.clamp(1.0, 2.0) } else { 1.0 };
    PRESENTATION.with(|p| p.set(f));
}

/// Width [CSS px] of the page's PNG/CSV buttons at the top right of every canvas.
const TOOLS_CSS_PX: f64 = 86.0;

/// The style of a title centred over `area` (`size` at scale `s`), shrunk until it clears the
/// PNG/CSV buttons on the right (the same width kept free on the left, as it is centred); notes
/// "title fits: …" or, below 9 pt, "title clipped: …" for the browser test.
fn fit_title(id: &str, area: &Area, text: &str, size: f64, s: f64, color: &RGBColor) -> R<TextStyle<'static>> {
    let avail = area.dim_in_pixel().0 as f64 - 2.0 * title_reserve(s);
    let mut sz = size;
    loop {
        let w = area.estimate_text_size(text, &font(sz, s, color)).map_err(de)?.0 as f64;
        if w <= avail {
            note(id, format!("title fits: {text}"));
            return Ok(font(sz, s, color));
        }
        if sz <= 9.0 {
            note(id, format!("title clipped: {text}"));
            return Ok(font(sz, s, color));
        }
        sz -= 0.5;
    }
}

fn font(size: f64, s: f64, color: &RGBColor) -> TextStyle<'static> {
    (FONT, size * s).into_font().color(color)
}

/// Decimals for tick labels of an axis spanning 0 … `max`.
fn decimals(max: f64) -> usize {
    if !max.is_finite() || max <= 0.0 {
        return 0;
    }
    (2 - max.log10().floor() as i64).clamp(0, 4) as usize
}

/// Upper limit of a frequency axis: 8 % above the largest finite value.
fn y_limit<'a>(values: impl Iterator<Item = &'a f64>) -> f64 {
    let m = values.copied().filter(|v| v.is_finite()).fold(0.0_f64, f64::max);
    if m > 0.0 {
        m * 1.08
    } else {
        1.0
    }
}

/// Split a curve at non-finite values so that NaN gaps are not drawn.
/// Curves of p-k roots (x, y, converged), one per mode: a line through the finite points, a dot
/// (radius `dot`) at a converged root, a ring at one that did not converge; returns the curves'
/// end points for their labels.
fn root_curves(
    chart: &mut ChartContext<'_, CanvasBackend, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>,
    curves: &[Vec<(f64, f64, bool)>],
    labels: &[String],
    width: u32,
    dot: f64,
    s: f64,
) -> R<Vec<(i32, i32, String, RGBColor)>> {
    let mut ends = Vec::new();
    for (r, curve) in curves.iter().enumerate() {
        let color = label_color(labels.get(r).map_or("", String::as_str), r);
        let segs = segments(curve.iter().map(|p| (p.0, p.1)));
        for seg in &segs {
            chart.draw_series(LineSeries::new(seg.iter().copied(), color.stroke_width(width))).map_err(de)?;
        }
        chart
            .draw_series(curve.iter().filter(|p| p.0.is_finite() && p.1.is_finite() && p.2).map(|&(xv, yv, _)| Circle::new((xv, yv), px(dot, s), color.filled())))
            .map_err(de)?;
        // A p-k root that did not converge: a grey cross, so that it is not read as the red ring
        // of an unstable root.
        chart
            .draw_series(curve.iter().filter(|p| p.0.is_finite() && p.1.is_finite() && !p.2).map(|&(xv, yv, _)| Cross::new((xv, yv), px(4.5, s), MUTED.stroke_width(width))))
            .map_err(de)?;
        if let Some(&(xe, ye)) = segs.last().and_then(|seg| seg.last()) {
            let (px_, py_) = chart.backend_coord(&(xe, ye));
            ends.push((px_, py_, labels.get(r).cloned().unwrap_or_default(), color));
        }
    }
    Ok(ends)
}

fn segments(points: impl Iterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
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

/// Labels at the right end of the curves, pushed apart vertically so they do not overlap.
/// `ends`: (pixel x, pixel y, label, colour).
fn end_labels(root: &Area, ends: Vec<(i32, i32, String, RGBColor)>, s: f64) -> R<()> {
    end_labels_sized(root, ends, s, 13.0)
}

fn caption_style(s: f64) -> TextStyle<'static> {
    font(16.0, s, &INK)
}

/// The page's mesh style: labels at `size` and axis titles one point larger (both scaled by `s`),
/// light and bold grid lines, ink axes.
trait HouseStyle {
    fn house_style(&mut self, size: f64, s: f64) -> &mut Self;
}

impl<X: plotters::coord::ranged1d::Ranged, Y: plotters::coord::ranged1d::Ranged> HouseStyle for plotters::chart::MeshStyle<'_, '_, X, Y, CanvasBackend> {
    fn house_style(&mut self, size: f64, s: f64) -> &mut Self {
        self.label_style(font(size, s, &INK))
            .axis_desc_style(font(size + 1.0, s, &INK))
            .light_line_style(GRID_LIGHT)
            .bold_line_style(GRID_BOLD)
            .axis_style(INK)
    }
}

fn px(v: f64, s: f64) -> i32 {
    (v * s).round() as i32
}

/// Linear interpolation of `ys` over increasing `xs` at `x` (for marker dots only).
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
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

/// Frequencies against fibre sweep (paper Fig. 5), current fibre sweep marked.
pub fn fiber_sweep(id: &str, sw: &FiberSweep, marker_deg: f64, u: Units) -> R<()> {
    let (root, s) = open(id)?;
    let mut shown = sw.clone();
    shown.points.iter_mut().flat_map(|p| p.frequencies_hz.iter_mut()).for_each(|v| *v = u.frequency(*v));
    let sw = &shown;
    let xs: Vec<f64> = sw.points.iter().map(|p| p.fiber_deg).collect();
    let (x0, x1) = match (xs.first(), xs.last()) {
        (Some(a), Some(b)) if b > a => (*a, *b),
        _ => (-90.0, 90.0),
    };
    let ymax = y_limit(sw.points.iter().flat_map(|p| p.frequencies_hz.iter()));
    let d = decimals(ymax);
    let fy = move |v: &f64| format!("{v:.d$}");
    let fx = |v: &f64| format!("{v:.0}");
    let title = format!("Natural frequencies against fibre sweep at {}", u.rotor_text(sw.rpm));
    note(id, &title);
    note(id, u.frequency_desc());
    let mut chart = ChartBuilder::on(&root)
        .caption(&title, fit_title(id, &root, &title, 16.0, s, &INK)?)
        .margin_top(px(6.0, s))
        .margin_left(px(10.0, s))
        .margin_bottom(px(8.0, s))
        .margin_right(px(52.0, s))
        .x_label_area_size(px(46.0, s))
        .y_label_area_size(px(64.0, s))
        .build_cartesian_2d(x0..x1, 0.0..ymax)
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc("Fibre sweep Λ_F [deg]")
        .y_desc(u.frequency_desc())
        .house_style(13.0, s)
        .x_labels(13)
        .y_labels(8)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(de)?;
    remember(id, &chart);
    let width = (2.0 * s).round().max(1.0) as u32;
    let mut ends = Vec::new();
    // Modes named at the slider's fibre angle (the mode shapes' names there).
    let labels = sw.labels_near(marker_deg);
    for label in &labels {
        note(id, format!("curve {label}"));
    }
    for (k, label) in labels.iter().enumerate() {
        let color = label_color(label, k);
        let pts = sw.points.iter().map(|p| (p.fiber_deg, p.frequencies_hz.get(k).copied().unwrap_or(f64::NAN)));
        let segs = segments(pts);
        for seg in &segs {
            chart.draw_series(LineSeries::new(seg.iter().copied(), color.stroke_width(width))).map_err(de)?;
        }
        if let Some(&(x, y)) = segs.last().and_then(|seg| seg.last()) {
            let (px_, py_) = chart.backend_coord(&(x, y));
            ends.push((px_, py_, label.clone(), color));
        }
    }
    if marker_deg.is_finite() {
        let m = marker_deg.clamp(x0, x1);
        chart
            .draw_series(LineSeries::new([(m, 0.0), (m, ymax)], MARKER.stroke_width(width)))
            .map_err(de)?;
        for (k, label) in labels.iter().enumerate() {
            let ys: Vec<f64> = sw.points.iter().map(|p| p.frequencies_hz.get(k).copied().unwrap_or(f64::NAN)).collect();
            if let Some(y) = interpolate(&xs, &ys, m) {
                let color = label_color(label, k);
                chart
                    .draw_series(std::iter::once(Circle::new((m, y), px(4.0, s), color.filled())))
                    .map_err(de)?;
            }
        }
        let (mx, my) = chart.backend_coord(&(m, ymax));
        let right = m > x0 + 0.75 * (x1 - x0);
        let pos = Pos::new(if right { HPos::Right } else { HPos::Left }, VPos::Top);
        let dx = if right { -px(6.0, s) } else { px(6.0, s) };
        root.draw(&Text::new(format!("Λ_F = {marker_deg:.0}°"), (mx + dx, my + px(4.0, s)), font(14.0, s, &MARKER).pos(pos)))
            .map_err(de)?;
    }
    end_labels(&root, ends, s)?;
    root.present().map_err(de)
}

/// Campbell diagram: frequencies against rotor speed with engine-order lines f = n·rpm/60.
pub fn campbell(id: &str, c: &Campbell, marker_rpm: f64, u: Units) -> R<()> {
    let (root, s) = open(id)?;
    // Display units (conversion only): rotor speed rpm or rad/s, frequency Hz or rad/s.
    let mut shown = c.clone();
    shown.rpm.iter_mut().for_each(|v| *v = u.rotor(*v));
    shown.frequencies_hz.iter_mut().flatten().for_each(|v| *v = u.frequency(*v));
    let c = &shown;
    let marker_text = u.rotor_text(marker_rpm);
    let marker_rpm = u.rotor(marker_rpm);
    let order_slope = u.frequency(1.0 / 60.0) / u.rotor(1.0);
    let xmax = c.rpm.iter().copied().filter(|v| v.is_finite()).fold(0.0_f64, f64::max);
    let xmax = if xmax > 0.0 { xmax } else { 1.0 };
    let ymax = y_limit(c.frequencies_hz.iter().flatten());
    let d = decimals(ymax);
    let dx_ = decimals(xmax);
    let fy = move |v: &f64| format!("{v:.d$}");
    let fx = move |v: &f64| format!("{v:.dx_$}");
    let title = format!("Campbell diagram at fibre sweep Λ_F = {:.0}°", c.fiber_deg);
    note(id, &title);
    note(id, u.labels().rotor_axis);
    note(id, u.frequency_desc());
    let mut chart = ChartBuilder::on(&root)
        .caption(&title, fit_title(id, &root, &title, 16.0, s, &INK)?)
        .margin_top(px(6.0, s))
        .margin_left(px(10.0, s))
        .margin_bottom(px(8.0, s))
        .margin_right(px(52.0, s))
        .x_label_area_size(px(46.0, s))
        .y_label_area_size(px(64.0, s))
        .build_cartesian_2d(0.0..xmax, 0.0..ymax)
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc(u.labels().rotor_axis)
        .y_desc(u.frequency_desc())
        .house_style(13.0, s)
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(de)?;
    remember(id, &chart);
    // Engine-order lines nP: f = n · rpm / 60 (rev/min → Hz).
    let thin = s.round().max(1.0) as u32;
    let mut last_top_label: Option<i32> = None;
    // At most 12 orders (beyond that the fan of lines only hides the modes).
    for n in 1..=MAX_ORDER {
        let f_end = n as f64 * xmax * order_slope;
        let label = format!("{n}P");
        if f_end <= ymax {
            chart
                .draw_series(DashedLineSeries::new([(0.0, 0.0), (xmax, f_end)], px(6.0, s), px(4.0, s), ORDER.stroke_width(thin)))
                .map_err(de)?;
            let (lx, ly) = chart.backend_coord(&(xmax, f_end));
            let style = font(12.0, s, &ORDER_TEXT).pos(Pos::new(HPos::Right, VPos::Bottom));
            root.draw(&Text::new(label, (lx - px(3.0, s), ly - px(3.0, s)), style)).map_err(de)?;
        } else {
            let x_exit = ymax / (n as f64 * order_slope);
            if x_exit < 0.2 * xmax {
                break;
            }
            chart
                .draw_series(DashedLineSeries::new([(0.0, 0.0), (x_exit, ymax)], px(6.0, s), px(4.0, s), ORDER.stroke_width(thin)))
                .map_err(de)?;
            let (lx, ly) = chart.backend_coord(&(x_exit, ymax));
            if last_top_label.is_none_or(|p| (p - lx).abs() >= px(26.0, s)) {
                let style = font(12.0, s, &ORDER_TEXT).pos(Pos::new(HPos::Left, VPos::Top));
                root.draw(&Text::new(label, (lx + px(3.0, s), ly + px(3.0, s)), style)).map_err(de)?;
                last_top_label = Some(lx);
            }
        }
    }
    let width = (2.0 * s).round().max(1.0) as u32;
    let mut ends = Vec::new();
    // Modes named at the rotor speed of the fibre plot and the mode shapes (`marker_rpm`; NaN: at rest).
    let labels = c.labels_near(marker_rpm);
    for label in &labels {
        note(id, format!("curve {label}"));
    }
    for (k, label) in labels.iter().enumerate() {
        let color = label_color(label, k);
        let Some(f) = c.frequencies_hz.get(k) else { continue };
        let segs = segments(c.rpm.iter().copied().zip(f.iter().copied()));
        for seg in &segs {
            chart.draw_series(LineSeries::new(seg.iter().copied(), color.stroke_width(width))).map_err(de)?;
            if seg.len() <= 30 {
                chart
                    .draw_series(seg.iter().map(|&p| Circle::new(p, px(2.5, s), color.filled())))
                    .map_err(de)?;
            }
        }
        if let Some(&(x, y)) = segs.last().and_then(|seg| seg.last()) {
            let (px_, py_) = chart.backend_coord(&(x, y));
            ends.push((px_, py_, label.clone(), color));
        }
    }
    if marker_rpm.is_finite() && marker_rpm > 0.0 && marker_rpm <= xmax {
        chart
            .draw_series(LineSeries::new([(marker_rpm, 0.0), (marker_rpm, ymax)], MARKER.stroke_width(thin)))
            .map_err(de)?;
        let (mx, my) = chart.backend_coord(&(marker_rpm, 0.0));
        let style = font(12.0, s, &MARKER).pos(Pos::new(HPos::Right, VPos::Bottom));
        let text = marker_text;
        note(id, &text);
        root.draw(&Text::new(text, (mx - px(4.0, s), my - px(4.0, s)), style))
            .map_err(de)?;
    }
    end_labels(&root, ends, s)?;
    root.present().map_err(de)
}

/// Frequencies of the modes at one setting, as a stem plot against mode number.
pub fn modes(id: &str, r: &ModesReport, title: &str, u: Units) -> R<()> {
    forget(id);
    let (root, s) = open(id)?;
    note(id, title);
    note(id, u.frequency_desc());
    let n = r.modes.len().max(1);
    let shown: Vec<f64> = r.modes.iter().map(|m| u.frequency(m.frequency_hz)).collect();
    let ymax = y_limit(shown.iter()) * 1.1;
    let d = decimals(ymax);
    let fy = move |v: &f64| format!("{v:.d$}");
    let fx = |v: &f64| if (v - v.round()).abs() < 1e-9 && *v >= 1.0 { format!("{v:.0}") } else { String::new() };
    let mut chart = ChartBuilder::on(&root)
        .caption(title, fit_title(id, &root, title, 16.0, s, &INK)?)
        .margin_top(px(6.0, s))
        .margin_left(px(10.0, s))
        .margin_bottom(px(8.0, s))
        .margin_right(px(20.0, s))
        .x_label_area_size(px(46.0, s))
        .y_label_area_size(px(64.0, s))
        .build_cartesian_2d(0.5..(n as f64 + 0.5), 0.0..ymax)
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc("Mode number")
        .y_desc(u.frequency_desc())
        .house_style(13.0, s)
        .disable_x_mesh()
        .x_labels(n + 1)
        .y_labels(8)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(de)?;
    let width = (3.0 * s).round().max(1.0) as u32;
    for (k, m) in r.modes.iter().enumerate() {
        let f = shown[k];
        if !f.is_finite() {
            continue;
        }
        let color = label_color(&m.label, k);
        let x = (k + 1) as f64;
        chart
            .draw_series(LineSeries::new([(x, 0.0), (x, f)], color.stroke_width(width)))
            .map_err(de)?;
        chart
            .draw_series(std::iter::once(Circle::new((x, f), px(5.0, s), color.filled())))
            .map_err(de)?;
        let (lx, ly) = chart.backend_coord(&(x, f));
        let style = font(13.0, s, &color).pos(Pos::new(HPos::Center, VPos::Bottom));
        let text = format!("{} {:.*} {}", m.label, decimals(f.abs()).min(3), f, u.labels().frequency);
        root.draw(&Text::new(text, (lx, ly - px(8.0, s)), style)).map_err(de)?;
    }
    root.present().map_err(de)
}

/// A plot that does not apply: title and an explanation, wrapped to the canvas width.
pub fn message(id: &str, title: &str, text: &str) -> R<()> {
    forget(id);
    let (root, s) = open(id)?;
    note(id, title);
    note(id, text);
    let (w, h) = root.dim_in_pixel();
    root.draw(&Text::new(title.to_string(), (w as i32 / 2, px(14.0, s)), caption_style(s).pos(Pos::new(HPos::Center, VPos::Top))))
        .map_err(de)?;
    let per_line = ((w as f64 / s - 40.0) / 7.5).max(20.0) as usize;
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > per_line {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    let lh = px(20.0, s);
    let y0 = h as i32 / 2 - lh * lines.len() as i32 / 2;
    for (i, l) in lines.into_iter().enumerate() {
        let style = font(14.0, s, &MUTED).pos(Pos::new(HPos::Center, VPos::Top));
        root.draw(&Text::new(l, (w as i32 / 2, y0 + lh * i as i32), style)).map_err(de)?;
    }
    root.present().map_err(de)
}

// ---- flutter ---------------------------------------------------------------------------------------

/// What a flutter plot against speed shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Quantity {
    Frequency,
    Damping,
}

const ZERO: RGBColor = RGBColor(0x40, 0x40, 0x40);
const SELECTED: RGBColor = RGBColor(0x70, 0x70, 0x70);

fn x_of(x: XAxis, speed_m_s: f64, mach: f64, rpm: f64, u: Units) -> f64 {
    match x {
        XAxis::Mach => mach,
        XAxis::Rpm => u.rotor(rpm),
        XAxis::Speed => speed_m_s,
    }
}

pub(crate) fn x_desc(x: XAxis, u: Units) -> &'static str {
    match x {
        XAxis::Mach => "Flight Mach number M [–]",
        XAxis::Rpm => u.labels().rotor_axis,
        XAxis::Speed => "Flight speed V [m/s]",
    }
}

fn x_decimals(x: XAxis, span: f64) -> usize {
    match x {
        XAxis::Mach => {
            if span < 0.2 {
                3
            } else {
                2
            }
        }
        _ => decimals(span).min(1),
    }
}

/// The root of mode `r` at speed index `i` and its σ [deg]: of phase index `choice`, or for None
/// the least stable σ (the σ of largest Re p, per mode and speed).
/// The core's instability test (`units::is_unstable`, Re p > 1e-7|p|) on a root of the solution.
fn unstable(root: &SolutionRoot) -> bool {
    crate::units::is_unstable(num_complex::Complex64::new(root.p[0], root.p[1]))
}

fn pick(sol: &Solution, choice: Option<usize>, i: usize, r: usize) -> Option<(&SolutionRoot, f64)> {
    match choice {
        Some(n) => {
            let ph = sol.phases.get(n)?;
            Some((ph.speeds.get(i)?.roots.get(r)?, ph.sigma_deg))
        }
        None => sol
            .phases
            .iter()
            .filter_map(|ph| Some((ph.speeds.get(i)?.roots.get(r)?, ph.sigma_deg)))
            .max_by(|a, b| a.0.p[0].total_cmp(&b.0.p[0])),
    }
}

/// Curves of one mode against the chosen abscissa: (x, y, converged) per speed. `choice` is a phase
/// index, or None for the least stable σ (the σ of largest Re p, per mode and speed).
pub(crate) fn mode_curve(sol: &Solution, choice: Option<usize>, r: usize, x: XAxis, q: Quantity, u: Units) -> Vec<(f64, f64, bool)> {
    let Some(first) = sol.phases.first() else { return Vec::new() };
    (0..first.speeds.len())
        .filter_map(|i| {
            let (root, _) = pick(sol, choice, i, r)?;
            let sp = &first.speeds[i];
            let y = match q {
                Quantity::Frequency => u.frequency(root.frequency_hz),
                Quantity::Damping => u.damping(root),
            };
            Some((x_of(x, sp.speed_m_s, sp.mach, sp.rpm, u), y, root.converged))
        })
        .collect()
}

/// What a plot draws, as a table: column names and rows (numbers, texts, flags).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<serde_json::Value>>,
}

fn num(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

/// The numbers of `flutter_vs_speed` (same σ choice, display units): one row per speed and mode
/// with the operating point (Mach, rotor speed, flight speed), the mode, the σ it is drawn at and
/// the frequency or damping.
pub fn flutter_vs_speed_table(sol: &Solution, choice: Option<usize>, q: Quantity, u: Units) -> Table {
    let rotating = sol.phases.first().is_some_and(|ph| ph.speeds.iter().any(|sp| sp.rpm > 0.0));
    let mut columns = vec!["mach".to_string()];
    if rotating {
        columns.push(u.rotor_column().to_string());
    }
    columns.extend(["speed_m_s", "mode", "label", "sigma_deg"].map(String::from));
    columns.push(match q {
        Quantity::Frequency => u.frequency_column(),
        Quantity::Damping => u.damping_column(),
    }
    .to_string());
    columns.push("converged".to_string());
    let mut rows = Vec::new();
    if let Some(first) = sol.phases.first() {
        for (i, sp) in first.speeds.iter().enumerate() {
            for r in 0..sol.labels.len() {
                let Some((root, sigma)) = pick(sol, choice, i, r) else { continue };
                let mut row = vec![num(sp.mach)];
                if rotating {
                    row.push(num(u.rotor(sp.rpm)));
                }
                let y = match q {
                    Quantity::Frequency => u.frequency(root.frequency_hz),
                    Quantity::Damping => u.damping(root),
                };
                row.extend([num(sp.speed_m_s), (r + 1).into(), sol.labels[r].clone().into(), num(sigma), num(y), root.converged.into()]);
                rows.push(row);
            }
        }
    }
    Table { columns, rows }
}

/// The numbers of `damping_vs_phase`: one row per σ and mode at operating point `speed_index`.
pub fn damping_vs_phase_table(sol: &Solution, speed_index: usize, u: Units) -> Table {
    let columns = ["sigma_deg", "mode", "label", u.damping_column(), "unstable", "converged"].map(String::from).to_vec();
    let mut rows = Vec::new();
    for ph in &sol.phases {
        let Some(sp) = ph.speeds.get(speed_index) else { continue };
        for (r, root) in sp.roots.iter().enumerate() {
            let d = u.damping(root);
            rows.push(vec![num(ph.sigma_deg), (r + 1).into(), sol.labels.get(r).cloned().unwrap_or_default().into(), num(d), unstable(root).into(), root.converged.into()]);
        }
    }
    Table { columns, rows }
}

fn phase_text(sol: &Solution, choice: Option<usize>) -> String {
    if sol.phases.len() == 1 {
        return "σ = 0°".to_string();
    }
    match choice {
        Some(n) => format!("σ = {:.1}° (n = {n})", sol.phases[n].sigma_deg),
        None => "least stable σ".to_string(),
    }
}

fn onset_text(o: &SolutionOnset, labels: &[String], u: Units) -> String {
    let label = labels.get(o.mode.wrapping_sub(1)).map(String::as_str).unwrap_or("?");
    format!("flutter M {:.3}, {}, {label}, σ {:.0}°", o.mach, u.frequency_text(o.frequency_hz), o.sigma_deg)
}

/// Frequency [Hz] or damping Re p [1/s] of every mode against Mach/rpm/speed (paper Figs. 7–13),
/// operating point `speed_index` marked by a vertical line, flutter point marked.
pub fn flutter_vs_speed(id: &str, sol: &Solution, choice: Option<usize>, x: XAxis, speed_index: i32, q: Quantity, u: Units) -> R<()> {
    let (root, s) = open(id)?;
    let curves: Vec<Vec<(f64, f64, bool)>> = (0..sol.labels.len()).map(|r| mode_curve(sol, choice, r, x, q, u)).collect();
    let xs: Vec<f64> = curves.iter().flatten().map(|p| p.0).filter(|v| v.is_finite()).collect();
    let (mut x0, mut x1) = (xs.iter().copied().fold(f64::INFINITY, f64::min), xs.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    if !(x0.is_finite() && x1.is_finite()) {
        (x0, x1) = (0.0, 1.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let ys: Vec<f64> = curves.iter().flatten().map(|p| p.1).filter(|v| v.is_finite()).collect();
    let (y0, y1) = match q {
        Quantity::Frequency => (0.0, y_limit(ys.iter())),
        Quantity::Damping => {
            let lo = ys.iter().copied().fold(0.0_f64, f64::min);
            let hi = ys.iter().copied().fold(0.0_f64, f64::max);
            let span = (hi - lo).max(1e-6);
            (lo - 0.06 * span, hi + 0.08 * span.max(0.0) + 0.04 * span)
        }
    };
    let onset = match choice {
        Some(n) => sol.phases[n].onset,
        None => sol.onset,
    };
    let dxd = x_decimals(x, x1 - x0);
    let dy = decimals((y1 - y0).abs().max(y1.abs()).max(y0.abs()));
    let fx = move |v: &f64| format!("{v:.dxd$}");
    let fy = move |v: &f64| format!("{v:.dy$}");
    let what = match q {
        Quantity::Frequency => "Frequencies",
        Quantity::Damping => "Damping",
    };
    let title = format!("{what} at {}, Λ_F = {:.0}°", phase_text(sol, choice), sol.fiber_deg);
    let y_title = match q {
        Quantity::Frequency => u.frequency_desc(),
        Quantity::Damping => u.damping_desc(),
    };
    note(id, &title);
    note(id, x_desc(x, u));
    note(id, y_title);
    let mut chart = ChartBuilder::on(&root)
        .caption(&title, fit_title(id, &root, &title, 15.0, s, &INK)?)
        .margin_top(px(6.0, s))
        .margin_left(px(8.0, s))
        .margin_bottom(px(6.0, s))
        .margin_right(px(44.0, s))
        .x_label_area_size(px(42.0, s))
        .y_label_area_size(px(58.0, s))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc(x_desc(x, u))
        .y_desc(y_title)
        .house_style(12.0, s)
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(de)?;
    remember(id, &chart);
    let thin = s.round().max(1.0) as u32;
    let width = (2.0 * s).round().max(1.0) as u32;
    if q == Quantity::Damping {
        chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], ZERO.stroke_width(width))).map_err(de)?;
        // Where the flutter label is not: bottom left of the plot.
        let style = font(11.0, s, &ZERO).pos(Pos::new(HPos::Left, VPos::Bottom));
        let (zx, zy) = chart.backend_coord(&(x0, y0));
        let text = u.labels().damping_unstable;
        note(id, text);
        root.draw(&Text::new(text, (zx + px(4.0, s), zy - px(4.0, s)), style)).map_err(de)?;
    }
    // The selected operating point.
    if let Some(sp) = sol.phases.first().and_then(|ph| usize::try_from(speed_index).ok().and_then(|i| ph.speeds.get(i))) {
        let xv = x_of(x, sp.speed_m_s, sp.mach, sp.rpm, u);
        chart
            .draw_series(DashedLineSeries::new([(xv, y0), (xv, y1)], px(5.0, s), px(4.0, s), SELECTED.stroke_width(thin)))
            .map_err(de)?;
    }
    let ends = root_curves(&mut chart, &curves, &sol.labels, width, 2.2, s)?;
    if let Some(o) = onset {
        let xv = x_of(x, o.speed_m_s, o.mach, o.rpm, u);
        let yv = match q {
            Quantity::Frequency => u.frequency(o.frequency_hz),
            Quantity::Damping => 0.0,
        };
        chart
            .draw_series([
                Circle::new((xv, yv), px(6.0, s), MARKER.filled()),
                Circle::new((xv, yv), px(9.0, s), MARKER.stroke_width(width)),
            ])
            .map_err(de)?;
        let (mx, my) = chart.backend_coord(&(xv, yv));
        let right = xv > x0 + 0.55 * (x1 - x0);
        let pos = Pos::new(if right { HPos::Right } else { HPos::Left }, VPos::Bottom);
        let dx = if right { -px(10.0, s) } else { px(10.0, s) };
        let text = onset_text(&o, &sol.labels, u);
        note(id, &text);
        root.draw(&Text::new(text, (mx + dx, my - px(8.0, s)), font(12.0, s, &MARKER).pos(pos)))
            .map_err(de)?;
    }
    end_labels_sized(&root, ends, s, 12.0)?;
    root.present().map_err(de)
}

/// Damping Re p [1/s] of every mode against interblade phase σ [deg] at one operating point
/// (paper Figs. 9, 11, 13); σ = 360° repeats σ = 0 (the phase is periodic).
pub fn damping_vs_phase(id: &str, sol: &Solution, speed_index: usize, choice: Option<usize>, u: Units) -> R<()> {
    let nph = sol.phases.len();
    if nph < 2 {
        return message(
            id,
            "Damping against interblade phase",
            "One blade (or a fixed wing) has a single phase σ = 0: there is no cascade, so the damping does not depend on σ.",
        );
    }
    let (root, s) = open(id)?;
    let sp = sol.phases.first().and_then(|ph| ph.speeds.get(speed_index)).ok_or_else(|| format!("speed index {speed_index} out of range"))?;
    let at = |j: usize, r: usize| sol.phases[j].speeds.get(speed_index).and_then(|v| v.roots.get(r)).map(|root| (u.damping(root), root.converged));
    let mut curves: Vec<Vec<(f64, f64, bool)>> = Vec::new();
    for r in 0..sol.labels.len() {
        let mut c: Vec<(f64, f64, bool)> = (0..nph).filter_map(|j| at(j, r).map(|(y, ok)| (sol.phases[j].sigma_deg, y, ok))).collect();
        if nph > 1 {
            if let Some(&(_, y, ok)) = c.first() {
                c.push((360.0, y, ok));
            }
        }
        curves.push(c);
    }
    let ys: Vec<f64> = curves.iter().flatten().map(|p| p.1).filter(|v| v.is_finite()).collect();
    let lo = ys.iter().copied().fold(0.0_f64, f64::min);
    let hi = ys.iter().copied().fold(0.0_f64, f64::max);
    let span = (hi - lo).max(1e-6);
    let (y0, y1) = (lo - 0.06 * span, hi + 0.12 * span);
    let dy = decimals(span.max(hi.abs()).max(lo.abs()));
    let fy = move |v: &f64| format!("{v:.dy$}");
    let fx = |v: &f64| format!("{v:.0}");
    let keys: Vec<f64> = if (2..=16).contains(&nph) {
        (0..=nph).map(|j| 360.0 * j as f64 / nph as f64).collect()
    } else {
        (0..=8).map(|j| 45.0 * j as f64).collect()
    };
    // Short enough to clear the PNG/CSV buttons at 1280×720; the speed is in the operating-point label.
    let title = if sp.rpm > 0.0 {
        format!("Damping vs σ at M {:.3}, {}", sp.mach, u.rotor_text(sp.rpm))
    } else {
        format!("Damping vs σ at M {:.3}", sp.mach)
    };
    note(id, &title);
    note(id, u.damping_desc());
    let mut chart = ChartBuilder::on(&root)
        .caption(&title, fit_title(id, &root, &title, 15.0, s, &INK)?)
        .margin_top(px(6.0, s))
        .margin_left(px(8.0, s))
        .margin_bottom(px(6.0, s))
        .margin_right(px(44.0, s))
        .x_label_area_size(px(42.0, s))
        .y_label_area_size(px(58.0, s))
        .build_cartesian_2d(0.0..360.0, y0..y1)
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc("Interblade phase σ [deg]")
        .y_desc(u.damping_desc())
        .house_style(12.0, s)
        .disable_x_mesh()
        .x_labels(0)
        .y_labels(7)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(de)?;
    remember(id, &chart);
    phase_ticks(&root, &chart, &keys, y0, y1, s)?;
    let thin = s.round().max(1.0) as u32;
    let width = (2.0 * s).round().max(1.0) as u32;
    chart.draw_series(LineSeries::new([(0.0, 0.0), (360.0, 0.0)], ZERO.stroke_width(width))).map_err(de)?;
    // Marked phase: the slider's, or the least stable one at this speed.
    let marked = match choice {
        Some(n) => Some((sol.phases[n].sigma_deg, format!("σ = {:.1}°", sol.phases[n].sigma_deg))),
        None => (0..nph)
            .flat_map(|j| (0..sol.labels.len()).filter_map(move |r| at(j, r).map(|(y, _)| (j, y))))
            .filter(|p| p.1.is_finite())
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(j, _)| (sol.phases[j].sigma_deg, format!("least stable σ = {:.1}°", sol.phases[j].sigma_deg))),
    };
    if let Some((m, text)) = marked {
        chart
            .draw_series(DashedLineSeries::new([(m, y0), (m, y1)], px(5.0, s), px(4.0, s), SELECTED.stroke_width(thin)))
            .map_err(de)?;
        let (mx, my) = chart.backend_coord(&(m, y1));
        let right = m > 250.0;
        let pos = Pos::new(if right { HPos::Right } else { HPos::Left }, VPos::Top);
        let dx = if right { -px(4.0, s) } else { px(4.0, s) };
        root.draw(&Text::new(text, (mx + dx, my + px(3.0, s)), font(12.0, s, &SELECTED).pos(pos))).map_err(de)?;
    }
    let ends = root_curves(&mut chart, &curves, &sol.labels, width, 3.0, s)?;
    // Unstable roots at this speed (the core's test): ring them.
    let rings = sol.phases.iter().flat_map(|ph| {
        ph.speeds.get(speed_index).into_iter().flat_map(move |v| v.roots.iter().filter(|r| unstable(r)).map(move |r| (ph.sigma_deg, u.damping(r))))
    });
    chart.draw_series(rings.map(|(xv, yv)| Circle::new((xv, yv), px(6.5, s), MARKER.stroke_width(width)))).map_err(de)?;
    end_labels_sized(&root, ends, s, 12.0)?;
    root.present().map_err(de)
}

/// As `end_labels` with a font size.
fn end_labels_sized(root: &Area, mut ends: Vec<(i32, i32, String, RGBColor)>, s: f64, size: f64) -> R<()> {
    let gap = ((size + 2.0) * s).round() as i32;
    ends.sort_by_key(|e| e.1);
    for i in 1..ends.len() {
        if ends[i].1 - ends[i - 1].1 < gap {
            ends[i].1 = ends[i - 1].1 + gap;
        }
    }
    let bottom = root.dim_in_pixel().1 as i32 - gap;
    if let Some(last) = ends.last() {
        let over = last.1 - bottom;
        if over > 0 {
            for e in ends.iter_mut() {
                e.1 -= over;
            }
        }
    }
    for (x, y, label, color) in ends {
        let style = font(size, s, &color).pos(Pos::new(HPos::Left, VPos::Center));
        root.draw(&Text::new(label, (x + (5.0 * s) as i32, y), style)).map_err(de)?;
    }
    Ok(())
}

// ---- teaching panel --------------------------------------------------------------------------------

/// C′(k) of the isolated airfoil: Re (solid) and Im (dashed) against reduced frequency k (Fig. 2).
pub fn lift_deficiency(id: &str, d: &LiftDeficiencyData, log_k: bool, highlight_mach: f64) -> R<()> {
    let (root, s) = open(id)?;
    let (k0, k1) = match (d.k.first(), d.k.last()) {
        (Some(a), Some(b)) if b > a && *a > 0.0 => (*a, *b),
        _ => (0.01, 2.0),
    };
    let vals: Vec<f64> = d.c_prime.iter().flatten().flat_map(|c| [c[0], c[1]]).filter(|v| v.is_finite()).collect();
    let lo = vals.iter().copied().fold(0.0_f64, f64::min);
    let hi = vals.iter().copied().fold(1.0_f64, f64::max);
    let span = hi - lo;
    let (y0, y1) = (lo - 0.05 * span, hi + 0.08 * span);
    let fy = |v: &f64| format!("{v:.1}");
    let title = "Lift deficiency C′(k) of the isolated airfoil";
    let thin = s.round().max(1.0) as u32;
    let width = (2.0 * s).round().max(1.0) as u32;
    let bold = (3.0 * s).round().max(1.0) as u32;
    // The two axis kinds have different coordinate types; draw through one closure-like macro.
    macro_rules! body {
        ($chart:expr, $fx:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc("Reduced frequency k = ωb/V [–]")
                .y_desc("C′(k) [–]")
                .house_style(12.0, s)
                .y_labels(8)
                .x_label_formatter($fx)
                .y_label_formatter(&fy)
                .draw()
                .map_err(de)?;
            chart.draw_series(LineSeries::new([(k0, 0.0), (k1, 0.0)], ZERO.stroke_width(thin))).map_err(de)?;
            let mut ends = Vec::new();
            for (j, m) in d.mach.iter().enumerate() {
                let Some(curve) = d.c_prime.get(j) else { continue };
                let hl = highlight_mach.is_finite() && (m - highlight_mach).abs() < 1e-9;
                // The highlighted curve in colour, the references in grey.
                let color = if hl || !highlight_mach.is_finite() { PALETTE[j % PALETTE.len()] } else { ORDER_TEXT };
                let w = if hl { bold } else { width };
                let re = segments(d.k.iter().copied().zip(curve.iter().map(|c| c[0])));
                let im = segments(d.k.iter().copied().zip(curve.iter().map(|c| c[1])));
                for seg in &re {
                    chart.draw_series(LineSeries::new(seg.iter().copied(), color.stroke_width(w))).map_err(de)?;
                }
                for seg in &im {
                    chart
                        .draw_series(DashedLineSeries::new(seg.iter().copied(), px(6.0, s), px(4.0, s), color.stroke_width(w)))
                        .map_err(de)?;
                }
                if let Some(&(xe, ye)) = re.last().and_then(|seg| seg.last()) {
                    let (px_, py_) = chart.backend_coord(&(xe, ye));
                    ends.push((px_, py_, format!("M {m:.2}"), color));
                }
            }
            end_labels_sized(&root, ends, s, 12.0)?;
        }};
    }
    if log_k {
        let fx = |v: &f64| {
            let l = v.log10();
            if (l - l.round()).abs() < 1e-6 || [0.02, 0.05, 0.2, 0.5, 2.0].iter().any(|t| (v - t).abs() < 1e-9) {
                format!("{v}")
            } else {
                String::new()
            }
        };
        let chart = teaching_builder(id, &root, title, s)?.build_cartesian_2d((k0..k1).log_scale(), y0..y1).map_err(de)?;
        body!(chart, &fx);
    } else {
        let fx = |v: &f64| format!("{v:.1}");
        let chart = teaching_builder(id, &root, title, s)?.build_cartesian_2d(0.0..k1, y0..y1).map_err(de)?;
        body!(chart, &fx);
    }
    let legend = font(12.0, s, &MUTED).pos(Pos::new(HPos::Right, VPos::Top));
    let (w, _) = root.dim_in_pixel();
    root.draw(&Text::new("solid: Re C′   dashed: Im C′", (w as i32 - px(60.0, s), px(30.0, s)), legend)).map_err(de)?;
    root.present().map_err(de)
}

fn teaching_builder<'a, 'b>(id: &str, root: &'a Area, title: &'b str, s: f64) -> R<ChartBuilder<'a, 'b, CanvasBackend>> {
    let mut b = ChartBuilder::on(root);
    b.caption(title, fit_title(id, root, title, 15.0, s, &INK)?)
        .margin_top(px(6.0, s))
        .margin_left(px(8.0, s))
        .margin_bottom(px(6.0, s))
        .margin_right(px(56.0, s))
        .x_label_area_size(px(42.0, s))
        .y_label_area_size(px(52.0, s));
    Ok(b)
}

/// Vertical grid lines and tick labels at the phases `keys` [deg] (plotters' own ticks would be at
/// round numbers, not at the multiples of 360°/B).
fn phase_ticks<X, Y>(root: &Area, chart: &ChartContext<'_, CanvasBackend, Cartesian2d<X, Y>>, keys: &[f64], y0: f64, y1: f64, s: f64) -> R<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let area = chart.plotting_area();
    for &k in keys {
        area.draw(&PathElement::new(vec![(k, y0), (k, y1)], GRID_BOLD.stroke_width(s.round().max(1.0) as u32))).map_err(de)?;
        let (x, y) = chart.backend_coord(&(k, y0));
        let style = font(12.0, s, &INK).pos(Pos::new(HPos::Center, VPos::Top));
        let label = if (k - k.round()).abs() < 0.05 { format!("{k:.0}") } else { format!("{k:.1}") };
        root.draw(&Text::new(label, (x, y + px(6.0, s)), style)).map_err(de)?;
    }
    Ok(())
}

/// Cascade coefficients of one section against σ, acoustic resonances as vertical lines.
pub fn section_vs_phase(id: &str, d: &SectionData, parts: &str) -> R<()> {
    forget(id);
    let (root, s) = open(id)?;
    let named: [(&str, &str, &Vec<[f64; 2]>); 4] =
        [("l_h", "L_h", &d.l_h), ("l_delta", "L_δ", &d.l_delta), ("m_h", "M_h", &d.m_h), ("m_delta", "M_δ", &d.m_delta)];
    // (label, values, dashed)
    let mut curves: Vec<(String, Vec<f64>, bool)> = Vec::new();
    if parts == "abs" {
        for (_, label, v) in &named {
            curves.push((format!("|{label}|"), v.iter().map(|c| c[0].hypot(c[1])).collect(), false));
        }
    } else {
        let (_, label, v) = named.iter().find(|n| n.0 == parts).ok_or_else(|| format!("unknown coefficient “{parts}”"))?;
        curves.push((format!("Re {label}"), v.iter().map(|c| c[0]).collect(), false));
        curves.push((format!("Im {label}"), v.iter().map(|c| c[1]).collect(), true));
    }
    // Axis from the finite values; the peaks at the resonances are cut at 4× the 90th percentile.
    let mut vals: Vec<f64> = curves.iter().flat_map(|c| c.1.iter().copied()).filter(|v| v.is_finite()).collect();
    vals.sort_by(|a, b| a.total_cmp(b));
    let pick = |q: f64| if vals.is_empty() { 0.0 } else { vals[((vals.len() - 1) as f64 * q).round() as usize] };
    let (mut lo, mut hi) = (pick(0.0).min(0.0), pick(1.0).max(0.0));
    let p90 = pick(0.9).abs().max(pick(0.1).abs());
    if p90 > 0.0 {
        hi = hi.min(4.0 * p90);
        lo = lo.max(-4.0 * p90);
    }
    if hi <= lo {
        hi = lo + 1.0;
    }
    let span = hi - lo;
    let (y0, y1) = (lo - 0.04 * span, hi + 0.08 * span);
    let dy = decimals(span);
    let fy = move |v: &f64| format!("{v:.dy$}");
    let fx = |v: &f64| format!("{v:.0}");
    let title = format!(
        "Section r = {:.3} m: M_eff {:.2}, k {:.2}, stagger {:.0}°, s/c {:.2}",
        d.radius, d.effective_mach, d.reduced_frequency, d.stagger_deg, d.spacing
    );
    note(id, &title);
    let keys: Vec<f64> = (0..=8).map(|j| -180.0 + 45.0 * j as f64).collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(&title, fit_title(id, &root, &title, 14.0, s, &INK)?)
        .margin_top(px(6.0, s))
        .margin_left(px(8.0, s))
        .margin_bottom(px(6.0, s))
        .margin_right(px(56.0, s))
        .x_label_area_size(px(42.0, s))
        .y_label_area_size(px(58.0, s))
        .build_cartesian_2d(-180.0..180.0, y0..y1)
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc("Interblade phase σ [deg]")
        .y_desc(if parts == "abs" { "|coefficient| [–]" } else { "coefficient [–]" })
        .house_style(12.0, s)
        .disable_x_mesh()
        .x_labels(0)
        .y_labels(8)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(de)?;
    remember(id, &chart);
    phase_ticks(&root, &chart, &keys, y0, y1, s)?;
    let thin = s.round().max(1.0) as u32;
    let width = (2.0 * s).round().max(1.0) as u32;
    if lo < 0.0 {
        chart.draw_series(LineSeries::new([(-180.0, 0.0), (180.0, 0.0)], ZERO.stroke_width(thin))).map_err(de)?;
    }
    for (i, &r) in d.resonance_deg.iter().enumerate() {
        if !(r.is_finite() && (-180.0..=180.0).contains(&r)) {
            continue;
        }
        chart
            .draw_series(DashedLineSeries::new([(r, y0), (r, y1)], px(4.0, s), px(3.0, s), MARKER.stroke_width(thin)))
            .map_err(de)?;
        if i == 0 {
            let (mx, my) = chart.backend_coord(&(r, y1));
            let style = font(11.0, s, &MARKER).pos(Pos::new(HPos::Left, VPos::Top));
            root.draw(&Text::new("resonance", (mx + px(3.0, s), my + px(2.0, s)), style)).map_err(de)?;
        }
    }
    let mut ends = Vec::new();
    for (j, (label, v, dashed)) in curves.iter().enumerate() {
        let color = PALETTE[j % PALETTE.len()];
        // Clip to the axis so that resonance peaks do not run off the chart.
        let pts = d.sigma_deg.iter().copied().zip(v.iter().map(|y| if y.is_finite() { y.clamp(y0, y1) } else { f64::NAN }));
        let segs = segments(pts);
        for seg in &segs {
            if *dashed {
                chart
                    .draw_series(DashedLineSeries::new(seg.iter().copied(), px(6.0, s), px(4.0, s), color.stroke_width(width)))
                    .map_err(de)?;
            } else {
                chart.draw_series(LineSeries::new(seg.iter().copied(), color.stroke_width(width))).map_err(de)?;
            }
        }
        if let Some(&(xe, ye)) = segs.last().and_then(|seg| seg.last()) {
            let (px_, py_) = chart.backend_coord(&(xe, ye));
            ends.push((px_, py_, label.clone(), color));
        }
    }
    end_labels_sized(&root, ends, s, 12.0)?;
    root.present().map_err(de)
}

// ---- display units (conversion only) and hover mapping --------------------------------------------

/// How damping is shown (conversion of the p-k root p = λ + iω only).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Damping {
    /// Re p [1/s]; positive: unstable.
    #[default]
    ReP,
    /// The damping ratio ζ = −Re p/|p| [–]; negative: unstable.
    Ratio,
    /// The structural-damping style g = 2 Re p/|p| [–] of NASTRAN's V-g plots: positive, unstable,
    /// so flutter is an upward crossing of zero.
    G,
}

/// Display units of every plot and read-out (rotor speed, frequency, damping), passed by the page
/// with each drawing call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Units {
    pub rotor_rad_s: bool,
    pub frequency_rad_s: bool,
    pub damping: Damping,
}

/// The unit texts of one `Units` setting, for the plots and for the page's captions and inputs.
#[derive(Debug, Clone, serde::Serialize)]
pub struct UnitLabels {
    /// "rpm" or "rad/s".
    pub rotor: &'static str,
    /// Rotor-speed axis title.
    pub rotor_axis: &'static str,
    /// Short symbol with unit for read-outs: "rpm" or "Ω [rad/s]".
    pub rotor_symbol: &'static str,
    /// "Hz" or "rad/s".
    pub frequency: &'static str,
    /// Frequency axis title.
    pub frequency_axis: &'static str,
    /// Short symbol with unit for read-outs: "f [Hz]" or "ω [rad/s]".
    pub frequency_symbol: &'static str,
    /// The frequency of a p-k root in these units: "Im p/2π [Hz]" or "Im p [rad/s]".
    pub frequency_of_root: &'static str,
    /// Engine-order lines in these units: "f = n·rpm/60", …
    pub engine_order: &'static str,
    /// Damping axis title.
    pub damping_axis: &'static str,
    /// Short symbol with unit for read-outs.
    pub damping_symbol: &'static str,
    /// The damping quantity with its formula, unit and unstable sign, for captions.
    pub damping_caption: &'static str,
    /// Which sign is unstable, for captions and the plots' note.
    pub damping_unstable: &'static str,
}

impl Units {
    /// Rotor speed `rpm` in the display unit.
    pub fn rotor(&self, rpm: f64) -> f64 {
        if self.rotor_rad_s {
            crate::units::rpm_to_rad_s(rpm)
        } else {
            rpm
        }
    }
    /// A rotor speed in the display unit back to rpm.
    pub fn rotor_to_rpm(&self, v: f64) -> f64 {
        if self.rotor_rad_s {
            crate::units::rad_s_to_rpm(v)
        } else {
            v
        }
    }
    /// Frequency `hz` in the display unit.
    pub fn frequency(&self, hz: f64) -> f64 {
        if self.frequency_rad_s {
            crate::units::hz_to_rad_s(hz)
        } else {
            hz
        }
    }
    /// A rotor speed with its unit, for titles and read-outs ("8754 rpm", "916.7 rad/s").
    pub fn rotor_text(&self, rpm: f64) -> String {
        if self.rotor_rad_s {
            format!("{:.1} rad/s", self.rotor(rpm))
        } else {
            format!("{rpm:.0} rpm")
        }
    }
    /// A frequency with its unit ("123.4 Hz", "775 rad/s").
    pub fn frequency_text(&self, hz: f64) -> String {
        if self.frequency_rad_s {
            format!("{:.0} rad/s", self.frequency(hz))
        } else {
            format!("{hz:.1} Hz")
        }
    }
    fn frequency_desc(&self) -> &'static str {
        self.labels().frequency_axis
    }
    /// CSV column names of the quantities in these units.
    pub fn rotor_column(&self) -> &'static str {
        if self.rotor_rad_s {
            "rotor_speed_rad_s"
        } else {
            "rotor_speed_rpm"
        }
    }
    pub fn frequency_column(&self) -> &'static str {
        if self.frequency_rad_s {
            "frequency_rad_s"
        } else {
            "frequency_hz"
        }
    }
    pub fn damping_column(&self) -> &'static str {
        match self.damping {
            Damping::ReP => "re_p_per_s",
            Damping::Ratio => "damping_ratio_zeta",
            Damping::G => "damping_g",
        }
    }
    /// The damping of root p = [Re, Im] in the display convention (NaN for p = 0, where a ratio
    /// has no meaning); g = 2 Re p/|p| = −2ζ.
    pub fn damping_of(&self, p: [f64; 2]) -> f64 {
        let z = num_complex::Complex64::new(p[0], p[1]);
        match self.damping {
            Damping::ReP => p[0],
            _ if z.norm() == 0.0 => f64::NAN,
            Damping::Ratio => crate::units::damping_ratio(z),
            Damping::G => -2.0 * crate::units::damping_ratio(z),
        }
    }
    fn damping(&self, r: &SolutionRoot) -> f64 {
        self.damping_of(r.p)
    }
    fn damping_desc(&self) -> &'static str {
        self.labels().damping_axis
    }
    pub fn labels(&self) -> UnitLabels {
        let (rotor, rotor_axis, rotor_symbol) =
            if self.rotor_rad_s { ("rad/s", "Rotor speed Ω [rad/s]", "Ω [rad/s]") } else { ("rpm", "Rotor speed [rpm]", "rpm") };
        let (frequency, frequency_axis, frequency_symbol, frequency_of_root) = if self.frequency_rad_s {
            ("rad/s", "Frequency ω [rad/s]", "ω [rad/s]", "Im p [rad/s]")
        } else {
            ("Hz", "Frequency [Hz]", "f [Hz]", "Im p/2π [Hz]")
        };
        let engine_order = match (self.frequency_rad_s, self.rotor_rad_s) {
            (false, false) => "f = n·rpm/60",
            (false, true) => "f = n·Ω/2π",
            (true, false) => "ω = n·rpm·π/30",
            (true, true) => "ω = n·Ω",
        };
        let (damping_axis, damping_symbol, damping_caption, damping_unstable) = match self.damping {
            Damping::ReP => ("Damping Re p [1/s]", "Re p [1/s]", "Damping Re p [1/s] (Re p > 0: unstable)", "Re p > 0: unstable"),
            Damping::Ratio => ("Damping ratio ζ = −Re p/|p| [–]", "ζ", "Damping ratio ζ = −Re p/|p| [–] (ζ < 0: unstable)", "ζ < 0: unstable"),
            Damping::G => (
                "Damping g = 2 Re p/|p| [–]",
                "g",
                "Damping g = 2 Re p/|p| [–] (NASTRAN V-g convention: g > 0: unstable, flutter is an upward crossing of zero)",
                "g > 0: unstable",
            ),
        };
        UnitLabels {
            rotor,
            rotor_axis,
            rotor_symbol,
            frequency,
            frequency_axis,
            frequency_symbol,
            frequency_of_root,
            engine_order,
            damping_axis,
            damping_symbol,
            damping_caption,
            damping_unstable,
        }
    }
}

thread_local! {
    static COORDS: RefCell<HashMap<String, [f64; 8]>> = RefCell::new(HashMap::new());
    static TEXTS: RefCell<HashMap<String, Vec<String>>> = RefCell::new(HashMap::new());
}

/// Remember a text drawn on canvas `id` (titles, axis titles, notes) for `texts`.
fn note(id: &str, text: impl Into<String>) {
    TEXTS.with(|m| m.borrow_mut().entry(id.to_string()).or_default().push(text.into()));
}

/// The texts (titles, axis titles, notes, onset labels) of the last drawing on canvas `id`.
pub fn texts(id: &str) -> Vec<String> {
    TEXTS.with(|m| m.borrow().get(id).cloned().unwrap_or_default())
}

/// Keep the plot area of `id` for hover read-outs (`coords`).
fn remember<DB: DrawingBackend>(id: &str, chart: &ChartContext<'_, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>) {
    let (px_, py_) = chart.plotting_area().get_pixel_range();
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let c = [px_.start as f64, px_.end as f64, py_.start as f64, py_.end as f64, xr.start, xr.end, yr.start, yr.end];
    COORDS.with(|m| m.borrow_mut().insert(id.to_string(), c));
}

fn forget(id: &str) {
    COORDS.with(|m| m.borrow_mut().remove(id));
}

pub fn coords(id: &str) -> Option<[f64; 8]> {
    COORDS.with(|m| m.borrow().get(id).copied())
}

// ---- mode shapes (paper Fig. 14) ----------------------------------------------------------------------

const SHAPE_COLORS: [RGBColor; 4] = [PALETTE[0], PALETTE[1], PALETTE[2], PALETTE[6]];

/// Lead v, flap w, torsion φ·c/2 and elongation u of the first four modes along the span, one panel
/// per mode, each shape multiplied by `scale`.
pub fn mode_shapes(id: &str, d: &ModeShapesData, scale: f64, u: Units) -> R<()> {
    forget(id);
    let (root, s) = open(id)?;
    let scale = if scale.is_finite() { scale.clamp(-1.0, 1.0) } else { 1.0 };
    let (legend, grid) = root.split_vertically(px(26.0, s));
    let names = ["lead v", "flap w", "torsion φ·c/2", "elongation u"];
    let mut x = px(12.0, s);
    for (k, n) in names.iter().enumerate() {
        let c = SHAPE_COLORS[k];
        legend.draw(&PathElement::new(vec![(x, px(14.0, s)), (x + px(22.0, s), px(14.0, s))], c.stroke_width(px(3.0, s) as u32))).map_err(de)?;
        legend.draw(&Text::new(*n, (x + px(26.0, s), px(6.0, s)), font(13.0, s, &INK))).map_err(de)?;
        x += px(40.0, s) + legend.estimate_text_size(n, &font(13.0, s, &INK)).map_err(de)?.0 as i32;
    }
    let (r0, r1) = match (d.radius.first(), d.radius.last()) {
        (Some(a), Some(b)) if b > a => (*a, *b),
        _ => (0.0, 1.0),
    };
    let panels = grid.split_evenly((2, 2));
    let width = (2.0 * s).round().max(1.0) as u32;
    for (m, area) in panels.iter().enumerate() {
        let Some(mode) = d.modes.get(m) else {
            area.draw(&Text::new("(no mode)", (px(20.0, s), px(30.0, s)), font(13.0, s, &MUTED))).map_err(de)?;
            continue;
        };
        let f = u.frequency(mode.frequency_hz);
        let title = format!("{} ({}) {:.1} {} · coupling {:.1e}", m + 1, mode.label, f, u.labels().frequency, mode.coupling);
        note(id, &title);
        let mut chart = ChartBuilder::on(area)
            .caption(title, font(13.0, s, &label_color(&mode.label, m)))
            .margin(px(4.0, s))
            .margin_right(px(12.0, s))
            .x_label_area_size(px(if m >= 2 { 38.0 } else { 24.0 }, s))
            .y_label_area_size(px(40.0, s))
            .build_cartesian_2d(r0..r1, -1.1..1.1)
            .map_err(de)?;
        chart
            .configure_mesh()
            .x_desc(if m >= 2 { "Radius r [m]" } else { "" })
            .house_style(11.0, s)
            .x_labels(6)
            .y_labels(5)
            .x_label_formatter(&|v| format!("{v:.2}"))
            .y_label_formatter(&|v| format!("{v:.1}"))
            .draw()
            .map_err(de)?;
        chart.draw_series(LineSeries::new([(r0, 0.0), (r1, 0.0)], ZERO.stroke_width(1))).map_err(de)?;
        for (k, comp) in [&mode.lead, &mode.flap, &mode.torsion, &mode.elongation].iter().enumerate() {
            let pts = d.radius.iter().zip(comp.iter()).map(|(&r, &v)| (r, v * scale));
            for seg in segments(pts) {
                chart.draw_series(LineSeries::new(seg, SHAPE_COLORS[k].stroke_width(width))).map_err(de)?;
            }
        }
    }
    root.present().map_err(de)
}

// ---- tailoring map -------------------------------------------------------------------------------------

/// Colour of onset Mach fraction t ∈ [0, 1] (0: early flutter, dark red; 1: late, pale yellow).
fn heat(t: f64) -> RGBColor {
    const STOPS: [(f64, (u8, u8, u8)); 5] =
        [(0.0, (0x67, 0x00, 0x1f)), (0.25, (0xb2, 0x18, 0x2b)), (0.5, (0xe0, 0x6c, 0x3c)), (0.75, (0xf4, 0xb6, 0x5a)), (1.0, (0xfc, 0xf0, 0xb0))];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    for w in STOPS.windows(2) {
        let ((a, ca), (b, cb)) = (w[0], w[1]);
        if t <= b {
            let u = (t - a) / (b - a);
            let mix = |x: u8, y: u8| (x as f64 + u * (y as f64 - x as f64)).round() as u8;
            return RGBColor(mix(ca.0, cb.0), mix(ca.1, cb.1), mix(ca.2, cb.2));
        }
    }
    RGBColor(0xfc, 0xf0, 0xb0)
}

const NO_FLUTTER: RGBColor = RGBColor(0x2b, 0x6c, 0xb0);

/// A caption style for `text` on `area` at `size` (scaled by `s`), shrunk down to 10 pt until the
/// text fits the area's width less `margin` pixels each side; notes on canvas `id` whether it fits.
fn fitted_caption(id: &str, area: &Area, text: &str, size: f64, margin: i32, s: f64) -> R<TextStyle<'static>> {
    let avail = area.dim_in_pixel().0 as i32 - 2 * margin.max(title_reserve(s).round() as i32);
    let mut sz = size;
    loop {
        let w = area.estimate_text_size(text, &font(sz, s, &INK)).map_err(de)?.0 as i32;
        if w <= avail {
            note(id, format!("title fits: {text}"));
            return Ok(font(sz, s, &INK));
        }
        if sz <= 10.0 {
            note(id, format!("title clipped: {text}"));
            return Ok(font(sz, s, &INK));
        }
        sz -= 0.5;
    }
}

/// The colour scale of the tailoring map: the range of the onsets computed so far (at least 0.01
/// wide, centred on a single value), or `mach_min … mach_max` before any onset is known.
fn map_scale(rows: &[TailoringRowData], mach_min: f64, mach_max: f64) -> (f64, f64) {
    let onsets = rows.iter().flat_map(|r| r.onset_mach.iter().flatten().copied()).filter(|m| m.is_finite());
    let (lo, hi) = onsets.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), m| (a.min(m), b.max(m)));
    if !(lo.is_finite() && hi.is_finite()) {
        return (mach_min, mach_max);
    }
    if hi - lo < 0.01 {
        let c = 0.5 * (lo + hi);
        return (c - 0.005, c + 0.005);
    }
    (lo, hi)
}

#[allow(clippy::too_many_arguments)]
pub fn tailoring_map(id: &str, rows: &[TailoringRowData], fibers: &[f64], sigmas: &[f64], mach_min: f64, mach_max: f64, marker_fiber: f64, marker_phase: i32) -> R<()> {
    forget(id);
    let (root, s) = open(id)?;
    let nf = fibers.len().max(1);
    let ns = sigmas.len().max(1);
    // A narrow canvas (a phone): a narrower colour bar and a shorter title.
    let narrow = (root.dim_in_pixel().0 as f64 / s) < 520.0;
    let (main, bar) = root.split_horizontally(root.dim_in_pixel().0 as i32 - px(if narrow { 120.0 } else { 150.0 }, s));
    let title = if narrow {
        format!("Onset Mach over Λ_F, σ ({}/{})", rows.len(), fibers.len())
    } else {
        format!("Flutter-onset Mach over Λ_F and σ ({} of {} fibre angles)", rows.len(), fibers.len())
    };
    let title_style = fitted_caption(id, &main, &title, 15.0, px(6.0, s), s)?;
    // Every fibre angle labelled if there is room (about 30 px each), else every other one.
    let every = if (main.dim_in_pixel().0 as f64 / s - 70.0) / nf as f64 >= 30.0 { 1 } else { 2 };
    let mut chart = ChartBuilder::on(&main)
        .caption(title, title_style)
        .margin(px(6.0, s))
        .x_label_area_size(px(42.0, s))
        .y_label_area_size(px(58.0, s))
        .build_cartesian_2d(-0.5..(nf as f64 - 0.5), -0.5..(ns as f64 - 0.5))
        .map_err(de)?;
    let fx = |v: &f64| {
        let i = v.round();
        if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < fibers.len() && (i as usize).is_multiple_of(every) { format!("{:.0}", fibers[i as usize]) } else { String::new() }
    };
    let fy = |v: &f64| {
        let i = v.round();
        if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < sigmas.len() { format!("{:.0}", sigmas[i as usize]) } else { String::new() }
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("Fibre sweep Λ_F [deg]")
        .y_desc("Interblade phase σ [deg]")
        .label_style(font(12.0, s, &INK))
        .axis_desc_style(font(13.0, s, &INK))
        .axis_style(INK)
        .x_labels(nf.min(19))
        .y_labels(ns)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(de)?;
    remember(id, &chart);
    let (mach_min, mach_max) = map_scale(rows, mach_min, mach_max);
    let span = (mach_max - mach_min).max(1e-9);
    for (i, &f) in fibers.iter().enumerate() {
        let row = rows.iter().find(|r| (r.fiber_deg - f).abs() < 1e-9);
        for j in 0..ns {
            let (x0, x1, y0, y1) = (i as f64 - 0.5, i as f64 + 0.5, j as f64 - 0.5, j as f64 + 0.5);
            match row.map(|r| r.onset_mach.get(j).copied().flatten()) {
                None => {
                    chart.draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], RGBColor(0xf4, 0xf4, 0xf4).filled()))).map_err(de)?;
                }
                Some(Some(m)) => {
                    chart.draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], heat((m - mach_min) / span).filled()))).map_err(de)?;
                }
                Some(None) => {
                    chart.draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], WHITE.filled()))).map_err(de)?;
                    let (cx, cy) = chart.backend_coord(&(i as f64, j as f64));
                    let r = px(3.0, s);
                    main.draw(&Circle::new((cx, cy), r, NO_FLUTTER.filled())).map_err(de)?;
                }
            }
        }
    }
    // Cell borders.
    for i in 0..=nf {
        let x = i as f64 - 0.5;
        chart.draw_series(LineSeries::new([(x, -0.5), (x, ns as f64 - 0.5)], RGBColor(0xdd, 0xdd, 0xdd).stroke_width(1))).map_err(de)?;
    }
    // The current setting.
    if marker_fiber.is_finite() {
        if let Some((i, _)) = fibers.iter().enumerate().min_by(|a, b| (a.1 - marker_fiber).abs().total_cmp(&(b.1 - marker_fiber).abs())) {
            let (ya, yb) = if marker_phase >= 0 && (marker_phase as usize) < ns {
                (marker_phase as f64 - 0.5, marker_phase as f64 + 0.5)
            } else {
                (-0.5, ns as f64 - 0.5)
            };
            let w = (3.0 * s).round().max(1.0) as u32;
            chart.draw_series(std::iter::once(Rectangle::new([(i as f64 - 0.5, ya), (i as f64 + 0.5, yb)], INK.stroke_width(w)))).map_err(de)?;
        }
    }
    // Colour bar and legend.
    let (bw, bh) = bar.dim_in_pixel();
    let (top, bottom) = (px(40.0, s), bh as i32 - px(110.0, s));
    let x0 = px(14.0, s);
    let x1 = x0 + px(22.0, s);
    let n = 60;
    for k in 0..n {
        let t = 1.0 - k as f64 / n as f64;
        let ya = top + (bottom - top) * k / n;
        let yb = top + (bottom - top) * (k + 1) / n + 1;
        bar.draw(&Rectangle::new([(x0, ya), (x1, yb)], heat(t).filled())).map_err(de)?;
    }
    bar.draw(&Text::new("onset M", (x0, top - px(22.0, s)), font(12.0, s, &INK))).map_err(de)?;
    let dm = if span < 0.2 { 3 } else { 2 };
    note(id, format!("colour scale: onset M {mach_min:.dm$} … {mach_max:.dm$}"));
    for k in 0..=4 {
        let t = k as f64 / 4.0;
        let y = bottom - ((bottom - top) as f64 * t) as i32;
        bar.draw(&Text::new(format!("{:.dm$}", mach_min + t * span), (x1 + px(6.0, s), y - px(6.0, s)), font(11.0, s, &INK))).map_err(de)?;
    }
    let ly = bottom + px(18.0, s);
    bar.draw(&Circle::new((x0 + px(6.0, s), ly + px(6.0, s)), px(3.0, s), NO_FLUTTER.filled())).map_err(de)?;
    bar.draw(&Text::new("no flutter", (x0 + px(16.0, s), ly), font(11.0, s, &INK))).map_err(de)?;
    bar.draw(&Rectangle::new([(x0, ly + px(20.0, s)), (x0 + px(12.0, s), ly + px(32.0, s))], RGBColor(0xf4, 0xf4, 0xf4).filled())).map_err(de)?;
    bar.draw(&Text::new("pending", (x0 + px(16.0, s), ly + px(20.0, s)), font(11.0, s, &INK))).map_err(de)?;
    bar.draw(&Rectangle::new([(x0, ly + px(40.0, s)), (x0 + px(12.0, s), ly + px(52.0, s))], INK.stroke_width(2))).map_err(de)?;
    bar.draw(&Text::new("setting", (x0 + px(16.0, s), ly + px(40.0, s)), font(11.0, s, &INK))).map_err(de)?;
    let _ = bw;
    root.present().map_err(de)
}

// ---- reading the flutter plots: nearest curve, all σ of one mode (paper Figs. 12–13) ---------------

/// A flutter plot the pointer can be over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FlutterView {
    /// Frequency against the abscissa (at the σ choice).
    Frequency,
    /// Damping against the abscissa (at the σ choice).
    Damping,
    /// Damping against σ at one operating point.
    Phase,
    /// Damping of mode r (0-based) against the abscissa, one curve per σ.
    AllPhases(usize),
}

/// The drawn point nearest the pointer: its mode (1-based) and label, σ, abscissa and value in the
/// display units, operating point and convergence.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Nearest {
    pub mode: usize,
    pub label: String,
    pub sigma_deg: f64,
    pub x: f64,
    pub value: f64,
    pub speed_index: usize,
    pub converged: bool,
}

/// One drawn point of a flutter view: (x, y, σ [deg], speed index, converged).
type ViewPoint = (f64, f64, f64, usize, bool);

/// The curves of flutter view `view` as drawn (display units): (mode index, points).
fn view_curves(sol: &Solution, view: FlutterView, choice: Option<usize>, x: XAxis, speed_index: usize, u: Units) -> Vec<(usize, Vec<ViewPoint>)> {
    let Some(first) = sol.phases.first() else { return Vec::new() };
    let line = |pick_root: &dyn Fn(usize) -> Option<(SolutionRoot, f64)>, q: Quantity| -> Vec<ViewPoint> {
        first
            .speeds
            .iter()
            .enumerate()
            .filter_map(|(i, sp)| {
                let (root, sigma) = pick_root(i)?;
                let y = match q {
                    Quantity::Frequency => u.frequency(root.frequency_hz),
                    Quantity::Damping => u.damping(&root),
                };
                Some((x_of(x, sp.speed_m_s, sp.mach, sp.rpm, u), y, sigma, i, root.converged))
            })
            .collect()
    };
    match view {
        FlutterView::Frequency | FlutterView::Damping => {
            let q = if view == FlutterView::Frequency { Quantity::Frequency } else { Quantity::Damping };
            (0..sol.labels.len()).map(|r| (r, line(&|i| pick(sol, choice, i, r).map(|(a, b)| (a.clone(), b)), q))).collect()
        }
        FlutterView::Phase => (0..sol.labels.len())
            .map(|r| {
                let pts = sol
                    .phases
                    .iter()
                    .filter_map(|ph| {
                        let root = ph.speeds.get(speed_index)?.roots.get(r)?;
                        Some((ph.sigma_deg, u.damping(root), ph.sigma_deg, speed_index, root.converged))
                    })
                    .collect();
                (r, pts)
            })
            .collect(),
        FlutterView::AllPhases(r) => sol
            .phases
            .iter()
            .enumerate()
            .map(|(n, _)| (r, line(&|i| pick(sol, Some(n), i, r).map(|(a, b)| (a.clone(), b)), Quantity::Damping)))
            .collect(),
    }
}

/// The drawn point of `view` nearest the pointer at (`at_x`, `at_y`) in plot units, measured in
/// pixels (`px_per_x`, `px_per_y`): the curve is chosen by its distance to the pointer (segments
/// between drawn points), the point reported is the nearer end of that segment.
#[allow(clippy::too_many_arguments)] // the page's hover query, flattened by the caller
pub fn nearest(sol: &Solution, view: FlutterView, choice: Option<usize>, x: XAxis, speed_index: usize, u: Units, at: (f64, f64), px_per: (f64, f64)) -> Option<Nearest> {
    let (ax, ay) = (at.0 * px_per.0, at.1 * px_per.1);
    let mut best: Option<(f64, usize, ViewPoint)> = None;
    let mut consider = |d: f64, r: usize, p: ViewPoint| {
        if d.is_finite() && best.as_ref().is_none_or(|b| d < b.0) {
            best = Some((d, r, p));
        }
    };
    for (r, pts) in view_curves(sol, view, choice, x, speed_index, u) {
        let pts: Vec<ViewPoint> = pts.into_iter().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        for (k, p) in pts.iter().enumerate() {
            let (px_, py_) = (p.0 * px_per.0, p.1 * px_per.1);
            consider(((px_ - ax).powi(2) + (py_ - ay).powi(2)).sqrt(), r, *p);
            if let Some(q) = pts.get(k + 1) {
                let (qx, qy) = (q.0 * px_per.0, q.1 * px_per.1);
                let (dx, dy) = (qx - px_, qy - py_);
                let len2 = dx * dx + dy * dy;
                if len2 > 0.0 {
                    let t = (((ax - px_) * dx + (ay - py_) * dy) / len2).clamp(0.0, 1.0);
                    let d = ((px_ + t * dx - ax).powi(2) + (py_ + t * dy - ay).powi(2)).sqrt();
                    consider(d, r, if t < 0.5 { *p } else { *q });
                }
            }
        }
    }
    best.map(|(_, r, p)| Nearest {
        mode: r + 1,
        label: sol.labels.get(r).cloned().unwrap_or_default(),
        sigma_deg: p.2,
        x: p.0,
        value: p.1,
        speed_index: p.3,
        converged: p.4,
    })
}

/// The operating point whose abscissa is nearest `at_x` (a click on a flutter plot).
pub fn speed_index_at(sol: &Solution, x: XAxis, u: Units, at_x: f64) -> Option<usize> {
    let first = sol.phases.first()?;
    first
        .speeds
        .iter()
        .enumerate()
        .map(|(i, sp)| (i, (x_of(x, sp.speed_m_s, sp.mach, sp.rpm, u) - at_x).abs()))
        .filter(|p| p.1.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|p| p.0)
}

/// The per-mode V-g/V-f table (NASTRAN style) of mode `r` (0-based): per σ and operating point,
/// Mach, rotor speed, flight speed, σ, the damping and the frequency in the display units.
pub fn mode_vg_table(sol: &Solution, r: usize, u: Units) -> Table {
    let rotating = sol.phases.first().is_some_and(|ph| ph.speeds.iter().any(|sp| sp.rpm > 0.0));
    let mut columns = vec!["mach".to_string()];
    if rotating {
        columns.push(u.rotor_column().to_string());
    }
    columns.extend(["speed_m_s", "sigma_deg"].map(String::from));
    columns.push(u.damping_column().to_string());
    columns.push(u.frequency_column().to_string());
    columns.push("converged".to_string());
    let mut rows = Vec::new();
    for ph in &sol.phases {
        for sp in &ph.speeds {
            let Some(root) = sp.roots.get(r) else { continue };
            let mut row = vec![num(sp.mach)];
            if rotating {
                row.push(num(u.rotor(sp.rpm)));
            }
            row.extend([num(sp.speed_m_s), num(ph.sigma_deg), num(u.damping(root)), num(u.frequency(root.frequency_hz)), root.converged.into()]);
            rows.push(row);
        }
    }
    Table { columns, rows }
}

/// Damping of mode `r` (0-based) against Mach/rpm/speed with one curve per σ (paper Figs. 12–13):
/// the "least stable" curves of the damping plot jump between these.
pub fn damping_all_phases(id: &str, sol: &Solution, r: usize, x: XAxis, speed_index: i32, u: Units) -> R<()> {
    if r >= sol.labels.len() {
        return Err(format!("mode {} out of range (1 … {})", r + 1, sol.labels.len()));
    }
    let (root, s) = open(id)?;
    let curves: Vec<Vec<(f64, f64, bool)>> = view_curves(sol, FlutterView::AllPhases(r), None, x, 0, u)
        .into_iter()
        .map(|(_, pts)| pts.into_iter().map(|p| (p.0, p.1, p.4)).collect())
        .collect();
    let xs: Vec<f64> = curves.iter().flatten().map(|p| p.0).filter(|v| v.is_finite()).collect();
    let (mut x0, mut x1) = (xs.iter().copied().fold(f64::INFINITY, f64::min), xs.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    if !(x0.is_finite() && x1.is_finite()) {
        (x0, x1) = (0.0, 1.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let ys: Vec<f64> = curves.iter().flatten().map(|p| p.1).filter(|v| v.is_finite()).collect();
    let lo = ys.iter().copied().fold(0.0_f64, f64::min);
    let hi = ys.iter().copied().fold(0.0_f64, f64::max);
    let span = (hi - lo).max(1e-6);
    let (y0, y1) = (lo - 0.06 * span, hi + 0.12 * span);
    let dxd = x_decimals(x, x1 - x0);
    let dy = decimals(span.max(hi.abs()).max(lo.abs()));
    let fx = move |v: &f64| format!("{v:.dxd$}");
    let fy = move |v: &f64| format!("{v:.dy$}");
    let label = &sol.labels[r];
    let title = format!("Mode {} ({label}) at every σ, Λ_F = {:.0}°", r + 1, sol.fiber_deg);
    note(id, &title);
    note(id, x_desc(x, u));
    note(id, u.damping_desc());
    let mut chart = ChartBuilder::on(&root)
        .caption(&title, fit_title(id, &root, &title, 15.0, s, &INK)?)
        .margin_top(px(6.0, s))
        .margin_left(px(8.0, s))
        .margin_bottom(px(6.0, s))
        .margin_right(px(58.0, s))
        .x_label_area_size(px(42.0, s))
        .y_label_area_size(px(58.0, s))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc(x_desc(x, u))
        .y_desc(u.damping_desc())
        .house_style(12.0, s)
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(de)?;
    remember(id, &chart);
    let thin = s.round().max(1.0) as u32;
    let width = (2.0 * s).round().max(1.0) as u32;
    chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], ZERO.stroke_width(width))).map_err(de)?;
    let text = u.labels().damping_unstable;
    note(id, text);
    let (zx, zy) = chart.backend_coord(&(x0, y0));
    root.draw(&Text::new(text, (zx + px(4.0, s), zy - px(4.0, s)), font(11.0, s, &ZERO).pos(Pos::new(HPos::Left, VPos::Bottom)))).map_err(de)?;
    if let Some(sp) = sol.phases.first().and_then(|ph| usize::try_from(speed_index).ok().and_then(|i| ph.speeds.get(i))) {
        let xv = x_of(x, sp.speed_m_s, sp.mach, sp.rpm, u);
        chart
            .draw_series(DashedLineSeries::new([(xv, y0), (xv, y1)], px(5.0, s), px(4.0, s), SELECTED.stroke_width(thin)))
            .map_err(de)?;
    }
    let labels: Vec<String> = sol.phases.iter().map(|ph| format!("σ {:.0}°", ph.sigma_deg)).collect();
    let ends = root_curves(&mut chart, &curves, &labels, width, 2.2, s)?;
    // The onset of this mode over all σ: the first zero crossing of its curves.
    let onset = sol.phases.iter().filter_map(|ph| ph.onset.filter(|o| o.mode == r + 1)).min_by(|a, b| a.speed_m_s.total_cmp(&b.speed_m_s));
    if let Some(o) = onset {
        let xv = x_of(x, o.speed_m_s, o.mach, o.rpm, u);
        chart.draw_series([Circle::new((xv, 0.0), px(6.0, s), MARKER.filled())]).map_err(de)?;
        let (mx, my) = chart.backend_coord(&(xv, 0.0));
        let right = xv > x0 + 0.55 * (x1 - x0);
        let pos = Pos::new(if right { HPos::Right } else { HPos::Left }, VPos::Bottom);
        let dx = if right { -px(10.0, s) } else { px(10.0, s) };
        let text = format!("onset σ {:.0}°, M {:.3}", o.sigma_deg, o.mach);
        note(id, &text);
        root.draw(&Text::new(text, (mx + dx, my - px(8.0, s)), font(12.0, s, &MARKER).pos(pos))).map_err(de)?;
    }
    end_labels_sized(&root, ends, s, 11.0)?;
    root.present().map_err(de)
}
