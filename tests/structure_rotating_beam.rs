//! Rotating uniform cantilever: Wright et al. (1982) table (docs/method/beam-model.md §4.1), the lag identity
//! ω_lag² = ω_flap² − Ω², Southwell coefficients, element convergence.

use propflutter::prelude::{preset, Case};
use propflutter::structure::{linearise, natural_modes, solve_equilibrium, BladeModel, Mode, NewtonSettings};

fn uniform(elements: usize, hub: f64) -> Case {
    let mut c = preset("uniform-beam").unwrap();
    c.analysis.elements = elements;
    c.blade.root_radius = hub;
    c.blade.tip_radius = 1.0 + hub;
    c.blade.stations[0].radius = hub;
    c.blade.stations[1].radius = 1.0 + hub;
    c
}

fn modes(case: &Case, omega: f64, count: usize) -> Vec<Mode> {
    let model = BladeModel::from_case(case, 0.0).unwrap();
    let eq = solve_equilibrium(&model, omega, None, &NewtonSettings::default()).unwrap();
    natural_modes(&linearise(&model, &eq), count).unwrap()
}

fn kind(modes: &[Mode], letter: char) -> Vec<f64> {
    modes.iter().filter(|m| m.label.ends_with(letter)).map(|m| m.omega).collect()
}

const WRIGHT_FLAP: [(f64, [f64; 4]); 6] = [
    (0.0, [3.5160, 22.0345, 61.6972, 120.9020]),
    (2.0, [4.1373, 22.6149, 62.2732, 121.4968]),
    (4.0, [5.5850, 24.2733, 63.9668, 123.2616]),
    (6.0, [7.3604, 26.8091, 66.6839, 126.1405]),
    (8.0, [9.2568, 29.9954, 70.2930, 130.0491]),
    (10.0, [11.2023, 33.6404, 74.6493, 134.8842]),
];

#[test]
fn wright_flap_table_to_0_1_percent() {
    let case = uniform(24, 0.0);
    let mut worst: f64 = 0.0;
    for (omega, reference) in WRIGHT_FLAP {
        let m = modes(&case, omega, 14);
        let flap = kind(&m, 'F');
        for (k, r) in reference.iter().enumerate() {
            let err = (flap[k] - r).abs() / r;
            worst = worst.max(err);
            assert!(err < 1e-3, "Ω̄ = {omega}, flap mode {}: {} vs {r} ({:.2e})", k + 1, flap[k], err);
        }
    }
    eprintln!("Wright flap table: worst relative error {worst:.2e}");
}

#[test]
fn lag_is_flap_softened_by_omega_squared() {
    // Uniform beam with EI_lag = EI_flap, no Coriolis: ω_lag² = ω_flap² − Ω² (docs/method/beam-model.md §4.1).
    let case = uniform(16, 0.0);
    for omega in [2.0, 6.0, 10.0] {
        let m = modes(&case, omega, 14);
        let (flap, lag) = (kind(&m, 'F'), kind(&m, 'L'));
        for k in 0..3 {
            let expected = (flap[k] * flap[k] - omega * omega).sqrt();
            let err = (lag[k] - expected).abs() / expected;
            assert!(err < 1e-6, "Ω̄ = {omega}, lag {}: {} vs {expected}", k + 1, lag[k]);
        }
    }
    // And the table of §4.1 at Ω̄ = 10: 5.0490, 32.1197, 73.9765.
    let m = modes(&uniform(24, 0.0), 10.0, 14);
    for (k, r) in [5.0490, 32.1197, 73.9765].iter().enumerate() {
        let lag = kind(&m, 'L');
        assert!((lag[k] - r).abs() / r < 1e-3, "lag {}: {} vs {r}", k + 1, lag[k]);
    }
}

#[test]
fn southwell_coefficients() {
    // ω² ≈ ω₀² + KΩ² at small Ω; K from docs/method/beam-model.md §4.1 for hub radius e/L = 0 and 0.1.
    for (hub, k_ref) in [(0.0, [1.1933, 6.4782, 17.8595]), (0.1, [1.3504, 7.3429, 20.3547])] {
        let case = uniform(24, hub);
        let w0 = kind(&modes(&case, 0.0, 14), 'F');
        let om = 0.05;
        let w1 = kind(&modes(&case, om, 14), 'F');
        for k in 0..3 {
            let kk = (w1[k] * w1[k] - w0[k] * w0[k]) / (om * om);
            assert!((kk - k_ref[k]).abs() / k_ref[k] < 2e-3, "hub {hub}, K{} = {kk} vs {}", k + 1, k_ref[k]);
        }
    }
}

#[test]
fn converges_with_element_count() {
    // The error of the second flap frequency at Ω̄ = 6 falls as elements are added.
    let reference = 26.8091;
    let errs: Vec<f64> =
        [2usize, 4, 8, 16].iter().map(|&n| (kind(&modes(&uniform(n, 0.0), 6.0, 14), 'F')[1] - reference).abs() / reference).collect();
    eprintln!("2F error at Ω̄ = 6 for 2, 4, 8, 16 elements: {errs:?}");
    for w in errs.windows(2) {
        assert!(w[1] < w[0], "not converging: {errs:?}");
    }
    assert!(errs[3] < 1e-3);
}
