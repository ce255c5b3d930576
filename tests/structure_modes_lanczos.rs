//! The band shift-invert Lanczos modal solver (`natural_modes_from`) against the full
//! Cholesky + symmetric QR reference (`natural_modes_full`): same eigenvalues, shapes, signs,
//! labels and contents; its fallbacks (coincident eigenvalues, indefinite stiffness).

use nalgebra::DVector;
use propflutter::prelude::{preset, Case};
use propflutter::structure::modes::take_lanczos_stats;
use propflutter::structure::tracking::mac;
use propflutter::structure::{
    linearise, natural_modes, natural_modes_from, natural_modes_full, solve_equilibrium, BladeModel, LinearSystem, Mode, NewtonSettings,
};

fn system(case: &Case, fiber: f64, omega: f64) -> LinearSystem {
    let model = BladeModel::from_case(case, fiber).unwrap();
    let eq = solve_equilibrium(&model, omega, None, &NewtonSettings::default()).unwrap();
    linearise(&model, &eq)
}

/// Rayleigh quotient φᵀKφ / φᵀMφ: the reference eigenvalue to second order in its shape error.
fn rayleigh(sys: &LinearSystem, x: &DVector<f64>) -> f64 {
    x.dot(&(&sys.stiffness * x)) / x.dot(&(&sys.mass * x))
}

/// Asserts `fast` equals the reference `full`: ω² to `tol` relative (against the reference's
/// Rayleigh quotient), 1 − MAC ≤ 1e-9, same signs, labels and contents, M-orthonormal, and
/// residual ‖Kφ − ω²Mφ‖ ≤ 1e-9‖Kφ‖.
fn assert_same(sys: &LinearSystem, full: &[Mode], fast: &[Mode], tol: f64, what: &str) {
    assert_eq!(full.len(), fast.len(), "{what}");
    for (i, (a, b)) in full.iter().zip(fast).enumerate() {
        let (la, lb) = (rayleigh(sys, &a.shape), b.omega * b.omega.abs());
        assert!(((la - lb) / la).abs() <= tol, "{what} mode {i}: ω² {lb} vs {la} ({:.2e})", ((la - lb) / la).abs());
        let mc = mac(&sys.mass, &a.shape, &b.shape);
        assert!(1.0 - mc <= 1e-9, "{what} mode {i}: 1 − MAC = {:.2e}", 1.0 - mc);
        assert!(a.shape.dot(&b.shape) > 0.0, "{what} mode {i}: sign");
        assert_eq!(a.label, b.label, "{what} mode {i}");
        for (ca, cb) in [
            (a.content.lead, b.content.lead),
            (a.content.flap, b.content.flap),
            (a.content.torsion, b.content.torsion),
            (a.content.extension, b.content.extension),
        ] {
            assert!((ca - cb).abs() <= 1e-8, "{what} mode {i}: content {ca} vs {cb}");
        }
        let kx = &sys.stiffness * &b.shape;
        let r = &kx - &sys.mass * &b.shape * (b.omega * b.omega.abs());
        assert!(r.norm() <= 1e-9 * kx.norm(), "{what} mode {i}: residual {:.2e}", r.norm() / kx.norm());
        for (j, c) in fast.iter().enumerate() {
            let p = b.shape.dot(&(&sys.mass * &c.shape));
            let expected = if i == j { 1.0 } else { 0.0 };
            assert!((p - expected).abs() <= 1e-10, "{what}: φ{i}ᵀMφ{j} = {p}");
        }
    }
}

#[test]
fn sr3_matches_the_full_solver_over_fibre_angles_and_speeds() {
    let case = preset("sr3").unwrap();
    let count = case.analysis.modes + 3;
    take_lanczos_stats();
    let mut solves = 0;
    for fiber in [-45.0, 0.0, 30.0, 60.0] {
        for omega in [0.0, 600.0, 837.8, 1000.0] {
            let sys = system(&case, fiber, omega);
            let full = natural_modes_full(&sys, count).unwrap();
            let fast = natural_modes_from(&sys, count, None).unwrap();
            assert_same(&sys, &full, &fast, 1e-10, &format!("sr3 fibre {fiber}° Ω {omega}"));
            // The reference itself agrees with its own Rayleigh quotients to 1e-10 here.
            for a in &full {
                let la = rayleigh(&sys, &a.shape);
                assert!(((a.omega * a.omega - la) / la).abs() < 1e-10);
            }
            solves += 1;
        }
    }
    let stats = take_lanczos_stats();
    assert_eq!(stats.solves, solves);
    assert_eq!(stats.fallbacks, 0, "{stats:?}");
    eprintln!("sr3: {:.1} Lanczos steps per solve", stats.steps as f64 / stats.solves as f64);
}

#[test]
fn warm_start_from_a_neighbouring_solution_gives_the_same_modes() {
    let case = preset("sr3").unwrap();
    let count = case.analysis.modes + 3;
    let previous = natural_modes(&system(&case, 30.0, 800.0), count).unwrap();
    let start: Vec<DVector<f64>> = previous.iter().map(|m| m.shape.clone()).collect();
    for (fiber, omega) in [(30.0, 837.8), (31.0, 800.0), (45.0, 900.0)] {
        let sys = system(&case, fiber, omega);
        let full = natural_modes_full(&sys, count).unwrap();
        take_lanczos_stats();
        let warm = natural_modes_from(&sys, count, Some(&start)).unwrap();
        assert_eq!(take_lanczos_stats().fallbacks, 0);
        assert_same(&sys, &full, &warm, 1e-10, &format!("warm fibre {fiber}° Ω {omega}"));
    }
    // Shapes of the wrong size are ignored.
    let sys = system(&case, 30.0, 837.8);
    let bad = vec![DVector::zeros(3)];
    assert_same(&sys, &natural_modes_full(&sys, count).unwrap(), &natural_modes_from(&sys, count, Some(&bad)).unwrap(), 1e-10, "bad start");
}

fn uniform(elements: usize) -> Case {
    let mut c = preset("uniform-beam").unwrap();
    c.analysis.elements = elements;
    c
}

#[test]
fn rotating_uniform_beam_matches_the_full_solver() {
    // EA = 10⁷ EI: λ_max/λ₁ ≈ 10¹⁰, so the reference's eigenvalues carry ~10⁻⁹ relative error;
    // compared against its Rayleigh quotients (second order in its shape error).
    for (elements, omega) in [(20, 2.0), (20, 6.0), (24, 10.0), (12, 4.0)] {
        let case = uniform(elements);
        let sys = system(&case, 0.0, omega);
        for count in [6, 9, 14] {
            take_lanczos_stats();
            let full = natural_modes_full(&sys, count).unwrap();
            let fast = natural_modes_from(&sys, count, None).unwrap();
            assert_eq!(take_lanczos_stats().fallbacks, 0, "uniform {elements} Ω {omega} count {count}");
            assert_same(&sys, &full, &fast, 1e-10, &format!("uniform {elements} el Ω {omega} count {count}"));
        }
    }
}

fn set_lag_stiffness(case: &mut Case, ei_lag: f64) {
    for s in &mut case.blade.stations {
        s.section.as_mut().unwrap().ei_lag = Some(ei_lag);
    }
}

#[test]
fn near_coincident_frequencies() {
    // EI_lag = EI_flap (1 + δ) at rest: each lag frequency sits a factor √(1 + δ) above its flap
    // partner (relative ω² gap δ).
    for delta in [1e-2, 1e-3, 1e-4] {
        let mut case = uniform(16);
        set_lag_stiffness(&mut case, 1.0 + delta);
        let sys = system(&case, 0.0, 0.0);
        take_lanczos_stats();
        let full = natural_modes_full(&sys, 8).unwrap();
        let fast = natural_modes_from(&sys, 8, None).unwrap();
        assert_eq!(take_lanczos_stats().fallbacks, 0, "δ = {delta}");
        assert_same(&sys, &full, &fast, 1e-10, &format!("near-coincident δ = {delta}"));
        let (w0, w1) = (fast[0].omega, fast[1].omega);
        assert!(((w1 * w1 - w0 * w0) / (w0 * w0) - delta).abs() < 1e-6 * delta.max(1e-3), "{w0} {w1}");
    }
}

#[test]
fn coincident_frequencies_fall_back_to_the_full_solver() {
    // EI_lag = EI_flap at rest: flap and lag pairs coincide, shapes are not unique; the answer
    // is the reference's.
    let case = uniform(16);
    let sys = system(&case, 0.0, 0.0);
    take_lanczos_stats();
    let fast = natural_modes_from(&sys, 8, None).unwrap();
    assert_eq!(take_lanczos_stats().fallbacks, 1);
    let full = natural_modes_full(&sys, 8).unwrap();
    for (a, b) in full.iter().zip(&fast) {
        assert_eq!(a.omega, b.omega);
        assert_eq!(a.shape, b.shape);
        assert_eq!(a.label, b.label);
    }
}

#[test]
fn indefinite_stiffness_falls_back_to_the_full_solver() {
    // K − 1.5 ω₁² M has one negative eigenvalue (past divergence): σ = 0 is no longer below the
    // spectrum, so the reference answers, ω < 0 included.
    let case = preset("sr3").unwrap();
    let mut sys = system(&case, 30.0, 837.8);
    let w1 = natural_modes_full(&sys, 1).unwrap()[0].omega;
    sys.stiffness -= &sys.mass * (1.5 * w1 * w1);
    take_lanczos_stats();
    let fast = natural_modes_from(&sys, 9, None).unwrap();
    assert_eq!(take_lanczos_stats().fallbacks, 1);
    assert!(fast[0].omega < 0.0);
    let full = natural_modes_full(&sys, 9).unwrap();
    for (a, b) in full.iter().zip(&fast) {
        assert_eq!(a.omega, b.omega);
    }
}

#[test]
fn many_modes_use_the_full_solver() {
    let case = preset("sr3").unwrap();
    let sys = system(&case, 30.0, 837.8);
    let n = sys.mass.nrows();
    take_lanczos_stats();
    let all = natural_modes_from(&sys, n, None).unwrap();
    assert_eq!(take_lanczos_stats().solves, 0);
    assert_eq!(all.len(), n);
    assert!(natural_modes_from(&sys, 0, None).unwrap().is_empty());
}
