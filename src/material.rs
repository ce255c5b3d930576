//! Orthotropic lamina → rotated 3-D stiffness → the beam's condensed 3×3 [Q]; and for laminates the
//! ply's plane-stress Q̄, the ABD matrix and its narrow-strip reduction.
//!
//! Paper Eq. (3)–(4); docs/method/beam-model.md §3.3; laminates: docs/method/laminates.md §2. Voigt order (11, 22, 33, 23, 13, 12) with engineering
//! shear strains. In beam axes the indices are 1 = x (span), 2 = η (chord, towards the leading
//! edge), 3 = ζ (normal), so Voigt 5 = xζ and 6 = xη, as in the paper's Eq. (3).

use crate::error::{require_positive, Error, Result};
use nalgebra::{Matrix2, Matrix3, Matrix6};
use serde::{Deserialize, Serialize};

/// One entry of the material list the page offers (README "Materials").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NamedMaterial {
    pub key: &'static str,
    pub name: &'static str,
    pub constants: Orthotropic,
    pub source: &'static str,
}

/// The materials of the page's list: the paper's graphite/epoxy, two other composites and two
/// metals, each with its source.
pub fn material_library() -> [NamedMaterial; 5] {
    [
        NamedMaterial {
            key: "graphite_epoxy",
            name: "graphite/epoxy (the paper)",
            constants: Orthotropic::graphite_epoxy(),
            source: "Yamane & Friedmann, AIAA 90-1160, Results",
        },
        NamedMaterial {
            key: "glass_epoxy",
            name: "E-glass/epoxy",
            constants: Orthotropic::glass_epoxy(),
            source: "Tsai & Hahn 1980, Table 1.7 (Scotchply 1002)",
        },
        NamedMaterial {
            key: "aramid_epoxy",
            name: "aramid/epoxy (Kevlar 49)",
            constants: Orthotropic::aramid_epoxy(),
            source: "Tsai & Hahn 1980, Table 1.7",
        },
        NamedMaterial { key: "aluminium", name: "aluminium 7075-T6", constants: Orthotropic::aluminium(), source: "MIL-HDBK-5J" },
        NamedMaterial { key: "titanium", name: "titanium Ti-6Al-4V", constants: Orthotropic::titanium(), source: "MIL-HDBK-5J" },
    ]
}

/// Engineering constants of a transversely isotropic (unidirectional) lamina, SI units.
/// 1 is the fibre direction; 2–3 is the plane of isotropy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Orthotropic {
    /// Density ρ [kg/m³].
    pub density: f64,
    /// Longitudinal modulus E_L [Pa].
    pub e_l: f64,
    /// Transverse modulus E_T [Pa].
    pub e_t: f64,
    /// In-plane shear modulus G_LT [Pa].
    pub g_lt: f64,
    /// Major Poisson ratio ν_LT.
    pub nu_lt: f64,
    /// Transverse Poisson ratio ν_TT (G_TT = E_T / 2(1 + ν_TT)).
    pub nu_tt: f64,
}

impl Orthotropic {
    /// The paper's high-strength graphite/epoxy (Results section):
    /// ρ = 1600 kg/m³, E_L = 140 GPa, E_T = 14 GPa, G_LT = 6.6 GPa, ν_LT = ν_TT = 0.21.
    pub fn graphite_epoxy() -> Self {
        Orthotropic { density: 1600.0, e_l: 140e9, e_t: 14e9, g_lt: 6.6e9, nu_lt: 0.21, nu_tt: 0.21 }
    }

    /// E-glass/epoxy (Scotchply 1002; Tsai & Hahn 1980, Table 1.7): ρ = 1800 kg/m³,
    /// E_L = 38.6 GPa, E_T = 8.27 GPa, G_LT = 4.14 GPa, ν_LT = 0.26; ν_TT is not tabulated and is
    /// taken equal to ν_LT, as the paper does for its graphite/epoxy.
    pub fn glass_epoxy() -> Self {
        Orthotropic { density: 1800.0, e_l: 38.6e9, e_t: 8.27e9, g_lt: 4.14e9, nu_lt: 0.26, nu_tt: 0.26 }
    }

    /// Aramid/epoxy (Kevlar 49/epoxy; Tsai & Hahn 1980, Table 1.7): ρ = 1460 kg/m³,
    /// E_L = 76 GPa, E_T = 5.5 GPa, G_LT = 2.3 GPa, ν_LT = 0.34 (ν_TT = ν_LT as above).
    pub fn aramid_epoxy() -> Self {
        Orthotropic { density: 1460.0, e_l: 76e9, e_t: 5.5e9, g_lt: 2.3e9, nu_lt: 0.34, nu_tt: 0.34 }
    }

    /// Aluminium alloy 7075-T6 (MIL-HDBK-5J): ρ = 2810 kg/m³, E = 71.7 GPa, ν = 0.33.
    pub fn aluminium() -> Self {
        Orthotropic::isotropic(2810.0, 71.7e9, 0.33)
    }

    /// Titanium alloy Ti-6Al-4V, annealed (MIL-HDBK-5J): ρ = 4430 kg/m³, E = 113.8 GPa, ν = 0.342.
    pub fn titanium() -> Self {
        Orthotropic::isotropic(4430.0, 113.8e9, 0.342)
    }

    /// An isotropic material as a degenerate lamina.
    pub fn isotropic(density: f64, e: f64, nu: f64) -> Self {
        Orthotropic { density, e_l: e, e_t: e, g_lt: e / (2.0 * (1.0 + nu)), nu_lt: nu, nu_tt: nu }
    }

    /// Reject constants that give no positive-definite compliance, or lie outside the range of
    /// structural materials ([`DENSITY_RANGE`], [`MODULUS_RANGE`]: a lamina of 1 kg/m³ makes
    /// every natural frequency, and with it every reduced frequency, tens of times too high, and
    /// its p-k roots do not converge). Field names as in the case file.
    pub fn validate(&self, prefix: &str) -> Result<()> {
        require_positive(&format!("{prefix}.density"), self.density)?;
        // The moduli in the unit the design form takes them in (GPa) as well as the file's (Pa).
        for (name, e) in [("e_l", self.e_l), ("e_t", self.e_t), ("g_lt", self.g_lt)] {
            if !(e.is_finite() && e > 0.0) {
                return Err(Error::input(format!("{prefix}.{name}"), format!("must be a positive modulus, got {e} Pa = {} GPa", e / 1e9)));
            }
        }
        let (lo, hi) = DENSITY_RANGE;
        if !(lo..=hi).contains(&self.density) {
            return Err(Error::input(
                format!("{prefix}.density"),
                format!("must lie in {lo} … {hi} kg/m³ (structural materials), got {} kg/m³", self.density),
            ));
        }
        let (lo, hi) = MODULUS_RANGE;
        for (name, e) in [("e_l", self.e_l), ("e_t", self.e_t), ("g_lt", self.g_lt)] {
            if !(lo..=hi).contains(&e) {
                return Err(Error::input(
                    format!("{prefix}.{name}"),
                    format!("must lie in {} … {} GPa (structural materials), got {} Pa = {} GPa", lo / 1e9, hi / 1e9, e, e / 1e9),
                ));
            }
        }
        for (name, nu) in [("nu_lt", self.nu_lt), ("nu_tt", self.nu_tt)] {
            if !nu.is_finite() {
                return Err(Error::input(format!("{prefix}.{name}"), format!("must be finite, got {nu}")));
            }
        }
        if !(self.nu_tt > -1.0 && self.nu_tt < 1.0) {
            return Err(Error::input(format!("{prefix}.nu_tt"), "must lie in (-1, 1)"));
        }
        // Positive definiteness of the compliance: 1 - ν_TT² - 2ν_LT²(E_T/E_L)(1+ν_TT) > 0 etc.
        if compliance(self).cholesky().is_none() {
            return Err(Error::input(
                format!("{prefix}.nu_lt"),
                "the Poisson ratios and moduli give a compliance that is not positive definite",
            ));
        }
        Ok(())
    }

    /// G_TT = E_T / 2(1 + ν_TT).
    pub fn g_tt(&self) -> f64 {
        self.e_t / (2.0 * (1.0 + self.nu_tt))
    }
}

/// Densities [kg/m³] a lamina may have: from balsa-like cores to tungsten alloys.
pub const DENSITY_RANGE: (f64, f64) = (100.0, 25_000.0);
/// Moduli E_L, E_T, G_LT [Pa] a lamina may have: 0.1 GPa (soft polymers) to 1 500 GPa (above diamond).
pub const MODULUS_RANGE: (f64, f64) = (1e8, 1.5e12);

/// Compliance S in material axes (docs/method/beam-model.md §3.3):
/// S₁₁ = 1/E_L, S₂₂ = S₃₃ = 1/E_T, S₁₂ = S₁₃ = −ν_LT/E_L, S₂₃ = −ν_TT/E_T, S₄₄ = 1/G_TT, S₅₅ = S₆₆ = 1/G_LT.
pub fn compliance(m: &Orthotropic) -> Matrix6<f64> {
    let mut s = Matrix6::zeros();
    s[(0, 0)] = 1.0 / m.e_l;
    s[(1, 1)] = 1.0 / m.e_t;
    s[(2, 2)] = 1.0 / m.e_t;
    let s12 = -m.nu_lt / m.e_l;
    let s23 = -m.nu_tt / m.e_t;
    s[(0, 1)] = s12;
    s[(1, 0)] = s12;
    s[(0, 2)] = s12;
    s[(2, 0)] = s12;
    s[(1, 2)] = s23;
    s[(2, 1)] = s23;
    s[(3, 3)] = 1.0 / m.g_tt();
    s[(4, 4)] = 1.0 / m.g_lt;
    s[(5, 5)] = 1.0 / m.g_lt;
    s
}

/// Stiffness C = S⁻¹ in material axes. `None` only for a singular compliance (rejected by `validate`).
pub fn stiffness(m: &Orthotropic) -> Option<Matrix6<f64>> {
    compliance(m).try_inverse()
}

/// Direction cosines a (rows: beam axes x, η, ζ expressed in material axes 1, 2, 3) for a fibre
/// rotated in the blade plane by `in_plane` towards +η (about ζ), then out of plane by
/// `out_of_plane` (about η): a = R_η(δ) · R_ζ(Λ) (docs/method/beam-model.md §3.3).
pub fn fibre_direction_cosines(in_plane: f64, out_of_plane: f64) -> Matrix3<f64> {
    let (s, c) = in_plane.sin_cos();
    let r_zeta = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    let (sd, cd) = out_of_plane.sin_cos();
    let r_eta = Matrix3::new(cd, 0.0, -sd, 0.0, 1.0, 0.0, sd, 0.0, cd);
    r_eta * r_zeta
}

/// Bond stress-transformation matrix M (6×6) for direction cosines `a`, so that C′ = M C Mᵀ
/// (docs/method/beam-model.md §3.3, the 6×6 matrix printed there).
pub fn bond_rotation(a: &Matrix3<f64>) -> Matrix6<f64> {
    let a = |i: usize, j: usize| a[(i - 1, j - 1)];
    let mut m = Matrix6::zeros();
    // Rows for normal stresses 11, 22, 33.
    for (r, i) in [(0usize, 1usize), (1, 2), (2, 3)] {
        m[(r, 0)] = a(i, 1) * a(i, 1);
        m[(r, 1)] = a(i, 2) * a(i, 2);
        m[(r, 2)] = a(i, 3) * a(i, 3);
        m[(r, 3)] = 2.0 * a(i, 2) * a(i, 3);
        m[(r, 4)] = 2.0 * a(i, 3) * a(i, 1);
        m[(r, 5)] = 2.0 * a(i, 1) * a(i, 2);
    }
    // Rows for shear stresses 23, 13, 12 (pairs (i, j)).
    for (r, i, j) in [(3usize, 2usize, 3usize), (4, 3, 1), (5, 1, 2)] {
        m[(r, 0)] = a(i, 1) * a(j, 1);
        m[(r, 1)] = a(i, 2) * a(j, 2);
        m[(r, 2)] = a(i, 3) * a(j, 3);
        m[(r, 3)] = a(i, 2) * a(j, 3) + a(i, 3) * a(j, 2);
        m[(r, 4)] = a(i, 1) * a(j, 3) + a(i, 3) * a(j, 1);
        m[(r, 5)] = a(i, 1) * a(j, 2) + a(i, 2) * a(j, 1);
    }
    m
}

/// Stiffness in beam axes, C′ = M C Mᵀ.
pub fn rotated_stiffness(m: &Orthotropic, a: &Matrix3<f64>) -> Option<Matrix6<f64>> {
    let bond = bond_rotation(a);
    stiffness(m).map(|c| bond * c * bond.transpose())
}

/// The condensed beam stiffness [Q] of paper Eq. (3) under σ_ηη = σ_ζζ = τ_ηζ = 0 (Eq. 4):
/// [Q] = (S′_AA)⁻¹ with A = Voigt {1, 5, 6} = {xx, xζ, xη}, S′ = C′⁻¹ (docs/method/beam-model.md §3.3).
/// Returned in the paper's order: rows/columns (xx, xζ, xη), i.e. entries Q11 Q15 Q16 / Q55 Q56 / Q66.
pub fn condensed_q(c_rotated: &Matrix6<f64>) -> Option<Matrix3<f64>> {
    let s = c_rotated.try_inverse()?;
    let idx = [0usize, 4, 5];
    let s_aa = Matrix3::from_fn(|i, j| s[(idx[i], idx[j])]);
    s_aa.try_inverse()
}

/// The beam's [Q] for a lamina whose fibre is rotated `in_plane` towards +η and `out_of_plane`
/// about η, relative to the beam axis.
pub fn beam_q(m: &Orthotropic, in_plane: f64, out_of_plane: f64) -> Option<Matrix3<f64>> {
    let a = fibre_direction_cosines(in_plane, out_of_plane);
    rotated_stiffness(m, &a).and_then(|c| condensed_q(&c))
}

/// The rotated compliance S′ = C′⁻¹ (needed by the shear-centre formula, paper Eq. 6).
pub fn rotated_compliance(m: &Orthotropic, in_plane: f64, out_of_plane: f64) -> Option<Matrix6<f64>> {
    let a = fibre_direction_cosines(in_plane, out_of_plane);
    rotated_stiffness(m, &a).and_then(|c| c.try_inverse())
}

/// Plane-stress stiffness Q̄ of one ply in plate axes (x along the beam, y = η, Voigt order xx, yy,
/// xy) for a fibre turned `fibre_towards_le` [rad] in the section plane towards +η
/// (docs/method/laminates.md §2.1): σ_ζζ = τ_ηζ = τ_xζ = 0 through the ply, so
/// Q̄ = (S′_PP)⁻¹ with P = Voigt {1, 2, 6} = {xx, ηη, xη} of the rotated compliance S′. For a
/// transversely isotropic lamina this is the textbook Q̄(θ) (Q₁₁ = E_L/Δ, Q₁₂ = ν_LT E_T/Δ,
/// Q₂₂ = E_T/Δ, Q₆₆ = G_LT, Δ = 1 − ν_LT²E_T/E_L, rotated), with the angle sign of §3.3 of
/// docs/method/beam-model.md: Q̄₁₆ > 0 for a fibre turned towards the leading edge.
pub fn ply_stiffness(m: &Orthotropic, fibre_towards_le: f64) -> Option<Matrix3<f64>> {
    let s = rotated_compliance(m, fibre_towards_le, 0.0)?;
    let idx = [0usize, 1, 5];
    Matrix3::from_fn(|i, j| s[(idx[i], idx[j])]).try_inverse()
}

/// The laminate stiffness per unit width [A B; B D] on (ε⁰_x, ε⁰_y, γ⁰_xy, κ_x, κ_y, κ_xy) of
/// classical lamination theory (docs/method/laminates.md §2.2):
/// A = Σ Q̄ₖ(zₖ − zₖ₋₁), B = ½ Σ Q̄ₖ(zₖ² − zₖ₋₁²), D = ⅓ Σ Q̄ₖ(zₖ³ − zₖ₋₁³).
/// `plies` are (Q̄ₖ, thickness of ply k) listed from z = −h/2 upwards, h their total.
pub fn abd(plies: &[(Matrix3<f64>, f64)]) -> Matrix6<f64> {
    let h: f64 = plies.iter().map(|p| p.1).sum();
    let mut k = Matrix6::zeros();
    let mut z0 = -0.5 * h;
    for (q, t) in plies {
        let z1 = z0 + t;
        let (a, b, d) = (z1 - z0, 0.5 * (z1 * z1 - z0 * z0), (z1.powi(3) - z0.powi(3)) / 3.0);
        for i in 0..3 {
            for j in 0..3 {
                k[(i, j)] += q[(i, j)] * a;
                k[(i, j + 3)] += q[(i, j)] * b;
                k[(i + 3, j)] += q[(i, j)] * b;
                k[(i + 3, j + 3)] += q[(i, j)] * d;
            }
        }
        z0 = z1;
    }
    k
}

/// The narrow-strip beam stiffness per unit width on (ε⁰_x, κ_x, κ_xy), with the strip free to
/// strain chordwise (N_y = M_y = 0) and its mid-surface held against in-plane shear (γ⁰_xy = 0,
/// the Euler–Bernoulli beam's: N_xy is a reaction). From the ABD matrix with γ⁰_xy removed,
/// ε⁰_y and κ_y condensed: K̃ = K_rr − K_rf K_ff⁻¹ K_fr, r = (ε⁰_x, κ_x, κ_xy), f = (ε⁰_y, κ_y)
/// (docs/method/laminates.md §2.3). For one homogeneous ply of thickness h it is h·Q̃₁₁,
/// (h³/12)(Q̃₁₁, Q̃₁₆, Q̃₆₆): the condensed [Q] of paper Eq. 4 with the thin-section reduction.
pub fn narrow_strip_stiffness(abd: &Matrix6<f64>) -> Option<Matrix3<f64>> {
    let (kept, free) = ([0usize, 3, 5], [1usize, 4]);
    let k_ff = Matrix2::from_fn(|i, j| abd[(free[i], free[j])]).try_inverse()?;
    let k_fr = nalgebra::Matrix2x3::from_fn(|i, j| abd[(free[i], kept[j])]);
    let k_rr = Matrix3::from_fn(|i, j| abd[(kept[i], kept[j])]);
    Some(k_rr - k_fr.transpose() * k_ff * k_fr)
}

/// The narrow-strip stiffness with the mid-surface free to shear as well (N_y = N_xy = M_y = 0):
/// invert the ABD matrix, keep the (N_x, M_x, M_xy) block of the compliance, invert it back
/// (docs/method/laminates.md §2.3). It differs from [`narrow_strip_stiffness`] only through A₁₆,
/// A₂₆ and the B matrix (unbalanced or unsymmetric layups); the beam takes the restrained one.
pub fn narrow_strip_stiffness_free_shear(abd: &Matrix6<f64>) -> Option<Matrix3<f64>> {
    let c = abd.try_inverse()?;
    let idx = [0usize, 3, 5];
    Matrix3::from_fn(|i, j| c[(idx[i], idx[j])]).try_inverse()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_angle_is_diagonal() {
        let q = beam_q(&Orthotropic::graphite_epoxy(), 0.0, 0.0).unwrap();
        assert!((q[(0, 0)] / 140e9 - 1.0).abs() < 1e-12);
        assert!((q[(1, 1)] / 6.6e9 - 1.0).abs() < 1e-12);
        assert!((q[(2, 2)] / 6.6e9 - 1.0).abs() < 1e-12);
        assert!(q[(0, 2)].abs() < 1e-3 && q[(0, 1)].abs() < 1e-3);
    }
}
