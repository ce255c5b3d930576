//! The Campbell diagram: natural frequencies against rotor speed with the engine-order lines
//! f = n·rpm/60 (1P, 2P, …), a rotor speed marked.

use super::frame::Frame;
use super::labels::{Labels, Note, Rect};
use super::{de, decimals, mode_curves, px, stroke, y_limit, Sheet, Units, MARKER, ORDER, ORDER_TEXT, R};
use crate::studies::Campbell;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Highest engine order drawn (beyond that the fan of lines only hides the modes).
const MAX_ORDER: u32 = 12;

/// Frequencies against rotor speed with the engine-order lines; `marker_rpm` (NaN: none) marks a
/// rotor speed, the one the curves are named at.
pub fn campbell<DB: DrawingBackend>(sheet: &Sheet<DB>, c: &Campbell, marker_rpm: f64, u: Units) -> R<()> {
    let s = sheet.s;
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
    let (d, dx) = (decimals(ymax), decimals(xmax));
    let title = format!("Campbell diagram at fibre sweep Λ_F = {:.0}°", c.fiber_deg);
    sheet.note(&title);
    sheet.note(u.labels().rotor_axis);
    sheet.note(u.frequency_desc());
    let frame = Frame::large(&title, u.labels().rotor_axis, u.frequency_desc());
    let mut chart = frame.build(sheet, &sheet.root, 0.0..xmax, 0.0..ymax, &|v| format!("{v:.dx$}"), &|v| format!("{v:.d$}"))?;
    let plot = Rect::of_plot(&chart);
    let mut placed = Labels::new(sheet);
    let thin = stroke(1.0, s);
    // The marked rotor speed's label first: the engine orders give way to it.
    let marked = marker_rpm.is_finite() && marker_rpm > 0.0 && marker_rpm <= xmax;
    if marked {
        let (mx, my) = chart.backend_coord(&(marker_rpm, 0.0));
        sheet.note(&marker_text);
        let at = ((mx - px(4.0, s), my - px(4.0, s)), Pos::new(HPos::Right, VPos::Bottom));
        placed.place(sheet, &Note { text: &marker_text, size: 12.0, color: MARKER }, &[at], plot)?;
    }
    // Engine-order lines nP: f = n · rpm / 60 (rev/min → Hz), labelled where the label is clear
    // of the others (7P and 8P meet at the top right).
    for n in 1..=MAX_ORDER {
        let f_end = n as f64 * xmax * order_slope;
        let label = format!("{n}P");
        let note = Note { text: &label, size: 12.0, color: ORDER_TEXT };
        let dashed = |x: f64, y: f64| DashedLineSeries::new([(0.0, 0.0), (x, y)], px(6.0, s), px(4.0, s), ORDER.stroke_width(thin));
        if f_end <= ymax {
            chart.draw_series(dashed(xmax, f_end)).map_err(de)?;
            let (lx, ly) = chart.backend_coord(&(xmax, f_end));
            placed.place_if_clear(sheet, &note, (lx - px(3.0, s), ly - px(3.0, s)), Pos::new(HPos::Right, VPos::Bottom))?;
        } else {
            let x_exit = ymax / (n as f64 * order_slope);
            if x_exit < 0.2 * xmax {
                break;
            }
            chart.draw_series(dashed(x_exit, ymax)).map_err(de)?;
            let (lx, ly) = chart.backend_coord(&(x_exit, ymax));
            placed.place_if_clear(sheet, &note, (lx + px(3.0, s), ly + px(3.0, s)), Pos::new(HPos::Left, VPos::Top))?;
        }
    }
    // Modes named at the rotor speed of the fibre plot and the mode shapes (`marker_rpm`; NaN: at rest).
    let labels = c.labels_near(marker_rpm);
    let ends = mode_curves(sheet, &mut chart, &labels, Some(2.5), |k| {
        c.frequencies_hz.get(k).map_or(Vec::new(), |f| c.rpm.iter().copied().zip(f.iter().copied()).collect())
    })?;
    if marked {
        chart.draw_series(LineSeries::new([(marker_rpm, 0.0), (marker_rpm, ymax)], MARKER.stroke_width(thin))).map_err(de)?;
    }
    placed.end_labels(sheet, ends, 13.0, plot)?;
    Ok(())
}
