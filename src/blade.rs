//! Blade geometry and construction as the model sees them: the spanwise stations interpolated
//! linearly in radius (chord, t/c, pretwist, sweep, the mid-chord line's offset, the elastic axis
//! of the section), the element layout's node radii and the [`StripLayout`] the aerodynamic strips
//! are built on, and what the blade is built of (one material and its fibre sweep, a laminate of
//! plies, or section properties given per station).
//!
//! The case file (the `input` layer) converts into these types in `input/convert.rs`; nothing here
//! knows the file format. The fibre sweep Λ_F has one home, [`Construction::fiber_deg`].

use crate::error::{Error, Result};
use crate::material::Orthotropic;
use crate::section::{laminate_section, material_section_on, section_integrals, Airfoil, DirectSection, SectionPly, SectionProperties};

/// One spanwise station (angles in degrees, as measured on the drawing).
#[derive(Debug, Clone, PartialEq)]
pub struct BladeStation {
    /// Radius r [m] from the rotation axis, along the pitch-change axis.
    pub radius: f64,
    /// Chord c [m] of the section normal to the pitch-change axis.
    pub chord: f64,
    /// Thickness ratio t/c of that section.
    pub thickness_ratio: f64,
    /// Pretwist Δβ [deg] measured from the blade angle at 0.75R.
    pub twist_deg: f64,
    /// Local sweep Λ [deg] of the mid-chord line in the blade plane, positive swept back.
    pub sweep_deg: f64,
    /// Section properties given directly (instead of the material and the NACA 16 form).
    pub section: Option<DirectSection>,
}

/// The blade's planform between its clamped root and its tip.
#[derive(Debug, Clone, PartialEq)]
pub struct BladeGeometry {
    /// Root cut-off radius [m]: the clamped root of the beam.
    pub root_radius: f64,
    /// Tip radius R [m].
    pub tip_radius: f64,
    /// Stations, radii strictly increasing (at least two).
    pub stations: Vec<BladeStation>,
    /// Thickness form of the structural sections (the aerodynamics take flat plates).
    pub airfoil: Airfoil,
}

/// What the blade is built of: one unidirectional material at fibre sweep `fiber_deg`, a laminate
/// whose plies (all or some) the fibre sweep rotates, or (neither) the stations' direct section
/// properties.
#[derive(Debug, Clone, PartialEq)]
pub struct Construction {
    /// The lamina of a unidirectional blade (with a laminate: its plies' default, already applied).
    pub material: Option<Orthotropic>,
    /// The plies through the thickness, if the blade is laminated (docs/method/laminates.md).
    pub laminate: Option<Laminate>,
    /// Fibre sweep Λ_F [deg] from the pitch-change axis in the blade plane, positive swept back.
    pub fiber_deg: f64,
    /// Out-of-plane fibre angle [deg] (rotation about the chord).
    pub fiber_out_of_plane_deg: f64,
}

/// A laminate: the whole stack from the ζ = −τ face to the ζ = +τ face, each ply a share of the
/// local section thickness (docs/method/laminates.md §1).
#[derive(Debug, Clone, PartialEq)]
pub struct Laminate {
    pub plies: Vec<Ply>,
}

/// One ply of a [`Laminate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ply {
    pub material: Orthotropic,
    /// Ply angle θ [deg] in the blade plane from the pitch-change axis, positive swept back
    /// (the sense of Λ_F).
    pub angle_deg: f64,
    /// Share of the local section thickness (the plies' shares sum to 1).
    pub fraction: f64,
    /// Whether the fibre sweep Λ_F turns this ply (its sweep is then θ + Λ_F).
    pub rotates: bool,
}

impl Laminate {
    /// Whether every ply is the same material at the same angle, turned alike: one material at
    /// every fibre sweep.
    pub fn is_homogeneous(&self) -> bool {
        self.plies.windows(2).all(|w| w[0].material == w[1].material && w[0].angle_deg == w[1].angle_deg && w[0].rotates == w[1].rotates)
    }
}

impl Ply {
    /// The ply's fibre sweep [deg] from the pitch-change axis at fibre sweep Λ_F = `fiber_deg`.
    pub fn sweep_deg(&self, fiber_deg: f64) -> f64 {
        if self.rotates {
            fiber_deg + self.angle_deg
        } else {
            self.angle_deg
        }
    }
}

impl Construction {
    /// Whether the fibre sweep changes anything: a material, or a laminate with a ply it turns.
    pub fn fiber_turns_plies(&self) -> bool {
        match &self.laminate {
            Some(l) => l.plies.iter().any(|p| p.rotates),
            None => self.material.is_some(),
        }
    }

    /// The section of an element swept by `element_sweep` [rad], chord `chord` [m] and thickness
    /// ratio `thickness_ratio` normal to its axis, pretwist rate `pretwist_rate` [rad/m] along it
    /// (docs/method/beam-model.md §3.4; laminates: docs/method/laminates.md §3). A fibre swept by
    /// Λ from the pitch-change axis has the angle −(Λ − Λ_e) towards the leading edge. A laminate
    /// whose plies are all one material at one angle is that material (the closed forms, bit for
    /// bit the unidirectional blade).
    pub fn section(
        &self,
        airfoil: Airfoil,
        chord: f64,
        thickness_ratio: f64,
        element_sweep: f64,
        pretwist_rate: f64,
    ) -> Result<SectionProperties> {
        let towards_le = |sweep_deg: f64| {
            let fibre_back = sweep_deg.to_radians() - element_sweep;
            -fibre_back
        };
        let out_of_plane = self.fiber_out_of_plane_deg.to_radians();
        let Some(laminate) = &self.laminate else {
            let material = self.material.as_ref().ok_or_else(|| Error::input("blade.material", "missing"))?;
            return material_section_on(airfoil, material, chord, thickness_ratio, towards_le(self.fiber_deg), out_of_plane, pretwist_rate)
                .ok_or_else(|| Error::input("blade.material", "the lamina constants give a singular stiffness"));
        };
        let plies: Vec<SectionPly> = laminate
            .plies
            .iter()
            .map(|p| SectionPly { material: p.material, fibre_towards_le: towards_le(p.sweep_deg(self.fiber_deg)), fraction: p.fraction })
            .collect();
        let first = plies.first().ok_or_else(|| Error::input("blade.laminate.plies", "needs at least one ply"))?;
        if plies.iter().all(|p| p.material == first.material && p.fibre_towards_le == first.fibre_towards_le) {
            return material_section_on(
                airfoil,
                &first.material,
                chord,
                thickness_ratio,
                first.fibre_towards_le,
                out_of_plane,
                pretwist_rate,
            )
            .ok_or_else(|| Error::input("blade.laminate.plies[0].material", "the lamina constants give a singular stiffness"));
        }
        if out_of_plane != 0.0 {
            return Err(Error::input(
                "blade.fiber_out_of_plane_deg",
                "applies to a single material, not to a laminate of plies at several angles",
            ));
        }
        laminate_section(airfoil, &plies, chord, thickness_ratio, pretwist_rate)
            .ok_or_else(|| Error::input("blade.laminate", "the plies give a singular laminate stiffness"))
    }
}

/// The blade's geometry on the nodes of its element layout, at blade angle `pitch_075`: what the
/// aerodynamic strips are built on. It holds nothing of the construction (material, fibre sweep),
/// so a fibre change keeps the strips and everything solved on them.
#[derive(Debug, Clone, PartialEq)]
pub struct StripLayout {
    pub geometry: BladeGeometry,
    /// Node radii r₀ (root cut-off) … r_n (tip) [m] of the beam elements ([`BladeGeometry::node_radii`]).
    pub node_radius: Vec<f64>,
    /// Blade angle at 0.75R [rad].
    pub pitch_075: f64,
}

impl StripLayout {
    /// The layout of `elements` beam elements on `geometry` at blade angle `pitch_075` [rad].
    pub fn new(geometry: &BladeGeometry, pitch_075: f64, elements: usize) -> StripLayout {
        StripLayout { geometry: geometry.clone(), node_radius: geometry.node_radii(elements), pitch_075 }
    }

    /// The aerodynamic section at radius r.
    pub fn aero_section(&self, r: f64) -> AeroSection {
        self.geometry.aero_section(r)
    }
}

/// The aerodynamic section at a radius, as the strips read it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroSection {
    /// Chord normal to the pitch-change axis [m].
    pub chord: f64,
    /// Local sweep Λ [rad].
    pub sweep: f64,
    /// Pretwist Δβ [rad].
    pub pretwist: f64,
    /// Elastic axis, fraction of the chord from the leading edge.
    pub elastic_axis: f64,
}

impl BladeGeometry {
    /// The station interval holding r and the weight towards its outer end (held constant
    /// beyond the table's ends).
    fn locate(&self, r: f64) -> (usize, f64) {
        let s = &self.stations;
        if r <= s[0].radius {
            return (0, 0.0);
        }
        for i in 0..s.len() - 1 {
            if r <= s[i + 1].radius {
                return (i, (r - s[i].radius) / (s[i + 1].radius - s[i].radius));
            }
        }
        (s.len() - 2, 1.0)
    }

    fn interp(&self, r: f64, f: impl Fn(&BladeStation) -> f64) -> f64 {
        let (i, a) = self.locate(r);
        (1.0 - a) * f(&self.stations[i]) + a * f(&self.stations[i + 1])
    }

    /// Node radii of `elements` equal beam elements from the root cut-off to the tip: the element
    /// layout the structural model and the aerodynamic strips share.
    pub fn node_radii(&self, elements: usize) -> Vec<f64> {
        let n = elements;
        (0..=n).map(|k| self.root_radius + (self.tip_radius - self.root_radius) * k as f64 / n as f64).collect()
    }

    /// Chord c(r) [m].
    pub fn chord(&self, r: f64) -> f64 {
        self.interp(r, |s| s.chord)
    }

    /// Thickness ratio t/c at r.
    pub fn thickness_ratio(&self, r: f64) -> f64 {
        self.interp(r, |s| s.thickness_ratio)
    }

    /// Pretwist Δβ(r) [rad].
    pub fn twist(&self, r: f64) -> f64 {
        self.interp(r, |s| s.twist_deg.to_radians())
    }

    /// Local mid-chord sweep Λ(r) [rad].
    pub fn sweep(&self, r: f64) -> f64 {
        self.interp(r, |s| s.sweep_deg).to_radians()
    }

    /// dΔβ/dr [rad/m] of the piecewise-linear twist (zero beyond the table).
    pub fn twist_slope(&self, r: f64) -> f64 {
        let s = &self.stations;
        if r < s[0].radius || r > s[s.len() - 1].radius {
            return 0.0;
        }
        let (i, _) = self.locate(r);
        (s[i + 1].twist_deg - s[i].twist_deg).to_radians() / (s[i + 1].radius - s[i].radius)
    }

    /// Aft offset of the mid-chord line at r: ∫ tan Λ dr from the root cut-off
    /// (docs/method/sr3-blade.md §7).
    pub fn midchord_offset(&self, r: f64) -> f64 {
        let r0 = self.root_radius;
        let steps = 400;
        let h = (r - r0) / steps as f64;
        (0..steps).map(|k| self.interp(r0 + (k as f64 + 0.5) * h, |s| s.sweep_deg).to_radians().tan() * h).sum()
    }

    /// Elastic-axis position as a chord fraction from the leading edge: the given value of direct
    /// sections, or the τ³-weighted centroid of the thickness form (the material-independent part of
    /// Eq. 6); the fibre-dependent part of Eq. 6 enters as the section's mass offset.
    pub fn elastic_axis(&self, r: f64) -> f64 {
        match self.direct(r) {
            Some(d) => d.elastic_axis,
            None => {
                let g = section_integrals(self.airfoil, 1.0, self.thickness_ratio(r).max(1e-6), 0.0);
                g.centroid + g.tau3_x / g.tau3
            }
        }
    }

    /// Aft offset of the elastic axis from the pitch-change axis at r [m]: the mid-chord line
    /// plus the elastic axis's chordwise distance aft of mid-chord.
    pub fn axis_offset(&self, r: f64) -> f64 {
        self.midchord_offset(r) + (self.elastic_axis(r) - 0.5) * self.chord(r)
    }

    /// The aerodynamic section at radius r.
    pub fn aero_section(&self, r: f64) -> AeroSection {
        AeroSection { chord: self.chord(r), sweep: self.sweep(r), pretwist: self.twist(r), elastic_axis: self.elastic_axis(r) }
    }

    /// Direct section properties interpolated linearly (all fields), if the bracketing stations have them.
    pub fn direct(&self, r: f64) -> Option<DirectSection> {
        let (i, a) = self.locate(r);
        let (s0, s1) = (self.stations[i].section.as_ref()?, self.stations[i + 1].section.as_ref()?);
        let l = |x: f64, y: f64| (1.0 - a) * x + a * y;
        let lo = |x: Option<f64>, y: Option<f64>| match (x, y) {
            (Some(x), Some(y)) => Some(l(x, y)),
            _ => None,
        };
        Some(DirectSection {
            mass_per_length: l(s0.mass_per_length, s1.mass_per_length),
            polar_inertia: l(s0.polar_inertia, s1.polar_inertia),
            flap_inertia: l(s0.flap_inertia, s1.flap_inertia),
            elastic_axis: l(s0.elastic_axis, s1.elastic_axis),
            center_of_mass: l(s0.center_of_mass, s1.center_of_mass),
            ea: lo(s0.ea, s1.ea),
            ei_flap: l(s0.ei_flap, s1.ei_flap),
            ei_lag: lo(s0.ei_lag, s1.ei_lag),
            gj: l(s0.gj, s1.gj),
            k_flap_twist: l(s0.k_flap_twist, s1.k_flap_twist),
            k_ext_twist: l(s0.k_ext_twist, s1.k_ext_twist),
            tension_radius_sq: l(s0.tension_radius_sq, s1.tension_radius_sq),
        })
    }
}
