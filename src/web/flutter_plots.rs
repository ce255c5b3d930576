//! The flutter figures and tables drawn from a posted solution (read once per object), the tailoring
//! map and the required damping, the pointer read-outs.

use super::*;

thread_local! {
    /// The last posted flutter solution (the page's object) and what it reads as: the page redraws
    /// its four flutter plots from the same object at every slider move until a new solution
    /// arrives, and reading its 1 200 roots took about 1.7 ms per plot.
    static SOLUTION: std::cell::RefCell<Option<(JsValue, std::rc::Rc<Solution>)>> = const { std::cell::RefCell::new(None) };
}

/// The flutter solution of the page's object `value`, read once per object (`SOLUTION`; the page
/// does not change a posted solution, it replaces it).
fn solution_of(value: JsValue) -> Result<std::rc::Rc<Solution>, JsError> {
    let kept = SOLUTION.with(|k| k.borrow().as_ref().filter(|(js, _)| js_sys::Object::is(js, &value)).map(|(_, sol)| sol.clone()));
    if let Some(sol) = kept {
        return Ok(sol);
    }
    let sol = std::rc::Rc::new(from_js::<Solution>(value.clone(), "flutter solution")?);
    SOLUTION.with(|k| *k.borrow_mut() = Some((value, sol.clone())));
    Ok(sol)
}

// The drawing functions read a posted solution back into the core's own types.
pub(crate) type Solution = crate::flutter::FlutterSolution;

fn x_axis(name: &str) -> Result<XAxis, JsError> {
    match name {
        "mach" => Ok(XAxis::Mach),
        "rpm" => Ok(XAxis::Rpm),
        "speed" => Ok(XAxis::Speed),
        other => Err(JsError::new(&format!("x axis must be mach, rpm or speed, got “{other}”"))),
    }
}

/// Interblade phase of the plots: index n into `phases`, or negative for the least stable σ
/// (per mode and speed, the σ of largest Re p).
fn phase_choice(sol: &Solution, phase: i32) -> Result<Option<usize>, JsError> {
    if phase < 0 {
        return Ok(None);
    }
    let n = phase as usize;
    if n >= sol.phases.len() {
        return Err(JsError::new(&format!("phase index {n} out of range (0 … {})", sol.phases.len().saturating_sub(1))));
    }
    Ok(Some(n))
}

/// Draw the frequencies [Hz] of the flutter solution against Mach/rpm/speed (`x_axis`), for the
/// phase index `phase` (negative: least stable σ), with the operating point `speed_index` marked.
#[wasm_bindgen]
pub fn draw_flutter_frequency(
    canvas_id: &str,
    solution: JsValue,
    phase: i32,
    x_axis_name: &str,
    speed_index: i32,
    units: JsValue,
) -> Result<(), JsError> {
    let sol = solution_of(solution)?;
    let choice = phase_choice(&sol, phase)?;
    let figure = Figure::FlutterVsSpeed {
        solution: sol,
        choice,
        x: x_axis(x_axis_name)?,
        speed_index,
        quantity: plot::Quantity::Frequency,
        units: units_of(units)?,
    };
    canvas::draw(canvas_id, figure).map_err(err)
}

/// Draw the damping (in the display convention of `units`) against Mach/rpm/speed with the zero
/// line and the flutter point.
#[wasm_bindgen]
pub fn draw_flutter_damping(
    canvas_id: &str,
    solution: JsValue,
    phase: i32,
    x_axis_name: &str,
    speed_index: i32,
    units: JsValue,
) -> Result<(), JsError> {
    let sol = solution_of(solution)?;
    let choice = phase_choice(&sol, phase)?;
    let figure = Figure::FlutterVsSpeed {
        solution: sol,
        choice,
        x: x_axis(x_axis_name)?,
        speed_index,
        quantity: plot::Quantity::Damping,
        units: units_of(units)?,
    };
    canvas::draw(canvas_id, figure).map_err(err)
}

/// Draw the damping against σ [deg] at operating point `speed_index`; `phase` (index,
/// negative: least stable) is marked.
#[wasm_bindgen]
pub fn draw_damping_vs_phase(canvas_id: &str, solution: JsValue, speed_index: u32, phase: i32, units: JsValue) -> Result<(), JsError> {
    let sol = solution_of(solution)?;
    let choice = phase_choice(&sol, phase)?;
    let figure = Figure::DampingVsPhase { solution: sol, speed_index: speed_index as usize, choice, units: units_of(units)? };
    canvas::draw(canvas_id, figure).map_err(err)
}

/// What a flutter plot draws, as a table `{columns, rows}` in the display `units`: `plot` is
/// "frequency" or "damping" (against the operating line, for phase index `phase`, negative: the
/// least stable σ) or "phase" (damping against σ at operating point `speed_index`).
#[wasm_bindgen]
pub fn flutter_table(solution: JsValue, plot: &str, phase: i32, speed_index: u32, units: JsValue) -> Result<JsValue, JsError> {
    let sol = solution_of(solution)?;
    let choice = phase_choice(&sol, phase)?;
    let u = units_of(units)?;
    let t = match plot {
        "frequency" => plot::flutter_vs_speed_table(&sol, choice, plot::Quantity::Frequency, u),
        "damping" => plot::flutter_vs_speed_table(&sol, choice, plot::Quantity::Damping, u),
        "phase" => plot::damping_vs_phase_table(&sol, speed_index as usize, u),
        o => return Err(JsError::new(&format!("flutter plot must be frequency, damping or phase, got “{o}”"))),
    };
    to_js(&t)
}

/// Draw the damping of mode `mode` (1-based) against Mach/rpm/speed with one curve per σ (paper
/// Figs. 12–13), the operating point `speed_index` marked.
#[wasm_bindgen]
pub fn draw_damping_all_phases(
    canvas_id: &str,
    solution: JsValue,
    mode: u32,
    x_axis_name: &str,
    speed_index: i32,
    units: JsValue,
) -> Result<(), JsError> {
    let sol = solution_of(solution)?;
    let r = (mode as usize).checked_sub(1).ok_or_else(|| JsError::new("mode numbers start at 1"))?;
    let figure = Figure::DampingAllPhases { solution: sol, mode: r, x: x_axis(x_axis_name)?, speed_index, units: units_of(units)? };
    canvas::draw(canvas_id, figure).map_err(err)
}

/// The names of the tracked modes as the flutter plots name their curves
/// (`FlutterSolution::curve_names`), for the page's all-σ mode list and its CSV.
#[wasm_bindgen]
pub fn flutter_curve_names(solution: JsValue) -> Result<Vec<String>, JsError> {
    Ok(solution_of(solution)?.curve_names())
}

/// The name of mode `mode` (1-based) at flight Mach `mach` (an onset's or a band's), as the
/// flutter plots' onset label gives it (`FlutterSolution::label_near_mach`).
#[wasm_bindgen]
pub fn flutter_mode_name_at(solution: JsValue, mode: u32, mach: f64) -> Result<String, JsError> {
    let sol = solution_of(solution)?;
    Ok(sol.label_near_mach(mode as usize, mach))
}

/// The per-mode V-g/V-f table of mode `mode` (1-based): per σ and operating point the flight speed,
/// damping and frequency in the display `units` (`{columns, rows}`).
#[wasm_bindgen]
pub fn mode_vg_table(solution: JsValue, mode: u32, units: JsValue) -> Result<JsValue, JsError> {
    let sol = solution_of(solution)?;
    let r = (mode as usize)
        .checked_sub(1)
        .filter(|r| *r < sol.labels.len())
        .ok_or_else(|| JsError::new(&format!("mode {mode} out of range")))?;
    to_js(&plot::mode_vg_table(&sol, r, units_of(units)?))
}

/// A hover or click on a flutter plot (`flutter_nearest`).
#[derive(Debug, Deserialize)]
struct PointerQuery {
    /// "frequency", "damping", "phase" or "all" (the all-σ view of `mode`).
    view: String,
    /// Phase index of the plot (negative: least stable).
    phase: i32,
    /// Mode of the all-σ view (1-based).
    #[serde(default)]
    mode: usize,
    x_axis: String,
    speed_index: usize,
    /// The pointer in plot units and the plot's scale [backing pixels per unit].
    x: f64,
    y: f64,
    px_per_x: f64,
    px_per_y: f64,
}

/// What the pointer is over on a flutter plot: `{nearest, speed_index_at}`, the drawn point
/// nearest the pointer (`plot::Nearest`: mode, label, σ, abscissa, value in the display units) and
/// the operating point nearest its abscissa (for a click).
#[wasm_bindgen]
pub fn flutter_nearest(solution: JsValue, query: JsValue, units: JsValue) -> Result<JsValue, JsError> {
    let sol = solution_of(solution)?;
    let q: PointerQuery = from_js(query, "pointer query")?;
    let u = units_of(units)?;
    let choice = phase_choice(&sol, q.phase)?;
    let view = match q.view.as_str() {
        "frequency" => plot::FlutterView::Frequency,
        "damping" => plot::FlutterView::Damping,
        "phase" => plot::FlutterView::Phase,
        "all" => plot::FlutterView::AllPhases(q.mode.saturating_sub(1)),
        o => return Err(JsError::new(&format!("flutter view must be frequency, damping, phase or all, got “{o}”"))),
    };
    let x = x_axis(&q.x_axis)?;
    #[derive(Serialize)]
    struct Answer {
        nearest: Option<plot::Nearest>,
        speed_index_at: Option<usize>,
    }
    let nearest = plot::nearest(&sol, view, choice, x, q.speed_index, u, (q.x, q.y), (q.px_per_x, q.px_per_y));
    let speed_index_at = if view == plot::FlutterView::Phase { None } else { plot::speed_index_at(&sol, x, u, q.x) };
    to_js(&Answer { nearest, speed_index_at })
}

pub(crate) type TailoringRowData = crate::flutter::TailoringRow;

/// Draw the tailoring map: onset flight Mach over fibre sweep (the columns `fibers` [deg]) and σ
/// (the rows of `rows` computed so far; missing columns are drawn as pending), Mach colour scale
/// from `mach_min` to `mach_max`; "no flutter" in grey; the setting (`marker_fiber`, phase index
/// `marker_phase`, negative: least stable, i.e. the whole column) outlined.
#[wasm_bindgen]
// The page calls it with positional numbers (www/); a settings object would change the JS API.
#[allow(clippy::too_many_arguments)]
pub fn draw_tailoring_map(
    canvas_id: &str,
    rows: JsValue,
    fibers: Vec<f64>,
    sigmas_deg: Vec<f64>,
    mach_min: f64,
    mach_max: f64,
    marker_fiber: f64,
    marker_phase: i32,
) -> Result<(), JsError> {
    let r: Vec<TailoringRowData> = from_js(rows, "tailoring rows")?;
    let map = plot::map::TailoringMap { rows: r, fibers, sigmas: sigmas_deg, mach_min, mach_max, marker_fiber, marker_phase };
    canvas::draw(canvas_id, Figure::TailoringMap(map)).map_err(err)
}

/// Draw the structural damping each fibre angle needs for no flutter up to the line's top, from
/// the tailoring map's `rows` (their V-g estimates; verified values where a row has them), over
/// the map's columns `fibers` [deg], the margin level `margin_damping` (ζ_m) dashed, the slider's
/// fibre sweep `marker_fiber` [deg] marked (NaN: none); g when the display damping unit is g.
#[wasm_bindgen]
pub fn draw_required_damping(
    canvas_id: &str,
    rows: JsValue,
    fibers: Vec<f64>,
    margin_damping: f64,
    marker_fiber: f64,
    units: JsValue,
) -> Result<(), JsError> {
    let rows: Vec<TailoringRowData> = from_js(rows, "tailoring rows")?;
    let data = plot::required_damping::RequiredDamping { rows, fibers, margin_damping, marker_fiber };
    canvas::draw(canvas_id, Figure::RequiredDamping { data, units: units_of(units)? }).map_err(err)
}
