//! propflutter — aeroelastic tailoring calculator for composite propfan blades.
//!
//! Yamane & Friedmann's preliminary-design analysis (AIAA 90-1160): the physics core
//! (`material`, `section`, `structure`, `aero`, `coupling`, `flutter`, with the derived quantities in
//! `units`) works on plain data and knows nothing of the web; `aero` is theory only and `coupling`
//! joins it to the finite-element blade; `studies` are the analyses the front ends call; `web` (wasm
//! only) and the CLI (`src/bin/propflutter.rs`) only translate. The layering: README "Architecture".

pub mod aero;
pub mod atmosphere;
pub mod blade;
pub mod coupling;
pub mod error;
pub mod flutter;
pub mod input;
pub mod material;
pub mod quadrature;
pub mod section;
pub mod structure;
pub mod studies;
pub mod units;

#[cfg(target_arch = "wasm32")]
pub mod web;

/// The input layer under its former name (the case file).
pub use input as case;
pub use input::Case;
pub use error::{Error, Result};
