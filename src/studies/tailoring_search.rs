//! A tailoring search with frequency placement (docs/method/tailoring-search.md): over the fibre
//! sweep Λ_F, the design with the latest flutter onset at the margin damping whose natural
//! frequencies at the design rotor speed all keep a set margin from the engine orders.
//!
//! * **Objective** ([`Candidate::rank`]): a complete "no flutter" at the margin damping beats any
//!   onset; between two of them the one needing the least structural damping wins (the V-g
//!   estimate of the margin solve); otherwise the later onset Mach. A search left incomplete
//!   counts only as far as it is known (its onset, else the first Mach without a converged root):
//!   never better than what was solved.
//! * **Constraints** ([`placement`]): every tracked mode's frequency f at the design rotor speed
//!   at least `margin` away from each engine order n·Ω/2π, |f − nΩ/2π| ≥ margin · nΩ/2π, and
//!   optionally f_1F ≥ `min_flap_hz`.
//! * **Method** ([`search`]): every point of a coarse grid, then a pattern search from the best
//!   feasible point (and from the best point regardless of the constraints): the two neighbours at
//!   half the step, the better one kept, the step halved down to the resolution. The result is
//!   never worse than the best feasible grid point, since a move is taken only to a better point.

use crate::error::{Error, Result};
use crate::flutter::{AeroEvaluation, FlutterSession, Verdict};
use crate::problem::Problem;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// What the search looks for and where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchSettings {
    /// The fibre sweep range [deg] and its coarse grid step [deg].
    pub from_deg: f64,
    pub to_deg: f64,
    pub step_deg: f64,
    /// The pattern search stops below this step [deg].
    pub resolution_deg: f64,
    /// The least relative distance of a natural frequency from an engine order (0.1: ±10 %).
    pub frequency_margin: f64,
    /// The engine orders n (the lines n·Ω/2π of the Campbell diagram).
    pub orders: Vec<u32>,
    /// The design rotor speed [rpm] (the frequencies are placed there).
    pub rpm: f64,
    /// A lower bound on the first flap frequency [Hz], if any.
    pub min_flap_hz: Option<f64>,
}

/// How the natural frequencies at the design rotor speed sit against the constraints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    pub frequencies_hz: Vec<f64>,
    pub labels: Vec<String>,
    /// The nearest (mode label, engine order, relative distance |f − nΩ/2π|/(nΩ/2π)).
    pub closest: Option<(String, u32, f64)>,
    /// The constraints a design breaks, in words (empty: feasible).
    pub violations: Vec<String>,
}

/// One evaluated fibre angle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    pub fiber_deg: f64,
    pub feasible: bool,
    pub placement: Placement,
    /// The verdict and onset flight Mach with every mode's structural damping at the margin level.
    pub verdict: Verdict,
    pub onset_mach: Option<f64>,
    /// Mode and σ of that onset.
    pub onset_mode: Option<usize>,
    pub onset_sigma_deg: Option<f64>,
    /// The V-g estimate of the structural damping the line needs on top of the margin level's.
    pub required_damping_estimate: Option<f64>,
    /// The lowest flight Mach at which a search found no converged root (an incomplete solve).
    pub first_unknown_mach: Option<f64>,
}

impl Candidate {
    /// The objective as a sortable pair: (how late the line is known to be free of flutter,
    /// −required damping); larger is better. A complete no-flutter is +∞ in its first part.
    pub fn rank(&self) -> (f64, f64) {
        let known = match (self.verdict, self.onset_mach) {
            (Verdict::NoFlutter, None) => f64::INFINITY,
            (_, Some(m)) => m.min(self.first_unknown_mach.unwrap_or(f64::INFINITY)),
            (_, None) => self.first_unknown_mach.unwrap_or(0.0),
        };
        (known, -self.required_damping_estimate.unwrap_or(0.0))
    }

    /// Whether this candidate is better than `other` by the objective alone.
    pub fn better_than(&self, other: &Candidate) -> bool {
        let (a, b) = (self.rank(), other.rank());
        a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)) == Ordering::Greater
    }
}

/// What the search found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchResult {
    pub settings: SearchSettings,
    /// The best feasible design (`None`: no evaluated angle meets the constraints).
    pub optimum: Option<Candidate>,
    /// The best design regardless of the frequency constraints.
    pub unconstrained: Option<Candidate>,
    /// Every evaluated angle, in order of the fibre sweep.
    pub candidates: Vec<Candidate>,
    /// Flutter solves spent (one per evaluated angle).
    pub evaluations: usize,
}

/// The placement of `frequencies_hz` (modes named `labels`) at rotor speed `rpm` against
/// `settings` (docs/method/tailoring-search.md §2).
pub fn placement(frequencies_hz: &[f64], labels: &[String], settings: &SearchSettings) -> Placement {
    let shaft_hz = settings.rpm / 60.0;
    let mut closest: Option<(String, u32, f64)> = None;
    let mut violations = Vec::new();
    for (f, label) in frequencies_hz.iter().zip(labels) {
        for &n in &settings.orders {
            let line = f64::from(n) * shaft_hz;
            if line <= 0.0 {
                continue;
            }
            let d = (f - line).abs() / line;
            if closest.as_ref().is_none_or(|c| d < c.2) {
                closest = Some((label.clone(), n, d));
            }
            if d < settings.frequency_margin {
                violations.push(format!("{label} at {f:.1} Hz is {:.1} % from {n}P ({line:.1} Hz)", 100.0 * d));
            }
        }
    }
    if let Some(min) = settings.min_flap_hz {
        match frequencies_hz.iter().zip(labels).find(|(_, l)| l.as_str() == "1F") {
            Some((f, _)) if *f < min => violations.push(format!("1F at {f:.1} Hz is below {min:.1} Hz")),
            None => violations.push("no 1F mode to hold above the minimum flap frequency".to_string()),
            _ => {}
        }
    }
    Placement { frequencies_hz: frequencies_hz.to_vec(), labels: labels.to_vec(), closest, violations }
}

/// The search itself, over any evaluation (docs/method/tailoring-search.md §3): `evaluate` at
/// every point of the grid `from…to` in steps of `step`, then pattern steps from the best
/// feasible and the best point down to `resolution`. Each angle is evaluated once.
pub fn search(
    from: f64,
    to: f64,
    step: f64,
    resolution: f64,
    evaluate: &mut dyn FnMut(f64) -> Result<Candidate>,
) -> Result<(Vec<Candidate>, Option<Candidate>, Option<Candidate>)> {
    let valid = from.is_finite() && to >= from && step > 0.0 && resolution > 0.0 && (to - from) / step <= 360.0;
    if !valid {
        return Err(Error::input("search", "need from ≤ to, step > 0, resolution > 0 and at most 361 grid angles"));
    }
    let mut done: Vec<Candidate> = Vec::new();
    let mut at = |x: f64, done: &mut Vec<Candidate>| -> Result<Candidate> {
        if let Some(c) = done.iter().find(|c| (c.fiber_deg - x).abs() < 1e-9) {
            return Ok(c.clone());
        }
        let c = evaluate(x)?;
        done.push(c.clone());
        Ok(c)
    };
    let n = ((to - from) / step + 1e-9).floor() as usize;
    for i in 0..=n {
        at(from + step * i as f64, &mut done)?;
    }
    let best = |done: &[Candidate], feasible_only: bool| {
        done.iter().filter(|c| c.feasible || !feasible_only).fold(None::<Candidate>, |b, c| match b {
            Some(b) if !c.better_than(&b) => Some(b),
            _ => Some(c.clone()),
        })
    };
    for feasible_only in [true, false] {
        let Some(mut x) = best(&done, feasible_only) else { continue };
        let mut h = step / 2.0;
        while h >= resolution * (1.0 - 1e-9) {
            for y in [x.fiber_deg - h, x.fiber_deg + h] {
                if y < from - 1e-9 || y > to + 1e-9 {
                    continue;
                }
                let c = at(y, &mut done)?;
                if (c.feasible || !feasible_only) && c.better_than(&x) {
                    x = c;
                }
            }
            h /= 2.0;
        }
    }
    done.sort_by(|a, b| a.fiber_deg.total_cmp(&b.fiber_deg));
    let (optimum, unconstrained) = (best(&done, true), best(&done, false));
    Ok((done, optimum, unconstrained))
}

/// The search for `problem` (docs/method/tailoring-search.md): each candidate the modes at the
/// design rotor speed (`studies::modes_at`) and a flutter solve at the margin damping on the
/// session's approximants (built first).
pub fn tailoring_search(problem: &Problem, settings: &SearchSettings) -> Result<SearchResult> {
    if !(settings.frequency_margin >= 0.0 && settings.frequency_margin < 1.0) {
        return Err(Error::input("--margin", "the frequency margin must lie in 0 … 1 (0.1: ±10 %)"));
    }
    crate::error::require_finite("--rpm", settings.rpm)?;
    let session = FlutterSession::new(problem)?;
    session.build_all_approximants()?;
    let phases: Vec<usize> = (0..session.db.sigmas.len()).collect();
    let margin = problem.settings.margin_damping;
    let mut evaluations = 0;
    let mut evaluate = |fiber: f64| -> Result<Candidate> {
        evaluations += 1;
        let modes = super::modes_at(problem, fiber, settings.rpm)?;
        let (f, l): (Vec<f64>, Vec<String>) = modes.modes.iter().map(|m| (m.frequency_hz, m.label.clone())).unzip();
        let placement = placement(&f, &l, settings);
        let sol = session.solve_phases_at_damping(fiber, &phases, margin, AeroEvaluation::Approximant)?;
        Ok(Candidate {
            fiber_deg: fiber,
            feasible: placement.violations.is_empty(),
            placement,
            verdict: sol.verdict,
            onset_mach: sol.onset.map(|o| o.mach),
            onset_mode: sol.onset.map(|o| o.mode),
            onset_sigma_deg: sol.onset.map(|o| o.sigma_deg),
            required_damping_estimate: sol.required_damping_estimate(),
            first_unknown_mach: sol.completeness.first_unknown_mach,
        })
    };
    let (candidates, optimum, unconstrained) =
        search(settings.from_deg, settings.to_deg, settings.step_deg, settings.resolution_deg, &mut evaluate)?;
    Ok(SearchResult { settings: settings.clone(), optimum, unconstrained, candidates, evaluations })
}
