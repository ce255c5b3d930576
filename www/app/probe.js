// The test probe `window.__propflutter`: timings, counters and the last plotted numbers, read by
// the browser test (tests/browser/page.test.mjs). Its functions are added in www/main.js.
import { MAP_FIBERS } from "./state.js";

// State read by the browser test (tests/browser/page.test.mjs).
export const probe = (window.__propflutter = {
  ready: false, busy: false, preset: null, fiberDeg: null,
  lastComputeMs: null, sweepComputeMs: null, campbellComputeMs: null, drawMs: null,
  drawCount: 0, fiberDrawCount: 0, campbellDrawCount: 0, computeCount: 0, campbellSpeeds: null,
  lastError: null, errorCount: 0,
  // An URL write waiting out its 150 ms (url-state.js): the URL does not yet show the last change.
  hashPending: false, longestDrawMs: 0, drawTimes: {}, lastDrawTimes: {},
  // Flutter (worker): table build and solve times [ms] as measured in the worker, the round trip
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
