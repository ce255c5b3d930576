//! Natural modes about the steady equilibrium: [K_L + K′_NL(q₀)]φ = ω²[M]φ (paper Eq. 23 without
//! damping and air), M-orthonormal, each labelled by its dominant content and tracked along sweeps
//! by the modal assurance criterion.

use super::assembly::{dof_kind, gyroscopic, mass, potential_gradient, DofKind};
use super::band::{band_mul, half_bandwidth, BandLdl};
use super::equilibrium::Equilibrium;
use super::model::BladeModel;
use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// The linearised system about an equilibrium.
#[derive(Debug, Clone)]
pub struct LinearSystem {
    pub mass: DMatrix<f64>,
    /// Tangent stiffness K_L + K′_NL(q₀) (includes tension stiffening, centrifugal softening,
    /// the propeller moment).
    pub stiffness: DMatrix<f64>,
    /// Coriolis matrix (skew-symmetric); zero when not rotating.
    pub gyroscopic: DMatrix<f64>,
}

/// Linearise about `eq` (paper Eq. 23).
pub fn linearise(model: &BladeModel, eq: &Equilibrium) -> LinearSystem {
    let (_, kt) = potential_gradient(model, &eq.q, eq.omega, true);
    let n = model.ndof();
    LinearSystem {
        mass: mass(model, &eq.q),
        stiffness: kt.unwrap_or_else(|| DMatrix::zeros(n, n)),
        gyroscopic: if eq.omega != 0.0 { gyroscopic(model, &eq.q, eq.omega) } else { DMatrix::zeros(n, n) },
    }
}

/// Content of a mode: shares of its kinetic energy in lead (v), flap (w), torsion (φ) and
/// extension (u) DOFs, from the diagonal blocks of M; they sum to one.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ModeContent {
    pub lead: f64,
    pub flap: f64,
    pub torsion: f64,
    pub extension: f64,
}

/// One natural mode.
#[derive(Debug, Clone)]
pub struct Mode {
    /// ω [rad/s]; negative if ω² < 0 (the steady state is statically unstable in this mode).
    pub omega: f64,
    /// M-orthonormal shape (φᵀMφ = 1) in global DOFs.
    pub shape: DVector<f64>,
    pub content: ModeContent,
    /// `1F`, `2F`, `1L`, `1T`, `1E` …
    pub label: String,
}

impl Mode {
    pub fn frequency_hz(&self) -> f64 {
        crate::units::rad_s_to_hz(self.omega)
    }
}

/// Iteration cap of the symmetric eigen-solver (never loop unbounded: nalgebra's default can hang).
const EIGEN_MAX_ITER: usize = 10_000;

/// The lowest `count` modes of the symmetric generalised problem K φ = ω² M φ: the band
/// Lanczos solver of [`natural_modes_from`] (cold start), which falls back to the full solver
/// [`natural_modes_full`] whenever it cannot verify its answer.
pub fn natural_modes(sys: &LinearSystem, count: usize) -> Result<Vec<Mode>> {
    natural_modes_from(sys, count, None)
}

/// The reference: all eigenpairs of K φ = ω² M φ by Cholesky reduction A = L⁻¹KL⁻ᵀ and the
/// symmetric QR algorithm (docs/method/toolchain.md §3), the lowest `count` kept. O(n³).
pub fn natural_modes_full(sys: &LinearSystem, count: usize) -> Result<Vec<Mode>> {
    let n = sys.mass.nrows();
    let chol =
        sys.mass.clone().cholesky().ok_or_else(|| Error::not_converged("modal analysis", "the mass matrix is not positive definite"))?;
    let l = chol.l();
    let x = l.solve_lower_triangular(&sys.stiffness).ok_or_else(|| Error::not_converged("modal analysis", "singular mass factor"))?;
    let a = l.solve_lower_triangular(&x.transpose()).ok_or_else(|| Error::not_converged("modal analysis", "singular mass factor"))?;
    let a = (&a + a.transpose()) * 0.5;
    if a.iter().any(|v| !v.is_finite()) {
        return Err(Error::not_converged("modal analysis", "the stiffness matrix holds non-finite entries"));
    }
    let eig = SymmetricEigen::try_new(a, 1e-14, EIGEN_MAX_ITER)
        .ok_or_else(|| Error::not_converged("modal analysis", format!("symmetric eigen-solver exceeded {EIGEN_MAX_ITER} iterations")))?;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let lt = l.transpose();
    let mut modes = Vec::with_capacity(count.min(n));
    for &i in order.iter().take(count.min(n)) {
        let lam = eig.eigenvalues[i];
        let y = eig.eigenvectors.column(i).into_owned();
        let shape = lt.solve_upper_triangular(&y).ok_or_else(|| Error::not_converged("modal analysis", "singular mass factor"))?;
        modes.push(make_mode(&sys.mass, n, lam, shape));
    }
    label_modes(&mut modes);
    Ok(modes)
}

/// Components within this fraction of the largest count as tied for the sign convention.
const SIGN_TIE: f64 = 1e-6;

/// A mode from an eigenpair (λ = ω², M-orthonormal shape): the sign convention (the largest
/// component positive, so plots are stable; of components tied within [`SIGN_TIE`], as in a
/// uniform beam's torsion modes, the first, so that round-off cannot flip it), its content,
/// ω = sign(λ)√|λ|. `b`: half-bandwidth of M.
fn make_mode(m: &DMatrix<f64>, b: usize, lam: f64, mut shape: DVector<f64>) -> Mode {
    let largest = shape.amax();
    let imax = shape.iter().position(|v| v.abs() >= (1.0 - SIGN_TIE) * largest).unwrap_or(0);
    if shape[imax] < 0.0 {
        shape = -shape;
    }
    let content = mode_content_band(m, b, &shape);
    let omega = lam.signum() * lam.abs().sqrt();
    Mode { omega, shape, content, label: String::new() }
}

/// Relative residual ‖Kφ − ω²Mφ‖ / ‖Kφ‖ every mode of the Lanczos solver must reach, else the
/// full solver answers.
pub const MODE_RESIDUAL_TOLERANCE: f64 = 1e-9;

/// The lowest `count` modes of K φ = ω² M φ (same ordering, sign convention, M-normalisation,
/// contents and labels as [`natural_modes_full`]) by shift-invert Lanczos on the band factors:
/// the Krylov space of the operator (K − σM)⁻¹M, σ = 0, with the M inner product and full
/// reorthogonalisation (the spectral transformation Lanczos method, Ericsson & Ruhe 1980). Its
/// Ritz values θ give ω² = σ + 1/θ, the lowest first; the Ritz estimate |β_m s_{m,i}| ≤ 10⁻¹²θ₁
/// for the lowest `count` + 1 stops it. The Ritz vectors x are then refined by one
/// inverse-iteration step y = K⁻¹Mx and a Rayleigh–Ritz step on the span of the y (the
/// residual weighs the error in the stiff high modes j by ω²_j, and the step divides it by
/// ω²_j/ω²_i). Each returned mode is verified:
/// * its eigenvalue is the Rayleigh quotient φᵀKφ / φᵀMφ and its residual
///   ‖Kφ − ω²Mφ‖ ≤ [`MODE_RESIDUAL_TOLERANCE`]·‖Kφ‖;
/// * no eigenvalue is missed: the Sturm count (negative pivots of the band LDLᵀ of K − μM) at
///   μ = ½(ω²_count + ω²_count+1) is `count`;
/// * no two of ω²_1 … ω²_count+1 coincide within [`CLUSTER_GAP`] (their shapes are not unique).
///
/// `start`: shapes of a neighbouring solution (operating point, fibre angle), whose sum starts
/// the Krylov space; `None` (or shapes of the wrong size) starts from a fixed pseudo-random
/// vector. Falls back to the full solver when K is not positive definite (divergence: ω² < 0),
/// when `count` + 1 exceeds a third of the size, or when any check fails. Cost O(n b²) + O(m² n)
/// for m ≈ 2.6·count Lanczos steps and half-bandwidth b, against O(n³).
pub fn natural_modes_from(sys: &LinearSystem, count: usize, start: Option<&[DVector<f64>]>) -> Result<Vec<Mode>> {
    let n = sys.mass.nrows();
    if count == 0 || 3 * (count + 1) > n {
        return natural_modes_full(sys, count);
    }
    // Half-bandwidth of K and M together (the sums over the band are exact: zeros outside).
    let b = half_bandwidth(&[&sys.stiffness, &sys.mass]);
    let (pairs, steps) = lanczos_pairs(sys, b, count, start);
    record(steps, pairs.is_some());
    match pairs {
        Some(pairs) => {
            let mut modes: Vec<Mode> = pairs.into_iter().map(|(lam, shape)| make_mode(&sys.mass, b, lam, shape)).collect();
            label_modes(&mut modes);
            Ok(modes)
        }
        None => natural_modes_full(sys, count),
    }
}

/// Relative gap (ω²_{i+1} − ω²_i)/ω²_{i+1} below which two eigenvalues count as coincident.
pub const CLUSTER_GAP: f64 = 1e-6;

/// Deterministic pseudo-random vector in [−1, 1]ⁿ (xorshift64), so results are reproducible.
fn pseudo_random(n: usize, seed: u64) -> DVector<f64> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    DVector::from_fn(n, |_, _| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    })
}

/// Statistics of the last Lanczos solves on this thread (steps, fell back), for tests and timing.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LanczosStats {
    pub steps: usize,
    pub fallbacks: usize,
    pub solves: usize,
}

thread_local! {
    static STATS: std::cell::Cell<LanczosStats> = const { std::cell::Cell::new(LanczosStats { steps: 0, fallbacks: 0, solves: 0 }) };
}

/// Lanczos statistics accumulated on this thread since the last call (then reset).
pub fn take_lanczos_stats() -> LanczosStats {
    STATS.with(|s| s.replace(LanczosStats::default()))
}

fn record(steps: usize, ok: bool) {
    STATS.with(|s| {
        let mut v = s.get();
        v.steps += steps;
        v.solves += 1;
        v.fallbacks += usize::from(!ok);
        s.set(v);
    });
}

/// Eigenpairs (ω², M-normalised shape), ascending.
type Eigenpairs = Vec<(f64, DVector<f64>)>;

/// a > b, false if either is NaN.
fn greater(a: f64, b: f64) -> bool {
    a.partial_cmp(&b) == Some(std::cmp::Ordering::Greater)
}

/// The verified lowest `count` eigenpairs (ω², M-normalised shape), or `None`; and the
/// Lanczos steps taken. `b`: half-bandwidth of K and M.
fn lanczos_pairs(sys: &LinearSystem, b: usize, count: usize, start: Option<&[DVector<f64>]>) -> (Option<Eigenpairs>, usize) {
    let mut steps = 0;
    let pairs = lanczos_run(sys, b, count, start, &mut steps);
    (pairs, steps)
}

fn lanczos_run(sys: &LinearSystem, b: usize, count: usize, start: Option<&[DVector<f64>]>, steps_taken: &mut usize) -> Option<Eigenpairs> {
    let (k, m) = (&sys.stiffness, &sys.mass);
    let n = m.nrows();
    if k.iter().chain(m.iter()).any(|v| !v.is_finite()) {
        return None;
    }
    // σ = 0: K positive definite (else divergence: the full solver handles ω² < 0).
    let op = BandLdl::factor(k, 1.0, None, b, true)?;
    let wanted = count + 1;
    let mut v = pseudo_random(n, 1);
    if let Some(shapes) = start.filter(|s| !s.is_empty() && s.iter().all(|x| x.len() == n)) {
        let mut w = DVector::zeros(n);
        for s in shapes {
            let norm = s.dot(&band_mul(m, b, s)).max(0.0).sqrt();
            if norm > 0.0 && norm.is_finite() {
                w += s / norm;
            }
        }
        v = w + v * 1e-3;
    }
    let mut basis: Vec<DVector<f64>> = Vec::with_capacity(n);
    let mut m_basis: Vec<DVector<f64>> = Vec::with_capacity(n);
    let (mut alpha, mut beta): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let mut mv = band_mul(m, b, &v);
    let norm = v.dot(&mv).sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        return None;
    }
    v /= norm;
    mv /= norm;
    let mut seed = 2;
    let mut next_check = 2 * wanted + 4;
    let mut converged: Option<(Vec<f64>, DMatrix<f64>)> = None;
    while basis.len() < n {
        let j = basis.len();
        basis.push(v.clone());
        m_basis.push(mv.clone());
        let mut w = op.solve(&mv);
        let a = w.dot(&mv);
        w.axpy(-a, &v, 1.0);
        if j > 0 {
            w.axpy(-beta[j - 1], &basis[j - 1], 1.0);
        }
        // Full reorthogonalisation, twice (Gram–Schmidt in the M inner product).
        for _ in 0..2 {
            for (x, mx) in basis.iter().zip(&m_basis) {
                let c = dot(w.as_slice(), mx.as_slice());
                axpy(w.as_mut_slice(), -c, x.as_slice());
            }
        }
        alpha.push(a);
        let mut mw = band_mul(m, b, &w);
        let mut bn = w.dot(&mw).max(0.0).sqrt();
        let done = j + 1 == n;
        if !done && bn <= 1e-10 * a.abs().max(f64::MIN_POSITIVE) {
            // Invariant subspace found: continue with a fresh vector M-orthogonal to the basis
            // (T splits into blocks, β = 0 between them).
            w = pseudo_random(n, seed);
            seed += 1;
            for _ in 0..2 {
                for (x, mx) in basis.iter().zip(&m_basis) {
                    let c = dot(w.as_slice(), mx.as_slice());
                    axpy(w.as_mut_slice(), -c, x.as_slice());
                }
            }
            mw = band_mul(m, b, &w);
            let norm = w.dot(&mw).max(0.0).sqrt();
            if !(norm > 0.0 && norm.is_finite()) {
                return None;
            }
            w /= norm;
            mw /= norm;
            bn = 0.0;
        } else if !done {
            w /= bn;
            mw /= bn;
        }
        beta.push(bn);
        let steps = j + 1;
        *steps_taken = steps;
        if steps >= next_check || done {
            next_check = steps + 2;
            // Ritz values of the tridiagonal T_m and the estimates |β_m s_{m,i}| (the last
            // row of its eigenvectors suffices: O(m²)).
            let mut theta = alpha.clone();
            let mut last_row = vec![0.0; steps];
            last_row[steps - 1] = 1.0;
            if !tridiagonal_ql(&mut theta, &beta[..steps - 1], &mut last_row, 1) {
                return None;
            }
            let mut order: Vec<usize> = (0..steps).collect();
            order.sort_by(|&x, &y| theta[y].total_cmp(&theta[x]));
            if order.len() >= wanted {
                let theta1 = theta[order[0]];
                let last = if done { 0.0 } else { bn };
                let ok = theta1 > 0.0 && order.iter().take(wanted).all(|&i| theta[i] > 0.0 && (last * last_row[i]).abs() <= 1e-12 * theta1);
                if ok {
                    // The eigenvectors of T_m: all its rows, the same rotations.
                    let mut d = alpha.clone();
                    let mut z = vec![0.0; steps * steps];
                    for r in 0..steps {
                        z[r * steps + r] = 1.0;
                    }
                    if !tridiagonal_ql(&mut d, &beta[..steps - 1], &mut z, steps) {
                        return None;
                    }
                    let mut order: Vec<usize> = (0..steps).collect();
                    order.sort_by(|&x, &y| d[y].total_cmp(&d[x]));
                    let th: Vec<f64> = order.iter().take(wanted).map(|&i| d[i]).collect();
                    let s = DMatrix::from_fn(steps, count, |r, c| z[order[c] * steps + r]);
                    converged = Some((th, s));
                    break;
                }
            }
        }
        v = w;
        mv = mw;
    }
    let (theta, s) = converged?;
    // Ritz vectors, each refined by one inverse-iteration step y = K⁻¹Mx (the error in the
    // stiff high modes j shrinks by ω²_i/ω²_j: the residual measures those most), then a
    // Rayleigh–Ritz step on the span of the y.
    let (mut y, mut ky, mut my) = (DMatrix::zeros(n, count), DMatrix::zeros(n, count), DMatrix::zeros(n, count));
    for c in 0..count {
        // Mx = Σ s_rc M v_r from the stored M v_r.
        let mut z = DVector::zeros(n);
        for (r, mq) in m_basis.iter().enumerate() {
            z.axpy(s[(r, c)], mq, 1.0);
        }
        op.solve_mut(&mut z);
        let mz = band_mul(m, b, &z);
        let norm = z.dot(&mz).max(0.0).sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        let kz = band_mul(k, b, &z);
        y.set_column(c, &(z / norm));
        my.set_column(c, &(mz / norm));
        ky.set_column(c, &(kz / norm));
    }
    let kr = y.transpose() * &ky;
    let mr = y.transpose() * &my;
    let lr = mr.cholesky()?.l();
    let xr = lr.solve_lower_triangular(&kr)?;
    let ar = lr.solve_lower_triangular(&xr.transpose())?;
    let eig = SymmetricEigen::try_new((&ar + ar.transpose()) * 0.5, 1e-15, EIGEN_MAX_ITER)?;
    let mut order: Vec<usize> = (0..count).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let zr = lr.transpose().solve_upper_triangular(&eig.eigenvectors)?;
    let mut pairs = Vec::with_capacity(count);
    for &c in &order {
        let zc = zr.column(c);
        let x = &y * zc;
        let kx = &ky * zc;
        let mx = &my * zc;
        let xm = x.dot(&mx);
        if !greater(xm, 0.0) {
            return None;
        }
        let lam = x.dot(&kx) / xm;
        let residual = (&kx - &mx * lam).norm();
        if !residual.is_finite() || greater(residual, MODE_RESIDUAL_TOLERANCE * kx.norm()) {
            return None;
        }
        pairs.push((lam, x / xm.sqrt()));
    }
    // Sturm check halfway to the next eigenvalue.
    let lam_next = 1.0 / theta[count];
    let lam_last = pairs[count - 1].0;
    if !greater(lam_next, lam_last) {
        return None;
    }
    // Coincident eigenvalues have no unique shapes: leave them to the reference solver.
    let gaps_ok = pairs.windows(2).map(|w| (w[0].0, w[1].0)).chain([(lam_last, lam_next)]).all(|(a, c)| c - a > CLUSTER_GAP * c.abs());
    if !gaps_ok {
        return None;
    }
    let mu = 0.5 * (lam_last + lam_next);
    let sturm = BandLdl::factor(k, 1.0, Some((m, -mu)), b, false)?;
    (sturm.negative_pivots() == count).then_some(pairs)
}

/// Kinetic-energy shares of a shape in the DOF groups (diagonal blocks of M), for a mass matrix
/// of half-bandwidth `b` (the sums skip the zeros outside).
fn mode_content_band(m: &DMatrix<f64>, b: usize, shape: &DVector<f64>) -> ModeContent {
    let n = shape.len();
    let groups: Vec<usize> = (0..n).map(|i| group(dof_kind(i))).collect();
    let mut e = [0.0f64; 4];
    for j in 0..n {
        let (gj, sj) = (groups[j], shape[j]);
        if sj == 0.0 {
            continue;
        }
        let col = m.column(j);
        let mut acc = 0.0;
        for i in j.saturating_sub(b)..(j + b + 1).min(n) {
            if groups[i] == gj {
                acc += shape[i] * col[i];
            }
        }
        e[gj] += acc * sj;
    }
    let total: f64 = e.iter().map(|v| v.max(0.0)).sum::<f64>().max(1e-300);
    ModeContent {
        lead: e[0].max(0.0) / total,
        flap: e[1].max(0.0) / total,
        torsion: e[2].max(0.0) / total,
        extension: e[3].max(0.0) / total,
    }
}

fn group(k: DofKind) -> usize {
    match k {
        DofKind::Lead | DofKind::LeadSlope => 0,
        DofKind::Flap | DofKind::FlapSlope => 1,
        DofKind::Twist => 2,
        DofKind::Extension => 3,
    }
}

/// Label each mode by its dominant content, numbering each kind in ascending frequency.
pub fn label_modes(modes: &mut [Mode]) {
    let mut counts = [0usize; 4];
    for m in modes.iter_mut() {
        let c = m.content;
        let shares = [c.flap, c.lead, c.torsion, c.extension];
        let (k, _) = shares.iter().enumerate().fold((0, -1.0), |acc, (i, &v)| if v > acc.1 { (i, v) } else { acc });
        counts[k] += 1;
        m.label = format!("{}{}", counts[k], ["F", "L", "T", "E"][k]);
    }
}

/// Eigenvalues of the symmetric tridiagonal matrix (diagonal `d`, sub-diagonal `e`) by the
/// implicit QL algorithm with Wilkinson shifts (Numerical Recipes `tqli`; Golub & Van Loan
/// §8.3), overwriting `d`. `z` holds `rows` rows of a matrix Z (column-major, column i in
/// `z[i·rows ..]`) multiplied by the same rotations: starting from rows of the identity it ends
/// as those rows of the eigenvector matrix (eigenvector i is column i). `false` if an eigenvalue
/// needs more than 60 sweeps.
fn tridiagonal_ql(d: &mut [f64], e: &[f64], z: &mut [f64], rows: usize) -> bool {
    let n = d.len();
    if n == 0 {
        return true;
    }
    let mut e: Vec<f64> = e.iter().copied().chain(std::iter::once(0.0)).take(n).collect();
    for l in 0..n {
        let mut iterations = 0;
        loop {
            let mut m = l;
            while m + 1 < n {
                let dd = d[m].abs() + d[m + 1].abs();
                if e[m].abs() <= f64::EPSILON * dd {
                    break;
                }
                m += 1;
            }
            if m == l {
                break;
            }
            iterations += 1;
            if iterations > 60 {
                return false;
            }
            let mut g = (d[l + 1] - d[l]) / (2.0 * e[l]);
            let mut r = hypot(g, 1.0);
            g = d[m] - d[l] + e[l] / (g + r.copysign(g));
            let (mut s, mut c, mut p) = (1.0, 1.0, 0.0);
            let mut underflow = false;
            for i in (l..m).rev() {
                let f = s * e[i];
                let bb = c * e[i];
                r = hypot(f, g);
                e[i + 1] = r;
                if r == 0.0 {
                    d[i + 1] -= p;
                    e[m] = 0.0;
                    underflow = true;
                    break;
                }
                s = f / r;
                c = g / r;
                g = d[i + 1] - p;
                r = (d[i] - g) * s + 2.0 * c * bb;
                p = s * r;
                d[i + 1] = g + p;
                g = c * r - bb;
                let (zi, zi1) = z[i * rows..(i + 2) * rows].split_at_mut(rows);
                for (a, f) in zi.iter_mut().zip(zi1.iter_mut()) {
                    let fv = *f;
                    *f = s * *a + c * fv;
                    *a = c * *a - s * fv;
                }
            }
            if underflow {
                continue;
            }
            d[l] -= p;
            e[l] = g;
            e[m] = 0.0;
        }
    }
    true
}

/// √(a² + b²) without overflow or underflow (scaled by the larger magnitude).
fn hypot(a: f64, b: f64) -> f64 {
    let (a, b) = (a.abs(), b.abs());
    let (big, small) = if a >= b { (a, b) } else { (b, a) };
    if big == 0.0 || !big.is_finite() {
        return big + small;
    }
    let t = small / big;
    big * (1.0 + t * t).sqrt()
}

/// aᵀb over slices (the Lanczos inner loops).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// y += αx over slices.
fn axpy(y: &mut [f64], alpha: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}
