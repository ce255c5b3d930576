//! The rotating, pretwisted, swept anisotropic beam: the finite-element *model* (`model`, `shape`,
//! `element`, `assembly`) kept apart from the *analyses* over it (`equilibrium`, `modes`,
//! `tracking`).
//! Paper Eq. (1)–(10), (20)–(23); docs/method/beam-model.md §3.

pub mod assembly;
pub(crate) mod band;
pub(crate) mod element;
pub(crate) mod equilibrium;
pub(crate) mod model;
pub mod modes;
pub mod shape;
pub mod tracking;

pub use equilibrium::{
    continue_equilibrium, continue_equilibrium_from, line_guess, predict_state, solve_equilibrium, Equilibrium, NewtonSettings,
};
pub use model::{BladeModel, Element, GaussPoint};
pub use modes::{linearise, natural_modes, natural_modes_from, natural_modes_full, LinearSystem, Mode};
