//! Natural frequencies against fibre sweep Λ_F (paper Fig. 5), the slider's fibre sweep marked by
//! a vertical line with a dot on each curve.

use super::frame::Frame;
use super::labels::{Labels, Note, Rect};
use super::{de, decimals, interpolate, label_color, mode_curves, px, stroke, y_limit, Sheet, Units, MARKER, R};
use crate::studies::FiberSweep;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Frequencies against fibre sweep, the current fibre sweep `marker_deg` marked (NaN: none); the
/// curves are named at the marker's angle.
pub fn fiber_sweep<DB: DrawingBackend>(sheet: &Sheet<DB>, sw: &FiberSweep, marker_deg: f64, u: Units) -> R<()> {
    let s = sheet.s;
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
    let title = format!("Natural frequencies against fibre sweep at {}", u.rotor_text(sw.rpm));
    sheet.note(&title);
    sheet.note(u.frequency_desc());
    let frame = Frame { x_labels: 13, ..Frame::large(&title, "Fibre sweep Λ_F [deg]", u.frequency_desc()) };
    let mut chart = frame.build(sheet, &sheet.root, x0..x1, 0.0..ymax, &|v| format!("{v:.0}"), &|v| format!("{v:.d$}"))?;
    // Modes named at the slider's fibre angle (the mode shapes' names there).
    let labels = sw.labels_near(marker_deg);
    let ends = mode_curves(sheet, &mut chart, &labels, None, |k| {
        sw.points.iter().map(|p| (p.fiber_deg, p.frequencies_hz.get(k).copied().unwrap_or(f64::NAN))).collect()
    })?;
    let plot = Rect::of_plot(&chart);
    let mut placed = Labels::new(sheet);
    if marker_deg.is_finite() {
        let m = marker_deg.clamp(x0, x1);
        chart.draw_series(LineSeries::new([(m, 0.0), (m, ymax)], MARKER.stroke_width(stroke(2.0, s)))).map_err(de)?;
        for (k, label) in labels.iter().enumerate() {
            let ys: Vec<f64> = sw.points.iter().map(|p| p.frequencies_hz.get(k).copied().unwrap_or(f64::NAN)).collect();
            if let Some(y) = interpolate(&xs, &ys, m) {
                chart.draw_series(std::iter::once(Circle::new((m, y), px(4.0, s), label_color(label, k).filled()))).map_err(de)?;
            }
        }
        let (mx, my) = chart.backend_coord(&(m, ymax));
        let text = format!("Λ_F = {marker_deg:.0}°");
        let left = ((mx + px(6.0, s), my + px(4.0, s)), Pos::new(HPos::Left, VPos::Top));
        let right = ((mx - px(6.0, s), my + px(4.0, s)), Pos::new(HPos::Right, VPos::Top));
        let order = if m > x0 + 0.75 * (x1 - x0) { [right, left] } else { [left, right] };
        placed.place(sheet, &Note { text: &text, size: 14.0, color: MARKER }, &order, plot)?;
    }
    placed.end_labels(sheet, ends, 13.0, plot)?;
    Ok(())
}
