//! The p-k solution along the operating line: for each interblade phase, the root of every mode
//! at every speed (`pk`), modes followed by their eigenvectors, then the crossings and unstable
//! bands of each mode on the continuous line (`onset`); the phases share the cores.

use super::aero_line::{AeroDatabase, AeroEvaluation};
use super::modal::ModalLine;
use super::onset::{LineSample, PhaseLine, ProbeCounts, RecordedAero};
use super::parallel::parallel_map;
use super::pk::{self, pk_root_seeded, PkSettings};
use super::solution::{self, phase_onset, Band, Completeness, FlutterSolution, NonUnique, PhaseSolution, Root, SolveStats, SpeedRoots};
use crate::error::{Error, Result};
use crate::problem::Problem;
use crate::structure::tracking::labels_nearest;
use nalgebra::DVector;
use num_complex::Complex64;

/// p-k over all speeds and the phases `sigma_indices` of the database ([`AeroEvaluation::Approximant`]).
pub fn pk_line(problem: &Problem, line: &ModalLine, db: &AeroDatabase, sigma_indices: &[usize], fiber_deg: f64) -> Result<FlutterSolution> {
    pk_line_with(problem, line, db, sigma_indices, fiber_deg, AeroEvaluation::Approximant)
}

/// As [`pk_line`] with a choice of aerodynamic evaluation.
pub fn pk_line_with(
    problem: &Problem,
    line: &ModalLine,
    db: &AeroDatabase,
    sigma_indices: &[usize],
    fiber_deg: f64,
    evaluation: AeroEvaluation,
) -> Result<FlutterSolution> {
    let solve = |k: usize| phase_grid(line, db, sigma_indices[k], evaluation).map(|g| phase_bands(problem, line, db, g));
    // The phases are independent: natively they share the cores.
    let results = parallel_map(sigma_indices.len(), &solve);
    let outputs = results.into_iter().collect::<Result<Vec<_>>>()?;
    Ok(solution_of(problem, line, db, fiber_deg, outputs))
}

/// The solution of the phases `outputs` (in any order: `assemble` sorts the bands, a merge the phases).
pub fn solution_of(problem: &Problem, line: &ModalLine, db: &AeroDatabase, fiber_deg: f64, outputs: Vec<PhaseOutput>) -> FlutterSolution {
    let mut phases = Vec::with_capacity(outputs.len());
    let mut bands = Vec::new();
    let mut warnings = Vec::new();
    let mut probes = 0;
    let mut probe_counts = ProbeCounts::default();
    let mut completeness = Completeness::default();
    let mut least: Option<solution::LeastDamping> = None;
    for out in outputs {
        if let Some((damping_ratio, mach, mode)) = out.least_damping {
            if least.as_ref().is_none_or(|l| damping_ratio < l.damping_ratio) {
                least = Some(solution::LeastDamping { damping_ratio, mach, mode, sigma_deg: out.phase.sigma_deg });
            }
        }
        phases.push(out.phase);
        bands.extend(out.bands);
        warnings.extend(out.warnings);
        probes += out.probes;
        probe_counts.add(&out.probe_counts);
        completeness.join(out.completeness);
    }
    let margin_shift = problem.settings.margin_damping - problem.settings.structural_damping;
    for b in &mut bands {
        b.marginal = b.least_damping_ratio + margin_shift > 0.0;
    }
    let (approximants, slots) = db.built();
    let mut sol = FlutterSolution::assemble(
        fiber_deg,
        line.labels.clone(),
        phases,
        bands,
        warnings,
        solution::validity(&line.points, db),
        SolveStats { probes, probe_counts, approximants, slots },
        completeness,
    );
    sol.model = solution::ModelChoices::of(problem);
    sol.no_fiber = !problem.fiber_applies();
    sol.least_damping = least;
    // A line cut at its last subsonic point says so first among the range warnings.
    if let Some(cut) = problem.line_cut() {
        sol.validity.warnings.insert(0, cut);
    }
    sol
}

/// The roots of one phase on the grid of the line, before its crossings and bands are located
/// ([`phase_bands`]): what the page draws first.
#[derive(Debug, Clone)]
pub struct PhaseGrid {
    phase: PhaseSolution,
    sigma_index: usize,
    /// samples[r][i]: the converged root of mode r at grid point i
    samples: Vec<Vec<Option<LineSample>>>,
    warnings: Vec<String>,
    /// The bands of the modes located so far ([`locate_next_mode`]), their probes, how many.
    bands: Vec<Band>,
    probes: usize,
    probe_counts: ProbeCounts,
    modes_located: usize,
    /// What the searches of the modes located so far could not determine.
    completeness: Completeness,
    /// The least damping ratio over every sample of the searches so far: (ζ, flight Mach, mode).
    least_damping: Option<(f64, f64, usize)>,
}

/// The p-k solution of one phase with its bands.
#[derive(Debug, Clone)]
pub struct PhaseOutput {
    phase: PhaseSolution,
    bands: Vec<Band>,
    warnings: Vec<String>,
    probes: usize,
    probe_counts: ProbeCounts,
    completeness: Completeness,
    least_damping: Option<(f64, f64, usize)>,
}

/// The grid roots `grids` as a solution whose crossings and bands are not located yet
/// (`onset_pending`; no onset, no bands): the curves a front end can draw while
/// [`phase_bands`] runs.
pub fn grid_solution(problem: &Problem, line: &ModalLine, db: &AeroDatabase, fiber_deg: f64, grids: &[PhaseGrid]) -> FlutterSolution {
    let outputs = grids
        .iter()
        .map(|g| PhaseOutput {
            phase: g.phase.clone(),
            bands: Vec::new(),
            warnings: g.warnings.clone(),
            probes: 0,
            probe_counts: ProbeCounts::default(),
            completeness: g.completeness.clone(),
            least_damping: None,
        })
        .collect();
    let mut sol = solution_of(problem, line, db, fiber_deg, outputs);
    sol.onset_pending = true;
    sol
}

/// p-k for every speed and mode at the phase `si` of the database (docs/method/flutter.md §1–2);
/// [`phase_bands`] then locates the crossings and bands of each mode on the continuous line.
pub fn phase_grid(line: &ModalLine, db: &AeroDatabase, si: usize, evaluation: AeroEvaluation) -> Result<PhaseGrid> {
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
    let mut refs: Vec<DVector<Complex64>> =
        (0..m).map(|r| DVector::from_fn(m, |i, _| Complex64::new(if i == r { 1.0 } else { 0.0 }, 0.0))).collect();
    let mut prev_omega: Vec<Option<[f64; 2]>> = vec![None; m];
    let mut prev_slope: Vec<Option<f64>> = vec![None; m];
    for (i, (mp, pa)) in line.points.iter().zip(&db.points).enumerate() {
        let recorded = RecordedAero::default();
        let aero = |w: f64| recorded.modal(pa.section_matrices(db, si, w, evaluation), &mp.rows, m);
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
            let mut root =
                pk_root_seeded(&mp.stiffness, &mp.damping, &aero, start, prev_slope[r], &refs[r], &settings).unwrap_or_else(|| {
                    warnings.push(format!(
                        "p-k eigen-solution failed (Schur iteration cap) for mode {} at σ = {sigma_deg:.1}°, {:.1} m/s",
                        r + 1,
                        pa.point.speed_m_s
                    ));
                    pk::PkRoot { p: Complex64::new(0.0, start), vector: refs[r].clone(), converged: false, iterations: 0, slope: None }
                });
            if let Some(e) = recorded.failure.take() {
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
            let last_sections: std::sync::Arc<[_]> = recorded.sections.take().into();
            let sample = root.converged.then(|| LineSample {
                point: pa.point,
                p: root.p,
                vector: root.vector.clone(),
                structural_omega: mp.omega[r],
                slope: root.slope,
                strips: strips.clone(),
                rows: mp.rows.clone(),
                sections: last_sections,
                scales: Default::default(),
            });
            let high_k_share = sample.as_ref().map_or(0.0, |s| s.high_k_share(crate::aero::cascade::HIGH_K));
            grid[r].push(sample);
            roots.push(Root {
                mode: r + 1,
                label: line.labels_at.get(i).and_then(|l| l.get(r)).unwrap_or(&labels[r]).clone(),
                p: [root.p.re, root.p.im],
                frequency_hz: crate::units::rad_s_to_hz(root.p.im),
                damping_ratio: crate::units::damping_ratio(root.p),
                converged: root.converged,
                iterations: root.iterations,
                high_k_share,
            });
        }
        speeds.push(SpeedRoots {
            speed_m_s: pa.point.speed_m_s,
            mach: pa.point.mach,
            rpm: pa.point.rpm,
            atmosphere: pa.point.atmosphere,
            roots,
        });
    }
    let roots = speeds.iter().map(|s| s.roots.len()).sum();
    let unconverged_roots = speeds.iter().flat_map(|s| &s.roots).filter(|r| !r.converged).count();
    let high_k_roots = speeds.iter().flat_map(|s| &s.roots).filter(|r| r.converged && r.high_k_share > solution::HIGH_K_SHARE).count();
    let phase = PhaseSolution { sigma_deg, nodal_diameter: si % blades.max(1), speeds, onset: None, incomplete: false };
    let completeness = Completeness { roots, unconverged_roots, high_k_roots, ..Default::default() };
    Ok(PhaseGrid {
        phase,
        sigma_index: si,
        samples: grid,
        warnings,
        bands: Vec::new(),
        probes: 0,
        probe_counts: ProbeCounts::default(),
        modes_located: 0,
        completeness,
        least_damping: None,
    })
}

/// The crossings and unstable bands of every mode of one phase's grid roots on the continuous
/// line (docs/method/flutter.md §3), and the phase's onset.
pub fn phase_bands(problem: &Problem, line: &ModalLine, db: &AeroDatabase, mut grid: PhaseGrid) -> PhaseOutput {
    while locate_next_mode(problem, line, db, &mut grid) {}
    grid.into_output()
}

/// Locate the crossings and bands of the next mode of `grid` (the modes in order, as
/// [`phase_bands`] does); false when every mode is located.
pub fn locate_next_mode(problem: &Problem, line: &ModalLine, db: &AeroDatabase, grid: &mut PhaseGrid) -> bool {
    let r = grid.modes_located;
    let Some(samples) = grid.samples.get(r) else { return false };
    let found = PhaseLine { problem, line, db, sigma_index: grid.sigma_index }.bands(r, samples);
    grid.probes += found.probes;
    grid.probe_counts.add(&found.counts);
    grid.warnings.extend(found.warnings);
    let sigma_deg = grid.phase.sigma_deg;
    grid.bands.extend(found.bands.into_iter().map(|b| Band {
        mode: r + 1,
        label: name_near(line, r, b.from.mach, db),
        sigma_deg,
        width_mach: b.to.mach - b.from.mach,
        from: b.from,
        to: b.to,
        peak_growth: b.peak_growth,
        least_damping_ratio: b.least_damping_ratio,
        marginal: false,
        non_unique: b.non_unique,
    }));
    let c = &mut grid.completeness;
    c.non_unique.extend(found.non_unique.iter().map(|&mach| NonUnique { mode: r + 1, sigma_deg, mach }));
    if let Some(why) = found.incomplete {
        c.incomplete.push(why);
        grid.phase.incomplete = true;
    }
    if let Some(m) = found.first_unknown_mach {
        c.first_unknown_mach = Some(c.first_unknown_mach.map_or(m, |x: f64| x.min(m)));
    }
    if let Some((zeta, mach)) = found.least_damping {
        if grid.least_damping.is_none_or(|(z, _, _)| zeta < z) {
            grid.least_damping = Some((zeta, mach, r + 1));
        }
    }
    grid.modes_located += 1;
    true
}

impl PhaseGrid {
    /// Whether the bands of every mode are located.
    pub fn located(&self) -> bool {
        self.modes_located >= self.samples.len()
    }

    /// The phase's solution with the bands located so far, and its onset.
    pub fn into_output(self) -> PhaseOutput {
        let PhaseGrid { mut phase, warnings, bands, probes, probe_counts, completeness, least_damping, .. } = self;
        phase.onset = phase_onset(&bands);
        PhaseOutput { phase, bands, warnings, probes, probe_counts, completeness, least_damping }
    }
}

/// The name of tracked mode `r` at the grid point nearest flight Mach `mach` (`ModalLine::labels_at`).
fn name_near(line: &ModalLine, r: usize, mach: f64, db: &AeroDatabase) -> String {
    labels_nearest(&line.labels, &line.labels_at, db.points.iter().map(|p| p.point.mach), mach)[r].clone()
}
