//! The paper-reproduction study (`propflutter paper`, README "Reproducing the paper"): the flutter
//! onset at the paper's fibre sweeps Λ_F = 0, 15, 30, 45, 60° for every combination of the
//! modelling choices the paper leaves open — the aerodynamic pitch model and the air the blade
//! flies in (docs/method/strip-theory.md "Pitch", docs/method/atmosphere.md). Nothing is tuned:
//! each row is the problem with only those two choices changed.

use crate::atmosphere::{isa, AirModel, Atmosphere};
use crate::coupling::pitch::PitchModel;
use crate::error::{Error, Result};
use crate::flutter::FlutterSession;
use crate::problem::Problem;
use serde::{Deserialize, Serialize};

/// The fibre sweeps of the paper's flutter results [deg].
pub const FIBER_DEG: [f64; 5] = [0.0, 15.0, 30.0, 45.0, 60.0];

/// The paper's pattern at [`FIBER_DEG`] (Yamane & Friedmann, Results and Figs. 7–13): flutter of
/// mode 1 at 0° and 15°, none in the range at 30°, mode 2 at 45° and 60°.
pub const PAPER_MODES: [Option<usize>; 5] = [Some(1), Some(1), None, Some(2), Some(2)];

/// The SR-3 design altitude of the paper's flight condition [m] (35 000 ft).
pub const DESIGN_ALTITUDE_M: f64 = 10_668.0;

/// The air of one row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AirChoice {
    /// Fixed sea-level air, ρ = 1.225 kg/m³ and a = 340.3 m/s (the SR-3 preset's stand-in).
    SeaLevel,
    /// ISA at [`DESIGN_ALTITUDE_M`].
    DesignAltitude,
    /// A tunnel at one atmosphere total pressure and 288.15 K total temperature.
    Tunnel,
}

impl AirChoice {
    pub const ALL: [AirChoice; 3] = [AirChoice::SeaLevel, AirChoice::DesignAltitude, AirChoice::Tunnel];

    pub fn label(self) -> &'static str {
        match self {
            AirChoice::SeaLevel => "sea level (ρ 1.225 kg/m³, a 340.3 m/s)",
            AirChoice::DesignAltitude => "ISA 10 668 m (ρ 0.380 kg/m³, a 296.5 m/s)",
            AirChoice::Tunnel => "tunnel p₀ 101 325 Pa, T₀ 288.15 K",
        }
    }
}

impl AirChoice {
    /// The air model of this choice.
    pub fn air_model(self) -> Result<AirModel> {
        Ok(match self {
            AirChoice::SeaLevel => AirModel::Fixed(Atmosphere { density_kg_m3: 1.225, speed_of_sound_m_s: 340.3 }),
            AirChoice::DesignAltitude => AirModel::Standard { altitude_m: DESIGN_ALTITUDE_M, state: isa(DESIGN_ALTITUDE_M)?.atmosphere() },
            AirChoice::Tunnel => AirModel::WindTunnel { total_pressure_pa: 101_325.0, total_temperature_k: 288.15 },
        })
    }
}

/// `problem` with the air of `air` and the pitch model `pitch` (everything else unchanged; the
/// line checked to stay subsonic in the new air).
pub fn variant(problem: &Problem, pitch: PitchModel, air: AirChoice) -> Result<Problem> {
    if !problem.is_rotating() {
        return Err(Error::input("operating.kind", "the paper-reproduction study needs a propeller case"));
    }
    let mut p = problem.clone();
    p.settings.aero_pitch = pitch;
    p.air = air.air_model()?;
    p.check_subsonic()?;
    Ok(p)
}

/// The onset of one cell (`None` in `onset`: no flutter in the line's range).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReproductionCell {
    pub fiber_deg: f64,
    pub onset: Option<CellOnset>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellOnset {
    /// 1-based mode number (ascending structural frequency).
    pub mode: usize,
    pub label: String,
    pub mach: f64,
    pub sigma_deg: f64,
}

/// One combination of the modelling choices.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReproductionRow {
    pub aero_pitch: PitchModel,
    pub air: AirChoice,
    /// `analysis.tip_loss`: Prandtl's factor on the unsteady loads (on in the preset).
    #[serde(default = "tip_loss_on")]
    pub tip_loss: bool,
    pub cells: Vec<ReproductionCell>,
    /// Fibre sweeps at which the row has the paper's outcome (flutter or not, and the mode).
    pub matches: usize,
}

/// Whether a cell has the paper's outcome `paper` (the mode, or no flutter).
pub fn agrees(cell: &ReproductionCell, paper: Option<usize>) -> bool {
    cell.onset.as_ref().map(|o| o.mode) == paper
}

fn tip_loss_on() -> bool {
    true
}

/// The whole study on `problem` (the SR-3 preset in the README): 2 pitch models × 3 airs × 5
/// angles with the case's tip loss, then both pitch models at sea level without tip loss.
pub fn paper_study(problem: &Problem) -> Result<Vec<ReproductionRow>> {
    let mut rows = Vec::new();
    let pitches = [PitchModel::SectionRotation, PitchModel::ElasticTwist];
    let with_tip_loss = pitches.iter().flat_map(|&p| AirChoice::ALL.map(|a| (p, a, problem.settings.tip_loss)));
    let without = pitches.iter().map(|&p| (p, AirChoice::SeaLevel, false));
    for (pitch, air, tip_loss) in with_tip_loss.chain(without) {
        rows.push(paper_row(problem, pitch, air, tip_loss)?);
    }
    Ok(rows)
}

/// One row of the study: the pitch model, the air and the tip-loss choice at every fibre angle
/// of [`FIBER_DEG`], against the paper's critical modes.
pub fn paper_row(problem: &Problem, pitch: PitchModel, air: AirChoice, tip_loss: bool) -> Result<ReproductionRow> {
    let mut c = variant(problem, pitch, air)?;
    c.settings.tip_loss = tip_loss;
    let session = FlutterSession::new(&c)?;
    let mut cells = Vec::with_capacity(FIBER_DEG.len());
    for &fiber_deg in &FIBER_DEG {
        let sol = session.solve(fiber_deg)?;
        let onset =
            sol.onset.map(|o| CellOnset { mode: o.mode, label: sol.label_near_mach(o.mode, o.mach), mach: o.mach, sigma_deg: o.sigma_deg });
        cells.push(ReproductionCell { fiber_deg, onset });
    }
    let matches = cells.iter().zip(PAPER_MODES).filter(|(c, p)| agrees(c, *p)).count();
    Ok(ReproductionRow { aero_pitch: pitch, air, tip_loss, cells, matches })
}

/// The study as the Markdown table of the README section.
pub fn markdown(rows: &[ReproductionRow]) -> String {
    let head: Vec<String> = FIBER_DEG.iter().map(|f| format!("Λ_F = {f:.0}°")).collect();
    let mut s =
        format!("| pitch model | air | {} | agrees with the paper |\n|---|---|{}---|\n", head.join(" | "), "---|".repeat(FIBER_DEG.len()));
    let paper: Vec<String> = PAPER_MODES.iter().map(|m| m.map_or("none".to_string(), |m| format!("mode {m}"))).collect();
    s += &format!("| *paper* | *SR-3* | {} | |\n", paper.iter().map(|p| format!("*{p}*")).collect::<Vec<_>>().join(" | "));
    for r in rows {
        let pitch = match r.aero_pitch {
            PitchModel::SectionRotation => "section_rotation",
            PitchModel::ElasticTwist => "elastic_twist",
        };
        let cells: Vec<String> = r
            .cells
            .iter()
            .zip(PAPER_MODES)
            .map(|(c, p)| {
                let text = match &c.onset {
                    Some(o) => format!("mode {} ({}), M {:.3}, σ {:.0}°", o.mode, o.label, o.mach, o.sigma_deg),
                    None => "none".to_string(),
                };
                if agrees(c, p) {
                    format!("**{text}**")
                } else {
                    text
                }
            })
            .collect();
        let air = if r.tip_loss { r.air.label().to_string() } else { format!("{}, **no tip loss**", r.air.label()) };
        s += &format!("| `{pitch}` | {air} | {} | {}/{} |\n", cells.join(" | "), r.matches, FIBER_DEG.len());
    }
    s
}
