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
        NewtonSettings { tolerance: 1e-10, max_iterations: 40, line_search_points: 4, speed_steps: 4 }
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
/// vector `loads` (global DOFs, e.g. steady aerodynamic section loads), starting from rest.
pub fn solve_equilibrium(model: &BladeModel, omega: f64, loads: Option<&DVector<f64>>, settings: &NewtonSettings) -> Result<Equilibrium> {
    if !omega.is_finite() {
        return Err(Error::input("rpm", format!("rotor speed must be finite, got {omega}")));
    }
    let n = model.ndof();
    let mut q = DVector::zeros(n);
    let steps = if omega == 0.0 && loads.is_none() { 0 } else { settings.speed_steps.max(1) };
    let mut iterations = 0;
    let mut rel = 0.0;
    for step in 1..=steps {
        let frac = step as f64 / steps as f64;
        let w = omega * frac;
        let scaled = loads.map(|f| f * frac);
        let (r0, _) = potential_gradient(model, &DVector::zeros(n), w, false);
        let reference = (r0.norm() + scaled.as_ref().map_or(0.0, |f| f.norm())).max(1e-300);
        let (q_new, it, res) = newton(model, q, w, scaled.as_ref(), reference, settings)?;
        q = q_new;
        iterations += it;
        rel = res;
    }
    Ok(Equilibrium { omega, q, iterations, residual: rel })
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
        let step = kt.lu().solve(&(-&r)).ok_or_else(|| {
            Error::not_converged("steady equilibrium (Newton–Raphson)", "singular tangent stiffness: the blade has lost its stiffness (divergence or buckling)")
        })?;
        // Line search (paper Fig. 3): keep the least residual among the J points.
        let jmax = s.line_search_points.max(1);
        let mut best: Option<(f64, DVector<f64>, DVector<f64>)> = None;
        for j in 1..=jmax {
            let trial = &q + &step * (j as f64 / jmax as f64);
            let rt = residual(model, &trial, omega, loads);
            let nt = rt.norm();
            if nt.is_finite() && best.as_ref().is_none_or(|b| nt < b.0) {
                best = Some((nt, trial, rt));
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
