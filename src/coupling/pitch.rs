//! The choice of what a strip's aerodynamic pitch δ is (docs/method/strip-theory.md "Pitch"). On
//! its own so that the case file can name it without importing the coupling.

/// What the aerodynamic pitch δ of a strip is made of (docs/method/strip-theory.md, "Pitch").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PitchModel {
    /// The whole small rotation of the section about the radius, δ = −e_X·θ
    /// = −(φ cos Λ − w′ sin Λ) on a swept element: bending of a swept blade pitches the strip.
    #[default]
    SectionRotation,
    /// The elastic twist about the radius alone, δ = −φ cos Λ (the paper's wording: "δ is
    /// defined as the elastic twist angle about the radius").
    ElasticTwist,
}
