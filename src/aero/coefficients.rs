//! The unsteady aerodynamic coefficients of one section (docs/method/cascade-theory.md §1, paper
//! Eq. 16): what every aerodynamic theory here returns (Smith's cascade, Possio, Theodorsen) and
//! what the strip theory reads. A file of its own, so the theories depend on it and not on each other.

use num_complex::Complex64;

/// Unsteady aerodynamic coefficients in the convention of docs/method/cascade-theory.md §1 (Eq. 16).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Coefficients {
    #[serde(serialize_with = "ser_complex")]
    pub l_h: Complex64,
    #[serde(serialize_with = "ser_complex")]
    pub l_delta: Complex64,
    #[serde(serialize_with = "ser_complex")]
    pub m_h: Complex64,
    #[serde(serialize_with = "ser_complex")]
    pub m_delta: Complex64,
}

/// Complex numbers serialise as `[re, im]` (num-complex's serde feature is not enabled).
fn ser_complex<S: serde::Serializer>(z: &Complex64, s: S) -> std::result::Result<S::Ok, S::Error> {
    use serde::ser::SerializeTuple;
    let mut t = s.serialize_tuple(2)?;
    t.serialize_element(&z.re)?;
    t.serialize_element(&z.im)?;
    t.end()
}
