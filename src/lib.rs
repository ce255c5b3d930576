//! propflutter — aeroelastic tailoring calculator for composite propfan blades.
//!
//! Yamane & Friedmann's preliminary-design analysis (AIAA 90-1160). The layers, bottom up (README
//! "Architecture"): `units`, `error`, `material`, `atmosphere`; `section`; `blade` (geometry and
//! construction); `structure` (the beam model and its analyses); `aero` (theory only); `coupling`
//! (aerodynamics on the finite-element blade); `input` (the case file and its conversion into
//! the domain types); `flutter` and `studies` (the analyses, which still take the input `Case`);
//! and the front ends, `web` (wasm only) and the CLI (`src/bin/propflutter/`), which only translate.
//!
//! The entry points a front end needs are re-exported here: a [`Case`] (from JSON or a
//! [`preset`]), the [`studies`], and a [`FlutterSession`] giving a [`FlutterSolution`] per fibre
//! angle. Modules that are implementation detail (quadrature, Bessel functions, polylogarithms,
//! band solver, element matrices, the flutter stages) are `pub(crate)`.

pub mod aero;
pub mod atmosphere;
pub mod blade;
pub mod coupling;
pub mod error;
pub mod flutter;
pub mod input;
pub mod material;
pub(crate) mod quadrature;
pub mod section;
pub mod structure;
pub mod studies;
pub mod units;

#[cfg(target_arch = "wasm32")]
pub mod web;
/// The page's figures (`src/web/plot/`) compiled natively for their unit tests, which draw them
/// into SVG; the page's API around them is wasm-only, so much of it is unused here.
#[cfg(all(test, not(target_arch = "wasm32")))]
#[allow(dead_code, unused_imports)]
#[path = "web/plot/mod.rs"]
mod plot;

pub use blade::{AeroSection, BladeGeometry, Construction, StripLayout};
pub use error::{Error, Result};
pub use flutter::{FlutterSession, FlutterSolution};
pub use input::{preset, Case, PRESET_NAMES};
pub use structure::BladeModel;
