//! The one place where the case file becomes domain types: the [`Problem`] the analyses take
//! (`Case::to_problem`), and through it the blade geometry and construction (`crate::blade`), the
//! strips' layout, the finite-element model (`structure`) and the momentum-theory input (`aero`).
//! Nothing below this layer reads the case file.

use super::schema::{Case, LaminateSpec, MistuningSpec, Operating, PlyMaterial, PlyRotation, Symmetry};
use crate::aero::momentum::MomentumInput;
use crate::blade::{BladeGeometry, BladeStation, Construction, Laminate, Ply, StripLayout};
use crate::error::{Error, Result};
use crate::flutter::mistuning::Mistuning;
use crate::material::{material_library, Orthotropic};
use crate::problem::{AnalysisSettings, OperatingLine, Problem};
use crate::section::Airfoil;
use crate::structure::BladeModel;

/// The blade's planform and stations.
fn blade_geometry(case: &Case) -> BladeGeometry {
    let b = &case.blade;
    BladeGeometry {
        airfoil: Airfoil::from_key(&b.airfoil).unwrap_or_default(),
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

/// What the blade is built of, at the case's own fibre sweep `blade.fiber_deg` (an analysis at
/// another angle takes `Problem::construction_at`).
fn construction(case: &Case) -> Construction {
    let b = &case.blade;
    Construction {
        material: b.material,
        laminate: b.laminate.as_ref().and_then(|l| laminate(l, b.material)),
        fiber_deg: b.fiber_deg,
        fiber_out_of_plane_deg: b.fiber_out_of_plane_deg,
    }
}

/// The whole stack of `spec` (docs/method/laminates.md §1): the listed plies `repeat` times, then
/// their mirror image (angles negated when antisymmetric); each listed ply's fraction (or an equal
/// share) split evenly among its copies; materials resolved from the material list or
/// `default_material`. `None` if a material cannot be resolved (`Case::validate` names it).
fn laminate(spec: &LaminateSpec, default_material: Option<Orthotropic>) -> Option<Laminate> {
    let library = material_library();
    let copies = spec.repeat * if spec.symmetry == Symmetry::None { 1 } else { 2 };
    let equal = 1.0 / spec.plies.len() as f64;
    let listed = spec
        .plies
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let material = match &p.material {
                Some(PlyMaterial::Named(key)) => library.iter().find(|m| m.key == key).map(|m| m.constants),
                Some(PlyMaterial::Constants(m)) => Some(*m),
                None => default_material,
            }?;
            let rotates = match &spec.rotate {
                PlyRotation::Word(w) => w == "all",
                PlyRotation::Plies(list) => list.contains(&i),
            };
            Some(Ply { material, angle_deg: p.angle_deg, fraction: p.fraction.unwrap_or(equal) / copies as f64, rotates })
        })
        .collect::<Option<Vec<Ply>>>()?;
    let mut plies: Vec<Ply> = (0..spec.repeat).flat_map(|_| listed.iter().copied()).collect();
    if spec.symmetry != Symmetry::None {
        let negate = spec.symmetry == Symmetry::Antisymmetric;
        let mirror: Vec<Ply> =
            plies.iter().rev().map(|p| Ply { angle_deg: if negate { -p.angle_deg } else { p.angle_deg }, ..*p }).collect();
        plies.extend(mirror);
    }
    Some(Laminate { plies })
}

impl Case {
    /// The domain description the analyses take ([`Problem`]): the case validated once, then
    /// converted (the blade geometry, the construction at the case's own `blade.fiber_deg`, the
    /// blade count and angle, `analysis`, the operating line and [`Case::air_model`]).
    pub fn to_problem(&self) -> Result<Problem> {
        self.validate()?;
        Ok(self.problem_unchecked())
    }

    /// The conversion without the validation (for `validate`'s own checks on the converted
    /// values; everything else takes [`Case::to_problem`]).
    pub(super) fn problem_unchecked(&self) -> Problem {
        let line = match self.operating {
            Operating::Propeller { advance_ratio, mach_min, mach_max, speeds, .. } => {
                OperatingLine::Propeller { advance_ratio, mach_min, mach_max, points: speeds }
            }
            Operating::Wing { speed_min, speed_max, speeds, .. } => OperatingLine::Wing { speed_min, speed_max, points: speeds },
        };
        let pitch_075_deg = match self.operating {
            Operating::Propeller { pitch_075_deg, .. } => pitch_075_deg,
            Operating::Wing { .. } => 0.0,
        };
        let a = &self.analysis;
        Problem {
            geometry: blade_geometry(self),
            construction: construction(self),
            blades: self.blade.blades,
            pitch_075_deg,
            elements: a.elements,
            settings: AnalysisSettings {
                modes: a.modes,
                coriolis: a.coriolis,
                structural_damping: a.structural_damping,
                aero_pitch: a.aero_pitch,
                margin_damping: a.margin_damping,
                tip_loss: a.tip_loss,
                collocation_points: a.collocation_points,
            },
            line,
            air: self.air_model(),
            mistuning: self.mistuning().ok().flatten(),
        }
    }

    /// The mistuning pattern of `blade.mistuning` (a random one drawn from its seed), checked;
    /// errors name the key.
    pub fn mistuning(&self) -> Result<Option<Mistuning>> {
        let b = &self.blade;
        let key = "blade.mistuning";
        Ok(Some(match &b.mistuning {
            None => return Ok(None),
            Some(MistuningSpec::Alternate(e)) => Mistuning::alternate(b.blades, *e, &format!("{key}.alternate"))?,
            Some(MistuningSpec::Pattern(d)) => Mistuning::pattern(b.blades, d.clone(), &format!("{key}.pattern"))?,
            Some(MistuningSpec::Random(r)) => Mistuning::random(b.blades, r.std, r.seed, &format!("{key}.random"))?,
        }))
    }
}

/// Where the aerodynamic strips of `case` sit: its geometry on `analysis.elements` elements at its
/// blade angle (the case validated; [`Problem::strip_layout`]). Nothing of the material or the
/// fibre sweep enters.
pub fn strip_layout(case: &Case) -> Result<StripLayout> {
    Ok(case.to_problem()?.strip_layout())
}

impl BladeModel {
    /// Build the model of `case` with fibre sweep `fiber_deg` [deg] (ignored for direct sections):
    /// the case validated and converted ([`Case::to_problem`]), then [`Problem::blade_model`].
    pub fn from_case(case: &Case, fiber_deg: f64) -> Result<BladeModel> {
        case.to_problem()?.blade_model(fiber_deg)
    }
}

/// The momentum-theory input (`aero::momentum`) of a case at flight Mach `mach` on its operating
/// line ([`Problem::momentum_input`]; the case validated first). Propeller cases only; errors name
/// the case file's keys.
pub fn momentum_input(case: &Case, mach: f64) -> Result<MomentumInput> {
    if !case.is_rotating() {
        return Err(Error::input("operating.kind", "momentum theory needs a propeller operating line; this case is a fixed wing"));
    }
    case.to_problem()?.momentum_input(mach)
}
