//! The p-k method (paper Eq. 25) on the modal system of Eq. (24):
//! ( [k′ d′; 0 I] − p [0 −m; I 0] ) {y; ẏ} = 0, d′ = d + (c/2kW) a_I = d + a_I/ω, k′ = k_NL + a_R,
//! iterated for each mode until its reduced frequency converges, k ≈ Im(p) c/2W (here: until
//! ω = Im p converges, the same condition at every strip). With m = I (M-orthonormal modes) the
//! state matrix is [[0, I], [−k′, −d′]].

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Settings of the p-k iteration.
#[derive(Debug, Clone, Copy)]
pub struct PkSettings {
    /// Relative tolerance on ω between iterations.
    pub tolerance: f64,
    /// Secant iterations before a root still moving is handed to the bracketing search
    /// (`bracketed_root`). On the SR-3 line 98.8 % of the roots converge within 8; most of the
    /// rest cycle next to an acoustic cut-on and never converge by secant steps, so a longer
    /// run only delays the bracketing (16 instead of 60: 4–7 % fewer aerodynamic evaluations
    /// per solve, the converged roots unchanged to within the tolerance).
    pub max_iterations: usize,
}

impl Default for PkSettings {
    fn default() -> Self {
        PkSettings { tolerance: 1e-6, max_iterations: 16 }
    }
}

/// A converged (or not) p-k root.
#[derive(Debug, Clone)]
pub struct PkRoot {
    /// p = λ + iω [1/s].
    pub p: Complex64,
    /// Modal eigenvector (displacement part, unit norm).
    pub vector: DVector<Complex64>,
    pub converged: bool,
    pub iterations: usize,
    /// df/dω of f(ω) = Im p(ω) − ω at the end (the seed of the next speed's iteration).
    pub slope: Option<f64>,
}

/// Eigenvalues of a real matrix with Im p ≥ 0, by the real Schur form (iteration-capped, so a
/// hard matrix reports failure instead of hanging; docs/method/toolchain.md §3).
pub fn eigenvalues_upper(a: &DMatrix<f64>) -> Option<Vec<Complex64>> {
    let schur = a.clone().try_schur(1e-13, 20_000)?;
    let scale = a.norm().max(1e-300);
    Some(schur.complex_eigenvalues().iter().copied().filter(|p| p.im >= -1e-9 * scale).collect())
}

/// Displacement eigenvector of (p²I + p d′ + k′) y = 0 for an eigenvalue p of Eq. (25), by inverse
/// iteration on the m×m quadratic pencil (cheaper than on the 2m×2m state matrix).
pub fn quadratic_eigenvector(k: &DMatrix<f64>, d: &DMatrix<Complex64>, p: Complex64) -> Option<DVector<Complex64>> {
    let m = k.nrows();
    let shift = eigenvector_shift(p);
    let q = DMatrix::from_fn(m, m, |i, j| {
        let diag = if i == j { shift * shift } else { Complex64::new(0.0, 0.0) };
        diag + shift * d[(i, j)] + Complex64::new(k[(i, j)], 0.0)
    });
    pencil_null_vector(q)
}

/// The shift near eigenvalue `p` at which a pencil is factorised for its eigenvector (just off
/// `p`, so that the factorisation is not exactly singular).
pub(crate) fn eigenvector_shift(p: Complex64) -> Complex64 {
    p + Complex64::new(1e-10, 1e-10) * p.norm().max(1e-6)
}

/// The null vector of the nearly singular matrix `q` (a quadratic pencil at a shift next to its
/// eigenvalue), by three steps of inverse iteration from a fixed start, unit norm.
pub(crate) fn pencil_null_vector(q: DMatrix<Complex64>) -> Option<DVector<Complex64>> {
    let n = q.nrows();
    let lu = q.lu();
    let mut v = DVector::from_fn(n, |i, _| Complex64::new(1.0 + 0.1 * i as f64, 0.3));
    for _ in 0..3 {
        v = lu.solve(&v)?;
        let norm = v.norm();
        if !norm.is_finite() || norm == 0.0 {
            return None;
        }
        v /= Complex64::new(norm, 0.0);
    }
    Some(v)
}

/// State matrix [[0, I], [−k′, −d′]] of Eq. (25) for modal stiffness `k`, damping `d` and the
/// modal aerodynamic matrix `a` at frequency ω.
pub fn state_matrix(k: &DMatrix<f64>, d: &DMatrix<f64>, a: &DMatrix<Complex64>, omega: f64) -> DMatrix<f64> {
    let m = k.nrows();
    let mut s = DMatrix::zeros(2 * m, 2 * m);
    let w = omega.abs().max(1e-9);
    for i in 0..m {
        s[(i, m + i)] = 1.0;
        for j in 0..m {
            s[(m + i, j)] = -(k[(i, j)] + a[(i, j)].re);
            s[(m + i, m + j)] = -(d[(i, j)] + a[(i, j)].im / w);
        }
    }
    s
}

/// Rayleigh-quotient (inverse) iteration on the state matrix from a nearby eigenpair: the root
/// followed between two p-k iterations moves little, so 1–3 complex 2m×2m solves replace a
/// full Schur decomposition.
pub fn refine_eigenpair(st: &DMatrix<f64>, p0: Complex64, x0: &DVector<Complex64>) -> Option<(Complex64, DVector<Complex64>)> {
    refine_complex(&st.map(|v| Complex64::new(v, 0.0)), p0, x0)
}

/// As [`refine_eigenpair`] on a complex state matrix (the mistuned coupled system's).
pub fn refine_complex(a: &DMatrix<Complex64>, p0: Complex64, x0: &DVector<Complex64>) -> Option<(Complex64, DVector<Complex64>)> {
    let n = a.nrows();
    let mut p = p0;
    let mut x = x0.clone();
    for _ in 0..6 {
        let mut m = a.clone();
        let shift = p + Complex64::new(1e-13, 1e-13) * p.norm().max(1.0);
        for i in 0..n {
            m[(i, i)] -= shift;
        }
        let z = m.lu().solve(&x)?;
        let norm = z.norm();
        if !norm.is_finite() || norm == 0.0 {
            return None;
        }
        x = z / Complex64::new(norm, 0.0);
        let ax = a * &x;
        let p_new = x.dotc(&ax);
        let done = (p_new - p).norm() <= 1e-12 * p_new.norm().max(1.0);
        p = p_new;
        if done {
            break;
        }
    }
    let residual = (a * &x - &x * p).norm();
    (residual <= 1e-8 * (a.norm() + p.norm())).then_some((p, x))
}

/// The next trial frequency of the p-k iteration, which seeks the fixed point ω = Im p(ω): the
/// secant step on f(ω) = Im p(ω) − ω once two iterates are known (near an acoustic cut-on
/// dIm p/dω is large and the plain update ω ← Im p converges slowly or not at all), bounded by
/// a few plain steps and by 10 % of ω; the plain update otherwise.
#[derive(Debug, Default)]
pub(crate) struct FrequencyUpdate {
    previous: Option<(f64, f64)>,
    /// df/dω from the last two iterates (or handed in from the neighbouring speed).
    slope: Option<f64>,
}

impl FrequencyUpdate {
    fn next(&mut self, omega: f64, new: f64) -> f64 {
        let f = new - omega;
        if let Some((w0, f0)) = self.previous {
            if f != f0 && w0 != omega {
                self.slope = Some((f - f0) / (omega - w0));
            }
        }
        let step = match self.slope {
            Some(s) if s != 0.0 => {
                let newton = -f / s;
                let bound = (4.0 * f.abs()).max(1e-3 * omega.abs()).min(0.1 * omega.abs());
                if newton.is_finite() {
                    newton.clamp(-bound, bound)
                } else {
                    f
                }
            }
            _ => f,
        };
        self.previous = Some((omega, f));
        omega + step
    }
}

/// |⟨a, b⟩| / (|a||b|) on the displacement part.
pub(crate) fn correlation(a: &DVector<Complex64>, b: &DVector<Complex64>) -> f64 {
    let m = a.len().min(b.len());
    let mut dot = Complex64::new(0.0, 0.0);
    let (mut na, mut nb) = (0.0, 0.0);
    for i in 0..m {
        dot += a[i].conj() * b[i];
        na += a[i].norm_sqr();
        nb += b[i].norm_sqr();
    }
    if na == 0.0 || nb == 0.0 {
        return 0.0;
    }
    dot.norm() / (na * nb).sqrt()
}

/// One p-k system: what the iteration ([`pk_iterate`]) needs at a trial frequency ω. The tuned
/// blade of one interblade phase is [`TunedSystem`]; the mistuned rotor's coupled travelling
/// waves are `flutter::mistuning::CoupledSystem` (docs/method/mistuning.md §3).
pub(crate) trait PkSystem {
    /// The matrices at trial frequency ω.
    type At;
    fn at(&self, omega: f64) -> Self::At;
    /// Rayleigh-quotient refinement of the eigenpair (p0, x0) (state-space vector) at `at`.
    fn refine(&self, at: &Self::At, p0: Complex64, x0: &DVector<Complex64>) -> Option<(Complex64, DVector<Complex64>)>;
    /// The root continuing `reference` (displacement eigenvector) at `at`.
    fn follow(&self, at: &Self::At, omega: f64, reference: &DVector<Complex64>) -> Option<(Complex64, DVector<Complex64>)>;
    /// Displacement unknowns.
    fn size(&self) -> usize;
}

/// The tuned system of Eq. (25) for one interblade phase: modal stiffness, damping and the modal
/// aerodynamic matrix at each trial frequency.
pub(crate) struct TunedSystem<'a> {
    pub k: &'a DMatrix<f64>,
    pub d: &'a DMatrix<f64>,
    pub aero: &'a dyn Fn(f64) -> DMatrix<Complex64>,
}

impl PkSystem for TunedSystem<'_> {
    type At = (DMatrix<Complex64>, DMatrix<f64>);
    fn at(&self, omega: f64) -> Self::At {
        let a = (self.aero)(omega);
        let st = state_matrix(self.k, self.d, &a, omega);
        (a, st)
    }
    fn refine(&self, at: &Self::At, p0: Complex64, x0: &DVector<Complex64>) -> Option<(Complex64, DVector<Complex64>)> {
        refine_eigenpair(&at.1, p0, x0)
    }
    fn follow(&self, at: &Self::At, omega: f64, reference: &DVector<Complex64>) -> Option<(Complex64, DVector<Complex64>)> {
        followed_root(self.k, self.d, &at.0, &at.1, omega, reference)
    }
    fn size(&self) -> usize {
        self.k.nrows()
    }
}

/// p-k iteration for one mode: start at `omega0`, follow the root whose eigenvector correlates
/// best with `reference` (displacement part, modal coordinates), until ω converges. With
/// `slope0` (the slope of f(ω) = Im p(ω) − ω of the same root at the neighbouring speed) the
/// first update is a Newton step instead of the plain ω ← Im p.
pub fn pk_root_seeded(
    k: &DMatrix<f64>,
    d: &DMatrix<f64>,
    aero: &dyn Fn(f64) -> DMatrix<Complex64>,
    omega0: f64,
    slope0: Option<f64>,
    reference: &DVector<Complex64>,
    s: &PkSettings,
) -> Option<PkRoot> {
    pk_iterate(&TunedSystem { k, d, aero }, omega0, slope0, reference, s)
}

/// The p-k iteration of [`pk_root_seeded`] on any [`PkSystem`].
pub(crate) fn pk_iterate<S: PkSystem>(
    sys: &S,
    omega0: f64,
    slope0: Option<f64>,
    reference: &DVector<Complex64>,
    s: &PkSettings,
) -> Option<PkRoot> {
    let m = sys.size();
    let mut omega = omega0.abs().max(1e-6);
    let mut last: Option<PkRoot> = None;
    // State-space eigenvector of the root followed, for the refinement between iterations.
    let mut state: Option<(Complex64, DVector<Complex64>)> = None;
    let mut update = FrequencyUpdate { previous: None, slope: slope0 };
    for it in 1..=s.max_iterations {
        let at = sys.at(omega);
        if let Some((p0, x0)) = state.take() {
            if let Some((p, x)) = sys.refine(&at, p0, &x0).filter(|(p, _)| p.im > 0.0) {
                let disp = DVector::from_fn(m, |i, _| x[i]);
                let norm = disp.norm().max(1e-300);
                let v = disp / Complex64::new(norm, 0.0);
                let new = p.im;
                let done = (new - omega).abs() <= s.tolerance * omega.max(1e-6);
                omega = update.next(omega, new);
                last = Some(PkRoot { p, vector: v, converged: done, iterations: it, slope: update.slope });
                state = Some((p, x));
                if done {
                    break;
                }
                continue;
            }
        }
        let (p, v) = sys.follow(&at, omega, reference)?;
        state = Some((p, DVector::from_fn(2 * m, |i, _| if i < m { v[i] } else { v[i - m] * p })));
        let new = p.im;
        let done = (new - omega).abs() <= s.tolerance * omega.max(1e-6);
        omega = update.next(omega, new);
        last = Some(PkRoot { p, vector: v, converged: done, iterations: it, slope: update.slope });
        if done {
            break;
        }
    }
    match last {
        Some(root) if !root.converged => Some(bracketed_root(sys, &root, reference, s).unwrap_or(root)),
        other => other,
    }
}

/// The root of the state matrix `st` (at trial frequency ω, modal aerodynamic matrix `a`) that
/// continues `reference`: of the three roots nearest ω in frequency, the one whose displacement
/// eigenvector correlates best with it (eigenvectors only for those three).
fn followed_root(
    k: &DMatrix<f64>,
    d: &DMatrix<f64>,
    a: &DMatrix<Complex64>,
    st: &DMatrix<f64>,
    omega: f64,
    reference: &DVector<Complex64>,
) -> Option<(Complex64, DVector<Complex64>)> {
    let m = k.nrows();
    let w = omega.abs().max(1e-9);
    let kp = DMatrix::from_fn(m, m, |i, j| k[(i, j)] + a[(i, j)].re);
    let dp = DMatrix::from_fn(m, m, |i, j| Complex64::new(d[(i, j)] + a[(i, j)].im / w, 0.0));
    let mut candidates: Vec<Complex64> = eigenvalues_upper(st)?.into_iter().filter(|p| p.im > 0.0).collect();
    candidates.sort_by(|a, b| (a.im - omega).abs().total_cmp(&(b.im - omega).abs()));
    candidates.truncate(3);
    let (_, p, v) = candidates
        .into_iter()
        .filter_map(|p| quadratic_eigenvector(&kp, &dp, p).map(|v| (correlation(reference, &v), p, v)))
        .max_by(|x, y| x.0.total_cmp(&y.0))?;
    Some((p, v))
}

/// Where the iteration failed (next to an acoustic cut-on f(ω) = Im p(ω) − ω has a square-root
/// cusp and the secant steps can cycle): the fixed point bracketed by a sign change of f found
/// stepping out from the last iterate (±0.2 % … ±10 %), then located by Illinois regula falsi to
/// the same tolerance; each evaluation follows the root best correlated with `reference`. None
/// when no sign change is found or f jumps across it (a root switch, not a fixed point).
fn bracketed_root<S: PkSystem>(sys: &S, failed: &PkRoot, reference: &DVector<Complex64>, s: &PkSettings) -> Option<PkRoot> {
    let mut evaluations = 0;
    let mut eval = |omega: f64| -> Option<(f64, Complex64, DVector<Complex64>)> {
        evaluations += 1;
        let (p, v) = sys.follow(&sys.at(omega), omega, reference)?;
        Some((p.im - omega, p, v))
    };
    let centre = failed.p.im.abs().max(1e-6);
    let (f0, p0, v0) = eval(centre)?;
    if f0.abs() <= s.tolerance * centre {
        return Some(PkRoot { p: p0, vector: v0, converged: true, iterations: failed.iterations + evaluations, slope: failed.slope });
    }
    // Step out on both sides until f changes sign between two neighbouring samples.
    let mut bracket = None;
    let (mut lo_prev, mut hi_prev) = ((centre, f0), (centre, f0));
    for delta in [0.002, 0.005, 0.01, 0.02, 0.05, 0.1] {
        let lo = centre * (1.0 - delta);
        let (fl, _, _) = eval(lo)?;
        if fl.signum() != lo_prev.1.signum() {
            bracket = Some(((lo, fl), lo_prev));
            break;
        }
        lo_prev = (lo, fl);
        let hi = centre * (1.0 + delta);
        let (fh, _, _) = eval(hi)?;
        if fh.signum() != hi_prev.1.signum() {
            bracket = Some((hi_prev, (hi, fh)));
            break;
        }
        hi_prev = (hi, fh);
    }
    let ((mut a, mut fa), (mut b, mut fb)) = bracket?;
    // Illinois: halve the retained end's value when the same end is kept twice.
    let mut side = 0i8;
    for _ in 0..60 {
        let c = (a * fb - b * fa) / (fb - fa);
        let (fc, p, v) = eval(c)?;
        if fc.abs() <= s.tolerance * c.abs() {
            let slope = (fb - fa) / (b - a);
            return Some(PkRoot {
                p,
                vector: v,
                converged: true,
                iterations: failed.iterations + evaluations,
                slope: slope.is_finite().then_some(slope),
            });
        }
        if (b - a).abs() <= s.tolerance * c.abs() {
            return None; // f changes sign without a zero: the followed root switched
        }
        if fc.signum() == fa.signum() {
            (a, fa) = (c, fc);
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            (b, fb) = (c, fc);
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    None
}
