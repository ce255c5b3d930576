//! Aerodynamics: steady momentum theory and Smith's unsteady subsonic cascade theory.
pub mod momentum;
pub mod cascade;
pub mod cascade_bessel;
pub mod cascade_collocation;
pub mod cascade_isolated;
pub mod cascade_kernel;
pub mod cascade_polylog;
pub mod cascade_waves;
pub mod theodorsen;
pub mod steady;
pub mod strip;
