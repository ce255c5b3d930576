// @ts-check
// The workers (www/worker.js, module workers): the studies worker with its coalescing channels, and
// the flutter pool that splits each solve and map row by interblade phase over one worker per core.
import { pf } from "./state.js";
import { recordSuperseded } from "./probe.js";
import { coalescing } from "./queues.js";
import { showError } from "./page.js";
import { aeroProgressMsg, aeroReadyMsg, callMsg, errorJob, errorMsg, installMsg, isSolveJob, jobKey, replyJob, splitPhases, workerMessages } from "./protocol.js";

/** @typedef {import("./protocol.js").FlutterMsg} FlutterMsg */
/** @typedef {import("./protocol.js").FlutterReply} FlutterReply */
/** @typedef {import("./protocol.js").PoolMsg} PoolMsg */
/** @typedef {import("./protocol.js").CallReply} CallReply */
/** @typedef {import("./protocol.js").ReadyMsg} ReadyMsg */
/** @typedef {import("./protocol.js").SolutionMsg} SolutionMsg */
/** @typedef {import("./protocol.js").CurvesMsg} CurvesMsg */
/** @typedef {import("./protocol.js").PresolvedMsg} PresolvedMsg */
/** @typedef {import("./protocol.js").RowResultMsg} RowResultMsg */
/** What a call answers: its result and time [ms] in the worker, or the error's text.
 * @typedef {{result: unknown, ms: number, error?: undefined} | CallFailure} CallResult */
/** @typedef {{error: string, result?: undefined, ms?: undefined}} CallFailure */

/** Whether the call failed (its error text is never empty: the wasm error's message, or the
 * worker's failure). @param {CallResult} r @returns {r is CallFailure} */
export const failed = (r) => !!r.error;

const WORKER_URL = new URL("../worker.js", import.meta.url);
/** @type {Map<number, (r: CallResult) => void>} */
const calls = new Map(); // id → resolve
let callId = 0;
/** @type {Worker | null} */
let studiesWorker = null;

export function startStudiesWorker() {
  studiesWorker = new Worker(WORKER_URL, { type: "module" });
  studiesWorker.onmessage = (/** @type {MessageEvent<CallReply>} */ e) => {
    const m = e.data, done = calls.get(m.id);
    if (!done) return;
    calls.delete(m.id);
    done(m.type === "result" ? { result: m.result, ms: m.ms } : { error: m.message });
  };
  studiesWorker.onerror = (e) => {
    const text = `the compute worker failed: ${e.message || "script error"}`;
    for (const done of calls.values()) done({ error: text });
    calls.clear();
    showError(text);
    e.preventDefault();
  };
}

/** Call the wasm function `fn` in the studies worker: resolves to {result, ms} or {error}.
 * @param {string} fn @param {unknown[]} args @returns {Promise<CallResult>} */
export function call(fn, args) {
  return new Promise((resolve) => {
    const id = ++callId;
    calls.set(id, resolve);
    studiesWorker?.postMessage(callMsg(id, fn, args));
  });
}

/** Call the wasm function `fn` on the page's own module, as `call` answers: for the quick case
 * operations (reading, editing, printing a case: well under 10 ms), which would otherwise wait in the
 * studies worker behind a fibre sweep or a Campbell diagram of the previous case.
 * @param {"case_info" | "case_json" | "apply_design" | "apply_model"} fn @param {unknown[]} args
 * @returns {Promise<CallResult>} */
export function callHere(fn, args) {
  const t0 = performance.now();
  try {
    const f = /** @type {(...a: unknown[]) => unknown} */ (pf[fn]);
    const result = f(...args);
    return Promise.resolve({ result, ms: performance.now() - t0 });
  } catch (e) {
    return Promise.resolve({ error: e instanceof Error ? e.message : String(e) });
  }
}

/** A coalescing channel of the studies worker (queues.js `coalescing`): at most one call in flight,
 * only the newest request waiting; a superseded one resolves to null and is dropped by the caller. */
const channel = () => coalescing(call, recordSuperseded);
export const chan = { sweep: channel(), campbell: channel(), shapes: channel(), lift: channel(), section: channel() };

/**
 * The flutter workers as one: every solve and map row is split by interblade phase over the
 * workers (each holds its own wasm FlutterSession) and the parts (of a solve: its curves, then its
 * solution) are joined by the core
 * (`merge_flutter_solutions`, `merge_tailoring_rows`) before `onWorkerMessage` sees them; a worker
 * that fails reports to `onFailure` (a text).
 * @param {number} n @param {(m: PoolMsg) => void} onWorkerMessage @param {(text: string) => void} onFailure
 * @returns {import("./flutter-state.js").FlutterPool}
 */
export function flutterPool(n, onWorkerMessage, onFailure) {
  const workers = Array.from({ length: n }, (_, i) => {
    const w = new Worker(WORKER_URL, { type: "module" });
    w.onmessage = (/** @type {MessageEvent<FlutterReply>} */ e) => collect(e.data, i);
    w.onerror = (e) => { onFailure(`a flutter worker failed: ${e.message || "script error"}`); e.preventDefault(); };
    return w;
  });
  /** @typedef {ReadyMsg | CurvesMsg | SolutionMsg | PresolvedMsg | RowResultMsg} Part */
  /** @type {Map<string, {parts: Part[], ms: number, expected: number}>} */
  const jobs = new Map(); // key → {parts, expected, ms}
  /** @type {number[][] | null} */
  let phases = null;      // phase indices per worker (set when the workers are ready)
  // Workers of the current case that have every approximant (the aerodynamics are live when all have).
  let aeroReady = new Set(), aeroToken = /** @type {number | null} */ (null);
  /** @param {FlutterReply} m @param {number} from */
  function collect(m, from) {
    if (m.type === "progress") { onWorkerMessage(m); return; }
    if (m.type === "approximants") {
      // A batch of one worker's share: the others install it.
      workers.forEach((w, j) => { if (j !== from) w.postMessage(installMsg(m.token, m.packed)); });
      onWorkerMessage(aeroProgressMsg(m.token, m.built, m.total, m.ms));
      return;
    }
    if (m.type === "aeroReady") {
      if (m.token !== aeroToken) return;
      aeroReady.add(from);
      if (aeroReady.size === workers.length) onWorkerMessage(aeroReadyMsg(m.token, m.ms));
      return;
    }
    if (m.type === "error") {
      const k = jobKey(errorJob(m), m.token, m.seq);
      if (m.stage === "solve") jobs.delete(jobKey("curves", m.token, m.seq));
      if (jobs.has(k)) { jobs.delete(k); onWorkerMessage(m); }
      return;
    }
    const k = jobKey(replyJob(m), m.token, "seq" in m ? m.seq : undefined), job = jobs.get(k);
    if (!job) return;
    job.parts.push(m);
    job.ms = Math.max(job.ms, m.type === "ready" ? m.setupMs ?? 0 : m.ms ?? 0);
    if (job.parts.length < job.expected) return;
    jobs.delete(k);
    // The join in its own task, after the one that received the last part (each a shorter main-thread task).
    setTimeout(() => join(m.type, job), 0);
  }
  /** Join the parts of a job (every part of the reply type `type`).
   * @param {Part["type"]} type @param {{parts: Part[], ms: number}} job */
  function join(type, { parts, ms }) {
    const first = parts[0];
    try {
      if (type === "ready") {
        const b = /** @type {ReadyMsg} */ (first).sigmas.length;
        phases = splitPhases(b, workers.length);
        onWorkerMessage({ .../** @type {ReadyMsg} */ (first), setupMs: ms });
      } else if (type === "solution" || type === "curves") {
        const sols = /** @type {(SolutionMsg | CurvesMsg)[]} */ (parts);
        const presolved = sols.every((p) => "presolved" in p && p.presolved); // every part solved ahead
        const solution = pf.merge_flutter_solutions(sols.map((p) => p.solution));
        // Shown in a task of its own: the join and the read-outs (mode names) each take 20–30 ms.
        setTimeout(() => onWorkerMessage({ ...sols[0], ms, presolved, solution }), 0);
      } else if (type === "presolved") {
        const sols = /** @type {PresolvedMsg[]} */ (parts);
        onWorkerMessage({ ...sols[0], ms, solution: pf.merge_flutter_solutions(sols.map((p) => p.solution)) });
      } else if (type === "rowResult") {
        const rows = /** @type {RowResultMsg[]} */ (parts);
        onWorkerMessage({ ...rows[0], ms, row: pf.merge_tailoring_rows(rows.map((p) => p.row)) });
      }
    } catch (e) {
      const seq = "seq" in first ? first.seq : undefined;
      onWorkerMessage(errorMsg(first.token, seq, type === "rowResult" ? "row" : "solve", String(e instanceof Error ? e.message : e)));
    }
  }
  return {
    count: n,
    postMessage(msg) {
      const split = (msg.type === "solve" || msg.type === "presolve" || msg.type === "row") && phases;
      if (msg.type === "load") { aeroReady = new Set(); aeroToken = msg.token; }
      // Each worker builds its share of the approximants; a worker without phases (more workers
      // than phases) gets no message of a solve.
      const targets = workerMessages(msg, split ? phases : null, workers.length).map(([i, m]) => /** @type {[Worker, FlutterMsg]} */ ([workers[i], m]));
      // A new solve supersedes the one in flight and any presolve (the workers drop them).
      if (msg.type === "solve") for (const k of jobs.keys()) if (isSolveJob(k)) jobs.delete(k);
      if (msg.type === "solve" || msg.type === "presolve" || msg.type === "row" || msg.type === "load") {
        jobs.set(jobKey(msg.type, msg.token, msg.type === "load" ? undefined : msg.seq), { parts: [], ms: 0, expected: targets.length });
      }
      // A solve's grid roots come first (the curves, its onset pending), from every worker too.
      if (msg.type === "solve") jobs.set(jobKey("curves", msg.token, msg.seq), { parts: [], ms: 0, expected: targets.length });
      for (const [w, m] of targets) w.postMessage(m);
    },
  };
}
