// @ts-check
// The four flutter plots, drawn by the core from the last solution (in one task); the phase and
// operating-point sliders and the abscissa redraw them (no recompute), a phase move the map's cursor too.
import { message, pf, state, ui } from "./state.js";
import { recordFlutterDraw, recordRedraw } from "./probe.js";
import { drawQueue, plotted, scheduleDraw } from "./draw-queue.js";
import { updateHash } from "./url-state.js";
import { units } from "./units.js";
import { flutter, flutterError, phaseIndex, setPhaseLabel, setSpeedLabel, xAxis } from "./flutter-state.js";
import { requestMapCursor } from "./tailoring-map.js";

const FLUTTER_IDS = ["flutter-frequency-plot", "flutter-damping-plot", "flutter-phase-plot", "flutter-allsigma-plot"];
/** The draw-queue key of each flutter plot (drawn one per task), by canvas id (hover.js reads again
 * the plot under a still pointer when its key is drawn). */
export const FLUTTER_DRAW_KEYS = Object.fromEntries(FLUTTER_IDS.map((id, k) => [id, `flutter${k}`]));
const FLUTTER_KEYS = Object.values(FLUTTER_DRAW_KEYS);
/** The mode (1-based) of the all-σ view. */
export const allSigmaMode = () => Math.max(1, Number(ui.allSigmaMode.value) || 1);

/** A new solution: the all-σ view's mode list, each mode named as the plots name its curve, at the
 * line's top (the core's `flutter_curve_names`), keeping the chosen mode.
 * @param {import("./protocol.js").FlutterSolution} sol */
export function setAllSigmaModes(sol) {
  // A mode chosen while the onset was being located (the curves first) was not the onset's.
  const provisional = ui.allSigmaMode.dataset.provisional === "1";
  // A link's mode (`mode=`) counts as the user's choice (kept on the selector until a whole solution takes it).
  const linked = ui.allSigmaMode.dataset.linked ?? "";
  const taken = linked !== "" && !sol.onset_pending;
  if (taken) delete ui.allSigmaMode.dataset.linked;
  const keep = (!provisional && ui.allSigmaMode.value) || linked || String(sol.onset?.mode ?? 1);
  ui.allSigmaMode.dataset.provisional = !linked && sol.onset_pending && (provisional || !ui.allSigmaMode.value) ? "1" : "0";
  if (linked) ui.allSigmaMode.dataset.chosen = "1";
  /** @type {string[]} */
  let names = sol.labels;
  try { names = pf.flutter_curve_names(sol); } catch (e) { flutterError(`Naming the modes failed: ${message(e)}`); }
  ui.allSigmaMode.replaceChildren(...names.map((l, i) => new Option(`mode ${i + 1} (${l})`, String(i + 1))));
  ui.allSigmaMode.value = Number(keep) <= names.length ? keep : "1";
  ui.allSigmaMode.disabled = false;
  if (taken) updateHash(); // the link's mode back in the URL, once
}

/** Draw flutter plot `k` (0 frequency, 1 damping, 2 damping against σ, 3 one mode at every σ) from the last solution.
 * @param {0 | 1 | 2 | 3} k */
export function drawFlutterPlot(k) {
  const sol = flutter.solution, ids = FLUTTER_IDS;
  if (!sol) {
    if (flutter.message) pf.draw_message(ids[k], flutter.message[0], flutter.message[1]);
    return;
  }
  const phase = phaseIndex(), speed = Number(ui.speed.value), x = xAxis();
  try {
    if (k === 0) pf.draw_flutter_frequency(ids[0], sol, phase, x, speed, units);
    if (k === 1) pf.draw_flutter_damping(ids[1], sol, phase, x, speed, units);
    if (k === 2) pf.draw_damping_vs_phase(ids[2], sol, speed, phase, units);
    if (k === 3) pf.draw_damping_all_phases(ids[3], sol, allSigmaMode(), x, speed, units);
  } catch (e) {
    flutterError(`Drawing the flutter plots failed: ${message(e)}`);
  }
  if (k === 0) {
    const nums = [];
    for (const ph of sol.phases) for (const sp of ph.speeds) for (const r of sp.roots) nums.push(r.p[0], r.p[1], r.frequency_hz);
    for (const id of ids) plotted(id, nums);
  }
}

/** @typedef {(ms: number) => void} AfterDraw */
/** @type {{then: AfterDraw | undefined, curves: boolean}[]} */
let waitingDraws = []; // the requests since the last drawing ({then, curves})

/** Draw the flutter plots from the last solution, one plot per task (four in one task took up to
 * 53 ms of the main thread while the workers had both cores), each from the newest solution;
 * `then` after the last. The curves of a solve whose onset is still located (`curves`) are not
 * counted as a drawing of a solution (`drawCount`, `firstDrawAt`): the probe keeps their meaning.
 * A newer request replaces the queued drawings but not the older request's `then`: every one runs
 * after the drawing. */
let batchMs = 0;
/** @param {AfterDraw} [then] called with the drawing's time [ms] @param {{curves?: boolean}} [opts] */
export function scheduleFlutterDraw(then, { curves = false } = {}) {
  waitingDraws.push({ then, curves });
  FLUTTER_KEYS.forEach((key, k) => {
    scheduleDraw(key, () => {
      const t0 = performance.now();
      drawFlutterPlot(/** @type {0 | 1 | 2 | 3} */ (k));
      batchMs += performance.now() - t0;
      if (FLUTTER_KEYS.some((key) => drawQueue.has(key))) return; // the batch's last drawing ends it
      const t = batchMs, done = waitingDraws;
      batchMs = 0;
      waitingDraws = [];
      if (done.some((w) => !w.curves)) {
        recordFlutterDraw(t, !!flutter.solution && !flutter.solution.onset_pending);
      }
      for (const w of done) w.then?.(t);
    }, true);
  });
}
/** Phase slider, speed slider, abscissa: redraw from the last solution (no recompute).
 * @param {"phase" | "speed" | "x"} what the control moved */
export function redrawFlutter(what) {
  scheduleFlutterDraw((t) => {
    if (what === "phase" || what === "speed") recordRedraw(what, t);
  });
  if (what === "phase") requestMapCursor(); // the map does not change: only its cursor moves
  updateHash();
}

export function onPhaseInput() { setPhaseLabel(); redrawFlutter("phase"); }
export function onSpeedInput() {
  setSpeedLabel();
  redrawFlutter("speed");
}
