// @ts-check
// Page-wide read-outs: the error box, the status line, the busy indicator in the header line; canvas
// sizing and the projector mode (the core's `set_presentation`).
import { CAMPBELL_STEPS, PRESETS, message, pf, state, ui } from "./state.js";
import { recordError, recordErrorCleared, recordPresentation } from "./probe.js";

/** Show `e` in the error box, after `context` if given. @param {unknown} e @param {string} [context] */
export function showError(e, context) {
  const text = (context ? context + ": " : "") + message(e);
  ui.error.textContent = text;
  ui.error.hidden = false;
  recordError(text);
}

export function clearError() {
  ui.error.hidden = true;
  ui.error.textContent = "";
  recordErrorCleared(); // the error shown (errorCount keeps the history)
  ui.caseError.hidden = true;
}

/** A round axis limit at or above x (display only). @param {number} x */
export function niceCeil(x) {
  if (!(x > 0)) return 1;
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  for (const m of [1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10]) if (m * p >= x * 0.999) return m * p;
  return 10 * p;
}

/** @param {HTMLCanvasElement} c */
export function sizeCanvas(c) {
  const dpr = Math.min(window.devicePixelRatio || 1, 3);
  const w = Math.max(1, Math.round(c.clientWidth * dpr));
  const h = Math.max(1, Math.round(c.clientHeight * dpr));
  if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
}

/** The projector mode's factor on the plots' texts, lines and margins (`set_presentation`). */
const PRESENTATION = 1.5;
/** Apply the projector-mode box (`ui.big`); the caller sizes the canvases again if the factor changed. */
export function applyPresentation() {
  const f = ui.big.checked ? PRESENTATION : 1;
  pf.set_presentation(f);
  document.documentElement.classList.toggle("big", f > 1);
  state.presentation = f;
  recordPresentation(f);
}

/** The panels below the flutter plots while a case load waits for its first flutter solution
 * (case.js): a note over each (style.css `figure.waiting`, no drawing: the flutter workers have the
 * cores), and their plots not drawn meanwhile (`panelsWaiting`: the last case's data are gone).
 * @param {boolean} on */
export function setPanelsWaiting(on) {
  state.panelsWaiting = on;
  const text = `Waiting for the flutter solution: the natural frequencies, mode shapes and cascade coefficients of “${state.info?.name ?? "the case"}” ` +
    "are computed once the flutter plots above are drawn, so that the flutter workers have both cores first.";
  for (const c of [ui.fiberPlot, ui.campbellPlot, ui.shapesPlot, ui.liftPlot, ui.sectionPlot]) {
    const fig = c.closest("figure");
    fig?.classList.toggle("waiting", on);
    if (on) fig?.setAttribute("data-waiting", text); else fig?.removeAttribute("data-waiting");
  }
}
export const panelsWaiting = () => state.panelsWaiting;

export function caseLabel() {
  const name = state.info?.name || "custom";
  return PRESETS.includes(state.base) ? name : `${name} (custom case)`;
}

export function updateStatus() {
  const t = state.timing, parts = [`Case ${caseLabel()}`];
  const ms = (/** @type {number | null} */ x) => (x == null ? "–" : `${x.toFixed(1)} ms`);
  if (state.info?.has_material) parts.push(`fibre sweep (${state.sweep?.points.length ?? 0} points): ${ms(t.sweep)}`);
  if (state.info?.rotating) {
    const preview = state.campbellSteps < CAMPBELL_STEPS ? ", preview" : "";
    parts.push(`Campbell (${state.campbell?.rpm.length ?? 0} speeds${preview}): ${ms(t.campbell)}`);
  } else parts.push(`modes at rest: ${ms(t.campbell)}`);
  parts.push(`draw: ${ms(t.draw)} (computed in a Web Worker)`);
  ui.status.textContent = parts.join(" · ");
}

// ---- busy indicator ------------------------------------------------------------------------------

/** @type {Map<string, string>} */
const busyJobs = new Map();
/** Show `text` as the busy job `key` in the header line (null: that job has ended).
 * @param {string} key @param {string | null} text */
export function busy(key, text) {
  if (text) busyJobs.set(key, text); else busyJobs.delete(key);
  const list = [...busyJobs.values()];
  ui.busy.hidden = list.length === 0;
  ui.busyText.textContent = list.join(" · ");
}
