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

/// Element DOFs in the element's own axes, gathered from the global vector: q_local = T q_nodal,
/// T the identity but for the start-node block (its transfer, applied to the first 6 DOFs).
pub fn gather(el: &Element, k: usize, q: &DVector<f64>) -> ElementVector {
    let map = element_dofs(k);
    let mut local = ElementVector::from_fn(|i, _| map[i].map_or(0.0, |g| q[g]));
    if let Some(tr) = &el.transfer {
        let start = tr * local.fixed_rows::<6>(0);
        local.fixed_rows_mut::<6>(0).copy_from(&start);
    }
    local
}

/// Tᵀ v for the element transformation T of [`element_transform`] (block form, O(36)).
fn to_nodal_vector(el: &Element, local: &ElementVector) -> ElementVector {
    let mut nodal = *local;
    if let Some(tr) = &el.transfer {
        let start = tr.transpose() * local.fixed_rows::<6>(0);
        nodal.fixed_rows_mut::<6>(0).copy_from(&start);
    }
    nodal
}

/// Tᵀ A T for the element transformation T = diag(T_s, I₈) of [`element_transform`], by blocks:
/// [[T_sᵀA₁₁T_s, T_sᵀA₁₂], [A₂₁T_s, A₂₂]] (≈ 1000 products against 5500 for the full products).
fn to_nodal_matrix(el: &Element, local: &ElementMatrix) -> ElementMatrix {
    let mut nodal = *local;
    if let Some(tr) = &el.transfer {
        let a11 = tr.transpose() * local.fixed_view::<6, 6>(0, 0) * tr;
        let a12 = tr.transpose() * local.fixed_view::<6, 8>(0, 6);
        let a21 = local.fixed_view::<8, 6>(6, 0) * tr;
        nodal.fixed_view_mut::<6, 6>(0, 0).copy_from(&a11);
        nodal.fixed_view_mut::<6, 8>(0, 6).copy_from(&a12);
        nodal.fixed_view_mut::<8, 6>(6, 0).copy_from(&a21);
    }
    nodal
}

fn scatter_vector(k: usize, el: &Element, local: &ElementVector, out: &mut DVector<f64>) {
    let nodal = to_nodal_vector(el, local);
    for (i, g) in element_dofs(k).iter().enumerate() {
        if let Some(g) = g {
            out[*g] += nodal[i];
        }
    }
}

fn scatter_matrix(k: usize, el: &Element, local: &ElementMatrix, out: &mut DMatrix<f64>) {
    let nodal = to_nodal_matrix(el, local);
    let map = element_dofs(k);
    for (j, gj) in map.iter().enumerate() {
        let Some(gj) = gj else { continue };
        let mut col = out.column_mut(*gj);
        for (i, gi) in map.iter().enumerate() {
            if let Some(gi) = gi {
                col[*gi] += nodal[(i, j)];
            }
        }
    }
}

/// Half-bandwidth of the assembled matrices: element k couples the global DOFs
/// 8(k−1)+2 … 8k+7 (its start node's v, v′, w, w′, φ, u, its mid node, its end node), so
/// |i − j| ≤ 13 (paper Eq. 10 numbering).
pub const HALF_BANDWIDTH: usize = 13;

/// Gradient of the total potential ∂Π/∂q (internal forces minus centrifugal forces) and, if asked,
/// the tangent stiffness K_L + K_NL(q) linearised at q (symmetric: the potential is conservative).
pub fn potential_gradient(model: &BladeModel, q: &DVector<f64>, omega: f64, tangent: bool) -> (DVector<f64>, Option<DMatrix<f64>>) {
    let n = model.ndof();
    let mut r = DVector::zeros(n);
    let mut kt = if tangent { Some(DMatrix::zeros(n, n)) } else { None };
    for (k, el) in model.elements.iter().enumerate() {
        let ql = gather(el, k, q);
        let w = model.omega_in(el, omega);
        let (re, ke) = potential_derivatives(el, &ql, &w, tangent);
        scatter_vector(k, el, &re, &mut r);
        if let Some(kt) = kt.as_mut() {
            scatter_matrix(k, el, &ke, kt);
        }
    }
    (r, kt)
}

/// Global consistent mass matrix [M] at the state q.
pub fn mass(model: &BladeModel, q: &DVector<f64>) -> DMatrix<f64> {
    let n = model.ndof();
    let mut m = DMatrix::zeros(n, n);
    for (k, el) in model.elements.iter().enumerate() {
        scatter_matrix(k, el, &mass_matrix(el, &gather(el, k, q)), &mut m);
    }
    m
}

/// Global Coriolis matrix [G] (the paper's [D] without structural damping) at the state q.
pub fn gyroscopic(model: &BladeModel, q: &DVector<f64>, omega: f64) -> DMatrix<f64> {
    let n = model.ndof();
    let mut g = DMatrix::zeros(n, n);
    for (k, el) in model.elements.iter().enumerate() {
        let w = model.omega_in(el, omega);
        scatter_matrix(k, el, &gyroscopic_matrix(el, &gather(el, k, q), &w), &mut g);
    }
    g
}

/// Consistent nodal loads of distributed forces and a twisting moment given per unit length at
/// each Gauss point by `load(element, gauss_index) -> [f_u, f_v, f_w, m_φ]` (element axes, N/m, N).
pub fn distributed_load(model: &BladeModel, load: impl Fn(usize, usize) -> [f64; 4]) -> DVector<f64> {
    let mut f = DVector::zeros(model.ndof());
    for (k, el) in model.elements.iter().enumerate() {
        let mut fl = ElementVector::zeros();
        for (gi, g) in el.gauss.iter().enumerate() {
            let p = load(k, gi);
            for (field, value) in [(F_U, p[0]), (F_V, p[1]), (F_W, p[2]), (F_PHI, p[3])] {
                for j in 0..ELEMENT_DOFS {
                    fl[j] += g.weight * g.rows.rows[field][j] * value;
                }
            }
        }
        scatter_vector(k, el, &fl, &mut f);
    }
    f
}
