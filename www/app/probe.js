// @ts-check
// The test probe `window.__propflutter`: timings, counters and the last plotted numbers, read by
// the browser test (tests/browser/page.test.mjs). It is written here only: the other modules call
// the record* functions below (one per event), and www/main.js adds the probe's functions
// (`addProbeFunctions`). The fields and their meanings are the browser test's contract.
import { MAP_FIBERS } from "./state.js";

/** @typedef {{line: number, column: number, offset: number}} SyntaxAt */
/** The probe's flutter part (see the comments in the object below).
 * @typedef {{
 *   ready: boolean, progress: number, setupMs: number | null, lastSolveMs: number | null, lastRoundTripMs: number | null,
 *   lastDrawMs: number | null, phaseRedrawMs: number | null, speedRedrawMs: number | null, solveCount: number,
 *   droppedCount: number, drawCount: number, fiberDeg: number | null, phase: number | null, onset: unknown,
 *   verdict: string | null, warnings: number, error: string | null, validityWarnings: number, note: string | null,
 *   firstDrawAt: number | null, solveDrawnAt: number | null, curvesCount: number, lastCurvesRoundTripMs: number | null,
 *   lastCurvesSolveMs: number | null, firstCurvesAt: number | null, presolved: number[], kept: number[],
 *   lastFromPresolved: boolean, fromStorage: boolean, stored: {key: string, fiber: number}[], marginRows: number[],
 *   marginOnset: {fiber: number, mach: number | null, open: boolean} | null,
 *   aeroProgress?: number, aeroReadyAt?: number | null, aeroReadyMs?: number | null,
 * }} FlutterProbe */
/** The functions www/main.js adds (for the browser test).
 * @typedef {{
 *   cascadeBenchRun: (n?: number) => Promise<{n: number, usPerSet: number}>,
 *   wasmMemory: () => Promise<{page: number, studies: unknown}>,
 *   csvOf: (id: string) => unknown, plotTexts: (id: string) => unknown, plotCoords: (id: string) => number[],
 *   idle: () => boolean, bundle: () => unknown,
 * }} ProbeFunctions */
/** @typedef {{
 *   ready: boolean, busy: boolean, preset: string | null, fiberDeg: number | null,
 *   lastComputeMs: number | null, sweepComputeMs: number | null, campbellComputeMs: number | null, drawMs: number | null,
 *   drawCount: number, fiberDrawCount: number, campbellDrawCount: number, computeCount: number, campbellSpeeds: number | null,
 *   lastError: string | null, errorCount: number, hashPending: boolean, longestDrawMs: number,
 *   drawTimes: Record<string, number>, lastDrawTimes: Record<string, number>, flutter: FlutterProbe,
 *   map: {rows: number, of: number, done: boolean, rowMs: number | null, totalMs: number | null, drawCount: number, cursorDrawCount: number, requiredDrawCount: number},
 *   shapes: {fiberDeg: number | null, drawCount: number, ms: number | null, couplings: number[] | null, frames: number},
 *   teaching: {liftMs: number | null, sectionMs: number | null, liftDrawCount: number, sectionDrawCount: number, error: string | null},
 *   supersededCount: number, plotted: Record<string, unknown>, cascadeBench: {n: number, usPerSet: number} | null,
 *   loadError?: string, presentation?: number, syntaxAt?: SyntaxAt | null, stale?: boolean,
 *   designError?: string | null, designApplied?: number, lastNearest?: object, lastHover?: string | null, rpmOffLine?: "above" | "below" | null,
 * } & Partial<ProbeFunctions>} Probe */

/** The probe: read it anywhere, write it only through the functions below.
 * @type {Probe} */
export const probe = (/** @type {Window & {__propflutter?: Probe}} */ (window).__propflutter = {
  ready: false, busy: false, preset: null, fiberDeg: null,
  lastComputeMs: null, sweepComputeMs: null, campbellComputeMs: null, drawMs: null,
  drawCount: 0, fiberDrawCount: 0, campbellDrawCount: 0, computeCount: 0, campbellSpeeds: null,
  lastError: null, errorCount: 0,
  // An URL write waiting out its 150 ms (url-state.js): the URL does not yet show the last change.
  hashPending: false, longestDrawMs: 0, drawTimes: {}, lastDrawTimes: {},
  // Flutter (worker): set-up and solve times [ms] as measured in the worker, the round trip
  // slider move → solution drawn, and the redraw after a phase-slider move (no recompute).
  flutter: {
    ready: false, progress: 0, setupMs: null, lastSolveMs: null, lastRoundTripMs: null, lastDrawMs: null,
    phaseRedrawMs: null, speedRedrawMs: null, solveCount: 0, droppedCount: 0, drawCount: 0,
    fiberDeg: null, phase: null, onset: null, verdict: null, warnings: 0, error: null, validityWarnings: 0,
    note: null, // the neutral note of a case without aerodynamics (no flutter set-up)
    // performance.now() (ms since navigation start) when the first flutter plots were all drawn, and
    // when the last solve was (`solveCount`)
    firstDrawAt: null, solveDrawnAt: null,
    // The curves of a solve (its grid roots), drawn before its onset is located: how many were
    // drawn, the round trip slider move → curves drawn, the grid stage in the worker, and when the
    // first were drawn.
    curvesCount: 0, lastCurvesRoundTripMs: null, lastCurvesSolveMs: null, firstCurvesAt: null,
    // The fibre angles the workers hold solved (ahead while idle, or asked for), those the page
    // keeps too (drawn without the workers), and whether the last solution drawn was one of them.
    presolved: [], kept: [], lastFromPresolved: false,
    // Whether the solution drawn last came from an earlier visit (storage.js), and the solutions
    // written for a later visit (case key, fibre angle [deg]), in the order written.
    fromStorage: false, stored: [],
    // The angles whose onset at the margin damping the workers solved, and that onset as the
    // read-out shows it ({fiber, mach, open}; null while it is solved or where not needed).
    marginRows: [], marginOnset: null,
  },
  map: { rows: 0, of: MAP_FIBERS.length, done: false, rowMs: null, totalMs: null, drawCount: 0, cursorDrawCount: 0, requiredDrawCount: 0 },
  shapes: { fiberDeg: null, drawCount: 0, ms: null, couplings: null, frames: 0 },
  teaching: { liftMs: null, sectionMs: null, liftDrawCount: 0, sectionDrawCount: 0, error: null },
  supersededCount: 0,
  /** The numbers of the last data drawn on each canvas (for the NaN check of the browser test). */
  plotted: {},
  cascadeBench: null,
});


// ---- the page and its case ----------------------------------------------------------------------

/** The wasm module did not load (main.js). @param {string} text */
export function recordLoadError(text) { probe.loadError = text; }
/** The page is wired and its first case loaded (main.js). */
export function recordReady() { probe.ready = true; }
/** The probe's functions (main.js). @param {ProbeFunctions} fns */
export function addProbeFunctions(fns) { Object.assign(probe, fns); }
/** The cascade benchmark's result (µs per coefficient set over `n` sets). @param {number} n @param {number} usPerSet */
export function recordCascadeBench(n, usPerSet) { return (probe.cascadeBench = { n, usPerSet }); }
/** A case load or a rotor-speed change computes (true) or has ended (false); the controls wait for it. @param {boolean} on */
export function recordBusy(on) { probe.busy = on; }
/** Whether a case load or a rotor-speed change is computing (`recordBusy`). */
export const isBusy = () => probe.busy;
/** A case shown at fibre sweep `fiber` [deg]: its preset name or "custom" (the load has ended).
 * @param {string} preset @param {number} fiber */
export function recordCaseShown(preset, fiber) { probe.preset = preset; probe.fiberDeg = fiber; probe.busy = false; }
/** Every panel is drawn at fibre sweep `fiber` [deg] (a slider move has ended). @param {number} fiber */
export function recordFiber(fiber) { probe.fiberDeg = fiber; }
/** An error shown in the error box. @param {string} text */
export function recordError(text) { probe.lastError = text; probe.errorCount += 1; }
/** The error box emptied (`errorCount` keeps the history). */
export function recordErrorCleared() { probe.lastError = null; }
/** Whether an error is shown (`recordError`). */
export const errorShown = () => !!probe.lastError;
/** The projector mode's factor. @param {number} f */
export function recordPresentation(f) { probe.presentation = f; }
/** Where the case editor's JSON fails to parse (case-errors.js). @param {SyntaxAt} at */
export function recordSyntaxAt(at) { probe.syntaxAt = at; }
/** Whether the plots show an older case than the editor's (case-errors.js). @param {boolean} on */
export function recordStale(on) { probe.stale = on; }
/** The design form's error (null: none). @param {string | null} text */
export function recordDesignError(text) { probe.designError = text; }
/** A what-if of the design form loaded. */
export function recordDesignApplied() { probe.designApplied = (probe.designApplied ?? 0) + 1; }
/** Whether the URL still waits for a write (url-state.js, 150 ms after a change). @param {boolean} on */
export function recordHashPending(on) { probe.hashPending = on; }
/** Whether the rotor speed of the fibre plot lies "above" or "below" the operating line, or null (units.js). @param {"above" | "below" | null} off */
export function recordRpmOffLine(off) { probe.rpmOffLine = off; }
/** A request of a coalescing channel dropped for a newer one (workers.js). */
export function recordSuperseded() { probe.supersededCount += 1; }

// ---- drawing ------------------------------------------------------------------------------------

/** A drawing of the queue (draw-queue.js) took `ms`. @param {string} key @param {number} ms */
export function recordDraw(key, ms) {
  probe.longestDrawMs = Math.max(probe.longestDrawMs, ms);
  probe.drawTimes[key] = Math.max(probe.drawTimes[key] ?? 0, ms);
  probe.lastDrawTimes[key] = ms;
}
/** The numbers drawn on canvas `id` (the finite check and the CSV export). @param {string} id @param {unknown} data */
export function recordPlotted(id, data) { probe.plotted[id] = data; }
/** A fibre sweep or a Campbell diagram computed in `ms` (in the worker).
 * @param {"sweep" | "campbell"} kind @param {number} ms */
export function recordCompute(kind, ms) {
  if (kind === "sweep") probe.sweepComputeMs = ms; else probe.campbellComputeMs = ms;
  probe.lastComputeMs = ms;
  probe.computeCount += 1;
}
/** A drawing of the frequency figures took `ms`. @param {number} ms */
export function recordFrequencyDraw(ms) { probe.drawMs = ms; probe.drawCount += 1; }
/** The fibre sweep drawn. */
export function recordFiberDraw() { probe.fiberDrawCount += 1; }
/** The Campbell diagram drawn, with `speeds` rotor speeds (null: the modes at rest). @param {number | null} speeds */
export function recordCampbellDraw(speeds) { probe.campbellSpeeds = speeds; probe.campbellDrawCount += 1; }
/** The plot point nearest the pointer (hover.js). @param {object} n */
export function recordNearest(n) { probe.lastNearest = n; }
/** The hover read-out's text. @param {string | null} text */
export function recordHover(text) { probe.lastHover = text; }

// ---- mode shapes, teaching panel ----------------------------------------------------------------

/** Mode shapes computed in `ms` (in the worker). @param {number} ms */
export function recordShapesSolve(ms) { probe.shapes.ms = ms; }
/** The mode shapes at fibre sweep `fiber` [deg] drawn. @param {number} fiber */
export function recordShapesShown(fiber) { probe.shapes.fiberDeg = fiber; }
/** A drawing of the mode shapes, their couplings. @param {number[]} couplings */
export function recordShapesDraw(couplings) { probe.shapes.couplings = couplings; probe.shapes.drawCount += 1; }
/** A frame of the animation. */
export function recordShapesFrame() { probe.shapes.frames += 1; }
/** The teaching panel's error (null: none). @param {string | null} text */
export function recordTeachingError(text) { probe.teaching.error = text; }
/** C′(k) or the section coefficients computed in `ms`. @param {"lift" | "section"} kind @param {number} ms */
export function recordTeachingSolve(kind, ms) { if (kind === "lift") probe.teaching.liftMs = ms; else probe.teaching.sectionMs = ms; }
/** C′(k) or the section coefficients drawn. @param {"lift" | "section"} kind */
export function recordTeachingDraw(kind) { if (kind === "lift") probe.teaching.liftDrawCount += 1; else probe.teaching.sectionDrawCount += 1; }

// ---- flutter ------------------------------------------------------------------------------------

/** A new case's flutter: the flutter and map fields of the last case reset. */
export function recordFlutterLoad() {
  Object.assign(probe.flutter, { ready: false, aeroProgress: 0, aeroReadyAt: null, aeroReadyMs: null, progress: 0, setupMs: null, fiberDeg: null, onset: null, warnings: 0, error: null, presolved: [], kept: [], fromStorage: false, marginRows: [], marginOnset: null });
  Object.assign(probe.map, { rows: 0, done: false, rowMs: null, totalMs: null });
}
/** The neutral note of a case without aerodynamics (null: none). @param {string | null} text */
export function recordFlutterNote(text) { probe.flutter.note = text; }
/** A flutter failure shown. @param {string} text */
export function recordFlutterError(text) { probe.flutter.error = text; }
/** The phase slider's index (−1: least stable). @param {number} n */
export function recordPhase(n) { probe.flutter.phase = n; }
/** The set-up's progress (0 … 1). @param {number} progress */
export function recordSetupProgress(progress) { probe.flutter.progress = progress; }
/** The flutter workers are set up (in `ms`). @param {number} ms */
export function recordSetup(ms) { probe.flutter.setupMs = ms; probe.flutter.ready = true; }
/** The approximants' progress (0 … 1). @param {number} f */
export function recordAeroProgress(f) { probe.flutter.aeroProgress = f; }
/** Every approximant built (in `ms`, in the workers). @param {number} ms */
export function recordAeroReady(ms) { probe.flutter.aeroReadyAt = performance.now(); probe.flutter.aeroReadyMs = ms; }
/** A solve's curves drawn: the round trip slider move → curves drawn, and the grid stage's time in the worker.
 * @param {number} roundTripMs @param {number} solveMs */
export function recordCurves(roundTripMs, solveMs) {
  probe.flutter.curvesCount += 1;
  probe.flutter.lastCurvesRoundTripMs = roundTripMs;
  probe.flutter.lastCurvesSolveMs = solveMs;
  probe.flutter.firstCurvesAt ??= performance.now();
}
/** A solution about to be shown: solved in `ms` (`presolved`: ahead or before), its onset and warning count.
 * @param {number} ms @param {boolean} presolved @param {unknown} onset @param {number} warnings */
export function recordSolution(ms, presolved, onset, warnings) {
  Object.assign(probe.flutter, { fromStorage: false, lastSolveMs: ms, lastFromPresolved: presolved, onset, warnings });
}
/** A solution at fibre sweep `fiber` [deg] drawn, `roundTripMs` after the slider's move. @param {number} fiber @param {number} roundTripMs */
export function recordSolve(fiber, roundTripMs) {
  probe.flutter.fiberDeg = fiber;
  probe.flutter.solveCount += 1;
  probe.flutter.solveDrawnAt = performance.now();
  probe.flutter.lastRoundTripMs = roundTripMs;
}
/** A solution of an earlier visit about to be shown (its onset). @param {unknown} onset */
export function recordStoredSolution(onset) { probe.flutter.fromStorage = true; probe.flutter.onset = onset; }
/** A solution of an earlier visit at fibre sweep `fiber` [deg] drawn. @param {number} fiber */
export function recordStoredShown(fiber) { probe.flutter.fiberDeg = fiber; }
/** A solve in flight replaced by a newer one. */
export function recordDropped() { probe.flutter.droppedCount += 1; }
/** The angles the workers hold solved. @param {Iterable<number>} fibers */
export function recordPresolved(fibers) { probe.flutter.presolved = [...fibers].sort((a, b) => a - b); }
/** The angles whose solution the page keeps. @param {Iterable<number>} fibers */
export function recordKept(fibers) { probe.flutter.kept = [...fibers].sort((a, b) => a - b); }
/** A solution written for a later visit. @param {string} key @param {number} fiber */
export function recordStored(key, fiber) { probe.flutter.stored.push({ key, fiber }); }
/** The angles whose onset at the margin damping is solved. @param {Iterable<number>} fibers */
export function recordMarginRows(fibers) { probe.flutter.marginRows = [...fibers]; }
/** The onset at the margin damping as the read-out shows it (null: solving, or not needed).
 * @param {{fiber: number, mach: number | null, open: boolean} | null} onset */
export function recordMarginOnset(onset) { probe.flutter.marginOnset = onset; }
/** The read-out's verdict ("pending" while the onset is located). @param {string} verdict */
export function recordVerdict(verdict) { probe.flutter.verdict = verdict; }
/** The validity warnings shown. @param {number} n */
export function recordValidityWarnings(n) { probe.flutter.validityWarnings = n; }
/** A drawing of the flutter plots of a whole solution (not its curves only) took `ms`; `located`:
 * its onset is located (the first such drawing sets `firstDrawAt`). @param {number} ms @param {boolean} located */
export function recordFlutterDraw(ms, located) {
  probe.flutter.drawCount += 1;
  probe.flutter.lastDrawMs = ms;
  if (located) probe.flutter.firstDrawAt ??= performance.now();
}
/** A redraw after a phase or operating-point slider move took `ms`. @param {"phase" | "speed"} what @param {number} ms */
export function recordRedraw(what, ms) { if (what === "phase") probe.flutter.phaseRedrawMs = ms; else probe.flutter.speedRedrawMs = ms; }

// ---- tailoring map ------------------------------------------------------------------------------

/** A map row at hand: `rows` of them, the last in `ms`. @param {number} rows @param {number} ms */
export function recordMapRow(rows, ms) { probe.map.rows = rows; probe.map.rowMs = ms; }
/** The map is whole, in `totalMs`. @param {number} totalMs */
export function recordMapDone(totalMs) { probe.map.done = true; probe.map.totalMs = totalMs; }
/** The map, its cursor or the required-damping plot drawn. @param {"map" | "cursor" | "required"} what */
export function recordMapDraw(what) {
  if (what === "map") probe.map.drawCount += 1;
  else if (what === "cursor") probe.map.cursorDrawCount += 1;
  else probe.map.requiredDrawCount += 1;
}
