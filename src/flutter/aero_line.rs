//! The fibre-independent aerodynamics of an operating line: at every speed the strips (from the
//! steady momentum solution) and, per interblade phase and strip, a rational approximant of the
//! 2-D coefficients in the local reduced frequency k (`approximant`, docs/method/aero-interpolation.md),
//! so that the p-k loop evaluates a barycentric formula instead of Smith's integral equation.
//!
//! * The approximants do not depend on the blade's material or fibre angle: one build serves
//!   every fibre angle of the slider and of the tailoring map.
//! * Each covers the k range the roots can visit at its point: the natural frequencies of the
//!   first modes over the whole fibre range at the line's ends ([`FrequencyRange`]), widened for
//!   the aerodynamic shift; a query outside its range, or in a part the builder left to the exact
//!   theory, is solved directly. Nothing is clamped.
//! * They are built when asked for ([`AeroDatabase::build_approximants`]; natively on all cores,
//!   in the page by the flutter workers, each building a share and passing it to the others in
//!   their flat form) and kept for the session; until then the evaluation is exact.
//!
//! The error against Smith's theory over the queries of real p-k runs is tested in
//! `tests/aero_interpolation.rs`.

use super::approximant::StripApproximant;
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
use std::sync::{Arc, OnceLock};

/// The error tolerance the approximants are built to (the norm of docs/method/aero-interpolation.md §4).
pub const APPROXIMANT_TOLERANCE: f64 = 1e-6;

/// All four coefficients zero: a strip without lift.
pub(crate) const ZERO_COEFFICIENTS: Coefficients = Coefficients {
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

/// The circular frequencies [rad/s] the p-k roots of a line can visit: the lowest and the highest
/// natural frequency of the modes kept over the fibre range, at the line's first and last points
/// (rotor speeds `rotor` [rad/s]), widened by [`FrequencyRange::MARGIN`] for the aerodynamic
/// shift of the roots; in between, each bound's square is interpolated linearly in Ω² (a mode's
/// ω² = ω₀² + κΩ² under centrifugal stiffening).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyRange {
    pub rotor: [f64; 2],
    pub lowest: [f64; 2],
    pub highest: [f64; 2],
}

impl FrequencyRange {
    /// ω_lo / MARGIN … ω_hi · MARGIN.
    pub const MARGIN: f64 = 1.25;

    /// The range at rotor speed `omega` [rad/s], margins included.
    pub fn at(&self, omega: f64) -> (f64, f64) {
        let (a, b) = (self.rotor[0].powi(2), self.rotor[1].powi(2));
        let t = if b > a { ((omega * omega - a) / (b - a)).clamp(0.0, 1.0) } else { 0.0 };
        let lerp = |v: [f64; 2]| (v[0].powi(2) + t * (v[1].powi(2) - v[0].powi(2))).max(0.0).sqrt();
        (lerp(self.lowest) / Self::MARGIN, lerp(self.highest) * Self::MARGIN)
    }
}

/// The approximants cover k up to this; a query above is solved directly (the inboard strips of
/// the higher modes at low speed, where the theory is not converged anyway: `aero::cascade::HIGH_K`).
pub const APPROXIMANT_K_MAX: f64 = 20.0;

/// One strip at one σ: its approximant once built (`None` in the slot: a strip without lift or a
/// closed form needs none).
#[derive(Debug, Clone, Default)]
pub struct Slot(OnceLock<Option<Arc<StripApproximant>>>);

impl Slot {
    fn get(&self) -> Option<&Arc<StripApproximant>> {
        self.0.get().and_then(|a| a.as_ref())
    }
    fn is_set(&self) -> bool {
        self.0.get().is_some()
    }
}

/// Aerodynamic data at one operating point.
#[derive(Debug, Clone)]
pub struct PointAero {
    pub point: OperatingPoint,
    pub strips: Vec<Strip>,
    pub momentum: Option<MomentumSolution>,
    /// slots[σ index][strip index]
    slots: Vec<Vec<Slot>>,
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
    /// The frequencies the approximants cover, once known ([`AeroDatabase::set_frequency_range`]).
    range: Arc<OnceLock<FrequencyRange>>,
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
/// computed here; the approximants are built when asked for.
pub fn aero_database(problem: &Problem, settings: AeroSettings, sigmas: &[f64]) -> Result<AeroDatabase> {
    if sigmas.is_empty() || sigmas.iter().any(|s| !s.is_finite()) {
        return Err(Error::input("sigma", "interblade phases must be finite and at least one"));
    }
    let layout = problem.strip_layout();
    let points = operating_line(problem).into_iter().map(|p| point_aero(problem, &layout, p, settings, sigmas)).collect::<Result<_>>()?;
    Ok(AeroDatabase { layout, settings, sigmas: sigmas.to_vec(), points, range: Default::default() })
}

/// The aerodynamic data at one operating point `p` (on the grid of the line or between), with an
/// empty approximant slot per σ of `sigmas` and strip.
pub fn point_aero(problem: &Problem, layout: &StripLayout, p: OperatingPoint, settings: AeroSettings, sigmas: &[f64]) -> Result<PointAero> {
    let _ = settings;
    let (strips, momentum) = strips_at(problem, layout, &p)?;
    let slots = sigmas.iter().map(|_| strips.iter().map(|_| Slot::default()).collect()).collect();
    Ok(PointAero { point: p, strips, momentum, slots })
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

/// How the p-k loop obtains the strip coefficients at a trial frequency.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AeroEvaluation {
    /// The approximant where it is built and covers k, Smith's theory solved directly elsewhere
    /// (the default: exact until the approximants are built, never more work than `Exact`).
    Approximant,
    /// As `Approximant`, each missing approximant built on first use (tests and studies of many
    /// solves).
    Build,
    /// Smith's theory solved afresh at every trial frequency: the reference.
    Exact,
}

impl PointAero {
    /// Node section matrices Q (ρW²F cos Λ included) at circular frequency `omega` for phase
    /// index `sigma_index`, from the approximants or solved afresh.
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
            .zip(&self.slots[sigma_index])
            .map(|(s, slot)| {
                let k = s.reduced_frequency(w);
                let approximant = match evaluation {
                    AeroEvaluation::Exact => None,
                    AeroEvaluation::Approximant => slot.get(),
                    AeroEvaluation::Build => {
                        db.build_slot(self, slot, s, sigma)?;
                        slot.get()
                    }
                };
                let c = match approximant.and_then(|a| a.coefficients(k)) {
                    Some(c) => c,
                    None => strip_coefficients(s, k, sigma, &db.settings)?,
                };
                Ok(s.section_matrix(&c, &db.settings))
            })
            .collect()
    }

    /// Node section matrices at circular frequency `omega` and phase σ = `sigma` [rad] from Smith's
    /// theory solved afresh (a probe between the grid points has no approximants, so its
    /// `PointAero` is set up with no phase).
    pub fn exact_section_matrices(&self, sigma: f64, omega: f64, settings: &AeroSettings) -> Result<Vec<SMatrix<Complex64, 2, 2>>> {
        let w = omega.abs().max(1e-9);
        self.strips
            .iter()
            .map(|s| Ok(s.section_matrix(&strip_coefficients(s, s.reduced_frequency(w), sigma, settings)?, settings)))
            .collect()
    }
}

/// An approximant slot by its place: operating point, σ index, strip.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SlotKey {
    pub point: usize,
    pub sigma: usize,
    pub strip: usize,
}

impl AeroDatabase {
    /// Every slot of the line, in database order (point, σ, strip).
    pub fn slots(&self) -> Vec<SlotKey> {
        let mut out = Vec::new();
        for (point, pa) in self.points.iter().enumerate() {
            for (sigma, strips) in pa.slots.iter().enumerate() {
                out.extend((0..strips.len()).map(|strip| SlotKey { point, sigma, strip }));
            }
        }
        out
    }

    /// How many slots are filled, of how many.
    pub fn built(&self) -> (usize, usize) {
        let all = self.points.iter().flat_map(|p| p.slots.iter().flatten());
        all.fold((0, 0), |(b, n), s| (b + usize::from(s.is_set()), n + 1))
    }

    /// The frequency range the approximants cover, once set.
    pub fn frequency_range(&self) -> Option<FrequencyRange> {
        self.range.get().copied()
    }

    /// Set the frequency range the approximants are built over (once; later calls are ignored).
    pub fn set_frequency_range(&self, range: FrequencyRange) {
        let _ = self.range.set(range);
    }

    /// The k range of strip `s` at point `pa`: the frequency range there, at the strip's chord
    /// and relative speed, up to [`APPROXIMANT_K_MAX`].
    fn k_range(&self, pa: &PointAero, s: &Strip) -> Option<(f64, f64)> {
        let (lo, hi) = self.frequency_range()?.at(pa.point.omega);
        let (lo, hi) = (s.reduced_frequency(lo), s.reduced_frequency(hi).min(APPROXIMANT_K_MAX));
        (lo.is_finite() && hi > lo && lo > 0.0).then_some((lo, hi))
    }

    /// Fill `slot` (strip `s` at phase `sigma` of point `pa`) if it is empty: the approximant
    /// over the strip's k range, or nothing for a strip without lift, a closed form, or an unknown
    /// frequency range.
    fn build_slot(&self, pa: &PointAero, slot: &Slot, s: &Strip, sigma: f64) -> Result<()> {
        if slot.is_set() {
            return Ok(());
        }
        if self.frequency_range().is_none() {
            return Ok(()); // left empty: a later build with the range fills it
        }
        let no_lift = self.settings.tip_loss && s.tip_loss <= 0.0;
        let closed_form = self.settings.isolated && self.settings.incompressible;
        let value = match self.k_range(pa, s) {
            Some((lo, hi)) if !no_lift && !closed_form => {
                Some(Arc::new(StripApproximant::build(s, sigma, &self.settings, lo, hi, APPROXIMANT_TOLERANCE)?))
            }
            _ => None,
        };
        let _ = slot.0.set(value);
        Ok(())
    }

    /// Build the approximants of the slots `keys` (natively on all cores) that are still empty.
    pub fn build_approximants(&self, keys: &[SlotKey]) -> Result<()> {
        let build = |i: usize| -> Result<()> {
            let k = keys[i];
            let pa = &self.points[k.point];
            self.build_slot(pa, &pa.slots[k.sigma][k.strip], &pa.strips[k.strip], self.sigmas[k.sigma])
        };
        super::parallel::parallel_map(keys.len(), &build).into_iter().collect()
    }

    /// The approximant of slot `key` in its flat form (`StripApproximant::to_flat`), an empty vector
    /// for a slot filled without one, `None` for an empty slot.
    pub fn slot_flat(&self, key: SlotKey) -> Option<Vec<f64>> {
        let slot = &self.points.get(key.point)?.slots.get(key.sigma)?.get(key.strip)?;
        slot.0.get().map(|a| a.as_ref().map_or_else(Vec::new, |a| a.to_flat()))
    }

    /// Fill slot `key` from a flat form made by [`AeroDatabase::slot_flat`] (another worker's build).
    pub fn install_flat(&self, key: SlotKey, flat: &[f64]) -> Result<()> {
        let slot = self
            .points
            .get(key.point)
            .and_then(|p| p.slots.get(key.sigma))
            .and_then(|s| s.get(key.strip))
            .ok_or_else(|| Error::input("approximant", format!("no slot {key:?} on this line")))?;
        let value = if flat.is_empty() { None } else { Some(Arc::new(StripApproximant::from_flat(flat)?)) };
        let _ = slot.0.set(value);
        Ok(())
    }

    /// The approximant's coefficients of slot `key` at `k` (`None`: no approximant there, or `k`
    /// outside it: the p-k loop solves Smith's theory then).
    pub fn approximant_coefficients(&self, key: SlotKey, k: f64) -> Option<Coefficients> {
        self.points.get(key.point)?.slots.get(key.sigma)?.get(key.strip)?.get()?.coefficients(k)
    }

    /// Exact coefficient sets spent on the approximants built so far.
    pub fn approximant_sets(&self) -> usize {
        self.points.iter().flat_map(|p| p.slots.iter().flatten()).filter_map(|s| s.get()).map(|a| a.samples()).sum()
    }
}
