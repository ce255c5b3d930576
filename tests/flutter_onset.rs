//! The flutter onset as a property of the blade (docs/method/flutter.md §3): the interpolated
//! aerodynamics and Smith's theory solved at every trial frequency give the same onset; the onset
//! does not depend on the grid of speeds; a crossing is located to 1e-4 in flight Mach; a band
//! narrower than the grid spacing is found.

use propflutter::flutter::aero_line::default_settings;
use propflutter::input::Operating;
use propflutter::prelude::{preset, AeroEvaluation, Case, FlutterSession, FlutterSolution};
use propflutter::units::growth;

fn sr3_with_speeds(n: usize) -> Case {
    let mut case = preset("sr3").unwrap();
    if let Operating::Propeller { speeds, .. } = &mut case.operating {
        *speeds = n;
    }
    case
}

fn describe(sol: &FlutterSolution) -> String {
    match sol.onset {
        Some(o) => format!("mode {} ({}) σ {:.0}° M {:.4}", o.mode, sol.labels[o.mode - 1], o.sigma_deg, o.mach),
        None => "no flutter".into(),
    }
}

/// Same first onset (mode and σ, or both none) and |ΔM| ≤ `tolerance`.
fn assert_same_onset(a: &FlutterSolution, b: &FlutterSolution, tolerance: f64, what: &str) {
    match (a.onset, b.onset) {
        (None, None) => {}
        (Some(x), Some(y)) => {
            assert_eq!(a.labels[x.mode - 1], b.labels[y.mode - 1], "{what}: {} vs {}", describe(a), describe(b));
            assert!((x.mach - y.mach).abs() <= tolerance, "{what}: {} vs {}", describe(a), describe(b));
        }
        _ => panic!("{what}: {} vs {}", describe(a), describe(b)),
    }
}

#[test]
fn interpolated_and_exact_aerodynamics_give_the_same_onset_on_sr3() {
    let case = sr3_with_speeds(25);
    let session = FlutterSession::new(&case.to_problem().unwrap()).unwrap();
    let mut worst = 0.0f64;
    for fiber in [0.0, 15.0, 30.0, 45.0, 60.0] {
        let table = session.solve_with(fiber, AeroEvaluation::Build).unwrap();
        assert!(table.stats.approximants > 0, "Λ_F = {fiber}°: no approximant used, the comparison would be exact against exact");
        let exact = session.solve_exact(fiber).unwrap();
        eprintln!(
            "Λ_F = {fiber:>4}°: interpolated {} | exact {} | {} bands, {} probes",
            describe(&table),
            describe(&exact),
            table.bands.len(),
            table.stats.probes
        );
        assert_same_onset(&table, &exact, 0.005, &format!("Λ_F = {fiber}°"));
        if let (Some(x), Some(y)) = (table.onset, exact.onset) {
            worst = worst.max((x.mach - y.mach).abs());
        }
    }
    eprintln!("worst onset difference, interpolated vs exact: {worst:.1e} in Mach");
}

#[test]
fn the_onset_does_not_depend_on_the_grid_of_speeds() {
    let (coarse, fine) = (
        FlutterSession::new(&sr3_with_speeds(25).to_problem().unwrap()).unwrap(),
        FlutterSession::new(&sr3_with_speeds(37).to_problem().unwrap()).unwrap(),
    );
    let mut worst = 0.0f64;
    for fiber in [0.0, 15.0, 30.0, 45.0, 60.0] {
        let (a, b) = (coarse.solve(fiber).unwrap(), fine.solve(fiber).unwrap());
        eprintln!("Λ_F = {fiber:>4}°: 25 points {} | 37 points {}", describe(&a), describe(&b));
        assert_same_onset(&a, &b, 0.003, &format!("Λ_F = {fiber}°, 25 vs 37 points"));
        if let (Some(x), Some(y)) = (a.onset, b.onset) {
            worst = worst.max((x.mach - y.mach).abs());
        }
    }
    eprintln!("worst onset difference, 25 vs 37 points: {worst:.1e} in Mach");
}

#[test]
fn a_band_narrower_than_the_grid_spacing_is_found() {
    // At Λ_F = 30° the first band (σ = 90°, 1F) is about 0.018 wide in Mach; 13 points are 0.058 apart.
    let (coarse, fine) = (
        FlutterSession::new(&sr3_with_speeds(13).to_problem().unwrap()).unwrap(),
        FlutterSession::new(&sr3_with_speeds(37).to_problem().unwrap()).unwrap(),
    );
    let (a, b) = (coarse.solve(30.0).unwrap(), fine.solve(30.0).unwrap());
    let first = |s: &FlutterSolution| s.bands.first().cloned().expect("a band");
    let (x, y) = (first(&a), first(&b));
    eprintln!(
        "first band, 13 points: σ {}° M {:.4}–{:.4} | 37 points: σ {}° M {:.4}–{:.4}",
        x.sigma_deg, x.from.mach, x.to.mach, y.sigma_deg, y.from.mach, y.to.mach
    );
    assert!(y.to.mach - y.from.mach < 0.058, "the test needs a band narrower than the coarse spacing");
    assert_eq!((x.mode, x.sigma_deg), (y.mode, y.sigma_deg));
    assert!((x.from.mach - y.from.mach).abs() < 1e-3 && (x.to.mach - y.to.mach).abs() < 1e-3);
}

#[test]
fn the_onset_is_located_to_1e_4_in_flight_mach() {
    // Solve the line at exactly M* ∓ 1e-4 around the reported onset M*: the onset's root must be
    // stable just below and unstable just above.
    let session = FlutterSession::new(&sr3_with_speeds(25).to_problem().unwrap()).unwrap();
    let sol = session.solve(30.0).unwrap();
    let o = sol.onset.expect("SR-3 at 30° flutters");
    let label = &sol.labels[o.mode - 1];
    let mut case = sr3_with_speeds(2);
    if let Operating::Propeller { mach_min, mach_max, .. } = &mut case.operating {
        *mach_min = o.mach - 1e-4;
        *mach_max = o.mach + 1e-4;
    }
    let problem = case.to_problem().unwrap();
    let probe =
        FlutterSession::with_phases(&problem, default_settings(&problem), &[o.sigma_deg.to_radians()]).unwrap().solve(30.0).unwrap();
    let r = probe.labels.iter().position(|l| l == label).expect("the onset mode at the probe line");
    let speeds = &probe.phases[0].speeds;
    let (below, above) = (&speeds[0].roots[r], &speeds[1].roots[r]);
    let g = |p: [f64; 2]| growth(num_complex::Complex64::new(p[0], p[1]));
    eprintln!("onset {} σ {}° M {:.5}: Re p = {:.3} at M − 1e-4, {:.3} at M + 1e-4", label, o.sigma_deg, o.mach, below.p[0], above.p[0]);
    assert!(below.converged && above.converged);
    assert!((below.p[1] / (o.frequency_rad_s) - 1.0).abs() < 0.01, "not the onset's root: {} vs {} rad/s", below.p[1], o.frequency_rad_s);
    assert!(g(below.p) < 0.0 && g(above.p) > 0.0);
}

/// Nor on the fibre angle solved before it: a session's next line starts its steady states from
/// the previous line's, so its p-k iterations start a little differently. At SR-3 Λ_F = 70°,
/// σ = 45° the 1F root at M 0.5375 sits next to an acoustic cut-on, where the secant iteration
/// alone failed after a solve at 60° (and the band M 0.524–0.539 was lost) but not on a fresh
/// line; the bracketed search on f(ω) = Im p − ω (`pk.rs`) makes both the same fixed point.
/// Every σ's onset and every root's convergence must agree, fresh and after 60°.
#[test]
fn the_onset_does_not_depend_on_the_fibre_angle_solved_before() {
    let problem = preset("sr3").unwrap().to_problem().unwrap();
    let fresh = FlutterSession::new(&problem).unwrap().solve(70.0).unwrap();
    let session = FlutterSession::new(&problem).unwrap();
    session.solve(60.0).unwrap();
    let after = session.solve(70.0).unwrap();
    for (a, b) in fresh.phases.iter().zip(&after.phases) {
        match (a.onset, b.onset) {
            (Some(x), Some(y)) => assert!((x.mach - y.mach).abs() <= 1e-4, "σ {}°: M {} fresh, {} after 60°", a.sigma_deg, x.mach, y.mach),
            (None, None) => {}
            (x, y) => panic!("σ {}°: onset {:?} fresh, {:?} after 60°", a.sigma_deg, x.map(|o| o.mach), y.map(|o| o.mach)),
        }
    }
    let s45 = &fresh.phases[1];
    assert_eq!(s45.sigma_deg, 45.0);
    assert!(s45.onset.is_some_and(|o| (o.mach - 0.5237).abs() < 1e-3), "the σ 45° band: {:?}", s45.onset.map(|o| o.mach));
    let unconverged = |s: &FlutterSolution| s.phases.iter().flat_map(|p| &p.speeds).flat_map(|v| &v.roots).filter(|r| !r.converged).count();
    assert_eq!(unconverged(&fresh), unconverged(&after));
}
