//! Gauss–Legendre quadrature (nodes by Newton iteration on P_n; Golub–Welsch not needed at these orders).

/// Nodes and weights of the n-point Gauss–Legendre rule on [0, 1]. Exact for polynomials of degree 2n − 1.
pub fn gauss_legendre_unit(n: usize) -> Vec<(f64, f64)> {
    let n = n.max(1);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        // Initial guess (Tricomi), then Newton on P_n(x) = 0.
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 1 { x } else { p1 };
            let pn_1 = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (x * pn - pn_1) / (x * x - 1.0);
            let dx = pn / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push((0.5 * (1.0 - x), 0.5 * w));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Largest order kept by [`gauss_legendre_cached`].
const CACHED_ORDERS: usize = 512;

/// The n-point rule of [`gauss_legendre_unit`], computed once per order and kept (the section
/// integrals ask for the same rule hundreds of times per blade model); orders above 512 are
/// computed afresh.
pub fn gauss_legendre_cached(n: usize) -> std::borrow::Cow<'static, [(f64, f64)]> {
    static RULES: [std::sync::OnceLock<Vec<(f64, f64)>>; CACHED_ORDERS + 1] = [const { std::sync::OnceLock::new() }; CACHED_ORDERS + 1];
    match RULES.get(n) {
        Some(cell) => std::borrow::Cow::Borrowed(cell.get_or_init(|| gauss_legendre_unit(n)).as_slice()),
        None => std::borrow::Cow::Owned(gauss_legendre_unit(n)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn integrates_polynomials_exactly() {
        for n in 1..=24 {
            let rule = gauss_legendre_unit(n);
            let total: f64 = rule.iter().map(|(_, w)| w).sum();
            assert!((total - 1.0).abs() < 1e-13, "n = {n}");
            let deg = 2 * n - 1;
            let integral: f64 = rule.iter().map(|(x, w)| w * x.powi(deg as i32)).sum();
            assert!((integral - 1.0 / (deg as f64 + 1.0)).abs() < 1e-12, "n = {n}");
        }
    }
}
