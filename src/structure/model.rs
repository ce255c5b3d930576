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
use crate::blade::{AeroSection, BladeGeometry, Construction, StripLayout};
use crate::error::Result;
use crate::quadrature::gauss_legendre_unit;
use crate::section::{direct_section, SectionProperties};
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
    /// The geometry the model was built from (for the aerodynamic strips).
    pub geometry: BladeGeometry,
}

impl BladeModel {
    pub fn ndof(&self) -> usize {
        8 * self.elements.len()
    }

    /// Build the model of the blade `geometry` built as `construction`, at blade angle
    /// `pitch_075` [rad] (0.75R), with `elements` beam elements (the analyses build it through
    /// `Problem::blade_model`).
    pub fn new(geometry: &BladeGeometry, construction: &Construction, pitch_075: f64, elements: usize) -> Result<BladeModel> {
        let (n, pitch) = (elements, pitch_075);
        let node_radius = geometry.node_radii(n);
        let node_position: Vec<Vector3<f64>> = node_radius.iter().map(|&r| Vector3::new(r, -geometry.axis_offset(r), 0.0)).collect();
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
                let chord = geometry.chord(r);
                let pretwist = geometry.twist(r);
                let pretwist_rate = geometry.twist_slope(r) * sweep.cos();
                let section = match geometry.direct(r) {
                    Some(ds) => direct_section(&ds, chord),
                    None => {
                        let thickness = geometry.thickness_ratio(r) * chord;
                        let chord_normal = chord * sweep.cos();
                        construction.section(geometry.airfoil, chord_normal, thickness / chord_normal, sweep, pretwist_rate)?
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
        Ok(BladeModel { elements, node_radius, node_position, rotation_axis, pitch_075: pitch, geometry: geometry.clone() })
    }

    /// Angular velocity vector Ω e_Z in the element's axes.
    pub fn omega_in(&self, element: &Element, omega: f64) -> Vector3<f64> {
        element.frame * (self.rotation_axis * omega)
    }

    /// Aerodynamic section at radius r.
    pub fn aero_section(&self, r: f64) -> AeroSection {
        self.geometry.aero_section(r)
    }

    /// The strips' layout of this model (its geometry, node radii and blade angle).
    pub fn strip_layout(&self) -> StripLayout {
        StripLayout { geometry: self.geometry.clone(), node_radius: self.node_radius.clone(), pitch_075: self.pitch_075 }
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
