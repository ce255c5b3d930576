// @ts-check
// Mode shapes (paper Fig. 14) and their animation.
import { MODE_COUNT, pf, state, ui } from "./state.js";
import { recordShapesDraw, recordShapesFrame, recordShapesShown, recordShapesSolve } from "./probe.js";
import { panelsWaiting } from "./page.js";
import { chan, failed } from "./workers.js";
import { drawQueue, plotted, scheduleDraw } from "./draw-queue.js";
import { fmtRotor, units } from "./units.js";
/** A mode of the core's mode shapes (`mode_shapes`).
 * @typedef {{label: string, coupling: number, lead: number[], flap: number[], torsion: number[], elongation: number[]}} ModeShape */

export async function computeShapes() {
  if (!state.info) return;
  const fiber = state.fiber, rpm = state.rpm;
  const r = await chan.shapes("mode_shapes", [state.source, fiber, rpm, MODE_COUNT]);
  if (!r) return;
  if (failed(r)) { ui.shapesNote.textContent = `Mode shapes: ${r.error}`; return; }
  state.shapes = r.result;
  shapesMs = r.ms;
  recordShapesSolve(r.ms);
  showShapesNote();
  scheduleDraw("shapes", () => { drawShapes(anim.on ? anim.scale : 1); recordShapesShown(fiber); });
}

let shapesMs = 0; // the worker's time for the shapes shown

/** The note under the mode shapes, in the rotor-speed unit shown (written again when it changes). */
export function showShapesNote() {
  const r = state.shapes;
  if (!r || !state.info) return;
  // The fibre sweep and rotor speed where the case has them (not a wing of section properties).
  const at = [state.info.has_material ? `Λ_F = ${r.fiber_deg}°` : "", state.info.rotating ? fmtRotor(r.rpm) : ""].filter(Boolean).join(", ");
  ui.shapesNote.textContent = `Mode shapes${at ? ` at ${at}` : ""}: computed in ${shapesMs.toFixed(0)} ms. Coupling: ` +
    r.modes.map((/** @type {ModeShape} */ m, /** @type {number} */ i) => `mode ${i + 1} (${m.label}) ${m.coupling.toExponential(2)}`).join(", ") + ".";
}

/** @param {number} scale the shapes' factor (the animation's sin ωt) */
export function drawShapes(scale) {
  if (panelsWaiting() || !state.shapes) return;
  pf.draw_mode_shapes(ui.shapesPlot.id, state.shapes, scale, units);
  plotted(ui.shapesPlot.id, [...state.shapes.radius, ...state.shapes.modes.flatMap((/** @type {ModeShape} */ m) => [...m.lead, ...m.flap, ...m.torsion, ...m.elongation, m.coupling])]);
  recordShapesDraw(state.shapes.modes.map((/** @type {ModeShape} */ m) => m.coupling));
}

// Animation: the shapes scaled by sin ωt (ω slowed down to one cycle per 1.6 s for the eye), drawn
// on the main thread at most every 40 ms.
export const anim = { on: false, frame: 0, last: 0, scale: 1 };
/** @param {number} t the frame's time [ms] */
function animate(t) {
  anim.frame = 0;
  if (!anim.on) return;
  if (t - anim.last >= 40 && state.shapes && !drawQueue.size) {
    anim.last = t;
    anim.scale = Math.sin(2 * Math.PI * t / 1600);
    drawShapes(anim.scale);
    recordShapesFrame();
  }
  anim.frame = requestAnimationFrame(animate);
}
/** @param {boolean} on */
export function setAnimation(on) {
  anim.on = on;
  if (on && !anim.frame) anim.frame = requestAnimationFrame(animate);
  if (!on) { if (anim.frame) cancelAnimationFrame(anim.frame); anim.frame = 0; anim.scale = 1; scheduleDraw("shapes", () => drawShapes(1)); }
}
