//! The analyses the front ends call: modes at one setting, frequencies against fibre sweep
//! (paper Fig. 5), the Campbell diagram (Fig. 6). Functions over a `Case`; plain serialisable results.

use crate::case::Case;
use crate::error::{Error, Result};
use crate::structure::modes::track;
use crate::structure::{continue_equilibrium, linearise, natural_modes, BladeModel, Equilibrium, LinearSystem, Mode, NewtonSettings};
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// One natural mode as reported to the user.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeSummary {
    /// 1-based mode number in ascending frequency.
    pub index: usize,
    /// Dominant content: `1F`, `2F`, `1L`, `1T`, `1E` (flap, lag, torsion, extension).
    pub label: String,
    pub frequency_hz: f64,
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
}

/// `propflutter campbell`: frequencies against rotor speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Campbell {
    pub fiber_deg: f64,
    pub labels: Vec<String>,
    pub rpm: Vec<f64>,
    /// `frequencies_hz[mode][point]`.
    pub frequencies_hz: Vec<Vec<f64>>,
}

/// Rotor speed in rad/s from rpm, rejecting non-finite or negative values.
pub fn omega_from_rpm(rpm: f64) -> Result<f64> {
    if !rpm.is_finite() || rpm < 0.0 {
        return Err(Error::input("rpm", format!("must be a finite, non-negative rotor speed, got {rpm}")));
    }
    if rpm > 1.0e6 {
        return Err(Error::input("rpm", format!("{rpm} rpm is beyond any rotor; expected below 10⁶")));
    }
    Ok(rpm * std::f64::consts::PI / 30.0)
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
pub fn modal_state(case: &Case, fiber_deg: f64, omega: f64, count: usize, start: Option<&Equilibrium>) -> Result<ModalState> {
    let model = BladeModel::from_case(case, fiber_deg)?;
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
    modes.iter().enumerate().map(|(i, m)| ModeSummary { index: i + 1, label: m.label.clone(), frequency_hz: m.frequency_hz() }).collect()
}

/// Natural frequencies and labels at one fibre sweep and rotor speed.
pub fn modes_at(case: &Case, fiber_deg: f64, rpm: f64) -> Result<ModesReport> {
    let omega = omega_from_rpm(rpm)?;
    let st = modal_state(case, fiber_deg, omega, case.analysis.modes, None)?;
    Ok(ModesReport { rpm, fiber_deg, modes: summaries(&st.modes) })
}

/// Extra modes computed beyond those reported, so that a tracked mode can be found again when
/// another one crosses it.
const TRACKING_SPARE: usize = 3;

/// Follows the first `count` modes along a sweep by modal assurance (MAC); returns, per tracked
/// curve, its label (at the first point) and its frequencies.
struct Tracker {
    count: usize,
    labels: Vec<String>,
    shapes: Vec<DVector<f64>>,
    curves: Vec<Vec<f64>>,
}

impl Tracker {
    fn new(count: usize) -> Self {
        Tracker { count, labels: Vec::new(), shapes: Vec::new(), curves: vec![Vec::new(); count] }
    }
    fn push(&mut self, st: &ModalState) {
        let modes = &st.modes;
        let order: Vec<usize> = if self.shapes.is_empty() {
            self.labels = modes.iter().take(self.count).map(|m| m.label.clone()).collect();
            (0..self.count.min(modes.len())).collect()
        } else {
            track(&st.system.mass, &self.shapes, modes)
        };
        self.shapes = order.iter().map(|&j| modes[j].shape.clone()).collect();
        for (k, &j) in order.iter().enumerate() {
            self.curves[k].push(modes[j].frequency_hz());
        }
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
pub fn fiber_sweep(case: &Case, from: f64, to: f64, step: f64, rpm: f64) -> Result<FiberSweep> {
    let omega = omega_from_rpm(rpm)?;
    let fibers = sweep_values("fiber", from, to, step)?;
    let count = case.analysis.modes;
    let mut tracker = Tracker::new(count);
    let mut previous: Option<Equilibrium> = None;
    for &x in &fibers {
        let st = modal_state(case, x, omega, count + TRACKING_SPARE, previous.as_ref())?;
        tracker.push(&st);
        previous = Some(st.equilibrium);
    }
    let points = fibers
        .iter()
        .enumerate()
        .map(|(i, &x)| FiberPoint { fiber_deg: x, frequencies_hz: tracker.curves.iter().map(|c| c[i]).collect() })
        .collect();
    Ok(FiberSweep { rpm, labels: tracker.labels, points })
}

/// Campbell diagram at `fiber_deg` from rest to `rpm_max` in `steps` equal steps (paper Fig. 6),
/// each steady state continued from the previous one, modes tracked by MAC.
pub fn campbell(case: &Case, fiber_deg: f64, rpm_max: f64, steps: usize) -> Result<Campbell> {
    omega_from_rpm(rpm_max)?;
    if steps == 0 || steps > 1000 {
        return Err(Error::input("steps", format!("must lie in 1 … 1000, got {steps}")));
    }
    let count = case.analysis.modes;
    let model = BladeModel::from_case(case, fiber_deg)?;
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
    Ok(Campbell { fiber_deg, labels: tracker.labels, rpm, frequencies_hz: tracker.curves })
}
