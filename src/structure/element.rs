//! Element energies of the rotating, pretwisted anisotropic beam (paper Eq. 1–2, 9; docs/method/beam-model.md
//! §3.2, §3.5) and their first and second derivatives with respect to the 14 element DOFs.
//!
//! Total potential Π = U + V_c, with
//! * strain energy U = ½∫εᵀKε ds on the generalised strains (Hodges–Dowell moderate deflections)
//!   e = u′ + ½(v′² + w′²) + ½k_A²φ′², φ′, κ_η = w″cos θ − v″sin θ, κ_ζ = v″cos θ + w″sin θ,
//!   θ = θ₀ + φ (pretwist plus elastic twist; the curvatures rotate with the section);
//! * centrifugal potential V_c = −½∫∫ρ|Ω×r|² dA ds = −∫[½m pᵀAp + m e_g pᵀA a(θ) + ½I_ζ aᵀAa +
//!   ½I_η bᵀAb] ds, A = Ω²I − ΩΩᵀ, p = p₀ + (u, v, w) the axis point, a = (0, cos θ, sin θ),
//!   b = (0, −sin θ, cos θ) the chord and normal directions, e_g the centre-of-mass offset,
//!   I_ζ = ∫ρη², I_η = ∫ρζ². This one expression gives the centrifugal load, the in-plane and axial
//!   softening, the sweep bending and the propeller (tennis-racket) moment with its torsion spring
//!   Ω²(I_ζ − I_η)cos 2θ; tension stiffening follows from e in U at the deformed equilibrium.
//!
//! The kinetic energy gives the consistent mass ½∫[m|ḋ|² + 2m e_g ḋ·b φ̇ + I_θφ̇²] and the
//! Coriolis (gyroscopic) matrix G = 2∫m VᵀS V ds, S = [Ω]ₓ, V = [I | e_g b] (skew-symmetric).

use super::model::{Element, GaussPoint};
use super::shape::*;
use crate::section::{EXT, FLAP, LAG, TWIST};
use nalgebra::{Matrix3, Matrix4, SMatrix, SVector, Vector3};

pub type ElementVector = SVector<f64, ELEMENT_DOFS>;
pub type ElementMatrix = SMatrix<f64, ELEMENT_DOFS, ELEMENT_DOFS>;

/// Fields entering the strain energy, in this order: u′, v′, w′, v″, w″, φ, φ′.
const STRAIN_FIELDS: [usize; 7] = [F_UX, F_VX, F_WX, F_VXX, F_WXX, F_PHI, F_PHIX];
/// Fields entering the inertia and centrifugal terms: u, v, w, φ.
const INERTIA_FIELDS: [usize; 4] = [F_U, F_V, F_W, F_PHI];

/// The element DOFs a field depends on (its row of the interpolation is zero elsewhere, Eq. 7):
/// u, φ and their slopes on the quadratic Lagrange DOFs (end 1, mid, end 2), v, w and their
/// derivatives on the cubic Hermite DOFs (deflection and slope at both ends).
fn support(field: usize) -> &'static [usize] {
    const U: [usize; 3] = [U1, UM, U2];
    const PHI: [usize; 3] = [PHI1, PHIM, PHI2];
    const V: [usize; 4] = [V1, V1X, V2, V2X];
    const W: [usize; 4] = [W1, W1X, W2, W2X];
    match field {
        F_U | F_UX => &U,
        F_PHI | F_PHIX => &PHI,
        F_V | F_VX | F_VXX => &V,
        _ => &W,
    }
}

/// The fields `fields` at a Gauss point: f = B q, B the rows of the interpolation (sparse).
fn fields_at<const R: usize>(g: &GaussPoint, fields: [usize; R], q: &ElementVector) -> SVector<f64, R> {
    SVector::<f64, R>::from_fn(|a, _| {
        let row = &g.rows.rows[fields[a]];
        support(fields[a]).iter().map(|&i| row[i] * q[i]).sum()
    })
}

/// out += w · Bᵀ v for the rows B of `fields` (the generalised forces of field values v).
fn add_bt_vector<const R: usize>(out: &mut ElementVector, g: &GaussPoint, fields: [usize; R], v: &SVector<f64, R>, w: f64) {
    for a in 0..R {
        let (row, va) = (&g.rows.rows[fields[a]], w * v[a]);
        for &i in support(fields[a]) {
            out[i] += row[i] * va;
        }
    }
}

/// out += w · Bᵀ H B for the rows B of `fields` (an element matrix from a pointwise one),
/// over the nonzero DOFs of each row only: Σ_{a,c} H_ac (Σ|supp|)² = 625 products for the
/// strain fields against 2058 dense.
fn add_bt_h_b<const R: usize>(out: &mut ElementMatrix, g: &GaussPoint, fields: [usize; R], h: &SMatrix<f64, R, R>, w: f64) {
    for a in 0..R {
        let ra = &g.rows.rows[fields[a]];
        for c in 0..R {
            let hac = w * h[(a, c)];
            if hac == 0.0 {
                continue;
            }
            let rc = &g.rows.rows[fields[c]];
            for &i in support(fields[a]) {
                let x = hac * ra[i];
                for &j in support(fields[c]) {
                    out[(i, j)] += x * rc[j];
                }
            }
        }
    }
}

/// Residual ∂Π/∂q_e and, if asked, the tangent ∂²Π/∂q_e² of one element at local DOFs `q`,
/// rotor speed vector `omega` (element axes).
pub fn potential_derivatives(el: &Element, q: &ElementVector, omega: &Vector3<f64>, tangent: bool) -> (ElementVector, ElementMatrix) {
    let mut res = ElementVector::zeros();
    let mut tan = ElementMatrix::zeros();
    let omega2 = omega.norm_squared();
    let a_mat = Matrix3::identity() * omega2 - omega * omega.transpose();
    for g in &el.gauss {
        let sec = &g.section;
        // --- strain energy ---
        let f = fields_at(g, STRAIN_FIELDS, q);
        let (ux, vx, wx, vxx, wxx, phi, phix) = (f[0], f[1], f[2], f[3], f[4], f[5], f[6]);
        let theta = g.pretwist + phi;
        let (s, c) = theta.sin_cos();
        let kap_eta = wxx * c - vxx * s;
        let kap_zeta = vxx * c + wxx * s;
        let rp2 = sec.tension_radius_sq;
        let mut eps = SVector::<f64, 4>::zeros();
        eps[EXT] = ux + 0.5 * (vx * vx + wx * wx) + 0.5 * rp2 * phix * phix;
        eps[TWIST] = phix;
        eps[FLAP] = kap_eta;
        eps[LAG] = kap_zeta;
        let mut jac = SMatrix::<f64, 4, 7>::zeros();
        jac[(EXT, 0)] = 1.0;
        jac[(EXT, 1)] = vx;
        jac[(EXT, 2)] = wx;
        jac[(EXT, 6)] = rp2 * phix;
        jac[(TWIST, 6)] = 1.0;
        jac[(FLAP, 3)] = -s;
        jac[(FLAP, 4)] = c;
        jac[(FLAP, 5)] = -kap_zeta;
        jac[(LAG, 3)] = c;
        jac[(LAG, 4)] = s;
        jac[(LAG, 5)] = kap_eta;
        let k: &Matrix4<f64> = &sec.stiffness;
        let stress = k * eps;
        add_bt_vector(&mut res, g, STRAIN_FIELDS, &(jac.transpose() * stress), g.weight);
        if tangent {
            let mut h = jac.transpose() * k * jac;
            // Second derivatives of the strains, weighted by the stress resultants.
            h[(1, 1)] += stress[EXT];
            h[(2, 2)] += stress[EXT];
            h[(6, 6)] += stress[EXT] * rp2;
            let (nf, nl) = (stress[FLAP], stress[LAG]);
            let h35 = -c * nf - s * nl;
            let h45 = -s * nf + c * nl;
            h[(3, 5)] += h35;
            h[(5, 3)] += h35;
            h[(4, 5)] += h45;
            h[(5, 4)] += h45;
            h[(5, 5)] += -kap_eta * nf - kap_zeta * nl;
            add_bt_h_b(&mut tan, g, STRAIN_FIELDS, &h, g.weight);
        }
        // --- centrifugal potential ---
        if omega2 > 0.0 {
            let d = fields_at(g, INERTIA_FIELDS, q);
            let p = g.position + Vector3::new(d[0], d[1], d[2]);
            let theta = g.pretwist + d[3];
            let (s, c) = theta.sin_cos();
            let av = Vector3::new(0.0, c, s);
            let bv = Vector3::new(0.0, -s, c);
            let (m, eg) = (sec.mass_per_length, sec.mass_offset);
            let di = sec.lag_inertia - sec.flap_inertia;
            let ap = a_mat * p;
            let aa = a_mat * av;
            let ab = a_mat * bv;
            let grad_d = -(ap * m + aa * (m * eg));
            let grad_phi = -(m * eg * p.dot(&ab) + di * av.dot(&ab));
            let grad = SVector::<f64, 4>::new(grad_d[0], grad_d[1], grad_d[2], grad_phi);
            add_bt_vector(&mut res, g, INERTIA_FIELDS, &grad, g.weight);
            if tangent {
                let mut h = Matrix4::zeros();
                for i in 0..3 {
                    for j in 0..3 {
                        h[(i, j)] = -m * a_mat[(i, j)];
                    }
                    h[(i, 3)] = -m * eg * ab[i];
                    h[(3, i)] = h[(i, 3)];
                }
                h[(3, 3)] = m * eg * p.dot(&aa) - di * (bv.dot(&ab) - av.dot(&aa));
                add_bt_h_b(&mut tan, g, INERTIA_FIELDS, &h, g.weight);
            }
        }
    }
    (res, tan)
}

/// Consistent mass matrix of one element about the deformed state `q` (the offset direction b
/// turns with the steady twist).
pub fn mass_matrix(el: &Element, q: &ElementVector) -> ElementMatrix {
    let mut m_e = ElementMatrix::zeros();
    for g in &el.gauss {
        let theta = g.pretwist + fields_at(g, [F_PHI], q)[0];
        let sec = &g.section;
        let (m, eg) = (sec.mass_per_length, sec.mass_offset);
        let bv = Vector3::new(0.0, -theta.sin(), theta.cos());
        let mut m4 = Matrix4::zeros();
        for i in 0..3 {
            m4[(i, i)] = m;
            m4[(i, 3)] = m * eg * bv[i];
            m4[(3, i)] = m4[(i, 3)];
        }
        m4[(3, 3)] = sec.polar_inertia();
        add_bt_h_b(&mut m_e, g, INERTIA_FIELDS, &m4, g.weight);
    }
    m_e
}

/// Coriolis (gyroscopic) matrix G = 2∫m VᵀSV ds of one element; skew-symmetric.
pub fn gyroscopic_matrix(el: &Element, q: &ElementVector, omega: &Vector3<f64>) -> ElementMatrix {
    let mut g_e = ElementMatrix::zeros();
    let s = omega.cross_matrix();
    for g in &el.gauss {
        let theta = g.pretwist + fields_at(g, [F_PHI], q)[0];
        let sec = &g.section;
        let bv = Vector3::new(0.0, -theta.sin(), theta.cos());
        let mut v = SMatrix::<f64, 3, 4>::zeros();
        for i in 0..3 {
            v[(i, i)] = 1.0;
            v[(i, 3)] = sec.mass_offset * bv[i];
        }
        let g4 = (v.transpose() * s * v) * (2.0 * sec.mass_per_length);
        add_bt_h_b(&mut g_e, g, INERTIA_FIELDS, &g4, g.weight);
    }
    g_e
}
