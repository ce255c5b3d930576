//! The steady equilibrium under centrifugal (and steady aerodynamic) load, paper Eq. (20)–(22):
//! Newton–Raphson q^{(i+½)} = q^{(i)} − J⁻¹R(q^{(i)}) with the paper's line search (residuals at
//! q^{(i,j)} = (1 − j/J)q^{(i)} + (j/J)q^{(i+½)}, j = 0…J, J = 4; the least residual is kept),
//! stepping the rotor speed up from rest so that each step starts next to its solution.

use super::assembly::{potential_gradient, HALF_BANDWIDTH};
use super::band::BandLdl;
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
        let (q_new, it, res) = newton(model, q, omega, Some(&f1), reference, settings, &mut 0)?;
        q = q_new;
        iterations += it;
        rel = res;
    }
    while lambda < 1.0 {
        let target = (lambda + step).min(1.0);
        let (w, f) = at(target);
        let (r0, _) = potential_gradient(model, &zero, w, false);
        let reference = (r0.norm() + f.norm()).max(1e-300);
        match newton(model, q.clone(), w, Some(&f), reference, settings, &mut 0) {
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
                        Error::NotConverged { solver, message } => Error::not_converged(
                            solver,
                            format!(
                                "{message}; rotor-speed stepping reached its smallest step (a blade this soft for its loads: \
                                 check blade.stations[].thickness_ratio and chord, and the material's moduli)"
                            ),
                        ),
                        other => other,
                    });
                }
            }
        }
    }
    Ok(Equilibrium { omega, q, iterations, residual: rel, loads: loads.cloned() })
}

/// As [`continue_equilibrium`], first trying Newton–Raphson at the target (Ω, F) directly from
/// the initial guess `guess` (e.g. the same operating point at the previous fibre angle, or
/// [`predict_state`] along the operating line). Same residual and convergence criteria
/// (‖R‖ ≤ tolerance·‖F_ref‖, paper Eq. 20–22); if Newton fails from the guess, or the guess is not
/// finite or of the wrong size, the continuation from `start` answers, so a poor guess costs
/// time. The guess should lie near the wanted branch (a neighbouring solution): Newton from a
/// far guess could in principle converge to another equilibrium of the nonlinear problem.
/// `iterations` counts both attempts.
pub fn continue_equilibrium_from(
    model: &BladeModel,
    start: Option<&Equilibrium>,
    guess: Option<&DVector<f64>>,
    omega: f64,
    loads: Option<&DVector<f64>>,
    settings: &NewtonSettings,
) -> Result<Equilibrium> {
    let n = model.ndof();
    let usable = guess.filter(|g| g.len() == n && g.iter().all(|v| v.is_finite()));
    let Some(g) = usable else {
        return continue_equilibrium(model, start, omega, loads, settings);
    };
    if !omega.is_finite() {
        return Err(Error::input("rpm", format!("rotor speed must be finite, got {omega}")));
    }
    if loads.is_some_and(|f| f.len() != n || f.iter().any(|v| !v.is_finite())) {
        return Err(Error::input("loads", "the steady load vector must be finite and of the model's size"));
    }
    let zero = DVector::zeros(n);
    let f1 = loads.cloned().unwrap_or_else(|| zero.clone());
    let (r0, _) = potential_gradient(model, &zero, omega, false);
    let reference = (r0.norm() + f1.norm()).max(1e-300);
    // Newton from the guess gets a smaller budget than the continuation: a good guess converges
    // quadratically in a few iterations, a poor one should hand over early.
    let budget = NewtonSettings { max_iterations: settings.max_iterations.min(GUESS_ITERATIONS), ..*settings };
    let mut spent = 0;
    match newton(model, g.clone(), omega, Some(&f1), reference, &budget, &mut spent) {
        Ok((q, it, rel)) => Ok(Equilibrium { omega, q, iterations: it, residual: rel, loads: loads.cloned() }),
        Err(_) => {
            let mut eq = continue_equilibrium(model, start, omega, loads, settings)?;
            eq.iterations += spent;
            Ok(eq)
        }
    }
}

/// Newton iterations allowed from a guess before the continuation takes over.
const GUESS_ITERATIONS: usize = 8;

/// Predictor along a path of steady states (the operating line): the Lagrange polynomial in Ω
/// through the last three states (Ω_k, q_k) of `path` (two: the secant, linear), evaluated at
/// rotor speed Ω, q = Σ_k q_k Π_{l≠k}(Ω − Ω_l)/(Ω_k − Ω_l). The loads of the operating line vary
/// smoothly with Ω, so the error is O(ΔΩ³) (O(ΔΩ²) for the secant). `None` with fewer than two
/// states, coincident speeds or states of different sizes.
pub fn predict_state(path: &[Equilibrium], omega: f64) -> Option<DVector<f64>> {
    let pts = &path[path.len().saturating_sub(3)..];
    if pts.len() < 2 || !omega.is_finite() || pts.iter().any(|e| e.q.len() != pts[0].q.len()) {
        return None;
    }
    let mut q = DVector::zeros(pts[0].q.len());
    for (k, ek) in pts.iter().enumerate() {
        let mut c = 1.0;
        for (l, el) in pts.iter().enumerate() {
            if l != k {
                let d = ek.omega - el.omega;
                if d == 0.0 || !d.is_finite() {
                    return None;
                }
                c *= (omega - el.omega) / d;
            }
        }
        q.axpy(c, &ek.q, 1.0);
    }
    Some(q)
}

/// Initial guess for the steady state at the next point of an operating line, rotor speed Ω:
/// `path` holds the states already solved on this line (points 0 … i−1), `previous_line` the
/// states of the same line at the previous fibre angle (or other neighbouring model), if any.
/// With both, the line predictor corrected by its own error on the previous line,
/// q = P_i(path) + (q_i^prev − P_i(previous_line[..i])), P_i = [`predict_state`] (a change of
/// model shifts the whole line smoothly, so the predictor errors nearly cancel); with the
/// previous line alone (i < 2), q_i^prev; else P_i(path). The previous line's point i is used
/// only if its Ω matches.
pub fn line_guess(path: &[Equilibrium], previous_line: Option<&[Equilibrium]>, omega: f64) -> Option<DVector<f64>> {
    let i = path.len();
    let n = path.first().map(|e| e.q.len());
    let prev =
        previous_line.filter(|p| p.len() > i && (p[i].omega - omega).abs() <= 1e-12 * omega.abs() && n.is_none_or(|n| p[i].q.len() == n));
    match prev {
        Some(p) => match (predict_state(path, omega), predict_state(&p[..i], omega)) {
            (Some(now), Some(then)) => Some(now + (&p[i].q - then)),
            _ => Some(p[i].q.clone()),
        },
        None => predict_state(path, omega),
    }
}

fn newton(
    model: &BladeModel,
    mut q: DVector<f64>,
    omega: f64,
    loads: Option<&DVector<f64>>,
    reference: f64,
    s: &NewtonSettings,
    spent: &mut usize,
) -> Result<(DVector<f64>, usize, f64)> {
    let mut r = residual(model, &q, omega, loads);
    let mut norm = r.norm();
    for it in 0..s.max_iterations {
        if norm <= s.tolerance * reference {
            return Ok((q, it, norm / reference));
        }
        let (_, kt) = potential_gradient(model, &q, omega, true);
        let kt = kt.expect("tangent requested");
        *spent = it + 1;
        // The tangent of a stable state is positive definite: band LDLᵀ (O(n b²), b = 13),
        // else dense LU.
        let step = match BandLdl::factor(&kt, 1.0, None, HALF_BANDWIDTH, true) {
            Some(ldl) => Some(ldl.solve(&(-&r))),
            None => kt.lu().solve(&(-&r)),
        };
        let step = step.ok_or_else(|| {
            Error::not_converged(
                "steady equilibrium (Newton–Raphson)",
                "singular tangent stiffness: the blade has lost its stiffness (divergence or buckling)",
            )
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
