//! Isolated-airfoil kernels: the s/c → ∞ limit of Smith's kernel (docs/method/cascade-theory.md §6, §9.3).
//!
//! * M > 0 (Possio): (1/(s/c)) Σ_r → (1/2π)∫dβ, stagger irrelevant (ξ = 0), A(β) even, so
//!   K(Δ) = (1/π) ∫₀^∞ A(β) e^{iκ(β)Δ} dβ + H(Δ)(λ/2) e^{−iλΔ}  (V → λ/2 as s → ∞).
//!   With β* = Mλ/B the branch point, the cut-on part uses β = β* sin θ and the cut-off part
//!   β = β* cosh t (§6; table §9.3), which remove the 1/√ singularities:
//!   With ξ = 0, B_C² = B², D = M²λ/B², Φ² = E = B²β² − M²λ²:
//!   A dβ = β²/(2B(λ + κ)) dθ, κ = D ∓ Mλ cos θ/B² (cut-on, d/u);
//!   A dβ = −β²/(2iB(λ + κ)) dt, κ = D ± iMλ sinh t/B² (cut-off, d/u).
//!   Both are integrated with composite Gauss–Legendre rules (geometric panels near t = 0).
//! * M = 0: the exact kernel of §6 (table §9.2),
//!   K(Δ) = (1/2π)[1/Δ − iλ ∫₀^∞ e^{−iλζ}/(Δ − ζ) dζ] = (1/2π)[1/Δ + iλ e^{−iλΔ} J],
//!   J = E₁(iλ|Δ|) = −Ci(a) + i(Si(a) − π/2) for Δ < 0, J = −Ci(a) − i(Si(a) + π/2) for Δ > 0, a = λ|Δ|.

use num_complex::Complex64;
use std::f64::consts::{FRAC_PI_2, PI};

type C = Complex64;

/// Gauss–Legendre nodes and weights on [0, 1] (the one rule of `quadrature`, kept per order).
pub fn gauss_legendre01(n: usize) -> (Vec<f64>, Vec<f64>) {
    crate::quadrature::gauss_legendre_cached(n).iter().copied().unzip()
}

const GL_POINTS: usize = 10;
const PANEL_MAX: f64 = 0.5;

/// Possio kernel by β-quadrature (M > 0).
pub struct PossioKernel {
    lambda: f64,
    /// e^{iDΔ} factor, D = M²λ/B²
    d: f64,
    ml: f64,
    /// cut-on nodes: (Mλ cos θ, weight·A_u, weight·A_d)
    on: Vec<(f64, C, C)>,
    /// cut-off nodes: (Mλ sinh t, weight·A_u, weight·A_d)
    off: Vec<(f64, C, C)>,
}

impl PossioKernel {
    /// `delta_min` = smallest |Δ| that will be evaluated (sets the quadrature range).
    pub fn new(mach: f64, k: f64, delta_min: f64) -> PossioKernel {
        Self::with_rule(mach, k, delta_min, GL_POINTS, PANEL_MAX)
    }

    /// As `new` with `n_gl` Gauss points per panel and cut-off panels of at most `h_max` in t.
    pub fn with_rule(mach: f64, k: f64, delta_min: f64, n_gl: usize, h_max: f64) -> PossioKernel {
        let lambda = 2.0 * k;
        let b = (1.0 - mach * mach).sqrt();
        let ml = mach * lambda;
        let bstar = ml / b;
        // ξ = 0: B_C² = B², D = M²λ/B², κ = D ± iΦ/B²
        let b2 = b * b;
        let d = mach * mach * lambda / b2;
        let i = C::i();
        let (gx, gw) = gauss_legendre01(n_gl);
        // cut-on: θ ∈ [0, π/2]
        let mut on = Vec::new();
        let n_on = 1 + (ml / 3.0).ceil() as usize;
        for pnl in 0..n_on {
            let (t0, t1) = (FRAC_PI_2 * pnl as f64 / n_on as f64, FRAC_PI_2 * (pnl + 1) as f64 / n_on as f64);
            for (x, w) in gx.iter().zip(&gw) {
                let th = t0 + (t1 - t0) * x;
                let wt = (t1 - t0) * w;
                let beta = bstar * th.sin();
                let mc = ml * th.cos() / b2;
                let kd = d - mc;
                let ku = d + mc;
                let num = beta * beta / (2.0 * b);
                on.push((mc, C::new(wt * num / (lambda + ku), 0.0), C::new(wt * num / (lambda + kd), 0.0)));
            }
        }
        // cut-off: t ∈ [0, T], exp(−Mλ sinh t |Δ|) < e^{−45} beyond T
        let t_max = (45.0 * b * b / (ml * delta_min.max(1e-12))).asinh() + 0.5;
        let mut edges = vec![0.0];
        let mut h = 0.01;
        while *edges.last().unwrap() < t_max {
            let next = (edges.last().unwrap() + h).min(t_max);
            edges.push(next);
            h = (2.0 * h).min(h_max);
        }
        let mut off = Vec::new();
        for win in edges.windows(2) {
            let (t0, t1) = (win[0], win[1]);
            for (x, w) in gx.iter().zip(&gw) {
                let t = t0 + (t1 - t0) * x;
                let wt = (t1 - t0) * w;
                let beta = bstar * t.cosh();
                let ms = ml * t.sinh() / b2;
                let num = -beta * beta / (2.0 * i * b);
                let ad = wt * num / (lambda + d + i * ms);
                let au = wt * num / (lambda + d - i * ms);
                off.push((ms, au, ad));
            }
        }
        PossioKernel { lambda, d, ml, on, off }
    }

    /// K(Δ) without log correction, Δ ≠ 0.
    pub fn value(&self, delta: f64) -> C {
        let mut s = C::new(0.0, 0.0);
        let down = delta > 0.0;
        for &(mc, au, ad) in &self.on {
            // κ_d = D − Mλcosθ, κ_u = D + Mλcosθ ; common factor e^{iDΔ} applied below
            if down {
                s += ad * C::from_polar(1.0, -mc * delta);
            } else {
                s += au * C::from_polar(1.0, mc * delta);
            }
        }
        let ad_abs = delta.abs();
        for &(ms, au, ad) in &self.off {
            let e = (-ms * ad_abs).exp();
            if e < 1e-20 {
                break; // nodes are ordered in t and ms = Mλ sinh t/B² increases
            }
            s += if down { ad } else { au } * e;
        }
        let _ = self.ml;
        let mut k = s * C::from_polar(1.0, self.d * delta) / PI;
        if down {
            k += 0.5 * self.lambda * C::from_polar(1.0, -self.lambda * delta);
        }
        k
    }
}

/// Exact isolated incompressible kernel (M = 0), §6 (table §9.2).
pub struct IncompressibleKernel {
    lambda: f64,
}

impl IncompressibleKernel {
    pub fn new(k: f64) -> Self {
        IncompressibleKernel { lambda: 2.0 * k }
    }
    pub fn value(&self, delta: f64) -> C {
        let i = C::i();
        let a = self.lambda * delta.abs();
        let (si, ci) = sici(a);
        let j = if delta > 0.0 { C::new(-ci, -(si + FRAC_PI_2)) } else { C::new(-ci, si - FRAC_PI_2) };
        (C::new(1.0 / delta, 0.0) + i * self.lambda * C::from_polar(1.0, -self.lambda * delta) * j) / (2.0 * PI)
    }
}

/// Sine and cosine integrals Si(x), Ci(x), x > 0 (series for x ≤ 4, continued fraction for
/// E₁(ix) beyond, as in Numerical Recipes' `cisi`).
pub fn sici(x: f64) -> (f64, f64) {
    const EULER: f64 = 0.577_215_664_901_532_9;
    if x <= 4.0 {
        let x2 = x * x;
        let mut si = x;
        let mut term = x; // (−1)^n x^{2n+1}/(2n+1)!
        let mut ci = 0.0;
        let mut termc = 1.0; // (−1)^n x^{2n}/(2n)!
        for n in 1..60 {
            let nf = n as f64;
            termc *= -x2 / ((2.0 * nf - 1.0) * (2.0 * nf));
            ci += termc / (2.0 * nf);
            term *= -x2 / ((2.0 * nf) * (2.0 * nf + 1.0));
            si += term / (2.0 * nf + 1.0);
            if term.abs() < 1e-18 && termc.abs() < 1e-18 {
                break;
            }
        }
        (si, EULER + x.ln() + ci)
    } else {
        // modified Lentz for E1(ix) = e^{−ix} · 1/(1+ix − 1/(3+ix − 4/(5+ix − …)))
        let tiny = 1e-300;
        let mut b = C::new(1.0, x);
        let mut c = C::new(1.0 / tiny, 0.0);
        let mut d = C::new(1.0, 0.0) / b;
        let mut h = d;
        for it in 2..200 {
            let a = -((it - 1) as f64).powi(2);
            b += C::new(2.0, 0.0);
            d = C::new(1.0, 0.0) / (a * d + b);
            c = b + a / c;
            let del = c * d;
            h *= del;
            if (del - 1.0).norm() < 1e-16 {
                break;
            }
        }
        let e1 = C::from_polar(1.0, -x) * h;
        (FRAC_PI_2 + e1.im, -e1.re)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn sici_values() {
        let (s, c) = sici(1.0);
        assert!((s - 0.946_083_070_367_183).abs() < 1e-14);
        assert!((c - 0.337_403_922_900_968_1).abs() < 1e-14);
        let (s4, c4) = sici(4.0);
        let (s4b, c4b) = sici(4.0 + 1e-13);
        assert!((s4 - s4b).abs() < 1e-11 && (c4 - c4b).abs() < 1e-11);
        let (s, c) = sici(10.0);
        assert!((s - 1.658_347_594_218_874).abs() < 1e-13);
        assert!((c + 0.045_456_433_004_455_37).abs() < 1e-13);
    }
    #[test]
    fn possio_quadrature_converged() {
        for &(m, k) in &[(0.5, 0.05), (0.5, 1.0), (0.8, 2.0), (0.05, 0.5)] {
            let a = PossioKernel::new(m, k, 0.002);
            let b = PossioKernel::with_rule(m, k, 0.002, 24, 0.1);
            for &d in &[-0.9, -0.2, -0.01, -0.002, 0.002, 0.01, 0.2, 0.9] {
                let (x, y) = (a.value(d), b.value(d));
                assert!((x - y).norm() < 1e-12 * (1.0 + y.norm()), "M={m} k={k} Δ={d}: {x} vs {y}");
            }
        }
    }
    #[test]
    fn gauss_legendre_integrates_polynomials() {
        let (x, w) = gauss_legendre01(12);
        let s: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(21)).sum();
        assert!((s - 1.0 / 22.0).abs() < 1e-14);
    }
}
