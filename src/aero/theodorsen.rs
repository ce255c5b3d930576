//! Theodorsen's function and the isolated incompressible flat-plate coefficients
//! (docs/method/cascade-theory.md §7, §9.1, §9.2).

use super::bessel::{j0, j1, y0, y1};
use super::coefficients::Coefficients;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Theodorsen's lift-deficiency function (docs/method/cascade-theory.md §9.1):
/// C(k) = H₁⁽²⁾(k) / (H₁⁽²⁾(k) + i H₀⁽²⁾(k)),  H_n⁽²⁾ = J_n − i Y_n,  k = ωb/W > 0.
/// Limits: C → 1 as k → 0 and C → ½ as k → ∞; for k ≤ 0 or non-finite k this returns
/// the k → 0⁺ limit 1 (callers validate k; nothing here panics or returns NaN).
pub fn theodorsen(k: f64) -> Complex64 {
    if k.is_nan() || k <= 0.0 || !k.is_finite() {
        return if k == f64::INFINITY { Complex64::new(0.5, 0.0) } else { Complex64::new(1.0, 0.0) };
    }
    if k < 1e-300 {
        return Complex64::new(1.0, 0.0);
    }
    let h1 = Complex64::new(j1(k), -y1(k));
    let h0 = Complex64::new(j0(k), -y0(k));
    let c = h1 / (h1 + Complex64::i() * h0);
    if c.re.is_finite() && c.im.is_finite() {
        c
    } else {
        Complex64::new(1.0, 0.0)
    }
}

/// Isolated incompressible flat plate, heave h and pitch δ about the leading edge, in the
/// convention of docs/method/cascade-theory.md §1 (closed forms of §7, from Theodorsen with h_T = −h,
/// α_T = −δ, a = −1), C = C(k):
///
/// L_h = πk² − 2πikC,  L_δ = −πC − (3π/2)ikC − (π/2)ik + (π/2)k²,
/// M_h = (π/2)k² − (π/2)ikC,  M_δ = −(π/4)C − (3π/8)ikC − (3π/8)ik + (9π/32)k².
pub fn isolated_incompressible(k: f64) -> Coefficients {
    let c = theodorsen(k);
    let i = Complex64::i();
    let k2 = Complex64::new(k * k, 0.0);
    Coefficients {
        l_h: PI * k2 - 2.0 * PI * i * k * c,
        l_delta: -PI * c - 1.5 * PI * i * k * c - 0.5 * PI * i * k + 0.5 * PI * k2,
        m_h: 0.5 * PI * k2 - 0.5 * PI * i * k * c,
        m_delta: -0.25 * PI * c - 0.375 * PI * i * k * c - 0.375 * PI * i * k + (9.0 * PI / 32.0) * k2,
    }
}
