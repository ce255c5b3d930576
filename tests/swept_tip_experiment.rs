//! Rotating aluminium beam with a swept tip: the experiment of Epps & Chandra (J. AHS 41(1), 1996;
//! data as in docs/method/beam-model.md §4.3). An independent, experimental check of the rotating, swept
//! beam: the first three flap-bending frequencies at 0, 500 and 750 rpm for tip sweeps 0–45°.

use propflutter::input::Station;
use propflutter::prelude::{preset, Case};
use propflutter::section::DirectSection;
use propflutter::studies;

const INCH: f64 = 0.0254;
const PSI: f64 = 6894.757;
/// lbf·s²/in⁴ in kg/m³.
const SLUG_PER_IN4: f64 = 175.126_8 / (INCH * INCH * INCH);

/// Straight part 31.5 in from r₀ = 2.5 in, swept tip 6 in; section 1 in × 0.063 in;
/// E = 1.06e7 psi, ν = 0.325, ρ = 2.51e-4 lbf·s²/in⁴; tip swept back by `sweep_deg` in the plane
/// of rotation (pitch 0).
fn beam(sweep_deg: f64) -> Case {
    let (b, h) = (1.0 * INCH, 0.063 * INCH);
    let e = 1.06e7 * PSI;
    let g = e / (2.0 * 1.325);
    let rho = 2.51e-4 * SLUG_PER_IN4;
    let m = rho * b * h;
    let section = DirectSection {
        mass_per_length: m,
        polar_inertia: m * (b * b + h * h) / 12.0,
        flap_inertia: m * h * h / 12.0,
        elastic_axis: 0.5,
        center_of_mass: 0.5,
        ea: Some(e * b * h),
        ei_flap: e * b * h.powi(3) / 12.0,
        ei_lag: Some(e * h * b.powi(3) / 12.0),
        gj: g * b * h.powi(3) / 3.0 * (1.0 - 0.63 * h / b),
        k_flap_twist: 0.0,
        k_ext_twist: 0.0,
        tension_radius_sq: (b * b + h * h) / 12.0,
    };
    let (r0, r_kink) = (2.5 * INCH, 34.0 * INCH);
    let tip = r_kink + 6.0 * INCH * sweep_deg.to_radians().cos();
    let station = |radius: f64, sweep: f64| Station {
        radius,
        chord: b,
        thickness_ratio: 0.0,
        twist_deg: 0.0,
        sweep_deg: sweep,
        section: Some(section.clone()),
    };
    let mut c = preset("uniform-beam").unwrap();
    c.blade.root_radius = r0;
    c.blade.tip_radius = tip;
    c.blade.stations = vec![station(r0, 0.0), station(r_kink, 0.0), station(r_kink + 1e-5, sweep_deg), station(tip, sweep_deg)];
    c.analysis.elements = 48;
    c.analysis.modes = 10;
    c.validate().unwrap();
    c
}

/// Experimental flap-bending frequencies [Hz] (1st, 2nd, 3rd) at 0 / 500 / 750 rpm.
const EXPERIMENT: [(f64, [[f64; 3]; 3]); 4] = [
    (0.0, [[1.4, 10.2, 14.8], [10.3, 25.2, 36.1], [27.7, 47.0, 62.9]]),
    (15.0, [[1.8, 10.1, 14.4], [10.2, 25.2, 34.8], [27.2, 44.4, 55.9]]),
    (30.0, [[1.7, 10.2, 14.9], [10.4, 23.7, 30.7], [26.6, 39.3, 48.6]]),
    (45.0, [[1.6, 10.2, 14.7], [10.4, 21.6, 26.1], [24.8, 35.1, 44.8]]),
];

/// Flap-bending frequencies [Hz] of the model, [sweep][rpm][mode].
fn model() -> Vec<[[f64; 3]; 3]> {
    EXPERIMENT
        .iter()
        .map(|(sweep, _)| {
            let case = beam(*sweep);
            let mut out = [[0.0; 3]; 3];
            for (j, rpm) in [0.0, 500.0, 750.0].into_iter().enumerate() {
                let r = studies::modes_at(&case.to_problem().unwrap(), 0.0, rpm).unwrap();
                let flap: Vec<f64> = r.modes.iter().filter(|m| m.label.ends_with('F')).map(|m| m.frequency_hz).collect();
                out[j].copy_from_slice(&flap[..3]);
            }
            out
        })
        .collect()
}

#[test]
// f[sweep][rpm][mode] is indexed along all three axes at once; iterators would hide that.
#[allow(clippy::needless_range_loop)]
fn swept_tip_beam_against_the_experiment() {
    let f = model();
    let mut worst: f64 = 0.0;
    for (i, (sweep, table)) in EXPERIMENT.iter().enumerate() {
        for (j, rpm) in [0, 500, 750].iter().enumerate() {
            let line: Vec<String> = (0..3)
                .map(|k| {
                    let e = f[i][j][k] / table[k][j] - 1.0;
                    if !(j == 0 && k == 0) {
                        worst = worst.max(e.abs());
                    }
                    format!("{}B {:6.2} vs {:5.1} Hz ({:+5.1} %)", k + 1, f[i][j][k], table[k][j], 100.0 * e)
                })
                .collect();
            eprintln!("Λ {sweep:>2}° {rpm:>3} rpm: {}", line.join("  "));
        }
    }
    eprintln!("largest difference from the measurements (1B at rest excluded, read to ±0.2 Hz): {:.1} %", 100.0 * worst);
    // The nominal data themselves: the exact Euler–Bernoulli cantilever with these properties gives
    // 1.487, 9.32, 26.1 Hz at rest, against the measured 1.4, 10.3, 27.7 Hz; the model must be the
    // exact beam (to 0.5 %) — the measured offset is the experiment's, not the model's.
    let exact = [1.487, 9.32, 26.1];
    for k in 0..3 {
        assert!((f[0][0][k] / exact[k] - 1.0).abs() < 5e-3, "{}B at rest {} vs {}", k + 1, f[0][0][k], exact[k]);
    }
    // What the experiment shows and the model must reproduce (at 500 and 750 rpm):
    // 1B hardly changes with tip sweep (measured spread 4 %), while 2B and 3B fall monotonically.
    for j in 1..3 {
        let first: Vec<f64> = (0..4).map(|i| f[i][j][0]).collect();
        let spread = (first.iter().cloned().fold(f64::MIN, f64::max) - first.iter().cloned().fold(f64::MAX, f64::min)) / first[0];
        assert!(spread < 0.04, "1B varies by {spread} with sweep");
        for k in 1..3 {
            for i in 1..4 {
                assert!(f[i][j][k] < f[i - 1][j][k], "{}B does not fall with sweep at rpm index {j}", k + 1);
            }
        }
    }
}
