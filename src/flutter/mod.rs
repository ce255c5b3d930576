//! Flutter along the operating line (paper Eq. 20–25, Results; docs/method/flutter.md): at each
//! speed the modal system of Eq. (24) (`modal`), then the p-k method (`pk`) per mode for every
//! interblade phase σ = 2πn/B with the strip coefficients from the panel interpolant
//! (`aero_table`), modes tracked along the speed, and the crossings and unstable bands located on
//! the continuous line between the grid points (`onset`).

pub mod aero_table;
pub mod modal;
pub mod onset;
pub mod operating;
pub mod pk;
pub mod solution;

use crate::input::Case;
use crate::error::{Error, Result};
pub use aero_table::AeroEvaluation;
use aero_table::{aero_database, default_settings, interblade_phases, AeroDatabase};
pub use modal::{modal_line, ModalLine, ModalPoint};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use onset::{LineSample, PhaseLine};
use operating::OperatingPoint;
use pk::{pk_root_seeded, PkSettings};
pub use solution::{Band, BandEdge, FlutterSolution, LeastStable, Onset, PhaseSolution, Root, SolveStats, SpeedRoots, TailoringRow, Validity};

/// p-k over all speeds and the phases `sigma_indices` of the database ([`AeroEvaluation::Cached`]).
pub fn pk_line(case: &Case, line: &ModalLine, db: &AeroDatabase, sigma_indices: &[usize], fiber_deg: f64) -> Result<FlutterSolution> {
    pk_line_with(case, line, db, sigma_indices, fiber_deg, AeroEvaluation::Cached)
}

/// As [`pk_line`] with a choice of aerodynamic evaluation.
pub fn pk_line_with(case: &Case, line: &ModalLine, db: &AeroDatabase, sigma_indices: &[usize], fiber_deg: f64, evaluation: AeroEvaluation) -> Result<FlutterSolution> {
    let solve = |k: usize| solve_phase(case, line, db, sigma_indices[k], evaluation);
    // The phases are independent: natively they share the cores.
    let results = modal::parallel_map(sigma_indices.len(), &solve);
    let mut phases = Vec::with_capacity(results.len());
    let mut bands = Vec::new();
    let mut warnings = Vec::new();
    let mut probes = 0;
    for r in results {
        let out = r?;
        phases.push(out.phase);
        bands.extend(out.bands);
        warnings.extend(out.warnings);
        probes += out.probes;
    }
    let (panels, leaves) = db.evaluated();
    let mut sol = FlutterSolution::assemble(fiber_deg, line.labels.clone(), phases, bands, warnings, solution::validity(&line.points, db), SolveStats { probes, panels, leaves });
    sol.model = solution::ModelChoices::of(case);
    Ok(sol)
}

/// The p-k solution of one phase with its bands.
struct PhaseOutput {
    phase: PhaseSolution,
    bands: Vec<Band>,
    warnings: Vec<String>,
    probes: usize,
}

/// p-k for every speed and mode at the phase `si` of the database, then the crossings and bands
/// of each mode on the continuous line.
fn solve_phase(case: &Case, line: &ModalLine, db: &AeroDatabase, si: usize, evaluation: AeroEvaluation) -> Result<PhaseOutput> {
    let settings = PkSettings::default();
    let labels = &line.labels;
    let m = labels.len();
    let blades = db.sigmas.len();
    let mut warnings = Vec::new();
    let sigma = *db.sigmas.get(si).ok_or_else(|| Error::input("sigma", format!("phase index {si} out of range")))?;
    let sigma_deg = sigma.to_degrees();
    let mut speeds = Vec::with_capacity(line.points.len());
    // grid[r][i]: the converged root of mode r at grid point i
    let mut grid: Vec<Vec<Option<LineSample>>> = vec![Vec::with_capacity(line.points.len()); m];
    let mut refs: Vec<DVector<Complex64>> = (0..m).map(|r| DVector::from_fn(m, |i, _| Complex64::new(if i == r { 1.0 } else { 0.0 }, 0.0))).collect();
    let mut prev_omega: Vec<Option<[f64; 2]>> = vec![None; m];
    let mut prev_slope: Vec<Option<f64>> = vec![None; m];
    for (i, (mp, pa)) in line.points.iter().zip(&db.points).enumerate() {
        let failure = std::cell::RefCell::new(None);
        let aero = |w: f64| match pa.section_matrices(db, si, w, evaluation) {
            Ok(q) => mp.rows.modal_matrix(&q),
            Err(e) => {
                failure.replace(Some(e));
                DMatrix::zeros(m, m)
            }
        };
        let mut roots = Vec::with_capacity(m);
        let strips: std::sync::Arc<[crate::coupling::strip::Strip]> = pa.strips.clone().into();
        for r in 0..m {
            // Start from the ratio of aeroelastic to structural frequency, extrapolated along the
            // line from the two previous speeds, and with the previous speed's slope of the
            // fixed-point residual.
            let start = match prev_omega[r] {
                Some([w1, w2]) if i >= 2 && w2.is_finite() => {
                    let (a, b) = (w1 / line.points[i - 1].omega[r], w2 / line.points[i - 2].omega[r]);
                    (2.0 * a - b) * mp.omega[r]
                }
                Some([w1, _]) if i >= 1 => w1 / line.points[i - 1].omega[r] * mp.omega[r],
                _ => mp.omega[r],
            };
            let mut root = pk_root_seeded(&mp.stiffness, &mp.damping, &aero, start, prev_slope[r], &refs[r], &settings).unwrap_or_else(|| {
                warnings.push(format!(
                    "p-k eigen-solution failed (Schur iteration cap) for mode {} at σ = {sigma_deg:.1}°, {:.1} m/s",
                    r + 1,
                    pa.point.speed_m_s
                ));
                pk::PkRoot { p: Complex64::new(0.0, start), vector: refs[r].clone(), converged: false, iterations: 0, slope: None }
            });
            if let Some(e) = failure.take() {
                warnings.push(format!("mode {} at σ = {sigma_deg:.1}°, {:.1} m/s: aerodynamics failed: {e}", r + 1, pa.point.speed_m_s));
                root.converged = false;
            } else if !root.converged {
                warnings.push(format!(
                    "p-k root of mode {} did not converge in {} iterations at σ = {sigma_deg:.1}°, {:.1} m/s",
                    r + 1,
                    root.iterations,
                    pa.point.speed_m_s
                ));
            }
            refs[r] = root.vector.clone();
            // [this speed, the one before] for the extrapolation; reset after a failed root.
            prev_omega[r] = match (root.converged, prev_omega[r]) {
                (true, Some(w)) if i > 0 => Some([root.p.im, w[0]]),
                (true, _) => Some([root.p.im, f64::NAN]),
                _ => None,
            };
            prev_slope[r] = if root.converged { root.slope } else { None };
            grid[r].push(root.converged.then(|| LineSample { point: pa.point, p: root.p, vector: root.vector.clone(), slope: root.slope, strips: strips.clone(), rows: mp.rows.clone() }));
            roots.push(Root {
                mode: r + 1,
                label: labels[r].clone(),
                p: [root.p.re, root.p.im],
                frequency_hz: crate::units::rad_s_to_hz(root.p.im),
                damping_ratio: crate::units::damping_ratio(root.p),
                converged: root.converged,
                iterations: root.iterations,
            });
        }
        speeds.push(SpeedRoots { speed_m_s: pa.point.speed_m_s, mach: pa.point.mach, rpm: pa.point.rpm, atmosphere: pa.point.atmosphere, roots });
    }
    let probe_line = PhaseLine { case, line, db, sigma_index: si };
    let mut bands = Vec::new();
    let mut probes = 0;
    for (r, samples) in grid.iter().enumerate() {
        let found = probe_line.bands(r, samples);
        probes += found.probes;
        warnings.extend(found.warnings);
        bands.extend(found.bands.into_iter().map(|(from, to)| Band { mode: r + 1, label: labels[r].clone(), sigma_deg, from, to }));
    }
    let onset = onset::phase_onset(&bands);
    Ok(PhaseOutput { phase: PhaseSolution { sigma_deg, nodal_diameter: si % blades.max(1), speeds, onset }, bands, warnings, probes })
}

/// A flutter problem set up once per case: the fibre-independent aerodynamics (strips and the
/// coefficient panels, solved as they are wanted) are kept; `solve(fiber_deg)` redoes the
/// structure (warm-started from the previous solve's steady states) and the p-k loop, using
/// every panel solved so far and Smith's theory directly elsewhere.
#[derive(Debug)]
pub struct FlutterSession {
    pub case: Case,
    pub db: AeroDatabase,
    /// Steady states of the last solve's line (the next solve's Newton starts).
    last_line: std::sync::Mutex<Option<Vec<crate::structure::Equilibrium>>>,
}

impl Clone for FlutterSession {
    fn clone(&self) -> Self {
        FlutterSession { case: self.case.clone(), db: self.db.clone(), last_line: std::sync::Mutex::new(self.previous_line()) }
    }
}

impl FlutterSession {
    /// Set up the aerodynamics of `case` for all σ = 2πn/B.
    pub fn new(case: &Case) -> Result<FlutterSession> {
        let sigmas = interblade_phases(case.blade.blades);
        let db = aero_database(case, default_settings(case), &sigmas)?;
        Ok(FlutterSession { case: case.clone(), db, last_line: Default::default() })
    }

    /// As `new` with explicit aerodynamic switches (an isolated airfoil needs only σ = 0).
    pub fn with_settings(case: &Case, settings: crate::coupling::strip::AeroSettings) -> Result<FlutterSession> {
        let sigmas = if settings.isolated { vec![0.0] } else { interblade_phases(case.blade.blades) };
        Self::with_phases(case, settings, &sigmas)
    }

    /// As `new` with explicit switches and interblade phases σ [rad].
    pub fn with_phases(case: &Case, settings: crate::coupling::strip::AeroSettings, sigmas: &[f64]) -> Result<FlutterSession> {
        if sigmas.is_empty() {
            return Err(Error::input("sigma", "at least one interblade phase is needed"));
        }
        let db = aero_database(case, settings, sigmas)?;
        Ok(FlutterSession { case: case.clone(), db, last_line: Default::default() })
    }

    /// The session of `case` reusing this one's strips and solved panels when the aerodynamics do
    /// not depend on what changed (a new material, fibre angle or mode count: [`aero_table::aero_key`]);
    /// `None` when they do.
    pub fn reuse_for(&self, case: &Case) -> Option<FlutterSession> {
        (aero_table::aero_key(case) == aero_table::aero_key(&self.case)).then(|| FlutterSession { case: case.clone(), db: self.db.clone(), last_line: Default::default() })
    }

    /// Flutter solution at `fiber_deg` for all phases (solved panels where there are, Smith's
    /// theory directly elsewhere: see [`AeroEvaluation::Cached`]).
    pub fn solve(&self, fiber_deg: f64) -> Result<FlutterSolution> {
        self.solve_with(fiber_deg, AeroEvaluation::Cached)
    }

    /// As `solve`, with Smith's theory solved at every trial frequency instead of interpolated:
    /// the independent check on the interpolant.
    pub fn solve_exact(&self, fiber_deg: f64) -> Result<FlutterSolution> {
        self.solve_with(fiber_deg, AeroEvaluation::Exact)
    }

    /// Flutter solution at `fiber_deg` with the chosen aerodynamic evaluation.
    pub fn solve_with(&self, fiber_deg: f64, evaluation: AeroEvaluation) -> Result<FlutterSolution> {
        let all: Vec<usize> = (0..self.db.sigmas.len()).collect();
        self.solve_phases(fiber_deg, &all, evaluation)
    }

    /// The solution for the phase indices `phases` only (a front end that spreads the phases over
    /// several workers joins the parts with [`FlutterSolution::merge`]).
    pub fn solve_phases(&self, fiber_deg: f64, phases: &[usize], evaluation: AeroEvaluation) -> Result<FlutterSolution> {
        if let Some(&bad) = phases.iter().find(|&&i| i >= self.db.sigmas.len()) {
            return Err(Error::input("phases", format!("phase index {bad} out of range (0 … {})", self.db.sigmas.len() - 1)));
        }
        let line = self.modal_line(fiber_deg)?;
        pk_line_with(&self.case, &line, &self.db, phases, fiber_deg, evaluation)
    }

    /// The modal line at `fiber_deg`, warm-started from the previous one.
    pub fn modal_line(&self, fiber_deg: f64) -> Result<ModalLine> {
        let previous = self.previous_line();
        let line = modal::modal_line_from(&self.case, fiber_deg, &self.db, previous.as_deref())?;
        if let Ok(mut last) = self.last_line.lock() {
            *last = Some(line.equilibria());
        }
        Ok(line)
    }

    fn previous_line(&self) -> Option<Vec<crate::structure::Equilibrium>> {
        self.last_line.lock().ok().and_then(|l| l.clone())
    }

    /// Solve up to `limit` of the panels earlier solves wanted (the work to do when the user
    /// is idle: later solves near the same fibre angle then interpolate); returns how many are
    /// left.
    pub fn fill_wanted_panels(&self, limit: usize) -> usize {
        let wanted = self.db.wanted_panels();
        let n = wanted.len().min(limit);
        self.db.fill_panels(&wanted[..n]);
        wanted.len() - n
    }

    /// Tailoring-map row at `fiber_deg` (one full solve); a front end calls it per fibre angle to
    /// build the map progressively.
    pub fn tailoring_row(&self, fiber_deg: f64) -> Result<TailoringRow> {
        Ok(TailoringRow::of(&self.solve(fiber_deg)?))
    }

    /// The operating points of the line.
    pub fn points(&self) -> Vec<OperatingPoint> {
        self.db.points.iter().map(|p| p.point).collect()
    }
}
