//! The rational approximant of the strip coefficients (src/flutter/approximant.rs) against the
//! functions it approximates: synthetic functions with the singularities of
//! docs/method/aero-interpolation.md §2 (square-root branch ends, a pole next to each), and
//! Smith's theory on the SR-3 strips over the k range the flutter roots need.
//!
//! Error norm (aero-interpolation.md §4, with the approximant's tolerance): for every query and
//! every coefficient c of L_h, L_δ, M_h, M_δ,
//! |c_approx − c_exact| ≤ tol · max(|c_exact|, 0.1 · max_c′ |c′_exact|); tol = 1e-6. The error
//! of a query is the largest ratio |c_approx − c_exact| / max(…) over c; asserted: median ≤ tol
//! and worst ≤ 10 tol over all queries of a check.
//!
//! The SR-3 checks take, per operating point and loaded strip, the k range the flutter roots
//! need: 0.5 ω_min c/(2W) … 1.5 ω_max c/(2W), ω_min and ω_max the lowest and highest of the first
//! 6 natural frequencies over the fibre sweep −90 … 90° at the point's rotor speed, capped at
//! k = 20 (the limit of the cascade solution); σ = 360°·n/8; queries at 500 log-spaced k and
//! 1e-7 (relative) from every resonance wavenumber on both sides.

use num_complex::Complex64;
use propflutter::aero::cascade::Coefficients;
use propflutter::coupling::strip::{AeroSettings, Strip};
use propflutter::flutter::aero_line::{default_settings, resonance_wavenumbers, strip_coefficients, strips_at};
use propflutter::flutter::approximant::StripApproximant;
use propflutter::flutter::operating::operating_line;
use propflutter::prelude::{preset, Problem};

const TOL: f64 = 1e-6;

fn parts(c: &Coefficients) -> [Complex64; 4] {
    [c.l_h, c.l_delta, c.m_h, c.m_delta]
}

/// Error of `approx` against `exact` in units of the norm's denominator (tolerance not applied).
fn scaled_error(approx: &Coefficients, exact: &Coefficients) -> f64 {
    let (a, e) = (parts(approx), parts(exact));
    let big = e.iter().map(|z| z.norm()).fold(0.0, f64::max);
    a.iter().zip(&e).map(|(x, y)| (x - y).norm() / y.norm().max(0.1 * big).max(1e-300)).fold(0.0, f64::max)
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(|a, b| a.total_cmp(b));
    v
}

/// `n` log-spaced points of [lo, hi] (both ends included) and, for each of `singular` inside,
/// the points at relative distance `near` on both sides.
fn queries(lo: f64, hi: f64, n: usize, singular: &[f64], near: &[f64]) -> Vec<f64> {
    let mut k: Vec<f64> = (0..n).map(|i| (lo * (hi / lo).powf(i as f64 / (n - 1) as f64)).clamp(lo, hi)).collect();
    for &r in singular {
        for &d in near {
            k.extend([r * (1.0 - d), r * (1.0 + d)].into_iter().filter(|&k| k >= lo && k <= hi));
        }
    }
    k
}

// ---------------------------------------------------------------------------------------------
// Synthetic functions

/// Four functions with square-root branch points at each of `ends` (√|k − e|, continuous with a
/// cusp) and, next to each, a pole at √|k − e| = −γ (γ = 1e-3 √(scale)), mixed with smooth parts.
fn synthetic(k: f64, ends: &[f64], scale: f64) -> Coefficients {
    let gamma = 1e-3 * scale.sqrt();
    let i = Complex64::new(0.0, 1.0);
    let mut c = [Complex64::new(0.3 * k, 0.0), (i * k).exp(), Complex64::new(1.0 / (k + 2.0), 0.0), Complex64::new(0.0, 0.5 * k * k)];
    for (n, &e) in ends.iter().enumerate() {
        let s = (k - e).abs().sqrt();
        let w = 1.0 + 0.3 * n as f64;
        c[0] += w / (s + gamma);
        c[1] += (1.0 + i) * s * w;
        c[2] += (0.2 + 0.1 * i) / (s + gamma * Complex64::new(1.0, 0.5)) * w;
        c[3] += s * (scale - (k - e).abs()).abs().sqrt() + 0.5 * i / (s + 2.0 * gamma) * w;
    }
    Coefficients { l_h: c[0], l_delta: c[1], m_h: c[2], m_delta: c[3] }
}

/// Build on [lo, hi] with branch points `ends` (those at lo and hi are range ends) and check on
/// 2 000 points, 1e-9, 1e-7 and 1e-5 (relative) from every end among them.
fn check_synthetic(lo: f64, hi: f64, ends: &[f64]) -> (usize, f64, f64) {
    let scale = hi - lo;
    let inside: Vec<f64> = ends.iter().copied().filter(|&e| e > lo && e < hi).collect();
    let approx = StripApproximant::fit_function(lo, hi, &inside, 0.0, TOL, &[], &mut |k| Ok(synthetic(k, ends, scale))).unwrap();
    let near = queries(lo, hi, 2, ends, &[1e-9, 1e-7, 1e-5]).len() - 2;
    let ks = queries(lo, hi, 2000 - near, ends, &[1e-9, 1e-7, 1e-5]);
    assert!(ks.len() == 2000 && near >= 3 * ends.len(), "{} queries, {near} near the ends", ks.len());
    let errors = sorted(ks.iter().map(|&k| scaled_error(&approx.coefficients(k).unwrap(), &synthetic(k, ends, scale))).collect());
    let (median, worst) = (quantile(&errors, 0.5), errors[errors.len() - 1]);
    let (intervals, parts, exact_parts, support) = approx.layout();
    println!(
        "synthetic [{lo}, {hi}], ends {ends:?}: {} samples, {intervals} intervals, {parts} parts ({exact_parts} exact), {support} support points; \
         error median {median:.2e}, worst {worst:.2e} over {} queries",
        approx.samples(),
        errors.len()
    );
    (approx.samples(), median, worst)
}

#[test]
fn synthetic_branch_ends_with_near_poles() {
    // one interval with branch points at both of its ends
    let (_, median, worst) = check_synthetic(0.8, 2.3, &[0.8, 2.3]);
    assert!(median <= TOL && worst <= 10.0 * TOL, "median {median:e}, worst {worst:e}");
    // branch points inside the range: three intervals, the outer ones with a range end
    let (_, median, worst) = check_synthetic(0.3, 4.0, &[0.8, 2.3]);
    assert!(median <= TOL && worst <= 10.0 * TOL, "median {median:e}, worst {worst:e}");
}

/// The strips at SR-3 operating point `point` and the aerodynamic settings.
fn sr3_strips(point: usize) -> (Vec<Strip>, AeroSettings) {
    let problem = preset("sr3").unwrap().to_problem().unwrap();
    let line = operating_line(&problem);
    (strips_at(&problem, &problem.strip_layout(), &line[point]).unwrap().0, default_settings(&problem))
}

fn bits(c: &Coefficients) -> [u64; 8] {
    let p = parts(c);
    std::array::from_fn(|i| if i % 2 == 0 { p[i / 2].re.to_bits() } else { p[i / 2].im.to_bits() })
}

#[test]
fn flat_form_round_trip_is_bit_identical() {
    let (strips, settings) = sr3_strips(12);
    let approx = StripApproximant::build(&strips[6], std::f64::consts::PI / 2.0, &settings, 0.1, 6.0, TOL).unwrap();
    let (intervals, ..) = approx.layout();
    assert!(intervals >= 2, "want resonances inside the range, got {intervals} intervals");
    let flat = approx.to_flat();
    assert_eq!(8 * flat.len(), approx.size_bytes());
    let back = StripApproximant::from_flat(&flat).unwrap();
    assert_eq!(back, approx);
    assert_eq!(back.to_flat().iter().map(|v| v.to_bits()).collect::<Vec<_>>(), flat.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    for i in 0..=2000 {
        let k = 0.1 + (6.0 - 0.1) * i as f64 / 2000.0;
        assert_eq!(bits(&back.coefficients(k).unwrap()), bits(&approx.coefficients(k).unwrap()), "k = {k}");
        let (a, da) = approx.coefficients_with_derivative(k).unwrap();
        let (b, db) = back.coefficients_with_derivative(k).unwrap();
        assert_eq!((bits(&a), bits(&da)), (bits(&b), bits(&db)), "k = {k}");
    }
}

#[test]
fn corrupted_flat_form_is_an_error_not_a_panic() {
    let ends = [0.8, 2.3];
    let approx = StripApproximant::fit_function(0.3, 4.0, &ends, 0.0, TOL, &[], &mut |k| Ok(synthetic(k, &ends, 3.7))).unwrap();
    let flat = approx.to_flat();
    assert!(StripApproximant::from_flat(&[]).is_err());
    // every truncation, and one number too many
    for n in 0..flat.len() {
        assert!(StripApproximant::from_flat(&flat[..n]).is_err(), "truncated to {n} of {}", flat.len());
    }
    let mut longer = flat.clone();
    longer.push(0.0);
    assert!(StripApproximant::from_flat(&longer).is_err());
    // a non-finite number anywhere
    for i in 0..flat.len() {
        for bad in [f64::NAN, f64::INFINITY] {
            let mut v = flat.clone();
            v[i] = bad;
            assert!(StripApproximant::from_flat(&v).is_err(), "{bad} at {i}");
        }
    }
    // the header and the first interval's and part's counts and ends, changed
    let header_and_counts = [0, 1, 2, 3, 4, 8, 9, 10, 11, 12, 13, 14, 15, 16];
    for &i in &header_and_counts {
        for bad in [-1.0, 0.5, 3.0, 1e300] {
            let mut v = flat.clone();
            if v[i] == bad {
                continue;
            }
            v[i] = bad;
            assert!(StripApproximant::from_flat(&v).is_err(), "{bad} at {i} accepted");
        }
    }
    // anything else at any place: an error or an approximant that evaluates without panicking
    for i in 0..flat.len() {
        for bad in [-1.0, 0.0, 0.5, 2.0, 1e300, -1e-300] {
            let mut v = flat.clone();
            v[i] = bad;
            if let Ok(a) = StripApproximant::from_flat(&v) {
                for k in [0.3, 0.5, 0.8, 1.0, 2.3, 3.0, 4.0] {
                    let _ = a.coefficients(k);
                    let _ = a.coefficients_with_derivative(k);
                }
            }
        }
    }
}

#[test]
fn strips_without_an_approximant() {
    let (strips, settings) = sr3_strips(0);
    // no lift at the tip (Prandtl's F = 0): zero, with zero slope, and no sets solved
    let mut tip = strips[strips.len() - 1].clone();
    tip.tip_loss = 0.0;
    let none = StripApproximant::build(&tip, 0.3, &settings, 0.2, 3.0, TOL).unwrap();
    assert_eq!(none.samples(), 0);
    let zero = parts(&none.coefficients(1.0).unwrap());
    assert!(zero.iter().all(|z| z.norm() == 0.0));
    let (_, slope) = none.coefficients_with_derivative(1.0).unwrap();
    assert!(parts(&slope).iter().all(|z| z.norm() == 0.0));
    assert!(none.coefficients(3.5).is_none(), "outside the range");
    // the isolated incompressible airfoil: Theodorsen's closed form, left to the caller
    let theodorsen = AeroSettings { isolated: true, incompressible: true, tip_loss: false, ..settings };
    let closed = StripApproximant::build(&strips[3], 0.0, &theodorsen, 0.2, 3.0, TOL).unwrap();
    assert_eq!(closed.samples(), 0);
    assert!(closed.coefficients(1.0).is_none() && closed.coefficients_with_derivative(1.0).is_none());
    for a in [none, closed] {
        assert_eq!(StripApproximant::from_flat(&a.to_flat()).unwrap(), a);
    }
}

#[test]
fn errors_of_the_theory_name_the_strip() {
    let (strips, settings) = sr3_strips(0);
    // A range past the theory's limit (k = 60, `aero::cascade::MAX_REDUCED_FREQUENCY`): a sample there fails.
    let err = StripApproximant::build(&strips[2], 0.3, &settings, 55.0, 90.0, TOL).unwrap_err().to_string();
    assert!(err.contains("strip r = ") && err.contains("above the supported limit"), "{err}");
    assert!(StripApproximant::build(&strips[2], 0.3, &settings, 2.0, 1.0, TOL).is_err());
    assert!(StripApproximant::build(&strips[2], 0.3, &settings, 0.0, 1.0, TOL).is_err());
    assert!(StripApproximant::build(&strips[2], f64::NAN, &settings, 0.5, 1.0, TOL).is_err());
    assert!(StripApproximant::build(&strips[2], 0.3, &settings, 0.5, 1.0, 0.0).is_err());
}

#[test]
fn seeds_replace_samples() {
    let (strips, settings) = sr3_strips(12);
    let (s, sigma, k_lo, k_hi) = (&strips[8], 3.0 * std::f64::consts::PI / 4.0, 0.15, 5.0);
    let plain = StripApproximant::build(s, sigma, &settings, k_lo, k_hi, TOL).unwrap();
    // the sets a direct solve would have: 40 k values over the range
    let seeds: Vec<(f64, Coefficients)> = (0..40)
        .map(|i| k_lo * (k_hi / k_lo).powf((i as f64 + 0.5) / 40.0))
        .map(|k| (k, strip_coefficients(s, k, sigma, &settings).unwrap()))
        .collect();
    let seeded = StripApproximant::build_seeded(s, sigma, &settings, k_lo, k_hi, TOL, &seeds).unwrap();
    assert_eq!(seeded.seeds_used(), 40);
    println!("unseeded {} samples; seeded {} samples and 40 seeds", plain.samples(), seeded.samples());
    assert!(seeded.samples() < plain.samples(), "seeded {} vs {}", seeded.samples(), plain.samples());
    let res = resonance_wavenumbers(s.effective_mach(), s.stagger, s.spacing, sigma, k_lo, k_hi);
    let errors = sorted(
        queries(k_lo, k_hi, 500, &res, &[1e-7])
            .into_iter()
            .map(|k| scaled_error(&seeded.coefficients(k).unwrap(), &strip_coefficients(s, k, sigma, &settings).unwrap()))
            .collect(),
    );
    assert!(
        quantile(&errors, 0.5) <= TOL && errors[errors.len() - 1] <= 10.0 * TOL,
        "{:e} {:e}",
        quantile(&errors, 0.5),
        errors[errors.len() - 1]
    );
}

/// dC/dk of the approximant against central differences of the exact theory, away from the
/// resonances, and its behaviour at the ends: unbounded at a resonance, finite at k_lo.
#[test]
fn derivative_in_k() {
    let (strips, settings) = sr3_strips(12);
    let (s, sigma, k_lo, k_hi) = (&strips[6], std::f64::consts::PI / 2.0, 0.1, 6.0);
    let approx = StripApproximant::build(s, sigma, &settings, k_lo, k_hi, TOL).unwrap();
    let res = resonance_wavenumbers(s.effective_mach(), s.stagger, s.spacing, sigma, k_lo, k_hi);
    assert!(!res.is_empty());
    let exact = |k: f64| parts(&strip_coefficients(s, k, sigma, &settings).unwrap());
    let mut worst = 0.0f64;
    for i in 0..200 {
        let k = k_lo * (k_hi / k_lo).powf((i as f64 + 0.5) / 200.0);
        let distance = res.iter().chain([k_lo, k_hi].iter()).map(|r| (k - r).abs()).fold(f64::INFINITY, f64::min);
        if distance < 0.05 * k {
            continue;
        }
        let h = 1e-4 * k;
        let (plus, minus) = (exact(k + h), exact(k - h));
        let fd: Vec<Complex64> = (0..4).map(|c| (plus[c] - minus[c]) / (2.0 * h)).collect();
        let (_, d) = approx.coefficients_with_derivative(k).unwrap();
        let d = parts(&d);
        let big = fd.iter().map(|z| z.norm()).fold(0.0, f64::max);
        worst = (0..4).map(|c| (d[c] - fd[c]).norm() / fd[c].norm().max(0.1 * big)).fold(worst, f64::max);
    }
    println!("dC/dk against central differences, 5 % or more from the ends: worst {worst:.1e}");
    assert!(worst < 1e-4, "worst {worst:e}");
    // at a resonance the slope is unbounded; at k_lo (not a resonance) finite
    let (_, at_resonance) = approx.coefficients_with_derivative(res[0]).unwrap();
    assert!(parts(&at_resonance).iter().all(|z| z.re.is_infinite() && z.im.is_infinite()), "{at_resonance:?}");
    let (_, at_lo) = approx.coefficients_with_derivative(k_lo).unwrap();
    let (_, near_lo) = approx.coefficients_with_derivative(k_lo * (1.0 + 1e-3)).unwrap();
    let (a, b) = (parts(&at_lo), parts(&near_lo));
    let big = b.iter().map(|z| z.norm()).fold(0.0, f64::max);
    assert!((0..4).all(|c| (a[c] - b[c]).norm() <= 0.05 * b[c].norm().max(0.1 * big)), "{at_lo:?} vs {near_lo:?}");
}

// ---------------------------------------------------------------------------------------------
// SR-3

/// One (operating point, σ, strip) combination of the SR-3 check.
struct Combination {
    point: usize,
    sigma_n: usize,
    strip: usize,
    samples: usize,
    intervals: usize,
    support: usize,
    bytes: usize,
    spurious: usize,
    exact_parts: usize,
    fallbacks: usize,
    errors: Vec<f64>,
}

/// The k range of a strip (module doc) from ω_min and ω_max.
fn k_range(strip: &Strip, omega_min: f64, omega_max: f64) -> (f64, f64) {
    (strip.reduced_frequency(0.5 * omega_min).min(20.0), strip.reduced_frequency(1.5 * omega_max).min(20.0))
}

/// ω_min and ω_max [rad/s]: the lowest and highest of the first 6 natural frequencies over the
/// fibre sweep −90 … 90° at `rpm`.
fn frequency_range(problem: &Problem, rpm: f64) -> (f64, f64) {
    let sweep = propflutter::studies::fiber_sweep(problem, -90.0, 90.0, 10.0, rpm).unwrap();
    let omegas: Vec<f64> =
        sweep.points.iter().flat_map(|p| p.frequencies_hz.iter().take(6).map(|f| 2.0 * std::f64::consts::PI * f)).collect();
    (omegas.iter().copied().fold(f64::INFINITY, f64::min), omegas.iter().copied().fold(0.0, f64::max))
}

fn check_sr3(point_indices: Option<&[usize]>) -> Vec<Combination> {
    let problem = preset("sr3").unwrap().to_problem().unwrap();
    let settings: AeroSettings = default_settings(&problem);
    let layout = problem.strip_layout();
    let line = operating_line(&problem);
    let indices: Vec<usize> = match point_indices {
        Some(p) => p.to_vec(),
        None => (0..line.len()).collect(),
    };
    let mut out = Vec::new();
    for &i in &indices {
        let point = line[i];
        let (strips, _) = strips_at(&problem, &layout, &point).unwrap();
        let (omega_min, omega_max) = frequency_range(&problem, point.rpm);
        for n in 0..8 {
            let sigma = 2.0 * std::f64::consts::PI * n as f64 / 8.0;
            for (j, s) in strips.iter().enumerate() {
                if settings.tip_loss && s.tip_loss <= 0.0 {
                    continue;
                }
                let (k_lo, k_hi) = k_range(s, omega_min, omega_max);
                let approx = StripApproximant::build(s, sigma, &settings, k_lo, k_hi, TOL).unwrap();
                let res = resonance_wavenumbers(s.effective_mach(), s.stagger, s.spacing, sigma, k_lo, k_hi);
                // a query in a part marked exact is solved by the caller (no error; counted)
                let mut fallbacks = 0;
                let errors = queries(k_lo, k_hi, 500, &res, &[1e-7])
                    .into_iter()
                    .map(|k| match approx.coefficients(k) {
                        Some(c) => scaled_error(&c, &strip_coefficients(s, k, sigma, &settings).unwrap()),
                        None => {
                            fallbacks += 1;
                            0.0
                        }
                    })
                    .collect();
                let (intervals, _, exact_parts, support) = approx.layout();
                out.push(Combination {
                    point: i,
                    sigma_n: n,
                    strip: j,
                    samples: approx.samples(),
                    intervals,
                    support,
                    bytes: approx.size_bytes(),
                    spurious: approx.spurious_poles_removed(),
                    exact_parts,
                    fallbacks,
                    errors,
                });
            }
        }
    }
    out
}

/// Print the statistics of the check and assert the bound: median ≤ tol, worst ≤ 10 tol.
fn report(combinations: &[Combination]) {
    for c in combinations {
        let e = sorted(c.errors.clone());
        println!(
            "point {:2} σ {}·45° strip {:2}: {:3} samples, {} intervals, {:3} support, {:5} bytes, {} spurious, {} exact parts; error median {:.1e} worst {:.1e}",
            c.point,
            c.sigma_n,
            c.strip,
            c.samples,
            c.intervals,
            c.support,
            c.bytes,
            c.spurious,
            c.exact_parts,
            quantile(&e, 0.5),
            e[e.len() - 1]
        );
    }
    let samples = sorted(combinations.iter().map(|c| c.samples as f64).collect());
    let per_interval = sorted(combinations.iter().map(|c| c.samples as f64 / c.intervals as f64).collect());
    let bytes = sorted(combinations.iter().map(|c| c.bytes as f64).collect());
    let support = sorted(combinations.iter().map(|c| c.support as f64 / c.intervals as f64).collect());
    let errors = sorted(combinations.iter().flat_map(|c| c.errors.iter().copied()).collect());
    let total: f64 = samples.iter().sum();
    println!(
        "{} combinations: samples median {} / 90th {} / max {} (total {total}); per interval median {:.1} / max {:.1}; \
         support per interval median {:.1} / max {:.1}; bytes median {} / max {}; spurious poles removed {}; parts marked exact {}",
        combinations.len(),
        quantile(&samples, 0.5),
        quantile(&samples, 0.9),
        samples[samples.len() - 1],
        quantile(&per_interval, 0.5),
        per_interval[per_interval.len() - 1],
        quantile(&support, 0.5),
        support[support.len() - 1],
        quantile(&bytes, 0.5),
        bytes[bytes.len() - 1],
        combinations.iter().map(|c| c.spurious).sum::<usize>(),
        combinations.iter().map(|c| c.exact_parts).sum::<usize>(),
    );
    let (median, p99, worst) = (quantile(&errors, 0.5), quantile(&errors, 0.99), errors[errors.len() - 1]);
    println!(
        "error over {} queries: median {median:.2e}, 99th percentile {p99:.2e}, worst {worst:.2e}; {} queries in parts marked exact",
        errors.len(),
        combinations.iter().map(|c| c.fallbacks).sum::<usize>()
    );
    assert!(median <= TOL, "median {median:e}");
    assert!(worst <= 10.0 * TOL, "worst {worst:e}");
}

/// The first, a middle and the last point: 288 approximants, 146 000 queries (about 25 s in a
/// release build on a lightly loaded core).
#[test]
fn sr3_first_middle_and_last_points() {
    let line = operating_line(&preset("sr3").unwrap().to_problem().unwrap());
    let combinations = check_sr3(Some(&[0, line.len() / 2, line.len() - 1]));
    report(&combinations);
}

/// The whole line: 2 400 approximants, 1.2 million queries (about 140 s in a release build).
#[test]
#[ignore = "every point of the SR-3 line (25 × 8 σ × the loaded strips), about 140 s"]
fn sr3_whole_line() {
    report(&check_sr3(None));
}
