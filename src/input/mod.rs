//! The input layer: the case file (its JSON schema, parsing with named errors, range checks,
//! presets and the edits the front ends make) and its conversion into the domain types
//! (`convert`): `Case::to_problem`, validated once, gives the `Problem` the analyses take.
//!
//! A case is plain JSON (every key is documented in the README, "Case files"). Parsing reports the
//! dotted path of a malformed key (`blade.stations[3].chord`), and `Case::validate` checks physical
//! ranges with the same naming. Presets are shipped as such files under `presets/`.

pub mod convert;
mod edits;
mod parse;
mod presets;
mod schema;
mod validate;

pub use convert::{momentum_input, strip_layout};
pub use edits::layup_notation;
pub use presets::{preset, PRESET_NAMES};
pub use schema::{
    AirSetting, Analysis, Blade, Case, DesignEdit, LaminateSpec, Layup, MistuningSpec, ModelSetting, Operating, PlyMaterial, PlyRotation,
    PlySpec, RandomMistuning, Station, Symmetry, WindTunnel,
};
