//! The WebAssembly API of the page (`www/main.js`): a thin translator.
//!
//! Every function takes the case as `source`: either a preset name (`sr3`, `uniform-beam`,
//! `goland`) or the JSON text of a case file. It parses the case, calls `crate::studies`, and hands
//! the result back through serde-wasm-bindgen (`Serializer::json_compatible()`, so maps are plain
//! objects and `None` is `null`). The `draw_*` functions take a canvas element id plus such a
//! result and draw it with plotters on the canvas (`canvas`, the figures in `crate::figures`), which keeps
//! it as the canvas's last figure for `plot_svg`. No physics here beyond unit conversion:
//! errors of the core (`crate::error::Error`) become JS exceptions carrying the core's message.

mod canvas;

use crate::figures::{self as plot, Figure, XAxis};
use crate::flutter::aero_line::interblade_phases;
use crate::flutter::operating::operating_line;
use crate::input::{self, Case};
use crate::problem::Problem;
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
    input::PRESET_NAMES.iter().map(|s| s.to_string()).collect()
}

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

/// Parse `source`: JSON text if it starts with `{`, a preset name otherwise.
fn load(source: &str) -> Result<Case, JsError> {
    let s = source.trim();
    let r = if s.starts_with('{') { Case::from_json(s) } else { input::preset(s) };
    r.map_err(err)
}

/// `source` loaded and converted (validated) into what the analyses take.
fn load_problem(source: &str) -> Result<Problem, JsError> {
    load(source)?.to_problem().map_err(err)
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

/// Flutter sessions created in this instance of the module: the page's main thread creates none
/// (its solves run in the workers, each with its own instance), which the browser test checks.
static SESSIONS_CREATED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// How many flutter sessions this instance of the module has created ([`SESSIONS_CREATED`]).
#[wasm_bindgen]
pub fn sessions_created() -> usize {
    SESSIONS_CREATED.load(std::sync::atomic::Ordering::Relaxed)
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

// ---- flutter (run in the page's Web Worker, www/worker.js) ---------------------------------------

/// The flutter problem of one case, held by a worker: set up in the constructor (the operating
/// line and its strips), then a solve in stages for its interblade phases (`solve_grid_phase`,
/// `take_curves`, `locate_next`, `take_solution`), solutions kept for later moves of the slider
/// (`take_solution` and `keep_row` keep them, `presolved_solution`), and the approximants of the
/// aerodynamics, each worker building a share and installing the others' (`build_approximants`,
/// `install_approximants`).
#[wasm_bindgen(js_name = FlutterSession)]
pub struct WebFlutterSession {
    session: crate::flutter::FlutterSession,
    /// The solve in stages of the worker (`solve_grid_phase`), ended by `take_solution`.
    staged: std::cell::RefCell<Option<crate::flutter::StagedSolve>>,
    /// Solutions solved ahead, while the user is idle, at fibre angles the slider may move to
    /// (`take_solution`, `keep_row`), by angle [deg]: the newest [`PRESOLVED_MAX`].
    presolved: std::cell::RefCell<Vec<(f64, Solution)>>,
    /// The phases of the map row in progress (`tailoring_row_phases`), kept by `keep_row`.
    row_parts: std::cell::RefCell<Vec<Solution>>,
}

/// Most solutions a worker keeps solved ahead: one per degree of the fibre slider (−90 … 90°).
const PRESOLVED_MAX: usize = 181;

#[wasm_bindgen(js_class = FlutterSession)]
impl WebFlutterSession {
    /// Set up the flutter problem of `source` (preset name or case JSON): the operating line and
    /// its strips; the approximants are built when asked for (`build_approximants`).
    #[wasm_bindgen(constructor)]
    pub fn new(source: &str) -> Result<WebFlutterSession, JsError> {
        SESSIONS_CREATED.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let session = crate::flutter::FlutterSession::new(&load_problem(source)?).map_err(err)?;
        Ok(WebFlutterSession { session, staged: Default::default(), presolved: Default::default(), row_parts: Default::default() })
    }

    /// Switch to the case `source`, keeping the strips and every approximant when its
    /// aerodynamics are those of the current case (material, fibre angle or mode count edited);
    /// returns whether they were kept (otherwise the session is set up afresh).
    pub fn replace_case(&mut self, source: &str) -> Result<bool, JsError> {
        let c = load_problem(source)?;
        let (session, kept) = match self.session.reuse_for(&c) {
            Some(s) => (s, true),
            None => (crate::flutter::FlutterSession::new(&c).map_err(err)?, false),
        };
        self.session = session;
        self.staged.borrow_mut().take();
        self.presolved.borrow_mut().clear(); // solved for the old case
        self.row_parts.borrow_mut().clear();
        Ok(kept)
    }

    /// The number of approximant slots of the line (points × σ × strips, `aero_line::SlotKey`).
    pub fn approximant_slots(&self) -> usize {
        self.session.db.slots().len()
    }

    /// How many of them are filled.
    pub fn approximants_built(&self) -> usize {
        self.session.db.built().0
    }

    /// Build the approximants of the slots `indices` (into the slot list) and return them packed
    /// for the other workers (`install_approximants`): [n, then per slot its index, the length of
    /// its flat form and the flat form (`StripApproximant::to_flat`)].
    pub fn build_approximants(&self, indices: Vec<usize>) -> Result<Vec<f64>, JsError> {
        let all = self.session.db.slots();
        let keys: Vec<_> = indices.iter().filter_map(|&i| all.get(i).copied()).collect();
        self.session.build_approximants(&keys).map_err(err)?;
        let mut out = vec![keys.len() as f64];
        for (&i, &key) in indices.iter().zip(&keys) {
            let flat = self.session.db.slot_flat(key).unwrap_or_default();
            out.push(i as f64);
            out.push(flat.len() as f64);
            out.extend(flat);
        }
        Ok(out)
    }

    /// Install approximants packed by another worker's `build_approximants`; returns how many.
    pub fn install_approximants(&self, packed: Vec<f64>) -> Result<usize, JsError> {
        let all = self.session.db.slots();
        let bad = || JsError::new("approximants: malformed package");
        let n = *packed.first().ok_or_else(bad)? as usize;
        let mut at = 1;
        for _ in 0..n {
            let (i, len) = (*packed.get(at).ok_or_else(bad)? as usize, *packed.get(at + 1).ok_or_else(bad)? as usize);
            let flat = packed.get(at + 2..at + 2 + len).ok_or_else(bad)?;
            let key = *all.get(i).ok_or_else(bad)?;
            self.session.db.install_flat(key, flat).map_err(err)?;
            at += 2 + len;
        }
        Ok(n)
    }

    /// Interblade phases σ [deg] of the solution (σ = 360°·n/B).
    pub fn sigmas_deg(&self) -> Vec<f64> {
        interblade_phases(self.session.problem.blades).iter().map(|s| s.to_degrees()).collect()
    }

    /// A solve in stages (`flutter::StagedSolve`), one interblade phase per call, so that the
    /// worker can take other messages between the calls (a newer fibre angle or case supersedes
    /// the solve) and the page can draw the curves before the onset is located:
    /// `solve_grid_phase` solves the grid roots of phase index `phase` at `fiber_deg` [deg] (the
    /// structure is built once per angle), `take_curves` gives those roots as a solution whose
    /// `onset_pending` is set, `locate_next` locates the crossings and bands of the next mode
    /// (false when none is left), and `take_solution` gives the solution (the same as a solve of
    /// those phases at once) and forgets the solve; `discard_solution` starts afresh.
    pub fn solve_grid_phase(&self, fiber_deg: f64, phase: usize) -> Result<(), JsError> {
        let mut staged = self.staged.borrow_mut();
        if staged.as_ref().is_none_or(|s| s.fiber_deg.to_bits() != fiber_deg.to_bits()) {
            *staged = Some(self.session.staged(fiber_deg).map_err(err)?);
        }
        staged.as_mut().map_or(Ok(()), |s| s.solve_grid(&self.session, phase)).map_err(err)
    }

    /// The grid roots solved so far (see `solve_grid_phase`), the onset pending.
    pub fn take_curves(&self) -> Result<JsValue, JsError> {
        let staged = self.staged.borrow();
        to_js(&staged.as_ref().and_then(|s| s.curves(&self.session)).ok_or_else(|| JsError::new("no phase solved yet"))?)
    }

    /// Locate the crossings and bands of the next mode of the solved phases (see `solve_grid_phase`).
    pub fn locate_next(&self) -> bool {
        self.staged.borrow_mut().as_mut().is_some_and(|s| s.locate_next(&self.session))
    }

    /// The solution of the phases solved since the last call (see `solve_grid_phase`), also kept
    /// for a later move back to its angle (`presolved_solution`).
    pub fn take_solution(&self) -> Result<JsValue, JsError> {
        let (fiber, sol) = self.end_solve()?;
        let out = to_js(&sol);
        self.keep(fiber, sol);
        out
    }

    /// Forget the solve in stages (a superseded solve).
    pub fn discard_solution(&self) {
        self.staged.borrow_mut().take();
    }

    /// The solution kept at fibre sweep `fiber_deg` [deg] (by `take_solution` or `keep_row`), or
    /// `null`.
    pub fn presolved_solution(&self, fiber_deg: f64) -> Result<JsValue, JsError> {
        match self.presolved.borrow().iter().find(|(f, _)| f.to_bits() == fiber_deg.to_bits()) {
            Some((_, sol)) => to_js(sol),
            None => Ok(JsValue::NULL),
        }
    }

    /// One row of the tailoring map at fibre sweep `fiber_deg` [deg] for the phase indices `phases`:
    /// the onset flight Mach per σ (`null`: no flutter in the range); `merge_tailoring_rows` joins
    /// the parts (the page's workers solve a row one phase at a time). The row's solutions are
    /// kept until `keep_row`.
    pub fn tailoring_row_phases(&self, fiber_deg: f64, phases: Vec<usize>) -> Result<JsValue, JsError> {
        let s = &self.session;
        let sol = s.solve_phases(fiber_deg, &phases, crate::flutter::AeroEvaluation::Approximant).map_err(err)?;
        let row = to_js(&crate::flutter::TailoringRow::of(&sol));
        let mut parts = self.row_parts.borrow_mut();
        parts.retain(|p| p.fiber_deg.to_bits() == fiber_deg.to_bits());
        parts.push(sol);
        row
    }

    /// The row of the phases `phases` at fibre sweep `fiber_deg` [deg] with every mode's structural
    /// damping at the margin level ζ_m (`analysis.margin_damping`): the onset at the margin level,
    /// joined over the workers by `merge_tailoring_rows`. Not kept (the slider's solution is the
    /// case's own damping).
    pub fn margin_row_phases(&self, fiber_deg: f64, phases: Vec<usize>) -> Result<JsValue, JsError> {
        let s = &self.session;
        let zeta = s.problem.settings.margin_damping;
        let sol = s.solve_phases_at_damping(fiber_deg, &phases, zeta, crate::flutter::AeroEvaluation::Approximant).map_err(err)?;
        to_js(&crate::flutter::TailoringRow::of(&sol))
    }

    /// Keep the solution of the map row at `fiber_deg` [deg] (its phases solved by
    /// `tailoring_row_phases`, joined) for a later move of the slider there (`presolved_solution`).
    pub fn keep_row(&self, fiber_deg: f64) {
        let parts = std::mem::take(&mut *self.row_parts.borrow_mut());
        if parts.iter().all(|p| p.fiber_deg.to_bits() == fiber_deg.to_bits()) {
            if let Some(sol) = crate::flutter::FlutterSolution::merge(parts) {
                self.keep(fiber_deg, sol);
            }
        }
    }
}

impl WebFlutterSession {
    /// The fibre angle and solution of the solve in stages, which ends.
    fn end_solve(&self) -> Result<(f64, Solution), JsError> {
        let staged = self.staged.borrow_mut().take().ok_or_else(|| JsError::new("no phase solved yet"))?;
        let fiber = staged.fiber_deg;
        Ok((fiber, staged.solution(&self.session).ok_or_else(|| JsError::new("no phase solved yet"))?))
    }

    /// Keep `sol` as the solution at `fiber` [deg] (replacing one there; the oldest goes beyond
    /// [`PRESOLVED_MAX`]).
    fn keep(&self, fiber: f64, sol: Solution) {
        let mut kept = self.presolved.borrow_mut();
        kept.retain(|(f, _)| f.to_bits() != fiber.to_bits());
        if kept.len() >= PRESOLVED_MAX {
            kept.remove(0);
        }
        kept.push((fiber, sol));
    }
}

/// Join flutter solutions of disjoint phase sets (`FlutterSolution::merge`): an array of parts.
#[wasm_bindgen]
pub fn merge_flutter_solutions(parts: JsValue) -> Result<JsValue, JsError> {
    let p: Vec<Solution> = from_js(parts, "flutter solution parts")?;
    to_js(&crate::flutter::FlutterSolution::merge(p).ok_or_else(|| JsError::new("no parts to merge"))?)
}

/// Join tailoring-map rows of disjoint phase sets (`TailoringRow::merge`): an array of parts.
#[wasm_bindgen]
pub fn merge_tailoring_rows(parts: JsValue) -> Result<JsValue, JsError> {
    let p: Vec<TailoringRowData> = from_js(parts, "tailoring row parts")?;
    to_js(&crate::flutter::TailoringRow::merge(p).ok_or_else(|| JsError::new("no parts to merge"))?)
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

// ---- teaching panel (cascade aerodynamics) --------------------------------------------------------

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

// ---- mode shapes, tailoring map, display units, hover mapping, cascade benchmark ---------------------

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

/// The page's display units, `{rotor, freq, damp}`: rotor speed `rpm` or `rad/s`, frequency `hz`
/// or `rad/s`, damping `re_p` (Re p [1/s]), `ratio` (ζ = −Re p/|p|) or `g` (g = 2 Re p/|p|,
/// NASTRAN's V-g convention). Every drawing call and read-out takes them (conversion only).
#[derive(Debug, Deserialize)]
struct UnitsSpec {
    rotor: String,
    freq: String,
    damp: String,
}

fn units_of(value: JsValue) -> Result<plot::Units, JsError> {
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
