//! The teaching panel's figures: the lift deficiency C′(k) of the isolated airfoil (paper Fig. 2)
//! and the cascade coefficients of one section against σ with the acoustic resonances.

use super::frame::Frame;
use super::labels::{End, Labels, Rect};
use super::phase::phase_ticks;
use super::{de, decimals, draw_curve, font, px, stroke, Sheet, MARKER, MUTED, ORDER_TEXT, PALETTE, R, ZERO};
use crate::studies::{LiftDeficiency, SectionVsPhase};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The curves of C′(k): Re (solid) and Im (dashed) per Mach, the highlighted one in colour and
/// bold, the others grey (all in colour when none is highlighted); returns the Re curves' ends.
fn lift_curves<DB, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    d: &LiftDeficiency,
    highlight_mach: f64,
    (k0, k1): (f64, f64),
    s: f64,
) -> R<Vec<End>>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart.draw_series(LineSeries::new([(k0, 0.0), (k1, 0.0)], ZERO.stroke_width(stroke(1.0, s)))).map_err(de)?;
    let mut ends = Vec::new();
    for (j, m) in d.mach.iter().enumerate() {
        let Some(curve) = d.c_prime.get(j) else { continue };
        let hl = highlight_mach.is_finite() && (m - highlight_mach).abs() < 1e-9;
        let color = if hl || !highlight_mach.is_finite() { PALETTE[j % PALETTE.len()] } else { ORDER_TEXT };
        let style = color.stroke_width(stroke(if hl { 3.0 } else { 2.0 }, s));
        let end = draw_curve(chart, d.k.iter().copied().zip(curve.iter().map(|c| c[0])), style, None)?;
        draw_curve(chart, d.k.iter().copied().zip(curve.iter().map(|c| c[1])), style, Some((px(6.0, s), px(4.0, s))))?;
        if let Some((x, y)) = end {
            ends.push((x, y, format!("M {m:.2}"), color));
        }
    }
    Ok(ends)
}

/// C′(k) of the isolated airfoil: Re (solid) and Im (dashed) against reduced frequency k on a
/// logarithmic (`log_k`) or linear axis; the curve of Mach `highlight_mach` bold (NaN: none).
pub fn lift_deficiency<DB: DrawingBackend>(sheet: &Sheet<DB>, d: &LiftDeficiency, log_k: bool, highlight_mach: f64) -> R<()> {
    let s = sheet.s;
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
    let mut frame =
        Frame { x_labels: 10, y_labels: 8, hover: false, ..Frame::compact(title, "Reduced frequency k = ωb/V [–]", "C′(k) [–]") };
    frame.margins[3] = 56.0;
    frame.y_area = 52.0;
    let mut placed = Labels::new(sheet);
    if log_k {
        let fx = |v: &f64| {
            let l = v.log10();
            if (l - l.round()).abs() < 1e-6 || [0.02, 0.05, 0.2, 0.5, 2.0].iter().any(|t| (v - t).abs() < 1e-9) {
                format!("{v}")
            } else {
                String::new()
            }
        };
        let mut chart = frame.build(sheet, &sheet.root, (k0..k1).log_scale(), y0..y1, &fx, &fy)?;
        let ends = lift_curves(&mut chart, d, highlight_mach, (k0, k1), s)?;
        placed.end_labels(sheet, ends, 12.0, Rect::of_plot(&chart))?;
    } else {
        let mut chart = frame.build(sheet, &sheet.root, 0.0..k1, y0..y1, &|v| format!("{v:.1}"), &fy)?;
        let ends = lift_curves(&mut chart, d, highlight_mach, (k0, k1), s)?;
        placed.end_labels(sheet, ends, 12.0, Rect::of_plot(&chart))?;
    }
    let legend = font(12.0, s, &MUTED).pos(Pos::new(HPos::Right, VPos::Top));
    let (w, _) = sheet.root.dim_in_pixel();
    sheet.root.draw(&Text::new("solid: Re C′   dashed: Im C′", (w as i32 - px(60.0, s), px(30.0, s)), legend)).map_err(de)?;
    Ok(())
}

/// Cascade coefficients of one section against σ: |L_h|, |L_δ|, |M_h|, |M_δ| (`parts` = "abs")
/// or the real (solid) and imaginary (dashed) parts of one (`parts` = "l_h", "l_delta", "m_h",
/// "m_delta"); acoustic resonances as red dashed lines.
pub fn section_vs_phase<DB: DrawingBackend>(sheet: &Sheet<DB>, d: &SectionVsPhase, parts: &str) -> R<()> {
    let s = sheet.s;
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
    let title = format!(
        "Section r = {:.3} m: M_eff {:.2}, k {:.2}, stagger {:.0}°, s/c {:.2}",
        d.radius, d.effective_mach, d.reduced_frequency, d.stagger_deg, d.spacing
    );
    sheet.note(&title);
    let keys: Vec<f64> = (0..=8).map(|j| -180.0 + 45.0 * j as f64).collect();
    let y_desc = if parts == "abs" { "|coefficient| [–]" } else { "coefficient [–]" };
    let mut frame =
        Frame { title_size: 14.0, x_labels: 0, y_labels: 8, x_mesh: false, ..Frame::compact(&title, "Interblade phase σ [deg]", y_desc) };
    frame.margins[3] = 56.0;
    let mut chart = frame.build(sheet, &sheet.root, -180.0..180.0, y0..y1, &|v| format!("{v:.0}"), &|v| format!("{v:.dy$}"))?;
    let mut placed = Labels::new(sheet);
    phase_ticks(sheet, &chart, &mut placed, &keys, y0, y1)?;
    let thin = stroke(1.0, s);
    if lo < 0.0 {
        chart.draw_series(LineSeries::new([(-180.0, 0.0), (180.0, 0.0)], ZERO.stroke_width(thin))).map_err(de)?;
    }
    for (i, &r) in d.resonance_deg.iter().enumerate() {
        if !(r.is_finite() && (-180.0..=180.0).contains(&r)) {
            continue;
        }
        chart.draw_series(DashedLineSeries::new([(r, y0), (r, y1)], px(4.0, s), px(3.0, s), MARKER.stroke_width(thin))).map_err(de)?;
        if i == 0 {
            let (mx, my) = chart.backend_coord(&(r, y1));
            let style = font(11.0, s, &MARKER).pos(Pos::new(HPos::Left, VPos::Top));
            sheet.root.draw(&Text::new("resonance", (mx + px(3.0, s), my + px(2.0, s)), style)).map_err(de)?;
        }
    }
    let mut ends = Vec::new();
    for (j, (label, v, dashed)) in curves.iter().enumerate() {
        let color = PALETTE[j % PALETTE.len()];
        // Clip to the axis so that resonance peaks do not run off the chart.
        let pts = d.sigma_deg.iter().copied().zip(v.iter().map(|y| if y.is_finite() { y.clamp(y0, y1) } else { f64::NAN }));
        let dash = dashed.then(|| (px(6.0, s), px(4.0, s)));
        if let Some((x, y)) = draw_curve(&mut chart, pts, color.stroke_width(stroke(2.0, s)), dash)? {
            ends.push((x, y, label.clone(), color));
        }
    }
    placed.end_labels(sheet, ends, 12.0, Rect::of_plot(&chart))?;
    Ok(())
}
