// @ts-check
// The fibre slider, the rotor-speed box, the unit choices, the projector mode and resizing.
import { ALL_CANVASES, CAMPBELL_STEPS, CAMPBELL_STEPS_DRAG, numberIn, pf, state, ui } from "./state.js";
import { errorShown, isBusy, recordBusy, recordFiber } from "./probe.js";
import { applyPresentation, caseLabel, clearError, showError, sizeCanvas, updateStatus } from "./page.js";
import { drawsSettled, scheduleDraw } from "./draw-queue.js";
import { computeCampbell, computeSweep, drawCampbell, drawFiber } from "./frequencies.js";
import { updateHash } from "./url-state.js";
import { applyUnits, fmtRotor, showRpmBox, showRpmNote, units } from "./units.js";
import { flutter, setSpeedLabel } from "./flutter-state.js";
import { requestSolve } from "./flutter.js";
import { scheduleFlutterDraw } from "./flutter-plots.js";
import { showOnset } from "./flutter-readout.js";
import { drawMap, drawRequiredDamping, requestMapCursor } from "./tailoring-map.js";
import { computeShapes, drawShapes, showShapesNote } from "./shapes.js";
import { drawLift, drawSection } from "./teaching.js";

/** @param {number} v the fibre sweep [deg] */
export function setFiberLabel(v) {
  ui.fiberValue.textContent = `${v}°`;
  ui.fiber.setAttribute("aria-valuetext", `fibre sweep ${v} degrees`);
}

// While dragging (`input`) a coarse Campbell preview; on release or a key press (`change`, which
// follows its `input` synchronously) the full resolution. The worker calls are coalesced.
export function onFiberInput() {
  const v = Number(ui.fiber.value);
  setFiberLabel(v);
  updateFiber(CAMPBELL_STEPS_DRAG);
}

export function onFiberChange() {
  setFiberLabel(Number(ui.fiber.value));
  updateFiber(CAMPBELL_STEPS);
}

/** @param {number} steps the Campbell diagram's rotor-speed intervals */
async function updateFiber(steps) {
  const v = Number(ui.fiber.value);
  if (!state.info?.has_material || isBusy()) return; // a case load in progress uses the slider value
  if (v === state.fiber && steps <= state.campbellWant) return;
  state.fiber = v;
  state.campbellWant = steps;
  requestSolve(v);                         // the flutter solution, in the flutter worker
  scheduleDraw("fiber", drawFiber);        // the fibre curve does not change: only its marker moves
  requestMapCursor();                      // the map does not change: only its cursor moves
  scheduleDraw("required", drawRequiredDamping); // nor does the required damping: only its marker moves
  computeShapes();
  updateHash();
  const ok = await computeCampbell(steps); // the Campbell diagram depends on the fibre sweep
  if (!ok) return;
  scheduleDraw("campbell", drawCampbell);
  await drawsSettled();
  if (state.fiber === v) { recordFiber(v); clearErrorIfFiber(); }
}
function clearErrorIfFiber() { if (errorShown() && /Computation failed/.test(ui.error.textContent)) clearError(); }

export async function onRpmChange() {
  const shown = numberIn(ui.rpm);
  if (!Number.isFinite(shown) || shown < 0) {
    showError(`rotor speed: enter a non-negative number${ui.rpm.value.trim() ? `, not “${ui.rpm.value}”` : ""}`, "Input");
    showRpmBox(); // the speed in force
    return;
  }
  if (isBusy()) return;
  const v = pf.rotor_to_rpm(shown, units), previous = state.rpm;
  state.rpm = v;
  showRpmNote();
  recordBusy(true);
  ui.status.textContent = `Case ${caseLabel()} · computing the fibre sweep at ${fmtRotor(v)}…`;
  const ok = await computeSweep();
  // A speed the core refuses (its message is shown): the plots, the box and the link keep the last one.
  if (!ok) { state.rpm = previous; showRpmBox(); updateStatus(); }
  updateHash();
  if (ok) { scheduleDraw("fiber", drawFiber); scheduleDraw("campbell", drawCampbell); computeShapes(); }
  await drawsSettled();
  recordBusy(false);
  if (ok) clearError();
}

/** A unit radio changed: the captions, read-outs and every plot that shows a unit, in the new units. */
export function onUnitsChange() {
  applyUnits();
  if (flutter.solution) { showOnset(); }
  setSpeedLabel();
  showShapesNote();
  scheduleFlutterDraw();
  scheduleDraw("shapes", () => drawShapes(1));
  scheduleDraw("fiber", drawFiber);
  scheduleDraw("campbell", drawCampbell);
  scheduleDraw("required", drawRequiredDamping);
  updateHash();
}

/** Narrow screens show the PNG/CSV buttons above each canvas (style.css), so titles need not clear them. */
const PHONE = window.matchMedia("(max-width: 600px)");
export function setTitleReserve() {
  const bar = document.querySelector(".plot-tools");
  pf.set_title_reserve(PHONE.matches || !bar ? 0 : Math.ceil(bar.getBoundingClientRect().width) + 4);
}
export function onBigChange() {
  applyPresentation();
  updateHash();
  onResize(); // the page's text grows too: size the canvases again and redraw every plot
}

let resizeFrame = 0;
export function onResize() {
  if (resizeFrame) return;
  resizeFrame = requestAnimationFrame(() => {
    resizeFrame = 0;
    ALL_CANVASES().forEach(sizeCanvas);
    setTitleReserve();
    if (!state.info) return;
    scheduleDraw("fiber", drawFiber);
    scheduleDraw("campbell", drawCampbell);
    scheduleFlutterDraw();
    scheduleDraw("map", drawMap);
    scheduleDraw("shapes", () => drawShapes(1));
    scheduleDraw("lift", drawLift);
    scheduleDraw("section", drawSection);
  });
}
