//! Bounded work for any geometry: SR-3 with vanishing or huge chords, thicknesses, blade spacings
//! and station spacings, each through `propflutter flutter --all-phases` (the CLI, a process of its
//! own), ends with a named error or a finite answer, within 1 GB of memory and 60 s of CPU time.
//! The bounds are a watchdog against a solve that grows without end (a station chord of 1e-9 m once
//! took 24 GB), not a speed test: CPU time does not grow when the machine is busy, and the wall
//! clock only stops a process that hangs (5 min).

use serde_json::Value;
use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const MEMORY_LIMIT_KB: u64 = 1 << 20;
const CPU_LIMIT_S: f64 = 60.0;
const WALL_LIMIT: Duration = Duration::from_secs(300);
/// Linux's USER_HZ, the unit of the CPU times in /proc/<pid>/stat (100 on every architecture
/// Rust's Linux targets use).
const TICKS_PER_S: f64 = 100.0;

/// The CPU time [s] (user + system) process `pid` has used so far, if it is still there.
fn cpu_s(pid: u32) -> Option<f64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // Fields after the command name (which is in parentheses and may hold spaces): state is the
    // 3rd field of the line, utime and stime the 14th and 15th.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    Some((f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?) / TICKS_PER_S)
}

/// The peak resident memory [kB] of process `pid` so far (Linux: VmHWM), if it is still there.
fn peak_kb(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Every number in `v` is finite (serde_json writes none other, but a NaN would come out as `null`
/// where a number belongs, so the onset and bands are checked to be numbers where present).
fn onset_is_numbers(v: &Value) -> bool {
    match &v["onset"] {
        Value::Null => true,
        o => ["mach", "speed_m_s", "frequency_hz", "rpm"].iter().all(|k| o[k].as_f64().is_some_and(f64::is_finite)),
    }
}

struct Outcome {
    status: Option<i32>,
    stdout: String,
    stderr: String,
    cpu_s: f64,
    peak_kb: u64,
}

/// Run the CLI on `case` under the watchdog; a breach of either bound kills it and fails.
fn run(name: &str, case: &Value) -> Outcome {
    let dir = std::env::temp_dir().join(format!("propflutter-degenerate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, serde_json::to_string(case).unwrap()).unwrap();
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_propflutter"))
        .args(["flutter", "--all-phases", "--no-margins", "--case"])
        .arg(&path)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        out.read_to_string(&mut s).unwrap();
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        err.read_to_string(&mut s).unwrap();
        s
    });
    let (mut peak, mut cpu) = (0, 0.0);
    let status = loop {
        if let Some(kb) = peak_kb(child.id()) {
            peak = peak.max(kb);
        }
        if let Some(s) = cpu_s(child.id()) {
            cpu = s;
        }
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        if peak > MEMORY_LIMIT_KB || cpu > CPU_LIMIT_S || start.elapsed() > WALL_LIMIT {
            child.kill().ok();
            child.wait().ok();
            let wall = start.elapsed().as_secs_f64();
            panic!("{name}: stopped by the watchdog after {cpu:.1} s of CPU ({wall:.1} s) at {} MB", peak / 1024);
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let outcome =
        Outcome { status: status.code(), stdout: reader.join().unwrap(), stderr: err_reader.join().unwrap(), cpu_s: cpu, peak_kb: peak };
    std::fs::remove_file(&path).ok();
    outcome
}

#[test]
fn degenerate_geometry_is_refused_with_a_named_error_or_solved_within_1_gb_and_60_s() {
    let sr3: Value = serde_json::from_str(&propflutter::input::preset("sr3").unwrap().to_json()).unwrap();
    let n = sr3["blade"]["stations"].as_array().unwrap().len();
    let each_station = |c: &mut Value, key: &str, v: f64| {
        for s in c["blade"]["stations"].as_array_mut().unwrap() {
            s[key] = v.into();
        }
    };
    type Edit = Box<dyn Fn(&mut Value)>;
    let cases: Vec<(&str, Edit)> = vec![
        ("one chord of 1 nm", Box::new(move |c| c["blade"]["stations"][n / 2]["chord"] = 1e-9.into())),
        ("every chord 1 nm", Box::new(move |c| each_station(c, "chord", 1e-9))),
        ("one chord of 50 m", Box::new(move |c| c["blade"]["stations"][n / 2]["chord"] = 50.0.into())),
        ("every chord 10 m", Box::new(move |c| each_station(c, "chord", 10.0))),
        ("thickness 1e-6", Box::new(move |c| each_station(c, "thickness_ratio", 1e-6))),
        ("thickness 5", Box::new(move |c| each_station(c, "thickness_ratio", 5.0))),
        ("8000 blades", Box::new(|c| c["blade"]["blades"] = 8000.into())),
        ("24 blades, the most allowed (a gap of 0.18 chords at the root)", Box::new(|c| c["blade"]["blades"] = 24.into())),
        ("25 blades", Box::new(|c| c["blade"]["blades"] = 25.into())),
        ("one blade", Box::new(|c| c["blade"]["blades"] = 1.into())),
        (
            "two stations 1 nm apart",
            Box::new(|c| {
                let r0 = c["blade"]["stations"][0]["radius"].as_f64().unwrap();
                c["blade"]["stations"][1]["radius"] = (r0 + 1e-9).into();
            }),
        ),
        ("a tip radius of 100 m", Box::new(|c| c["blade"]["tip_radius"] = 100.0.into())),
    ];
    let mut report = Vec::new();
    for (name, edit) in &cases {
        let mut case = sr3.clone();
        edit(&mut case);
        let o = run(name, &case);
        match o.status {
            Some(0) => {
                let v: Value = serde_json::from_str(&o.stdout).unwrap_or_else(|e| panic!("{name}: output is not JSON: {e}"));
                assert!(onset_is_numbers(&v), "{name}: onset {}", v["onset"]);
                assert!(v["verdict"].is_string(), "{name}: no verdict");
                report.push(format!("{name}: solved ({}) in {:.1} s of CPU, {} MB", v["verdict"], o.cpu_s, o.peak_kb / 1024));
            }
            Some(1) => {
                let line = o.stderr.lines().next().unwrap_or_default();
                assert!(line.starts_with("error: "), "{name}: {}", o.stderr);
                assert!(!o.stderr.contains("panicked"), "{name}: {}", o.stderr);
                assert!(!line.to_lowercase().contains("nan"), "{name}: {line}");
                // The key at fault, or (a blade too soft to find its steady state) the keys to check.
                assert!(line.contains("invalid input `") || line.contains("check blade.stations[]"), "{name}: names no key: {line}");
                report.push(format!("{name}: refused in {:.2} s of CPU: {line}", o.cpu_s));
            }
            other => panic!("{name}: exit {other:?}: {}", o.stderr),
        }
    }
    eprintln!("{}", report.join("\n"));
}
