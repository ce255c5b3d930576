//! Flutter validation: the Goland wing (beam-model.md §4.6), p-k at zero airspeed, convergence
//! with the number of modes, independence of the σ ordering, the k-table interpolation.

use propflutter::aero::strip::AeroSettings;
use propflutter::case::{preset, Case, Operating};
use propflutter::flutter::aero_table::{aero_database, default_settings, interblade_phases, interpolate};
use propflutter::flutter::{modal_line, pk_line, FlutterSession};

#[test]
fn goland_wing_flutters_at_137_m_s_and_70_rad_s() {
    // Reference (V-g, exact Theodorsen strip theory): 136.95 m/s, 70.02 rad/s at ρ = 1.225 kg/m³.
    let case = preset("goland").unwrap();
    let sol = FlutterSession::new(&case).unwrap().solve(0.0).unwrap();
    let onset = sol.onset.expect("Goland must flutter in 20 … 200 m/s");
    let (ev, ew) = ((onset.speed_m_s / 136.95 - 1.0).abs(), (onset.frequency_rad_s / 70.02 - 1.0).abs());
    eprintln!("Goland: {:.2} m/s ({:.2e}), {:.2} rad/s ({:.2e}), mode {} ({})", onset.speed_m_s, ev, onset.frequency_rad_s, ew, onset.mode, sol.labels[onset.mode - 1]);
    assert!(ev < 0.02, "flutter speed {}", onset.speed_m_s);
    assert!(ew < 0.03, "flutter frequency {}", onset.frequency_rad_s);
    assert!(!onset.at_range_start);
}

#[test]
fn goland_flutter_point_settles_with_modes() {
    // Beyond 6 modes the flutter point moves by less than 1 %.
    let case = preset("goland").unwrap();
    let session = FlutterSession::new(&case).unwrap();
    let mut speeds = Vec::new();
    for m in [6usize, 8, 10] {
        let mut s = session.clone();
        s.case.analysis.modes = m;
        speeds.push(s.solve(0.0).unwrap().onset.unwrap().speed_m_s);
    }
    eprintln!("Goland onset with 6/8/10 modes: {speeds:?}");
    for v in &speeds[1..] {
        assert!((v / speeds[0] - 1.0).abs() < 0.01, "{speeds:?}");
    }
}

#[test]
fn pk_at_zero_airspeed_gives_the_structural_eigenvalues() {
    // With the air removed the p-k roots are p = iω_r of the in-vacuo modes (no Coriolis: a wing).
    let mut case = preset("goland").unwrap();
    if let Operating::Wing { air_density, .. } = &mut case.operating {
        *air_density = 1e-12;
    }
    let session = FlutterSession::new(&case).unwrap();
    let (labels, modal) = modal_line(&case, 0.0, &session.db).unwrap();
    let sol = pk_line(&labels, &modal, &session.db, &[0], 0.0).unwrap();
    for (i, sp) in sol.phases[0].speeds.iter().enumerate() {
        for (r, root) in sp.roots.iter().enumerate() {
            let w = modal[i].omega[r];
            assert!((root.p[1] - w).abs() < 1e-6 * w, "speed {i}, mode {r}: {} vs {w}", root.p[1]);
            assert!(root.p[0].abs() < 1e-6 * w, "speed {i}, mode {r}: Re p = {}", root.p[0]);
        }
    }
    assert!(sol.onset.is_none());
}

fn small_sr3() -> Case {
    let mut case = preset("sr3").unwrap();
    if let Operating::Propeller { speeds, mach_min, mach_max, .. } = &mut case.operating {
        *speeds = 5;
        *mach_min = 0.4;
        *mach_max = 0.75;
    }
    case
}

#[test]
fn results_do_not_depend_on_the_order_of_the_phases() {
    let case = small_sr3();
    let settings = default_settings(&case);
    let sig = interblade_phases(8);
    let forward = [sig[1], sig[3], sig[6]];
    let backward = [sig[6], sig[3], sig[1]];
    let fw = FlutterSession::with_phases(&case, settings, &forward).unwrap().solve(10.0).unwrap();
    let bw = FlutterSession::with_phases(&case, settings, &backward).unwrap().solve(10.0).unwrap();
    for (i, j) in [(0usize, 2usize), (1, 1), (2, 0)] {
        let (a, b) = (&fw.phases[i], &bw.phases[j]);
        assert_eq!(a.sigma_deg, b.sigma_deg);
        for (sa, sb) in a.speeds.iter().zip(&b.speeds) {
            for (ra, rb) in sa.roots.iter().zip(&sb.roots) {
                assert!((ra.p[0] - rb.p[0]).abs() < 1e-9 * ra.p[1].abs() && (ra.p[1] - rb.p[1]).abs() < 1e-9 * ra.p[1].abs());
            }
        }
    }
    assert_eq!(fw.onset.map(|o| o.speed_m_s), bw.onset.map(|o| o.speed_m_s));
}

#[test]
fn sr3_modes_beyond_six_move_the_boundary_by_less_than_one_percent() {
    let case = small_sr3();
    let session = FlutterSession::new(&case).unwrap();
    let mut damping = Vec::new();
    for m in [6usize, 8] {
        let mut s = session.clone();
        s.case.analysis.modes = m;
        let sol = s.solve(0.0).unwrap();
        // Least-stable Re p of mode 1 at the last speed over all σ.
        let g = sol.phases.iter().map(|p| p.speeds.last().unwrap().roots[0].p[0]).fold(f64::NEG_INFINITY, f64::max);
        let w = sol.phases[0].speeds.last().unwrap().roots[0].p[1];
        damping.push((g, w, sol.onset.map(|o| o.speed_m_s)));
    }
    eprintln!("SR-3 (0°) mode 1 with 6 / 8 modes: {damping:?}");
    let (a, b) = (damping[0], damping[1]);
    assert!((a.1 / b.1 - 1.0).abs() < 0.01, "frequency moved: {damping:?}");
    assert!((a.0 - b.0).abs() < 0.01 * a.1, "damping moved by more than 1 % of ω: {damping:?}");
    if let (Some(x), Some(y)) = (a.2, b.2) {
        assert!((x / y - 1.0).abs() < 0.01, "onset moved: {damping:?}");
    }
}

#[test]
fn k_table_interpolation_is_accurate() {
    // The p-k loop interpolates tabulated coefficients in ln k: check against direct evaluation
    // between grid points on SR-3 strips (cascade) and the Goland strip (Theodorsen).
    for (name, settings) in [("sr3", AeroSettings::default()), ("goland", default_settings(&preset("goland").unwrap()))] {
        let case = preset(name).unwrap();
        let sig = [interblade_phases(case.blade.blades)[case.blade.blades / 2]];
        let db = aero_database(&case, settings, &sig).unwrap();
        let pa = &db.points[db.points.len() / 2];
        // Stated range: k ≤ 0.6, where the first flutter modes of SR-3 lie on the outboard strips.
        let mut worst: f64 = 0.0;
        let mut worst_above: f64 = 0.0;
        for (s, t) in pa.strips.iter().zip(&pa.tables[0]).step_by(3) {
            if s.tip_loss <= 0.0 {
                continue;
            }
            for i in 0..db.k_grid.len() - 1 {
                let k = (db.k_grid[i] * db.k_grid[i + 1]).sqrt();
                let (exact, near) = s.coefficients(k, sig[0], &settings).unwrap();
                if near {
                    continue;
                }
                let got = interpolate(&db.ln_k_grid, &t.coefficients, k);
                let scale = exact.l_h.norm() + exact.l_delta.norm() + exact.m_h.norm() + exact.m_delta.norm();
                let err = (got.l_h - exact.l_h).norm() + (got.l_delta - exact.l_delta).norm() + (got.m_h - exact.m_h).norm() + (got.m_delta - exact.m_delta).norm();
                if k <= 0.6 {
                    worst = worst.max(err / scale);
                } else {
                    worst_above = worst_above.max(err / scale);
                }
            }
        }
        eprintln!("{name}: worst relative interpolation error {worst:.2e} for k ≤ 0.6, {worst_above:.2e} above");
        assert!(worst < 5e-3, "{name}: {worst}");
    }
}

#[test]
fn tabulated_aerodynamics_agree_with_exact_evaluation() {
    // The p-k loop interpolates tabulated coefficients; solving Smith's theory at every trial
    // frequency instead must give the same roots for the first two modes (local k ≲ 0.6, where
    // the table is accurate). Higher modes sit at larger k, where the table is coarse: their
    // frequencies differ by up to a few per cent (README, Limitations).
    let case = small_sr3();
    let sig = interblade_phases(8);
    let session = FlutterSession::with_phases(&case, default_settings(&case), &[sig[2], sig[4], sig[6]]).unwrap();
    let (table, exact) = (session.solve(15.0).unwrap(), session.solve_exact(15.0).unwrap());
    let mut d = Vec::new();
    for (pt, pe) in table.phases.iter().zip(&exact.phases) {
        for (st, se) in pt.speeds.iter().zip(&pe.speeds) {
            for (rt, re) in st.roots.iter().zip(&se.roots).take(2) {
                if rt.converged && re.converged {
                    d.push((rt.p[0] - re.p[0]).abs() / re.p[1].abs());
                    assert!((rt.p[1] / re.p[1] - 1.0).abs() < 0.02, "frequency {} vs {}", rt.p[1], re.p[1]);
                }
            }
        }
    }
    d.sort_by(f64::total_cmp);
    let (median, p90) = (d[d.len() / 2], d[d.len() * 9 / 10]);
    eprintln!("table vs exact: {} roots, median |ΔRe p|/ω {median:.1e}, 90th percentile {p90:.1e}, max {:.1e}", d.len(), d[d.len() - 1]);
    assert!(median < 2e-3 && p90 < 2e-2);
}
