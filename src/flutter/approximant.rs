//! A rational approximant of one strip's 2-D coefficients (L_h, L_δ, M_h, M_δ) in the reduced
//! frequency k, at one interblade phase σ, over a range [k_lo, k_hi] given by the caller: built
//! once from a few exact sets (Smith's theory, `strip_coefficients`), it does not depend on the
//! blade's fibre angle, so one build serves every fibre angle of a tailoring study.
//!
//! * **Intervals.** [k_lo, k_hi] is cut at the acoustic resonance wavenumbers k_{r,±} inside it
//!   (`resonance_wavenumbers`, docs/method/aero-interpolation.md §2): the coefficients have a
//!   square-root branch point at each, so no interval contains one in its interior. It is cut at
//!   `aero::cascade::HIGH_K` too, where the collocation count of the exact theory steps up.
//! * **The θ-variable** of the panels (aero-interpolation.md §3): on an interval [a, b],
//!   k = a + (b − a)(1 − cos θ)/2 with θ = π(1 + t)/2, t ∈ [−1, 1], so that
//!   √(k − a) = √(b − a) sin(θ/2) and √(b − k) = √(b − a) cos(θ/2) are analytic in t. An end that
//!   is k_lo or k_hi rather than a resonance gets the same map (harmless: the coefficients are
//!   analytic there in k and so in t).
//! * **Fit.** On each interval (or part of one, below) the four coefficients are fitted together
//!   by set-valued AAA in the part's own variable x ∈ [−1, 1] (affine in t; `crate::rational`,
//!   after Nakatsukasa, Sète & Trefethen 2018 and Lietaert et al. 2022): one common denominator,
//!   support points chosen greedily where the error is largest, in the norm of
//!   aero-interpolation.md §4 scaled by `tol`:
//!
//!   ```text
//!   |c_approx − c_exact| ≤ tol · max(|c_exact|, 0.1 · max_{c′} |c′_exact|)   for each c.
//!   ```
//!
//!   The samples are fitted to [`FIT_FRACTION`] · tol. The coefficients are a rational function
//!   of √E with a pole close to the real axis next to each resonance (aero-interpolation.md §2):
//!   in t that is a pole of a rational function, which AAA places with one support point or two,
//!   where a polynomial needs many nodes.
//! * **Adaptive sampling.** [`INITIAL_SAMPLES`] Chebyshev points of the first kind in x to start,
//!   never at an end, where E = 0; and no sample within the window of a resonance where the
//!   exact theory returns the limit at the resonance instead of the function (Richardson
//!   extrapolation within `RESONANCE_TOLERANCE` of a resonance phase, cascade-theory.md §5: in k,
//!   10 · RESONANCE_TOLERANCE / |dσ_res/dk|). After each fit, the candidates are the midpoints of
//!   the gaps between samples and two points in each end gap (half-way and 9/10 of the way to the
//!   end), each scored by how far the fit and the fit on its support without the last support
//!   point disagree there (same norm); the [`SCORED_PER_ROUND`] best, in distinct gaps, and the
//!   midpoint of the largest gap (an end gap counted twice) are solved exactly. If the fit agrees
//!   with every one within [`VALIDATION_FRACTION`] · tol, its poles are computed: spurious ones
//!   (Froissart doublets) are removed by the cleanup of the AAA paper (`rational::clean_up`) and
//!   the cleaned fit is tested at a new batch, and the real part of every pole within 0.1 of the
//!   part and inside it is tested too (a pole between samples does not show at the samples);
//!   the fit is kept when all of these agree. Otherwise the new sets join the samples and the
//!   part is refitted, the greedy starting from the last support. A part that reaches
//!   [`MAX_PART_SAMPLES`] samples is halved in t (its samples shared out) and each half fitted the
//!   same way, down to [`MAX_DEPTH`] halvings; a part that still fails is marked exact:
//!   [`StripApproximant::coefficients`] returns None there and the caller solves Smith's theory.
//! * **Evaluation** of a part with m support points, r(x) = Σ w_j f_j/(x − x_j) / Σ w_j/(x − x_j)
//!   with the products w_j f_j stored: per support point a subtraction, a division, and a
//!   real-by-complex product and sum for D and for each of the 4 numerators, 22 flops; then the
//!   reciprocal of D and 4 complex products (about 34), and the map t(k) and x(t) (about 12, a
//!   square root and an arcsine): 22m + 46 flops and the two library calls. dC/dk =
//!   (dr/dx)(dx/dt)/(dk/dt), dk/dt = π(b − a) sin θ/4, with r′ = (N′ − rD′)/D in the same pass:
//!   42m + about 100 flops and a sine ([`StripApproximant::coefficients_with_derivative`]).
//!
//! A strip without lift (Prandtl's F = 0 at the tip with tip loss on) has coefficients zero: it
//! is represented without a fit (`coefficients` returns zero). In the isolated incompressible
//! case Theodorsen's closed form costs less than any fit: represented without one, every k is
//! marked exact (`coefficients` returns None, the caller evaluates the closed form).
//!
//! Performance on the SR-3 line (tests/approximant.rs, tol = 1e-6; 25 points × 8 σ × 12 loaded
//! strips = 2 400 approximants, each over the k range of the first 6 modes of the fibre sweep,
//! 0.5 ω_min … 1.5 ω_max, 1 to 9 intervals, median 4): exact sets per approximant median 84, 90th
//! percentile 121, max 204 (205 611 in all; 22.5 per interval, median); support points per
//! interval 14 (median over the approximants; the largest mean 30, a part has at most
//! [`MAX_SUPPORT`]), so an evaluation costs about 22 · 14 + 46 ≈ 350 flops, with dC/dk about
//! 690 (callgrind: 1 350 instructions a query with 13.5 support points a part, 2 700 with dC/dk,
//! where an exact set costs 400 000). The flat form ([`StripApproximant::to_flat`]; 8 bytes per
//! number: 9 per approximant, 5 per interval, 3 per part, 11 per support point) is 4.9 kB
//! (median), 11.7 kB at most. Against Smith's theory at 1.2 million queries (500 log-spaced per
//! approximant and 1e-7 from each resonance on both sides),
//! max_c |c_approx − c_exact| / max(|c_exact|, 0.1 · max_{c′} |c′_exact|) is 1.2e-8 (median),
//! 2.2e-7 (99th percentile), 6.3e-6 (worst). The fitting itself (QR and SVD of the Loewner
//! matrices, the poles) costs about half as many instructions as the exact sets it is fitted to
//! (callgrind, one SR-3 approximant of 84 sets: 17.6 and 33.9 million).

use super::aero_line::{resonance_phase_rates, resonance_wavenumbers, strip_coefficients, ZERO_COEFFICIENTS};
use crate::aero::cascade::Coefficients;
use crate::aero::cascade::{HIGH_K, HIGH_K_POINTS, RESONANCE_TOLERANCE};
use crate::coupling::strip::{AeroSettings, Strip};
use crate::error::{Error, Result};
use crate::rational::{self, Barycentric, Samples};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Samples on a part before the first fit (Chebyshev points of the first kind in x).
pub const INITIAL_SAMPLES: usize = 8;
/// Candidates evaluated per round by their score, besides the midpoint of the largest gap.
pub const SCORED_PER_ROUND: usize = 2;
/// The samples are fitted to this fraction of the tolerance.
pub const FIT_FRACTION: f64 = 0.1;
/// A fit is kept when it agrees with every new sample within this fraction of the tolerance:
/// the error between the samples exceeds that at them (on the SR-3 line of tests/approximant.rs
/// the worst of 1.2 million queries was 69 tol with the fraction 1, 6.3 tol with 0.3).
pub const VALIDATION_FRACTION: f64 = 0.3;
/// Samples on one part before it is halved.
pub const MAX_PART_SAMPLES: usize = 96;
/// Halvings of an interval before a part is marked exact.
pub const MAX_DEPTH: usize = 5;
/// Largest support of one fit.
pub const MAX_SUPPORT: usize = 48;

const ZERO: Complex64 = Complex64 { re: 0.0, im: 0.0 };

fn parts(c: &Coefficients) -> [Complex64; 4] {
    [c.l_h, c.l_delta, c.m_h, c.m_delta]
}

fn from_parts(z: &[Complex64]) -> Coefficients {
    Coefficients { l_h: z[0], l_delta: z[1], m_h: z[2], m_delta: z[3] }
}

/// The scales of the error norm at one set: max(|c|, 0.1 · max_{c′} |c′|) for each c.
fn norm_scales(z: &[Complex64; 4]) -> [f64; 4] {
    let largest = z.iter().map(|c| c.norm()).fold(0.0, f64::max);
    std::array::from_fn(|c| z[c].norm().max(0.1 * largest).max(f64::MIN_POSITIVE))
}

/// Error of `approx` against `exact` in the norm of the module doc (without the tolerance).
fn scaled_error(approx: &[Complex64], exact: &[Complex64; 4]) -> f64 {
    let s = norm_scales(exact);
    (0..4).map(|c| (approx[c] - exact[c]).norm() / s[c]).fold(0.0, f64::max)
}

/// One interval [a, b] between breakpoints and its θ-variable t.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Map {
    a: f64,
    b: f64,
}

impl Map {
    /// k(t), from the end nearer in θ (k − a = (b − a) sin²(θ/2), b − k = (b − a) cos²(θ/2)).
    fn k(&self, t: f64) -> f64 {
        let half = 0.25 * PI * (1.0 + t);
        if t <= 0.0 {
            self.a + (self.b - self.a) * half.sin().powi(2)
        } else {
            self.b - (self.b - self.a) * half.cos().powi(2)
        }
    }

    /// t(k), the inverse of [`Map::k`], clamped to [−1, 1].
    fn t(&self, k: f64) -> f64 {
        let h = self.b - self.a;
        let (lo, hi) = (((k - self.a) / h).clamp(0.0, 1.0), ((self.b - k) / h).clamp(0.0, 1.0));
        let theta = if lo <= 0.5 { 2.0 * lo.sqrt().asin() } else { PI - 2.0 * hi.sqrt().asin() };
        2.0 * theta / PI - 1.0
    }

    /// dk/dt = π (b − a) sin θ / 4 and d²k/dt² = π² (b − a) cos θ / 8.
    fn slopes(&self, t: f64) -> (f64, f64) {
        let theta = 0.5 * PI * (1.0 + t);
        let h = self.b - self.a;
        (0.25 * PI * h * theta.sin(), 0.125 * PI * PI * h * theta.cos())
    }
}

/// A part [t0, t1] of an interval's t and its fit in x = (2t − t0 − t1)/(t1 − t0), or None
/// where the coefficients are to be solved exactly.
#[derive(Debug, Clone, PartialEq)]
struct Part {
    t0: f64,
    t1: f64,
    fit: Option<Barycentric>,
}

impl Part {
    fn x(&self, t: f64) -> f64 {
        ((2.0 * t - self.t0 - self.t1) / (self.t1 - self.t0)).clamp(-1.0, 1.0)
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Interval {
    map: Map,
    /// Whether a (b) is a resonance wavenumber (else it is k_lo (k_hi)).
    resonance_at_a: bool,
    resonance_at_b: bool,
    /// Ascending, covering t ∈ [−1, 1].
    parts: Vec<Part>,
}

#[derive(Debug, Clone, PartialEq)]
enum Model {
    /// No lift (F = 0): the coefficients are zero.
    NoLift,
    /// Theodorsen's closed form (isolated incompressible): every k is left to the caller.
    ClosedForm,
    /// Ascending, covering [k_lo, k_hi].
    Intervals(Vec<Interval>),
}

/// The rational approximant of one strip's coefficients at one σ over [k_lo, k_hi] (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct StripApproximant {
    k_lo: f64,
    k_hi: f64,
    model: Model,
    samples: usize,
    seeds: usize,
    spurious: usize,
}

/// `e` with the strip, σ and k named.
fn name_strip(e: Error, strip: &Strip, sigma: f64, k: f64) -> Error {
    let place = format!("strip r = {:.4} m, σ = {:.2}°, k = {k:.6e}", strip.radius, sigma.to_degrees());
    match e {
        Error::Input { field, message } => Error::input(field, format!("{message} ({place})")),
        Error::NotConverged { solver, message } => Error::not_converged(solver, format!("{place}: {message}")),
        Error::Resonance { message } => Error::Resonance { message: format!("{place}: {message}") },
    }
}

/// One exact sample.
#[derive(Debug, Clone, Copy)]
struct Sample {
    t: f64,
    values: [Complex64; 4],
}

/// An interval and the window of k inside it where samples may be taken: the open interval,
/// less a margin at each resonance end, where the exact theory returns its limit at the
/// resonance (`cascade_coefficients` within `RESONANCE_TOLERANCE` of a resonance phase, by
/// Richardson extrapolation) rather than the function itself.
#[derive(Debug, Clone, Copy)]
struct Span {
    map: Map,
    lo: f64,
    hi: f64,
}

impl Span {
    /// The point of the window nearest `k`, or None if the window is empty.
    fn sample_point(&self, k: f64) -> Option<f64> {
        if self.lo > self.hi {
            return None;
        }
        let k = k.clamp(self.lo, self.hi);
        (k > self.map.a && k < self.map.b).then_some(k)
    }
}

/// The exact functions (counting the sets solved) and what the build found.
struct Builder<'a> {
    exact: &'a mut dyn FnMut(f64) -> Result<[Complex64; 4]>,
    tol: f64,
    spurious: usize,
}

/// A candidate sample point in x with the gap it lies in.
struct Candidate {
    x: f64,
    gap: usize,
    score: f64,
}

impl Builder<'_> {
    /// The exact sample at (the window point nearest) part variable x, unless one is there already.
    fn sample(&mut self, span: Span, part: &Part, x: f64, samples: &[Sample]) -> Result<Option<Sample>> {
        let t = 0.5 * (part.t0 + part.t1) + 0.5 * (part.t1 - part.t0) * x;
        let Some(k) = span.sample_point(span.map.k(t)) else { return Ok(None) };
        let t = span.map.t(k);
        if samples.iter().any(|s| s.t == t) {
            return Ok(None);
        }
        Ok(Some(Sample { t, values: (self.exact)(k)? }))
    }

    /// The parts of the interval between t0 and t1 (appended to `out`, ascending; module doc).
    fn part(&mut self, span: Span, t0: f64, t1: f64, mut samples: Vec<Sample>, depth: usize, out: &mut Vec<Part>) -> Result<()> {
        let part = Part { t0, t1, fit: None };
        self.top_up(span, &part, &mut samples)?;
        let mut support: Vec<usize> = Vec::new();
        loop {
            if samples.len() >= MAX_PART_SAMPLES {
                return self.split(span, part, samples, depth, out);
            }
            let x: Vec<f64> = samples.iter().map(|s| part.x(s.t)).collect();
            let values: Vec<Complex64> = samples.iter().flat_map(|s| s.values).collect();
            let scales: Vec<f64> = samples.iter().flat_map(|s| norm_scales(&s.values)).collect();
            let set = Samples { q: 4, points: &x, values: &values, scales: &scales };
            let Some(fit) = rational::aaa(&set, FIT_FRACTION * self.tol, MAX_SUPPORT, &support) else {
                return self.split(span, part, samples, depth, out);
            };
            let batch = choose_batch(&x, &fit.rational, reduced_fit(&set, &fit).as_ref());
            let mut agreed = self.validate(span, &part, &fit.rational, batch, &mut samples)?.0;
            let mut fit = fit;
            if agreed {
                // The fit agrees where it was tested; now its poles. Spurious ones are cleaned up
                // and the cleaned fit is tested afresh; the real parts of poles close to the part
                // are tested too (a pole between samples does not show at the samples).
                let (cleaned, poles) = rational::clean_up(&set, fit, rational::TINY_RESIDUE);
                self.spurious += cleaned.spurious_removed;
                let now: Vec<f64> = samples.iter().map(|s| part.x(s.t)).collect();
                let mut points = pole_candidates(&now, poles.as_deref().unwrap_or(&[]));
                if cleaned.spurious_removed > 0 {
                    points.extend(choose_batch(&now, &cleaned.rational, reduced_fit(&set, &cleaned).as_ref()));
                }
                fit = cleaned;
                if !points.is_empty() {
                    let (ok, solved) = self.validate(span, &part, &fit.rational, points, &mut samples)?;
                    agreed = ok && (solved > 0 || fit.spurious_removed == 0);
                }
            }
            if agreed {
                out.push(Part { fit: Some(fit.rational), ..part });
                return Ok(());
            }
            support = fit.support;
        }
    }

    /// Solve the exact sets at `points` (x of the part), add them to the samples, and say whether
    /// `fit` agrees with every one within [`VALIDATION_FRACTION`] of the tolerance, and how many
    /// were solved.
    fn validate(
        &mut self,
        span: Span,
        part: &Part,
        fit: &Barycentric,
        points: Vec<f64>,
        samples: &mut Vec<Sample>,
    ) -> Result<(bool, usize)> {
        let (mut agreed, mut solved) = (true, 0);
        let mut value = [ZERO; 4];
        for xc in points {
            let Some(new) = self.sample(span, part, xc, samples)? else { continue };
            fit.evaluate(part.x(new.t), &mut value);
            agreed &= scaled_error(&value, &new.values) <= VALIDATION_FRACTION * self.tol;
            samples.push(new);
            solved += 1;
        }
        Ok((agreed, solved))
    }

    /// Add the Chebyshev points of the part not already near a sample.
    fn top_up(&mut self, span: Span, part: &Part, samples: &mut Vec<Sample>) -> Result<()> {
        let n = INITIAL_SAMPLES;
        let nodes: Vec<f64> = (0..n).map(|j| ((2 * j + 1) as f64 * PI / (2 * n) as f64).cos()).collect();
        let existing: Vec<f64> = samples.iter().map(|s| part.x(s.t)).collect();
        for j in 0..n {
            let spacing = [j.checked_sub(1), Some(j + 1)]
                .into_iter()
                .flatten()
                .filter(|&i| i < n)
                .map(|i| (nodes[i] - nodes[j]).abs())
                .fold(f64::INFINITY, f64::min);
            if existing.iter().any(|&x| (x - nodes[j]).abs() < 0.25 * spacing) {
                continue;
            }
            if let Some(new) = self.sample(span, part, nodes[j], samples)? {
                samples.push(new);
            }
        }
        Ok(())
    }

    /// Halve the part in t, its samples shared out, or mark it exact past [`MAX_DEPTH`].
    fn split(&mut self, span: Span, part: Part, samples: Vec<Sample>, depth: usize, out: &mut Vec<Part>) -> Result<()> {
        if depth >= MAX_DEPTH {
            out.push(part);
            return Ok(());
        }
        let mid = 0.5 * (part.t0 + part.t1);
        let (left, right): (Vec<Sample>, Vec<Sample>) = samples.into_iter().partition(|s| s.t < mid);
        self.part(span, part.t0, mid, left, depth + 1, out)?;
        self.part(span, mid, part.t1, right, depth + 1, out)
    }
}

/// The fit on the support of `fit` without its last point (from the greedy's way where it was
/// computed there).
fn reduced_fit(set: &Samples, fit: &rational::Fit) -> Option<Barycentric> {
    let m = fit.support.len();
    match &fit.reduced {
        Some(r) => Some(r.clone()),
        None if m > 1 => rational::fit_on(set, &fit.support[..m - 1]).map(|f| f.rational),
        None => None,
    }
}

/// The real parts of the poles within 0.1 of the part [−1, 1] that lie inside it and away from
/// the samples (more than a tenth of their gap from either neighbour).
fn pole_candidates(x: &[f64], poles: &[Complex64]) -> Vec<f64> {
    let mut ends: Vec<f64> = std::iter::once(-1.0).chain(x.iter().copied()).chain(std::iter::once(1.0)).collect();
    ends.sort_by(|a, b| a.total_cmp(b));
    let mut out: Vec<f64> = Vec::new();
    for p in poles {
        if rational::distance_to_interval(*p) < 0.1 && p.re.abs() < 1.0 {
            let g = ends.partition_point(|&e| e <= p.re).clamp(1, ends.len() - 1) - 1;
            let (lo, hi) = (ends[g], ends[g + 1]);
            if (p.re - lo).min(hi - p.re) > 0.1 * (hi - lo) && !out.contains(&p.re) {
                out.push(p.re);
            }
        }
    }
    out
}

/// The points to evaluate next (module doc): of the candidates (gap midpoints, two points in
/// each end gap), the [`SCORED_PER_ROUND`] where `fit` and `reduced` disagree most, in distinct
/// gaps, and the midpoint of the largest gap (an end gap counted twice: its end is no sample).
/// Without `reduced`, the largest gap only.
fn choose_batch(x: &[f64], fit: &Barycentric, reduced: Option<&Barycentric>) -> Vec<f64> {
    let mut sorted = x.to_vec();
    sorted.sort_by(|a, b| a.total_cmp(b));
    sorted.dedup();
    // gap g lies between ends[g] and ends[g + 1]; gaps 0 and last are the end gaps
    let ends: Vec<f64> = std::iter::once(-1.0).chain(sorted.iter().copied()).chain(std::iter::once(1.0)).collect();
    let gaps = ends.len() - 1;
    let mut chosen: Vec<(f64, usize)> = Vec::new();
    if let Some(reduced) = reduced {
        let mut candidates: Vec<Candidate> = Vec::new();
        for g in 0..gaps {
            let (lo, hi) = (ends[g], ends[g + 1]);
            if hi - lo <= 1e-12 {
                continue;
            }
            let points: &[f64] = if g == 0 && lo < sorted[0] {
                &[hi - 0.5 * (hi - lo), hi - 0.9 * (hi - lo)]
            } else if g == gaps - 1 && hi > sorted[sorted.len() - 1] {
                &[lo + 0.5 * (hi - lo), lo + 0.9 * (hi - lo)]
            } else {
                &[0.5 * (lo + hi)]
            };
            candidates.extend(points.iter().map(|&x| Candidate { x, gap: g, score: 0.0 }));
        }
        let (mut r, mut s) = ([ZERO; 4], [ZERO; 4]);
        for c in &mut candidates {
            fit.evaluate(c.x, &mut r);
            reduced.evaluate(c.x, &mut s);
            c.score = scaled_error(&s, &r);
            if !c.score.is_finite() {
                c.score = f64::MAX;
            }
        }
        candidates.sort_by(|a, b| b.score.total_cmp(&a.score));
        for c in &candidates {
            if chosen.len() >= SCORED_PER_ROUND {
                break;
            }
            if c.score > 0.0 && !chosen.iter().any(|&(_, g)| g == c.gap) {
                chosen.push((c.x, c.gap));
            }
        }
    }
    let largest = (0..gaps).max_by(|&a, &b| {
        let width = |g: usize| (ends[g + 1] - ends[g]) * if g == 0 || g == gaps - 1 { 2.0 } else { 1.0 };
        width(a).total_cmp(&width(b))
    });
    if let Some(g) = largest {
        if !chosen.iter().any(|&(_, c)| c == g) {
            chosen.push((0.5 * (ends[g] + ends[g + 1]), g));
        }
    }
    chosen.into_iter().map(|(x, _)| x).collect()
}

impl StripApproximant {
    /// The approximant of strip `strip`'s coefficients at phase `sigma` [rad] over
    /// [k_lo, k_hi] to the tolerance `tol` (module doc). Errors of the exact theory propagate,
    /// naming the strip, σ and k.
    pub fn build(strip: &Strip, sigma: f64, settings: &AeroSettings, k_lo: f64, k_hi: f64, tol: f64) -> Result<StripApproximant> {
        Self::build_seeded(strip, sigma, settings, k_lo, k_hi, tol, &[])
    }

    /// As [`StripApproximant::build`], with exact sets already solved at k values of the
    /// caller's choice (`seeds`, e.g. those of a first direct solve): those inside [k_lo, k_hi]
    /// and outside the windows at the resonances (module doc) are used as samples (not counted
    /// in [`StripApproximant::samples`]), and the starting Chebyshev points near them are not
    /// solved.
    pub fn build_seeded(
        strip: &Strip,
        sigma: f64,
        settings: &AeroSettings,
        k_lo: f64,
        k_hi: f64,
        tol: f64,
        seeds: &[(f64, Coefficients)],
    ) -> Result<StripApproximant> {
        check_range(k_lo, k_hi, tol)?;
        if !sigma.is_finite() {
            return Err(Error::input("sigma", format!("must be finite, got {sigma}")));
        }
        let empty = |model| StripApproximant { k_lo, k_hi, model, samples: 0, seeds: 0, spurious: 0 };
        if settings.tip_loss && strip.tip_loss <= 0.0 {
            return Ok(empty(Model::NoLift));
        }
        if settings.isolated && settings.incompressible {
            return Ok(empty(Model::ClosedForm));
        }
        let mut resonances = if settings.isolated || settings.incompressible {
            Vec::new()
        } else {
            resonance_wavenumbers(strip.effective_mach(), strip.stagger, strip.spacing, sigma, k_lo, k_hi)
        };
        // The exact theory steps at HIGH_K, where the collocation count rises to HIGH_K_POINTS
        // (`Strip::coefficients`): an interval end there too, or the fit smooths the step
        // (errors of 1e-5 just below k = 2 on SR-3).
        if settings.points < HIGH_K_POINTS && k_lo < HIGH_K && HIGH_K < k_hi {
            resonances.push(HIGH_K);
        }
        // The exact theory's window at a resonance (|Δσ| < RESONANCE_TOLERANCE, where it returns
        // the limit) in k: Δσ = (dσ_res/dk) Δk, with a factor 10 to spare.
        let margin = resonance_phase_rates(strip.effective_mach(), strip.stagger, strip.spacing)
            .map_or(0.0, |rates| 10.0 * RESONANCE_TOLERANCE / rates[0].abs().min(rates[1].abs()));
        Self::fit_function(k_lo, k_hi, &resonances, margin, tol, seeds, &mut |k| {
            strip_coefficients(strip, k, sigma, settings).map_err(|e| name_strip(e, strip, sigma, k))
        })
    }

    /// The approximant of any four functions `exact`(k) over [k_lo, k_hi] with square-root
    /// branch points at `branch_points` (those inside the range are the interval ends), no sample
    /// closer than `branch_margin` to one of them, built as [`StripApproximant::build_seeded`]
    /// builds a strip's (seeds in the window of samples are used): the core of the strip's build,
    /// and what the tests on functions with known singularities call.
    pub fn fit_function(
        k_lo: f64,
        k_hi: f64,
        branch_points: &[f64],
        branch_margin: f64,
        tol: f64,
        seeds: &[(f64, Coefficients)],
        exact: &mut dyn FnMut(f64) -> Result<Coefficients>,
    ) -> Result<StripApproximant> {
        check_range(k_lo, k_hi, tol)?;
        if !(branch_margin >= 0.0 && branch_margin.is_finite()) {
            return Err(Error::input("branch_margin", format!("must be finite and ≥ 0, got {branch_margin}")));
        }
        let mut breaks = vec![k_lo];
        let mut inside: Vec<f64> = branch_points.iter().copied().filter(|&r| r > k_lo && r < k_hi).collect();
        inside.sort_by(|a, b| a.total_cmp(b));
        breaks.extend(inside);
        breaks.push(k_hi);
        breaks.dedup();
        let mut solved = 0usize;
        let mut counted = |k: f64| -> Result<[Complex64; 4]> {
            solved += 1;
            let z = parts(&exact(k)?);
            if z.iter().all(|c| c.is_finite()) {
                Ok(z)
            } else {
                Err(Error::not_converged("exact coefficients", format!("not finite at k = {k:.6e}")))
            }
        };
        let mut builder = Builder { exact: &mut counted, tol, spurious: 0 };
        let mut intervals = Vec::with_capacity(breaks.len() - 1);
        let mut used = vec![false; seeds.len()];
        for (i, w) in breaks.windows(2).enumerate() {
            let map = Map { a: w[0], b: w[1] };
            let (resonance_at_a, resonance_at_b) = (i > 0, i + 2 < breaks.len());
            let span = Span {
                map,
                lo: if resonance_at_a { map.a + branch_margin } else { map.a },
                hi: if resonance_at_b { map.b - branch_margin } else { map.b },
            };
            let mut samples: Vec<Sample> = Vec::new();
            for (i, (k, c)) in seeds.iter().enumerate() {
                if *k >= span.lo && *k <= span.hi && parts(c).iter().all(|z| z.is_finite()) && !samples.iter().any(|s| s.t == map.t(*k)) {
                    samples.push(Sample { t: map.t(*k), values: parts(c) });
                    used[i] = true;
                }
            }
            let mut parts = Vec::new();
            builder.part(span, -1.0, 1.0, samples, 0, &mut parts)?;
            intervals.push(Interval { map, resonance_at_a, resonance_at_b, parts });
        }
        let spurious = builder.spurious;
        let seeds = used.iter().filter(|&&u| u).count();
        Ok(StripApproximant { k_lo, k_hi, model: Model::Intervals(intervals), samples: solved, seeds, spurious })
    }

    /// The range [k_lo, k_hi] the approximant covers.
    pub fn range(&self) -> (f64, f64) {
        (self.k_lo, self.k_hi)
    }

    /// Exact coefficient sets solved by the build (seeds not counted).
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Seeds used as samples ([`StripApproximant::build_seeded`]).
    pub fn seeds_used(&self) -> usize {
        self.seeds
    }

    /// Support points dropped next to spurious poles during the build (`rational::clean_up`).
    pub fn spurious_poles_removed(&self) -> usize {
        self.spurious
    }

    /// Intervals (between resonances and the range ends), parts, parts marked exact, and the
    /// support points of all fits.
    pub fn layout(&self) -> (usize, usize, usize, usize) {
        match &self.model {
            Model::Intervals(iv) => {
                let parts = iv.iter().flat_map(|i| &i.parts);
                (
                    iv.len(),
                    parts.clone().count(),
                    parts.clone().filter(|p| p.fit.is_none()).count(),
                    parts.filter_map(|p| p.fit.as_ref()).map(|f| f.nodes().len()).sum(),
                )
            }
            _ => (0, 0, 0, 0),
        }
    }

    /// Where `k` falls: its interval and part, and the part's variable t. None outside the range.
    fn locate(&self, k: f64) -> Option<(&Interval, &Part, f64)> {
        let Model::Intervals(iv) = &self.model else { return None };
        let i = iv.partition_point(|v| v.map.b <= k).min(iv.len() - 1);
        let interval = &iv[i];
        let t = interval.map.t(k);
        let p = interval.parts.partition_point(|p| p.t1 <= t).min(interval.parts.len() - 1);
        Some((interval, &interval.parts[p], t))
    }

    /// The coefficients at `k`: None outside [k_lo, k_hi], in a part marked exact, and
    /// everywhere in the isolated incompressible case (the caller solves the theory); zero on a
    /// strip without lift. Exactly at a resonance wavenumber, the value of the interval above it
    /// (the coefficients are continuous there).
    pub fn coefficients(&self, k: f64) -> Option<Coefficients> {
        if !(k >= self.k_lo && k <= self.k_hi) {
            return None;
        }
        if self.model == Model::NoLift {
            return Some(ZERO_COEFFICIENTS);
        }
        let (_, part, t) = self.locate(k)?;
        let fit = part.fit.as_ref()?;
        let mut z = [ZERO; 4];
        fit.evaluate(part.x(t), &mut z);
        Some(from_parts(&z))
    }

    /// The coefficients and their derivative dC/dk at `k` (None where
    /// [`StripApproximant::coefficients`] is None; zero and zero without lift):
    /// dC/dk = (dr/dx)(dx/dt)/(dk/dt). Exactly at a resonance wavenumber (an end where
    /// dk/dt = 0 and the coefficients have a square-root cusp) the slope is unbounded: each real
    /// and imaginary part of dC/dk is returned as +∞ or −∞ by the sign of the one-sided slope
    /// from inside the interval (0 where the fit's dr/dt part is exactly 0). Exactly at k_lo or
    /// k_hi when it is not a resonance, the finite limit (d²r/dt²)/(d²k/dt²).
    pub fn coefficients_with_derivative(&self, k: f64) -> Option<(Coefficients, Coefficients)> {
        if !(k >= self.k_lo && k <= self.k_hi) {
            return None;
        }
        if self.model == Model::NoLift {
            return Some((ZERO_COEFFICIENTS, ZERO_COEFFICIENTS));
        }
        let (interval, part, t) = self.locate(k)?;
        let fit = part.fit.as_ref()?;
        let x = part.x(t);
        let dx_dt = 2.0 / (part.t1 - part.t0);
        let (mut z, mut dz, mut d2z) = ([ZERO; 4], [ZERO; 4], [ZERO; 4]);
        let at_end = (t == -1.0 && part.t0 == -1.0) || (t == 1.0 && part.t1 == 1.0);
        if !at_end {
            fit.evaluate_with_derivatives(x, &mut z, &mut dz, None);
            let (dk_dt, _) = interval.map.slopes(t);
            let scale = dx_dt / dk_dt;
            return Some((from_parts(&z), from_parts(&dz.map(|d| d * scale))));
        }
        let resonance = if t == -1.0 { interval.resonance_at_a } else { interval.resonance_at_b };
        if resonance {
            fit.evaluate_with_derivatives(x, &mut z, &mut dz, None);
            let unbounded = |v: f64| if v == 0.0 { 0.0 } else { v.signum() * f64::INFINITY };
            let slope = dz.map(|d| Complex64::new(unbounded(d.re), unbounded(d.im)));
            return Some((from_parts(&z), from_parts(&slope)));
        }
        fit.evaluate_with_derivatives(x, &mut z, &mut dz, Some(&mut d2z));
        let (_, d2k_dt2) = interval.map.slopes(t);
        let scale = dx_dt * dx_dt / d2k_dt2;
        Some((from_parts(&z), from_parts(&d2z.map(|d| d * scale))))
    }

    /// The flat form (for moving an approximant between Web Workers):
    /// [tag, version, kind (0 no lift, 1 closed form, 2 fitted), k_lo, k_hi, samples, seeds,
    /// spurious, intervals], then per interval [a, b, resonance at a (0/1), resonance at b,
    /// parts], per part [t0, t1, m (0: exact)] and per support point
    /// [x_j, Re w_j, Im w_j, Re f_j1, Im f_j1, …, Im f_j4].
    pub fn to_flat(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.size_bytes() / 8);
        let (kind, intervals): (f64, &[Interval]) = match &self.model {
            Model::NoLift => (0.0, &[]),
            Model::ClosedForm => (1.0, &[]),
            Model::Intervals(iv) => (2.0, iv),
        };
        out.extend([FLAT_TAG, FLAT_VERSION, kind, self.k_lo, self.k_hi, self.samples as f64, self.seeds as f64, self.spurious as f64]);
        out.push(intervals.len() as f64);
        for iv in intervals {
            out.extend([iv.map.a, iv.map.b, iv.resonance_at_a as u8 as f64, iv.resonance_at_b as u8 as f64, iv.parts.len() as f64]);
            for p in &iv.parts {
                out.extend([p.t0, p.t1, p.fit.as_ref().map_or(0, |f| f.nodes().len()) as f64]);
                if let Some(f) = &p.fit {
                    for (j, &x) in f.nodes().iter().enumerate() {
                        out.extend([x, f.weights()[j].re, f.weights()[j].im]);
                        out.extend(f.values()[4 * j..4 * j + 4].iter().flat_map(|z| [z.re, z.im]));
                    }
                }
            }
        }
        out
    }

    /// Size of the flat form in bytes ([`StripApproximant::to_flat`]).
    pub fn size_bytes(&self) -> usize {
        let numbers = HEADER
            + match &self.model {
                Model::Intervals(iv) => iv
                    .iter()
                    .map(|i| {
                        INTERVAL_HEADER
                            + i.parts
                                .iter()
                                .map(|p| PART_HEADER + p.fit.as_ref().map_or(0, |f| SUPPORT_NUMBERS * f.nodes().len()))
                                .sum::<usize>()
                    })
                    .sum(),
                _ => 0,
            };
        8 * numbers
    }

    /// The approximant of a flat form ([`StripApproximant::to_flat`]). Every count, length, end
    /// and number is checked: a buffer that is not a valid flat form gives an error, never a panic.
    pub fn from_flat(data: &[f64]) -> Result<StripApproximant> {
        let mut r = Reader { data, pos: 0 };
        if r.number("tag")? != FLAT_TAG {
            return Err(flat_error("not an approximant (wrong tag)"));
        }
        if r.number("version")? != FLAT_VERSION {
            return Err(flat_error("unknown version"));
        }
        let kind = r.count("kind", 2)?;
        let (k_lo, k_hi) = (r.number("k_lo")?, r.number("k_hi")?);
        if !(k_lo > 0.0 && k_hi > k_lo) {
            return Err(flat_error(format!("range [{k_lo}, {k_hi}] is not 0 < k_lo < k_hi")));
        }
        let (samples, seeds, spurious) = (r.count("samples", usize::MAX)?, r.count("seeds", usize::MAX)?, r.count("spurious", usize::MAX)?);
        let n_intervals = r.count("intervals", r.remaining() / INTERVAL_HEADER)?;
        let model = match kind {
            0 | 1 if n_intervals != 0 => return Err(flat_error("an approximant without a fit has no intervals")),
            0 => Model::NoLift,
            1 => Model::ClosedForm,
            _ => {
                if n_intervals == 0 {
                    return Err(flat_error("a fitted approximant needs at least one interval"));
                }
                let mut intervals = Vec::with_capacity(n_intervals);
                let mut previous_b = k_lo;
                for i in 0..n_intervals {
                    let (a, b) = (r.number("interval start")?, r.number("interval end")?);
                    if a != previous_b || b <= a || (i + 1 == n_intervals && b != k_hi) {
                        return Err(flat_error(format!("interval {i} [{a}, {b}] does not continue the range")));
                    }
                    previous_b = b;
                    let (resonance_at_a, resonance_at_b) = (r.count("resonance flag", 1)? == 1, r.count("resonance flag", 1)? == 1);
                    let n_parts = r.count("parts", r.remaining() / PART_HEADER)?;
                    if n_parts == 0 {
                        return Err(flat_error(format!("interval {i} has no parts")));
                    }
                    let mut parts = Vec::with_capacity(n_parts);
                    let mut previous_t1 = -1.0;
                    for p in 0..n_parts {
                        let (t0, t1) = (r.number("part start")?, r.number("part end")?);
                        if t0 != previous_t1 || !(t1 > t0 && t1 <= 1.0) || (p + 1 == n_parts && t1 != 1.0) {
                            return Err(flat_error(format!("part {p} of interval {i} [{t0}, {t1}] does not continue [−1, 1]")));
                        }
                        previous_t1 = t1;
                        let m = r.count("support points", r.remaining() / SUPPORT_NUMBERS)?;
                        let fit = if m == 0 { None } else { Some(read_fit(&mut r, m)?) };
                        parts.push(Part { t0, t1, fit });
                    }
                    intervals.push(Interval { map: Map { a, b }, resonance_at_a, resonance_at_b, parts });
                }
                Model::Intervals(intervals)
            }
        };
        if r.remaining() != 0 {
            return Err(flat_error(format!("{} numbers left over", r.remaining())));
        }
        Ok(StripApproximant { k_lo, k_hi, model, samples, seeds, spurious })
    }
}

fn check_range(k_lo: f64, k_hi: f64, tol: f64) -> Result<()> {
    if !(k_lo > 0.0 && k_lo.is_finite()) {
        return Err(Error::input("k_lo", format!("must be finite and > 0, got {k_lo}")));
    }
    if !(k_hi > k_lo && k_hi.is_finite()) {
        return Err(Error::input("k_hi", format!("must be finite and above k_lo = {k_lo}, got {k_hi}")));
    }
    if !(tol > 0.0 && tol.is_finite()) {
        return Err(Error::input("tol", format!("must be finite and > 0, got {tol}")));
    }
    Ok(())
}

/// Tag of the flat form (its first number).
pub const FLAT_TAG: f64 = 1_346_586_960.0;
/// Version of the flat form.
pub const FLAT_VERSION: f64 = 1.0;
const HEADER: usize = 9;
const INTERVAL_HEADER: usize = 5;
const PART_HEADER: usize = 3;
const SUPPORT_NUMBERS: usize = 11;

fn flat_error(message: impl Into<String>) -> Error {
    Error::input("approximant", format!("flat form: {}", message.into()))
}

/// Reads a flat form number by number, checking each.
struct Reader<'a> {
    data: &'a [f64],
    pos: usize,
}

impl Reader<'_> {
    fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }

    /// The next number, which must be finite.
    fn number(&mut self, what: &str) -> Result<f64> {
        let Some(&v) = self.data.get(self.pos) else { return Err(flat_error(format!("ends before the {what}"))) };
        if !v.is_finite() {
            return Err(flat_error(format!("the {what} is not finite ({v})")));
        }
        self.pos += 1;
        Ok(v)
    }

    /// The next number as a count in 0 ..= `max`.
    fn count(&mut self, what: &str, max: usize) -> Result<usize> {
        let v = self.number(what)?;
        if !(v >= 0.0 && v.fract() == 0.0 && v <= max as f64 && v <= 9.007_199_254_740_992e15) {
            return Err(flat_error(format!("the {what} is {v}, not a count in 0 … {max}")));
        }
        Ok(v as usize)
    }
}

fn read_fit(r: &mut Reader, m: usize) -> Result<Barycentric> {
    let (mut nodes, mut weights, mut values) = (Vec::with_capacity(m), Vec::with_capacity(m), Vec::with_capacity(4 * m));
    for _ in 0..m {
        nodes.push(r.number("support point")?);
        weights.push(Complex64::new(r.number("weight")?, r.number("weight")?));
        for _ in 0..4 {
            values.push(Complex64::new(r.number("value")?, r.number("value")?));
        }
    }
    if nodes.iter().any(|x| x.abs() > 1.0) {
        return Err(flat_error("a support point lies outside [−1, 1]"));
    }
    if weights.iter().all(|w| *w == ZERO) {
        return Err(flat_error("all weights of a fit are zero"));
    }
    Ok(Barycentric::new(4, nodes, weights, values))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn theta_map_round_trips_and_is_accurate_at_the_ends() {
        let map = Map { a: 0.7, b: 1.9 };
        for i in 0..=200 {
            let t = -1.0 + 2.0 * i as f64 / 200.0;
            assert!((map.t(map.k(t)) - t).abs() < 1e-12, "t = {t}");
        }
        // 1e-12 (relative) from each end: k − a is resolved, not rounded to zero
        for (k, end) in [(0.7 * (1.0 + 1e-12), 0.7), (1.9 * (1.0 - 1e-12), 1.9)] {
            let t = map.t(k);
            assert!(t.abs() < 1.0);
            assert!(((map.k(t) - end) - (k - end)).abs() <= 1e-3 * (k - end).abs());
        }
        assert_eq!(map.t(0.7), -1.0);
        assert_eq!(map.t(1.9), 1.0);
    }
}
