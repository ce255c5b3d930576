// The drawing queue: plotters draws on the main thread, one plot per task, each plot from its newest
// data only, so that no slider move blocks the page.
import { probe } from "./probe.js";
import { showError } from "./page.js";

export const drawQueue = new Map(); // key → fn (the newest drawing of that plot)
let drawTimer = 0;
export function scheduleDraw(key, fn) {
  drawQueue.delete(key);
  drawQueue.set(key, fn);
  if (!drawTimer) drawTimer = setTimeout(runDraw, 0);
}
function runDraw() {
  drawTimer = 0;
  const [key, fn] = drawQueue.entries().next().value ?? [];
  if (!key) return;
  drawQueue.delete(key);
  const t0 = performance.now();
  try { fn(); } catch (e) { showError(e, `Drawing ${key} failed`); }
  const t = performance.now() - t0;
  probe.longestDrawMs = Math.max(probe.longestDrawMs, t);
  probe.drawTimes[key] = Math.max(probe.drawTimes[key] ?? 0, t);
  probe.lastDrawTimes[key] = t;
  if (drawQueue.size) drawTimer = setTimeout(runDraw, 0);
}
/** Resolve once every queued drawing has run. */
export const drawsSettled = () => new Promise((resolve) => {
  const check = () => (drawQueue.size || drawTimer ? setTimeout(check, 5) : resolve());
  check();
});

/** Keep the numbers drawn on canvas `id` (for the finite check and the CSV export). */
export function plotted(id, data) { probe.plotted[id] = data; }

/** True when no drawing is queued (the browser test waits for it before screenshots). */
export const drawIdle = () => drawQueue.size === 0 && !drawTimer;
