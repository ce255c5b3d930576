//! The structural studies and their figures: natural frequencies, the fibre sweep, the Campbell
//! diagram and the mode shapes, their tables in the display units.

use super::*;

/// `studies::modes_at`: natural modes at fibre sweep `fiber_deg` [deg] and rotor speed `rpm`.
#[wasm_bindgen]
pub fn modes_at(source: &str, fiber_deg: f64, rpm: f64) -> Result<JsValue, JsError> {
    let c = load_problem(source)?;
    to_js(&studies::modes_at(&c, fiber_deg, rpm).map_err(err)?)
}

/// `studies::fiber_sweep`: frequencies from `from` to `to` [deg] in steps of `step` [deg] at `rpm`.
#[wasm_bindgen]
pub fn fiber_sweep(source: &str, from: f64, to: f64, step: f64, rpm: f64) -> Result<JsValue, JsError> {
    let c = load_problem(source)?;
    to_js(&studies::fiber_sweep(&c, from, to, step, rpm).map_err(err)?)
}

/// `studies::campbell`: frequencies from 0 to `rpm_max` in `steps` steps at fibre sweep `fiber_deg`.
#[wasm_bindgen]
pub fn campbell(source: &str, fiber_deg: f64, rpm_max: f64, steps: usize) -> Result<JsValue, JsError> {
    let c = load_problem(source)?;
    to_js(&studies::campbell(&c, fiber_deg, rpm_max, steps).map_err(err)?)
}

/// The names of a `fiber_sweep` result's curves at the computed angle nearest `fiber_deg` (the
/// page names modes at the slider's angle: plot, CSV).
#[wasm_bindgen]
pub fn fiber_sweep_labels(sweep: JsValue, fiber_deg: f64) -> Result<Vec<String>, JsError> {
    let s: FiberSweep = from_js(sweep, "fiber sweep data")?;
    Ok(s.labels_near(fiber_deg))
}

/// The fibre plot's CSV table in the display `units` (`{columns, rows}`), the modes named at
/// `fiber_deg` as the plot names them.
#[wasm_bindgen]
pub fn fiber_sweep_table(sweep: JsValue, fiber_deg: f64, units: JsValue) -> Result<JsValue, JsError> {
    let s: FiberSweep = from_js(sweep, "fiber sweep data")?;
    to_js(&plot::fiber_sweep_table(&s, fiber_deg, units_of(units)?))
}

/// The Campbell diagram's CSV table in the display `units`, the modes named at `rpm`.
#[wasm_bindgen]
pub fn campbell_table(campbell: JsValue, rpm: f64, units: JsValue) -> Result<JsValue, JsError> {
    let c: Campbell = from_js(campbell, "Campbell data")?;
    to_js(&plot::campbell_table(&c, rpm, units_of(units)?))
}

/// The natural frequencies at rest (a `modes_at` result) as a CSV table in the display `units`.
#[wasm_bindgen]
pub fn modes_table(modes: JsValue, units: JsValue) -> Result<JsValue, JsError> {
    let m: studies::ModesReport = from_js(modes, "modes data")?;
    to_js(&plot::modes_table(&m, units_of(units)?))
}

/// The names of a `campbell` result's curves at the computed rotor speed nearest `rpm`.
#[wasm_bindgen]
pub fn campbell_labels(campbell: JsValue, rpm: f64) -> Result<Vec<String>, JsError> {
    let c: Campbell = from_js(campbell, "Campbell data")?;
    Ok(c.labels_near(rpm))
}

/// Draw a `fiber_sweep` result on canvas `canvas_id`, with the current fibre sweep `marker_deg`
/// marked by a vertical line (NaN: no marker).
#[wasm_bindgen]
pub fn draw_fiber_sweep(canvas_id: &str, sweep: JsValue, marker_deg: f64, units: JsValue) -> Result<(), JsError> {
    let s: FiberSweep = from_js(sweep, "fiber sweep data")?;
    canvas::draw(canvas_id, Figure::FiberSweep { sweep: s, marker_deg, units: units_of(units)? }).map_err(err)
}

/// Draw a `campbell` result on canvas `canvas_id` with the engine-order lines 1P, 2P, …;
/// `marker_rpm` (NaN: none) marks a rotor speed, e.g. the one of the fibre-sweep plot.
#[wasm_bindgen]
pub fn draw_campbell(canvas_id: &str, campbell: JsValue, marker_rpm: f64, units: JsValue) -> Result<(), JsError> {
    let c: Campbell = from_js(campbell, "Campbell data")?;
    canvas::draw(canvas_id, Figure::Campbell { campbell: c, marker_rpm, units: units_of(units)? }).map_err(err)
}

/// Draw a `modes_at` result (frequencies of the modes at one setting) on canvas `canvas_id`;
/// `title` is the chart caption (used for a fixed wing, where a Campbell diagram does not apply).
#[wasm_bindgen]
pub fn draw_modes(canvas_id: &str, report: JsValue, title: &str, units: JsValue) -> Result<(), JsError> {
    let r: ModesReport = from_js(report, "modes data")?;
    canvas::draw(canvas_id, Figure::Modes { report: r, title: title.to_string(), units: units_of(units)? }).map_err(err)
}

/// Clear canvas `canvas_id` and write `title` and `message` on it (a plot that does not apply).
#[wasm_bindgen]
pub fn draw_message(canvas_id: &str, title: &str, message: &str) -> Result<(), JsError> {
    canvas::draw(canvas_id, Figure::Message { title: title.to_string(), text: message.to_string() }).map_err(err)
}

/// `studies::mode_shapes`: the first `count` mode shapes at fibre sweep `fiber_deg` and `rpm`.
#[wasm_bindgen]
pub fn mode_shapes(source: &str, fiber_deg: f64, rpm: f64, count: usize) -> Result<JsValue, JsError> {
    let c = load_problem(source)?;
    to_js(&studies::mode_shapes(&c, fiber_deg, rpm, count).map_err(err)?)
}

pub(crate) type ModeShapesData = studies::ModeShapes;

/// Draw a `mode_shapes` result (paper Fig. 14): per mode v, w, φ·c/2 and u along the span, each
/// scaled by `scale` (the animation's sin ωt; 1 for the still picture).
#[wasm_bindgen]
pub fn draw_mode_shapes(canvas_id: &str, data: JsValue, scale: f64, units: JsValue) -> Result<(), JsError> {
    let d: ModeShapesData = from_js(data, "mode-shape data")?;
    canvas::draw(canvas_id, Figure::ModeShapes { data: d, scale, units: units_of(units)? }).map_err(err)
}
