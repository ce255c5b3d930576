//! Natural modes about the steady equilibrium: [K_L + K′_NL(q₀)]φ = ω²[M]φ (paper Eq. 23 without
//! damping and air), M-orthonormal, each labelled by its dominant content and tracked along sweeps
//! by the modal assurance criterion.

use super::assembly::{dof_kind, gyroscopic, mass, potential_gradient, DofKind};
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
        self.omega / (2.0 * std::f64::consts::PI)
    }
}

/// Iteration cap of the symmetric eigen-solver (never loop unbounded: nalgebra's default can hang).
const EIGEN_MAX_ITER: usize = 10_000;

/// The lowest `count` modes of the symmetric generalised problem K φ = ω² M φ, by Cholesky
/// reduction A = L⁻¹KL⁻ᵀ and the symmetric QR algorithm (toolchain.md §3).
pub fn natural_modes(sys: &LinearSystem, count: usize) -> Result<Vec<Mode>> {
    let n = sys.mass.nrows();
    let chol = sys
        .mass
        .clone()
        .cholesky()
        .ok_or_else(|| Error::not_converged("modal analysis", "the mass matrix is not positive definite"))?;
    let l = chol.l();
    let x = l
        .solve_lower_triangular(&sys.stiffness)
        .ok_or_else(|| Error::not_converged("modal analysis", "singular mass factor"))?;
    let a = l
        .solve_lower_triangular(&x.transpose())
        .ok_or_else(|| Error::not_converged("modal analysis", "singular mass factor"))?;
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
        let mut shape = lt.solve_upper_triangular(&y).ok_or_else(|| Error::not_converged("modal analysis", "singular mass factor"))?;
        // Sign convention: the largest translational tip component positive, so plots are stable.
        let (imax, _) = shape.iter().enumerate().fold((0, 0.0), |acc, (k, v)| if v.abs() > acc.1 { (k, v.abs()) } else { acc });
        if shape[imax] < 0.0 {
            shape = -shape;
        }
        let content = mode_content(&sys.mass, &shape);
        let omega = lam.signum() * lam.abs().sqrt();
        modes.push(Mode { omega, shape, content, label: String::new() });
    }
    label_modes(&mut modes);
    Ok(modes)
}

/// Kinetic-energy shares of a shape in the DOF groups (diagonal blocks of M).
pub fn mode_content(m: &DMatrix<f64>, shape: &DVector<f64>) -> ModeContent {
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
        for i in 0..n {
            if groups[i] == gj {
                acc += shape[i] * col[i];
            }
        }
        e[gj] += acc * sj;
    }
    let total: f64 = e.iter().map(|v| v.max(0.0)).sum::<f64>().max(1e-300);
    ModeContent { lead: e[0].max(0.0) / total, flap: e[1].max(0.0) / total, torsion: e[2].max(0.0) / total, extension: e[3].max(0.0) / total }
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

/// Modal assurance criterion weighted by M: (aᵀMb)² / ((aᵀMa)(bᵀMb)).
pub fn mac(m: &DMatrix<f64>, a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    let mb = m * b;
    let ab = a.dot(&mb);
    let aa = a.dot(&(m * a));
    let bb = b.dot(&mb);
    if aa <= 0.0 || bb <= 0.0 {
        return 0.0;
    }
    ab * ab / (aa * bb)
}

/// Order `current` so that entry k continues `previous[k]`: greedy assignment by largest MAC.
/// Returns, for each previous mode, the index into `current`.
pub fn track(m: &DMatrix<f64>, previous: &[DVector<f64>], current: &[Mode]) -> Vec<usize> {
    let m_current: Vec<DVector<f64>> = current.iter().map(|c| m * &c.shape).collect();
    let norms_current: Vec<f64> = current.iter().zip(&m_current).map(|(c, mc)| c.shape.dot(mc)).collect();
    let mut pairs = Vec::new();
    for (i, p) in previous.iter().enumerate() {
        let pp = p.dot(&(m * p));
        for (j, mc) in m_current.iter().enumerate() {
            let ab = p.dot(mc);
            let value = if pp > 0.0 && norms_current[j] > 0.0 { ab * ab / (pp * norms_current[j]) } else { 0.0 };
            pairs.push((value, i, j));
        }
    }
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut assigned = vec![usize::MAX; previous.len()];
    let mut used = vec![false; current.len()];
    for (_, i, j) in pairs {
        if assigned[i] == usize::MAX && !used[j] {
            assigned[i] = j;
            used[j] = true;
        }
    }
    // Any previous mode left without a partner (fewer current modes) keeps its own index.
    for (i, a) in assigned.iter_mut().enumerate() {
        if *a == usize::MAX {
            *a = i.min(current.len().saturating_sub(1));
        }
    }
    assigned
}
