//! Physical-range checks of a case. Each error names the key in the case file.

use super::schema::{Case, DirectSection, LaminateSpec, Operating, PlyMaterial, PlyRotation};
use crate::atmosphere::{isa, validate_tunnel};
use crate::error::{require_finite, require_positive, Error, Result};
use crate::material::material_library;
use crate::section::Airfoil;

/// Most blades of a case: a propfan has 2–12 (a counter-rotating rotor up to 13), and every
/// interblade phase is a solve of its own (SR-3 with 40 blades takes 52 s of CPU natively,
/// tests/degenerate_geometry.rs; with 24, about a third of that).
pub const MAX_BLADES: usize = 24;
/// The gap-to-chord ratios s/c at the stations of a propeller the cascade theory is used for.
pub const GAP_TO_CHORD: (f64, f64) = (0.1, 20.0);
/// Most modes kept in the flutter analysis (the p-k method solves each at every σ and speed; the
/// higher modes reach reduced frequencies where Smith's theory is not converged: README "Limitations").
pub const MAX_MODES: usize = 12;
/// Most beam elements (each node is an aerodynamic strip).
pub const MAX_ELEMENTS: usize = 100;

impl Case {
    /// Physical-range checks. Each error names the key in the case file.
    pub fn validate(&self) -> Result<()> {
        let b = &self.blade;
        if b.blades == 0 || b.blades > MAX_BLADES {
            return Err(Error::input(
                "blade.blades",
                format!("must lie in 1 … {MAX_BLADES} (each of the B interblade phases is a solve of its own), got {}", b.blades),
            ));
        }
        require_positive("blade.tip_radius", b.tip_radius)?;
        require_finite("blade.root_radius", b.root_radius)?;
        if b.root_radius < 0.0 || b.root_radius >= b.tip_radius {
            return Err(Error::input("blade.root_radius", "must lie in [0, tip_radius)"));
        }
        if Airfoil::from_key(&b.airfoil).is_none() {
            let names: Vec<&str> = Airfoil::ALL.iter().map(|a| a.0).collect();
            return Err(Error::input("blade.airfoil", format!("unknown airfoil `{}`; choose one of {}", b.airfoil, names.join(", "))));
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
                Some(_) if b.laminate.is_some() => {
                    return Err(Error::input(
                        format!("{p}.section"),
                        "a laminated blade takes its sections from blade.laminate: remove this section or the laminate",
                    ));
                }
                Some(d) => d.validate(&format!("{p}.section"))?,
                None => {
                    if b.material.is_none() && b.laminate.is_none() {
                        return Err(Error::input(
                            format!("{p}.section"),
                            "no section properties and no blade.material or blade.laminate to compute them from",
                        ));
                    }
                    require_positive(&format!("{p}.thickness_ratio"), s.thickness_ratio)?;
                    if s.thickness_ratio > 0.5 {
                        return Err(Error::input(format!("{p}.thickness_ratio"), "must not exceed 0.5 for a thin-section model"));
                    }
                }
            }
        }
        // One blade is an isolated airfoil: no cascade, no gap.
        if self.is_rotating() && self.has_aerodynamics() && b.blades > 1 {
            for (i, s) in b.stations.iter().enumerate() {
                // The cascade kernel's mode sum grows with s/c (docs/method/cascade-theory.md §3):
                // beyond the validated range a strip is an isolated airfoil, not a cascade.
                let gap = 2.0 * std::f64::consts::PI * s.radius / (b.blades as f64 * s.chord);
                if !(GAP_TO_CHORD.0..=GAP_TO_CHORD.1).contains(&gap) {
                    return Err(Error::input(
                        format!("blade.stations[{i}].chord"),
                        format!(
                            "gives a gap-to-chord ratio s/c = 2πr/(Bc) = {} at r = {} m with {} blades, outside the cascade theory's validated range {} … {}",
                            if (0.01..1e4).contains(&gap) { format!("{gap:.3}") } else { format!("{gap:.2e}") },
                            s.radius, b.blades, GAP_TO_CHORD.0, GAP_TO_CHORD.1
                        ),
                    ));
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
        if let Some(l) = &b.laminate {
            l.validate("blade.laminate", b.material.is_some())?;
            if b.fiber_out_of_plane_deg != 0.0 && !self.problem_unchecked().construction.laminate.is_some_and(|l| l.is_homogeneous()) {
                return Err(Error::input(
                    "blade.fiber_out_of_plane_deg",
                    "applies to a single material, not to a laminate of plies at several angles or of several materials",
                ));
            }
        }
        self.mistuning()?;
        match &self.operating {
            Operating::Propeller { advance_ratio, pitch_075_deg, mach_min, mach_max, speeds, .. } => {
                require_positive("operating.advance_ratio", *advance_ratio)?;
                require_finite("operating.pitch_075_deg", *pitch_075_deg)?;
                if pitch_075_deg.abs() >= 90.0 {
                    return Err(Error::input("operating.pitch_075_deg", "must lie strictly between −90° and 90°"));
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
                check_air_density(*air_density)?;
                require_positive("operating.speed_of_sound", *speed_of_sound)?;
                if speed_max / speed_of_sound >= 1.0 {
                    return Err(Error::input("operating.speed_max", "must be subsonic (below speed_of_sound)"));
                }
            }
        }
        let a = &self.analysis;
        if a.elements == 0 || a.elements > MAX_ELEMENTS {
            return Err(Error::input("analysis.elements", format!("must lie in 1 … {MAX_ELEMENTS}, got {}", a.elements)));
        }
        let most = MAX_MODES.min(8 * a.elements);
        if a.modes == 0 || a.modes > most {
            return Err(Error::input("analysis.modes", format!("must lie in 1 … {most}, got {}", a.modes)));
        }
        require_finite("analysis.structural_damping", a.structural_damping)?;
        if !(0.0..1.0).contains(&a.structural_damping) {
            return Err(Error::input("analysis.structural_damping", "must lie in [0, 1)"));
        }
        require_finite("analysis.margin_damping", a.margin_damping)?;
        if !(0.0..0.5).contains(&a.margin_damping) {
            return Err(Error::input("analysis.margin_damping", format!("must lie in [0, 0.5), got {}", a.margin_damping)));
        }
        if !(4..=24).contains(&a.collocation_points) {
            return Err(Error::input("analysis.collocation_points", format!("must lie in 4 … 24, got {}", a.collocation_points)));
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
        let given: Vec<&str> =
            [(fixed, "air_density/speed_of_sound"), (altitude_m.is_some(), "altitude_m"), (wind_tunnel.is_some(), "wind_tunnel")]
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
                    check_air_density(*rho)?;
                    require_positive("operating.speed_of_sound", *a)?;
                }
            }
        }
        Ok(())
    }

    /// The cascade theory is subsonic: at `mach_max` every station's effective Mach must be
    /// below 1 ([`crate::problem::Problem::check_subsonic`]).
    fn check_effective_mach(&self) -> Result<()> {
        self.problem_unchecked().check_subsonic()
    }
}

/// Largest fixed air density [kg/m³]: 20 atm at 15 °C (24 kg/m³) is beyond any flight or
/// pressurised-tunnel condition; a density far above it made the steady equilibrium fail after
/// seconds of solving (99 kg/m³ on SR-3) instead of naming the field.
pub const MAX_AIR_DENSITY: f64 = 20.0;

fn check_air_density(rho: f64) -> Result<()> {
    require_positive("operating.air_density", rho)?;
    if rho > MAX_AIR_DENSITY {
        return Err(Error::input(
            "operating.air_density",
            format!(
                "{rho} kg/m³ is not the air of a flight or wind-tunnel condition (at most {MAX_AIR_DENSITY} kg/m³; sea level is 1.225)"
            ),
        ));
    }
    Ok(())
}

fn check_speeds(n: usize) -> Result<()> {
    if !(2..=400).contains(&n) {
        return Err(Error::input("operating.speeds", format!("must lie in 2 … 400, got {n}")));
    }
    Ok(())
}

/// Largest `blade.laminate.repeat` and number of listed plies (a blade is a few dozen plies thick).
const MAX_REPEAT: usize = 100;
const MAX_PLIES: usize = 200;

impl LaminateSpec {
    /// The plies, their fractions and materials, the repeat count and the turned plies; `p` is
    /// the key prefix, `default_material` whether `blade.material` is given.
    fn validate(&self, p: &str, default_material: bool) -> Result<()> {
        let n = self.plies.len();
        if n == 0 {
            return Err(Error::input(format!("{p}.plies"), "needs at least one ply"));
        }
        if n > MAX_PLIES {
            return Err(Error::input(format!("{p}.plies"), format!("at most {MAX_PLIES} listed plies (use repeat), got {n}")));
        }
        if !(1..=MAX_REPEAT).contains(&self.repeat) {
            return Err(Error::input(format!("{p}.repeat"), format!("must lie in 1 … {MAX_REPEAT}, got {}", self.repeat)));
        }
        let given = self.plies.iter().filter(|ply| ply.fraction.is_some()).count();
        let library = material_library();
        for (i, ply) in self.plies.iter().enumerate() {
            let q = format!("{p}.plies[{i}]");
            require_finite(&format!("{q}.angle_deg"), ply.angle_deg)?;
            match ply.fraction {
                Some(f) => {
                    require_positive(&format!("{q}.fraction"), f)?;
                }
                None if given > 0 => {
                    return Err(Error::input(
                        format!("{q}.fraction"),
                        "is missing: give a fraction for every ply, or for none (equal plies)",
                    ));
                }
                None => {}
            }
            match &ply.material {
                Some(PlyMaterial::Named(name)) if !library.iter().any(|m| m.key == name) => {
                    let keys: Vec<&str> = library.iter().map(|m| m.key).collect();
                    return Err(Error::input(
                        format!("{q}.material"),
                        format!("unknown material `{name}`; choose one of {}", keys.join(", ")),
                    ));
                }
                Some(PlyMaterial::Named(_)) => {}
                Some(PlyMaterial::Constants(m)) => m.validate(&format!("{q}.material"))?,
                None if !default_material => {
                    return Err(Error::input(format!("{q}.material"), "no material: give one here or blade.material"));
                }
                None => {}
            }
        }
        if given > 0 {
            let sum: f64 = self.plies.iter().filter_map(|ply| ply.fraction).sum();
            if (sum - 1.0).abs() > FRACTION_TOLERANCE {
                return Err(Error::input(format!("{p}.plies"), format!("the plies' fractions sum to {sum}; they must sum to 1")));
            }
        }
        match &self.rotate {
            PlyRotation::Word(w) if w == "all" || w == "none" => {}
            PlyRotation::Word(w) => {
                return Err(Error::input(
                    format!("{p}.rotate"),
                    format!("unknown `{w}`; expected \"all\", \"none\" or a list of ply indices"),
                ));
            }
            PlyRotation::Plies(list) => {
                for (j, &k) in list.iter().enumerate() {
                    if k >= n {
                        return Err(Error::input(
                            format!("{p}.rotate[{j}]"),
                            format!("ply {k} is not listed: the plies are 0 … {}", n - 1),
                        ));
                    }
                    if list[..j].contains(&k) {
                        return Err(Error::input(format!("{p}.rotate[{j}]"), format!("ply {k} is listed twice")));
                    }
                }
            }
        }
        Ok(())
    }
}

/// How far the ply fractions may sum from 1 (fractions written to six digits).
pub const FRACTION_TOLERANCE: f64 = 1e-6;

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
