//! Smith's collocation scheme (paper Eq. 15, 17; cascade-theory.md §3.3, §4).
//!
//! * vortex points ψ_j = (j−1)π/N, z_j = ½(1 − cos ψ_j); collocation points ε_i = (2i−1)π/(2N),
//!   z_i = ½(1 − cos ε_i); unknowns γ_j = (Γ'_j/W)(sin ψ_j/2)Δψ (Eq. 17).
//! * K_ij = K(Δ_ij) + m(Δ_ij)[ln(4|Δ_ij|) + 2Σ_{n=1}^{N−1} cos nε_i cos nψ_j / n], Δ_ij = z_i − z_j,
//!   with the exact log multiplier of §3.3
//!   m(Δ) = (iλ/2πB) e^{−iλΔ} F₁(λΔ),
//!   F₁(x) = 1 + M²[J₀(y)e^{ix/B²} − 1] − iM J₁(y) e^{ix/B²} − Mx ∫₀¹ e^{ixu/B²} J₁(Mxu/B²) du, y = Mx/B².
//! * right-hand sides (Eq. 15, w/W = 2ik(h/c + δz/c) + δ): bending w/W = 1 (per unit plate
//!   velocity/W, multiplied by iλ afterwards), pitch about the LE w/W = 1 + iλz_i.
//! * L/(ρW²c) = −Σ_j γ_j, M_LE/(ρW²c²) = −Σ_j z_j γ_j.

use super::cascade::Coefficients;
use super::cascade_bessel::{j0, j1};
use super::cascade_isolated::gauss_legendre01;
use crate::error::{Error, Result};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Vortex (element) and collocation points of §4.
pub fn points(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let nf = n as f64;
    let psi: Vec<f64> = (0..n).map(|j| j as f64 * PI / nf).collect();
    let eps: Vec<f64> = (0..n).map(|i| (2.0 * i as f64 + 1.0) * PI / (2.0 * nf)).collect();
    let zv = psi.iter().map(|p| 0.5 * (1.0 - p.cos())).collect();
    let zc = eps.iter().map(|e| 0.5 * (1.0 - e.cos())).collect();
    (psi, eps, zv, zc)
}

/// Exact log multiplier F₁(x) of §3.3 (Fromme–Golberg form of Possio's kernel).
pub struct LogMultiplier {
    mach: f64,
    b2: f64,
    gx: Vec<f64>,
    gw: Vec<f64>,
}

impl LogMultiplier {
    pub fn new(mach: f64, lambda: f64) -> Self {
        let b2 = 1.0 - mach * mach;
        let n = if mach == 0.0 { 0 } else { (16.0f64).max((lambda / b2 * 1.5).ceil() + 8.0) as usize };
        let (gx, gw) = if n > 0 { gauss_legendre01(n.min(200)) } else { (vec![], vec![]) };
        LogMultiplier { mach, b2, gx, gw }
    }
    pub fn f1(&self, x: f64) -> C {
        let m = self.mach;
        if m == 0.0 {
            return C::new(1.0, 0.0);
        }
        let y = m * x / self.b2;
        let ph = C::from_polar(1.0, x / self.b2);
        let mut integral = C::new(0.0, 0.0);
        for (u, w) in self.gx.iter().zip(&self.gw) {
            integral += w * C::from_polar(1.0, x * u / self.b2) * j1(y * u);
        }
        1.0 + m * m * (j0(y) * ph - 1.0) - C::i() * m * j1(y) * ph - m * x * integral
    }
}

/// Assemble the corrected collocation matrix from raw kernel values `kraw` (row i, column j),
/// solve for heave and pitch, return the coefficients of §1.
pub fn solve(kraw: Vec<C>, mach: f64, lambda: f64, n: usize) -> Result<Coefficients> {
    let (psi, eps, zv, zc) = points(n);
    let b = (1.0 - mach * mach).sqrt();
    let lm = LogMultiplier::new(mach, lambda);
    let i = C::i();
    let mut a = kraw;
    for ii in 0..n {
        for jj in 0..n {
            let delta = zc[ii] - zv[jj];
            let mut series = 0.0;
            for m in 1..n {
                let mf = m as f64;
                series += (mf * eps[ii]).cos() * (mf * psi[jj]).cos() / mf;
            }
            let bracket = (4.0 * delta.abs()).ln() + 2.0 * series;
            let mult = i * lambda / (2.0 * PI * b) * C::from_polar(1.0, -lambda * delta) * lm.f1(lambda * delta);
            a[ii * n + jj] += mult * bracket;
        }
    }
    // right-hand sides
    let mut rhs = vec![C::new(0.0, 0.0); 2 * n];
    for ii in 0..n {
        rhs[2 * ii] = C::new(1.0, 0.0);
        rhs[2 * ii + 1] = 1.0 + i * lambda * zc[ii];
    }
    lu_solve(&mut a, &mut rhs, n, 2)?;
    let mut lb = C::new(0.0, 0.0);
    let mut mb = C::new(0.0, 0.0);
    let mut lt = C::new(0.0, 0.0);
    let mut mt = C::new(0.0, 0.0);
    for jj in 0..n {
        lb -= rhs[2 * jj];
        mb -= zv[jj] * rhs[2 * jj];
        lt -= rhs[2 * jj + 1];
        mt -= zv[jj] * rhs[2 * jj + 1];
    }
    let il = i * lambda;
    let c = Coefficients { l_h: il * lb, l_delta: lt, m_h: il * mb, m_delta: mt };
    for z in [c.l_h, c.l_delta, c.m_h, c.m_delta] {
        if !(z.re.is_finite() && z.im.is_finite()) {
            return Err(Error::not_converged("cascade collocation", "non-finite coefficients"));
        }
    }
    Ok(c)
}

/// Dense LU with partial pivoting; `b` holds `nrhs` right-hand sides interleaved (b[i*nrhs + k]).
fn lu_solve(a: &mut [C], b: &mut [C], n: usize, nrhs: usize) -> Result<()> {
    for col in 0..n {
        let mut piv = col;
        let mut best = a[col * n + col].norm();
        for r in col + 1..n {
            let v = a[r * n + col].norm();
            if v > best {
                best = v;
                piv = r;
            }
        }
        if !(best > 1e-300) || !best.is_finite() {
            return Err(Error::not_converged("cascade collocation", "singular kernel matrix"));
        }
        if piv != col {
            for c in 0..n {
                a.swap(col * n + c, piv * n + c);
            }
            for k in 0..nrhs {
                b.swap(col * nrhs + k, piv * nrhs + k);
            }
        }
        let inv = 1.0 / a[col * n + col];
        for r in col + 1..n {
            let f = a[r * n + col] * inv;
            if f == C::new(0.0, 0.0) {
                continue;
            }
            for c in col + 1..n {
                let t = a[col * n + c];
                a[r * n + c] -= f * t;
            }
            for k in 0..nrhs {
                let t = b[col * nrhs + k];
                b[r * nrhs + k] -= f * t;
            }
        }
    }
    for col in (0..n).rev() {
        for k in 0..nrhs {
            let mut s = b[col * nrhs + k];
            for c in col + 1..n {
                s -= a[col * n + c] * b[c * nrhs + k];
            }
            b[col * nrhs + k] = s / a[col * n + col];
        }
    }
    Ok(())
}
