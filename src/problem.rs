//! The aeroelastic problem the analyses (`flutter`, `studies`) solve, as plain domain data: the
//! blade (or wing) geometry and construction, the blade count, the blade angle β₀.₇₅, the element
//! layout, the analysis settings, the operating line and the air it flies in.
//!
//! The case file converts into a [`Problem`] once, validated (`input/convert.rs`,
//! `Case::to_problem`); nothing here knows the file format. The fibre sweep Λ_F has one home,
//! [`Construction::fiber_deg`] in [`Problem::construction`]; an analysis at another fibre angle
//! passes that angle ([`Problem::blade_model`]).
//!
//! Errors name the key of the case file a value comes from (`operating.mach_max`,
//! `blade.stations[3].chord`): the fields here mirror those keys, and a user fixes the file.

use crate::aero::momentum::{MomentumInput, MomentumStation, DEFAULT_LIFT_SLOPE};
use crate::atmosphere::AirModel;
use crate::blade::{BladeGeometry, Construction, StripLayout};
use crate::coupling::pitch::PitchModel;
use crate::error::{require_positive, Error, Result};
use crate::structure::BladeModel;

/// A blade (or wing) and how it is analysed along its operating line.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Planform and stations (`blade.*` of the case file).
    pub geometry: BladeGeometry,
    /// Material and fibre angles (the case's own fibre sweep is `construction.fiber_deg`).
    pub construction: Construction,
    /// Number of blades B (1 for a wing).
    pub blades: usize,
    /// Blade angle β₀.₇₅ at 0.75R [deg], from the plane of rotation (0 for a wing).
    pub pitch_075_deg: f64,
    /// Number of beam finite elements (8 DOF each).
    pub elements: usize,
    pub settings: AnalysisSettings,
    pub line: OperatingLine,
    /// How the air follows the flight Mach along the line.
    pub air: AirModel,
    /// Blade-to-blade frequency mistuning (`blade.mistuning`, docs/method/mistuning.md); None: tuned.
    pub mistuning: Option<crate::flutter::mistuning::Mistuning>,
}

/// What the structural and flutter analyses keep and include.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalysisSettings {
    /// Modes kept in the modal reduction and reported.
    pub modes: usize,
    /// Include the Coriolis (gyroscopic) matrix.
    pub coriolis: bool,
    /// Structural damping ratio of every mode.
    pub structural_damping: f64,
    /// What the aerodynamic pitch δ of a strip is.
    pub aero_pitch: PitchModel,
    /// The damping ratio of the margin level (MIL-A-8870C: g = 0.03, ζ = 0.015): a band that this
    /// much structural damping removes is marginal, and the onset at this damping is reported.
    pub margin_damping: f64,
    /// Prandtl's tip-loss factor F on the unsteady loads (docs/method/strip-theory.md).
    pub tip_loss: bool,
    /// Collocation points N of Smith's theory (docs/method/cascade-theory.md §4).
    pub collocation_points: usize,
}

/// The operating line swept by the flutter analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OperatingLine {
    /// Advance ratio J = πV/(ΩR) fixed, flight Mach from `mach_min` to `mach_max` in `points`
    /// equal steps, Ω = πV/(JR).
    Propeller { advance_ratio: f64, mach_min: f64, mach_max: f64, points: usize },
    /// A fixed wing: flight speed [m/s] from `speed_min` to `speed_max` in `points` equal steps,
    /// no rotation.
    Wing { speed_min: f64, speed_max: f64, points: usize },
}

impl OperatingLine {
    /// The line's grid: `points` equal steps of flight Mach (propeller) or flight speed [m/s]
    /// (wing) from the lower to the upper end.
    pub fn grid(&self) -> Vec<f64> {
        let (a, b, n) = match *self {
            OperatingLine::Propeller { mach_min, mach_max, points, .. } => (mach_min, mach_max, points),
            OperatingLine::Wing { speed_min, speed_max, points } => (speed_min, speed_max, points),
        };
        (0..n).map(|i| if n < 2 { a } else { a + (b - a) * i as f64 / (n - 1) as f64 }).collect()
    }
}

impl Problem {
    /// Blade angle at 0.75R [rad].
    pub fn pitch_075(&self) -> f64 {
        self.pitch_075_deg.to_radians()
    }

    /// Whether the blade is built of a material or laminate whose fibre sweep can be changed (some
    /// station without direct section properties, a laminate with a ply the sweep turns);
    /// `Case::has_material` asks this.
    pub fn fiber_applies(&self) -> bool {
        self.construction.fiber_turns_plies() && self.geometry.stations.iter().any(|s| s.section.is_none())
    }

    /// Whether the blade rotates (a propeller line) or not (a wing).
    pub fn is_rotating(&self) -> bool {
        matches!(self.line, OperatingLine::Propeller { .. })
    }

    /// Where the aerodynamic strips sit: the geometry on the element layout at the blade angle.
    /// Nothing of the construction enters.
    pub fn strip_layout(&self) -> StripLayout {
        StripLayout::new(&self.geometry, self.pitch_075(), self.elements)
    }

    /// The construction at fibre sweep `fiber_deg` [deg] (everything else the problem's own).
    pub fn construction_at(&self, fiber_deg: f64) -> Construction {
        Construction { fiber_deg, ..self.construction.clone() }
    }

    /// The finite-element model at fibre sweep `fiber_deg` [deg] (ignored for direct sections).
    pub fn blade_model(&self, fiber_deg: f64) -> Result<BladeModel> {
        if !fiber_deg.is_finite() {
            return Err(Error::input("fiber_deg", format!("must be a finite number, got {fiber_deg}")));
        }
        BladeModel::new(&self.geometry, &self.construction_at(fiber_deg), self.pitch_075(), self.elements)
    }

    /// The first station at flight Mach `mach` whose effective Mach
    /// M₀cos Λ = √(V² + (Ωr)²) cos Λ / a (without the small induced velocity) is 1 or more, as
    /// (station index, radius [m], M₀cos Λ); None on a wing or where every station is subsonic.
    pub fn supersonic_station(&self, mach: f64) -> Option<(usize, f64, f64)> {
        let OperatingLine::Propeller { advance_ratio, .. } = self.line else { return None };
        let air = self.air.at_mach(mach);
        let v = mach * air.speed_of_sound_m_s;
        let omega = crate::units::propeller_rotor_speed(v, advance_ratio, self.geometry.tip_radius);
        self.geometry.stations.iter().enumerate().find_map(|(i, s)| {
            let m_eff = (v * v + (omega * s.radius).powi(2)).sqrt() * s.sweep_deg.to_radians().cos() / air.speed_of_sound_m_s;
            (m_eff >= 1.0).then_some((i, s.radius, m_eff))
        })
    }

    /// How many of the line's grid points ([`OperatingLine::grid`]), from the first, have every
    /// station subsonic: the points the cascade theory can solve (all of them on a wing).
    pub fn subsonic_points(&self) -> usize {
        match self.line {
            OperatingLine::Propeller { .. } => self.line.grid().iter().take_while(|&&m| self.supersonic_station(m).is_none()).count(),
            OperatingLine::Wing { points, .. } => points,
        }
    }

    /// The cascade theory is subsonic: the line's first point must have every station's effective
    /// Mach below 1 ([`Problem::supersonic_station`]); beyond the first point the line is solved
    /// up to its last subsonic point ([`Problem::line_cut`]).
    pub fn check_subsonic(&self) -> Result<()> {
        let OperatingLine::Propeller { mach_min, .. } = self.line else { return Ok(()) };
        match self.supersonic_station(mach_min) {
            Some((i, r, m_eff)) => Err(Error::input(
                "operating.mach_min",
                format!("at flight Mach {mach_min} station {i} (r = {r} m) has effective Mach M₀cos Λ = {m_eff:.3} ≥ 1, outside the subsonic cascade theory; lower mach_min"),
            )),
            None => Ok(()),
        }
    }

    /// Largest flight Mach at which every station is subsonic (bisection of
    /// [`Problem::supersonic_station`] to 1e-6 between `mach_min` and 1); None on a wing.
    pub fn subsonic_mach_limit(&self) -> Option<f64> {
        let OperatingLine::Propeller { mach_min, .. } = self.line else { return None };
        let (mut lo, mut hi) = (mach_min, 1.0);
        if self.supersonic_station(lo).is_some() {
            return Some(lo);
        }
        while hi - lo > 1e-6 {
            let mid = 0.5 * (lo + hi);
            if self.supersonic_station(mid).is_none() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(lo)
    }

    /// When the top of the line leaves the subsonic cascade theory: what the user is told at once
    /// (naming `operating.mach_max`), and that the line is solved up to its last subsonic point.
    pub fn line_cut(&self) -> Option<String> {
        let OperatingLine::Propeller { mach_max, points, .. } = self.line else { return None };
        let (i, r, m_eff) = self.supersonic_station(mach_max)?;
        let valid = self.subsonic_points();
        let last = self.line.grid().get(valid.checked_sub(1)?).copied()?;
        let limit = self.subsonic_mach_limit().unwrap_or(last);
        Some(format!(
            "operating.mach_max: at flight Mach {mach_max} station {i} (r = {r} m) has effective Mach M₀cos Λ = {m_eff:.3} ≥ 1, outside the subsonic cascade theory (its limit is M {limit:.4}); the line is solved up to M {last:.4}, {valid} of its {points} points"
        ))
    }

    /// The momentum-theory input (`aero::momentum`) at flight Mach `mach` on the propeller line:
    /// V = M·a, Ω = πV/(J R), ρ and a of the air model at that Mach; the stations' blade angle
    /// twist + β₀.₇₅ and sweep (in radians); C_Lα = 2π, tip loss on.
    pub fn momentum_input(&self, mach: f64) -> Result<MomentumInput> {
        let OperatingLine::Propeller { advance_ratio, .. } = self.line else {
            return Err(Error::input("operating.kind", "momentum theory needs a propeller operating line; this case is a fixed wing"));
        };
        require_positive("mach", mach)?;
        if mach >= 1.0 {
            return Err(Error::input("mach", format!("flight Mach must be subsonic (< 1), got {mach}")));
        }
        require_positive("operating.advance_ratio", advance_ratio)?;
        let air = self.air.at_mach(mach);
        let (air_density, speed_of_sound) = (air.density_kg_m3, air.speed_of_sound_m_s);
        let tip_radius = self.geometry.tip_radius;
        let v = mach * speed_of_sound;
        let omega = crate::units::propeller_rotor_speed(v, advance_ratio, tip_radius);
        let input = MomentumInput {
            blades: self.blades,
            tip_radius,
            stations: self
                .geometry
                .stations
                .iter()
                .map(|s| MomentumStation {
                    radius: s.radius,
                    chord: s.chord,
                    blade_angle: (s.twist_deg + self.pitch_075_deg).to_radians(),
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
        input.validate().map_err(|e| match e {
            Error::Input { field, message } => Error::Input { field: momentum_key(&field), message },
            e => e,
        })?;
        Ok(input)
    }
}

/// The case-file key of a `MomentumInput` field (see the module documentation).
fn momentum_key(field: &str) -> String {
    if field == "flight_speed" || field == "omega" {
        "mach".to_string()
    } else if ["blades", "tip_radius"].contains(&field) {
        format!("blade.{field}")
    } else if ["air_density", "speed_of_sound"].contains(&field) {
        format!("operating.{field}")
    } else if let Some(rest) = field.strip_prefix("stations") {
        let rest = rest.replace(".blade_angle", ".twist_deg").replace(".sweep", ".sweep_deg");
        format!("blade.stations{rest}")
    } else {
        field.to_string()
    }
}
