//! The flutter problem of one case in a worker (`WebFlutterSession`, www/worker.js): the solve in
//! stages, the solutions kept for later moves, the approximants shared between workers.

use super::*;

/// Flutter sessions created in this instance of the module: the page's main thread creates none
/// (its solves run in the workers, each with its own instance), which the browser test checks.
static SESSIONS_CREATED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// How many flutter sessions this instance of the module has created ([`SESSIONS_CREATED`]).
#[wasm_bindgen]
pub fn sessions_created() -> usize {
    SESSIONS_CREATED.load(std::sync::atomic::Ordering::Relaxed)
}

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
