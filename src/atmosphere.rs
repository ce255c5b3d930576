//! The air the blade flies in: a fixed state, the ISA standard atmosphere at an altitude, or a
//! closed-circuit wind tunnel at constant total pressure and temperature (docs/method/atmosphere.md).
//!
//! Dry air as a perfect gas, R = 287.052 87 J/(kg·K), γ = 1.4; a = √(γRT), ρ = p/(RT).

use crate::error::{require_positive, Error, Result};
use serde::{Deserialize, Serialize};

/// Specific gas constant of dry air R [J/(kg·K)] (ISA, ICAO Doc 7488).
pub const GAS_CONSTANT: f64 = 287.052_87;
/// Ratio of specific heats γ of air.
pub const HEAT_RATIO: f64 = 1.4;
/// Standard gravity g₀ [m/s²].
const GRAVITY: f64 = 9.806_65;
/// Sea-level temperature [K] and pressure [Pa] of the ISA.
const SEA_LEVEL: (f64, f64) = (288.15, 101_325.0);
/// Tropospheric lapse rate [K/m] and the tropopause's geopotential altitude [m].
const LAPSE_RATE: f64 = 0.0065;
const TROPOPAUSE: f64 = 11_000.0;
/// Top of the ISA layers implemented (the isothermal layer ends at 20 km).
pub const MAX_ALTITUDE: f64 = 20_000.0;

/// The static state of the air at one operating point (what the aerodynamics uses).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Atmosphere {
    /// Static density ρ [kg/m³].
    pub density_kg_m3: f64,
    /// Speed of sound a [m/s].
    pub speed_of_sound_m_s: f64,
}

/// Static temperature, pressure, density and speed of sound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasState {
    pub temperature_k: f64,
    pub pressure_pa: f64,
    pub density_kg_m3: f64,
    pub speed_of_sound_m_s: f64,
}

impl GasState {
    /// The state of a perfect gas at temperature T and pressure p: ρ = p/(RT), a = √(γRT).
    pub fn of(temperature_k: f64, pressure_pa: f64) -> GasState {
        GasState {
            temperature_k,
            pressure_pa,
            density_kg_m3: pressure_pa / (GAS_CONSTANT * temperature_k),
            speed_of_sound_m_s: (HEAT_RATIO * GAS_CONSTANT * temperature_k).sqrt(),
        }
    }

    pub fn atmosphere(&self) -> Atmosphere {
        Atmosphere { density_kg_m3: self.density_kg_m3, speed_of_sound_m_s: self.speed_of_sound_m_s }
    }
}

/// ISA standard atmosphere at geopotential altitude H [m], 0 … 20 km:
/// troposphere T = T₀ − LH, p = p₀(T/T₀)^(g₀/(LR)); above 11 km T = 216.65 K,
/// p = p₁₁ exp(−g₀(H − 11 km)/(RT)).
pub fn isa(altitude_m: f64) -> Result<GasState> {
    const FIELD: &str = "operating.altitude_m";
    if !altitude_m.is_finite() || !(0.0..=MAX_ALTITUDE).contains(&altitude_m) {
        return Err(Error::input(FIELD, format!("must lie in 0 … {MAX_ALTITUDE} m (the ISA layers implemented), got {altitude_m}")));
    }
    let (t0, p0) = SEA_LEVEL;
    let exponent = GRAVITY / (LAPSE_RATE * GAS_CONSTANT);
    let troposphere = |h: f64| {
        let t = t0 - LAPSE_RATE * h;
        (t, p0 * (t / t0).powf(exponent))
    };
    let (t, p) = if altitude_m <= TROPOPAUSE {
        troposphere(altitude_m)
    } else {
        let (t11, p11) = troposphere(TROPOPAUSE);
        (t11, p11 * (-GRAVITY * (altitude_m - TROPOPAUSE) / (GAS_CONSTANT * t11)).exp())
    };
    Ok(GasState::of(t, p))
}

/// Static state in a tunnel at total pressure p₀ and total temperature T₀ where the flow has
/// Mach M (isentropic): T = T₀/(1 + (γ−1)M²/2), p = p₀(T/T₀)^(γ/(γ−1)).
pub fn isentropic_static(total_pressure_pa: f64, total_temperature_k: f64, mach: f64) -> GasState {
    let t = total_temperature_k / (1.0 + 0.5 * (HEAT_RATIO - 1.0) * mach * mach);
    let p = total_pressure_pa * (t / total_temperature_k).powf(HEAT_RATIO / (HEAT_RATIO - 1.0));
    GasState::of(t, p)
}

/// How the air state follows the flight Mach along the operating line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AirModel {
    /// The same ρ and a at every point (the case's `air_density`, `speed_of_sound`).
    Fixed(Atmosphere),
    /// ISA at one altitude: the same state at every point.
    Standard { altitude_m: f64, state: Atmosphere },
    /// A tunnel at constant total conditions: the static state falls with Mach.
    WindTunnel { total_pressure_pa: f64, total_temperature_k: f64 },
}

impl AirModel {
    /// The static air at flight Mach `mach`.
    pub fn at_mach(&self, mach: f64) -> Atmosphere {
        match *self {
            AirModel::Fixed(a) | AirModel::Standard { state: a, .. } => a,
            AirModel::WindTunnel { total_pressure_pa, total_temperature_k } => {
                isentropic_static(total_pressure_pa, total_temperature_k, mach).atmosphere()
            }
        }
    }

    /// The air model in words for a read-out: "fixed air, ρ = …", "ISA at 10668 m, ρ = …", "wind tunnel, p₀ = …".
    pub fn describe(&self) -> String {
        match *self {
            AirModel::Fixed(a) => format!("fixed air, ρ = {:.4} kg/m³, a = {:.1} m/s", a.density_kg_m3, a.speed_of_sound_m_s),
            AirModel::Standard { altitude_m, state } => {
                format!("ISA at {altitude_m:.0} m, ρ = {:.4} kg/m³, a = {:.1} m/s", state.density_kg_m3, state.speed_of_sound_m_s)
            }
            AirModel::WindTunnel { total_pressure_pa, total_temperature_k } => {
                format!("wind tunnel, p₀ = {total_pressure_pa:.0} Pa, T₀ = {total_temperature_k:.2} K")
            }
        }
    }
}

/// Check a tunnel's total conditions, naming the case keys.
pub fn validate_tunnel(total_pressure_pa: f64, total_temperature_k: f64) -> Result<()> {
    require_positive("operating.wind_tunnel.total_pressure_pa", total_pressure_pa)?;
    require_positive("operating.wind_tunnel.total_temperature_k", total_temperature_k)?;
    if total_temperature_k > 1000.0 {
        return Err(Error::input(
            "operating.wind_tunnel.total_temperature_k",
            format!("{total_temperature_k} K is not an air tunnel's stagnation temperature (expected below 1000 K)"),
        ));
    }
    Ok(())
}
