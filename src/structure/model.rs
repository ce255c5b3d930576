//! The finite-element model of one blade: nodes on the elastic axis, straight swept elements with
//! their own frames, and the section data at each element's Gauss points.
//!
//! Frames (docs/method/beam-model.md §3.1, paper Fig. 1): hub axes X radial (pitch-change axis), Y in the plane
//! of rotation towards the direction of rotation, Z along the rotation axis. The *blade plane*
//! holds the pitch-change axis and the chord at 0.75R, C = cos β₀.₇₅ e_Y + sin β₀.₇₅ e_Z (towards the
//! leading edge); N = −sin β₀.₇₅ e_Y + cos β₀.₇₅ e_Z is its normal. Blade-frame coordinates (X, C, N).
//! Each element has axes (t, v, w): t along the element, w = N, v = w × t (in the blade plane), so
//! v is the paper's lead displacement and w the flap displacement; Ω = Ω(sin β₀.₇₅ C + cos β₀.₇₅ N).

use super::shape::{field_rows, FieldRows};
use crate::input::{Case, DirectSection, Station};
use crate::error::{Error, Result};
use crate::quadrature::gauss_legendre_unit;
use crate::section::{direct_section, material_section, naca16_integrals, SectionProperties};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// Gauss points per element (the section integrals vary along the span).
pub const GAUSS_POINTS: usize = 5;

/// Section and geometry data at one Gauss point of an element.
#[derive(Debug, Clone)]
pub struct GaussPoint {
    /// Quadrature weight times element length [m].
    pub weight: f64,
    pub rows: FieldRows,
    pub section: SectionProperties,
    /// Section angle θ₀ (pretwist) measured from the element's v axis about t [rad].
    pub pretwist: f64,
    /// Position of the axis point relative to the rotation centre, element components [m].
    pub position: Vector3<f64>,
    /// Radius r (X coordinate) [m].
    pub radius: f64,
    /// Chord of the aerodynamic section at this radius (normal to the pitch-change axis) [m].
    pub chord: f64,
}

/// One straight beam element.
#[derive(Debug, Clone)]
pub struct Element {
    pub length: f64,
    /// Sweep Λ of the element axis in the blade plane, positive swept back [rad].
    pub sweep: f64,
    /// Rows t, v, w in blade-frame components.
    pub frame: Matrix3<f64>,
    /// Start-node position in blade-frame coordinates [m].
    pub start: Vector3<f64>,
    pub gauss: Vec<GaussPoint>,
    /// Maps the start node's DOFs (u, v, v′, w, w′, φ) from the inboard element's frame into this
    /// element's frame; `None` for the root element (its start node is clamped).
    pub transfer: Option<Matrix6<f64>>,
}

/// A discretised blade: n elements, 8n DOF after the root clamp (paper Eq. 8, 10).
#[derive(Debug, Clone)]
pub struct BladeModel {
    pub elements: Vec<Element>,
    /// Node radii r₀ (root cut-off) … r_n (tip) [m].
    pub node_radius: Vec<f64>,
    /// Node positions in blade-frame coordinates [m].
    pub node_position: Vec<Vector3<f64>>,
    /// Unit rotation axis e_Z in blade-frame components.
    pub rotation_axis: Vector3<f64>,
    pub pitch_075: f64,
    pub fiber_deg: f64,
    /// The station table the model was built from (for the aerodynamic strips).
    pub stations: Vec<Station>,
}

impl BladeModel {
    pub fn ndof(&self) -> usize {
        8 * self.elements.len()
    }

    /// Build the model of `case` with fibre sweep `fiber_deg` [deg] (ignored for direct sections).
    pub fn from_case(case: &Case, fiber_deg: f64) -> Result<BladeModel> {
        case.validate()?;
        if !fiber_deg.is_finite() {
            return Err(Error::input("fiber_deg", format!("must be a finite number, got {fiber_deg}")));
        }
        let blade = &case.blade;
        let n = case.analysis.elements;
        let pitch = case.pitch_075();
        let stations = Stations { list: &blade.stations };
        // Elastic-axis offset aft of the pitch-change axis: the mid-chord line, tan Λ integrated
        // (docs/method/sr3-blade.md §7), plus the elastic axis's chordwise distance aft of mid-chord.
        let axis_offset = |r: f64| -> f64 { stations.midchord_offset(blade.root_radius, r) + (stations.elastic_axis(r) - 0.5) * stations.chord(r) };
        let node_radius: Vec<f64> = (0..=n).map(|k| blade.root_radius + (blade.tip_radius - blade.root_radius) * k as f64 / n as f64).collect();
        let node_position: Vec<Vector3<f64>> = node_radius.iter().map(|&r| Vector3::new(r, -axis_offset(r), 0.0)).collect();
        let rule = gauss_legendre_unit(GAUSS_POINTS);
        let mut elements: Vec<Element> = Vec::with_capacity(n);
        for k in 0..n {
            let (p1, p2) = (node_position[k], node_position[k + 1]);
            let d = p2 - p1;
            let length = d.norm();
            let t = d / length;
            let w = Vector3::new(0.0, 0.0, 1.0);
            let v = w.cross(&t);
            let frame = Matrix3::from_rows(&[t.transpose(), v.transpose(), w.transpose()]);
            let sweep = (-d.y).atan2(d.x);
            let mut gauss = Vec::with_capacity(GAUSS_POINTS);
            for &(xi, wq) in &rule {
                let p = p1 + d * xi;
                let r = p.x;
                let chord = stations.chord(r);
                let pretwist = stations.twist(r);
                let pretwist_rate = stations.twist_slope(r) * sweep.cos();
                let section = match stations.direct(r) {
                    Some(ds) => direct_section(&ds, chord),
                    None => {
                        let material = blade.material.as_ref().ok_or_else(|| Error::input("blade.material", "missing"))?;
                        let thickness = stations.thickness_ratio(r) * chord;
                        let chord_normal = chord * sweep.cos();
                        let fibre_back = fiber_deg.to_radians() - sweep;
                        material_section(
                            material,
                            chord_normal,
                            thickness / chord_normal,
                            -fibre_back,
                            blade.fiber_out_of_plane_deg.to_radians(),
                            pretwist_rate,
                        )
                        .ok_or_else(|| Error::input("blade.material", "the lamina constants give a singular stiffness"))?
                    }
                };
                gauss.push(GaussPoint {
                    weight: wq * length,
                    rows: field_rows(xi, length),
                    section,
                    pretwist,
                    position: frame * p,
                    radius: r,
                    chord,
                });
            }
            let transfer = if k == 0 { None } else { Some(node_transfer(&elements[k - 1].frame, &frame)) };
            elements.push(Element { length, sweep, frame, start: p1, gauss, transfer });
        }
        let rotation_axis = Vector3::new(0.0, pitch.sin(), pitch.cos());
        Ok(BladeModel { elements, node_radius, node_position, rotation_axis, pitch_075: pitch, fiber_deg, stations: blade.stations.clone() })
    }

    /// Angular velocity vector Ω e_Z in the element's axes.
    pub fn omega_in(&self, element: &Element, omega: f64) -> Vector3<f64> {
        element.frame * (self.rotation_axis * omega)
    }

    /// Aerodynamic section at radius r: (chord normal to the pitch axis [m], local sweep Λ [rad],
    /// pretwist Δβ [rad], elastic axis as a chord fraction from the leading edge).
    pub fn aero_section(&self, r: f64) -> (f64, f64, f64, f64) {
        let s = Stations { list: &self.stations };
        (s.chord(r), s.interp(r, |x| x.sweep_deg).to_radians(), s.twist(r), s.elastic_axis(r))
    }

    /// Total mass of the blade [kg] (a check on the geometry).
    pub fn mass(&self) -> f64 {
        self.elements.iter().flat_map(|e| e.gauss.iter()).map(|g| g.weight * g.section.mass_per_length).sum()
    }
}

/// DOF transfer between two element frames at a shared node (docs/method/beam-model.md §3.7): translations
/// d = (u, v, w) and the small-rotation vector θ = (φ, −w′, v′) transform with R = F_to · F_fromᵀ.
/// Returned on the node DOF order (u, v, v′, w, w′, φ).
pub fn node_transfer(from: &Matrix3<f64>, to: &Matrix3<f64>) -> Matrix6<f64> {
    let r = to * from.transpose();
    // Position of each component in (u, v, v′, w, w′, φ), with its sign.
    let trans = [(0usize, 1.0), (1, 1.0), (3, 1.0)];
    let rot = [(5usize, 1.0), (4, -1.0), (2, 1.0)];
    let mut m = Matrix6::zeros();
    for i in 0..3 {
        for j in 0..3 {
            m[(trans[i].0, trans[j].0)] = r[(i, j)];
            m[(rot[i].0, rot[j].0)] = rot[i].1 * r[(i, j)] * rot[j].1;
        }
    }
    m
}

/// Linear interpolation of the station table in radius (held constant beyond its ends).
struct Stations<'a> {
    list: &'a [Station],
}

impl Stations<'_> {
    fn locate(&self, r: f64) -> (usize, f64) {
        let s = self.list;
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
    fn interp(&self, r: f64, f: impl Fn(&Station) -> f64) -> f64 {
        let (i, a) = self.locate(r);
        (1.0 - a) * f(&self.list[i]) + a * f(&self.list[i + 1])
    }
    fn chord(&self, r: f64) -> f64 {
        self.interp(r, |s| s.chord)
    }
    fn thickness_ratio(&self, r: f64) -> f64 {
        self.interp(r, |s| s.thickness_ratio)
    }
    fn twist(&self, r: f64) -> f64 {
        self.interp(r, |s| s.twist_deg.to_radians())
    }
    /// dΔβ/dr [rad/m] of the piecewise-linear twist (zero beyond the table).
    fn twist_slope(&self, r: f64) -> f64 {
        let s = self.list;
        if r < s[0].radius || r > s[s.len() - 1].radius {
            return 0.0;
        }
        let (i, _) = self.locate(r);
        (s[i + 1].twist_deg - s[i].twist_deg).to_radians() / (s[i + 1].radius - s[i].radius)
    }
    /// Aft offset of the mid-chord line at r: ∫ tan Λ dr from the root cut-off.
    fn midchord_offset(&self, r0: f64, r: f64) -> f64 {
        let steps = 400;
        let h = (r - r0) / steps as f64;
        (0..steps).map(|k| self.interp(r0 + (k as f64 + 0.5) * h, |s| s.sweep_deg).to_radians().tan() * h).sum()
    }
    /// Elastic-axis position as a chord fraction from the leading edge: the given value of direct
    /// sections, or the τ³-weighted centroid of the NACA 16 form (the material-independent part of
    /// Eq. 6); the fibre-dependent part of Eq. 6 enters as the section's mass offset.
    fn elastic_axis(&self, r: f64) -> f64 {
        match self.direct(r) {
            Some(d) => d.elastic_axis,
            None => {
                let g = naca16_integrals(1.0, self.thickness_ratio(r).max(1e-6), 0.0);
                g.centroid + g.tau3_x / g.tau3
            }
        }
    }
    /// Direct section properties interpolated linearly (all fields), if the bracketing stations have them.
    fn direct(&self, r: f64) -> Option<DirectSection> {
        let (i, a) = self.locate(r);
        let (s0, s1) = (self.list[i].section.as_ref()?, self.list[i + 1].section.as_ref()?);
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
