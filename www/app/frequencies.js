// @ts-check
// Natural frequencies: the fibre sweep and the Campbell diagram (or the modes at rest), computed in
// the studies worker and drawn by the core.
import { CAMPBELL_STEPS, FIBER_FROM, FIBER_STEP, FIBER_TO, pf, state, ui } from "./state.js";
import { recordCampbellDraw, recordCompute, recordFiberDraw, recordFrequencyDraw } from "./probe.js";
import { busy, panelsWaiting, showError, updateStatus } from "./page.js";
import { chan, failed } from "./workers.js";
import { plotted } from "./draw-queue.js";
import { units } from "./units.js";

/** The fibre sweep at `state.rpm`; when the core refuses it, the last sweep stays (the error is shown). */
export async function computeSweep() {
  if (!state.info.has_material) { state.sweep = null; state.timing.sweep = null; return true; }
  busy("sweep", "fibre sweep…");
  const r = await chan.sweep("fiber_sweep", [state.source, FIBER_FROM, FIBER_TO, FIBER_STEP, state.rpm]);
  busy("sweep", null);
  if (!r) return false;
  if (failed(r)) { showError(r.error, "Computation failed"); return false; }
  state.sweep = r.result;
  state.timing.sweep = r.ms;
  recordCompute("sweep", r.ms);
  return true;
}

export async function computeCampbell(steps = CAMPBELL_STEPS) {
  const fiber = state.fiber;
  state.campbellWant = steps;
  const r = state.info.rotating
    ? await chan.campbell("campbell", [state.source, fiber, state.campbellRpmMax, steps])
    : await chan.campbell("modes_at", [state.source, fiber, 0]);
  if (!r) return false;
  if (failed(r)) { showError(r.error, "Computation failed"); return false; }
  state.campbellSteps = steps;
  if (state.info.rotating) { state.campbell = r.result; state.modes = null; } else { state.modes = r.result; state.campbell = null; }
  state.timing.campbell = r.ms;
  recordCompute("campbell", r.ms);
  return true;
}

// ---- drawing (wasm draw calls) ---------------------------------------------------------------

/** @param {() => void} fn */
function timedDraw(fn) {
  const t0 = performance.now();
  fn();
  state.timing.draw = performance.now() - t0;
  recordFrequencyDraw(state.timing.draw);
  updateStatus();
}

export function drawFiber() {
  if (panelsWaiting()) return;
  timedDraw(() => {
    if (state.sweep) {
      pf.draw_fiber_sweep(ui.fiberPlot.id, state.sweep, state.fiber, units);
      plotted(ui.fiberPlot.id, state.sweep.points.flatMap((/** @type {{fiber_deg: number, frequencies_hz: number[]}} */ p) => [p.fiber_deg, ...p.frequencies_hz]));
    } else if (state.info?.has_material) {
      pf.draw_message(ui.fiberPlot.id, "Fibre sweep not computed", "The fibre sweep of this case failed: its error is shown at the top of the page.");
    } else if (state.info) {
      pf.draw_message(ui.fiberPlot.id, "Fibre sweep does not apply",
        `The case “${state.info.name}” gives its section properties directly (no blade.material), ` +
        "so its stiffness does not depend on a fibre angle. Choose the sr3 preset for fibre tailoring.");
    }
    recordFiberDraw();
  });
}

/** The rotor speed marked in the Campbell diagram, at which its modes are named: that of the fibre plot and the mode shapes. */
export const campbellMarker = () => (state.info?.has_material ? state.rpm : NaN);

export function drawCampbell() {
  if (panelsWaiting()) return;
  timedDraw(() => {
    if (state.campbell) {
      pf.draw_campbell(ui.campbellPlot.id, state.campbell, campbellMarker(), units);
      plotted(ui.campbellPlot.id, [...state.campbell.rpm, ...state.campbell.frequencies_hz.flat()]);
    } else if (state.modes) {
      pf.draw_modes(ui.campbellPlot.id, state.modes, "Natural frequencies at rest (fixed wing: no Campbell diagram)", units);
      plotted(ui.campbellPlot.id, state.modes.modes.map((/** @type {{frequency_hz: number}} */ m) => m.frequency_hz));
    }
    recordCampbellDraw(state.campbell ? state.campbell.rpm.length : null);
  });
}
