//! Reading the flutter plots with the pointer: the drawn point nearest the pointer, and the
//! operating point nearest a click.

use super::roots::{pick, x_of, Quantity, XAxis};
use super::Units;
use crate::flutter::{FlutterSolution as Solution, Root as SolutionRoot};

/// A flutter plot the pointer can be over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FlutterView {
    /// Frequency against the abscissa (at the σ choice).
    Frequency,
    /// Damping against the abscissa (at the σ choice).
    Damping,
    /// Damping against σ at one operating point.
    Phase,
    /// Damping of mode r (0-based) against the abscissa, one curve per σ.
    AllPhases(usize),
}

/// The drawn point nearest the pointer: its mode (1-based) and label, σ, abscissa and value in the
/// display units, operating point and convergence.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Nearest {
    pub mode: usize,
    pub label: String,
    pub sigma_deg: f64,
    pub x: f64,
    pub value: f64,
    pub speed_index: usize,
    pub converged: bool,
}

/// One drawn point of a flutter view: (x, y, σ [deg], speed index, converged).
type ViewPoint = (f64, f64, f64, usize, bool);

/// The curves of flutter view `view` as drawn (display units): (mode index, points).
fn view_curves(
    sol: &Solution,
    view: FlutterView,
    choice: Option<usize>,
    x: XAxis,
    speed_index: usize,
    u: Units,
) -> Vec<(usize, Vec<ViewPoint>)> {
    let Some(first) = sol.phases.first() else { return Vec::new() };
    let line = |pick_root: &dyn Fn(usize) -> Option<(SolutionRoot, f64)>, q: Quantity| -> Vec<ViewPoint> {
        first
            .speeds
            .iter()
            .enumerate()
            .filter_map(|(i, sp)| {
                let (root, sigma) = pick_root(i)?;
                let y = match q {
                    Quantity::Frequency => u.frequency(root.frequency_hz),
                    Quantity::Damping => u.damping(&root),
                };
                Some((x_of(x, sp.speed_m_s, sp.mach, sp.rpm, u), y, sigma, i, root.converged))
            })
            .collect()
    };
    match view {
        FlutterView::Frequency | FlutterView::Damping => {
            let q = if view == FlutterView::Frequency { Quantity::Frequency } else { Quantity::Damping };
            (0..sol.labels.len()).map(|r| (r, line(&|i| pick(sol, choice, i, r).map(|(a, b)| (a.clone(), b)), q))).collect()
        }
        FlutterView::Phase => (0..sol.labels.len())
            .map(|r| {
                let pts = sol
                    .phases
                    .iter()
                    .filter_map(|ph| {
                        let root = ph.speeds.get(speed_index)?.roots.get(r)?;
                        Some((ph.sigma_deg, u.damping(root), ph.sigma_deg, speed_index, root.converged))
                    })
                    .collect();
                (r, pts)
            })
            .collect(),
        FlutterView::AllPhases(r) => sol
            .phases
            .iter()
            .enumerate()
            .map(|(n, _)| (r, line(&|i| pick(sol, Some(n), i, r).map(|(a, b)| (a.clone(), b)), Quantity::Damping)))
            .collect(),
    }
}

/// The drawn point of `view` nearest the pointer at (`at_x`, `at_y`) in plot units, measured in
/// pixels (`px_per_x`, `px_per_y`): the curve is chosen by its distance to the pointer (segments
/// between drawn points), the point reported is the nearer end of that segment.
#[allow(clippy::too_many_arguments)] // the page's hover query, flattened by the caller
pub fn nearest(
    sol: &Solution,
    view: FlutterView,
    choice: Option<usize>,
    x: XAxis,
    speed_index: usize,
    u: Units,
    at: (f64, f64),
    px_per: (f64, f64),
) -> Option<Nearest> {
    let (ax, ay) = (at.0 * px_per.0, at.1 * px_per.1);
    let mut best: Option<(f64, usize, ViewPoint)> = None;
    let mut consider = |d: f64, r: usize, p: ViewPoint| {
        if d.is_finite() && best.as_ref().is_none_or(|b| d < b.0) {
            best = Some((d, r, p));
        }
    };
    for (r, pts) in view_curves(sol, view, choice, x, speed_index, u) {
        let pts: Vec<ViewPoint> = pts.into_iter().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        for (k, p) in pts.iter().enumerate() {
            let (px_, py_) = (p.0 * px_per.0, p.1 * px_per.1);
            consider(((px_ - ax).powi(2) + (py_ - ay).powi(2)).sqrt(), r, *p);
            if let Some(q) = pts.get(k + 1) {
                let (qx, qy) = (q.0 * px_per.0, q.1 * px_per.1);
                let (dx, dy) = (qx - px_, qy - py_);
                let len2 = dx * dx + dy * dy;
                if len2 > 0.0 {
                    let t = (((ax - px_) * dx + (ay - py_) * dy) / len2).clamp(0.0, 1.0);
                    let d = ((px_ + t * dx - ax).powi(2) + (py_ + t * dy - ay).powi(2)).sqrt();
                    consider(d, r, if t < 0.5 { *p } else { *q });
                }
            }
        }
    }
    best.map(|(_, r, p)| Nearest {
        mode: r + 1,
        label: sol.labels_near_speed(p.3).get(r).cloned().unwrap_or_default(),
        sigma_deg: p.2,
        x: p.0,
        value: p.1,
        speed_index: p.3,
        converged: p.4,
    })
}

/// The operating point whose abscissa is nearest `at_x` (a click on a flutter plot).
pub fn speed_index_at(sol: &Solution, x: XAxis, u: Units, at_x: f64) -> Option<usize> {
    let first = sol.phases.first()?;
    first
        .speeds
        .iter()
        .enumerate()
        .map(|(i, sp)| (i, (x_of(x, sp.speed_m_s, sp.mach, sp.rpm, u) - at_x).abs()))
        .filter(|p| p.1.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|p| p.0)
}
