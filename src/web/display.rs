//! Display units, the figures' registry (texts, SVG, plot areas), the CSV writer and the cascade
//! benchmark.

use super::*;

/// CSV text of a table (`columns`, `rows` of numbers, texts, flags or null) under `#` lines
/// `meta`, written as the CLI writes its `--csv` (`figures::tables::csv_text`: numbers to 6
/// significant digits).
#[wasm_bindgen]
pub fn csv_text(meta: Vec<String>, columns: Vec<String>, rows: JsValue) -> Result<String, JsError> {
    let rows: Vec<Vec<serde_json::Value>> = from_js(rows, "table rows")?;
    Ok(plot::tables::csv_text(&meta, &columns, &rows))
}

/// One CSV cell as [`csv_text`] writes it (the page's `#` lines quote numbers so).
#[wasm_bindgen]
pub fn csv_cell(value: JsValue) -> Result<String, JsError> {
    let v: serde_json::Value = from_js(value, "table cell")?;
    Ok(plot::tables::csv_cell(&v))
}

/// The page's display units, `{rotor, freq, damp}`: rotor speed `rpm` or `rad/s`, frequency `hz`
/// or `rad/s`, damping `re_p` (Re p [1/s]), `ratio` (ζ = −Re p/|p|) or `g` (g = 2 Re p/|p|,
/// NASTRAN's V-g convention). Every drawing call and read-out takes them (conversion only).
#[derive(Debug, Deserialize)]
struct UnitsSpec {
    rotor: String,
    freq: String,
    damp: String,
}

pub(super) fn units_of(value: JsValue) -> Result<plot::Units, JsError> {
    let u: UnitsSpec = from_js(value, "display units")?;
    Ok(plot::Units {
        rotor_rad_s: match u.rotor.as_str() {
            "rpm" => false,
            "rad/s" => true,
            o => return Err(JsError::new(&format!("rotor speed unit must be rpm or rad/s, got “{o}”"))),
        },
        frequency_rad_s: match u.freq.as_str() {
            "hz" => false,
            "rad/s" => true,
            o => return Err(JsError::new(&format!("frequency unit must be hz or rad/s, got “{o}”"))),
        },
        damping: match u.damp.as_str() {
            "re_p" => plot::Damping::ReP,
            "ratio" => plot::Damping::Ratio,
            "g" => plot::Damping::G,
            o => return Err(JsError::new(&format!("damping must be re_p, ratio or g, got “{o}”"))),
        },
    })
}

/// The unit texts of `units` (axis titles, symbols, the damping formula and its unstable sign, the
/// engine-order formula) for the page's captions, labels and read-outs.
#[wasm_bindgen]
pub fn unit_labels(units: JsValue) -> Result<JsValue, JsError> {
    to_js(&units_of(units)?.labels())
}

/// Rotor speed `rpm` in the display unit of `units`.
#[wasm_bindgen]
pub fn rotor_display(rpm: f64, units: JsValue) -> Result<f64, JsError> {
    Ok(units_of(units)?.rotor(rpm))
}

/// A rotor speed `value` given in the display unit of `units`, in rpm.
#[wasm_bindgen]
pub fn rotor_to_rpm(value: f64, units: JsValue) -> Result<f64, JsError> {
    Ok(units_of(units)?.rotor_to_rpm(value))
}

/// Rotor speed `rpm` as text with its display unit ("8754 rpm", "916.7 rad/s").
#[wasm_bindgen]
pub fn rotor_text(rpm: f64, units: JsValue) -> Result<String, JsError> {
    Ok(units_of(units)?.rotor_text(rpm))
}

/// Frequency `hz` as text with its display unit ("123.4 Hz", "775 rad/s").
#[wasm_bindgen]
pub fn frequency_text(hz: f64, units: JsValue) -> Result<String, JsError> {
    Ok(units_of(units)?.frequency_text(hz))
}

/// The projector mode: every later drawing scales its texts, line widths and margins by `factor`
/// (1 … 2; 1 is the normal page). The page redraws every plot after setting it.
#[wasm_bindgen]
pub fn set_presentation(factor: f64) {
    plot::set_presentation(factor);
}

/// The width [CSS px] of the PNG/CSV buttons over the top right of each canvas (0: the page shows
/// them above the canvas): titles shrink to clear it.
#[wasm_bindgen]
pub fn set_title_reserve(css_px: f64) {
    plot::set_title_reserve(css_px);
}

/// The texts (title, axis titles, notes, onset label) of the last drawing on canvas `canvas_id`
/// (the browser test reads them to check the units).
#[wasm_bindgen]
pub fn plot_texts(canvas_id: &str) -> Vec<String> {
    plot::texts(canvas_id)
}

/// The last figure drawn on canvas `canvas_id`, drawn again as an SVG document at the canvas's CSS
/// size (for the page's SVG export); an error naming the canvas if nothing was drawn there yet.
#[wasm_bindgen]
pub fn plot_svg(canvas_id: &str) -> Result<String, JsError> {
    canvas::svg(canvas_id).map_err(err)
}

/// The last plot area of canvas `canvas_id` for hover read-outs: [left, right, top, bottom] in
/// backing pixels and [x at left, x at right, y at bottom, y at top] in the plot's display units
/// (empty if the canvas holds no chart). A linear map; the page inverts it.
#[wasm_bindgen]
pub fn plot_coords(canvas_id: &str) -> Vec<f64> {
    plot::coords(canvas_id).map(|c| c.to_vec()).unwrap_or_default()
}

/// One cascade coefficient set (`cascade_coefficients`) for the browser benchmark: M, k, σ [deg],
/// stagger ξ [deg], s/c and N collocation points; returns Re L_h (so the call cannot be elided).
#[wasm_bindgen]
pub fn cascade_set(mach: f64, k: f64, sigma_deg: f64, stagger_deg: f64, spacing: f64, points: usize) -> Result<f64, JsError> {
    let p = crate::aero::cascade::CascadeParams {
        mach,
        reduced_frequency: k,
        interblade_phase: sigma_deg.to_radians(),
        stagger: stagger_deg.to_radians(),
        spacing,
        isolated: false,
        points,
    };
    Ok(crate::aero::cascade::cascade_coefficients(&p).map_err(err)?.coefficients.l_h.re)
}
