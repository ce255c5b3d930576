//! Edits of a case that the front ends make without editing the file: the design what-ifs
//! (`DesignEdit`), the modelling choices (`ModelSetting`) and another fibre sweep. Each returns a
//! validated copy.

use super::schema::{AirSetting, Case, DesignEdit, LaminateSpec, Layup, ModelSetting, Operating, PlyRotation, Symmetry, WindTunnel};
use crate::error::{require_finite, Error, Result};

/// The design form's chord factor: 0.2 … 5 (beyond, the strips leave the gap-to-chord range the
/// cascade theory is used in, and the blade is another blade).
pub const CHORD_SCALE_RANGE: (f64, f64) = (0.2, 5.0);
/// The lower bound of the thickness factor (its upper bound is t/c ≤ 0.5 at every station).
pub const THICKNESS_SCALE_RANGE: (f64, f64) = (0.2, f64::INFINITY);

impl Case {
    /// The same case with the design edit `d` applied and validated (errors name the case key, or
    /// the edit's own field for a bad factor).
    pub fn with_design(&self, d: &DesignEdit) -> Result<Case> {
        let mut c = self.clone();
        for (name, factor) in [("chord_scale", d.chord_scale), ("thickness_scale", d.thickness_scale), ("sweep_scale", d.sweep_scale)] {
            if let Some(f) = factor {
                if !f.is_finite() || f < 0.0 || (f == 0.0 && name != "sweep_scale") {
                    return Err(Error::input(
                        name,
                        format!("must be a {} factor, got {f}", if name == "sweep_scale" { "non-negative" } else { "positive" }),
                    ));
                }
            }
        }
        // Plausibility: a what-if of the same blade (README "Case files"), not another blade.
        for (name, factor, (lo, hi)) in
            [("chord_scale", d.chord_scale, CHORD_SCALE_RANGE), ("thickness_scale", d.thickness_scale, THICKNESS_SCALE_RANGE)]
        {
            if let Some(f) = factor.filter(|f| !(lo..=hi).contains(f)) {
                let range = if hi.is_finite() { format!("lie in {lo} … {hi}") } else { format!("be at least {lo}") };
                return Err(Error::input(name, format!("must {range} (a what-if of the same blade), got {f}")));
            }
        }
        for s in &mut c.blade.stations {
            if let Some(f) = d.chord_scale {
                s.chord *= f;
            }
            if let Some(f) = d.thickness_scale {
                s.thickness_ratio *= f;
            }
            // A factor of 1 leaves the sweep bit for bit (tan/atan would round it, and a case that
            // differs in the last bit loses its solved aerodynamics: `aero_key`).
            if let Some(f) = d.sweep_scale.filter(|&f| f != 1.0) {
                s.sweep_deg = (s.sweep_deg.to_radians().tan() * f).atan().to_degrees();
            }
        }
        if let Some(b) = d.blades.filter(|&b| b != self.blade.blades) {
            // A fixed wing is one blade: more would only repeat its one phase (σ = 0) B times.
            if !self.is_rotating() {
                return Err(Error::input("blade.blades", "a fixed wing has one blade: the blade count applies to propeller lines"));
            }
            c.blade.blades = b;
        }
        if let Some(m) = d.material {
            c.blade.material = Some(m);
        }
        match &d.layup {
            Some(Layup::Unidirectional) => c.blade.laminate = None,
            Some(Layup::Laminate(spec)) => c.blade.laminate = Some(spec.clone()),
            None => {}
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
            // A start raised above the top is the start's fault (validate names mach_max).
            let start_moved = matches!(&self.operating, Operating::Propeller { mach_min: m0, .. } if *m0 != *mach_min);
            if start_moved && *mach_min > *mach_max {
                return Err(Error::input("operating.mach_min", format!("must not be above the top of the line, mach_max = {mach_max}")));
            }
        } else if d.advance_ratio.or(d.pitch_075_deg).or(d.mach_min).or(d.mach_max).is_some() {
            return Err(Error::input("operating.kind", "J, β₀.₇₅ and the Mach range apply to propeller lines; this case is a fixed wing"));
        }
        c.validate()?;
        let changes = self.design_changes(d);
        if !changes.is_empty() {
            c.description = format!("{} What-if on this case: {}.", c.description.trim_end(), changes.join(", "));
        }
        Ok(c)
    }

    /// What the edit `d` changes, in the words of the Design form (empty when it changes nothing:
    /// the form sends every field), so that the description no longer names the case's own
    /// blades or material after a what-if.
    fn design_changes(&self, d: &DesignEdit) -> Vec<String> {
        let mut out = Vec::new();
        for (name, factor) in [("chord", d.chord_scale), ("thickness", d.thickness_scale), ("tan Λ (sweep)", d.sweep_scale)] {
            if let Some(f) = factor.filter(|&f| f != 1.0) {
                out.push(format!("{name} ×{f}"));
            }
        }
        if let Some(b) = d.blades.filter(|&b| b != self.blade.blades) {
            out.push(format!("{b} blades (not {})", self.blade.blades));
        }
        if let Operating::Propeller { advance_ratio, pitch_075_deg, mach_min, mach_max, .. } = &self.operating {
            for (name, new, old) in [
                ("J", d.advance_ratio, advance_ratio),
                ("β₀.₇₅ [deg]", d.pitch_075_deg, pitch_075_deg),
                ("flight Mach from", d.mach_min, mach_min),
                ("flight Mach to", d.mach_max, mach_max),
            ] {
                if let Some(v) = new.filter(|v| v != old) {
                    out.push(format!("{name} {v} (not {old})"));
                }
            }
        }
        match &d.layup {
            Some(Layup::Unidirectional) if self.blade.laminate.is_some() => out.push("one fibre angle (no laminate)".to_string()),
            Some(Layup::Laminate(spec)) if self.blade.laminate.as_ref() != Some(spec) => {
                out.push(format!("layup {}", layup_notation(spec)))
            }
            _ => {}
        }
        if let Some(m) = d.material.filter(|m| Some(*m) != self.blade.material) {
            out.push(match crate::material::material_library().iter().find(|n| n.constants == m) {
                Some(n) => format!("material {}", n.name),
                None => format!(
                    "custom material (E_L {} GPa, E_T {} GPa, G_LT {} GPa, ρ {} kg/m³)",
                    m.e_l / 1e9,
                    m.e_t / 1e9,
                    m.g_lt / 1e9,
                    m.density
                ),
            });
        }
        out
    }

    /// The case's modelling choices (pitch model and air).
    pub fn model_setting(&self) -> ModelSetting {
        let air = match &self.operating {
            Operating::Propeller { wind_tunnel: Some(t), .. } => {
                AirSetting::WindTunnel { total_pressure_pa: t.total_pressure_pa, total_temperature_k: t.total_temperature_k }
            }
            Operating::Propeller { altitude_m: Some(h), .. } => AirSetting::Altitude { altitude_m: *h },
            _ => {
                // Fixed air: the same state at every Mach.
                let a = self.air_model().at_mach(0.0);
                AirSetting::Fixed { air_density: a.density_kg_m3, speed_of_sound: a.speed_of_sound_m_s }
            }
        };
        ModelSetting {
            aero_pitch: self.analysis.aero_pitch,
            air: Some(air),
            structural_damping: Some(self.analysis.structural_damping),
            tip_loss: Some(self.analysis.tip_loss),
        }
    }

    /// The same case with the modelling choices `m` (validated; a wing takes only fixed air).
    pub fn with_model(&self, m: &ModelSetting) -> Result<Case> {
        let mut c = self.clone();
        c.analysis.aero_pitch = m.aero_pitch;
        if let Some(z) = m.structural_damping {
            c.analysis.structural_damping = z;
        }
        if let Some(t) = m.tip_loss {
            c.analysis.tip_loss = t;
        }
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
                return Err(Error::input(
                    "operating.kind",
                    "a fixed wing flies in fixed air; altitude and wind tunnel apply to propeller lines",
                ))
            }
        }
        c.validate()?;
        Ok(c)
    }

    /// The same case with another fibre sweep [deg].
    pub fn with_fiber_deg(&self, fiber_deg: f64) -> Result<Case> {
        require_finite("fiber_deg", fiber_deg)?;
        let mut c = self.clone();
        c.blade.fiber_deg = fiber_deg;
        Ok(c)
    }
}

/// A laminate in the usual notation: the listed angles from the outer face, the repeat as a
/// subscript number and `s` (symmetric) or `as` (antisymmetric), and which plies Λ_F turns when
/// not all: `[45/-45/0/0]s`, `[30/0]2s (Λ_F turns plies 1)`.
pub fn layup_notation(spec: &LaminateSpec) -> String {
    let angles: Vec<String> = spec.plies.iter().map(|p| format!("{}", p.angle_deg)).collect();
    let repeat = if spec.repeat > 1 { spec.repeat.to_string() } else { String::new() };
    let sym = match spec.symmetry {
        Symmetry::None => "",
        Symmetry::Symmetric => "s",
        Symmetry::Antisymmetric => "as",
    };
    let turned = match &spec.rotate {
        PlyRotation::Plies(list) => {
            format!(" (Λ_F turns plies {})", list.iter().map(|i| (i + 1).to_string()).collect::<Vec<_>>().join(", "))
        }
        PlyRotation::Word(w) if w == "none" => " (Λ_F turns no ply)".to_string(),
        PlyRotation::Word(_) => String::new(),
    };
    format!("[{}]{repeat}{sym}{turned}", angles.join("/"))
}
