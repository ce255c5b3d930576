//! The command-line front end: parses arguments, calls the library, prints JSON (or CSV).
//! No physics here.

use propflutter::case::{preset, Case, PRESET_NAMES};
use propflutter::error::Error;
use propflutter::studies;
use std::collections::HashMap;
use std::process::ExitCode;

const USAGE: &str = "propflutter — aeroelastic tailoring calculator for composite propfan blades

USAGE: propflutter <COMMAND> [--case FILE | --preset NAME] [OPTIONS] [--csv]

COMMANDS
  modes        [--fiber-deg X] [--rpm R]                natural frequencies and mode labels
  fiber-sweep  --from A --to B --step S [--rpm R]       frequencies against fibre sweep (Fig. 5)
  campbell     --fiber-deg X --rpm-max R --steps N      frequencies against rotor speed (Fig. 6)
  cascade      --mach M --k K --sigma-deg S --stagger-deg T --spacing P [--isolated] [--points N]
  momentum     --mach M                                 steady momentum theory per station
  presets                                               list the shipped presets
  case                                                  print the case as JSON

Presets: sr3 (default), uniform-beam, goland. Angles in degrees, rotor speed in rpm.
Output: JSON on stdout; --csv for tables. Errors on stderr, exit status 1.";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(out) => {
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Parsed `--key value` options and `--flag`s.
struct Options {
    values: HashMap<String, String>,
    flags: Vec<String>,
}

const FLAGS: [&str; 3] = ["--csv", "--isolated", "--help"];

impl Options {
    fn parse(args: &[String]) -> Result<Options, Error> {
        let mut values = HashMap::new();
        let mut flags = Vec::new();
        let mut i = 0;
        while i < args.len() {
            let a = &args[i];
            if !a.starts_with("--") {
                return Err(Error::input(a.clone(), "unexpected argument (options start with --)"));
            }
            if FLAGS.contains(&a.as_str()) {
                flags.push(a.clone());
                i += 1;
                continue;
            }
            let v = args.get(i + 1).ok_or_else(|| Error::input(a.clone(), "needs a value"))?;
            values.insert(a.trim_start_matches("--").to_string(), v.clone());
            i += 2;
        }
        Ok(Options { values, flags })
    }
    fn flag(&self, name: &str) -> bool {
        self.flags.iter().any(|f| f == name)
    }
    fn number(&self, key: &str) -> Result<Option<f64>, Error> {
        match self.values.get(key) {
            None => Ok(None),
            Some(v) => v
                .parse::<f64>()
                .map(Some)
                .map_err(|_| Error::input(format!("--{key}"), format!("`{v}` is not a number"))),
        }
    }
    fn required(&self, key: &str) -> Result<f64, Error> {
        self.number(key)?.ok_or_else(|| Error::input(format!("--{key}"), "is required"))
    }
    fn count(&self, key: &str) -> Result<Option<usize>, Error> {
        match self.values.get(key) {
            None => Ok(None),
            Some(v) => v
                .parse::<usize>()
                .map(Some)
                .map_err(|_| Error::input(format!("--{key}"), format!("`{v}` is not a whole number"))),
        }
    }
    fn check_known(&self, known: &[&str]) -> Result<(), Error> {
        for k in self.values.keys() {
            if !known.contains(&k.as_str()) && k != "case" && k != "preset" {
                return Err(Error::input(format!("--{k}"), "is not an option of this command"));
            }
        }
        Ok(())
    }
    fn case(&self) -> Result<Case, Error> {
        match (self.values.get("case"), self.values.get("preset")) {
            (Some(_), Some(_)) => Err(Error::input("--case", "give either --case or --preset, not both")),
            (Some(path), None) => {
                let text = std::fs::read_to_string(path).map_err(|e| Error::input("--case", format!("cannot read `{path}`: {e}")))?;
                Case::from_json(&text)
            }
            (None, name) => preset(name.map(String::as_str).unwrap_or("sr3")),
        }
    }
}

fn json(value: &impl serde::Serialize) -> String {
    serde_json::to_string_pretty(value).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

fn run(args: &[String]) -> Result<String, Error> {
    let Some(command) = args.first() else { return Ok(USAGE.to_string()) };
    if command == "--help" || command == "help" || command == "-h" {
        return Ok(USAGE.to_string());
    }
    let o = Options::parse(&args[1..])?;
    if o.flag("--help") {
        return Ok(USAGE.to_string());
    }
    let csv = o.flag("--csv");
    match command.as_str() {
        "presets" => Ok(json(&PRESET_NAMES)),
        "case" => {
            o.check_known(&[])?;
            Ok(o.case()?.to_json())
        }
        "modes" => {
            o.check_known(&["fiber-deg", "rpm"])?;
            let case = o.case()?;
            let fiber = o.number("fiber-deg")?.unwrap_or(case.blade.fiber_deg);
            let r = studies::modes_at(&case, fiber, o.number("rpm")?.unwrap_or(0.0))?;
            if csv {
                let mut s = String::from("index,label,frequency_hz\n");
                for m in &r.modes {
                    s += &format!("{},{},{}\n", m.index, m.label, m.frequency_hz);
                }
                Ok(s.trim_end().to_string())
            } else {
                Ok(json(&r))
            }
        }
        "fiber-sweep" => {
            o.check_known(&["from", "to", "step", "rpm"])?;
            let case = o.case()?;
            let r = studies::fiber_sweep(&case, o.required("from")?, o.required("to")?, o.required("step")?, o.number("rpm")?.unwrap_or(0.0))?;
            if csv {
                let mut s = format!("fiber_deg,{}\n", r.labels.iter().map(|l| format!("{l}_hz")).collect::<Vec<_>>().join(","));
                for p in &r.points {
                    s += &format!("{},{}\n", p.fiber_deg, p.frequencies_hz.iter().map(|f| f.to_string()).collect::<Vec<_>>().join(","));
                }
                Ok(s.trim_end().to_string())
            } else {
                Ok(json(&r))
            }
        }
        "campbell" => {
            o.check_known(&["fiber-deg", "rpm-max", "steps"])?;
            let case = o.case()?;
            let fiber = o.number("fiber-deg")?.unwrap_or(case.blade.fiber_deg);
            let steps = o.count("steps")?.unwrap_or(20);
            let r = studies::campbell(&case, fiber, o.required("rpm-max")?, steps)?;
            if csv {
                let mut s = format!("rpm,{}\n", r.labels.iter().map(|l| format!("{l}_hz")).collect::<Vec<_>>().join(","));
                for (i, rpm) in r.rpm.iter().enumerate() {
                    s += &format!("{},{}\n", rpm, r.frequencies_hz.iter().map(|c| c[i].to_string()).collect::<Vec<_>>().join(","));
                }
                Ok(s.trim_end().to_string())
            } else {
                Ok(json(&r))
            }
        }
        other => Err(Error::input(
            "command",
            format!("unknown command `{other}`; one of modes, fiber-sweep, campbell, cascade, momentum, presets, case"),
        )),
    }
}
