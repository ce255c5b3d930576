//! Damping of every mode against interblade phase σ at one operating point (paper Figs. 9, 11,
//! 13), unstable roots ringed, the chosen or least stable σ marked; and the σ ticks it shares with
//! the teaching panel's section plot.

use super::flutter::{damping_range, root_curves, take_roots, RootCurve};
use super::frame::Frame;
use super::labels::{Labels, Note, Rect};
use super::message::message;
use super::roots::unstable;
use super::{de, px, stroke, Sheet, Units, GRID_BOLD, INK, MARKER, R, SELECTED, ZERO};
use crate::flutter::FlutterSolution as Solution;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Vertical grid lines and tick labels at the phases `keys` [deg] (plotters' own ticks would be at
/// round numbers, not at the multiples of 360°/B); a label that would run into the one before it
/// (a narrow plot, large text) is left out.
pub(crate) fn phase_ticks<DB, X, Y>(
    sheet: &Sheet<DB>,
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    placed: &mut Labels,
    keys: &[f64],
    y0: f64,
    y1: f64,
) -> R<()>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let s = sheet.s;
    let area = chart.plotting_area();
    for &k in keys {
        area.draw(&PathElement::new(vec![(k, y0), (k, y1)], GRID_BOLD.stroke_width(stroke(1.0, s)))).map_err(de)?;
        let (x, y) = chart.backend_coord(&(k, y0));
        let label = if (k - k.round()).abs() < 0.05 { format!("{k:.0}") } else { format!("{k:.1}") };
        placed.place_if_clear(
            sheet,
            &Note { text: &label, size: 12.0, color: INK },
            (x, y + px(6.0, s)),
            Pos::new(HPos::Center, VPos::Top),
        )?;
    }
    Ok(())
}

/// Damping of every mode against σ [deg] at operating point `speed_index`; σ = 360° repeats σ = 0
/// (the phase is periodic). `choice` (None: the least stable σ at this speed) is marked.
pub fn damping_vs_phase<DB: DrawingBackend>(
    sheet: &Sheet<DB>,
    sol: &Solution,
    speed_index: usize,
    choice: Option<usize>,
    u: Units,
) -> R<()> {
    let nph = sol.phases.len();
    if nph < 2 {
        return message(
            sheet,
            "Damping vs σ", // short, as the solved plot's title: clear of the PNG/CSV buttons
            "One blade (or a fixed wing) has a single phase σ = 0: there is no cascade, so the damping does not depend on σ.",
        );
    }
    let s = sheet.s;
    let sp =
        sol.phases.first().and_then(|ph| ph.speeds.get(speed_index)).ok_or_else(|| format!("speed index {speed_index} out of range"))?;
    let at = |j: usize, r: usize| {
        sol.phases[j].speeds.get(speed_index).and_then(|v| v.roots.get(r)).map(|root| (u.damping(root), root.converged))
    };
    let mut curves: Vec<RootCurve> = Vec::new();
    for r in 0..sol.labels.len() {
        let mut c: RootCurve = (0..nph).filter_map(|j| at(j, r).map(|(y, ok)| (sol.phases[j].sigma_deg, y, ok))).collect();
        if let Some(&(_, y, ok)) = c.first() {
            c.push((360.0, y, ok));
        }
        curves.push(c);
    }
    let ys: Vec<f64> = curves.iter().flatten().map(|p| p.1).filter(|v| v.is_finite()).collect();
    let (y0, y1, dy) = damping_range(&ys);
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
    sheet.note(&title);
    sheet.note(u.damping_desc());
    let frame = Frame { x_labels: 0, x_mesh: false, ..Frame::compact(&title, "Interblade phase σ [deg]", u.damping_desc()) };
    let mut chart = frame.build(sheet, &sheet.root, 0.0..360.0, y0..y1, &|v| format!("{v:.0}"), &|v| format!("{v:.dy$}"))?;
    let plot = Rect::of_plot(&chart);
    let mut placed = Labels::new(sheet);
    phase_ticks(sheet, &chart, &mut placed, &keys, y0, y1)?;
    let width = stroke(2.0, s);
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
    if let Some((m, _)) = &marked {
        chart
            .draw_series(DashedLineSeries::new([(*m, y0), (*m, y1)], px(5.0, s), px(4.0, s), SELECTED.stroke_width(stroke(1.0, s))))
            .map_err(de)?;
    }
    // Named as the other flutter figures name the curves: one name and one colour per tracked mode
    // in all four.
    let ends = root_curves(&mut chart, &curves, &[], &sol.curve_names(), width, 3.0, s)?;
    placed.end_labels(sheet, ends, 12.0, plot)?;
    // The roots and their rings (radius 6.5) are not to be covered by the marked phase's label.
    take_roots(&mut placed, &chart, &curves, 5.5, s);
    if let Some((m, text)) = marked {
        // At the top of the line, on its right (left of it near the right edge), else at the bottom.
        let (mx, top) = chart.backend_coord(&(m, y1));
        let (_, bottom) = chart.backend_coord(&(m, y0));
        let (dx, dy) = (px(4.0, s), px(3.0, s));
        let right = ((mx + dx, top + dy), Pos::new(HPos::Left, VPos::Top));
        let left = ((mx - dx, top + dy), Pos::new(HPos::Right, VPos::Top));
        let low_right = ((mx + dx, bottom - dy), Pos::new(HPos::Left, VPos::Bottom));
        let low_left = ((mx - dx, bottom - dy), Pos::new(HPos::Right, VPos::Bottom));
        let order = if m > 250.0 { [left, right, low_left, low_right] } else { [right, left, low_right, low_left] };
        placed.place(sheet, &Note { text: &text, size: 12.0, color: SELECTED }, &order, plot)?;
    }
    // Unstable roots at this speed (the core's test): ring them.
    let rings = sol.phases.iter().flat_map(|ph| {
        ph.speeds
            .get(speed_index)
            .into_iter()
            .flat_map(move |v| v.roots.iter().filter(|r| unstable(r)).map(move |r| (ph.sigma_deg, u.damping(r))))
    });
    chart.draw_series(rings.map(|(xv, yv)| Circle::new((xv, yv), px(6.5, s), MARKER.stroke_width(width)))).map_err(de)?;
    Ok(())
}
