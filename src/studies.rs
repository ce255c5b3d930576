//! The analyses the front ends call: modes at one setting, frequencies against fibre sweep
//! (paper Fig. 5), the Campbell diagram (Fig. 6). Functions over a [`Problem`] (the domain data,
//! `input` converts the case file into it); plain serialisable results.

pub mod reproduction;
pub mod tailoring_search;

use crate::error::{Error, Result};
use crate::problem::Problem;
use crate::structure::tracking::{labels_nearest, ModeTracker, TRACKING_SPARE};
use crate::structure::{continue_equilibrium, linearise, natural_modes, BladeModel, Equilibrium, LinearSystem, Mode, NewtonSettings};
use serde::{Deserialize, Serialize};

/// One natural mode as reported to the user.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeSummary {
    /// 1-based mode number in ascending frequency.
    pub index: usize,
    /// Dominant content: `1F`, `2F`, `1L`, `1T`, `1E` (flap, lag, torsion, extension).
    pub label: String,
    pub frequency_hz: f64,
    /// Kinetic-energy shares of lead, flap, torsion and extension; the torsion share of a flap
    /// mode (and the flap share of a torsion mode) is its bending–torsion coupling.
    pub content: crate::structure::modes::ModeContent,
}

/// `propflutter modes`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModesReport {
    pub rpm: f64,
    pub fiber_deg: f64,
    pub modes: Vec<ModeSummary>,
}

/// One point of a fibre sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FiberPoint {
    pub fiber_deg: f64,
    /// Frequencies [Hz] of the tracked modes (same order at every point: curves do not swap).
    pub frequencies_hz: Vec<f64>,
}

/// `propflutter fiber-sweep`: frequencies against fibre sweep, modes tracked by modal assurance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FiberSweep {
    pub rpm: f64,
    /// Label of each tracked curve (taken at the first point).
    pub labels: Vec<String>,
    pub points: Vec<FiberPoint>,
    /// `labels_at[i][k]`: the name of tracked curve k at point i (its mode's own label there, as
    /// `modes_at` names it), so that a curve can be named at any fibre angle (the page: at the
    /// slider's). Empty in files written before it existed.
    #[serde(default)]
    pub labels_at: Vec<Vec<String>>,
}

/// `propflutter campbell`: frequencies against rotor speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Campbell {
    pub fiber_deg: f64,
    pub labels: Vec<String>,
    pub rpm: Vec<f64>,
    /// `frequencies_hz[mode][point]`.
    pub frequencies_hz: Vec<Vec<f64>>,
    /// `labels_at[point][mode]`: the name of each tracked curve at each rotor speed (as
    /// `FiberSweep::labels_at`).
    #[serde(default)]
    pub labels_at: Vec<Vec<String>>,
}

impl FiberSweep {
    /// The names of the tracked curves at the computed fibre angle nearest `fiber_deg` (the
    /// page names modes at the slider's angle); `labels` where `labels_at` is missing.
    pub fn labels_near(&self, fiber_deg: f64) -> Vec<String> {
        labels_nearest(&self.labels, &self.labels_at, self.points.iter().map(|p| p.fiber_deg), fiber_deg)
    }
}

impl Campbell {
    /// The names of the tracked curves at the computed rotor speed nearest `rpm`.
    pub fn labels_near(&self, rpm: f64) -> Vec<String> {
        labels_nearest(&self.labels, &self.labels_at, self.rpm.iter().copied(), rpm)
    }
}

/// Rotor speed in rad/s from rpm, rejecting non-finite or negative values.
pub fn omega_from_rpm(rpm: f64) -> Result<f64> {
    if !rpm.is_finite() || rpm < 0.0 {
        return Err(Error::input("rpm", format!("must be a finite, non-negative rotor speed, got {rpm}")));
    }
    if rpm > 1.0e6 {
        return Err(Error::input(
            "rpm",
            format!("{rpm:.0} rpm ({:.0} rad/s) is beyond any rotor; expected below 10⁶ rpm", crate::units::rpm_to_rad_s(rpm)),
        ));
    }
    Ok(crate::units::rpm_to_rad_s(rpm))
}

/// The blade linearised about its steady state at one fibre sweep and rotor speed, with its modes.
#[derive(Debug, Clone)]
pub struct ModalState {
    pub model: BladeModel,
    pub equilibrium: Equilibrium,
    pub system: LinearSystem,
    pub modes: Vec<Mode>,
}

/// Steady state (continued from `start` when given), linearisation and the lowest `count` modes.
pub fn modal_state(problem: &Problem, fiber_deg: f64, omega: f64, count: usize, start: Option<&Equilibrium>) -> Result<ModalState> {
    let model = problem.blade_model(fiber_deg)?;
    modal_state_of(model, omega, count, start)
}

/// As [`modal_state`] for a model already built.
pub fn modal_state_of(model: BladeModel, omega: f64, count: usize, start: Option<&Equilibrium>) -> Result<ModalState> {
    let equilibrium = continue_equilibrium(&model, start, omega, None, &NewtonSettings::default())?;
    let system = linearise(&model, &equilibrium);
    let modes = natural_modes(&system, count)?;
    Ok(ModalState { model, equilibrium, system, modes })
}

fn summaries(modes: &[Mode]) -> Vec<ModeSummary> {
    modes
        .iter()
        .enumerate()
        .map(|(i, m)| ModeSummary { index: i + 1, label: m.label.clone(), frequency_hz: m.frequency_hz(), content: m.content })
        .collect()
}

/// Natural frequencies and labels at one fibre sweep and rotor speed.
pub fn modes_at(problem: &Problem, fiber_deg: f64, rpm: f64) -> Result<ModesReport> {
    let omega = omega_from_rpm(rpm)?;
    let st = modal_state(problem, fiber_deg, omega, problem.settings.modes, None)?;
    Ok(ModesReport { rpm, fiber_deg, modes: summaries(&st.modes) })
}

/// Follows the first `count` modes along a sweep ([`ModeTracker`]) and keeps, per followed
/// curve, its frequencies.
struct Tracker {
    modes: ModeTracker,
    curves: Vec<Vec<f64>>,
    /// Per point, the label of each tracked curve's mode there.
    labels_at: Vec<Vec<String>>,
}

impl Tracker {
    fn new(count: usize) -> Self {
        Tracker { modes: ModeTracker::new(count), curves: vec![Vec::new(); count], labels_at: Vec::new() }
    }
    fn push(&mut self, st: &ModalState) {
        let order = self.modes.next(&st.system.mass, &st.modes);
        for (k, &j) in order.iter().enumerate() {
            self.curves[k].push(st.modes[j].frequency_hz());
        }
        self.labels_at.push(order.iter().map(|&j| st.modes[j].label.clone()).collect());
    }
}

fn sweep_values(field: &str, from: f64, to: f64, step: f64) -> Result<Vec<f64>> {
    for (name, v) in [("from", from), ("to", to), ("step", step)] {
        if !v.is_finite() {
            return Err(Error::input(format!("{field}.{name}"), format!("must be a finite number, got {v}")));
        }
    }
    if step <= 0.0 {
        return Err(Error::input(format!("{field}.step"), "must be positive"));
    }
    if to < from {
        return Err(Error::input(format!("{field}.to"), "must not be below `from`"));
    }
    let n = ((to - from) / step + 1e-9).floor() as usize + 1;
    if n > 2001 {
        return Err(Error::input(format!("{field}.step"), format!("gives {n} points; at most 2001 are allowed")));
    }
    Ok((0..n).map(|i| from + step * i as f64).collect())
}

/// Frequencies against fibre sweep from `from` to `to` [deg] in steps of `step`, at `rpm`
/// (paper Fig. 5), modes tracked by MAC so that curves do not swap.
pub fn fiber_sweep(problem: &Problem, from: f64, to: f64, step: f64, rpm: f64) -> Result<FiberSweep> {
    let omega = omega_from_rpm(rpm)?;
    let fibers = sweep_values("fiber", from, to, step)?;
    let count = problem.settings.modes;
    let mut tracker = Tracker::new(count);
    let mut previous: Option<Equilibrium> = None;
    for &x in &fibers {
        let st = modal_state(problem, x, omega, count + TRACKING_SPARE, previous.as_ref())?;
        tracker.push(&st);
        previous = Some(st.equilibrium);
    }
    let points = fibers
        .iter()
        .enumerate()
        .map(|(i, &x)| FiberPoint { fiber_deg: x, frequencies_hz: tracker.curves.iter().map(|c| c[i]).collect() })
        .collect();
    Ok(FiberSweep { rpm, labels: tracker.modes.labels, points, labels_at: tracker.labels_at })
}

/// Campbell diagram at `fiber_deg` from rest to `rpm_max` in `steps` equal steps (paper Fig. 6),
/// each steady state continued from the previous one, modes tracked by MAC.
pub fn campbell(problem: &Problem, fiber_deg: f64, rpm_max: f64, steps: usize) -> Result<Campbell> {
    omega_from_rpm(rpm_max)?;
    if steps == 0 || steps > 1000 {
        return Err(Error::input("steps", format!("must lie in 1 … 1000, got {steps}")));
    }
    let count = problem.settings.modes;
    let model = problem.blade_model(fiber_deg)?;
    let mut tracker = Tracker::new(count);
    let mut rpm = Vec::with_capacity(steps + 1);
    let mut previous: Option<Equilibrium> = None;
    for i in 0..=steps {
        let r = rpm_max * i as f64 / steps as f64;
        let st = modal_state_of(model.clone(), omega_from_rpm(r)?, count + TRACKING_SPARE, previous.as_ref())?;
        tracker.push(&st);
        previous = Some(st.equilibrium);
        rpm.push(r);
    }
    Ok(Campbell { fiber_deg, labels: tracker.modes.labels, rpm, frequencies_hz: tracker.curves, labels_at: tracker.labels_at })
}

/// Cascade coefficients of one blade section against interblade phase (teaching panel):
/// the strip at radius `radius` of the problem's operating line at flight Mach `mach` (stagger, s/c,
/// effective Mach M₀cos Λ from the steady momentum solution), reduced frequency `k`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SectionVsPhase {
    pub radius: f64,
    pub effective_mach: f64,
    pub stagger_deg: f64,
    pub spacing: f64,
    pub reduced_frequency: f64,
    pub sigma_deg: Vec<f64>,
    /// [re, im] per σ.
    pub l_h: Vec<[f64; 2]>,
    pub l_delta: Vec<[f64; 2]>,
    pub m_h: Vec<[f64; 2]>,
    pub m_delta: Vec<[f64; 2]>,
    /// σ [deg] of the acoustic resonances (cut-on boundaries) in (−180, 180].
    pub resonance_deg: Vec<f64>,
}

/// See [`SectionVsPhase`]; `points` σ values from −180° to 180°.
pub fn section_vs_phase(problem: &Problem, mach: f64, radius: f64, k: f64, points: usize) -> Result<SectionVsPhase> {
    use crate::aero::cascade::{cascade_coefficients, resonance_phases, CascadeParams};
    if !(2..=2000).contains(&points) {
        return Err(Error::input("points", format!("must lie in 2 … 2000, got {points}")));
    }
    crate::error::require_positive("k", k)?;
    let layout = problem.strip_layout();
    if !problem.is_rotating() {
        return Err(Error::input("operating.kind", "the cascade panel needs a propeller case"));
    }
    crate::error::require_positive("mach", mach)?;
    // The section's inflow comes from the momentum solution of the whole blade, which needs every
    // station subsonic: said in terms of the flight Mach asked for, not of a station the panel
    // does not list.
    if let Some((_, r, m_eff)) = problem.supersonic_station(mach) {
        let limit =
            problem.subsonic_mach_limit().map_or(String::new(), |l| format!(" (at most {:.3} here)", (l * 1000.0).floor() / 1000.0));
        return Err(Error::input(
            "mach",
            format!("at flight Mach {mach} the blade is supersonic at r = {r:.3} m (M₀cos Λ = {m_eff:.3} ≥ 1), and this section's inflow comes from the whole blade's momentum solution: choose a lower flight Mach{limit}"),
        ));
    }
    let p = crate::flutter::operating::point_at_mach(problem, mach);
    let (strips, _) = crate::flutter::aero_line::strips_at(problem, &layout, &p)?;
    let strip = strips
        .iter()
        .min_by(|a, b| (a.radius - radius).abs().total_cmp(&(b.radius - radius).abs()))
        .ok_or_else(|| Error::input("radius", "no strips"))?;
    let mut out = SectionVsPhase {
        radius: strip.radius,
        effective_mach: strip.effective_mach(),
        stagger_deg: strip.stagger.to_degrees(),
        spacing: strip.spacing,
        reduced_frequency: k,
        sigma_deg: Vec::new(),
        l_h: Vec::new(),
        l_delta: Vec::new(),
        m_h: Vec::new(),
        m_delta: Vec::new(),
        resonance_deg: resonance_phases(strip.effective_mach(), k, strip.stagger, strip.spacing).iter().map(|s| s.to_degrees()).collect(),
    };
    for i in 0..points {
        let sigma_deg = -180.0 + 360.0 * i as f64 / (points - 1) as f64;
        let r = cascade_coefficients(&CascadeParams {
            mach: strip.effective_mach(),
            reduced_frequency: k,
            interblade_phase: sigma_deg.to_radians(),
            stagger: strip.stagger,
            spacing: strip.spacing,
            isolated: false,
            points: crate::aero::cascade::COLLOCATION_POINTS,
        })?;
        let c = r.coefficients;
        out.sigma_deg.push(sigma_deg);
        out.l_h.push([c.l_h.re, c.l_h.im]);
        out.l_delta.push([c.l_delta.re, c.l_delta.im]);
        out.m_h.push([c.m_h.re, c.m_h.im]);
        out.m_delta.push([c.m_delta.re, c.m_delta.im]);
    }
    Ok(out)
}

/// C′(k) = −L_h/(2πik) − ik/2 of the isolated airfoil for each Mach number (paper Fig. 2).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LiftDeficiency {
    pub k: Vec<f64>,
    pub mach: Vec<f64>,
    /// `c_prime[mach][k]` = [re, im].
    pub c_prime: Vec<Vec<[f64; 2]>>,
}

pub fn lift_deficiency(machs: &[f64], k_min: f64, k_max: f64, points: usize) -> Result<LiftDeficiency> {
    crate::error::require_positive("k_min", k_min)?;
    crate::error::require_positive("k_max", k_max)?;
    if k_max <= k_min || !(2..=500).contains(&points) || machs.is_empty() || machs.len() > 10 {
        return Err(Error::input("k", "need k_min < k_max, 2 … 500 points and 1 … 10 Mach numbers"));
    }
    let k: Vec<f64> = (0..points).map(|i| k_min * (k_max / k_min).powf(i as f64 / (points - 1) as f64)).collect();
    let mut c_prime = Vec::new();
    for &m in machs {
        let curve = crate::aero::cascade::c_prime_curve(m, &k)?;
        c_prime.push(curve.iter().map(|c| [c.re, c.im]).collect());
    }
    Ok(LiftDeficiency { k, mach: machs.to_vec(), c_prime })
}

/// One mode's shape along the span (paper Fig. 14).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ModeShape {
    pub label: String,
    pub frequency_hz: f64,
    /// Lead v, flap w, elongation u at the nodes, divided by the largest translation of the mode.
    pub lead: Vec<f64>,
    pub flap: Vec<f64>,
    pub elongation: Vec<f64>,
    /// Torsion φ at the nodes as the leading-edge displacement φ·c/2 (semichord at that radius),
    /// divided by the same largest translation.
    pub torsion: Vec<f64>,
    /// Bending–torsion coupling: the smaller of the flap and torsion kinetic-energy shares over
    /// their sum (0: pure bending or pure torsion, 0.5: equal parts).
    pub coupling: f64,
    pub content: crate::structure::modes::ModeContent,
}

/// Mode shapes of the first `count` modes at a fibre sweep and rotor speed.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ModeShapes {
    pub fiber_deg: f64,
    pub rpm: f64,
    /// Node radii [m], root to tip.
    pub radius: Vec<f64>,
    pub modes: Vec<ModeShape>,
}

pub fn mode_shapes(problem: &Problem, fiber_deg: f64, rpm: f64, count: usize) -> Result<ModeShapes> {
    use crate::structure::assembly::{NODE_PHI, NODE_U, NODE_V, NODE_W};
    if count == 0 || count > 8 * problem.elements {
        return Err(Error::input("count", format!("must lie in 1 … {}", 8 * problem.elements)));
    }
    let omega = omega_from_rpm(rpm)?;
    let st = modal_state(problem, fiber_deg, omega, count, None)?;
    let radius = st.model.node_radius.clone();
    let semichord: Vec<f64> = radius.iter().map(|&r| 0.5 * st.model.aero_section(r).chord).collect();
    let modes = st
        .modes
        .iter()
        .map(|m| {
            let at = |node: usize, off: usize| if node == 0 { 0.0 } else { m.shape[8 * (node - 1) + off] };
            let n = radius.len();
            let lead: Vec<f64> = (0..n).map(|k| at(k, NODE_V)).collect();
            let flap: Vec<f64> = (0..n).map(|k| at(k, NODE_W)).collect();
            let elongation: Vec<f64> = (0..n).map(|k| at(k, NODE_U)).collect();
            let torsion: Vec<f64> = (0..n).map(|k| at(k, NODE_PHI) * semichord[k]).collect();
            let scale = lead.iter().chain(&flap).chain(&elongation).chain(&torsion).fold(0.0f64, |a, v| a.max(v.abs())).max(1e-300);
            let norm = |v: Vec<f64>| v.into_iter().map(|x| x / scale).collect::<Vec<_>>();
            let c = m.content;
            ModeShape {
                label: m.label.clone(),
                frequency_hz: m.frequency_hz(),
                lead: norm(lead),
                flap: norm(flap),
                elongation: norm(elongation),
                torsion: norm(torsion),
                coupling: c.flap.min(c.torsion) / (c.flap + c.torsion).max(1e-300),
                content: c,
            }
        })
        .collect();
    Ok(ModeShapes { fiber_deg, rpm, radius, modes })
}
