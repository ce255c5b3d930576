//! The rational approximants of the strip coefficients (src/flutter/aero_line.rs,
//! src/flutter/approximant.rs, docs/method/aero-interpolation.md) against Smith's theory solved
//! directly, at the queries of real p-k runs, and the flutter solution on them against
//! `--exact-aero`.
//!
//! Norm (aero-interpolation.md §4): for every coefficient c of L_h, L_δ, M_h, M_δ,
//! |c_approx − c_exact| / max(|c_exact|, 0.1 · max_c' |c'_exact|): relative to the coefficient
//! itself, with a floor at a tenth of the largest coefficient of the set (a coefficient passing
//! through zero carries no weight in the section forces). Bounds: median ≤ 1e-6, worst ≤ 1e-5.
//!
//! Tiers: a few fibre angles by default; the 19 angles −90 … 90° (queries and onsets against
//! the exact theory) behind `--ignored`.

use propflutter::aero::cascade::Coefficients;
use propflutter::flutter::aero_line::{resonance_wavenumbers, strip_coefficients, SlotKey};
use propflutter::prelude::{preset, AeroEvaluation, FlutterSession, FlutterSolution};

fn parts(c: &Coefficients) -> [num_complex::Complex64; 4] {
    [c.l_h, c.l_delta, c.m_h, c.m_delta]
}

/// Error of `approx` against `exact` in the norm of the module doc.
fn scaled_error(approx: &Coefficients, exact: &Coefficients) -> f64 {
    let (a, e) = (parts(approx), parts(exact));
    let big = e.iter().map(|z| z.norm()).fold(0.0, f64::max);
    a.iter().zip(&e).map(|(x, y)| (x - y).norm() / y.norm().max(0.1 * big).max(1e-300)).fold(0.0, f64::max)
}

const MEDIAN_BOUND: f64 = 1e-6;
const WORST_BOUND: f64 = 1e-5;

/// The SR-3 session with every approximant built, shared by the tests of this file.
fn sr3_session() -> &'static FlutterSession {
    static SESSION: std::sync::OnceLock<FlutterSession> = std::sync::OnceLock::new();
    SESSION.get_or_init(|| {
        let session = FlutterSession::new(&preset("sr3").unwrap().to_problem().unwrap()).unwrap();
        session.build_all_approximants().unwrap();
        session
    })
}

/// Every (slot, k) the converged grid roots of `sol` ask for: each root's frequency at every
/// strip of its point (the p-k iteration's last queries, to its tolerance).
fn queries_of(session: &FlutterSession, sol: &FlutterSolution, out: &mut Vec<(SlotKey, f64)>) {
    for (sigma, ph) in sol.phases.iter().enumerate() {
        for (point, sp) in ph.speeds.iter().enumerate() {
            for r in sp.roots.iter().filter(|r| r.converged) {
                for (strip, s) in session.db.points[point].strips.iter().enumerate() {
                    out.push((SlotKey { point, sigma, strip }, s.reduced_frequency(r.p[1])));
                }
            }
        }
    }
}

/// The errors at `queries` where an approximant answers (with the query), and how many it left to
/// the exact theory.
fn errors_at(session: &FlutterSession, queries: &[(SlotKey, f64)]) -> (Vec<(f64, SlotKey, f64)>, usize) {
    let settings = session.db.settings;
    let (mut errors, mut exact_left) = (Vec::with_capacity(queries.len()), 0);
    for &(key, k) in queries {
        let pa = &session.db.points[key.point];
        let s = &pa.strips[key.strip];
        if settings.tip_loss && s.tip_loss <= 0.0 {
            continue;
        }
        let Some(approx) = session.db.approximant_coefficients(key, k) else {
            exact_left += 1;
            continue;
        };
        let exact = strip_coefficients(s, k, session.db.sigmas[key.sigma], &settings).unwrap();
        errors.push((scaled_error(&approx, &exact), key, k));
    }
    errors.sort_by(|a, b| a.0.total_cmp(&b.0));
    (errors, exact_left)
}

fn check_queries(fibres: &[f64]) {
    let session = sr3_session();
    let mut queries = Vec::new();
    for &fiber in fibres {
        let sol = session.solve(fiber).unwrap();
        queries_of(session, &sol, &mut queries);
    }
    let (errors, exact_left) = errors_at(session, &queries);
    let n = errors.len();
    let (median, p99, worst) = (errors[n / 2].0, errors[(99 * n) / 100].0, errors[n - 1].0);
    for &(e, key, k) in errors.iter().rev().take(5) {
        let s = &session.db.points[key.point].strips[key.strip];
        let sigma = session.db.sigmas[key.sigma];
        let near = resonance_wavenumbers(s.effective_mach(), s.stagger, s.spacing, sigma, 0.0, 2.0 * k + 1.0)
            .into_iter()
            .map(|r| r - k)
            .min_by(|a, b| a.abs().total_cmp(&b.abs()));
        eprintln!(
            "  error {e:.2e} at point {}, σ {:.0}°, strip {}, k {k:.6}; nearest resonance k − {near:?}",
            key.point,
            sigma.to_degrees(),
            key.strip
        );
    }
    eprintln!(
        "approximants at {} real p-k queries ({} fibre angles; {exact_left} above k = 20 or outside the range, solved exactly): median {median:.1e}, 99th percentile {p99:.1e}, worst {worst:.1e}",
        n,
        fibres.len()
    );
    assert!(median <= MEDIAN_BOUND && worst <= WORST_BOUND, "median {median:e}, worst {worst:e}");
}

#[test]
fn approximants_match_smith_s_theory_at_real_pk_queries() {
    check_queries(&[0.0, 45.0]);
}

#[test]
#[ignore = "19 fibre angles, about 2.5e5 queries; run with --ignored"]
fn approximants_match_smith_s_theory_at_real_pk_queries_over_the_fibre_range() {
    let fibres: Vec<f64> = (0..19).map(|i| -90.0 + 10.0 * i as f64).collect();
    check_queries(&fibres);
}

/// Onsets within 1e-4 in flight Mach and band edges within 2e-3 of the solution with Smith's
/// theory at every trial frequency.
fn check_onsets(fibres: &[f64]) {
    let session = sr3_session();
    let mut worst: (f64, f64) = (0.0, 0.0);
    for &fiber in fibres {
        let (a, e) = (session.solve_with(fiber, AeroEvaluation::Approximant).unwrap(), session.solve_exact(fiber).unwrap());
        match (a.onset, e.onset) {
            (None, None) => {}
            (Some(x), Some(y)) => {
                assert_eq!((x.mode, x.sigma_deg), (y.mode, y.sigma_deg), "Λ_F = {fiber}°");
                assert!((x.mach - y.mach).abs() <= 1e-4, "Λ_F = {fiber}°: onset M {} vs {} exact", x.mach, y.mach);
                worst.0 = worst.0.max((x.mach - y.mach).abs());
            }
            (x, y) => panic!("Λ_F = {fiber}°: onset {x:?} vs {y:?} exact"),
        }
        assert_eq!(a.bands.len(), e.bands.len(), "Λ_F = {fiber}°: bands");
        for (x, y) in a.bands.iter().zip(&e.bands) {
            assert_eq!((x.mode, x.sigma_deg), (y.mode, y.sigma_deg), "Λ_F = {fiber}°");
            let d = (x.from.mach - y.from.mach).abs().max((x.to.mach - y.to.mach).abs());
            assert!(d <= 2e-3, "Λ_F = {fiber}°: band {x:?} vs {y:?}");
            worst.1 = worst.1.max(d);
        }
    }
    eprintln!(
        "approximants vs exact over {} fibre angles: onset within {:.1e}, band edges within {:.1e} in Mach",
        fibres.len(),
        worst.0,
        worst.1
    );
}

#[test]
fn onsets_on_the_approximants_equal_the_exact_ones() {
    check_onsets(&[30.0]);
}

#[test]
#[ignore = "19 fibre angles, each solved twice; run with --ignored"]
fn onsets_on_the_approximants_equal_the_exact_ones_over_the_fibre_range() {
    let fibres: Vec<f64> = (0..19).map(|i| -90.0 + 10.0 * i as f64).collect();
    check_onsets(&fibres);
}

/// E(β_r) = 0 at every resonance wavenumber (the breakpoints of the approximants' intervals).
#[test]
fn resonance_wavenumbers_zero_the_wave_discriminant() {
    use propflutter::aero::cascade::waves::Flow;
    for &(m, xi, s, sig) in &[(0.7, 45.0f64, 1.0, 60.0f64), (0.8, 60.0, 2.5, -135.0), (0.5, 30.0, 0.8, 180.0)] {
        let ks = resonance_wavenumbers(m, xi.to_radians(), s, sig.to_radians(), 1e-3, 20.0);
        assert!(!ks.is_empty());
        for k in ks {
            let f = Flow::new(m, k, xi.to_radians(), s, sig.to_radians());
            let e_min = (-200..=200).map(|r| (f.e_of(f.beta_r(r)) / (1.0 + f.beta_r(r).powi(2))).abs()).fold(f64::INFINITY, f64::min);
            assert!(e_min < 1e-12, "k = {k}: min |E| = {e_min:e}");
        }
    }
}
