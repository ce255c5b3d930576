//! The fibre-independent aerodynamic data of an operating line: at every speed the strips (from
//! the steady momentum solution) and, per interblade phase and strip, a piecewise interpolant of
//! the 2-D coefficients in the local reduced frequency k, so that the p-k loop interpolates
//! instead of re-solving Smith's integral equation on every iteration.
//!
//! The interpolant (docs/method/aero-interpolation.md):
//! * k ∈ [`K_MIN`, `K_MAX`] is cut into panels at a geometric grid of [`PANELS_PER_OCTAVE`] panels
//!   per octave *and* at every acoustic resonance wavenumber of the strip at this σ
//!   ([`resonance_wavenumbers`]), so that no panel spans a branch point of the coefficients;
//! * on a panel [a, b] the coefficients are interpolated in θ ∈ [0, π], k = a + (b − a)(1 − cos θ)/2,
//!   at [`PANEL_NODES`] Chebyshev nodes (barycentric form). A square-root branch point
//!   √(k − a) = √(b − a) sin(θ/2) at either end is analytic in θ, so convergence stays spectral;
//! * a panel whose Chebyshev tail is not small is halved in θ until it is (next to a resonance
//!   the cusp can be steep: a graded set of leaves resolves it), see [`Panel`];
//! * a panel is evaluated the first time a query falls in it (lazily, thread-safe) and kept;
//!   nothing is clamped: k outside [`K_MIN`, `K_MAX`] is evaluated directly, and where the
//!   theory itself has no answer the error is returned.
//!
//! The error bound of the interpolant over the queries of real p-k runs is tested in
//! `tests/aero_interpolation.rs`.

use super::operating::{operating_line, OperatingPoint};
use crate::aero::cascade::Coefficients;
use crate::aero::momentum::{self, MomentumSolution};
use crate::atmosphere::AirModel;
use crate::blade::{BladeGeometry, StripLayout};
use crate::coupling::strip::{propeller_strips, wing_strips, AeroSettings, Strip};
use crate::error::{Error, Result};
use crate::problem::{OperatingLine, Problem};
use nalgebra::SMatrix;
use num_complex::Complex64;
use std::f64::consts::PI;
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::OnceLock;

/// Lowest k of the panels; below it the coefficients are evaluated directly.
pub const K_MIN: f64 = 1e-3;
/// Highest k of the panels: the supported limit of the cascade solution (`aero::cascade`).
pub const K_MAX: f64 = 20.0;
/// Panels per octave of k between resonance breakpoints.
pub const PANELS_PER_OCTAVE: f64 = 1.0;
/// Chebyshev nodes per panel.
pub const PANEL_NODES: usize = 12;

const ZERO_COEFFICIENTS: Coefficients = Coefficients {
    l_h: Complex64 { re: 0.0, im: 0.0 },
    l_delta: Complex64 { re: 0.0, im: 0.0 },
    m_h: Complex64 { re: 0.0, im: 0.0 },
    m_delta: Complex64 { re: 0.0, im: 0.0 },
};

/// The 2-D coefficients of strip `s` at reduced frequency `k` and phase `sigma` [rad], solved
/// afresh (Smith's theory, or the closed form for the isolated incompressible airfoil); zero on a
/// strip without lift (Prandtl's F = 0 at the tip). The reference the interpolant is checked against.
pub fn strip_coefficients(s: &Strip, k: f64, sigma: f64, settings: &AeroSettings) -> Result<Coefficients> {
    if settings.tip_loss && s.tip_loss <= 0.0 {
        return Ok(ZERO_COEFFICIENTS);
    }
    s.coefficients(k, sigma, settings).map(|(c, _)| c)
}

/// The reduced wavenumbers k > 0 in (`lo`, `hi`) at which an acoustic wave of the cascade cuts on
/// or off at interblade phase `sigma` (docs/method/aero-interpolation.md §2):
/// E(β_r) = 0 ⇔ σ − 2πr = λ (s/c) M (M sin ξ ∓ B_C)/B², λ = 2k, for every integer r. Empty at
/// M = 0 and for the isolated airfoil.
pub fn resonance_wavenumbers(mach: f64, stagger: f64, spacing: f64, sigma: f64, lo: f64, hi: f64) -> Vec<f64> {
    let Some(per_k) = resonance_phase_rates(mach, stagger, spacing) else { return vec![] };
    let sig = crate::aero::cascade::waves::wrap_pi(sigma);
    let mut out = Vec::new();
    for d in per_k {
        // k = (σ − 2πr)/d ∈ (lo, hi)  ⇔  2πr between σ − d·lo and σ − d·hi
        let (x0, x1) = (sig - d * lo, sig - d * hi);
        let (r_lo, r_hi) = ((x0.min(x1) / (2.0 * PI)).floor() as i64, (x0.max(x1) / (2.0 * PI)).ceil() as i64);
        for r in r_lo..=r_hi {
            let k = (sig - 2.0 * PI * r as f64) / d;
            if k > lo && k < hi {
                out.push(k);
            }
        }
    }
    out.sort_by(|a, b| a.total_cmp(b));
    out
}

/// The resonance phases per unit reduced frequency, [2d₋, 2d₊] with d± = (s/c)M(M sin ξ ∓ B_C)/B²
/// (`cascade::waves::resonance_pair` at λ = 2): a wave cuts on or off where σ − 2πr = 2k·d±.
/// d₋ < 0 < d₊ since |M sin ξ| < B_C. None at M = 0 or for inputs outside the theory.
pub fn resonance_phase_rates(mach: f64, stagger: f64, spacing: f64) -> Option<[f64; 2]> {
    if !(mach > 0.0 && mach < 1.0 && spacing > 0.0 && spacing.is_finite() && stagger.is_finite()) {
        return None;
    }
    crate::aero::cascade::waves::resonance_pair(mach, 2.0, stagger, spacing).map(|(a, b)| [a, b])
}

/// Breakpoints of the panels of one strip at one σ: the geometric grid and the resonances.
fn panel_breaks(s: &Strip, sigma: f64, settings: &AeroSettings) -> Vec<f64> {
    let octaves = (K_MAX / K_MIN).log2();
    let n = (octaves * PANELS_PER_OCTAVE).ceil() as usize;
    let mut breaks: Vec<f64> = (0..=n).map(|i| K_MIN * (K_MAX / K_MIN).powf(i as f64 / n as f64)).collect();
    if !settings.isolated && !settings.incompressible {
        let res = resonance_wavenumbers(s.effective_mach(), s.stagger, s.spacing, sigma, K_MIN, K_MAX);
        // A grid break closer to a resonance than 10 % of its panel is dropped (no sliver panels).
        breaks.retain(|&b| {
            res.iter().all(|&r| (r - b).abs() > 0.1 * b * (2f64.powf(1.0 / PANELS_PER_OCTAVE) - 1.0)) || b == K_MIN || b == K_MAX
        });
        breaks.extend(res);
        breaks.sort_by(|a, b| a.total_cmp(b));
        breaks.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
    }
    breaks
}

/// Chebyshev points t_j = cos((2j+1)π/2n) of the first kind and their barycentric weights.
fn chebyshev() -> &'static ([f64; PANEL_NODES], [f64; PANEL_NODES]) {
    static NODES: OnceLock<([f64; PANEL_NODES], [f64; PANEL_NODES])> = OnceLock::new();
    NODES.get_or_init(|| {
        let n = PANEL_NODES as f64;
        let mut t = [0.0; PANEL_NODES];
        let mut w = [0.0; PANEL_NODES];
        for j in 0..PANEL_NODES {
            let a = (2 * j + 1) as f64 * PI / (2.0 * n);
            t[j] = a.cos();
            w[j] = if j % 2 == 0 { a.sin() } else { -a.sin() };
        }
        (t, w)
    })
}

/// θ-variable t ∈ [−1, 1] of k on the panel [a, b]: k = a + (b − a)(1 − cos θ)/2, θ = π(1 + t)/2.
fn panel_variable(a: f64, b: f64, k: f64) -> f64 {
    let c = (1.0 - 2.0 * (k - a) / (b - a)).clamp(-1.0, 1.0);
    2.0 * c.acos() / PI - 1.0
}

/// k of the panel variable t (inverse of [`panel_variable`]).
fn panel_wavenumber(a: f64, b: f64, t: f64) -> f64 {
    let theta = 0.5 * PI * (1.0 + t);
    a + 0.5 * (b - a) * (1.0 - theta.cos())
}

/// Largest Chebyshev tail accepted on a leaf, relative to its coefficients (see [`Leaf`]).
pub const TAIL_TOLERANCE: f64 = 1e-4;
/// Narrowest leaf, relative to its k; a leaf this narrow that still fails the tail test is
/// evaluated directly (next to a resonance whose cusp no polynomial resolves).
const NARROWEST_LEAF: f64 = 1e-2;

/// One leaf of a panel: the interval [a, b] of k, the interval [t0, t1] of the panel variable
/// t that it covers, and the coefficients at its Chebyshev nodes in t, or `None` where the
/// coefficients are evaluated directly.
#[derive(Debug, Clone)]
pub struct Leaf {
    pub a: f64,
    pub b: f64,
    pub t0: f64,
    pub t1: f64,
    pub values: Option<Box<[Coefficients; PANEL_NODES]>>,
}

/// A panel [a, b], split adaptively into leaves on which the interpolant's Chebyshev tail
/// |c_{n−2}| + |c_{n−1}| of every coefficient is below [`TAIL_TOLERANCE`] times
/// max(|c|, 0.1 · max|c′|) over the leaf's nodes: a leaf that fails is halved in the panel
/// variable t (not in k), so that a leaf at a branch end keeps the panel's √ variable and a pole
/// of the coefficients next to that end (docs/method/aero-interpolation.md §2) moves away
/// from the leaf twice as fast in its own units as it would under halving in k.
#[derive(Debug, Clone)]
pub struct Panel {
    pub a: f64,
    pub b: f64,
    pub leaves: Vec<Leaf>,
    /// Node sets solved for the panel, the halved ones included.
    pub node_sets: usize,
}

/// A panel, or why it could not be computed.
pub type PanelValues = std::result::Result<Panel, Error>;

fn parts(c: &Coefficients) -> [Complex64; 4] {
    [c.l_h, c.l_delta, c.m_h, c.m_delta]
}

/// Whether the node values pass the tail test of [`Panel`].
fn tail_small(values: &[Coefficients; PANEL_NODES]) -> bool {
    let n = PANEL_NODES;
    let largest: [f64; 4] = std::array::from_fn(|q| values.iter().map(|c| parts(c)[q].norm()).fold(0.0, f64::max));
    let floor = 0.1 * largest.iter().copied().fold(0.0, f64::max);
    (0..4).all(|q| {
        let coefficient = |m: usize| -> f64 {
            let mut sum = Complex64::new(0.0, 0.0);
            for (j, c) in values.iter().enumerate() {
                sum += parts(c)[q] * ((m * (2 * j + 1)) as f64 * PI / (2 * n) as f64).cos();
            }
            2.0 * sum.norm() / n as f64
        };
        coefficient(n - 2) + coefficient(n - 1) <= TAIL_TOLERANCE * largest[q].max(floor)
    })
}

/// t of the Chebyshev node x_j of the leaf [t0, t1].
fn leaf_node(t0: f64, t1: f64, x: f64) -> f64 {
    t0 + 0.5 * (t1 - t0) * (1.0 + x)
}

/// The coefficients at the Chebyshev nodes of the leaf [t0, t1] of the panel [a, b].
fn leaf_values(
    a: f64,
    b: f64,
    t0: f64,
    t1: f64,
    s: &Strip,
    sigma: f64,
    settings: &AeroSettings,
) -> Result<Box<[Coefficients; PANEL_NODES]>> {
    let mut out = Box::new([ZERO_COEFFICIENTS; PANEL_NODES]);
    for (o, &x) in out.iter_mut().zip(chebyshev().0.iter()) {
        *o = strip_coefficients(s, panel_wavenumber(a, b, leaf_node(t0, t1, x)), sigma, settings)?;
    }
    Ok(out)
}

/// Solve the part [t0, t1] of the panel [a, b] into leaves (depth-first, ascending); returns the
/// node sets solved.
#[allow(clippy::too_many_arguments)]
fn solve_leaves(a: f64, b: f64, t0: f64, t1: f64, s: &Strip, sigma: f64, settings: &AeroSettings, out: &mut Vec<Leaf>) -> Result<usize> {
    let (ka, kb) = (if t0 == -1.0 { a } else { panel_wavenumber(a, b, t0) }, if t1 == 1.0 { b } else { panel_wavenumber(a, b, t1) });
    if kb - ka <= NARROWEST_LEAF * kb {
        out.push(Leaf { a: ka, b: kb, t0, t1, values: None });
        return Ok(0);
    }
    let values = leaf_values(a, b, t0, t1, s, sigma, settings)?;
    if tail_small(&values) {
        out.push(Leaf { a: ka, b: kb, t0, t1, values: Some(values) });
        return Ok(1);
    }
    let mid = 0.5 * (t0 + t1);
    Ok(1 + solve_leaves(a, b, t0, mid, s, sigma, settings, out)? + solve_leaves(a, b, mid, t1, s, sigma, settings, out)?)
}

/// Barycentric interpolation on a leaf of the panel [a, b] at `k`.
fn interpolate_leaf(a: f64, b: f64, leaf: &Leaf, values: &[Coefficients; PANEL_NODES], k: f64) -> Coefficients {
    let x = (2.0 * panel_variable(a, b, k) - leaf.t0 - leaf.t1) / (leaf.t1 - leaf.t0);
    let (nodes, weights) = chebyshev();
    let (mut num, mut den) = ([Complex64::new(0.0, 0.0); 4], 0.0);
    for j in 0..PANEL_NODES {
        let d = x - nodes[j];
        if d == 0.0 {
            return values[j];
        }
        let w = weights[j] / d;
        for (acc, z) in num.iter_mut().zip(parts(&values[j])) {
            *acc += z * w;
        }
        den += w;
    }
    Coefficients { l_h: num[0] / den, l_delta: num[1] / den, m_h: num[2] / den, m_delta: num[3] / den }
}

/// Priority of a panel wanted by a tailoring-map row (`AeroEvaluation::CachedLater`).
pub const WANTED_LATER: u8 = 1;
/// Priority of a panel wanted by the slider's solves (`AeroEvaluation::Cached`): solved first.
pub const WANTED_NOW: u8 = 2;

/// The interpolant of one strip at one σ.
#[derive(Debug)]
pub struct StripModel {
    /// Panel breakpoints, ascending, from `K_MIN` to `K_MAX`.
    pub breaks: Vec<f64>,
    panels: Vec<OnceLock<PanelValues>>,
    /// Panels a query wanted but did not find (to be solved when there is time), by priority:
    /// 0 not wanted, [`WANTED_LATER`] by a map row, [`WANTED_NOW`] by the slider's solves.
    wanted: Vec<AtomicU8>,
}

impl Clone for StripModel {
    fn clone(&self) -> Self {
        StripModel {
            breaks: self.breaks.clone(),
            panels: self.panels.clone(),
            wanted: self.wanted.iter().map(|w| AtomicU8::new(w.load(Ordering::Relaxed))).collect(),
        }
    }
}

impl StripModel {
    pub fn new(s: &Strip, sigma: f64, settings: &AeroSettings) -> StripModel {
        let breaks = panel_breaks(s, sigma, settings);
        let panels = (0..breaks.len() - 1).map(|_| OnceLock::new()).collect();
        let wanted = (0..breaks.len() - 1).map(|_| AtomicU8::new(0)).collect();
        StripModel { breaks, panels, wanted }
    }

    /// Panels wanted and not solved yet, with their priority ([`WANTED_NOW`], [`WANTED_LATER`]).
    pub fn wanted_panels(&self) -> Vec<(usize, u8)> {
        (0..self.panels.len()).map(|p| (p, self.wanted[p].load(Ordering::Relaxed))).filter(|&(p, w)| w > 0 && !self.has_panel(p)).collect()
    }

    /// Solve panel `p` here and keep it.
    pub fn fill_panel(&self, p: usize, s: &Strip, sigma: f64, settings: &AeroSettings) {
        if p < self.panels.len() {
            self.panels[p].get_or_init(|| self.solve_panel(p, s, sigma, settings));
        }
    }

    /// Index of the panel holding `k` (None outside [`K_MIN`, `K_MAX`]).
    pub fn panel_of(&self, k: f64) -> Option<usize> {
        if !(k >= self.breaks[0] && k <= *self.breaks.last()?) {
            return None;
        }
        Some(self.breaks.partition_point(|&b| b <= k).clamp(1, self.panels.len()) - 1)
    }

    /// Solve panel `p` into its leaves (no caching).
    pub fn solve_panel(&self, p: usize, s: &Strip, sigma: f64, settings: &AeroSettings) -> PanelValues {
        let mut leaves = Vec::new();
        let (a, b) = (self.breaks[p], self.breaks[p + 1]);
        let node_sets = solve_leaves(a, b, -1.0, 1.0, s, sigma, settings, &mut leaves)?;
        Ok(Panel { a, b, leaves, node_sets })
    }

    /// Panel `p` if it has been evaluated.
    pub fn panel(&self, p: usize) -> Option<&PanelValues> {
        self.panels.get(p).and_then(|c| c.get())
    }

    /// Whether panel `p` has been evaluated.
    pub fn has_panel(&self, p: usize) -> bool {
        self.panel(p).is_some()
    }

    /// Number of evaluated panels and of their leaves.
    pub fn evaluated(&self) -> (usize, usize) {
        self.panels.iter().filter_map(|c| c.get()).fold((0, 0), |(n, l), p| (n + 1, l + p.as_ref().map_or(0, |p| p.leaves.len())))
    }

    /// Node sets solved for the evaluated panels, the halved leaves included ([`Panel::node_sets`]).
    pub fn node_sets(&self) -> usize {
        self.panels.iter().filter_map(|c| c.get()).map(|p| p.as_ref().map_or(0, |p| p.node_sets)).sum()
    }

    /// Interpolated coefficients at `k` (the panel is solved on first use); direct evaluation
    /// outside the panels and on leaves too narrow to interpolate.
    pub fn coefficients(&self, k: f64, s: &Strip, sigma: f64, settings: &AeroSettings) -> Result<Coefficients> {
        if settings.tip_loss && s.tip_loss <= 0.0 {
            return Ok(ZERO_COEFFICIENTS);
        }
        if settings.isolated && settings.incompressible {
            // Theodorsen's closed form costs less than interpolating it.
            return strip_coefficients(s, k, sigma, settings);
        }
        let Some(p) = self.panel_of(k) else { return strip_coefficients(s, k, sigma, settings) };
        let panel = self.panels[p].get_or_init(|| self.solve_panel(p, s, sigma, settings));
        Self::look_up(panel, k, s, sigma, settings)
    }

    /// As [`StripModel::coefficients`] where the panel of `k` is already solved; None otherwise,
    /// and then the panel is marked as wanted with priority `want` (0: not marked; a mark is only
    /// ever raised; `wanted_panels`).
    pub fn cached_coefficients(&self, k: f64, s: &Strip, sigma: f64, settings: &AeroSettings, want: u8) -> Option<Result<Coefficients>> {
        if (settings.tip_loss && s.tip_loss <= 0.0) || (settings.isolated && settings.incompressible) {
            return Some(self.coefficients(k, s, sigma, settings));
        }
        let p = self.panel_of(k)?;
        match self.panel(p) {
            Some(panel) => Some(Self::look_up(panel, k, s, sigma, settings)),
            None => {
                if want > 0 {
                    self.wanted[p].fetch_max(want, Ordering::Relaxed);
                }
                None
            }
        }
    }

    fn look_up(panel: &PanelValues, k: f64, s: &Strip, sigma: f64, settings: &AeroSettings) -> Result<Coefficients> {
        let panel = panel.as_ref().map_err(|e| e.clone())?;
        let i = panel.leaves.partition_point(|l| l.b < k).min(panel.leaves.len() - 1);
        let leaf = &panel.leaves[i];
        match &leaf.values {
            Some(v) => Ok(interpolate_leaf(panel.a, panel.b, leaf, v, k)),
            None => strip_coefficients(s, k, sigma, settings),
        }
    }
}

/// Aerodynamic data at one operating point.
#[derive(Debug, Clone)]
pub struct PointAero {
    pub point: OperatingPoint,
    pub strips: Vec<Strip>,
    pub momentum: Option<MomentumSolution>,
    /// models[σ index][strip index]
    pub models: Vec<Vec<StripModel>>,
}

/// Everything aerodynamic the flutter solution needs, for all speeds and phases.
#[derive(Debug, Clone)]
pub struct AeroDatabase {
    /// The geometry on the element layout the strips were built on (no material, no fibre sweep).
    pub layout: StripLayout,
    pub settings: AeroSettings,
    /// Interblade phases σ [rad].
    pub sigmas: Vec<f64>,
    pub points: Vec<PointAero>,
}

/// The interblade phases σ = 2πn/B, n = 0 … B−1 (one phase, 0, for a single blade or wing).
pub fn interblade_phases(blades: usize) -> Vec<f64> {
    (0..blades.max(1)).map(|n| 2.0 * std::f64::consts::PI * n as f64 / blades.max(1) as f64).collect()
}

/// Aerodynamic model of the problem: a propeller line uses the cascade theory with the case's
/// tip-loss choice and collocation count (`analysis.tip_loss`, `analysis.collocation_points`); a
/// wing uses the isolated incompressible airfoil without tip loss.
pub fn default_settings(problem: &Problem) -> AeroSettings {
    let points = problem.settings.collocation_points;
    match problem.line {
        OperatingLine::Propeller { .. } => {
            AeroSettings { isolated: false, tip_loss: problem.settings.tip_loss, incompressible: false, points }
        }
        OperatingLine::Wing { .. } => AeroSettings { isolated: true, tip_loss: false, incompressible: true, points },
    }
}

/// What the aerodynamic data of a problem depend on: the rigid blade's geometry on its element
/// layout, the blade count and angle, the operating line and the air; not the construction
/// (material, fibre angles) nor the analysis settings (modes, Coriolis, structural damping, pitch
/// model). Two problems with the same key share their strips and every solved panel.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroKey {
    geometry: BladeGeometry,
    blades: usize,
    pitch_075_deg: f64,
    elements: usize,
    line: OperatingLine,
    air: AirModel,
    settings: AeroSettings,
}

/// The [`AeroKey`] of `problem`.
pub fn aero_key(problem: &Problem) -> AeroKey {
    AeroKey {
        geometry: problem.geometry.clone(),
        blades: problem.blades,
        pitch_075_deg: problem.pitch_075_deg,
        elements: problem.elements,
        line: problem.line,
        air: problem.air,
        settings: default_settings(problem),
    }
}

/// Set up the database for `problem` from its blade geometry and element layout only
/// ([`Problem::strip_layout`]): nothing of the material or the fibre sweep is built, so one
/// database serves every fibre angle. Only the steady momentum solutions and the strips are
/// computed here; the coefficient panels are solved when the p-k loop first asks for them.
pub fn aero_database(problem: &Problem, settings: AeroSettings, sigmas: &[f64]) -> Result<AeroDatabase> {
    if sigmas.is_empty() || sigmas.iter().any(|s| !s.is_finite()) {
        return Err(Error::input("sigma", "interblade phases must be finite and at least one"));
    }
    let layout = problem.strip_layout();
    let points = operating_line(problem).into_iter().map(|p| point_aero(problem, &layout, p, settings, sigmas)).collect::<Result<_>>()?;
    Ok(AeroDatabase { layout, settings, sigmas: sigmas.to_vec(), points })
}

/// The aerodynamic data at one operating point `p` (on the grid of the line or between).
pub fn point_aero(problem: &Problem, layout: &StripLayout, p: OperatingPoint, settings: AeroSettings, sigmas: &[f64]) -> Result<PointAero> {
    let (strips, momentum) = strips_at(problem, layout, &p)?;
    let models = sigmas.iter().map(|&sg| strips.iter().map(|s| StripModel::new(s, sg, &settings)).collect()).collect();
    Ok(PointAero { point: p, strips, momentum, models })
}

/// Strips (and the momentum solution) at one operating point, on the node radii of `layout`.
pub fn strips_at(problem: &Problem, layout: &StripLayout, p: &OperatingPoint) -> Result<(Vec<Strip>, Option<MomentumSolution>)> {
    match problem.line {
        OperatingLine::Propeller { .. } => {
            let input = problem.momentum_input(p.mach)?;
            let sol = momentum::solve(&input)?;
            let strips = propeller_strips(layout, problem.blades, &sol, input.speed_of_sound, input.air_density);
            for s in &strips {
                if s.effective_mach() >= 1.0 {
                    return Err(Error::input(
                        "operating.mach_max",
                        format!(
                            "at flight Mach {:.3} the strip at r = {:.4} m has effective Mach M₀cos Λ = {:.3} ≥ 1: outside the subsonic cascade theory",
                            p.mach,
                            s.radius,
                            s.effective_mach()
                        ),
                    ));
                }
            }
            Ok((strips, Some(sol)))
        }
        OperatingLine::Wing { .. } => {
            Ok((wing_strips(layout, p.speed_m_s, p.atmosphere.speed_of_sound_m_s, p.atmosphere.density_kg_m3), None))
        }
    }
}

/// How the p-k loop obtains the strip coefficients at a trial frequency. All of them agree with
/// Smith's theory within the interpolant's bound (tests/aero_interpolation.rs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AeroEvaluation {
    /// The panel interpolant, each panel solved the first time a query falls in it: an
    /// investment that pays for itself over many solves near one fibre angle (tests, studies).
    Table,
    /// The interpolant where its panel is already solved, Smith's theory solved directly
    /// elsewhere (never more work than `Exact`; the default); the panels missed are marked as
    /// wanted, for a later solve near the same fibre angle (`FlutterSession::fill_wanted_panels`).
    Cached,
    /// As `Cached`, the panels missed marked as wanted after those of `Cached` solves: for a
    /// tailoring-map row, whose panels serve the slider's later moves anywhere on the range, but
    /// after the panels near the slider's own angle.
    CachedLater,
    /// Smith's theory solved afresh at every trial frequency: the reference.
    Exact,
}

impl PointAero {
    /// Node section matrices Q (ρW²F cos Λ included) at circular frequency `omega` for phase
    /// index `sigma_index`, from the interpolant or solved afresh.
    pub fn section_matrices(
        &self,
        db: &AeroDatabase,
        sigma_index: usize,
        omega: f64,
        evaluation: AeroEvaluation,
    ) -> Result<Vec<SMatrix<Complex64, 2, 2>>> {
        let sigma = db.sigmas[sigma_index];
        let w = omega.abs().max(1e-9);
        self.strips
            .iter()
            .zip(&self.models[sigma_index])
            .map(|(s, model)| {
                let k = s.reduced_frequency(w);
                let c = match evaluation {
                    AeroEvaluation::Table => model.coefficients(k, s, sigma, &db.settings)?,
                    AeroEvaluation::Cached | AeroEvaluation::CachedLater => match model.cached_coefficients(
                        k,
                        s,
                        sigma,
                        &db.settings,
                        if evaluation == AeroEvaluation::Cached { WANTED_NOW } else { WANTED_LATER },
                    ) {
                        Some(c) => c?,
                        None => strip_coefficients(s, k, sigma, &db.settings)?,
                    },
                    AeroEvaluation::Exact => strip_coefficients(s, k, sigma, &db.settings)?,
                };
                Ok(s.section_matrix(&c, &db.settings))
            })
            .collect()
    }

    /// Node section matrices at circular frequency `omega` and phase σ = `sigma` [rad] from Smith's
    /// theory solved afresh, without the panels (a probe between the grid points has none, so its
    /// `PointAero` is set up with no phase).
    pub fn exact_section_matrices(&self, sigma: f64, omega: f64, settings: &AeroSettings) -> Result<Vec<SMatrix<Complex64, 2, 2>>> {
        let w = omega.abs().max(1e-9);
        self.strips
            .iter()
            .map(|s| Ok(s.section_matrix(&strip_coefficients(s, s.reduced_frequency(w), sigma, settings)?, settings)))
            .collect()
    }

    /// Number of evaluated panels and leaves over all phases and strips.
    pub fn evaluated(&self) -> (usize, usize) {
        self.models.iter().flatten().map(|m| m.evaluated()).fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1))
    }

    /// Node sets solved over all phases and strips ([`StripModel::node_sets`]).
    pub fn node_sets(&self) -> usize {
        self.models.iter().flatten().map(|m| m.node_sets()).sum()
    }
}

/// A panel by its place: operating point, σ index, strip, panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PanelKey {
    pub point: usize,
    pub sigma: usize,
    pub strip: usize,
    pub panel: usize,
}

impl AeroDatabase {
    /// Every panel a solve wanted and did not find, those of `Cached` solves (the slider's) first.
    pub fn wanted_panels(&self) -> Vec<PanelKey> {
        let mut out = Vec::new();
        for (point, pa) in self.points.iter().enumerate() {
            for (sigma, models) in pa.models.iter().enumerate() {
                for (strip, m) in models.iter().enumerate() {
                    out.extend(m.wanted_panels().into_iter().map(|(panel, w)| (w, PanelKey { point, sigma, strip, panel })));
                }
            }
        }
        out.sort_by_key(|&(w, _)| std::cmp::Reverse(w)); // stable: database order within a priority
        out.into_iter().map(|(_, key)| key).collect()
    }

    /// Solve the panels `keys` (natively on all cores) and keep them.
    pub fn fill_panels(&self, keys: &[PanelKey]) {
        let fill = |i: usize| {
            let key = keys[i];
            let pa = &self.points[key.point];
            pa.models[key.sigma][key.strip].fill_panel(key.panel, &pa.strips[key.strip], self.sigmas[key.sigma], &self.settings);
        };
        super::parallel::parallel_map(keys.len(), &fill);
    }

    /// Number of evaluated panels and leaves over the line (each leaf cost [`PANEL_NODES`]
    /// cascade solutions).
    pub fn evaluated(&self) -> (usize, usize) {
        self.points.iter().map(|p| p.evaluated()).fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1))
    }

    /// Node sets solved for the evaluated panels, over the whole line ([`Panel::node_sets`]):
    /// each is [`PANEL_NODES`] cascade solutions.
    pub fn node_sets(&self) -> usize {
        self.points.iter().map(|p| p.node_sets()).sum()
    }
}
