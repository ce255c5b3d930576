//! Material and section oracles: the beam [Q] table (docs/method/beam-model.md §3.3), NACA 16 section
//! integrals (§2.2), the thin-section closed forms (§3.4).

use propflutter::material::{beam_q, bond_rotation, fibre_direction_cosines, rotated_stiffness, stiffness, Orthotropic};
use propflutter::section::{material_section, naca16_integrals, EXT, FLAP, LAG, TWIST};

/// docs/method/beam-model.md §3.3: Λ [deg], Q11, Q16, Q66, Q55 [GPa].
const Q_TABLE: [(f64, f64, f64, f64, f64); 10] = [
    (0.0, 140.000, 0.0, 6.600, 6.60),
    (5.0, 137.671, 10.654, 7.518, 6.59),
    (10.0, 130.241, 20.202, 10.110, 6.57),
    (15.0, 116.946, 27.236, 13.804, 6.54),
    (20.0, 98.189, 30.335, 17.527, 6.49),
    (23.0, 85.366, 30.051, 19.250, 6.46),
    (30.0, 56.560, 24.541, 20.743, 6.38),
    (45.0, 22.673, 8.934, 15.780, 6.17),
    (60.0, 14.960, 1.917, 10.341, 5.97),
    (90.0, 14.000, 0.0, 6.600, 5.79),
];

#[test]
fn beam_q_matches_table_to_1e_3() {
    let m = Orthotropic::graphite_epoxy();
    let mut worst: f64 = 0.0;
    for (deg, q11, q16, q66, q55) in Q_TABLE {
        let q = beam_q(&m, f64::to_radians(deg), 0.0).unwrap();
        // Order (xx, xζ, xη): Q11 = (0,0), Q55 = (1,1), Q66 = (2,2), Q16 = (0,2).
        for (got, want, tol) in [(q[(0, 0)], q11, 1e-3), (q[(0, 2)], q16, 1e-3), (q[(2, 2)], q66, 1e-3), (q[(1, 1)], q55, 5e-3)] {
            let got = got / 1e9;
            // Relative to the largest entry of the row (absolute 1e-3 of 140 GPa for zeros).
            let err = (got - want).abs() / want.abs().max(1.0);
            worst = worst.max(err);
            assert!(err < tol, "Λ = {deg}°: {got} vs {want} GPa");
        }
        assert!(q[(0, 1)].abs() < 1.0 && q[(1, 2)].abs() < 1.0, "in-plane rotation must leave Q15 = Q56 = 0");
    }
    eprintln!("[Q] table: worst relative error {worst:.2e} (Q55 is printed to 2 decimals)");
}

#[test]
fn bond_rotation_equals_tensor_rotation() {
    // C′_ijkl = a_ip a_jq a_kr a_ls C_pqrs, compared with M C Mᵀ (docs/method/beam-model.md §3.3).
    let m = Orthotropic::graphite_epoxy();
    let c = stiffness(&m).unwrap();
    let a = fibre_direction_cosines(0.37, -0.21);
    let voigt = |i: usize, j: usize| -> usize {
        match (i.min(j), i.max(j)) {
            (0, 0) => 0,
            (1, 1) => 1,
            (2, 2) => 2,
            (1, 2) => 3,
            (0, 2) => 4,
            _ => 5,
        }
    };
    let c4 = |i: usize, j: usize, k: usize, l: usize| c[(voigt(i, j), voigt(k, l))];
    let rotated = rotated_stiffness(&m, &a).unwrap();
    let pairs = [(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)];
    for (p, &(i, j)) in pairs.iter().enumerate() {
        for (q, &(k, l)) in pairs.iter().enumerate() {
            let mut s = 0.0;
            for a1 in 0..3 {
                for a2 in 0..3 {
                    for a3 in 0..3 {
                        for a4 in 0..3 {
                            s += a[(i, a1)] * a[(j, a2)] * a[(k, a3)] * a[(l, a4)] * c4(a1, a2, a3, a4);
                        }
                    }
                }
            }
            assert!((rotated[(p, q)] - s).abs() < 1e-9 * c[(0, 0)], "C′[{p}][{q}]");
        }
    }
    // M of the identity is the identity.
    assert!((bond_rotation(&nalgebra::Matrix3::identity()) - nalgebra::Matrix6::identity()).norm() < 1e-15);
}

#[test]
fn out_of_plane_angle_moves_coupling_to_q15() {
    // docs/method/beam-model.md §3.3: 20° about η gives 98.19, 30.33, 17.53 GPa on {11, 15, 55}; Q16 = Q56 = 0.
    let q = beam_q(&Orthotropic::graphite_epoxy(), 0.0, 20f64.to_radians()).unwrap();
    // Sign of Q15 depends on the sense of the rotation; the magnitude is the oracle.
    for (got, want) in [(q[(0, 0)], 98.189), (q[(0, 1)].abs(), 30.335), (q[(1, 1)], 17.527)] {
        assert!((got / 1e9 - want).abs() < 2e-3 * want, "{} vs {want}", got / 1e9);
    }
    assert!(q[(0, 2)].abs() < 1.0 && q[(1, 2)].abs() < 1.0);
}

#[test]
fn naca16_integrals_match_closed_forms() {
    // docs/method/beam-model.md §2.2, coefficients for unit chord and thickness ratio t.
    for t in [0.02, 0.06, 0.2] {
        let g = naca16_integrals(1.0, t, 0.0);
        let close = |a: f64, b: f64, what: &str| assert!((a - b).abs() < 2e-5 * b.abs().max(1e-12), "t = {t}, {what}: {a} vs {b}");
        close(g.area, 0.737697 * t, "area");
        close(g.centroid, 0.482581, "centroid");
        close(g.i_flap, 0.044542 * t.powi(3), "I_flap");
        let about = |x: f64| naca16_integrals(1.0, t, x);
        close(about(g.centroid).i_lag, 0.042254 * t, "I_lag about centroid");
        close(about(0.25).i_lag, 0.082159 * t, "I_lag about 0.25c");
        // First moments about 0.25c / 0.40c / 0.50c: the table's sign is ∫(x − x_ref) dA; ours is η = x_ref − x.
        close(-about(0.25).first_moment, 0.171574 * t, "first moment about 0.25c");
        close(-about(0.40).first_moment, 0.060920 * t, "first moment about 0.40c");
        close(about(0.50).first_moment, 0.012850 * t, "first moment about 0.50c");
    }
}

#[test]
fn thin_section_closed_forms() {
    // docs/method/beam-model.md §3.4: EA = Q11 A, EI = Q11 I, GJ = 4 Q66 I_flap (no pretwist), K_ft = 2 Q16 I_flap,
    // and the twist-free limit EI_flap − K_ft²/GJ = E_x I_flap.
    let m = Orthotropic::graphite_epoxy();
    let (c, t) = (0.1, 0.04);
    for deg in [0.0f64, 15.0, 23.0, 45.0] {
        let s = material_section(&m, c, t, deg.to_radians(), 0.0, 0.0).unwrap();
        let q = beam_q(&m, deg.to_radians(), 0.0).unwrap();
        let g = naca16_integrals(c, t, s.elastic_axis * c);
        let k = s.stiffness;
        assert!((k[(EXT, EXT)] / (q[(0, 0)] * g.area) - 1.0).abs() < 1e-12);
        assert!((k[(FLAP, FLAP)] / (q[(0, 0)] * g.i_flap) - 1.0).abs() < 1e-12);
        assert!((k[(LAG, LAG)] / (q[(0, 0)] * g.i_lag) - 1.0).abs() < 1e-12);
        assert!((k[(TWIST, TWIST)] / (4.0 * q[(2, 2)] * g.i_flap) - 1.0).abs() < 1e-12);
        assert!((k[(TWIST, FLAP)] - 2.0 * q[(0, 2)] * g.i_flap).abs() < 1e-9 * k[(FLAP, FLAP)]);
        let ex = 1.0 / propflutter::material::rotated_compliance(&m, deg.to_radians(), 0.0).unwrap()[(0, 0)];
        let free = k[(FLAP, FLAP)] - k[(TWIST, FLAP)].powi(2) / k[(TWIST, TWIST)];
        assert!((free / (ex * g.i_flap) - 1.0).abs() < 1e-9, "twist-free bound at {deg}°");
        // A fibre towards the leading edge gives K_ft > 0 (Q16 > 0).
        if deg > 0.0 {
            assert!(k[(TWIST, FLAP)] > 0.0);
        }
        // Positive definite.
        assert!(k.cholesky().is_some());
    }
}
