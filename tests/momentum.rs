//! Glauert momentum theory with Prandtl's tip loss (src/aero/momentum.rs), each test against an
//! independent check with a stated tolerance.

use propflutter::aero::momentum::{solve, MomentumInput, MomentumStation, DEFAULT_LIFT_SLOPE};
use propflutter::input::momentum_input;
use propflutter::prelude::{preset, Error};
use std::f64::consts::PI;

fn one_station(blades: usize, radius: f64, chord: f64, beta_deg: f64, sweep_deg: f64, tip_loss: bool) -> MomentumInput {
    MomentumInput {
        blades,
        tip_radius: 0.311,
        stations: vec![MomentumStation { radius, chord, blade_angle: beta_deg.to_radians(), sweep: sweep_deg.to_radians() }],
        flight_speed: 200.0,
        omega: 800.0,
        air_density: 1.225,
        speed_of_sound: 340.3,
        lift_slope: DEFAULT_LIFT_SLOPE,
        tip_loss,
    }
}

fn rel(x: f64, y: f64) -> f64 {
    (x - y).abs() / y.abs()
}

/// Eq. (12) evaluated literally from a, b (independent of the solver's φ form).
fn prandtl_eq12(blades: usize, r: f64, tip: f64, lambda: f64, a: f64, b: f64) -> f64 {
    let g = (1.0 + (lambda * (1.0 - b) / (1.0 + a)).powi(2)).sqrt();
    (2.0 / PI) * ((0.5 * blades as f64 * (r / tip - 1.0) * g).exp()).acos()
}

/// Eq. (11) C_L evaluated literally from a, b.
fn c_l_eq11(inp: &MomentumInput, s: &MomentumStation, a: f64, b: f64) -> f64 {
    let v = inp.flight_speed;
    let lambda = s.radius * inp.omega / v;
    let w = v * ((1.0 + a).powi(2) + (lambda * (1.0 - b)).powi(2)).sqrt();
    let m0 = w / inp.speed_of_sound;
    let cl = s.sweep.cos();
    inp.lift_slope * cl / (1.0 - m0 * m0 * cl * cl).sqrt() * (s.blade_angle - ((1.0 + a) / (lambda * (1.0 - b))).atan())
}

fn sr3(mach: f64) -> MomentumInput {
    momentum_input(&preset("sr3").unwrap(), mach).unwrap()
}

fn field_of(e: Error) -> String {
    match e {
        Error::Input { field, .. } => field,
        e => panic!("expected an input error, got {e}"),
    }
}

// (1) Light loading: chord → 0 gives a, b → 0 and the blade-element C_L without induction.
#[test]
fn light_loading_limit() {
    for tip_loss in [false, true] {
        let inp = one_station(8, 0.2, 1e-7, 60.0, 20.0, tip_loss);
        let sol = solve(&inp).unwrap();
        let s = &sol.stations[0];
        let (v, rw) = (inp.flight_speed, 0.2 * inp.omega);
        let m0 = v.hypot(rw) / inp.speed_of_sound;
        let c = 20f64.to_radians().cos();
        let c_l0 = 2.0 * PI * c / (1.0 - m0 * m0 * c * c).sqrt() * (60f64.to_radians() - (v / rw).atan());
        let e_cl = rel(s.c_l, c_l0);
        // first-order induction from Eq. (11) with a = b = 0 on the right side
        let lambda = rw / v;
        let sigma = 8.0 * 1e-7 / (2.0 * PI * 0.2);
        let root = (1.0 + lambda * lambda).sqrt();
        let a1 = sigma * c_l0 * lambda * root / (4.0 * s.f);
        let b1 = sigma * c_l0 * root / (4.0 * s.f * lambda);
        let (e_a, e_b) = (rel(s.a, a1), rel(s.b, b1));
        eprintln!("light loading (tip_loss {tip_loss}): C_L rel err {e_cl:.2e}, a = {:.3e} (rel err vs 1st order {e_a:.2e}), b = {:.3e} ({e_b:.2e})", s.a, s.b);
        assert!(e_cl <= 1e-3, "C_L {} vs {c_l0}", s.c_l);
        assert!(s.a.abs() < 1e-5 && s.b.abs() < 1e-5);
        assert!(e_a <= 1e-3 && e_b <= 1e-3);
    }
    // Negative light loading, blade angle below the no-induction inflow angle and even below 0.
    for beta_deg in [30.0, -5.0] {
        let inp = one_station(8, 0.2, 1e-7, beta_deg, 0.0, true);
        let s = &solve(&inp).unwrap().stations[0];
        let (v, rw) = (inp.flight_speed, 0.2 * inp.omega);
        let m0 = v.hypot(rw) / inp.speed_of_sound;
        let c_l0 = 2.0 * PI / (1.0 - m0 * m0).sqrt() * (f64::to_radians(beta_deg) - (v / rw).atan());
        eprintln!("light negative loading, β = {beta_deg}°: C_L rel err {:.2e}, a = {:.3e}, b = {:.3e}", rel(s.c_l, c_l0), s.a, s.b);
        assert!(rel(s.c_l, c_l0) <= 1e-3);
        assert!(s.a < 0.0 && s.a > -1e-5 && s.b < 0.0 && s.b > -1e-5);
    }
}

// (2) Prandtl's factor: F → 1 for many blades at mid-span, F → 0 at the tip.
#[test]
fn prandtl_factor_limits() {
    // B = 1000 with the chord scaled to keep the solidity of an 8-bladed rotor with c = 0.1 m
    let inp = one_station(1000, 0.5 * 0.311, 0.1 * 8.0 / 1000.0, 60.0, 0.0, true);
    let s = &solve(&inp).unwrap().stations[0];
    eprintln!("B = 1000, r = R/2: 1 - F = {:.3e}", 1.0 - s.f);
    assert!((s.f - 1.0).abs() <= 1e-6);

    // Towards the tip: F from the solver equals Eq. (12) evaluated from a, b; F ~ sqrt(1 − r/R); F(R) = 0.
    let tip = 0.311;
    let mut previous = f64::INFINITY;
    let mut f_at = Vec::new();
    for eps in [1e-2, 1e-4, 1e-6, 1e-8] {
        let r = tip * (1.0 - eps);
        let inp = one_station(8, r, 0.06, 53.0, 45.0, true);
        let s = &solve(&inp).unwrap().stations[0];
        let f12 = prandtl_eq12(8, r, tip, r * inp.omega / inp.flight_speed, s.a, s.b);
        eprintln!("1 - r/R = {eps:.0e}: F = {:.6e}, Eq. 12 from a, b rel err {:.2e}", s.f, rel(s.f, f12));
        assert!(rel(s.f, f12) <= 1e-6);
        assert!(s.f < previous);
        previous = s.f;
        f_at.push(s.clone());
    }
    assert!(f_at[3].f < 1e-3);
    // small-f asymptote (2/π)acos(e^{-f}) ≈ (2/π)sqrt(2f): a factor 100 in 1 − r/R is a factor 10 in F
    let ratio = f_at[2].f / f_at[3].f;
    assert!((ratio - 10.0).abs() <= 1e-2 * 10.0, "ratio {ratio}");
    // At r = R exactly: F = 0, no load, and a, b the limit of the stations approaching the tip.
    let inp = one_station(8, tip, 0.06, 53.0, 45.0, true);
    let s = &solve(&inp).unwrap().stations[0];
    eprintln!("r = R: F = {}, a = {:.6} (vs {:.6} at 1-r/R = 1e-8), b = {:.6} (vs {:.6})", s.f, s.a, f_at[3].a, s.b, f_at[3].b);
    assert_eq!(s.f, 0.0);
    assert_eq!(s.lift_per_length, 0.0);
    assert!((s.a - f_at[3].a).abs() <= 1e-3 && (s.b - f_at[3].b).abs() <= 1e-3);
    assert!(s.a > 0.0 && s.b > 0.0);
}

// (3) Momentum balance: annulus momentum with the solved a, b, F equals the blade-element loads.
#[test]
fn momentum_balance() {
    let mut cases = vec![("SR-3 M 0.6", sr3(0.6)), ("SR-3 M 0.8", sr3(0.8))];
    let mut no_tip = sr3(0.8);
    no_tip.tip_loss = false;
    cases.push(("SR-3 M 0.8 no tip loss", no_tip));
    let mut negative = sr3(0.6);
    for s in &mut negative.stations {
        s.blade_angle -= 25f64.to_radians(); // below the no-induction inflow angle: negative loading
    }
    cases.push(("SR-3 M 0.6 pitch −25°", negative));
    for (name, inp) in &cases {
        let sol = solve(inp).unwrap();
        let (rho, v, om) = (inp.air_density, inp.flight_speed, inp.omega);
        let mut t_mom = 0.0;
        let mut q_mom = 0.0;
        let mut worst_eq11: f64 = 0.0;
        for (s, st) in sol.stations.iter().zip(&inp.stations) {
            let r = s.radius;
            t_mom += s.weight * 4.0 * PI * r * rho * v * v * (1.0 + s.a) * s.a * s.f;
            q_mom += s.weight * 4.0 * PI * r.powi(3) * rho * v * om * (1.0 + s.a) * s.b * s.f;
            // Eq. (11) as printed, both lines, from the reported a, b, F and a literal C_L
            let lambda = r * om / v;
            let sigma = inp.blades as f64 * st.chord / (2.0 * PI * r);
            let c_l = c_l_eq11(inp, st, s.a, s.b);
            let root = ((1.0 + s.a).powi(2) + (lambda * (1.0 - s.b)).powi(2)).sqrt();
            let rhs1 = sigma * c_l * lambda * (1.0 - s.b) * root;
            let rhs2 = sigma * c_l * root;
            let e1 = (4.0 * s.f * s.a * (1.0 + s.a) - rhs1).abs() / rhs1.abs().max(1e-300);
            let e2 = (4.0 * s.f * lambda * s.b - rhs2).abs() / rhs2.abs().max(1e-300);
            worst_eq11 = worst_eq11.max(e1).max(e2).max(rel(s.c_l, c_l));
            assert!((s.inflow_angle - ((1.0 + s.a) / (lambda * (1.0 - s.b))).atan()).abs() <= 1e-12);
            // local efficiency of a drag-free element: V dT / (Ω dQ) = (1 − b)/(1 + a)
            let eta = v * s.thrust_per_length / (om * r * s.tangential_force_per_length);
            assert!(rel(eta, (1.0 - s.b) / (1.0 + s.a)) <= 1e-12);
        }
        let (et, eq) = (rel(t_mom, sol.thrust), rel(q_mom, sol.torque));
        eprintln!(
            "{name}: T = {:.2} N, momentum rel err {et:.2e}; Q = {:.3} N m, rel err {eq:.2e}; worst Eq. 11 rel residual {worst_eq11:.2e}",
            sol.thrust, sol.torque
        );
        assert!(et <= 1e-6 && eq <= 1e-6);
        assert!(worst_eq11 <= 1e-9);
    }
}

/// Independent solver: damped Newton on the two lines of Eq. (11) in (a, b), finite-difference Jacobian.
fn newton_eq11(inp: &MomentumInput, st: &MomentumStation) -> Option<(f64, f64)> {
    let (v, om) = (inp.flight_speed, inp.omega);
    let r = st.radius;
    let lambda = r * om / v;
    let sigma = inp.blades as f64 * st.chord / (2.0 * PI * r);
    let res = |a: f64, b: f64| {
        let f = prandtl_eq12(inp.blades, r, inp.tip_radius, lambda, a, b);
        let c_l = c_l_eq11(inp, st, a, b);
        let root = ((1.0 + a).powi(2) + (lambda * (1.0 - b)).powi(2)).sqrt();
        (4.0 * f * a * (1.0 + a) - sigma * c_l * lambda * (1.0 - b) * root, 4.0 * f * lambda * b - sigma * c_l * root)
    };
    let (mut a, mut b) = (0.0, 0.0);
    for _ in 0..200 {
        let (r1, r2) = res(a, b);
        if r1.abs() + r2.abs() < 1e-14 {
            return Some((a, b));
        }
        let h = 1e-7;
        let (a1, a2) = res(a + h, b);
        let (b1, b2) = res(a, b + h);
        let (j11, j21, j12, j22) = ((a1 - r1) / h, (a2 - r2) / h, (b1 - r1) / h, (b2 - r2) / h);
        let det = j11 * j22 - j12 * j21;
        let da = -(j22 * r1 - j12 * r2) / det;
        let db = -(-j21 * r1 + j11 * r2) / det;
        let mut t = 1.0;
        while t > 1e-4 {
            let (n1, n2) = res(a + t * da, b + t * db);
            if (n1.abs() + n2.abs()).is_finite() && n1.abs() + n2.abs() < r1.abs() + r2.abs() {
                break;
            }
            t *= 0.5;
        }
        a += t * da;
        b += t * db;
    }
    None
}

// (4) SR-3 stand-in on its operating line at M = 0.6 and 0.8.
#[test]
fn sr3_operating_line() {
    for mach in [0.6, 0.8] {
        let inp = sr3(mach);
        let sol = solve(&inp).unwrap();
        assert_eq!(sol.stations.len(), 15);
        let mut worst_newton: f64 = 0.0;
        for (s, st) in sol.stations.iter().zip(&inp.stations) {
            for x in [
                s.a,
                s.b,
                s.f,
                s.c_l,
                s.inflow_angle,
                s.relative_speed,
                s.helical_mach,
                s.lift_per_length,
                s.thrust_per_length,
                s.tangential_force_per_length,
            ] {
                assert!(x.is_finite());
            }
            assert!(s.a > 0.0 && s.b > 0.0 && s.b < 1.0, "r = {}: a = {}, b = {}", s.radius, s.a, s.b);
            assert!(s.f > 0.0 && s.f <= 1.0);
            assert!(s.helical_mach * st.sweep.cos() < 1.0);
            // the converged relative speed is below the undisturbed one (induced velocity ⟂ W)
            assert!(s.relative_speed <= inp.flight_speed.hypot(s.radius * inp.omega));
            let (a, b) = newton_eq11(&inp, st).expect("independent Newton solve of Eq. 11 converges");
            worst_newton = worst_newton.max((a - s.a).abs()).max((b - s.b).abs());
        }
        let eta = sol.thrust * inp.flight_speed / sol.power;
        let (amin, amax) = minmax(sol.stations.iter().map(|s| s.a));
        let (bmin, bmax) = minmax(sol.stations.iter().map(|s| s.b));
        let (fmin, fmax) = minmax(sol.stations.iter().map(|s| s.f));
        let (mmin, mmax) = minmax(sol.stations.iter().map(|s| s.helical_mach));
        let iters = sol.stations.iter().map(|s| s.iterations).max().unwrap();
        let (cmin, cmax) = minmax(sol.stations.iter().map(|s| s.c_l));
        let n = inp.omega / (2.0 * PI);
        let d = 2.0 * inp.tip_radius;
        let c_t = sol.thrust / (inp.air_density * n * n * d.powi(4));
        let c_p = sol.power / (inp.air_density * n.powi(3) * d.powi(5));
        eprintln!("SR-3 M = {mach}: C_L {cmin:.3}…{cmax:.3}, C_T = {c_t:.4}, C_P = {c_p:.4}");
        eprintln!(
            "SR-3 M = {mach}: V = {:.1} m/s, Ω = {:.1} rad/s; T = {:.1} N, Q = {:.2} N m, P = {:.1} kW, η = {eta:.4}; \
             a {amin:.4}…{amax:.4}, b {bmin:.4}…{bmax:.4}, F {fmin:.4}…{fmax:.4}, M0 {mmin:.3}…{mmax:.3}; \
             max iterations {iters}; |Δa|,|Δb| vs Newton ≤ {worst_newton:.2e}",
            inp.flight_speed,
            inp.omega,
            sol.thrust,
            sol.torque,
            sol.power / 1e3
        );
        assert!(sol.thrust > 0.0 && sol.power > 0.0);
        // drag-free momentum theory: 0 < η < 1 (induced losses only)
        assert!(eta > 0.0 && eta < 1.0);
        assert!(worst_newton <= 1e-8);
    }
}

fn minmax(it: impl Iterator<Item = f64>) -> (f64, f64) {
    it.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)))
}

// (5) Bad inputs name the field.
#[test]
fn bad_inputs_name_the_field() {
    let good = sr3(0.6);
    let check = |mutate: &dyn Fn(&mut MomentumInput), field: &str| {
        let mut inp = good.clone();
        mutate(&mut inp);
        assert_eq!(field_of(solve(&inp).unwrap_err()), field);
    };
    check(&|i| i.blades = 0, "blades");
    check(&|i| i.stations[1].chord = f64::NAN, "stations[1].chord");
    check(&|i| i.stations[1].chord = -0.1, "stations[1].chord");
    check(&|i| i.stations[4].radius = i.stations[3].radius, "stations[4].radius");
    check(&|i| i.stations[2].blade_angle = f64::NAN, "stations[2].blade_angle");
    check(&|i| i.stations[2].sweep = f64::INFINITY, "stations[2].sweep");
    check(&|i| i.flight_speed = f64::NAN, "flight_speed");
    check(&|i| i.omega = -1.0, "omega");
    check(&|i| i.air_density = 0.0, "air_density");
    check(&|i| i.speed_of_sound = f64::NAN, "speed_of_sound");
    check(&|i| i.lift_slope = 0.0, "lift_slope");
    check(&|i| i.stations.clear(), "stations");
    // helical effective Mach ≥ 1: sqrt(1 − M0² cos²Λ) imaginary
    check(&|i| i.omega *= 3.0, "flight_speed");
    check(&|i| i.flight_speed = 1.05 * i.speed_of_sound, "flight_speed");
    let sr3_case = preset("sr3").unwrap();
    assert_eq!(field_of(momentum_input(&sr3_case, 0.99).unwrap_err()), "mach");
    assert_eq!(field_of(momentum_input(&sr3_case, 1.0).unwrap_err()), "mach");
    assert_eq!(field_of(momentum_input(&sr3_case, f64::NAN).unwrap_err()), "mach");
    assert_eq!(field_of(momentum_input(&preset("goland").unwrap(), 0.5).unwrap_err()), "operating.kind");
    let mut c = sr3_case.clone();
    c.blade.stations[3].chord = -1.0;
    assert_eq!(field_of(momentum_input(&c, 0.6).unwrap_err()), "blade.stations[3].chord");
}

// Reverse-flow states (blade angle ≤ 0) are outside momentum theory: a not-converged error, not a panic.
#[test]
fn reverse_flow_is_reported() {
    let inp = one_station(8, 0.2, 0.1, -30.0, 0.0, true);
    match solve(&inp) {
        Err(Error::NotConverged { solver, message }) => {
            assert_eq!(solver, "momentum theory");
            assert!(message.contains("station r = 0.2 m"), "{message}");
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}
