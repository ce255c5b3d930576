//! The case file: blade geometry, material or section properties, operating line, analysis settings.
//!
//! A case is plain JSON (every key is documented in the README, "Case files"). Parsing reports the
//! dotted path of a malformed key (`blade.stations[3].chord`), and `Case::validate` checks physical
//! ranges with the same naming. Presets are shipped as such files under `presets/`.

use crate::coupling::pitch::PitchModel;
use crate::atmosphere::{isa, validate_tunnel, AirModel, Atmosphere};
use crate::error::{require_finite, require_positive, Error, Result};
use crate::material::Orthotropic;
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
    /// Airfoil family of the thickness form. Only `"naca16"` is implemented.
    #[serde(default = "naca16")]
    pub airfoil: String,
    /// Spanwise stations, radii increasing; blade properties are interpolated linearly between them.
    pub stations: Vec<Station>,
    /// Lamina constants, for blades built of one unidirectional material (homogeneous anisotropy).
    /// Either `material` or every station's `section` must be given.
    #[serde(default)]
    pub material: Option<Orthotropic>,
    /// Fibre sweep Λ_F [deg] measured from the pitch-change axis in the blade plane, positive swept back.
    #[serde(default)]
    pub fiber_deg: f64,
    /// Out-of-plane fibre angle [deg] (rotation about the chord), positive tip-fibre towards +ζ.
    #[serde(default)]
    pub fiber_out_of_plane_deg: f64,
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

/// Section properties given directly, as from another section tool or a published wing (Goland).
/// Stiffnesses refer to the elastic axis (shear centre); chordwise positions are fractions of the
/// chord from the leading edge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DirectSection {
    /// Mass per unit length m [kg/m].
    pub mass_per_length: f64,
    /// Polar mass moment of inertia per unit length about the elastic axis I_θ [kg·m].
    pub polar_inertia: f64,
    /// Flapwise mass moment ∫ρζ² dA [kg·m] (part of I_θ; the propeller moment needs it). Default 0.
    #[serde(default)]
    pub flap_inertia: f64,
    /// Elastic axis (shear centre) position, fraction of chord from the leading edge.
    pub elastic_axis: f64,
    /// Centre of mass position, fraction of chord from the leading edge.
    pub center_of_mass: f64,
    /// Axial stiffness EA [N]. Default: effectively inextensible (10⁶ · EI_flap / c²).
    #[serde(default)]
    pub ea: Option<f64>,
    /// Flapwise bending stiffness EI_flap [N·m²].
    pub ei_flap: f64,
    /// Chordwise (lag) bending stiffness EI_lag [N·m²]. Default: 100 · EI_flap.
    #[serde(default)]
    pub ei_lag: Option<f64>,
    /// Torsional stiffness GJ [N·m²].
    pub gj: f64,
    /// Flap-bending–twist coupling K_ft [N·m²] (docs/method/beam-model.md §3.4 sign). Default 0.
    #[serde(default)]
    pub k_flap_twist: f64,
    /// Extension–twist coupling K_eφ [N·m]. Default 0.
    #[serde(default)]
    pub k_ext_twist: f64,
    /// Squared radius of gyration k_A² of the tension-carrying area [m²] (trapeze effect). Default 0.
    #[serde(default)]
    pub tension_radius_sq: f64,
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
}

/// The design what-ifs of the page's form (README "Case files"): factors on the geometry of
/// every station and new operating values; `None` leaves a value as it is.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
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
}

impl Default for Analysis {
    fn default() -> Self {
        Analysis {
            elements: default_elements(),
            modes: default_modes(),
            coriolis: true,
            structural_damping: 0.0,
            aero_pitch: PitchModel::default(),
        }
    }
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

/// Names of the shipped presets; the first is the default.
pub const PRESET_NAMES: [&str; 3] = ["sr3", "uniform-beam", "goland"];

/// The shipped preset `name` (`sr3`, `uniform-beam`, `goland`).
pub fn preset(name: &str) -> Result<Case> {
    let text = match name {
        "sr3" => include_str!("../presets/sr3.json"),
        "uniform-beam" => include_str!("../presets/uniform-beam.json"),
        "goland" => include_str!("../presets/goland.json"),
        _ => {
            return Err(Error::input(
                "preset",
                format!("unknown preset `{name}`; choose one of {}", PRESET_NAMES.join(", ")),
            ))
        }
    };
    Case::from_json(text)
}

impl Case {
    /// Parse and validate a case from JSON text. Errors name the offending key.
    pub fn from_json(text: &str) -> Result<Case> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let case: Case = serde_path_to_error::deserialize(de).map_err(|e| {
            use serde_json::error::Category;
            if matches!(e.inner().classify(), Category::Syntax | Category::Eof) {
                return syntax_error(text, e.inner());
            }
            let path = e.path().to_string();
            let message = e.into_inner().to_string();
            let field = if path == "." { "case".to_string() } else { path };
            let field = if field == "operating" { locate_in_operating(text, &message).unwrap_or(field) } else { field };
            Error::input(field, message)
        })?;
        case.validate()?;
        Ok(case)
    }

    /// Serialise back to pretty JSON (the page's "download case").
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Physical-range checks. Each error names the key in the case file.
    pub fn validate(&self) -> Result<()> {
        let b = &self.blade;
        if b.blades == 0 {
            return Err(Error::input("blade.blades", "must be at least 1"));
        }
        require_positive("blade.tip_radius", b.tip_radius)?;
        require_finite("blade.root_radius", b.root_radius)?;
        if b.root_radius < 0.0 || b.root_radius >= b.tip_radius {
            return Err(Error::input("blade.root_radius", "must lie in [0, tip_radius)"));
        }
        if b.airfoil != "naca16" {
            return Err(Error::input("blade.airfoil", format!("unknown airfoil `{}`; only `naca16` is implemented", b.airfoil)));
        }
        require_finite("blade.fiber_deg", b.fiber_deg)?;
        require_finite("blade.fiber_out_of_plane_deg", b.fiber_out_of_plane_deg)?;
        if b.stations.len() < 2 {
            return Err(Error::input("blade.stations", format!("needs at least 2 stations, got {}", b.stations.len())));
        }
        let mut previous = f64::NEG_INFINITY;
        for (i, s) in b.stations.iter().enumerate() {
            let p = format!("blade.stations[{i}]");
            require_finite(&format!("{p}.radius"), s.radius)?;
            if s.radius <= previous {
                return Err(Error::input(format!("{p}.radius"), "radii must increase strictly from station to station"));
            }
            previous = s.radius;
            require_positive(&format!("{p}.chord"), s.chord)?;
            require_finite(&format!("{p}.twist_deg"), s.twist_deg)?;
            require_finite(&format!("{p}.sweep_deg"), s.sweep_deg)?;
            if s.sweep_deg.abs() >= 80.0 {
                return Err(Error::input(format!("{p}.sweep_deg"), "must lie within ±80°"));
            }
            match &s.section {
                Some(d) => d.validate(&format!("{p}.section"))?,
                None => {
                    if b.material.is_none() {
                        return Err(Error::input(
                            format!("{p}.section"),
                            "no section properties and no blade.material to compute them from",
                        ));
                    }
                    require_positive(&format!("{p}.thickness_ratio"), s.thickness_ratio)?;
                    if s.thickness_ratio > 0.5 {
                        return Err(Error::input(format!("{p}.thickness_ratio"), "must not exceed 0.5 for a thin-section model"));
                    }
                }
            }
        }
        let first = b.stations[0].radius;
        let last = b.stations[b.stations.len() - 1].radius;
        if b.root_radius < first - 1e-12 {
            return Err(Error::input("blade.root_radius", format!("lies inboard of the first station (r = {first})")));
        }
        if b.tip_radius > last * 1.05 + 1e-12 {
            return Err(Error::input(
                "blade.tip_radius",
                format!("lies more than 5 % outboard of the last station (r = {last}); add a tip station"),
            ));
        }
        if let Some(m) = &b.material {
            m.validate("blade.material")?;
        }
        match &self.operating {
            Operating::Propeller { advance_ratio, pitch_075_deg, mach_min, mach_max, speeds, .. } => {
                require_positive("operating.advance_ratio", *advance_ratio)?;
                require_finite("operating.pitch_075_deg", *pitch_075_deg)?;
                if pitch_075_deg.abs() >= 90.0 {
                    return Err(Error::input("operating.pitch_075_deg", "must lie within ±90°"));
                }
                require_positive("operating.mach_min", *mach_min)?;
                require_positive("operating.mach_max", *mach_max)?;
                if mach_max < mach_min {
                    return Err(Error::input("operating.mach_max", "must not be below mach_min"));
                }
                if *mach_max >= 1.0 {
                    return Err(Error::input("operating.mach_max", "flight Mach must be subsonic (< 1)"));
                }
                check_speeds(*speeds)?;
                self.check_air()?;
                self.check_effective_mach()?;
            }
            Operating::Wing { speed_min, speed_max, speeds, air_density, speed_of_sound } => {
                require_positive("operating.speed_min", *speed_min)?;
                require_positive("operating.speed_max", *speed_max)?;
                if speed_max < speed_min {
                    return Err(Error::input("operating.speed_max", "must not be below speed_min"));
                }
                check_speeds(*speeds)?;
                require_positive("operating.air_density", *air_density)?;
                require_positive("operating.speed_of_sound", *speed_of_sound)?;
                if speed_max / speed_of_sound >= 1.0 {
                    return Err(Error::input("operating.speed_max", "must be subsonic (below speed_of_sound)"));
                }
            }
        }
        let a = &self.analysis;
        if a.elements == 0 || a.elements > 200 {
            return Err(Error::input("analysis.elements", format!("must lie in 1 … 200, got {}", a.elements)));
        }
        if a.modes == 0 || a.modes > 8 * a.elements {
            return Err(Error::input("analysis.modes", format!("must lie in 1 … 8·elements = {}, got {}", 8 * a.elements, a.modes)));
        }
        require_finite("analysis.structural_damping", a.structural_damping)?;
        if !(0.0..1.0).contains(&a.structural_damping) {
            return Err(Error::input("analysis.structural_damping", "must lie in [0, 1)"));
        }
        Ok(())
    }

    /// Exactly one description of the air: `air_density` with `speed_of_sound`, `altitude_m`, or
    /// `wind_tunnel`. Errors name the key.
    fn check_air(&self) -> Result<()> {
        let Operating::Propeller { air_density, speed_of_sound, altitude_m, wind_tunnel, .. } = &self.operating else {
            return Ok(());
        };
        let fixed = air_density.is_some() || speed_of_sound.is_some();
        let given: Vec<&str> = [(fixed, "air_density/speed_of_sound"), (altitude_m.is_some(), "altitude_m"), (wind_tunnel.is_some(), "wind_tunnel")]
            .iter()
            .filter(|g| g.0)
            .map(|g| g.1)
            .collect();
        if given.len() > 1 {
            let key = if altitude_m.is_some() { "operating.altitude_m" } else { "operating.wind_tunnel" };
            return Err(Error::input(key, format!("contradicts {}: give only one description of the air", given.join(" and "))));
        }
        if let Some(h) = altitude_m {
            isa(*h)?;
        } else if let Some(t) = wind_tunnel {
            validate_tunnel(t.total_pressure_pa, t.total_temperature_k)?;
        } else {
            let missing = "the air is not given: set air_density and speed_of_sound, or altitude_m, or wind_tunnel";
            match (air_density, speed_of_sound) {
                (None, None) => return Err(Error::input("operating.air_density", missing)),
                (Some(_), None) => return Err(Error::input("operating.speed_of_sound", "is missing: give it with air_density")),
                (None, Some(_)) => return Err(Error::input("operating.air_density", "is missing: give it with speed_of_sound")),
                (Some(rho), Some(a)) => {
                    require_positive("operating.air_density", *rho)?;
                    require_positive("operating.speed_of_sound", *a)?;
                }
            }
        }
        Ok(())
    }

    /// The cascade theory is subsonic: at `mach_max` every station's effective Mach
    /// M₀cos Λ = √(V² + (Ωr)²) cos Λ / a (without the small induced velocity) must be below 1.
    fn check_effective_mach(&self) -> Result<()> {
        let Operating::Propeller { advance_ratio, mach_max, .. } = self.operating else {
            return Ok(());
        };
        let air = self.air_model().at_mach(mach_max);
        let v = mach_max * air.speed_of_sound_m_s;
        let omega = crate::units::propeller_rotor_speed(v, advance_ratio, self.blade.tip_radius);
        for (i, s) in self.blade.stations.iter().enumerate() {
            let m_eff = (v * v + (omega * s.radius).powi(2)).sqrt() * s.sweep_deg.to_radians().cos() / air.speed_of_sound_m_s;
            if m_eff >= 1.0 {
                return Err(Error::input(
                    "operating.mach_max",
                    format!(
                        "at flight Mach {mach_max} station {i} (r = {} m) has effective Mach M₀cos Λ = {m_eff:.3} ≥ 1, outside the subsonic cascade theory; lower mach_max",
                        s.radius
                    ),
                ));
            }
        }
        Ok(())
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

    /// The same case with the design edit `d` applied and validated (errors name the case key, or
    /// the edit's own field for a bad factor).
    pub fn with_design(&self, d: &DesignEdit) -> Result<Case> {
        let mut c = self.clone();
        for (name, factor) in [("chord_scale", d.chord_scale), ("thickness_scale", d.thickness_scale), ("sweep_scale", d.sweep_scale)] {
            if let Some(f) = factor {
                if !f.is_finite() || f < 0.0 || (f == 0.0 && name != "sweep_scale") {
                    return Err(Error::input(name, format!("must be a {} factor, got {f}", if name == "sweep_scale" { "non-negative" } else { "positive" })));
                }
            }
        }
        for s in &mut c.blade.stations {
            if let Some(f) = d.chord_scale {
                s.chord *= f;
            }
            if let Some(f) = d.thickness_scale {
                s.thickness_ratio *= f;
            }
            if let Some(f) = d.sweep_scale {
                s.sweep_deg = (s.sweep_deg.to_radians().tan() * f).atan().to_degrees();
            }
        }
        if let Some(b) = d.blades {
            c.blade.blades = b;
        }
        if let Some(m) = d.material {
            c.blade.material = Some(m);
        }
        if let Operating::Propeller { advance_ratio, pitch_075_deg, mach_min, mach_max, .. } = &mut c.operating {
            let set = |target: &mut f64, v: Option<f64>| {
                if let Some(v) = v {
                    *target = v;
                }
            };
            set(advance_ratio, d.advance_ratio);
            set(pitch_075_deg, d.pitch_075_deg);
            set(mach_min, d.mach_min);
            set(mach_max, d.mach_max);
        } else if d.advance_ratio.or(d.pitch_075_deg).or(d.mach_min).or(d.mach_max).is_some() {
            return Err(Error::input("operating.kind", "J, β₀.₇₅ and the Mach range apply to propeller lines; this case is a fixed wing"));
        }
        c.validate()?;
        Ok(c)
    }

    /// The case's modelling choices (pitch model and air).
    pub fn model_setting(&self) -> ModelSetting {
        let air = match &self.operating {
            Operating::Propeller { wind_tunnel: Some(t), .. } => {
                AirSetting::WindTunnel { total_pressure_pa: t.total_pressure_pa, total_temperature_k: t.total_temperature_k }
            }
            Operating::Propeller { altitude_m: Some(h), .. } => AirSetting::Altitude { altitude_m: *h },
            _ => {
                let a = match self.air_model() {
                    AirModel::Fixed(a) => a,
                    other => other.at_mach(0.0),
                };
                AirSetting::Fixed { air_density: a.density_kg_m3, speed_of_sound: a.speed_of_sound_m_s }
            }
        };
        ModelSetting { aero_pitch: self.analysis.aero_pitch, air: Some(air) }
    }

    /// The same case with the modelling choices `m` (validated; a wing takes only fixed air).
    pub fn with_model(&self, m: &ModelSetting) -> Result<Case> {
        let mut c = self.clone();
        c.analysis.aero_pitch = m.aero_pitch;
        let Some(air) = m.air else {
            c.validate()?;
            return Ok(c);
        };
        match (&mut c.operating, air) {
            (Operating::Propeller { air_density, speed_of_sound, altitude_m, wind_tunnel, .. }, air) => {
                (*air_density, *speed_of_sound, *altitude_m, *wind_tunnel) = match air {
                    AirSetting::Fixed { air_density, speed_of_sound } => (Some(air_density), Some(speed_of_sound), None, None),
                    AirSetting::Altitude { altitude_m } => (None, None, Some(altitude_m), None),
                    AirSetting::WindTunnel { total_pressure_pa, total_temperature_k } => {
                        (None, None, None, Some(WindTunnel { total_pressure_pa, total_temperature_k }))
                    }
                };
            }
            (Operating::Wing { air_density, speed_of_sound, .. }, AirSetting::Fixed { air_density: rho, speed_of_sound: a }) => {
                (*air_density, *speed_of_sound) = (rho, a);
            }
            (Operating::Wing { .. }, _) => {
                return Err(Error::input("operating.kind", "a fixed wing flies in fixed air; altitude and wind tunnel apply to propeller lines"))
            }
        }
        c.validate()?;
        Ok(c)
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
        self.blade.material.is_some() && self.blade.stations.iter().any(|s| s.section.is_none())
    }

    /// The same case with another fibre sweep [deg].
    pub fn with_fiber_deg(&self, fiber_deg: f64) -> Result<Case> {
        require_finite("fiber_deg", fiber_deg)?;
        let mut c = self.clone();
        c.blade.fiber_deg = fiber_deg;
        Ok(c)
    }
}

/// A JSON syntax error, at the place a reader would fix it: the parser notices a missing comma at
/// the next token, so "expected `,`" points just after the previous value instead.
fn syntax_error(text: &str, e: &serde_json::Error) -> Error {
    let (mut line, mut column) = (e.line(), e.column());
    let message = e.to_string();
    let what = message.split(" at line ").next().unwrap_or(&message).to_string();
    if what.starts_with("expected `,`") {
        let offset: usize = text.split_inclusive('\n').take(line.saturating_sub(1)).map(str::len).sum::<usize>() + column.saturating_sub(1);
        let before = text[..offset.min(text.len())].trim_end();
        line = before.matches('\n').count() + 1;
        column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    }
    Error::input("case", format!("JSON syntax: {what} at line {line} column {column}"))
}

/// The key inside `operating` that a serde error names only by its message: `operating` is an
/// internally tagged enum, which serde parses from a buffer that loses the path below it.
fn locate_in_operating(text: &str, message: &str) -> Option<String> {
    let root: serde_json::Value = serde_json::from_str(text).ok()?;
    let operating = root.get("operating")?.as_object()?;
    let quoted = |prefix: &str| message.strip_prefix(prefix).and_then(|rest| rest.split('`').next()).map(str::to_string);
    let mut keys: Vec<(String, &serde_json::Value)> = Vec::new();
    for (k, v) in operating {
        keys.push((format!("operating.{k}"), v));
        if let Some(inner) = v.as_object() {
            keys.extend(inner.iter().map(|(ik, iv)| (format!("operating.{k}.{ik}"), iv)));
        }
    }
    if let Some(name) = quoted("unknown field `") {
        return keys.iter().find(|(path, _)| path.rsplit('.').next() == Some(name.as_str())).map(|(p, _)| p.clone());
    }
    if let Some(name) = quoted("missing field `") {
        let nested = ["total_pressure_pa", "total_temperature_k"].contains(&name.as_str()) && operating.contains_key("wind_tunnel");
        return Some(if nested { format!("operating.wind_tunnel.{name}") } else { format!("operating.{name}") });
    }
    // "invalid type: string \"fast\", expected f64": the one key whose value has that JSON type.
    let kind = message.strip_prefix("invalid type: ")?.split([' ', ',']).next()?;
    let of_kind = |v: &serde_json::Value| match kind {
        "string" => v.is_string(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        "map" => v.is_object(),
        "sequence" => v.is_array(),
        "integer" | "floating" => v.is_number(),
        _ => false,
    };
    let candidates: Vec<&String> = keys.iter().filter(|(p, v)| p != "operating.kind" && of_kind(v)).map(|(p, _)| p).collect();
    (candidates.len() == 1).then(|| candidates[0].clone())
}

fn check_speeds(n: usize) -> Result<()> {
    if !(2..=400).contains(&n) {
        return Err(Error::input("operating.speeds", format!("must lie in 2 … 400, got {n}")));
    }
    Ok(())
}

impl DirectSection {
    fn validate(&self, p: &str) -> Result<()> {
        require_positive(&format!("{p}.mass_per_length"), self.mass_per_length)?;
        require_positive(&format!("{p}.polar_inertia"), self.polar_inertia)?;
        require_finite(&format!("{p}.flap_inertia"), self.flap_inertia)?;
        if self.flap_inertia < 0.0 || self.flap_inertia > self.polar_inertia {
            return Err(Error::input(format!("{p}.flap_inertia"), "must lie in [0, polar_inertia]"));
        }
        for (k, v) in [("elastic_axis", self.elastic_axis), ("center_of_mass", self.center_of_mass)] {
            require_finite(&format!("{p}.{k}"), v)?;
            if !(-0.5..=1.5).contains(&v) {
                return Err(Error::input(format!("{p}.{k}"), "is a fraction of the chord from the leading edge; expected 0 … 1"));
            }
        }
        if let Some(ea) = self.ea {
            require_positive(&format!("{p}.ea"), ea)?;
        }
        require_positive(&format!("{p}.ei_flap"), self.ei_flap)?;
        if let Some(v) = self.ei_lag {
            require_positive(&format!("{p}.ei_lag"), v)?;
        }
        require_positive(&format!("{p}.gj"), self.gj)?;
        require_finite(&format!("{p}.k_flap_twist"), self.k_flap_twist)?;
        require_finite(&format!("{p}.k_ext_twist"), self.k_ext_twist)?;
        require_finite(&format!("{p}.tension_radius_sq"), self.tension_radius_sq)?;
        if self.k_flap_twist * self.k_flap_twist >= self.ei_flap * self.gj {
            return Err(Error::input(
                format!("{p}.k_flap_twist"),
                "K_ft² must be below EI_flap·GJ (otherwise the section stiffness is not positive definite)",
            ));
        }
        if self.tension_radius_sq < 0.0 {
            return Err(Error::input(format!("{p}.tension_radius_sq"), "must not be negative"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_parse() {
        for name in PRESET_NAMES {
            preset(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }

    #[test]
    fn bad_key_is_named() {
        let mut v: serde_json::Value = serde_json::from_str(include_str!("../presets/sr3.json")).unwrap();
        v["blade"]["stations"][3]["chord"] = serde_json::json!("wide");
        let err = Case::from_json(&v.to_string()).unwrap_err();
        match err {
            Error::Input { field, .. } => assert_eq!(field, "blade.stations[3].chord"),
            e => panic!("{e}"),
        }
        let mut w: serde_json::Value = serde_json::from_str(include_str!("../presets/sr3.json")).unwrap();
        w["operating"]["mach_max"] = serde_json::json!("fast");
        match Case::from_json(&w.to_string()).unwrap_err() {
            Error::Input { field, .. } => assert_eq!(field, "operating.mach_max"),
            e => panic!("{e}"),
        }
        w["operating"]["mach_max"] = serde_json::json!(0.8);
        w["operating"]["machmax"] = serde_json::json!(0.8);
        match Case::from_json(&w.to_string()).unwrap_err() {
            Error::Input { field, .. } => assert_eq!(field, "operating.machmax"),
            e => panic!("{e}"),
        }
        // A missing comma is reported where it is missing, not at the next key.
        let text = include_str!("../presets/sr3.json").replacen("\"blades\": 8,", "\"blades\": 8", 1);
        match Case::from_json(&text).unwrap_err() {
            Error::Input { field, message } => {
                assert_eq!(field, "case");
                let line = text.lines().position(|l| l.contains("\"blades\": 8")).unwrap() + 1;
                let column = text.lines().nth(line - 1).unwrap().len() + 1;
                assert!(message.contains(&format!("at line {line} column {column}")), "{message}");
            }
            e => panic!("{e}"),
        }
        v["blade"]["stations"][3]["chord"] = serde_json::json!(-1.0);
        match Case::from_json(&v.to_string()).unwrap_err() {
            Error::Input { field, .. } => assert_eq!(field, "blade.stations[3].chord"),
            e => panic!("{e}"),
        }
    }
}
