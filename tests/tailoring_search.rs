//! The tailoring search with frequency placement (docs/method/tailoring-search.md) on constructed
//! objectives whose answer is known, and on SR-3 against a dense scan of its own search space.

use propflutter::flutter::Verdict;
use propflutter::prelude::preset;
use propflutter::studies::tailoring_search::{placement, search, tailoring_search, Candidate, Placement, SearchSettings};

/// A candidate at `x` with onset `onset` (None: complete no flutter) and feasibility `feasible`.
fn candidate(x: f64, onset: Option<f64>, feasible: bool) -> Candidate {
    Candidate {
        fiber_deg: x,
        feasible,
        placement: Placement { frequencies_hz: vec![], labels: vec![], closest: None, violations: vec![] },
        verdict: if onset.is_some() { Verdict::Flutter } else { Verdict::NoFlutter },
        onset_mach: onset,
        onset_mode: onset.map(|_| 1),
        onset_sigma_deg: onset.map(|_| 0.0),
        required_damping_estimate: Some(0.0),
        first_unknown_mach: None,
    }
}

/// A smooth objective with its peak at 20° and the constraint removing (12°, 28°): the constrained
/// optimum is at the edge, 12° or 28° (equal), and the search ends within its last step (1.25°)
/// of one of them, feasible; the unconstrained optimum is the peak.
#[test]
fn a_constraint_that_removes_the_peak_moves_the_optimum_to_its_edge() {
    let onset = |x: f64| 0.8 - ((x - 20.0) / 100.0).powi(2);
    let mut eval = |x: f64| Ok(candidate(x, Some(onset(x)), !(x > 12.0 && x < 28.0)));
    let (all, optimum, unconstrained) = search(-90.0, 90.0, 10.0, 1.0, &mut eval).unwrap();
    let o = optimum.unwrap();
    assert!(o.feasible);
    assert!((o.fiber_deg - 12.0).abs() <= 1.25 || (o.fiber_deg - 28.0).abs() <= 1.25, "optimum at {}", o.fiber_deg);
    assert!(o.onset_mach.unwrap() > onset(10.0), "no better than the best feasible grid point");
    assert_eq!(unconstrained.unwrap().fiber_deg, 20.0);
    // 19 grid angles and a few pattern steps, each angle once.
    assert!(all.len() <= 19 + 12, "{} evaluations", all.len());
    let mut xs: Vec<f64> = all.iter().map(|c| c.fiber_deg).collect();
    xs.dedup();
    assert_eq!(xs.len(), all.len());
}

/// Whatever the objective, the result is at least as good as every feasible point of the coarse
/// grid (the search never misses a better point of its own grid), on rough multimodal objectives
/// with scattered infeasible angles.
#[test]
fn the_result_is_never_worse_than_a_feasible_grid_point() {
    for seed in 0..40u64 {
        let f = move |x: f64| {
            let s = seed as f64;
            0.6 + 0.1 * (0.07 * x + s).sin() + 0.05 * (0.31 * x + 2.0 * s).cos() + 0.02 * (1.3 * x * (1.0 + 0.1 * s)).sin()
        };
        let feasible = move |x: f64| ((x * 7.0 + seed as f64 * 13.0).sin() * 1e4).fract().abs() > 0.3;
        let mut eval = |x: f64| Ok(candidate(x, Some(f(x)), feasible(x)));
        let (_, optimum, _) = search(-90.0, 90.0, 15.0, 1.0, &mut eval).unwrap();
        let grid_best = (0..=12).map(|i| -90.0 + 15.0 * i as f64).filter(|&x| feasible(x)).map(f).fold(f64::NEG_INFINITY, f64::max);
        match optimum {
            Some(o) => assert!(o.onset_mach.unwrap() >= grid_best, "seed {seed}: {} < {grid_best}", o.onset_mach.unwrap()),
            None => assert_eq!(grid_best, f64::NEG_INFINITY, "seed {seed}: a feasible grid point was missed"),
        }
    }
}

/// The order of the objective: a complete no-flutter beats any onset, and between two the smaller
/// required damping wins; an incomplete solve counts only as far as it is known.
#[test]
fn the_objective_ranks_what_is_known() {
    let flutter = |m| candidate(0.0, Some(m), true);
    let mut free = candidate(0.0, None, true);
    let mut free_costly = free.clone();
    free.required_damping_estimate = Some(0.0);
    free_costly.required_damping_estimate = Some(0.02);
    let mut unknown = candidate(0.0, None, true);
    unknown.verdict = Verdict::Incomplete;
    unknown.first_unknown_mach = Some(0.5);
    let mut possibly_earlier = flutter(0.7);
    possibly_earlier.verdict = Verdict::FlutterPossiblyEarlier;
    possibly_earlier.first_unknown_mach = Some(0.45);
    assert!(free.better_than(&free_costly) && free_costly.better_than(&flutter(0.79)));
    assert!(flutter(0.6).better_than(&unknown) && unknown.better_than(&flutter(0.4)));
    assert!(flutter(0.5).better_than(&possibly_earlier), "an onset with unknowns below it counts from the first unknown");
}

/// The placement against engine orders: at 6000 rpm (1P = 100 Hz), with a 10 % margin, 105 Hz breaks
/// 1P, 150 Hz clears 1P and 2P by 50 % and 25 %, 390 Hz breaks 4P (2.5 %); a 1F minimum.
#[test]
fn placement_against_engine_orders() {
    let s = SearchSettings {
        from_deg: 0.0,
        to_deg: 0.0,
        step_deg: 1.0,
        resolution_deg: 1.0,
        frequency_margin: 0.1,
        orders: vec![1, 2, 3, 4],
        rpm: 6000.0,
        min_flap_hz: Some(120.0),
    };
    let labels = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let p = placement(&[105.0, 150.0, 390.0], &labels(&["1F", "1L", "1T"]), &s);
    assert_eq!(p.violations.len(), 3, "{:?}", p.violations);
    assert!(p.violations[0].contains("1F") && p.violations[0].contains("1P"));
    assert!(p.violations[1].contains("4P"));
    assert!(p.violations[2].contains("below 120.0 Hz"));
    let (label, order, d) = p.closest.unwrap();
    assert_eq!((label.as_str(), order), ("1T", 4));
    assert!((d - 0.025).abs() < 1e-12);
    let ok = placement(&[150.0, 250.0], &labels(&["1F", "1L"]), &SearchSettings { min_flap_hz: None, ..s });
    assert!(ok.violations.is_empty(), "{:?}", ok.violations);
}

/// SR-3 over Λ_F = 0…60°: the search (30° grid, resolution 7.5°) agrees with a dense scan of its own
/// search space (every 7.5°): its optimum is the scan's best feasible angle or within one resolution
/// step of it with an objective no worse than the scan's next best. About 3 minutes.
#[test]
#[ignore = "slow tier: two SR-3 searches (about 3 minutes)"]
fn sr3_search_agrees_with_a_dense_scan() {
    let problem = preset("sr3").unwrap().to_problem().unwrap();
    let top = propflutter::flutter::operating::operating_line(&problem).last().unwrap().rpm;
    let settings = SearchSettings {
        from_deg: 0.0,
        to_deg: 60.0,
        step_deg: 30.0,
        resolution_deg: 7.5,
        frequency_margin: 0.1,
        orders: vec![1, 2, 3, 4],
        rpm: top,
        min_flap_hz: None,
    };
    let found = tailoring_search(&problem, &settings).unwrap();
    let dense = tailoring_search(&problem, &SearchSettings { step_deg: 7.5, ..settings.clone() }).unwrap();
    assert_eq!(dense.candidates.len(), 9);
    eprintln!(
        "search: {:?} in {} solves; dense: {:?}",
        found.optimum.as_ref().map(|c| (c.fiber_deg, c.onset_mach)),
        found.evaluations,
        dense.optimum.as_ref().map(|c| (c.fiber_deg, c.onset_mach))
    );
    match (&found.optimum, &dense.optimum) {
        (Some(a), Some(b)) => {
            assert!(!b.better_than(a) || (a.fiber_deg - b.fiber_deg).abs() <= settings.resolution_deg, "search {a:?}, dense {b:?}");
        }
        (None, None) => {}
        (a, b) => panic!("search {a:?}, dense {b:?}"),
    }
}
