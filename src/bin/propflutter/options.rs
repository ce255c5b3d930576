//! `--key value` options and `--flag`s, and the case they name (`--case FILE`, `--preset NAME`).

use propflutter::prelude::Error;
use propflutter::prelude::{preset, Case, Problem};
use std::collections::HashMap;

/// Parsed `--key value` options and `--flag`s.
pub struct Options {
    pub values: HashMap<String, String>,
    flags: Vec<String>,
}

impl Options {
    pub fn parse(args: &[String]) -> Result<Options, Error> {
        let flags_known = crate::spec::all_flags();
        let mut values = HashMap::new();
        let mut flags = Vec::new();
        let mut i = 0;
        while i < args.len() {
            let a = &args[i];
            if !a.starts_with("--") {
                return Err(Error::input(a.clone(), "unexpected argument (options start with --)"));
            }
            if flags_known.contains(&a.as_str()) {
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
    pub fn flag(&self, name: &str) -> bool {
        self.flags.iter().any(|f| f == name)
    }
    pub fn number(&self, key: &str) -> Result<Option<f64>, Error> {
        match self.values.get(key) {
            None => Ok(None),
            Some(v) => v.parse::<f64>().map(Some).map_err(|_| Error::input(format!("--{key}"), format!("`{v}` is not a number"))),
        }
    }
    pub fn required(&self, key: &str) -> Result<f64, Error> {
        self.number(key)?.ok_or_else(|| Error::input(format!("--{key}"), "is required"))
    }
    pub fn count(&self, key: &str) -> Result<Option<usize>, Error> {
        match self.values.get(key) {
            None => Ok(None),
            Some(v) => v.parse::<usize>().map(Some).map_err(|_| Error::input(format!("--{key}"), format!("`{v}` is not a whole number"))),
        }
    }
    /// Refuse an option or a flag the command does not take (`--case`, `--preset` and `--help` go
    /// with every command).
    pub fn check_known(&self, command: &crate::spec::Command) -> Result<(), Error> {
        for k in self.values.keys() {
            if !command.options.iter().any(|o| o.name == k) && k != "case" && k != "preset" {
                return Err(Error::input(format!("--{k}"), "is not an option of this command"));
            }
        }
        for f in &self.flags {
            if !command.flags.contains(&f.as_str()) && f != "--help" {
                return Err(Error::input(f.clone(), "is not a flag of this command"));
            }
        }
        Ok(())
    }
    pub fn case(&self) -> Result<Case, Error> {
        match (self.values.get("case"), self.values.get("preset")) {
            (Some(_), Some(_)) => Err(Error::input("--case", "give either --case or --preset, not both")),
            (Some(path), None) => {
                let text = std::fs::read_to_string(path).map_err(|e| Error::input("--case", format!("cannot read `{path}`: {e}")))?;
                Case::from_json(&text)
            }
            (None, name) => preset(name.map(String::as_str).unwrap_or("sr3")),
        }
    }
    /// The `--case`/`--preset` arguments as given (to run another command on the same case).
    pub fn case_args(&self) -> Vec<String> {
        ["case", "preset"].iter().filter_map(|k| self.values.get(*k).map(|v| [format!("--{k}"), v.clone()])).flatten().collect()
    }
    /// The case converted (and validated) into what the analyses take.
    pub fn problem(&self) -> Result<Problem, Error> {
        self.case()?.to_problem()
    }
}
