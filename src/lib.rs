//! propflutter — aeroelastic tailoring calculator for composite propfan blades.
//!
//! Yamane & Friedmann's preliminary-design analysis (AIAA 90-1160). The layers, bottom up (README
//! "Architecture"): `units`, `error`, `material`, `atmosphere`; `section`; `blade` (geometry and
//! construction); `structure` (the beam model and its analyses); `aero` (theory only); `coupling`
//! (aerodynamics on the finite-element blade); `problem` (the domain data the analyses take: a
//! [`Problem`]); `flutter` and `studies` (the analyses, functions over a `Problem`; neither knows
//! the case file); `input` (the case file, and its one conversion into a `Problem`,
//! [`Case::to_problem`]); and the front ends, `web` (wasm only) and the CLI
//! (`src/bin/propflutter/`), which convert the case once and only translate.
//!
//! The public API is the modules, one per layer, and a small [`prelude`] of what a front end
//! names first: a [`Case`](input::Case) (from JSON or a [`preset`](input::preset)), the
//! [`Problem`](problem::Problem) it converts into, the [`studies`], and a
//! [`FlutterSession`](flutter::FlutterSession) giving a [`FlutterSolution`](flutter::FlutterSolution)
//! per fibre angle. Validation tests name the pieces they check by their module
//! (`propflutter::aero::cascade::CascadeParams`, `propflutter::structure::natural_modes`).

pub mod aero;
pub mod atmosphere;
pub mod blade;
pub mod coupling;
pub mod error;
pub mod figures;
pub mod flutter;
pub mod input;
pub mod material;
pub mod problem;
pub(crate) mod quadrature;
pub(crate) mod rational;
pub mod section;
pub mod structure;
pub mod studies;
pub mod units;
#[cfg(target_arch = "wasm32")]
pub mod web;

/// What a front end names first: `use propflutter::prelude::*;`.
pub mod prelude {
    pub use crate::error::{Error, Result};
    pub use crate::flutter::{AeroEvaluation, FlutterSession, FlutterSolution, TailoringRow};
    pub use crate::input::{preset, Case, PRESET_NAMES};
    pub use crate::problem::Problem;
    pub use crate::studies;
}
