//! Symmetric band matrices of the assembled beam (paper Eq. 10 numbering: an element couples the
//! 14 DOFs 8k−6 … 8k+7, so the half-bandwidth is 13): the band LDLᵀ factorisation
//! A = L D Lᵀ (L unit lower triangular, b sub-diagonals), its solve, the inertia of D (Sylvester:
//! the number of negative pivots of K − μM is the number of eigenvalues of K φ = λMφ below μ,
//! the Sturm sequence check of finite-element eigensolvers) and band matrix–vector products.
//! Cost O(n b²) per factorisation and O(n b) per solve, against O(n³) dense.

use nalgebra::{DMatrix, DVector};

/// Half-bandwidth of the symmetric pattern shared by `mats`: max |i − j| over nonzero entries.
pub fn half_bandwidth(mats: &[&DMatrix<f64>]) -> usize {
    let mut b = 0;
    for a in mats {
        let n = a.nrows();
        for j in 0..n {
            let col = a.column(j);
            // Only rows below j + b can widen the band: scan from the far end down.
            for i in (j + b + 1..n).rev() {
                if col[i] != 0.0 || a[(j, i)] != 0.0 {
                    b = i - j;
                    break;
                }
            }
        }
    }
    b
}

/// Band LDLᵀ factors of a symmetric matrix (no pivoting).
#[derive(Debug, Clone)]
pub struct BandLdl {
    n: usize,
    b: usize,
    /// Row i holds L[i, i−b … i−1] in `l[i*b .. (i+1)*b]` (entries before column 0 are zero).
    l: Vec<f64>,
    d: Vec<f64>,
}

impl BandLdl {
    /// Factor α·A + β·B (lower triangle read, half-bandwidth `b`). `None` on a zero or
    /// non-finite pivot, or, with `definite`, on a pivot ≤ 0 (then A is not positive definite).
    pub fn factor(a: &DMatrix<f64>, alpha: f64, bmat: Option<(&DMatrix<f64>, f64)>, b: usize, definite: bool) -> Option<BandLdl> {
        let n = a.nrows();
        let b = b.min(n.saturating_sub(1)).max(1);
        // Row i of the band of α·A + β·B, columns i−b … i (column-major storage: A[i,j] = a[j·n + i]).
        let (sa, sb) = (a.as_slice(), bmat.map(|(m, beta)| (m.as_slice(), beta)));
        let entry = |i: usize, j: usize| -> f64 {
            let v = alpha * sa[j * n + i];
            match sb {
                Some((m, beta)) => v + beta * m[j * n + i],
                None => v,
            }
        };
        let scale = (0..n).map(|i| entry(i, i).abs()).fold(0.0f64, f64::max);
        let mut l = vec![0.0; n * b];
        let mut d = vec![0.0; n];
        // w[j − (i − b)] = L[i, j]·D[j] for the current row i.
        let mut w = vec![0.0; b];
        for i in 0..n {
            let j0 = i.saturating_sub(b);
            let off = j0 + b - i;
            for j in j0..i {
                // L[i,j] D[j] = A[i,j] − Σ_{j0 ≤ k < j} L[i,k] D[k] L[j,k]
                let jrow = &l[j * b..(j + 1) * b];
                let (wl, lj) = (&w[off..j + b - i], &jrow[j0 + b - j..b]);
                let s = entry(i, j) - wl.iter().zip(lj).map(|(x, y)| x * y).sum::<f64>();
                w[j + b - i] = s;
                l[i * b + j + b - i] = s / d[j];
            }
            let row = &l[i * b + off..(i + 1) * b];
            let s = entry(i, i) - w[off..b].iter().zip(row).map(|(x, y)| x * y).sum::<f64>();
            if !s.is_finite() || s.abs() <= 1e-300 || s.abs() <= 1e-15 * scale || (definite && s <= 0.0) {
                return None;
            }
            d[i] = s;
        }
        Some(BandLdl { n, b, l, d })
    }

    /// Number of negative pivots (eigenvalues of the factored matrix below zero).
    pub fn negative_pivots(&self) -> usize {
        self.d.iter().filter(|v| **v < 0.0).count()
    }

    /// Solve (L D Lᵀ) x = rhs in place.
    pub fn solve_mut(&self, x: &mut DVector<f64>) {
        let (n, b) = (self.n, self.b);
        let x = x.as_mut_slice();
        for i in 0..n {
            let j0 = i.saturating_sub(b);
            let row = &self.l[i * b + j0 + b - i..(i + 1) * b];
            let s: f64 = row.iter().zip(&x[j0..i]).map(|(l, v)| l * v).sum();
            x[i] -= s;
        }
        for (v, d) in x.iter_mut().zip(&self.d) {
            *v /= d;
        }
        for i in (0..n).rev() {
            let xi = x[i];
            let j0 = i.saturating_sub(b);
            let row = &self.l[i * b + j0 + b - i..(i + 1) * b];
            for (v, l) in x[j0..i].iter_mut().zip(row) {
                *v -= l * xi;
            }
        }
    }

    pub fn solve(&self, rhs: &DVector<f64>) -> DVector<f64> {
        let mut x = rhs.clone();
        self.solve_mut(&mut x);
        x
    }
}

/// y = A x for a matrix of half-bandwidth `b` (entries outside the band are taken as zero).
pub fn band_mul(a: &DMatrix<f64>, b: usize, x: &DVector<f64>) -> DVector<f64> {
    let n = a.nrows();
    let sa = a.as_slice();
    let mut y = DVector::zeros(n);
    let ys = y.as_mut_slice();
    for (j, &xj) in x.as_slice().iter().enumerate() {
        let (lo, hi) = (j.saturating_sub(b), (j + b + 1).min(n));
        for (yi, aij) in ys[lo..hi].iter_mut().zip(&sa[j * n + lo..j * n + hi]) {
            *yi += aij * xj;
        }
    }
    y
}
