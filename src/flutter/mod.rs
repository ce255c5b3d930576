//! Flutter along the operating line (paper Eq. 20–25, Results): at each speed the steady
//! equilibrium under centrifugal and steady aerodynamic loads, the linearisation, the first m
//! undamped modes and the modal reduction of Eq. (24); then the p-k method per mode for every
//! interblade phase σ = 2πn/B, modes tracked along the speed, and the flutter onset as the first
//! zero crossing of the damping.

pub mod aero_table;
pub mod operating;
pub mod pk;

use crate::aero::steady::steady_load_vector;
use crate::aero::strip::{modal_strip_rows, ModalStripRows};
use crate::case::Case;
use crate::error::{Error, Result};
use crate::structure::modes::track;
use crate::structure::{continue_equilibrium, linearise, natural_modes, BladeModel, Equilibrium, LinearSystem, NewtonSettings};
use aero_table::{aero_database, default_settings, interblade_phases, AeroDatabase};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use operating::OperatingPoint;
use pk::{pk_root, PkSettings};
use serde::{Deserialize, Serialize};

/// The modal system of Eq. (24) at one operating point.
#[derive(Debug, Clone)]
pub struct ModalPoint {
    /// Structural (in-vacuo, undamped) frequencies ω_r [rad/s] of the tracked modes.
    pub omega: Vec<f64>,
    /// k_NL = ΦᵀKΦ (diagonal ω_r² up to round-off).
    pub stiffness: DMatrix<f64>,
    /// d = ΦᵀGΦ (Coriolis) + 2ζω_r (structural damping).
    pub damping: DMatrix<f64>,
    /// Modal strip rows for a = ΦᵀAΦ.
    pub rows: ModalStripRows,
    /// Mode shapes Φ (global DOFs × m), M-orthonormal.
    pub shapes: DMatrix<f64>,
    /// Kinetic-energy content of each mode.
    pub content: Vec<crate::structure::modes::ModeContent>,
    /// Largest steady translation of a node over the blade length (moderate-deflection check).
    pub deflection_ratio: f64,
    /// Largest steady elastic twist [deg].
    pub steady_twist_deg: f64,
}

/// Extra modes computed for tracking (a tracked mode may move up past the m-th).
const SPARE: usize = 3;

/// The structural half of the flutter solution at fibre sweep `fiber_deg`: one modal system per
/// operating point, modes tracked along the line by MAC. Labels are those at the first point.
pub fn modal_line(case: &Case, fiber_deg: f64, db: &AeroDatabase) -> Result<(Vec<String>, Vec<ModalPoint>)> {
    let model = BladeModel::from_case(case, fiber_deg)?;
    let m = case.analysis.modes;
    let zeta = case.analysis.structural_damping;
    // 1. The steady states, each continued from the previous speed (sequential by nature).
    let mut equilibria: Vec<Equilibrium> = Vec::with_capacity(db.points.len());
    for pa in &db.points {
        let loads = pa.momentum.as_ref().map(|sol| steady_load_vector(&model, &pa.strips, sol));
        let eq = continue_equilibrium(&model, equilibria.last(), pa.point.omega, loads.as_ref(), &NewtonSettings::default())
            .map_err(|e| at_point(e, &pa.point))?;
        equilibria.push(eq);
    }
    // 2. Linearisation and modes at every point: independent, so natively they share the cores.
    let analyse = |i: usize| -> Result<(LinearSystem, Vec<crate::structure::Mode>)> {
        let sys = linearise(&model, &equilibria[i]);
        let modes = natural_modes(&sys, m + SPARE).map_err(|e| at_point(e, &db.points[i].point))?;
        Ok((sys, modes))
    };
    let analysed: Vec<Result<(LinearSystem, Vec<crate::structure::Mode>)>> = parallel_map(equilibria.len(), &analyse);
    // 3. Tracking along the line and the modal reduction (Eq. 24).
    let mut previous_shapes: Vec<DVector<f64>> = Vec::new();
    let mut labels = Vec::new();
    let mut out = Vec::with_capacity(db.points.len());
    for ((pa, eq), result) in db.points.iter().zip(&equilibria).zip(analysed) {
        let (sys, modes) = result?;
        if modes.len() < m {
            return Err(Error::input("analysis.modes", "more modes requested than the model has"));
        }
        let order: Vec<usize> = if previous_shapes.is_empty() {
            labels = modes.iter().take(m).map(|md| md.label.clone()).collect();
            (0..m).collect()
        } else {
            track(&sys.mass, &previous_shapes, &modes)
        };
        if let Some(bad) = order.iter().map(|&j| modes[j].omega).find(|w| *w <= 0.0) {
            return Err(Error::not_converged(
                "flutter analysis",
                format!("the blade is statically unstable at {:.1} rpm (ω² = {:.3e} < 0): divergence before flutter", pa.point.rpm, bad * bad.abs()),
            ));
        }
        let n = model.ndof();
        let shapes = DMatrix::from_fn(n, m, |i, c| modes[order[c]].shape[i]);
        let omega: Vec<f64> = order.iter().map(|&j| modes[j].omega).collect();
        let stiffness = shapes.transpose() * &sys.stiffness * &shapes;
        let mut damping = if case.analysis.coriolis { shapes.transpose() * &sys.gyroscopic * &shapes } else { DMatrix::zeros(m, m) };
        for (r, w) in omega.iter().enumerate() {
            damping[(r, r)] += 2.0 * zeta * w;
        }
        let rows = modal_strip_rows(&model, &pa.strips, &shapes);
        previous_shapes = order.iter().map(|&j| modes[j].shape.clone()).collect();
        let content = order.iter().map(|&j| modes[j].content).collect();
        let (deflection_ratio, steady_twist_deg) = steady_extremes(&model, &eq.q);
        out.push(ModalPoint { omega, stiffness, damping, rows, shapes, content, deflection_ratio, steady_twist_deg });
    }
    Ok((labels, out))
}

/// `f(0) … f(n−1)` in order; natively on all cores (scoped threads over contiguous chunks), in
/// wasm in turn.
fn parallel_map<T: Send>(n: usize, f: &(dyn Fn(usize) -> T + Sync)) -> Vec<T> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let threads = std::thread::available_parallelism().map_or(1, |t| t.get()).min(n).max(1);
        if threads > 1 {
            let chunk = n.div_ceil(threads);
            return std::thread::scope(|scope| {
                let handles: Vec<_> = (0..n).step_by(chunk).map(|lo| scope.spawn(move || (lo..(lo + chunk).min(n)).map(f).collect::<Vec<T>>())).collect();
                handles.into_iter().flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).collect()
            });
        }
    }
    (0..n).map(f).collect()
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

/// Where the solution stands against the model's validity range: subsonic effective Mach of the
/// strips, moderate deflections, small elastic twist.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Validity {
    /// Largest M₀cos Λ of the loaded strips along the line (the cascade theory needs < 1).
    pub max_effective_mach: f64,
    /// Largest steady nodal translation over the blade length.
    pub max_tip_deflection_ratio: f64,
    /// Largest steady elastic twist [deg].
    pub max_steady_twist_deg: f64,
    pub warnings: Vec<String>,
}

/// Thresholds of [`validity`]: effective Mach, deflection ratio, twist [deg].
const VALIDITY_LIMITS: (f64, f64, f64) = (0.9, 0.1, 10.0);

fn validity(modal: &[ModalPoint], db: &AeroDatabase) -> Validity {
    let max_effective_mach = db
        .points
        .iter()
        .flat_map(|p| p.strips.iter().filter(|s| s.tip_loss > 0.0).map(|s| s.effective_mach()))
        .fold(0.0f64, f64::max);
    let max_tip_deflection_ratio = modal.iter().map(|m| m.deflection_ratio).fold(0.0f64, f64::max);
    let max_steady_twist_deg = modal.iter().map(|m| m.steady_twist_deg).fold(0.0f64, f64::max);
    let (lm, ld, lt) = VALIDITY_LIMITS;
    let mut warnings = Vec::new();
    if max_effective_mach > lm {
        warnings.push(format!("effective Mach M₀cos Λ reaches {max_effective_mach:.2}: close to the subsonic limit of the cascade theory"));
    }
    if max_tip_deflection_ratio > ld {
        warnings.push(format!("steady deflection reaches {:.0} % of the blade length: beyond moderate deflections", 100.0 * max_tip_deflection_ratio));
    }
    if max_steady_twist_deg > lt {
        warnings.push(format!("steady elastic twist reaches {max_steady_twist_deg:.1}°: beyond small twist"));
    }
    Validity { max_effective_mach, max_tip_deflection_ratio, max_steady_twist_deg, warnings }
}

fn at_point(e: Error, p: &OperatingPoint) -> Error {
    match e {
        Error::NotConverged { solver, message } => Error::not_converged(solver, format!("{message} (at flight Mach {:.3}, {:.0} rpm)", p.mach, p.rpm)),
        other => other,
    }
}

/// One p-k root as reported.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Root {
    /// Mode number (1-based, tracked) and its label.
    pub mode: usize,
    pub label: String,
    /// p = [Re, Im] [1/s].
    pub p: [f64; 2],
    pub frequency_hz: f64,
    /// Damping ratio −Re p / |p|.
    pub damping_ratio: f64,
    pub converged: bool,
    /// p-k iterations used.
    pub iterations: usize,
}

/// All modes at one speed for one σ.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SpeedRoots {
    pub speed_m_s: f64,
    pub mach: f64,
    pub rpm: f64,
    pub roots: Vec<Root>,
}

/// The flutter onset: first zero crossing of Re p along the line, interpolated linearly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Onset {
    pub speed_m_s: f64,
    pub mach: f64,
    pub rpm: f64,
    pub frequency_rad_s: f64,
    pub frequency_hz: f64,
    /// 1-based tracked mode number.
    pub mode: usize,
    pub sigma_deg: f64,
    /// True when the mode is already unstable at the first point of the line.
    pub at_range_start: bool,
}

/// Everything for one interblade phase.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PhaseSolution {
    pub sigma_deg: f64,
    /// Nodal diameter n of σ = 2πn/B.
    pub nodal_diameter: usize,
    pub speeds: Vec<SpeedRoots>,
    pub onset: Option<Onset>,
}

/// The least stable σ at one speed.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LeastStable {
    pub speed_m_s: f64,
    pub sigma_deg: f64,
    pub mode: usize,
    /// max Re p [1/s].
    pub real_part: f64,
}

/// The full flutter solution at one fibre sweep.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FlutterSolution {
    pub fiber_deg: f64,
    pub labels: Vec<String>,
    pub phases: Vec<PhaseSolution>,
    pub least_stable: Vec<LeastStable>,
    /// Lowest-speed onset over all σ and modes, or `None`: no flutter in the range.
    pub onset: Option<Onset>,
    /// p-k roots that did not converge (reported, not hidden), and resonance notes.
    pub warnings: Vec<String>,
    /// The model's validity range along this line.
    pub validity: Validity,
}

/// p-k over all speeds and the phases `sigma_indices` of the database.
pub fn pk_line(labels: &[String], modal: &[ModalPoint], db: &AeroDatabase, sigma_indices: &[usize], fiber_deg: f64) -> Result<FlutterSolution> {
    pk_line_with(labels, modal, db, sigma_indices, fiber_deg, AeroEvaluation::Table)
}

/// How the p-k loop obtains the strip coefficients at a trial frequency.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AeroEvaluation {
    /// Interpolated in the tabulated reduced frequencies (fast; the page and the default).
    Table,
    /// Smith's theory solved afresh at every trial frequency (slow; a check on the table).
    Exact,
}

/// As [`pk_line`] with a choice of aerodynamic evaluation.
pub fn pk_line_with(
    labels: &[String],
    modal: &[ModalPoint],
    db: &AeroDatabase,
    sigma_indices: &[usize],
    fiber_deg: f64,
    evaluation: AeroEvaluation,
) -> Result<FlutterSolution> {
    let solve = |k: usize| solve_phase(labels, modal, db, sigma_indices[k], evaluation);
    // The phases are independent: natively they share the cores.
    let results = parallel_map(sigma_indices.len(), &solve);
    let mut phases = Vec::with_capacity(results.len());
    let mut warnings = Vec::new();
    for r in results {
        let (phase, w) = r?;
        phases.push(phase);
        warnings.extend(w);
    }
    let least_stable = (0..modal.len())
        .map(|i| {
            let mut best = LeastStable { speed_m_s: db.points[i].point.speed_m_s, sigma_deg: 0.0, mode: 1, real_part: f64::NEG_INFINITY };
            for ph in &phases {
                for r in &ph.speeds[i].roots {
                    if r.p[0] > best.real_part {
                        best = LeastStable { speed_m_s: best.speed_m_s, sigma_deg: ph.sigma_deg, mode: r.mode, real_part: r.p[0] };
                    }
                }
            }
            best
        })
        .collect();
    let onset = phases.iter().filter_map(|p| p.onset).min_by(|a, b| a.speed_m_s.total_cmp(&b.speed_m_s));
    Ok(FlutterSolution { fiber_deg, labels: labels.to_vec(), phases, least_stable, onset, warnings, validity: validity(modal, db) })
}

/// p-k for every speed and mode at the phase `si` of the database, with its warnings.
fn solve_phase(labels: &[String], modal: &[ModalPoint], db: &AeroDatabase, si: usize, evaluation: AeroEvaluation) -> Result<(PhaseSolution, Vec<String>)> {
    let settings = PkSettings::default();
    let m = labels.len();
    let blades = db.sigmas.len();
    let mut warnings = Vec::new();
    let sigma = *db.sigmas.get(si).ok_or_else(|| Error::input("sigma", format!("phase index {si} out of range")))?;
    let sigma_deg = sigma.to_degrees();
    let mut speeds = Vec::with_capacity(modal.len());
    let mut refs: Vec<DVector<Complex64>> = (0..m).map(|r| DVector::from_fn(m, |i, _| Complex64::new(if i == r { 1.0 } else { 0.0 }, 0.0))).collect();
    let mut prev_omega: Vec<Option<f64>> = vec![None; m];
    for (i, (mp, pa)) in modal.iter().zip(&db.points).enumerate() {
        let exact_failures = std::cell::Cell::new(0usize);
        let aero = |w: f64| match evaluation {
            AeroEvaluation::Table => mp.rows.modal_matrix(&pa.section_matrices(db, si, w)),
            AeroEvaluation::Exact => mp.rows.modal_matrix(&pa.exact_section_matrices(db, sigma, w).unwrap_or_else(|_| {
                exact_failures.set(exact_failures.get() + 1);
                pa.section_matrices(db, si, w)
            })),
        };
        let mut roots = Vec::with_capacity(m);
        for r in 0..m {
            let start = match prev_omega[r] {
                Some(w) if i > 0 => w * mp.omega[r] / modal[i - 1].omega[r],
                _ => mp.omega[r],
            };
            // A failed eigen-solution is reported and the root kept at its starting guess
            // (flagged, never NaN), so one bad point does not take the whole line down.
            let root = pk_root(&mp.stiffness, &mp.damping, &aero, start, &refs[r], &settings).unwrap_or_else(|| {
                warnings.push(format!(
                    "p-k eigen-solution failed (Schur iteration cap) for mode {} at σ = {sigma_deg:.1}°, {:.1} m/s",
                    r + 1,
                    pa.point.speed_m_s
                ));
                pk::PkRoot { p: Complex64::new(0.0, start), vector: refs[r].clone(), converged: false, iterations: 0 }
            });
            if !root.converged {
                warnings.push(format!(
                    "p-k root of mode {} did not converge in {} iterations at σ = {sigma_deg:.1}°, {:.1} m/s",
                    r + 1,
                    root.iterations,
                    pa.point.speed_m_s
                ));
            }
            refs[r] = root.vector.clone();
            prev_omega[r] = Some(root.p.im);
            let pabs = root.p.norm().max(1e-300);
            roots.push(Root {
                mode: r + 1,
                label: labels[r].clone(),
                p: [root.p.re, root.p.im],
                frequency_hz: root.p.im / (2.0 * std::f64::consts::PI),
                damping_ratio: -root.p.re / pabs,
                converged: root.converged,
                iterations: root.iterations,
            });
        }
        if exact_failures.get() > 0 {
            warnings.push(format!("σ = {sigma_deg:.1}° at {:.1} m/s: exact aerodynamics failed {} times, table used", pa.point.speed_m_s, exact_failures.get()));
        }
        if pa.tables[si].iter().any(|t| t.resonance) {
            warnings.push(format!("σ = {sigma_deg:.1}° at {:.1} m/s: an aerodynamic strip is next to an acoustic resonance", pa.point.speed_m_s));
        }
        speeds.push(SpeedRoots { speed_m_s: pa.point.speed_m_s, mach: pa.point.mach, rpm: pa.point.rpm, roots });
    }
    let onset = first_crossing(&speeds, sigma_deg);
    Ok((PhaseSolution { sigma_deg, nodal_diameter: si % blades.max(1), speeds, onset }, warnings))
}

/// A root counts as unstable when Re p exceeds this fraction of |p|: modes without aerodynamic
/// damping (in-plane lag, with no drag in the model) sit at Re p = 0 up to round-off.
const UNSTABLE: f64 = 1e-7;

fn unstable(r: &Root) -> bool {
    r.p[0] > UNSTABLE * (r.p[0].hypot(r.p[1]))
}

/// First zero crossing (− to +) of Re p over the speeds, any mode; linear interpolation. Only
/// converged roots bracket a crossing: a root the p-k iteration could not settle (typically on an
/// acoustic resonance, where the coefficients jump with k) is reported in the warnings instead.
fn first_crossing(speeds: &[SpeedRoots], sigma_deg: f64) -> Option<Onset> {
    let mut best: Option<Onset> = None;
    let m = speeds.first()?.roots.len();
    for r in 0..m {
        for i in 0..speeds.len() {
            let g1 = speeds[i].roots[r].p[0];
            if !speeds[i].roots[r].converged {
                continue;
            }
            if i == 0 {
                if unstable(&speeds[0].roots[r]) {
                    let s = &speeds[0];
                    let w = s.roots[r].p[1];
                    best = earlier(best, Onset { speed_m_s: s.speed_m_s, mach: s.mach, rpm: s.rpm, frequency_rad_s: w, frequency_hz: w / std::f64::consts::TAU, mode: r + 1, sigma_deg, at_range_start: true });
                    break;
                }
                continue;
            }
            // The last converged point before this one.
            let Some(j) = (0..i).rev().find(|&j| speeds[j].roots[r].converged) else { continue };
            let g0 = speeds[j].roots[r].p[0];
            if g0 <= 0.0 && unstable(&speeds[i].roots[r]) {
                let t = -g0 / (g1 - g0);
                let (a, b) = (&speeds[j], &speeds[i]);
                let lerp = |x: f64, y: f64| x + t * (y - x);
                let w = lerp(a.roots[r].p[1], b.roots[r].p[1]);
                best = earlier(
                    best,
                    Onset {
                        speed_m_s: lerp(a.speed_m_s, b.speed_m_s),
                        mach: lerp(a.mach, b.mach),
                        rpm: lerp(a.rpm, b.rpm),
                        frequency_rad_s: w,
                        frequency_hz: w / std::f64::consts::TAU,
                        mode: r + 1,
                        sigma_deg,
                        at_range_start: false,
                    },
                );
                break;
            }
        }
    }
    best
}

fn earlier(a: Option<Onset>, b: Onset) -> Option<Onset> {
    match a {
        Some(x) if x.speed_m_s <= b.speed_m_s => Some(x),
        _ => Some(b),
    }
}

/// One row of the tailoring map: the flutter-onset flight Mach number per interblade phase at one
/// fibre sweep (`None`: no flutter in the range for that σ).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TailoringRow {
    pub fiber_deg: f64,
    pub sigma_deg: Vec<f64>,
    pub onset_mach: Vec<Option<f64>>,
    /// Mode number of each onset.
    pub onset_mode: Vec<Option<usize>>,
}

/// A flutter problem set up once per case: the fibre-independent aerodynamics are tabulated at
/// construction; `solve(fiber_deg)` redoes only the structure and the p-k loop.
#[derive(Debug, Clone)]
pub struct FlutterSession {
    pub case: Case,
    pub db: AeroDatabase,
}

impl FlutterSession {
    /// Tabulate the aerodynamics of `case` for all σ = 2πn/B.
    pub fn new(case: &Case) -> Result<FlutterSession> {
        let sigmas = interblade_phases(case.blade.blades);
        let db = aero_database(case, default_settings(case), &sigmas)?;
        Ok(FlutterSession { case: case.clone(), db })
    }

    /// As `new` with explicit aerodynamic switches (an isolated airfoil needs only σ = 0).
    pub fn with_settings(case: &Case, settings: crate::aero::strip::AeroSettings) -> Result<FlutterSession> {
        let sigmas = if settings.isolated { vec![0.0] } else { interblade_phases(case.blade.blades) };
        Self::with_phases(case, settings, &sigmas)
    }

    /// As `new` with explicit switches and interblade phases σ [rad].
    pub fn with_phases(case: &Case, settings: crate::aero::strip::AeroSettings, sigmas: &[f64]) -> Result<FlutterSession> {
        if sigmas.is_empty() {
            return Err(Error::input("sigma", "at least one interblade phase is needed"));
        }
        let db = aero_database(case, settings, sigmas)?;
        Ok(FlutterSession { case: case.clone(), db })
    }

    /// A session from a finished database (see [`aero_table::AeroDatabaseBuilder`]).
    pub fn from_database(case: &Case, db: AeroDatabase) -> FlutterSession {
        FlutterSession { case: case.clone(), db }
    }

    /// Flutter solution at `fiber_deg` for all phases.
    pub fn solve(&self, fiber_deg: f64) -> Result<FlutterSolution> {
        let (labels, modal) = modal_line(&self.case, fiber_deg, &self.db)?;
        let all: Vec<usize> = (0..self.db.sigmas.len()).collect();
        pk_line(&labels, &modal, &self.db, &all, fiber_deg)
    }

    /// As `solve`, with Smith's theory solved at every trial frequency instead of interpolated
    /// (about 30× slower): the check on the tabulated aerodynamics.
    pub fn solve_exact(&self, fiber_deg: f64) -> Result<FlutterSolution> {
        let (labels, modal) = modal_line(&self.case, fiber_deg, &self.db)?;
        let all: Vec<usize> = (0..self.db.sigmas.len()).collect();
        pk_line_with(&labels, &modal, &self.db, &all, fiber_deg, AeroEvaluation::Exact)
    }

    /// Tailoring-map row at `fiber_deg` (one full solve); a front end calls it per fibre angle to
    /// build the map progressively.
    pub fn tailoring_row(&self, fiber_deg: f64) -> Result<TailoringRow> {
        let sol = self.solve(fiber_deg)?;
        Ok(TailoringRow {
            fiber_deg,
            sigma_deg: sol.phases.iter().map(|p| p.sigma_deg).collect(),
            onset_mach: sol.phases.iter().map(|p| p.onset.map(|o| o.mach)).collect(),
            onset_mode: sol.phases.iter().map(|p| p.onset.map(|o| o.mode)).collect(),
        })
    }

    /// The operating points of the line.
    pub fn points(&self) -> Vec<OperatingPoint> {
        self.db.points.iter().map(|p| p.point).collect()
    }
}
