//! Element interpolation (paper Eq. 7; docs/method/beam-model.md §3.6): cubic Hermite for v, w and quadratic
//! Lagrange with a mid node for u, φ, on ξ = s/l.

/// Local DOF order of one element (14): end 1, mid node, end 2 (docs/method/beam-model.md §3.6).
pub const U1: usize = 0;
pub const V1: usize = 1;
pub const V1X: usize = 2;
pub const W1: usize = 3;
pub const W1X: usize = 4;
pub const PHI1: usize = 5;
pub const UM: usize = 6;
pub const PHIM: usize = 7;
pub const U2: usize = 8;
pub const V2: usize = 9;
pub const V2X: usize = 10;
pub const W2: usize = 11;
pub const W2X: usize = 12;
pub const PHI2: usize = 13;
pub const ELEMENT_DOFS: usize = 14;

/// Hermite functions H₁…H₄ and their first and second derivatives with respect to s, for an
/// element of length `l`: H₁ = 1 − 3ξ² + 2ξ³, H₂ = l(ξ − 2ξ² + ξ³), H₃ = 3ξ² − 2ξ³, H₄ = l(−ξ² + ξ³).
pub fn hermite(xi: f64, l: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let (x, x2, x3) = (xi, xi * xi, xi * xi * xi);
    let h = [1.0 - 3.0 * x2 + 2.0 * x3, l * (x - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, l * (-x2 + x3)];
    let d = [(-6.0 * x + 6.0 * x2) / l, 1.0 - 4.0 * x + 3.0 * x2, (6.0 * x - 6.0 * x2) / l, -2.0 * x + 3.0 * x2];
    let dd = [(-6.0 + 12.0 * x) / (l * l), (-4.0 + 6.0 * x) / l, (6.0 - 12.0 * x) / (l * l), (-2.0 + 6.0 * x) / l];
    (h, d, dd)
}

/// Quadratic Lagrange functions L₁ = (1−ξ)(1−2ξ), L_m = 4ξ(1−ξ), L₂ = ξ(2ξ−1) and their s-derivatives.
pub fn quadratic(xi: f64, l: f64) -> ([f64; 3], [f64; 3]) {
    let x = xi;
    (
        [(1.0 - x) * (1.0 - 2.0 * x), 4.0 * x * (1.0 - x), x * (2.0 * x - 1.0)],
        [(4.0 * x - 3.0) / l, (4.0 - 8.0 * x) / l, (4.0 * x - 1.0) / l],
    )
}

/// Rows of the field interpolation at one point: each row maps the 14 element DOFs to one field.
/// Fields: u, v, w, φ, u′, v′, w′, v″, w″, φ′.
#[derive(Debug, Clone)]
pub struct FieldRows {
    pub rows: [[f64; ELEMENT_DOFS]; 10],
}

pub const F_U: usize = 0;
pub const F_V: usize = 1;
pub const F_W: usize = 2;
pub const F_PHI: usize = 3;
pub const F_UX: usize = 4;
pub const F_VX: usize = 5;
pub const F_WX: usize = 6;
pub const F_VXX: usize = 7;
pub const F_WXX: usize = 8;
pub const F_PHIX: usize = 9;

pub fn field_rows(xi: f64, l: f64) -> FieldRows {
    let (h, hd, hdd) = hermite(xi, l);
    let (q, qd) = quadratic(xi, l);
    let mut rows = [[0.0; ELEMENT_DOFS]; 10];
    let quad_dofs_u = [U1, UM, U2];
    let quad_dofs_phi = [PHI1, PHIM, PHI2];
    for k in 0..3 {
        rows[F_U][quad_dofs_u[k]] = q[k];
        rows[F_UX][quad_dofs_u[k]] = qd[k];
        rows[F_PHI][quad_dofs_phi[k]] = q[k];
        rows[F_PHIX][quad_dofs_phi[k]] = qd[k];
    }
    let v_dofs = [V1, V1X, V2, V2X];
    let w_dofs = [W1, W1X, W2, W2X];
    for k in 0..4 {
        rows[F_V][v_dofs[k]] = h[k];
        rows[F_VX][v_dofs[k]] = hd[k];
        rows[F_VXX][v_dofs[k]] = hdd[k];
        rows[F_W][w_dofs[k]] = h[k];
        rows[F_WX][w_dofs[k]] = hd[k];
        rows[F_WXX][w_dofs[k]] = hdd[k];
    }
    FieldRows { rows }
}

impl FieldRows {
    pub fn eval(&self, field: usize, q: &[f64; ELEMENT_DOFS]) -> f64 {
        self.rows[field].iter().zip(q.iter()).map(|(a, b)| a * b).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::gauss_legendre_unit;

    #[test]
    fn quadratic_matrices_match_closed_form() {
        // docs/method/beam-model.md §3.6: ∫L′ᵀL′ = (1/3l)[[7,−8,1],[−8,16,−8],[1,−8,7]], ∫LᵀL = (l/30)[[4,2,−1],[2,16,2],[−1,2,4]].
        let l = 0.7;
        let mut k = [[0.0; 3]; 3];
        let mut m = [[0.0; 3]; 3];
        for (x, w) in gauss_legendre_unit(4) {
            let (q, qd) = quadratic(x, l);
            for i in 0..3 {
                for j in 0..3 {
                    k[i][j] += w * l * qd[i] * qd[j];
                    m[i][j] += w * l * q[i] * q[j];
                }
            }
        }
        let kr = [[7.0, -8.0, 1.0], [-8.0, 16.0, -8.0], [1.0, -8.0, 7.0]];
        let mr = [[4.0, 2.0, -1.0], [2.0, 16.0, 2.0], [-1.0, 2.0, 4.0]];
        for i in 0..3 {
            for j in 0..3 {
                assert!((k[i][j] - kr[i][j] / (3.0 * l)).abs() < 1e-12);
                assert!((m[i][j] - mr[i][j] * l / 30.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn hermite_geometric_stiffness() {
        // (T/30l)[[36,3l,−36,3l],[3l,4l²,−3l,−l²],[−36,−3l,36,−3l],[3l,−l²,−3l,4l²]].
        let l = 1.3;
        let mut g = [[0.0; 4]; 4];
        for (x, w) in gauss_legendre_unit(4) {
            let (_, d, _) = hermite(x, l);
            for i in 0..4 {
                for j in 0..4 {
                    g[i][j] += w * l * d[i] * d[j];
                }
            }
        }
        let r = [
            [36.0, 3.0 * l, -36.0, 3.0 * l],
            [3.0 * l, 4.0 * l * l, -3.0 * l, -l * l],
            [-36.0, -3.0 * l, 36.0, -3.0 * l],
            [3.0 * l, -l * l, -3.0 * l, 4.0 * l * l],
        ];
        for i in 0..4 {
            for j in 0..4 {
                assert!((g[i][j] - r[i][j] / (30.0 * l)).abs() < 1e-12);
            }
        }
    }
}
