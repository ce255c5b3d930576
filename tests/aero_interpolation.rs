//! The panel interpolant of the strip coefficients (src/flutter/aero_line.rs,
//! docs/method/aero-interpolation.md) against Smith's theory solved directly, at the queries of
//! real p-k runs: SR-3 at several fibre angles, all σ, the whole operating line (M 0.1 … 0.8).
//!
//! Bound (README, "Aerodynamic interpolation"): for every query and every coefficient c of
//! L_h, L_δ, M_h, M_δ, |c_interp − c_exact| ≤ 1e-3 · max(|c_exact|, 0.1 · max_c' |c'_exact|):
//! relative to the coefficient itself, with a floor at a tenth of the largest coefficient of
//! the set (a coefficient passing through zero carries no weight in the section forces).

use propflutter::{preset, resonance_wavenumbers, strip_coefficients, Coefficients, FlutterSession, StripModel, K_MAX, K_MIN};

fn parts(c: &Coefficients) -> [num_complex::Complex64; 4] {
    [c.l_h, c.l_delta, c.m_h, c.m_delta]
}

/// Error of `approx` against `exact` in units of the bound's denominator.
fn scaled_error(approx: &Coefficients, exact: &Coefficients) -> f64 {
    let (a, e) = (parts(approx), parts(exact));
    let big = e.iter().map(|z| z.norm()).fold(0.0, f64::max);
    a.iter().zip(&e).map(|(x, y)| (x - y).norm() / y.norm().max(0.1 * big).max(1e-300)).fold(0.0, f64::max)
}

const BOUND: f64 = 1e-3;

#[test]
fn interpolant_matches_direct_evaluation_at_real_pk_queries() {
    let case = preset("sr3").unwrap();
    let session = FlutterSession::new(&case.to_problem().unwrap()).unwrap();
    let mut queries = Vec::new(); // (point, σ, strip, k)
    for fiber in [0.0, 30.0, 60.0, -45.0] {
        let sol = session.solve(fiber).unwrap();
        for (si, ph) in sol.phases.iter().enumerate() {
            for (i, sp) in ph.speeds.iter().enumerate() {
                for r in sp.roots.iter().filter(|r| r.converged) {
                    for (j, s) in session.db.points[i].strips.iter().enumerate() {
                        queries.push((i, si, j, s.reduced_frequency(r.p[1])));
                    }
                }
            }
        }
    }
    let settings = session.db.settings;
    let (mut worst, mut worst_at, mut over) = (0.0f64, (0, 0, 0, 0.0), 0usize);
    let mut errors = Vec::with_capacity(2 * queries.len());
    let mut check = |queries: &[(usize, usize, usize, f64)]| {
        for &(i, si, j, k) in queries {
            let pa = &session.db.points[i];
            let (s, sigma) = (&pa.strips[j], session.db.sigmas[si]);
            if settings.tip_loss && s.tip_loss <= 0.0 {
                continue;
            }
            let exact = strip_coefficients(s, k, sigma, &settings).unwrap();
            let approx = pa.models[si][j].coefficients(k, s, sigma, &settings).unwrap();
            let e = scaled_error(&approx, &exact);
            errors.push(e);
            if e > worst {
                worst = e;
                worst_at = (i, si, j, k);
            }
            if e > BOUND {
                over += 1;
            }
        }
    };
    // The converged roots (solving, on first use, every panel they fall in) …
    check(&queries);
    // … and three points inside every panel they touched.
    let mut inside = Vec::new();
    for (i, pa) in session.db.points.iter().enumerate() {
        for (si, models) in pa.models.iter().enumerate() {
            for (j, m) in models.iter().enumerate() {
                for p in 0..m.breaks.len() - 1 {
                    if m.has_panel(p) {
                        let (a, b) = (m.breaks[p], m.breaks[p + 1]);
                        for t in [0.013, 0.47, 0.991] {
                            inside.push((i, si, j, a + t * (b - a)));
                        }
                    }
                }
            }
        }
    }
    check(&inside);
    assert!(!inside.is_empty(), "no panel was touched");
    errors.sort_by(f64::total_cmp);
    let k_max = queries.iter().chain(&inside).map(|q| q.3).fold(0.0, f64::max);
    eprintln!(
        "interpolant vs direct: {} queries ({} inside touched panels), k up to {k_max:.2}; median {:.1e}, 99th percentile {:.1e}, worst {worst:.2e} at (point, σ, strip, k) = {worst_at:?}; {over} over the bound {BOUND:e}",
        errors.len(),
        inside.len(),
        errors[errors.len() / 2],
        errors[errors.len() * 99 / 100],
    );
    assert!(k_max > 4.0, "the sample must reach beyond the old table's k = 4");
    assert!(worst <= BOUND, "interpolation error {worst:.3e} > {BOUND:e} at {worst_at:?}");
}

/// No panel spans a resonance wavenumber: each E(β_r) = 0 of the strip lies on a breakpoint.
#[test]
fn panels_end_at_every_resonance() {
    let case = preset("sr3").unwrap();
    let session = FlutterSession::new(&case.to_problem().unwrap()).unwrap();
    let mut count = 0;
    for pa in session.db.points.iter().step_by(6) {
        for (si, models) in pa.models.iter().enumerate() {
            for (s, m) in pa.strips.iter().zip(models) {
                let res = resonance_wavenumbers(s.effective_mach(), s.stagger, s.spacing, session.db.sigmas[si], K_MIN, K_MAX);
                for k in res {
                    count += 1;
                    assert!(m.breaks.iter().any(|b| (b - k).abs() <= 1e-12 * k), "resonance k = {k} is not a breakpoint");
                }
            }
        }
    }
    assert!(count > 100, "the SR-3 line has many resonances in k ≤ 20 (found {count})");
}

/// The resonance wavenumbers are where a cascade wave is exactly cut off: E(β_r) = 0.
#[test]
fn resonance_wavenumbers_zero_the_wave_discriminant() {
    use propflutter::Flow;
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

/// The interpolant reproduces the exact coefficients at its nodes and converges between them
/// on a panel that ends on a resonance (the square-root branch point is analytic in θ).
#[test]
fn panel_next_to_a_resonance_converges() {
    let case = preset("sr3").unwrap();
    let session = FlutterSession::new(&case.to_problem().unwrap()).unwrap();
    let pa = &session.db.points[20];
    let (si, j) = (2, 9);
    let (s, sigma) = (&pa.strips[j], session.db.sigmas[si]);
    let m = StripModel::new(s, sigma, &session.db.settings);
    let res = resonance_wavenumbers(s.effective_mach(), s.stagger, s.spacing, sigma, K_MIN, K_MAX);
    let k_res = res.into_iter().find(|&k| k > 0.3).expect("a resonance above k = 0.3");
    let p = m.panel_of(k_res * (1.0 + 1e-9)).unwrap();
    assert!((m.breaks[p] - k_res).abs() < 1e-12 * k_res);
    let (a, b) = (m.breaks[p], m.breaks[p + 1]);
    let mut worst = 0.0f64;
    for t in [1e-6, 1e-4, 0.01, 0.2, 0.5, 0.8, 0.999] {
        let k = a + t * (b - a);
        let e = scaled_error(
            &m.coefficients(k, s, sigma, &session.db.settings).unwrap(),
            &strip_coefficients(s, k, sigma, &session.db.settings).unwrap(),
        );
        worst = worst.max(e);
    }
    eprintln!("panel [{a:.4}, {b:.4}] after the resonance at k = {k_res:.4}: worst scaled error {worst:.2e}");
    assert!(worst < BOUND);
}
