//! A flutter problem set up once and solved at many fibre angles (the page's session).

use super::aero_line::{self, aero_database, default_settings, interblade_phases, AeroDatabase, AeroEvaluation, FrequencyRange, SlotKey};
use super::line::{grid_solution, locate_next_mode, phase_grid, pk_line_with, solution_of, PhaseGrid, PhaseOutput};
use super::mistuning::{mistuned_line, MistunedSolution, Mistuning, MistuningMethod};
use super::modal::{self, ModalLine};
use super::operating::OperatingPoint;
use super::parallel::parallel_map;
use super::solution::{FlutterSolution, Margins, RequiredDamping, TailoringRow, Verdict};
use crate::error::{Error, Result};
use crate::problem::Problem;

/// The required damping is verified at its estimate raised by this fraction and [`REQUIRED_DAMPING_FLOOR`]
/// (the estimate is a first-order V-g reading; the verification needs the line just free of flutter).
const REQUIRED_DAMPING_ALLOWANCE: f64 = 0.05;
const REQUIRED_DAMPING_FLOOR: f64 = 1e-4;
/// Verification solves at most.
const REQUIRED_DAMPING_SOLVES: usize = 4;
/// The least slope dζ_least/dζ_s the secant step takes (a root whose damping hardly follows the
/// structural damping would otherwise send the next solve far beyond the need).
const REQUIRED_DAMPING_SLOPE_MIN: f64 = 0.25;

/// A flutter problem set up once: the fibre-independent aerodynamics (strips and the
/// approximants of their coefficients, built when asked for) are kept; `solve(fiber_deg)` redoes
/// the structure (warm-started from the previous solve's steady states) and the p-k loop, using
/// the approximants built so far and Smith's theory directly elsewhere.
#[derive(Debug)]
pub struct FlutterSession {
    pub problem: Problem,
    pub db: AeroDatabase,
    /// The last modal line with its fibre angle and problem: its steady states start the next
    /// line's Newton solutions, and a front end that solves the phases of one fibre angle in turns
    /// (the page's map rows) gets it again instead of a new one (`problem` is public and may be
    /// edited, so it is part of the key).
    last: std::sync::Mutex<Option<LastLine>>,
}

#[derive(Debug, Clone)]
struct LastLine {
    fiber_deg: f64,
    problem: Problem,
    line: std::sync::Arc<ModalLine>,
}

impl Clone for FlutterSession {
    fn clone(&self) -> Self {
        FlutterSession { problem: self.problem.clone(), db: self.db.clone(), last: std::sync::Mutex::new(self.last_line()) }
    }
}

impl FlutterSession {
    /// Set up the aerodynamics of `problem` for all σ = 2πn/B.
    pub fn new(problem: &Problem) -> Result<FlutterSession> {
        let sigmas = interblade_phases(problem.blades);
        let db = aero_database(problem, default_settings(problem), &sigmas)?;
        Ok(FlutterSession { problem: problem.clone(), db, last: Default::default() })
    }

    /// As `new` with explicit aerodynamic switches (an isolated airfoil needs only σ = 0).
    pub fn with_settings(problem: &Problem, settings: crate::coupling::strip::AeroSettings) -> Result<FlutterSession> {
        let sigmas = if settings.isolated { vec![0.0] } else { interblade_phases(problem.blades) };
        Self::with_phases(problem, settings, &sigmas)
    }

    /// As `new` with explicit switches and interblade phases σ [rad].
    pub fn with_phases(problem: &Problem, settings: crate::coupling::strip::AeroSettings, sigmas: &[f64]) -> Result<FlutterSession> {
        if sigmas.is_empty() {
            return Err(Error::input("sigma", "at least one interblade phase is needed"));
        }
        let db = aero_database(problem, settings, sigmas)?;
        Ok(FlutterSession { problem: problem.clone(), db, last: Default::default() })
    }

    /// The session of `problem` reusing this one's strips and approximants when the aerodynamics
    /// do not depend on what changed (a new material, fibre angle or analysis setting:
    /// [`aero_line::aero_key`]); `None` when they do.
    pub fn reuse_for(&self, problem: &Problem) -> Option<FlutterSession> {
        (aero_line::aero_key(problem) == aero_line::aero_key(&self.problem)).then(|| FlutterSession {
            problem: problem.clone(),
            db: self.db.clone(),
            last: Default::default(),
        })
    }

    /// Flutter solution at `fiber_deg` for all phases (the approximants where built, Smith's
    /// theory directly elsewhere: see [`AeroEvaluation::Approximant`]).
    pub fn solve(&self, fiber_deg: f64) -> Result<FlutterSolution> {
        self.solve_with(fiber_deg, AeroEvaluation::Approximant)
    }

    /// As `solve`, with Smith's theory solved at every trial frequency: the independent check on
    /// the approximants.
    pub fn solve_exact(&self, fiber_deg: f64) -> Result<FlutterSolution> {
        self.solve_with(fiber_deg, AeroEvaluation::Exact)
    }

    /// The grid roots alone at `fiber_deg`, every phase, with Smith's theory solved at every
    /// trial frequency (docs/method/flutter.md §2): no probes, no crossings located (`onset`
    /// and `bands` empty, `onset_pending`). The reference a dense grid is checked against.
    pub fn grid_roots_exact(&self, fiber_deg: f64) -> Result<FlutterSolution> {
        let line = self.modal_line_at(fiber_deg)?;
        let grids = parallel_map(self.db.sigmas.len(), &|k| phase_grid(&line, &self.db, k, AeroEvaluation::Exact));
        let grids = grids.into_iter().collect::<Result<Vec<_>>>()?;
        Ok(grid_solution(&self.problem, &line, &self.db, fiber_deg, &grids))
    }

    /// Flutter solution at `fiber_deg` with the chosen aerodynamic evaluation.
    pub fn solve_with(&self, fiber_deg: f64, evaluation: AeroEvaluation) -> Result<FlutterSolution> {
        let all: Vec<usize> = (0..self.db.sigmas.len()).collect();
        self.solve_phases(fiber_deg, &all, evaluation)
    }

    /// The solution for the phase indices `phases` only (a front end that spreads the phases over
    /// several workers joins the parts with [`FlutterSolution::merge`]).
    pub fn solve_phases(&self, fiber_deg: f64, phases: &[usize], evaluation: AeroEvaluation) -> Result<FlutterSolution> {
        self.check_phases(phases)?;
        if evaluation == AeroEvaluation::Build {
            self.frequency_range()?; // the approximants' k ranges
        }
        let line = self.modal_line_at(fiber_deg)?;
        pk_line_with(&self.problem, &line, &self.db, phases, fiber_deg, evaluation)
    }

    /// Refuse a phase index beyond the session's interblade phases.
    fn check_phases(&self, phases: &[usize]) -> Result<()> {
        match phases.iter().find(|&&i| i >= self.db.sigmas.len()) {
            Some(&bad) => Err(Error::input("phases", format!("phase index {bad} out of range (0 … {})", self.db.sigmas.len() - 1))),
            None => Ok(()),
        }
    }

    /// As [`FlutterSession::solve`], with the solution's margins ([`Margins`]): the onset with the
    /// structural damping at the margin level, the speed margins, and the structural damping the
    /// line needs, each from a solve on the same structure with the damping changed.
    pub fn solve_with_margins(&self, fiber_deg: f64, evaluation: AeroEvaluation) -> Result<FlutterSolution> {
        let mut sol = self.solve_with(fiber_deg, evaluation)?;
        sol.margins = Some(self.margins(fiber_deg, &sol, evaluation)?);
        Ok(sol)
    }

    /// The margins of `sol`, the solution at `fiber_deg` with the case's damping (docs/method/flutter.md §4).
    pub fn margins(&self, fiber_deg: f64, sol: &FlutterSolution, evaluation: AeroEvaluation) -> Result<Margins> {
        let own = self.problem.settings.structural_damping;
        let margin = self.problem.settings.margin_damping;
        let at_margin = if margin == own { sol.clone() } else { self.solve_at_damping(fiber_deg, margin, evaluation)? };
        let top_speed_m_s = self.db.points.last().map_or(0.0, |p| p.point.speed_m_s);
        let speed_margin = |s: &FlutterSolution| s.onset.map(|o| o.speed_m_s / top_speed_m_s - 1.0);
        let required_damping = self.required_damping_given(fiber_deg, sol, Some(&at_margin), evaluation)?;
        Ok(Margins {
            damping_ratio: margin,
            g: 2.0 * margin,
            verdict: at_margin.verdict,
            onset: at_margin.onset,
            top_speed_m_s,
            speed_margin: speed_margin(sol),
            speed_margin_at_margin_damping: speed_margin(&at_margin),
            required_damping,
        })
    }

    /// The structural damping that makes the line of `sol` (the solution at `fiber_deg` with the
    /// case's damping) free of flutter: the V-g estimate, verified by solves at raised damping
    /// (docs/method/flutter.md §4).
    pub fn required_damping(&self, fiber_deg: f64, sol: &FlutterSolution, evaluation: AeroEvaluation) -> Result<RequiredDamping> {
        self.required_damping_given(fiber_deg, sol, None, evaluation)
    }

    /// As `required_damping`, with the solution at the margin level if there is one (not solved again).
    fn required_damping_given(
        &self,
        fiber_deg: f64,
        sol: &FlutterSolution,
        at_margin: Option<&FlutterSolution>,
        evaluation: AeroEvaluation,
    ) -> Result<RequiredDamping> {
        let own = self.problem.settings.structural_damping;
        let margin = self.problem.settings.margin_damping;
        let estimate = sol.required_damping_estimate().unwrap_or(0.0);
        let mut required = RequiredDamping { estimate, damping_ratio: None, g: None, solves: 0 };
        let mut zeta = estimate * (1.0 + REQUIRED_DAMPING_ALLOWANCE) + REQUIRED_DAMPING_FLOOR;
        // (ζ_s, ζ_least) of the last solve: the secant through two of them predicts where ζ_least = 0.
        let mut last = (own, sol.least_damping.map_or(0.0, |l| l.damping_ratio));
        for _ in 0..REQUIRED_DAMPING_SOLVES {
            let check = match at_margin {
                Some(m) if zeta == margin => m.clone(),
                _ => self.solve_at_damping(fiber_deg, zeta, evaluation)?,
            };
            required.solves += 1;
            match check.verdict {
                Verdict::NoFlutter => {
                    required.damping_ratio = Some(zeta);
                    required.g = Some(2.0 * zeta);
                    break;
                }
                Verdict::Flutter | Verdict::FlutterPossiblyEarlier => {
                    let least = check.least_damping.map_or(0.0, |l| l.damping_ratio);
                    let short = (-least).max(0.0);
                    let slope = ((least - last.1) / (zeta - last.0)).clamp(REQUIRED_DAMPING_SLOPE_MIN, 1.0);
                    last = (zeta, least);
                    zeta = (zeta + short / slope) * (1.0 + REQUIRED_DAMPING_ALLOWANCE) + REQUIRED_DAMPING_FLOOR;
                }
                // No flutter found, but not every root converged: any damping above the need
                // verifies it, so a slightly higher one is tried.
                Verdict::Incomplete => zeta = zeta * (1.0 + REQUIRED_DAMPING_ALLOWANCE) + REQUIRED_DAMPING_FLOOR,
                Verdict::Pending => break,
            }
        }
        Ok(required)
    }

    /// A solve at `fiber_deg` with every mode's structural damping ratio `zeta` instead of the
    /// case's, on the same structure (`ModalLine::with_structural_damping`).
    fn solve_at_damping(&self, fiber_deg: f64, zeta: f64, evaluation: AeroEvaluation) -> Result<FlutterSolution> {
        let all: Vec<usize> = (0..self.db.sigmas.len()).collect();
        self.solve_phases_at_damping(fiber_deg, &all, zeta, evaluation)
    }

    /// As [`FlutterSession::solve_phases`] with every mode's structural damping ratio `zeta`
    /// instead of the case's, on the same structure: the page's workers solve the onset at the
    /// margin level this way, a phase at a time (docs/method/flutter.md §4).
    pub fn solve_phases_at_damping(
        &self,
        fiber_deg: f64,
        phases: &[usize],
        zeta: f64,
        evaluation: AeroEvaluation,
    ) -> Result<FlutterSolution> {
        self.check_phases(phases)?;
        crate::error::require_finite("structural damping", zeta)?;
        let line = self.modal_line_at(fiber_deg)?;
        let mut problem = self.problem.clone();
        problem.settings.structural_damping = zeta;
        let shifted = line.with_structural_damping(self.problem.settings.structural_damping, zeta);
        pk_line_with(&problem, &shifted, &self.db, phases, fiber_deg, evaluation)
    }

    /// The mistuned solve of the line at `fiber_deg` with the pattern `mistuning`
    /// (docs/method/mistuning.md): pairs (σ_r, σ_r + π) for a pattern of period two unless
    /// `method` is [`MistuningMethod::Full`], the full B·m problem otherwise. Needs every
    /// interblade phase in the session.
    pub fn solve_mistuned(
        &self,
        fiber_deg: f64,
        mistuning: &Mistuning,
        method: MistuningMethod,
        evaluation: AeroEvaluation,
    ) -> Result<MistunedSolution> {
        if mistuning.blades() != self.problem.blades {
            return Err(Error::input(
                "blade.mistuning",
                format!("the pattern has {} blades, the rotor {}", mistuning.blades(), self.problem.blades),
            ));
        }
        if evaluation == AeroEvaluation::Build {
            self.frequency_range()?;
        }
        let line = self.modal_line_at(fiber_deg)?;
        mistuned_line(&line, &self.db, mistuning, method, evaluation, fiber_deg)
    }

    /// As [`FlutterSession::solve_with_margins`] (or `solve_with` without margins), with the
    /// mistuned solve of the case's `blade.mistuning` in [`FlutterSolution::mistuning`].
    pub fn solve_case(&self, fiber_deg: f64, evaluation: AeroEvaluation, margins: bool) -> Result<FlutterSolution> {
        let mut sol = if margins { self.solve_with_margins(fiber_deg, evaluation)? } else { self.solve_with(fiber_deg, evaluation)? };
        if let Some(m) = &self.problem.mistuning {
            sol.mistuning = Some(self.solve_mistuned(fiber_deg, m, MistuningMethod::Auto, evaluation)?);
        }
        Ok(sol)
    }

    /// A solve of `fiber_deg` in stages ([`StagedSolve`]), its structure built now.
    pub fn staged(&self, fiber_deg: f64) -> Result<StagedSolve> {
        Ok(StagedSolve { fiber_deg, line: self.modal_line_at(fiber_deg)?, grids: Vec::new(), located: Vec::new() })
    }

    /// The modal line at `fiber_deg`: the last one when it is of the same angle and problem, else `modal_line`.
    fn modal_line_at(&self, fiber_deg: f64) -> Result<std::sync::Arc<ModalLine>> {
        match self.last_line() {
            Some(last) if last.fiber_deg.to_bits() == fiber_deg.to_bits() && last.problem == self.problem => Ok(last.line),
            _ => self.modal_line(fiber_deg),
        }
    }

    /// The modal line at `fiber_deg`, warm-started from the previous one's steady states.
    pub fn modal_line(&self, fiber_deg: f64) -> Result<std::sync::Arc<ModalLine>> {
        let previous = self.last_line().map(|l| l.line.equilibria());
        let line = std::sync::Arc::new(modal::modal_line_from(&self.problem, fiber_deg, &self.db, previous.as_deref())?);
        if let Ok(mut last) = self.last.lock() {
            *last = Some(LastLine { fiber_deg, problem: self.problem.clone(), line: line.clone() });
        }
        Ok(line)
    }

    fn last_line(&self) -> Option<LastLine> {
        self.last.lock().ok().and_then(|l| l.clone())
    }

    /// The frequency range of the approximants, computed on first use (`modal::frequency_range`).
    pub fn frequency_range(&self) -> Result<FrequencyRange> {
        if let Some(r) = self.db.frequency_range() {
            return Ok(r);
        }
        let r = modal::frequency_range(&self.problem, &self.db)?;
        self.db.set_frequency_range(r);
        Ok(r)
    }

    /// Build the approximants of the slots `keys` (every slot: [`AeroDatabase::slots`]) that are
    /// still empty, natively on all cores; later solves evaluate them instead of Smith's theory.
    pub fn build_approximants(&self, keys: &[SlotKey]) -> Result<()> {
        self.frequency_range()?;
        self.db.build_approximants(keys)
    }

    /// Build every approximant of the line.
    pub fn build_all_approximants(&self) -> Result<()> {
        self.build_approximants(&self.db.slots())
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

/// A solve at one fibre angle in stages, for a front end that draws the curves before the onset
/// is located and takes other work between the stages (the page's workers): the grid roots phase
/// by phase (`solve_grid`), the curves of those (`curves`: an `onset_pending` solution), then the
/// crossings and bands mode by mode (`locate_next`) and the solution (`solution`). The stages
/// are those of [`FlutterSession::solve_phases`], on the same structure, so the solution is the
/// same, bit for bit, with [`AeroEvaluation::Approximant`].
#[derive(Debug)]
pub struct StagedSolve {
    pub fiber_deg: f64,
    line: std::sync::Arc<ModalLine>,
    grids: Vec<PhaseGrid>,
    located: Vec<PhaseOutput>,
}

impl StagedSolve {
    /// The grid roots of phase index `phase` (each phase once).
    pub fn solve_grid(&mut self, session: &FlutterSession, phase: usize) -> Result<()> {
        if phase >= session.db.sigmas.len() {
            return Err(Error::input("phase", format!("phase index {phase} out of range (0 … {})", session.db.sigmas.len() - 1)));
        }
        let grid = phase_grid(&self.line, &session.db, phase, AeroEvaluation::Approximant)?;
        self.grids.push(grid);
        Ok(())
    }

    /// The grid roots of the phases not located yet, as a solution with its onset pending (called
    /// after the grids and before `locate_next`, it has every phase).
    pub fn curves(&self, session: &FlutterSession) -> Option<FlutterSolution> {
        (!self.grids.is_empty()).then(|| grid_solution(&session.problem, &self.line, &session.db, self.fiber_deg, &self.grids))
    }

    /// Locate the crossings and bands of the next mode of the first phase whose grid is solved (a
    /// mode per call keeps a front end's turns short); false when none is left.
    pub fn locate_next(&mut self, session: &FlutterSession) -> bool {
        let Some(grid) = self.grids.first_mut() else { return false };
        locate_next_mode(&session.problem, &self.line, &session.db, grid);
        if grid.located() {
            let grid = self.grids.remove(0);
            self.located.push(grid.into_output());
        }
        true
    }

    /// The solution of the phases solved (their bands located now where they are not yet).
    pub fn solution(mut self, session: &FlutterSession) -> Option<FlutterSolution> {
        while self.locate_next(session) {}
        (!self.located.is_empty()).then(|| solution_of(&session.problem, &self.line, &session.db, self.fiber_deg, self.located))
    }
}
