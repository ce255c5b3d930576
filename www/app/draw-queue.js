// @ts-check
// The drawing queue: plotters draws on the main thread, one plot per task, each plot from its newest
// data only, so that no slider move blocks the page. Urgent plots (the flutter plots, which a
// fibre move waits for) go before the others, in the order they were asked for.
import { recordDraw, recordPlotted } from "./probe.js";
import { showError } from "./page.js";
import { nextDrawKey } from "./queues.js";

/** @type {Map<string, {fn: () => void, urgent: boolean}>} */
export const drawQueue = new Map(); // key → {fn, urgent} (the newest drawing of that plot)
// The next plot runs in a task of its own posted on a message channel: a chain of setTimeout(0)
// is clamped to 4 ms per step after five, and the input events still come between two tasks.
let drawTimer = 0;
const tasks = new MessageChannel();
tasks.port1.onmessage = () => runDraw();
const nextTask = () => { drawTimer = 1; tasks.port2.postMessage(0); };
/** Draw plot `key` with `fn` in a task of its own (`urgent`: before the others).
 * @param {string} key @param {() => void} fn @param {boolean} [urgent] */
export function scheduleDraw(key, fn, urgent = false) {
  drawQueue.delete(key);
  drawQueue.set(key, { fn, urgent });
  if (!drawTimer) nextTask();
}
function runDraw() {
  drawTimer = 0;
  const key = nextDrawKey(drawQueue), entry = key === undefined ? undefined : drawQueue.get(key);
  if (key === undefined || !entry) return;
  const { fn } = entry;
  drawQueue.delete(key);
  const t0 = performance.now();
  try { fn(); } catch (e) { showError(e, `Drawing ${key} failed`); }
  const t = performance.now() - t0;
  recordDraw(key, t);
  for (const f of drawnListeners) f(key);
  if (drawQueue.size) nextTask();
}
/** @type {((key: string) => void)[]} */
const drawnListeners = [];
/** Call `f(key)` after each drawing (the hover read-out follows a plot redrawn under a still pointer).
 * @param {(key: string) => void} f */
export function onDrawn(f) { drawnListeners.push(f); }

/** Resolve once every queued drawing has run.
 * @returns {Promise<void>} */
export const drawsSettled = () => new Promise((resolve) => {
  const check = () => (drawQueue.size || drawTimer ? setTimeout(check, 5) : resolve());
  check();
});

/** Keep the numbers drawn on canvas `id` (for the finite check and the CSV export).
 * @param {string} id @param {unknown} data */
export function plotted(id, data) { recordPlotted(id, data); }

/** True when no drawing is queued (the browser test waits for it before screenshots). */
export const drawIdle = () => drawQueue.size === 0 && !drawTimer;
