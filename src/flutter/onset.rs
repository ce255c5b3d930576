//! Crossings and unstable bands along the continuous operating line (docs/method/flutter.md §3).
//!
//! For each mode and σ the p-k roots on the grid of the line are *samples* of the growth rate
//! g = Re p − ε|p| (ε = [`crate::units::UNSTABLE`], [`crate::units::growth`]) on the continuous line
//! (flight Mach M, V = M a, Ω = πV/(JR)). A *probe* solves the whole chain at any M between the
//! grid points (momentum solution, strips, equilibrium continued from the grid point below, modes
//! tracked against it, p-k with Smith's theory solved afresh), seeded from the samples on *both*
//! sides, so that where several p-k fixed points of the mode coexist (next to an acoustic cut-on)
//! the probe finds them and the least stable decides (docs/method/flutter.md §3.1). The search:
//! * **refines** every interval of the line where the damping curve is not resolved and could
//!   reach zero — a loaded strip's acoustic wave cuts on or off at the mode's frequency within
//!   reach ([`CUT_ON_REACH`]), the curve deviates from its chords by as much as its distance to
//!   zero, the mode is lightly damped ([`NEAR_ZERO_DAMPING`]), or the root jumps in frequency or
//!   damping by more than the step explains — by bisection down to [`MACH_RESOLUTION`], so that a
//!   band wider than that is found at any element count;
//! * **cross-seeds** the two ends of every finest interval that changes sign or jumps (each end
//!   solved again from the other's root): a fixed point found that way that differs from the end's
//!   own is a second branch (`non_unique`), and the least stable branch is kept, so a jump between
//!   branches is never taken for a crossing;
//! * **locates** every remaining sign change by the Illinois variant of regula falsi to
//!   [`MACH_TOLERANCE`].
//!
//! The probes are capped per mode and σ ([`probe_budget`], scaled with the refinement targets);
//! a search that reaches the cap, or a stretch of the line with no converged root, is reported as
//! incomplete, so that an incomplete "no flutter" is never shown as one.

use super::aero_line::{point_aero, AeroDatabase, PointAero};
use super::modal::{modal_point_near, ModalLine, ModalPoint};
use super::operating::{point_at_mach, OperatingPoint};
use super::pk::{pk_root_seeded, PkRoot, PkSettings};
use super::solution::BandEdge;
use crate::aero::cascade::waves::wrap_pi;
use crate::coupling::strip::{ModalStripRows, Strip};
use crate::problem::Problem;
use crate::units::{damping_ratio, growth};
use nalgebra::{DMatrix, DVector, SMatrix};
use num_complex::Complex64;
use std::collections::HashMap;
use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

/// Crossings are located to this flight-Mach tolerance.
pub const MACH_TOLERANCE: f64 = 2e-5;
/// Where the damping curve may reach zero it is sampled at least this finely in flight Mach (the
/// step of the dense-scan oracle, tests/dense_scan.rs: a band wider than this is found).
pub const MACH_RESOLUTION: f64 = 0.005;
/// Where the curve bends up towards zero between two stable samples (the deviation rule) it is
/// sampled down to this step (SR-3 at 63°: a σ = 45° band at M 0.5287–0.5294, peak growth
/// 0.027 1/s, below a smooth maximum 0.003 before a cut-on).
pub const FINE_RESOLUTION: f64 = 0.001;
/// A cut-on of strip j between two samples is refined while g is within this many of the strip's
/// aerodynamic scales ([`LineSample::strip_scale`]) of zero at either end.
pub const CUT_ON_REACH: f64 = 1.0;
/// A grid interval is refined while max(g) is within this many times its ends' deviation from the
/// chords of their neighbours of zero (SR-3 45°, 24 elements, ζ_s 0.005: the σ = 135° band sits
/// between two grid points with g = −24 and −21 1/s and deviations of 21).
pub const GRID_DEVIATION_REACH: f64 = 1.5;
/// A finest interval's cut-on is probed this far in flight Mach either side of its estimated Mach.
pub const CUT_ON_OFFSET: f64 = 2e-4;
/// The most cut-ons of one finest interval probed so.
const MAX_CUT_ONS_PROBED: usize = 4;
/// A sample with a damping ratio below this is refined around.
pub const NEAR_ZERO_DAMPING: f64 = 0.01;
/// Two converged fixed points of one mode at one Mach are distinct branches when their p differ by
/// more than this fraction of |p| (the p-k tolerance is 1e-6 in ω).
const DISTINCT_BRANCHES: f64 = 1e-4;
/// A frequency change between two samples beyond this many times the mode's typical change over
/// the same step (plus [`JUMP_FLOOR`]) is refined as a possible jump between branches.
const JUMP_FACTOR: f64 = 4.0;
const JUMP_FLOOR: f64 = 2e-3;
const JUMP_CONCENTRATION: f64 = 0.6;
/// Regula-falsi steps of one crossing at most (Illinois converges in 4–8 on a smooth curve; a
/// jump between branches converges like bisection).
const MAX_CROSSING_STEPS: usize = 40;

/// The most probes spent on one (mode, σ): 48, plus 8 for each interval of the grid that the
/// refinement starts on, at most 480 (a search that needs more reports itself incomplete).
pub fn probe_budget(targets: usize) -> usize {
    (48 + 8 * targets).min(480)
}

/// A converged p-k root of one mode at a point of the line.
#[derive(Debug, Clone)]
pub struct LineSample {
    pub point: OperatingPoint,
    pub p: Complex64,
    /// Modal eigenvector (the reference that identifies the root at a nearby point).
    pub vector: DVector<Complex64>,
    /// The structural frequency of the mode at this point [rad/s] (a seed at another point scales
    /// its frequency by the ratio of the two).
    pub structural_omega: f64,
    /// The strips at this point (for the cut-on test).
    pub strips: Arc<[Strip]>,
    /// df/dω of the p-k residual f = Im p(ω) − ω at the root (the seed of a nearby probe).
    pub slope: Option<f64>,
    /// The modal strip rows (for the share of one strip in the aerodynamic forces,
    /// [`LineSample::strip_scale`]).
    pub rows: Arc<ModalStripRows>,
    /// The strips' section matrices of the root's last aerodynamic evaluation (at the converged
    /// frequency, to the p-k tolerance), for [`LineSample::strip_scale`].
    pub sections: Arc<[SMatrix<Complex64, 2, 2>]>,
    /// [`LineSample::strip_scale`] of every strip, once asked for.
    pub scales: std::sync::OnceLock<Arc<[f64]>>,
}

impl LineSample {
    /// |vᴴ a_j v|/(2ω|v|²) with a_j the modal aerodynamic matrix of node strip `j` alone: the
    /// size of the shift of p that strip's air causes. Near an acoustic cut-on the strip's
    /// coefficients change by about their own size, so a hidden band needs g within a few of these.
    pub fn strip_scale(&self, j: usize) -> f64 {
        self.strip_scales().get(j).copied().unwrap_or(f64::INFINITY)
    }

    /// [`LineSample::strip_scale`] of every strip (computed once per sample).
    fn strip_scales(&self) -> &[f64] {
        self.scales.get_or_init(|| {
            let v = &self.vector;
            let norm = 2.0 * self.p.im.abs().max(1e-9) * v.norm_squared().max(1e-300);
            self.rows.strip_shares(&self.sections, v).iter().map(|s| s.norm() / norm).collect()
        })
    }

    /// The share of Σ_j [`LineSample::strip_scale`] from the strips whose local reduced
    /// frequency exceeds `k_limit`.
    pub fn high_k_share(&self, k_limit: f64) -> f64 {
        let (mut high, mut all) = (0.0, 0.0);
        for (s, &scale) in self.strips.iter().zip(self.strip_scales()) {
            if !scale.is_finite() {
                continue;
            }
            all += scale;
            if s.reduced_frequency(self.p.im.abs()) > k_limit {
                high += scale;
            }
        }
        if all > 0.0 {
            high / all
        } else {
            0.0
        }
    }

    fn g(&self) -> f64 {
        growth(self.p)
    }

    fn mach(&self) -> f64 {
        self.point.mach
    }

    /// Whether `other` is another fixed point than this one ([`DISTINCT_BRANCHES`]).
    fn distinct_from(&self, other: &LineSample) -> bool {
        (self.p - other.p).norm() > DISTINCT_BRANCHES * self.p.norm().max(other.p.norm())
    }
}

/// The modal aerodynamic matrix a p-k loop asks for at one point, from node section matrices `q`
/// (`ModalStripRows::modal_matrix`), keeping the last evaluation's section matrices (for
/// [`LineSample::sections`]) and the last failure (an m×m zero matrix then; the caller reports it).
#[derive(Default)]
pub(crate) struct RecordedAero {
    pub sections: std::cell::RefCell<Vec<SMatrix<Complex64, 2, 2>>>,
    pub failure: std::cell::RefCell<Option<crate::error::Error>>,
}

impl RecordedAero {
    pub fn modal(&self, q: crate::error::Result<Vec<SMatrix<Complex64, 2, 2>>>, rows: &ModalStripRows, m: usize) -> DMatrix<Complex64> {
        match q {
            Ok(q) => {
                let a = rows.modal_matrix(&q);
                self.sections.replace(q);
                a
            }
            Err(e) => {
                self.failure.replace(Some(e));
                DMatrix::zeros(m, m)
            }
        }
    }
}

/// The structure and strips of a probe point, shared by every mode and σ that probes the same
/// flight Mach (the refinement bisects, so probes of different modes meet at the same points).
pub(crate) struct ProbePoint {
    aero: PointAero,
    modal: ModalPoint,
    strips: Arc<[Strip]>,
}

/// A probe point, or why it could not be set up.
type ProbeResult = Arc<std::result::Result<ProbePoint, String>>;

/// The probe points of one modal line, by flight Mach (shared by the phases solved on the line).
#[derive(Default, Clone)]
pub struct ProbePoints {
    points: Arc<Mutex<HashMap<u64, ProbeResult>>>,
}

impl std::fmt::Debug for ProbePoints {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.points.lock().map_or(0, |p| p.len());
        write!(f, "ProbePoints({n})")
    }
}

/// One σ of the line: what a probe needs.
pub struct PhaseLine<'a> {
    pub problem: &'a Problem,
    pub line: &'a ModalLine,
    pub db: &'a AeroDatabase,
    pub sigma_index: usize,
}

/// An unstable band as found: its edges and what the samples inside it show.
#[derive(Debug, Clone)]
pub struct FoundBand {
    pub from: BandEdge,
    pub to: BandEdge,
    /// Largest growth rate Re p [1/s] over the samples in the band (the edges included).
    pub peak_growth: f64,
    /// Least damping ratio −Re p/|p| over those samples (negative in a band).
    pub least_damping_ratio: f64,
    /// Several p-k fixed points coexist in the band or at its edges (the least stable is followed).
    pub non_unique: bool,
}

/// The bands of one mode at one σ, with the probes spent and any notes.
pub struct ModeBands {
    pub bands: Vec<FoundBand>,
    pub probes: usize,
    pub warnings: Vec<String>,
    /// Flight Mach numbers at which several fixed points of the mode were found.
    pub non_unique: Vec<f64>,
    /// Why the search could not cover the whole line (`None`: it did).
    pub incomplete: Option<String>,
    /// Least damping ratio over every sample of the mode (grid and probes), and its flight Mach.
    pub least_damping: Option<(f64, f64)>,
    /// The lowest flight Mach at which no root of the mode converged (after the retries), if any.
    pub first_unknown_mach: Option<f64>,
    /// The probes by purpose.
    pub counts: ProbeCounts,
}

/// A sampled flight Mach of one mode's search: the distinct fixed points found there, least stable first.
#[derive(Clone)]
struct Station {
    mach: f64,
    branches: Vec<LineSample>,
    /// |g − chord| at this point against the chord of the interval it was probed in (the grid: of
    /// its neighbours): how far the curve is from straight here.
    deviation: f64,
    /// The ends of the interval it splits were cross-seeded.
    cross_seeded: bool,
    /// A grid sample above both its neighbours (a local maximum of g on the grid).
    peak: bool,
    /// Probed to split an interval suspected of a jump between branches: that interval's |Δω/ω|.
    jump_parent: Option<f64>,
    /// A probe between the grid points (its `deviation` is against the chord it split).
    probed: bool,
    /// The cut-ons inside the interval that starts here were probed next to their Mach.
    cut_on_probed: bool,
}

impl Station {
    /// A station probed at `mach` between the grid points, with no root yet.
    fn probed_at(mach: f64) -> Station {
        Station {
            mach,
            branches: Vec::new(),
            deviation: 0.0,
            cross_seeded: false,
            peak: false,
            jump_parent: None,
            probed: true,
            cut_on_probed: false,
        }
    }
    fn best(&self) -> Option<&LineSample> {
        self.branches.first()
    }
    fn g(&self) -> Option<f64> {
        self.best().map(|s| s.g())
    }
    /// Add the fixed points `found` that are not already here; the least stable first. Returns
    /// whether a new branch was added.
    fn merge(&mut self, found: Vec<LineSample>) -> bool {
        let mut added = false;
        for s in found {
            if self.branches.iter().all(|b| b.distinct_from(&s)) {
                self.branches.push(s);
                added = true;
            }
        }
        self.branches.sort_by(|a, b| b.g().total_cmp(&a.g()));
        added
    }
    fn non_unique(&self) -> bool {
        self.branches.len() > 1
    }
}

/// The state of one (mode, σ) search.
struct Search<'p, 'a> {
    phase: &'p PhaseLine<'a>,
    r: usize,
    stations: Vec<Station>,
    probes: usize,
    budget: usize,
    warnings: Vec<String>,
    exhausted: bool,
    /// Typical |Δω/ω| per unit flight Mach of the mode on the grid (for the jump test).
    omega_rate: f64,
    /// What the next probe is for, and the probes spent by purpose.
    reason: ProbeReason,
    counts: ProbeCounts,
}

/// What a probe is spent on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ProbeReason {
    /// A grid point whose root did not converge, solved again from its neighbours.
    Retry,
    /// Bisecting an interval whose ends differ in stability.
    SignChange,
    /// Bisecting a stable interval with a loaded strip's cut-on within reach.
    CutOn,
    /// Bisecting a stable interval whose curve deviates from its chords by its distance to zero.
    Deviation,
    /// Bisecting next to a lightly damped local maximum of the grid.
    Peak,
    /// Bisecting an interval whose root may jump between branches.
    Jump,
    /// Solving the ends of a finest interval from each other's roots.
    CrossSeed,
    /// Locating a sign change.
    Crossing,
}

/// The probes of a solve by purpose (`SolveStats::probe_counts`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ProbeCounts {
    pub retries: usize,
    pub sign_changes: usize,
    pub cut_ons: usize,
    pub deviations: usize,
    pub peaks: usize,
    pub jumps: usize,
    pub cross_seeds: usize,
    pub crossings: usize,
}

impl ProbeCounts {
    fn count(&mut self, reason: ProbeReason) {
        let slot = match reason {
            ProbeReason::Retry => &mut self.retries,
            ProbeReason::SignChange => &mut self.sign_changes,
            ProbeReason::CutOn => &mut self.cut_ons,
            ProbeReason::Deviation => &mut self.deviations,
            ProbeReason::Peak => &mut self.peaks,
            ProbeReason::Jump => &mut self.jumps,
            ProbeReason::CrossSeed => &mut self.cross_seeds,
            ProbeReason::Crossing => &mut self.crossings,
        };
        *slot += 1;
    }

    /// Add another solve's counts.
    pub fn add(&mut self, o: &ProbeCounts) {
        self.retries += o.retries;
        self.sign_changes += o.sign_changes;
        self.cut_ons += o.cut_ons;
        self.deviations += o.deviations;
        self.peaks += o.peaks;
        self.jumps += o.jumps;
        self.cross_seeds += o.cross_seeds;
        self.crossings += o.crossings;
    }
}

impl PhaseLine<'_> {
    fn sigma(&self) -> f64 {
        self.db.sigmas[self.sigma_index]
    }

    /// The grid interval [i, i+1] holding flight Mach `mach`.
    fn interval(&self, mach: f64) -> usize {
        let pts = &self.db.points;
        pts.partition_point(|p| p.point.mach <= mach).saturating_sub(1).min(pts.len().saturating_sub(2))
    }

    /// The probe point at flight Mach `mach` (its structure continued from the grid point below),
    /// computed once per modal line.
    fn probe_point(&self, mach: f64) -> ProbeResult {
        let key = mach.to_bits();
        if let Some(p) = self.line.probes.points.lock().ok().and_then(|m| m.get(&key).cloned()) {
            return p;
        }
        let base = self.interval(mach);
        let compute = || -> std::result::Result<ProbePoint, String> {
            let point = point_at_mach(self.problem, mach);
            let aero = point_aero(self.problem, &self.db.layout, point, self.db.settings, &[]).map_err(|e| e.to_string())?;
            let modal = modal_point_near(self.problem, &self.line.model, &aero, &self.line.points[base]).map_err(|e| e.to_string())?;
            let strips: Arc<[Strip]> = aero.strips.clone().into();
            Ok(ProbePoint { aero, modal, strips })
        };
        let value = Arc::new(compute());
        if let Ok(mut m) = self.line.probes.points.lock() {
            m.entry(key).or_insert_with(|| value.clone());
        }
        value
    }

    /// The p-k root of mode `r` at flight Mach `mach` started from each of `seeds` (their
    /// frequencies scaled by the ratio of structural frequencies, their eigenvectors and slopes):
    /// the distinct fixed points found, and the failures.
    fn probe(&self, r: usize, mach: f64, seeds: &[&LineSample]) -> (Vec<LineSample>, Vec<String>) {
        let pp = self.probe_point(mach);
        let pp = match pp.as_ref() {
            Ok(pp) => pp,
            Err(e) => return (Vec::new(), vec![e.clone()]),
        };
        let (mp, pa) = (&pp.modal, &pp.aero);
        let mut found: Vec<LineSample> = Vec::new();
        let mut failures = Vec::new();
        for seed in seeds {
            let recorded = RecordedAero::default();
            let aero = |w: f64| recorded.modal(pa.exact_section_matrices(self.sigma(), w, &self.db.settings), &mp.rows, mp.omega.len());
            let omega0 = seed.p.im * mp.omega[r] / seed.structural_omega.max(1e-9);
            let root: Option<PkRoot> =
                pk_root_seeded(&mp.stiffness, &mp.damping, &aero, omega0, seed.slope, &seed.vector, &PkSettings::default());
            if let Some(e) = recorded.failure.take() {
                failures.push(e.to_string());
                continue;
            }
            match root {
                Some(rt) if rt.converged => {
                    let s = LineSample {
                        point: pa.point,
                        p: rt.p,
                        vector: rt.vector,
                        structural_omega: mp.omega[r],
                        slope: rt.slope,
                        strips: pp.strips.clone(),
                        rows: mp.rows.clone(),
                        sections: recorded.sections.take().into(),
                        scales: Default::default(),
                    };
                    if found.iter().all(|f| f.distinct_from(&s)) {
                        found.push(s);
                    }
                }
                _ => failures.push(format!("p-k root of mode {} did not converge at flight Mach {mach:.4}", r + 1)),
            }
        }
        (found, failures)
    }

    /// Every unstable band of mode `r` (0-based) from its grid roots (`None`: not converged).
    pub fn bands(&self, r: usize, grid: &[Option<LineSample>]) -> ModeBands {
        let machs: Vec<f64> = self.db.points.iter().map(|p| p.point.mach).collect();
        let mut stations: Vec<Station> = machs
            .iter()
            .zip(grid)
            .map(|(&mach, s)| Station {
                mach,
                branches: s.iter().cloned().collect(),
                deviation: 0.0,
                cross_seeded: false,
                peak: false,
                jump_parent: None,
                probed: false,
                cut_on_probed: false,
            })
            .collect();
        // How far each grid sample is from the chord of its neighbours, and the local maxima.
        for i in 1..stations.len().saturating_sub(1) {
            if let (Some(a), Some(b), Some(c)) = (stations[i - 1].g(), stations[i].g(), stations[i + 1].g()) {
                let t = (stations[i].mach - stations[i - 1].mach) / (stations[i + 1].mach - stations[i - 1].mach);
                stations[i].deviation = (b - (a + t * (c - a))).abs();
                stations[i].peak = b > a && b > c;
            }
        }
        let omega_rate = typical_omega_rate(&stations);
        let mut search = Search {
            phase: self,
            r,
            stations,
            probes: 0,
            budget: 0,
            warnings: Vec::new(),
            exhausted: false,
            omega_rate,
            reason: ProbeReason::Retry,
            counts: ProbeCounts::default(),
        };
        let targets = (0..search.stations.len().saturating_sub(1)).filter(|&i| search.wants_refinement(i)).count();
        search.budget = probe_budget(targets);
        search.retry_unconverged();
        search.refine();
        search.finish()
    }
}

/// The median |Δω/ω| per unit flight Mach between neighbouring converged grid samples.
fn typical_omega_rate(stations: &[Station]) -> f64 {
    let mut rates: Vec<f64> = stations
        .windows(2)
        .filter_map(|w| {
            let (a, b) = (w[0].best()?, w[1].best()?);
            Some(((b.p.im - a.p.im) / a.p.im.abs().max(1e-9)).abs() / (w[1].mach - w[0].mach).max(1e-12))
        })
        .collect();
    if rates.is_empty() {
        return 0.0;
    }
    rates.sort_by(|a, b| a.total_cmp(b));
    rates[rates.len() / 2]
}

impl Search<'_, '_> {
    fn sigma_deg(&self) -> f64 {
        self.phase.sigma().to_degrees()
    }

    /// Probe at `mach` from `seeds`, counting it against the budget; None when the budget is spent.
    fn probe(&mut self, mach: f64, seeds: &[&LineSample]) -> Option<Vec<LineSample>> {
        if self.probes >= self.budget {
            self.exhausted = true;
            return None;
        }
        self.probes += 1;
        self.counts.count(self.reason);
        let (found, failures) = self.phase.probe(self.r, mach, seeds);
        if found.is_empty() {
            for e in failures {
                let w = format!("σ = {:.1}°: {e}", self.sigma_deg());
                if !self.warnings.contains(&w) {
                    self.warnings.push(w);
                }
            }
        }
        Some(found)
    }

    /// Solve again, from their neighbours' roots, the grid points whose root did not converge.
    fn retry_unconverged(&mut self) {
        for i in 0..self.stations.len() {
            if !self.stations[i].branches.is_empty() {
                continue;
            }
            let below = self.stations[..i].iter().rev().find_map(|s| s.best().cloned());
            let above = self.stations[i + 1..].iter().find_map(|s| s.best().cloned());
            let seeds: Vec<&LineSample> = below.iter().chain(above.iter()).collect();
            if seeds.is_empty() {
                continue;
            }
            self.reason = ProbeReason::Retry;
            let mach = self.stations[i].mach;
            if let Some(found) = self.probe(mach, &seeds) {
                self.stations[i].merge(found);
            }
        }
    }

    /// Whether the interval between stations `i` and `i + 1` needs a probe inside: both ends known
    /// and wider than [`MACH_RESOLUTION`], and either a sign change, or both stable with the curve
    /// possibly reaching zero between them, or a jump of the root.
    fn wants_refinement(&self, i: usize) -> bool {
        self.refinement_reason(i).is_some()
    }

    fn refinement_reason(&self, i: usize) -> Option<ProbeReason> {
        let (a, b) = (&self.stations[i], &self.stations[i + 1]);
        let (Some(sa), Some(sb)) = (a.best(), b.best()) else { return None };
        let width = b.mach - a.mach;
        if width <= FINE_RESOLUTION {
            return None;
        }
        let (ga, gb) = (sa.g(), sb.g());
        if width <= MACH_RESOLUTION {
            // Finer only where the curve itself bends up towards zero between stable ends.
            let stable = ga < 0.0 && gb < 0.0;
            return (stable && self.within_reach(a, b) == Some(ProbeReason::Deviation)).then_some(ProbeReason::Deviation);
        }
        if (ga > 0.0) != (gb > 0.0) {
            return Some(ProbeReason::SignChange);
        }
        if ga > 0.0 {
            return None; // inside a band
        }
        if let Some(w) = self.within_reach(a, b) {
            return Some(w);
        }
        if self.jumps_within_reach(i) {
            return Some(ProbeReason::Jump);
        }
        None
    }

    /// Whether the stable interval between stations `a` and `b` could hold a band: the curve's
    /// deviation from its chords near there, a cut-on of a loaded strip within reach, or a lightly
    /// damped local maximum of the grid at an end.
    fn within_reach(&self, a: &Station, b: &Station) -> Option<ProbeReason> {
        let (Some(sa), Some(sb)) = (a.best(), b.best()) else { return None };
        let top = sa.g().max(sb.g());
        // The curve could leave its chord by about twice its deviation from the chord where that
        // was last measured: at the probe that made this interval (older ends measured it on a
        // wider chord). A grid sample's deviation is measured on the chord of its neighbours, twice
        // as long, which for a smooth curve is four times the deviation within one interval, and
        // for a cusp between the points about as large ([`GRID_DEVIATION_REACH`]).
        let reach = match (a.probed, b.probed) {
            (false, false) => GRID_DEVIATION_REACH * a.deviation.max(b.deviation),
            (true, false) => 2.0 * a.deviation,
            (false, true) => 2.0 * b.deviation,
            (true, true) => 2.0 * a.deviation.min(b.deviation),
        };
        if top > -reach {
            return Some(ProbeReason::Deviation);
        }
        // A lightly damped grid maximum: its two grid intervals are probed once (then the other
        // rules take over).
        let grid_interval = !a.probed && !b.probed;
        if grid_interval && ((a.peak && damping_ratio(sa.p) < NEAR_ZERO_DAMPING) || (b.peak && damping_ratio(sb.p) < NEAR_ZERO_DAMPING)) {
            return Some(ProbeReason::Peak);
        }
        (!self.cut_ons_within_reach(sa, sb).is_empty()).then_some(ProbeReason::CutOn)
    }

    /// The estimated flight Mach of every cut-on or cut-off of a loaded strip between samples
    /// `sa` and `sb` from which zero is within reach ([`CUT_ON_REACH`]), ascending: each where the
    /// strip's resonance coordinate, linear in Mach between the samples, passes its integer.
    fn cut_ons_within_reach(&self, sa: &LineSample, sb: &LineSample) -> Vec<f64> {
        let top = sa.g().max(sb.g());
        let (sigma, settings) = (self.phase.sigma(), &self.phase.db.settings);
        let mut out: Vec<f64> = cut_on_crossings(sa, sb, sigma, settings)
            .into_iter()
            .filter(|&(j, _, _)| top > -CUT_ON_REACH * sa.strip_scale(j).max(sb.strip_scale(j)))
            .filter_map(|(j, fam, n)| {
                let ra = resonance_coordinates(&sa.strips[j], sigma, sa.strips[j].reduced_frequency(sa.p.im))?[fam];
                let rb = resonance_coordinates(&sb.strips[j], sigma, sb.strips[j].reduced_frequency(sb.p.im))?[fam];
                let t = ((n - ra) / (rb - ra)).clamp(0.0, 1.0);
                Some(sa.point.mach + t * (sb.point.mach - sa.point.mach))
            })
            .collect();
        out.sort_by(f64::total_cmp);
        out.dedup_by(|a, b| (*a - *b).abs() < CUT_ON_OFFSET);
        out
    }

    /// A finest stable interval (no longer bisected) with a cut-on within reach that has not
    /// been probed next to its Mach: a band next to a cut-on can be narrower than
    /// [`MACH_RESOLUTION`] (SR-3 elastic-twist pitch in the tunnel, Λ_F = 0°: σ = 45° at
    /// M 0.4443–0.4459, found by the dense scan between two bisection probes 0.0037 apart).
    fn wants_cut_on_probes(&self, i: usize) -> bool {
        let (a, b) = (&self.stations[i], &self.stations[i + 1]);
        let (Some(sa), Some(sb)) = (a.best(), b.best()) else { return false };
        !a.cut_on_probed
            && sa.g() < 0.0
            && sb.g() < 0.0
            && b.mach - a.mach > 2.0 * CUT_ON_OFFSET
            && !self.cut_ons_within_reach(sa, sb).is_empty()
    }

    /// Probe [`CUT_ON_OFFSET`] either side of each cut-on of the interval from station `i` (at
    /// most [`MAX_CUT_ONS_PROBED`]), each probe seeded from both ends; false when the budget is spent.
    fn probe_cut_ons(&mut self, i: usize) -> bool {
        let (a, b) = (self.stations[i].clone(), self.stations[i + 1].clone());
        let (sa, sb) = (a.best().cloned().unwrap(), b.best().cloned().unwrap());
        let lo = a.mach + 0.5 * CUT_ON_OFFSET;
        let hi = b.mach - 0.5 * CUT_ON_OFFSET;
        let mut machs: Vec<f64> = self
            .cut_ons_within_reach(&sa, &sb)
            .into_iter()
            .take(MAX_CUT_ONS_PROBED)
            .flat_map(|m| [m - CUT_ON_OFFSET, m + CUT_ON_OFFSET])
            .map(|m| m.clamp(lo, hi))
            .collect();
        machs.sort_by(f64::total_cmp);
        machs.dedup_by(|x, y| (*x - *y).abs() < 0.25 * CUT_ON_OFFSET);
        let seeds: Vec<&LineSample> = vec![&sa, &sb];
        let mut new = Vec::with_capacity(machs.len());
        for mach in machs {
            let Some(found) = self.probe(mach, &seeds) else { return false };
            let mut st = Station { cut_on_probed: true, ..Station::probed_at(mach) };
            st.merge(found);
            new.push(st);
        }
        self.stations[i].cut_on_probed = true;
        for (k, st) in new.into_iter().enumerate() {
            self.stations.insert(i + 1 + k, st);
        }
        true
    }

    /// |Δω/ω| of the root between stations `i` and `i + 1`, and the step in flight Mach.
    fn omega_step(&self, i: usize) -> Option<(f64, f64)> {
        let (a, b) = (self.stations.get(i)?, self.stations.get(i + 1)?);
        let (sa, sb) = (a.best()?, b.best()?);
        Some((((sb.p.im - sa.p.im) / sa.p.im.abs().max(1e-9)).abs(), b.mach - a.mach))
    }

    /// Whether the interval between stations `i` and `i + 1` may hold a jump between p-k
    /// branches: the root's frequency changes by more than the mode's typical change over the step
    /// explains, and the change is concentrated here — on the grid, more than twice the rate of
    /// either neighbouring interval; in a half of an interval bisected for a jump, at least 60 % of
    /// that interval's change (a smooth steep change splits evenly between the halves).
    fn jumps(&self, i: usize) -> bool {
        let Some((dw, step)) = self.omega_step(i) else { return false };
        if dw <= JUMP_FACTOR * self.omega_rate * step + JUMP_FLOOR {
            return false;
        }
        let (a, b) = (&self.stations[i], &self.stations[i + 1]);
        match (a.jump_parent, b.jump_parent) {
            (None, None) => {
                let rate = |j: Option<usize>| j.and_then(|j| self.omega_step(j)).map_or(0.0, |(d, h)| d / h.max(1e-12));
                dw / step > 2.0 * rate(i.checked_sub(1)).max(rate(Some(i + 1)))
            }
            (x, y) => dw >= JUMP_CONCENTRATION * x.unwrap_or(f64::INFINITY).min(y.unwrap_or(f64::INFINITY)),
        }
    }

    /// Bisect every interval that wants it, cross-seed the finest ones that change sign or jump,
    /// and locate the sign changes, until nothing is left or the budget is spent.
    fn refine(&mut self) {
        loop {
            let mut changed = false;
            let mut i = 0;
            while i + 1 < self.stations.len() {
                if self.exhausted {
                    return;
                }
                if let Some(w) = self.refinement_reason(i) {
                    self.reason = w;
                    if !self.bisect(i) {
                        return;
                    }
                    changed = true;
                    continue; // the same i, now the left half
                }
                if self.wants_cut_on_probes(i) {
                    self.reason = ProbeReason::CutOn;
                    if !self.probe_cut_ons(i) {
                        return;
                    }
                    changed = true;
                    continue;
                }
                if self.wants_cross_seeding(i) {
                    self.reason = ProbeReason::CrossSeed;
                    changed |= self.cross_seed(i);
                }
                i += 1;
            }
            if !changed {
                break;
            }
        }
        self.locate_crossings();
    }

    /// Probe the midpoint of stations `i`, `i + 1` from both ends' least stable roots; false when
    /// the budget is spent.
    fn bisect(&mut self, i: usize) -> bool {
        let (a, b) = (self.stations[i].clone(), self.stations[i + 1].clone());
        let mach = 0.5 * (a.mach + b.mach);
        // Both ends seed the probe: continued from one side a root can reach a stable branch
        // where the other side's reaches an unstable one (SR-3 45°, 24 elements, ζ_s 0.005: the
        // σ = 135° band at M 0.752–0.763 is seen only from below).
        let seeds: Vec<&LineSample> = a.best().into_iter().chain(b.best()).collect();
        let Some(found) = self.probe(mach, &seeds) else { return false };
        let chord = match (a.g(), b.g()) {
            (Some(ga), Some(gb)) => 0.5 * (ga + gb),
            _ => 0.0,
        };
        let jump_parent = self.jumps(i).then(|| self.omega_step(i).map(|(d, _)| d)).flatten();
        let mut st = Station { jump_parent, ..Station::probed_at(mach) };
        st.merge(found);
        // Kept even without a root: the line there is then reported as not covered.
        st.deviation = st.g().map_or(0.0, |g| (g - chord).abs());
        self.stations.insert(i + 1, st);
        true
    }

    /// A finest interval whose ends differ in stability, or whose root jumps, and whose ends have
    /// not been solved from each other yet.
    fn wants_cross_seeding(&self, i: usize) -> bool {
        let (a, b) = (&self.stations[i], &self.stations[i + 1]);
        let (Some(sa), Some(sb)) = (a.best(), b.best()) else { return false };
        if a.cross_seeded && b.cross_seeded {
            return false;
        }
        (sa.g() > 0.0) != (sb.g() > 0.0) || self.jumps_within_reach(i)
    }

    /// A jump ([`Search::jumps`]) from which zero is within reach: another branch may lie as far
    /// from the samples as the change they show, plus the curve's deviation there.
    fn jumps_within_reach(&self, i: usize) -> bool {
        let (a, b) = (&self.stations[i], &self.stations[i + 1]);
        let (Some(sa), Some(sb)) = (a.best(), b.best()) else { return false };
        let reach = (sb.g() - sa.g()).abs() + a.deviation.max(b.deviation);
        sa.g().max(sb.g()) > -reach && self.jumps(i)
    }

    /// Solve each end of stations `i`, `i + 1` again from the other end's roots; true when a new
    /// branch was found at either (the interval is looked at again then).
    fn cross_seed(&mut self, i: usize) -> bool {
        let (a, b) = (self.stations[i].clone(), self.stations[i + 1].clone());
        let mut added = false;
        for (target, source) in [(i, &b), (i + 1, &a)] {
            let seeds: Vec<&LineSample> = source.branches.iter().take(2).collect();
            let mach = self.stations[target].mach;
            let Some(found) = self.probe(mach, &seeds) else { break };
            added |= self.stations[target].merge(found);
        }
        self.stations[i].cross_seeded = true;
        self.stations[i + 1].cross_seeded = true;
        added
    }

    /// Locate the sign change between each pair of neighbouring stations of opposite stability.
    fn locate_crossings(&mut self) {
        let mut i = 0;
        while i + 1 < self.stations.len() {
            let (a, b) = (&self.stations[i], &self.stations[i + 1]);
            if let (Some(ga), Some(gb)) = (a.g(), b.g()) {
                if (ga > 0.0) != (gb > 0.0) && b.mach - a.mach > MACH_TOLERANCE {
                    let (a, b) = (a.clone(), b.clone());
                    self.reason = ProbeReason::Crossing;
                    let inserted = self.crossing(i, a, b);
                    i += inserted;
                }
            }
            i += 1;
        }
    }

    /// The crossing between stations `lo` and `hi` (opposite stability, at index `i`, `i + 1`) by
    /// the Illinois variant of regula falsi on the least stable root, each probe seeded from both
    /// ends; the probes are inserted as stations. Returns how many were inserted.
    fn crossing(&mut self, i: usize, mut lo: Station, mut hi: Station) -> usize {
        let (mut glo, mut ghi) = (lo.g().unwrap_or(0.0), hi.g().unwrap_or(0.0));
        let mut side = 0;
        let mut inserted = Vec::new();
        for _ in 0..MAX_CROSSING_STEPS {
            let width = hi.mach - lo.mach;
            if width <= MACH_TOLERANCE {
                break;
            }
            let c = (lo.mach * ghi - hi.mach * glo) / (ghi - glo);
            // Keep each step inside the bracket and off its ends.
            let c = c.clamp(lo.mach + 0.1 * width.min(MACH_TOLERANCE), hi.mach - 0.1 * width.min(MACH_TOLERANCE));
            let seeds: Vec<&LineSample> = lo.branches.iter().take(2).chain(hi.branches.iter().take(2)).collect();
            let Some(found) = self.probe(c, &seeds) else { break };
            let mut st = Station { cross_seeded: true, cut_on_probed: true, ..Station::probed_at(c) };
            st.merge(found);
            let Some(gc) = st.g() else {
                inserted.push(st);
                break;
            };
            inserted.push(st.clone());
            if (gc > 0.0) == (ghi > 0.0) {
                hi = st;
                ghi = gc;
                if side == -1 {
                    glo *= 0.5;
                }
                side = -1;
            } else {
                lo = st;
                glo = gc;
                if side == 1 {
                    ghi *= 0.5;
                }
                side = 1;
            }
        }
        let n = inserted.len();
        inserted.sort_by(|a, b| a.mach.total_cmp(&b.mach));
        for (k, st) in inserted.into_iter().enumerate() {
            self.stations.insert(i + 1 + k, st);
        }
        n
    }

    /// The bands, from the stations in order: a band runs from an up-crossing (or the line's
    /// start) to a down-crossing (or the line's end); an edge between two stations closer than
    /// [`MACH_TOLERANCE`] is placed at the stable one's side by linear interpolation of g.
    fn finish(self) -> ModeBands {
        let Search { stations, probes, mut warnings, exhausted, r, phase, counts, .. } = self;
        let known: Vec<&Station> = stations.iter().filter(|s| s.best().is_some()).collect();
        let edge = |s: &LineSample, at_line_end: bool| BandEdge {
            mach: s.mach(),
            speed_m_s: s.point.speed_m_s,
            rpm: s.point.rpm,
            frequency_hz: crate::units::rad_s_to_hz(s.p.im),
            at_line_end,
        };
        let mut bands = Vec::new();
        let mut open: Option<(BandEdge, f64, f64, bool)> = None; // (from, peak growth, least ζ, non-unique)
        let first_unstable = known.first().and_then(|s| s.g()).is_some_and(|g| g > 0.0);
        if let (true, Some(s)) = (first_unstable, known.first()) {
            let b = s.best().unwrap_or_else(|| unreachable!("known stations have a root"));
            open = Some((edge(b, true), b.p.re, damping_ratio(b.p), s.non_unique()));
        }
        for w in known.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (sa, sb) = (a.best().expect("known"), b.best().expect("known"));
            let (ua, ub) = (sa.g() > 0.0, sb.g() > 0.0);
            if let Some(o) = open.as_mut() {
                o.1 = o.1.max(sb.p.re);
                o.2 = o.2.min(damping_ratio(sb.p));
                o.3 |= b.non_unique();
            }
            if ua == ub {
                continue;
            }
            let x = interpolate_sample(sa, sb, sa.g(), sb.g());
            let e = edge(&x, false);
            if ub {
                open = Some((e, sb.p.re.max(0.0), damping_ratio(sb.p).min(0.0), a.non_unique() || b.non_unique()));
            } else if let Some((from, peak, least, nu)) = open.take() {
                bands.push(FoundBand {
                    from,
                    to: e,
                    peak_growth: peak,
                    least_damping_ratio: least,
                    non_unique: nu || a.non_unique() || b.non_unique(),
                });
            }
        }
        if let (Some((from, peak, least, nu)), Some(last)) = (open, known.last()) {
            bands.push(FoundBand {
                from,
                to: edge(last.best().expect("known"), true),
                peak_growth: peak,
                least_damping_ratio: least,
                non_unique: nu,
            });
        }
        let non_unique: Vec<f64> = stations.iter().filter(|s| s.non_unique()).map(|s| s.mach).collect();
        let least_damping =
            known.iter().flat_map(|s| s.branches.iter().map(move |b| (damping_ratio(b.p), s.mach))).min_by(|x, y| x.0.total_cmp(&y.0));
        // Where the line has no converged root, nothing is known.
        let unknown: Vec<f64> = stations.iter().filter(|s| s.best().is_none()).map(|s| s.mach).collect();
        let sigma_deg = phase.sigma().to_degrees();
        let incomplete = if exhausted {
            Some(format!("σ = {sigma_deg:.1}°, mode {}: the search stopped after {probes} probes, before the line was resolved", r + 1))
        } else if !unknown.is_empty() {
            let (lo, hi) = (unknown[0], unknown[unknown.len() - 1]);
            Some(format!(
                "σ = {sigma_deg:.1}°, mode {}: no converged p-k root at {} point{} of the line (flight Mach {lo:.3}–{hi:.3})",
                r + 1,
                unknown.len(),
                if unknown.len() == 1 { "" } else { "s" }
            ))
        } else {
            None
        };
        if let Some(why) = &incomplete {
            warnings.push(why.clone());
        }
        ModeBands { bands, probes, warnings, non_unique, incomplete, least_damping, first_unknown_mach: unknown.first().copied(), counts }
    }
}

/// The sample at g = 0 on the straight line between two samples (frequency and point interpolated).
fn interpolate_sample(a: &LineSample, b: &LineSample, ga: f64, gb: f64) -> LineSample {
    let t = if gb != ga { (-ga / (gb - ga)).clamp(0.0, 1.0) } else { 0.5 };
    let lerp = |x: f64, y: f64| x + t * (y - x);
    let mut s = if t < 0.5 { a.clone() } else { b.clone() };
    s.point = OperatingPoint {
        speed_m_s: lerp(a.point.speed_m_s, b.point.speed_m_s),
        mach: lerp(a.point.mach, b.point.mach),
        rpm: lerp(a.point.rpm, b.point.rpm),
        omega: lerp(a.point.omega, b.point.omega),
        atmosphere: crate::atmosphere::Atmosphere {
            density_kg_m3: lerp(a.point.atmosphere.density_kg_m3, b.point.atmosphere.density_kg_m3),
            speed_of_sound_m_s: lerp(a.point.atmosphere.speed_of_sound_m_s, b.point.atmosphere.speed_of_sound_m_s),
        },
    };
    s.p = Complex64::new(0.0, lerp(a.p.im, b.p.im));
    s
}

/// The continuous resonance coordinates ρ± = (σ − 2k d±)/(2π) of a strip at reduced frequency
/// k, d± = (s/c)M(M sin ξ ∓ B_C)/B²: an acoustic wave of the cascade cuts on or off where ρ± is
/// an integer (docs/method/aero-interpolation.md §2). None at M = 0.
pub fn resonance_coordinates(s: &Strip, sigma: f64, k: f64) -> Option<[f64; 2]> {
    let per_k = super::aero_line::resonance_phase_rates(s.effective_mach(), s.stagger, s.spacing)?;
    let sig = wrap_pi(sigma);
    Some(per_k.map(|d| (sig - k * d) / (2.0 * PI)))
}

/// The (strip, family, integer) of every cut-on or cut-off of a loaded strip at the mode's
/// frequency between samples `a` and `b`.
fn cut_on_crossings(
    a: &LineSample,
    b: &LineSample,
    sigma: f64,
    settings: &crate::coupling::strip::AeroSettings,
) -> Vec<(usize, usize, f64)> {
    if settings.isolated || settings.incompressible {
        return vec![];
    }
    let mut out = Vec::new();
    for (j, (sa, sb)) in a.strips.iter().zip(b.strips.iter()).enumerate() {
        if settings.tip_loss && (sa.tip_loss <= 0.0 || sb.tip_loss <= 0.0) {
            continue;
        }
        let (Some(ra), Some(rb)) = (
            resonance_coordinates(sa, sigma, sa.reduced_frequency(a.p.im)),
            resonance_coordinates(sb, sigma, sb.reduced_frequency(b.p.im)),
        ) else {
            continue;
        };
        for fam in 0..2 {
            let (x, y) = (ra[fam].min(rb[fam]), ra[fam].max(rb[fam]));
            let n = y.floor();
            if n > x {
                out.push((j, fam, n));
            }
        }
    }
    out
}
