//! Cross-sections: the NACA 16 thickness form, thin-section integrals, the shear centre and the
//! section stiffness of a homogeneous anisotropic section; or properties given directly.
//!
//! Paper Eq. (5)–(6); docs/method/beam-model.md §2 (NACA 16, section integrals), §3.4 (section stiffness).
//! Section axes: η along the chord, positive towards the leading edge; ζ normal to the chord.
//! All properties refer to the elastic axis (shear centre).

use crate::material::{beam_q, rotated_compliance, Orthotropic};
use crate::quadrature::gauss_legendre_cached;
use nalgebra::Matrix4;
use serde::{Deserialize, Serialize};

/// Index of the generalised strains in [`SectionProperties::stiffness`]:
/// e = u′ + ½(v′² + w′²), φ′, κ_η (flap curvature), κ_ζ (lag curvature).
pub const EXT: usize = 0;
pub const TWIST: usize = 1;
pub const FLAP: usize = 2;
pub const LAG: usize = 3;

/// NACA 16 half-thickness y_t/c at chordwise station x = x/c for thickness ratio t = t/c
/// (Lindsey, Stevenson & Daley, NACA TN-1546; docs/method/beam-model.md §2.1):
/// y_t/t = 0.989665√x − 0.239250x − 0.041000x² − 0.559400x³ (x ≤ 0.5),
/// y_t/t = 0.010000 + 2.325000(1−x) − 3.420000(1−x)² + 1.460000(1−x)³ (x > 0.5).
pub fn naca16_half_thickness(x: f64, t: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    let f = if x <= 0.5 {
        0.989665 * x.sqrt() - 0.239250 * x - 0.041000 * x * x - 0.559400 * x * x * x
    } else {
        let y = 1.0 - x;
        0.010000 + 2.325000 * y - 3.420000 * y * y + 1.460000 * y * y * y
    };
    t * f
}

/// Integrals over a solid thin NACA 16 section of chord `chord` [m] and thickness ratio `t`,
/// with η measured from a reference point at `x_ref` [m] aft of the leading edge (η = x_ref − x,
/// positive towards the leading edge) and τ(x) the half-thickness [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionIntegrals {
    /// A = ∫2τ dx.
    pub area: f64,
    /// Centroid, distance aft of the leading edge [m].
    pub centroid: f64,
    /// ∫η dA.
    pub first_moment: f64,
    /// ∫ζ² dA = ∫(2/3)τ³ dx (flap second moment).
    pub i_flap: f64,
    /// ∫η² dA (lag second moment about the reference point).
    pub i_lag: f64,
    /// ∫(η² + ζ²)² dA.
    pub polar_fourth: f64,
    /// ∫η(η² + ζ²) dA.
    pub polar_third: f64,
    /// ∫τ³ dx, ∫τ³ x̄ dx (x̄ from the centroid, positive aft), ∫τ⁴ dx — for Eq. (6).
    pub tau3: f64,
    pub tau3_x: f64,
    pub tau4: f64,
}

/// Section integrals by Gauss–Legendre quadrature in u = √(x/c), which makes the NACA 16 form a
/// polynomial on each branch so that 24 points per branch integrate it exactly.
pub fn naca16_integrals(chord: f64, t: f64, x_ref: f64) -> SectionIntegrals {
    let rule = gauss_legendre_cached(24);
    let u_split = 0.5f64.sqrt();
    // Sample points (x [m], weight dx [m], τ [m]).
    let mut pts = Vec::with_capacity(48);
    for (lo, hi) in [(0.0, u_split), (u_split, 1.0)] {
        for &(s, w) in rule.iter() {
            let u = lo + (hi - lo) * s;
            let x = u * u;
            let dx = 2.0 * u * (hi - lo) * w * chord;
            pts.push((x * chord, dx, naca16_half_thickness(x, t) * chord));
        }
    }
    let integrate = |f: &dyn Fn(f64, f64) -> f64| pts.iter().map(|&(x, dx, tau)| f(x, tau) * dx).sum::<f64>();
    let area = integrate(&|_, tau| 2.0 * tau);
    let centroid = integrate(&|x, tau| 2.0 * tau * x) / area;
    let eta = |x: f64| x_ref - x;
    SectionIntegrals {
        area,
        centroid,
        first_moment: integrate(&|x, tau| 2.0 * tau * eta(x)),
        i_flap: integrate(&|_, tau| 2.0 / 3.0 * tau.powi(3)),
        i_lag: integrate(&|x, tau| 2.0 * tau * eta(x).powi(2)),
        polar_fourth: integrate(&|x, tau| {
            let e = eta(x);
            2.0 * tau * e.powi(4) + 4.0 / 3.0 * e * e * tau.powi(3) + 0.4 * tau.powi(5)
        }),
        polar_third: integrate(&|x, tau| {
            let e = eta(x);
            2.0 * tau * e.powi(3) + 2.0 / 3.0 * e * tau.powi(3)
        }),
        tau3: integrate(&|_, tau| tau.powi(3)),
        tau3_x: integrate(&|x, tau| tau.powi(3) * (x - centroid)),
        tau4: integrate(&|_, tau| tau.powi(4)),
    }
}

/// Beam section properties at the elastic axis, as the finite elements use them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionProperties {
    /// Symmetric 4×4 stiffness on (e, φ′, κ_η, κ_ζ): strain energy per length ½ εᵀKε (docs/method/beam-model.md §3.4).
    pub stiffness: Matrix4<f64>,
    /// Mass per unit length m [kg/m].
    pub mass_per_length: f64,
    /// η of the centre of mass relative to the elastic axis [m] (positive towards the leading edge).
    pub mass_offset: f64,
    /// ∫ρη² dA about the elastic axis [kg·m] (the lag or "chordwise" mass moment).
    pub lag_inertia: f64,
    /// ∫ρζ² dA [kg·m].
    pub flap_inertia: f64,
    /// k_A² = I_p/A of the tension-carrying area [m²]: the ½k_A²φ′² part of the axial strain (trapeze effect).
    pub tension_radius_sq: f64,
    /// Elastic-axis position, fraction of the chord from the leading edge.
    pub elastic_axis: f64,
}

impl SectionProperties {
    /// Polar mass moment of inertia about the elastic axis I_θ = ∫ρ(η² + ζ²) dA.
    pub fn polar_inertia(&self) -> f64 {
        self.lag_inertia + self.flap_inertia
    }
}

/// Shear-centre position aft of the centroid for a thin section with homogeneous anisotropy,
/// paper Eq. (6): x_SC = [(1 − 4S₁₃/S₅₅)∫τ³x dx − ¾ (S₃₆ + S₄₅)/S₅₅ ∫τ⁴ dx] / ∫τ³ dx,
/// with the compliances S′ of the rotated material in beam axes (Voigt 1 = x, 2 = η, 3 = ζ).
pub fn shear_centre_offset(integrals: &SectionIntegrals, s: &nalgebra::Matrix6<f64>) -> f64 {
    let (s13, s55, s36, s45) = (s[(0, 2)], s[(4, 4)], s[(2, 5)], s[(3, 4)]);
    ((1.0 - 4.0 * s13 / s55) * integrals.tau3_x - 0.75 * (s36 + s45) / s55 * integrals.tau4) / integrals.tau3
}

/// Thin-section reduction of [Q]: the free faces of a thin section carry no τ_xζ, so γ_xζ is
/// eliminated, Q̃ᵢⱼ = Qᵢⱼ − Qᵢ₅Q₅ⱼ/Q₅₅ on (xx, xη). For in-plane fibre angles Q₁₅ = Q₅₆ = 0 and
/// nothing changes (docs/method/beam-model.md §3.2: λ = ηζ, γ_xζ = 0). Returns (Q̃₁₁, Q̃₁₆, Q̃₆₆).
pub fn thin_section_q(q: &nalgebra::Matrix3<f64>) -> (f64, f64, f64) {
    // q is ordered (xx, xζ, xη).
    let q55 = q[(1, 1)];
    let q11 = q[(0, 0)] - q[(0, 1)] * q[(1, 0)] / q55;
    let q16 = q[(0, 2)] - q[(0, 1)] * q[(1, 2)] / q55;
    let q66 = q[(2, 2)] - q[(2, 1)] * q[(1, 2)] / q55;
    (q11, q16, q66)
}

/// Section of a homogeneous anisotropic solid NACA 16 blade (docs/method/beam-model.md §3.4, thin-section
/// closed forms with λ = ηζ, Γ_η = −2ζ):
/// EA = Q̃₁₁A, K_eφ = Q̃₁₁θ′I_p, GJ = 4Q̃₆₆I_flap + θ′²Q̃₁₁∫(η²+ζ²)², K_e,lag = −Q̃₁₁∫η,
/// EI_flap = Q̃₁₁I_flap, EI_lag = Q̃₁₁I_lag, K_ft = 2Q̃₁₆I_flap, K_lag,twist = −Q̃₁₁θ′∫η(η²+ζ²).
///
/// `fibre_towards_le` is the fibre angle relative to the element axis, positive towards +η
/// (the leading edge): a fibre swept back by Λ relative to the axis has `fibre_towards_le = −Λ`.
/// `pretwist_rate` is θ′ [rad/m] along the axis. Returns `None` if the material is degenerate.
pub fn material_section(
    material: &Orthotropic,
    chord: f64,
    thickness_ratio: f64,
    fibre_towards_le: f64,
    fibre_out_of_plane: f64,
    pretwist_rate: f64,
) -> Option<SectionProperties> {
    let q = beam_q(material, fibre_towards_le, fibre_out_of_plane)?;
    let s = rotated_compliance(material, fibre_towards_le, fibre_out_of_plane)?;
    let (q11, q16, q66) = thin_section_q(&q);
    // First pass about the leading edge to find the centroid and the shear centre (Eq. 6).
    let about_le = naca16_integrals(chord, thickness_ratio, 0.0);
    let x_sc = about_le.centroid + shear_centre_offset(&about_le, &s);
    let g = naca16_integrals(chord, thickness_ratio, x_sc);
    let tp = pretwist_rate;
    let i_polar = g.i_lag + g.i_flap;
    let mut k = Matrix4::zeros();
    k[(EXT, EXT)] = q11 * g.area;
    k[(EXT, TWIST)] = q11 * tp * i_polar;
    k[(TWIST, TWIST)] = 4.0 * q66 * g.i_flap + tp * tp * q11 * g.polar_fourth;
    k[(EXT, LAG)] = -q11 * g.first_moment;
    k[(FLAP, FLAP)] = q11 * g.i_flap;
    k[(LAG, LAG)] = q11 * g.i_lag;
    k[(TWIST, FLAP)] = 2.0 * q16 * g.i_flap;
    k[(TWIST, LAG)] = -q11 * tp * g.polar_third;
    symmetrise_upper(&mut k);
    let rho = material.density;
    Some(SectionProperties {
        stiffness: k,
        mass_per_length: rho * g.area,
        mass_offset: x_sc - g.centroid,
        lag_inertia: rho * g.i_lag,
        flap_inertia: rho * g.i_flap,
        tension_radius_sq: i_polar / g.area,
        elastic_axis: x_sc / chord,
    })
}

/// Section properties given directly, as from another section tool or a published wing (Goland).
/// Stiffnesses refer to the elastic axis (shear centre); chordwise positions are fractions of the
/// chord from the leading edge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DirectSection {
    /// Mass per unit length m [kg/m].
    pub mass_per_length: f64,
    /// Polar mass moment of inertia per unit length about the elastic axis I_θ [kg·m].
    pub polar_inertia: f64,
    /// Flapwise mass moment ∫ρζ² dA [kg·m] (part of I_θ; the propeller moment needs it). Default 0.
    #[serde(default)]
    pub flap_inertia: f64,
    /// Elastic axis (shear centre) position, fraction of chord from the leading edge.
    pub elastic_axis: f64,
    /// Centre of mass position, fraction of chord from the leading edge.
    pub center_of_mass: f64,
    /// Axial stiffness EA [N]. Default: effectively inextensible (10⁶ · EI_flap / c²).
    #[serde(default)]
    pub ea: Option<f64>,
    /// Flapwise bending stiffness EI_flap [N·m²].
    pub ei_flap: f64,
    /// Chordwise (lag) bending stiffness EI_lag [N·m²]. Default: 100 · EI_flap.
    #[serde(default)]
    pub ei_lag: Option<f64>,
    /// Torsional stiffness GJ [N·m²].
    pub gj: f64,
    /// Flap-bending–twist coupling K_ft [N·m²] (docs/method/beam-model.md §3.4 sign). Default 0.
    #[serde(default)]
    pub k_flap_twist: f64,
    /// Extension–twist coupling K_eφ [N·m]. Default 0.
    #[serde(default)]
    pub k_ext_twist: f64,
    /// Squared radius of gyration k_A² of the tension-carrying area [m²] (trapeze effect). Default 0.
    #[serde(default)]
    pub tension_radius_sq: f64,
}

/// Section properties given directly (case file `section`), referred to the elastic axis.
pub fn direct_section(d: &DirectSection, chord: f64) -> SectionProperties {
    let mut k = Matrix4::zeros();
    k[(EXT, EXT)] = d.ea.unwrap_or(1e6 * d.ei_flap / (chord * chord));
    k[(EXT, TWIST)] = d.k_ext_twist;
    k[(TWIST, TWIST)] = d.gj;
    k[(FLAP, FLAP)] = d.ei_flap;
    k[(LAG, LAG)] = d.ei_lag.unwrap_or(100.0 * d.ei_flap);
    k[(TWIST, FLAP)] = d.k_flap_twist;
    symmetrise_upper(&mut k);
    SectionProperties {
        stiffness: k,
        mass_per_length: d.mass_per_length,
        mass_offset: (d.elastic_axis - d.center_of_mass) * chord,
        lag_inertia: d.polar_inertia - d.flap_inertia,
        flap_inertia: d.flap_inertia,
        tension_radius_sq: d.tension_radius_sq,
        elastic_axis: d.elastic_axis,
    }
}

fn symmetrise_upper(k: &mut Matrix4<f64>) {
    for i in 0..4 {
        for j in 0..i {
            let v = k[(i, j)] + k[(j, i)];
            k[(i, j)] = v;
            k[(j, i)] = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_thickness_table() {
        // docs/method/beam-model.md §2.1, NACA 16-006 half-thickness in % chord.
        let table = [(0.0125, 0.646), (0.05, 1.255), (0.1, 1.728), (0.3, 2.709), (0.5, 3.000), (0.8, 2.099), (1.0, 0.060)];
        for (x, y) in table {
            let got = 100.0 * naca16_half_thickness(x, 0.06);
            assert!((got - y).abs() < 6e-4, "x = {x}: {got} vs {y}");
        }
    }
}
