//! The shipped presets (`presets/*.json`, parsed as any case file).

use super::schema::Case;
use crate::error::{Error, Result};

/// Names of the shipped presets; the first is the default.
pub const PRESET_NAMES: [&str; 4] = ["sr3", "uniform-beam", "goland", "sr3-laminate"];

/// The shipped preset `name` (`sr3`, `uniform-beam`, `goland`, `sr3-laminate`: the SR-3 stand-in
/// built as a [45/−45/0/0]s graphite/epoxy laminate, docs/method/laminates.md §6).
pub fn preset(name: &str) -> Result<Case> {
    let text = match name {
        "sr3" => include_str!("../../presets/sr3.json"),
        "uniform-beam" => include_str!("../../presets/uniform-beam.json"),
        "goland" => include_str!("../../presets/goland.json"),
        "sr3-laminate" => include_str!("../../presets/sr3-laminate.json"),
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
