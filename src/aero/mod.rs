//! Aerodynamic theory, with no knowledge of the structure: steady momentum theory, Smith's unsteady
//! subsonic cascade theory with its isolated-airfoil limits, and the section coefficients they return.
pub(crate) mod bessel;
pub mod cascade;
pub mod coefficients;
pub mod momentum;
pub mod theodorsen;
