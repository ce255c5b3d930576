//! The teaching panel: C′(k) of the isolated airfoil and the cascade coefficients of one section
//! against σ.

use super::*;

/// `studies::lift_deficiency`: C′(k) of the isolated airfoil at flight Mach numbers `machs`, `points`
/// reduced frequencies log-spaced from `k_min` to `k_max`.
#[wasm_bindgen]
pub fn lift_deficiency(machs: Vec<f64>, k_min: f64, k_max: f64, points: usize) -> Result<JsValue, JsError> {
    to_js(&studies::lift_deficiency(&machs, k_min, k_max, points).map_err(err)?)
}

/// `studies::section_vs_phase`: the cascade coefficients of the section nearest `radius_m` [m] at
/// flight Mach `mach` and reduced frequency `k`, at `points` σ from −180° to 180°.
#[wasm_bindgen]
pub fn section_vs_phase(source: &str, mach: f64, radius_m: f64, k: f64, points: usize) -> Result<JsValue, JsError> {
    let c = load_problem(source)?;
    to_js(&studies::section_vs_phase(&c, mach, radius_m, k, points).map_err(err)?)
}

/// The radii [m] of the aerodynamic strips the section plot uses (`section_vs_phase` takes the
/// strip nearest the radius asked for), at the top of the operating line: the page's section
/// selector lists these, so that it and the plot title name the same radius. Empty for a case
/// without a cascade (a fixed wing, a structural benchmark).
#[wasm_bindgen]
pub fn section_radii(source: &str) -> Result<Vec<f64>, JsError> {
    let c = load(source)?;
    if !c.is_rotating() || !c.has_aerodynamics() {
        return Ok(Vec::new());
    }
    let p = c.to_problem().map_err(err)?;
    let Some(top) = operating_line(&p).pop() else { return Ok(Vec::new()) };
    let (strips, _) = crate::flutter::aero_line::strips_at(&p, &p.strip_layout(), &top).map_err(err)?;
    Ok(strips.iter().map(|s| s.radius).collect())
}

pub(crate) type LiftDeficiencyData = studies::LiftDeficiency;

pub(crate) type SectionData = studies::SectionVsPhase;

/// Draw a `lift_deficiency` result: Re C′ (solid) and Im C′ (dashed) against k, `log_k` for a
/// logarithmic k axis; the curve of Mach `highlight_mach` is drawn bold (NaN: none).
#[wasm_bindgen]
pub fn draw_lift_deficiency(canvas_id: &str, data: JsValue, log_k: bool, highlight_mach: f64) -> Result<(), JsError> {
    let d: LiftDeficiencyData = from_js(data, "lift-deficiency data")?;
    canvas::draw(canvas_id, Figure::LiftDeficiency { data: d, log_k, highlight_mach }).map_err(err)
}

/// Draw a `section_vs_phase` result: |L_h|, |L_δ|, |M_h|, |M_δ| (`parts` = "abs") or the real and
/// imaginary parts of one coefficient (`parts` = "l_h", "l_delta", "m_h", "m_delta") against σ,
/// with the acoustic resonances marked.
#[wasm_bindgen]
pub fn draw_section_vs_phase(canvas_id: &str, data: JsValue, parts: &str) -> Result<(), JsError> {
    let d: SectionData = from_js(data, "section data")?;
    canvas::draw(canvas_id, Figure::SectionVsPhase { data: d, parts: parts.to_string() }).map_err(err)
}
