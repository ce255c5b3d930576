//! Set-valued AAA rational approximation of q complex functions sampled at real points x ∈ [−1, 1]
//! (Nakatsukasa, Sète & Trefethen, "The AAA algorithm for rational approximation", SIAM J. Sci.
//! Comput. 2018; one common denominator for the q functions as in Lietaert, Meerbergen, Pérez &
//! Vandereycken, "Automatic rational approximation and linearization of nonlinear eigenvalue
//! problems", IMA J. Numer. Anal. 2022).
//!
//! * **Barycentric form** ([`Barycentric`]). With support points x_j (real), weights w_j and values
//!   f_j ∈ ℂ^q,
//!
//!   ```text
//!   r(x) = N(x)/D(x),   N(x) = Σ_j w_j f_j/(x − x_j),   D(x) = Σ_j w_j/(x − x_j),
//!   ```
//!
//!   so r(x_j) = f_j wherever w_j ≠ 0. Differentiating N − rD ≡ 0 gives
//!   r′ = (N′ − rD′)/D = −Σ_j w_j (f_j − r)/(x − x_j)² / D (the first form is evaluated, in the
//!   same pass as N and D with the products w_j f_j stored) and
//!   r″ = 2 Σ_j w_j [r′(x − x_j) + f_j − r]/(x − x_j)³ / D;
//!   at a support point the limits r′(x_j) = Σ_{i≠j} ω_i (f_i − f_j) d_i and
//!   r″(x_j) = −2 [Σ_{i≠j} ω_i (f_i − f_j) d_i² + r′(x_j) Σ_{i≠j} ω_i d_i], ω_i = w_i/w_j,
//!   d_i = 1/(x_j − x_i), from r = (f_j + hA)/(1 + hB), h = x − x_j.
//! * **Weights** ([`support_weights`]). For the sample points x_i not in the support set, the stacked
//!   Loewner matrix has the rows (i, c), c = 1 … q, and the columns j of the support:
//!
//!   ```text
//!   A_(i,c),j = (F_ic − f_jc) / (s_ic (x_i − x_j)),
//!   ```
//!
//!   s_ic the scale of the error norm at that sample (the error measured is
//!   max_c |F_ic − r_c(x_i)|/s_ic). The weights are the right singular vector of the smallest
//!   singular value of A (‖w‖ = 1 minimises ‖A w‖ = the linearised residual D·(F − r) in that
//!   norm). A is reduced to its triangular factor first (A = QR has the right singular vectors of
//!   R, which is m × m), then R goes to nalgebra's SVD.
//! * **Greedy support** ([`aaa`]). Start from the constant fit (the mean), then repeatedly add the
//!   sample of largest error as a support point and recompute the weights, until the largest error
//!   over the samples is below the tolerance or the support is as large as allowed (never more
//!   than q·M/(q + 1) of the M samples, so that A has at least as many rows as columns).
//! * **Poles** ([`Barycentric::poles`]). The zeros of D are the eigenvalues, other than 0, of the
//!   m × m matrix
//!
//!   ```text
//!   P = diag(x_j − c) − e ((x − c)∘w)ᵀ / Σ_j w_j,
//!   ```
//!
//!   shifted by c (det(λ − P) = λ Π_j(λ − x_j + c) D(λ + c) / Σ_j w_j, the standard form of the
//!   arrowhead pencil [[0, wᵀ], [e, diag(x)]] − λ diag(0, 1, …, 1) of the AAA paper: eliminating
//!   its first component removes the two infinite eigenvalues). The shift c = [`POLE_SHIFT`] lies
//!   far from [−1, 1], so the eigenvalue removed (the one nearest c) is never a pole that matters.
//!   Each pole is then polished by Newton's method on D. The residue of r_c at a simple pole λ is
//!   N_c(λ)/D′(λ).
//! * **Spurious poles** ([`spurious_among`], [`clean_up`]). A pole on [−1, 1] or within
//!   [`NEAR_INTERVAL`] of it cannot belong to functions analytic there; a pole within distance 1 of
//!   the interval whose residues are below a threshold times the functions' sizes is a Froissart
//!   doublet (pole and zero nearly cancelling): [`TINY_RESIDUE`] for data exact to rounding, the
//!   noise level for noisy data. As in the AAA paper, the support point nearest
//!   each such pole is dropped and the weights are recomputed by least squares on the samples left.

use nalgebra::DMatrix;
use num_complex::Complex64;

const ZERO: Complex64 = Complex64 { re: 0.0, im: 0.0 };

/// Shift c of the pole eigenproblem ([`Barycentric::poles`]): far from the interval [−1, 1].
pub const POLE_SHIFT: Complex64 = Complex64 { re: 0.0, im: 8.0 };
/// Poles closer than this to [−1, 1] are spurious ([`spurious_among`]).
pub const NEAR_INTERVAL: f64 = 1e-6;
/// Residues below this fraction of the functions' size (poles within distance 1 of [−1, 1]) mark
/// Froissart doublets ([`spurious_among`]) in data exact to rounding: the threshold of the AAA paper.
pub const TINY_RESIDUE: f64 = 1e-13;
/// Iteration cap of the SVD and of the Schur decomposition (nalgebra's defaults are unbounded).
const MAX_ITERATIONS: usize = 10_000;

/// A rational function ℝ → ℂ^q in barycentric form (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct Barycentric {
    q: usize,
    nodes: Vec<f64>,
    weights: Vec<Complex64>,
    /// f_jc, support point j major.
    values: Vec<Complex64>,
    /// w_j f_jc, the numerator's coefficients.
    products: Vec<Complex64>,
}

impl Barycentric {
    /// The barycentric form with support points `nodes` (m), `weights` (m) and `values` (m × q,
    /// support point major). The lengths must agree (checked by the callers that read untrusted data).
    pub fn new(q: usize, nodes: Vec<f64>, weights: Vec<Complex64>, values: Vec<Complex64>) -> Barycentric {
        debug_assert!(q > 0 && weights.len() == nodes.len() && values.len() == q * nodes.len());
        let products = values.iter().enumerate().map(|(i, f)| f * weights[i / q]).collect();
        Barycentric { q, nodes, weights, values, products }
    }

    /// Support points x_j.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// Weights w_j.
    pub fn weights(&self) -> &[Complex64] {
        &self.weights
    }

    /// Values f_jc at the support points, support point major.
    pub fn values(&self) -> &[Complex64] {
        &self.values
    }

    /// r(x) into `out` (q values).
    pub fn evaluate(&self, x: f64, out: &mut [Complex64]) {
        let q = self.q;
        out[..q].fill(ZERO);
        let mut den = ZERO;
        for (j, &xj) in self.nodes.iter().enumerate() {
            let d = x - xj;
            if d == 0.0 && self.weights[j] != ZERO {
                out[..q].copy_from_slice(&self.values[j * q..(j + 1) * q]);
                return;
            }
            let u = 1.0 / d;
            den += self.weights[j] * u;
            for (o, p) in out[..q].iter_mut().zip(&self.products[j * q..(j + 1) * q]) {
                *o += p * u;
            }
        }
        let inv = 1.0 / den;
        for o in &mut out[..q] {
            *o *= inv;
        }
    }

    /// r(x), r′(x) and, if `second` is given, r″(x) (module doc; the limits at a support point).
    pub fn evaluate_with_derivatives(&self, x: f64, value: &mut [Complex64], first: &mut [Complex64], second: Option<&mut [Complex64]>) {
        let q = self.q;
        if let Some(j) = self.nodes.iter().enumerate().position(|(j, &xj)| x == xj && self.weights[j] != ZERO) {
            return self.derivatives_at_node(j, value, first, second);
        }
        // One pass for N, D, N′ = −Σ w_j f_j u_j², D′ = −Σ w_j u_j² (u_j = 1/(x − x_j)); then
        // r = N/D and r′ = (N′ − r D′)/D.
        value[..q].fill(ZERO);
        first[..q].fill(ZERO);
        let (mut den, mut den_slope) = (ZERO, ZERO);
        for (j, &xj) in self.nodes.iter().enumerate() {
            let u = 1.0 / (x - xj);
            let u2 = u * u;
            den += self.weights[j] * u;
            den_slope -= self.weights[j] * u2;
            for (c, p) in self.products[j * q..(j + 1) * q].iter().enumerate() {
                value[c] += p * u;
                first[c] -= p * u2;
            }
        }
        let inv = 1.0 / den;
        for c in 0..q {
            value[c] *= inv;
            first[c] = (first[c] - value[c] * den_slope) * inv;
        }
        if let Some(second) = second {
            second[..q].fill(ZERO);
            for (j, &xj) in self.nodes.iter().enumerate() {
                let h = x - xj;
                let w3 = self.weights[j] / (h * h * h);
                for c in 0..q {
                    second[c] += w3 * (first[c] * h + self.values[j * q + c] - value[c]);
                }
            }
            for d in &mut second[..q] {
                *d *= 2.0 * inv;
            }
        }
    }

    fn derivatives_at_node(&self, j: usize, value: &mut [Complex64], first: &mut [Complex64], second: Option<&mut [Complex64]>) {
        let q = self.q;
        let (xj, wj) = (self.nodes[j], self.weights[j]);
        value[..q].copy_from_slice(&self.values[j * q..(j + 1) * q]);
        first[..q].fill(ZERO);
        let mut curvature = vec![ZERO; q];
        let mut b0 = ZERO;
        for (i, &xi) in self.nodes.iter().enumerate() {
            if i == j {
                continue;
            }
            let d = 1.0 / (xj - xi);
            let om = self.weights[i] / wj * d;
            b0 += om;
            for c in 0..q {
                let diff = om * (self.values[i * q + c] - value[c]);
                first[c] += diff;
                curvature[c] += diff * d;
            }
        }
        if let Some(second) = second {
            for c in 0..q {
                second[c] = -2.0 * (curvature[c] + first[c] * b0);
            }
        }
    }

    /// D(λ) and D′(λ) at a complex point.
    fn denominator(&self, z: Complex64) -> (Complex64, Complex64) {
        let (mut d, mut dd) = (ZERO, ZERO);
        for (&xj, &wj) in self.nodes.iter().zip(&self.weights) {
            let u = 1.0 / (z - xj);
            d += wj * u;
            dd -= wj * u * u;
        }
        (d, dd)
    }

    /// The poles (zeros of D; module doc), or None if the eigenvalue iteration failed.
    pub fn poles(&self) -> Option<Vec<Complex64>> {
        let m = self.nodes.len();
        if m < 2 {
            return Some(Vec::new());
        }
        let norm1: f64 = self.weights.iter().map(|w| w.norm()).sum();
        let mut sum: Complex64 = self.weights.iter().sum();
        if sum.norm() <= 1e-14 * norm1 {
            // Σw = 0: one pole at infinity; a tiny Σw moves it far out (Newton polishes the rest).
            sum = Complex64::new(1e-14 * norm1, 0.0);
        }
        let shifted: Vec<Complex64> = self.nodes.iter().map(|&x| Complex64::new(x, 0.0) - POLE_SHIFT).collect();
        let p = DMatrix::from_fn(m, m, |i, j| {
            let diag = if i == j { shifted[i] } else { ZERO };
            diag - shifted[j] * self.weights[j] / sum
        });
        let schur = nalgebra::linalg::Schur::try_new(p, f64::EPSILON, MAX_ITERATIONS)?;
        let eigenvalues = schur.eigenvalues()?;
        let mut mu: Vec<Complex64> = eigenvalues.iter().copied().collect();
        let artificial = (0..m).min_by(|&a, &b| mu[a].norm().total_cmp(&mu[b].norm()))?;
        mu.swap_remove(artificial);
        Some(mu.into_iter().map(|z| self.polish_pole(z + POLE_SHIFT)).collect())
    }

    /// A few Newton steps λ ← λ − D(λ)/D′(λ), each kept only if it reduces |D/D′|.
    fn polish_pole(&self, mut z: Complex64) -> Complex64 {
        let (d, dd) = self.denominator(z);
        let mut step = d / dd;
        for _ in 0..4 {
            if !step.is_finite() || step.norm() <= 1e-15 * z.norm().max(1.0) {
                break;
            }
            let trial = z - step;
            let (d, dd) = self.denominator(trial);
            let next = d / dd;
            if next.norm().is_nan() || next.norm() >= step.norm() {
                break;
            }
            z = trial;
            step = next;
        }
        z
    }

    /// Residues N_c(λ)/D′(λ) of the q functions at a simple pole `pole`.
    pub fn residues(&self, pole: Complex64) -> Vec<Complex64> {
        let q = self.q;
        let mut num = vec![ZERO; q];
        let mut dd = ZERO;
        for (j, &xj) in self.nodes.iter().enumerate() {
            let u = 1.0 / (pole - xj);
            dd -= self.weights[j] * u * u;
            for (n, p) in num.iter_mut().zip(&self.products[j * q..(j + 1) * q]) {
                *n += p * u;
            }
        }
        num.into_iter().map(|n| n / dd).collect()
    }
}

/// Samples of q functions at M real points: `values` and `scales` are M × q (sample major); the
/// error at sample i is max_c |F_ic − r_c(x_i)| / s_ic.
#[derive(Debug, Clone, Copy)]
pub struct Samples<'a> {
    pub q: usize,
    pub points: &'a [f64],
    pub values: &'a [Complex64],
    pub scales: &'a [f64],
}

impl Samples<'_> {
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// The error of `fit` at sample i (module doc), with `buffer` of length q.
    pub fn error_at(&self, fit: &Barycentric, i: usize, buffer: &mut [Complex64]) -> f64 {
        fit.evaluate(self.points[i], buffer);
        let q = self.q;
        (0..q).map(|c| (self.values[i * q + c] - buffer[c]).norm() / self.scales[i * q + c]).fold(0.0, f64::max)
    }

    /// Largest number of support points with at least as many Loewner rows as columns:
    /// q (M − m) ≥ m.
    pub fn support_limit(&self) -> usize {
        self.q * self.len() / (self.q + 1)
    }
}

/// The weights for the support set `support` (indices into the samples): the right singular
/// vector of the smallest singular value of the stacked Loewner matrix (module doc). None if the
/// SVD did not converge or the support is larger than [`Samples::support_limit`].
pub fn support_weights(samples: &Samples, support: &[usize]) -> Option<Vec<Complex64>> {
    let m = support.len();
    if m == 1 {
        return Some(vec![Complex64::new(1.0, 0.0)]);
    }
    if m == 0 || m > samples.support_limit() {
        return None;
    }
    let q = samples.q;
    let mut in_support = vec![false; samples.len()];
    for &j in support {
        in_support[j] = true;
    }
    let rows: Vec<usize> = (0..samples.len()).filter(|&i| !in_support[i]).collect();
    let mut a = DMatrix::<Complex64>::zeros(q * rows.len(), m);
    for (col, &j) in support.iter().enumerate() {
        let xj = samples.points[j];
        for (r, &i) in rows.iter().enumerate() {
            let u = 1.0 / (samples.points[i] - xj);
            for c in 0..q {
                a[(q * r + c, col)] = (samples.values[i * q + c] - samples.values[j * q + c]) * (u / samples.scales[i * q + c]);
            }
        }
    }
    let r = if a.nrows() > m { a.qr().unpack_r() } else { a };
    let svd = nalgebra::linalg::SVD::try_new_unordered(r, false, true, f64::EPSILON, MAX_ITERATIONS)?;
    let v_t = svd.v_t?;
    let smallest = (0..svd.singular_values.len()).min_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]))?;
    // V = (Vᴴ)ᴴ: the singular vector is the conjugate of a row of Vᴴ.
    let w: Vec<Complex64> = (0..m).map(|j| v_t[(smallest, j)].conj()).collect();
    w.iter().all(|z| z.is_finite()).then_some(w)
}

/// The barycentric form on `support` with `weights`.
pub fn barycentric(samples: &Samples, support: &[usize], weights: Vec<Complex64>) -> Barycentric {
    let q = samples.q;
    let nodes = support.iter().map(|&j| samples.points[j]).collect();
    let values = support.iter().flat_map(|&j| samples.values[j * q..(j + 1) * q].iter().copied()).collect();
    Barycentric::new(q, nodes, weights, values)
}

/// A fit and the support it is built on.
#[derive(Debug, Clone)]
pub struct Fit {
    pub rational: Barycentric,
    /// Indices of the support points into the samples, in the order they were chosen.
    pub support: Vec<usize>,
    /// Largest error over the samples (module doc).
    pub error: f64,
    /// Spurious poles removed by [`clean_up`] (0 from [`aaa`] itself).
    pub spurious_removed: usize,
    /// The fit on the support without its last point, where [`aaa`] computed it on the way.
    pub reduced: Option<Barycentric>,
}

/// The fit on a given support set and its largest error over the samples.
pub fn fit_on(samples: &Samples, support: &[usize]) -> Option<Fit> {
    let weights = support_weights(samples, support)?;
    let rational = barycentric(samples, support, weights);
    let mut buffer = vec![ZERO; samples.q];
    let error = (0..samples.len()).map(|i| samples.error_at(&rational, i, &mut buffer)).fold(0.0, f64::max);
    Some(Fit { rational, support: support.to_vec(), error, spurious_removed: 0, reduced: None })
}

/// Greedy AAA (module doc) from the support set `start` (empty: from the mean), until the largest
/// error over the samples is at most `tol` or the support reaches `max_support` (or
/// [`Samples::support_limit`]). Returns the fit of smallest error met on the way; None only for
/// an empty sample set or a failed SVD.
pub fn aaa(samples: &Samples, tol: f64, max_support: usize, start: &[usize]) -> Option<Fit> {
    let (q, n) = (samples.q, samples.len());
    if n == 0 {
        return None;
    }
    let limit = max_support.min(samples.support_limit()).max(1);
    let mut support: Vec<usize> = Vec::with_capacity(limit);
    for &j in start {
        if j < n && !support.contains(&j) && support.len() < limit {
            support.push(j);
        }
    }
    if support.is_empty() {
        let mean: Vec<Complex64> = (0..q).map(|c| (0..n).map(|i| samples.values[i * q + c]).sum::<Complex64>() / n as f64).collect();
        let first = (0..n)
            .map(|i| (i, (0..q).map(|c| (samples.values[i * q + c] - mean[c]).norm() / samples.scales[i * q + c]).fold(0.0, f64::max)))
            .max_by(|a, b| a.1.total_cmp(&b.1))?
            .0;
        support.push(first);
    }
    let mut buffer = vec![ZERO; q];
    let mut best: Option<Fit> = None;
    let mut previous: Option<Barycentric> = None;
    loop {
        let weights = support_weights(samples, &support)?;
        let rational = barycentric(samples, &support, weights);
        let (worst, error) =
            (0..n).map(|i| (i, samples.error_at(&rational, i, &mut buffer))).max_by(|a, b| a.1.total_cmp(&b.1)).unwrap_or((0, 0.0));
        let done = error <= tol || support.len() >= limit || support.contains(&worst);
        if best.as_ref().is_none_or(|b| error < b.error) {
            best = Some(Fit { rational: rational.clone(), support: support.clone(), error, spurious_removed: 0, reduced: previous.take() });
        }
        if done {
            return best;
        }
        previous = Some(rational);
        support.push(worst);
    }
}

/// Distance from z to the interval [−1, 1].
pub fn distance_to_interval(z: Complex64) -> f64 {
    let dx = (z.re.abs() - 1.0).max(0.0);
    dx.hypot(z.im)
}

/// [`spurious_among`] the poles of `fit`; None if they could not be computed.
#[cfg(test)]
pub fn spurious_poles(fit: &Barycentric, size: &[f64], residue_tol: f64) -> Option<Vec<Complex64>> {
    Some(spurious_among(fit, &fit.poles()?, size, residue_tol))
}

/// The spurious poles (module doc) among `poles`, the poles of `fit`: within [`NEAR_INTERVAL`]
/// of [−1, 1], or within distance 1 of it with every residue |res_c| ≤ `residue_tol` · `size[c]`
/// (`size[c]` the size of function c over the interval; [`TINY_RESIDUE`] for data exact to
/// rounding, the noise level for noisy data).
pub fn spurious_among(fit: &Barycentric, poles: &[Complex64], size: &[f64], residue_tol: f64) -> Vec<Complex64> {
    poles
        .iter()
        .copied()
        .filter(|&p| {
            let d = distance_to_interval(p);
            d <= NEAR_INTERVAL
                || (d <= 1.0 && fit.residues(p).iter().zip(size).all(|(r, &s)| r.norm() <= residue_tol * s.max(f64::MIN_POSITIVE)))
        })
        .collect()
}

/// The size of each function over the samples: max_i |F_ic|, floored at a tenth of the largest
/// (the floor of the error norm of docs/method/aero-interpolation.md §4).
pub fn function_sizes(samples: &Samples) -> Vec<f64> {
    let q = samples.q;
    let mut size = vec![0.0f64; q];
    for (i, v) in samples.values.iter().enumerate() {
        size[i % q] = size[i % q].max(v.norm());
    }
    let largest = size.iter().copied().fold(0.0, f64::max);
    size.iter().map(|&s| s.max(0.1 * largest)).collect()
}

/// The cleanup of the AAA paper: while `fit` has spurious poles ([`spurious_among`] with
/// `residue_tol`), drop the support point nearest each and recompute the weights on the samples
/// left (at most three rounds). Returns the cleaned fit, with the count of support points
/// dropped, and its poles (None if they could not be computed).
pub fn clean_up(samples: &Samples, fit: Fit, residue_tol: f64) -> (Fit, Option<Vec<Complex64>>) {
    let size = function_sizes(samples);
    let mut fit = fit;
    let mut poles = fit.rational.poles();
    for _ in 0..3 {
        let Some(all) = &poles else { break };
        let spurious = spurious_among(&fit.rational, all, &size, residue_tol);
        if spurious.is_empty() || fit.support.len() <= 1 {
            break;
        }
        let mut support = fit.support.clone();
        for p in spurious {
            if support.len() <= 1 {
                break;
            }
            let nearest = (0..support.len())
                .min_by(|&a, &b| (p - samples.points[support[a]]).norm().total_cmp(&(p - samples.points[support[b]]).norm()));
            if let Some(i) = nearest {
                support.remove(i);
            }
        }
        let removed = fit.spurious_removed + fit.support.len() - support.len();
        let Some(mut refit) = fit_on(samples, &support) else { break };
        refit.spurious_removed = removed;
        fit = refit;
        poles = fit.rational.poles();
    }
    (fit, poles)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    /// Samples of `f` (q functions) at `n` points of [−1, 1], scales 1.
    fn sample(n: usize, q: usize, f: impl Fn(f64) -> Vec<Complex64>) -> (Vec<f64>, Vec<Complex64>, Vec<f64>) {
        let x: Vec<f64> = (0..n).map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64).collect();
        let values = x.iter().flat_map(|&x| f(x)).collect();
        (x, values, vec![1.0; n * q])
    }

    fn known(x: f64) -> Vec<Complex64> {
        // Poles at 0.3 ± 0.1i shared; residues (1, 2i) and (−0.5, 0.25)
        let (p1, p2) = (c(0.3, 0.1), c(0.3, -0.1));
        let z = c(x, 0.0);
        vec![1.0 / (z - p1) + c(0.0, 2.0) / (z - p2) + 0.5, c(-0.5, 0.0) / (z - p1) + c(0.25, 0.0) / (z - p2) - z]
    }

    #[test]
    fn reproduces_a_rational_function_with_its_poles_and_residues() {
        let (x, values, scales) = sample(101, 2, known);
        let s = Samples { q: 2, points: &x, values: &values, scales: &scales };
        let fit = aaa(&s, 1e-13, 30, &[]).unwrap();
        // type (2, 2) in the first function and the −z of the second: the common type is (3, 2),
        // which the barycentric form of type (m − 1, m − 1) holds with m = 4.
        assert!(fit.support.len() <= 5, "support {}", fit.support.len());
        assert!(fit.error <= 1e-13, "error {}", fit.error);
        let mut out = vec![ZERO; 2];
        for i in 0..1000 {
            let t = -1.0 + 2.0 * (i as f64 + 0.37) / 1000.0;
            fit.rational.evaluate(t, &mut out);
            let e = known(t);
            assert!((out[0] - e[0]).norm() < 1e-11 && (out[1] - e[1]).norm() < 1e-11, "at {t}");
        }
        let poles = fit.rational.poles().unwrap();
        let finite: Vec<_> = poles.iter().filter(|p| p.norm() < 10.0).collect();
        assert_eq!(finite.len(), 2, "poles {poles:?}");
        for (pole, res) in [(c(0.3, 0.1), [c(1.0, 0.0), c(-0.5, 0.0)]), (c(0.3, -0.1), [c(0.0, 2.0), c(0.25, 0.0)])] {
            let found = finite.iter().find(|p| (**p - pole).norm() < 1e-10).unwrap_or_else(|| panic!("{pole} not in {poles:?}"));
            let r = fit.rational.residues(**found);
            assert!((r[0] - res[0]).norm() < 1e-9 && (r[1] - res[1]).norm() < 1e-9, "residues {r:?} at {pole}");
        }
    }

    #[test]
    fn set_valued_fit_of_smooth_and_meromorphic_functions() {
        let f = |x: f64| {
            let z = c(x, 0.0);
            vec![z.exp(), 1.0 / (z - c(0.0, 0.05)), (3.0 * z).sin() * c(0.0, 1.0), (1.0 + z * z).sqrt()]
        };
        let (x, values, scales) = sample(400, 4, f);
        let s = Samples { q: 4, points: &x, values: &values, scales: &scales };
        let fit = aaa(&s, 1e-12, 60, &[]).unwrap();
        assert!(fit.error <= 1e-12);
        let mut out = vec![ZERO; 4];
        let mut worst = 0.0f64;
        for i in 0..3001 {
            let t = -1.0 + 2.0 * i as f64 / 3000.0;
            fit.rational.evaluate(t, &mut out);
            worst = f(t).iter().zip(&out).map(|(a, b)| (a - b).norm()).fold(worst, f64::max);
        }
        assert!(worst < 1e-10, "worst {worst:e} with {} support points", fit.support.len());
        // the pole at 0.05i is found
        let poles = fit.rational.poles().unwrap();
        assert!(poles.iter().any(|p| (p - c(0.0, 0.05)).norm() < 1e-8), "{poles:?}");
    }

    #[test]
    fn derivatives_match_the_function_and_hold_at_support_points() {
        let f = |z: Complex64| vec![1.0 / (z - c(0.3, 0.1)) + z * z, (2.0 * z).exp()];
        let df = |z: Complex64| vec![-1.0 / ((z - c(0.3, 0.1)) * (z - c(0.3, 0.1))) + 2.0 * z, 2.0 * (2.0 * z).exp()];
        let d2f = |z: Complex64| vec![2.0 / (z - c(0.3, 0.1)).powi(3) + 2.0, 4.0 * (2.0 * z).exp()];
        let (x, values, scales) = sample(200, 2, |x| f(c(x, 0.0)));
        let s = Samples { q: 2, points: &x, values: &values, scales: &scales };
        let fit = aaa(&s, 1e-14, 40, &[]).unwrap();
        let (mut v, mut d1, mut d2) = (vec![ZERO; 2], vec![ZERO; 2], vec![ZERO; 2]);
        let points: Vec<f64> = (0..50).map(|i| -0.99 + 1.98 * i as f64 / 49.0).chain(fit.rational.nodes().iter().copied()).collect();
        for &t in &points {
            fit.rational.evaluate_with_derivatives(t, &mut v, &mut d1, Some(&mut d2));
            let z = c(t, 0.0);
            for q in 0..2 {
                assert!((v[q] - f(z)[q]).norm() < 1e-11 * f(z)[q].norm().max(1.0), "value at {t}");
                assert!((d1[q] - df(z)[q]).norm() < 1e-8 * df(z)[q].norm().max(1.0), "r′ at {t}: {} vs {}", d1[q], df(z)[q]);
                assert!((d2[q] - d2f(z)[q]).norm() < 1e-5 * d2f(z)[q].norm().max(1.0), "r″ at {t}: {} vs {}", d2[q], d2f(z)[q]);
            }
        }
    }

    #[test]
    fn poles_of_a_given_barycentric_form() {
        // D(x) = 1/(x + 1/2) + 1/(x − 1/2) − 2i/x has zeros where 2x² − 2i(x² − 1/4) = 0,
        // x² (1 − i) = −i/4, x = ±√(−i/(4(1 − i)))
        let r = Barycentric::new(1, vec![-0.5, 0.5, 0.0], vec![c(1.0, 0.0), c(1.0, 0.0), c(0.0, -2.0)], vec![c(1.0, 0.0); 3]);
        let expected = (c(0.0, -0.25) / c(1.0, -1.0)).sqrt();
        let poles = r.poles().unwrap();
        assert_eq!(poles.len(), 2);
        for e in [expected, -expected] {
            assert!(poles.iter().any(|p| (p - e).norm() < 1e-13), "{e} not in {poles:?}");
        }
    }

    /// exp(x) (plus i·x) at 300 points of [−1, 1], with a deterministic perturbation of size `noise`.
    fn noisy_exponential(noise: f64) -> (Vec<f64>, Vec<Complex64>, Vec<f64>) {
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * noise
        };
        let x: Vec<f64> = (0..300).map(|i| -1.0 + 2.0 * i as f64 / 299.0).collect();
        let values: Vec<Complex64> = x.iter().map(|&x| c(x.exp() + next(), x + next())).collect();
        let scales = vec![1.0; x.len()];
        (x, values, scales)
    }

    /// A fit with far more support points than the data support (every 6th sample): it chases the
    /// rounding or the noise with poles on the interval, nearly cancelled by zeros.
    fn overfitted(s: &Samples) -> Fit {
        let support: Vec<usize> = (0..s.len()).step_by(6).collect();
        fit_on(s, &support).unwrap()
    }

    fn worst_against_exponential(fit: &Barycentric) -> f64 {
        let mut out = [ZERO];
        (0..2001)
            .map(|i| -1.0 + 2.0 * i as f64 / 2000.0)
            .map(|t| {
                fit.evaluate(t, &mut out);
                (out[0] - c(t.exp(), t)).norm()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn clean_up_removes_froissart_doublets_from_noisy_data() {
        let noise = 1e-9;
        let (x, values, scales) = noisy_exponential(noise);
        let s = Samples { q: 1, points: &x, values: &values, scales: &scales };
        let fit = overfitted(&s);
        let size = function_sizes(&s);
        let before = spurious_poles(&fit.rational, &size, noise).unwrap();
        assert!(before.len() >= 10, "only {} spurious poles: the test would pass vacuously", before.len());
        let (cleaned, _) = clean_up(&s, fit, noise);
        assert!(cleaned.spurious_removed >= before.len().min(10));
        let after = spurious_poles(&cleaned.rational, &size, noise).unwrap();
        assert!(after.is_empty(), "left: {after:?}");
        let poles = cleaned.rational.poles().unwrap();
        assert!(poles.iter().all(|&p| distance_to_interval(p) > 0.1), "poles near the interval: {poles:?}");
        let worst = worst_against_exponential(&cleaned.rational);
        assert!(worst < 10.0 * noise, "worst {worst:e}");
    }

    #[test]
    fn clean_up_at_rounding_level_uses_the_threshold_of_the_aaa_paper() {
        let (x, values, scales) = noisy_exponential(0.0);
        let s = Samples { q: 1, points: &x, values: &values, scales: &scales };
        let fit = overfitted(&s);
        let size = function_sizes(&s);
        let before = spurious_poles(&fit.rational, &size, TINY_RESIDUE).unwrap();
        assert!(!before.is_empty(), "no spurious poles: the test would pass vacuously");
        let (cleaned, _) = clean_up(&s, fit, TINY_RESIDUE);
        assert!(spurious_poles(&cleaned.rational, &size, TINY_RESIDUE).unwrap().is_empty());
        let worst = worst_against_exponential(&cleaned.rational);
        assert!(worst < 1e-13, "worst {worst:e}");
    }

    #[test]
    fn weighted_norm_fits_each_function_to_its_own_size() {
        // Two functions of sizes 1 and 1e-6: with scales equal to their sizes, the small one is
        // fitted relatively as well as the large one.
        let f = |x: f64| vec![c(1.0 / (1.2 - x), 0.0), c(1e-6 * (2.0 * x).cos(), 1e-6 * x)];
        let (x, values, _) = sample(200, 2, f);
        let scales: Vec<f64> = values.iter().map(|v| v.norm().max(1e-7)).collect();
        let s = Samples { q: 2, points: &x, values: &values, scales: &scales };
        let fit = aaa(&s, 1e-10, 40, &[]).unwrap();
        let mut out = vec![ZERO; 2];
        for i in 0..500 {
            let t = -1.0 + 2.0 * (i as f64 + 0.5) / 500.0;
            fit.rational.evaluate(t, &mut out);
            let e = f(t);
            assert!((out[1] - e[1]).norm() < 1e-9 * e[1].norm().max(1e-7), "small function at {t}");
        }
    }
}
