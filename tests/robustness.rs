//! Inputs that cannot break it: random and malformed case files and arguments to every entry
//! point give a clear error or a finite answer, never a panic and never a NaN.

use propflutter::aero::cascade::{cascade_coefficients, CascadeParams};
use propflutter::aero::momentum::solve as solve_momentum;
use propflutter::prelude::{preset, Case};
use propflutter::studies;
use serde_json::{json, Value};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// xorshift64*: deterministic, no dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn nasty_value(rng: &mut Rng) -> Value {
    match rng.below(12) {
        0 => json!(0.0),
        1 => json!(-1.0),
        2 => json!(1e308),
        3 => json!(-1e-308),
        4 => json!("text"),
        5 => Value::Null,
        6 => json!([]),
        7 => json!({}),
        8 => json!(true),
        9 => json!(1e6 * (rng.unit() - 0.5)),
        10 => json!(rng.unit()),
        _ => json!(10.0 * rng.unit()),
    }
}

/// Every path to a leaf of `v` (object keys and array indices).
fn leaves(v: &Value, path: Vec<String>, out: &mut Vec<Vec<String>>) {
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| {
            let mut p = path.clone();
            p.push(k.clone());
            leaves(x, p, out)
        }),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| {
            let mut p = path.clone();
            p.push(i.to_string());
            leaves(x, p, out)
        }),
        _ => out.push(path),
    }
}

/// Set (or with `None` remove) the leaf at `path`; nothing if an earlier mutation removed the way
/// there (an array element taken out shortens the array).
fn set(v: &mut Value, path: &[String], new: Option<Value>) {
    let (last, head) = path.split_last().unwrap();
    let mut cur = v;
    for p in head {
        let next = if cur.is_array() { p.parse::<usize>().ok().and_then(|i| cur.get_mut(i)) } else { cur.get_mut(p.as_str()) };
        match next {
            Some(n) => cur = n,
            None => return,
        }
    }
    match (cur, new) {
        (Value::Object(m), None) => {
            m.remove(last);
        }
        (Value::Array(a), None) => {
            let i: usize = last.parse().unwrap();
            if i < a.len() {
                a.remove(i);
            }
        }
        (Value::Array(a), Some(x)) => {
            if let Some(slot) = last.parse::<usize>().ok().and_then(|i| a.get_mut(i)) {
                *slot = x;
            }
        }
        (c @ Value::Object(_), Some(x)) => c[last.as_str()] = x,
        _ => {}
    }
}

fn finite_modes(r: &studies::ModesReport) -> bool {
    r.modes.iter().all(|m| m.frequency_hz.is_finite())
}

fn no_panic<T>(what: &str, f: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => v,
        Err(_) => panic!("panicked: {what}"),
    }
}

/// 600 mutated case files (200 per preset) in the default tier.
#[test]
fn mutated_case_files_never_panic() {
    mutate_case_files(200, true);
}

/// The slow tier: 10⁵ mutated case files (`cargo test --release -- --ignored`), parsed, converted
/// and written back (no modes; a few seconds).
#[test]
#[ignore = "slow tier: 10^5 cases"]
fn mutated_case_files_never_panic_1e5() {
    mutate_case_files(33_334, false);
}

/// Mutate 1–3 leaves of each preset `per_preset` times: every file is refused with a message or
/// accepted, converted, written back and read back equal (and with `solve`, its modes found finite).
fn mutate_case_files(per_preset: usize, solve: bool) {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut cases = 0;
    let (mut rejected, mut accepted) = (0, 0);
    for name in ["sr3", "goland", "uniform-beam"] {
        let base: Value = serde_json::from_str(&preset(name).unwrap().to_json()).unwrap();
        let mut paths = Vec::new();
        leaves(&base, Vec::new(), &mut paths);
        for _ in 0..per_preset {
            let mut v = base.clone();
            for _ in 0..1 + rng.below(3) {
                let p = &paths[rng.below(paths.len())];
                let new = if rng.below(5) == 0 { None } else { Some(nasty_value(&mut rng)) };
                set(&mut v, p, new);
            }
            if rng.below(20) == 0 {
                v["blade"]["stations"] = json!([]);
            }
            let text = v.to_string();
            cases += 1;
            match no_panic(&text, || Case::from_json(&text)) {
                Err(e) => {
                    rejected += 1;
                    assert!(!e.to_string().is_empty());
                }
                Ok(mut case) => {
                    accepted += 1;
                    let again = no_panic(&text, || Case::from_json(&case.to_json()));
                    assert_eq!(again.as_ref().ok(), Some(&case), "not read back equal: {text}");
                    if !solve {
                        let _ = no_panic(&text, || case.to_problem());
                        continue;
                    }
                    case.analysis.elements = case.analysis.elements.min(16);
                    case.analysis.modes = case.analysis.modes.min(8 * case.analysis.elements);
                    let r = no_panic(&text, || case.to_problem().and_then(|p| studies::modes_at(&p, case.blade.fiber_deg, 0.0)));
                    if let Ok(r) = r {
                        assert!(finite_modes(&r), "non-finite frequency for {text}");
                    }
                }
            }
        }
    }
    let done = if solve { "converted, written back and solved" } else { "converted and written back" };
    eprintln!("{cases} mutated case files: {rejected} rejected with an error, {accepted} accepted, {done}");
    // Garbage text.
    for text in ["", "{", "null", "[]", "{\"blade\": 3}", "\u{0}", "{\"name\": \"x\"}"] {
        assert!(no_panic(text, || Case::from_json(text)).is_err());
    }
}

#[test]
fn entry_points_reject_nonsense_arguments() {
    let case = preset("sr3").unwrap();
    let problem = case.to_problem().unwrap();
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1.0, 1e300];
    for &x in &bad {
        let r = no_panic("modes_at", || studies::modes_at(&problem, x, 0.0));
        assert!(r.map(|r| finite_modes(&r)).unwrap_or(true));
        let r = no_panic("modes_at rpm", || studies::modes_at(&problem, 30.0, x));
        assert!(r.is_err() || r.map(|r| finite_modes(&r)).unwrap_or(true));
        assert!(no_panic("fiber_sweep", || studies::fiber_sweep(&problem, 0.0, 90.0, x, 0.0)).is_err() || x > 1.0);
        assert!(no_panic("campbell", || studies::campbell(&problem, 30.0, x, 4)).is_err() || x > 0.0);
        let p = CascadeParams { mach: x, reduced_frequency: 0.5, ..Default::default() };
        assert!(no_panic("cascade mach", || cascade_coefficients(&p)).is_err());
        let p = CascadeParams { mach: 0.5, reduced_frequency: x, ..Default::default() };
        if let Ok(r) = no_panic("cascade k", || cascade_coefficients(&p)) {
            assert!(r.coefficients.l_h.norm().is_finite());
        }
        assert!(
            no_panic("momentum", || propflutter::input::momentum_input(&case, x).and_then(|i| solve_momentum(&i))).is_err()
                || (x > 0.0 && x < 1.0)
        );
    }
    // Mach ≥ 1 in the cascade and along the line.
    assert!(cascade_coefficients(&CascadeParams { mach: 1.0, ..Default::default() }).is_err());
    let mut fast = case.clone();
    if let propflutter::input::Operating::Propeller { mach_max, .. } = &mut fast.operating {
        *mach_max = 0.99;
    }
    let r = no_panic("flutter at M 0.99", || fast.to_problem().and_then(|p| propflutter::flutter::FlutterSession::new(&p)));
    if let Err(e) = r {
        assert!(e.to_string().contains("Mach"), "{e}");
    }
    // The cascade panel above the blade's subsonic limit names the flight Mach asked for and the
    // limit, not only a station the panel does not list.
    let limit = problem.subsonic_mach_limit().unwrap();
    match studies::section_vs_phase(&problem, 0.95, 0.3, 0.5, 16) {
        Err(propflutter::error::Error::Input { field, message }) => {
            assert_eq!(field, "mach");
            assert!(
                message.starts_with("at flight Mach 0.95 the blade is supersonic at r = ")
                    && message.ends_with(&format!("(at most {:.3} here)", (limit * 1000.0).floor() / 1000.0)),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
    assert!(studies::section_vs_phase(&problem, limit - 0.01, 0.3, 0.5, 16).is_ok());
    // A phase exactly at an acoustic resonance gives finite values and says so.
    let phases = propflutter::aero::cascade::resonance_phases(0.7, 0.5, 45f64.to_radians(), 1.0);
    for s in phases {
        let r = cascade_coefficients(&CascadeParams {
            mach: 0.7,
            reduced_frequency: 0.5,
            interblade_phase: s,
            stagger: 45f64.to_radians(),
            spacing: 1.0,
            isolated: false,
            points: 12,
        })
        .unwrap();
        let c = r.coefficients;
        assert!([c.l_h, c.l_delta, c.m_h, c.m_delta].iter().all(|z| z.re.is_finite() && z.im.is_finite()));
        assert!(r.resonance.near_resonance);
    }
}

#[test]
fn extreme_discretisations() {
    let mut case = preset("sr3").unwrap();
    case.analysis.elements = 1;
    case.analysis.modes = 4;
    let r = studies::modes_at(&case.to_problem().unwrap(), 30.0, 6000.0).unwrap();
    assert!(finite_modes(&r));
    // The most elements a case may have (src/input/validate.rs MAX_ELEMENTS), and one more named.
    case.analysis.elements = 100;
    case.analysis.modes = 6;
    let r = studies::modes_at(&case.to_problem().unwrap(), 30.0, 0.0).unwrap();
    assert!(finite_modes(&r));
    case.analysis.elements = 101;
    assert!(case.validate().unwrap_err().to_string().contains("analysis.elements"));
    case.analysis.elements = 0;
    assert!(case.validate().is_err());
    case.analysis.elements = 1000;
    assert!(case.validate().is_err());
    case.analysis.elements = 12;
    case.analysis.modes = 0;
    assert!(case.validate().is_err());
    // Zero and negative moduli are named.
    let mut c = preset("sr3").unwrap();
    c.blade.material.as_mut().unwrap().e_l = 0.0;
    assert!(c.validate().unwrap_err().to_string().contains("blade.material.e_l"));
    c.blade.material.as_mut().unwrap().e_l = -5.0;
    assert!(c.validate().unwrap_err().to_string().contains("blade.material.e_l"));
    let mut c = preset("sr3").unwrap();
    c.blade.stations.clear();
    assert!(c.validate().unwrap_err().to_string().contains("blade.stations"));
}
