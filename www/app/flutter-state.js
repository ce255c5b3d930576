// @ts-check
// The flutter state: the last solution and what the flutter jobs need to know (flutter.js fills
// it), flutter errors shown under the plots, and the reading of the phase and operating-point
// sliders and of the abscissa choice.
import { radio, ui } from "./state.js";
import { recordFlutterError, recordPhase } from "./probe.js";
import { fmtRotor } from "./units.js";

/** @typedef {import("./protocol.js").FlutterSolution} FlutterSolution */
/** @typedef {import("./protocol.js").MapRow} MapRow */
/** @typedef {import("./protocol.js").FlutterMsg} FlutterMsg */
/** @typedef {import("./state.js").CaseInfo} CaseInfo */
/** The flutter worker pool as one worker (workers.js `flutterPool`).
 * @typedef {{count: number, postMessage: (msg: FlutterMsg) => void}} FlutterPool */
/** A solve the workers run (`shown`: its angle is drawn already, from the page's solutions).
 * @typedef {{kind: "solve", seq: number, fiber: number, sent: number, shown: boolean}} SolveInFlight */
/** A map row or (with `margin`) a margin row the workers run.
 * @typedef {{kind: "row", seq: number, fiber: number, sent: number, margin?: boolean}} RowInFlight */
/** @typedef {{kind: "presolve", seq: number, fiber: number}} PresolveInFlight */
/**
 * @typedef {{
 *   worker: FlutterPool | null, token: number, info: CaseInfo | null, ready: boolean, live: boolean,
 *   solution: FlutterSolution | null, sigmas: number[], storeKey: string, aeroNote: string,
 *   inFlight: SolveInFlight | null, rowInFlight: RowInFlight | null, margin: Map<number, MapRow>, marginFailed: Set<number>,
 *   pending: number | null, presolveInFlight: PresolveInFlight | null, presolved: Set<number>, presolveFailed: Set<number>,
 *   presolveWaiting: boolean, kept: Map<number, FlutterSolution>, storedShown: number | null, pendingShown: boolean,
 *   seq: number, requested: number | null, autoAxis: boolean, message: [string, string] | null,
 *   map: {rows: MapRow[], next: number, start: number},
 * }} FlutterState
 */

/** The flutter jobs' state and the last solution: flutter.js writes it; the plots, read-outs, map, hover and exports read it.
 * @type {FlutterState} */
export const flutter = {
  worker: null, token: 0, info: null, ready: false, live: false, solution: null, sigmas: [], storeKey: "", aeroNote: "",
  inFlight: null,    // {kind: "solve", seq, fiber, sent} of the solve the workers are running
  rowInFlight: null, // {kind: "row", seq, fiber, sent, margin} of the map row or margin row (the workers run a solve between its phases)
  margin: new Map(),  // fibre angle → the row solved at the margin damping ζ_m (the read-out's onset at ζ_m)
  marginFailed: new Set(),
  pending: null,     // the newest fibre sweep asked for meanwhile (older ones are dropped)
  presolveInFlight: null, // {kind: "presolve", seq, fiber} of the angle the workers solve ahead
  presolved: new Set(),   // the angles solved ahead (a move there is drawn without a solve)
  presolveFailed: new Set(),
  presolveWaiting: false, // a presolve waits for the page's drawing to end
  kept: new Map(),        // fibre angle → solution kept on the page (flutter.js, PAGE_KEPT nearest the slider; storage.js keeps them for a later visit)
  storedShown: null,      // the angle of the solution shown from an earlier visit, until the workers' own
  pendingShown: false,    // the pending solve's angle is already drawn (from `kept`)
  seq: 0, requested: null, autoAxis: false, message: null,
  map: { rows: [], next: 0, start: 0 },
};

/** " at Λ_F = …°" where the case has a material (a case of section properties has no fibre sweep). */
export const atFiber = (/** @type {number} */ fiber) => (flutter.info?.has_material ? ` at Λ_F = ${fiber}°` : "");

/** A flutter failure, shown under the flutter plots (and in the probe).
 * @param {string} text */
export function flutterError(text) {
  ui.flutterError.textContent = text;
  ui.flutterError.hidden = false;
  recordFlutterError(text);
  console.warn("flutter:", text); // shown in the page, so a warning and not console.error
}

/** Phase index for the plots: n, or −1 for "least stable". */
export function phaseIndex() {
  const v = Number(ui.phase.value), b = Number(ui.phase.max);
  return v >= b ? -1 : v;
}

export function setPhaseLabel() {
  const n = phaseIndex(), b = Math.max(1, flutter.info?.blades ?? 1);
  const text = n < 0 ? "least stable" : `${(360 * n / b).toFixed(1).replace(/\.0$/, "")}° (n = ${n})`;
  ui.phaseValue.textContent = text;
  ui.phase.setAttribute("aria-valuetext", n < 0 ? "interblade phase: least stable" : `interblade phase ${text.replace("°", " degrees")}`);
  recordPhase(n);
}

export function setSpeedLabel() {
  const p = flutter.info?.line[Number(ui.speed.value)];
  if (!p) { ui.speedValue.textContent = "–"; return; }
  const parts = [`M ${p.mach.toFixed(3)}`];
  if (flutter.info.rotating) parts.push(fmtRotor(p.rpm));
  parts.push(`${p.speed_m_s.toFixed(1)} m/s`);
  ui.speedValue.textContent = parts.join(" · ");
  ui.speed.setAttribute("aria-valuetext", `operating point: flight Mach ${p.mach.toFixed(3)}, ${flutter.info.rotating ? fmtRotor(p.rpm) + ", " : ""}${p.speed_m_s.toFixed(1)} metres per second`);
}

export function xAxis() {
  return radio("x-axis") || "mach";
}
