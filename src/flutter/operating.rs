//! The operating line (paper, Results): advance ratio J = πV/(ΩR) fixed and flight Mach
//! proportional to the rotor speed, so V = M a and Ω = πV/(J R); or, for a fixed wing, a range
//! of flight speeds without rotation. The air at each point follows the problem's air model
//! (fixed, ISA altitude or wind tunnel: docs/method/atmosphere.md).

use crate::atmosphere::Atmosphere;
use crate::problem::{OperatingLine, Problem};
use serde::{Deserialize, Serialize};

/// One point of the operating line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OperatingPoint {
    /// Flight speed V [m/s].
    pub speed_m_s: f64,
    /// Flight Mach number V/a.
    pub mach: f64,
    /// Rotor speed [rpm] (0 for a wing).
    pub rpm: f64,
    /// Rotor speed Ω [rad/s].
    #[serde(skip)]
    pub omega: f64,
    /// Static air at this point.
    #[serde(default)]
    pub atmosphere: Atmosphere,
}

/// The points of the problem's line ([`OperatingLine::grid`]): equally spaced in Mach
/// (propeller) or speed (wing); a propeller line ends at its last point with every station
/// subsonic ([`Problem::subsonic_points`], [`Problem::line_cut`]).
pub fn operating_line(problem: &Problem) -> Vec<OperatingPoint> {
    let grid = problem.line.grid();
    match problem.line {
        OperatingLine::Propeller { .. } => grid.into_iter().take(problem.subsonic_points()).map(|m| point_at_mach(problem, m)).collect(),
        OperatingLine::Wing { .. } => {
            let speed_of_sound = problem.air.at_mach(0.0).speed_of_sound_m_s;
            grid.into_iter().map(|v| point_at_mach(problem, v / speed_of_sound)).collect()
        }
    }
}

/// The point of the continuous operating line at flight Mach `mach`: V = M a(M) and, for a
/// propeller, Ω = πV/(J R).
pub fn point_at_mach(problem: &Problem, mach: f64) -> OperatingPoint {
    let atmosphere = problem.air.at_mach(mach);
    let v = mach * atmosphere.speed_of_sound_m_s;
    match problem.line {
        OperatingLine::Propeller { advance_ratio, .. } => {
            let omega = crate::units::propeller_rotor_speed(v, advance_ratio, problem.geometry.tip_radius);
            OperatingPoint { speed_m_s: v, mach, rpm: crate::units::rad_s_to_rpm(omega), omega, atmosphere }
        }
        OperatingLine::Wing { .. } => OperatingPoint { speed_m_s: v, mach, rpm: 0.0, omega: 0.0, atmosphere },
    }
}
