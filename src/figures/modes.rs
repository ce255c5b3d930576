//! The natural frequencies of the modes at one setting as a stem plot against mode number (a
//! fixed wing, where a Campbell diagram does not apply).

use super::frame::Frame;
use super::{de, decimals, font, label_color, px, stroke, y_limit, Sheet, Units, R};
use crate::studies::ModesReport;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One stem per mode with its name and frequency over it; `title` is the caption.
pub fn modes<DB: DrawingBackend>(sheet: &Sheet<DB>, r: &ModesReport, title: &str, u: Units) -> R<()> {
    let s = sheet.s;
    sheet.note(title);
    sheet.note(u.frequency_desc());
    let n = r.modes.len().max(1);
    let shown: Vec<f64> = r.modes.iter().map(|m| u.frequency(m.frequency_hz)).collect();
    let ymax = y_limit(shown.iter()) * 1.1;
    let d = decimals(ymax);
    let fx = |v: &f64| if (v - v.round()).abs() < 1e-9 && *v >= 1.0 { format!("{v:.0}") } else { String::new() };
    let mut frame = Frame { x_labels: n + 1, x_mesh: false, hover: false, ..Frame::large(title, "Mode number", u.frequency_desc()) };
    frame.margins[3] = 20.0;
    let mut chart = frame.build(sheet, &sheet.root, 0.5..(n as f64 + 0.5), 0.0..ymax, &fx, &|v| format!("{v:.d$}"))?;
    let width = stroke(3.0, s);
    for (k, m) in r.modes.iter().enumerate() {
        let f = shown[k];
        if !f.is_finite() {
            continue;
        }
        let color = label_color(&m.label, k);
        let x = (k + 1) as f64;
        chart.draw_series(LineSeries::new([(x, 0.0), (x, f)], color.stroke_width(width))).map_err(de)?;
        chart.draw_series(std::iter::once(Circle::new((x, f), px(5.0, s), color.filled()))).map_err(de)?;
        let (lx, ly) = chart.backend_coord(&(x, f));
        let style = font(13.0, s, &color).pos(Pos::new(HPos::Center, VPos::Bottom));
        let text = format!("{} {:.*} {}", m.label, decimals(f.abs()).min(3), f, u.labels().frequency);
        sheet.root.draw(&Text::new(text, (lx, ly - px(8.0, s)), style)).map_err(de)?;
    }
    Ok(())
}
