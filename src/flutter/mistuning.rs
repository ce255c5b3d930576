//! Blade mistuning on the tuned σ-by-σ aerodynamics (docs/method/mistuning.md): blade j's modal
//! stiffness is (1 + δ_j)² times the tuned one, every mode, the aerodynamic matrices A(σ_r, k)
//! stay the tuned ones. In travelling-wave coordinates q_j = (1/√B) Σ_r Q_r e^{ijσ_r} (Smith's σ:
//! blade j's motion is blade 0's times e^{ijσ}) the tuned blocks stay on the diagonal and the
//! discrete Fourier harmonics ĉ_p of c_j = (1 + δ_j)² − 1 couple them (mistuning.md Eq. 3):
//!
//!   [p² + p(d + a_I(σ_r)/ω) + k + a_R(σ_r)] Q_r + Σ_s ĉ_{r−s} k̄ Q_s = 0.
//!
//! A pattern of period two (the alternate pattern δ_j = ε(−1)^j among them) has only the harmonics
//! 0 and B/2: σ_r couples with σ_r + π only, B/2 independent problems of 2m unknowns ("pairs");
//! any other pattern is the full problem of B·m unknowns. Each root is a p-k iteration
//! (`pk::pk_iterate`) on the coupled system, every wave of its group evaluated at the same trial
//! frequency.

use super::aero_line::{AeroDatabase, AeroEvaluation};
use super::modal::ModalLine;
use super::onset::RecordedAero;
use super::parallel::parallel_map;
use super::pk::{correlation, pk_iterate, refine_complex, PkRoot, PkSettings, PkSystem};
use super::solution::Verdict;
use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::cell::Cell;

/// Largest |δ_j| a pattern may have (a blade 50 % off is no longer the same blade).
pub const MAX_DEVIATION: f64 = 0.5;

/// A mistuning pattern: the fractional frequency deviation δ_j of every blade j = 0 … B−1 (blade
/// j + 1 follows blade j, Smith's blade numbering; docs/method/mistuning.md §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mistuning {
    pub deviations: Vec<f64>,
}

/// How the mistuned system is split.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MistuningMethod {
    /// Pairs (σ_r, σ_r + π) when the pattern has period two and B is even, else the full problem.
    Auto,
    /// The full B·m problem whatever the pattern (the check on the pairs).
    Full,
    /// As reported: the pairs were solved.
    Pairs,
}

impl Mistuning {
    /// δ_j = ε(−1)^j for `blades` blades; `key` names the input in an error.
    pub fn alternate(blades: usize, epsilon: f64, key: &str) -> Result<Mistuning> {
        if !blades.is_multiple_of(2) || blades < 2 {
            return Err(Error::input(key, format!("alternate mistuning needs an even number of blades, got {blades}")));
        }
        let deviations = (0..blades).map(|j| if j % 2 == 0 { epsilon } else { -epsilon }).collect();
        Self::pattern(blades, deviations, key)
    }

    /// The pattern δ_0 … δ_{B−1}, checked: one per blade, finite, |δ| < [`MAX_DEVIATION`].
    pub fn pattern(blades: usize, deviations: Vec<f64>, key: &str) -> Result<Mistuning> {
        if deviations.len() != blades {
            return Err(Error::input(key, format!("needs one deviation per blade ({blades}), got {}", deviations.len())));
        }
        for (j, d) in deviations.iter().enumerate() {
            if !d.is_finite() {
                return Err(Error::input(key, format!("deviation of blade {j} must be a finite number, got {d}")));
            }
            if d.abs() >= MAX_DEVIATION {
                return Err(Error::input(key, format!("deviation of blade {j} is {d}: |δ| must stay below {MAX_DEVIATION}")));
            }
        }
        Ok(Mistuning { deviations })
    }

    /// δ_j = std · z_j, z_j standard normal from the seeded generator [`normal_draws`].
    pub fn random(blades: usize, std: f64, seed: u64, key: &str) -> Result<Mistuning> {
        if !std.is_finite() || std < 0.0 {
            return Err(Error::input(format!("{key}.std"), format!("must be a finite number ≥ 0, got {std}")));
        }
        let deviations = normal_draws(seed, blades).into_iter().map(|z| std * z).collect();
        Self::pattern(blades, deviations, key)
    }

    pub fn blades(&self) -> usize {
        self.deviations.len()
    }

    /// c_j = (1 + δ_j)² − 1: blade j's stiffness deviation as a fraction of the tuned stiffness.
    pub fn stiffness_deviations(&self) -> Vec<f64> {
        self.deviations.iter().map(|d| (1.0 + d) * (1.0 + d) - 1.0).collect()
    }

    /// ĉ_p = (1/B) Σ_j c_j e^{−ij2πp/B}, p = 0 … B−1 (docs/method/mistuning.md Eq. 3).
    pub fn harmonics(&self) -> Vec<Complex64> {
        let c = self.stiffness_deviations();
        let b = c.len();
        (0..b)
            .map(|p| {
                let sum: Complex64 = c
                    .iter()
                    .enumerate()
                    .map(|(j, cj)| Complex64::from_polar(*cj, -2.0 * std::f64::consts::PI * ((j * p) % b) as f64 / b as f64))
                    .sum();
                sum / b as f64
            })
            .collect()
    }

    /// Whether δ_j depends on the parity of j only (with B even): only ĉ_0 and ĉ_{B/2} are non-zero.
    pub fn has_period_two(&self) -> bool {
        let b = self.blades();
        b.is_multiple_of(2) && b >= 2 && (2..b).all(|j| self.deviations[j] == self.deviations[j - 2])
    }

    /// The groups of coupled travelling waves (indices r of σ_r = 2πr/B) and the method used.
    pub fn groups(&self, method: MistuningMethod) -> (Vec<Vec<usize>>, MistuningMethod) {
        let b = self.blades();
        if method != MistuningMethod::Full && self.has_period_two() {
            ((0..b / 2).map(|r| vec![r, r + b / 2]).collect(), MistuningMethod::Pairs)
        } else {
            (vec![(0..b).collect()], MistuningMethod::Full)
        }
    }

    /// The n×n matrix of harmonics coupling the waves `group`: entry (a, b) = ĉ_{r_a − r_b}.
    pub fn coupling(&self, group: &[usize]) -> DMatrix<Complex64> {
        let h = self.harmonics();
        let b = h.len();
        DMatrix::from_fn(group.len(), group.len(), |x, y| h[(group[x] + b - group[y]) % b])
    }
}

/// `n` standard normal draws from seed `seed`: splitmix64 uniforms, Box–Muller pairs (the same
/// pattern on every platform for one seed).
pub fn normal_draws(seed: u64, n: usize) -> Vec<f64> {
    let mut state = seed;
    let mut uniform = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        // (0, 1]: 53 bits, never zero
        ((z >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    };
    let mut out = Vec::with_capacity(n + 1);
    while out.len() < n {
        let (u1, u2) = (uniform(), uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let t = 2.0 * std::f64::consts::PI * u2;
        out.push(r * t.cos());
        out.push(r * t.sin());
    }
    out.truncate(n);
    out
}

/// One travelling wave's block at a trial frequency: (p² M + p D + K) Q = 0 with the tuned
/// aerodynamics in it (for the blade: M = I, D = d + a_I/ω, K = k + a_R, Eq. 25).
#[derive(Debug, Clone)]
pub struct WaveBlock {
    pub mass: DMatrix<Complex64>,
    pub damping: DMatrix<Complex64>,
    pub stiffness: DMatrix<Complex64>,
}

impl WaveBlock {
    /// The blade's block of Eq. (25): modal stiffness `k`, damping `d`, modal aerodynamic matrix `a` at ω.
    pub fn blade(k: &DMatrix<f64>, d: &DMatrix<f64>, a: &DMatrix<Complex64>, omega: f64) -> WaveBlock {
        let m = k.nrows();
        let w = omega.abs().max(1e-9);
        WaveBlock {
            mass: DMatrix::identity(m, m),
            damping: DMatrix::from_fn(m, m, |i, j| Complex64::new(d[(i, j)] + a[(i, j)].im / w, 0.0)),
            stiffness: DMatrix::from_fn(m, m, |i, j| Complex64::new(k[(i, j)] + a[(i, j)].re, 0.0)),
        }
    }
}

/// The coupled system of one group of travelling waves (docs/method/mistuning.md Eq. 3–4):
/// `blocks(ω)` gives each wave's block at trial frequency ω, `coupling` the harmonics between the
/// waves ([`Mistuning::coupling`]), `kbar` the tuned stiffness the pattern scales.
pub struct CoupledSystem<'a> {
    pub blocks: &'a dyn Fn(f64) -> Vec<WaveBlock>,
    pub coupling: &'a DMatrix<Complex64>,
    pub kbar: &'a DMatrix<Complex64>,
}

/// The assembled coupled matrices at one trial frequency.
pub struct CoupledAt {
    mass: DMatrix<Complex64>,
    damping: DMatrix<Complex64>,
    stiffness: DMatrix<Complex64>,
    /// [[0, I], [−M⁻¹K, −M⁻¹D]]; None when M is singular.
    state: Option<DMatrix<Complex64>>,
}

impl CoupledSystem<'_> {
    /// The matrices of the group at ω: block-diagonal M and D, K = diag(K_r) + [ĉ_{r−s} k̄].
    pub fn assemble(&self, omega: f64) -> CoupledAt {
        let blocks = (self.blocks)(omega);
        let n = blocks.len();
        let m = self.kbar.nrows();
        let size = n * m;
        let zero = Complex64::new(0.0, 0.0);
        let mut mass = DMatrix::from_element(size, size, zero);
        let mut damping = mass.clone();
        let mut stiffness = mass.clone();
        for (x, bx) in blocks.iter().enumerate() {
            for i in 0..m {
                for j in 0..m {
                    mass[(x * m + i, x * m + j)] = bx.mass[(i, j)];
                    damping[(x * m + i, x * m + j)] = bx.damping[(i, j)];
                    stiffness[(x * m + i, x * m + j)] = bx.stiffness[(i, j)];
                }
            }
            for y in 0..n {
                let c = self.coupling[(x, y)];
                if c != zero {
                    for i in 0..m {
                        for j in 0..m {
                            stiffness[(x * m + i, y * m + j)] += c * self.kbar[(i, j)];
                        }
                    }
                }
            }
        }
        let identity = mass == DMatrix::identity(size, size);
        let (mk, md) = if identity {
            (stiffness.clone(), damping.clone())
        } else {
            let lu = mass.clone().lu();
            match (lu.solve(&stiffness), lu.solve(&damping)) {
                (Some(a), Some(b)) if a.iter().chain(b.iter()).all(|v| v.re.is_finite() && v.im.is_finite()) => (a, b),
                _ => return CoupledAt { mass, damping, stiffness, state: None },
            }
        };
        let mut state = DMatrix::from_element(2 * size, 2 * size, zero);
        for i in 0..size {
            state[(i, size + i)] = Complex64::new(1.0, 0.0);
            for j in 0..size {
                state[(size + i, j)] = -mk[(i, j)];
                state[(size + i, size + j)] = -md[(i, j)];
            }
        }
        CoupledAt { mass, damping, stiffness, state: Some(state) }
    }
}

/// Eigenvalues of a complex matrix (complex Schur form, iteration-capped), those with Im p > 0.
pub fn eigenvalues_positive(a: &DMatrix<Complex64>) -> Option<Vec<Complex64>> {
    let schur = nalgebra::Schur::try_new(a.clone(), 1e-13, 20_000)?;
    let (_, t) = schur.unpack();
    Some(t.diagonal().iter().copied().filter(|p| p.im > 0.0 && p.re.is_finite() && p.im.is_finite()).collect())
}

/// The roots with Im p > 0 of the coupled system at a fixed trial frequency ω (no p-k iteration:
/// for aerodynamics prescribed at a fixed reduced frequency).
pub fn coupled_eigenvalues(sys: &CoupledSystem, omega: f64) -> Option<Vec<Complex64>> {
    eigenvalues_positive(sys.assemble(omega).state.as_ref()?)
}

/// Displacement eigenvector of (p²M + pD + K) y = 0 for an eigenvalue p, by inverse iteration.
fn pencil_eigenvector(at: &CoupledAt, p: Complex64) -> Option<DVector<Complex64>> {
    let n = at.stiffness.nrows();
    let shift = super::pk::eigenvector_shift(p);
    let q = DMatrix::from_fn(n, n, |i, j| shift * shift * at.mass[(i, j)] + shift * at.damping[(i, j)] + at.stiffness[(i, j)]);
    super::pk::pencil_null_vector(q)
}

impl PkSystem for CoupledSystem<'_> {
    type At = CoupledAt;
    fn at(&self, omega: f64) -> CoupledAt {
        self.assemble(omega)
    }
    fn refine(&self, at: &CoupledAt, p0: Complex64, x0: &DVector<Complex64>) -> Option<(Complex64, DVector<Complex64>)> {
        refine_complex(at.state.as_ref()?, p0, x0)
    }
    /// Of the 3n roots nearest ω in frequency (n waves in the group; 3 for one wave, as the tuned
    /// `pk::followed_root`), the one whose eigenvector correlates best with `reference`.
    fn follow(&self, at: &CoupledAt, omega: f64, reference: &DVector<Complex64>) -> Option<(Complex64, DVector<Complex64>)> {
        self.follow_excluding(at, omega, reference, &[])
    }
    fn size(&self) -> usize {
        self.kbar.nrows() * self.coupling.nrows()
    }
}

impl CoupledSystem<'_> {
    /// As `follow`, among the roots that are not one of `claimed` ([`is_claimed`]).
    fn follow_excluding(
        &self,
        at: &CoupledAt,
        omega: f64,
        reference: &DVector<Complex64>,
        claimed: &[(Complex64, DVector<Complex64>)],
    ) -> Option<(Complex64, DVector<Complex64>)> {
        let mut candidates = eigenvalues_positive(at.state.as_ref()?)?;
        candidates.sort_by(|a, b| (a.im - omega).abs().total_cmp(&(b.im - omega).abs()));
        candidates.truncate(3 * self.coupling.nrows().max(1));
        let (_, p, v) = candidates
            .into_iter()
            .filter_map(|p| pencil_eigenvector(at, p).map(|v| (correlation(reference, &v), p, v)))
            .filter(|(_, p, v)| !is_claimed(*p, v, claimed))
            .max_by(|x, y| x.0.total_cmp(&y.0))?;
        Some((p, v))
    }
}

/// Whether the root (p, displacement or state vector) is one of `claimed`: p within
/// [`SAME_ROOT`] and the eigenvectors parallel (correlation ≥ 0.999; a degenerate root of
/// another vector is not claimed).
fn is_claimed(p: Complex64, vector: &DVector<Complex64>, claimed: &[(Complex64, DVector<Complex64>)]) -> bool {
    claimed.iter().any(|(c, v)| (p - c).norm() <= SAME_ROOT * c.norm() && correlation(v, vector) >= 0.999)
}

/// The coupled system with some roots claimed by other starts: the iteration avoids them.
struct Excluding<'a, 'b> {
    sys: &'a CoupledSystem<'b>,
    claimed: &'a [(Complex64, DVector<Complex64>)],
}

impl PkSystem for Excluding<'_, '_> {
    type At = CoupledAt;
    fn at(&self, omega: f64) -> CoupledAt {
        self.sys.assemble(omega)
    }
    fn refine(&self, at: &CoupledAt, p0: Complex64, x0: &DVector<Complex64>) -> Option<(Complex64, DVector<Complex64>)> {
        self.sys.refine(at, p0, x0).filter(|(p, x)| !is_claimed(*p, x, self.claimed))
    }
    fn follow(&self, at: &CoupledAt, omega: f64, reference: &DVector<Complex64>) -> Option<(Complex64, DVector<Complex64>)> {
        self.sys.follow_excluding(at, omega, reference, self.claimed)
    }
    fn size(&self) -> usize {
        self.sys.size()
    }
}

/// Roots of one group at one point that two starts reached (the same p, parallel eigenvectors):
/// the start whose reference correlates best keeps it, the others are solved again with every
/// kept root excluded, up to three passes (docs/method/mistuning.md §3).
fn resolve_repeats(
    sys: &CoupledSystem,
    roots: &mut [Option<PkRoot>],
    starts: &[(f64, Option<f64>, DVector<Complex64>)],
    settings: &PkSettings,
) {
    for _ in 0..3 {
        let mut again = vec![false; roots.len()];
        for a in 0..roots.len() {
            for b in a + 1..roots.len() {
                if let (Some(ra), Some(rb)) = (&roots[a], &roots[b]) {
                    if ra.converged && rb.converged && is_claimed(ra.p, &ra.vector, &[(rb.p, rb.vector.clone())]) {
                        let keep_a = correlation(&starts[a].2, &ra.vector) >= correlation(&starts[b].2, &rb.vector);
                        again[if keep_a { b } else { a }] = true;
                    }
                }
            }
        }
        if !again.contains(&true) {
            return;
        }
        let claimed: Vec<(Complex64, DVector<Complex64>)> = roots
            .iter()
            .zip(&again)
            .filter(|(_, a)| !**a)
            .filter_map(|(r, _)| r.as_ref().filter(|r| r.converged).map(|r| (r.p, r.vector.clone())))
            .collect();
        let excluding = Excluding { sys, claimed: &claimed };
        for (c, (w, slope, reference)) in starts.iter().enumerate().filter(|(c, _)| again[*c]) {
            if let Some(root) = pk_iterate(&excluding, *w, *slope, reference, settings) {
                roots[c] = Some(root);
            }
        }
    }
}

/// The p-k root of the coupled system continuing `reference` (displacement vector over the
/// group's waves and modes), started at `omega0` (`pk::pk_root_seeded` on the coupled system).
pub fn mistuned_pk_root(
    sys: &CoupledSystem,
    omega0: f64,
    slope0: Option<f64>,
    reference: &DVector<Complex64>,
    settings: &PkSettings,
) -> Option<PkRoot> {
    pk_iterate(sys, omega0, slope0, reference, settings)
}

/// What a mistuned eigenvector holds: its travelling-wave content |Q_r|² (over all B waves,
/// summing to 1), the dominant wave, and the inverse participation ratio of its blade amplitudes
/// IPR = B Σ_j|a_j|⁴/(Σ_j|a_j|²)² (1: every blade alike; B: one blade alone).
pub fn wave_content(vector: &DVector<Complex64>, group: &[usize], blades: usize, modes: usize) -> (Vec<f64>, usize, f64) {
    let mut content = vec![0.0; blades];
    for (x, &r) in group.iter().enumerate() {
        content[r] = (0..modes).map(|k| vector[x * modes + k].norm_sqr()).sum();
    }
    let total: f64 = content.iter().sum::<f64>().max(1e-300);
    content.iter_mut().for_each(|c| *c /= total);
    let dominant = (0..blades).max_by(|&a, &b| content[a].total_cmp(&content[b])).unwrap_or(0);
    let amplitude: Vec<f64> = (0..blades)
        .map(|j| {
            (0..modes)
                .map(|k| {
                    let q: Complex64 = group
                        .iter()
                        .enumerate()
                        .map(|(x, &r)| {
                            vector[x * modes + k]
                                * Complex64::from_polar(1.0, 2.0 * std::f64::consts::PI * ((j * r) % blades) as f64 / blades as f64)
                        })
                        .sum();
                    q.norm_sqr()
                })
                .sum()
        })
        .collect();
    let s2: f64 = amplitude.iter().sum();
    let s4: f64 = amplitude.iter().map(|a| a * a).sum();
    let ipr = if s2 > 0.0 { blades as f64 * s4 / (s2 * s2) } else { 1.0 };
    (content, dominant, ipr)
}

/// One root of a mistuned solve as reported.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MistunedRoot {
    /// Index of the mistuned mode ([`MistunedSolution::modes`], 0-based).
    pub id: usize,
    /// The tuned mode (1-based) and interblade phase it continues from ε = 0.
    pub mode: usize,
    pub seed_sigma_deg: f64,
    /// The dominant travelling wave's σ [deg] (largest |Q_r|²).
    pub sigma_deg: f64,
    /// p = [Re, Im] [1/s].
    pub p: [f64; 2],
    pub frequency_hz: f64,
    pub damping_ratio: f64,
    pub converged: bool,
    pub iterations: usize,
    /// |Q_r|² over r = 0 … B−1 (σ_r = 2πr/B), summing to 1.
    pub wave_content: Vec<f64>,
    /// Inverse participation ratio over the blades (1 extended … B localised on one blade).
    pub localisation: f64,
}

/// The mistuned roots at one grid point of the line.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MistunedSpeed {
    pub speed_m_s: f64,
    pub mach: f64,
    pub rpm: f64,
    pub roots: Vec<MistunedRoot>,
}

/// Where a mistuned mode's growth rate Re p crosses zero between two grid points, reported at the
/// stable one (the band taken as wide as the grid allows: an onset never later, an end never
/// earlier than the data show); `estimate_mach` interpolates Re p linearly between them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MistunedCrossing {
    pub mach: f64,
    pub estimate_mach: f64,
    pub speed_m_s: f64,
    pub rpm: f64,
    pub frequency_hz: f64,
    /// The grid points it lies between (flight Mach): stable at the first, unstable at the second.
    pub stable_mach: f64,
    pub unstable_mach: f64,
    /// The line's end (a band open at the first or last grid point, no crossing there).
    pub at_line_end: bool,
}

/// A stretch of the line on which one mistuned mode is unstable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MistunedBand {
    pub from: MistunedCrossing,
    pub to: MistunedCrossing,
    pub least_damping_ratio: f64,
}

/// One mistuned mode along the line.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MistunedMode {
    pub id: usize,
    pub mode: usize,
    pub label: String,
    pub seed_sigma_deg: f64,
    pub bands: Vec<MistunedBand>,
    /// The first grid point (flight Mach) where its root did not converge, if any.
    pub first_unknown_mach: Option<f64>,
}

/// The onset of a mistuned solve: the earliest crossing over the mistuned modes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MistunedOnset {
    /// The last stable grid point below the first unstable one ([`ONSET_METHOD`]), and the
    /// crossing interpolated between them.
    pub mach: f64,
    pub estimate_mach: f64,
    pub speed_m_s: f64,
    pub rpm: f64,
    pub frequency_hz: f64,
    pub id: usize,
    pub mode: usize,
    /// The dominant σ [deg] of the mode at the first unstable grid point.
    pub sigma_deg: f64,
    pub seed_sigma_deg: f64,
    pub stable_mach: f64,
    pub unstable_mach: f64,
    pub at_range_start: bool,
}

/// What a mistuned solve cost.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct MistuningCost {
    /// Roots solved (mistuned modes × grid points).
    pub roots: usize,
    /// One σ's section matrices at one trial frequency (the tuned solve needs one per p-k iterate;
    /// a group of n waves needs n).
    pub aero_sets: usize,
    pub aero_sets_per_root: f64,
    /// Size of the coupled problems (unknowns), and how many.
    pub unknowns: usize,
    pub problems: usize,
}

/// A mistuned solve along the operating line (docs/method/mistuning.md §4).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MistunedSolution {
    pub fiber_deg: f64,
    /// δ_j of the blades.
    pub deviations: Vec<f64>,
    pub method: MistuningMethod,
    /// σ [deg] of the waves of each coupled group.
    pub groups: Vec<Vec<f64>>,
    pub speeds: Vec<MistunedSpeed>,
    pub modes: Vec<MistunedMode>,
    pub onset: Option<MistunedOnset>,
    /// How the onset is located.
    pub onset_method: String,
    pub verdict: Verdict,
    /// Least damping ratio over every converged grid root, and the flight Mach where it is.
    pub least_damping_ratio: Option<f64>,
    pub least_damping_mach: Option<f64>,
    /// The lowest flight Mach where some root did not converge.
    pub first_unknown_mach: Option<f64>,
    pub unconverged_roots: usize,
    /// Roots reached from two starts (the same p and eigenvector): where the pattern mixes the
    /// waves strongly the iteration of one start can follow another's root, and a mode is missed.
    pub repeated_roots: usize,
    pub warnings: Vec<String>,
    pub cost: MistuningCost,
}

/// Two roots of one group closer than this, relative, with parallel eigenvectors, are one root
/// reached twice ([`MistunedSolution::repeated_roots`]).
pub const SAME_ROOT: f64 = 1e-5;

/// How [`MistunedSolution::onset`] is located.
pub const ONSET_METHOD: &str = "lower bound: the last stable grid point below the first unstable one (the crossing lies between \
     stable_mach and unstable_mach; estimate_mach interpolates Re p linearly between them)";

/// One mode's samples along the grid.
struct ModeTrack {
    id: usize,
    mode: usize,
    seed: usize,
    group: usize,
    roots: Vec<Option<PkRoot>>,
}

/// The mistuned roots of every mode on the grid of `line` (docs/method/mistuning.md §3): one
/// p-k iteration per root on its group's coupled system, each wave's aerodynamics from the
/// database at the trial frequency, modes followed along the speed by their eigenvectors.
pub fn mistuned_line(
    line: &ModalLine,
    db: &AeroDatabase,
    mistuning: &Mistuning,
    method: MistuningMethod,
    evaluation: AeroEvaluation,
    fiber_deg: f64,
) -> Result<MistunedSolution> {
    let blades = mistuning.blades();
    if db.sigmas.len() != blades {
        return Err(Error::input(
            "blade.mistuning",
            format!("a mistuned solve needs all {blades} interblade phases, the session has {}", db.sigmas.len()),
        ));
    }
    let (groups, used) = mistuning.groups(method);
    let m = line.labels.len();
    let solve_group = |g: usize| group_grid(line, db, mistuning, &groups[g], evaluation);
    let results = parallel_map(groups.len(), &solve_group);
    let mut tracks = Vec::new();
    let mut warnings = Vec::new();
    let mut aero_sets = 0;
    for (g, r) in results.into_iter().enumerate() {
        let (group_tracks, w, sets) = r;
        for mut t in group_tracks {
            t.group = g;
            t.id = tracks.len();
            tracks.push(t);
        }
        warnings.extend(w);
        aero_sets += sets;
    }
    let sigma_deg = |r: usize| db.sigmas[r].to_degrees();
    let mut speeds = Vec::with_capacity(line.points.len());
    let mut unconverged = 0;
    let mut least: Option<(f64, f64)> = None;
    for (i, pa) in db.points.iter().enumerate() {
        let mut roots = Vec::with_capacity(tracks.len());
        for t in &tracks {
            let Some(root) = &t.roots[i] else { continue };
            let (content, dominant, ipr) = wave_content(&root.vector, &groups[t.group], blades, m);
            let zeta = crate::units::damping_ratio(root.p);
            if root.converged {
                if least.is_none_or(|(z, _)| zeta < z) {
                    least = Some((zeta, pa.point.mach));
                }
            } else {
                unconverged += 1;
            }
            roots.push(MistunedRoot {
                id: t.id,
                mode: t.mode + 1,
                seed_sigma_deg: sigma_deg(t.seed),
                sigma_deg: sigma_deg(dominant),
                p: [root.p.re, root.p.im],
                frequency_hz: crate::units::rad_s_to_hz(root.p.im),
                damping_ratio: zeta,
                converged: root.converged,
                iterations: root.iterations,
                wave_content: content,
                localisation: ipr,
            });
        }
        speeds.push(MistunedSpeed { speed_m_s: pa.point.speed_m_s, mach: pa.point.mach, rpm: pa.point.rpm, roots });
    }
    unconverged += tracks.iter().flat_map(|t| &t.roots).filter(|r| r.is_none()).count();
    // Where the pattern mixes the waves strongly, two starts can follow one root (the same p and
    // eigenvector): a mistuned mode is then missing at that point, and the solution says so.
    let mut repeated = 0;
    let mut first_repeat: Option<f64> = None;
    for (i, pa) in db.points.iter().enumerate() {
        for (a, ta) in tracks.iter().enumerate() {
            let Some(ra) = ta.roots[i].as_ref().filter(|r| r.converged) else { continue };
            let twice = tracks[a + 1..].iter().any(|tb| {
                tb.group == ta.group
                    && tb.roots[i].as_ref().is_some_and(|rb| {
                        rb.converged && (ra.p - rb.p).norm() <= SAME_ROOT * ra.p.norm() && correlation(&ra.vector, &rb.vector) >= 0.999
                    })
            });
            if twice {
                repeated += 1;
                first_repeat.get_or_insert(pa.point.mach);
            }
        }
    }
    if let Some(mach) = first_repeat {
        warnings.push(format!(
            "{repeated} mistuned roots were reached from two starts (the same p and eigenvector), first at flight Mach {mach:.3}: \
             some mistuned modes are missing there"
        ));
    }
    let modes: Vec<MistunedMode> = tracks.iter().map(|t| mode_bands(t, db, &line.labels, sigma_deg(t.seed))).collect();
    let onset = first_onset(&tracks, &modes, &speeds);
    let first_unknown = modes.iter().filter_map(|md| md.first_unknown_mach).reduce(f64::min);
    // A root missing (repeated) is as unknown as one unconverged.
    let unknown = [first_unknown, first_repeat].into_iter().flatten().reduce(f64::min);
    let verdict = match (onset, unknown) {
        (Some(o), Some(u)) if u <= o.unstable_mach => Verdict::FlutterPossiblyEarlier,
        (Some(_), _) => Verdict::Flutter,
        (None, None) => Verdict::NoFlutter,
        (None, Some(_)) => Verdict::Incomplete,
    };
    let roots = tracks.len() * line.points.len();
    let size = groups.first().map_or(0, |g| g.len() * m);
    Ok(MistunedSolution {
        fiber_deg,
        deviations: mistuning.deviations.clone(),
        method: used,
        groups: groups.iter().map(|g| g.iter().map(|&r| sigma_deg(r)).collect()).collect(),
        speeds,
        modes,
        onset,
        onset_method: ONSET_METHOD.to_string(),
        verdict,
        least_damping_ratio: least.map(|l| l.0),
        least_damping_mach: least.map(|l| l.1),
        first_unknown_mach: first_unknown,
        unconverged_roots: unconverged,
        repeated_roots: repeated,
        warnings,
        cost: MistuningCost {
            roots,
            aero_sets,
            aero_sets_per_root: aero_sets as f64 / roots.max(1) as f64,
            unknowns: size,
            problems: groups.len(),
        },
    })
}

/// The roots of the modes of one group on the grid, the warnings, and the aerodynamic sets used.
fn group_grid(
    line: &ModalLine,
    db: &AeroDatabase,
    mistuning: &Mistuning,
    group: &[usize],
    evaluation: AeroEvaluation,
) -> (Vec<ModeTrack>, Vec<String>, usize) {
    let settings = PkSettings::default();
    let m = line.labels.len();
    let n = group.len();
    let size = n * m;
    let coupling = mistuning.coupling(group);
    let mut warnings = Vec::new();
    let sets = Cell::new(0usize);
    let mut tracks: Vec<ModeTrack> = (0..n)
        .flat_map(|x| (0..m).map(move |r| (x, r)))
        .map(|(x, r)| ModeTrack { id: 0, mode: r, seed: group[x], group: 0, roots: Vec::with_capacity(line.points.len()) })
        .collect();
    let mut refs: Vec<DVector<Complex64>> =
        (0..size).map(|c| DVector::from_fn(size, |i, _| Complex64::new(if i == c { 1.0 } else { 0.0 }, 0.0))).collect();
    let mut prev_omega: Vec<Option<[f64; 2]>> = vec![None; size];
    let mut prev_slope: Vec<Option<f64>> = vec![None; size];
    // Waves the pattern couples: their modes' references are matched to the coupled roots first.
    let zero = Complex64::new(0.0, 0.0);
    let mixed = (0..n).any(|x| (0..n).any(|y| x != y && coupling[(x, y)] != zero));
    for (i, (mp, pa)) in line.points.iter().zip(&db.points).enumerate() {
        let recorded = RecordedAero::default();
        let blocks = |w: f64| -> Vec<WaveBlock> {
            group
                .iter()
                .map(|&si| {
                    sets.set(sets.get() + 1);
                    let a = recorded.modal(pa.section_matrices(db, si, w, evaluation), &mp.rows, m);
                    WaveBlock::blade(&mp.stiffness, &mp.damping, &a, w)
                })
                .collect()
        };
        let kbar = mp.stiffness.map(|v| Complex64::new(v, 0.0));
        let sys = CoupledSystem { blocks: &blocks, coupling: &coupling, kbar: &kbar };
        // The start of the tuned solve (`line::phase_grid`): the ratio of aeroelastic to
        // structural frequency extrapolated along the line.
        let starts: Vec<f64> = tracks
            .iter()
            .enumerate()
            .map(|(c, track)| {
                let r = track.mode;
                match prev_omega[c] {
                    Some([w1, w2]) if i >= 2 && w2.is_finite() => {
                        let (a, b) = (w1 / line.points[i - 1].omega[r], w2 / line.points[i - 2].omega[r]);
                        (2.0 * a - b) * mp.omega[r]
                    }
                    Some([w1, _]) if i >= 1 => w1 / line.points[i - 1].omega[r] * mp.omega[r],
                    _ => mp.omega[r],
                }
            })
            .collect();
        if mixed {
            for r in 0..m {
                let members: Vec<usize> = (0..tracks.len()).filter(|&c| tracks[c].mode == r).collect();
                let w = members.iter().map(|&c| starts[c]).sum::<f64>() / members.len() as f64;
                let references: Vec<&DVector<Complex64>> = members.iter().map(|&c| &refs[c]).collect();
                if let Some(assigned) = assign_references(&sys, w, &references) {
                    for (&c, v) in members.iter().zip(assigned) {
                        refs[c] = v;
                    }
                }
            }
        }
        let mut roots: Vec<Option<PkRoot>> =
            (0..tracks.len()).map(|c| mistuned_pk_root(&sys, starts[c], prev_slope[c], &refs[c], &settings)).collect();
        if mixed {
            let seeds: Vec<_> = (0..tracks.len()).map(|c| (starts[c], prev_slope[c], refs[c].clone())).collect();
            resolve_repeats(&sys, &mut roots, &seeds, &settings);
        }
        let failure = recorded.failure.take();
        for (c, (track, mut root)) in tracks.iter_mut().zip(roots).enumerate() {
            let r = track.mode;
            let sigma = db.sigmas[track.seed].to_degrees();
            if root.is_none() {
                warnings.push(format!(
                    "mistuned p-k eigen-solution failed for mode {} from σ = {sigma:.1}° at {:.1} m/s",
                    r + 1,
                    pa.point.speed_m_s
                ));
            }
            if let Some(e) = &failure {
                warnings.push(format!(
                    "mistuned mode {} from σ = {sigma:.1}° at {:.1} m/s: aerodynamics failed: {e}",
                    r + 1,
                    pa.point.speed_m_s
                ));
                if let Some(rt) = root.as_mut() {
                    rt.converged = false;
                }
            }
            if let Some(rt) = &root {
                if !rt.converged {
                    warnings.push(format!(
                        "mistuned p-k root of mode {} from σ = {sigma:.1}° did not converge in {} iterations at {:.1} m/s",
                        r + 1,
                        rt.iterations,
                        pa.point.speed_m_s
                    ));
                }
                refs[c] = rt.vector.clone();
            }
            let converged = root.as_ref().is_some_and(|rt| rt.converged);
            prev_omega[c] = match (converged, prev_omega[c], &root) {
                (true, Some(w), Some(rt)) if i > 0 => Some([rt.p.im, w[0]]),
                (true, _, Some(rt)) => Some([rt.p.im, f64::NAN]),
                _ => None,
            };
            prev_slope[c] = if converged { root.as_ref().and_then(|rt| rt.slope) } else { None };
            track.roots.push(root);
        }
    }
    (tracks, warnings, sets.get())
}

/// The eigenvectors of the coupled system at trial frequency ω matched one to one to
/// `references` (the references of the n starts of one tuned mode): of the 2n roots nearest ω,
/// greedily by correlation, best first. Each start's iteration then follows its own root: where
/// the pattern mixes the waves strongly, a start following its previous vector alone can reach
/// another start's root (docs/method/mistuning.md §3). None when fewer roots are found.
fn assign_references(sys: &CoupledSystem, omega: f64, references: &[&DVector<Complex64>]) -> Option<Vec<DVector<Complex64>>> {
    let at = sys.assemble(omega);
    let mut candidates = eigenvalues_positive(at.state.as_ref()?)?;
    candidates.sort_by(|a, b| (a.im - omega).abs().total_cmp(&(b.im - omega).abs()));
    candidates.truncate(2 * references.len());
    let vectors: Vec<DVector<Complex64>> = candidates.iter().filter_map(|p| pencil_eigenvector(&at, *p)).collect();
    let mut pairs: Vec<(f64, usize, usize)> =
        references.iter().enumerate().flat_map(|(i, r)| vectors.iter().enumerate().map(move |(j, v)| (correlation(r, v), i, j))).collect();
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut assigned: Vec<Option<usize>> = vec![None; references.len()];
    let mut taken = vec![false; vectors.len()];
    for (_, i, j) in pairs {
        if assigned[i].is_none() && !taken[j] {
            assigned[i] = Some(j);
            taken[j] = true;
        }
    }
    assigned.into_iter().map(|j| j.map(|j| vectors[j].clone())).collect()
}

/// The unstable bands of one mistuned mode on the grid, crossings by linear interpolation of Re p.
fn mode_bands(t: &ModeTrack, db: &AeroDatabase, labels: &[String], seed_sigma_deg: f64) -> MistunedMode {
    let pts: Vec<_> = db.points.iter().map(|p| p.point).collect();
    let mut bands = Vec::new();
    let mut first_unknown = None;
    let mut open: Option<(MistunedCrossing, f64)> = None;
    let edge = |i: usize, root: &PkRoot, at_line_end: bool| MistunedCrossing {
        mach: pts[i].mach,
        estimate_mach: pts[i].mach,
        speed_m_s: pts[i].speed_m_s,
        rpm: pts[i].rpm,
        frequency_hz: crate::units::rad_s_to_hz(root.p.im),
        stable_mach: pts[i].mach,
        unstable_mach: pts[i].mach,
        at_line_end,
    };
    let mut prev: Option<(usize, &PkRoot)> = None;
    for (i, sample) in t.roots.iter().enumerate() {
        let Some(root) = sample.as_ref().filter(|r| r.converged) else {
            first_unknown = Some(pts[i].mach);
            break;
        };
        let unstable = root.p.re > 0.0;
        let zeta = crate::units::damping_ratio(root.p);
        match (&mut open, prev) {
            (None, None) if unstable => open = Some((edge(i, root, true), zeta)),
            (None, Some((j, rj))) if unstable => open = Some((crossing(&pts, j, rj, i, root), zeta)),
            (Some((_, least)), _) if unstable => *least = least.min(zeta),
            (Some((from, least)), Some((j, rj))) => {
                let mut to = crossing(&pts, j, rj, i, root);
                (to.stable_mach, to.unstable_mach) = (pts[i].mach, pts[j].mach);
                bands.push(MistunedBand { from: *from, to, least_damping_ratio: *least });
                open = None;
            }
            _ => {}
        }
        prev = Some((i, root));
    }
    if let (Some((from, least)), Some((i, root))) = (open, prev) {
        bands.push(MistunedBand { from, to: edge(i, root, true), least_damping_ratio: least });
    }
    MistunedMode {
        id: t.id,
        mode: t.mode + 1,
        label: labels.get(t.mode).cloned().unwrap_or_default(),
        seed_sigma_deg,
        bands,
        first_unknown_mach: first_unknown,
    }
}

/// Where Re p changes sign between grid points j (stable) and i (unstable).
/// The crossing is not located between the grid points, so it is reported at the stable one, a
/// lower bound (never later than the line's own crossing), with the interpolated estimate beside it.
fn crossing(pts: &[super::operating::OperatingPoint], j: usize, rj: &PkRoot, i: usize, ri: &PkRoot) -> MistunedCrossing {
    let (a, b) = (rj.p.re, ri.p.re);
    let t = if b != a { (-a / (b - a)).clamp(0.0, 1.0) } else { 0.5 };
    MistunedCrossing {
        mach: pts[j].mach,
        estimate_mach: pts[j].mach + (pts[i].mach - pts[j].mach) * t,
        speed_m_s: pts[j].speed_m_s,
        rpm: pts[j].rpm,
        frequency_hz: crate::units::rad_s_to_hz(rj.p.im),
        stable_mach: pts[j].mach,
        unstable_mach: pts[i].mach,
        at_line_end: false,
    }
}

/// The earliest band start over the modes.
fn first_onset(tracks: &[ModeTrack], modes: &[MistunedMode], speeds: &[MistunedSpeed]) -> Option<MistunedOnset> {
    let (t, md, b) = tracks
        .iter()
        .zip(modes)
        .filter_map(|(t, md)| md.bands.first().map(|b| (t, md, b)))
        .min_by(|x, y| x.2.from.mach.total_cmp(&y.2.from.mach))?;
    let sigma_deg = speeds
        .iter()
        .find(|s| s.mach == b.from.unstable_mach)
        .and_then(|s| s.roots.iter().find(|r| r.id == t.id))
        .map_or(md.seed_sigma_deg, |r| r.sigma_deg);
    Some(MistunedOnset {
        mach: b.from.mach,
        estimate_mach: b.from.estimate_mach,
        speed_m_s: b.from.speed_m_s,
        rpm: b.from.rpm,
        frequency_hz: b.from.frequency_hz,
        id: t.id,
        mode: md.mode,
        sigma_deg,
        seed_sigma_deg: md.seed_sigma_deg,
        stable_mach: b.from.stable_mach,
        unstable_mach: b.from.unstable_mach,
        at_range_start: b.from.at_line_end,
    })
}

/// One row of onset against the alternate pattern's ε (`propflutter mistuning-sweep`, the page's
/// plot of onset against ε).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MistuningSweepRow {
    /// ε of δ_j = ε(−1)^j.
    pub epsilon: f64,
    pub verdict: Verdict,
    /// The onset ([`ONSET_METHOD`]: the last stable grid point), its interpolated estimate and the
    /// grid points it lies between.
    pub onset_mach: Option<f64>,
    pub estimate_mach: Option<f64>,
    pub onset_speed_m_s: Option<f64>,
    pub stable_mach: Option<f64>,
    pub unstable_mach: Option<f64>,
    pub onset_frequency_hz: Option<f64>,
    /// The tuned mode and σ the fluttering mistuned mode continues, and its dominant σ at onset.
    pub onset_mode: Option<usize>,
    pub seed_sigma_deg: Option<f64>,
    pub sigma_deg: Option<f64>,
    pub least_damping_ratio: Option<f64>,
    pub first_unknown_mach: Option<f64>,
    pub unconverged_roots: usize,
    pub repeated_roots: usize,
    pub cost: MistuningCost,
}

impl MistuningSweepRow {
    pub fn of(epsilon: f64, s: &MistunedSolution) -> MistuningSweepRow {
        let o = s.onset;
        MistuningSweepRow {
            epsilon,
            verdict: s.verdict,
            onset_mach: o.map(|o| o.mach),
            estimate_mach: o.map(|o| o.estimate_mach),
            onset_speed_m_s: o.map(|o| o.speed_m_s),
            stable_mach: o.map(|o| o.stable_mach),
            unstable_mach: o.map(|o| o.unstable_mach),
            onset_frequency_hz: o.map(|o| o.frequency_hz),
            onset_mode: o.map(|o| o.mode),
            seed_sigma_deg: o.map(|o| o.seed_sigma_deg),
            sigma_deg: o.map(|o| o.sigma_deg),
            least_damping_ratio: s.least_damping_ratio,
            first_unknown_mach: s.first_unknown_mach,
            unconverged_roots: s.unconverged_roots,
            repeated_roots: s.repeated_roots,
            cost: s.cost,
        }
    }
}
