//! Flutter along the operating line (paper Figs. 7–13): the frequencies or the damping of every
//! mode against flight Mach, rotor speed or flight speed at one σ choice (`flutter_vs_speed`), and
//! the damping of one mode with one curve per σ (`damping_all_phases`, Figs. 12–13); the parts the
//! flutter figures share (the p-k root curves, the zero line, the operating point, the onset).

use super::frame::Frame;
use super::labels::{End, Labels, Note, Rect};
use super::roots::{band_edges, mode_curve, onset_text, phase_text, x_decimals, x_desc, x_of, Quantity, XAxis};
use super::{de, decimals, label_color, px, stroke, x_range, y_limit, Chart, Sheet, Units, MARKER, MUTED, R, SELECTED, ZERO};
use crate::flutter::FlutterSolution as Solution;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A curve of p-k roots: (x, y, converged) per point.
pub(crate) type RootCurve = Vec<(f64, f64, bool)>;

/// Curves of p-k roots, one per label: a line through the finite points (and through curve r's
/// `edges[r]`, points located between them without a marker), a dot (radius `dot`) at a
/// converged root, a grey cross at one that did not converge; returns the curves' end points for
/// their labels.
pub(crate) fn root_curves<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    curves: &[RootCurve],
    edges: &[Vec<(f64, f64)>],
    labels: &[String],
    width: u32,
    dot: f64,
    s: f64,
) -> R<Vec<End>> {
    let mut ends = Vec::new();
    for (r, curve) in curves.iter().enumerate() {
        let color = label_color(labels.get(r).map_or("", String::as_str), r);
        let line = through_edges(curve, edges.get(r).map_or(&[], Vec::as_slice));
        let end = super::draw_curve(chart, line.into_iter(), color.stroke_width(width), None)?;
        let finite = |p: &&(f64, f64, bool)| p.0.is_finite() && p.1.is_finite();
        chart
            .draw_series(curve.iter().filter(finite).filter(|p| p.2).map(|&(xv, yv, _)| Circle::new((xv, yv), px(dot, s), color.filled())))
            .map_err(de)?;
        // A p-k root that did not converge: a grey cross, so that it is not read as the red ring
        // of an unstable root.
        chart
            .draw_series(
                curve
                    .iter()
                    .filter(finite)
                    .filter(|p| !p.2)
                    .map(|&(xv, yv, _)| Cross::new((xv, yv), px(4.5, s), MUTED.stroke_width(width))),
            )
            .map_err(de)?;
        if let Some((px_, py_)) = end {
            ends.push((px_, py_, labels.get(r).cloned().unwrap_or_default(), color));
        }
    }
    Ok(ends)
}

/// The points of `curve` with `edges` inserted in order of the abscissa (which grows along the
/// line), so that the line runs through each band edge and its onset dot.
pub(super) fn through_edges(curve: &RootCurve, edges: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut line: Vec<(f64, f64)> = curve.iter().map(|p| (p.0, p.1)).collect();
    for &(xe, ye) in edges {
        let at = line.partition_point(|p| p.0 < xe);
        // Not across a gap (a root missing on either side): the edge would bridge it.
        let inside = at > 0 && at < line.len() && line[at - 1].1.is_finite() && line[at].1.is_finite();
        if inside {
            line.insert(at, (xe, ye));
        }
    }
    line
}

/// The damping axis's zero line and, at the bottom left of the plot, which sign is unstable
/// (its box taken).
pub(crate) fn zero_line<DB: DrawingBackend>(
    sheet: &Sheet<DB>,
    chart: &mut Chart<'_, DB>,
    placed: &mut Labels,
    x0: f64,
    x1: f64,
    u: Units,
) -> R<()> {
    let s = sheet.s;
    chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], ZERO.stroke_width(stroke(2.0, s)))).map_err(de)?;
    let text = u.labels().damping_unstable;
    sheet.note(text);
    let plot = Rect::of_plot(chart);
    let at = ((plot.left + px(4.0, s), plot.bottom - px(4.0, s)), Pos::new(HPos::Left, VPos::Bottom));
    placed.place(sheet, &Note { text, size: 11.0, color: ZERO }, &[at], plot)?;
    Ok(())
}

/// Mark the drawn points of `curves` (dots of radius `dot`) as taken, so that a note does not
/// cover them.
pub(crate) fn take_roots<DB: DrawingBackend>(placed: &mut Labels, chart: &Chart<'_, DB>, curves: &[RootCurve], dot: f64, s: f64) {
    let pts = curves.iter().flatten().filter(|p| p.0.is_finite() && p.1.is_finite()).map(|p| chart.backend_coord(&(p.0, p.1)));
    placed.take_points(pts, px(dot + 1.0, s));
}

/// The selected operating point `speed_index` (negative: none) as a dashed vertical line.
pub(crate) fn operating_point<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    sol: &Solution,
    x: XAxis,
    speed_index: i32,
    u: Units,
    (y0, y1): (f64, f64),
    s: f64,
) -> R<()> {
    if let Some(sp) = sol.phases.first().and_then(|ph| usize::try_from(speed_index).ok().and_then(|i| ph.speeds.get(i))) {
        let xv = x_of(x, sp.speed_m_s, sp.mach, sp.rpm, u);
        chart
            .draw_series(DashedLineSeries::new([(xv, y0), (xv, y1)], px(5.0, s), px(4.0, s), SELECTED.stroke_width(stroke(1.0, s))))
            .map_err(de)?;
    }
    Ok(())
}

/// The onset's label next to its dot at (`xv`, `yv`): above it on the side away from the nearer
/// edge, else above on the other side, else below, wherever the plot has room and no other label is.
pub(crate) fn onset_label<DB: DrawingBackend>(
    sheet: &Sheet<DB>,
    chart: &Chart<'_, DB>,
    placed: &mut Labels,
    (xv, yv): (f64, f64),
    text: &str,
    right: bool,
) -> R<()> {
    let s = sheet.s;
    let (mx, my) = chart.backend_coord(&(xv, yv));
    let (dx, dy) = (px(10.0, s), px(8.0, s));
    let at = |to_left: bool, above: bool| {
        let h = if to_left { HPos::Right } else { HPos::Left };
        let v = if above { VPos::Bottom } else { VPos::Top };
        ((if to_left { mx - dx } else { mx + dx }, if above { my - dy } else { my + dy }), Pos::new(h, v))
    };
    let candidates = [at(right, true), at(!right, true), at(right, false), at(!right, false)];
    placed.place(sheet, &Note { text, size: 12.0, color: MARKER }, &candidates, Rect::of_plot(chart))?;
    Ok(())
}

/// The y range of damping values `ys`, 0 included, with 6 % of the span below and 12 % above,
/// and the decimals of its tick labels.
pub(crate) fn damping_range(ys: &[f64]) -> (f64, f64, usize) {
    let lo = ys.iter().copied().fold(0.0_f64, f64::min);
    let hi = ys.iter().copied().fold(0.0_f64, f64::max);
    let span = (hi - lo).max(1e-6);
    (lo - 0.06 * span, hi + 0.12 * span, decimals(span.max(hi.abs()).max(lo.abs())))
}

/// Frequency or damping of every mode against Mach/rpm/speed (paper Figs. 7–13) at σ `choice`
/// (None: least stable), operating point `speed_index` marked by a vertical line, flutter onset
/// marked by a red dot and labelled.
pub fn flutter_vs_speed<DB: DrawingBackend>(
    sheet: &Sheet<DB>,
    sol: &Solution,
    choice: Option<usize>,
    x: XAxis,
    speed_index: i32,
    q: Quantity,
    u: Units,
) -> R<()> {
    let s = sheet.s;
    let curves: Vec<RootCurve> = (0..sol.labels.len()).map(|r| mode_curve(sol, choice, r, x, q, u)).collect();
    let (x0, x1) = x_range(curves.iter().flatten().map(|p| p.0));
    let ys: Vec<f64> = curves.iter().flatten().map(|p| p.1).filter(|v| v.is_finite()).collect();
    let (y0, y1) = match q {
        Quantity::Frequency => (0.0, y_limit(ys.iter())),
        Quantity::Damping => {
            let (y0, y1, _) = damping_range(&ys);
            (y0, y1)
        }
    };
    let onset = match choice {
        Some(n) => sol.phases[n].onset,
        None => sol.onset,
    };
    let dxd = x_decimals(x, x1 - x0);
    let dy = decimals((y1 - y0).abs().max(y1.abs()).max(y0.abs()));
    let (what, y_title) = match q {
        Quantity::Frequency => ("Frequencies", u.frequency_desc()),
        Quantity::Damping => ("Damping", u.damping_desc()),
    };
    let title = format!("{what} at {}{}", phase_text(sol, choice), fiber_text(sol));
    sheet.note(&title);
    sheet.note(x_desc(x, u));
    sheet.note(y_title);
    let frame = Frame::compact(&title, x_desc(x, u), y_title);
    let mut chart = frame.build(sheet, &sheet.root, x0..x1, y0..y1, &|v| format!("{v:.dxd$}"), &|v| format!("{v:.dy$}"))?;
    let mut placed = Labels::new(sheet);
    let width = stroke(2.0, s);
    if q == Quantity::Damping {
        zero_line(sheet, &mut chart, &mut placed, x0, x1, u)?;
    }
    operating_point(&mut chart, sol, x, speed_index, u, (y0, y1), s)?;
    // A move of the operating point leaves the curves' names and colours (a name's colour) as they are.
    let names = sol.curve_names();
    for n in &names {
        sheet.note(format!("curve {n}")); // for the browser test, as the structural figures note theirs
    }
    // The bands' edges between the grid points (a band can lie wholly between two of them).
    let edges: Vec<Vec<(f64, f64)>> = (0..sol.labels.len()).map(|r| band_edges(sol, choice, r, x, q, u)).collect();
    let ends = root_curves(&mut chart, &curves, &edges, &names, width, 2.2, s)?;
    placed.end_labels(sheet, ends, 12.0, Rect::of_plot(&chart))?;
    take_roots(&mut placed, &chart, &curves, 2.2, s);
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
        let text = onset_text(sol, &o, u);
        sheet.note(&text);
        onset_label(sheet, &chart, &mut placed, (xv, yv), &text, xv > x0 + 0.55 * (x1 - x0))?;
    }
    Ok(())
}

/// Damping of mode `r` (0-based) against Mach/rpm/speed with one curve per σ (paper Figs. 12–13):
/// the "least stable" curves of the damping plot jump between these; the mode's onset over all σ
/// marked.
pub fn damping_all_phases<DB: DrawingBackend>(sheet: &Sheet<DB>, sol: &Solution, r: usize, x: XAxis, speed_index: i32, u: Units) -> R<()> {
    if r >= sol.labels.len() {
        return Err(format!("mode {} out of range (1 … {})", r + 1, sol.labels.len()));
    }
    let s = sheet.s;
    let curves: Vec<RootCurve> = (0..sol.phases.len()).map(|n| mode_curve(sol, Some(n), r, x, Quantity::Damping, u)).collect();
    let (x0, x1) = x_range(curves.iter().flatten().map(|p| p.0));
    let ys: Vec<f64> = curves.iter().flatten().map(|p| p.1).filter(|v| v.is_finite()).collect();
    let (y0, y1, dy) = damping_range(&ys);
    let dxd = x_decimals(x, x1 - x0);
    let label = &sol.curve_names()[r];
    let title = format!("Mode {} ({label}) at every σ{}", r + 1, fiber_text(sol));
    sheet.note(&title);
    sheet.note(x_desc(x, u));
    sheet.note(u.damping_desc());
    let mut frame = Frame::compact(&title, x_desc(x, u), u.damping_desc());
    frame.margins[3] = 58.0;
    let mut chart = frame.build(sheet, &sheet.root, x0..x1, y0..y1, &|v| format!("{v:.dxd$}"), &|v| format!("{v:.dy$}"))?;
    let mut placed = Labels::new(sheet);
    let width = stroke(2.0, s);
    zero_line(sheet, &mut chart, &mut placed, x0, x1, u)?;
    operating_point(&mut chart, sol, x, speed_index, u, (y0, y1), s)?;
    let labels: Vec<String> = sol.phases.iter().map(|ph| format!("σ {:.0}°", ph.sigma_deg)).collect();
    let edges: Vec<Vec<(f64, f64)>> = (0..sol.phases.len()).map(|n| band_edges(sol, Some(n), r, x, Quantity::Damping, u)).collect();
    let ends = root_curves(&mut chart, &curves, &edges, &labels, width, 2.2, s)?;
    placed.end_labels(sheet, ends, 11.0, Rect::of_plot(&chart))?;
    take_roots(&mut placed, &chart, &curves, 2.2, s);
    // The onset of this mode over all σ: the lowest-Mach start of its unstable bands (a phase's
    // own onset may be another mode's, which starts lower).
    let onset = sol.bands.iter().filter(|b| b.mode == r + 1).min_by(|a, b| a.from.mach.total_cmp(&b.from.mach));
    if let Some(b) = onset {
        let o = &b.from;
        let xv = x_of(x, o.speed_m_s, o.mach, o.rpm, u);
        chart.draw_series([Circle::new((xv, 0.0), px(6.0, s), MARKER.filled())]).map_err(de)?;
        let text = format!("onset σ {:.0}°, M {:.3}", b.sigma_deg, o.mach);
        sheet.note(&text);
        onset_label(sheet, &chart, &mut placed, (xv, 0.0), &text, xv > x0 + 0.55 * (x1 - x0))?;
    }
    Ok(())
}

/// ", Λ_F = 30°" for a title, nothing for a blade without a fibre sweep (the Goland wing).
fn fiber_text(sol: &Solution) -> String {
    if sol.no_fiber {
        String::new()
    } else {
        format!(", Λ_F = {:.0}°", sol.fiber_deg)
    }
}
