// @ts-check
// The tailoring map: its data drawn by the core when it changes (a row arrives, a new case, a
// resize), the cursor (the sliders' cell) on a transparent overlay canvas with the canvas 2D API,
// so that a fibre or phase slider move never redraws the map (plotters' text layout costs reflows);
// the cell at a point of the plot (`mapCell`, for hover.js's read-out and clicks).
import { MAP_FIBERS, pf, state, ui } from "./state.js";
import { recordMapDraw } from "./probe.js";
import { plotted } from "./draw-queue.js";
import { flutter, phaseIndex } from "./flutter-state.js";
import { units } from "./units.js";

/** The map as last drawn by the core: whether it shows cells, and the canvas size, pixel scale and σ count then. */
const drawn = { cells: false, width: 0, height: 0, scale: 1, sigmas: 0 };
/** The transparent canvas stacked over the map, on which the cursor is drawn (`addMapOverlay`).
 * @type {HTMLCanvasElement | null} */
let overlay = null;
let cursorFrame = 0;

/** The map's data, drawn by the core without a marker (NaN): only when a row arrives, the case changes or the canvas is resized. */
function drawMapData() {
  const info = flutter.info, c = ui.mapPlot;
  drawn.cells = false;
  if (!info) return;
  if (!(info.rotating && state.info?.has_material)) {
    pf.draw_message(c.id, "Tailoring map", "Needs a propeller case built of one material (the fibre sweep is the map's abscissa).");
    return;
  }
  const line = info.line, sig = flutter.sigmas.length ? flutter.sigmas : Array.from({ length: info.blades }, (_, n) => 360 * n / info.blades);
  pf.draw_tailoring_map(c.id, flutter.map.rows, new Float64Array(MAP_FIBERS), new Float64Array(sig),
    line[0].mach, line[line.length - 1].mach, NaN, phaseIndex());
  // The core's pixel scale of this drawing (src/figures/mod.rs `Sheet`: backing pixels per CSS pixel, times the projector factor).
  const css = c.clientWidth;
  Object.assign(drawn, { cells: true, width: c.width, height: c.height, sigmas: sig.length,
    scale: (css > 0 ? Math.min(4, Math.max(0.5, c.width / css)) : 1) * state.presentation });
  plotted(c.id, flutter.map.rows.flatMap((r) => r.onset_mach.filter((/** @type {number | null} */ m) => m != null)));
  recordMapDraw("map");
}

/** Draw the map and its cursor (the drawing queue's "map" job), and the required damping of its rows. */
export function drawMap() {
  drawMapData();
  drawMapCursor();
  drawRequiredDamping();
}

/** The structural damping each of the map's fibre angles needs, the slider's angle marked (the drawing queue's "required" job). */
export function drawRequiredDamping() {
  const c = ui.requiredPlot, info = flutter.info;
  if (!info) return;
  if (!(info.rotating && state.info?.has_material)) {
    pf.draw_message(c.id, "Structural damping needed", "Needs a propeller case built of one material (the fibre sweep is the abscissa).");
    return;
  }
  pf.draw_required_damping(c.id, flutter.map.rows, new Float64Array(MAP_FIBERS), state.info.margin_damping ?? 0, state.fiber, units);
  plotted(c.id, flutter.map.rows.map((r) => r.required_damping_estimate).filter((z) => z != null));
  recordMapDraw("required");
}

/** The map with its cursor painted into it (the PNG export: what the user sees). */
export function drawMapForExport() {
  drawMapData();
  paintCursor(/** @type {CanvasRenderingContext2D} */ (ui.mapPlot.getContext("2d"))); // the core draws the map in 2-d
}

/** Stack the cursor's transparent canvas over the map (style.css `.map-cursor`; it takes no pointer events). */
export function addMapOverlay() {
  overlay = document.createElement("canvas");
  overlay.className = "map-cursor";
  overlay.setAttribute("aria-hidden", "true");
  // Right before the map, after its tool bar and badge: positioned absolutely at the map's own place.
  ui.mapPlot.before(overlay);
}

/** Move the cursor to the sliders' setting at the next frame (a fibre or phase slider move never redraws the map). */
export function requestMapCursor() {
  if (!cursorFrame) cursorFrame = requestAnimationFrame(() => { cursorFrame = 0; drawMapCursor(); });
}

/** The cursor on the overlay: the cell of the slider setting (the whole column for "least stable"). */
function drawMapCursor() {
  if (!overlay) return;
  const c = ui.mapPlot;
  if (overlay.width !== c.width || overlay.height !== c.height) { overlay.width = c.width; overlay.height = c.height; }
  const ctx = /** @type {CanvasRenderingContext2D} */ (overlay.getContext("2d")); // a 2-d canvas: never null
  ctx.clearRect(0, 0, overlay.width, overlay.height);
  paintCursor(ctx);
  recordMapDraw("cursor");
}

/**
 * Stroke the cursor frame on `ctx` (a canvas of the map's size) where the core drew its marker
 * (src/figures/map.rs `tailoring_map`): the cell nearest the slider's fibre sweep, 3 px wide at the
 * core's pixel scale, placed with the chart's pixel mapping of the last map drawing (`plot_coords`).
 * @param {CanvasRenderingContext2D} ctx
 */
function paintCursor(ctx) {
  const c = ui.mapPlot;
  // Nothing to mark on a note, and no old mapping on a resized canvas (its redraw, queued, draws the cursor).
  if (!drawn.cells || drawn.width !== c.width || drawn.height !== c.height || !state.info?.has_material) return;
  let k;
  try { k = pf.plot_coords(c.id); } catch { k = []; }
  if (k.length !== 8) return;
  const [l, r, t, b, x0, x1, y0, y1] = k;
  // plotters' mapping of the chart (the last pixel row and column inclusive, y upwards).
  const px = (/** @type {number} */ x) => l + Math.floor((r - 1 - l) * (x - x0) / (x1 - x0) + 1e-3);
  const py = (/** @type {number} */ y) => b - 1 + Math.ceil((t - (b - 1)) * (y - y0) / (y1 - y0) - 1e-3);
  let i = 0;
  MAP_FIBERS.forEach((f, n) => { if (Math.abs(f - state.fiber) < Math.abs(MAP_FIBERS[i] - state.fiber)) i = n; });
  const ns = drawn.sigmas, phase = phaseIndex();
  const [ya, yb] = phase >= 0 && phase < ns ? [phase - 0.5, phase + 0.5] : [-0.5, ns - 0.5];
  const [xa, xb] = [px(i - 0.5), px(i + 0.5)], [ta, tb] = [py(ya), py(yb)];
  ctx.save();
  ctx.strokeStyle = "#1a1a1a";
  ctx.lineWidth = Math.max(1, Math.round(3 * drawn.scale));
  ctx.strokeRect(xa, ta, xb - xa, tb - ta);
  ctx.restore();
}

/** The tailoring-map cell at plot coordinates (x, y): its fibre angle, phase index and row (if computed).
 * @param {number} x @param {number} y */
export function mapCell(x, y) {
  const i = Math.round(x), j = Math.round(y), fib = MAP_FIBERS[i];
  const ns = flutter.sigmas.length || flutter.info?.blades || 0;
  return { fib, j: j >= 0 && j < ns ? j : null, row: flutter.map.rows.find((q) => q.fiber_deg === fib) };
}
