// @ts-check
// Hover read-outs and clicks on the plots (the plot area of a canvas from `plot_coords`): a click on
// a flutter plot sets the operating point or σ, one on the tailoring map the fibre and phase sliders.
import { ALL_CANVASES, message, pf, state, ui } from "./state.js";
import { recordHover, recordNearest } from "./probe.js";
import { unitLabels, units } from "./units.js";
import { flutter, flutterError, phaseIndex, xAxis } from "./flutter-state.js";
import { FLUTTER_DRAW_KEYS, allSigmaMode, onPhaseInput, onSpeedInput } from "./flutter-plots.js";
import { mapCell } from "./tailoring-map.js";
import { onFiberChange } from "./controls.js";
import { onDrawn } from "./draw-queue.js";

/** Where the pointer is: a mouse event's coordinates (hover keeps them for a read-out again).
 * @typedef {{clientX: number, clientY: number, pageX: number, pageY: number}} PointerAt */
/** A point in plot coordinates, with the canvas pixels per plot unit.
 * @typedef {{x: number, y: number, pxPerX: number, pxPerY: number}} PlotPoint */
/** The flutter view names of `flutter_nearest`, by canvas.
 * @type {Record<string, string>} */
const FLUTTER_VIEW = { "flutter-frequency-plot": "frequency", "flutter-damping-plot": "damping", "flutter-phase-plot": "phase", "flutter-allsigma-plot": "all" };

/** Plot coordinates of a mouse event on canvas `c` (null outside its plot area).
 * @param {HTMLCanvasElement} c @param {PointerAt} e @returns {PlotPoint | null} */
export function plotPoint(c, e) {
  let k;
  try { k = pf.plot_coords(c.id); } catch { k = []; }
  if (k.length !== 8) return null;
  const rect = c.getBoundingClientRect();
  const px = (e.clientX - rect.left) * c.width / rect.width, py = (e.clientY - rect.top) * c.height / rect.height;
  const [l, r, t, b, x0, x1, y0, y1] = k;
  if (px < l || px > r || py < t || py > b) return null;
  return { x: x0 + (px - l) / (r - l) * (x1 - x0), y: y1 - (py - t) / (b - t) * (y1 - y0), pxPerX: (r - l) / (x1 - x0), pxPerY: (b - t) / (y1 - y0) };
}

/** The core's reading of a pointer on a flutter plot: the nearest drawn point and operating point (`flutter_nearest`).
 * @param {HTMLCanvasElement} c @param {PlotPoint | null} pt */
function flutterPointer(c, pt) {
  const sol = flutter.solution;
  if (!sol || !FLUTTER_VIEW[c.id] || !pt) return null;
  try {
    return pf.flutter_nearest(sol, { view: FLUTTER_VIEW[c.id], phase: phaseIndex(), mode: allSigmaMode(), x_axis: xAxis(),
      speed_index: Number(ui.speed.value), x: pt.x, y: pt.y, px_per_x: pt.pxPerX, px_per_y: pt.pxPerY }, units);
  } catch (e) { flutterError(`Reading the plot failed: ${message(e)}`); return null; }
}

/** A click on a flutter plot: the operating point nearest the abscissa (the σ plot: the nearest σ).
 * @param {HTMLCanvasElement} c @param {MouseEvent} e */
export function flutterClick(c, e) {
  const a = flutterPointer(c, plotPoint(c, e));
  if (!a) return;
  if (c.id === "flutter-phase-plot") {
    const b = Math.max(1, flutter.info?.blades ?? 1);
    if (ui.phase.disabled || !a.nearest) return;
    ui.phase.value = String(Math.round(a.nearest.sigma_deg * b / 360) % b);
    onPhaseInput();
    return;
  }
  if (a.speed_index_at == null || ui.speed.disabled) return;
  ui.speed.value = String(a.speed_index_at);
  onSpeedInput();
}

/** A click on the tailoring map sets the fibre slider and the phase slider to that cell.
 * @param {MouseEvent} e */
export function mapClick(e) {
  const p = plotPoint(ui.mapPlot, e);
  if (!p || !state.info?.has_material) return;
  const { fib, j } = mapCell(p.x, p.y);
  if (fib == null || j == null) return;
  if (!ui.phase.disabled) { ui.phase.value = String(j); onPhaseInput(); }
  ui.fiber.value = String(fib);
  keepInPlace(ui.mapPlot, 5000);
  onFiberChange();
}

/**
 * Keep `el` where it is on the screen for `ms` while the texts above it (the onset read-out, the
 * validity and warnings boxes) change height with the new solution: the map moved under the
 * pointer after a click, and its hover read-out named the cell it had left.
 * @param {HTMLElement} el @param {number} ms
 */
function keepInPlace(el, ms) {
  const top = el.getBoundingClientRect().top;
  const watch = new ResizeObserver(() => {
    const moved = el.getBoundingClientRect().top - top;
    if (Math.abs(moved) >= 1) window.scrollBy(0, moved);
  });
  watch.observe(document.body);
  // Until the user scrolls: their own scroll is not undone.
  const stop = () => { watch.disconnect(); for (const ev of USER_SCROLL) window.removeEventListener(ev, stop); };
  for (const ev of USER_SCROLL) window.addEventListener(ev, stop, { passive: true });
  setTimeout(stop, ms);
}
const USER_SCROLL = ["wheel", "touchstart", "keydown", "mousedown"];

/** Hover text of a flutter plot: the nearest curve's mode, σ, abscissa and value.
 * @param {HTMLCanvasElement} c @param {PlotPoint} pt */
function flutterHoverText(c, pt) {
  const a = flutterPointer(c, pt), n = a?.nearest;
  if (!n) return null;
  recordNearest({ id: c.id, ...n });
  const L = /** @type {import("./units.js").UnitLabels} */ (unitLabels), f = (/** @type {number} */ v) => (Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 1 ? v.toFixed(2) : v.toPrecision(3));
  const p = flutter.info.line[n.speed_index];
  const where = c.id === "flutter-phase-plot" ? `at M ${p.mach.toFixed(3)}`
    : xAxis() === "mach" ? `M ${n.x.toFixed(3)}` : xAxis() === "speed" ? `V ${n.x.toFixed(1)} m/s` : `${f(n.x)} ${L.rotor}`;
  const sym = c.id === "flutter-frequency-plot" ? L.frequency_symbol : L.damping_symbol;
  const b = Math.max(1, flutter.info.blades);
  return `mode ${n.mode} (${n.label})${b > 1 ? ` · σ ${n.sigma_deg.toFixed(1).replace(/\.0$/, "")}°` : ""} · ${where} · ${sym} ${f(n.value)}${n.converged ? "" : " (not converged)"}` +
    (c.id === "flutter-phase-plot" ? " · click: set σ" : " · click: set the operating point");
}
/** The read-out of the pointer at `e` over canvas `c` (hidden outside the plot area).
 * @param {HTMLCanvasElement} c @param {PointerAt} e */
export function hover(c, e) {
  const pt = plotPoint(c, e);
  if (!pt) { ui.tooltip.hidden = true; return; }
  const { x, y } = pt;
  const f = (/** @type {number} */ v) => (Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 1 ? v.toFixed(2) : v.toPrecision(3));
  let text;
  if (c.id === "tailoring-plot") {
    const { fib, j, row } = mapCell(x, y);
    if (fib == null || !row || j == null || row.sigma_deg[j] == null) { text = fib == null ? "" : `Λ_F = ${fib}°: pending`; }
    else { const m = row.onset_mach[j], open = row.unresolved?.[j];
      const what = m == null ? (open ? "not resolved (roots not converged or the search stopped short): no verdict" : "no flutter in the range")
        : `onset M ${m.toFixed(3)} (mode ${row.onset_mode?.[j]})${open ? ", possibly earlier (not resolved below)" : ""}`;
      text = `Λ_F = ${fib}°, σ = ${row.sigma_deg[j]}°: ${what} · click: set Λ_F and σ`; }
  } else if (FLUTTER_VIEW[c.id] && flutter.solution) {
    text = flutterHoverText(c, pt);
  } else {
    const L = /** @type {import("./units.js").UnitLabels} */ (unitLabels), rotor = L.rotor_symbol;
    /** @type {Record<string, string>} */
    const axes = { "fiber-plot": "Λ_F [deg]", "campbell-plot": rotor, "flutter-phase-plot": "σ [deg]", "section-plot": "σ [deg]" };
    const xl = axes[c.id] ??
      (xAxis() === "mach" ? "M" : xAxis() === "speed" ? "V [m/s]" : rotor);
    const yl = c.id === "section-plot" ? "coefficient" : c.id === "flutter-damping-plot" || c.id === "flutter-phase-plot" ? L.damping_symbol : L.frequency_symbol;
    text = `${xl} ${f(x)} · ${yl} ${f(y)}`;
  }
  if (!text) { ui.tooltip.hidden = true; return; }
  ui.tooltip.textContent = text;
  ui.tooltip.hidden = false;
  // Below right of the pointer, flipped to its left (above) where it would leave the plot's canvas.
  const box = c.getBoundingClientRect();
  ui.tooltip.style.maxWidth = `${Math.floor(box.width)}px`; // a long read-out wraps rather than leave the plot
  const w = ui.tooltip.offsetWidth, h = ui.tooltip.offsetHeight;
  const right = box.right + window.scrollX, bottom = box.bottom + window.scrollY;
  const left = e.pageX + 12 + w <= right ? e.pageX + 12 : Math.max(box.left + window.scrollX, e.pageX - 12 - w);
  const top = e.pageY + 12 + h <= bottom ? e.pageY + 12 : Math.max(box.top + window.scrollY, e.pageY - 12 - h);
  ui.tooltip.style.left = `${left}px`;
  ui.tooltip.style.top = `${top}px`;
  recordHover(text);
}

// The pointer over a canvas (its last position), for a read-out of a plot redrawn under it.
/** @type {{c: HTMLCanvasElement, e: PointerAt} | null} */
let pointer = null;
/** The canvas of each drawing whose read-out can change under a still pointer: a new solution (a
 * slider move drawn from memory, a solve that came in), the all-σ mode, or a new map row. */
/** @type {Record<string, string>} */
const READ_AGAIN = {
  ...Object.fromEntries(Object.entries(FLUTTER_DRAW_KEYS).map(([id, key]) => [key, id])),
  allsigma: "flutter-allsigma-plot", map: "tailoring-plot",
};

/** Hover read-outs on every canvas: the tooltip follows the pointer and hides when it leaves. */
export function wireHover() {
  for (const c of ALL_CANVASES()) {
    c.addEventListener("mousemove", (e) => {
      pointer = { c, e: { clientX: e.clientX, clientY: e.clientY, pageX: e.pageX, pageY: e.pageY } };
      hover(c, e);
    });
    c.addEventListener("mouseleave", () => { pointer = null; ui.tooltip.hidden = true; });
  }
  onDrawn((key) => { if (pointer && !ui.tooltip.hidden && READ_AGAIN[key] === pointer.c.id) hover(pointer.c, pointer.e); });
}
