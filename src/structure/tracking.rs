//! Following modes along a sweep (rotor speed, fibre angle, the operating line) by the modal
//! assurance criterion, so that curves do not swap where frequencies cross. One tracker for the
//! studies and the flutter solution.

use super::modes::Mode;
use nalgebra::{DMatrix, DVector};

/// Extra modes to compute beyond those followed, so that a followed mode that moves up past the
/// last one is found again.
pub const TRACKING_SPARE: usize = 3;

/// Modal assurance criterion weighted by M: (aᵀMb)² / ((aᵀMa)(bᵀMb)).
pub fn mac(m: &DMatrix<f64>, a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    let mb = m * b;
    let ab = a.dot(&mb);
    let aa = a.dot(&(m * a));
    let bb = b.dot(&mb);
    if aa <= 0.0 || bb <= 0.0 {
        return 0.0;
    }
    ab * ab / (aa * bb)
}

/// Order `current` so that entry k continues `previous[k]`: greedy assignment by largest MAC.
/// Returns, for each previous mode, the index into `current`.
pub fn track(m: &DMatrix<f64>, previous: &[DVector<f64>], current: &[Mode]) -> Vec<usize> {
    let m_current: Vec<DVector<f64>> = current.iter().map(|c| m * &c.shape).collect();
    let norms_current: Vec<f64> = current.iter().zip(&m_current).map(|(c, mc)| c.shape.dot(mc)).collect();
    let mut pairs = Vec::new();
    for (i, p) in previous.iter().enumerate() {
        let pp = p.dot(&(m * p));
        for (j, mc) in m_current.iter().enumerate() {
            let ab = p.dot(mc);
            let value = if pp > 0.0 && norms_current[j] > 0.0 { ab * ab / (pp * norms_current[j]) } else { 0.0 };
            pairs.push((value, i, j));
        }
    }
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut assigned = vec![usize::MAX; previous.len()];
    let mut used = vec![false; current.len()];
    for (_, i, j) in pairs {
        if assigned[i] == usize::MAX && !used[j] {
            assigned[i] = j;
            used[j] = true;
        }
    }
    // Any previous mode left without a partner (fewer current modes) keeps its own index.
    for (i, a) in assigned.iter_mut().enumerate() {
        if *a == usize::MAX {
            *a = i.min(current.len().saturating_sub(1));
        }
    }
    assigned
}

/// Follows the first `count` modes from point to point: the labels are those of the first point;
/// each later point's modes are ordered to continue the previous point's by [`track`].
#[derive(Debug, Clone)]
pub struct ModeTracker {
    count: usize,
    /// Label of each followed mode (at the first point).
    pub labels: Vec<String>,
    shapes: Vec<DVector<f64>>,
}

impl ModeTracker {
    pub fn new(count: usize) -> Self {
        ModeTracker { count, labels: Vec::new(), shapes: Vec::new() }
    }

    /// The indices into `modes` (mass matrix `mass`) of the followed modes at this point, in order.
    pub fn next(&mut self, mass: &DMatrix<f64>, modes: &[Mode]) -> Vec<usize> {
        let order: Vec<usize> = if self.shapes.is_empty() {
            self.labels = modes.iter().take(self.count).map(|m| m.label.clone()).collect();
            (0..self.count.min(modes.len())).collect()
        } else {
            track(mass, &self.shapes, modes)
        };
        self.shapes = order.iter().map(|&j| modes[j].shape.clone()).collect();
        order
    }
}

/// The names of followed modes at the sweep point nearest `x`: `at[i]` holds their names at the
/// point of abscissa `xs[i]` (fibre angle, rotor speed, flight Mach); `first` (the first point's)
/// where `x` is not finite or no entry of the right length is there.
pub fn labels_nearest(first: &[String], at: &[Vec<String>], xs: impl Iterator<Item = f64>, x: f64) -> Vec<String> {
    if !x.is_finite() {
        return first.to_vec();
    }
    xs.enumerate()
        .min_by(|a, b| (a.1 - x).abs().total_cmp(&(b.1 - x).abs()))
        .and_then(|(i, _)| at.get(i))
        .filter(|l| l.len() == first.len())
        .cloned()
        .unwrap_or_else(|| first.to_vec())
}
