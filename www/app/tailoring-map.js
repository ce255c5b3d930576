// The tailoring map: its data drawn by the core when a row arrives, the cursor on a transparent
// overlay canvas (so that a slider move never redraws the map), a click on a cell.
import { MAP_FIBERS, pf, state, ui } from "./state.js";
import { probe } from "./probe.js";
import { plotted } from "./draw-queue.js";
import { onFiberChange } from "./controls.js";
import { flutter, phaseIndex } from "./flutter.js";
import { onPhaseInput } from "./flutter-plots.js";
import { plotPoint } from "./hover.js";

export function drawMap() {
  const info = flutter.info;
  if (!info) return;
  if (!(info.rotating && state.info?.has_material)) {
    pf.draw_message(ui.mapPlot.id, "Tailoring map", "Needs a propeller case built of one material (the fibre sweep is the map's abscissa).");
    return;
  }
  const line = info.line, sig = flutter.sigmas.length ? flutter.sigmas : Array.from({ length: info.blades }, (_, n) => 360 * n / info.blades);
  pf.draw_tailoring_map(ui.mapPlot.id, flutter.map.rows, new Float64Array(MAP_FIBERS), new Float64Array(sig),
    line[0].mach, line[line.length - 1].mach, state.fiber, phaseIndex());
  plotted(ui.mapPlot.id, flutter.map.rows.flatMap((r) => r.onset_mach.filter((m) => m != null)));
  probe.map.drawCount += 1;
}

/** The tailoring-map cell at plot coordinates (x, y): its fibre angle, phase index and row (if computed). */
export function mapCell(x, y) {
  const i = Math.round(x), j = Math.round(y), fib = MAP_FIBERS[i];
  const ns = flutter.sigmas.length || flutter.info?.blades || 0;
  return { fib, j: j >= 0 && j < ns ? j : null, row: flutter.map.rows.find((q) => q.fiber_deg === fib) };
}

/** A click on the tailoring map sets the fibre slider and the phase slider to that cell. */
export function mapClick(e) {
  const p = plotPoint(ui.mapPlot, e);
  if (!p || !state.info?.has_material) return;
  const { fib, j } = mapCell(p.x, p.y);
  if (fib == null || j == null) return;
  if (!ui.phase.disabled) { ui.phase.value = String(j); onPhaseInput(); }
  ui.fiber.value = String(fib);
  onFiberChange();
}
