//! The one place where the case file becomes domain types: the blade geometry and construction
//! (`crate::blade`), the strips' layout, the finite-element model (`structure`) and the momentum-theory input (`aero`).
//! Nothing below this layer reads the case file.

use super::schema::{Case, Operating};
use crate::aero::momentum::{MomentumInput, MomentumStation, DEFAULT_LIFT_SLOPE};
use crate::blade::{BladeGeometry, BladeStation, Construction, StripLayout};
use crate::error::{require_finite, require_positive, Error, Result};
use crate::structure::BladeModel;

/// The blade's planform and stations.
pub fn blade_geometry(case: &Case) -> BladeGeometry {
    let b = &case.blade;
    BladeGeometry {
        root_radius: b.root_radius,
        tip_radius: b.tip_radius,
        stations: b
            .stations
            .iter()
            .map(|s| BladeStation {
                radius: s.radius,
                chord: s.chord,
                thickness_ratio: s.thickness_ratio,
                twist_deg: s.twist_deg,
                sweep_deg: s.sweep_deg,
                section: s.section.clone(),
            })
            .collect(),
    }
}

/// What the blade is built of, at fibre sweep `fiber_deg` [deg] (the case's own
/// `blade.fiber_deg`, or another one an analysis sweeps over).
pub fn construction(case: &Case, fiber_deg: f64) -> Construction {
    let b = &case.blade;
    Construction { material: b.material, fiber_deg, fiber_out_of_plane_deg: b.fiber_out_of_plane_deg }
}

/// Where the aerodynamic strips of `case` sit: its geometry on `analysis.elements` elements at its
/// blade angle (the case validated). Nothing of the material or the fibre sweep enters.
pub fn strip_layout(case: &Case) -> Result<StripLayout> {
    case.validate()?;
    Ok(StripLayout::new(&blade_geometry(case), case.pitch_075(), case.analysis.elements))
}

impl BladeModel {
    /// Build the model of `case` with fibre sweep `fiber_deg` [deg] (ignored for direct sections):
    /// the case validated and converted ([`blade_geometry`], [`construction`]), then
    /// [`BladeModel::new`].
    pub fn from_case(case: &Case, fiber_deg: f64) -> Result<BladeModel> {
        case.validate()?;
        if !fiber_deg.is_finite() {
            return Err(Error::input("fiber_deg", format!("must be a finite number, got {fiber_deg}")));
        }
        BladeModel::new(&blade_geometry(case), &construction(case, fiber_deg), case.pitch_075(), case.analysis.elements)
    }
}

/// The momentum-theory input (`aero::momentum`) of a case at flight Mach `mach` on its operating line: V = M·a_sound,
/// Ω = πV/(J R), with ρ and a of the case's air model at that Mach. Stations are the case's `blade.stations`, blade angle = twist_deg + pitch_075_deg,
/// sweep = sweep_deg (both converted to radians); C_Lα = 2π, tip loss on. Propeller cases only.
pub fn momentum_input(case: &Case, mach: f64) -> Result<MomentumInput> {
    let (advance_ratio, pitch_075_deg) = match &case.operating {
        Operating::Propeller { advance_ratio, pitch_075_deg, .. } => (*advance_ratio, *pitch_075_deg),
        Operating::Wing { .. } => {
            return Err(Error::input(
                "operating.kind",
                "momentum theory needs a propeller operating line; this case is a fixed wing",
            ))
        }
    };
    require_positive("mach", mach)?;
    if mach >= 1.0 {
        return Err(Error::input("mach", format!("flight Mach must be subsonic (< 1), got {mach}")));
    }
    let air = case.air_model().at_mach(mach);
    let (air_density, speed_of_sound) = (air.density_kg_m3, air.speed_of_sound_m_s);
    require_positive("operating.advance_ratio", advance_ratio)?;
    require_finite("operating.pitch_075_deg", pitch_075_deg)?;
    require_positive("operating.air_density", air_density)?;
    require_positive("operating.speed_of_sound", speed_of_sound)?;
    require_positive("blade.tip_radius", case.blade.tip_radius)?;
    let v = mach * speed_of_sound;
    let omega = crate::units::propeller_rotor_speed(v, advance_ratio, case.blade.tip_radius);
    let input = MomentumInput {
        blades: case.blade.blades,
        tip_radius: case.blade.tip_radius,
        stations: case
            .blade
            .stations
            .iter()
            .map(|s| MomentumStation {
                radius: s.radius,
                chord: s.chord,
                blade_angle: (s.twist_deg + pitch_075_deg).to_radians(),
                sweep: s.sweep_deg.to_radians(),
            })
            .collect(),
        flight_speed: v,
        omega,
        air_density,
        speed_of_sound,
        lift_slope: DEFAULT_LIFT_SLOPE,
        tip_loss: true,
    };
    // Name the case's keys, not the struct's, in the error.
    input.validate().map_err(|e| match e {
        Error::Input { field, message } => {
            let field = if field == "flight_speed" || field == "omega" {
                "mach".to_string()
            } else if field == "blades" || field == "tip_radius" {
                format!("blade.{field}")
            } else if let Some(rest) = field.strip_prefix("stations") {
                let rest = rest.replace(".blade_angle", ".twist_deg").replace(".sweep", ".sweep_deg");
                format!("blade.stations{rest}")
            } else {
                field
            };
            Error::Input { field, message }
        }
        e => e,
    })?;
    Ok(input)
}
