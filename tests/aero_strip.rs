//! Strip-theory identities: the (h, δ) transformation of rigid motions, the aerodynamic matrix of
//! a wing against the closed-form lift, and the steady loads against momentum theory.

use nalgebra::DVector;
use num_complex::Complex64;
use propflutter::aero::momentum::solve as solve_momentum;
use propflutter::aero::theodorsen::isolated_incompressible;
use propflutter::coupling::steady::steady_load_vector;
use propflutter::coupling::strip::{aero_matrix, heave_pitch_rows, propeller_strips, wing_strips};
use propflutter::prelude::preset;
use propflutter::structure::assembly::{dof_kind, gather, DofKind};
use propflutter::structure::BladeModel;

/// Global vector of a uniform nodal pattern: `value(kind)` at every DOF of that kind.
fn uniform(model: &BladeModel, value: impl Fn(DofKind) -> f64) -> DVector<f64> {
    DVector::from_fn(model.ndof(), |i, _| value(dof_kind(i)))
}

#[test]
fn rigid_heave_and_twist_map_to_h_and_delta() {
    let case = preset("goland").unwrap();
    let model = BladeModel::from_case(&case, 0.0).unwrap();
    let strips = wing_strips(&model.strip_layout(), 100.0, 340.3, 1.225);
    let heave = uniform(&model, |k| if k == DofKind::Flap { 1.0 } else { 0.0 });
    let twist = uniform(&model, |k| if k == DofKind::Twist { 1.0 } else { 0.0 });
    let (c, xea) = (1.8288, 0.33);
    // Element 0 starts at the clamped root, where the pattern is not rigid.
    for (k, el) in model.elements.iter().enumerate().skip(1) {
        for g in &el.gauss {
            let rows = heave_pitch_rows(el, g, &strips[k], Default::default());
            let (qh, qt) = (gather(el, k, &heave), gather(el, k, &twist));
            let (h1, d1) = ((rows.row(0) * qh)[0], (rows.row(1) * qh)[0]);
            let (h2, d2) = ((rows.row(0) * qt)[0], (rows.row(1) * qt)[0]);
            // Heave of the axis: h = w, δ = 0. Nose-up twist φ: δ = −φ, the LE moves up by x_ea c φ.
            assert!((h1 - 1.0).abs() < 1e-12 && d1.abs() < 1e-12, "heave: h {h1}, δ {d1}");
            assert!((d2 + 1.0).abs() < 1e-12, "twist: δ {d2}");
            assert!((h2 - xea * c).abs() < 1e-12, "twist: h {h2}");
        }
    }
}

#[test]
fn wing_aero_matrix_gives_the_strip_lift() {
    // Uniform nose-up twist φ = 1 on the Goland wing (0 at the clamped root node): the generalised
    // forces −Aq summed over the flap DOFs give ∫L(s)ΣN_w ds and over the twist DOFs ∫M(s)ΣN_φ ds.
    // The shape functions sum to one except on the root element (length l₀), where φ = 1 − L₁ and
    // ΣN_w = H₃, ΣN_φ = 1 − L₁: ∫₀¹(1 − L₁)H₃ dξ = 31/60, ∫₀¹(1 − L₁)² dξ = 4/5.
    let case = preset("goland").unwrap();
    let model = BladeModel::from_case(&case, 0.0).unwrap();
    let (v, rho, c, xea, span) = (120.0, 1.225, 1.8288, 0.33, 6.096);
    let strips = wing_strips(&model.strip_layout(), v, 340.3, rho);
    let k = 0.3;
    let coeff = isolated_incompressible(k);
    let settings = propflutter::flutter::aero_line::default_settings(&case.to_problem().unwrap());
    let q: Vec<_> = strips.iter().map(|s| s.section_matrix(&coeff, &settings)).collect();
    let a = aero_matrix(&model, &strips, &q, Default::default());
    let twist = uniform(&model, |k| if k == DofKind::Twist { 1.0 } else { 0.0 }).map(|x| Complex64::new(x, 0.0));
    let f: DVector<Complex64> = -(&a * &twist);
    let lift: Complex64 = (0..model.ndof()).filter(|&i| dof_kind(i) == DofKind::Flap).map(|i| f[i]).sum();
    let torque: Complex64 = (0..model.ndof()).filter(|&i| dof_kind(i) == DofKind::Twist).map(|i| f[i]).sum();
    // Section loads for h_LE = x_ea c φ, δ = −φ (φ = 1).
    let (h, d) = (xea * c, -1.0);
    let l = rho * v * v * (coeff.l_h * h + coeff.l_delta * c * d);
    let m_le = rho * v * v * (coeff.m_h * c * h + coeff.m_delta * c * c * d);
    // Work-conjugate of a nose-up φ: δW = L δh + M_LE δδ with δh = x_ea c δφ, δδ = −δφ, so the
    // moment about the elastic axis (nose up) is x_ea c L − M_LE (M_LE in the δ sense).
    let m_ea_nose_up = l * (xea * c) - m_le;
    let l0 = model.elements[0].length;
    let (lift_ref, torque_ref) = (l * (span - l0 * (1.0 - 31.0 / 60.0)), m_ea_nose_up * (span - l0 * 0.2));
    assert!((lift - lift_ref).norm() < 1e-9 * lift_ref.norm(), "lift {lift} vs {lift_ref}");
    assert!((torque - torque_ref).norm() < 1e-9 * torque_ref.norm(), "torque {torque} vs {torque_ref}");
}

#[test]
fn steady_loads_carry_the_momentum_thrust() {
    // Thrust of one blade from the structural load vector (rotation-axis components of the nodal
    // forces) equals the blade-element thrust of momentum theory to the quadrature accuracy.
    let case = preset("sr3").unwrap();
    let model = BladeModel::from_case(&case, 30.0).unwrap();
    let sol = solve_momentum(&propflutter::input::momentum_input(&case, 0.7).unwrap()).unwrap();
    let strips = propeller_strips(&model.strip_layout(), 8, &sol, 340.3, 1.225);
    let f = steady_load_vector(&model, &strips, &sol);
    // Sum nodal forces per node in blade axes: node k's DOFs are in element k's frame.
    let mut total = nalgebra::Vector3::zeros();
    for (k, el) in model.elements.iter().enumerate() {
        let base = 8 * k;
        let (u, v, w) = (f[base + 7], f[base + 2], f[base + 4]);
        total += el.frame.transpose() * nalgebra::Vector3::new(u, v, w);
        // Mid-node axial force.
        total += el.frame.transpose() * nalgebra::Vector3::new(f[base + 1], 0.0, 0.0);
    }
    // The share of the first element's load that goes to the clamped root node is not in the
    // vector; near the root the lift is small, hence the 3 % allowance.
    let thrust_axis = model.rotation_axis;
    let thrust_structure = total.dot(&thrust_axis);
    let thrust_elements = sol.thrust / case.blade.blades as f64;
    let rel = (thrust_structure / thrust_elements - 1.0).abs();
    eprintln!("thrust per blade: structure {thrust_structure:.3} N, momentum {thrust_elements:.3} N ({rel:.2e})");
    assert!(rel < 0.03, "{rel}");
}
