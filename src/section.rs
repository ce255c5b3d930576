//! Cross-sections: the NACA 16 and flat-plate thickness forms, thin-section integrals, the shear
//! centre and the section stiffness of a homogeneous anisotropic section or of a laminate; or
//! properties given directly.
//!
//! Paper Eq. (5)–(6); docs/method/beam-model.md §2 (NACA 16, section integrals), §3.4 (section stiffness);
//! docs/method/laminates.md §3 (laminated sections).
//! Section axes: η along the chord, positive towards the leading edge; ζ normal to the chord.
//! All properties refer to the elastic axis (shear centre).

use crate::material::{abd, beam_q, narrow_strip_stiffness, ply_stiffness, rotated_compliance, Orthotropic};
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

/// The thickness forms of the structural section (case file `blade.airfoil`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Airfoil {
    /// NACA 16 series (docs/method/beam-model.md §2.1).
    #[default]
    Naca16,
    /// A flat plate of constant thickness t·c (a rectangular strip; docs/method/laminates.md §3).
    Rectangular,
}

impl Airfoil {
    /// The thickness forms by their case-file names.
    pub const ALL: [(&'static str, Airfoil); 2] = [("naca16", Airfoil::Naca16), ("rectangular", Airfoil::Rectangular)];

    /// The thickness form named `key` in a case file (`"naca16"`, `"rectangular"`).
    pub fn from_key(key: &str) -> Option<Airfoil> {
        Airfoil::ALL.iter().find(|(k, _)| *k == key).map(|(_, a)| *a)
    }

    /// Half-thickness τ/c at x = x/c for thickness ratio t.
    pub fn half_thickness(self, x: f64, t: f64) -> f64 {
        match self {
            Airfoil::Naca16 => naca16_half_thickness(x, t),
            Airfoil::Rectangular => 0.5 * t,
        }
    }
}

/// Chordwise quadrature points (x [m] aft of the leading edge, weight dx [m], half-thickness τ [m])
/// that integrate the section's integrands exactly: for NACA 16, Gauss–Legendre in u = √(x/c),
/// which makes each branch of the form a polynomial (24 points per branch); for the flat plate,
/// 4 Gauss–Legendre points in x (the integrands are polynomials of degree ≤ 4 in x).
pub fn chord_points(airfoil: Airfoil, chord: f64, t: f64) -> Vec<(f64, f64, f64)> {
    match airfoil {
        Airfoil::Naca16 => {
            let rule = gauss_legendre_cached(24);
            let u_split = 0.5f64.sqrt();
            let mut pts = Vec::with_capacity(48);
            for (lo, hi) in [(0.0, u_split), (u_split, 1.0)] {
                for &(s, w) in rule.iter() {
                    let u = lo + (hi - lo) * s;
                    let x = u * u;
                    let dx = 2.0 * u * (hi - lo) * w * chord;
                    pts.push((x * chord, dx, naca16_half_thickness(x, t) * chord));
                }
            }
            pts
        }
        Airfoil::Rectangular => gauss_legendre_cached(4).iter().map(|&(s, w)| (s * chord, w * chord, 0.5 * t * chord)).collect(),
    }
}

/// Section integrals by Gauss–Legendre quadrature in u = √(x/c), which makes the NACA 16 form a
/// polynomial on each branch so that 24 points per branch integrate it exactly.
pub fn naca16_integrals(chord: f64, t: f64, x_ref: f64) -> SectionIntegrals {
    section_integrals(Airfoil::Naca16, chord, t, x_ref)
}

/// Section integrals of the thickness form `airfoil` ([`chord_points`]), η from `x_ref`.
pub fn section_integrals(airfoil: Airfoil, chord: f64, t: f64, x_ref: f64) -> SectionIntegrals {
    let pts = chord_points(airfoil, chord, t);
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
    material_section_on(Airfoil::Naca16, material, chord, thickness_ratio, fibre_towards_le, fibre_out_of_plane, pretwist_rate)
}

/// [`material_section`] on the thickness form `airfoil`.
pub fn material_section_on(
    airfoil: Airfoil,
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
    let about_le = section_integrals(airfoil, chord, thickness_ratio, 0.0);
    let x_sc = about_le.centroid + shear_centre_offset(&about_le, &s);
    let g = section_integrals(airfoil, chord, thickness_ratio, x_sc);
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

/// One ply of a laminated section: its lamina, its fibre angle [rad] relative to the element axis,
/// positive towards +η (the leading edge, as [`material_section`]'s `fibre_towards_le`), and its
/// share of the local thickness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionPly {
    pub material: Orthotropic,
    pub fibre_towards_le: f64,
    pub fraction: f64,
}

/// Section of a laminated solid blade (docs/method/laminates.md §3): the plies fill the local
/// thickness 2τ(x) in the listed order from ζ = −τ to ζ = +τ, each its `fraction` of it (the
/// fractions are normalised by their sum). At every chordwise position the narrow-strip stiffness
/// of classical lamination theory ([`narrow_strip_stiffness`]) gives, per unit chord, K̃ on
/// (ε⁰, κ_x, κ_xy) = (e − ηκ_ζ + η²θ′φ′, −κ_η, −2φ′), scaling as h, h², h³ for h = 2τ; the ζ²θ′φ′
/// part of the axial strain (outside the plate's kinematics) takes each ply's own condensed Q̃
/// (∫Q̃₁₁ζ², ∫Q̃₁₁ζ³, ∫Q̃₁₆ζ³, ∫Q̃₁₁ζ⁴). Integrated over the chord about the shear centre, with
/// Hₙ[m] = ∫hⁿηᵐ dx:
///
/// EA = K̃₁₁H₁[0], K_e,lag = −K̃₁₁H₁[1], EI_lag = K̃₁₁H₁[2], K_e,flap = −K̃₁₂H₂[0],
/// K_flap,lag = K̃₁₂H₂[1], EI_flap = K̃₂₂H₃[0], K_ft = 2K̃₂₃H₃[0] − θ′K̃₁₂H₂[2] − θ′E₁₁H₄,
/// K_eφ = θ′(K̃₁₁H₁[2] + D₁₁H₃[0]) − 2K̃₁₃H₂[0], K_φ,lag = −θ′(K̃₁₁H₁[3] + D₁₁H₃[1]) + 2K̃₁₃H₂[1],
/// GJ = 4K̃₃₃H₃[0] + θ′²(K̃₁₁H₁[4] + 2D₁₁H₃[2] + F₁₁H₅) − 4θ′(K̃₁₃H₂[2] + E₁₆H₄),
///
/// (K̃ of the unit-thickness laminate; D₁₁ = ∫Q̃₁₁ẑ², E = ∫Q̃ẑ³, F₁₁ = ∫Q̃₁₁ẑ⁴ over ẑ ∈ [−½, ½]). For a
/// single material these are the closed forms of [`material_section`]. The shear centre is paper
/// Eq. (6) with the plies' S₁₃/S₅₅ and (S₃₆ + S₄₅)/S₅₅ averaged with the ζ² weight; mass and
/// inertias are the plies' ρ weighted with 1 (m, ∫ρη²) and ζ² (∫ρζ²). `None` for a degenerate ply
/// or laminate.
pub fn laminate_section(
    airfoil: Airfoil,
    plies: &[SectionPly],
    chord: f64,
    thickness_ratio: f64,
    pretwist_rate: f64,
) -> Option<SectionProperties> {
    let total: f64 = plies.iter().map(|p| p.fraction).sum();
    if plies.is_empty() || total.is_nan() || total <= 0.0 {
        return None;
    }
    // Through the unit thickness ẑ ∈ [−½, ½].
    let mut layers = Vec::with_capacity(plies.len());
    let (mut d11, mut e11, mut e16, mut f11) = (0.0, 0.0, 0.0, 0.0);
    let (mut density, mut density_z2, mut s13_s55, mut s3645_s55) = (0.0, 0.0, 0.0, 0.0);
    let mut z0 = -0.5;
    for p in plies {
        let t = p.fraction / total;
        let z1 = z0 + t;
        let q = ply_stiffness(&p.material, p.fibre_towards_le)?;
        let s = rotated_compliance(&p.material, p.fibre_towards_le, 0.0)?;
        // The ply's own Q̃ under σ_ηη = 0 (paper Eq. 4 with the thin-section reduction).
        let q11 = q[(0, 0)] - q[(0, 1)] * q[(1, 0)] / q[(1, 1)];
        let q16 = q[(0, 2)] - q[(0, 1)] * q[(1, 2)] / q[(1, 1)];
        let (m2, m3, m4) = ((z1.powi(3) - z0.powi(3)) / 3.0, (z1.powi(4) - z0.powi(4)) / 4.0, (z1.powi(5) - z0.powi(5)) / 5.0);
        d11 += q11 * m2;
        e11 += q11 * m3;
        e16 += q16 * m3;
        f11 += q11 * m4;
        density += p.material.density * t;
        // ζ² weight, normalised: ∫ẑ² = 1/12.
        let w = 12.0 * m2;
        density_z2 += p.material.density * w;
        s13_s55 += w * s[(0, 2)] / s[(4, 4)];
        s3645_s55 += w * (s[(2, 5)] + s[(3, 4)]) / s[(4, 4)];
        layers.push((q, t));
        z0 = z1;
    }
    let k = narrow_strip_stiffness(&abd(&layers))?;
    let about_le = section_integrals(airfoil, chord, thickness_ratio, 0.0);
    let x_sc = about_le.centroid + ((1.0 - 4.0 * s13_s55) * about_le.tau3_x - 0.75 * s3645_s55 * about_le.tau4) / about_le.tau3;
    // Hₙ[m] = ∫hⁿηᵐ dx about the shear centre.
    let (mut h1, mut h2, mut h3, mut h4, mut h5) = ([0.0; 5], [0.0; 3], [0.0; 3], 0.0, 0.0);
    for (x, dx, tau) in chord_points(airfoil, chord, thickness_ratio) {
        let (h, eta) = (2.0 * tau, x_sc - x);
        for (m, v) in h1.iter_mut().enumerate() {
            *v += h * eta.powi(m as i32) * dx;
        }
        for m in 0..3 {
            h2[m] += h * h * eta.powi(m as i32) * dx;
            h3[m] += h.powi(3) * eta.powi(m as i32) * dx;
        }
        h4 += h.powi(4) * dx;
        h5 += h.powi(5) * dx;
    }
    let tp = pretwist_rate;
    let (k11, k12, k13, k22, k23, k33) = (k[(0, 0)], k[(0, 1)], k[(0, 2)], k[(1, 1)], k[(1, 2)], k[(2, 2)]);
    let mut st = Matrix4::zeros();
    st[(EXT, EXT)] = k11 * h1[0];
    st[(EXT, TWIST)] = tp * (k11 * h1[2] + d11 * h3[0]) - 2.0 * k13 * h2[0];
    st[(EXT, FLAP)] = -k12 * h2[0];
    st[(EXT, LAG)] = -k11 * h1[1];
    st[(TWIST, TWIST)] = 4.0 * k33 * h3[0] + tp * tp * (k11 * h1[4] + 2.0 * d11 * h3[2] + f11 * h5) - 4.0 * tp * (k13 * h2[2] + e16 * h4);
    st[(TWIST, FLAP)] = 2.0 * k23 * h3[0] - tp * (k12 * h2[2] + e11 * h4);
    st[(TWIST, LAG)] = -tp * (k11 * h1[3] + d11 * h3[1]) + 2.0 * k13 * h2[1];
    st[(FLAP, FLAP)] = k22 * h3[0];
    st[(FLAP, LAG)] = k12 * h2[1];
    st[(LAG, LAG)] = k11 * h1[2];
    symmetrise_upper(&mut st);
    Some(SectionProperties {
        stiffness: st,
        mass_per_length: density * h1[0],
        mass_offset: x_sc - about_le.centroid,
        lag_inertia: density * h1[2],
        flap_inertia: density_z2 * h3[0] / 12.0,
        tension_radius_sq: (k11 * h1[2] + d11 * h3[0]) / (k11 * h1[0]),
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
