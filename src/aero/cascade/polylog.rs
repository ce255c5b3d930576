//! Polylogarithms Li_p(z), p = 0…P, at z = e^μ with Re μ < 0, used to sum the asymptotic
//! (Kummer) part of the cascade mode series in closed form (docs/method/cascade-theory.md §3.3, §4
//! "cost of the r-sum"): Σ_{n≥1} zⁿ/nᵖ = Li_p(z).
//!
//! * |μ| < 3.8 (after reducing Im μ to (−π, π]): the expansion about z = 1
//!   Li_p(e^μ) = Σ_{k=0, k≠p−1} ζ(p−k) μᵏ/k! + μ^{p−1}/(p−1)! [H_{p−1} − ln(−μ)],
//!   with ζ(0) = −½, ζ(−2m) = 0 and ζ(1−2j) = (−1)ʲ 2(2j−1)! ζ(2j)/(2π)^{2j};
//!   Li_0(z) = z/(1 − z) = −e^μ/expm1(μ).
//! * otherwise (|z| < 0.12) the defining series.

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas' subscripts

use num_complex::Complex64;
use std::f64::consts::PI;

/// Largest order supported.
pub const MAX_ORDER: usize = 10;

// ζ(2)…ζ(10)
const ZETA_POS: [f64; 9] = [
    1.644_934_066_848_226_4,
    1.202_056_903_159_594_3,
    1.082_323_233_711_138_2,
    1.036_927_755_143_37,
    1.017_343_061_984_449,
    1.008_349_277_381_922_8,
    1.004_077_356_197_944_3,
    1.002_008_392_826_082_2,
    1.000_994_575_127_818_1,
];

const fn zeta_even(j: usize) -> f64 {
    // ζ(2j), j ≥ 1
    if 2 * j <= 10 {
        return ZETA_POS[2 * j - 2];
    }
    let mut s = 1.0;
    let mut m = 2;
    while m < 12 {
        let r = 1.0 / (m * m) as f64;
        let mut t = 1.0;
        let mut k = 0;
        while k < j {
            t *= r;
            k += 1;
        }
        s += t;
        m += 1;
    }
    s
}

/// Coefficients (−1)ʲ 2ζ(2j)(2j−1)!/(2j+p−1)! of the tail series, j = 1..J, p = 1..=MAX_ORDER
/// (a compile-time constant table).
pub struct PolylogTable {
    c: &'static [[f64; MAX_ORDER + 1]; TAIL_TERMS],
}

const fn build_table() -> [[f64; MAX_ORDER + 1]; TAIL_TERMS] {
    let mut c = [[0.0; MAX_ORDER + 1]; TAIL_TERMS];
    let mut j = 1;
    while j <= TAIL_TERMS {
        let base = if j % 2 == 0 { 2.0 } else { -2.0 } * zeta_even(j);
        let mut ratio = 1.0;
        let mut p = 1;
        while p <= MAX_ORDER {
            ratio /= (2 * j + p - 1) as f64;
            c[j - 1][p] = base * ratio;
            p += 1;
        }
        j += 1;
    }
    c
}

static TABLE: [[f64; MAX_ORDER + 1]; TAIL_TERMS] = build_table();

impl PolylogTable {
    pub fn new() -> Self {
        PolylogTable { c: &TABLE }
    }
}

impl Default for PolylogTable {
    fn default() -> Self {
        Self::new()
    }
}

const TAIL_TERMS: usize = 80;

/// Fill `out[p]` with Li_p(z) for p = 0..out.len()−1 (≤ MAX_ORDER + 1 entries), z = e^μ (both
/// passed: the caller has them). Requires Re μ < 0.
pub fn polylogs(table: &PolylogTable, mu: Complex64, z: Complex64, out: &mut [Complex64]) {
    let np = out.len();
    debug_assert!(np <= MAX_ORDER + 1);
    let two_pi = 2.0 * PI;
    let m = (mu.im / two_pi).round();
    let mu = Complex64::new(mu.re, mu.im - two_pi * m);
    if mu.norm_sqr() < 3.8 * 3.8 {
        // Li_0
        // e^μ − 1 without cancellation: Taylor series for small |μ|, z − 1 otherwise
        let expm1 = if mu.norm_sqr() < 0.25 {
            let mut t = mu;
            let mut s = mu;
            for k in 2..16 {
                t = t * mu / k as f64;
                s += t;
            }
            s
        } else {
            z - 1.0
        };
        out[0] = -z / expm1;
        if np == 1 {
            return;
        }
        let ln_neg = (-mu).ln();
        // powers μ^k/k!, k = 0..np
        let mut pw = [Complex64::new(0.0, 0.0); MAX_ORDER + 2];
        pw[0] = Complex64::new(1.0, 0.0);
        for k in 1..=np {
            pw[k] = pw[k - 1] * mu / k as f64;
        }
        // Tail series S_p = Σ_{j≥1} (−1)^j 2ζ(2j) (2j−1)!/(2j+p−1)! (μ/2π)^{2j}, times μ^{p−1}
        let w = (mu / two_pi) * (mu / two_pi);
        let wn = w.norm();
        let mut wj = Complex64::new(1.0, 0.0);
        let mut mag = 1.0;
        let mut tails = [Complex64::new(0.0, 0.0); MAX_ORDER + 1];
        for row in table.c.iter() {
            wj *= w;
            mag *= wn;
            for p in 1..np {
                tails[p] += row[p] * wj;
            }
            if mag < 1e-16 {
                break;
            }
        }
        let mut harmonic = 0.0;
        let mut mu_pm1 = Complex64::new(1.0, 0.0); // μ^{p−1}
        for p in 1..np {
            if p >= 2 {
                harmonic += 1.0 / (p - 1) as f64;
                mu_pm1 *= mu;
            }
            let mut s = Complex64::new(0.0, 0.0);
            for k in 0..p.saturating_sub(1) {
                s += ZETA_POS[p - k - 2] * pw[k];
            }
            s += pw[p - 1] * (harmonic - ln_neg);
            s -= 0.5 * pw[p];
            s += mu_pm1 * tails[p];
            out[p] = s;
        }
    } else {
        for o in out.iter_mut() {
            *o = Complex64::new(0.0, 0.0);
        }
        let mut zn = Complex64::new(1.0, 0.0);
        for n in 1..400 {
            zn *= z;
            let nf = n as f64;
            let mut inv = 1.0;
            for p in 0..np {
                out[p] += zn * inv;
                inv /= nf;
            }
            if zn.norm_sqr() < 1e-34 {
                break;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    fn direct(mu: Complex64, p: usize) -> Complex64 {
        let z = mu.exp();
        let mut s = Complex64::new(0.0, 0.0);
        let mut zn = Complex64::new(1.0, 0.0);
        for n in 1..2_000_000 {
            zn *= z;
            s += zn / (n as f64).powi(p as i32);
            if zn.norm() < 1e-20 {
                break;
            }
        }
        s
    }
    #[test]
    fn series_matches_direct() {
        let mut out = [Complex64::new(0.0, 0.0); 10];
        let t = PolylogTable::new();
        for &mu in &[
            Complex64::new(-0.05, 0.3),
            Complex64::new(-1.0, 2.5),
            Complex64::new(-2.0, -3.0),
            Complex64::new(-0.2, 7.0),
            Complex64::new(-3.5, 1.0),
        ] {
            polylogs(&t, mu, mu.exp(), &mut out);
            for p in 0..10 {
                let d = direct(mu, p);
                assert!((out[p] - d).norm() < 1e-11 * (1.0 + d.norm()), "mu={mu} p={p} {} vs {}", out[p], d);
            }
        }
        // Li_1 = −ln(1 − z), Li_2(−1) = −π²/12
        let mu = Complex64::new(-1e-3, 0.01);
        polylogs(&t, mu, mu.exp(), &mut out);
        assert!((out[1] + (1.0 - mu.exp()).ln()).norm() < 1e-13);
        let mu = Complex64::new(-1e-15, PI);
        polylogs(&t, mu, mu.exp(), &mut out);
        assert!((out[2].re + PI * PI / 12.0).abs() < 1e-12);
    }
}
