//! Bending–torsion coupling (static oracle, docs/method/beam-model.md §4.4), the propeller-moment torsion
//! coefficient (§4.7), matrix identities (M, K symmetric, M positive definite, G skew), and the
//! SR-3 stand-in's response to fibre sweep (paper Fig. 5).

use nalgebra::DVector;
use propflutter::prelude::{preset, Case};
use propflutter::section::DirectSection;
use propflutter::structure::assembly::{dof_kind, DofKind};
use propflutter::structure::{linearise, natural_modes, solve_equilibrium, BladeModel, NewtonSettings};
use propflutter::studies;

fn direct_beam(elements: usize, section: DirectSection, pitch_deg: f64) -> Case {
    let mut c = preset("uniform-beam").unwrap();
    c.analysis.elements = elements;
    c.blade.stations[0].section = Some(section.clone());
    c.blade.stations[1].section = Some(section);
    if let propflutter::input::Operating::Propeller { pitch_075_deg, .. } = &mut c.operating {
        *pitch_075_deg = pitch_deg;
    }
    c
}

fn base_section() -> DirectSection {
    preset("uniform-beam").unwrap().blade.stations[0].section.clone().unwrap()
}

#[test]
fn static_bending_torsion_coupling_oracle() {
    // [M; T] = [[EI, K], [K, GJ]] [w″; φ′], tip force P, no torque:
    // w_tip = PL³/(3(EI − K²/GJ)), φ_tip = −(K/GJ) PL²/(2(EI − K²/GJ)).
    let (ei, gj, k) = (2.0, 0.8, 0.6);
    let mut s = base_section();
    s.ei_flap = ei;
    s.gj = gj;
    s.k_flap_twist = k;
    s.ei_lag = Some(50.0);
    let case = direct_beam(10, s, 0.0);
    let model = BladeModel::from_case(&case, 0.0).unwrap();
    let n = model.ndof();
    let p = 1e-6; // small: the oracle is linear
    let tip_w = (0..n).rev().find(|&i| dof_kind(i) == DofKind::Flap).unwrap();
    let tip_phi = (0..n).rev().find(|&i| dof_kind(i) == DofKind::Twist && i % 8 == 6).unwrap();
    let mut f = DVector::zeros(n);
    f[tip_w] = p;
    let eq = solve_equilibrium(&model, 0.0, Some(&f), &NewtonSettings::default()).unwrap();
    let eff = ei - k * k / gj;
    let (w_ref, phi_ref) = (p / (3.0 * eff), -(k / gj) * p / (2.0 * eff));
    let (w, phi) = (eq.q[tip_w], eq.q[tip_phi]);
    eprintln!("coupling oracle: w_tip error {:.2e}, φ_tip error {:.2e}", (w / w_ref - 1.0).abs(), (phi / phi_ref - 1.0).abs());
    assert!((w / w_ref - 1.0).abs() < 1e-6, "w_tip {w} vs {w_ref}");
    assert!((phi / phi_ref - 1.0).abs() < 1e-6, "φ_tip {phi} vs {phi_ref}");
}

#[test]
fn propeller_moment_torsion_coefficient() {
    // ω_T² = ω_T0² + Ω² (I_ζ − I_η)/(I_ζ + I_η) cos 2β for a uniform blade without trapeze term.
    for (pitch, i_eta) in [(0.0, 0.0001), (45.0, 0.0001), (60.7, 0.0001), (60.7, 0.0004), (20.0, 0.0003)] {
        let mut s = base_section();
        s.polar_inertia = 0.001;
        s.flap_inertia = i_eta;
        s.gj = 0.5;
        s.ei_lag = Some(400.0);
        s.ei_flap = 300.0;
        let case = direct_beam(12, s.clone(), pitch);
        let model = BladeModel::from_case(&case, 0.0).unwrap();
        let torsion = |omega: f64| {
            let eq = solve_equilibrium(&model, omega, None, &NewtonSettings::default()).unwrap();
            let modes = natural_modes(&linearise(&model, &eq), 4).unwrap();
            modes.iter().find(|m| m.label == "1T").unwrap().omega
        };
        let (w0, om) = (torsion(0.0), 0.3);
        let w1 = torsion(om);
        let coefficient = (w1 * w1 - w0 * w0) / (om * om);
        let i_zeta = s.polar_inertia - i_eta;
        let expected = (i_zeta - i_eta) / (i_zeta + i_eta) * (2.0 * pitch.to_radians()).cos();
        eprintln!("β = {pitch}°: coefficient {coefficient:.5} vs {expected:.5}");
        assert!((coefficient - expected).abs() < 2e-3 * expected.abs().max(0.05), "β = {pitch}: {coefficient} vs {expected}");
    }
}

#[test]
fn matrix_identities_on_the_sr3_blade() {
    let case = preset("sr3").unwrap();
    let model = BladeModel::from_case(&case, 15.0).unwrap();
    let eq = solve_equilibrium(&model, 800.0, None, &NewtonSettings::default()).unwrap();
    let sys = linearise(&model, &eq);
    let sym = |a: &nalgebra::DMatrix<f64>| (a - a.transpose()).norm() / a.norm();
    assert!(sym(&sys.mass) < 1e-14, "M not symmetric");
    assert!(sym(&sys.stiffness) < 1e-12, "K not symmetric: {}", sym(&sys.stiffness));
    assert!(sys.mass.clone().cholesky().is_some(), "M not positive definite");
    let g = &sys.gyroscopic;
    assert!(g.norm() > 0.0);
    assert!((g + g.transpose()).norm() / g.norm() < 1e-14, "G not skew-symmetric");
    // Orthonormality of the modes.
    let modes = natural_modes(&sys, 6).unwrap();
    for (i, a) in modes.iter().enumerate() {
        for (j, b) in modes.iter().enumerate() {
            let v = a.shape.dot(&(&sys.mass * &b.shape));
            assert!((v - if i == j { 1.0 } else { 0.0 }).abs() < 1e-9, "φ{i}ᵀMφ{j} = {v}");
        }
    }
    // Tangent is the derivative of the residual (central differences).
    let (_, kt) = propflutter::structure::assembly::potential_gradient(&model, &eq.q, 800.0, true);
    let kt = kt.unwrap();
    for j in [0usize, 5, 17, 40, 95] {
        let h = 1e-7;
        let mut qp = eq.q.clone();
        qp[j] += h;
        let mut qm = eq.q.clone();
        qm[j] -= h;
        let (rp, _) = propflutter::structure::assembly::potential_gradient(&model, &qp, 800.0, false);
        let (rm, _) = propflutter::structure::assembly::potential_gradient(&model, &qm, 800.0, false);
        let fd = (rp - rm) / (2.0 * h);
        assert!((&fd - kt.column(j)).norm() < 1e-5 * kt.column(j).norm(), "column {j}");
    }
}

#[test]
fn sr3_first_flap_follows_fibre_sweep() {
    // Paper Fig. 5: the first flap frequency at rest changes by 53 % over fibre sweep, maximum at
    // 23° (fibres along the elastic axis). Requirement: ≥ 40 % change over 0…90°, maximum in 15…30°.
    let case = preset("sr3").unwrap();
    let sweep = studies::fiber_sweep(&case.to_problem().unwrap(), 0.0, 90.0, 1.0, 0.0).unwrap();
    let k = sweep.labels.iter().position(|l| l == "1F").unwrap();
    let f: Vec<f64> = sweep.points.iter().map(|p| p.frequencies_hz[k]).collect();
    let (imax, fmax) = f.iter().enumerate().fold((0, 0.0), |a, (i, &v)| if v > a.1 { (i, v) } else { a });
    let fmin = f.iter().cloned().fold(f64::INFINITY, f64::min);
    let change_from_baseline = (fmax - f[0]) / f[0];
    let range = (fmax - fmin) / fmax;
    eprintln!(
        "SR-3 1F at rest: {:.1} Hz at 0°, max {:.1} Hz at {}°, min {:.1} Hz; +{:.1} % from 0°, range {:.1} % of max",
        f[0],
        fmax,
        sweep.points[imax].fiber_deg,
        fmin,
        100.0 * change_from_baseline,
        100.0 * range
    );
    assert!((15.0..=30.0).contains(&sweep.points[imax].fiber_deg));
    assert!(change_from_baseline >= 0.40 || range >= 0.40);
}

#[test]
fn element_count_convergence_on_sr3() {
    let mut case = preset("sr3").unwrap();
    let mut f = Vec::new();
    for n in [6usize, 12, 24, 48] {
        case.analysis.elements = n;
        f.push(studies::modes_at(&case.to_problem().unwrap(), 30.0, 6000.0).unwrap().modes[0].frequency_hz);
    }
    let d: Vec<f64> = f.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    eprintln!("SR-3 1F at 6000 rpm for 6/12/24/48 elements: {f:?}");
    assert!(d[1] < d[0] && d[2] < d[1], "differences {d:?} do not shrink");
    assert!((f[1] - f[3]).abs() / f[3] < 0.02, "12 elements within 2 % of 48");
}

#[test]
fn mode_shapes_and_coupling_follow_the_fibre() {
    // Paper Fig. 14 / Results: the first flap mode has the least bending–torsion coupling with
    // fibres along the elastic axis; shapes are normalised and vanish at the clamped root.
    let problem = preset("sr3").unwrap().to_problem().unwrap();
    let coupling = |fiber: f64| studies::mode_shapes(&problem, fiber, 7500.0, 4).unwrap();
    let (c0, c23, c60) = (coupling(0.0), coupling(23.0), coupling(60.0));
    for s in [&c0, &c23, &c60] {
        assert_eq!(s.modes.len(), 4);
        for m in &s.modes {
            let max = m.lead.iter().chain(&m.flap).chain(&m.torsion).chain(&m.elongation).fold(0.0f64, |a, v| a.max(v.abs()));
            assert!((max - 1.0).abs() < 1e-12);
            assert!(m.flap[0] == 0.0 && m.torsion[0] == 0.0);
        }
    }
    let (a, b, c) = (c0.modes[0].coupling, c23.modes[0].coupling, c60.modes[0].coupling);
    eprintln!("1F bending–torsion coupling at 0°, 23°, 60°: {a:.2e}, {b:.2e}, {c:.2e}");
    assert!(b < a && b < c);
}
