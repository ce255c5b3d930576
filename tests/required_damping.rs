//! The structural damping a blade needs for no flutter up to the line's top (docs/method/flutter.md
//! §4), against an independent path: a case written with that damping as its own
//! `analysis.structural_damping`, set up and solved from scratch (its modal line built with the
//! damping, not shifted from the undamped one), must find no flutter; the V-g estimate, which the
//! page draws, must lie below the need where the coupled roots' damping follows ζ_s less than one to
//! one, and a case at the estimate must still flutter.

use propflutter::flutter::Verdict;
use propflutter::prelude::{preset, AeroEvaluation, FlutterSession, TailoringRow};

#[test]
fn the_verified_required_damping_frees_the_line_of_flutter_and_the_estimate_does_not() {
    let fiber = 30.0;
    let case = preset("sr3").unwrap();
    let session = FlutterSession::new(&case.to_problem().unwrap()).unwrap();
    let sol = session.solve(fiber).unwrap();
    assert_eq!(sol.verdict, Verdict::Flutter);
    let required = session.required_damping(fiber, &sol, AeroEvaluation::Approximant).unwrap();
    let least = sol.least_damping.unwrap().damping_ratio;
    assert!((required.estimate - (-least)).abs() < 1e-15, "estimate {} vs −ζ_least {}", required.estimate, -least);
    let verified = required.damping_ratio.expect("verified within the solves spent");
    assert!(verified > required.estimate, "verified {verified} not above the estimate {}", required.estimate);
    assert!(required.solves <= 4);
    assert_eq!(required.g, Some(2.0 * verified));

    // The row the map and the CLI report carries the same estimate.
    let row = TailoringRow::of(&sol);
    assert_eq!(row.least_damping_ratio, Some(least));
    assert_eq!(row.required_damping_estimate, Some(required.estimate));

    let solve_with_damping = |zeta: f64| {
        let mut c = case.clone();
        c.analysis.structural_damping = zeta;
        FlutterSession::new(&c.to_problem().unwrap()).unwrap().solve(fiber).unwrap()
    };
    let at_need = solve_with_damping(verified);
    assert_eq!(at_need.verdict, Verdict::NoFlutter, "ζ_s = {verified}: {:?}", at_need.onset);
    assert!(at_need.least_damping.unwrap().damping_ratio > 0.0);
    let at_estimate = solve_with_damping(required.estimate);
    assert_eq!(at_estimate.verdict, Verdict::Flutter, "the estimate ζ_s = {} already frees the line", required.estimate);
    eprintln!(
        "SR-3 Λ_F = {fiber}°: ζ_least {least:.4}, estimate {:.4}, verified {verified:.4} in {} solves; least ζ at the need {:.2e}, at the estimate {:.2e}",
        required.estimate,
        required.solves,
        at_need.least_damping.unwrap().damping_ratio,
        at_estimate.least_damping.unwrap().damping_ratio
    );
}

#[test]
fn rows_of_disjoint_phases_merge_to_the_least_damping_and_the_largest_estimate() {
    let row = |sigma: f64, least: Option<f64>| TailoringRow {
        fiber_deg: 10.0,
        sigma_deg: vec![sigma],
        onset_mach: vec![None],
        onset_mode: vec![None],
        unresolved: vec![false],
        least_damping_ratio: least,
        required_damping_estimate: least.map(|z: f64| (-z).max(0.0)),
        required_damping: None,
    };
    let merged = TailoringRow::merge(vec![row(90.0, Some(-0.02)), row(0.0, Some(0.01)), row(180.0, None)]).unwrap();
    assert_eq!(merged.sigma_deg, vec![0.0, 90.0, 180.0]);
    assert_eq!(merged.least_damping_ratio, Some(-0.02));
    assert_eq!(merged.required_damping_estimate, Some(0.02));
    let none = TailoringRow::merge(vec![row(0.0, None)]).unwrap();
    assert_eq!((none.least_damping_ratio, none.required_damping_estimate), (None, None));
}

/// The page solves the onset at the margin level one phase per worker message
/// (`solve_phases_at_damping`, rows joined by `TailoringRow::merge`); the CLI solves every phase
/// at once (`Margins::onset`). Both must give the same onset.
#[test]
fn the_margin_onset_solved_phase_by_phase_is_the_one_solved_at_once() {
    let fiber = 30.0;
    let problem = preset("sr3").unwrap().to_problem().unwrap();
    let margin = problem.settings.margin_damping;
    let session = FlutterSession::new(&problem).unwrap();
    let sol = session.solve_with_margins(fiber, AeroEvaluation::Approximant).unwrap();
    let at_once = sol.margins.unwrap().onset.expect("SR-3 at 30° flutters at the margin level");
    let parts: Vec<TailoringRow> = (0..session.db.sigmas.len())
        .map(|ph| TailoringRow::of(&session.solve_phases_at_damping(fiber, &[ph], margin, AeroEvaluation::Approximant).unwrap()))
        .collect();
    let row = TailoringRow::merge(parts).unwrap();
    let (j, mach) = row
        .onset_mach
        .iter()
        .enumerate()
        .filter_map(|(j, m)| m.map(|m| (j, m)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("an onset in the merged row");
    assert_eq!(mach.to_bits(), at_once.mach.to_bits(), "phase by phase {mach} vs at once {}", at_once.mach);
    assert_eq!(row.sigma_deg[j], at_once.sigma_deg);
    assert_eq!(row.onset_mode[j], Some(at_once.mode));
    assert!(!row.unresolved.iter().any(|&u| u));
    eprintln!("SR-3 Λ_F = {fiber}°, ζ_m = {margin}: onset M {mach:.4}, σ {}°, mode {}", at_once.sigma_deg, at_once.mode);
}
