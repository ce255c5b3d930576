// @ts-check
// The worker protocol: every message the page sends to the compute workers (www/worker.js) and
// every message they send back, as types and constructors, and the keys of the flutter pool's jobs
// (workers.js). Imports nothing (the worker and the page both import it); no DOM, no wasm.
//
// The studies worker answers calls: {call} → {result} or {callError}. A flutter worker holds the
// FlutterSession of the current case (`token`): {load} starts one, {install} passes it another
// worker's approximants, {solve}/{presolve}/{row} ask for its share of the interblade phases
// (`phases`, set by the pool); it replies {progress}, {ready}, {approximants}, {aeroReady},
// {curves} then {solution}, {presolved}, {rowResult} or {error}. `seq` numbers the page's flutter
// jobs (flutter.js): a reply whose `seq` is not the one in flight is stale.

/** @typedef {typeof import("../pkg/propflutter.js")} Wasm */
/** A flutter solution as the core returns it (`take_solution`, `merge_flutter_solutions`).
 * @typedef {ReturnType<Wasm["merge_flutter_solutions"]>} FlutterSolution */
/** A tailoring-map row as the core returns it (`tailoring_row_phases`, `merge_tailoring_rows`).
 * @typedef {ReturnType<Wasm["merge_tailoring_rows"]>} MapRow */

// ---- page → worker ------------------------------------------------------------------------------

/** Call the exported wasm function `fn` (studies worker; "memory_bytes": the worker's wasm memory).
 * @typedef {{type: "call", id: number, fn: string, args: unknown[]}} CallMsg */
/** Start a flutter session of `source` (preset name or case JSON), dropping the old one; the worker
 * builds the approximant slots i with i % shares == share.
 * @typedef {{type: "load", token: number, source: string, share?: number, shares?: number}} LoadMsg */
/** Another worker's approximants (`build_approximants`).
 * @typedef {{type: "install", token: number, packed: Float64Array}} InstallMsg */
/** A flutter solution at fibre sweep `fiber` [deg] (for the phase indices `phases` only, if given);
 * a newer solve or case supersedes it between two phases (no further reply).
 * @typedef {{type: "solve", token: number, seq: number, fiber: number, phases?: number[]}} SolveMsg */
/** A solve at `fiber` [deg] ahead, for a later move there (idle work; any solve supersedes it).
 * @typedef {{type: "presolve", token: number, seq: number, fiber: number, phases?: number[]}} PresolveMsg */
/** One row of the tailoring map at `fiber` [deg]; with `margin` at the margin damping ζ_m (not kept).
 * @typedef {{type: "row", token: number, seq: number, fiber: number, margin: boolean, phases?: number[]}} RowMsg */
/** @typedef {SolveMsg | PresolveMsg | RowMsg} JobMsg */
/** @typedef {LoadMsg | InstallMsg | JobMsg} FlutterMsg */
/** @typedef {CallMsg | FlutterMsg} ToWorker */

/** @type {(id: number, fn: string, args: unknown[]) => CallMsg} */
export const callMsg = (id, fn, args) => ({ type: "call", id, fn, args });
/** @type {(token: number, source: string) => LoadMsg} */
export const loadMsg = (token, source) => ({ type: "load", token, source });
/** @type {(token: number, packed: Float64Array) => InstallMsg} */
export const installMsg = (token, packed) => ({ type: "install", token, packed });
/** @type {(token: number, seq: number, fiber: number) => SolveMsg} */
export const solveMsg = (token, seq, fiber) => ({ type: "solve", token, seq, fiber });
/** @type {(token: number, seq: number, fiber: number) => PresolveMsg} */
export const presolveMsg = (token, seq, fiber) => ({ type: "presolve", token, seq, fiber });
/** @type {(token: number, seq: number, fiber: number, margin?: boolean) => RowMsg} */
export const rowMsg = (token, seq, fiber, margin = false) => ({ type: "row", token, seq, fiber, margin });

// ---- worker → page ------------------------------------------------------------------------------

/** @typedef {{type: "result", id: number, fn: string, result: unknown, ms: number}} ResultMsg */
/** @typedef {{type: "callError", id: number, fn: string, message: string}} CallErrorMsg */
/** @typedef {{type: "progress", token: number, progress: number, ms: number}} ProgressMsg */
/** The session is set up (`reused`: the aerodynamics of the previous case kept).
 * @typedef {{type: "ready", token: number, setupMs: number, sigmas: number[], reused?: boolean}} ReadyMsg */
/** A batch of this worker's share of the approximants (`built` of `total` filled here).
 * @typedef {{type: "approximants", token: number, packed: Float64Array, built: number, total: number, ms: number}} ApproximantsMsg */
/** Every approximant slot of the line filled in this worker.
 * @typedef {{type: "aeroReady", token: number, ms: number}} AeroReadyMsg */
/** The grid roots of a solve (its `onset_pending` set); `presolved` is set by the pool's join (as a solution's).
 * @typedef {{type: "curves", token: number, seq: number, fiber: number, solution: FlutterSolution, ms: number, presolved?: boolean}} CurvesMsg */
/** A solve's solution (`presolved`: solved ahead, answered from memory).
 * @typedef {{type: "solution", token: number, seq: number, fiber: number, solution: FlutterSolution, ms: number, presolved?: boolean}} SolutionMsg */
/** A presolve's solution (the page keeps it for a later move to its angle).
 * @typedef {{type: "presolved", token: number, seq: number, fiber: number, solution: FlutterSolution, ms: number}} PresolvedMsg */
/** @typedef {{type: "rowResult", token: number, seq: number, fiber: number, row: MapRow, margin: boolean, ms: number}} RowResultMsg */
/** The stage that failed: the set-up of a session ("setup"), the approximants (the solves stay
 * exact), a job, or the wasm module in the worker ("init").
 * @typedef {"setup" | "approximants" | "solve" | "presolve" | "row" | "init"} Stage */
/** @typedef {{type: "error", token: number, seq?: number, stage: Stage, message: string}} ErrorMsg */
/** @typedef {ResultMsg | CallErrorMsg} CallReply */
/** @typedef {ProgressMsg | ReadyMsg | ApproximantsMsg | AeroReadyMsg | CurvesMsg | SolutionMsg | PresolvedMsg | RowResultMsg | ErrorMsg} FlutterReply */
/** @typedef {CallReply | FlutterReply} FromWorker */
/** What the flutter pool passes on to the page (workers.js → flutter.js): the workers' replies
 * joined over the workers, with the approximants' progress in place of their batches.
 * @typedef {{type: "aeroProgress", token: number, built: number, total: number, ms: number}} AeroProgressMsg */
/** @typedef {Exclude<FlutterReply, ApproximantsMsg> | AeroProgressMsg} PoolMsg */

/** @type {(id: number, fn: string, result: unknown, ms: number) => ResultMsg} */
export const resultMsg = (id, fn, result, ms) => ({ type: "result", id, fn, result, ms });
/** @type {(id: number, fn: string, message: string) => CallErrorMsg} */
export const callErrorMsg = (id, fn, message) => ({ type: "callError", id, fn, message });
/** @type {(token: number, progress: number, ms: number) => ProgressMsg} */
export const progressMsg = (token, progress, ms) => ({ type: "progress", token, progress, ms });
/** @type {(token: number, setupMs: number, sigmas: number[], reused?: boolean) => ReadyMsg} */
export const readyMsg = (token, setupMs, sigmas, reused) => (reused ? { type: "ready", token, setupMs, sigmas, reused } : { type: "ready", token, setupMs, sigmas });
/** @type {(token: number, packed: Float64Array, built: number, total: number, ms: number) => ApproximantsMsg} */
export const approximantsMsg = (token, packed, built, total, ms) => ({ type: "approximants", token, packed, built, total, ms });
/** @type {(token: number, ms: number) => AeroReadyMsg} */
export const aeroReadyMsg = (token, ms) => ({ type: "aeroReady", token, ms });
/** @type {(token: number, built: number, total: number, ms: number) => AeroProgressMsg} */
export const aeroProgressMsg = (token, built, total, ms) => ({ type: "aeroProgress", token, built, total, ms });
/** @type {(m: JobMsg, solution: FlutterSolution, ms: number) => CurvesMsg} */
export const curvesMsg = (m, solution, ms) => ({ type: "curves", token: m.token, seq: m.seq, fiber: m.fiber, solution, ms });
/** @type {(m: JobMsg, solution: FlutterSolution, ms: number, presolved?: boolean) => SolutionMsg} */
export const solutionMsg = (m, solution, ms, presolved) =>
  (presolved ? { type: "solution", token: m.token, seq: m.seq, fiber: m.fiber, solution, ms, presolved } : { type: "solution", token: m.token, seq: m.seq, fiber: m.fiber, solution, ms });
/** @type {(m: JobMsg, solution: FlutterSolution, ms: number) => PresolvedMsg} */
export const presolvedMsg = (m, solution, ms) => ({ type: "presolved", token: m.token, seq: m.seq, fiber: m.fiber, solution, ms });
/** @type {(m: RowMsg, row: MapRow, ms: number) => RowResultMsg} */
export const rowResultMsg = (m, row, ms) => ({ type: "rowResult", token: m.token, seq: m.seq, fiber: m.fiber, row, margin: !!m.margin, ms });
/** @type {(token: number, seq: number | undefined, stage: Stage, message: string) => ErrorMsg} */
export const errorMsg = (token, seq, stage, message) => (seq === undefined ? { type: "error", token, stage, message } : { type: "error", token, seq, stage, message });

// ---- the flutter pool's jobs --------------------------------------------------------------------

/** A job of the flutter pool: a load (its replies "ready"), a solve's curves and its solution (two
 * jobs), a presolve, a map or margin row.
 * @typedef {"load" | "curves" | "solve" | "presolve" | "row"} JobKind */

/** The key of the job `kind` of case `token` and number `seq` (none for a load).
 * @param {JobKind} kind @param {number} token @param {number} [seq] */
export const jobKey = (kind, token, seq) => `${kind}:${token}:${seq ?? ""}`;

/** The job a reply belongs to (a solve's "curves" are a job of their own).
 * @param {CurvesMsg | SolutionMsg | PresolvedMsg | RowResultMsg | ReadyMsg} m @returns {JobKind} */
export function replyJob(m) {
  switch (m.type) {
    case "ready": return "load";
    case "rowResult": return "row";
    case "solution": return "solve";
    case "presolved": return "presolve";
    case "curves": return "curves";
  }
}

/** The job an error ends: a job's own stage, else the load.
 * @param {ErrorMsg} m @returns {JobKind} */
export const errorJob = (m) => (m.stage === "row" || m.stage === "solve" || m.stage === "presolve" ? m.stage : "load");

/** Whether the job of `key` is a solve's (its curves or solution) or a presolve: a new solve supersedes them.
 * @param {string} key */
export const isSolveJob = (key) => /^(solve|curves|presolve):/.test(key);

// ---- the split over the flutter workers ---------------------------------------------------------

/** The phase indices of each of `n` workers for `b` interblade phases: worker w solves the phases
 * i with i % n == w (a worker may get none: more workers than phases).
 * @param {number} b @param {number} n @returns {number[][]} */
export const splitPhases = (b, n) => Array.from({ length: n }, (_, w) => Array.from({ length: b }, (_, i) => i).filter((i) => i % n === w));

/** The message each of `n` workers gets for `msg`, as [worker index, message]: a job with `phases`
 * (splitPhases; null before the workers are ready) gives each worker its share of the phases and
 * none to a worker without phases; a load tells each its share of the approximants; the others go
 * to every worker as they are.
 * @param {FlutterMsg} msg @param {number[][] | null} phases @param {number} n
 * @returns {[number, FlutterMsg][]} */
export function workerMessages(msg, phases, n) {
  const split = msg.type === "solve" || msg.type === "presolve" || msg.type === "row" ? phases : null;
  return Array.from({ length: n }, (_, i) => /** @type {[number, FlutterMsg]} */ ([i,
    split ? { ...msg, phases: split[i] } : msg.type === "load" ? { ...msg, share: i, shares: n } : msg]))
    .filter(([, m]) => !("phases" in m) || !m.phases || m.phases.length > 0);
}

/** The approximant slots of a worker's share (`index` of `count`: the slots i with
 * i % count == index) in the next batch of at most `per`, from slot `next` of `total`; returns the
 * batch and where the next one starts.
 * @param {{index: number, count: number, next: number}} share @param {number} total @param {number} per
 * @returns {{batch: number[], next: number}} */
export function shareBatch(share, total, per) {
  const batch = [];
  let next = share.next;
  while (next < total && batch.length < per) {
    if (next % share.count === share.index) batch.push(next);
    next += 1;
  }
  return { batch, next };
}
