//! Mode shapes along the span (paper Fig. 14): lead v, flap w, torsion φ·c/2 and elongation u of
//! the first four modes, one panel per mode, under a shared legend.

use super::{de, font, label_color, px, segments, stroke, HouseStyle, Sheet, Units, INK, MUTED, PALETTE, R, ZERO};
use crate::studies::ModeShapes;
use plotters::prelude::*;

const SHAPE_COLORS: [RGBColor; 4] = [PALETTE[0], PALETTE[1], PALETTE[2], PALETTE[6]];

/// The four components of the first four modes, each shape multiplied by `scale` (the page's
/// animation's sin ωt, clamped to ±1; 1 for the still picture).
pub fn mode_shapes<DB: DrawingBackend>(sheet: &Sheet<DB>, d: &ModeShapes, scale: f64, u: Units) -> R<()> {
    let (root, s) = (&sheet.root, sheet.s);
    let scale = if scale.is_finite() { scale.clamp(-1.0, 1.0) } else { 1.0 };
    let (legend, grid) = root.split_vertically(px(26.0, s));
    let names = ["lead v", "flap w", "torsion φ·c/2", "elongation u"];
    let mut x = px(12.0, s);
    for (k, n) in names.iter().enumerate() {
        let c = SHAPE_COLORS[k];
        legend
            .draw(&PathElement::new(vec![(x, px(14.0, s)), (x + px(22.0, s), px(14.0, s))], c.stroke_width(px(3.0, s) as u32)))
            .map_err(de)?;
        legend.draw(&Text::new(*n, (x + px(26.0, s), px(6.0, s)), font(13.0, s, &INK))).map_err(de)?;
        x += px(40.0, s) + legend.estimate_text_size(n, &font(13.0, s, &INK)).map_err(de)?.0 as i32;
    }
    let (r0, r1) = match (d.radius.first(), d.radius.last()) {
        (Some(a), Some(b)) if b > a => (*a, *b),
        _ => (0.0, 1.0),
    };
    let panels = grid.split_evenly((2, 2));
    let width = stroke(2.0, s);
    for (m, area) in panels.iter().enumerate() {
        let Some(mode) = d.modes.get(m) else {
            area.draw(&Text::new("(no mode)", (px(20.0, s), px(30.0, s)), font(13.0, s, &MUTED))).map_err(de)?;
            continue;
        };
        let f = u.frequency(mode.frequency_hz);
        let title = format!("{} ({}) {:.1} {} · coupling {:.1e}", m + 1, mode.label, f, u.labels().frequency, mode.coupling);
        sheet.note(&title);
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
    Ok(())
}
