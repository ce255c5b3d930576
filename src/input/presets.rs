//! The shipped presets (`presets/*.json`, parsed as any case file).

use super::schema::Case;
use crate::error::{Error, Result};

/// Names of the shipped presets; the first is the default.
pub const PRESET_NAMES: [&str; 3] = ["sr3", "uniform-beam", "goland"];

/// The shipped preset `name` (`sr3`, `uniform-beam`, `goland`).
pub fn preset(name: &str) -> Result<Case> {
    let text = match name {
        "sr3" => include_str!("../../presets/sr3.json"),
        "uniform-beam" => include_str!("../../presets/uniform-beam.json"),
        "goland" => include_str!("../../presets/goland.json"),
        _ => return Err(Error::input("preset", format!("unknown preset `{name}`; choose one of {}", PRESET_NAMES.join(", ")))),
    };
    Case::from_json(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_parse() {
        for name in PRESET_NAMES {
            preset(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}
