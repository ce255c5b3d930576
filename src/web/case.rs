//! The case as the page sees it: what it shows of a case before computing (`case_info`), the
//! design form and Model panel edits, the case file at the slider's fibre sweep.

use super::*;

/// What the page needs to know about a case before it computes anything.
#[derive(Debug, Serialize, Deserialize)]
pub struct CaseInfo {
    pub name: String,
    pub description: String,
    /// The case's data are a stand-in (`stand_in` in the case file).
    pub stand_in: bool,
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
    /// Number of blades B (interblade phases σ = 360°·n/B, n = 0 … B−1).
    pub blades: usize,
    /// Radii of the blade's stations [m] (the teaching panel's section selector).
    pub station_radii_m: Vec<f64>,
    /// Tip radius R [m] (`blade.tip_radius`; the last station may lie inboard of it), for r/R.
    pub tip_radius_m: f64,
    /// The operating line: the points of the flutter solution.
    pub line: Vec<LinePoint>,
    /// The modelling choices of the case (the Model panel).
    pub model: crate::input::ModelSetting,
    /// `analysis.margin_damping` ζ_m: the margin level of the read-out and the required-damping plot.
    pub margin_damping: f64,
    /// False for a blade that starts at the rotation axis (a station at r ≤ 0, `uniform-beam`):
    /// the momentum theory and the strips need r > 0, so the case is a structural benchmark without
    /// an aerodynamic model and the page does not set up a flutter solution.
    pub aerodynamics: bool,
    /// The values and valid ranges of the page's Design form (`design_info`).
    pub design: DesignInfo,
    /// When the top of the line leaves the subsonic theory: the warning naming
    /// `operating.mach_max` (`Problem::line_cut`); the line above ends at its last subsonic point.
    pub line_cut: Option<String>,
}

/// What the Design form shows of a case: its current values (the form's fields) and the ranges the
/// core accepts for the edit (`Case::with_design`, `Case::validate`).
#[derive(Debug, Serialize, Deserialize)]
pub struct DesignInfo {
    /// A propeller line (J, β₀.₇₅ and the Mach range apply) or a fixed wing.
    pub propeller: bool,
    pub blades: usize,
    pub advance_ratio: Option<f64>,
    pub pitch_075_deg: Option<f64>,
    pub mach_min: Option<f64>,
    pub mach_max: Option<f64>,
    /// The lamina constants (None: the case gives section properties directly).
    pub material: Option<crate::material::Orthotropic>,
    /// The key of `material_list()` entry equal to `material`, if any.
    pub material_key: Option<String>,
    /// Largest thickness factor: t/c ≤ 0.5 at every station built of the material.
    pub thickness_scale_max: Option<f64>,
    /// Largest factor on tan Λ: |Λ| < 80° at every station (None: no swept station).
    pub sweep_scale_max: Option<f64>,
    /// Largest flight Mach with the effective Mach M₀cos Λ below 1 at every station
    /// (`Problem::subsonic_mach_limit`), rounded down to 3 decimals: the top of a line solved
    /// whole (above it the line is solved up to its last subsonic point).
    pub mach_max_limit: Option<f64>,
    /// The case's laminate (`blade.laminate`; None: one fibre angle) and its notation, for the
    /// layup editor.
    pub laminate: Option<crate::input::LaminateSpec>,
    pub layup_notation: Option<String>,
}

fn design_info(c: &Case) -> DesignInfo {
    use crate::input::Operating;
    let (advance_ratio, pitch_075_deg, mach_min, mach_max) = match &c.operating {
        Operating::Propeller { advance_ratio, pitch_075_deg, mach_min, mach_max, .. } => {
            (Some(*advance_ratio), Some(*pitch_075_deg), Some(*mach_min), Some(*mach_max))
        }
        _ => (None, None, None, None),
    };
    let material = c.blade.material;
    let material_key =
        material.and_then(|m| crate::material::material_library().iter().find(|n| n.constants == m).map(|n| n.key.to_string()));
    let tc = c.blade.stations.iter().filter(|s| s.section.is_none()).map(|s| s.thickness_ratio).fold(0.0_f64, f64::max);
    let tan = c.blade.stations.iter().map(|s| s.sweep_deg.to_radians().tan().abs()).fold(0.0_f64, f64::max);
    let mach_max_limit = c.to_problem().ok().and_then(|p| p.subsonic_mach_limit()).map(|m| (m * 1000.0).floor() / 1000.0);
    DesignInfo {
        propeller: mach_max.is_some(),
        blades: c.blade.blades,
        advance_ratio,
        pitch_075_deg,
        mach_min,
        mach_max,
        material,
        material_key,
        thickness_scale_max: (tc > 0.0).then(|| 0.5 / tc),
        sweep_scale_max: (tan > 1e-12).then(|| 80f64.to_radians().tan() / tan),
        mach_max_limit,
        laminate: c.blade.laminate.clone(),
        layup_notation: c.blade.laminate.as_ref().map(crate::input::layup_notation),
    }
}

/// The page's material list (`material::material_library`), each with its constants and source.
#[wasm_bindgen]
pub fn material_list() -> Result<JsValue, JsError> {
    to_js(&crate::material::material_library())
}

/// `source` with the design form's edit `edit` (`DesignEdit`), as pretty JSON.
#[wasm_bindgen]
pub fn apply_design(source: &str, edit: JsValue) -> Result<String, JsError> {
    let d: crate::input::DesignEdit = from_js(edit, "design")?;
    Ok(load(source)?.with_design(&d).map_err(err)?.to_json())
}

/// `source` with the Model panel's choices `model` (`ModelSetting`), as pretty JSON.
#[wasm_bindgen]
pub fn apply_model(source: &str, model: JsValue) -> Result<String, JsError> {
    let m: crate::input::ModelSetting = from_js(model, "model")?;
    Ok(load(source)?.with_model(&m).map_err(err)?.to_json())
}

/// One point of the operating line, as shown in the page.
#[derive(Debug, Serialize, Deserialize)]
pub struct LinePoint {
    pub speed_m_s: f64,
    pub mach: f64,
    pub rpm: f64,
}

/// `CaseInfo` of `source` (also validates it: a bad case throws with the offending key named).
#[wasm_bindgen]
pub fn case_info(source: &str) -> Result<JsValue, JsError> {
    let c = load(source)?;
    let problem = c.to_problem().map_err(err)?;
    let line = operating_line(&problem);
    // Rotor speed at the first and last point of the line (0 for a wing).
    let rpm_min = line.first().map_or(0.0, |p| p.rpm);
    let rpm_max = line.last().map_or(0.0, |p| p.rpm);
    to_js(&CaseInfo {
        name: c.name.clone(),
        description: c.description.clone(),
        stand_in: c.stand_in,
        has_material: c.has_material(),
        rotating: c.is_rotating(),
        fiber_deg: c.blade.fiber_deg,
        rpm_min,
        rpm_max,
        modes: c.analysis.modes,
        model: c.model_setting(),
        margin_damping: c.analysis.margin_damping,
        blades: c.blade.blades,
        station_radii_m: c.blade.stations.iter().map(|st| st.radius).collect(),
        tip_radius_m: c.blade.tip_radius,
        line: line.iter().map(|p| LinePoint { speed_m_s: p.speed_m_s, mach: p.mach, rpm: p.rpm }).collect(),
        aerodynamics: c.has_aerodynamics(),
        design: design_info(&c),
        line_cut: problem.line_cut(),
    })
}

/// The case as pretty JSON (for the page's case editor and "download case").
#[wasm_bindgen]
pub fn case_json(source: &str) -> Result<String, JsError> {
    Ok(load(source)?.to_json())
}

/// The case `source` as pretty JSON with its fibre sweep set to `fiber_deg` [deg] (a case built of
/// one material; others unchanged): "download case" and the JSON bundle give what the page shows.
#[wasm_bindgen]
pub fn case_json_at_fiber(source: &str, fiber_deg: f64) -> Result<String, JsError> {
    let mut c = load(source)?;
    if c.has_material() && fiber_deg.is_finite() {
        c.blade.fiber_deg = fiber_deg;
    }
    Ok(c.to_json())
}
