//! Smith's collocation scheme (paper Eq. 15, 17; docs/method/cascade-theory.md §3.3, §4).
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
//! * everything above except K(Δ_ij) depends on (M, λ, N) only (not on σ, ξ or s/c): it is built
//!   once per (M, λ, N) as a `Collocation` (kept in a small per-thread cache) and reused.

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas' subscripts

use crate::aero::bessel::{j0, j1};
use crate::aero::coefficients::Coefficients;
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
///
/// With a = x/B² every term is an entire function of a:
/// F₁ = 1 + M²(J₀(Ma)e^{ia} − 1) − iM J₁(Ma)e^{ia} − MB² a ∫₀¹ e^{iau} J₁(Mau) du,
/// evaluated from its Taylor series Σ φ_n aⁿ while (1 + M)|a| ≤ 6 (≤ 3 digits of cancellation),
/// otherwise with Gauss–Legendre quadrature of the integral.
pub struct LogMultiplier {
    mach: f64,
    b2: f64,
    /// Taylor coefficients φ_0 … φ_{F1_TERMS} of F₁ in a (they depend on M alone: `taylor_of`)
    phi: std::rc::Rc<[C]>,
    /// the series' last order used at this λ
    terms: usize,
    /// Order of the [0, 1] Gauss–Legendre rule of `f1` beyond the series range (0: λ keeps every
    /// |a| in the series range); the rule is the cached one, taken when a value needs it.
    nodes: usize,
}

const F1_TERMS: usize = 48;

/// Mach numbers whose Taylor coefficients of F₁ are kept per thread (`taylor_of`): at least the
/// loaded strips of an operating point, which the p-k iteration visits at every trial frequency.
const TAYLOR_SLOTS: usize = 16;

thread_local! {
    static TAYLOR: std::cell::RefCell<Vec<(u64, std::rc::Rc<[C]>)>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// φ_n, n = 0 … F1_TERMS, of F₁ = Σ φ_n aⁿ at Mach `mach` > 0, from the series of J₀(Ma), J₁(Ma)
/// and e^{ia} (each φ_n is a finite sum over orders ≤ n, so the first terms are the same for any
/// truncation): computed once per Mach and thread and shared by every λ.
fn taylor_of(mach: f64) -> std::rc::Rc<[C]> {
    TAYLOR.with(|c| {
        let mut v = c.borrow_mut();
        if let Some(pos) = v.iter().position(|e| e.0 == mach.to_bits()) {
            let e = v.remove(pos);
            v.push(e.clone());
            return e.1;
        }
        let n = F1_TERMS;
        let b2 = 1.0 - mach * mach;
        let h = 0.5 * mach;
        let mut j0c = vec![0.0; n + 2];
        let mut j1c = vec![0.0; n + 2];
        let mut t0 = 1.0; // (−1)^m h^{2m}/(m!)²
        let mut t1 = h; // (−1)^m h^{2m+1}/(m!(m+1)!)
        let mut m = 0;
        while 2 * m <= n {
            if 2 * m <= n + 1 {
                j0c[2 * m] = t0;
            }
            j1c[2 * m + 1] = t1;
            let mf = (m + 1) as f64;
            t0 *= -h * h / (mf * mf);
            t1 *= -h * h / (mf * (mf + 1.0));
            m += 1;
        }
        let mut ec = vec![C::new(0.0, 0.0); n + 2];
        let mut t = C::new(1.0, 0.0);
        for l in 0..n + 2 {
            ec[l] = t;
            t *= C::i() / (l + 1) as f64;
        }
        let conv = |a: &[f64]| -> Vec<C> { (0..n + 1).map(|k| (0..=k).map(|j| a[j] * ec[k - j]).sum()).collect() };
        let p0 = conv(&j0c);
        let p1 = conv(&j1c);
        let mut phi = vec![C::new(0.0, 0.0); n + 1];
        phi[0] = C::new(1.0, 0.0);
        for k in 1..=n {
            phi[k] = mach * mach * p0[k] - C::i() * mach * p1[k] - mach * b2 * p1[k - 1] / k as f64;
        }
        let phi: std::rc::Rc<[C]> = phi.into();
        if v.len() >= TAYLOR_SLOTS {
            v.remove(0);
        }
        v.push((mach.to_bits(), phi.clone()));
        phi
    })
}

impl LogMultiplier {
    pub fn new(mach: f64, lambda: f64) -> Self {
        let b2 = 1.0 - mach * mach;
        if mach == 0.0 {
            return LogMultiplier { mach, b2, phi: std::rc::Rc::new([]), terms: 0, nodes: 0 };
        }
        // |φ_n| ≲ (1+M)ⁿ/n!, so the series is truncated where ((1+M)|a|_max)ⁿ/n! < 1e−17
        // (|a| ≤ λ/B² since |Δ| ≤ 1; series used up to (1+M)|a| = 6)
        let amax = lambda / b2;
        let xe = ((1.0 + mach) * amax).min(6.0);
        let mut n = 8;
        let mut term = 1.0;
        for j in 1..=F1_TERMS {
            term *= xe / j as f64;
            n = j;
            if term < 1e-17 && j >= 8 {
                break;
            }
        }
        let nodes = if (1.0 + mach) * amax > 6.0 { ((amax * 1.5).ceil() as usize + 16).min(400) } else { 0 };
        LogMultiplier { mach, b2, phi: taylor_of(mach), terms: n, nodes }
    }

    /// Whether F₁(x) is beyond the series range (and so needs the integral), a = x/B².
    fn needs_quadrature(&self, x: f64) -> bool {
        self.mach != 0.0 && self.nodes > 0 && (1.0 + self.mach) * (x / self.b2).abs() > 6.0
    }

    /// F₁ given its integral term M x ∫₀¹ e^{iau} J₁(Mau) du, a = x/B².
    fn with_integral(&self, a: f64, integral_term: C) -> C {
        let (m, y, ph) = (self.mach, self.mach * a, C::from_polar(1.0, a));
        1.0 + m * m * (j0(y) * ph - 1.0) - C::i() * m * j1(y) * ph - integral_term
    }

    pub fn f1(&self, x: f64) -> C {
        let m = self.mach;
        if m == 0.0 {
            return C::new(1.0, 0.0);
        }
        let a = x / self.b2;
        if !self.needs_quadrature(x) {
            let mut s = C::new(0.0, 0.0);
            for c in self.phi[..=self.terms].iter().rev() {
                s = s * a + c;
            }
            return s;
        }
        let y = m * a;
        let mut integral = C::new(0.0, 0.0);
        for &(u, w) in crate::quadrature::gauss_legendre_cached(self.nodes).iter() {
            integral += w * C::from_polar(1.0, a * u) * j1(y * u);
        }
        self.with_integral(a, m * x * integral)
    }

    /// `f1` at every x of `xs`. Where the quadrature is needed, the integral is
    /// ∫₀¹ e^{iau} J₁(Mau) du = G(|a|)/|a| (conjugated for a < 0: J₁ is odd),
    /// G(A) = ∫₀^A e^{it} J₁(Mt) dt, accumulated once along the sorted |a| in pieces of at most
    /// 3/(1+M) (the integrand's phase rate is at most 1 + M) with Gauss–Legendre rules of
    /// 2.5(1+M)h + 5 points: the pairs share one pass instead of each taking 1.5|a|_max + 16 nodes.
    pub fn f1_many(&self, xs: &[f64]) -> Vec<C> {
        let m = self.mach;
        let mut out: Vec<C> = xs.iter().map(|&x| if self.needs_quadrature(x) { C::new(0.0, 0.0) } else { self.f1(x) }).collect();
        let mut far: Vec<(f64, usize)> =
            xs.iter().enumerate().filter(|&(_, &x)| self.needs_quadrature(x)).map(|(k, &x)| ((x / self.b2).abs(), k)).collect();
        far.sort_by(|p, q| p.0.total_cmp(&q.0));
        let rate = 1.0 + m;
        let h_max = 3.0 / rate;
        let (mut at, mut g) = (0.0f64, C::new(0.0, 0.0));
        for (a_abs, k) in far {
            while at < a_abs {
                let h = (a_abs - at).min(h_max);
                let n = ((2.5 * rate * h).ceil() as usize + 5).min(16);
                let mut piece = C::new(0.0, 0.0);
                for &(u, w) in crate::quadrature::gauss_legendre_cached(n).iter() {
                    let t = at + h * u;
                    piece += w * C::from_polar(1.0, t) * j1(m * t);
                }
                g += h * piece;
                at = if at + h < a_abs { at + h } else { a_abs };
            }
            let a = xs[k] / self.b2;
            let g_a = if a < 0.0 { g.conj() } else { g };
            // M x ∫₀¹… = M B² G(|a|) for a > 0 and M B² conj G(|a|) for a < 0 (x = aB²)
            out[k] = self.with_integral(a, m * self.b2 * g_a);
        }
        out
    }
}

/// Everything of the collocation scheme (§4) that depends only on (M, λ, N), not on the
/// interblade phase, stagger or spacing: the points, the pair offsets Δ_ij, the log-correction
/// term m(Δ_ij)[ln(4|Δ_ij|) + 2Σ cos nε_i cos nψ_j/n] of §3.3 (F₁ and its Gauss nodes included),
/// the wake phases e^{−iλΔ_ij} of §3.2 and the right-hand sides. Built once per (M, λ, N) and
/// shared by every σ, ξ and s/c (see `Collocation::cached`).
pub struct Collocation {
    pub n: usize,
    pub mach: f64,
    pub lambda: f64,
    /// vortex points z_j (§4)
    pub zv: Vec<f64>,
    /// collocation points z_i (§4)
    pub zc: Vec<f64>,
    /// row-major Δ_ij = z_i − z_j (rows = collocation points)
    pub delta: Vec<f64>,
    /// for a pair with Δ < 0, the index of its mirror pair (1 − z_i, 1 − z_j) (Δ > 0; the
    /// cos-spaced sets of §4 are symmetric), used to reuse the polylogarithms of §3.3
    pub partner: Vec<Option<usize>>,
    /// e^{−iλΔ_ij} for Δ > 0 (zero otherwise): the phase of the wake term H(Δ)V e^{−iλΔ}
    pub wake: Vec<C>,
    /// log correction added to the raw kernel matrix
    corr: Vec<C>,
}

/// Index of the mirror point 1 − x in `v` (tolerance 1e−13), if any.
pub(crate) fn mirror_index(v: &[f64], x: f64) -> Option<usize> {
    v.iter().position(|&y| (y - (1.0 - x)).abs() < 1e-13)
}

/// Mirror-pair table of a (collocation, vortex) point pair set (see `Collocation::partner`).
pub(crate) fn mirror_partners(zc: &[f64], zv: &[f64]) -> Vec<Option<usize>> {
    let nv = zv.len();
    let mut out = Vec::with_capacity(zc.len() * nv);
    for &z1 in zc {
        for &z0 in zv {
            out.push(if z1 - z0 > 0.0 {
                None
            } else {
                match (mirror_index(zc, z1), mirror_index(zv, z0)) {
                    (Some(a), Some(b)) => Some(a * nv + b),
                    _ => None,
                }
            });
        }
    }
    out
}

/// Most recently used (M, λ, N) contexts per thread (`Collocation::cached`).
const CACHE_SLOTS: usize = 8;

thread_local! {
    static CACHE: std::cell::RefCell<Vec<std::sync::Arc<Collocation>>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// What of §4 depends on N alone: the points, the bracket ln(4|Δ_ij|) + 2Σ_{m=1}^{N−1} cos mε_i cos mψ_j/m
/// of the log correction (row-major, the pairs with a mirror left at zero), and the mirror pairs.
/// Built once per N and thread (`point_tables`).
struct PointTables {
    n: usize,
    zv: Vec<f64>,
    zc: Vec<f64>,
    bracket: Vec<f64>,
    partner: Vec<Option<usize>>,
}

thread_local! {
    static POINT_TABLES: std::cell::RefCell<Vec<std::rc::Rc<PointTables>>> = const { std::cell::RefCell::new(Vec::new()) };
}

fn point_tables(n: usize) -> std::rc::Rc<PointTables> {
    POINT_TABLES.with(|c| {
        let mut v = c.borrow_mut();
        if let Some(t) = v.iter().find(|t| t.n == n) {
            return t.clone();
        }
        let (psi, eps, zv, zc) = points(n);
        let ce: Vec<f64> = (0..n).flat_map(|ii| (1..n).map(|m| (m as f64 * eps[ii]).cos() / m as f64).collect::<Vec<_>>()).collect();
        let cp: Vec<f64> = (0..n).flat_map(|jj| (1..n).map(|m| (m as f64 * psi[jj]).cos()).collect::<Vec<_>>()).collect();
        let partner = mirror_partners(&zc, &zv);
        let nm = n - 1;
        let bracket = (0..n * n)
            .map(|idx| {
                if partner[idx].is_some() {
                    return 0.0;
                }
                let (ii, jj) = (idx / n, idx % n);
                let series: f64 = ce[ii * nm..(ii + 1) * nm].iter().zip(&cp[jj * nm..(jj + 1) * nm]).map(|(x, y)| x * y).sum();
                (4.0 * (zc[ii] - zv[jj]).abs()).ln() + 2.0 * series
            })
            .collect();
        let t = std::rc::Rc::new(PointTables { n, zv, zc, bracket, partner });
        v.push(t.clone());
        t
    })
}

impl Collocation {
    /// The (M, λ, N) context. The log correction of a pair with Δ < 0 is taken from its mirror
    /// pair (Δ' = −Δ > 0): there F₁(−x) = conj F₁(x) (J₀ even, J₁ odd, the phases conjugate), the
    /// bracket ln(4|Δ|) + 2Σ cos nε cos nψ/n is unchanged (cos n(π−ε) cos n(π−ψ) = cos nε cos nψ),
    /// so m(Δ')[…] = −conj(m(Δ)[…]); every pair with Δ < 0 has a mirror (`mirror_partners`).
    pub fn new(mach: f64, lambda: f64, n: usize) -> Collocation {
        let t = point_tables(n);
        let (zv, zc) = (&t.zv, &t.zc);
        let b = (1.0 - mach * mach).sqrt();
        let lm = LogMultiplier::new(mach, lambda);
        let i = C::i();
        let mut delta = vec![0.0; n * n];
        let mut corr = vec![C::new(0.0, 0.0); n * n];
        let mut wake = vec![C::new(0.0, 0.0); n * n];
        let own: Vec<usize> = (0..n * n).filter(|&idx| t.partner[idx].is_none()).collect();
        for (idx, d) in delta.iter_mut().enumerate() {
            *d = zc[idx / n] - zv[idx % n];
        }
        let f1 = lm.f1_many(&own.iter().map(|&idx| lambda * delta[idx]).collect::<Vec<_>>());
        for (&idx, f1) in own.iter().zip(f1) {
            let d = delta[idx];
            let ph = C::from_polar(1.0, -lambda * d);
            let mult = i * lambda / (2.0 * PI * b) * ph * f1;
            corr[idx] = mult * t.bracket[idx];
            if d > 0.0 {
                wake[idx] = ph;
            }
        }
        for (idx, p) in t.partner.iter().enumerate() {
            if let Some(p) = *p {
                corr[idx] = -corr[p].conj();
            }
        }
        Collocation { n, mach, lambda, zv: zv.clone(), zc: zc.clone(), delta, partner: t.partner.clone(), wake, corr }
    }

    /// The context for (M, λ, N) from a small per-thread cache of the most recently used ones
    /// (built by `new` on a miss; the results are identical either way).
    pub fn cached(mach: f64, lambda: f64, n: usize) -> std::sync::Arc<Collocation> {
        CACHE.with(|c| {
            let mut v = c.borrow_mut();
            let hit = v.iter().position(|e| e.n == n && e.mach.to_bits() == mach.to_bits() && e.lambda.to_bits() == lambda.to_bits());
            match hit {
                Some(pos) => {
                    let e = v.remove(pos);
                    v.push(e.clone());
                    e
                }
                None => {
                    let e = std::sync::Arc::new(Collocation::new(mach, lambda, n));
                    if v.len() >= CACHE_SLOTS {
                        v.remove(0);
                    }
                    v.push(e.clone());
                    e
                }
            }
        })
    }

    /// Add the log correction to the raw kernel values `kraw` (row i, column j), solve for
    /// heave and pitch, return the coefficients of §1.
    pub fn solve(&self, kraw: Vec<C>) -> Result<Coefficients> {
        let (n, lambda) = (self.n, self.lambda);
        let i = C::i();
        let mut a = kraw;
        for (x, c) in a.iter_mut().zip(&self.corr) {
            *x += c;
        }
        // right-hand sides
        let mut rhs = vec![C::new(0.0, 0.0); 2 * n];
        for ii in 0..n {
            rhs[2 * ii] = C::new(1.0, 0.0);
            rhs[2 * ii + 1] = 1.0 + i * lambda * self.zc[ii];
        }
        lu_solve(&mut a, &mut rhs, n, 2)?;
        let zv = &self.zv;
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
}

/// Assemble the corrected collocation matrix from raw kernel values `kraw` (row i, column j),
/// solve for heave and pitch, return the coefficients of §1 (uses the cached `Collocation`).
pub fn solve(kraw: Vec<C>, mach: f64, lambda: f64, n: usize) -> Result<Coefficients> {
    Collocation::cached(mach, lambda, n).solve(kraw)
}

/// Dense LU with partial pivoting; `b` holds `nrhs` right-hand sides interleaved (b[i*nrhs + k]).
fn lu_solve(a: &mut [C], b: &mut [C], n: usize, nrhs: usize) -> Result<()> {
    for col in 0..n {
        let mut piv = col;
        // |a|² orders the pivots as |a| does, without a hypot per entry
        let mut best = a[col * n + col].norm_sqr();
        for r in col + 1..n {
            let v = a[r * n + col].norm_sqr();
            if v > best {
                best = v;
                piv = r;
            }
        }
        let best = best.sqrt();
        if best.is_nan() || best <= 1e-300 || !best.is_finite() {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::cascade::isolated::gauss_legendre01;
    #[test]
    fn f1_series_matches_quadrature() {
        for &m in &[0.3, 0.7, 0.9] {
            let lm = LogMultiplier::new(m, 2.0);
            let (gx, gw) = gauss_legendre01(60);
            let b2 = 1.0 - m * m;
            for &x in &[-1.9, -0.4, 0.05, 0.7, 1.9] {
                let y = m * x / b2;
                let ph = C::from_polar(1.0, x / b2);
                let mut integral = C::new(0.0, 0.0);
                for (u, w) in gx.iter().zip(&gw) {
                    integral += w * C::from_polar(1.0, x * u / b2) * j1(y * u);
                }
                let q = 1.0 + m * m * (j0(y) * ph - 1.0) - C::i() * m * j1(y) * ph - m * x * integral;
                assert!((lm.f1(x) - q).norm() < 1e-12, "M={m} x={x}: {} vs {q}", lm.f1(x));
            }
        }
    }

    /// The shared pass of `f1_many` equals `f1` (one [0, 1] Gauss rule per x), both signs of x,
    /// from the series range to |a| = 100.
    #[test]
    fn f1_many_equals_f1() {
        for &(m, lambda) in &[(0.5, 4.0), (0.7, 10.0), (0.87, 30.0), (0.3, 70.0)] {
            let lm = LogMultiplier::new(m, lambda);
            let xs: Vec<f64> = (0..41).map(|k| lambda * (k as f64 / 20.0 - 1.0) * 0.999).collect();
            let many = lm.f1_many(&xs);
            for (&x, f) in xs.iter().zip(&many) {
                let one = lm.f1(x);
                assert!((f - one).norm() <= 1e-12 * one.norm().max(1.0), "M {m} λ {lambda} x {x}: {f} vs {one}");
            }
        }
    }

    /// The mirrored log correction equals the formula evaluated at every pair directly.
    #[test]
    fn mirrored_log_correction_equals_direct() {
        for &(m, lambda, n) in &[(0.3, 0.4, 8), (0.7, 2.0, 8), (0.87, 9.0, 12), (0.5, 30.0, 6)] {
            let col = Collocation::new(m, lambda, n);
            let (psi, eps, zv, zc) = points(n);
            let lm = LogMultiplier::new(m, lambda);
            let b = (1.0f64 - m * m).sqrt();
            let mut worst: f64 = 0.0;
            for ii in 0..n {
                for jj in 0..n {
                    let d = zc[ii] - zv[jj];
                    let series: f64 = (1..n).map(|k| (k as f64 * eps[ii]).cos() / k as f64 * (k as f64 * psi[jj]).cos()).sum();
                    let bracket = (4.0 * d.abs()).ln() + 2.0 * series;
                    let direct = C::i() * lambda / (2.0 * PI * b) * C::from_polar(1.0, -lambda * d) * lm.f1(lambda * d) * bracket;
                    worst = worst.max((col.corr[ii * n + jj] - direct).norm() / direct.norm().max(1e-300));
                }
            }
            assert!(worst < 1e-12, "M {m} λ {lambda} N {n}: worst relative difference {worst:e}");
        }
    }
}
