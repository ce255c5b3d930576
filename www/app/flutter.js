// @ts-check
// Flutter along the operating line: the flutter workers compute (set-up, p-k solutions, tailoring
// map rows), this module schedules their jobs (a waiting solve first, then the next map row), puts
// each result into flutter-state.js and has the plots and read-outs show it.
import { FLUTTER_WORKERS, MAP_FIBERS, pf, state, ui } from "./state.js";
import {
  recordAeroProgress, recordAeroReady, recordCurves, recordDropped, recordFlutterLoad, recordFlutterNote, recordKept, recordMapDone, recordMapRow,
  recordMarginRows, recordPresolved, recordSetup, recordSetupProgress, recordSolution, recordSolve, recordStored, recordStoredShown, recordStoredSolution,
} from "./probe.js";
import { busy } from "./page.js";
import { flutterPool } from "./workers.js";
import { drawIdle, drawsSettled, scheduleDraw } from "./draw-queue.js";
import { atFiber, flutter, flutterError, setPhaseLabel, setSpeedLabel } from "./flutter-state.js";
import { scheduleFlutterDraw, setAllSigmaModes } from "./flutter-plots.js";
import { showOnset, showValidity, showWarnings } from "./flutter-readout.js";
import { drawMap } from "./tailoring-map.js";
import { storeSolution, storedSolutions } from "./storage.js";
import { loadMsg, presolveMsg, rowMsg, solveMsg } from "./protocol.js";

/** @typedef {import("./protocol.js").FlutterSolution} FlutterSolution */
/** @typedef {import("./protocol.js").PoolMsg} PoolMsg */
/** @typedef {import("./protocol.js").FlutterMsg} FlutterMsg */
/** @typedef {import("./state.js").CaseInfo} CaseInfo */

/** Send `msg` to the flutter workers (the pool is started before the first case loads). @param {FlutterMsg} msg */
const toWorkers = (msg) => /** @type {import("./flutter-state.js").FlutterPool} */ (flutter.worker).postMessage(msg);

export function startFlutterWorker() {
  flutter.worker = flutterPool(FLUTTER_WORKERS, onWorkerMessage, (text) => { flutterError(text); firstResult.resolve(); });
}

// The case's first flutter result on screen: its first solution, a failure, or no aerodynamics.
let firstResult = { promise: Promise.resolve(), resolve() {} };
/** Resolves when the current case's first flutter result is on screen, or after `capMs`: the page
 * computes its other panels then, so that the flutter workers have both cores until the plots at
 * the top of the page are drawn (SR-3, cold, browser: the first solution 2.41 → 2.20 s). */
export function firstFlutterResult(capMs = 3000) {
  return Promise.race([firstResult.promise, new Promise((r) => setTimeout(r, capMs))]);
}

/** No solution to show: a note on the three flutter canvases (kept for redraws after a resize).
 * @param {string} title @param {string} text */
function flutterMessage(title, text) {
  flutter.solution = null;
  flutter.message = [title, text];
  scheduleFlutterDraw();
}

/** The case changed: a new flutter session in the workers; plots wait for it.
 * @param {string} source the case (preset name or JSON, the Model panel's choices applied) @param {CaseInfo} info */
export function flutterLoad(source, info) {
  const token = ++flutter.token;
  firstResult.resolve(); // a load that waits for the older case goes on (and stops, superseded)
  /** @type {() => void} */
  let resolve = () => {};
  firstResult = { promise: new Promise((r) => { resolve = r; }), resolve: () => resolve() };
  Object.assign(flutter, { info, storeKey: storeKeyOf(source), ready: false, live: false, solution: null, inFlight: null, rowInFlight: null, pending: null, requested: null, sigmas: [],
    presolveInFlight: null, presolved: new Set(), presolveFailed: new Set(), kept: new Map(), pendingShown: false, storedShown: null,
    margin: new Map(), marginFailed: new Set() });
  flutter.map = { rows: [], next: 0, start: 0 };
  recordFlutterLoad();
  ui.flutterError.hidden = true;
  ui.allSigmaMode.dataset.provisional = "1"; // a new case's all-σ view opens on its onset's mode
  delete ui.allSigmaMode.dataset.chosen;
  // A link's mode waits for the case's first whole solution, which may come after the load has ended.
  if (state.restore?.mode != null) ui.allSigmaMode.dataset.linked = String(state.restore.mode);
  else delete ui.allSigmaMode.dataset.linked;
  // Not the last case's modes: the list is the new solution's (setAllSigmaModes).
  ui.allSigmaMode.replaceChildren(new Option("–", ""));
  ui.allSigmaMode.disabled = true;
  const b = Math.max(1, info.blades);
  ui.phase.max = String(b);          // n = 0 … B−1, and B = "least stable"
  const r = state.restore;
  let ph = b > 1 ? b : 0;
  if (r?.phase === "least") ph = b; else if (r?.phase != null && r.phase >= 0 && r.phase < b) ph = r.phase;
  ui.phase.value = String(b > 1 ? ph : 0); // one blade or a wing: σ = 0 only
  ui.phase.disabled = true;
  ui.speed.max = String(Math.max(0, info.line.length - 1));
  ui.speed.value = r?.speed != null && r.speed >= 0 && r.speed < info.line.length ? String(Math.round(r.speed)) : ui.speed.max;
  ui.speed.disabled = true;
  setPhaseLabel();
  setSpeedLabel();
  // A wing does not rotate: the rpm abscissa does not apply.
  /** @param {string} v the abscissa radio button of `v` (index.html has the three) */
  const axisRadio = (v) => /** @type {HTMLInputElement} */ (document.querySelector(`input[name=x-axis][value=${v}]`));
  const rpmRadio = axisRadio("rpm");
  rpmRadio.disabled = !info.rotating;
  if (!info.rotating) { axisRadio("speed").checked = true; flutter.autoAxis = true; }
  else if (flutter.autoAxis) { axisRadio("mach").checked = true; flutter.autoAxis = false; }
  ui.flutterProgressBox.hidden = false;
  ui.flutterProgress.value = 0;
  setAeroNote("");
  setProgressLine(`Setting up ${info.line.length} operating points…`);
  ui.flutterOnset.textContent = "Flutter onset: waiting for the first solution…";
  ui.flutterOnset.className = "onset na";
  ui.flutterWarnings.hidden = true;
  ui.validity.hidden = true;
  ui.mapProgress.value = 0;
  ui.mapProgressText.textContent = info.rotating && info.has_material ? "Waiting for the first flutter solution…" :
    "The tailoring map needs a propeller case with a material (fibre sweep).";
  recordFlutterNote(null);
  busy("solve", null); // an older case's solve
  if (!info.aerodynamics) { noAerodynamics(); return; }
  busy("setup", "setting up the flutter workers");
  flutterMessage(`Solving${atFiber(state.fiber)}…`,
    "The frequency and damping curves come first, then the flutter onset and the unstable bands. After the first solution the aerodynamics are prepared for every fibre angle, and then every move of the slider is drawn at once.");
  scheduleDraw("map", drawMap);
  toWorkers(loadMsg(token, source));
  // The solutions of an earlier visit (storage.js): the slider's angle drawn at once, while the
  // workers solve it again; the others kept on the page for moves there.
  storedSolutions(flutter.storeKey).then((stored) => {
    if (token !== flutter.token || stored.size === 0) return;
    for (const [f, sol] of stored) if (!flutter.kept.has(f)) flutter.kept.set(f, sol);
    recordKept(flutter.kept.keys());
    const sol = flutter.kept.get(state.fiber);
    if (sol && !flutter.solution) showStored(sol, state.fiber);
  });
}

/** The case as the stored solutions know it: the core's own JSON of `source` (a link's case, read
 * back from its compressed text, and the what-if it came from are then one case). @param {string} source */
function storeKeyOf(source) {
  try { return pf.case_json(source); } catch { return source; }
}

/** A solution kept from before (storage.js) at the slider's angle `fiber`, shown until the workers' own.
 * @param {FlutterSolution} solution @param {number} fiber */
function showStored(solution, fiber) {
  flutter.storedShown = fiber;
  recordStoredSolution(solution.onset);
  present(solution);
  scheduleFlutterDraw(() => { recordStoredShown(fiber); firstResult.resolve(); });
  setSolveNote(storedNote(fiber));
}
const storedNote = (/** @type {number} */ fiber) => `kept from before${atFiber(fiber)} (the workers solve it again)`;

/** A structural benchmark (the blade starts at the axis, `uniform-beam`): a neutral note, no set-up. */
function noAerodynamics() {
  const text = "This case is a structural benchmark with no aerodynamic model (its blade starts at the rotation axis, " +
    "where the momentum theory and the strips do not apply), so there is no flutter solution: see its natural frequencies and Campbell diagram below.";
  ui.flutterProgressBox.hidden = true;
  ui.flutterOnset.textContent = "Flutter: does not apply — a structural benchmark without aerodynamics.";
  ui.flutterOnset.className = "onset na";
  ui.speedValue.textContent = "–";
  ui.speed.setAttribute("aria-valuetext", "operating point: does not apply");
  ui.mapProgressText.textContent = "No tailoring map: the case has no aerodynamic model.";
  recordFlutterNote(text);
  flutterMessage("No aerodynamics in this case", text);
  firstResult.resolve();
  scheduleDraw("map", drawMap);
}

/** @param {PoolMsg} m */
function onWorkerMessage(m) {
  if (m.token !== flutter.token) return; // an older case
  switch (m.type) {
    case "progress": {
      ui.flutterProgress.value = m.progress;
      recordSetupProgress(m.progress);
      const n = flutter.info.line.length, done = Math.round(m.progress * n);
      setProgressLine(`Setting up: ${done} of ${n} operating points (${(m.ms / 1000).toFixed(1)} s)…`);
      busy("setup", `flutter set-up ${Math.round(100 * m.progress)} %`);
      break;
    }
    case "ready":
      busy("setup", null);
      flutter.ready = true;
      flutter.sigmas = m.sigmas;
      recordSetup(m.setupMs);
      ui.flutterProgress.value = 1;
      setProgressLine(`${flutter.info.line.length} operating points × ${m.sigmas.length} phase${m.sigmas.length === 1 ? "" : "s"} set up in ${(m.setupMs / 1000).toFixed(2)} s${m.reused ? " (aerodynamics kept from the previous case)" : ""}.`);
      ui.phase.disabled = flutter.info.blades <= 1;
      ui.speed.disabled = false;
      setPhaseLabel();
      flutter.map.start = performance.now();
      requestSolve(state.fiber, true);
      break;
    case "curves": {
      // The solve's grid roots: drawn now, the onset and bands follow in its "solution".
      const sent = flutter.inFlight;
      if (!sent || m.seq !== sent.seq || sent.shown || flutter.storedShown === m.fiber) break; // superseded, or already drawn whole
      present(m.solution);
      scheduleFlutterDraw(() => recordCurves(performance.now() - sent.sent, m.ms), { curves: true });
      break;
    }
    case "aeroProgress": {
      const pct = Math.round(100 * m.built / Math.max(1, m.total));
      recordAeroProgress(m.built / Math.max(1, m.total));
      if (!flutter.live) busy("aero", `preparing the aerodynamics for every fibre angle ${pct} %`);
      break;
    }
    case "aeroReady": {
      flutter.live = true;
      recordAeroReady(m.ms);
      busy("aero", null);
      setAeroNote(`live: the aerodynamics of every fibre angle ready (${(m.ms / 1000).toFixed(1)} s)`);
      pumpFlutter();
      break;
    }
    case "presolved": {
      if (m.seq !== flutter.presolveInFlight?.seq) break; // superseded by a solve
      flutter.presolveInFlight = null;
      markSolved(m.fiber, m.solution);
      pumpFlutter();
      break;
    }
    case "solution": {
      const sent = flutter.inFlight;
      if (!sent || m.seq !== sent.seq) break; // a superseded solve that finished anyway
      flutter.inFlight = null;
      busy("solve", null);
      markSolved(m.fiber, m.solution);
      if (!sent.shown) showSolution(m.solution, m.fiber, m.ms, m.presolved, sent.sent);
      if (flutter.map.next === 0 && flutter.info.rotating && state.info?.has_material) {
        ui.mapProgressText.textContent = "Tailoring map: starts once the aerodynamics are ready for every fibre angle.";
      }
      pumpFlutter();
      break;
    }
    case "rowResult": {
      flutter.rowInFlight = null;
      if (m.margin) { // the onset at the margin damping, for the read-out
        flutter.margin.set(m.fiber, m.row);
        recordMarginRows(flutter.margin.keys());
        if (flutter.solution?.fiber_deg === m.fiber) showOnset();
        pumpFlutter();
        break;
      }
      markSolved(m.fiber, null); // the workers keep the row's solution
      flutter.map.rows.push(m.row);
      recordMapRow(flutter.map.rows.length, m.ms);
      const n = MAP_FIBERS.length, done = flutter.map.rows.length;
      ui.mapProgress.value = done / n;
      ui.mapProgressText.textContent = `Tailoring map: ${done} of ${n} fibre angles (one p-k solve each, ${m.ms.toFixed(0)} ms)` + (done === n ? "." : "…");
      if (done === n) {
        const totalMs = performance.now() - flutter.map.start;
        recordMapDone(totalMs);
        busy("map", null);
        ui.mapProgressText.textContent += ` Done in ${(totalMs / 1000).toFixed(1)} s.`;
      } else busy("map", `tailoring map ${done}/${n}`);
      scheduleDraw("map", drawMap);
      pumpFlutter();
      break;
    }
    case "error":
      if (m.stage === "approximants") { // the solves stay exact: slower, not wrong
        busy("aero", null);
        setAeroNote(`aerodynamics solved directly (the approximants failed: ${m.message})`);
        break;
      }
      if (m.stage === "presolve") { // idle work only: that angle is solved when the slider goes there
        const ahead = flutter.presolveInFlight;
        if (ahead && m.seq === ahead.seq) {
          flutter.presolveFailed.add(ahead.fiber);
          flutter.presolveInFlight = null;
          pumpFlutter();
        }
        break;
      }
      if (m.stage === "row" && flutter.rowInFlight?.margin) { // the read-out keeps its lower bound
        flutter.marginFailed.add(flutter.rowInFlight.fiber);
        flutter.rowInFlight = null;
        pumpFlutter();
        break;
      }
      if (m.stage === "row") {
        flutter.rowInFlight = null;
        flutter.map.next = MAP_FIBERS.length; // stop the map
        busy("map", null);
        ui.mapProgressText.textContent = `Tailoring map stopped: ${m.message}`;
        pumpFlutter();
        break;
      }
      if (m.stage === "solve") {
        if (m.seq !== flutter.inFlight?.seq) break; // a superseded solve
        flutter.inFlight = null;
        busy("solve", null);
      }
      busy("setup", null);
      flutterError(`Flutter ${m.stage === "setup" ? "set-up" : m.stage} failed: ${m.message}`);
      ui.flutterOnset.textContent = "Flutter onset: not available (see the message below).";
      ui.flutterOnset.className = "onset na";
      if (m.stage !== "solve") { ui.flutterProgressBox.hidden = true; ui.mapProgressText.textContent = "No tailoring map: " + m.message; }
      flutterMessage(m.stage === "solve" ? "No flutter solution at this fibre sweep" : "No flutter solution for this case", m.message);
      if (m.stage === "solve") pumpFlutter();
      firstResult.resolve();
      break;
  }
}

/** Make `solution` (whole, or a solve's curves) the one shown: the mode list and the read-outs
 * (the caller schedules the drawing). @param {FlutterSolution} solution */
function present(solution) {
  flutter.solution = solution;
  flutter.message = null;
  setAllSigmaModes(solution);
  ui.flutterError.hidden = true;
  showOnset();
  showWarnings();
  showValidity();
}

/** Show the solution at `fiber` (solved in `ms`; `presolved`: solved ahead) and draw it; the round
 * trip counts from `sent`.
 * @param {FlutterSolution} solution @param {number} fiber @param {number} ms @param {boolean | undefined} presolved @param {number} sent */
function showSolution(solution, fiber, ms, presolved, sent) {
  flutter.storedShown = null;
  recordSolution(ms, !!presolved, solution.onset, solution.warnings.length);
  present(solution);
  scheduleFlutterDraw(() => {
    recordSolve(fiber, performance.now() - sent);
    firstResult.resolve();
  });
  setSolveNote(presolved ? `from memory: Λ_F = ${fiber}° (solved ahead or before)` : `solve${atFiber(fiber)}: ${ms.toFixed(0)} ms`);
}

/** The progress line's set-up text, keeping the note of a stored solution on screen.
 * @param {string} text */
function setProgressLine(text) {
  ui.flutterProgressText.textContent = text;
  if (flutter.storedShown != null) setSolveNote(storedNote(flutter.storedShown));
}

/** The aerodynamics' state (preparing, live), kept on the progress line's second part.
 * @param {string} text */
function setAeroNote(text) {
  flutter.aeroNote = text;
  ui.flutterAeroState.textContent = text;
  ui.flutterAeroState.dataset.live = flutter.live ? "1" : "0";
}

/** The progress line's note on the last solve, after the set-up text (it replaces the one before).
 * @param {string} text */
function setSolveNote(text) {
  ui.flutterProgressText.textContent = ui.flutterProgressText.textContent.replace(/ · (solv|from |kept from).*$/, "") + ` · ${text}`;
}

/** Solutions kept on the page for the slider's angles nearest its current one: a move there is
 * drawn without asking the workers (which keep every angle they solved, at most one per degree). */
const PAGE_KEPT = 11;

/** The workers hold the solution at `fiber` now; the page keeps it too while it is among the
 * PAGE_KEPT nearest the slider. @param {number} fiber @param {FlutterSolution | null} solution */
function markSolved(fiber, solution) {
  flutter.presolved.add(fiber);
  recordPresolved(flutter.presolved);
  if (!solution) return;
  flutter.kept.set(fiber, solution);
  const far = [...flutter.kept.keys()].sort((a, b) => Math.abs(b - state.fiber) - Math.abs(a - state.fiber));
  const dropped = far.slice(0, Math.max(0, flutter.kept.size - PAGE_KEPT));
  for (const f of dropped) flutter.kept.delete(f);
  recordKept(flutter.kept.keys());
  if (!flutter.kept.has(fiber)) return;
  const key = flutter.storeKey;
  storeSolution(key, fiber, solution, dropped).then((written) => { // for a later visit
    if (written) recordStored(key, fiber);
  });
}

/** Send the next job: a waiting solve first, even while a map row runs (the workers take it between
 * the row's phases) and in place of a solve in flight (its result would be stale: the workers drop
 * it at their next turn, so the newest angle waits for one turn, not for a whole solve); else, with
 * nothing in flight, idle work: the slider's angles within PRESOLVE_BEFORE_MAP degrees solved
 * ahead, the next tailoring-map row, and once the map is done the other angles. */
function pumpFlutter() {
  if (!flutter.ready) return;
  if (flutter.pending != null) {
    if (flutter.inFlight) recordDropped();
    const fiber = flutter.pending;
    flutter.pending = null;
    const seq = ++flutter.seq;
    flutter.inFlight = { kind: "solve", seq, fiber, sent: performance.now(), shown: flutter.pendingShown };
    flutter.pendingShown = false;
    flutter.presolveInFlight = null; // the workers drop it for this solve
    flutter.requested = fiber;
    toWorkers(solveMsg(flutter.token, seq, fiber));
    busy("solve", `flutter solve${atFiber(fiber)}`);
    if (!flutter.inFlight.shown && flutter.storedShown !== fiber) setSolveNote(`solving${atFiber(fiber)}…`); // a shown angle keeps its note
    return;
  }
  const map = flutter.map;
  if (flutter.inFlight || flutter.rowInFlight || flutter.presolveInFlight || !flutter.solution) return;
  const mapLeft = flutter.info.rotating && state.info?.has_material && map.next < MAP_FIBERS.length;
  // Idle work: the shown angle's onset at the margin damping, the slider's nearest angles solved
  // ahead, then the map's rows, then the other angles.
  const margin = marginWanted();
  const ahead = margin ?? nextPresolve(mapLeft ? PRESOLVE_BEFORE_MAP : Infinity);
  if (ahead != null && !drawIdle()) {
    // Not while the page draws: the workers would take the cores from the drawing.
    if (!flutter.presolveWaiting) {
      flutter.presolveWaiting = true;
      drawsSettled().then(() => { flutter.presolveWaiting = false; pumpFlutter(); });
    }
  } else if (margin != null) {
    const seq = ++flutter.seq;
    flutter.rowInFlight = { kind: "row", seq, fiber: margin, sent: performance.now(), margin: true };
    toWorkers(rowMsg(flutter.token, seq, margin, true));
  } else if (ahead != null) {
    const seq = ++flutter.seq;
    flutter.presolveInFlight = { kind: "presolve", seq, fiber: ahead };
    toWorkers(presolveMsg(flutter.token, seq, ahead));
  } else if (mapLeft) {
    const fiber = MAP_FIBERS[map.next++];
    const seq = ++flutter.seq;
    flutter.rowInFlight = { kind: "row", seq, fiber, sent: performance.now() };
    toWorkers(rowMsg(flutter.token, seq, fiber));
  }
}

/** The angle of the solution shown when its onset at the margin damping ζ_m is still to be solved
 * (not where the case's own damping is ζ_m: the solution is that onset), else null. */
function marginWanted() {
  const sol = flutter.solution;
  if (!sol || !flutter.info.rotating || !sol.bands?.length) return null;
  if ((sol.model?.margin_damping ?? 0) === (sol.model?.structural_damping ?? 0)) return null;
  const f = sol.fiber_deg;
  return flutter.margin.has(f) || flutter.marginFailed.has(f) ? null : f;
}

/** The slider's angles within this many degrees of its current one are solved ahead before the
 * tailoring map's rows (the others after them). */
const PRESOLVE_BEFORE_MAP = 3;

/** The next fibre angle to solve ahead while the user is idle, within `reach` degrees of the
 * slider's: its positions nearest the current one first, each at most once per case; null when
 * none is left (or the case has no fibre angle). A move to a solved angle is drawn without a solve.
 * @param {number} reach @returns {number | null} */
function nextPresolve(reach) {
  if (!flutter.info.rotating || !state.info?.has_material) return null;
  const lo = Number(ui.fiber.min), hi = Number(ui.fiber.max), step = Number(ui.fiber.step) || 1;
  const at = Math.round(state.fiber / step) * step;
  for (let d = 0; d <= Math.min(hi - lo, reach); d += step) {
    for (const v of d === 0 ? [at] : [at + d, at - d]) {
      if (v >= lo && v <= hi && !flutter.presolved.has(v) && !flutter.presolveFailed.has(v)) return v;
    }
  }
  return null;
}

/** Ask for the solution at `fiber`: it replaces a solve in flight at another angle. A solution the
 * page keeps is drawn at once (a solve in flight is then replaced by one the workers answer from
 * memory, so that they stop it). @param {number} fiber [deg] @param {boolean} [force] a solve even where one is kept */
export function requestSolve(fiber, force = false) {
  if (!flutter.ready) return;
  if (flutter.inFlight?.kind === "solve" && flutter.inFlight.fiber === fiber && !force) { flutter.pending = null; return; }
  if (!force && !flutter.inFlight && fiber === flutter.requested && flutter.solution) return;
  const kept = force ? null : flutter.kept.get(fiber);
  if (kept) {
    flutter.requested = fiber;
    flutter.pending = null;
    showSolution(kept, fiber, 0, true, performance.now());
    if (flutter.inFlight) { flutter.pending = fiber; flutter.pendingShown = true; pumpFlutter(); }
    return;
  }
  flutter.pending = fiber;
  flutter.pendingShown = false;
  pumpFlutter();
}
