//! The tailoring map: flutter-onset flight Mach over fibre sweep Λ_F (columns) and interblade
//! phase σ (rows) as coloured cells, "no flutter" as blue dots, pending cells grey, cells the
//! search left open (`TailoringRow::unresolved`: not converged or stopped short) marked "?" on
//! amber, never as "no flutter"; the current setting outlined; a colour bar with its legend at
//! the right.

use super::frame::Frame;
use super::{de, font, px, Sheet, INK, R};
use crate::flutter::TailoringRow;
use plotters::prelude::*;

/// Colour of onset Mach fraction t ∈ [0, 1] (0: early flutter, dark red; 1: late, pale yellow).
fn heat(t: f64) -> RGBColor {
    const STOPS: [(f64, (u8, u8, u8)); 5] = [
        (0.0, (0x67, 0x00, 0x1f)),
        (0.25, (0xb2, 0x18, 0x2b)),
        (0.5, (0xe0, 0x6c, 0x3c)),
        (0.75, (0xf4, 0xb6, 0x5a)),
        (1.0, (0xfc, 0xf0, 0xb0)),
    ];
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
/// Background of a cell whose search is unresolved and has no onset.
const UNRESOLVED: RGBColor = RGBColor(0xf6, 0xc3, 0x4a);

/// The colour scale of the tailoring map: the range of the onsets computed so far (at least 0.01
/// wide, centred on a single value), or `mach_min … mach_max` before any onset is known.
fn map_scale(rows: &[TailoringRow], mach_min: f64, mach_max: f64) -> (f64, f64) {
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

/// What the map shows: the rows computed so far, the columns `fibers` [deg] and rows `sigmas`
/// [deg], the Mach range of the line (the colour scale until an onset is known), and the setting
/// (`marker_fiber`, phase index `marker_phase`, negative: least stable, i.e. the whole column).
#[derive(Debug, Clone)]
pub struct TailoringMap {
    pub rows: Vec<TailoringRow>,
    pub fibers: Vec<f64>,
    pub sigmas: Vec<f64>,
    pub mach_min: f64,
    pub mach_max: f64,
    pub marker_fiber: f64,
    pub marker_phase: i32,
}

/// Draw the tailoring map `map`.
pub fn tailoring_map<DB: DrawingBackend>(sheet: &Sheet<DB>, map: &TailoringMap) -> R<()> {
    let (root, s) = (&sheet.root, sheet.s);
    let TailoringMap { rows, fibers, sigmas, marker_fiber, marker_phase, .. } = map;
    let (marker_fiber, marker_phase) = (*marker_fiber, *marker_phase);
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
    // Every fibre angle labelled if there is room (about 30 px each), else every other one.
    let every = if (main.dim_in_pixel().0 as f64 / s - 70.0) / nf as f64 >= 30.0 { 1 } else { 2 };
    let fx = |v: &f64| {
        let i = v.round();
        if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < fibers.len() && (i as usize).is_multiple_of(every) {
            format!("{:.0}", fibers[i as usize])
        } else {
            String::new()
        }
    };
    let fy = |v: &f64| {
        let i = v.round();
        if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < sigmas.len() {
            format!("{:.0}", sigmas[i as usize])
        } else {
            String::new()
        }
    };
    let frame = Frame {
        title_min: 10.0,
        title_margin: 6.0,
        x_labels: nf.min(19),
        y_labels: ns,
        no_mesh: true,
        margins: [6.0; 4],
        ..Frame::compact(&title, "Fibre sweep Λ_F [deg]", "Interblade phase σ [deg]")
    };
    let mut chart = frame.build(sheet, &main, -0.5..(nf as f64 - 0.5), -0.5..(ns as f64 - 0.5), &fx, &fy)?;
    let (mach_min, mach_max) = map_scale(rows, map.mach_min, map.mach_max);
    let span = (mach_max - mach_min).max(1e-9);
    for (i, &f) in fibers.iter().enumerate() {
        let row = rows.iter().find(|r| (r.fiber_deg - f).abs() < 1e-9);
        for j in 0..ns {
            let (x0, x1, y0, y1) = (i as f64 - 0.5, i as f64 + 0.5, j as f64 - 0.5, j as f64 + 0.5);
            let unresolved = row.is_some_and(|r| r.unresolved.get(j).copied().unwrap_or(false));
            match row.map(|r| r.onset_mach.get(j).copied().flatten()) {
                None => {
                    chart
                        .draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], RGBColor(0xf4, 0xf4, 0xf4).filled())))
                        .map_err(de)?;
                }
                Some(Some(m)) => {
                    chart
                        .draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], heat((m - mach_min) / span).filled())))
                        .map_err(de)?;
                }
                Some(None) if unresolved => {
                    chart.draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], UNRESOLVED.filled()))).map_err(de)?;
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
    // "?" on every unresolved cell, with or without an onset (it may be earlier).
    for (i, &f) in fibers.iter().enumerate() {
        let Some(row) = rows.iter().find(|r| (r.fiber_deg - f).abs() < 1e-9) else { continue };
        for j in (0..ns).filter(|&j| row.unresolved.get(j).copied().unwrap_or(false)) {
            let (cx, cy) = chart.backend_coord(&(i as f64, j as f64));
            let style = font(11.0, s, &INK).pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            ));
            main.draw(&Text::new("?", (cx, cy), style)).map_err(de)?;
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
            chart
                .draw_series(std::iter::once(Rectangle::new([(i as f64 - 0.5, ya), (i as f64 + 0.5, yb)], INK.stroke_width(w))))
                .map_err(de)?;
        }
    }
    // Colour bar and legend.
    let (_, bh) = bar.dim_in_pixel();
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
    sheet.note(format!("colour scale: onset M {mach_min:.dm$} … {mach_max:.dm$}"));
    for k in 0..=4 {
        let t = k as f64 / 4.0;
        let y = bottom - ((bottom - top) as f64 * t) as i32;
        bar.draw(&Text::new(format!("{:.dm$}", mach_min + t * span), (x1 + px(6.0, s), y - px(6.0, s)), font(11.0, s, &INK)))
            .map_err(de)?;
    }
    let ly = bottom + px(18.0, s);
    bar.draw(&Circle::new((x0 + px(6.0, s), ly + px(6.0, s)), px(3.0, s), NO_FLUTTER.filled())).map_err(de)?;
    bar.draw(&Text::new("no flutter", (x0 + px(16.0, s), ly), font(11.0, s, &INK))).map_err(de)?;
    bar.draw(&Rectangle::new([(x0, ly + px(20.0, s)), (x0 + px(12.0, s), ly + px(32.0, s))], RGBColor(0xf4, 0xf4, 0xf4).filled()))
        .map_err(de)?;
    bar.draw(&Text::new("pending", (x0 + px(16.0, s), ly + px(20.0, s)), font(11.0, s, &INK))).map_err(de)?;
    bar.draw(&Rectangle::new([(x0, ly + px(40.0, s)), (x0 + px(12.0, s), ly + px(52.0, s))], INK.stroke_width(2))).map_err(de)?;
    bar.draw(&Text::new("setting", (x0 + px(16.0, s), ly + px(40.0, s)), font(11.0, s, &INK))).map_err(de)?;
    bar.draw(&Rectangle::new([(x0, ly + px(60.0, s)), (x0 + px(12.0, s), ly + px(72.0, s))], UNRESOLVED.filled())).map_err(de)?;
    bar.draw(&Text::new("? unresolved", (x0 + px(16.0, s), ly + px(60.0, s)), font(11.0, s, &INK))).map_err(de)?;
    Ok(())
}
