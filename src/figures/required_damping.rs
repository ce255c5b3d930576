//! The structural damping each fibre sweep needs for the operating line to be free of flutter,
//! against fibre sweep Λ_F (docs/method/flutter.md §4): the V-g estimate max(0, ζ_s − ζ_least) of
//! the tailoring map's rows as a line with open circles, the verified values (where a row carries
//! them) as filled dots, the margin level ζ_m as a dashed line, the slider's angle marked. In the
//! damping ratio ζ [%], or in g = 2ζ [%] when the page shows damping as g.

use super::frame::Frame;
use super::labels::{Labels, Note, Rect};
use super::{de, draw_curve, px, stroke, Damping, Sheet, Units, MARKER, MUTED, PALETTE, R};
use crate::flutter::TailoringRow;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// What the figure shows: the map's rows so far, its fibre angles [deg], the margin level ζ_m and
/// the slider's fibre sweep [deg] (NaN: none).
#[derive(Debug, Clone)]
pub struct RequiredDamping {
    pub rows: Vec<TailoringRow>,
    pub fibers: Vec<f64>,
    pub margin_damping: f64,
    pub marker_fiber: f64,
}

/// Draw `fig` in the units `u` (g when the page's damping unit is g, else ζ).
pub fn required_damping<DB: DrawingBackend>(sheet: &Sheet<DB>, fig: &RequiredDamping, u: Units) -> R<()> {
    let s = sheet.s;
    let (factor, name) = if u.damping == Damping::G { (200.0, "g") } else { (100.0, "ζ_s") };
    let mut rows: Vec<&TailoringRow> = fig.rows.iter().collect();
    rows.sort_by(|a, b| a.fiber_deg.total_cmp(&b.fiber_deg));
    let estimate: Vec<(f64, f64)> =
        rows.iter().map(|r| (r.fiber_deg, r.required_damping_estimate.map_or(f64::NAN, |z| factor * z))).collect();
    let verified: Vec<(f64, f64)> =
        rows.iter().filter_map(|r| r.required_damping.as_ref()?.damping_ratio.map(|z| (r.fiber_deg, factor * z))).collect();
    let (x0, x1) = match (fig.fibers.first(), fig.fibers.last()) {
        (Some(a), Some(b)) if b > a => (*a, *b),
        _ => (-90.0, 90.0),
    };
    let margin = factor * fig.margin_damping;
    let top = estimate.iter().chain(&verified).map(|p| p.1).filter(|v| v.is_finite()).fold(margin, f64::max);
    let ymax = if top > 0.0 { top * 1.12 } else { 1.0 };
    let title = format!("Structural damping for no flutter up to the line's top ({} of {} fibre angles)", rows.len(), fig.fibers.len());
    let y_desc = format!("{name} needed [%]");
    sheet.note(&title);
    let frame = Frame { x_labels: 13, ..Frame::compact(&title, "Fibre sweep Λ_F [deg]", &y_desc) };
    let d = if ymax < 2.0 {
        2
    } else if ymax < 20.0 {
        1
    } else {
        0
    };
    let mut chart = frame.build(sheet, &sheet.root, x0..x1, 0.0..ymax, &|v| format!("{v:.0}"), &|v| format!("{v:.d$}"))?;
    let plot = Rect::of_plot(&chart);
    let mut placed = Labels::new(sheet);
    // The margin level: angles below the line are free of flutter with the damping assumed allowable.
    if margin > 0.0 {
        draw_curve(
            &mut chart,
            [(x0, margin), (x1, margin)].into_iter(),
            MUTED.stroke_width(stroke(1.5, s)),
            Some((px(6.0, s), px(4.0, s))),
        )?;
        let (mx, my) = chart.backend_coord(&(x1, margin));
        let text = format!("margin level {name} {margin:.1} %");
        placed.place(
            sheet,
            &Note { text: &text, size: 12.0, color: MUTED },
            &[((mx - px(4.0, s), my - px(3.0, s)), Pos::new(HPos::Right, VPos::Bottom))],
            plot,
        )?;
    }
    let line = PALETTE[0];
    draw_curve(&mut chart, estimate.iter().copied(), line.stroke_width(stroke(2.0, s)), None)?;
    chart
        .draw_series(estimate.iter().filter(|p| p.1.is_finite()).map(|&p| Circle::new(p, px(3.5, s), line.stroke_width(stroke(1.5, s)))))
        .map_err(de)?;
    chart.draw_series(verified.iter().map(|&p| Circle::new(p, px(4.5, s), PALETTE[1].filled()))).map_err(de)?;
    sheet.note(format!("curve estimate: {}", estimate.iter().filter(|p| p.1.is_finite()).count()));
    if !verified.is_empty() {
        sheet.note(format!("curve verified: {}", verified.len()));
    }
    if fig.marker_fiber.is_finite() {
        let m = fig.marker_fiber.clamp(x0, x1);
        chart.draw_series(LineSeries::new([(m, 0.0), (m, ymax)], MARKER.stroke_width(stroke(2.0, s)))).map_err(de)?;
        let (mx, my) = chart.backend_coord(&(m, ymax));
        let text = format!("Λ_F = {:.0}°", fig.marker_fiber);
        let left = ((mx + px(6.0, s), my + px(4.0, s)), Pos::new(HPos::Left, VPos::Top));
        let right = ((mx - px(6.0, s), my + px(4.0, s)), Pos::new(HPos::Right, VPos::Top));
        let order = if m > x0 + 0.75 * (x1 - x0) { [right, left] } else { [left, right] };
        placed.place(sheet, &Note { text: &text, size: 13.0, color: MARKER }, &order, plot)?;
    }
    let legend = if verified.is_empty() {
        "○ estimate from the least damping ratio (V-g reading)".to_string()
    } else {
        "○ estimate (V-g reading) · ● verified by a solve".to_string()
    };
    let (lx, ly) = (plot.left + px(8.0, s), plot.top + px(6.0, s));
    placed.place(sheet, &Note { text: &legend, size: 12.0, color: line }, &[((lx, ly), Pos::new(HPos::Left, VPos::Top))], plot)?;
    Ok(())
}
