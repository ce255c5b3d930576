//! One mode, one name: the curves of the fibre sweep and the Campbell diagram are named at any of
//! their points as `modes_at` names the modes there (`labels_at`, `labels_near`), so the page can
//! name them at the slider's fibre angle and the rotor speed of the mode shapes.

use propflutter::preset;
use propflutter::studies::{campbell, fiber_sweep, modes_at};

/// The label `modes_at` gives the mode of frequency `f` [Hz] (None: not among its modes).
fn name_of(report: &propflutter::studies::ModesReport, f: f64) -> Option<String> {
    report.modes.iter().find(|m| (m.frequency_hz - f).abs() <= 1e-5 * f.abs().max(1.0)).map(|m| m.label.clone())
}

#[test]
fn fibre_sweep_curves_are_named_at_every_point_as_the_modes_there() {
    let problem = preset("sr3").unwrap().to_problem().unwrap();
    let rpm = 8000.0;
    let sweep = fiber_sweep(&problem, -30.0, 60.0, 30.0, rpm).unwrap();
    assert_eq!(sweep.labels_at.len(), sweep.points.len());
    assert_eq!(sweep.labels_at[0], sweep.labels);
    let mut checked = 0;
    for (i, p) in sweep.points.iter().enumerate() {
        let report = modes_at(&problem, p.fiber_deg, rpm).unwrap();
        let names = sweep.labels_near(p.fiber_deg + 0.4);
        assert_eq!(names, sweep.labels_at[i]);
        for (k, f) in p.frequencies_hz.iter().enumerate() {
            if let Some(name) = name_of(&report, *f) {
                assert_eq!(names[k], name, "curve {k} at Λ_F = {}°", p.fiber_deg);
                checked += 1;
            }
        }
    }
    assert!(checked >= 3 * sweep.points.len(), "only {checked} names compared");
}

#[test]
fn campbell_curves_are_named_at_the_nearest_rotor_speed() {
    let problem = preset("sr3").unwrap().to_problem().unwrap();
    let c = campbell(&problem, 30.0, 9000.0, 3).unwrap();
    assert_eq!(c.labels_at.len(), c.rpm.len());
    let top = c.labels_near(8900.0);
    assert_eq!(top, c.labels_at[3]);
    let report = modes_at(&problem, 30.0, 9000.0).unwrap();
    let mut checked = 0;
    for (k, f) in c.frequencies_hz.iter().enumerate() {
        if let Some(name) = name_of(&report, f[3]) {
            assert_eq!(top[k], name);
            checked += 1;
        }
    }
    assert!(checked >= 3, "only {checked} names compared");
    // Without a rotor speed (NaN): the names at the first point.
    assert_eq!(c.labels_near(f64::NAN), c.labels);
}
