//! Global DOF numbering (paper Eq. 10) and assembly of the element matrices.
//!
//! q = {φ^{0.5}, u^{0.5}; v¹, v¹ₓ, w¹, w¹ₓ, φ¹, u¹; …; φⁿ, uⁿ}: per element, its mid node (φ, u)
//! then its end node (v, v′, w, w′, φ, u); the root node is clamped (Eq. 8). Node DOFs are in the
//! axes of the element inboard of the node; the outboard element converts them with its transfer.

use super::element::{gyroscopic_matrix, mass_matrix, potential_derivatives, ElementMatrix, ElementVector};
use super::model::{BladeModel, Element};
use super::shape::*;
use nalgebra::{DMatrix, DVector};

/// Offsets of the end-node DOFs within an element block of 8.
pub const NODE_V: usize = 2;
pub const NODE_VX: usize = 3;
pub const NODE_W: usize = 4;
pub const NODE_WX: usize = 5;
pub const NODE_PHI: usize = 6;
pub const NODE_U: usize = 7;
pub const MID_PHI: usize = 0;
pub const MID_U: usize = 1;

/// What a global DOF is, for labelling modes and plotting shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DofKind {
    Lead,
    LeadSlope,
    Flap,
    FlapSlope,
    Twist,
    Extension,
}

/// Kind of global DOF `i`.
pub fn dof_kind(i: usize) -> DofKind {
    match i % 8 {
        MID_PHI | NODE_PHI => DofKind::Twist,
        MID_U | NODE_U => DofKind::Extension,
        NODE_V => DofKind::Lead,
        NODE_VX => DofKind::LeadSlope,
        NODE_W => DofKind::Flap,
        _ => DofKind::FlapSlope,
    }
}

/// Global index of each local DOF of element `k` (`None` for the clamped root DOFs).
pub fn element_dofs(k: usize) -> [Option<usize>; ELEMENT_DOFS] {
    let end = |node: usize, off: usize| if node == 0 { None } else { Some(8 * (node - 1) + off) };
    let mut map = [None; ELEMENT_DOFS];
    for (node, base) in [(k, 0usize), (k + 1, U2)] {
        map[base + U1] = end(node, NODE_U);
        map[base + V1] = end(node, NODE_V);
        map[base + V1X] = end(node, NODE_VX);
        map[base + W1] = end(node, NODE_W);
        map[base + W1X] = end(node, NODE_WX);
        map[base + PHI1] = end(node, NODE_PHI);
    }
    map[UM] = Some(8 * k + MID_U);
    map[PHIM] = Some(8 * k + MID_PHI);
    map
}

/// The 14×14 transformation q_local = T q_nodal of element `el` (identity but for the start node).
pub fn element_transform(el: &Element) -> ElementMatrix {
    let mut t = ElementMatrix::identity();
    if let Some(tr) = &el.transfer {
        for i in 0..6 {
            for j in 0..6 {
                t[(i, j)] = tr[(i, j)];
            }
        }
    }
    t
}

/// Element DOFs in the element's own axes, gathered from the global vector.
pub fn gather(el: &Element, k: usize, q: &DVector<f64>) -> ElementVector {
    let map = element_dofs(k);
    let nodal = ElementVector::from_fn(|i, _| map[i].map_or(0.0, |g| q[g]));
    element_transform(el) * nodal
}

fn scatter_vector(k: usize, t: &ElementMatrix, local: &ElementVector, out: &mut DVector<f64>) {
    let nodal = t.transpose() * local;
    for (i, g) in element_dofs(k).iter().enumerate() {
        if let Some(g) = g {
            out[*g] += nodal[i];
        }
    }
}

fn scatter_matrix(k: usize, t: &ElementMatrix, local: &ElementMatrix, out: &mut DMatrix<f64>) {
    let nodal = t.transpose() * local * t;
    let map = element_dofs(k);
    for (i, gi) in map.iter().enumerate() {
        let Some(gi) = gi else { continue };
        for (j, gj) in map.iter().enumerate() {
            if let Some(gj) = gj {
                out[(*gi, *gj)] += nodal[(i, j)];
            }
        }
    }
}

/// Gradient of the total potential ∂Π/∂q (internal forces minus centrifugal forces) and, if asked,
/// the tangent stiffness K_L + K_NL(q) linearised at q (symmetric: the potential is conservative).
pub fn potential_gradient(model: &BladeModel, q: &DVector<f64>, omega: f64, tangent: bool) -> (DVector<f64>, Option<DMatrix<f64>>) {
    let n = model.ndof();
    let mut r = DVector::zeros(n);
    let mut kt = if tangent { Some(DMatrix::zeros(n, n)) } else { None };
    for (k, el) in model.elements.iter().enumerate() {
        let t = element_transform(el);
        let ql = gather(el, k, q);
        let w = model.omega_in(el, omega);
        let (re, ke) = potential_derivatives(el, &ql, &w, tangent);
        scatter_vector(k, &t, &re, &mut r);
        if let Some(kt) = kt.as_mut() {
            scatter_matrix(k, &t, &ke, kt);
        }
    }
    (r, kt)
}

/// Global consistent mass matrix [M] at the state q.
pub fn mass(model: &BladeModel, q: &DVector<f64>) -> DMatrix<f64> {
    let n = model.ndof();
    let mut m = DMatrix::zeros(n, n);
    for (k, el) in model.elements.iter().enumerate() {
        let t = element_transform(el);
        scatter_matrix(k, &t, &mass_matrix(el, &gather(el, k, q)), &mut m);
    }
    m
}

/// Global Coriolis matrix [G] (the paper's [D] without structural damping) at the state q.
pub fn gyroscopic(model: &BladeModel, q: &DVector<f64>, omega: f64) -> DMatrix<f64> {
    let n = model.ndof();
    let mut g = DMatrix::zeros(n, n);
    for (k, el) in model.elements.iter().enumerate() {
        let t = element_transform(el);
        let w = model.omega_in(el, omega);
        scatter_matrix(k, &t, &gyroscopic_matrix(el, &gather(el, k, q), &w), &mut g);
    }
    g
}

/// Consistent nodal loads of distributed forces and a twisting moment given per unit length at
/// each Gauss point by `load(element, gauss_index) -> [f_u, f_v, f_w, m_φ]` (element axes, N/m, N).
pub fn distributed_load(model: &BladeModel, load: impl Fn(usize, usize) -> [f64; 4]) -> DVector<f64> {
    let mut f = DVector::zeros(model.ndof());
    for (k, el) in model.elements.iter().enumerate() {
        let t = element_transform(el);
        let mut fl = ElementVector::zeros();
        for (gi, g) in el.gauss.iter().enumerate() {
            let p = load(k, gi);
            for (field, value) in [(F_U, p[0]), (F_V, p[1]), (F_W, p[2]), (F_PHI, p[3])] {
                for j in 0..ELEMENT_DOFS {
                    fl[j] += g.weight * g.rows.rows[field][j] * value;
                }
            }
        }
        scatter_vector(k, &t, &fl, &mut f);
    }
    f
}
