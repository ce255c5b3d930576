// @ts-check
// propflutter compute worker. The page starts these (www/app/workers.js): a "studies" worker for the
// quick studies (fibre sweep, Campbell, teaching panel, mode shapes, cascade benchmark) and one
// "flutter" worker per core (up to four) that holds the wasm FlutterSession of the current case,
// solves the p-k problem (its share of the phases) for each fibre sweep asked for, builds its share
// of the aerodynamic approximants while idle (posting them, for the page to pass to the other
// workers), and computes the tailoring map one row per message (its share of the phases). No
// physics here and no drawing (plotters needs the DOM): the page draws the posted results on the
// main thread.
//
// The messages in and out are defined in www/app/protocol.js (types and constructors).
import init, * as pf from "./pkg/propflutter.js";
import {
  aeroReadyMsg, approximantsMsg, callErrorMsg, curvesMsg, errorMsg, presolvedMsg, progressMsg, readyMsg, resultMsg, rowResultMsg, shareBatch, solutionMsg,
} from "./app/protocol.js";

/** @typedef {import("./app/protocol.js").ToWorker} ToWorker */
/** @typedef {import("./app/protocol.js").JobMsg} JobMsg */
/** @typedef {import("./app/protocol.js").SolveMsg} SolveMsg */
/** @typedef {import("./app/protocol.js").PresolveMsg} PresolveMsg */
/** @typedef {import("./app/protocol.js").RowMsg} RowMsg */
/** @typedef {import("./app/protocol.js").CallMsg} CallMsg */
/** @typedef {import("./app/protocol.js").Stage} Stage */

const loaded = init();
const FlutterSession = pf.FlutterSession;
let token = 0;        // the current case
/** @type {pf.FlutterSession | null} */
let session = null;   // FlutterSession of `token`
/** The session of the current case, where the caller has checked that there is one (`current`). */
const live = () => /** @type {pf.FlutterSession} */ (session);
let share = { index: 0, count: 1, next: 0, started: 0, done: false, readyPosted: false }; // this worker's approximant slots

/** Post a reply to the page (protocol.js).
 * @param {import("./app/protocol.js").FromWorker} m @param {Transferable[]} [transfer] */
const post = (m, transfer = []) => self.postMessage(m, transfer);
/** @returns {Promise<void>} */
const yieldToMessages = () => new Promise((resolve) => setTimeout(resolve, 0));
/** @param {unknown} e */
const text = (e) => (e instanceof Error ? e.message : String(e));

/** @param {number} tok @param {string} source */
function build(tok, source) {
  const t0 = performance.now();
  try {
    session = new FlutterSession(source);
  } catch (e) {
    post(errorMsg(tok, undefined, "setup", text(e)));
    return;
  }
  post(progressMsg(tok, 1, performance.now() - t0));
  post(readyMsg(tok, performance.now() - t0, Array.from(session.sigmas_deg())));
}

// The solve in progress ({m, done, finish}: `done` resolves when it ends or is superseded).
/** @type {{m: SolveMsg | PresolveMsg, done: Promise<void>, finish: () => void} | null} */
let solving = null;

// Idle time: build this worker's share of the approximants (slots i with i % count == index), in
// batches of about 50 ms so that a new message waits at most one batch, and post each batch for
// the page to pass to the other workers. Solves use them as they come (Smith's theory elsewhere);
// a solve stops the building (and starts it again when it ends); map rows wait for it.
const BUILD_SLICE_MS = 50;
let building = false;
let buildEnded = Promise.resolve();
/** @param {number} tok */
async function buildWhileIdle(tok) {
  if (building || share.done) return;
  building = true;
  /** @type {() => void} */
  let ended = () => {};
  buildEnded = new Promise((r) => { ended = r; });
  try {
    const total = live().approximant_slots();
    share.started ||= performance.now();
    let per = 4; // slots per batch, adapted to the slice (the first batch measures)
    for (;;) {
      await yieldToMessages();
      if (tok !== token || !session || solving) break;
      const t0 = performance.now();
      const { batch, next } = shareBatch(share, total, per);
      share.next = next;
      if (batch.length === 0) { share.done = true; break; }
      const packed = live().build_approximants(Uint32Array.from(batch));
      const ms = performance.now() - t0;
      per = Math.max(1, Math.min(64, Math.round(per * BUILD_SLICE_MS / Math.max(ms, 1))));
      post(approximantsMsg(tok, packed, live().approximants_built(), total, performance.now() - share.started), [packed.buffer]);
      postAeroReady(tok);
    }
  } catch (e) {
    share.done = true; // the solves stay exact where no approximant was built
    post(errorMsg(tok, undefined, "approximants", text(e)));
  } finally {
    building = false;
    ended();
  }
}

/** Tell the page once when every approximant slot of the line is filled here. @param {number} tok */
function postAeroReady(tok) {
  if (share.readyPosted || !session || session.approximants_built() < session.approximant_slots()) return;
  share.readyPosted = true;
  post(aeroReadyMsg(tok, performance.now() - (share.started || performance.now())));
}

/** Whether `m` is for the current case's session; if not, the page is told so (`message`).
 * @param {JobMsg} m @param {Stage} stage */
function current(m, stage, message = "no flutter session for this case (yet)") {
  if (m.token === token && session) return true;
  post(errorMsg(m.token, m.seq, stage, message));
  return false;
}

/** @param {CallMsg} m */
async function call(m) {
  const f = /** @type {Record<string, unknown>} */ (/** @type {unknown} */ (pf))[m.fn];
  const t0 = performance.now();
  if (m.fn === "memory_bytes") { // the size of this worker's wasm memory (the browser test's memory check)
    post(resultMsg(m.id, m.fn, (await loaded).memory.buffer.byteLength, 0));
    return;
  }
  try {
    if (typeof f !== "function" || m.fn === "default" || m.fn.startsWith("draw_")) throw new Error(`no wasm function ${m.fn}`);
    const result = f(...m.args);
    post(resultMsg(m.id, m.fn, result, performance.now() - t0));
  } catch (e) {
    post(callErrorMsg(m.id, m.fn, text(e)));
  }
}

self.onmessage = async (/** @type {MessageEvent<ToWorker>} */ e) => {
  const m = e.data;
  try {
    await loaded;
  } catch (err) {
    const message = "the WebAssembly module did not load in the worker: " + text(err);
    if (m.type === "call") post(callErrorMsg(m.id, m.fn, message));
    else post(errorMsg(m.token, undefined, "init", message));
    return;
  }
  if (m.type === "call") {
    call(m);
  } else if (m.type === "install") {
    if (m.token !== token || !session) return;
    try {
      session.install_approximants(m.packed);
      postAeroReady(m.token);
    } catch (e) {
      post(errorMsg(m.token, undefined, "approximants", text(e)));
    }
  } else if (m.type === "load") {
    token = m.token;
    share = { index: m.share ?? 0, count: m.shares ?? 1, next: 0, started: 0, done: false, readyPosted: false };
    // An edit that leaves the aerodynamics alone (material, fibre angle, mode count) keeps the
    // strips and every approximant.
    if (session) {
      const t0 = performance.now();
      try {
        if (session.replace_case(m.source)) {
          post(readyMsg(m.token, performance.now() - t0, Array.from(session.sigmas_deg()), true));
          if (session.approximants_built() >= session.approximant_slots()) { share.done = true; postAeroReady(m.token); }
          return;
        }
      } catch (e) { /* a case the core rejects: build() reports it */ }
      session.free();
      session = null;
    }
    build(m.token, m.source);
  } else if (m.type === "solve") {
    solveEpoch += 1;
    solveInTurns(m);
  } else if (m.type === "presolve") {
    presolve(m);
  } else if (m.type === "row") {
    rowInTurns(m);
  }
};

// A solve in two stages, each one interblade phase at a time (the core keeps the phases solved and
// builds the structure once per fibre angle): the grid roots of every phase, posted as "curves"
// (the page draws them while the onset is located), then the crossings and bands mode by mode,
// posted as "solution". Before each phase or mode it takes the messages that came meanwhile: a newer solve
// (the slider moved on) or a new case supersedes this one, which then ends without a reply. A burst
// of slider messages is thus solved once, for the newest angle. An angle solved ahead (`presolve`)
// is answered at once. With `keep` (a presolve) no curves are posted and the solution comes as
// "presolved": the page keeps it for a later move to its angle.
/** @param {SolveMsg | PresolveMsg} m @param {boolean} [keep] */
async function solveInTurns(m, keep = false) {
  if (!current(m, keep ? "presolve" : "solve")) return;
  solving?.finish();
  /** @type {() => void} */
  let finish = () => {};
  /** @type {{m: SolveMsg | PresolveMsg, done: Promise<void>, finish: () => void}} */
  const me = { m, done: new Promise((r) => { finish = r; }), finish: () => finish() };
  solving = me;
  const t0 = performance.now();
  const phases = m.phases ?? Array.from(live().sigmas_deg(), (_, i) => i);
  const superseded = () => solving !== me || m.token !== token; // the page no longer waits for it
  try {
    live().discard_solution();
    const ahead = keep ? null : live().presolved_solution(m.fiber);
    if (ahead) {
      post(solutionMsg(m, ahead, performance.now() - t0, true));
      return;
    }
    for (const ph of phases) {
      await yieldToMessages();
      if (superseded()) return;
      live().solve_grid_phase(m.fiber, ph);
    }
    if (!keep) post(curvesMsg(m, live().take_curves(), performance.now() - t0));
    do {
      await yieldToMessages();
      if (superseded()) return;
    } while (live().locate_next());
    const solution = live().take_solution(); // the core keeps it too, for a later move here
    post(keep ? presolvedMsg(m, solution, performance.now() - t0) : solutionMsg(m, solution, performance.now() - t0));
  } catch (e) {
    if (solving === me) post(errorMsg(m.token, m.seq, keep ? "presolve" : "solve", text(e)));
  } finally {
    if (solving === me) {
      solving = null;
      me.finish();
      buildWhileIdle(m.token);
    }
  }
}

// Solves that came since a presolve was asked for (a presolve waits for the building, and any
// solve of the slider's supersedes it).
let solveEpoch = 0;

// A solution solved ahead at `m.fiber` while the user is idle (the page asks for the slider's
// nearest angles when it has nothing else to send), after this worker's approximants are built.
/** @param {PresolveMsg} m */
async function presolve(m) {
  if (!current(m, "presolve")) return;
  const epoch = solveEpoch;
  await yieldToMessages();
  while (building || solving) await (solving ? solving.done : buildEnded);
  if (epoch !== solveEpoch || m.token !== token) return; // the slider moved meanwhile: the page asks again
  await solveInTurns(m, true);
}

// A map row one interblade phase at a time (the structure is built once per fibre angle, in the
// core), letting the messages that came meanwhile run between the phases: a solve or a new case
// waits for one phase (about a quarter of a second), not for the whole row. With `m.margin` the
// row is solved at the margin damping ζ_m (the read-out's onset at ζ_m) and not kept.
/** @param {RowMsg} m */
async function rowInTurns(m) {
  if (!current(m, "row")) return;
  const t0 = performance.now();
  const phases = m.phases ?? Array.from(live().sigmas_deg(), (_, i) => i);
  const parts = [];
  try {
    for (const ph of phases) {
      await yieldToMessages();
      while (solving || building) await (solving ? solving.done : buildEnded); // a solve and the approximants go first
      if (!current(m, "row", "superseded by a new case")) return;
      const one = Uint32Array.from([ph]);
      parts.push(m.margin ? live().margin_row_phases(m.fiber, one) : live().tailoring_row_phases(m.fiber, one));
    }
    const row = parts.length === 1 ? parts[0] : pf.merge_tailoring_rows(parts);
    if (!m.margin) live().keep_row(m.fiber); // a later move of the slider to this angle is answered from memory
    post(rowResultMsg(m, row, performance.now() - t0));
  } catch (e) {
    post(errorMsg(m.token, m.seq, "row", text(e)));
  }
}
