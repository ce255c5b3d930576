//! The structural half of the flutter solution (paper Eq. 20–24): at each operating point the
//! steady equilibrium under centrifugal and steady aerodynamic loads, the linearisation, the
//! first m undamped modes, tracked along the line by MAC, and the modal reduction of Eq. (24).

use super::aero_line::{AeroDatabase, FrequencyRange, PointAero};
use super::operating::OperatingPoint;
use super::parallel::parallel_map;
use crate::coupling::steady::steady_load_vector;
use crate::coupling::strip::{modal_strip_rows, ModalStripRows};
use crate::error::{Error, Result};
use crate::problem::Problem;
use crate::structure::modes::ModeContent;
use crate::structure::tracking::{track, ModeTracker, TRACKING_SPARE};
use crate::structure::{
    continue_equilibrium_from, line_guess, linearise, natural_modes, BladeModel, Equilibrium, LinearSystem, Mode, NewtonSettings,
};
use nalgebra::{DMatrix, DVector};

/// The modal system of Eq. (24) at one operating point.
#[derive(Debug, Clone)]
pub struct ModalPoint {
    /// Structural (in-vacuo, undamped) frequencies ω_r [rad/s] of the tracked modes.
    pub omega: Vec<f64>,
    /// k_NL = ΦᵀKΦ (diagonal ω_r² up to round-off).
    pub stiffness: DMatrix<f64>,
    /// d = ΦᵀGΦ (Coriolis) + 2ζω_r (structural damping).
    pub damping: DMatrix<f64>,
    /// Modal strip rows for a = ΦᵀAΦ (shared with the line's samples).
    pub rows: std::sync::Arc<ModalStripRows>,
    /// Mode shapes Φ (global DOFs × m), M-orthonormal.
    pub shapes: DMatrix<f64>,
    /// Kinetic-energy content of each mode.
    pub content: Vec<ModeContent>,
    /// Largest steady translation of a node over the blade length (moderate-deflection check).
    pub deflection_ratio: f64,
    /// Largest steady elastic twist [deg].
    pub steady_twist_deg: f64,
    /// The steady state the modes are about (the start of a continuation to a nearby point).
    pub equilibrium: Equilibrium,
}

/// The modal line at one fibre sweep: the blade model, the mode labels (at the first point) and
/// one modal system per operating point of the database.
#[derive(Debug, Clone)]
pub struct ModalLine {
    pub model: BladeModel,
    pub labels: Vec<String>,
    /// `labels_at[i][r]`: the name of tracked mode r at point i, its own label there
    /// (`structure::modes`), as the studies name their curves (`studies::FiberSweep::labels_at`).
    pub labels_at: Vec<Vec<String>>,
    pub points: Vec<ModalPoint>,
    /// The probe points between the grid points solved so far on this line (`onset`).
    pub probes: super::onset::ProbePoints,
}

/// The modal line at fibre sweep `fiber_deg` over the operating points of `db`, modes tracked
/// along the line by MAC.
pub fn modal_line(problem: &Problem, fiber_deg: f64, db: &AeroDatabase) -> Result<ModalLine> {
    modal_line_from(problem, fiber_deg, db, None)
}

/// As [`modal_line`], each Newton solution started from the extrapolation along the line
/// corrected by the same extrapolation's error on `previous` (the steady states of the line at a
/// nearby fibre angle), `structure::line_guess`; the same converged states, fewer iterations.
pub fn modal_line_from(problem: &Problem, fiber_deg: f64, db: &AeroDatabase, previous: Option<&[Equilibrium]>) -> Result<ModalLine> {
    let model = problem.blade_model(fiber_deg)?;
    let m = problem.settings.modes;
    // 1. The steady states, each continued from the previous speed (sequential by nature).
    let mut equilibria: Vec<Equilibrium> = Vec::with_capacity(db.points.len());
    for pa in &db.points {
        let guess = line_guess(&equilibria, previous, pa.point.omega);
        let eq = equilibrium_at(&model, equilibria.last(), guess.as_ref(), pa)?;
        equilibria.push(eq);
    }
    // 2. Linearisation and modes at every point: independent, so natively they share the cores.
    let analyse = |i: usize| -> Result<(LinearSystem, Vec<Mode>)> {
        let sys = linearise(&model, &equilibria[i]);
        let modes = natural_modes(&sys, m + TRACKING_SPARE).map_err(|e| at_point(e, &db.points[i].point))?;
        Ok((sys, modes))
    };
    let analysed = parallel_map(equilibria.len(), &analyse);
    // 3. Tracking along the line and the modal reduction (Eq. 24).
    let mut tracker = ModeTracker::new(m);
    let mut points: Vec<ModalPoint> = Vec::with_capacity(db.points.len());
    let mut labels_at: Vec<Vec<String>> = Vec::with_capacity(db.points.len());
    for ((pa, eq), result) in db.points.iter().zip(equilibria).zip(analysed) {
        let (sys, modes) = result?;
        if modes.len() < m {
            return Err(Error::input("analysis.modes", "more modes requested than the model has"));
        }
        let order = tracker.next(&sys.mass, &modes);
        labels_at.push(order.iter().map(|&j| modes[j].label.clone()).collect());
        points.push(reduce(problem, &model, pa, eq, &sys, &modes, &order)?);
    }
    Ok(ModalLine { model, labels: tracker.labels, labels_at, points, probes: Default::default() })
}

/// The frequencies the p-k roots of `problem`'s line can visit (the approximants' range,
/// `aero_line::FrequencyRange`): the lowest and highest natural frequency of the modes kept over
/// the fibre range (−90 … 90° in 15° steps when a fibre angle applies), at the line's first and
/// last points, each about its steady state under centrifugal and steady aerodynamic loads.
pub fn frequency_range(problem: &Problem, db: &AeroDatabase) -> Result<FrequencyRange> {
    let fibres: Vec<f64> =
        if problem.fiber_applies() { (0..=12).map(|i| -90.0 + 15.0 * i as f64).collect() } else { vec![problem.construction.fiber_deg] };
    let (Some(first), Some(last)) = (db.points.first(), db.points.last()) else {
        return Err(Error::input("operating.speeds", "the line has no points"));
    };
    let m = problem.settings.modes;
    // [lowest, highest] at the first and at the last point, for one fibre angle.
    let one = |i: usize| -> Result<[[f64; 2]; 2]> {
        let model = problem.blade_model(fibres[i])?;
        let mut out = [[f64::INFINITY, 0.0]; 2];
        for (end, pa) in out.iter_mut().zip([first, last]) {
            let eq = equilibrium_at(&model, None, None, pa)?;
            let modes = natural_modes(&linearise(&model, &eq), m).map_err(|e| at_point(e, &pa.point))?;
            for md in modes.iter().filter(|md| md.omega > 0.0) {
                end[0] = end[0].min(md.omega);
                end[1] = end[1].max(md.omega);
            }
        }
        Ok(out)
    };
    let bounds = parallel_map(fibres.len(), &one).into_iter().collect::<Result<Vec<_>>>()?;
    let lowest = [0, 1].map(|e| bounds.iter().map(|b| b[e][0]).fold(f64::INFINITY, f64::min));
    let highest = [0, 1].map(|e| bounds.iter().map(|b| b[e][1]).fold(0.0, f64::max));
    if !(lowest.iter().all(|w| w.is_finite()) && highest.iter().all(|w| *w > 0.0)) {
        return Err(Error::not_converged("frequency range", "no positive natural frequency on the line"));
    }
    Ok(FrequencyRange { rotor: [first.point.omega, last.point.omega], lowest, highest })
}

/// The modal system at an operating point between the grid points: the equilibrium continued
/// from `near` (a neighbouring grid point), the modes tracked against `near`'s shapes.
pub fn modal_point_near(problem: &Problem, model: &BladeModel, pa: &PointAero, near: &ModalPoint) -> Result<ModalPoint> {
    let m = near.omega.len();
    let eq = equilibrium_at(model, Some(&near.equilibrium), None, pa)?;
    let sys = linearise(model, &eq);
    let modes = natural_modes(&sys, m + TRACKING_SPARE).map_err(|e| at_point(e, &pa.point))?;
    let order = track(&sys.mass, &shape_columns(&near.shapes), &modes);
    reduce(problem, model, pa, eq, &sys, &modes, &order)
}

fn shape_columns(shapes: &DMatrix<f64>) -> Vec<DVector<f64>> {
    shapes.column_iter().map(|c| c.into_owned()).collect()
}

/// Steady state at the point `pa` (centrifugal and steady aerodynamic loads), continued from `start`.
fn equilibrium_at(model: &BladeModel, start: Option<&Equilibrium>, guess: Option<&DVector<f64>>, pa: &PointAero) -> Result<Equilibrium> {
    let loads = pa.momentum.as_ref().map(|sol| steady_load_vector(model, &pa.strips, sol));
    continue_equilibrium_from(model, start, guess, pa.point.omega, loads.as_ref(), &NewtonSettings::default())
        .map_err(|e| at_point(e, &pa.point))
}

/// The modal reduction of Eq. (24) on the modes `order` of `modes`.
fn reduce(
    problem: &Problem,
    model: &BladeModel,
    pa: &PointAero,
    eq: Equilibrium,
    sys: &LinearSystem,
    modes: &[Mode],
    order: &[usize],
) -> Result<ModalPoint> {
    let m = order.len();
    if let Some(bad) = order.iter().map(|&j| modes[j].omega).find(|w| *w <= 0.0) {
        return Err(Error::not_converged(
            "flutter analysis",
            format!(
                "the blade is statically unstable at {:.1} rpm (ω² = {:.3e} < 0): divergence before flutter",
                pa.point.rpm,
                bad * bad.abs()
            ),
        ));
    }
    let n = model.ndof();
    let shapes = DMatrix::from_fn(n, m, |i, c| modes[order[c]].shape[i]);
    let omega: Vec<f64> = order.iter().map(|&j| modes[j].omega).collect();
    let stiffness = shapes.transpose() * &sys.stiffness * &shapes;
    let mut damping = if problem.settings.coriolis { shapes.transpose() * &sys.gyroscopic * &shapes } else { DMatrix::zeros(m, m) };
    for (r, w) in omega.iter().enumerate() {
        damping[(r, r)] += 2.0 * problem.settings.structural_damping * w;
    }
    let rows = std::sync::Arc::new(modal_strip_rows(model, &pa.strips, &shapes, problem.settings.aero_pitch));
    let content = order.iter().map(|&j| modes[j].content).collect();
    let (deflection_ratio, steady_twist_deg) = steady_extremes(model, &eq.q);
    Ok(ModalPoint { omega, stiffness, damping, rows, shapes, content, deflection_ratio, steady_twist_deg, equilibrium: eq })
}

impl ModalLine {
    /// The same line with every mode's structural damping ratio `to` instead of `from` (the
    /// 2ζω_r of Eq. (24)'s modal damping): what [`modal_line`] gives at that damping, without the
    /// structure solved again. Its probe points are its own.
    pub fn with_structural_damping(&self, from: f64, to: f64) -> ModalLine {
        let mut line = self.clone();
        line.probes = Default::default();
        for p in &mut line.points {
            for (r, w) in p.omega.iter().enumerate() {
                p.damping[(r, r)] += 2.0 * (to - from) * w;
            }
        }
        line
    }

    /// The steady states of the line (the warm start of the next fibre angle's line).
    pub fn equilibria(&self) -> Vec<Equilibrium> {
        self.points.iter().map(|p| p.equilibrium.clone()).collect()
    }
}

/// Largest nodal translation over the blade length, and largest elastic twist [deg], of a steady state.
fn steady_extremes(model: &BladeModel, q: &DVector<f64>) -> (f64, f64) {
    use crate::structure::assembly::{dof_kind, DofKind};
    let length: f64 = model.elements.iter().map(|e| e.length).sum::<f64>().max(1e-300);
    let (mut d, mut t) = (0.0f64, 0.0f64);
    for (i, v) in q.iter().enumerate() {
        match dof_kind(i) {
            DofKind::Lead | DofKind::Flap | DofKind::Extension => d = d.max(v.abs()),
            DofKind::Twist => t = t.max(v.abs()),
            _ => {}
        }
    }
    (d / length, t.to_degrees())
}

/// A solver failure located on the line.
pub(crate) fn at_point(e: Error, p: &OperatingPoint) -> Error {
    match e {
        Error::NotConverged { solver, message } => {
            Error::not_converged(solver, format!("{message} (at flight Mach {:.3}, {:.0} rpm)", p.mach, p.rpm))
        }
        other => other,
    }
}
