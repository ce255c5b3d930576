//! The coupling of the finite-element blade and the aerodynamic theory: the strips along the
//! elastic axis, the transformation of the element DOFs to heave h and pitch δ of each strip
//! (FE shape functions and DOF maps), the modal aerodynamic matrix A_R + iA_I (`strip`, paper
//! Eq. 19) and the steady section loads into the equilibrium (`steady`). It may import `aero` and
//! `structure`; neither imports it.

// `strip` names the momentum module as `super::momentum` (it lived in `aero/`).
use crate::aero::momentum;

pub mod pitch;
pub mod steady;
pub mod strip;
