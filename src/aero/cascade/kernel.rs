//! Smith's kernel function for a cascade (paper Eq. 14; docs/method/cascade-theory.md §3.2):
//!
//! K(Δ) = (1/(s/c)) Σ_r A_r e^{iκ_r Δ} + H(Δ) V e^{−iλΔ},  Δ = (z − z₀)/c,
//!
//! with the wave data of `waves` (upstream waves for Δ < 0, downstream for Δ > 0).
//!
//! Acceleration (Kummer, §3.3/§4): for |r| = n → ∞ on either side (β → ±∞) each term is
//! e^{iβ_n q}·G(1/n), with q = Δ(sin ξ ± i B cos ξ)/B_C² the linear part of κΔ and G analytic
//! in x = 1/n near 0. The Taylor coefficients g_p of G (p ≤ P) are obtained by a Cauchy
//! integral (trapezoidal rule on a circle inside G's disc of analyticity, whose radius is set by
//! the branch points E(β) = 0, the poles λ + κ = 0 at β = λ(−sin ξ ± i cos ξ) and β = 0), and
//! Σ_{n≥1} e^{iβ_n q} Σ_p g_p n^{−p} = e^{iσq/s} Σ_p g_p Li_p(e^{±2πiq/s}) is summed in closed
//! form. Only the first R = max(8, ⌈12/radius⌉) exact-minus-model terms are summed (8 for the
//! usual blade-row parameters); the model order is chosen per (i, j) pair from the decay of the
//! first neglected term, and the mirror pair (−Δ) reuses the polylogarithms (μ → conj μ).
//! Checked against a brute-force mode sum (±30 000 modes) to 3e−12 relative (16 Cauchy samples;
//! 24 give 2e−13 at 4–7 % more cost per set).
//!
//! Cost (`matrix`): the explicit modes use the product form e^{iκz_i}·A e^{−iκz_j}; the phase
//! e^{i Re κ z} of the cut-off pairs (κ_u = conj κ_d) is a running product over the modes (Re κ
//! is linear in β_r), and the real exponentials e^{±Im κ z} are reciprocals. z = e^μ and Li_p(z) of
//! the model tails depend on neither σ nor λ (μ = ±2πiq/(s/c)) and are kept per blade row
//! (M, ξ, s/c, N) in a per-thread cache, so every σ and trial frequency of a strip shares them.
//! The cached values are computed with the same floating-point operations as the plain formulas.
//! Accuracy caveat: with many explicit modes (R ≳ 100, i.e. large k·(s/c) at high M) the
//! subtraction of the first R model terms from the closed-form sum loses digits (the matrix and
//! pointwise `value` then differ by up to ~1e−8 at R ≈ 300 and ~1e−3 at R ≈ 1500).

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas' subscripts

use super::collocation::{mirror_partners, Collocation};
use super::polylog::{polylogs, PolylogTable};
use super::waves::{Flow, Waves};
use crate::error::{Error, Result};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Order P of the Kummer model (terms g_p n^{−p}, p = 0..=P).
const ORDER: usize = 8;
const NP: usize = ORDER + 1;
/// Samples of the Cauchy integral for the Taylor coefficients (on a circle of a quarter of the
/// radius of analyticity: aliasing error about 4^−16 of g_p).
const CAUCHY_POINTS: usize = 16;
/// Largest number of explicitly summed modes per side.
const R_MAX: usize = 20_000;
/// Product form e^{iκz_i}·e^{−iκz_j} is used while |Im κ| stays below this.
const PRODUCT_LIMIT: f64 = 250.0;

type C = Complex64;
const ZERO: C = C { re: 0.0, im: 0.0 };

struct Mode {
    beta: f64,
    w: Waves,
    skip: bool,
}

/// Precomputed cascade kernel for one (M, k, ξ, s/c, σ).
pub struct CascadeKernel {
    flow: Flow,
    v: f64,
    /// index 0: r = 0; 2n−1: r = −n (β > 0); 2n: r = +n (β < 0), n = 1..=R
    modes: Vec<Mode>,
    r: usize,
    /// Taylor coefficients of δκ(x) = κ − β q/Δ, [sign: 0 ↔ β>0, 1 ↔ β<0][side: 0 u, 1 d]
    /// (those of A(x) enter through `h`)
    dk: [[[C; NP]; 2]; 2],
    /// g_p(Δ) = Σ_m h[si][side][p][m] Δ^m: Taylor coefficients of A(x)·exp(iΔ(δκ(x) − δκ₀)) as
    /// polynomials in Δ (Δ-independent, built once)
    h: [[[[C; NP]; NP]; 2]; 2],
    /// q/Δ for [sign][side]
    q_over: [[C; 2]; 2],
    table: PolylogTable,
    /// ln((R+1)·radius): decay rate of the model error per order
    ln_rx: f64,
    /// 1/n, n = 1..=R
    inv_n: Vec<f64>,
}

impl CascadeKernel {
    pub fn new(flow: Flow) -> Result<CascadeKernel> {
        let f = flow;
        let (m2, lam, sn, cs, b, bc2, s, sig) = (f.mach * f.mach, f.lambda, f.sin_xi, f.cos_xi, f.b, f.bc2, f.spacing, f.sigma);
        let i = C::i();
        // radius of analyticity of G(x) in x = 1/n
        let mut x_sing = f64::INFINITY;
        let mut cand = |beta: C| {
            let d = (beta * s - sig).norm();
            if d > 0.0 {
                x_sing = x_sing.min(2.0 * PI / d);
            }
        };
        cand(C::new(0.0, 0.0));
        if f.mach > 0.0 {
            let bc = bc2.sqrt();
            cand(C::new(f.mach * lam * (f.mach * sn - bc) / (b * b), 0.0));
            cand(C::new(f.mach * lam * (f.mach * sn + bc) / (b * b), 0.0));
        }
        cand(C::new(-lam * sn, lam * cs));
        cand(C::new(-lam * sn, -lam * cs));
        let r_f = (12.0 / x_sing).ceil().max(8.0);
        if r_f.is_nan() || r_f > R_MAX as f64 {
            return Err(Error::not_converged(
                "cascade mode sum",
                format!("would need more than {R_MAX} modes per side (s/c = {s}, k = {}, M = {})", lam / 2.0, f.mach),
            ));
        }
        let r = r_f as usize;
        let mut modes = Vec::with_capacity(2 * r + 1);
        let mut push = |beta: f64| {
            let skip = f.mach == 0.0 && beta.abs() < 1e-13;
            let w = if skip { Waves { a_u: ZERO, kappa_u: ZERO, a_d: ZERO, kappa_d: ZERO } } else { f.waves_real(beta) };
            modes.push(Mode { beta, w, skip });
        };
        push(f.beta_r(0));
        for n in 1..=r as i64 {
            push(f.beta_r(-n));
            push(f.beta_r(n));
        }
        for m in &modes {
            for z in [m.w.a_u, m.w.a_d, m.w.kappa_u, m.w.kappa_d] {
                if !(z.re.is_finite() && z.im.is_finite()) {
                    return Err(Error::Resonance { message: format!("cascade wave with β = {} is exactly at cut-off (E = 0)", m.beta) });
                }
            }
        }
        // Cauchy integrals for the Taylor coefficients
        let mut rho = (0.25 * x_sing).min(0.5);
        let q_over = [[C::new(sn, -cs * b) / bc2, C::new(sn, cs * b) / bc2], [C::new(sn, cs * b) / bc2, C::new(sn, -cs * b) / bc2]];
        let c_u = 2.0 * m2 * lam * sn / (b * b);
        let c_uu = m2 * lam * lam / (b * b);
        let dk0 = m2 * lam * cs * cs / bc2;
        let mut a = [[[ZERO; NP]; 2]; 2];
        let mut dk = [[[ZERO; NP]; 2]; 2];
        let trig = cauchy_trig();
        'retry: for _attempt in 0..40 {
            a = [[[ZERO; NP]; 2]; 2];
            dk = [[[ZERO; NP]; 2]; 2];
            for (si, sgn) in [1.0f64, -1.0].iter().enumerate() {
                for &(cth, sth) in trig.iter() {
                    // x = ρ e^{iθ}, θ = 2πm/16
                    let x = C::new(rho * cth, rho * sth);
                    let inv_beta = s * x / (sig * x + sgn * 2.0 * PI);
                    let beta = 1.0 / inv_beta;
                    let u = -c_u * inv_beta - c_uu * inv_beta * inv_beta;
                    // |u| > 0.5 (hypot only in the rounding band of the squared test)
                    let n2 = u.norm_sqr();
                    if n2 > 0.250_001 || (n2 > 0.249_999 && u.norm() > 0.5) {
                        rho *= 0.5;
                        continue 'retry;
                    }
                    let sq = sqrt_right_half(1.0 + u);
                    let phi = sgn * b * beta * sq;
                    let w = f.waves(beta, phi);
                    let beta_u = -c_u - c_uu * inv_beta;
                    let corr = i * cs * sgn * b * beta_u / ((sq + 1.0) * bc2);
                    let vals = [(w.a_u, dk0 - corr), (w.a_d, dk0 + corr)];
                    // e^{−ipθ}/ρ^p by the step e^{−iθ}/ρ
                    let step = C::new((1.0 / rho) * cth, (1.0 / rho) * -sth);
                    for (side, (av, dv)) in vals.iter().enumerate() {
                        let mut ph = C::new(1.0, 0.0);
                        for p in 0..NP {
                            a[si][side][p] += av * ph;
                            dk[si][side][p] += dv * ph;
                            ph *= step;
                        }
                    }
                }
            }
            for arr in [&mut a, &mut dk] {
                for si in 0..2 {
                    for side in 0..2 {
                        for p in 0..NP {
                            arr[si][side][p] /= CAUCHY_POINTS as f64;
                        }
                    }
                }
            }
            break;
        }
        let ln_rx = ((r as f64 + 1.0) * x_sing).ln().max(2.0);
        // exp(iΔ Σ_{p≥1} d_p x^p) = Σ_p E_p(Δ) x^p with E_p a polynomial of degree p in Δ:
        // p E_p = Σ_{j=1}^{p} j (i d_j) Δ E_{p−j}; then g_p = Σ_j a_j E_{p−j}
        let mut h = [[[[ZERO; NP]; NP]; 2]; 2];
        for si in 0..2 {
            for side in 0..2 {
                let d = &dk[si][side];
                let mut e = [[ZERO; NP]; NP]; // e[p][m]
                e[0][0] = C::new(1.0, 0.0);
                for p in 1..NP {
                    for j in 1..=p {
                        let fj = (j as f64) * i * d[j] / p as f64;
                        // E_q has degree q and no constant term for q ≥ 1 (E_0 = 1)
                        let q = p - j;
                        for m in (q.min(1) + 1)..=(q + 1) {
                            let prev = e[q][m - 1];
                            e[p][m] += fj * prev;
                        }
                    }
                }
                let av = &a[si][side];
                for p in 0..NP {
                    for j in 0..=p {
                        let q = p - j;
                        for m in q.min(1)..=q {
                            h[si][side][p][m] += av[j] * e[q][m];
                        }
                    }
                }
            }
        }
        let inv_n = (1..=r).map(|n| 1.0 / n as f64).collect();
        Ok(CascadeKernel { flow: f, v: f.wake_v(), modes, r, dk, h, q_over, table: PolylogTable::new(), ln_rx, inv_n })
    }

    /// Number of explicitly summed modes per side.
    pub fn modes_per_side(&self) -> usize {
        self.r
    }

    /// Kummer model for one side of the r-sum at offset Δ: returns
    /// (Σ_{n≥1} S_n − Σ_{n=1}^{R} S_n) or zero when the model is negligible beyond R.
    fn model_tail(&self, delta: f64, si: usize, side: usize) -> C {
        let Some((np, mu, pre)) = self.tail_setup(delta, si, side) else {
            return ZERO;
        };
        let z = mu.exp();
        let mut li = [ZERO; NP];
        polylogs(&self.table, mu, z, &mut li[..np]);
        let mut head = [ZERO; NP];
        head_sums(z, np, 0, self.r, C::new(1.0, 0.0), &self.inv_n, &mut head);
        self.tail_eval(delta, si, side, np, pre, &li, false, &head)
    }

    /// Model order np, μ (z = e^μ) and the exponent `pre` of e^{iσq/s} of the model tail at Δ,
    /// or None when the model is negligible beyond R. μ depends on Δ, ξ and s/c only, not on σ
    /// (so Li_p(e^μ) can be shared by all σ: `TailCache`).
    fn tail_setup(&self, delta: f64, si: usize, side: usize) -> Option<(usize, C, C)> {
        let f = &self.flow;
        let q = self.q_over[si][side] * delta;
        let i = C::i();
        let sgn = if si == 0 { 1.0 } else { -1.0 };
        let mu = sgn * 2.0 * PI * i * q / f.spacing;
        let pre = i * f.sigma * q / f.spacing;
        // decay e^{−L} of the first neglected term; the model error beyond R is
        // ≈ e^{−L}((R+1)·radius)^{−(P+1)}, so the order is chosen per pair for ≈ e^{−36}
        let l = -(pre.re + mu.re * (self.r as f64 + 1.0));
        if l > 34.0 {
            return None;
        }
        let np = (((36.0 - l) / self.ln_rx).ceil() as usize).clamp(2, NP);
        Some((np, mu, pre))
    }

    /// The model tail given Li_p(z) (conjugated first with `conj`: the mirror pair's) and the head
    /// sums H_p(z; R) of the first R model terms, p < np (`tail_setup`, `head_sums`):
    /// e^{pre + iΔδκ₀} Σ_p g_p(Δ) (Li_p(z) − H_p(z; R)).
    #[allow(clippy::too_many_arguments)]
    fn tail_eval(&self, delta: f64, si: usize, side: usize, np: usize, pre: C, li: &[C; NP], conj: bool, head: &[C; NP]) -> C {
        let i = C::i();
        // g_p = Taylor coefficients of A(x)·exp(iΔ δκ(x)); the factor e^{iΔδκ₀} is applied at the end
        let f0 = i * delta * self.dk[si][side][0];
        let hh = &self.h[si][side];
        let mut total = ZERO;
        for p in 0..np {
            let mut acc = hh[p][p];
            for m in (0..p).rev() {
                acc = acc * delta + hh[p][m];
            }
            let l = if conj { li[p].conj() } else { li[p] };
            total += acc * (l - head[p]);
        }
        (pre + f0).exp() * total
    }

    /// Kernel value K(Δ) (no log correction), Δ ≠ 0.
    pub fn value(&self, delta: f64) -> C {
        let side = if delta > 0.0 { 1 } else { 0 };
        let i = C::i();
        let mut sum = ZERO;
        for m in &self.modes {
            if m.skip {
                continue;
            }
            let (amp, kap) = if side == 1 { (m.w.a_d, m.w.kappa_d) } else { (m.w.a_u, m.w.kappa_u) };
            sum += amp * (i * kap * delta).exp();
        }
        sum += self.model_tail(delta, 0, side) + self.model_tail(delta, 1, side);
        let mut k = sum / self.flow.spacing;
        if delta > 0.0 {
            k += self.v * (-i * self.flow.lambda * delta).exp();
        }
        k
    }

    /// Kernel matrix K(z_c[i] − z_v[j]) (row-major, rows = collocation points), no log correction.
    pub fn matrix(&self, zc: &[f64], zv: &[f64]) -> Vec<C> {
        let lam = self.flow.lambda;
        let mut delta = Vec::with_capacity(zc.len() * zv.len());
        let mut wake = Vec::with_capacity(zc.len() * zv.len());
        for &z1 in zc {
            for &z0 in zv {
                let d = z1 - z0;
                delta.push(d);
                wake.push(if d > 0.0 { C::from_polar(1.0, -lam * d) } else { ZERO });
            }
        }
        let partner = mirror_partners(zc, zv);
        let mut cache = TailCache::default();
        cache.prepare(&self.flow, zc.len() * zv.len());
        self.matrix_pairs(zc, zv, &delta, &partner, &wake, &mut cache)
    }

    /// `matrix` at the points of a σ-independent collocation context (same M and λ). The
    /// polylogarithms of the model tails are σ-independent and kept in a small per-thread cache
    /// keyed by (M, ξ, s/c, N), so every σ and frequency of one blade row shares them (identical results).
    pub fn matrix_in(&self, col: &Collocation) -> Vec<C> {
        debug_assert!(col.lambda == self.flow.lambda && col.mach == self.flow.mach);
        let n2 = col.zc.len() * col.zv.len();
        TAIL_CACHE.with(|c| {
            let mut slots = c.borrow_mut();
            let key = TailCache::key_of(&self.flow, n2);
            let mut t = match slots.iter().position(|t| t.key == key) {
                Some(p) => slots.remove(p),
                None => {
                    // least recently used slot (buffers reused), or a new one
                    let mut t = if slots.len() >= TAIL_CACHE_SLOTS { slots.remove(0) } else { TailCache::default() };
                    t.prepare(&self.flow, n2);
                    t
                }
            };
            let out = self.matrix_pairs(&col.zc, &col.zv, &col.delta, &col.partner, &col.wake, &mut t);
            slots.push(t);
            out
        })
    }

    /// The kernel matrix given the pair offsets Δ_ij, the mirror partners of the Δ < 0 pairs and
    /// the wake phases e^{−iλΔ_ij} (all row-major).
    fn matrix_pairs(&self, zc: &[f64], zv: &[f64], delta: &[f64], partner: &[Option<usize>], wake: &[C], cache: &mut TailCache) -> Vec<C> {
        let (nc, nv) = (zc.len(), zv.len());
        let i = C::i();
        let mut out = vec![ZERO; nc * nv];
        // per row, the number j0 of leading Δ > 0 pairs when the rest are Δ ≤ 0 (ascending vortex
        // points, as the sets of §4 are)
        let split: Vec<Option<usize>> = delta
            .chunks(nv)
            .map(|dr| {
                let j0 = dr.iter().take_while(|&&d| d > 0.0).count();
                dr[j0..].iter().all(|&d| d <= 0.0).then_some(j0)
            })
            .collect();
        // explicit modes, product form e^{iκz_i}·A e^{−iκz_j}
        let mut ec = vec![[ZERO; 2]; nc];
        let mut ev = vec![[ZERO; 2]; nv];
        // Re κ of a cut-off wave is linear in β (waves.rs: κ = D cos ξ + β sin ξ with Φ real),
        // a(β) = M²λ cos²ξ/B_C² + β sin ξ (1 + M² cos²ξ/B_C²), and β_{∓n} = β₀ ± 2πn/(s/c): so
        // e^{i a z} of mode ∓n is e^{i a₀ z}·(e^{i Δa z})^{±n}, a running product instead of a sine
        // and cosine per mode and point.
        let fl = &self.flow;
        let cos2 = fl.mach * fl.mach * fl.cos_xi * fl.cos_xi / fl.bc2;
        let a_slope = fl.sin_xi * (1.0 + cos2);
        let a0 = fl.lambda * cos2 + a_slope * fl.beta_r(0);
        let da = a_slope * 2.0 * PI / fl.spacing;
        let phasors =
            |zs: &[f64]| -> (Vec<C>, Vec<C>) { zs.iter().map(|&z| (C::from_polar(1.0, a0 * z), C::from_polar(1.0, da * z))).unzip() };
        let (base_c, step_c) = phasors(zc);
        let (base_v, step_v) = phasors(zv);
        // [mode −n, mode +n] at the current n
        let mut run_c: Vec<[C; 2]> = base_c.iter().map(|&b| [b; 2]).collect();
        let mut run_v: Vec<[C; 2]> = base_v.iter().map(|&b| [b; 2]).collect();
        for (idx, m) in self.modes.iter().enumerate() {
            if idx % 2 == 1 {
                for (r, s) in run_c.iter_mut().zip(&step_c).chain(run_v.iter_mut().zip(&step_v)) {
                    *r = [r[0] * s, r[1] * s.conj()];
                }
            }
            if m.skip {
                continue;
            }
            // index 0: r = 0; 2n−1: r = −n; 2n: r = +n
            let which = if idx == 0 { 0 } else { 1 - idx % 2 };
            let (ku, kd) = (m.w.kappa_u, m.w.kappa_d);
            if ku.re == kd.re && ku.im == -kd.im && kd.im.abs() < PRODUCT_LIMIT {
                // cut-off pair (or κ real): κ_u = conj κ_d, so e^{iκz} = e^{∓Im κ_d z}·e^{i Re κ_d z}
                // shares the phase (and the real exponential, by its reciprocal)
                debug_assert!({
                    let n = idx.div_ceil(2) as f64;
                    let a = if which == 0 { a0 + n * da } else { a0 - n * da };
                    (kd.re - a).abs() <= 1e-9 * (1.0 + kd.re.abs())
                });
                let b = kd.im;
                let real = b == 0.0;
                for ((e, &z), ph) in ec.iter_mut().zip(zc).zip(&run_c) {
                    let ph = ph[which];
                    if real {
                        *e = [ph; 2];
                    } else {
                        let y = (b * z).exp();
                        let x = 1.0 / y;
                        *e = [ph * y, ph * x];
                    }
                }
                for ((e, &z), ph) in ev.iter_mut().zip(zv).zip(&run_v) {
                    let ph = ph[which].conj();
                    if real {
                        *e = [m.w.a_u * ph, m.w.a_d * ph];
                    } else {
                        let x = (b * z).exp();
                        let y = 1.0 / x;
                        *e = [m.w.a_u * (ph * y), m.w.a_d * (ph * x)];
                    }
                }
            } else if ku.im.abs() < PRODUCT_LIMIT && kd.im.abs() < PRODUCT_LIMIT {
                for (e, &z) in ec.iter_mut().zip(zc) {
                    *e = [(i * ku * z).exp(), (i * kd * z).exp()];
                }
                for (e, &z) in ev.iter_mut().zip(zv) {
                    *e = [m.w.a_u * (-i * ku * z).exp(), m.w.a_d * (-i * kd * z).exp()];
                }
            } else {
                for (ii, &z1) in zc.iter().enumerate() {
                    for (jj, &z0) in zv.iter().enumerate() {
                        let (amp, kap) = if z1 > z0 { (m.w.a_d, kd) } else { (m.w.a_u, ku) };
                        out[ii * nv + jj] += amp * (i * kap * (z1 - z0)).exp();
                    }
                }
                continue;
            }
            for ii in 0..nc {
                let row = &mut out[ii * nv..(ii + 1) * nv];
                match split[ii] {
                    // downstream (Δ > 0) pairs first, then upstream: two loops without a select
                    Some(j0) => {
                        let (down, up) = row.split_at_mut(j0);
                        let (e_down, e_up) = (ec[ii][1], ec[ii][0]);
                        for (o, v) in down.iter_mut().zip(&ev[..j0]) {
                            *o += e_down * v[1];
                        }
                        for (o, v) in up.iter_mut().zip(&ev[j0..]) {
                            *o += e_up * v[0];
                        }
                    }
                    None => {
                        let dr = &delta[ii * nv..(ii + 1) * nv];
                        for jj in 0..nv {
                            let side = (dr[jj] > 0.0) as usize;
                            row[jj] += ec[ii][side] * ev[jj][side];
                        }
                    }
                }
            }
        }
        let inv_s = 1.0 / self.flow.spacing;
        // Δ > 0 pairs first, noting their model orders; a Δ < 0 pair whose mirror (1 − z_c, 1 − z_v)
        // is in the point sets (the cos-spaced sets of §4 are symmetric) takes its polylogs
        // conjugated (μ' = conj μ ⇒ Li_p(z') = conj Li_p(z)) when the mirror's order suffices.
        let mut np_of = vec![[0usize; 2]; nc * nv];
        for pass in 0..2 {
            for idx in 0..nc * nv {
                let d = delta[idx];
                let side = if d > 0.0 { 1 } else { 0 };
                if (pass == 0) != (side == 1) {
                    continue;
                }
                let mut tail = ZERO;
                for si in 0..2 {
                    let Some((np, mu, pre)) = self.tail_setup(d, si, side) else {
                        continue;
                    };
                    np_of[idx][si] = np;
                    // entries of the cache (filled here), read in place
                    let he = cache.head(idx, si, mu, np, self.r, &self.inv_n);
                    let (le, conj) = match partner[idx] {
                        Some(q) if side == 0 && np_of[q][si] >= np => (cache.li(q, si, mu.conj(), np, &self.table), true),
                        _ => (cache.li(idx, si, mu, np, &self.table), false),
                    };
                    let t = self.tail_eval(d, si, side, np, pre, &cache.li[le], conj, &cache.head[he]);
                    tail += t;
                }
                let mut k = (out[idx] + tail) * inv_s;
                if d > 0.0 {
                    k += self.v * wake[idx];
                }
                out[idx] = k;
            }
        }
        out
    }
}

/// Principal √w for Re w > 0 (here w = 1 + u, |u| ≤ 1/2) without the polar form:
/// t = √((|w| + Re w)/2), √w = t + i Im w/(2t).
fn sqrt_right_half(w: C) -> C {
    debug_assert!(w.re > 0.0);
    let t = (0.5 * ((w.re * w.re + w.im * w.im).sqrt() + w.re)).sqrt();
    C::new(t, w.im / (2.0 * t))
}

/// (cos θ, sin θ) of the Cauchy-integral samples θ = 2πm/16 (computed once).
fn cauchy_trig() -> &'static [(f64, f64); CAUCHY_POINTS] {
    static T: std::sync::OnceLock<[(f64, f64); CAUCHY_POINTS]> = std::sync::OnceLock::new();
    T.get_or_init(|| {
        let mut t = [(0.0, 0.0); CAUCHY_POINTS];
        for (m, e) in t.iter_mut().enumerate() {
            let th = 2.0 * PI * m as f64 / CAUCHY_POINTS as f64;
            *e = (th.cos(), th.sin());
        }
        t
    })
}

/// Adds the terms n = from+1 ..= to of the head sums H_p(z; R) = Σ_{n=1}^{R} zⁿ n^{−p}, p < np,
/// to `h`, given `start` = z^from; returns z^to. H_p is the part of the Kummer model's
/// closed-form sum Li_p(z) that the R explicit modes already hold (§3.3), so the tail is
/// Σ_p g_p (Li_p − H_p).
fn head_sums(z: C, np: usize, from: usize, to: usize, start: C, inv_n: &[f64], h: &mut [C; NP]) -> C {
    let mut zn = start;
    for &x in &inv_n[from..to] {
        zn *= z;
        let mut t = zn;
        for hp in h.iter_mut().take(np) {
            *hp += t;
            t *= x;
        }
    }
    zn
}

/// σ-independent part of the model tails of §3.3 for one (M, λ, ξ, s/c) and point set:
/// z = e^μ and Li_p(z) per (pair, sign), filled on first use. μ = ±2πiq/(s/c) with
/// q = Δ(sin ξ ± iB cos ξ)/B_C² does not involve σ, and Li_p of the orders p < np that a σ needs
/// do not depend on np (`polylogs` computes each order independently), so every σ reuses them
/// with identical results; a σ needing a higher order recomputes that entry.
#[derive(Default)]
struct TailCache {
    key: [u64; 5],
    /// index 2·pair + sign
    z: Vec<C>,
    has_z: Vec<bool>,
    li: Vec<[C; NP]>,
    /// orders held in `li` (0: none)
    li_np: Vec<u8>,
    /// head sums H_p(z; R) (`head_sums`), their orders (0: none), R and z^R
    head: Vec<[C; NP]>,
    head_np: Vec<u8>,
    head_r: Vec<usize>,
    head_zr: Vec<C>,
}

/// Blade rows (M, ξ, s/c, N) whose model-tail polylogarithms are kept per thread: at least the
/// loaded strips of one operating point, which a p-k iteration visits in turn at every trial
/// frequency of every mode.
const TAIL_CACHE_SLOTS: usize = 16;

thread_local! {
    static TAIL_CACHE: std::cell::RefCell<Vec<TailCache>> = const { std::cell::RefCell::new(Vec::new()) };
}

impl TailCache {
    /// μ = ±2πi q_over Δ/(s/c) depends on M, ξ, s/c and the pair, not on λ or σ (`tail_setup`):
    /// every trial frequency and phase of a strip shares the polylogarithms.
    fn key_of(f: &Flow, pairs: usize) -> [u64; 5] {
        [f.mach.to_bits(), f.sin_xi.to_bits(), f.cos_xi.to_bits(), f.spacing.to_bits(), pairs as u64]
    }

    /// Empty the cache (keeping its buffers) for a new blade row.
    fn prepare(&mut self, f: &Flow, pairs: usize) {
        self.key = Self::key_of(f, pairs);
        self.z.resize(2 * pairs, ZERO);
        self.li.resize(2 * pairs, [ZERO; NP]);
        self.has_z.clear();
        self.has_z.resize(2 * pairs, false);
        self.li_np.clear();
        self.li_np.resize(2 * pairs, 0);
        self.head.resize(2 * pairs, [ZERO; NP]);
        self.head_r.resize(2 * pairs, 0);
        self.head_zr.resize(2 * pairs, ZERO);
        self.head_np.clear();
        self.head_np.resize(2 * pairs, 0);
    }

    /// H_p(z; r), p < np (at least), of pair `idx`, sign `si`: kept, and extended term by term
    /// when a kernel with more explicit modes asks (R grows with λ; recomputed when it shrinks).
    /// Returns the index of its entry in `head`.
    fn head(&mut self, idx: usize, si: usize, mu: C, np: usize, r: usize, inv_n: &[f64]) -> usize {
        let e = 2 * idx + si;
        let z = self.z(idx, si, mu);
        let held = self.head_np[e] as usize;
        if held >= np && self.head_r[e] == r {
            return e;
        }
        let (from, start) = if held >= np && self.head_r[e] < r {
            (self.head_r[e], self.head_zr[e])
        } else {
            self.head[e] = [ZERO; NP];
            self.head_np[e] = held.max(np) as u8;
            (0, C::new(1.0, 0.0))
        };
        let n = self.head_np[e] as usize;
        self.head_zr[e] = head_sums(z, n, from, r, start, inv_n, &mut self.head[e]);
        self.head_r[e] = r;
        e
    }

    /// z = e^μ of pair `idx`, sign `si` (μ as given by `tail_setup`, σ-independent).
    fn z(&mut self, idx: usize, si: usize, mu: C) -> C {
        let e = 2 * idx + si;
        if !self.has_z[e] {
            self.z[e] = mu.exp();
            self.has_z[e] = true;
        }
        self.z[e]
    }

    /// Li_p(e^μ), p < np (at least), of pair `idx`, sign `si`: the index of its entry in `li`.
    fn li(&mut self, idx: usize, si: usize, mu: C, np: usize, table: &PolylogTable) -> usize {
        let e = 2 * idx + si;
        if (self.li_np[e] as usize) < np {
            let z = self.z(idx, si, mu);
            polylogs(table, mu, z, &mut self.li[e][..np]);
            self.li_np[e] = np as u8;
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    /// brute-force sum for moderate |Δ| (converges geometrically there)
    fn brute(f: &Flow, delta: f64, nmax: i64) -> C {
        let i = C::i();
        let mut s = ZERO;
        for r in -nmax..=nmax {
            let beta = f.beta_r(r);
            if f.mach == 0.0 && beta.abs() < 1e-13 {
                continue;
            }
            let w = f.waves_real(beta);
            let (a, k) = if delta > 0.0 { (w.a_d, w.kappa_d) } else { (w.a_u, w.kappa_u) };
            s += a * (i * k * delta).exp();
        }
        let mut k = s / f.spacing;
        if delta > 0.0 {
            k += f.wake_v() * (-i * f.lambda * delta).exp();
        }
        k
    }
    #[test]
    fn sqrt_right_half_equals_principal_root() {
        for k in 0..200 {
            let u = C::from_polar(0.5 * (k % 10) as f64 / 9.0, 0.1 * k as f64);
            let (a, b) = (sqrt_right_half(1.0 + u), (1.0 + u).sqrt());
            assert!((a - b).norm() <= 4e-16 * b.norm(), "{u}: {a} vs {b}");
        }
    }

    #[test]
    fn kummer_equals_brute_force() {
        let mut worst = 0.0f64;
        for &(m, k, xi, s, sig) in &[
            (0.5, 0.5, 30.0f64, 1.0, 60.0f64),
            (0.0, 0.5, 0.0, 1.0, 90.0),
            (0.7, 0.5, 45.0, 1.0, -90.0),
            (0.8, 1.5, -20.0, 0.7, 170.0),
            (0.3, 0.1, 10.0, 2.0, 0.0),
        ] {
            let f = Flow::new(m, k, xi.to_radians(), s, sig.to_radians());
            let ker = CascadeKernel::new(f).unwrap();
            for &d in &[-0.9f64, -0.3, -0.05, -0.01, -0.0025, 0.0025, 0.01, 0.05, 0.3, 0.9] {
                let nmax = (60.0 / d.abs()) as i64;
                let bf = brute(&f, d, nmax);
                let kv = ker.value(d);
                worst = worst.max((kv - bf).norm() / (1.0 + bf.norm()));
                assert!((kv - bf).norm() < 1e-11 * (1.0 + bf.norm()), "case {m} {k} {xi} {s} {sig} Δ={d}: {kv} vs {bf}");
            }
        }
        eprintln!("Kummer vs brute force: max relative deviation {worst:.2e}");
    }
}
#[cfg(test)]
mod matrix_tests {
    use super::*;
    /// the matrix (with mirror-pair polylog reuse) equals pointwise kernel values
    #[test]
    fn matrix_equals_pointwise_values() {
        let f = Flow::new(0.7, 0.5, 45f64.to_radians(), 1.0, 60f64.to_radians());
        let ker = CascadeKernel::new(f).unwrap();
        let n = 12;
        let zv: Vec<f64> = (0..n).map(|j| 0.5 * (1.0 - (j as f64 * PI / n as f64).cos())).collect();
        let zc: Vec<f64> = (0..n).map(|i| 0.5 * (1.0 - ((2 * i + 1) as f64 * PI / (2 * n) as f64).cos())).collect();
        let m = ker.matrix(&zc, &zv);
        for i in 0..n {
            for j in 0..n {
                let v = ker.value(zc[i] - zv[j]);
                assert!((m[i * n + j] - v).norm() < 1e-12 * (1.0 + v.norm()), "({i},{j}) {} vs {v}", m[i * n + j]);
            }
        }
    }
}
