//! Smith's unsteady subsonic flat-plate cascade theory (Yamane & Friedmann Eq. 13–17;
//! docs/method/cascade-theory.md §1–§8): lift and leading-edge moment for heave h and pitch δ about the LE,
//! with the isolated-airfoil limits (Possio, and Theodorsen's closed form at M = 0).
//!
//! Convention (docs/method/cascade-theory.md §1): L/(ρW²c) = L_h h/c + L_δ δ, M_LE/(ρW²c²) = M_h h/c + M_δ δ,
//! h along +n, δ moves the TE towards +n, time factor e^{iωt}, k = ωc/(2W), blade m+1 leads
//! blade m by σ.
//!
//! Module map: `waves` (§2 waves, §5 resonance), `kernel` (§3 mode sum with Kummer acceleration),
//! `polylog` (closed-form model sums), `isolated` (s/c → ∞ kernels), `collocation` (§4 scheme);
//! beside this folder: `aero::theodorsen` (§7, §9.1), `aero::bessel`, `aero::coefficients`.

pub mod collocation;
pub(crate) mod isolated;
pub mod kernel;
pub(crate) mod polylog;
pub mod waves;

pub use super::coefficients::Coefficients;
use super::theodorsen::isolated_incompressible;
use crate::error::{Error, Result};
use collocation::{points, solve, Collocation};
use isolated::{IncompressibleKernel, PossioKernel};
use kernel::CascadeKernel;
use num_complex::Complex64;
use std::f64::consts::PI;
use std::sync::Arc;
use waves::{resonance_pair, wrap_pi, Flow};

/// The collocation count N of Smith's theory used wherever none is asked for: the flutter solution
/// (`AeroSettings::default`, the wing's settings), the teaching panel (`studies::section_vs_phase`,
/// `studies::lift_deficiency`), the CLI's `cascade` and [`CascadeParams::default`].
///
/// Measured against N = 24 over SR-3-like strips (`tests/cascade.rs`, collocation-count study):
/// N = 8 deviates by at most 4.7e-3 at k ≤ 1 and 5e-2 at k = 2, N = 12 by 2.2e-6 and 9.7e-3.
/// N = 12 is the more accurate; 8 is kept because every validated flutter figure (README
/// "Validation", the interpolation bound of docs/method/aero-interpolation.md) was computed with
/// it, and the flutter modes sit at k ≈ 0.2–0.5, where N = 8 is good to 2e-5.
pub const COLLOCATION_POINTS: usize = 8;

/// The largest reduced frequency accepted. The discretisation is converged far below it (N = 24
/// to about 1e-2 at k = 2, not at all at k ≥ 4: README "Limitations"); the higher modes of a blade
/// reach it on the inboard strips at low speed, and their roots are kept and flagged
/// (`flutter::Root::max_reduced_frequency`), not dropped.
pub const MAX_REDUCED_FREQUENCY: f64 = 60.0;

/// Above this reduced frequency a strip's coefficients are computed with at least
/// [`HIGH_K_POINTS`] collocation points (tests/cascade.rs, collocation-count study: at k = 2 N = 8
/// deviates from N = 24 by 5e-2, N = 12 by 1e-2).
pub const HIGH_K: f64 = 2.0;
/// Collocation points used above [`HIGH_K`], the most the study compares against.
pub const HIGH_K_POINTS: usize = 24;

/// Inputs of one cascade (or isolated-airfoil) evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct CascadeParams {
    /// Relative Mach number along the chord, 0 ≤ M < 1 (accepted up to 0.99).
    pub mach: f64,
    /// k = ωc/(2W) > 0 (accepted up to [`MAX_REDUCED_FREQUENCY`]).
    pub reduced_frequency: f64,
    /// Interblade phase σ [rad] (any real; periodic).
    pub interblade_phase: f64,
    /// Stagger ξ [rad], |ξ| ≤ 85°.
    pub stagger: f64,
    /// Gap-to-chord ratio s/c, 0.05 ≤ s/c ≤ 1000.
    pub spacing: f64,
    /// Isolated airfoil (ignore spacing, stagger and σ): Possio for M > 0, Theodorsen's closed form at M = 0.
    pub isolated: bool,
    /// Collocation points N, 2 ≤ N ≤ 64 (default [`COLLOCATION_POINTS`]).
    pub points: usize,
}

impl Default for CascadeParams {
    fn default() -> Self {
        CascadeParams {
            mach: 0.0,
            reduced_frequency: 0.5,
            interblade_phase: 0.0,
            stagger: 0.0,
            spacing: 1.0,
            isolated: false,
            points: COLLOCATION_POINTS,
        }
    }
}

/// Acoustic resonance information (docs/method/cascade-theory.md §5).
#[derive(Clone, Debug, PartialEq)]
pub struct ResonanceInfo {
    /// σ (deg, wrapped to (−180, 180]) at which a cascade acoustic wave cuts on/off:
    /// the wrapped images of σ_res = 2πr + λ(s/c)M(M sin ξ ∓ B_C)/B² (empty at M = 0 and for an isolated airfoil).
    pub phases_deg: Vec<f64>,
    /// r of the acoustic waves that propagate (E_r < 0) at the given σ (r relative to σ as given).
    pub cut_on_modes: Vec<i64>,
    /// σ is within `RESONANCE_TOLERANCE` of a resonance phase; the coefficients are then the
    /// finite limit at the resonance phase (square-root cusp removed by Richardson extrapolation
    /// from σ_res + δ and σ_res + 4δ, δ = 1e−8 rad, on the side of the given σ).
    pub near_resonance: bool,
}

/// Result of `cascade_coefficients`.
#[derive(Clone, Debug, PartialEq)]
pub struct CascadeResult {
    pub coefficients: Coefficients,
    /// Equivalent lift-deficiency function C′ = −L_h/(2πik) − ik/2 (paper Fig. 2; equals
    /// Theodorsen's C(k) for the isolated plate at M = 0).
    pub c_prime: Complex64,
    pub resonance: ResonanceInfo,
}

/// Half-width [rad] of the window around a resonance phase treated as "at resonance".
pub const RESONANCE_TOLERANCE: f64 = 1e-9;
const RESONANCE_STEP: f64 = 1e-8;

fn validate(p: &CascadeParams) -> Result<()> {
    let m = p.mach;
    if !m.is_finite() {
        return Err(Error::input("mach", format!("must be a finite number, got {m}")));
    }
    if !(0.0..1.0).contains(&m) {
        return Err(Error::input("mach", format!("must satisfy 0 <= M < 1 (subsonic theory), got {m}")));
    }
    if m > 0.99 {
        return Err(Error::input("mach", format!("M = {m} is too close to 1 for this subsonic theory (limit 0.99)")));
    }
    let k = p.reduced_frequency;
    if !k.is_finite() || k <= 0.0 {
        return Err(Error::input("k", format!("reduced frequency must be finite and > 0, got {k}")));
    }
    if k > MAX_REDUCED_FREQUENCY {
        return Err(Error::input("k", format!("reduced frequency {k} is above the supported limit {MAX_REDUCED_FREQUENCY}")));
    }
    if p.points < 2 || p.points > 64 {
        return Err(Error::input("points", format!("collocation points must be between 2 and 64, got {}", p.points)));
    }
    if !p.isolated {
        if !p.interblade_phase.is_finite() {
            return Err(Error::input("sigma_deg", format!("must be a finite number, got {}", p.interblade_phase)));
        }
        let xi = p.stagger;
        if !xi.is_finite() || xi.abs() > 85f64.to_radians() {
            return Err(Error::input("stagger_deg", format!("stagger must be finite with |ξ| <= 85 deg, got {} deg", xi.to_degrees())));
        }
        let s = p.spacing;
        if !s.is_finite() || !(0.05..=1000.0).contains(&s) {
            return Err(Error::input("spacing", format!("s/c must be finite and within [0.05, 1000], got {s}")));
        }
    }
    Ok(())
}

/// Smith's kernel K(Δ), Δ = (z − z₀)/c ≠ 0, without the log correction (paper Eq. 14,
/// docs/method/cascade-theory.md §3.2; isolated: Possio limit §6/§9.3, or the exact M = 0 kernel of §6, table §9.2).
pub fn kernel(p: &CascadeParams, delta: f64) -> Result<Complex64> {
    validate(p)?;
    if !delta.is_finite() || delta == 0.0 {
        return Err(Error::input("delta", format!("must be finite and non-zero, got {delta}")));
    }
    let k = if p.isolated {
        if p.mach == 0.0 {
            IncompressibleKernel::new(p.reduced_frequency).value(delta)
        } else {
            PossioKernel::new(p.mach, p.reduced_frequency, delta.abs()).value(delta)
        }
    } else {
        let flow = Flow::new(p.mach, p.reduced_frequency, p.stagger, p.spacing, p.interblade_phase);
        CascadeKernel::new(flow)?.value(delta)
    };
    finite(k, "kernel")
}

fn finite(z: Complex64, what: &str) -> Result<Complex64> {
    if z.re.is_finite() && z.im.is_finite() {
        Ok(z)
    } else {
        Err(Error::not_converged(what, "non-finite value"))
    }
}

fn min_gap(n: usize) -> f64 {
    let (_, _, zv, zc) = points(n);
    let mut m = f64::INFINITY;
    for a in &zc {
        for b in &zv {
            m = m.min((a - b).abs());
        }
    }
    m
}

/// Isolated flat plate by the collocation scheme (§4) with the isolated kernels (exact kernel
/// of §6 at M = 0, Possio β-quadrature for M > 0). `cascade_coefficients` uses this for
/// M > 0; at M = 0 it returns Theodorsen's closed form, which this reproduces (test T2).
pub fn isolated_collocation(mach: f64, k: f64, n: usize) -> Result<Coefficients> {
    let p = CascadeParams { mach, reduced_frequency: k, isolated: true, points: n, ..Default::default() };
    validate(&p)?;
    let (_, _, zv, zc) = points(n);
    let mut kraw = vec![Complex64::new(0.0, 0.0); n * n];
    if mach == 0.0 {
        let ker = IncompressibleKernel::new(k);
        for i in 0..n {
            for j in 0..n {
                kraw[i * n + j] = ker.value(zc[i] - zv[j]);
            }
        }
    } else {
        let ker = PossioKernel::new(mach, k, min_gap(n));
        for i in 0..n {
            for j in 0..n {
                kraw[i * n + j] = ker.value(zc[i] - zv[j]);
            }
        }
    }
    solve(kraw, mach, 2.0 * k, n)
}

fn cascade_at(p: &CascadeParams, sigma: f64, col: &Collocation) -> Result<Coefficients> {
    let flow = Flow::new(p.mach, p.reduced_frequency, p.stagger, p.spacing, sigma);
    let ker = CascadeKernel::new(flow)?;
    col.solve(ker.matrix_in(col))
}

/// Resonance interblade phases [rad, wrapped to (−π, π], ascending] of §5: the wrapped images of
/// σ_res = 2πr + λ(s/c)M(M sin ξ ∓ B_C)/B² (every r gives the same two images). Empty at M = 0
/// (no acoustic resonance) or for invalid inputs.
pub fn resonance_phases(mach: f64, reduced_frequency: f64, stagger: f64, spacing: f64) -> Vec<f64> {
    if !(mach.is_finite() && reduced_frequency.is_finite() && stagger.is_finite() && spacing.is_finite())
        || !(mach > 0.0 && mach < 1.0 && reduced_frequency > 0.0 && spacing > 0.0)
    {
        return vec![];
    }
    match resonance_pair(mach, 2.0 * reduced_frequency, stagger, spacing) {
        None => vec![],
        Some((a, b)) => {
            let mut v = vec![wrap_pi(a), wrap_pi(b)];
            v.sort_by(|x, y| x.total_cmp(y));
            if (v[1] - v[0]).abs() < 1e-15 {
                v.pop();
            }
            v
        }
    }
}

/// Acoustic modes r (relative to the given σ) with E_r < 0 (§2, §5).
fn cut_on_modes(p: &CascadeParams) -> Vec<i64> {
    let lambda = 2.0 * p.reduced_frequency;
    let Some((lo, hi)) = resonance_pair(p.mach, lambda, p.stagger, p.spacing) else {
        return vec![];
    };
    let flow = Flow::new(p.mach, p.reduced_frequency, p.stagger, p.spacing, 0.0);
    let sig = p.interblade_phase;
    let r_lo = ((sig - hi) / (2.0 * PI)).floor() as i64 - 1;
    let r_hi = ((sig - lo) / (2.0 * PI)).ceil() as i64 + 1;
    (r_lo..=r_hi)
        .filter(|&r| {
            let beta = (sig - 2.0 * PI * r as f64) / p.spacing;
            flow.e_of(beta) < 0.0
        })
        .collect()
}

/// The cascade (non-isolated) coefficients and resonance report of `cascade_coefficients` for
/// validated `p`, with the σ-independent collocation context `col` of (M, λ = 2k, N).
fn cascade_with(p: &CascadeParams, col: &Collocation) -> Result<(Coefficients, ResonanceInfo)> {
    let k = p.reduced_frequency;
    let phases = resonance_phases(p.mach, k, p.stagger, p.spacing);
    let sig = wrap_pi(p.interblade_phase);
    let mut near = None;
    for &ph in &phases {
        let d = wrap_pi(sig - ph);
        if d.abs() < RESONANCE_TOLERANCE {
            near = Some((ph, if d < 0.0 { -1.0 } else { 1.0 }));
        }
    }
    let c = match near {
        None => cascade_at(p, sig, col)?,
        Some((ph, side)) => {
            let c1 = cascade_at(p, ph + side * RESONANCE_STEP, col)?;
            let c4 = cascade_at(p, ph + side * 4.0 * RESONANCE_STEP, col)?;
            let ex = |a: Complex64, b: Complex64| 2.0 * a - b;
            Coefficients {
                l_h: ex(c1.l_h, c4.l_h),
                l_delta: ex(c1.l_delta, c4.l_delta),
                m_h: ex(c1.m_h, c4.m_h),
                m_delta: ex(c1.m_delta, c4.m_delta),
            }
        }
    };
    let info = ResonanceInfo {
        phases_deg: phases.iter().map(|x| x.to_degrees()).collect(),
        cut_on_modes: cut_on_modes(p),
        near_resonance: near.is_some(),
    };
    Ok((c, info))
}

fn with_c_prime(coefficients: Coefficients, resonance: ResonanceInfo, k: f64) -> Result<CascadeResult> {
    let i = Complex64::i();
    let c_prime = -coefficients.l_h / (2.0 * PI * i * k) - i * k / 2.0;
    finite(c_prime, "cascade")?;
    Ok(CascadeResult { coefficients, c_prime, resonance })
}

/// Reusable evaluation context for one (M, k, N): the σ-, stagger- and spacing-independent part
/// of the collocation scheme (points, log-correction matrix of §3.3 with F₁, wake phases of §3.2;
/// see `Collocation`) is built once, and each `coefficients(ξ, s/c, σ)` then only sets up the
/// mode sum of §3.2–§3.3 and solves (§4). Results are identical (bit for bit) to
/// `cascade_coefficients` with `isolated = false`, including the resonance extrapolation of §5.
/// `Send + Sync`: one context may serve several threads.
#[derive(Clone)]
pub struct CascadeContext {
    mach: f64,
    reduced_frequency: f64,
    points: usize,
    col: Arc<Collocation>,
}

impl CascadeContext {
    /// Context for Mach `mach`, reduced frequency `reduced_frequency` = ωc/(2W) and `points`
    /// collocation points (validated as in `cascade_coefficients`).
    pub fn new(mach: f64, reduced_frequency: f64, points: usize) -> Result<CascadeContext> {
        let p = CascadeParams { mach, reduced_frequency, points, isolated: true, ..Default::default() };
        validate(&p)?;
        let col = Collocation::cached(mach, 2.0 * reduced_frequency, points);
        Ok(CascadeContext { mach, reduced_frequency, points, col })
    }

    /// The parameters of one cascade evaluation in this context.
    pub fn params(&self, stagger: f64, spacing: f64, interblade_phase: f64) -> CascadeParams {
        CascadeParams {
            mach: self.mach,
            reduced_frequency: self.reduced_frequency,
            interblade_phase,
            stagger,
            spacing,
            isolated: false,
            points: self.points,
        }
    }

    /// `cascade_coefficients(&self.params(stagger, spacing, interblade_phase))`: stagger ξ [rad],
    /// gap-to-chord s/c, interblade phase σ [rad].
    pub fn coefficients(&self, stagger: f64, spacing: f64, interblade_phase: f64) -> Result<CascadeResult> {
        let p = self.params(stagger, spacing, interblade_phase);
        validate(&p)?;
        let (c, info) = cascade_with(&p, &self.col)?;
        with_c_prime(c, info, self.reduced_frequency)
    }
}

/// `cascade_coefficients` for each interblade phase σ in `sigmas` [rad] (replacing
/// `base.interblade_phase`), sharing the σ-independent work (`CascadeContext`). Same results,
/// bit for bit, as the one-at-a-time calls; an isolated `base` ignores σ (one evaluation, cloned).
pub fn cascade_coefficients_phases(base: &CascadeParams, sigmas: &[f64]) -> Result<Vec<CascadeResult>> {
    if base.isolated {
        let r = cascade_coefficients(base)?;
        return Ok(vec![r; sigmas.len()]);
    }
    let ctx = CascadeContext::new(base.mach, base.reduced_frequency, base.points)?;
    sigmas.iter().map(|&s| ctx.coefficients(base.stagger, base.spacing, s)).collect()
}

/// Smith's cascade coefficients (paper Eq. 16) for heave and pitch about the LE, with the
/// resonance report of §5. Isolated: Possio (M > 0) or Theodorsen's closed form (M = 0).
/// Never returns NaN/∞: bad input → `Error::Input` naming the field; an accepted but extreme
/// combination whose mode sum would need more than 20 000 explicit modes per side (very large
/// s/c·k·M/(1 − M)) → `Error::NotConverged` (use `isolated` there).
/// Cost (s/c ≈ 1, k ≤ 1): about 30–40 µs per set at N = 8 and 40–85 µs at N = 12 natively when
/// consecutive calls share the blade row (M, k, ξ, s/c, N) and differ in σ (the per-thread caches
/// of the σ-independent work hit: `Collocation::cached`, the kernel's model-tail cache), 1.4–2×
/// that for a new blade row; isolated Possio about 150–180 µs. For several σ of one blade row use
/// `cascade_coefficients_phases` or a `CascadeContext` (identical results).
pub fn cascade_coefficients(p: &CascadeParams) -> Result<CascadeResult> {
    validate(p)?;
    let k = p.reduced_frequency;
    let (coefficients, resonance) = if p.isolated {
        let c = if p.mach == 0.0 { isolated_incompressible(k) } else { isolated_collocation(p.mach, k, p.points)? };
        (c, ResonanceInfo { phases_deg: vec![], cut_on_modes: vec![], near_resonance: false })
    } else {
        let col = Collocation::cached(p.mach, 2.0 * k, p.points);
        cascade_with(p, &col)?
    };
    with_c_prime(coefficients, resonance, k)
}

fn pair(z: Complex64) -> serde_json::Value {
    serde_json::json!([z.re, z.im])
}

/// JSON for the CLI: {"l_h":[re,im],"l_delta":[re,im],"m_h":[re,im],"m_delta":[re,im],
/// "c_prime":[re,im],"resonance":{"phases_deg":[..],"cut_on_modes":[..],"near_resonance":bool}}.
pub fn cascade_report(p: &CascadeParams) -> Result<serde_json::Value> {
    let r = cascade_coefficients(p)?;
    let c = r.coefficients;
    Ok(serde_json::json!({
        "l_h": pair(c.l_h),
        "l_delta": pair(c.l_delta),
        "m_h": pair(c.m_h),
        "m_delta": pair(c.m_delta),
        "c_prime": pair(r.c_prime),
        "resonance": {
            "phases_deg": r.resonance.phases_deg,
            "cut_on_modes": r.resonance.cut_on_modes,
            "near_resonance": r.resonance.near_resonance,
        }
    }))
}

/// Equivalent lift-deficiency function C′(k) = −L_h/(2πik) − ik/2 of the isolated airfoil
/// (σ = 0) at Mach `mach` for each k (paper Fig. 2), N = 12.
pub fn c_prime_curve(mach: f64, ks: &[f64]) -> Result<Vec<Complex64>> {
    ks.iter()
        .map(|&k| {
            let p = CascadeParams { mach, reduced_frequency: k, isolated: true, ..Default::default() };
            cascade_coefficients(&p).map(|r| r.c_prime)
        })
        .collect()
}
