//! Drawing the studies' results with plotters on `<canvas>` elements (plotters-canvas).
//!
//! The page sizes each canvas's backing store to CSS size × devicePixelRatio; plotters thinks in
//! backing pixels, so every font size, margin and line width here is scaled by that ratio.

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
    Ok((root, s.clamp(0.5, 4.0)))
}

fn font(size: f64, s: f64, color: &RGBColor) -> TextStyle<'static> {
    (FONT, size * s).into_font().color(color)
}

/// Decimals for tick labels of an axis spanning 0 … `max`.
fn decimals(max: f64) -> usize {
    if !(max > 0.0) || !max.is_finite() {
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
fn end_labels(root: &Area, mut ends: Vec<(i32, i32, String, RGBColor)>, s: f64) -> R<()> {
    let gap = (15.0 * s).round() as i32;
    ends.sort_by_key(|e| e.1);
    for i in 1..ends.len() {
        if ends[i].1 - ends[i - 1].1 < gap {
            ends[i].1 = ends[i - 1].1 + gap;
        }
    }
    // If the stack ran off the bottom, shift it back up.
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
        let style = font(13.0, s, &color).pos(Pos::new(HPos::Left, VPos::Center));
        root.draw(&Text::new(label, (x + (6.0 * s) as i32, y), style)).map_err(de)?;
    }
    Ok(())
}

fn caption_style(s: f64) -> TextStyle<'static> {
    font(16.0, s, &INK)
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
pub fn fiber_sweep(id: &str, sw: &FiberSweep, marker_deg: f64) -> R<()> {
    let (root, s) = open(id)?;
    let xs: Vec<f64> = sw.points.iter().map(|p| p.fiber_deg).collect();
    let (x0, x1) = match (xs.first(), xs.last()) {
        (Some(a), Some(b)) if b > a => (*a, *b),
        _ => (-90.0, 90.0),
    };
    let ymax = y_limit(sw.points.iter().flat_map(|p| p.frequencies_hz.iter()));
    let d = decimals(ymax);
    let fy = move |v: &f64| format!("{v:.d$}");
    let fx = |v: &f64| format!("{v:.0}");
    let title = format!("Natural frequencies against fibre sweep at {:.0} rpm", sw.rpm);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, caption_style(s))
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
        .y_desc("Frequency [Hz]")
        .label_style(font(13.0, s, &INK))
        .axis_desc_style(font(14.0, s, &INK))
        .light_line_style(GRID_LIGHT)
        .bold_line_style(GRID_BOLD)
        .axis_style(INK)
        .x_labels(13)
        .y_labels(8)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(de)?;
    let width = (2.0 * s).round().max(1.0) as u32;
    let mut ends = Vec::new();
    for (k, label) in sw.labels.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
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
        for (k, _) in sw.labels.iter().enumerate() {
            let ys: Vec<f64> = sw.points.iter().map(|p| p.frequencies_hz.get(k).copied().unwrap_or(f64::NAN)).collect();
            if let Some(y) = interpolate(&xs, &ys, m) {
                let color = PALETTE[k % PALETTE.len()];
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
pub fn campbell(id: &str, c: &Campbell, marker_rpm: f64) -> R<()> {
    let (root, s) = open(id)?;
    let xmax = c.rpm.iter().copied().filter(|v| v.is_finite()).fold(0.0_f64, f64::max);
    let xmax = if xmax > 0.0 { xmax } else { 1.0 };
    let ymax = y_limit(c.frequencies_hz.iter().flatten());
    let d = decimals(ymax);
    let dx_ = decimals(xmax);
    let fy = move |v: &f64| format!("{v:.d$}");
    let fx = move |v: &f64| format!("{v:.dx_$}");
    let title = format!("Campbell diagram at fibre sweep Λ_F = {:.0}°", c.fiber_deg);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, caption_style(s))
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
        .x_desc("Rotor speed [rpm]")
        .y_desc("Frequency [Hz]")
        .label_style(font(13.0, s, &INK))
        .axis_desc_style(font(14.0, s, &INK))
        .light_line_style(GRID_LIGHT)
        .bold_line_style(GRID_BOLD)
        .axis_style(INK)
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(de)?;
    // Engine-order lines nP: f = n · rpm / 60 (rev/min → Hz).
    let thin = s.round().max(1.0) as u32;
    let mut last_top_label: Option<i32> = None;
    // At most 12 orders (beyond that the fan of lines only hides the modes).
    for n in 1..=MAX_ORDER {
        let f_end = n as f64 * xmax / 60.0;
        let label = format!("{n}P");
        if f_end <= ymax {
            chart
                .draw_series(DashedLineSeries::new([(0.0, 0.0), (xmax, f_end)], px(6.0, s), px(4.0, s), ORDER.stroke_width(thin)))
                .map_err(de)?;
            let (lx, ly) = chart.backend_coord(&(xmax, f_end));
            let style = font(12.0, s, &ORDER_TEXT).pos(Pos::new(HPos::Right, VPos::Bottom));
            root.draw(&Text::new(label, (lx - px(3.0, s), ly - px(3.0, s)), style)).map_err(de)?;
        } else {
            let x_exit = ymax * 60.0 / n as f64;
            if x_exit < 0.2 * xmax {
                break;
            }
            chart
                .draw_series(DashedLineSeries::new([(0.0, 0.0), (x_exit, ymax)], px(6.0, s), px(4.0, s), ORDER.stroke_width(thin)))
                .map_err(de)?;
            let (lx, ly) = chart.backend_coord(&(x_exit, ymax));
            if last_top_label.map_or(true, |p| (p - lx).abs() >= px(26.0, s)) {
                let style = font(12.0, s, &ORDER_TEXT).pos(Pos::new(HPos::Left, VPos::Top));
                root.draw(&Text::new(label, (lx + px(3.0, s), ly + px(3.0, s)), style)).map_err(de)?;
                last_top_label = Some(lx);
            }
        }
    }
    let width = (2.0 * s).round().max(1.0) as u32;
    let mut ends = Vec::new();
    for (k, label) in c.labels.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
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
        root.draw(&Text::new(format!("{marker_rpm:.0} rpm"), (mx - px(4.0, s), my - px(4.0, s)), style))
            .map_err(de)?;
    }
    end_labels(&root, ends, s)?;
    root.present().map_err(de)
}

/// Frequencies of the modes at one setting, as a stem plot against mode number.
pub fn modes(id: &str, r: &ModesReport, title: &str) -> R<()> {
    let (root, s) = open(id)?;
    let n = r.modes.len().max(1);
    let ymax = y_limit(r.modes.iter().map(|m| &m.frequency_hz)) * 1.1;
    let d = decimals(ymax);
    let fy = move |v: &f64| format!("{v:.d$}");
    let fx = |v: &f64| if (v - v.round()).abs() < 1e-9 && *v >= 1.0 { format!("{v:.0}") } else { String::new() };
    let mut chart = ChartBuilder::on(&root)
        .caption(title, caption_style(s))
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
        .y_desc("Frequency [Hz]")
        .label_style(font(13.0, s, &INK))
        .axis_desc_style(font(14.0, s, &INK))
        .light_line_style(GRID_LIGHT)
        .bold_line_style(GRID_BOLD)
        .axis_style(INK)
        .disable_x_mesh()
        .x_labels(n + 1)
        .y_labels(8)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
        .map_err(de)?;
    let width = (3.0 * s).round().max(1.0) as u32;
    for (k, m) in r.modes.iter().enumerate() {
        if !m.frequency_hz.is_finite() {
            continue;
        }
        let color = PALETTE[k % PALETTE.len()];
        let x = (k + 1) as f64;
        chart
            .draw_series(LineSeries::new([(x, 0.0), (x, m.frequency_hz)], color.stroke_width(width)))
            .map_err(de)?;
        chart
            .draw_series(std::iter::once(Circle::new((x, m.frequency_hz), px(5.0, s), color.filled())))
            .map_err(de)?;
        let (lx, ly) = chart.backend_coord(&(x, m.frequency_hz));
        let style = font(13.0, s, &color).pos(Pos::new(HPos::Center, VPos::Bottom));
        let text = format!("{} {:.*} Hz", m.label, decimals(m.frequency_hz.abs()).min(3), m.frequency_hz);
        root.draw(&Text::new(text, (lx, ly - px(8.0, s)), style)).map_err(de)?;
    }
    root.present().map_err(de)
}

/// A plot that does not apply: title and an explanation, wrapped to the canvas width.
pub fn message(id: &str, title: &str, text: &str) -> R<()> {
    let (root, s) = open(id)?;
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
