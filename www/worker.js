// propflutter flutter worker: holds the wasm FlutterSession of the current case (src/web/mod.rs),
// builds its aerodynamic table one operating point at a time (posting progress), then solves the
// p-k problem for each fibre sweep the page asks for. No physics here, and no drawing (plotters
// needs the DOM): the page draws the posted solution on the main thread.
//
// Messages in:  {type: "load", token, source}      start a new table (drops the old session)
//               {type: "solve", token, seq, fiber} solve at fibre sweep `fiber` [deg]
// Messages out: {type: "progress", token, progress, ms}
//               {type: "ready", token, tableMs, sigmas}
//               {type: "solution", token, seq, fiber, solution, ms}
//               {type: "error", token, seq, stage, message}
import init, { FlutterSession } from "./pkg/propflutter.js";

const loaded = init();
let token = 0;        // the current case
let session = null;   // FlutterSession of `token`, once its table is complete

const yieldToMessages = () => new Promise((resolve) => setTimeout(resolve, 0));
const text = (e) => (e instanceof Error ? e.message : String(e));

async function build(tok, source) {
  const t0 = performance.now();
  let s;
  try {
    s = new FlutterSession(source);
  } catch (e) {
    self.postMessage({ type: "error", token: tok, stage: "table", message: text(e) });
    return;
  }
  self.postMessage({ type: "progress", token: tok, progress: 0, ms: 0 });
  for (;;) {
    await yieldToMessages();           // let a new "load" in between the steps
    if (tok !== token) { s.free(); return; }
    let p;
    try {
      p = s.build_step();
    } catch (e) {
      s.free();
      self.postMessage({ type: "error", token: tok, stage: "table", message: text(e) });
      return;
    }
    self.postMessage({ type: "progress", token: tok, progress: p, ms: performance.now() - t0 });
    if (p >= 1) break;
  }
  session = s;
  self.postMessage({ type: "ready", token: tok, tableMs: performance.now() - t0, sigmas: Array.from(s.sigmas_deg()) });
}

function solve(m) {
  if (m.token !== token || !session) {
    self.postMessage({ type: "error", token: m.token, seq: m.seq, stage: "solve", message: "no flutter table for this case (yet)" });
    return;
  }
  const t0 = performance.now();
  try {
    const solution = session.solve(m.fiber);
    self.postMessage({ type: "solution", token: m.token, seq: m.seq, fiber: m.fiber, solution, ms: performance.now() - t0 });
  } catch (e) {
    self.postMessage({ type: "error", token: m.token, seq: m.seq, stage: "solve", message: text(e) });
  }
}

self.onmessage = async (e) => {
  const m = e.data;
  try {
    await loaded;
  } catch (err) {
    self.postMessage({ type: "error", token: m.token, stage: "init", message: "the WebAssembly module did not load in the worker: " + text(err) });
    return;
  }
  if (m.type === "load") {
    token = m.token;
    if (session) { session.free(); session = null; }
    build(m.token, m.source);
  } else if (m.type === "solve") {
    solve(m);
  }
};
