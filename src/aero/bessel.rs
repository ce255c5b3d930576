//! Bessel functions J0, J1, Y0, Y1 of real argument (no external crates), used by the
//! Theodorsen function (docs/method/cascade-theory.md §9.1) and the Possio log multiplier F1 (§3.3).
//!
//! * x ≤ 12: ascending series (Abramowitz & Stegun 9.1.10, 9.1.11):
//!   J_n(x) = Σ_k (−x²/4)^k (x/2)^n / (k!(n+k)!),
//!   Y_0(x) = (2/π) ln(x/2) J_0(x) − (2/π) Σ_k ψ(k+1) (−x²/4)^k/(k!)²,
//!   Y_1(x) = (2/π) ln(x/2) J_1(x) − 2/(πx) − (1/π)(x/2) Σ_k [ψ(k+1)+ψ(k+2)] (−x²/4)^k/(k!(k+1)!).
//! * x > 12: Hankel asymptotic expansion (A&S 9.2.5–9.2.10) with P, Q summed to the smallest term.

use std::f64::consts::{FRAC_PI_4, PI};

const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;
const SERIES_LIMIT: f64 = 12.0;

/// J0(x) for real x (even function).
pub fn j0(x: f64) -> f64 {
    let x = x.abs();
    if x <= SERIES_LIMIT {
        series_j(0, x)
    } else {
        let (p, q) = hankel_pq(0.0, x);
        let chi = x - FRAC_PI_4;
        (2.0 / (PI * x)).sqrt() * (p * chi.cos() - q * chi.sin())
    }
}

/// J1(x) for real x (odd function).
pub fn j1(x: f64) -> f64 {
    let ax = x.abs();
    let v = if ax <= SERIES_LIMIT {
        series_j(1, ax)
    } else {
        let (p, q) = hankel_pq(1.0, ax);
        let chi = ax - 3.0 * FRAC_PI_4;
        (2.0 / (PI * ax)).sqrt() * (p * chi.cos() - q * chi.sin())
    };
    if x < 0.0 {
        -v
    } else {
        v
    }
}

/// Y0(x), x > 0.
pub fn y0(x: f64) -> f64 {
    if x <= SERIES_LIMIT {
        let t = -0.25 * x * x;
        let mut term = 1.0; // (−x²/4)^k/(k!)²
        let mut psi = -EULER_GAMMA; // ψ(k+1)
        let mut sum = psi * term;
        for k in 1..200 {
            let kf = k as f64;
            term *= t / (kf * kf);
            psi += 1.0 / kf;
            let add = psi * term;
            sum += add;
            if add.abs() < 1e-18 * sum.abs().max(1e-300) && k > 3 {
                break;
            }
        }
        (2.0 / PI) * ((0.5 * x).ln() * series_j(0, x) - sum)
    } else {
        let (p, q) = hankel_pq(0.0, x);
        let chi = x - FRAC_PI_4;
        (2.0 / (PI * x)).sqrt() * (p * chi.sin() + q * chi.cos())
    }
}

/// Y1(x), x > 0.
pub fn y1(x: f64) -> f64 {
    if x <= SERIES_LIMIT {
        let t = -0.25 * x * x;
        let mut term = 1.0; // (−x²/4)^k/(k!(k+1)!)
        let mut psi1 = -EULER_GAMMA; // ψ(k+1)
        let mut psi2 = 1.0 - EULER_GAMMA; // ψ(k+2)
        let mut sum = (psi1 + psi2) * term;
        for k in 1..200 {
            let kf = k as f64;
            term *= t / (kf * (kf + 1.0));
            psi1 += 1.0 / kf;
            psi2 += 1.0 / (kf + 1.0);
            let add = (psi1 + psi2) * term;
            sum += add;
            if add.abs() < 1e-18 * sum.abs().max(1e-300) && k > 3 {
                break;
            }
        }
        (2.0 / PI) * (0.5 * x).ln() * series_j(1, x) - 2.0 / (PI * x) - (0.5 * x / PI) * sum
    } else {
        let (p, q) = hankel_pq(1.0, x);
        let chi = x - 3.0 * FRAC_PI_4;
        (2.0 / (PI * x)).sqrt() * (p * chi.sin() + q * chi.cos())
    }
}

fn series_j(n: u32, x: f64) -> f64 {
    let t = -0.25 * x * x;
    let mut term = if n == 0 { 1.0 } else { 0.5 * x };
    let mut sum = term;
    for k in 1..200 {
        let kf = k as f64;
        term *= t / (kf * (kf + n as f64));
        sum += term;
        if term.abs() < 1e-18 * sum.abs().max(1e-300) && k > 3 {
            break;
        }
    }
    sum
}

/// Hankel's P(ν,x), Q(ν,x) (A&S 9.2.9, 9.2.10), summed until the terms stop decreasing.
fn hankel_pq(nu: f64, x: f64) -> (f64, f64) {
    let mu = 4.0 * nu * nu;
    let mut p = 1.0;
    let mut q = 0.0;
    let mut term = 1.0; // running product ∏ (μ − (2j−1)²)/(j (8x))
    let mut last = f64::INFINITY;
    for j in 1..60 {
        let jf = j as f64;
        let odd = 2.0 * jf - 1.0;
        term *= (mu - odd * odd) / (jf * 8.0 * x);
        if term.abs() >= last {
            break;
        }
        last = term.abs();
        // j odd -> Q, j even -> P, with alternating signs
        match j % 4 {
            1 => q += term,
            2 => p -= term,
            3 => q -= term,
            _ => p += term,
        }
        if term.abs() < 1e-17 {
            break;
        }
    }
    (p, q)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn known_values_and_wronskian() {
        assert!((j0(1.0) - 0.765_197_686_557_966_6).abs() < 1e-14);
        assert!((j1(1.0) - 0.440_050_585_744_933_5).abs() < 1e-14);
        assert!((y0(1.0) - 0.088_256_964_215_676_96).abs() < 1e-14);
        assert!((y1(1.0) + 0.781_212_821_300_288_7).abs() < 1e-14);
        assert!((j0(10.0) + 0.245_935_764_451_348_3).abs() < 1e-13);
        assert!((j1(10.0) - 0.043_472_746_168_861_44).abs() < 1e-13);
        for &x in &[0.01, 0.3, 2.0, 7.5, 11.9, 12.1, 20.0, 55.0] {
            let w = j1(x) * y0(x) - j0(x) * y1(x);
            assert!((w - 2.0 / (PI * x)).abs() < 1e-11 * (1.0 + 2.0 / (PI * x)), "x={x} w={w}");
        }
        // continuity across the series/asymptotic switch
        for f in [j0 as fn(f64) -> f64, j1, y0, y1] {
            assert!((f(SERIES_LIMIT) - f(SERIES_LIMIT + 1e-12)).abs() < 1e-10);
        }
    }
}
