//! Smith's cascade waves (docs/method/cascade-theory.md §2, §3.2, §5; paper Eq. 13):
//! disturbances ∝ exp i(λt + αx + βy) with β_r = (σ − 2πr)/(s/c), λ = ωc/W = 2k.
//!
//! Acoustic waves: M²(λ + α cos ξ + β sin ξ)² = α² + β², roots
//! α = D ± √(−E)/B_C², D = M²(λ + β sin ξ) cos ξ / B_C², E = β² − M²(λ² + β² + 2λβ sin ξ),
//! written here as α_d = D + iΦ/B_C², α_u = D − iΦ/B_C² with Φ = √E (E > 0, cut-off) or
//! Φ = i√(−E) (E < 0, cut-on): the causal assignment of §2.
//! Upwash amplitude of the wave at chordwise offset Δ (§3.2):
//! w_r(Δ) = A e^{iκΔ}/(s/c),  A = −ν²/(B_C²(α_d − α_u)(λ + κ)) = −ν²/(2iΦ(λ + κ)),
//! κ = α cos ξ + β sin ξ, ν = β cos ξ − α sin ξ (upstream wave for Δ < 0, downstream for Δ > 0).

use num_complex::Complex64;
use std::f64::consts::PI;

/// Mean-flow and cascade parameters in the nondimensional form of §2 (lengths / c).
#[derive(Clone, Copy, Debug)]
pub struct Flow {
    pub mach: f64,
    /// λ = ωc/W = 2k
    pub lambda: f64,
    pub sin_xi: f64,
    pub cos_xi: f64,
    /// B = √(1 − M²)
    pub b: f64,
    /// B_C² = 1 − M² cos² ξ
    pub bc2: f64,
    /// s/c
    pub spacing: f64,
    /// σ wrapped to (−π, π]
    pub sigma: f64,
}

impl Flow {
    pub fn new(mach: f64, k: f64, stagger: f64, spacing: f64, sigma: f64) -> Flow {
        let (sin_xi, cos_xi) = stagger.sin_cos();
        Flow {
            mach,
            lambda: 2.0 * k,
            sin_xi,
            cos_xi,
            b: (1.0 - mach * mach).sqrt(),
            bc2: 1.0 - mach * mach * cos_xi * cos_xi,
            spacing,
            sigma: wrap_pi(sigma),
        }
    }

    /// E(β) = β² − M²(λ² + β² + 2λβ sin ξ) (§2); E < 0 ⇔ the acoustic pair is cut on.
    pub fn e_of(&self, beta: f64) -> f64 {
        let m2 = self.mach * self.mach;
        beta * beta - m2 * (self.lambda * self.lambda + beta * beta + 2.0 * self.lambda * beta * self.sin_xi)
    }

    /// β_r = (σ − 2πr)/(s/c) for the wrapped σ.
    pub fn beta_r(&self, r: i64) -> f64 {
        (self.sigma - 2.0 * PI * r as f64) / self.spacing
    }

    /// Upstream and downstream wave data (A_u, κ_u, A_d, κ_d) for wavenumber β and root Φ
    /// (Φ² = E; complex β and Φ are allowed for the analytic continuation used by the
    /// Kummer acceleration).
    pub fn waves(&self, beta: Complex64, phi: Complex64) -> Waves {
        let m2 = self.mach * self.mach;
        let i = Complex64::i();
        let d = m2 * (self.lambda + beta * self.sin_xi) * self.cos_xi / self.bc2;
        let alpha_d = d + i * phi / self.bc2;
        let alpha_u = d - i * phi / self.bc2;
        let kappa_d = alpha_d * self.cos_xi + beta * self.sin_xi;
        let kappa_u = alpha_u * self.cos_xi + beta * self.sin_xi;
        let nu_d = beta * self.cos_xi - alpha_d * self.sin_xi;
        let nu_u = beta * self.cos_xi - alpha_u * self.sin_xi;
        let two_i_phi = 2.0 * i * phi;
        Waves {
            a_u: -nu_u * nu_u / (two_i_phi * (self.lambda + kappa_u)),
            kappa_u,
            a_d: -nu_d * nu_d / (two_i_phi * (self.lambda + kappa_d)),
            kappa_d,
        }
    }

    /// Wave data for a real β with the causal root of §2.
    pub fn waves_real(&self, beta: f64) -> Waves {
        let e = self.e_of(beta);
        let phi = if e >= 0.0 { Complex64::new(e.sqrt(), 0.0) } else { Complex64::new(0.0, (-e).sqrt()) };
        self.waves(Complex64::new(beta, 0.0), phi)
    }

    /// Closed-form sum of the vorticity (wake) waves over r (§3.2):
    /// V = (λ/2) sinh X / (cosh X − cos Y), X = λ (s/c) cos ξ, Y = λ (s/c) sin ξ + σ,
    /// evaluated as (λ/2)(1 − e^{−2X})/(1 + e^{−2X} − 2e^{−X} cos Y) (no overflow).
    pub fn wake_v(&self) -> f64 {
        let x = self.lambda * self.spacing * self.cos_xi;
        let y = self.lambda * self.spacing * self.sin_xi + self.sigma;
        let e1 = (-x).exp();
        let e2 = e1 * e1;
        0.5 * self.lambda * (-(-2.0 * x).exp_m1()) / (1.0 + e2 - 2.0 * e1 * y.cos())
    }
}

#[derive(Clone, Copy, Debug)]
pub struct Waves {
    pub a_u: Complex64,
    pub kappa_u: Complex64,
    pub a_d: Complex64,
    pub kappa_d: Complex64,
}

/// Wrap an angle to (−π, π].
pub fn wrap_pi(a: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let mut w = a - two_pi * (a / two_pi).round();
    if w <= -PI {
        w += two_pi;
    }
    if w > PI {
        w -= two_pi;
    }
    w
}

/// Acoustic resonance (cut-off) interblade phases of §5 for r = 0:
/// σ_res = λ (s/c) M (M sin ξ ∓ B_C)/B²; mode r cuts on for σ − 2πr strictly between them.
/// Returns (σ₋, σ₊) unwrapped; None at M = 0 (no acoustic resonance: the β = 0 term vanishes).
pub fn resonance_pair(mach: f64, lambda: f64, stagger: f64, spacing: f64) -> Option<(f64, f64)> {
    if mach.is_nan() || mach <= 0.0 {
        return None;
    }
    let (sn, cs) = stagger.sin_cos();
    let b2 = 1.0 - mach * mach;
    let bc = (1.0 - mach * mach * cs * cs).sqrt();
    let f = lambda * spacing * mach / b2;
    Some((f * (mach * sn - bc), f * (mach * sn + bc)))
}
