//! Integration tests for Smith's cascade theory (docs/method/cascade-theory.md §11, T1–T11, plus API checks).
//! Oracles: the tables of docs/method/cascade-theory.md §9 (independent re-implementation by the note's
//! author; printed to 6 decimals, so 1e-6 tolerances include ≤ 5e-7 rounding).

use num_complex::Complex64 as C;
use propflutter::aero::cascade::waves::Flow;
use propflutter::aero::cascade::{
    c_prime_curve, cascade_coefficients, cascade_coefficients_phases, cascade_report, isolated_collocation, kernel, resonance_phases,
    CascadeContext, CascadeParams, CascadeResult, Coefficients, COLLOCATION_POINTS,
};
use propflutter::aero::theodorsen::{isolated_incompressible, theodorsen};
use propflutter::prelude::Error;

const fn c(re: f64, im: f64) -> C {
    C::new(re, im)
}

fn arr(x: &Coefficients) -> [C; 4] {
    [x.l_h, x.l_delta, x.m_h, x.m_delta]
}

/// Every real and imaginary part agrees with a table printed to 6 decimals, i.e. to within the
/// rounding half-unit 5e-7 (plus 2e-9 for the reference's own accuracy).
fn rounds_to_table(a: &[C; 4], b: &[C; 4]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x.re - y.re).abs() <= 5.02e-7 && (x.im - y.im).abs() <= 5.02e-7)
}

fn max_err(a: &[C; 4], b: &[C; 4]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max)
}

fn cascade(mach: f64, k: f64, stagger_deg: f64, spacing: f64, sigma_deg: f64, n: usize) -> CascadeResult {
    let p = CascadeParams {
        mach,
        reduced_frequency: k,
        interblade_phase: sigma_deg.to_radians(),
        stagger: stagger_deg.to_radians(),
        spacing,
        isolated: false,
        points: n,
    };
    cascade_coefficients(&p).unwrap()
}

fn field_of(e: Error) -> String {
    match e {
        Error::Input { field, .. } => field,
        other => panic!("expected Error::Input, got {other:?}"),
    }
}

const ISO_INC: [(f64, [C; 4]); 6] = [
    (0.05, [c(-0.033189, -0.285574), c(-2.882591, 0.117711), c(-0.006334, -0.071393), c(-0.719421, -0.009842)]),
    (0.1, [c(-0.076845, -0.522713), c(-2.679054, -0.007811), c(-0.011357, -0.130678), c(-0.664855, -0.080493)]),
    (0.25, [c(-0.094637, -1.087859), c(-2.295784, -0.62662), c(0.025428, -0.271965), c(-0.543266, -0.353004)]),
    (0.5, [c(0.31193, -1.878472), c(-1.840873, -1.720784), c(0.274332, -0.469618), c(-0.3375, -0.822895)]),
    (1.0, [c(2.511559, -3.389369), c(-0.596413, -3.797807), c(1.413288, -0.847342), c(0.341771, -1.73485)]),
    (2.0, [c(11.841401, -6.44598), c(4.127963, -7.794835), c(6.101943, -1.611495), c(2.995486, -3.519505)]),
];
const POSSIO: [(f64, f64, [C; 4]); 5] = [
    (0.5, 0.05, [c(-0.052277, -0.317661), c(-3.218694, 0.284734), c(-0.01019, -0.079624), c(-0.80498, 0.019549)]),
    (0.5, 0.1, [c(-0.120469, -0.564729), c(-2.925063, 0.179899), c(-0.01905, -0.142285), c(-0.730011, -0.056596)]),
    (0.5, 0.25, [c(-0.192195, -1.13812), c(-2.485273, -0.460948), c(0.016837, -0.292783), c(-0.599115, -0.365374)]),
    (0.5, 0.5, [c(0.117907, -2.025586), c(-2.190307, -1.597495), c(0.282628, -0.545997), c(-0.441024, -0.91344)]),
    (0.5, 1.0, [c(1.836044, -4.462468), c(-1.880757, -3.976633), c(1.485566, -1.403857), c(-0.06182, -2.178662)]),
];
const INC_CASCADE: [(f64, [C; 4]); 8] = [
    (0.0, [c(0.574219, -0.953147), c(-0.669692, -1.355116), c(0.290763, -0.17225), c(-0.003655, -0.618876)]),
    (45.0, [c(0.317119, -1.506078), c(-1.453681, -1.471654), c(0.264721, -0.351543), c(-0.219827, -0.724909)]),
    (90.0, [c(0.109675, -2.12521), c(-2.241318, -1.681073), c(0.225783, -0.553812), c(-0.460868, -0.832479)]),
    (135.0, [c(-0.011303, -2.58347), c(-2.794091, -1.864277), c(0.199318, -0.70789), c(-0.63942, -0.915657)]),
    (180.0, [c(-0.0507, -2.750423), c(-2.991381, -1.934865), c(0.190258, -0.764858), c(-0.704572, -0.946776)]),
    (225.0, [c(-0.011303, -2.58347), c(-2.794091, -1.864277), c(0.199318, -0.70789), c(-0.63942, -0.915657)]),
    (270.0, [c(0.109675, -2.12521), c(-2.241318, -1.681073), c(0.225783, -0.553812), c(-0.460868, -0.832479)]),
    (315.0, [c(0.317119, -1.506078), c(-1.453681, -1.471654), c(0.264721, -0.351543), c(-0.219827, -0.724909)]),
];
const COMP_CASCADE: [(f64, [C; 4]); 12] = [
    (-180.0, [c(-1.294551, -3.567517), c(-4.891261, -1.048712), c(0.029193, -1.224254), c(-1.393553, -1.122305)]),
    (-150.0, [c(-1.191261, -3.207495), c(-4.504937, -0.881024), c(0.106182, -1.13521), c(-1.283955, -1.13976)]),
    (-120.0, [c(-0.987079, -2.719972), c(-3.904666, -0.741869), c(0.197615, -0.991024), c(-1.103459, -1.143666)]),
    (-90.0, [c(-0.663673, -2.19306), c(-3.156795, -0.715934), c(0.300062, -0.813453), c(-0.870487, -1.143898)]),
    (-60.0, [c(-0.274663, -1.788529), c(-2.467629, -0.84606), c(0.404437, -0.667806), c(-0.662085, -1.168536)]),
    (-30.0, [c(-0.681282, -0.301383), c(-0.818196, 0.676878), c(-0.164469, -0.29698), c(-0.558611, -0.204708)]),
    (0.0, [c(0.545884, -1.323677), c(-1.18623, -1.509936), c(0.408437, -0.359625), c(-0.225902, -0.964311)]),
    (30.0, [c(0.408227, -1.586772), c(-1.488331, -1.60561), c(0.309787, -0.389389), c(-0.275352, -0.900164)]),
    (60.0, [c(-0.003182, -1.817595), c(-1.943793, -1.358269), c(0.123016, -0.456143), c(-0.43049, -0.748611)]),
    (90.0, [c(-0.66146, -1.978675), c(-2.495672, -0.750962), c(-0.144464, -0.566252), c(-0.699431, -0.512259)]),
    (120.0, [c(-2.205524, -3.604928), c(-5.480737, -0.038348), c(-0.329716, -1.361056), c(-1.765303, -0.830557)]),
    (150.0, [c(-1.401053, -3.763723), c(-5.119464, -1.092627), c(-0.045312, -1.270043), c(-1.464906, -1.084132)]),
];
const KERNEL: [(f64, C); 4] = [
    (-0.50, c(-0.17167083, 0.13272623)),
    (-0.10, c(-1.23366806, 0.3117811)),
    (0.10, c(1.58756465, 0.276273)),
    (0.50, c(0.48380367, -0.03779271)),
];

const THEODORSEN: [(f64, f64, f64); 14] = [
    (0.01, 0.982422, -0.045652),
    (0.05, 0.909009, -0.130644),
    (0.1, 0.831924, -0.172302),
    (0.2, 0.727580, -0.188624),
    (0.25, 0.692553, -0.185248),
    (0.3, 0.664971, -0.179319),
    (0.4, 0.624976, -0.164984),
    (0.5, 0.597936, -0.150710),
    (0.6, 0.578802, -0.137785),
    (0.8, 0.554147, -0.116502),
    (1.0, 0.539435, -0.100273),
    (1.5, 0.521013, -0.073564),
    (2.0, 0.512955, -0.057691),
    (5.0, 0.502397, -0.024599),
];

#[test]
fn t1_theodorsen_table() {
    let mut worst = 0.0f64;
    for &(k, f, g) in &THEODORSEN {
        let e = (theodorsen(k) - c(f, g)).norm();
        worst = worst.max(e);
        assert!(e < 1e-6, "k={k}: {} vs {f} {g}", theodorsen(k));
        let t = theodorsen(k);
        assert!((t.re - f).abs() <= 5.02e-7 && (t.im - g).abs() <= 5.02e-7, "k={k}: not the table's rounding {t}");
    }
    // limits
    assert!((theodorsen(1e-8) - c(1.0, 0.0)).norm() < 1e-6);
    assert!((theodorsen(200.0) - c(0.5, 0.0)).norm() < 1e-2);
    eprintln!("T1 max |C - table| = {worst:.2e}");
}

#[test]
fn t2_isolated_incompressible_closed_form_and_collocation() {
    // closed form of §7 against the printed table (6 decimals)
    let mut worst_tab = 0.0f64;
    for (k, row) in &ISO_INC {
        let e = max_err(&arr(&isolated_incompressible(*k)), row);
        assert!(rounds_to_table(&arr(&isolated_incompressible(*k)), row), "k={k}");
        worst_tab = worst_tab.max(e);
        assert!(e < 1e-6, "k={k}: closed form vs table {e}");
    }
    // collocation with the exact M = 0 isolated kernel against the closed form
    let mut worst = 0.0f64;
    // N ≥ 10 for k ≤ 1 (the range the note states); at k = 2 (λ = 4) N = 10 is still
    // resolution-limited (1.3e-9, spectral decay: 3.6e-6 at N = 8, 2e-13 at N = 12), so N ≥ 12 there.
    for &n in &[10usize, 12, 16, 24] {
        for &k in &[0.05, 0.1, 0.25, 0.5, 1.0, 2.0] {
            if k > 1.0 && n < 12 {
                continue;
            }
            let a = isolated_collocation(0.0, k, n).unwrap();
            let e = max_err(&arr(&a), &arr(&isolated_incompressible(k)));
            worst = worst.max(e);
            assert!(e < 1e-10, "N={n} k={k}: collocation vs Theodorsen {e}");
        }
    }
    eprintln!("T2 closed form vs table {worst_tab:.2e}; collocation (N=10..16) vs closed form {worst:.2e}");
}

#[test]
fn c_prime_is_theodorsen_for_isolated_incompressible() {
    let mut worst = 0.0f64;
    for &k in &[0.01, 0.1, 0.3, 1.0, 3.0] {
        let p = CascadeParams { mach: 0.0, reduced_frequency: k, isolated: true, ..Default::default() };
        let r = cascade_coefficients(&p).unwrap();
        worst = worst.max((r.c_prime - theodorsen(k)).norm());
        // and through the collocation path
        let a = isolated_collocation(0.0, k, 12).unwrap();
        let cp = -a.l_h / (2.0 * std::f64::consts::PI * C::i() * k) - C::i() * k / 2.0;
        assert!((cp - theodorsen(k)).norm() < 1e-10, "k={k}");
    }
    assert!(worst < 1e-12, "{worst}");
    let curve = c_prime_curve(0.0, &[0.1, 0.5]).unwrap();
    assert!((curve[0] - theodorsen(0.1)).norm() < 1e-12 && (curve[1] - theodorsen(0.5)).norm() < 1e-12);
}

#[test]
fn t3_kernel_values() {
    let p = CascadeParams {
        mach: 0.5,
        reduced_frequency: 0.5,
        interblade_phase: 60f64.to_radians(),
        stagger: 30f64.to_radians(),
        spacing: 1.0,
        isolated: false,
        points: 12,
    };
    let mut worst = 0.0f64;
    for (d, kv) in &KERNEL {
        let v = kernel(&p, *d).unwrap();
        let e = (v - kv).norm();
        worst = worst.max(e);
        assert!(e < 1e-7, "Δ={d}: {v} vs {kv}");
        // printed to 8 decimals
        assert!((v.re - kv.re).abs() <= 5.1e-9 && (v.im - kv.im).abs() <= 5.1e-9, "Δ={d}: not the table's rounding {v}");
    }
    eprintln!("T3 max kernel error {worst:.2e}");
}

#[test]
#[allow(clippy::approx_constant)] // β₀ = π/3 as printed in the table
fn t3_mode_data() {
    // §9.5 mode table (s/c = 1, ξ = 30°, M = 0.5, k = 0.5, σ = 60°)
    let f = Flow::new(0.5, 0.5, 30f64.to_radians(), 1.0, 60f64.to_radians());
    assert!((f.wake_v() - 0.35567347).abs() < 1e-8);
    let rows: [(i64, f64, f64, C, C, C, C); 3] = [
        (0, 1.047198, 0.310668, c(0.875198, -0.594094), c(0.875198, 0.594094), c(-0.261969, 0.097751), c(0.261969, 0.097751)),
        (1, -5.235988, 21.620673, c(-2.991377, -4.956121), c(-2.991377, 4.956121), c(-0.381023, 0.383171), c(0.381023, 0.383171)),
        (-1, 7.330383, 38.218289, c(4.741774, -6.589355), c(4.741774, 6.589355), c(-0.392727, -0.192612), c(0.392727, -0.192612)),
    ];
    for (r, beta, e, ku, kd, au, ad) in rows {
        let b = f.beta_r(r);
        assert!((b - beta).abs() < 1e-6);
        assert!((f.e_of(b) - e).abs() < 1e-6);
        let w = f.waves_real(b);
        for (x, y) in [(w.kappa_u, ku), (w.kappa_d, kd), (w.a_u, au), (w.a_d, ad)] {
            assert!((x - y).norm() < 1e-6, "r={r}: {x} vs {y}");
        }
    }
}

#[test]
fn t4_incompressible_cascade() {
    let mut worst = 0.0f64;
    for (sig, row) in &INC_CASCADE {
        let r = cascade(0.0, 0.5, 0.0, 1.0, *sig, 16);
        let e = max_err(&arr(&r.coefficients), row);
        worst = worst.max(e);
        assert!(e < 1e-6, "σ={sig}: err {e} {:?}", r.coefficients);
        assert!(rounds_to_table(&arr(&r.coefficients), row), "σ={sig}: not the table's rounding {:?}", r.coefficients);
    }
    eprintln!("T4 max error {worst:.2e}");
}

#[test]
fn t5_compressible_cascade() {
    let mut worst = 0.0f64;
    for (sig, row) in &COMP_CASCADE {
        let r = cascade(0.7, 0.5, 45.0, 1.0, *sig, 16);
        let e = max_err(&arr(&r.coefficients), row);
        worst = worst.max(e);
        assert!(e < 1e-6, "σ={sig}: err {e} {:?}", r.coefficients);
        assert!(rounds_to_table(&arr(&r.coefficients), row), "σ={sig}: not the table's rounding {:?}", r.coefficients);
    }
    eprintln!("T5 max error {worst:.2e}");
}

#[test]
#[allow(clippy::type_complexity)]
fn t5b_nastran_comparison_cases_smith_column() {
    // §9.7 "Smith (N = 16)" column, printed to 4 decimals
    let cases: [((f64, f64, f64, f64, f64), [C; 4]); 4] = [
        ((0.5, 0.5, 1.0, 30.0, 60.0), [c(-0.1171, -2.3837), c(-2.6729, -1.6287), c(0.1720, -0.6379), c(-0.5836, -0.8659)]),
        ((0.3, 0.25, 1.0, 0.0, 90.0), [c(-0.2686, -1.3760), c(-3.0063, -0.4766), c(-0.0143, -0.3623), c(-0.7564, -0.3421)]),
        ((0.7, 0.5, 1.0, 45.0, -90.0), [c(-0.6637, -2.1931), c(-3.1568, -0.7159), c(0.3001, -0.8135), c(-0.8705, -1.1439)]),
        ((0.0, 0.5, 0.8, 20.0, 120.0), [c(0.0350, -2.8236), c(-2.9567, -2.0823), c(0.1681, -0.7763), c(-0.7117, -0.9307)]),
    ];
    for ((m, k, s, xi, sig), row) in cases {
        let r = cascade(m, k, xi, s, sig, 16);
        let e = max_err(&arr(&r.coefficients), &row);
        assert!(e < 1.0e-4, "case {m} {k} {s} {xi} {sig}: {e} {:?}", r.coefficients);
    }
}

#[test]
fn t6_steady_prandtl_glauert() {
    let k = 1e-10; // steady limit; the residual is O(k) (9.5e-9 at k = 1e-9)
    let mut worst = 0.0f64;
    for &(m, xi_deg, s, sig_deg) in
        &[(0.5f64, 30.0f64, 1.0, 60.0), (0.8, 60.0, 1.0, 120.0), (0.7, -20.0, 0.8, -90.0), (0.3, 0.0, 1.5, 180.0)]
    {
        let xi = xi_deg.to_radians();
        let b = (1.0 - m * m).sqrt();
        let bc = (1.0 - m * m * xi.cos().powi(2)).sqrt();
        let comp = cascade(m, k, xi_deg, s, sig_deg, 16).coefficients;
        let xi_pg = (xi.tan() / b).atan();
        let inc = cascade(0.0, k, xi_pg.to_degrees(), s * bc, sig_deg, 16).coefficients;
        for (x, y) in [(comp.l_delta, inc.l_delta / b), (comp.m_delta, inc.m_delta / b)] {
            let e = (x - y).norm();
            worst = worst.max(e);
            assert!(e < 1e-8, "M={m} ξ={xi_deg}: {x} vs {y}");
        }
    }
    eprintln!("T6 max PG error {worst:.2e}");
}

#[test]
fn t7_symmetries() {
    let mut worst = 0.0f64;
    for &(m, k, s) in &[(0.0, 0.5, 1.0), (0.7, 0.5, 1.0), (0.5, 1.0, 0.75)] {
        for &sig in &[30.0, 77.0, 135.0, 170.0] {
            let a = cascade(m, k, 0.0, s, sig, 12).coefficients;
            let b = cascade(m, k, 0.0, s, 360.0 - sig, 12).coefficients;
            let e = max_err(&arr(&a), &arr(&b));
            worst = worst.max(e);
            assert!(e < 1e-10, "unstaggered σ={sig}: {e}");
            for &xi in &[25.0, -40.0] {
                let a = cascade(m, k, xi, s, sig, 12).coefficients;
                let b = cascade(m, k, -xi, s, -sig, 12).coefficients;
                let e = max_err(&arr(&a), &arr(&b));
                worst = worst.max(e);
                assert!(e < 1e-10, "mirror ξ={xi} σ={sig}: {e}");
            }
        }
    }
    eprintln!("T7 max symmetry defect {worst:.2e}");
}

#[test]
fn t8_resonance_phases_and_cut_on() {
    let cases =
        [(1.0, 45.0f64, 0.7, 0.5, -29.407, 107.257), (1.0, 60.0, 0.8, 0.2, -11.393, 81.963), (1.0, 30.0, 0.5, 0.5, -24.881, 43.980)];
    for (s, xi, m, k, lo, hi) in cases {
        let ph: Vec<f64> = resonance_phases(m, k, xi.to_radians(), s).iter().map(|x| x.to_degrees()).collect();
        assert_eq!(ph.len(), 2);
        assert!((ph[0] - lo).abs() < 1e-3 && (ph[1] - hi).abs() < 1e-3, "{ph:?} vs {lo} {hi}");
        // cut-on counting: r = 0 propagates strictly inside (lo, hi), nothing outside
        let inside = cascade(m, k, xi, s, 0.5 * (lo + hi), 8);
        assert_eq!(inside.resonance.cut_on_modes, vec![0]);
        assert!(!inside.resonance.near_resonance);
        let outside = cascade(m, k, xi, s, lo - 5.0, 8);
        assert!(outside.resonance.cut_on_modes.is_empty());
        let r = cascade(m, k, xi, s, 0.0, 8);
        assert!((r.resonance.phases_deg[0] - lo).abs() < 1e-3);
    }
    // several modes cut on for a wide-gap cascade: count equals the number of r with
    // σ − 2πr inside (σ₋, σ₊), from the formula of §5
    let (m, k, xi, s) = (0.8, 1.5, 40.0f64, 3.0);
    let lam = 2.0 * k;
    let b2 = 1.0 - m * m;
    let bc = (1.0 - (m * xi.to_radians().cos()).powi(2)).sqrt();
    let sn = xi.to_radians().sin();
    let (slo, shi) = (lam * s * m * (m * sn - bc) / b2, lam * s * m * (m * sn + bc) / b2);
    for &sig in &[-170.0f64, -45.0, 10.0, 100.0] {
        let r = cascade(m, k, xi, s, sig, 8);
        let sr = sig.to_radians();
        let expected: Vec<i64> = (-20..=20)
            .filter(|&rr| {
                let x = sr - 2.0 * std::f64::consts::PI * rr as f64;
                x > slo && x < shi
            })
            .collect();
        assert!(expected.len() >= 2, "test case should have several cut-on modes");
        assert_eq!(r.resonance.cut_on_modes, expected, "σ={sig}");
    }
    // M = 0: no acoustic resonance
    assert!(resonance_phases(0.0, 0.5, 0.3, 1.0).is_empty());
}

#[test]
fn t8_at_resonance_finite_and_flagged() {
    let (m, k, xi, s) = (0.7, 0.5, 45f64.to_radians(), 1.0);
    for ph in resonance_phases(m, k, xi, s) {
        let p = CascadeParams { mach: m, reduced_frequency: k, interblade_phase: ph, stagger: xi, spacing: s, isolated: false, points: 12 };
        let r = cascade_coefficients(&p).unwrap();
        assert!(r.resonance.near_resonance);
        for z in arr(&r.coefficients) {
            assert!(z.re.is_finite() && z.im.is_finite());
        }
        // the limit is approached from both sides (square-root cusp): 1e-6 rad away on each side
        for side in [-1.0, 1.0] {
            let q = CascadeParams { interblade_phase: ph + side * 1e-6, ..p.clone() };
            let rq = cascade_coefficients(&q).unwrap();
            assert!(!rq.resonance.near_resonance);
            let e = max_err(&arr(&rq.coefficients), &arr(&r.coefficients));
            assert!(e < 0.05, "side {side}: {e}");
        }
    }
    // the returned value is the limit: on each side f(σ_res ± ε) − f₀ ∝ √ε (square-root cusp),
    // so quadrupling ε doubles the distance; a wrong f₀ would break the ratio
    for (m, k, xi, s) in [(0.7, 0.5, 45f64.to_radians(), 1.0), (0.5, 0.5, 30f64.to_radians(), 1.0), (0.8, 0.2, 60f64.to_radians(), 1.0)] {
        for ph in resonance_phases(m, k, xi, s) {
            let base =
                CascadeParams { mach: m, reduced_frequency: k, interblade_phase: ph, stagger: xi, spacing: s, isolated: false, points: 12 };
            let f0 = cascade_coefficients(&base).unwrap();
            assert!(f0.resonance.near_resonance);
            for side in [-1.0, 1.0] {
                let at = |eps: f64| {
                    let q = CascadeParams { interblade_phase: ph + side * eps, ..base.clone() };
                    (cascade_coefficients(&q).unwrap().coefficients.l_delta - f0.coefficients.l_delta).norm()
                };
                let (d1, d4) = (at(1e-6), at(4e-6));
                let ratio = d4 / d1;
                assert!((ratio - 2.0).abs() < 0.1, "M={m} σ_res={} side {side}: ratio {ratio} ({d1}, {d4})", ph.to_degrees());
            }
        }
    }
    // the note's example: L_δ just below/above σ₋ = −29.407°
    let lo = resonance_phases(m, k, xi, s)[0].to_degrees();
    let below = cascade(m, k, 45.0, s, lo - 0.001, 16).coefficients.l_delta;
    let above = cascade(m, k, 45.0, s, lo + 0.001, 16).coefficients.l_delta;
    assert!((below - c(-0.0617, 0.0428)).norm() < 2e-4, "{below}");
    assert!((above - c(-0.0761, -0.0049)).norm() < 2e-4, "{above}");
}

#[test]
fn t9_possio_table() {
    let mut worst = 0.0f64;
    for (m, k, row) in &POSSIO {
        for &n in &[12usize, 16] {
            let p = CascadeParams { mach: *m, reduced_frequency: *k, isolated: true, points: n, ..Default::default() };
            let r = cascade_coefficients(&p).unwrap();
            let e = max_err(&arr(&r.coefficients), row);
            worst = worst.max(e);
            assert!(e < 1e-6, "M={m} k={k} N={n}: {e} {:?}", r.coefficients);
            assert!(rounds_to_table(&arr(&r.coefficients), row), "M={m} k={k}: not the table's rounding {:?}", r.coefficients);
        }
    }
    // small M approaches Theodorsen (O(M²))
    let p = CascadeParams { mach: 0.01, reduced_frequency: 0.5, isolated: true, ..Default::default() };
    let e = max_err(&arr(&cascade_coefficients(&p).unwrap().coefficients), &arr(&isolated_incompressible(0.5)));
    assert!(e < 1e-3, "M=0.01 vs Theodorsen {e}");
    // steady limit L_δ → −π/B
    let p = CascadeParams { mach: 0.5, reduced_frequency: 1e-4, isolated: true, ..Default::default() };
    let ld = cascade_coefficients(&p).unwrap().coefficients.l_delta;
    assert!((ld.re - (-3.6268)).abs() < 1e-3, "{ld}");
    // §9.3 qualitative: single-DOF pitch about the LE is aerodynamically unstable (Im M_δ > 0) at
    // M = 0.7, k = 0.05 and M = 0.8, k = 0.1, stable at M = 0 for k ≥ 0.05
    for &(m, k) in &[(0.7, 0.05), (0.8, 0.1)] {
        let p = CascadeParams { mach: m, reduced_frequency: k, isolated: true, points: 16, ..Default::default() };
        let md = cascade_coefficients(&p).unwrap().coefficients.m_delta;
        assert!(md.im > 0.0, "M={m} k={k}: M_δ = {md}");
    }
    for &k in &[0.05, 0.1, 0.5, 1.0] {
        assert!(isolated_incompressible(k).m_delta.im < 0.0);
    }
    eprintln!("T9 max Possio error {worst:.2e}");
}

#[test]
fn t10_plunge_always_damped() {
    for (_, row) in INC_CASCADE.iter().chain(COMP_CASCADE.iter()) {
        assert!(row[0].im < 0.0);
    }
    for (sig, _) in &COMP_CASCADE {
        assert!(cascade(0.7, 0.5, 45.0, 1.0, *sig, 12).coefficients.l_h.im < 0.0, "σ={sig}");
    }
    for (sig, _) in &INC_CASCADE {
        assert!(cascade(0.0, 0.5, 0.0, 1.0, *sig, 12).coefficients.l_h.im < 0.0, "σ={sig}");
    }
    for (m, k, _) in &POSSIO {
        let p = CascadeParams { mach: *m, reduced_frequency: *k, isolated: true, ..Default::default() };
        assert!(cascade_coefficients(&p).unwrap().coefficients.l_h.im < 0.0);
    }
    for (k, _) in &ISO_INC {
        assert!(isolated_incompressible(*k).l_h.im < 0.0);
    }
}

#[test]
fn t11_n_convergence() {
    let mut worst = 0.0f64;
    let cases = [(0.0, 0.5, 0.0, 1.0, 90.0), (0.7, 0.5, 45.0, 1.0, -90.0), (0.5, 0.5, 30.0, 1.0, 60.0), (0.8, 1.0, 20.0, 0.8, 150.0)];
    for (m, k, xi, s, sig) in cases {
        let a = cascade(m, k, xi, s, sig, 8).coefficients;
        let b = cascade(m, k, xi, s, sig, 16).coefficients;
        let e = max_err(&arr(&a), &arr(&b));
        worst = worst.max(e);
        assert!(e < 1e-5, "case {m} {k} {xi} {s} {sig}: N8 vs N16 {e}");
    }
    for &(m, k) in &[(0.5, 0.5), (0.7, 1.0)] {
        let a = isolated_collocation(m, k, 8).unwrap();
        let b = isolated_collocation(m, k, 16).unwrap();
        let e = max_err(&arr(&a), &arr(&b));
        worst = worst.max(e);
        assert!(e < 1e-5, "isolated M={m} k={k}: {e}");
    }
    // N = 12 vs 16 (the note's tables: ≤ 3e-10 cascade, ≤ 3e-15 isolated)
    let mut worst12 = 0.0f64;
    for (m, k, xi, s, sig) in cases {
        let a = cascade(m, k, xi, s, sig, 12).coefficients;
        let b = cascade(m, k, xi, s, sig, 16).coefficients;
        let e12 = max_err(&arr(&a), &arr(&b));
        eprintln!("N12 vs N16: {e12:.2e}");
        worst12 = worst12.max(e12);
    }
    for (m, k, _) in &POSSIO {
        let a = isolated_collocation(*m, *k, 12).unwrap();
        let b = isolated_collocation(*m, *k, 16).unwrap();
        let e12 = max_err(&arr(&a), &arr(&b));
        eprintln!("N12 vs N16: {e12:.2e}");
        worst12 = worst12.max(e12);
    }
    assert!(worst12 < 1e-8, "N12 vs N16 {worst12}");
    eprintln!("T11 max N8-vs-N16 {worst:.2e}; N12-vs-N16 {worst12:.2e}");
}

#[test]
fn large_spacing_approaches_isolated_on_sigma_average() {
    // §9.3: the σ-average of the cascade coefficients approaches Possio as s/c grows (slowly)
    let n_sig = 36;
    let mut avg = C::new(0.0, 0.0);
    for j in 0..n_sig {
        let sig = -180.0 + 360.0 * (j as f64 + 0.5) / n_sig as f64;
        avg += cascade(0.0, 0.5, 0.0, 20.0, sig, 10).coefficients.l_delta;
    }
    avg /= n_sig as f64;
    let iso = isolated_incompressible(0.5).l_delta;
    assert!((avg - iso).norm() < 0.05 * iso.norm(), "{avg} vs {iso}");
}

#[test]
fn bad_inputs_name_the_field() {
    let ok =
        CascadeParams { mach: 0.5, reduced_frequency: 0.5, interblade_phase: 1.0, stagger: 0.5, spacing: 1.0, isolated: false, points: 12 };
    assert!(cascade_coefficients(&ok).is_ok());
    let cases: Vec<(CascadeParams, &str)> = vec![
        (CascadeParams { mach: f64::NAN, ..ok.clone() }, "mach"),
        (CascadeParams { mach: 1.0, ..ok.clone() }, "mach"),
        (CascadeParams { mach: 1.5, ..ok.clone() }, "mach"),
        (CascadeParams { mach: -0.1, ..ok.clone() }, "mach"),
        (CascadeParams { reduced_frequency: 0.0, ..ok.clone() }, "k"),
        (CascadeParams { reduced_frequency: -1.0, ..ok.clone() }, "k"),
        (CascadeParams { reduced_frequency: f64::NAN, ..ok.clone() }, "k"),
        (CascadeParams { reduced_frequency: f64::INFINITY, ..ok.clone() }, "k"),
        (CascadeParams { interblade_phase: f64::NAN, ..ok.clone() }, "sigma_deg"),
        (CascadeParams { interblade_phase: f64::INFINITY, ..ok.clone() }, "sigma_deg"),
        (CascadeParams { stagger: f64::NAN, ..ok.clone() }, "stagger_deg"),
        (CascadeParams { stagger: 1.6, ..ok.clone() }, "stagger_deg"),
        (CascadeParams { spacing: 0.0, ..ok.clone() }, "spacing"),
        (CascadeParams { spacing: -1.0, ..ok.clone() }, "spacing"),
        (CascadeParams { spacing: f64::NAN, ..ok.clone() }, "spacing"),
        (CascadeParams { points: 0, ..ok.clone() }, "points"),
        (CascadeParams { points: 1_000_000, ..ok.clone() }, "points"),
        (CascadeParams { isolated: true, mach: 1.0, ..ok.clone() }, "mach"),
        (CascadeParams { isolated: true, points: 0, ..ok.clone() }, "points"),
    ];
    for (p, field) in cases {
        let e = cascade_coefficients(&p).unwrap_err();
        assert_eq!(field_of(e), field, "{p:?}");
        assert!(cascade_report(&p).is_err());
    }
    assert!(c_prime_curve(0.5, &[0.1, -1.0]).is_err());
    assert!(kernel(&ok, 0.0).is_err());
    assert!(kernel(&ok, f64::NAN).is_err());
}

#[test]
fn report_json_shape() {
    let p = CascadeParams {
        mach: 0.7,
        reduced_frequency: 0.5,
        interblade_phase: 0.0,
        stagger: 45f64.to_radians(),
        spacing: 1.0,
        isolated: false,
        points: 12,
    };
    let v = cascade_report(&p).unwrap();
    let r = cascade_coefficients(&p).unwrap();
    assert_eq!(v["l_h"][0].as_f64().unwrap(), r.coefficients.l_h.re);
    assert_eq!(v["m_delta"][1].as_f64().unwrap(), r.coefficients.m_delta.im);
    assert_eq!(v["c_prime"][0].as_f64().unwrap(), r.c_prime.re);
    assert_eq!(v["resonance"]["cut_on_modes"][0].as_i64().unwrap(), 0);
    assert!(!v["resonance"]["near_resonance"].as_bool().unwrap());
    assert_eq!(v["resonance"]["phases_deg"].as_array().unwrap().len(), 2);
    let s = serde_json::to_value(r.coefficients).unwrap();
    assert_eq!(s["l_delta"][0].as_f64().unwrap(), r.coefficients.l_delta.re);
}

#[test]
fn never_nan_on_a_sweep() {
    for &m in &[0.0, 0.3, 0.6, 0.9, 0.99] {
        for &k in &[1e-6, 0.01, 0.3, 2.0, 10.0] {
            for &xi in &[-85.0f64, -30.0, 0.0, 60.0, 85.0] {
                for &s in &[0.05, 0.5, 2.0, 50.0] {
                    for &sig in &[-180.0, -1e-9, 0.0, 37.0, 180.0] {
                        let p = CascadeParams {
                            mach: m,
                            reduced_frequency: k,
                            interblade_phase: f64::to_radians(sig),
                            stagger: xi.to_radians(),
                            spacing: s,
                            isolated: false,
                            points: 6,
                        };
                        match cascade_coefficients(&p) {
                            Ok(r) => {
                                for z in arr(&r.coefficients).iter().chain([r.c_prime].iter()) {
                                    assert!(z.re.is_finite() && z.im.is_finite(), "{p:?}");
                                }
                            }
                            Err(Error::Input { field, .. }) => panic!("valid input rejected ({field}): {p:?}"),
                            Err(_) => {}
                        }
                    }
                }
            }
        }
        let p = CascadeParams { mach: m, reduced_frequency: 0.7, isolated: true, ..Default::default() };
        let r = cascade_coefficients(&p).unwrap();
        assert!(r.c_prime.re.is_finite() && r.c_prime.im.is_finite());
    }
}

#[test]
fn random_inputs_never_nan_or_panic() {
    // deterministic LCG over the whole accepted input box (and a little outside it)
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut u = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..120 {
        let p = CascadeParams {
            mach: u() * 1.02,
            reduced_frequency: 10f64.powf(-4.0 + 5.4 * u()),
            interblade_phase: (u() - 0.5) * 20.0,
            stagger: (u() - 0.5) * 3.2,
            spacing: 10f64.powf(-1.5 + 3.5 * u()),
            isolated: u() < 0.2,
            points: 2 + (u() * 20.0) as usize,
        };
        match cascade_coefficients(&p) {
            Ok(r) => {
                for z in arr(&r.coefficients).iter().chain([r.c_prime].iter()) {
                    assert!(z.re.is_finite() && z.im.is_finite(), "{p:?}");
                }
                for ph in &r.resonance.phases_deg {
                    assert!(ph.is_finite() && *ph > -180.0 && *ph <= 180.0);
                }
            }
            Err(Error::Input { field, .. }) => {
                // only genuinely out-of-range fields may be rejected
                let ok_field = match field.as_str() {
                    "mach" => p.mach > 0.99,
                    "k" => p.reduced_frequency > 20.0,
                    "stagger_deg" => !p.isolated && p.stagger.abs() > 85f64.to_radians(),
                    "spacing" => !p.isolated && !(0.05..=1000.0).contains(&p.spacing),
                    _ => false,
                };
                assert!(ok_field, "rejected {field} for {p:?}");
            }
            Err(_) => {}
        }
    }
}

/// Relative difference of two coefficient sets: max |a − b| over the four coefficients,
/// divided by the largest |b|.
fn rel_diff(a: &Coefficients, b: &Coefficients) -> f64 {
    let scale = arr(b).iter().map(|z| z.norm()).fold(0.0, f64::max);
    max_err(&arr(a), &arr(b)) / scale
}

#[test]
fn batch_and_context_equal_single_evaluations() {
    // the batch path (shared σ-independent work) against one-at-a-time calls made on a fresh
    // thread (empty per-thread caches), including σ at and within 1e-9 rad of a resonance phase
    // (where cascade_coefficients extrapolates) and a σ that is 2π-periodic
    let cases = [
        (0.7, 0.5, 45.0, 1.0, 12usize),
        (0.85, 2.0, 60.0, 2.0, 8),
        (0.3, 0.1, 40.0, 4.0, 8),
        (0.6, 4.0, 75.0, 1.5, 8),
        (0.0, 0.5, 0.0, 1.0, 8),
        (0.8, 1.0, -20.0, 0.8, 10),
    ];
    let mut checked = 0;
    let mut near = 0;
    for (m, k, xi, s, n) in cases {
        let xi = f64::to_radians(xi);
        let mut sigmas: Vec<f64> = [0.0, 45.0, 90.0, 180.0, 270.0, -135.0, 400.0].iter().map(|d: &f64| d.to_radians()).collect();
        for ph in resonance_phases(m, k, xi, s) {
            sigmas.extend([ph, ph + 5e-10, ph - 5e-10, ph + 1e-6]);
        }
        let base =
            CascadeParams { mach: m, reduced_frequency: k, interblade_phase: 0.0, stagger: xi, spacing: s, isolated: false, points: n };
        let batch = cascade_coefficients_phases(&base, &sigmas).unwrap();
        let ctx = CascadeContext::new(m, k, n).unwrap();
        let single: Vec<CascadeResult> = std::thread::scope(|sc| {
            sc.spawn(|| {
                sigmas.iter().map(|&sg| cascade_coefficients(&CascadeParams { interblade_phase: sg, ..base.clone() }).unwrap()).collect()
            })
            .join()
            .unwrap()
        });
        assert_eq!(batch.len(), sigmas.len());
        for ((b, a), &sg) in batch.iter().zip(&single).zip(&sigmas) {
            let c = ctx.coefficients(xi, s, sg).unwrap();
            for r in [b, &c] {
                let e = rel_diff(&r.coefficients, &a.coefficients);
                assert!(e <= 1e-12, "M={m} k={k} σ={sg}: batch/context vs single {e:.2e}");
                assert!((r.c_prime - a.c_prime).norm() <= 1e-12 * a.c_prime.norm(), "c′ at σ={sg}");
                assert_eq!(r.resonance, a.resonance, "resonance report at σ={sg}");
            }
            near += a.resonance.near_resonance as usize;
            checked += 1;
        }
    }
    assert!(near >= 10, "the near-resonance branch was exercised only {near} times");
    // isolated: σ is ignored, one evaluation for all
    let iso = CascadeParams { mach: 0.5, reduced_frequency: 0.5, isolated: true, points: 8, ..Default::default() };
    let r = cascade_coefficients_phases(&iso, &[0.0, 1.0]).unwrap();
    assert_eq!(r[0], cascade_coefficients(&iso).unwrap());
    assert_eq!(r[1], r[0]);
    // invalid inputs are rejected as in the single path
    assert_eq!(field_of(CascadeContext::new(1.2, 0.5, 8).err().unwrap()), "mach");
    assert_eq!(field_of(CascadeContext::new(0.5, 0.5, 8).unwrap().coefficients(0.0, 0.01, 0.0).expect_err("s/c = 0.01")), "spacing");
    assert_eq!(field_of(cascade_coefficients_phases(&CascadeParams { points: 1, ..iso }, &[0.0]).err().unwrap()), "points");
    // one context may be shared by threads
    fn send_sync<T: Send + Sync>(_: &T) {}
    send_sync(&ctx_shared());
    eprintln!("batch/context = single on {checked} sets ({near} near resonance)");
}

fn ctx_shared() -> CascadeContext {
    CascadeContext::new(0.5, 0.5, 8).unwrap()
}

#[test]
fn collocation_count_study_high_reduced_frequency() {
    // N = 6, 8, 10, 12 (and 16, as a check on the reference) against N = 24 for SR-3-like strips:
    // M_eff 0.3–0.85, stagger 40–75°, s/c 1–4, σ = 0, 45, 90, 180, 270°, k = 0.1 … 17.8.
    // Error of a set: max|c_N − c_24| over the four coefficients / max|c_24|. Debug builds run
    // k ≤ 2 only (the max-bounds below hold on any subset; the median bounds need the full grid).
    let full = !cfg!(debug_assertions);
    let machs = [0.3, 0.6, 0.85];
    let staggers = [40.0, 60.0, 75.0];
    let spacings = [1.0, 2.0, 4.0];
    let sigmas = [0.0, 45.0, 90.0, 180.0, 270.0];
    let ks: &[f64] = if full { &[0.1, 0.5, 1.0, 2.0, 4.0, 8.0, 12.0, 17.8] } else { &[0.1, 0.5, 1.0, 2.0] };
    let ns = [6usize, 8, 10, 12, 16];
    eprintln!(
        "collocation count study: max (median) over {} strips of max|c_N − c_24|/max|c_24|",
        machs.len() * staggers.len() * spacings.len() * sigmas.len()
    );
    eprintln!("{:>5} {:>19} {:>19} {:>19} {:>19} {:>19}", "k", "N=6", "N=8", "N=10", "N=12", "N=16");
    let mut table = vec![];
    for &k in ks {
        let mut errs = vec![vec![]; ns.len()];
        for &m in &machs {
            for &xi in &staggers {
                for &s in &spacings {
                    let sig_r: Vec<f64> = sigmas.iter().map(|d: &f64| d.to_radians()).collect();
                    let base = CascadeParams {
                        mach: m,
                        reduced_frequency: k,
                        interblade_phase: 0.0,
                        stagger: f64::to_radians(xi),
                        spacing: s,
                        isolated: false,
                        points: 24,
                    };
                    let reference = cascade_coefficients_phases(&base, &sig_r).unwrap();
                    for (e, &n) in errs.iter_mut().zip(&ns) {
                        let r = cascade_coefficients_phases(&CascadeParams { points: n, ..base.clone() }, &sig_r).unwrap();
                        for ((a, b), &sg) in r.iter().zip(&reference).zip(&sig_r) {
                            e.push((rel_diff(&a.coefficients, &b.coefficients), (m, xi, s, sg.to_degrees())));
                        }
                    }
                }
            }
        }
        let row: Vec<(f64, f64)> = errs
            .iter_mut()
            .map(|e| {
                e.sort_by(|a, b| a.0.total_cmp(&b.0));
                (e[e.len() - 1].0, e[e.len() / 2].0)
            })
            .collect();
        let w = errs[3][errs[3].len() - 1].1;
        eprintln!(
            "{k:>5} {}   (N=12 worst: M={} ξ={} s/c={} σ={}°)",
            row.iter().map(|(mx, md)| format!("{:>19}", format!("{mx:.1e} ({md:.1e})"))).collect::<Vec<_>>().join(" "),
            w.0,
            w.1,
            w.2,
            w.3
        );
        table.push((k, row));
    }
    // bounds verified on the full grid (observed values in brackets), columns N = 6, 8, 10, 12, 16
    for (k, row) in &table {
        let (mx, md): (Vec<f64>, Vec<f64>) = row.iter().cloned().unzip();
        if *k <= 1.0 {
            assert!(mx[3] < 5e-6, "k={k}: N=12 max {:.1e} (≤ 2.2e-6 observed)", mx[3]);
            assert!(mx[1] < 1e-2, "k={k}: N=8 max {:.1e} (≤ 4.7e-3 observed)", mx[1]);
            assert!(mx[4] < 1e-6, "k={k}: N=16 max {:.1e}", mx[4]);
        }
        if *k <= 2.0 {
            assert!(mx[3] < 2e-2, "k={k}: N=12 max {:.1e} (9.7e-3 observed at k = 2)", mx[3]);
            assert!(mx[1] < 1e-1, "k={k}: N=8 max {:.1e} (5.0e-2 observed at k = 2)", mx[1]);
        }
        if full && *k <= 2.0 {
            assert!(md[3] < 1e-8 && md[1] < 3e-4, "k={k}: medians N=12 {:.1e}, N=8 {:.1e}", md[3], md[1]);
        }
        if full && *k <= 4.0 {
            // typical strips still converge with N; the median error falls from N = 6 to 16
            assert!(md[3] < 2e-3, "k={k}: N=12 median {:.1e} (6.0e-4 observed at k = 4)", md[3]);
            assert!(md.windows(2).all(|w| w[1] < w[0]), "k={k}: medians not decreasing in N: {md:?}");
        }
    }
}

#[test]
fn one_collocation_default_for_flutter_and_teaching_panel() {
    // The flutter solution, the wing's settings and the cascade's own default use one N.
    use propflutter::coupling::strip::AeroSettings;
    assert_eq!(CascadeParams::default().points, COLLOCATION_POINTS);
    assert_eq!(AeroSettings::default().points, COLLOCATION_POINTS);
    let wing = propflutter::input::preset("goland").unwrap();
    assert_eq!(propflutter::flutter::aero_line::default_settings(&wing.to_problem().unwrap()).points, COLLOCATION_POINTS);
}
