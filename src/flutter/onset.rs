//! Crossings and unstable bands along the continuous operating line (docs/method/flutter.md §3).
//!
//! The p-k roots on the grid of the line bracket the sign changes of the growth rate
//! g = Re p − ε|p| (ε = [`crate::units::UNSTABLE`], [`crate::units::growth`]) of each mode at each σ. Between two grid points the line is
//! continuous: flight Mach M, with V = M a and Ω = πV/(JR). A *probe* solves the whole chain at
//! any M (momentum solution, strips, equilibrium continued from the grid point, modes tracked
//! against it, p-k with Smith's theory solved afresh), so that
//! * every sign change is located by Illinois root-finding to [`MACH_TOLERANCE`];
//! * an interval with no sign change is refined where an instability may hide: where an
//!   acoustic wave of a loaded strip cuts on or off at the mode's frequency between the two
//!   points (the coefficients have a square-root branch point there), or where g has a local
//!   maximum on the grid, and both only while the mode is lightly damped (within reach of zero: [`CUT_ON_REACH`], [`NEAR_ZERO_DAMPING`]).

use super::aero_table::{point_aero, AeroDatabase};
use super::modal::{modal_point_near, ModalLine};
use super::operating::{point_at_mach, OperatingPoint};
use super::pk::{pk_root_seeded, PkRoot, PkSettings};
use super::solution::BandEdge;
use crate::aero::cascade::waves::wrap_pi;
use crate::coupling::strip::{ModalStripRows, Strip};
use crate::problem::Problem;
use crate::units::{growth, is_unstable};
use nalgebra::{DMatrix, DVector, SMatrix};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Crossings are located to this flight-Mach tolerance.
pub const MACH_TOLERANCE: f64 = 2e-5;
/// A cut-on of strip j between two grid points is searched for a hidden band while g is within
/// this many of the strip's aerodynamic scales ([`LineSample::strip_scale`]) of zero at either end.
pub const CUT_ON_REACH: f64 = 1.0;
/// A local maximum of g on the grid is refined while the damping ratio there is below this.
pub const NEAR_ZERO_DAMPING: f64 = 0.01;
/// Most probes spent on one (mode, σ).
const MAX_PROBES: usize = 24;

/// A converged p-k root of one mode at a point of the line.
#[derive(Debug, Clone)]
pub struct LineSample {
    pub point: OperatingPoint,
    pub p: Complex64,
    /// Modal eigenvector (the reference that identifies the root at a nearby point).
    pub vector: DVector<Complex64>,
    /// The strips at this point (for the cut-on test).
    pub strips: std::sync::Arc<[Strip]>,
    /// df/dω of the p-k residual f = Im p(ω) − ω at the root (the seed of a nearby probe).
    pub slope: Option<f64>,
    /// The modal strip rows (for the share of one strip in the aerodynamic forces,
    /// [`LineSample::strip_scale`]).
    pub rows: std::sync::Arc<ModalStripRows>,
    /// The strips' section matrices of the root's last aerodynamic evaluation (at the converged
    /// frequency, to the p-k tolerance), for [`LineSample::strip_scale`].
    pub sections: std::sync::Arc<[SMatrix<Complex64, 2, 2>]>,
}

impl LineSample {
    /// |vᴴ a_j v|/(2ω|v|²) with a_j the modal aerodynamic matrix of node strip `j` alone: the
    /// size of the shift of p that strip's air causes. Near an acoustic cut-on the strip's
    /// coefficients change by about their own size, so a hidden band needs g within a few of these.
    pub fn strip_scale(&self, j: usize) -> f64 {
        let Some(&qj) = self.sections.get(j) else { return f64::INFINITY };
        let q: Vec<SMatrix<Complex64, 2, 2>> = (0..self.sections.len()).map(|i| if i == j { qj } else { SMatrix::zeros() }).collect();
        let a = self.rows.modal_matrix(&q);
        let v = &self.vector;
        v.dotc(&(a * v)).norm() / (2.0 * self.p.im.abs().max(1e-9) * v.norm_squared().max(1e-300))
    }
}

/// The modal aerodynamic matrix a p-k loop asks for at one point, from node section matrices `q`
/// (`ModalStripRows::modal_matrix`), keeping the last evaluation's section matrices (for
/// [`LineSample::sections`]) and the last failure (an m×m zero matrix then; the caller reports it).
#[derive(Default)]
pub(crate) struct RecordedAero {
    pub sections: std::cell::RefCell<Vec<SMatrix<Complex64, 2, 2>>>,
    pub failure: std::cell::RefCell<Option<crate::error::Error>>,
}

impl RecordedAero {
    pub fn modal(&self, q: crate::error::Result<Vec<SMatrix<Complex64, 2, 2>>>, rows: &ModalStripRows, m: usize) -> DMatrix<Complex64> {
        match q {
            Ok(q) => {
                let a = rows.modal_matrix(&q);
                self.sections.replace(q);
                a
            }
            Err(e) => {
                self.failure.replace(Some(e));
                DMatrix::zeros(m, m)
            }
        }
    }
}

impl LineSample {
    fn g(&self) -> f64 {
        growth(self.p)
    }
    fn mach(&self) -> f64 {
        self.point.mach
    }
    fn damping_ratio(&self) -> f64 {
        crate::units::damping_ratio(self.p)
    }
}

/// One σ of the line: what a probe needs.
pub struct PhaseLine<'a> {
    pub problem: &'a Problem,
    pub line: &'a ModalLine,
    pub db: &'a AeroDatabase,
    pub sigma_index: usize,
}

/// The bands of one mode at one σ, with the probes spent and any notes.
pub struct ModeBands {
    pub bands: Vec<(BandEdge, BandEdge)>,
    pub probes: usize,
    pub warnings: Vec<String>,
}

impl PhaseLine<'_> {
    fn sigma(&self) -> f64 {
        self.db.sigmas[self.sigma_index]
    }

    /// The grid interval [i, i+1] holding flight Mach `mach`.
    fn interval(&self, mach: f64) -> usize {
        let pts = &self.db.points;
        pts.partition_point(|p| p.point.mach <= mach).saturating_sub(1).min(pts.len().saturating_sub(2))
    }

    /// The p-k root of mode `r` at flight Mach `mach`, started from the grid roots around it.
    fn probe(&self, r: usize, mach: f64, grid: &[Option<LineSample>]) -> Result<LineSample, String> {
        let i = self.interval(mach);
        let (left, right) = (grid[i].as_ref(), grid.get(i + 1).and_then(|s| s.as_ref()));
        let near = left.or(right).ok_or("no converged grid root next to the probe")?;
        let base = if left.is_some() { i } else { i + 1 };
        let omega0 = match (left, right) {
            (Some(a), Some(b)) => a.p.im + (b.p.im - a.p.im) * (mach - a.mach()) / (b.mach() - a.mach()),
            _ => near.p.im,
        };
        let point = point_at_mach(self.problem, mach);
        let pa = point_aero(self.problem, &self.db.layout, point, self.db.settings, &[]).map_err(|e| e.to_string())?;
        let mp = modal_point_near(self.problem, &self.line.model, &pa, &self.line.points[base]).map_err(|e| e.to_string())?;
        let recorded = RecordedAero::default();
        let aero = |w: f64| recorded.modal(pa.exact_section_matrices(self.sigma(), w, &self.db.settings), &mp.rows, mp.omega.len());
        let root: Option<PkRoot> =
            pk_root_seeded(&mp.stiffness, &mp.damping, &aero, omega0, near.slope, &near.vector, &PkSettings::default());
        if let Some(e) = recorded.failure.take() {
            return Err(e.to_string());
        }
        match root {
            Some(rt) if rt.converged => Ok(LineSample {
                point,
                p: rt.p,
                vector: rt.vector,
                slope: rt.slope,
                strips: pa.strips.into(),
                rows: mp.rows,
                sections: recorded.sections.take().into(),
            }),
            _ => Err(format!("p-k root of mode {} did not converge at flight Mach {mach:.4}", r + 1)),
        }
    }

    /// Every unstable band of mode `r` (0-based) from its grid roots (`None`: not converged).
    pub fn bands(&self, r: usize, grid: &[Option<LineSample>]) -> ModeBands {
        let mut probes = 0usize;
        let mut warnings = Vec::new();
        let mut samples: Vec<LineSample> = grid.iter().flatten().cloned().collect();
        let run = |mach: f64, probes: &mut usize, warnings: &mut Vec<String>| -> Option<LineSample> {
            if *probes >= MAX_PROBES {
                return None;
            }
            *probes += 1;
            match self.probe(r, mach, grid) {
                Ok(s) => Some(s),
                Err(e) => {
                    warnings.push(format!("σ = {:.1}°: {e}", self.sigma().to_degrees()));
                    None
                }
            }
        };
        // 1. Hidden bands between grid points with no sign change.
        let converged: Vec<&LineSample> = grid.iter().flatten().collect();
        let mut extra = Vec::new();
        for w in converged.windows(2) {
            let (a, b) = (w[0], w[1]);
            if !(a.g() < 0.0 && b.g() < 0.0) {
                continue;
            }
            for target in cut_on_crossings(a, b, self.sigma(), &self.db.settings) {
                let j = target.0;
                if a.g().max(b.g()) > -CUT_ON_REACH * a.strip_scale(j).max(b.strip_scale(j)) {
                    extra.extend(self.locate_cut_on(target, a, b, &mut |m| run(m, &mut probes, &mut warnings)));
                }
            }
        }
        for w in converged.windows(3) {
            let (a, b, c) = (w[0], w[1], w[2]);
            if b.g() < 0.0 && b.g() > a.g() && b.g() > c.g() && b.damping_ratio() < NEAR_ZERO_DAMPING {
                for m in [0.5 * (a.mach() + b.mach()), 0.5 * (b.mach() + c.mach())] {
                    extra.extend(run(m, &mut probes, &mut warnings));
                }
            }
        }
        samples.extend(extra);
        samples.sort_by(|x, y| x.mach().total_cmp(&y.mach()));
        samples.dedup_by(|x, y| (x.mach() - y.mach()).abs() < 1e-12);
        // 2. Crossings between neighbouring samples, and the bands they bound.
        let edge = |s: &LineSample, at_line_end: bool| BandEdge {
            mach: s.mach(),
            speed_m_s: s.point.speed_m_s,
            rpm: s.point.rpm,
            frequency_hz: crate::units::rad_s_to_hz(s.p.im),
            at_line_end,
        };
        let mut bands = Vec::new();
        let mut open: Option<BandEdge> = match samples.first() {
            Some(s) if is_unstable(s.p) => Some(edge(s, true)),
            _ => None,
        };
        for w in samples.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            if is_unstable(a.p) == is_unstable(b.p) {
                continue;
            }
            let x = self.crossing(a, b, &mut |m| run(m, &mut probes, &mut warnings));
            let e = BandEdge { at_line_end: false, ..edge(&x, false) };
            match open.take() {
                Some(from) => bands.push((from, e)),
                None => open = Some(e),
            }
        }
        if let (Some(from), Some(last)) = (open, samples.last()) {
            bands.push((from, edge(last, true)));
        }
        if probes >= MAX_PROBES {
            warnings.push(format!("σ = {:.1}°, mode {}: refinement stopped after {MAX_PROBES} probes", self.sigma().to_degrees(), r + 1));
        }
        ModeBands { bands, probes, warnings }
    }

    /// The crossing g = 0 between samples `a` and `b` (opposite signs) by the Illinois variant of
    /// regula falsi along the line, to [`MACH_TOLERANCE`]; the interpolated point when a probe fails.
    fn crossing(&self, a: &LineSample, b: &LineSample, run: &mut dyn FnMut(f64) -> Option<LineSample>) -> LineSample {
        let (mut lo, mut hi) = (a.clone(), b.clone());
        let (mut glo, mut ghi) = (lo.g(), hi.g());
        let mut side = 0;
        let mut last: Option<f64> = None;
        loop {
            let c = (lo.mach() * ghi - hi.mach() * glo) / (ghi - glo);
            let c = if c > lo.mach().min(hi.mach()) && c < lo.mach().max(hi.mach()) { c } else { 0.5 * (lo.mach() + hi.mach()) };
            if (hi.mach() - lo.mach()).abs() <= MACH_TOLERANCE || last.is_some_and(|m| (m - c).abs() <= 0.25 * MACH_TOLERANCE) {
                return interpolate_sample(&lo, &hi, glo, ghi);
            }
            last = Some(c);
            let Some(s) = run(c) else { return interpolate_sample(&lo, &hi, glo, ghi) };
            let gc = s.g();
            if gc == 0.0 {
                return s;
            }
            if (gc > 0.0) == (ghi > 0.0) {
                hi = s;
                ghi = gc;
                if side == -1 {
                    glo *= 0.5;
                }
                side = -1;
            } else {
                lo = s;
                glo = gc;
                if side == 1 {
                    ghi *= 0.5;
                }
                side = 1;
            }
        }
    }

    /// Probes around the flight Mach where strip `target.0`'s acoustic family `target.1` crosses
    /// the integer `target.2` (a cut-on or cut-off at the mode's frequency): regula falsi on the
    /// resonance coordinate, a few probes, all returned as samples.
    fn locate_cut_on(
        &self,
        target: (usize, usize, f64),
        a: &LineSample,
        b: &LineSample,
        run: &mut dyn FnMut(f64) -> Option<LineSample>,
    ) -> Vec<LineSample> {
        let (j, fam, n) = target;
        let h = |s: &LineSample| {
            resonance_coordinates(&s.strips[j], self.sigma(), s.strips[j].reduced_frequency(s.p.im)).map_or(0.0, |c| c[fam] - n)
        };
        let (mut lo, mut hi) = ((a.mach(), h(a)), (b.mach(), h(b)));
        let mut out = Vec::new();
        for _ in 0..2 {
            let m = lo.0 - lo.1 * (hi.0 - lo.0) / (hi.1 - lo.1);
            let Some(s) = run(m) else { break };
            let hs = h(&s);
            out.push(s);
            if hs.abs() < 1e-4 {
                break;
            }
            if (hs > 0.0) == (hi.1 > 0.0) {
                hi = (m, hs);
            } else {
                lo = (m, hs);
            }
        }
        out
    }
}

/// The sample at g = 0 on the straight line between two samples (frequency and point interpolated).
fn interpolate_sample(a: &LineSample, b: &LineSample, ga: f64, gb: f64) -> LineSample {
    let t = if gb != ga { (-ga / (gb - ga)).clamp(0.0, 1.0) } else { 0.5 };
    let lerp = |x: f64, y: f64| x + t * (y - x);
    let mut s = if t < 0.5 { a.clone() } else { b.clone() };
    s.point = OperatingPoint {
        speed_m_s: lerp(a.point.speed_m_s, b.point.speed_m_s),
        mach: lerp(a.point.mach, b.point.mach),
        rpm: lerp(a.point.rpm, b.point.rpm),
        omega: lerp(a.point.omega, b.point.omega),
        atmosphere: crate::atmosphere::Atmosphere {
            density_kg_m3: lerp(a.point.atmosphere.density_kg_m3, b.point.atmosphere.density_kg_m3),
            speed_of_sound_m_s: lerp(a.point.atmosphere.speed_of_sound_m_s, b.point.atmosphere.speed_of_sound_m_s),
        },
    };
    s.p = Complex64::new(0.0, lerp(a.p.im, b.p.im));
    s
}

/// The continuous resonance coordinates ρ± = (σ − 2k d±)/(2π) of a strip at reduced frequency
/// k, d± = (s/c)M(M sin ξ ∓ B_C)/B²: an acoustic wave of the cascade cuts on or off where ρ± is
/// an integer (docs/method/aero-interpolation.md §2). None at M = 0.
pub fn resonance_coordinates(s: &Strip, sigma: f64, k: f64) -> Option<[f64; 2]> {
    let per_k = super::aero_table::resonance_phase_rates(s.effective_mach(), s.stagger, s.spacing)?;
    let sig = wrap_pi(sigma);
    Some(per_k.map(|d| (sig - k * d) / (2.0 * PI)))
}

/// The (strip, family, integer) of every cut-on or cut-off of a loaded strip at the mode's
/// frequency between samples `a` and `b`.
fn cut_on_crossings(
    a: &LineSample,
    b: &LineSample,
    sigma: f64,
    settings: &crate::coupling::strip::AeroSettings,
) -> Vec<(usize, usize, f64)> {
    if settings.isolated || settings.incompressible {
        return vec![];
    }
    let mut out = Vec::new();
    for (j, (sa, sb)) in a.strips.iter().zip(b.strips.iter()).enumerate() {
        if settings.tip_loss && (sa.tip_loss <= 0.0 || sb.tip_loss <= 0.0) {
            continue;
        }
        let (Some(ra), Some(rb)) = (
            resonance_coordinates(sa, sigma, sa.reduced_frequency(a.p.im)),
            resonance_coordinates(sb, sigma, sb.reduced_frequency(b.p.im)),
        ) else {
            continue;
        };
        for fam in 0..2 {
            let (x, y) = (ra[fam].min(rb[fam]), ra[fam].max(rb[fam]));
            let n = y.floor();
            if n > x {
                out.push((j, fam, n));
            }
        }
    }
    out
}
