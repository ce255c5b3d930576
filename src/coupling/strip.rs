//! Modified strip theory on the blade (paper Eq. 19 and the Results section): aerodynamic strips
//! at constant radius on the structural nodes, the sweep and finite-span corrections, and the
//! transformation from the structural DOFs on the elastic axis to the leading-edge heave h normal
//! to the helical stream surface and the pitch δ about the radius.
//!
//! L₃D = F cos Λ L₂D(M = M₀cos Λ), M₃D = F cos Λ M₂D(M = M₀cos Λ); k_j = ωc_j/(2W_j).
//! With the coefficients of docs/method/cascade-theory.md §1 the section loads per unit radius are
//! L = ρW²F cos Λ (L_h h + c L_δ δ), M_LE = ρW²F cos Λ (c M_h h + c² M_δ δ),
//! and the virtual work L δh + M_LE δδ gives the aerodynamic matrix A_R + iA_I of Eq. (23):
//! A = −∫ Tᵀ Q T dr, Q = ρW²F cos Λ [[L_h, cL_δ], [cM_h, c²M_δ]], T = ∂(h, δ)/∂q.

use crate::aero::cascade::{cascade_coefficients, CascadeParams, Coefficients};
use crate::aero::momentum::MomentumSolution;
use crate::aero::theodorsen::isolated_incompressible;
use crate::blade::{AeroSection, StripLayout};
use crate::error::{Error, Result};
use crate::structure::model::{BladeModel, Element, GaussPoint};
use crate::structure::shape::{F_PHI, F_U, F_V, F_VX, F_W, F_WX};
use nalgebra::{DMatrix, DVector, SMatrix, Vector3};
use num_complex::Complex64;

/// Switches of the unsteady aerodynamic model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AeroSettings {
    /// Isolated airfoil (no cascade): Possio, or Theodorsen when also `incompressible`.
    pub isolated: bool,
    /// Prandtl's finite-span factor F on the unsteady loads (false: F = 1).
    pub tip_loss: bool,
    /// Incompressible (M = 0) aerodynamics.
    pub incompressible: bool,
    /// Collocation points N of Smith's theory (8 gives 6–7 digits at s/c ≈ 1 and k ≤ 1, far fewer on
    /// high-k strips: docs/method/cascade-theory.md §4, §9.6).
    pub points: usize,
}

impl Default for AeroSettings {
    fn default() -> Self {
        AeroSettings { isolated: false, tip_loss: true, incompressible: false, points: crate::aero::cascade::COLLOCATION_POINTS }
    }
}

pub use super::pitch::PitchModel;

/// One aerodynamic strip at constant radius (the blade-frame directions are unit vectors).
#[derive(Debug, Clone, PartialEq)]
pub struct Strip {
    pub radius: f64,
    /// Chord normal to the pitch-change axis [m].
    pub chord: f64,
    /// Aerodynamic sweep Λ [rad].
    pub sweep: f64,
    /// Resultant velocity W at the section [m/s].
    pub relative_speed: f64,
    /// Helical Mach number M₀ = W/a.
    pub helical_mach: f64,
    /// Stagger θ_s (angle between W and the axial direction) [rad].
    pub stagger: f64,
    /// s/c with s = 2πr/B the leading-edge distance.
    pub spacing: f64,
    /// Prandtl's factor F of the steady solution (1 without tip loss).
    pub tip_loss: f64,
    pub air_density: f64,
    /// Flow direction towards the leading edge (along −W), blade frame.
    pub flow: Vector3<f64>,
    /// Normal to the helical stream surface, "up" (thrust side), blade frame.
    pub normal: Vector3<f64>,
    /// Chord direction of the section, towards the leading edge, blade frame.
    pub chord_direction: Vector3<f64>,
    /// Elastic axis, fraction of chord aft of the leading edge.
    pub elastic_axis: f64,
}

impl Strip {
    /// Effective Mach number M₀ cos Λ of the 2-D theory (paper Eq. 19).
    pub fn effective_mach(&self) -> f64 {
        self.helical_mach * self.sweep.cos()
    }

    /// Local reduced frequency k_j = ωc_j/(2W_j).
    pub fn reduced_frequency(&self, omega: f64) -> f64 {
        omega * self.chord / (2.0 * self.relative_speed)
    }

    /// 2-D coefficients at local reduced frequency `k` and interblade phase `sigma` [rad].
    pub fn coefficients(&self, k: f64, sigma: f64, s: &AeroSettings) -> Result<(Coefficients, bool)> {
        let mach = if s.incompressible { 0.0 } else { self.effective_mach() };
        if s.isolated && mach == 0.0 {
            return Ok((isolated_incompressible(k), false));
        }
        // Past k = HIGH_K the case's collocation count is far from converged: the best measured one.
        let points = if k > crate::aero::cascade::HIGH_K { s.points.max(crate::aero::cascade::HIGH_K_POINTS) } else { s.points };
        let p = CascadeParams {
            mach,
            reduced_frequency: k,
            interblade_phase: sigma,
            stagger: self.stagger,
            spacing: self.spacing,
            isolated: s.isolated,
            points,
        };
        let r = cascade_coefficients(&p).map_err(|e| match e {
            Error::Input { field, message } => Error::input(format!("strip r = {:.4} m: {field}", self.radius), message),
            other => other,
        })?;
        Ok((r.coefficients, r.resonance.near_resonance))
    }

    /// The 3-D corrected section matrix Q (per unit radius) of the module doc.
    pub fn section_matrix(&self, c: &Coefficients, s: &AeroSettings) -> SMatrix<Complex64, 2, 2> {
        let f = if s.tip_loss { self.tip_loss } else { 1.0 };
        let q = self.air_density * self.relative_speed.powi(2) * f * self.sweep.cos();
        let ch = self.chord;
        SMatrix::<Complex64, 2, 2>::new(c.l_h * q, c.l_delta * (q * ch), c.m_h * (q * ch), c.m_delta * (q * ch * ch))
    }
}

/// What a station quantity does outside the station table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TipBehaviour {
    /// Held at the end values on both sides.
    Hold,
    /// Held inboard; falls linearly from the last station to zero at this radius (the tip), zero beyond.
    ToZeroAt(f64),
}

/// A quantity of the momentum solution at radius r, interpolated linearly between stations.
pub fn station_value(
    solution: &MomentumSolution,
    r: f64,
    f: impl Fn(&super::momentum::StationSolution) -> f64,
    outside: TipBehaviour,
) -> f64 {
    let st = &solution.stations;
    let Some(last) = st.last() else { return 0.0 };
    if r <= st[0].radius {
        return f(&st[0]);
    }
    for i in 0..st.len() - 1 {
        if r <= st[i + 1].radius {
            let a = (r - st[i].radius) / (st[i + 1].radius - st[i].radius);
            return (1.0 - a) * f(&st[i]) + a * f(&st[i + 1]);
        }
    }
    match outside {
        TipBehaviour::Hold => f(last),
        TipBehaviour::ToZeroAt(tip) if tip > last.radius && r < tip => f(last) * (tip - r) / (tip - last.radius),
        TipBehaviour::ToZeroAt(_) => 0.0,
    }
}

/// Unit vectors e_Y (direction of rotation) and e_Z (rotation axis) in the blade frame.
fn hub_axes(layout: &StripLayout) -> (Vector3<f64>, Vector3<f64>) {
    let (s, c) = layout.pitch_075.sin_cos();
    (Vector3::new(0.0, c, -s), Vector3::new(0.0, s, c))
}

/// Chord direction at radius r: the blade-plane chord C turned towards N by the pretwist.
fn chord_direction(pretwist: f64) -> Vector3<f64> {
    Vector3::new(0.0, pretwist.cos(), pretwist.sin())
}

/// Strips of a propeller on the node radii of `layout` from the steady momentum solution
/// (W, inflow angle, F interpolated in radius), with the layout's aerodynamic sections (chord,
/// sweep, pretwist, elastic axis).
pub fn propeller_strips(
    layout: &StripLayout,
    blades: usize,
    solution: &MomentumSolution,
    speed_of_sound: f64,
    air_density: f64,
) -> Vec<Strip> {
    let (e_y, e_z) = hub_axes(layout);
    layout
        .node_radius
        .iter()
        .map(|&r| {
            let AeroSection { chord, sweep, pretwist, elastic_axis } = layout.aero_section(r);
            let w = station_value(solution, r, |s| s.relative_speed, TipBehaviour::Hold);
            let phi = station_value(solution, r, |s| s.inflow_angle, TipBehaviour::Hold);
            // F falls to zero at the tip: beyond the last station extrapolate linearly to F(R) = 0.
            let tip = *layout.node_radius.last().unwrap_or(&r);
            let f = station_value(solution, r, |s| s.f, TipBehaviour::ToZeroAt(tip));
            let flow = e_y * phi.cos() + e_z * phi.sin();
            let normal = -e_y * phi.sin() + e_z * phi.cos();
            Strip {
                radius: r,
                chord,
                sweep,
                relative_speed: w,
                helical_mach: w / speed_of_sound,
                stagger: std::f64::consts::FRAC_PI_2 - phi,
                spacing: 2.0 * std::f64::consts::PI * r / (blades as f64 * chord),
                tip_loss: f.clamp(0.0, 1.0),
                air_density,
                flow,
                normal,
                chord_direction: chord_direction(pretwist),
                elastic_axis,
            }
        })
        .collect()
}

/// Strips of a fixed wing in uniform flow at `speed` (flow along the chord line C, lift along N)
/// on the node radii of `layout`.
pub fn wing_strips(layout: &StripLayout, speed: f64, speed_of_sound: f64, air_density: f64) -> Vec<Strip> {
    layout
        .node_radius
        .iter()
        .map(|&r| {
            let AeroSection { chord, sweep, pretwist, elastic_axis } = layout.aero_section(r);
            Strip {
                radius: r,
                chord,
                sweep,
                relative_speed: speed,
                helical_mach: speed / speed_of_sound,
                stagger: 0.0,
                spacing: 1000.0,
                tip_loss: 1.0,
                air_density,
                flow: Vector3::new(0.0, 1.0, 0.0),
                normal: Vector3::new(0.0, 0.0, 1.0),
                chord_direction: chord_direction(pretwist),
                elastic_axis,
            }
        })
        .collect()
}

/// Rows ∂h/∂q_e and ∂δ/∂q_e (element DOFs, element axes) at a Gauss point, for the strip
/// directions `strip` (interpolated to that radius): with the axis displacement d and the small
/// rotation θ = (φ, −w′, v′) of the element turned into the blade frame,
/// h = n·d + (o_LE × n)·θ with o_LE = x_ea c ĉ, and δ = −e_X·θ (TE towards +n positive), or
/// with [`PitchModel::ElasticTwist`] δ = −e_X·(φ e_x) = −φ cos Λ (the heave is the same).
pub fn heave_pitch_rows(el: &Element, g: &GaussPoint, strip: &Strip, pitch: PitchModel) -> SMatrix<f64, 2, 14> {
    let o_le = strip.chord_direction * (strip.elastic_axis * g.chord);
    let lever = o_le.cross(&strip.normal);
    let n_el = el.frame * strip.normal;
    let lever_el = el.frame * lever;
    let ex_el = el.frame * Vector3::new(1.0, 0.0, 0.0);
    let mut t = SMatrix::<f64, 2, 14>::zeros();
    let r = &g.rows.rows;
    for j in 0..14 {
        let d = Vector3::new(r[F_U][j], r[F_V][j], r[F_W][j]);
        let th = Vector3::new(r[F_PHI][j], -r[F_WX][j], r[F_VX][j]);
        t[(0, j)] = n_el.dot(&d) + lever_el.dot(&th);
        t[(1, j)] = match pitch {
            PitchModel::SectionRotation => -ex_el.dot(&th),
            PitchModel::ElasticTwist => -ex_el[0] * th[0],
        };
    }
    t
}

/// Linear interpolation weight of Gauss point `g` of element `k` between node strips k and k+1.
pub fn strip_weight(model: &BladeModel, k: usize, g: &GaussPoint) -> f64 {
    let (r0, r1) = (model.node_radius[k], model.node_radius[k + 1]);
    ((g.radius - r0) / (r1 - r0)).clamp(0.0, 1.0)
}

/// Strip with its directions interpolated between two node strips (for the transformation rows).
pub fn interpolate_directions(a: &Strip, b: &Strip, w: f64) -> Strip {
    let mut s = a.clone();
    let lerp = |x: &Vector3<f64>, y: &Vector3<f64>| (x * (1.0 - w) + y * w).normalize();
    s.flow = lerp(&a.flow, &b.flow);
    s.normal = lerp(&a.normal, &b.normal);
    s.chord_direction = lerp(&a.chord_direction, &b.chord_direction);
    s.elastic_axis = a.elastic_axis * (1.0 - w) + b.elastic_axis * w;
    s
}

/// One Gauss point of the aerodynamic integration: element k, interpolation weight towards node
/// strip k+1, quadrature weight per unit radius (weight · cos Λ_e) [m], the rows ∂(h, δ)/∂q_e in
/// the element's nodal DOFs, and their global DOF numbers.
struct StripPoint {
    element: usize,
    weight_to_next: f64,
    span: f64,
    rows: SMatrix<f64, 2, 14>,
    dofs: [Option<usize>; 14],
}

fn strip_points(model: &BladeModel, strips: &[Strip], pitch: PitchModel) -> Vec<StripPoint> {
    use crate::structure::assembly::{element_dofs, element_transform};
    let mut out = Vec::new();
    for (k, el) in model.elements.iter().enumerate() {
        let t_el = element_transform(el);
        let dofs = element_dofs(k);
        for g in &el.gauss {
            let w = strip_weight(model, k, g);
            let s = interpolate_directions(&strips[k], &strips[k + 1], w);
            out.push(StripPoint {
                element: k,
                weight_to_next: w,
                span: g.weight * el.sweep.cos(),
                rows: heave_pitch_rows(el, g, &s, pitch) * t_el,
                dofs,
            });
        }
    }
    out
}

/// Section matrix of a Gauss point, interpolated between its two node strips.
fn point_matrix(q_node: &[SMatrix<Complex64, 2, 2>], k: usize, w: f64) -> SMatrix<Complex64, 2, 2> {
    q_node[k] * Complex64::new(1.0 - w, 0.0) + q_node[k + 1] * Complex64::new(w, 0.0)
}

/// The aerodynamic matrix A_R + iA_I (k, σ) of Eq. (23) in structural DOFs for section matrices
/// `q_node[k]` at the node strips (already including ρW²F cos Λ), with the pitch model `pitch`.
pub fn aero_matrix(model: &BladeModel, strips: &[Strip], q_node: &[SMatrix<Complex64, 2, 2>], pitch: PitchModel) -> DMatrix<Complex64> {
    let n = model.ndof();
    let mut a = DMatrix::<Complex64>::zeros(n, n);
    for p in strip_points(model, strips, pitch) {
        let q = point_matrix(q_node, p.element, p.weight_to_next);
        let rc = p.rows.map(|v| Complex64::new(v, 0.0));
        let local = -(rc.transpose() * q * rc) * Complex64::new(p.span, 0.0);
        for (i, gi) in p.dofs.iter().enumerate() {
            let Some(gi) = gi else { continue };
            for (j, gj) in p.dofs.iter().enumerate() {
                if let Some(gj) = gj {
                    a[(*gi, *gj)] += local[(i, j)];
                }
            }
        }
    }
    a
}

/// The 2×m modal rows Φ_g = T_g Φ at every Gauss point, with the strip interpolation weight and
/// the quadrature weight per unit radius: what the p-k loop needs to build a(k, σ) = ΦᵀAΦ cheaply.
#[derive(Debug, Clone)]
pub struct ModalStripRows {
    /// (element k, interpolation weight towards strip k+1, weight·cos Λ [m], 2×m rows)
    pub points: Vec<(usize, f64, f64, DMatrix<f64>)>,
}

pub fn modal_strip_rows(model: &BladeModel, strips: &[Strip], modes: &DMatrix<f64>, pitch: PitchModel) -> ModalStripRows {
    let m = modes.ncols();
    let points = strip_points(model, strips, pitch)
        .into_iter()
        .map(|p| {
            let mut phi = DMatrix::zeros(2, m);
            for (i, gi) in p.dofs.iter().enumerate() {
                if let Some(gi) = gi {
                    for r in 0..2 {
                        for c in 0..m {
                            phi[(r, c)] += p.rows[(r, i)] * modes[(*gi, c)];
                        }
                    }
                }
            }
            (p.element, p.weight_to_next, p.span, phi)
        })
        .collect();
    ModalStripRows { points }
}

impl ModalStripRows {
    /// vᴴ a_j v for every node strip j, a_j the modal aerodynamic matrix of strip j's section
    /// matrix alone: with u_p = Φ_p v at each Gauss point, vᴴ a v = −Σ_p dr_p ū_pᵀ Q_p u_p and
    /// Q_p = (1 − w_p) Q_k + w_p Q_{k+1}, so strip j's share collects the points next to it, each
    /// with its interpolation weight (one pass over the points for all strips).
    pub fn strip_shares(&self, q_node: &[SMatrix<Complex64, 2, 2>], v: &DVector<Complex64>) -> Vec<Complex64> {
        let mut out = vec![Complex64::new(0.0, 0.0); q_node.len()];
        for (k, w, dr, phi) in &self.points {
            let u0: Complex64 = (0..phi.ncols()).map(|c| v[c] * phi[(0, c)]).sum();
            let u1: Complex64 = (0..phi.ncols()).map(|c| v[c] * phi[(1, c)]).sum();
            for (j, weight) in [(*k, 1.0 - *w), (*k + 1, *w)] {
                let Some(q) = q_node.get(j) else { continue };
                if weight == 0.0 {
                    continue;
                }
                let quad = u0.conj() * (q[(0, 0)] * u0 + q[(0, 1)] * u1) + u1.conj() * (q[(1, 0)] * u0 + q[(1, 1)] * u1);
                out[j] -= quad * (weight * *dr);
            }
        }
        out
    }

    /// Modal aerodynamic matrix a = −Σ w Φ_gᵀ Q_g Φ_g (m×m) for node section matrices `q_node`.
    pub fn modal_matrix(&self, q_node: &[SMatrix<Complex64, 2, 2>]) -> DMatrix<Complex64> {
        let m = self.points.first().map_or(0, |p| p.3.ncols());
        let mut a = DMatrix::<Complex64>::zeros(m, m);
        for (k, w, dr, phi) in &self.points {
            let q = point_matrix(q_node, *k, *w);
            // a_ij −= dr Σ_rs Φ_ri Q_rs Φ_sj
            for i in 0..m {
                let (p0, p1) = (phi[(0, i)], phi[(1, i)]);
                let row0 = q[(0, 0)] * p0 + q[(1, 0)] * p1;
                let row1 = q[(0, 1)] * p0 + q[(1, 1)] * p1;
                for j in 0..m {
                    a[(i, j)] -= (row0 * phi[(0, j)] + row1 * phi[(1, j)]) * *dr;
                }
            }
        }
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::theodorsen::isolated_incompressible;
    use crate::coupling::strip::wing_strips;
    use crate::flutter::aero_line::default_settings;
    use crate::input::preset;

    /// The modal matrix summed over the Gauss points is the structural-DOF matrix of Eq. (23)
    /// projected on the modes, a = Φᵀ A Φ, for section matrices that differ from strip to strip
    /// and for the single-strip matrices of the onset's reach test.
    #[test]
    fn modal_matrix_is_the_projected_aero_matrix() {
        let case = preset("goland").unwrap();
        let model = BladeModel::from_case(&case, 0.0).unwrap();
        let strips = wing_strips(&model.strip_layout(), 120.0, 340.3, 1.225);
        let settings = default_settings(&case.to_problem().unwrap());
        let q: Vec<_> =
            strips.iter().enumerate().map(|(j, s)| s.section_matrix(&isolated_incompressible(0.1 + 0.07 * j as f64), &settings)).collect();
        let n = model.ndof();
        let modes = DMatrix::from_fn(n, 3, |i, c| ((i * (c + 2)) as f64 * 0.37).sin() + 0.1 * c as f64);
        let rows = modal_strip_rows(&model, &strips, &modes, PitchModel::default());
        let projected = |q: &[SMatrix<Complex64, 2, 2>]| {
            let phi = modes.map(|v| Complex64::new(v, 0.0));
            phi.transpose() * aero_matrix(&model, &strips, q, PitchModel::default()) * phi
        };
        let close = |a: &DMatrix<Complex64>, b: &DMatrix<Complex64>| (a - b).norm() <= 1e-12 * b.norm();
        let (a, b) = (rows.modal_matrix(&q), projected(&q));
        assert!(b.norm() > 0.0 && close(&a, &b), "{a} vs {b}");
        let v = DVector::from_fn(3, |i, _| Complex64::new(0.3 + i as f64, 0.7 - 0.2 * i as f64));
        let shares = rows.strip_shares(&q, &v);
        for j in [0, strips.len() / 2, strips.len() - 1] {
            let one: Vec<_> = (0..q.len()).map(|i| if i == j { q[j] } else { SMatrix::zeros() }).collect();
            let (a, b) = (rows.modal_matrix(&one), projected(&one));
            assert!(b.norm() > 0.0 && close(&a, &b), "strip {j}: {a} vs {b}");
            // One strip's share vᴴ a_j v, from the one pass over the points.
            let direct = v.dotc(&(&a * &v));
            assert!((shares[j] - direct).norm() <= 1e-12 * direct.norm().max(1e-300), "strip {j}: {} vs {direct}", shares[j]);
        }
    }
}
