//! The result types of the flutter solution (what the CLI prints and the page plots), and the
//! validity check of the model along the line.

use super::aero_line::AeroDatabase;
use super::modal::ModalPoint;
use crate::atmosphere::Atmosphere;
use crate::coupling::pitch::PitchModel;
use crate::structure::tracking::labels_nearest;
use serde::{Deserialize, Serialize};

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
    /// The share of the root's aerodynamic forces (Σ_j of the strips' shifts of p,
    /// `onset::LineSample::strip_scale`) from strips whose local reduced frequency k = ωc/(2W) is
    /// above [`crate::aero::cascade::HIGH_K`], where Smith's theory is not converged in its
    /// collocation count (README "Limitations"): above [`HIGH_K_SHARE`] the root's aerodynamic
    /// damping is not reliable.
    #[serde(default)]
    pub high_k_share: f64,
}

/// All modes at one speed for one σ.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SpeedRoots {
    pub speed_m_s: f64,
    pub mach: f64,
    pub rpm: f64,
    /// Static air at this point.
    #[serde(default)]
    pub atmosphere: Atmosphere,
    pub roots: Vec<Root>,
}

/// The flutter onset: the first zero crossing (− to +) of Re p along the continuous operating
/// line, found by root-finding between the grid points (`onset`, docs/method/flutter.md).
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

/// One end of an unstable band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandEdge {
    pub mach: f64,
    pub speed_m_s: f64,
    pub rpm: f64,
    pub frequency_hz: f64,
    /// True where the band reaches the end of the line (the edge is the line's first or last point,
    /// not a crossing).
    pub at_line_end: bool,
}

/// A stretch of the operating line on which one mode at one σ is unstable (Re p > 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// 1-based tracked mode number and its label.
    pub mode: usize,
    pub label: String,
    pub sigma_deg: f64,
    pub from: BandEdge,
    pub to: BandEdge,
    /// Largest growth rate Re p [1/s] over the band's samples (grid roots and probes).
    #[serde(default)]
    pub peak_growth: f64,
    /// Least damping ratio ζ = −Re p/|p| over those samples (negative in a band); g = 2ζ in the
    /// V-g convention.
    #[serde(default)]
    pub least_damping_ratio: f64,
    /// Width of the band in flight Mach.
    #[serde(default)]
    pub width_mach: f64,
    /// Removed by the margin damping: ζ_least + (ζ_margin − ζ_s) > 0, the structural damping
    /// raised to the margin level shifts the damping ratio by about ζ_margin − ζ_s (docs/method/flutter.md §4).
    #[serde(default)]
    pub marginal: bool,
    /// Several p-k fixed points of the mode coexist in the band or at its edges (next to an
    /// acoustic cut-on); the band is that of the least stable one.
    #[serde(default)]
    pub non_unique: bool,
}

/// Where several p-k fixed points of one mode coexist at one flight Mach (the least stable decides).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NonUnique {
    pub mode: usize,
    pub sigma_deg: f64,
    pub mach: f64,
}

/// What a solution could not determine. A solution is complete when every grid root converged and
/// every search along the line covered the whole line.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Completeness {
    /// Grid roots (all modes and σ) and how many of them did not converge.
    pub roots: usize,
    pub unconverged_roots: usize,
    /// Converged roots with more than [`HIGH_K_SHARE`] of their aerodynamic forces from strips
    /// above `aero::cascade::HIGH_K` ([`Root::high_k_share`]): kept, their aerodynamic damping
    /// not reliable.
    #[serde(default)]
    pub high_k_roots: usize,
    /// The lowest flight Mach at which the search of some mode and σ found no converged root, if any.
    pub first_unknown_mach: Option<f64>,
    /// Searches (mode, σ) that could not cover the whole line, and why.
    pub incomplete: Vec<String>,
    /// Where several fixed points coexist.
    pub non_unique: Vec<NonUnique>,
}

/// A root with more than this share of its aerodynamic forces from strips past
/// `aero::cascade::HIGH_K` is counted in [`Completeness::high_k_roots`].
pub const HIGH_K_SHARE: f64 = 0.1;

/// The verdict of a solution, as every front end states it first.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// An onset, and the line below it fully resolved.
    Flutter,
    /// An onset, but below it some roots did not converge or a search stopped short: flutter may
    /// begin earlier.
    FlutterPossiblyEarlier,
    /// No flutter up to the line's top, every root converged and the whole line resolved.
    NoFlutter,
    /// No onset found, but the solution is incomplete: not a "no flutter".
    Incomplete,
    /// Only the grid roots so far: the bands are being located.
    #[default]
    Pending,
}

/// Everything for one interblade phase.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PhaseSolution {
    pub sigma_deg: f64,
    /// Nodal diameter n of σ = 2πn/B.
    pub nodal_diameter: usize,
    pub speeds: Vec<SpeedRoots>,
    pub onset: Option<Onset>,
    /// A search of this phase could not cover the whole line (its `None` onset is not a "no flutter").
    #[serde(default)]
    pub incomplete: bool,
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

/// Work done for one solution (what the benchmarks report).
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct SolveStats {
    /// Operating points solved between the grid points to locate crossings and bands.
    pub probes: usize,
    /// The probes by purpose (docs/method/flutter.md §3).
    #[serde(default)]
    pub probe_counts: super::onset::ProbeCounts,
    /// Approximant slots of the line filled when the solve ran (`aero_line`), of how many: with
    /// every slot filled the grid roots need no exact coefficient set.
    #[serde(default)]
    pub approximants: usize,
    #[serde(default)]
    pub slots: usize,
}

/// The full flutter solution at one fibre sweep.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FlutterSolution {
    pub fiber_deg: f64,
    /// Name of each tracked mode at the line's first point.
    pub labels: Vec<String>,
    /// `labels_at[i][r]`: the name of tracked mode r at speed i, its own label there (each root's
    /// `label`); the flutter figures name a curve as at the line's top, where its end label is
    /// (`labels_near_speed`).
    #[serde(default)]
    pub labels_at: Vec<Vec<String>>,
    pub phases: Vec<PhaseSolution>,
    pub least_stable: Vec<LeastStable>,
    /// Lowest-speed onset over all σ and modes, or `None`: no flutter in the range.
    pub onset: Option<Onset>,
    /// Every unstable band on the line (all σ and modes), by starting Mach.
    #[serde(default)]
    pub bands: Vec<Band>,
    /// p-k roots that did not converge (reported, not hidden), and refinement notes.
    pub warnings: Vec<String>,
    /// The model's validity range along this line.
    pub validity: Validity,
    #[serde(default)]
    pub stats: SolveStats,
    /// Static air at the line's top (last) point.
    #[serde(default)]
    pub atmosphere: Atmosphere,
    /// The modelling choices in force.
    #[serde(default)]
    pub model: ModelChoices,
    /// True when the blade gives its section properties directly (no material: the Goland wing),
    /// so that `fiber_deg` names nothing and the figures do not state it.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub no_fiber: bool,
    /// True for the grid roots alone, drawn while the crossings and bands are located: `onset`
    /// and `bands` are empty then, not "no flutter" (`flutter::line::grid_solution`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub onset_pending: bool,
    /// What the solution could not determine.
    #[serde(default)]
    pub completeness: Completeness,
    /// The verdict: flutter, no flutter, or why neither can be said.
    #[serde(default)]
    pub verdict: Verdict,
    /// The least damping ratio over every sample of the searches (grid roots and probes).
    #[serde(default)]
    pub least_damping: Option<LeastDamping>,
    /// The margins against the usual requirements, when solved ([`crate::FlutterSession::solve_with_margins`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub margins: Option<Margins>,
    /// The mistuned solve of the same line when the case has `blade.mistuning` (the fields above
    /// are then the tuned rotor's, for comparison; docs/method/mistuning.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mistuning: Option<super::mistuning::MistunedSolution>,
}

/// A solution's margins against the usual requirements (MIL-A-8870C: structural damping g = 0.03
/// assumed, a flutter speed 15 % above the limit speed; docs/method/flutter.md §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Margins {
    /// The margin level: damping ratio ζ_m (`analysis.margin_damping`) and g_m = 2ζ_m.
    pub damping_ratio: f64,
    pub g: f64,
    /// The verdict and onset with every mode's structural damping at the margin level (a solve of
    /// its own, on the same structure).
    pub verdict: Verdict,
    pub onset: Option<Onset>,
    /// The line's top flight speed [m/s], which the speed margins refer to.
    pub top_speed_m_s: f64,
    /// (V_f − V_top)/V_top of the onset at the case's damping, and at the margin level (negative:
    /// flutter inside the operating range; `None`: no onset on the line, the margin is then at
    /// least 0 and extending `operating.mach_max` tells how much more).
    pub speed_margin: Option<f64>,
    pub speed_margin_at_margin_damping: Option<f64>,
    /// The structural damping that makes the whole line free of flutter.
    pub required_damping: RequiredDamping,
}

/// The structural damping ratio every mode needs for the line to be free of flutter (the classical
/// V-g reading): estimated as ζ_s − ζ_least from the least damping ratio along the line, then
/// verified by solves at that damping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RequiredDamping {
    /// ζ_s − ζ_least, at least 0.
    pub estimate: f64,
    /// A damping ratio at which a solve found no flutter on the whole, completely solved line (and
    /// g = 2ζ); `None` when no verified value was found within the solves spent.
    pub damping_ratio: Option<f64>,
    pub g: Option<f64>,
    /// Solves spent on the verification.
    pub solves: usize,
}

/// The least damping ratio found along the line, where and of which root.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LeastDamping {
    /// ζ = −Re p/|p|, structural damping included.
    pub damping_ratio: f64,
    pub mach: f64,
    pub mode: usize,
    pub sigma_deg: f64,
}

/// The modelling choices a solution was computed with (named in every read-out).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelChoices {
    /// `analysis.aero_pitch`.
    pub aero_pitch: PitchModel,
    /// The air model in words ("ISA at 10668 m, ρ = …").
    pub air: String,
    /// `analysis.tip_loss`: Prandtl's factor on the unsteady loads.
    #[serde(default)]
    pub tip_loss: bool,
    /// `analysis.structural_damping` ζ_s and `analysis.margin_damping` ζ_m.
    #[serde(default)]
    pub structural_damping: f64,
    #[serde(default)]
    pub margin_damping: f64,
    /// `analysis.collocation_points` (below `aero::cascade::HIGH_K`).
    #[serde(default)]
    pub collocation_points: usize,
}

impl ModelChoices {
    pub fn of(problem: &crate::problem::Problem) -> ModelChoices {
        let s = &problem.settings;
        ModelChoices {
            aero_pitch: s.aero_pitch,
            air: problem.air.describe(),
            tip_loss: s.tip_loss,
            structural_damping: s.structural_damping,
            margin_damping: s.margin_damping,
            collocation_points: s.collocation_points,
        }
    }
}

impl FlutterSolution {
    /// The solution from its phases and bands: bands by starting Mach, the least stable σ per
    /// speed, the onset as the first band start.
    #[allow(clippy::too_many_arguments)]
    pub fn assemble(
        fiber_deg: f64,
        labels: Vec<String>,
        phases: Vec<PhaseSolution>,
        mut bands: Vec<Band>,
        warnings: Vec<String>,
        validity: Validity,
        stats: SolveStats,
        completeness: Completeness,
    ) -> FlutterSolution {
        bands.sort_by(|a, b| a.from.mach.total_cmp(&b.from.mach).then(a.sigma_deg.total_cmp(&b.sigma_deg)));
        let speeds = phases.first().map_or(0, |p| p.speeds.len());
        let least_stable = (0..speeds)
            .map(|i| {
                let mut best =
                    LeastStable { speed_m_s: phases[0].speeds[i].speed_m_s, sigma_deg: 0.0, mode: 1, real_part: f64::NEG_INFINITY };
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
        let onset = phase_onset(&bands);
        let atmosphere = phases.first().and_then(|p| p.speeds.last()).map(|s| s.atmosphere).unwrap_or_default();
        let labels_at = (0..speeds)
            .map(|i| {
                (0..labels.len()).map(|r| phases[0].speeds[i].roots.get(r).map_or_else(|| labels[r].clone(), |x| x.label.clone())).collect()
            })
            .collect();
        let mut sol = FlutterSolution {
            fiber_deg,
            labels,
            labels_at,
            phases,
            least_stable,
            onset,
            bands,
            warnings,
            validity,
            stats,
            atmosphere,
            model: ModelChoices::default(),
            no_fiber: false,
            onset_pending: false,
            completeness,
            verdict: Verdict::Pending,
            least_damping: None,
            margins: None,
            mistuning: None,
        };
        sol.verdict = sol.judge();
        sol
    }

    /// The verdict of the bands and the completeness ([`Verdict`]).
    pub fn judge(&self) -> Verdict {
        if self.onset_pending {
            return Verdict::Pending;
        }
        let c = &self.completeness;
        let search_short = !c.incomplete.is_empty();
        match self.onset {
            Some(o) => {
                let below = c.first_unknown_mach.is_some_and(|m| m < o.mach);
                // A search stopped short may have missed an earlier band anywhere on its line.
                if below || search_short {
                    Verdict::FlutterPossiblyEarlier
                } else {
                    Verdict::Flutter
                }
            }
            None if search_short || c.unconverged_roots > 0 || c.first_unknown_mach.is_some() => Verdict::Incomplete,
            None => Verdict::NoFlutter,
        }
    }

    /// Join solutions of the same line and fibre angle computed for disjoint sets of phases
    /// (phases in ascending σ).
    pub fn merge(parts: Vec<FlutterSolution>) -> Option<FlutterSolution> {
        let first = parts.first()?.clone();
        let (mut phases, mut bands, mut warnings) = (Vec::new(), Vec::new(), Vec::new());
        let mut stats = SolveStats::default();
        let mut completeness = Completeness::default();
        let onset_pending = parts.iter().any(|p| p.onset_pending);
        let least = parts.iter().filter_map(|p| p.least_damping).min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio));
        for p in parts {
            phases.extend(p.phases);
            bands.extend(p.bands);
            warnings.extend(p.warnings);
            stats.probes += p.stats.probes;
            stats.probe_counts.add(&p.stats.probe_counts);
            stats.approximants = stats.approximants.max(p.stats.approximants);
            stats.slots = stats.slots.max(p.stats.slots);
            completeness.join(p.completeness);
        }
        phases.sort_by(|a, b| a.sigma_deg.total_cmp(&b.sigma_deg));
        let mut sol =
            FlutterSolution::assemble(first.fiber_deg, first.labels, phases, bands, warnings, first.validity, stats, completeness);
        sol.model = first.model;
        sol.no_fiber = first.no_fiber;
        sol.onset_pending = onset_pending;
        sol.least_damping = least;
        sol.verdict = sol.judge();
        Some(sol)
    }
}

impl Completeness {
    /// Add the completeness of another set of phases.
    pub fn join(&mut self, other: Completeness) {
        self.roots += other.roots;
        self.unconverged_roots += other.unconverged_roots;
        self.high_k_roots += other.high_k_roots;
        self.first_unknown_mach = match (self.first_unknown_mach, other.first_unknown_mach) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        self.incomplete.extend(other.incomplete);
        self.non_unique.extend(other.non_unique);
        self.non_unique.sort_by(|a, b| a.mach.total_cmp(&b.mach).then(a.sigma_deg.total_cmp(&b.sigma_deg)).then(a.mode.cmp(&b.mode)));
    }
}

impl FlutterSolution {
    /// The V-g estimate of the structural damping ratio every mode needs for the line to be free
    /// of flutter, max(0, ζ_s − ζ_least) (docs/method/flutter.md §4); `None` without a sample.
    pub fn required_damping_estimate(&self) -> Option<f64> {
        self.least_damping.map(|l| (self.model.structural_damping - l.damping_ratio).max(0.0))
    }

    /// The names of the tracked modes at speed index `i` (`labels`, the first point's, where
    /// `labels_at` has no entry of that length).
    pub fn labels_near_speed(&self, i: usize) -> Vec<String> {
        self.labels_at.get(i).filter(|l| l.len() == self.labels.len()).cloned().unwrap_or_else(|| self.labels.clone())
    }

    /// The names of the tracked modes as the flutter figures and the page name their curves: as the
    /// modes are at the line's top, where the curves' end labels are, whatever point is marked.
    pub fn curve_names(&self) -> Vec<String> {
        self.labels_near_speed(self.labels_at.len().saturating_sub(1))
    }

    /// The name of tracked mode `mode` (1-based, as `Onset::mode`) at the speed nearest flight
    /// Mach `mach`: what an onset or a band at that Mach is called.
    pub fn label_near_mach(&self, mode: usize, mach: f64) -> String {
        let machs = self.phases.first().into_iter().flat_map(|p| p.speeds.iter().map(|s| s.mach));
        labels_nearest(&self.labels, &self.labels_at, machs, mach).get(mode.saturating_sub(1)).cloned().unwrap_or_default()
    }
}

impl TailoringRow {
    /// The row of a solution.
    pub fn of(sol: &FlutterSolution) -> TailoringRow {
        TailoringRow {
            fiber_deg: sol.fiber_deg,
            sigma_deg: sol.phases.iter().map(|p| p.sigma_deg).collect(),
            onset_mach: sol.phases.iter().map(|p| p.onset.map(|o| o.mach)).collect(),
            onset_mode: sol.phases.iter().map(|p| p.onset.map(|o| o.mode)).collect(),
            unresolved: sol.phases.iter().map(phase_unresolved).collect(),
            least_damping_ratio: sol.least_damping.map(|l| l.damping_ratio),
            required_damping_estimate: sol.required_damping_estimate(),
            required_damping: sol.margins.as_ref().map(|m| m.required_damping.clone()),
        }
    }

    /// Join rows of one fibre angle computed for disjoint sets of phases (ascending σ).
    pub fn merge(parts: Vec<TailoringRow>) -> Option<TailoringRow> {
        let fiber_deg = parts.first()?.fiber_deg;
        let mut cells: Vec<(f64, Option<f64>, Option<usize>, bool)> = parts
            .iter()
            .flat_map(|r| {
                (0..r.sigma_deg.len())
                    .map(|j| (r.sigma_deg[j], r.onset_mach[j], r.onset_mode[j], r.unresolved.get(j).copied().unwrap_or(false)))
            })
            .collect();
        cells.sort_by(|a, b| a.0.total_cmp(&b.0));
        let over_parts = |f: fn(&TailoringRow) -> Option<f64>, pick: fn(f64, f64) -> f64| parts.iter().filter_map(f).reduce(pick);
        Some(TailoringRow {
            least_damping_ratio: over_parts(|r| r.least_damping_ratio, f64::min),
            required_damping_estimate: over_parts(|r| r.required_damping_estimate, f64::max),
            // Verified for all phases together only.
            required_damping: None,
            fiber_deg,
            sigma_deg: cells.iter().map(|c| c.0).collect(),
            onset_mach: cells.iter().map(|c| c.1).collect(),
            onset_mode: cells.iter().map(|c| c.2).collect(),
            unresolved: cells.iter().map(|c| c.3).collect(),
        })
    }
}

/// One row of the tailoring map: the flutter-onset flight Mach number per interblade phase at one
/// fibre sweep (`None`: no onset found for that σ; a "no flutter" only where `unresolved` is false).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TailoringRow {
    pub fiber_deg: f64,
    pub sigma_deg: Vec<f64>,
    pub onset_mach: Vec<Option<f64>>,
    /// Mode number of each onset.
    pub onset_mode: Vec<Option<usize>>,
    /// Per σ: a search stopped short or a grid root below the onset (the line's top without one)
    /// did not converge, so the cell's onset may be earlier, or its "no flutter" is not known.
    #[serde(default)]
    pub unresolved: Vec<bool>,
    /// The least damping ratio ζ = −Re p/|p| over every sample of the row's searches (structural
    /// damping included), and the V-g estimate of the structural damping ratio every mode needs for
    /// the line to be free of flutter, max(0, ζ_s − ζ_least) (docs/method/flutter.md §4; a
    /// first-order reading, below the need where the coupled roots' damping follows ζ_s less than
    /// one to one).
    #[serde(default)]
    pub least_damping_ratio: Option<f64>,
    #[serde(default)]
    pub required_damping_estimate: Option<f64>,
    /// The required damping verified by solves at raised damping, when asked for
    /// ([`crate::FlutterSession::required_damping`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub required_damping: Option<RequiredDamping>,
}

/// Whether phase `p` leaves its onset (or its "no flutter") open: a search stopped short, or an
/// unconverged grid root at or below the onset's Mach.
fn phase_unresolved(p: &PhaseSolution) -> bool {
    let top = p.onset.map_or(f64::INFINITY, |o| o.mach);
    p.incomplete || p.speeds.iter().any(|s| s.mach <= top && s.roots.iter().any(|r| !r.converged))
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

pub(crate) fn validity(modal: &[ModalPoint], db: &AeroDatabase) -> Validity {
    let max_effective_mach =
        db.points.iter().flat_map(|p| p.strips.iter().filter(|s| s.tip_loss > 0.0).map(|s| s.effective_mach())).fold(0.0f64, f64::max);
    let max_tip_deflection_ratio = modal.iter().map(|m| m.deflection_ratio).fold(0.0f64, f64::max);
    let max_steady_twist_deg = modal.iter().map(|m| m.steady_twist_deg).fold(0.0f64, f64::max);
    let (lm, ld, lt) = VALIDITY_LIMITS;
    let mut warnings = Vec::new();
    if max_effective_mach > lm {
        warnings.push(format!("effective Mach M₀cos Λ reaches {max_effective_mach:.2}: close to the subsonic limit of the cascade theory"));
    }
    if max_tip_deflection_ratio > ld {
        warnings.push(format!(
            "steady deflection reaches {:.0} % of the blade length: beyond moderate deflections",
            100.0 * max_tip_deflection_ratio
        ));
    }
    if max_steady_twist_deg > lt {
        warnings.push(format!("steady elastic twist reaches {max_steady_twist_deg:.1}°: beyond small twist"));
    }
    Validity { max_effective_mach, max_tip_deflection_ratio, max_steady_twist_deg, warnings }
}

/// The onset and the bands of a phase from its modes' bands.
pub fn phase_onset(bands: &[Band]) -> Option<Onset> {
    bands.iter().min_by(|x, y| x.from.mach.total_cmp(&y.from.mach)).map(|b| Onset {
        speed_m_s: b.from.speed_m_s,
        mach: b.from.mach,
        rpm: b.from.rpm,
        frequency_rad_s: crate::units::hz_to_rad_s(b.from.frequency_hz),
        frequency_hz: b.from.frequency_hz,
        mode: b.mode,
        sigma_deg: b.sigma_deg,
        at_range_start: b.from.at_line_end,
    })
}
