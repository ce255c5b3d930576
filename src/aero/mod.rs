//! Aerodynamics: steady momentum theory and Smith's unsteady subsonic cascade theory.
pub mod momentum;
