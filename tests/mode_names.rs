//! One mode, one name: the curves of the fibre sweep and the Campbell diagram are named at any of
//! their points as `modes_at` names the modes there (`labels_at`, `labels_near`), so the page can
//! name them at the slider's fibre angle and the rotor speed of the mode shapes.

use propflutter::prelude::preset;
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

/// The flutter line names each tracked mode at every speed as the modes there are named: at SR-3
/// Λ_F = 60° the names change along the line (1F 2F 1T 3F 4F 2T at M 0.1, 2T and 4F swap names
/// higher up), and the names at a point equal those of a line that starts at that point (its
/// first-point labels, an independent solve). The roots carry the name of their point.
#[test]
fn flutter_curves_are_named_at_every_speed_as_the_modes_there() {
    use propflutter::flutter::aero_line::default_settings;
    use propflutter::prelude::FlutterSession;
    let case = preset("sr3").unwrap();
    let sigma = [0.0];
    let problem = case.to_problem().unwrap();
    let full = FlutterSession::with_phases(&problem, default_settings(&problem), &sigma).unwrap().solve(60.0).unwrap();
    let speeds = &full.phases[0].speeds;
    assert_eq!(full.labels_at.len(), speeds.len());
    assert_eq!(full.labels_at[0], full.labels);
    let renamed: Vec<usize> = (0..speeds.len()).filter(|&i| full.labels_at[i] != full.labels).collect();
    assert!(!renamed.is_empty(), "no name changes along the line: the test would not tell the rules apart");
    for (i, sp) in speeds.iter().enumerate() {
        for (r, root) in sp.roots.iter().enumerate() {
            assert_eq!(root.label, full.labels_at[i][r], "speed {i} mode {}", r + 1);
        }
    }
    for &i in &[renamed[0], speeds.len() - 1] {
        let mut v = serde_json::to_value(&case).unwrap();
        v["operating"]["mach_min"] = serde_json::json!(speeds[i].mach);
        v["operating"]["mach_max"] = serde_json::json!(speeds[i].mach + 0.01);
        v["operating"]["speeds"] = serde_json::json!(2);
        let start = propflutter::input::Case::from_json(&v.to_string()).unwrap().to_problem().unwrap();
        let from_here = FlutterSession::with_phases(&start, default_settings(&start), &sigma).unwrap().solve(60.0).unwrap();
        let (mut a, mut b) = (full.labels_at[i].clone(), from_here.labels.clone());
        a.sort();
        b.sort();
        assert_eq!(a, b, "names at M {:.4}", speeds[i].mach);
        assert_eq!(full.labels_near_speed(i), full.labels_at[i]);
        assert_eq!(full.label_near_mach(1, speeds[i].mach + 1e-4), full.labels_at[i][0]);
    }
}
