//! The modelling options a user can switch (README "Case files", docs/method/atmosphere.md,
//! docs/method/strip-theory.md "Pitch"): the ISA atmosphere against the standard table, the tunnel
//! against the isentropic closed forms and table, the `elastic_twist` pitch against hand-computed
//! strip pitch, and bad or contradictory keys rejected with the key named.

use propflutter::atmosphere::{isa, isentropic_static, HEAT_RATIO};
use propflutter::coupling::pitch::PitchModel;
use propflutter::coupling::strip::{heave_pitch_rows, wing_strips};
use propflutter::input::Operating;
use propflutter::prelude::{preset, Case, Error};
use propflutter::structure::shape::{PHI1, PHI2, PHIM, W1X, W2, W2X};
use propflutter::structure::BladeModel;

/// ICAO standard atmosphere (Doc 7488, geopotential altitude; the same values as the
/// U.S. Standard Atmosphere 1976 below 20 km): H [m], T [K], p [Pa], ρ [kg/m³], a [m/s], as printed
/// (5 significant digits, so the tolerance is 5e-5 relative; 10 668 m is 35 000 ft).
const ISA_TABLE: [(f64, f64, f64, f64, f64); 3] =
    [(0.0, 288.15, 101_325.0, 1.2250, 340.29), (5_000.0, 255.65, 54_020.0, 0.73612, 320.53), (10_668.0, 218.81, 23_842.0, 0.37960, 296.54)];

#[test]
fn isa_matches_the_standard_table() {
    for (h, t, p, rho, a) in ISA_TABLE {
        let s = isa(h).unwrap();
        for (name, got, want) in
            [("T", s.temperature_k, t), ("p", s.pressure_pa, p), ("ρ", s.density_kg_m3, rho), ("a", s.speed_of_sound_m_s, a)]
        {
            let rel = (got / want - 1.0).abs();
            assert!(rel < 5e-5, "ISA {h} m {name}: {got} vs table {want} ({rel:.1e})");
        }
    }
    // Continuous through the tropopause and isothermal above it.
    let (below, above) = (isa(10_999.999).unwrap(), isa(11_000.001).unwrap());
    assert!((below.pressure_pa / above.pressure_pa - 1.0).abs() < 1e-6);
    assert!((isa(15_000.0).unwrap().temperature_k - 216.65).abs() < 1e-9);
    for bad in [-1.0, 20_001.0, f64::NAN] {
        assert!(matches!(isa(bad), Err(Error::Input { ref field, .. }) if field == "operating.altitude_m"), "{bad}");
    }
}

/// Isentropic flow table (NACA Report 1135): M, p/p₀, ρ/ρ₀, T/T₀ to 4 digits.
const ISENTROPIC_TABLE: [(f64, f64, f64, f64); 3] =
    [(0.3, 0.9395, 0.9564, 0.9823), (0.5, 0.8430, 0.8852, 0.9524), (0.8, 0.6560, 0.7400, 0.8865)];

#[test]
fn tunnel_air_follows_the_isentropic_relations() {
    let (p0, t0) = (101_325.0, 288.15);
    let total = isentropic_static(p0, t0, 0.0);
    assert!((total.pressure_pa - p0).abs() < 1e-9 && (total.temperature_k - t0).abs() < 1e-12);
    for (m, pr, rr, tr) in ISENTROPIC_TABLE {
        let s = isentropic_static(p0, t0, m);
        assert!((s.pressure_pa / p0 - pr).abs() < 6e-5, "M {m} p/p₀ {}", s.pressure_pa / p0);
        assert!((s.density_kg_m3 / total.density_kg_m3 - rr).abs() < 6e-5, "M {m} ρ/ρ₀");
        assert!((s.temperature_k / t0 - tr).abs() < 6e-5, "M {m} T/T₀");
        // Closed forms: T₀/T = 1 + (γ−1)M²/2, and q = ½ρV² = (γ/2) p M².
        assert!((t0 / s.temperature_k - (1.0 + 0.2 * m * m)).abs() < 1e-13);
        let v = m * s.speed_of_sound_m_s;
        let q = 0.5 * s.density_kg_m3 * v * v;
        assert!((q / (0.5 * HEAT_RATIO * s.pressure_pa * m * m) - 1.0).abs() < 1e-13);
    }
}

fn sr3_json() -> serde_json::Value {
    serde_json::from_str(&preset("sr3").unwrap().to_json()).unwrap()
}

fn with_tunnel(mut v: serde_json::Value) -> serde_json::Value {
    let o = v["operating"].as_object_mut().unwrap();
    o.remove("air_density");
    o.remove("speed_of_sound");
    o.insert("wind_tunnel".into(), serde_json::json!({"total_pressure_pa": 101325.0, "total_temperature_k": 288.15}));
    v
}

#[test]
fn tunnel_line_has_the_tunnel_air_at_every_point() {
    let case = Case::from_json(&with_tunnel(sr3_json()).to_string()).unwrap();
    for p in propflutter::flutter::operating::operating_line(&case.to_problem().unwrap()) {
        let s = isentropic_static(101_325.0, 288.15, p.mach);
        assert!((p.atmosphere.density_kg_m3 - s.density_kg_m3).abs() < 1e-12);
        assert!((p.speed_m_s - p.mach * s.speed_of_sound_m_s).abs() < 1e-9);
        // Ω = πV/(JR) with the tunnel's V.
        assert!((p.omega - std::f64::consts::PI * p.speed_m_s / (3.0 * case.blade.tip_radius)).abs() < 1e-9);
    }
    // The steady momentum solution flies in the same air.
    let input = propflutter::input::momentum_input(&case, 0.7).unwrap();
    let s = isentropic_static(101_325.0, 288.15, 0.7);
    assert!((input.air_density - s.density_kg_m3).abs() < 1e-12 && (input.speed_of_sound - s.speed_of_sound_m_s).abs() < 1e-12);
}

#[test]
fn flutter_result_reports_the_air_at_the_top_point_and_per_point() {
    let mut v = with_tunnel(sr3_json());
    v["operating"]["speeds"] = serde_json::json!(3);
    v["operating"]["mach_min"] = serde_json::json!(0.3);
    v["operating"]["mach_max"] = serde_json::json!(0.4);
    v["analysis"]["modes"] = serde_json::json!(2);
    let case = Case::from_json(&v.to_string()).unwrap();
    let problem = case.to_problem().unwrap();
    let session = propflutter::flutter::FlutterSession::with_phases(
        &problem,
        propflutter::flutter::aero_line::default_settings(&problem),
        &[std::f64::consts::PI],
    )
    .unwrap();
    let sol = session.solve(30.0).unwrap();
    let json: serde_json::Value = serde_json::to_value(&sol).unwrap();
    let top = isentropic_static(101_325.0, 288.15, 0.4);
    assert!((json["atmosphere"]["density_kg_m3"].as_f64().unwrap() - top.density_kg_m3).abs() < 1e-12);
    assert!((json["atmosphere"]["speed_of_sound_m_s"].as_f64().unwrap() - top.speed_of_sound_m_s).abs() < 1e-12);
    let speeds = json["phases"][0]["speeds"].as_array().unwrap();
    assert_eq!(speeds.len(), 3);
    for s in speeds {
        let m = s["mach"].as_f64().unwrap();
        let want = isentropic_static(101_325.0, 288.15, m);
        assert!((s["atmosphere"]["density_kg_m3"].as_f64().unwrap() - want.density_kg_m3).abs() < 1e-12, "M {m}");
    }
    assert_eq!(json["model"]["aero_pitch"], "section_rotation");
    assert!(json["model"]["air"].as_str().unwrap().contains("wind tunnel"));
}

/// A straight wing swept by Λ = 30° with no twist: the strip pitch of a rigid pitch φ and of a
/// bending slope w′ (θ = (φ, −w′, v′) in element axes) by hand is δ = −(φ cos Λ − w′ sin Λ) for
/// the whole section rotation (the swept axis's flap slope is a rotation about the radius too),
/// and δ = −φ cos Λ for the elastic twist; the heave is the same in both.
#[test]
fn elastic_twist_pitch_against_hand_computed_strips() {
    let mut v: serde_json::Value = serde_json::from_str(&preset("goland").unwrap().to_json()).unwrap();
    let sweep: f64 = 30.0;
    for s in v["blade"]["stations"].as_array_mut().unwrap() {
        s["sweep_deg"] = serde_json::json!(sweep);
    }
    let case = Case::from_json(&v.to_string()).unwrap();
    let model = BladeModel::from_case(&case, 0.0).unwrap();
    let strips = wing_strips(&model.strip_layout(), 100.0, 340.3, 1.225);
    let (c, s) = (sweep.to_radians().cos(), sweep.to_radians().sin());
    let mut checked = 0;
    for (k, el) in model.elements.iter().enumerate() {
        assert!((el.sweep - sweep.to_radians()).abs() < 1e-12);
        // Rigid pitch φ = 1 and a rigid flap rotation w = x (w′ = 1), in element DOFs.
        let mut pitch = nalgebra::SVector::<f64, 14>::zeros();
        for i in [PHI1, PHIM, PHI2] {
            pitch[i] = 1.0;
        }
        let mut bend = nalgebra::SVector::<f64, 14>::zeros();
        bend[W1X] = 1.0;
        bend[W2X] = 1.0;
        bend[W2] = el.length;
        for g in &el.gauss {
            let rot = heave_pitch_rows(el, g, &strips[k], PitchModel::SectionRotation);
            let twist = heave_pitch_rows(el, g, &strips[k], PitchModel::ElasticTwist);
            let delta = |rows: &nalgebra::SMatrix<f64, 2, 14>, q: &nalgebra::SVector<f64, 14>| (rows.row(1) * q)[0];
            let heave = |rows: &nalgebra::SMatrix<f64, 2, 14>, q: &nalgebra::SVector<f64, 14>| (rows.row(0) * q)[0];
            assert!((delta(&rot, &pitch) + c).abs() < 1e-12, "rotation, pitch: δ {}", delta(&rot, &pitch));
            assert!((delta(&twist, &pitch) + c).abs() < 1e-12, "twist, pitch: δ {}", delta(&twist, &pitch));
            assert!((delta(&rot, &bend) - s).abs() < 1e-12, "rotation, bending: δ {} vs sin Λ {s}", delta(&rot, &bend));
            assert!(delta(&twist, &bend).abs() < 1e-12, "twist, bending: δ {}", delta(&twist, &bend));
            for q in [&pitch, &bend] {
                assert!((heave(&rot, q) - heave(&twist, q)).abs() < 1e-12);
            }
            checked += 1;
        }
    }
    assert!(checked >= 12);
}

fn rejected_with(v: &serde_json::Value, key: &str) -> String {
    match Case::from_json(&v.to_string()) {
        Err(Error::Input { field, message }) => {
            assert_eq!(field, key, "{message}");
            message
        }
        other => panic!("expected an error naming {key}, got {other:?}"),
    }
}

#[test]
fn bad_or_contradictory_keys_are_named() {
    let base = sr3_json();
    let mut v = base.clone();
    v["operating"]["altitude_m"] = serde_json::json!(10668.0);
    assert!(rejected_with(&v, "operating.altitude_m").contains("only one"));
    let mut v = with_tunnel(base.clone());
    v["operating"]["air_density"] = serde_json::json!(1.0);
    rejected_with(&v, "operating.wind_tunnel");
    let mut v = with_tunnel(base.clone());
    v["operating"]["altitude_m"] = serde_json::json!(0.0);
    rejected_with(&v, "operating.altitude_m");
    let mut v = base.clone();
    v["operating"].as_object_mut().unwrap().remove("speed_of_sound");
    rejected_with(&v, "operating.speed_of_sound");
    let mut v = base.clone();
    let o = v["operating"].as_object_mut().unwrap();
    o.remove("speed_of_sound");
    o.remove("air_density");
    assert!(rejected_with(&v, "operating.air_density").contains("altitude_m"));
    let mut v = base.clone();
    v["operating"].as_object_mut().unwrap().remove("air_density");
    v["operating"]["altitude_m"] = serde_json::json!(-5.0);
    rejected_with(&v, "operating.altitude_m");
    let mut v = with_tunnel(base.clone());
    v["operating"]["wind_tunnel"]["total_pressure_pa"] = serde_json::json!(-1.0);
    rejected_with(&v, "operating.wind_tunnel.total_pressure_pa");
    let mut v = with_tunnel(base.clone());
    v["operating"]["wind_tunnel"]["total_temperature"] = serde_json::json!(288.0);
    rejected_with(&v, "operating.wind_tunnel.total_temperature");
    // A density no flight or tunnel reaches is named at once (99 kg/m³ failed the equilibrium after
    // seconds); 20 kg/m³ and the vacuum limit of the tests are accepted.
    let mut v = base.clone();
    v["operating"]["air_density"] = serde_json::json!(99.0);
    assert!(rejected_with(&v, "operating.air_density").contains("at most 20 kg/m³"));
    for ok in [20.0, 1e-12] {
        v["operating"]["air_density"] = serde_json::json!(ok);
        assert!(Case::from_json(&v.to_string()).is_ok(), "ρ = {ok} refused");
    }
    let mut v = base.clone();
    v["analysis"]["aero_pitch"] = serde_json::json!("twist");
    assert!(rejected_with(&v, "analysis.aero_pitch").contains("elastic_twist"));
    // The subsonic limit is checked when the case loads: a line already beyond it at its first
    // point is refused, naming the key that sets it (a line leaving it higher up is solved up to
    // its last subsonic point: `a_line_leaving_the_subsonic_theory_is_solved_up_to_its_last_subsonic_point`).
    let mut v = base.clone();
    v["operating"]["mach_max"] = serde_json::json!(0.95);
    v["operating"]["mach_min"] = serde_json::json!(0.93);
    assert!(rejected_with(&v, "operating.mach_min").contains("M₀cos Λ"));
    // Both choices round-trip through the case file.
    let mut v = with_tunnel(base);
    v["analysis"]["aero_pitch"] = serde_json::json!("elastic_twist");
    let case = Case::from_json(&v.to_string()).unwrap();
    assert_eq!(case.analysis.aero_pitch, PitchModel::ElasticTwist);
    assert!(matches!(case.operating, Operating::Propeller { wind_tunnel: Some(_), air_density: None, .. }));
    assert_eq!(Case::from_json(&case.to_json()).unwrap(), case);
}

/// A line whose top leaves the subsonic cascade theory (SR-3 with mach_max 0.95) loads; the user
/// is told at once, with `operating.mach_max` named, and the line is solved up to its last point
/// with every station subsonic. Checked against M₀cos Λ = √(V² + (Ωr)²) cos Λ / a evaluated here
/// from the case file's stations (V = M a, Ω = πV/(JR), fixed air): every kept point is below 1
/// at every station, the next grid point is not; the flutter solution has the kept points and
/// names the cut first among its range warnings.
#[test]
fn a_line_leaving_the_subsonic_theory_is_solved_up_to_its_last_subsonic_point() {
    let mut v = sr3_json();
    v["operating"]["mach_max"] = serde_json::json!(0.95);
    v["operating"]["speeds"] = serde_json::json!(12);
    let case = Case::from_json(&v.to_string()).expect("a line leaving the subsonic theory loads");
    let problem = case.to_problem().unwrap();
    let cut = problem.line_cut().expect("the cut is reported when the case loads");
    assert!(cut.starts_with("operating.mach_max: ") && cut.contains("M₀cos Λ"), "{cut}");
    let o = &v["operating"];
    let (j, a, m0, m1, n) =
        (o["advance_ratio"].as_f64().unwrap(), o["speed_of_sound"].as_f64().unwrap(), o["mach_min"].as_f64().unwrap(), 0.95, 12);
    let tip = v["blade"]["tip_radius"].as_f64().unwrap();
    let max_effective = |m: f64| {
        let speed = m * a;
        let omega = std::f64::consts::PI * speed / (j * tip);
        v["blade"]["stations"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| {
                let (r, sweep) = (s["radius"].as_f64().unwrap(), s["sweep_deg"].as_f64().unwrap());
                (speed * speed + (omega * r).powi(2)).sqrt() * sweep.to_radians().cos() / a
            })
            .fold(0.0f64, f64::max)
    };
    let grid: Vec<f64> = (0..n).map(|i| m0 + (m1 - m0) * i as f64 / (n - 1) as f64).collect();
    let line = propflutter::flutter::operating::operating_line(&problem);
    let kept = line.len();
    assert!(kept >= 2 && kept < n, "kept {kept} of {n} points");
    for (p, m) in line.iter().zip(&grid) {
        assert!((p.mach - m).abs() < 1e-12);
        assert!(max_effective(*m) < 1.0, "kept M {m}: M₀cos Λ {}", max_effective(*m));
    }
    assert!(max_effective(grid[kept]) >= 1.0, "dropped M {}: M₀cos Λ {}", grid[kept], max_effective(grid[kept]));
    let limit = problem.subsonic_mach_limit().unwrap();
    assert!(max_effective(limit) < 1.0 && max_effective(limit + 1e-5) >= 1.0, "limit M {limit}");
    let session =
        propflutter::flutter::FlutterSession::with_phases(&problem, propflutter::flutter::aero_line::default_settings(&problem), &[0.0])
            .unwrap();
    let sol = session.solve(30.0).unwrap();
    assert_eq!(sol.phases[0].speeds.len(), kept);
    assert_eq!(sol.validity.warnings.first(), Some(&cut));
}
