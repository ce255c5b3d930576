//! The case file's schema: the JSON types of a case (every key is documented in the README,
//! "Case files") and the questions a reader asks of it. Parsing is in `parse.rs`, the range checks
//! in `validate.rs`, the edits in `edits.rs`; the domain types the model is built of come out of
//! `convert.rs`.

use crate::atmosphere::{isa, AirModel, Atmosphere};
use crate::coupling::pitch::PitchModel;
use crate::material::Orthotropic;
pub use crate::section::DirectSection;
use serde::{Deserialize, Serialize};

/// A complete analysis case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Short name (shown in the page).
    #[serde(default)]
    pub name: String,
    /// Free text: where the data come from, what is a stand-in.
    #[serde(default)]
    pub description: String,
    /// The data are a stand-in, not a published design (the page says so above the description).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub stand_in: bool,
    /// Where the data and their checks are documented (notes of this repository, papers); the
    /// case file keeps them, the page does not show them.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub references: Vec<String>,
    pub blade: Blade,
    pub operating: Operating,
    #[serde(default)]
    pub analysis: Analysis,
}

/// Blade (or wing) geometry and construction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Blade {
    /// Number of blades B (1 for a wing).
    #[serde(default = "one")]
    pub blades: usize,
    /// Tip radius R [m] (the blade ends here; for a wing, the semispan measured from the axis).
    pub tip_radius: f64,
    /// Root cut-off radius [m]: the clamped root of the beam (paper Eq. 8).
    pub root_radius: f64,
    /// Thickness form of the structural sections: `"naca16"` (default) or `"rectangular"` (a flat
    /// plate of constant thickness t·c).
    #[serde(default = "naca16")]
    pub airfoil: String,
    /// Spanwise stations, radii increasing; blade properties are interpolated linearly between them.
    pub stations: Vec<Station>,
    /// Lamina constants, for blades built of one unidirectional material (homogeneous anisotropy),
    /// and the default material of a laminate's plies. Either `material`, `laminate` or every
    /// station's `section` must be given.
    #[serde(default)]
    pub material: Option<Orthotropic>,
    /// The plies through the thickness of a laminated blade (docs/method/laminates.md §1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub laminate: Option<LaminateSpec>,
    /// Fibre sweep Λ_F [deg] measured from the pitch-change axis in the blade plane, positive swept back.
    #[serde(default)]
    pub fiber_deg: f64,
    /// Out-of-plane fibre angle [deg] (rotation about the chord), positive tip-fibre towards +ζ.
    #[serde(default)]
    pub fiber_out_of_plane_deg: f64,
    /// Blade-to-blade frequency mistuning (docs/method/mistuning.md); absent: a tuned rotor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mistuning: Option<MistuningSpec>,
}

/// A mistuning pattern as the case file gives it: fractional frequency deviations δ_j of the
/// blades j = 0 … B−1 (blade j's modal stiffness (1 + δ_j)² times the tuned one, every mode),
/// blade j + 1 the one following blade j (docs/method/mistuning.md §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum MistuningSpec {
    /// δ_j = ε(−1)^j (even blades stiffer for ε > 0); needs an even blade count.
    Alternate(f64),
    /// δ_0 … δ_{B−1}, one per blade.
    Pattern(Vec<f64>),
    /// δ_j drawn from a normal distribution of standard deviation `std`, seeded.
    Random(RandomMistuning),
}

/// A seeded random mistuning pattern.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomMistuning {
    pub std: f64,
    pub seed: u64,
}

/// A laminate as the case file gives it (docs/method/laminates.md §1): the listed plies, from the
/// ζ = −τ face inwards, repeated `repeat` times, then (with `symmetry`) mirrored about the
/// mid-plane. Each listed ply's `fraction` is its share of the thickness together with all its
/// copies; without fractions the listed plies share the thickness equally.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaminateSpec {
    pub plies: Vec<PlySpec>,
    /// How many times the listed sequence is stacked (the n of [45/0]ₙₛ). Default 1.
    #[serde(default = "one")]
    pub repeat: usize,
    /// `"none"` (default: the list is the whole stack), `"symmetric"` (the list is the half from
    /// the ζ = −τ face to the mid-plane, mirrored) or `"antisymmetric"` (mirrored with the angles
    /// negated).
    #[serde(default)]
    pub symmetry: Symmetry,
    /// Which plies the fibre sweep Λ_F turns: `"all"` (default), `"none"`, or a list of indices into
    /// `plies` (each listed ply with all its copies).
    #[serde(default)]
    pub rotate: PlyRotation,
}

/// One listed ply.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlySpec {
    /// Ply angle θ [deg] in the blade plane from the pitch-change axis, positive swept back (the
    /// sense of `fiber_deg`); a turned ply's fibre sweep is θ + Λ_F.
    pub angle_deg: f64,
    /// Share of the local section thickness (with its copies); all plies give one or none does.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fraction: Option<f64>,
    /// The ply's material: a key of the material list (`"glass_epoxy"`) or the lamina constants;
    /// default `blade.material`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<PlyMaterial>,
}

/// A ply's material: a name from `material::material_library` or the lamina constants.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum PlyMaterial {
    Named(String),
    Constants(Orthotropic),
}

// By hand rather than `untagged`, whose error ("did not match any variant") names no field.
impl<'de> Deserialize<'de> for PlyMaterial {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        use serde::de::Error as _;
        match serde_json::Value::deserialize(d)? {
            serde_json::Value::String(name) => Ok(PlyMaterial::Named(name)),
            v @ serde_json::Value::Object(_) => serde_json::from_value(v).map(PlyMaterial::Constants).map_err(D::Error::custom),
            v => Err(D::Error::custom(format!(
                "expected a name from the material list or the lamina constants {{density, e_l, e_t, g_lt, nu_lt, nu_tt}}, got {v}"
            ))),
        }
    }
}

/// Mirror of the listed plies about the mid-plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Symmetry {
    #[default]
    None,
    Symmetric,
    Antisymmetric,
}

/// The plies the fibre sweep turns: `"all"`, `"none"` or listed plies by index.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum PlyRotation {
    Word(String),
    Plies(Vec<usize>),
}

impl<'de> Deserialize<'de> for PlyRotation {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        use serde::de::Error as _;
        let expected = "expected \"all\", \"none\" or a list of ply indices";
        match serde_json::Value::deserialize(d)? {
            serde_json::Value::String(word) => Ok(PlyRotation::Word(word)),
            v @ serde_json::Value::Array(_) => {
                serde_json::from_value(v).map(PlyRotation::Plies).map_err(|_| D::Error::custom(format!("{expected} (whole numbers ≥ 0)")))
            }
            v => Err(D::Error::custom(format!("{expected}, got {v}"))),
        }
    }
}

impl Default for PlyRotation {
    fn default() -> Self {
        PlyRotation::Word("all".into())
    }
}

/// One spanwise station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Station {
    /// Radius r [m] from the rotation axis, along the pitch-change axis.
    pub radius: f64,
    /// Chord c [m] of the section normal to the pitch-change axis.
    pub chord: f64,
    /// Thickness ratio t/c of that section.
    #[serde(default)]
    pub thickness_ratio: f64,
    /// Pretwist Δβ [deg] measured from the blade angle at 0.75R (the paper's β(r)).
    #[serde(default)]
    pub twist_deg: f64,
    /// Local sweep Λ [deg] of the mid-chord line in the blade plane, positive swept back.
    #[serde(default)]
    pub sweep_deg: f64,
    /// Section properties given directly (overrides the material and NACA 16 computation).
    #[serde(default)]
    pub section: Option<DirectSection>,
}

/// The operating condition swept by the flutter analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Operating {
    /// A propeller line: advance ratio J = πV/(ΩR) fixed, flight Mach proportional to Ω.
    Propeller {
        advance_ratio: f64,
        /// Blade angle β_0.75 at 0.75R [deg], measured from the plane of rotation.
        pitch_075_deg: f64,
        /// Flight Mach range of the operating line.
        mach_min: f64,
        mach_max: f64,
        /// Number of points along the line.
        #[serde(default = "default_speeds")]
        speeds: usize,
        /// Air density ρ [kg/m³], with `speed_of_sound` (fixed air at every point).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        air_density: Option<f64>,
        /// Speed of sound a [m/s], with `air_density`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        speed_of_sound: Option<f64>,
        /// Geopotential altitude [m] of the ISA standard atmosphere (instead of `air_density`
        /// and `speed_of_sound`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        altitude_m: Option<f64>,
        /// A wind tunnel at constant total conditions (instead of the two above): the static air
        /// follows the isentropic relations at each point's flight Mach.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        wind_tunnel: Option<WindTunnel>,
    },
    /// A fixed wing in uniform flow (validation: Goland). No rotation.
    Wing {
        /// Flight speed range [m/s].
        speed_min: f64,
        speed_max: f64,
        #[serde(default = "default_speeds")]
        speeds: usize,
        air_density: f64,
        /// Speed of sound a [m/s] (Mach of the strips). Default 340.3.
        #[serde(default = "default_sound")]
        speed_of_sound: f64,
    },
}

/// Total (stagnation) conditions of a wind tunnel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindTunnel {
    /// Total pressure p₀ [Pa].
    pub total_pressure_pa: f64,
    /// Total temperature T₀ [K].
    pub total_temperature_k: f64,
}

/// The air of a propeller line, as one value (the page's Model panel, the reproduction study).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum AirSetting {
    /// `air_density` [kg/m³] and `speed_of_sound` [m/s].
    Fixed { air_density: f64, speed_of_sound: f64 },
    /// `altitude_m` of the ISA [m].
    Altitude { altitude_m: f64 },
    /// `wind_tunnel` total conditions [Pa], [K].
    WindTunnel { total_pressure_pa: f64, total_temperature_k: f64 },
}

/// The modelling choices a user switches without editing the case file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSetting {
    pub aero_pitch: PitchModel,
    /// `None` keeps the case's own air.
    #[serde(default)]
    pub air: Option<AirSetting>,
    /// `analysis.structural_damping` ζ_s; `None` keeps the case's.
    #[serde(default)]
    pub structural_damping: Option<f64>,
    /// `analysis.tip_loss`; `None` keeps the case's.
    #[serde(default)]
    pub tip_loss: Option<bool>,
}

/// The design what-ifs of the page's form (README "Case files"): factors on the geometry of
/// every station and new operating values; `None` leaves a value as it is.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DesignEdit {
    /// Factor on every station's chord (t/c kept, so the thickness scales with it).
    pub chord_scale: Option<f64>,
    /// Factor on every station's thickness ratio t/c.
    pub thickness_scale: Option<f64>,
    /// Factor on tan Λ of every station, so the mid-chord line's offset ∫tan Λ dr scales with it.
    pub sweep_scale: Option<f64>,
    pub blades: Option<usize>,
    pub advance_ratio: Option<f64>,
    pub pitch_075_deg: Option<f64>,
    pub mach_min: Option<f64>,
    pub mach_max: Option<f64>,
    /// New lamina constants (the material list or custom).
    pub material: Option<Orthotropic>,
    /// A new construction: one fibre angle, or a laminate (`blade.laminate`).
    pub layup: Option<Layup>,
}

/// How the blade is built, as the design form's layup editor sets it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Layup {
    /// One material with its fibres at the fibre sweep (the paper's blade): no `blade.laminate`.
    Unidirectional,
    /// The plies of `blade.laminate`.
    Laminate(LaminateSpec),
}

/// Discretisation and solver settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Analysis {
    /// Number of beam finite elements n (8n DOF).
    #[serde(default = "default_elements")]
    pub elements: usize,
    /// Number of modes m kept in the modal reduction and reported.
    #[serde(default = "default_modes")]
    pub modes: usize,
    /// Include the Coriolis (gyroscopic) matrix in the dynamic analyses.
    #[serde(default = "yes")]
    pub coriolis: bool,
    /// Structural damping ratio applied to every mode in the flutter analysis.
    #[serde(default)]
    pub structural_damping: f64,
    /// What the aerodynamic pitch δ of a strip is: the whole section rotation about the radius
    /// (`section_rotation`, the default) or the elastic twist alone (`elastic_twist`).
    #[serde(default)]
    pub aero_pitch: PitchModel,
    /// Damping ratio of the margin level (default 0.015, g = 0.03: MIL-A-8870C): a band that
    /// structural damping at this level removes is reported as marginal, and the onset at this
    /// damping is reported beside the case's own.
    #[serde(default = "default_margin_damping")]
    pub margin_damping: f64,
    /// Prandtl's tip-loss factor F on the unsteady aerodynamic loads (default true).
    #[serde(default = "yes")]
    pub tip_loss: bool,
    /// Collocation points N of Smith's cascade theory (default 8; 4 … 24).
    #[serde(default = "default_collocation_points")]
    pub collocation_points: usize,
}

impl Default for Analysis {
    fn default() -> Self {
        Analysis {
            elements: default_elements(),
            modes: default_modes(),
            coriolis: true,
            structural_damping: 0.0,
            aero_pitch: PitchModel::default(),
            margin_damping: default_margin_damping(),
            tip_loss: true,
            collocation_points: default_collocation_points(),
        }
    }
}

fn default_margin_damping() -> f64 {
    0.015
}
fn default_collocation_points() -> usize {
    crate::aero::cascade::COLLOCATION_POINTS
}

fn one() -> usize {
    1
}
fn yes() -> bool {
    true
}
fn naca16() -> String {
    "naca16".into()
}
fn default_speeds() -> usize {
    25
}
fn default_sound() -> f64 {
    340.3
}
fn default_elements() -> usize {
    12
}
fn default_modes() -> usize {
    6
}

impl Case {
    /// Serialise back to pretty JSON (the page's "download case").
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// How the air follows the operating line (the case is validated, so exactly one
    /// description is given; missing values are NaN and rejected where they are used).
    pub fn air_model(&self) -> AirModel {
        match &self.operating {
            Operating::Propeller { wind_tunnel: Some(t), .. } => {
                AirModel::WindTunnel { total_pressure_pa: t.total_pressure_pa, total_temperature_k: t.total_temperature_k }
            }
            Operating::Propeller { altitude_m: Some(h), .. } => AirModel::Standard {
                altitude_m: *h,
                state: isa(*h).map(|s| s.atmosphere()).unwrap_or(Atmosphere { density_kg_m3: f64::NAN, speed_of_sound_m_s: f64::NAN }),
            },
            Operating::Propeller { air_density, speed_of_sound, .. } => AirModel::Fixed(Atmosphere {
                density_kg_m3: air_density.unwrap_or(f64::NAN),
                speed_of_sound_m_s: speed_of_sound.unwrap_or(f64::NAN),
            }),
            Operating::Wing { air_density, speed_of_sound, .. } => {
                AirModel::Fixed(Atmosphere { density_kg_m3: *air_density, speed_of_sound_m_s: *speed_of_sound })
            }
        }
    }

    /// Blade angle at 0.75R [rad] (zero for a wing).
    pub fn pitch_075(&self) -> f64 {
        match self.operating {
            Operating::Propeller { pitch_075_deg, .. } => pitch_075_deg.to_radians(),
            Operating::Wing { .. } => 0.0,
        }
    }

    /// Whether the case rotates (a propeller line) or not (a wing).
    pub fn is_rotating(&self) -> bool {
        matches!(self.operating, Operating::Propeller { .. })
    }

    /// Whether the case has an aerodynamic model: a propeller line needs every station at r > 0
    /// (momentum theory and the strips divide by r); a blade from the axis (`uniform-beam`) is a
    /// structural benchmark only.
    pub fn has_aerodynamics(&self) -> bool {
        !(self.is_rotating() && self.blade.stations.iter().any(|s| s.radius <= 0.0))
    }

    /// Whether the blade is built of a material whose fibre angle can be changed.
    pub fn has_material(&self) -> bool {
        self.problem_unchecked().fiber_applies()
    }
}
