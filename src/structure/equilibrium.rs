//! The steady equilibrium under centrifugal (and steady aerodynamic) load, paper Eq. (20)–(22):
//! Newton–Raphson q^{(i+½)} = q^{(i)} − J⁻¹R(q^{(i)}) with the paper's line search (residuals at
//! q^{(i,j)} = (1 − j/J)q^{(i)} + (j/J)q^{(i+½)}, j = 0…J, J = 4; the least residual is kept),
//! stepping the rotor speed up from rest so that each step starts next to its solution.

use super::assembly::potential_gradient;
use super::model::BladeModel;
use crate::error::{Error, Result};
use nalgebra::DVector;

/// Settings of the Newton–Raphson solution.
#[derive(Debug, Clone, Copy)]
pub struct NewtonSettings {
    /// Relative residual tolerance ‖R‖/‖F_ref‖.
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Line-search points J (paper: 4).
    pub line_search_points: usize,
    /// Rotor-speed steps from rest to the target speed.
    pub speed_steps: usize,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        NewtonSettings { tolerance: 1e-9, max_iterations: 30, line_search_points: 4, speed_steps: 4 }
    }
}

/// A converged steady state.
#[derive(Debug, Clone)]
pub struct Equilibrium {
    pub omega: f64,
    pub q: DVector<f64>,
    /// Newton iterations used over all speed steps.
    pub iterations: usize,
    /// Final relative residual.
    pub residual: f64,
    /// The dead loads it carries (None: centrifugal only).
    pub loads: Option<DVector<f64>>,
}

/// Residual R(q) = ∂Π/∂q − F of Eq. (20) at rotor speed `omega` with dead loads `loads`.
fn residual(model: &BladeModel, q: &DVector<f64>, omega: f64, loads: Option<&DVector<f64>>) -> DVector<f64> {
    let (r, _) = potential_gradient(model, q, omega, false);
    match loads {
        Some(f) => r - f,
        None => r,
    }
}

/// Steady equilibrium at rotor speed `omega` [rad/s] under centrifugal load plus the dead load
/// vector `loads` (global DOFs, e.g. steady aerodynamic section loads), stepping up from rest.
pub fn solve_equilibrium(model: &BladeModel, omega: f64, loads: Option<&DVector<f64>>, settings: &NewtonSettings) -> Result<Equilibrium> {
    continue_equilibrium(model, None, omega, loads, settings)
}

/// Continue from the converged state `start` (or from rest) to rotor speed `omega` and loads
/// `loads`, along a straight path in (Ω, F). The step along the path starts at 1/`speed_steps`,
/// is halved when Newton fails (the paper's "small steps", made adaptive) and doubled after an
/// easy step; each step starts from the previous converged state.
pub fn continue_equilibrium(
    model: &BladeModel,
    start: Option<&Equilibrium>,
    omega: f64,
    loads: Option<&DVector<f64>>,
    settings: &NewtonSettings,
) -> Result<Equilibrium> {
    if !omega.is_finite() {
        return Err(Error::input("rpm", format!("rotor speed must be finite, got {omega}")));
    }
    let n = model.ndof();
    if loads.is_some_and(|f| f.len() != n || f.iter().any(|v| !v.is_finite())) {
        return Err(Error::input("loads", "the steady load vector must be finite and of the model's size"));
    }
    let zero = DVector::zeros(n);
    let (omega0, mut q, f0) = match start {
        Some(e) if e.q.len() == n => (e.omega, e.q.clone(), e.loads.clone().unwrap_or_else(|| zero.clone())),
        _ => (0.0, zero.clone(), zero.clone()),
    };
    let f1 = loads.cloned().unwrap_or_else(|| zero.clone());
    let at = |lambda: f64| (omega0 + lambda * (omega - omega0), &f0 + (&f1 - &f0) * lambda);
    let mut lambda = 0.0;
    // From rest, start with the paper's small steps; from a neighbouring converged state, try the
    // whole way at once (the step shrinks if Newton fails).
    let mut step = if start.is_some() { 1.0 } else { 1.0 / settings.speed_steps.max(1) as f64 };
    let min_step = 1.0 / 4096.0;
    let mut iterations = 0;
    let mut rel = 0.0;
    if omega == omega0 && f1 == f0 {
        // Already there, but verify (the start may be from another model).
        lambda = 1.0;
        let (r0, _) = potential_gradient(model, &zero, omega, false);
        let reference = (r0.norm() + f1.norm()).max(1e-300);
        let (q_new, it, res) = newton(model, q, omega, Some(&f1), reference, settings)?;
        q = q_new;
        iterations += it;
        rel = res;
    }
    while lambda < 1.0 {
        let target = (lambda + step).min(1.0);
        let (w, f) = at(target);
        let (r0, _) = potential_gradient(model, &zero, w, false);
        let reference = (r0.norm() + f.norm()).max(1e-300);
        match newton(model, q.clone(), w, Some(&f), reference, settings) {
            Ok((q_new, it, res)) => {
                q = q_new;
                iterations += it;
                rel = res;
                lambda = target;
                if it <= 4 {
                    step = (step * 2.0).min(0.5);
                }
            }
            Err(e) => {
                step *= 0.5;
                if step < min_step {
                    return Err(match e {
                        Error::NotConverged { solver, message } => {
                            Error::not_converged(solver, format!("{message}; rotor-speed stepping reached its smallest step"))
                        }
                        other => other,
                    });
                }
            }
        }
    }
    Ok(Equilibrium { omega, q, iterations, residual: rel, loads: loads.cloned() })
}

fn newton(
    model: &BladeModel,
    mut q: DVector<f64>,
    omega: f64,
    loads: Option<&DVector<f64>>,
    reference: f64,
    s: &NewtonSettings,
) -> Result<(DVector<f64>, usize, f64)> {
    let mut r = residual(model, &q, omega, loads);
    let mut norm = r.norm();
    for it in 0..s.max_iterations {
        if norm <= s.tolerance * reference {
            return Ok((q, it, norm / reference));
        }
        let (_, kt) = potential_gradient(model, &q, omega, true);
        let kt = kt.expect("tangent requested");
        // The tangent of a stable state is positive definite: Cholesky, else LU.
        let step = match kt.clone().cholesky() {
            Some(ch) => Some(ch.solve(&(-&r))),
            None => kt.lu().solve(&(-&r)),
        };
        let step = step.ok_or_else(|| {
            Error::not_converged("steady equilibrium (Newton–Raphson)", "singular tangent stiffness: the blade has lost its stiffness (divergence or buckling)")
        })?;
        // Line search (paper Fig. 3): keep the least residual among the J points. In the quadratic
        // convergence region the full step wins anyway: accept it at once when it cuts the
        // residual tenfold (saves J − 1 residual evaluations per iteration).
        let jmax = s.line_search_points.max(1);
        let mut best: Option<(f64, DVector<f64>, DVector<f64>)> = None;
        let full = &q + &step;
        let r_full = residual(model, &full, omega, loads);
        let n_full = r_full.norm();
        if n_full.is_finite() && n_full < 0.1 * norm {
            q = full;
            r = r_full;
            norm = n_full;
            continue;
        }
        for j in 1..jmax {
            let trial = &q + &step * (j as f64 / jmax as f64);
            let rt = residual(model, &trial, omega, loads);
            let nt = rt.norm();
            if nt.is_finite() && best.as_ref().is_none_or(|b| nt < b.0) {
                best = Some((nt, trial, rt));
            }
        }
        if n_full.is_finite() && best.as_ref().is_none_or(|b| n_full < b.0) {
            best = Some((n_full, full, r_full));
        }
        // Beyond the paper: when none of its J points helps, backtrack along the same line.
        if best.as_ref().is_none_or(|b| b.0 >= norm) {
            for k in 1..=8 {
                let trial = &q + &step * (0.5f64.powi(k) / jmax as f64);
                let rt = residual(model, &trial, omega, loads);
                let nt = rt.norm();
                if nt.is_finite() && nt < norm {
                    best = Some((nt, trial, rt));
                    break;
                }
            }
        }
        match best {
            Some((nt, trial, rt)) if nt < norm => {
                q = trial;
                r = rt;
                norm = nt;
            }
            _ => {
                return Err(Error::not_converged(
                    "steady equilibrium (Newton–Raphson)",
                    format!("no point of the line search reduced the residual (relative residual {:.3e} after {it} iterations at Ω = {omega:.4} rad/s)", norm / reference),
                ))
            }
        }
    }
    if norm <= s.tolerance * reference {
        return Ok((q, s.max_iterations, norm / reference));
    }
    Err(Error::not_converged(
        "steady equilibrium (Newton–Raphson)",
        format!("relative residual {:.3e} after {} iterations at Ω = {omega:.4} rad/s", norm / reference, s.max_iterations),
    ))
}
