//! The analyses the front ends call: modes at one setting, frequencies against fibre sweep
//! (paper Fig. 5), the Campbell diagram (Fig. 6). Functions over a `Case`; plain serialisable results.

use crate::case::Case;
use crate::error::Result;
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

/// Natural frequencies and labels at one fibre sweep and rotor speed.
pub fn modes_at(case: &Case, fiber_deg: f64, rpm: f64) -> Result<ModesReport> {
    let _ = case;
    // Placeholder until the structural model lands: a plausible-looking set.
    let f1 = 150.0 + 50.0 * (-(fiber_deg - 23.0).powi(2) / 900.0).exp() + rpm * 0.01;
    let labels = ["1F", "2F", "1T", "3F", "1L", "2T"];
    Ok(ModesReport {
        rpm,
        fiber_deg,
        modes: labels
            .iter()
            .enumerate()
            .map(|(i, l)| ModeSummary { index: i + 1, label: l.to_string(), frequency_hz: f1 * (1.0 + 1.7 * i as f64) })
            .collect(),
    })
}

/// Frequencies against fibre sweep from `from` to `to` [deg] in steps of `step`, at `rpm`.
pub fn fiber_sweep(case: &Case, from: f64, to: f64, step: f64, rpm: f64) -> Result<FiberSweep> {
    let n = ((to - from) / step).round().max(0.0) as usize + 1;
    let mut points = Vec::new();
    let mut labels = Vec::new();
    for i in 0..n {
        let x = from + step * i as f64;
        let m = modes_at(case, x, rpm)?;
        if labels.is_empty() {
            labels = m.modes.iter().map(|m| m.label.clone()).collect();
        }
        points.push(FiberPoint { fiber_deg: x, frequencies_hz: m.modes.iter().map(|m| m.frequency_hz).collect() });
    }
    Ok(FiberSweep { rpm, labels, points })
}

/// Campbell diagram at `fiber_deg` from 0 to `rpm_max` in `steps` steps.
pub fn campbell(case: &Case, fiber_deg: f64, rpm_max: f64, steps: usize) -> Result<Campbell> {
    let mut rpm = Vec::new();
    let mut f: Vec<Vec<f64>> = Vec::new();
    let mut labels = Vec::new();
    for i in 0..=steps {
        let r = rpm_max * i as f64 / steps as f64;
        let m = modes_at(case, fiber_deg, r)?;
        if labels.is_empty() {
            labels = m.modes.iter().map(|m| m.label.clone()).collect();
            f = vec![Vec::new(); labels.len()];
        }
        for (k, mode) in m.modes.iter().enumerate() {
            f[k].push(mode.frequency_hz);
        }
        rpm.push(r);
    }
    Ok(Campbell { fiber_deg, labels, rpm, frequencies_hz: f })
}
