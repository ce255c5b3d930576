//! Flutter validation: the Goland wing (docs/method/beam-model.md §4.6), p-k at zero airspeed, convergence
//! with the number of modes, independence of the σ ordering, the panel interpolant against exact
//! aerodynamics on whole p-k solutions.

use propflutter::flutter::aero_line::{default_settings, interblade_phases};
use propflutter::flutter::{modal_line, pk_line};
use propflutter::input::Operating;
use propflutter::prelude::{preset, AeroEvaluation, Case, FlutterSession, FlutterSolution};

#[test]
fn goland_wing_flutters_at_137_m_s_and_70_rad_s() {
    // Reference (V-g, exact Theodorsen strip theory): 136.95 m/s, 70.02 rad/s at ρ = 1.225 kg/m³.
    let case = preset("goland").unwrap();
    let sol = FlutterSession::new(&case.to_problem().unwrap()).unwrap().solve(0.0).unwrap();
    let onset = sol.onset.expect("Goland must flutter in 20 … 200 m/s");
    let (ev, ew) = ((onset.speed_m_s / 136.95 - 1.0).abs(), (onset.frequency_rad_s / 70.02 - 1.0).abs());
    eprintln!(
        "Goland: {:.2} m/s ({:.2e}), {:.2} rad/s ({:.2e}), mode {} ({})",
        onset.speed_m_s,
        ev,
        onset.frequency_rad_s,
        ew,
        onset.mode,
        sol.labels[onset.mode - 1]
    );
    assert!(ev < 0.02, "flutter speed {}", onset.speed_m_s);
    assert!(ew < 0.03, "flutter frequency {}", onset.frequency_rad_s);
    assert!(!onset.at_range_start);
}

#[test]
fn goland_flutter_point_settles_with_modes() {
    // Beyond 6 modes the flutter point moves by less than 1 %.
    let case = preset("goland").unwrap();
    let session = FlutterSession::new(&case.to_problem().unwrap()).unwrap();
    let mut speeds = Vec::new();
    for m in [6usize, 8, 10] {
        let mut s = session.clone();
        s.problem.settings.modes = m;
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
    let problem = case.to_problem().unwrap();
    let session = FlutterSession::new(&problem).unwrap();
    let line = modal_line(&problem, 0.0, &session.db).unwrap();
    let sol = pk_line(&problem, &line, &session.db, &[0], 0.0).unwrap();
    for (i, sp) in sol.phases[0].speeds.iter().enumerate() {
        for (r, root) in sp.roots.iter().enumerate() {
            let w = line.points[i].omega[r];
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
    let problem = small_sr3().to_problem().unwrap();
    let settings = default_settings(&problem);
    let sig = interblade_phases(8);
    let forward = [sig[1], sig[3], sig[6]];
    let backward = [sig[6], sig[3], sig[1]];
    let fw = FlutterSession::with_phases(&problem, settings, &forward).unwrap().solve(10.0).unwrap();
    let bw = FlutterSession::with_phases(&problem, settings, &backward).unwrap().solve(10.0).unwrap();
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

/// The page's map rows solve one phase at a time at one fibre angle (the session keeps that
/// angle's structure): the parts, joined, are the solution of all phases at once; an edit of the
/// session's problem is not answered from the kept structure.
#[test]
fn phases_solved_in_turns_join_to_the_whole_solution() {
    let problem = small_sr3().to_problem().unwrap();
    let session = FlutterSession::new(&problem).unwrap();
    let whole = FlutterSession::new(&problem).unwrap().solve(20.0).unwrap();
    let parts: Vec<_> = (0..whole.phases.len()).map(|i| session.solve_phases(20.0, &[i], AeroEvaluation::Approximant).unwrap()).collect();
    let joined = FlutterSolution::merge(parts).unwrap();
    for (a, b) in whole.phases.iter().zip(&joined.phases) {
        for (sa, sb) in a.speeds.iter().zip(&b.speeds) {
            for (ra, rb) in sa.roots.iter().zip(&sb.roots) {
                assert_eq!(ra.p, rb.p, "σ {} at {} m/s", a.sigma_deg, sa.speed_m_s);
            }
        }
    }
    assert_eq!(whole.onset.map(|o| o.mach), joined.onset.map(|o| o.mach));
    let mut edited = session.clone();
    edited.solve_phases(20.0, &[0], AeroEvaluation::Approximant).unwrap();
    edited.problem.settings.modes = 4;
    assert_eq!(edited.solve_phases(20.0, &[0], AeroEvaluation::Approximant).unwrap().phases[0].speeds[0].roots.len(), 4);
}

/// The page's workers solve in stages (the grid roots of each phase, the curves, then the bands
/// mode by mode): the staged solution is the direct one bit for bit, and the curves are its
/// roots with the onset pending (no onset and no bands: not "no flutter").
#[test]
fn a_solve_in_stages_is_the_direct_solve_and_its_curves_are_its_roots() {
    let problem = small_sr3().to_problem().unwrap();
    let phases = [1usize, 3, 5, 7];
    let direct = FlutterSession::new(&problem).unwrap().solve_phases(20.0, &phases, AeroEvaluation::Approximant).unwrap();
    let session = FlutterSession::new(&problem).unwrap();
    let mut staged = session.staged(20.0).unwrap();
    for &ph in &phases {
        staged.solve_grid(&session, ph).unwrap();
    }
    assert!(staged.solve_grid(&session, 8).is_err(), "phase index 8 of 8 accepted");
    let curves = staged.curves(&session).unwrap();
    let mut located = 0;
    while staged.locate_next(&session) {
        located += 1;
    }
    assert_eq!(located, phases.len() * curves.labels.len(), "one call per phase and mode");
    let solution = staged.solution(&session).unwrap();
    assert_eq!(serde_json::to_string(&solution).unwrap(), serde_json::to_string(&direct).unwrap());
    assert!(curves.onset_pending && !solution.onset_pending);
    assert!(curves.onset.is_none() && curves.bands.is_empty() && curves.phases.iter().all(|p| p.onset.is_none()));
    assert!(!solution.bands.is_empty(), "the check needs a solution with bands");
    assert!(serde_json::to_string(&curves).unwrap().contains("\"onset_pending\":true"));
    assert!(!serde_json::to_string(&solution).unwrap().contains("onset_pending"));
    assert_eq!(curves.phases.len(), solution.phases.len());
    for (a, b) in curves.phases.iter().zip(&solution.phases) {
        assert_eq!(a.sigma_deg, b.sigma_deg);
        assert_eq!(serde_json::to_string(&a.speeds).unwrap(), serde_json::to_string(&b.speeds).unwrap());
    }
    assert_eq!(serde_json::to_string(&curves.least_stable).unwrap(), serde_json::to_string(&solution.least_stable).unwrap());
    let merged = FlutterSolution::merge(vec![curves.clone(), solution.clone()]).unwrap();
    assert!(merged.onset_pending, "a merge with a pending part is pending");
}

#[test]
fn sr3_modes_beyond_six_move_the_boundary_by_less_than_one_percent() {
    let case = small_sr3();
    let session = FlutterSession::new(&case.to_problem().unwrap()).unwrap();
    let mut damping = Vec::new();
    for m in [6usize, 8] {
        let mut s = session.clone();
        s.problem.settings.modes = m;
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
fn interpolated_aerodynamics_agree_with_exact_evaluation_for_every_mode() {
    // The whole p-k solution with the approximants (each built as the loop asks) against Smith's
    // theory solved at every trial frequency: every converged root of every mode, k up to ~17 on
    // the inboard strips at low speed.
    let problem = small_sr3().to_problem().unwrap();
    let sig = interblade_phases(8);
    let session = FlutterSession::with_phases(&problem, default_settings(&problem), &[sig[2], sig[4], sig[6]]).unwrap();
    let (table, exact) = (session.solve_with(15.0, AeroEvaluation::Build).unwrap(), session.solve_exact(15.0).unwrap());
    let mut d = Vec::new();
    for (pt, pe) in table.phases.iter().zip(&exact.phases) {
        for (st, se) in pt.speeds.iter().zip(&pe.speeds) {
            for (rt, re) in st.roots.iter().zip(&se.roots) {
                if rt.converged && re.converged {
                    d.push(((rt.p[0] - re.p[0]).abs() / re.p[1].abs(), (rt.p[1] / re.p[1] - 1.0).abs()));
                }
            }
        }
    }
    let (re_max, im_max) = d.iter().fold((0.0f64, 0.0f64), |a, b| (a.0.max(b.0), a.1.max(b.1)));
    eprintln!(
        "approximants vs exact: {} roots, max |ΔRe p|/ω {re_max:.1e}, max |Δω|/ω {im_max:.1e}; {} approximants used",
        d.len(),
        table.stats.approximants
    );
    assert!(d.len() >= 80);
    assert!(table.stats.approximants > 0, "the solve used no approximant: the comparison would be exact against exact");
    assert!(re_max > 0.0 || im_max > 0.0, "identical to the last bit: the approximants were not evaluated");
    assert!(re_max < 1e-4 && im_max < 1e-4, "{re_max:e} {im_max:e}");
    assert_eq!(table.bands.len(), exact.bands.len());
    for (a, b) in table.bands.iter().zip(&exact.bands) {
        assert_eq!((a.mode, a.sigma_deg), (b.mode, b.sigma_deg));
        assert!((a.from.mach - b.from.mach).abs() < 1e-3 && (a.to.mach - b.to.mach).abs() < 1e-3, "{a:?} vs {b:?}");
    }
}

#[test]
fn phases_solved_in_parts_and_merged_equal_the_whole_solution() {
    // What the page does with one worker per core: each solves some σ, the parts are joined.
    let case = small_sr3();
    let session = FlutterSession::new(&case.to_problem().unwrap()).unwrap();
    let whole = session.solve(20.0).unwrap();
    let parts = vec![
        session.solve_phases(20.0, &[0, 2, 4, 6], AeroEvaluation::Approximant).unwrap(),
        session.solve_phases(20.0, &[1, 3, 5, 7], AeroEvaluation::Approximant).unwrap(),
    ];
    let merged = propflutter::flutter::FlutterSolution::merge(parts).unwrap();
    assert_eq!(merged.phases.len(), whole.phases.len());
    for (a, b) in merged.phases.iter().zip(&whole.phases) {
        assert_eq!(a.sigma_deg, b.sigma_deg);
        for (sa, sb) in a.speeds.iter().zip(&b.speeds) {
            for (ra, rb) in sa.roots.iter().zip(&sb.roots) {
                assert!((ra.p[0] - rb.p[0]).abs() <= 1e-9 * rb.p[1].abs() && (ra.p[1] - rb.p[1]).abs() <= 1e-9 * rb.p[1].abs());
            }
        }
    }
    assert_eq!(merged.bands.len(), whole.bands.len());
    assert_eq!(merged.onset.map(|o| (o.mode, o.sigma_deg)), whole.onset.map(|o| (o.mode, o.sigma_deg)));
    assert!(merged.onset.zip(whole.onset).is_none_or(|(a, b)| (a.mach - b.mach).abs() < 1e-9));
    for (a, b) in merged.least_stable.iter().zip(&whole.least_stable) {
        assert_eq!((a.sigma_deg, a.mode), (b.sigma_deg, b.mode));
    }
}

#[test]
fn a_material_edit_keeps_the_aerodynamics() {
    let case = small_sr3();
    let session = FlutterSession::new(&case.to_problem().unwrap()).unwrap();
    session.build_all_approximants().unwrap();
    let mut edited = case.clone();
    if let Some(m) = edited.blade.material.as_mut() {
        m.density *= 1.1;
    }
    edited.blade.fiber_deg = 30.0;
    edited.analysis.modes = 5;
    let reused = session.reuse_for(&edited.to_problem().unwrap()).expect("material, fibre and mode edits keep the aerodynamics");
    assert_eq!(reused.db.built(), session.db.built());
    assert_eq!(reused.db.built().0, reused.db.built().1, "every approximant kept");
    // the reused session solves the edited case exactly as a fresh one does
    let (a, b) = (reused.solve(10.0).unwrap(), FlutterSession::new(&edited.to_problem().unwrap()).unwrap().solve(10.0).unwrap());
    assert_eq!(a.labels.len(), 5);
    for (pa, pb) in a.phases.iter().zip(&b.phases) {
        for (sa, sb) in pa.speeds.iter().zip(&pb.speeds) {
            for (ra, rb) in sa.roots.iter().zip(&sb.roots) {
                assert!((ra.p[1] / rb.p[1] - 1.0).abs() < 1e-6 && (ra.p[0] - rb.p[0]).abs() < 1e-6 * rb.p[1].abs());
            }
        }
    }
    let mut moved = case.clone();
    if let Operating::Propeller { advance_ratio, .. } = &mut moved.operating {
        *advance_ratio *= 1.05;
    }
    assert!(session.reuse_for(&moved.to_problem().unwrap()).is_none(), "a new operating line needs new aerodynamics");
}
