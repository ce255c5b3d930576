//! Laminated blades (docs/method/laminates.md): a one-ply laminate is the unidirectional blade bit
//! for bit; the Minguet & Dugundji strips (§5); the stacking order through the D matrix; the fibre
//! sweep turning the layup; input errors that name their key.

use propflutter::material::{abd, narrow_strip_stiffness, narrow_strip_stiffness_free_shear, ply_stiffness, Orthotropic};
use propflutter::prelude::{preset, Case, Error, FlutterSession};
use propflutter::section::{laminate_section, material_section_on, Airfoil, SectionPly, SectionProperties, EXT, FLAP, LAG, TWIST};
use propflutter::structure::BladeModel;
use propflutter::studies::modes_at;
use serde_json::{json, Value};

fn sr3() -> Value {
    serde_json::from_str(&preset("sr3").unwrap().to_json()).unwrap()
}

fn parse(v: &Value) -> Case {
    Case::from_json(&v.to_string()).unwrap_or_else(|e| panic!("{e}"))
}

/// The key and message of the input error `v` is refused with.
fn refusal(v: &Value) -> (String, String) {
    match Case::from_json(&v.to_string()) {
        Err(Error::Input { field, message }) => (field, message),
        Err(e) => panic!("not an input error: {e}"),
        Ok(_) => panic!("accepted: {}", v["blade"]),
    }
}

/// Every Gauss point's section of the case's blade model at fibre sweep `fiber_deg`.
fn sections(case: &Case, fiber_deg: f64) -> Vec<SectionProperties> {
    let model = BladeModel::from_case(case, fiber_deg).unwrap();
    model.elements.iter().flat_map(|e| e.gauss.iter().map(|g| g.section)).collect()
}

/// The SR-3 stand-in with its material given as a laminate `laminate` (plies without their own
/// material take `blade.material`, which the preset has).
fn sr3_laminate(laminate: Value) -> Value {
    let mut v = sr3();
    v["blade"]["laminate"] = laminate;
    v
}

fn plies(angles: &[f64]) -> Value {
    Value::Array(angles.iter().map(|a| json!({ "angle_deg": a })).collect())
}

#[test]
fn one_ply_is_the_unidirectional_blade_bit_for_bit() {
    let material = parse(&sr3());
    let laminate = parse(&sr3_laminate(json!({ "plies": plies(&[0.0]) })));
    for fiber in [0.0, 30.0, -20.0, 47.5] {
        assert_eq!(sections(&material, fiber), sections(&laminate, fiber), "sections at Λ_F = {fiber}°");
    }
    let (pm, pl) = (material.to_problem().unwrap(), laminate.to_problem().unwrap());
    for (fiber, rpm) in [(0.0, 0.0), (30.0, 6000.0), (-20.0, 8000.0)] {
        let (a, b) = (modes_at(&pm, fiber, rpm).unwrap(), modes_at(&pl, fiber, rpm).unwrap());
        assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap(), "modes at Λ_F = {fiber}°, {rpm} rpm");
    }
    let flutter = |p: &propflutter::problem::Problem| serde_json::to_string(&FlutterSession::new(p).unwrap().solve(30.0).unwrap()).unwrap();
    let (a, b) = (flutter(&pm), flutter(&pl));
    assert!(a.len() > 10_000, "the flutter solution serialises: {} bytes", a.len());
    assert_eq!(a, b, "flutter JSON at Λ_F = 30°");
    eprintln!("one ply = blade.material: sections at 4 angles, modes at 3 settings, flutter JSON at 30° ({} bytes) identical", a.len());
}

/// The ply constants of Minguet & Dugundji's graphite/epoxy (AS4/3501-6) as recalled in
/// docs/method/laminates.md §5: E₁ = 142 GPa, E₂ = 9.8 GPa, G₁₂ = 6.0 GPa, ν₁₂ = 0.3, ρ = 1580 kg/m³
/// (ν₂₃ does not enter the plane-stress ply).
fn minguet_ply() -> Orthotropic {
    Orthotropic { density: 1580.0, e_l: 142e9, e_t: 9.8e9, g_lt: 6.0e9, nu_lt: 0.3, nu_tt: 0.3 }
}

/// Strip width b [m].
const STRIP_WIDTH: f64 = 0.030;

/// The flat strip of thickness `h` [m] with equal plies at case-file angles `angles` [deg]
/// (positive swept back; an unswept element sees −θ towards the leading edge).
fn strip(angles: &[f64], h: f64) -> SectionProperties {
    let plies: Vec<SectionPly> =
        angles.iter().map(|a| SectionPly { material: minguet_ply(), fibre_towards_le: -a.to_radians(), fraction: 1.0 }).collect();
    laminate_section(Airfoil::Rectangular, &plies, STRIP_WIDTH, h / STRIP_WIDTH, 0.0).unwrap()
}

/// (Q̄ₖ, tₖ) of equal plies at case-file angles `angles` through the thickness `h` [m].
fn strip_layers(angles: &[f64], h: f64) -> Vec<(nalgebra::Matrix3<f64>, f64)> {
    angles.iter().map(|a| (ply_stiffness(&minguet_ply(), -a.to_radians()).unwrap(), h / angles.len() as f64)).collect()
}

fn symmetric(half: &[f64], repeat: usize) -> Vec<f64> {
    let mut stack: Vec<f64> = (0..repeat).flat_map(|_| half.iter().copied()).collect();
    let mirror: Vec<f64> = stack.iter().rev().copied().collect();
    stack.extend(mirror);
    stack
}

fn antisymmetric(half: &[f64], repeat: usize) -> Vec<f64> {
    let mut stack: Vec<f64> = (0..repeat).flat_map(|_| half.iter().copied()).collect();
    let mirror: Vec<f64> = stack.iter().rev().map(|a| -a).collect();
    stack.extend(mirror);
    stack
}

fn rel(got: f64, want: f64) -> f64 {
    (got - want) / want
}

#[test]
fn minguet_dugundji_45_0_3s_strip() {
    // docs/method/laminates.md §5, Minguet & Dugundji (1990) Table 2: [45/0]3s, h = 1.46 mm, b = 30 mm.
    let s = strip(&symmetric(&[45.0, 0.0], 3), 1.46e-3);
    let k = s.stiffness;
    let (ei, gj, kft) = (k[(FLAP, FLAP)], k[(TWIST, TWIST)], k[(TWIST, FLAP)]);
    eprintln!(
        "[45/0]3s: EI_flap {ei:.4} N·m² (0.522: {:+.2} %), GJ {gj:.4} (0.368: {:+.2} %), |K_ft| {:.4} (0.102: {:+.2} %), EA {:.4e} N (4.0e6), EI_lag {:.1} N·m² (298)",
        100.0 * rel(ei, 0.522),
        100.0 * rel(gj, 0.368),
        kft.abs(),
        100.0 * rel(kft.abs(), 0.102),
        k[(EXT, EXT)],
        k[(LAG, LAG)]
    );
    let free = narrow_strip_stiffness_free_shear(&abd(&strip_layers(&symmetric(&[45.0, 0.0], 3), 1.46e-3))).unwrap() * STRIP_WIDTH;
    eprintln!("[45/0]3s, mid-surface free to shear: EA {:.4e} N, EI_flap {:.4}, GJ {:.4}", free[(0, 0)], free[(1, 1)], 4.0 * free[(2, 2)]);
    assert!(rel(ei, 0.522).abs() < 0.01, "EI_flap {ei}");
    assert!(rel(gj, 0.368).abs() < 0.01, "GJ {gj}");
    assert!(rel(kft.abs(), 0.102).abs() < 0.01, "K_ft {kft}");
    // Outer plies at +45° swept back point away from the leading edge: as a swept-back fibre,
    // K_ft < 0 (README "Axes and signs").
    assert!(kft < 0.0, "K_ft {kft}");
    // A symmetric laminate couples neither extension nor lag to flap or twist.
    for (i, j) in [(EXT, FLAP), (EXT, TWIST), (FLAP, LAG)] {
        assert!(k[(i, j)].abs() < 1e-9 * (k[(i, i)] * k[(j, j)]).sqrt(), "K[{i}][{j}] = {}", k[(i, j)]);
    }
}

#[test]
fn minguet_dugundji_other_strips_as_the_note_reports() {
    // docs/method/laminates.md §5: the computed values, and their gaps to the published table.
    // [0/90]3s, h = 1.49 mm: published EI 0.707, GJ 0.183.
    let k = strip(&symmetric(&[0.0, 90.0], 3), 1.49e-3).stiffness;
    let (ei, gj) = (k[(FLAP, FLAP)], k[(TWIST, TWIST)]);
    eprintln!("[0/90]3s: EI_flap {ei:.4} (0.707: {:+.1} %), GJ {gj:.4} (0.183: {:+.1} %)", 100.0 * rel(ei, 0.707), 100.0 * rel(gj, 0.183));
    assert!(rel(ei, 0.7679).abs() < 1e-3 && rel(gj, 0.1985).abs() < 1e-3, "[0/90]3s: {ei}, {gj}");
    assert!(k[(TWIST, FLAP)].abs() < 1e-9 * ei, "cross-ply: no bending–twist coupling");
    // [20/−70/−70/20]2a read as the antisymmetric sublaminate twice, [20/−70/−70/20/−20/70/70/−20]₂
    // (h = 1.92 mm; published EI 0.983, GJ 1.18, K_eφ 522), and as the doubled half mirrored.
    let sub = antisymmetric(&[20.0, -70.0, -70.0, 20.0], 1);
    let twice: Vec<f64> = sub.iter().chain(sub.iter()).copied().collect();
    for (name, stack, want) in [
        ("[(20/−70/−70/20)a]2", twice, (1.099, 1.275, 520.8)),
        ("[(20/−70/−70/20)2]a", antisymmetric(&[20.0, -70.0, -70.0, 20.0], 2), (1.099, 1.132, 1041.6)),
    ] {
        let k = strip(&stack, 1.92e-3).stiffness;
        let (ei, gj, ket) = (k[(FLAP, FLAP)], k[(TWIST, TWIST)], k[(EXT, TWIST)]);
        // The strip with its mid-surface free to shear (§2.3), for the note's comparison.
        let h = 1.92e-3;
        let free = narrow_strip_stiffness_free_shear(&abd(&strip_layers(&stack, h))).unwrap() * STRIP_WIDTH;
        eprintln!(
            "{name}, mid-surface free to shear: EI_flap {:.4}, GJ {:.4}, |K_eφ| {:.1}",
            free[(1, 1)],
            4.0 * free[(2, 2)],
            2.0 * free[(0, 2)].abs()
        );
        eprintln!(
            "{name}: EI_flap {ei:.4} (0.983: {:+.1} %), GJ {gj:.4} (1.18: {:+.1} %), |K_eφ| {:.1} N·m (522: {:+.1} %), |K_ft| {:.2e}",
            100.0 * rel(ei, 0.983),
            100.0 * rel(gj, 1.18),
            ket.abs(),
            100.0 * rel(ket.abs(), 522.0),
            k[(TWIST, FLAP)].abs()
        );
        assert!(
            rel(ei, want.0).abs() < 1e-3 && rel(gj, want.1).abs() < 1e-3 && rel(ket.abs(), want.2).abs() < 1e-3,
            "{name}: {ei} {gj} {ket}"
        );
    }
}

/// Textbook CLT (Jones, *Mechanics of Composite Materials*, Ch. 2 and 4), written out here
/// independently of the library: Q̄(θ) for a ply at θ towards +y, and D = ⅓ΣQ̄ₖ(zₖ³ − zₖ₋₁³).
fn textbook_qbar(m: &Orthotropic, theta_deg: f64) -> [[f64; 3]; 3] {
    let nu21 = m.nu_lt * m.e_t / m.e_l;
    let d = 1.0 - m.nu_lt * nu21;
    let (q11, q22, q12, q66) = (m.e_l / d, m.e_t / d, m.nu_lt * m.e_t / d, m.g_lt);
    let (s, c) = theta_deg.to_radians().sin_cos();
    let (c2, s2) = (c * c, s * s);
    let b11 = q11 * c2 * c2 + 2.0 * (q12 + 2.0 * q66) * s2 * c2 + q22 * s2 * s2;
    let b22 = q11 * s2 * s2 + 2.0 * (q12 + 2.0 * q66) * s2 * c2 + q22 * c2 * c2;
    let b12 = (q11 + q22 - 4.0 * q66) * s2 * c2 + q12 * (s2 * s2 + c2 * c2);
    let b66 = (q11 + q22 - 2.0 * q12 - 2.0 * q66) * s2 * c2 + q66 * (s2 * s2 + c2 * c2);
    let b16 = (q11 - q12 - 2.0 * q66) * s * c * c2 + (q12 - q22 + 2.0 * q66) * s * s2 * c;
    let b26 = (q11 - q12 - 2.0 * q66) * s * s2 * c + (q12 - q22 + 2.0 * q66) * s * c * c2;
    [[b11, b12, b16], [b12, b22, b26], [b16, b26, b66]]
}

fn textbook_d(angles_clt: &[f64], h: f64) -> [[f64; 3]; 3] {
    let t = h / angles_clt.len() as f64;
    let mut d = [[0.0; 3]; 3];
    for (k, &a) in angles_clt.iter().enumerate() {
        let (z0, z1) = (-h / 2.0 + k as f64 * t, -h / 2.0 + (k + 1) as f64 * t);
        let q = textbook_qbar(&minguet_ply(), a);
        for i in 0..3 {
            for j in 0..3 {
                d[i][j] += q[i][j] * (z1.powi(3) - z0.powi(3)) / 3.0;
            }
        }
    }
    d
}

/// The narrow strip of a symmetric laminate by hand: with M_y = 0, the (M_x, M_xy) block of D⁻¹
/// inverted back, EI = bD̃₁₁, GJ = 4bD̃₆₆, K = 2bD̃₁₆ (docs/method/laminates.md §2.3).
fn strip_by_hand(d: &[[f64; 3]; 3]) -> (f64, f64, f64) {
    let det3 = d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) - d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0])
        + d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
    // D⁻¹ entries (1,1), (1,3), (3,3) by cofactors.
    let c11 = (d[1][1] * d[2][2] - d[1][2] * d[2][1]) / det3;
    let c13 = (d[0][1] * d[1][2] - d[0][2] * d[1][1]) / det3;
    let c33 = (d[0][0] * d[1][1] - d[0][1] * d[1][0]) / det3;
    let det2 = c11 * c33 - c13 * c13;
    let (d11, d16, d66) = (c33 / det2, -c13 / det2, c11 / det2);
    (STRIP_WIDTH * d11, 4.0 * STRIP_WIDTH * d66, 2.0 * STRIP_WIDTH * d16)
}

#[test]
fn stacking_order_acts_through_the_d_matrix() {
    let h = 1.46e-3;
    let outer45 = symmetric(&[45.0, 0.0], 3);
    let outer0 = symmetric(&[0.0, 45.0], 3);
    let mut rows = Vec::new();
    for (name, stack) in [("[45/0]3s", &outer45), ("[0/45]3s", &outer0)] {
        // Case-file angles are positive swept back: towards +y (the leading edge) they are −θ.
        let clt: Vec<f64> = stack.iter().map(|a| -a).collect();
        let d = textbook_d(&clt, h);
        let (ei, gj, kft) = strip_by_hand(&d);
        let k = strip(stack, h).stiffness;
        eprintln!(
            "{name}: D11 {:.5}, D66 {:.5}, D16 {:.5} N·m; by hand EI {ei:.4}, GJ {gj:.4}, K {kft:.4}; section {:.4}, {:.4}, {:.4}",
            d[0][0],
            d[2][2],
            d[0][2],
            k[(FLAP, FLAP)],
            k[(TWIST, TWIST)],
            k[(TWIST, FLAP)]
        );
        for (got, want) in [(k[(FLAP, FLAP)], ei), (k[(TWIST, TWIST)], gj), (k[(TWIST, FLAP)], kft)] {
            assert!(rel(got, want).abs() < 1e-9, "{name}: {got} vs {want} by hand");
        }
        rows.push((d, k));
    }
    let ((d45, k45), (d0, k0)) = (rows[0], rows[1]);
    // The plies far from the mid-plane dominate D: 0° outside is stiffer in flap, 45° outside in
    // torsion and coupling; the section follows D's ratios.
    assert!(d0[0][0] > 1.25 * d45[0][0] && d45[2][2] > d0[2][2] && d45[0][2].abs() > d0[0][2].abs());
    assert!(k0[(FLAP, FLAP)] > 1.4 * k45[(FLAP, FLAP)]);
    assert!(k45[(TWIST, TWIST)] > k0[(TWIST, TWIST)] && k45[(TWIST, FLAP)].abs() > k0[(TWIST, FLAP)].abs());
    // Same plies, same A: extension cannot tell the two apart.
    assert!(rel(k0[(EXT, EXT)], k45[(EXT, EXT)]).abs() < 1e-12, "EA {} vs {}", k0[(EXT, EXT)], k45[(EXT, EXT)]);
}

#[test]
fn restrained_and_free_in_plane_shear_agree_without_a16_or_b() {
    // docs/method/laminates.md §2.3: the two narrow-strip reductions differ only through A₁₆, A₂₆, B.
    let layers = |angles: &[f64]| strip_layers(angles, 1.0);
    let balanced = abd(&layers(&symmetric(&[45.0, -45.0, 0.0], 2)));
    let (r, f) = (narrow_strip_stiffness(&balanced).unwrap(), narrow_strip_stiffness_free_shear(&balanced).unwrap());
    assert!((r - f).abs().max() < 1e-9 * r.abs().max(), "balanced symmetric: {r} vs {f}");
    let unbalanced = abd(&layers(&symmetric(&[45.0, 0.0], 3)));
    let (r, f) = (narrow_strip_stiffness(&unbalanced).unwrap(), narrow_strip_stiffness_free_shear(&unbalanced).unwrap());
    for (i, j) in [(1, 1), (1, 2), (2, 2)] {
        assert!(rel(r[(i, j)], f[(i, j)]).abs() < 1e-9, "bending block ({i},{j})");
    }
    eprintln!("[45/0]3s extension per unit width: restrained {:.4e}, free {:.4e} N/m", r[(0, 0)], f[(0, 0)]);
    assert!(r[(0, 0)] > 1.02 * f[(0, 0)], "unbalanced: in-plane shear coupling");
}

#[test]
fn homogeneous_stack_through_lamination_theory_is_the_closed_form() {
    // The general path on [θ]ₙ against the homogeneous closed forms (docs/method/beam-model.md §3.4),
    // with pretwist, on both thickness forms.
    let m = Orthotropic::graphite_epoxy();
    for airfoil in [Airfoil::Naca16, Airfoil::Rectangular] {
        for theta in [-35.0_f64, 0.0, 23.0, 60.0] {
            let fibre = theta.to_radians();
            let plies: Vec<SectionPly> =
                [0.1, 0.25, 0.3, 0.35].iter().map(|&f| SectionPly { material: m, fibre_towards_le: fibre, fraction: f }).collect();
            let (c, t, tp) = (0.11, 0.06, 2.5);
            let a = laminate_section(airfoil, &plies, c, t, tp).unwrap();
            let b = material_section_on(airfoil, &m, c, t, fibre, 0.0, tp).unwrap();
            let scale = |i: usize, j: usize| (b.stiffness[(i, i)] * b.stiffness[(j, j)]).sqrt();
            for i in 0..4 {
                for j in 0..4 {
                    let e = (a.stiffness[(i, j)] - b.stiffness[(i, j)]).abs() / scale(i, j);
                    assert!(e < 1e-12, "{airfoil:?} θ = {theta}: K[{i}][{j}] {} vs {} ({e:.1e})", a.stiffness[(i, j)], b.stiffness[(i, j)]);
                }
            }
            for (x, y) in [
                (a.mass_per_length, b.mass_per_length),
                (a.lag_inertia, b.lag_inertia),
                (a.flap_inertia, b.flap_inertia),
                (a.tension_radius_sq, b.tension_radius_sq),
                (a.elastic_axis, b.elastic_axis),
                (a.mass_offset + c, b.mass_offset + c),
            ] {
                assert!(rel(x, y).abs() < 1e-12, "{airfoil:?} θ = {theta}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn the_fibre_sweep_turns_the_layup() {
    // [θ]₄ at Λ_F is the single material at θ + Λ_F.
    let stack = sr3_laminate(json!({ "plies": plies(&[10.0, 10.0, 10.0, 10.0]) }));
    let (four, material) = (parse(&stack), parse(&sr3()));
    assert_eq!(sections(&four, 20.0), sections(&material, 30.0));
    assert_eq!(sections(&four, -25.0), sections(&material, -15.0));
    // A real laminate: [45/0]3s at Λ_F = 10° is [55/10]3s at Λ_F = 0.
    let turned = |a: f64, b: f64, rotate: Value| {
        parse(&sr3_laminate(json!({ "plies": plies(&[a, b]), "repeat": 3, "symmetry": "symmetric", "rotate": rotate })))
    };
    let l45 = turned(45.0, 0.0, json!("all"));
    assert_eq!(sections(&l45, 10.0), sections(&turned(55.0, 10.0, json!("all")), 0.0));
    assert_ne!(sections(&l45, 10.0), sections(&l45, 0.0));
    // Only ply 1 (the 0° plies and their copies) turned.
    assert_eq!(sections(&turned(45.0, 0.0, json!([1])), 10.0), sections(&turned(45.0, 10.0, json!("none")), -70.0));
    // Nothing turned: the fibre sweep changes nothing, and the case says so.
    let fixed = turned(45.0, 0.0, json!("none"));
    assert_eq!(sections(&fixed, 10.0), sections(&fixed, 0.0));
    assert!(!fixed.has_material() && l45.has_material());
    // Turned forward, the outer plies point towards the leading edge: the coupling changes sign.
    let kft = |fiber: f64| sections(&l45, fiber)[0].stiffness[(TWIST, FLAP)];
    assert!(kft(0.0) < 0.0 && kft(-45.0) > 0.0, "K_ft {} at 0°, {} at −45°", kft(0.0), kft(-45.0));
}

#[test]
fn laminate_schema_expands_and_round_trips() {
    // The case-file stack of [45/0]3s on a flat strip is the laminate_section of the full stack.
    let v = json!({
        "name": "strip",
        "blade": {
            "blades": 1, "tip_radius": 0.55, "root_radius": 0.0, "airfoil": "rectangular",
            "stations": [
                { "radius": 0.0, "chord": 0.03, "thickness_ratio": 1.46e-3 / 0.03 },
                { "radius": 0.55, "chord": 0.03, "thickness_ratio": 1.46e-3 / 0.03 }
            ],
            "material": { "density": 1580.0, "e_l": 142e9, "e_t": 9.8e9, "g_lt": 6.0e9, "nu_lt": 0.3, "nu_tt": 0.3 },
            "laminate": { "plies": [ { "angle_deg": 45.0 }, { "angle_deg": 0.0 } ], "repeat": 3, "symmetry": "symmetric" }
        },
        "operating": { "kind": "wing", "speed_min": 1.0, "speed_max": 10.0, "air_density": 1.225 },
        "analysis": { "elements": 12, "modes": 4, "coriolis": false }
    });
    let case = parse(&v);
    let direct = strip(&symmetric(&[45.0, 0.0], 3), 1.46e-3);
    for s in sections(&case, 0.0) {
        assert!((s.stiffness - direct.stiffness).abs().max() < 1e-9 * direct.stiffness.abs().max());
        assert!(rel(s.mass_per_length, 1580.0 * 0.03 * 1.46e-3).abs() < 1e-12);
    }
    // Fractions given per listed ply share it among the copies: 1/2 each is the equal stack.
    let mut w = v.clone();
    w["blade"]["laminate"]["plies"][0]["fraction"] = json!(0.5);
    w["blade"]["laminate"]["plies"][1]["fraction"] = json!(0.5);
    assert_eq!(sections(&parse(&w), 0.0), sections(&case, 0.0));
    // A ply of its own material (the library's E-glass) and the strip's natural frequencies.
    let mut g = v.clone();
    g["blade"]["laminate"]["plies"][1]["material"] = json!("glass_epoxy");
    assert_ne!(sections(&parse(&g), 0.0), sections(&case, 0.0));
    let modes = modes_at(&case.to_problem().unwrap(), 0.0, 0.0).unwrap();
    let list: Vec<String> = modes.modes.iter().map(|m| format!("{} {:.2} Hz", m.label, m.frequency_hz)).collect();
    eprintln!("[45/0]3s strip, 0.55 m clamped: {}", list.join(", "));
    // Round trip through the file format; presets without a laminate do not gain the key.
    assert_eq!(Case::from_json(&case.to_json()).unwrap(), case);
    assert!(!preset("sr3").unwrap().to_json().contains("laminate"));
}

#[test]
fn laminate_input_errors_name_the_key() {
    let base = sr3_laminate(
        json!({ "plies": [ { "angle_deg": 45.0, "fraction": 0.25 }, { "angle_deg": -45.0, "fraction": 0.25 }, { "angle_deg": 0.0, "fraction": 0.5 } ] }),
    );
    parse(&base);
    let with = |path: &[&str], value: Value| {
        let mut v = base.clone();
        let mut at = &mut v;
        for (n, key) in path.iter().enumerate() {
            at = match key.parse::<usize>() {
                Ok(i) => &mut at[i],
                Err(_) if n + 1 == path.len() && value.is_null() => {
                    at.as_object_mut().unwrap().remove(*key);
                    return v;
                }
                Err(_) => &mut at[*key],
            };
        }
        *at = value;
        v
    };
    let cases: Vec<(Value, &str, &str)> = vec![
        (with(&["blade", "laminate", "plies", "2", "fraction"], json!(-0.5)), "blade.laminate.plies[2].fraction", "positive"),
        (with(&["blade", "laminate", "plies", "2", "fraction"], json!(0.4)), "blade.laminate.plies", "sum to 0.9"),
        (with(&["blade", "laminate", "plies", "1", "fraction"], Value::Null), "blade.laminate.plies[1].fraction", "every ply"),
        (
            with(&["blade", "laminate", "plies", "0", "material"], json!("unobtainium")),
            "blade.laminate.plies[0].material",
            "unknown material",
        ),
        (
            with(
                &["blade", "laminate", "plies", "0", "material"],
                json!({ "density": 1600.0, "e_l": -1.0, "e_t": 1e10, "g_lt": 5e9, "nu_lt": 0.3, "nu_tt": 0.3 }),
            ),
            "blade.laminate.plies[0].material.e_l",
            "positive",
        ),
        (with(&["blade", "laminate", "plies", "0", "material"], json!(7)), "blade.laminate.plies[0].material", "material list"),
        (with(&["blade", "material"], Value::Null), "blade.laminate.plies[0].material", "no material"),
        (with(&["blade", "laminate", "plies", "0", "angle"], json!(3.0)), "blade.laminate.plies[0].angle", "unknown field"),
        (with(&["blade", "laminate", "plies", "0", "angle_deg"], json!("steep")), "blade.laminate.plies[0].angle_deg", "expected a number"),
        (with(&["blade", "laminate", "plies"], json!([])), "blade.laminate.plies", "at least one ply"),
        (with(&["blade", "laminate", "repeat"], json!(0)), "blade.laminate.repeat", "1 … 100"),
        (with(&["blade", "laminate", "symmetry"], json!("mirrored")), "blade.laminate.symmetry", "unknown variant"),
        (with(&["blade", "laminate", "rotate"], json!([0, 3])), "blade.laminate.rotate[1]", "not listed"),
        (with(&["blade", "laminate", "rotate"], json!([2, 2])), "blade.laminate.rotate[1]", "twice"),
        (with(&["blade", "laminate", "rotate"], json!("some")), "blade.laminate.rotate", "expected \"all\""),
        (with(&["blade", "laminate", "rotate"], json!(1)), "blade.laminate.rotate", "list of ply indices"),
        (with(&["blade", "fiber_out_of_plane_deg"], json!(5.0)), "blade.fiber_out_of_plane_deg", "single material"),
        (with(&["blade", "airfoil"], json!("naca0012")), "blade.airfoil", "rectangular"),
        (
            with(
                &["blade", "stations", "0", "section"],
                json!({ "mass_per_length": 1.0, "polar_inertia": 0.01, "elastic_axis": 0.4, "center_of_mass": 0.4, "ei_flap": 10.0, "gj": 5.0 }),
            ),
            "blade.stations[0].section",
            "laminated blade",
        ),
    ];
    for (v, key, words) in cases {
        let (field, message) = refusal(&v);
        assert_eq!(field, key, "{message}");
        assert!(message.contains(words), "{field}: {message}");
    }
    // The out-of-plane angle stays with a laminate that is one material at one angle.
    let mut uniform = sr3_laminate(json!({ "plies": plies(&[0.0, 0.0]) }));
    uniform["blade"]["fiber_out_of_plane_deg"] = json!(5.0);
    parse(&uniform);
}

#[test]
fn sr3_laminate_preset() {
    let case = preset("sr3-laminate").unwrap();
    assert!(case.has_material() && case.stand_in && case.description.contains("LAMINATE"));
    let problem = case.to_problem().unwrap();
    let a = modes_at(&problem, 0.0, 0.0).unwrap();
    let b = modes_at(&problem, 20.0, 0.0).unwrap();
    let list = |r: &propflutter::studies::ModesReport| {
        r.modes.iter().map(|m| format!("{} {:.1}", m.label, m.frequency_hz)).collect::<Vec<_>>().join(", ")
    };
    eprintln!("sr3-laminate at rest [Hz]: Λ_F = 0°: {}; 20°: {}", list(&a), list(&b));
    assert_ne!(a.modes[0].frequency_hz, b.modes[0].frequency_hz);
}
