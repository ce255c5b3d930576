//! Blade mistuning (docs/method/mistuning.md §5): the one-DOF-per-blade oracle of issue 27 through
//! the project's pair and full solvers, the full solve of alternate patterns against the pairs,
//! ε = 0 against the tuned σ-by-σ solve, the damping averaging as ε grows, the case key's errors,
//! and an SR-3 run.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use propflutter::flutter::mistuning::{coupled_eigenvalues, mistuned_pk_root, CoupledSystem, WaveBlock};
use propflutter::flutter::pk::{pk_root_seeded, PkRoot, PkSettings};
use propflutter::flutter::{Mistuning, MistuningMethod};
use propflutter::prelude::{preset, AeroEvaluation, Case, FlutterSession};
use std::f64::consts::PI;

const B: usize = 8;

/// The issue's prescribed coefficients: a₁ (σ = 45°), a₅ (σ = 225°), every other a_r.
fn oracle_a(r: usize) -> Complex64 {
    match r {
        1 => Complex64::new(0.010, -0.010),
        5 => Complex64::new(0.012, 0.004),
        _ => Complex64::new(0.011, -0.008),
    }
}

/// The stiffness pattern 1 + ε(−1)^j as frequency deviations δ_j = √(1 + ε(−1)^j) − 1.
fn stiffness_pattern(eps: f64) -> Mistuning {
    let d = (0..B).map(|j| (1.0 + if j % 2 == 0 { eps } else { -eps }).sqrt() - 1.0).collect();
    Mistuning::pattern(B, d, "test").unwrap()
}

/// One unit: 1×1 matrix.
fn one(z: Complex64) -> DMatrix<Complex64> {
    DMatrix::from_element(1, 1, z)
}

fn unit(n: usize, i: usize) -> DVector<Complex64> {
    DVector::from_fn(n, |k, _| Complex64::new(if k == i { 1.0 } else { 0.0 }, 0.0))
}

/// The roots (p) of the one-DOF system of the group `group` under `mistuning`, each by the p-k
/// iteration started at ω = 1 from the unit vector of its wave: (1 + a_r) p² + 1 + coupling = 0.
fn oracle_roots(mistuning: &Mistuning, group: &[usize]) -> Vec<PkRoot> {
    let blocks = |_w: f64| -> Vec<WaveBlock> {
        group
            .iter()
            .map(|&r| WaveBlock {
                mass: one(1.0 + oracle_a(r)),
                damping: one(Complex64::new(0.0, 0.0)),
                stiffness: one(Complex64::new(1.0, 0.0)),
            })
            .collect()
    };
    let coupling = mistuning.coupling(group);
    let kbar = one(Complex64::new(1.0, 0.0));
    let sys = CoupledSystem { blocks: &blocks, coupling: &coupling, kbar: &kbar };
    (0..group.len())
        .map(|x| {
            let root = mistuned_pk_root(&sys, 1.0, None, &unit(group.len(), x), &PkSettings::default()).expect("a root");
            assert!(root.converged);
            root
        })
        .collect()
}

/// ω/ω₀ of the e^{iωt} convention from p (e^{pt}): ω = −ip.
fn omega_of(p: Complex64) -> Complex64 {
    Complex64::new(p.im, -p.re)
}

#[test]
fn one_dof_eight_blades_oracle_through_pairs_and_full() {
    // Issue 27 / beyond-the-paper §1.4 A: the pair (σ = 45°, 225°), ε a stiffness deviation.
    // Tolerance: half a unit of the last printed digit (5e-7) on Re and Im of ω/ω₀; the closed
    // form (5) and the full 8-wave solve to 1e-12.
    let table = [
        (0.0, [(0.995001, 0.004926), (0.994048, -0.001965)]),
        (0.002, [(0.995021, 0.004782), (0.994026, -0.001821)]),
        (0.005, [(0.995199, 0.003914), (0.993843, -0.000953)]),
        (0.01, [(0.998158, 0.001941), (0.990865, 0.001020)]),
        (0.02, [(1.003819, 0.001672), (0.985130, 0.001289)]),
    ];
    let mut worst_table = 0.0f64;
    let mut worst_exact = 0.0f64;
    for (eps, expected) in table {
        let mistuning = stiffness_pattern(eps);
        assert!(mistuning.has_period_two());
        let (groups, method) = mistuning.groups(MistuningMethod::Auto);
        assert_eq!(method, MistuningMethod::Pairs);
        assert!(groups.contains(&vec![1, 5]), "σ = 45° pairs with σ = 225°: {groups:?}");
        let mut pair: Vec<Complex64> = oracle_roots(&mistuning, &[1, 5]).iter().map(|r| omega_of(r.p)).collect();
        pair.sort_by(|a, b| b.re.total_cmp(&a.re));
        // The closed form (5): (1 − W(1 + a₁))(1 − W(1 + a₅)) − ε² = 0.
        let (a1, a5) = (1.0 + oracle_a(1), 1.0 + oracle_a(5));
        let (qa, qb, qc) = (a1 * a5, -(a1 + a5), Complex64::new(1.0 - eps * eps, 0.0));
        let disc = (qb * qb - 4.0 * qa * qc).sqrt();
        let mut exact: Vec<Complex64> = [(-qb + disc) / (2.0 * qa), (-qb - disc) / (2.0 * qa)]
            .iter()
            .map(|w| {
                let s = w.sqrt();
                if s.re < 0.0 {
                    -s
                } else {
                    s
                }
            })
            .collect();
        exact.sort_by(|a, b| b.re.total_cmp(&a.re));
        for (k, (re, im)) in expected.iter().enumerate() {
            let e = (pair[k].re - re).abs().max((pair[k].im - im).abs());
            worst_table = worst_table.max(e);
            assert!(e <= 5e-7, "ε = {eps}, root {}: {} against {re} + {im}i", k + 1, pair[k]);
            worst_exact = worst_exact.max((pair[k] - exact[k]).norm());
        }
        // The full 8-wave solve: every root, the pair's two among them.
        let full: Vec<Complex64> = oracle_roots(&mistuning, &(0..B).collect::<Vec<_>>()).iter().map(|r| omega_of(r.p)).collect();
        for w in &pair {
            let d = full.iter().map(|f| (f - w).norm()).fold(f64::INFINITY, f64::min);
            worst_exact = worst_exact.max(d);
        }
        // The least stable root of the full solve is the pair's root 2 (the table's last column).
        let least = full.iter().min_by(|a, b| a.im.total_cmp(&b.im)).unwrap();
        assert!((least - pair[1]).norm() < 1e-12, "ε = {eps}: least stable {least} against {}", pair[1]);
        eprintln!("ε = {eps}: pair {:.6} {:.6}", pair[0], pair[1]);
    }
    eprintln!("one-DOF oracle: worst |Δ| against the table {worst_table:.2e} (tolerance 5e-7), against the closed form and full solve {worst_exact:.2e} (1e-12)");
    assert!(worst_exact <= 1e-12, "{worst_exact}");
}

/// A two-mode blade with aerodynamics that depend on σ and on the trial frequency (so the p-k
/// iteration works): k = diag(1, 4), light damping, a(σ, ω) about 3 % of the stiffness.
fn synthetic_blocks(sigma: f64, w: f64) -> WaveBlock {
    let k = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 4.0]);
    let d = DMatrix::from_row_slice(2, 2, &[0.002, 0.0, 0.0, 0.004]);
    let z = |re: f64, im: f64| Complex64::new(re, im);
    let a = DMatrix::from_row_slice(
        2,
        2,
        &[
            z(0.02 + 0.01 * sigma.cos(), (0.012 * sigma.sin() - 0.004) * w),
            z(0.01, 0.006 * sigma.sin()) * w,
            z(0.008 * sigma.cos(), 0.008 * sigma.sin()),
            z(0.05 - 0.02 * w, -0.01 * (sigma / 2.0).sin() * w),
        ],
    );
    WaveBlock::blade(&k, &d, &a, w)
}

/// The roots of every (wave, mode) of `group` in the synthetic system, started at the structural
/// frequency of the mode.
fn synthetic_roots(mistuning: &Mistuning, group: &[usize]) -> Vec<PkRoot> {
    let blades = mistuning.blades();
    let blocks = |w: f64| group.iter().map(|&r| synthetic_blocks(2.0 * PI * r as f64 / blades as f64, w)).collect::<Vec<_>>();
    let coupling = mistuning.coupling(group);
    let kbar = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 4.0]).map(|v| Complex64::new(v, 0.0));
    let sys = CoupledSystem { blocks: &blocks, coupling: &coupling, kbar: &kbar };
    let n = 2 * group.len();
    (0..n)
        .map(|c| {
            let start = [1.0, 2.0][c % 2];
            mistuned_pk_root(&sys, start, None, &unit(n, c), &PkSettings::default()).expect("a root")
        })
        .collect()
}

/// The (wave r, mode) of each root in the order of `synthetic_roots`.
fn labels(group: &[usize]) -> Vec<(usize, usize)> {
    group.iter().flat_map(|&r| [(r, 0), (r, 1)]).collect()
}

#[test]
fn alternate_patterns_solved_in_full_equal_the_pairs() {
    // Tolerance 1e-10 relative on p: the same p-k iterations, the full problem's extra coupling
    // harmonics round-off (≈ 1e-17).
    let mut worst = 0.0f64;
    for (blades, eps) in [(8, 0.003), (8, 0.02), (6, 0.01), (10, 0.04)] {
        for mistuning in [
            Mistuning::alternate(blades, eps, "test").unwrap(),
            Mistuning::pattern(blades, (0..blades).map(|j| if j % 2 == 0 { eps } else { -0.4 * eps }).collect(), "test").unwrap(),
        ] {
            let (pairs, method) = mistuning.groups(MistuningMethod::Auto);
            assert_eq!(method, MistuningMethod::Pairs);
            let all: Vec<usize> = (0..blades).collect();
            let full = synthetic_roots(&mistuning, &all);
            let full_labels = labels(&all);
            for g in &pairs {
                let roots = synthetic_roots(&mistuning, g);
                for (root, label) in roots.iter().zip(labels(g)) {
                    let f = &full[full_labels.iter().position(|l| *l == label).unwrap()];
                    assert!(root.converged && f.converged);
                    let e = (root.p - f.p).norm() / root.p.norm();
                    worst = worst.max(e);
                    assert!(e <= 1e-10, "B = {blades}, ε = {eps}, {label:?}: pair {} full {}", root.p, f.p);
                }
            }
        }
    }
    eprintln!("alternate patterns, full against pairs: worst relative |Δp| {worst:.2e} (tolerance 1e-10)");
}

#[test]
fn zero_mistuning_equals_the_tuned_solve() {
    // Tolerance 1e-12 relative on p: pairs and full at ε = 0 against `pk_root_seeded` σ by σ.
    let k = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 4.0]);
    let d = DMatrix::from_row_slice(2, 2, &[0.002, 0.0, 0.0, 0.004]);
    let tuned = Mistuning::pattern(B, vec![0.0; B], "test").unwrap();
    let all: Vec<usize> = (0..B).collect();
    let full = synthetic_roots(&tuned, &all);
    let mut worst = 0.0f64;
    for r in 0..B {
        let sigma = 2.0 * PI * r as f64 / B as f64;
        let pair_group = [r % (B / 2), r % (B / 2) + B / 2];
        let pair = synthetic_roots(&tuned, &pair_group);
        for mode in 0..2 {
            let aero = |w: f64| {
                // a back from the block: K − k = a_R, (D − d)ω = a_I
                let blk = synthetic_blocks(sigma, w);
                DMatrix::from_fn(2, 2, |i, j| {
                    Complex64::new(blk.stiffness[(i, j)].re - k[(i, j)], (blk.damping[(i, j)].re - d[(i, j)]) * w)
                })
            };
            let one = pk_root_seeded(&k, &d, &aero, [1.0, 2.0][mode], None, &unit(2, mode), &PkSettings::default()).unwrap();
            let f = &full[2 * r + mode];
            let p = &pair[2 * pair_group.iter().position(|&x| x == r).unwrap() + mode];
            for other in [f.p, p.p] {
                let e = (other - one.p).norm() / one.p.norm();
                worst = worst.max(e);
                assert!(e <= 1e-12, "σ index {r}, mode {mode}: tuned {} mistuned {other}", one.p);
            }
        }
    }
    eprintln!("ε = 0, pairs and full against the tuned solve: worst relative |Δp| {worst:.2e} (tolerance 1e-12)");
}

#[test]
fn paired_damping_ratios_tend_to_the_mean_of_the_tuned_ones() {
    // The one-DOF pair (σ = 45°, 225°): |ζ_i − ζ̄| / (|ζ₁ − ζ₂|/2 at ε = 0) falls with ε (each
    // step), below 0.01 at ε = 0.2 (a stiffness deviation); Im ω itself does not tend to the mean
    // (the frequencies move apart).
    let zeta = |p: Complex64| -p.re / p.norm();
    let tuned: Vec<f64> = oracle_roots(&stiffness_pattern(0.0), &[1, 5]).iter().map(|r| zeta(r.p)).collect();
    let mean = 0.5 * (tuned[0] + tuned[1]);
    let half = 0.5 * (tuned[0] - tuned[1]).abs();
    let mut previous = f64::INFINITY;
    let mut last = 0.0;
    for eps in [0.01, 0.02, 0.05, 0.1, 0.2] {
        let roots = oracle_roots(&stiffness_pattern(eps), &[1, 5]);
        let off = roots.iter().map(|r| (zeta(r.p) - mean).abs()).fold(0.0, f64::max) / half;
        eprintln!("ε = {eps}: max |ζ − ζ̄| / (|ζ₁ − ζ₂|/2) = {off:.4}");
        assert!(off < previous, "ε = {eps}: {off} not below {previous}");
        previous = off;
        last = off;
    }
    assert!(last < 0.01, "{last}");
}

#[test]
fn case_key_errors_name_the_key() {
    let mut case = preset("sr3").unwrap();
    let text = |c: &Case| c.to_json();
    // Absent: the case prints as before (no new key).
    assert!(!text(&case).contains("mistuning"));
    let with_case = |case: &Case, spec: &str| {
        let mut v: serde_json::Value = serde_json::from_str(&text(case)).unwrap();
        v["blade"]["mistuning"] = serde_json::from_str(spec).unwrap();
        Case::from_json(&v.to_string())
    };
    let with = |spec: &str| with_case(&case, spec);
    for (spec, key) in [
        (r#"{"pattern": [0.01, -0.01]}"#, "blade.mistuning.pattern"),
        (r#"{"pattern": [0.5, 0, 0, 0, 0, 0, 0, 0]}"#, "blade.mistuning.pattern"),
        (r#"{"pattern": [0, 0, 0, 0, 0, 0, 0, -0.7]}"#, "blade.mistuning.pattern"),
        (r#"{"alternate": 0.6}"#, "blade.mistuning.alternate"),
        (r#"{"random": {"std": -0.01, "seed": 3}}"#, "blade.mistuning.random.std"),
        (r#"{"random": {"std": 0.3, "seed": 3}}"#, "blade.mistuning.random"),
        (r#"{"stagger": 0.01}"#, "blade.mistuning"),
        (r#"{"alternate": "big"}"#, "blade.mistuning"),
    ] {
        let e = with(spec).expect_err(spec).to_string();
        assert!(e.contains(key), "{spec}: {e}");
    }
    assert!(with(r#"{"alternate": 0.02}"#).is_ok());
    assert!(with(r#"{"random": {"std": 0.02, "seed": 7}}"#).unwrap().to_problem().unwrap().mistuning.is_some());
    // Odd blade count and alternate.
    case.blade.blades = 7;
    let e = with_case(&case, r#"{"alternate": 0.01}"#).expect_err("odd B").to_string();
    assert!(e.contains("blade.mistuning.alternate") && e.contains("even"), "{e}");
    // Non-finite deviations (JSON has no NaN: the library's constructor).
    let e = Mistuning::pattern(2, vec![f64::NAN, 0.0], "blade.mistuning.pattern").unwrap_err().to_string();
    assert!(e.contains("blade.mistuning.pattern"), "{e}");
    let e = Mistuning::alternate(8, f64::INFINITY, "blade.mistuning.alternate").unwrap_err().to_string();
    assert!(e.contains("blade.mistuning.alternate"), "{e}");
}

#[test]
fn random_patterns_are_seeded_and_solved_in_full() {
    let a = Mistuning::random(8, 0.02, 11, "k").unwrap();
    assert_eq!(a, Mistuning::random(8, 0.02, 11, "k").unwrap());
    assert_ne!(a, Mistuning::random(8, 0.02, 12, "k").unwrap());
    let (groups, method) = a.groups(MistuningMethod::Auto);
    assert_eq!((groups.len(), method), (1, MistuningMethod::Full));
    let mean = a.deviations.iter().sum::<f64>() / 8.0;
    assert!(a.deviations.iter().all(|d| d.abs() < 0.1) && mean.abs() < 0.03, "{a:?}");
}

/// Relative agreement of two p-k roots of the same fixed point reached by different arithmetic:
/// the iteration stops within 1e-6 of ω (`PkSettings::default`), so p is defined to about that.
const SAME_PK_ROOT: f64 = 1e-6;

/// The largest relative |Δp| between the mistuned roots of `m` and the tuned grid roots of `tuned`
/// (each mistuned root against the tuned root of its seed σ and mode); both must converge alike.
fn against_tuned(tuned: &propflutter::flutter::FlutterSolution, m: &propflutter::flutter::MistunedSolution) -> f64 {
    let mut worst = 0.0f64;
    for (i, sp) in m.speeds.iter().enumerate() {
        for root in &sp.roots {
            let si = tuned.phases.iter().position(|ph| ph.sigma_deg == root.seed_sigma_deg).unwrap();
            let t = &tuned.phases[si].speeds[i].roots[root.mode - 1];
            assert_eq!(t.converged, root.converged, "convergence differs at point {i}: {root:?}");
            if t.converged {
                let (a, b) = (Complex64::new(t.p[0], t.p[1]), Complex64::new(root.p[0], root.p[1]));
                worst = worst.max((a - b).norm() / a.norm());
            }
        }
    }
    worst
}

/// The largest relative |Δp| between the roots of two mistuned solves of the same line, as sets:
/// at each point, each root of one against the nearest root of the same tuned mode in the other
/// (both ways). Which start names a root may differ: where a pair's two mistuned modes exchange
/// dominance along the line, the two solves can follow them under swapped seeds.
fn between(a: &propflutter::flutter::MistunedSolution, b: &propflutter::flutter::MistunedSolution) -> f64 {
    let mut worst = 0.0f64;
    for (sa, sb) in a.speeds.iter().zip(&b.speeds) {
        for (x, y) in [(sa, sb), (sb, sa)] {
            for ra in x.roots.iter().filter(|r| r.converged) {
                let d = y
                    .roots
                    .iter()
                    .filter(|r| r.converged && r.mode == ra.mode)
                    .map(|rb| Complex64::new(ra.p[0] - rb.p[0], ra.p[1] - rb.p[1]).norm() / ra.p[1].abs())
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(d);
            }
        }
    }
    worst
}

/// SR-3 (preset `sr3`, 6 modes, 8 blades) at Λ_F = 30° on a 9-point line (cheap enough for the
/// default tier): the pairs at ε = 0 give the tuned grid roots (tolerance [`SAME_PK_ROOT`]: the
/// SR-3 state matrix's norm ≈ ω₆² ≈ 1.4e8 against |p| ≈ 1e3–1e4, so the tuned real and the
/// coupled complex eigen-solutions round differently and the p-k iterations end at slightly
/// different points within their tolerance; the 1e-12 equality of the arithmetic is
/// `zero_mistuning_equals_the_tuned_solve`), and the alternate pattern ε = 0.01 moves the onset
/// later (Whitehead: mistuning is favourable for flutter).
#[test]
fn sr3_pairs_at_zero_give_the_tuned_roots_and_alternate_mistuning_delays_the_onset() {
    let mut case = preset("sr3").unwrap();
    if let propflutter::input::Operating::Propeller { speeds, .. } = &mut case.operating {
        *speeds = 9;
    }
    let session = FlutterSession::new(&case.to_problem().unwrap()).unwrap();
    let fiber = 30.0;
    let t = std::time::Instant::now();
    let tuned = session.solve_with(fiber, AeroEvaluation::Approximant).unwrap();
    let tuned_s = t.elapsed().as_secs_f64();
    let zero = Mistuning::pattern(8, vec![0.0; 8], "test").unwrap();
    let t = std::time::Instant::now();
    let pairs0 = session.solve_mistuned(fiber, &zero, MistuningMethod::Auto, AeroEvaluation::Approximant).unwrap();
    let pairs0_s = t.elapsed().as_secs_f64();
    assert_eq!(pairs0.method, MistuningMethod::Pairs);
    let worst = against_tuned(&tuned, &pairs0);
    let alt = Mistuning::alternate(8, 0.01, "test").unwrap();
    let t = std::time::Instant::now();
    let pairs = session.solve_mistuned(fiber, &alt, MistuningMethod::Auto, AeroEvaluation::Approximant).unwrap();
    let pairs_s = t.elapsed().as_secs_f64();
    eprintln!(
        "SR-3 (9 points): pairs at ε = 0 against the tuned roots {worst:.2e} (tolerance {SAME_PK_ROOT:e}); onsets tuned {:?}, pairs ε = 0 {:?}, ε = 0.01 {:?}",
        tuned.onset.map(|o| o.mach),
        pairs0.onset.map(|o| o.mach),
        pairs.onset.map(|o| o.mach)
    );
    eprintln!("timings [s]: tuned {tuned_s:.1}, pairs ε = 0 {pairs0_s:.1} ({:?}), ε = 0.01 {pairs_s:.1}", pairs0.cost);
    assert!(worst <= SAME_PK_ROOT, "{worst}");
    let (o0, o1) = (pairs0.onset.expect("tuned SR-3 flutters at 30°"), pairs.onset);
    // The tuned onset (located on the continuous line) is no later than the grid's first unstable point.
    assert!(tuned.onset.unwrap().mach <= o0.unstable_mach + 1e-12);
    assert!(o1.is_none_or(|o| o.estimate_mach > o0.estimate_mach), "ε = 0.01 onset {o1:?} not after ε = 0 {o0:?}");
    // The reported onset is the last stable grid point: never after the tuned, located onset.
    assert!(o0.mach <= tuned.onset.unwrap().mach + 1e-12, "{o0:?} after the tuned onset");
}

/// The whole SR-3 line (25 points) at Λ_F = 30°: the full 48-unknown problem at ε = 0 against the
/// tuned roots and at ε = 0.01 against the pairs, as sets of roots per point and tuned mode
/// (tolerance [`SAME_PK_ROOT`]); no root repeated, as many unconverged; the same onset mode, dominant σ
/// and grid points around it.
#[test]
#[ignore = "about 3 minutes in release on two shared cores: the full problem evaluates all 8 σ at every trial frequency (≈ 23 aerodynamic sets per root, 4× the pairs)"]
fn sr3_full_problem_equals_the_pairs_and_the_tuned_solve() {
    let problem = preset("sr3").unwrap().to_problem().unwrap();
    let session = FlutterSession::new(&problem).unwrap();
    let fiber = 30.0;
    let tuned = session.solve_with(fiber, AeroEvaluation::Approximant).unwrap();
    let zero = Mistuning::pattern(8, vec![0.0; 8], "test").unwrap();
    let full0 = session.solve_mistuned(fiber, &zero, MistuningMethod::Full, AeroEvaluation::Approximant).unwrap();
    let w0 = against_tuned(&tuned, &full0);
    let alt = Mistuning::alternate(8, 0.01, "test").unwrap();
    let t = std::time::Instant::now();
    let pairs = session.solve_mistuned(fiber, &alt, MistuningMethod::Auto, AeroEvaluation::Approximant).unwrap();
    let pairs_s = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    let full = session.solve_mistuned(fiber, &alt, MistuningMethod::Full, AeroEvaluation::Approximant).unwrap();
    let full_s = t.elapsed().as_secs_f64();
    let w1 = between(&pairs, &full);
    eprintln!("SR-3 full at ε = 0 against tuned {w0:.2e}, full against pairs at ε = 0.01 {w1:.2e} (tolerance {SAME_PK_ROOT:e})");
    eprintln!("costs: pairs {:?} in {pairs_s:.1} s, full {:?} in {full_s:.1} s", pairs.cost, full.cost);
    assert!(w0 <= SAME_PK_ROOT && w1 <= SAME_PK_ROOT);
    assert_eq!((pairs.repeated_roots, full.repeated_roots), (0, 0));
    assert_eq!(pairs.unconverged_roots, full.unconverged_roots);
    let (op, of) = (pairs.onset.expect("an onset"), full.onset.expect("an onset"));
    // The same crossing between the same grid points; the interpolated Mach within them (it
    // joins a mode's roots at the two points, and which start follows which of a pair's modes
    // there may differ).
    assert_eq!((op.mode, op.sigma_deg, op.stable_mach, op.unstable_mach), (of.mode, of.sigma_deg, of.stable_mach, of.unstable_mach));
    for o in [op, of] {
        assert!(o.mach == o.stable_mach && o.stable_mach <= o.estimate_mach && o.estimate_mach <= o.unstable_mach, "{o:?}");
    }
    eprintln!("onset estimates: pairs {} full {} (Δ {:.1e})", op.mach, of.mach, (op.mach - of.mach).abs());
}

/// The one-DOF rotor in blade coordinates: (1 + c_j) q_j = W Σ_l (δ_jl + A_{j−l}) q_l (W = ω²/ω₀²),
/// the aerodynamic influence built so that a wave q_l = e^{ilσ_s} (Smith's σ: blade l is blade 0
/// times e^{ilσ}) meets the load a_s e^{ijσ_s}: A_{j−l} = (1/B) Σ_r a_r e^{i(j−l)σ_r}. An
/// independent path: no travelling-wave transform. (Mass, stiffness.)
fn blade_matrices(mistuning: &Mistuning) -> (DMatrix<Complex64>, DMatrix<Complex64>) {
    let c = mistuning.stiffness_deviations();
    let mass = DMatrix::from_fn(B, B, |j, l| {
        let a: Complex64 =
            (0..B).map(|r| oracle_a(r) * Complex64::from_polar(1.0, (j as f64 - l as f64) * 2.0 * PI * r as f64 / B as f64)).sum();
        a / B as f64 + if j == l { 1.0 } else { 0.0 }
    });
    let k = DMatrix::from_fn(B, B, |j, l| Complex64::new(if j == l { 1.0 + c[j] } else { 0.0 }, 0.0));
    (mass, k)
}

/// The roots ω/ω₀ of the blade-coordinate system.
fn blade_coordinate_roots(mistuning: &Mistuning) -> Vec<Complex64> {
    let (mass, k) = blade_matrices(mistuning);
    let t = nalgebra::Schur::new(mass.lu().solve(&k).unwrap()).unpack().1;
    t.diagonal().iter().map(|w| w.sqrt()).map(|s| if s.re < 0.0 { -s } else { s }).collect()
}

/// The blade-coordinate eigenvector of root ω/ω₀ = `w` (inverse iteration on K − W M), and its
/// travelling-wave content |Q_r|² with Q_r = Σ_j q_j e^{−ij·sign·σ_r} (sign +1: the transform of
/// docs/method/mistuning.md Eq. 1).
fn blade_wave_content(mistuning: &Mistuning, w: Complex64, sign: f64) -> Vec<f64> {
    let (mass, k) = blade_matrices(mistuning);
    let shift = w * w * (1.0 + 1e-11);
    let lu = (&k - &mass * shift).lu();
    let mut q = DVector::from_fn(B, |i, _| Complex64::new(1.0 + 0.1 * i as f64, 0.3));
    for _ in 0..4 {
        q = lu.solve(&q).unwrap();
        q /= Complex64::new(q.norm(), 0.0);
    }
    let content: Vec<f64> = (0..B)
        .map(|r| {
            let z: Complex64 = (0..B).map(|j| q[j] * Complex64::from_polar(1.0, -sign * (j * r) as f64 * 2.0 * PI / B as f64)).sum();
            z.norm_sqr()
        })
        .collect();
    let total: f64 = content.iter().sum();
    content.iter().map(|c| c / total).collect()
}

#[test]
fn the_travelling_waves_follow_smiths_sigma_for_any_pattern() {
    // docs/method/mistuning.md §2: q_j = Σ_r Q_r e^{+ijσ_r} couples wave r with s through ĉ_{r−s}.
    // Patterns without symmetry (one blade off, an irregular one), one DOF per blade at fixed k:
    // (a) every root of the coupled travelling-wave system (its eigenvalues) against the
    // blade-coordinate solve, and each p-k root followed from a wave among them: 1e-12;
    // (b) each followed root's wave content |Q_r|² against the blade-coordinate eigenvector's
    // transformed with e^{−ijσ_r}: 1e-8 (inverse iteration); with the opposite sign the content
    // is mirrored (r ↔ B − r) and differs by more than 1e-3 for some root. (One DOF per blade
    // cannot tell the sign by eigenvalues: the mirrored pattern is the transposed problem.)
    let patterns = [vec![0.02, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], vec![0.01, 0.02, -0.01, 0.0, 0.005, -0.015, 0.0, 0.012]];
    let all: Vec<usize> = (0..B).collect();
    let (mut worst, mut worst_content, mut wrong_sign) = (0.0f64, 0.0f64, 0.0f64);
    for d in patterns {
        let m = Mistuning::pattern(B, d.clone(), "test").unwrap();
        assert_eq!(m.groups(MistuningMethod::Auto).1, MistuningMethod::Full);
        let blocks = |_w: f64| -> Vec<WaveBlock> {
            all.iter()
                .map(|&r| WaveBlock {
                    mass: one(1.0 + oracle_a(r)),
                    damping: one(Complex64::new(0.0, 0.0)),
                    stiffness: one(Complex64::new(1.0, 0.0)),
                })
                .collect()
        };
        let coupling = m.coupling(&all);
        let kbar = one(Complex64::new(1.0, 0.0));
        let sys = CoupledSystem { blocks: &blocks, coupling: &coupling, kbar: &kbar };
        let tw: Vec<Complex64> = coupled_eigenvalues(&sys, 1.0).unwrap().iter().map(|p| omega_of(*p)).collect();
        assert_eq!(tw.len(), B);
        let followed = oracle_roots(&m, &all);
        let blade = blade_coordinate_roots(&m);
        let distance = |a: &[Complex64], b: &[Complex64]| {
            a.iter().map(|x| b.iter().map(|y| (x - y).norm()).fold(f64::INFINITY, f64::min)).fold(0.0, f64::max)
        };
        let followed_w: Vec<Complex64> = followed.iter().map(|r| omega_of(r.p)).collect();
        let e = distance(&tw, &blade).max(distance(&blade, &tw)).max(distance(&followed_w, &blade));
        worst = worst.max(e);
        assert!(e <= 1e-12, "{d:?}: travelling waves {tw:?} blades {blade:?}");
        for (root, w) in followed.iter().zip(&followed_w) {
            // Only roots apart from the others (a degenerate root's eigenvector is not unique).
            if blade.iter().filter(|b| (*b - w).norm() < 1e-7).count() != 1 {
                continue;
            }
            let (content, _, _) = propflutter::flutter::mistuning::wave_content(&root.vector, &all, B, 1);
            let right = blade_wave_content(&m, *w, 1.0);
            let mirrored = blade_wave_content(&m, *w, -1.0);
            let diff = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
            worst_content = worst_content.max(diff(&content, &right));
            assert!(diff(&content, &right) <= 1e-8, "{d:?} root {w}: {content:?} against {right:?}");
            wrong_sign = wrong_sign.max(diff(&content, &mirrored));
        }
    }
    eprintln!(
        "travelling waves against blade coordinates: roots {worst:.2e} (1e-12), wave content {worst_content:.2e} (1e-8), opposite sign off by {wrong_sign:.2e} (> 1e-3)"
    );
    assert!(wrong_sign > 1e-3, "{wrong_sign}");
}
