//! The WebAssembly API of the page (`www/main.js`): a thin translator.
//!
//! Every function takes the case as `source`: either a preset name (`sr3`, `uniform-beam`,
//! `goland`) or the JSON text of a case file. It parses the case, calls `crate::studies`, and hands
//! the result back through serde-wasm-bindgen (`Serializer::json_compatible()`, so maps are plain
//! objects and `None` is `null`). The `draw_*` functions take a canvas element id plus such a
//! result and draw it with plotters on the canvas. No physics here beyond unit conversion:
//! errors of the core (`crate::Error`) become JS exceptions carrying the core's message.

mod plot;

use crate::case::{self, Case, Operating};
use crate::studies::{self, Campbell, FiberSweep, ModesReport};
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// Crate version (shown in the page footer).
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// Names of the shipped presets, the default first.
#[wasm_bindgen]
pub fn preset_names() -> Vec<String> {
    case::PRESET_NAMES.iter().map(|s| s.to_string()).collect()
}

/// What the page needs to know about a case before it computes anything.
#[derive(Debug, Serialize, Deserialize)]
pub struct CaseInfo {
    pub name: String,
    pub description: String,
    /// Built of one material, so the fibre sweep can be varied (`Case::has_material`).
    pub has_material: bool,
    /// A propeller line (true) or a fixed wing (false).
    pub rotating: bool,
    /// Fibre sweep of the case file [deg].
    pub fiber_deg: f64,
    /// Rotor speed [rpm] at the low and high end of the operating line (0 for a wing).
    pub rpm_min: f64,
    pub rpm_max: f64,
    /// Number of modes reported.
    pub modes: usize,
}

/// Rotor speed [rpm] at flight Mach `mach` on a propeller line of advance ratio J = πV/(ΩR):
/// Ω = πV/(J R), rpm = 60 Ω / (2π). Unit conversion of the operating line only.
fn line_rpm(c: &Case, mach: f64) -> f64 {
    match c.operating {
        Operating::Propeller { advance_ratio, speed_of_sound, .. } => {
            let v = mach * speed_of_sound;
            let omega = std::f64::consts::PI * v / (advance_ratio * c.blade.tip_radius);
            omega * 60.0 / (2.0 * std::f64::consts::PI)
        }
        Operating::Wing { .. } => 0.0,
    }
}

/// Parse `source`: JSON text if it starts with `{`, a preset name otherwise.
fn load(source: &str) -> Result<Case, JsError> {
    let s = source.trim();
    let r = if s.starts_with('{') { Case::from_json(s) } else { case::preset(s) };
    r.map_err(err)
}

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    value.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(err)
}

fn from_js<T: for<'de> Deserialize<'de>>(value: JsValue, what: &str) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

/// `CaseInfo` of `source` (also validates it: a bad case throws with the offending key named).
#[wasm_bindgen]
pub fn case_info(source: &str) -> Result<JsValue, JsError> {
    let c = load(source)?;
    let (rpm_min, rpm_max) = match c.operating {
        Operating::Propeller { mach_min, mach_max, .. } => (line_rpm(&c, mach_min), line_rpm(&c, mach_max)),
        Operating::Wing { .. } => (0.0, 0.0),
    };
    to_js(&CaseInfo {
        name: c.name.clone(),
        description: c.description.clone(),
        has_material: c.has_material(),
        rotating: c.is_rotating(),
        fiber_deg: c.blade.fiber_deg,
        rpm_min,
        rpm_max,
        modes: c.analysis.modes,
    })
}

/// The case as pretty JSON (for the page's case editor and "download case").
#[wasm_bindgen]
pub fn case_json(source: &str) -> Result<String, JsError> {
    Ok(load(source)?.to_json())
}

/// `studies::modes_at`: natural modes at fibre sweep `fiber_deg` [deg] and rotor speed `rpm`.
#[wasm_bindgen]
pub fn modes_at(source: &str, fiber_deg: f64, rpm: f64) -> Result<JsValue, JsError> {
    let c = load(source)?;
    to_js(&studies::modes_at(&c, fiber_deg, rpm).map_err(err)?)
}

/// `studies::fiber_sweep`: frequencies from `from` to `to` [deg] in steps of `step` [deg] at `rpm`.
#[wasm_bindgen]
pub fn fiber_sweep(source: &str, from: f64, to: f64, step: f64, rpm: f64) -> Result<JsValue, JsError> {
    let c = load(source)?;
    to_js(&studies::fiber_sweep(&c, from, to, step, rpm).map_err(err)?)
}

/// `studies::campbell`: frequencies from 0 to `rpm_max` in `steps` steps at fibre sweep `fiber_deg`.
#[wasm_bindgen]
pub fn campbell(source: &str, fiber_deg: f64, rpm_max: f64, steps: usize) -> Result<JsValue, JsError> {
    let c = load(source)?;
    to_js(&studies::campbell(&c, fiber_deg, rpm_max, steps).map_err(err)?)
}

/// Draw a `fiber_sweep` result on canvas `canvas_id`, with the current fibre sweep `marker_deg`
/// marked by a vertical line (NaN: no marker).
#[wasm_bindgen]
pub fn draw_fiber_sweep(canvas_id: &str, sweep: JsValue, marker_deg: f64) -> Result<(), JsError> {
    let s: FiberSweep = from_js(sweep, "fiber sweep data")?;
    plot::fiber_sweep(canvas_id, &s, marker_deg).map_err(err)
}

/// Draw a `campbell` result on canvas `canvas_id` with the engine-order lines 1P, 2P, …;
/// `marker_rpm` (NaN: none) marks a rotor speed, e.g. the one of the fibre-sweep plot.
#[wasm_bindgen]
pub fn draw_campbell(canvas_id: &str, campbell: JsValue, marker_rpm: f64) -> Result<(), JsError> {
    let c: Campbell = from_js(campbell, "Campbell data")?;
    plot::campbell(canvas_id, &c, marker_rpm).map_err(err)
}

/// Draw a `modes_at` result (frequencies of the modes at one setting) on canvas `canvas_id`;
/// `title` is the chart caption (used for a fixed wing, where a Campbell diagram does not apply).
#[wasm_bindgen]
pub fn draw_modes(canvas_id: &str, report: JsValue, title: &str) -> Result<(), JsError> {
    let r: ModesReport = from_js(report, "modes data")?;
    plot::modes(canvas_id, &r, title).map_err(err)
}

/// Clear canvas `canvas_id` and write `title` and `message` on it (a plot that does not apply).
#[wasm_bindgen]
pub fn draw_message(canvas_id: &str, title: &str, message: &str) -> Result<(), JsError> {
    plot::message(canvas_id, title, message).map_err(err)
}
