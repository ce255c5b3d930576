//! Which roots of a flutter solution the flutter figures, tables and hover read-outs draw: the
//! abscissa (Mach, rotor speed, flight speed), the σ choice (one phase or the least stable), the
//! quantity (frequency or damping), and the texts naming them.

use super::decimals;
use super::Units;
use crate::flutter::solution::BandEdge;
use crate::flutter::{FlutterSolution as Solution, Onset as SolutionOnset, Root as SolutionRoot};

/// The abscissa of the flutter plots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum XAxis {
    Mach,
    Rpm,
    Speed,
}

/// What a flutter plot against speed shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Quantity {
    Frequency,
    Damping,
}

/// The abscissa of an operating point.
pub(crate) fn x_of(x: XAxis, speed_m_s: f64, mach: f64, rpm: f64, u: Units) -> f64 {
    match x {
        XAxis::Mach => mach,
        XAxis::Rpm => u.rotor(rpm),
        XAxis::Speed => speed_m_s,
    }
}

/// The abscissa's axis title.
pub(crate) fn x_desc(x: XAxis, u: Units) -> &'static str {
    match x {
        XAxis::Mach => "Flight Mach number M [–]",
        XAxis::Rpm => u.labels().rotor_axis,
        XAxis::Speed => "Flight speed V [m/s]",
    }
}

/// Decimals of the abscissa's tick labels over `span`.
pub(crate) fn x_decimals(x: XAxis, span: f64) -> usize {
    match x {
        XAxis::Mach => {
            if span < 0.2 {
                3
            } else {
                2
            }
        }
        _ => decimals(span).min(1),
    }
}

/// The core's instability test (`units::is_unstable`, Re p > 1e-7|p|) on a root of the solution.
pub(crate) fn unstable(root: &SolutionRoot) -> bool {
    crate::units::is_unstable(num_complex::Complex64::new(root.p[0], root.p[1]))
}

/// The root of mode `r` at speed index `i` and its σ [deg]: of phase index `choice`, or for None
/// the least stable σ (the σ of largest Re p, per mode and speed).
pub(crate) fn pick(sol: &Solution, choice: Option<usize>, i: usize, r: usize) -> Option<(&SolutionRoot, f64)> {
    match choice {
        Some(n) => {
            let ph = sol.phases.get(n)?;
            Some((ph.speeds.get(i)?.roots.get(r)?, ph.sigma_deg))
        }
        None => sol
            .phases
            .iter()
            .filter_map(|ph| Some((ph.speeds.get(i)?.roots.get(r)?, ph.sigma_deg)))
            .max_by(|a, b| a.0.p[0].total_cmp(&b.0.p[0])),
    }
}

/// Curves of one mode against the chosen abscissa: (x, y, converged) per speed. `choice` is a phase
/// index, or None for the least stable σ (the σ of largest Re p, per mode and speed).
pub(crate) fn mode_curve(sol: &Solution, choice: Option<usize>, r: usize, x: XAxis, q: Quantity, u: Units) -> Vec<(f64, f64, bool)> {
    let Some(first) = sol.phases.first() else { return Vec::new() };
    (0..first.speeds.len())
        .filter_map(|i| {
            let (root, _) = pick(sol, choice, i, r)?;
            let sp = &first.speeds[i];
            let y = match q {
                Quantity::Frequency => u.frequency(root.frequency_hz),
                Quantity::Damping => u.damping(root),
            };
            Some((x_of(x, sp.speed_m_s, sp.mach, sp.rpm, u), y, root.converged))
        })
        .collect()
}

/// The located band edges of mode `r` (0-based) as points of its curve at σ `choice`: (abscissa,
/// 0) for the damping (g = 0 there: Re p = 1e-7|p|), (abscissa, frequency) for the frequency.
/// For the least stable σ (`None`) only the mode's first band start over all σ, where the
/// envelope first reaches zero (below it no σ of the mode is unstable). Edges at the line's ends
/// are grid points already.
pub(crate) fn band_edges(sol: &Solution, choice: Option<usize>, r: usize, x: XAxis, q: Quantity, u: Units) -> Vec<(f64, f64)> {
    let of_mode = sol.bands.iter().filter(|b| b.mode == r + 1);
    let edges: Vec<&BandEdge> = match choice {
        Some(n) => {
            let Some(sigma) = sol.phases.get(n).map(|p| p.sigma_deg) else { return Vec::new() };
            of_mode.filter(|b| b.sigma_deg == sigma).flat_map(|b| [&b.from, &b.to]).collect()
        }
        None => of_mode.map(|b| &b.from).min_by(|a, b| a.mach.total_cmp(&b.mach)).into_iter().collect(),
    };
    let mut points: Vec<(f64, f64)> = edges
        .into_iter()
        .filter(|e| !e.at_line_end)
        .map(|e| {
            let y = match q {
                Quantity::Frequency => u.frequency(e.frequency_hz),
                Quantity::Damping => 0.0,
            };
            (x_of(x, e.speed_m_s, e.mach, e.rpm, u), y)
        })
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    points
}

/// The σ a flutter figure is drawn at, for its title.
pub(crate) fn phase_text(sol: &Solution, choice: Option<usize>) -> String {
    if sol.phases.len() == 1 {
        return "σ = 0°".to_string();
    }
    match choice {
        Some(n) => format!("σ = {:.1}° (n = {n})", sol.phases[n].sigma_deg),
        None => "least stable σ".to_string(),
    }
}

/// The onset label of a flutter figure.
pub(crate) fn onset_text(sol: &Solution, o: &SolutionOnset, u: Units) -> String {
    let label = sol.label_near_mach(o.mode, o.mach);
    format!("flutter M {:.3}, {}, {label}, σ {:.0}°", o.mach, u.frequency_text(o.frequency_hz), o.sigma_deg)
}
