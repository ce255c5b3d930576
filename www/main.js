// propflutter page: wires the controls to the wasm API (src/web). No physics here: every number
// shown comes from the Rust core. Every computation runs in a module Web Worker (www/worker.js):
// a "studies" worker (fibre sweep, Campbell, teaching panel, mode shapes) and a "flutter" worker
// pool (p-k solutions split by interblade phase, tailoring map). This file only sizes canvases, schedules the
// plotters drawing on the main thread (one plot per task), writes read-outs with the core's unit
// conversions and texts (unit_labels, rotor_text, …), keeps the state (and an edited case) in the
// URL, and exports what is on screen.
//
// The wasm module is imported dynamically in main(), so that a missing www/pkg (it is built, not
// checked in) shows what to do (index.html's `__propflutterLoadFailed`) instead of a page that waits.
let pf = null; // the module www/pkg/propflutter.js once loaded

const FIBER_FROM = -90, FIBER_TO = 90, FIBER_STEP = 2; // fibre-sweep curve [deg]
const CAMPBELL_STEPS = 24;       // rotor-speed intervals of the Campbell diagram (slider released)
const CAMPBELL_STEPS_DRAG = 8;   // coarser preview while the slider is being dragged
// Tailoring map columns −90 … 90° [deg] like the slider, in 10° steps: 19 fibre angles, the cost of
// the former 0 … 90° in 5° steps (one p-k solve each).
const MAP_FIBERS = Array.from({ length: 19 }, (_, i) => -90 + 10 * i);
// Flutter workers: one per core (at most 4), each solving a share of the interblade phases.
const FLUTTER_WORKERS = Math.max(1, Math.min(navigator.hardwareConcurrency || 2, 4));
const MODE_COUNT = 4;

const $ = (id) => document.getElementById(id);
const ui = {
  preset: $("preset"), fiber: $("fiber"), fiberValue: $("fiber-value"), fiberNote: $("fiber-note"),
  rpm: $("rpm"), description: $("description"), error: $("error"), status: $("status"),
  fiberPlot: $("fiber-plot"), campbellPlot: $("campbell-plot"),
  caseJson: $("case-json"), applyCase: $("apply-case"), caseFile: $("case-file"), download: $("download-case"),
  caseError: $("case-error"), caseEditor: $("case-editor"), linkNote: $("link-note"),
  version: $("version"), campbellCaption: $("campbell-caption"),
  busy: $("busy"), busyText: $("busy-text"),
  // flutter
  phase: $("phase"), phaseValue: $("phase-value"), speed: $("speed"), speedValue: $("speed-value"),
  flutterProgressBox: $("flutter-progress-box"), flutterProgress: $("flutter-progress"), flutterProgressText: $("flutter-progress-text"),
  flutterOnset: $("flutter-onset"), flutterError: $("flutter-error"),
  flutterWarnings: $("flutter-warnings"), flutterWarningsSummary: $("flutter-warnings-summary"), flutterWarningsList: $("flutter-warnings-list"),
  validity: $("validity"),
  modelPanel: $("model-panel"), mPitch: $("m-pitch"), mAir: $("m-air"), mRho: $("m-rho"), mA: $("m-a"), mAltitude: $("m-altitude"),
  mP0: $("m-p0"), mT0: $("m-t0"), mFixed: $("m-fixed"), mAlt: $("m-alt"), mTunnel: $("m-tunnel"),
  freqPlot: $("flutter-frequency-plot"), dampPlot: $("flutter-damping-plot"), phasePlot: $("flutter-phase-plot"),
  allSigmaPlot: $("flutter-allsigma-plot"), allSigmaMode: $("allsigma-mode"),
  // tailoring map, mode shapes
  mapPlot: $("tailoring-plot"), mapProgress: $("map-progress"), mapProgressText: $("map-progress-text"),
  shapesPlot: $("shapes-plot"), animate: $("animate"), shapesNote: $("shapes-note"),
  // teaching panel
  ldMach: $("ld-mach"), ldMachValue: $("ld-mach-value"), ldLog: $("ld-log"),
  secRadius: $("sec-radius"), secMach: $("sec-mach"), secK: $("sec-k"), secParts: $("sec-parts"),
  liftPlot: $("lift-deficiency-plot"), sectionPlot: $("section-plot"), teachingError: $("teaching-error"), teachingStatus: $("teaching-status"),
  // design what-if form
  design: $("design"), designForm: $("design-form"), dChord: $("d-chord"), dThick: $("d-thick"), dSweep: $("d-sweep"),
  dBlades: $("d-blades"), dJ: $("d-j"), dPitch: $("d-pitch"), dMachMin: $("d-mach-min"), dMachMax: $("d-mach-max"),
  dMaterial: $("d-material"), dCustom: $("d-custom"), dMaterialSource: $("d-material-source"), dReset: $("d-reset"), designError: $("design-error"),
  big: $("big"),
  exportJson: $("export-json"), exportCsv: $("export-csv"), tooltip: $("tooltip"),
};
const ALL_CANVASES = () => [ui.fiberPlot, ui.campbellPlot, ui.freqPlot, ui.dampPlot, ui.phasePlot, ui.allSigmaPlot, ui.mapPlot, ui.shapesPlot, ui.liftPlot, ui.sectionPlot];
/** Captions that name units: rebuilt from the core's unit texts (`unit_labels`) whenever the units change. */
const CAPTIONS = {
  "fiber-caption": (L) => `Natural frequencies [${L.frequency}] of the modes against fibre sweep [deg] (paper Fig. 5); the vertical line marks the slider value.`,
  "campbell-caption": (L) => state.info && !state.info.rotating
    ? `A fixed wing does not rotate: its natural frequencies [${L.frequency}] at rest, by mode number.`
    : `Campbell diagram at the slider's fibre sweep: frequencies [${L.frequency}] against rotor speed [${L.rotor}], with engine-order lines ${L.engine_order} (1P, 2P, …).`,
  "flutter-frequency-caption": (L) => `Frequencies ${L.frequency_of_root} of the modes along the operating line (paper Figs. 7, 10, 12); a grey × marks a p-k root that did not converge (see the warnings).`,
  "flutter-damping-caption": (L) => `${L.damping_caption}; the red dot marks the flutter onset (Figs. 8, 11, 13); a grey × marks a p-k root that did not converge.`,
  "flutter-allsigma-caption": (L) => `${L.damping_caption} of the chosen mode against the abscissa, one curve per interblade phase σ (paper Figs. 12–13); the red dot marks the mode's onset. Its CSV is the mode's V-g/V-f table (flight speed, damping, frequency per σ).`,
  "flutter-phase-caption": (L) => `${L.damping_caption} against interblade phase σ [deg] at the chosen operating point (Fig. 9); red rings mark unstable roots, a grey × a p-k root that did not converge.`,
  "rpm-label": (L) => `Rotor speed of fibre plot and mode shapes [${L.rotor}]`,
};

// State read by the browser test (tests/browser/page.test.mjs).
const probe = (window.__propflutter = {
  ready: false, busy: false, preset: null, fiberDeg: null,
  lastComputeMs: null, sweepComputeMs: null, campbellComputeMs: null, drawMs: null,
  drawCount: 0, fiberDrawCount: 0, campbellDrawCount: 0, computeCount: 0, campbellSpeeds: null,
  lastError: null, errorCount: 0, longestDrawMs: 0, drawTimes: {}, lastDrawTimes: {},
  // Flutter (worker): table build and solve times [ms] as measured in the worker, the round trip
  // slider move → solution drawn, and the redraw after a phase-slider move (no recompute).
  flutter: {
    ready: false, progress: 0, tableMs: null, lastSolveMs: null, lastRoundTripMs: null, lastDrawMs: null,
    phaseRedrawMs: null, speedRedrawMs: null, solveCount: 0, droppedCount: 0, drawCount: 0,
    fiberDeg: null, phase: null, onset: null, warnings: 0, error: null, validityWarnings: 0,
    note: null, // the neutral note of a case without aerodynamics (no flutter set-up)
  },
  map: { rows: 0, of: MAP_FIBERS.length, done: false, rowMs: null, totalMs: null, drawCount: 0 },
  shapes: { fiberDeg: null, drawCount: 0, ms: null, couplings: null, frames: 0 },
  teaching: { liftMs: null, sectionMs: null, liftDrawCount: 0, sectionDrawCount: 0, error: null },
  supersededCount: 0,
  /** The numbers of the last data drawn on each canvas (for the NaN check of the browser test). */
  plotted: {},
  cascadeBench: null,
});

const state = {
  source: "sr3", // what the workers compute: the preset name or case JSON text, with the Model panel's choices applied
  base: "sr3",   // what the user chose: preset name or case JSON text
  model: null,   // the Model panel's ModelSetting when it overrides the case's own choices
  info: null,    // CaseInfo
  sweep: null,   // FiberSweep (per case and fibre-plot rpm)
  campbell: null, modes: null, shapes: null,
  fiber: 0, rpm: 0, campbellRpmMax: 0, campbellSteps: CAMPBELL_STEPS, campbellWant: CAMPBELL_STEPS,
  timing: { sweep: null, campbell: null, draw: null },
  restore: null, // settings from the URL, applied when the case is loaded
  caseLink: null, // an edited case, compressed for the link (null for a preset)
  designBase: null, // the case (preset name or JSON) the Design form's factors apply to, once a what-if is applied
};

const message = (e) => (e instanceof Error ? e.message : String(e));

function showError(e, context) {
  const text = (context ? context + ": " : "") + message(e);
  ui.error.textContent = text;
  ui.error.hidden = false;
  probe.lastError = text;
  probe.errorCount += 1;
}

function clearError() {
  ui.error.hidden = true;
  ui.error.textContent = "";
  ui.caseError.hidden = true;
}

/** A round axis limit at or above x (display only). */
function niceCeil(x) {
  if (!(x > 0)) return 1;
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  for (const m of [1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10]) if (m * p >= x * 0.999) return m * p;
  return 10 * p;
}

function sizeCanvas(c) {
  const dpr = Math.min(window.devicePixelRatio || 1, 3);
  const w = Math.max(1, Math.round(c.clientWidth * dpr));
  const h = Math.max(1, Math.round(c.clientHeight * dpr));
  if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
}

function setFiberLabel(v) {
  ui.fiberValue.textContent = `${v}°`;
  ui.fiber.setAttribute("aria-valuetext", `fibre sweep ${v} degrees`);
}

function caseLabel() {
  const name = state.info?.name || "custom";
  return PRESETS.includes(state.base) ? name : `${name} (custom case)`;
}

function updateStatus() {
  const t = state.timing, parts = [`Case ${caseLabel()}`];
  const ms = (x) => (x == null ? "–" : `${x.toFixed(1)} ms`);
  if (state.info?.has_material) parts.push(`fibre sweep (${state.sweep?.points.length ?? 0} points): ${ms(t.sweep)}`);
  if (state.info?.rotating) {
    const preview = state.campbellSteps < CAMPBELL_STEPS ? ", preview" : "";
    parts.push(`Campbell (${state.campbell?.rpm.length ?? 0} speeds${preview}): ${ms(t.campbell)}`);
  } else parts.push(`modes at rest: ${ms(t.campbell)}`);
  parts.push(`draw: ${ms(t.draw)} (computed in a Web Worker)`);
  ui.status.textContent = parts.join(" · ");
}

// ---- busy indicator ------------------------------------------------------------------------------

const busyJobs = new Map();
function busy(key, text) {
  if (text) busyJobs.set(key, text); else busyJobs.delete(key);
  const list = [...busyJobs.values()];
  ui.busy.hidden = list.length === 0;
  ui.busyText.textContent = list.join(" · ");
}

// ---- the workers ------------------------------------------------------------------------------------

const WORKER_URL = new URL("./worker.js", import.meta.url);
const calls = new Map(); // id → resolve
let callId = 0;
let studiesWorker = null;

function startStudiesWorker() {
  studiesWorker = new Worker(WORKER_URL, { type: "module" });
  studiesWorker.onmessage = (e) => {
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

/** Call the wasm function `fn` in the studies worker: resolves to {result, ms} or {error}. */
function call(fn, args) {
  return new Promise((resolve) => {
    const id = ++callId;
    calls.set(id, resolve);
    studiesWorker.postMessage({ type: "call", id, fn, args });
  });
}

/**
 * A coalescing channel: at most one call in flight; while it runs only the newest request waits.
 * A superseded request (or the reply to one) resolves to null and is dropped by the caller.
 */
function channel() {
  const ch = { busy: false, next: null, gen: 0 };
  const pump = () => {
    if (ch.busy || !ch.next) return;
    const job = ch.next;
    ch.next = null;
    ch.busy = true;
    call(job.fn, job.args).then((r) => {
      ch.busy = false;
      if (job.gen === ch.gen) job.resolve(r); else { probe.supersededCount += 1; job.resolve(null); }
      pump();
    });
  };
  return (fn, args) => new Promise((resolve) => {
    const gen = ++ch.gen;
    if (ch.next) { probe.supersededCount += 1; ch.next.resolve(null); }
    ch.next = { fn, args, resolve, gen };
    pump();
  });
}
const chan = { info: channel(), sweep: channel(), campbell: channel(), shapes: channel(), lift: channel(), section: channel() };

// ---- drawing: one plot per task -----------------------------------------------------------------------

const drawQueue = new Map(); // key → fn (the newest drawing of that plot)
let drawTimer = 0;
function scheduleDraw(key, fn) {
  drawQueue.delete(key);
  drawQueue.set(key, fn);
  if (!drawTimer) drawTimer = setTimeout(runDraw, 0);
}
function runDraw() {
  drawTimer = 0;
  const [key, fn] = drawQueue.entries().next().value ?? [];
  if (!key) return;
  drawQueue.delete(key);
  const t0 = performance.now();
  try { fn(); } catch (e) { showError(e, `Drawing ${key} failed`); }
  const t = performance.now() - t0;
  probe.longestDrawMs = Math.max(probe.longestDrawMs, t);
  probe.drawTimes[key] = Math.max(probe.drawTimes[key] ?? 0, t);
  probe.lastDrawTimes[key] = t;
  if (drawQueue.size) drawTimer = setTimeout(runDraw, 0);
}
/** Resolve once every queued drawing has run. */
const drawsSettled = () => new Promise((resolve) => {
  const check = () => (drawQueue.size || drawTimer ? setTimeout(check, 5) : resolve());
  check();
});

/** Keep the numbers drawn on canvas `id` (for the finite check and the CSV export). */
function plotted(id, data) { probe.plotted[id] = data; }

// ---- compute ----------------------------------------------------------------------------------------

async function computeSweep() {
  state.sweep = null;
  state.timing.sweep = null;
  if (!state.info.has_material) return true;
  busy("sweep", "fibre sweep…");
  const r = await chan.sweep("fiber_sweep", [state.source, FIBER_FROM, FIBER_TO, FIBER_STEP, state.rpm]);
  busy("sweep", null);
  if (!r) return false;
  if (r.error) { showError(r.error, "Computation failed"); return false; }
  state.sweep = r.result;
  state.timing.sweep = probe.sweepComputeMs = probe.lastComputeMs = r.ms;
  probe.computeCount += 1;
  return true;
}

async function computeCampbell(steps = CAMPBELL_STEPS) {
  const fiber = state.fiber;
  state.campbellWant = steps;
  const r = state.info.rotating
    ? await chan.campbell("campbell", [state.source, fiber, state.campbellRpmMax, steps])
    : await chan.campbell("modes_at", [state.source, fiber, 0]);
  if (!r) return false;
  if (r.error) { showError(r.error, "Computation failed"); return false; }
  state.campbellSteps = steps;
  if (state.info.rotating) { state.campbell = r.result; state.modes = null; } else { state.modes = r.result; state.campbell = null; }
  state.timing.campbell = probe.campbellComputeMs = probe.lastComputeMs = r.ms;
  probe.computeCount += 1;
  return true;
}

// ---- draw (wasm draw calls) ---------------------------------------------------------------------

function timedDraw(fn) {
  const t0 = performance.now();
  fn();
  state.timing.draw = probe.drawMs = performance.now() - t0;
  probe.drawCount += 1;
  updateStatus();
}

function drawFiber() {
  timedDraw(() => {
    if (state.sweep) {
      pf.draw_fiber_sweep(ui.fiberPlot.id, state.sweep, state.fiber, units);
      plotted(ui.fiberPlot.id, state.sweep.points.flatMap((p) => [p.fiber_deg, ...p.frequencies_hz]));
    } else if (state.info) {
      pf.draw_message(ui.fiberPlot.id, "Fibre sweep does not apply",
        `The case “${state.info.name}” gives its section properties directly (no blade.material), ` +
        "so its stiffness does not depend on a fibre angle. Choose the sr3 preset for fibre tailoring.");
    }
    probe.fiberDrawCount += 1;
  });
}

/** The rotor speed marked in the Campbell diagram, at which its modes are named: that of the fibre plot and the mode shapes. */
const campbellMarker = () => (state.info?.has_material ? state.rpm : NaN);

function drawCampbell() {
  timedDraw(() => {
    if (state.campbell) {
      pf.draw_campbell(ui.campbellPlot.id, state.campbell, campbellMarker(), units);
      plotted(ui.campbellPlot.id, [...state.campbell.rpm, ...state.campbell.frequencies_hz.flat()]);
    } else if (state.modes) {
      pf.draw_modes(ui.campbellPlot.id, state.modes, "Natural frequencies at rest (fixed wing: no Campbell diagram)", units);
      plotted(ui.campbellPlot.id, state.modes.modes.map((m) => m.frequency_hz));
    }
    probe.campbellSpeeds = state.campbell ? state.campbell.rpm.length : null;
    probe.campbellDrawCount += 1;
  });
}

// ---- case loading -------------------------------------------------------------------------------

let loadToken = 0;

async function loadCase(base) {
  const token = ++loadToken;
  busy("case", "reading the case…");
  // The Model panel's choices are applied by the core (Case::with_model), never here.
  let source = base;
  if (state.model) {
    const m = await call("apply_model", [base, state.model]);
    if (m.error) { busy("case", null); showCaseError(m.error); return false; }
    source = m.result;
  }
  const r = await chan.info("case_info", [source]);
  busy("case", null);
  if (!r) return false;
  if (r.error) { showCaseError(r.error); return false; }
  const info = r.result;
  if (token !== loadToken) return false;
  clearError();
  setStale(false);
  state.base = base;
  state.source = source;
  state.info = info;
  setModelPanel(info);
  setDesignForm(info);
  // An edited case goes into the link, compressed (the URL is written once it is ready).
  state.caseLink = null;
  showLinkNote();
  if (!PRESETS.includes(base)) {
    encodeCase(base).then((l) => { if (token === loadToken) { state.caseLink = l; updateHash(); } },
      (e) => { if (token === loadToken) showLinkNote(`The link cannot hold this case (${message(e)}): download the case file to share it.`); });
  }
  state.sweep = state.campbell = state.modes = state.shapes = null;
  probe.busy = true;

  ui.description.innerHTML = "";
  if (info.name === "sr3" || /stand-in/i.test(info.description)) {
    const b = document.createElement("strong");
    b.textContent = "Stand-in geometry: ";
    ui.description.append(b);
  }
  ui.description.append(document.createTextNode(info.description || "(no description)"));

  // Fibre slider.
  ui.fiber.disabled = !info.has_material;
  ui.fiberNote.hidden = info.has_material;
  ui.fiberNote.textContent = info.has_material ? "" : "Disabled: this case gives section properties directly (no material).";
  const f0 = Math.max(-90, Math.min(90, Math.round(info.fiber_deg)));
  const want = state.restore?.fiber;
  state.fiber = want != null && info.has_material ? want : f0;
  ui.fiber.value = String(state.fiber);
  setFiberLabel(state.fiber);

  updateCaptions();

  // Rotor speeds: the fibre-sweep plot at the top of the operating line; the Campbell diagram a bit beyond.
  ui.rpm.disabled = !(info.rotating && info.has_material);
  state.rpm = info.rotating ? Math.round(info.rpm_max) : 0;
  if (state.restore?.rpm != null && info.rotating && info.has_material) state.rpm = state.restore.rpm;
  showRpmBox();
  state.campbellRpmMax = niceCeil(info.rpm_max * 1.05);

  call("case_json", [source]).then((j) => { if (token === loadToken) ui.caseJson.value = j.error ? source : j.result; });
  flutterLoad(source, info);     // the flutter workers set up the line meanwhile
  const strips = info.rotating && info.aerodynamics ? await call("section_radii", [source]) : null;
  if (token !== loadToken) return false;
  teachingCase(info, strips?.result);
  ui.status.textContent = `Case ${caseLabel()} · computing…`;
  busy("load", "natural frequencies…");
  const [okSweep, okCampbell] = await Promise.all([computeSweep(), computeCampbell()]);
  busy("load", null);
  if (token !== loadToken) return false; // another case was chosen meanwhile
  if (okSweep) scheduleDraw("fiber", drawFiber);
  if (okCampbell) scheduleDraw("campbell", drawCampbell);
  computeShapes();
  computeTeaching();
  await drawsSettled();
  probe.preset = PRESETS.includes(base) ? base : "custom";
  probe.fiberDeg = state.fiber;
  probe.busy = false;
  state.restore = null;
  updateHash();
  return true;
}

// ---- case errors next to the field --------------------------------------------------------------------

/** Tokens of a dotted path `blade.stations[3].chord` → ["blade", "stations", 3, "chord"]. */
function pathTokens(field) {
  const out = [];
  for (const part of field.split(".")) {
    const m = part.match(/^([^[\]]*)((?:\[\d+\])*)$/);
    if (!m) { out.push(part); continue; }
    if (m[1]) out.push(m[1]);
    for (const ix of m[2].matchAll(/\[(\d+)\]/g)) out.push(Number(ix[1]));
  }
  return out;
}

/**
 * Where the path `tokens` is in the JSON `text`: [start, end] of the deepest key or element found
 * (a tiny JSON scanner; the text need not be valid JSON after the target).
 */
function locateJsonPath(text, tokens) {
  let i = 0, best = null;
  const ws = () => { while (i < text.length && /\s/.test(text[i])) i++; };
  const str = () => { const s = i; i++; while (i < text.length && text[i] !== '"') { if (text[i] === "\\") i++; i++; } i++; return [s, i]; };
  function value(depth) {
    ws();
    const c = text[i];
    if (c === "{") {
      i++;
      for (;;) {
        ws();
        if (text[i] === "}") { i++; return; }
        if (text[i] !== '"') throw 0;
        const [ks, ke] = str();
        const key = text.slice(ks + 1, ke - 1);
        ws(); if (text[i] !== ":") throw 0; i++;
        if (depth < tokens.length && key === tokens[depth]) { best = [ks, ke]; if (depth === tokens.length - 1) { ws(); const vs = i; value(depth + 1); best = [ks, i]; void vs; throw 1; } value(depth + 1); }
        else value(tokens.length + 1);
        ws();
        if (text[i] === ",") { i++; continue; }
        if (text[i] === "}") { i++; return; }
        throw 0;
      }
    } else if (c === "[") {
      i++;
      let n = 0;
      for (;;) {
        ws();
        if (text[i] === "]") { i++; return; }
        const s = i;
        if (depth < tokens.length && n === tokens[depth]) {
          best = [s, s + 1];
          if (depth === tokens.length - 1) { value(depth + 1); best = [s, i]; throw 1; }
          value(depth + 1);
        } else value(tokens.length + 1);
        n++;
        ws();
        if (text[i] === ",") { i++; continue; }
        if (text[i] === "]") { i++; return; }
        throw 0;
      }
    } else if (c === '"') str();
    else { while (i < text.length && !/[,}\]\s]/.test(text[i])) i++; }
  }
  try { value(0); } catch (e) { /* found (1) or malformed (0): keep the deepest match */ }
  return best;
}

function showCaseError(e) {
  const text = message(e);
  showError(text, "Case rejected");
  const m = text.match(/invalid input `([^`]+)`: ([\s\S]*)/);
  ui.caseEditor.open = true;
  ui.caseError.hidden = false;
  ui.caseError.replaceChildren();
  if (state.info) setStale(true);
  if (!m) { ui.caseError.textContent = text; return; }
  const [, field, msg] = m;
  if (field === "case" && /^JSON syntax:/.test(msg)) {
    const where = selectSyntaxError(msg);
    const b = document.createElement("code");
    b.className = "field";
    b.textContent = where ?? "case";
    ui.caseError.append("JSON syntax error at ", b, `: ${msg.replace(/^JSON syntax: /, "")} (selected in the editor)`);
    ui.caseError.dataset.field = "case";
    return;
  }
  const b = document.createElement("code");
  b.className = "field";
  b.textContent = field;
  const where = locateJsonPath(ui.caseJson.value, pathTokens(field));
  let lineText = "";
  if (where) {
    const line = ui.caseJson.value.slice(0, where[0]).split("\n").length;
    lineText = ` (line ${line})`;
    ui.caseJson.focus();
    ui.caseJson.setSelectionRange(where[0], where[1]);
    const lh = parseFloat(getComputedStyle(ui.caseJson).lineHeight) || 16;
    ui.caseJson.scrollTop = Math.max(0, (line - 3) * lh);
  }
  ui.caseError.append("Error in ", b, `${lineText}: ${msg}`);
  ui.caseError.dataset.field = field;
}

/**
 * A JSON syntax error of the core (field `case`, "JSON syntax: … at line L column C", the column in
 * UTF-8 bytes): select that place in the editor, from the start of the line's text to the column
 * (a missing comma: the value after which it is missing). Returns the "line L column C" text.
 */
function selectSyntaxError(msg) {
  const m = msg.match(/at line (\d+) column (\d+)/);
  if (!m) return null;
  const text = ui.caseJson.value, line = Number(m[1]), col = Number(m[2]);
  let start = 0;
  for (let l = 1; l < line && start >= 0; l++) start = text.indexOf("\n", start) + 1;
  if (start < 0 || (line > 1 && start === 0)) return null;
  const lineEnd = text.indexOf("\n", start) < 0 ? text.length : text.indexOf("\n", start);
  const enc = new TextEncoder();
  let at = start, bytes = 0;
  while (at < lineEnd && bytes < col - 1) { const ch = String.fromCodePoint(text.codePointAt(at)); bytes += enc.encode(ch).length; at += ch.length; }
  const lead = start + (text.slice(start, lineEnd).length - text.slice(start, lineEnd).trimStart().length);
  ui.caseJson.focus();
  if (at > lead) ui.caseJson.setSelectionRange(lead, at); else ui.caseJson.setSelectionRange(start, Math.max(lineEnd, start + 1));
  const lh = parseFloat(getComputedStyle(ui.caseJson).lineHeight) || 16;
  ui.caseJson.scrollTop = Math.max(0, (line - 3) * lh);
  probe.syntaxAt = { line, column: col, offset: at };
  return `line ${line} column ${col}`;
}

/** Mark every plot stale after a rejected case (they still show the last valid case); cleared by a good load. */
function setStale(on) {
  probe.stale = on;
  document.body.classList.toggle("stale", on);
  for (const b of document.querySelectorAll(".stale-badge")) b.hidden = !on;
}

// ---- events -------------------------------------------------------------------------------------

// While dragging (`input`) a coarse Campbell preview; on release or a key press (`change`, which
// follows its `input` synchronously) the full resolution. The worker calls are coalesced.
function onFiberInput() {
  const v = Number(ui.fiber.value);
  setFiberLabel(v);
  updateFiber(CAMPBELL_STEPS_DRAG);
}

function onFiberChange() {
  setFiberLabel(Number(ui.fiber.value));
  updateFiber(CAMPBELL_STEPS);
}

async function updateFiber(steps) {
  const v = Number(ui.fiber.value);
  if (!state.info?.has_material || probe.busy) return; // a case load in progress uses the slider value
  if (v === state.fiber && steps <= state.campbellWant) return;
  state.fiber = v;
  state.campbellWant = steps;
  requestSolve(v);                         // the flutter solution, in the flutter worker
  scheduleDraw("fiber", drawFiber);        // the fibre curve does not change: only its marker moves
  scheduleDraw("map", drawMap);
  computeShapes();
  updateHash();
  const ok = await computeCampbell(steps); // the Campbell diagram depends on the fibre sweep
  if (!ok) return;
  scheduleDraw("campbell", drawCampbell);
  await drawsSettled();
  if (state.fiber === v) { probe.fiberDeg = v; clearErrorIfFiber(); }
}
function clearErrorIfFiber() { if (probe.lastError && /Computation failed/.test(ui.error.textContent)) clearError(); }

async function onRpmChange() {
  const shown = Number(ui.rpm.value);
  if (!Number.isFinite(shown) || shown < 0) { showError(`rotor speed must be a non-negative number, got “${ui.rpm.value}”`, "Input"); return; }
  if (probe.busy) return;
  const v = pf.rotor_to_rpm(shown, units);
  state.rpm = v;
  showRpmNote();
  probe.busy = true;
  updateHash();
  ui.status.textContent = `Case ${caseLabel()} · computing the fibre sweep at ${fmtRotor(v)}…`;
  const ok = await computeSweep();
  if (ok) { scheduleDraw("fiber", drawFiber); scheduleDraw("campbell", drawCampbell); }
  computeShapes();
  await drawsSettled();
  probe.busy = false;
  if (ok) clearError();
}

/** The projector mode's factor on the plots' texts, lines and margins (`set_presentation`). */
const PRESENTATION = 1.5;
function applyPresentation() {
  const f = ui.big.checked ? PRESENTATION : 1;
  pf.set_presentation(f);
  document.documentElement.classList.toggle("big", f > 1);
  probe.presentation = f;
}
/** Narrow screens show the PNG/CSV buttons above each canvas (style.css), so titles need not clear them. */
const PHONE = window.matchMedia("(max-width: 600px)");
function setTitleReserve() {
  const bar = document.querySelector(".plot-tools");
  pf.set_title_reserve(PHONE.matches || !bar ? 0 : Math.ceil(bar.getBoundingClientRect().width) + 4);
}
function onBigChange() {
  applyPresentation();
  updateHash();
  onResize(); // the page's text grows too: size the canvases again and redraw every plot
}

let resizeFrame = 0;
function onResize() {
  if (resizeFrame) return;
  resizeFrame = requestAnimationFrame(() => {
    resizeFrame = 0;
    ALL_CANVASES().forEach(sizeCanvas);
    setTitleReserve();
    if (!state.info) return;
    scheduleDraw("fiber", drawFiber);
    scheduleDraw("campbell", drawCampbell);
    scheduleFlutterDraw();
    scheduleDraw("map", drawMap);
    scheduleDraw("shapes", () => drawShapes(1));
    scheduleDraw("lift", drawLift);
    scheduleDraw("section", drawSection);
  });
}

// ---- URL state ---------------------------------------------------------------------------------------

const radio = (name) => document.querySelector(`input[name=${name}]:checked`)?.value;
const setRadio = (name, v) => { const r = document.querySelector(`input[name=${name}][value="${CSS.escape(v)}"]`); if (r && !r.disabled) r.checked = true; };

// Written at most every 150 ms (browsers throttle history.replaceState when a slider calls it at 60 Hz).
let hashTimer = 0;
function updateHash() {
  if (!hashTimer) hashTimer = setTimeout(() => { hashTimer = 0; writeHash(); }, 150);
}

function writeHash() {
  if (!state.info || state.restore) return;
  const p = new URLSearchParams();
  if (PRESETS.includes(state.base)) p.set("preset", state.base);
  else if (!state.caseLink) return; // an edited case: wait for its compressed text
  if (state.model) {
    const a = state.model.air;
    p.set("pitch", state.model.aero_pitch);
    if (a) p.set("air", a.kind);
    if (!a) { /* the case's own air */ } else if (a.kind === "fixed") { p.set("rho", String(a.air_density)); p.set("a", String(a.speed_of_sound)); }
    if (a.kind === "altitude") p.set("alt", String(a.altitude_m));
    if (a.kind === "wind_tunnel") { p.set("p0", String(a.total_pressure_pa)); p.set("t0", String(a.total_temperature_k)); }
  }
  if (state.info?.has_material) p.set("fiber", String(state.fiber));
  if (state.info?.has_material && state.info.rotating) p.set("rpm", String(Number(state.rpm.toFixed(1))));
  p.set("phase", phaseIndex() < 0 ? "least" : String(phaseIndex()));
  p.set("speed", ui.speed.value);
  p.set("x", xAxis());
  p.set("rotor", radio("u-rotor")); p.set("freq", radio("u-freq")); p.set("damp", radio("u-damp"));
  p.set("ldm", ui.ldMach.value); p.set("ldlog", ui.ldLog.checked ? "1" : "0");
  if (ui.secRadius.selectedIndex >= 0) p.set("sec", String(ui.secRadius.selectedIndex));
  p.set("secm", ui.secMach.value); p.set("seck", ui.secK.value); p.set("parts", ui.secParts.value);
  if (ui.animate.checked) p.set("anim", "1");
  if (ui.big.checked) p.set("big", "1");
  if (!PRESETS.includes(state.base)) p.set("case", state.caseLink); // last: the long one
  history.replaceState(null, "", "#" + p.toString());
  if (state.caseLink) {
    const n = location.href.length;
    showLinkNote(n > LINK_WARN ? `The link holds the edited case, compressed, and is ${n} characters long: ` +
      `some mail and chat tools cut links beyond about ${LINK_WARN} characters, so download the case file to share it safely.` : null);
  }
}

/** Links longer than this are flagged (some mail and chat tools cut them). */
const LINK_WARN = 8000;

function showLinkNote(text) {
  ui.linkNote.hidden = !text;
  ui.linkNote.textContent = text || "";
}

const b64url = (bytes) => { let bin = ""; for (const b of bytes) bin += String.fromCharCode(b); return btoa(bin).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, ""); };
const unb64url = (text) => { const b = text.replace(/-/g, "+").replace(/_/g, "/"); return Uint8Array.from(atob(b + "=".repeat((4 - b.length % 4) % 4)), (c) => c.charCodeAt(0)); };

/** Case JSON text → deflate-raw (CompressionStream) → base64url, for the link's `case=`. */
async function encodeCase(text) {
  const json = JSON.stringify(JSON.parse(text));
  const stream = new Blob([json]).stream().pipeThrough(new CompressionStream("deflate-raw"));
  return b64url(new Uint8Array(await new Response(stream).arrayBuffer()));
}

/** The inverse of `encodeCase`. */
async function decodeCase(link) {
  const stream = new Blob([unb64url(link)]).stream().pipeThrough(new DecompressionStream("deflate-raw"));
  return new Response(stream).text();
}

/** The case a link asks for: its edited case (`case=`) if any, else its preset. */
async function sourceOfHash(h) {
  if (!h.caseLink) return h.preset;
  try {
    const text = await decodeCase(h.caseLink);
    ui.caseJson.value = text;
    return text;
  } catch (e) {
    showError(`the link's case could not be read (${message(e)}); showing the preset ${h.preset}`, "Link");
    return h.preset;
  }
}

function readHash() {
  const p = new URLSearchParams(location.hash.slice(1));
  const num = (k) => (p.get(k) != null && p.get(k) !== "" && Number.isFinite(Number(p.get(k))) ? Number(p.get(k)) : null);
  const preset = p.get("preset");
  const fiber = num("fiber");
  return {
    preset: PRESETS.includes(preset) ? preset : PRESETS[0],
    fiber: fiber != null ? Math.max(-90, Math.min(90, Math.round(fiber))) : null,
    phase: p.get("phase") === "least" ? "least" : num("phase"),
    speed: num("speed"),
    x: ["mach", "rpm", "speed"].includes(p.get("x")) ? p.get("x") : null,
    rotor: p.get("rotor"), freq: p.get("freq"), damp: p.get("damp"),
    ldm: num("ldm"), ldlog: p.get("ldlog"), sec: num("sec"), secm: num("secm") != null ? p.get("secm") : null,
    seck: num("seck") != null ? p.get("seck") : null, parts: p.get("parts"),
    anim: p.get("anim") === "1",
    big: p.get("big") === "1",
    model: modelFromHash(p, num),
    rpm: num("rpm") != null && num("rpm") >= 0 ? num("rpm") : null,
    caseLink: p.get("case") || null,
  };
}

/** The Model panel's choices in the URL (`pitch`, `air` and its values), or null. */
function modelFromHash(p, num) {
  const pitch = p.get("pitch"), kind = p.get("air");
  if (!pitch && !kind) return null;
  const air = kind === "altitude" ? { kind, altitude_m: num("alt") ?? 10668 }
    : kind === "wind_tunnel" ? { kind, total_pressure_pa: num("p0") ?? 101325, total_temperature_k: num("t0") ?? 288.15 }
    : kind === "fixed" ? { kind, air_density: num("rho") ?? 1.225, speed_of_sound: num("a") ?? 340.3 } : null; // null: the case's own
  return { aero_pitch: pitch === "elastic_twist" ? "elastic_twist" : "section_rotation", air };
}

// ---- Model panel: the aerodynamic pitch and the air (docs/method/strip-theory.md, atmosphere.md) --------

/** The panel's choices as the core's ModelSetting. */
function panelModel() {
  const kind = ui.mAir.value;
  const air = kind === "altitude" ? { kind, altitude_m: Number(ui.mAltitude.value) }
    : kind === "wind_tunnel" ? { kind, total_pressure_pa: Number(ui.mP0.value), total_temperature_k: Number(ui.mT0.value) }
    : { kind: "fixed", air_density: Number(ui.mRho.value), speed_of_sound: Number(ui.mA.value) };
  return { aero_pitch: ui.mPitch.value, air };
}

function showModelFields() {
  ui.mFixed.hidden = ui.mAir.value !== "fixed";
  ui.mAlt.hidden = ui.mAir.value !== "altitude";
  ui.mTunnel.hidden = ui.mAir.value !== "wind_tunnel";
}

/** Show the loaded case's own choices; choices the user made in the panel stay as they are typed. */
function setModelPanel(info) {
  // A fixed wing flies in fixed air: only ρ and a apply.
  for (const o of ui.mAir.options) o.disabled = !info.rotating && o.value !== "fixed";
  if (!state.model) showModel(info.model);
}

/** Put a ModelSetting into the panel's controls. */
function showModel(m) {
  const a = m.air;
  ui.mPitch.value = m.aero_pitch;
  if (!a) return; // the case's own air
  ui.mAir.value = a.kind;
  if (a.kind === "fixed") { ui.mRho.value = String(a.air_density); ui.mA.value = String(a.speed_of_sound); }
  if (a.kind === "altitude") ui.mAltitude.value = String(a.altitude_m);
  if (a.kind === "wind_tunnel") { ui.mP0.value = String(a.total_pressure_pa); ui.mT0.value = String(a.total_temperature_k); }
  showModelFields();
}

function onModelChange() {
  showModelFields();
  state.model = panelModel();
  loadCase(state.base);
}

/** The choices in force, for the read-out (from the solution: the core names them). */
function modelText(sol) {
  if (!sol.model) return "";
  const pitch = sol.model.aero_pitch === "elastic_twist" ? "δ = elastic twist" : "δ = section rotation";
  return ` Model: ${pitch}; ${sol.model.air}.`;
}

// ---- Design what-if form: the core applies the edit (Case::with_design), as the Model panel's choices ----

/** The form's number inputs: id → [key of the core's DesignEdit, what the field is called]. */
const DESIGN_FIELDS = {
  "d-chord": ["chord_scale", "Chord scale"], "d-thick": ["thickness_scale", "Thickness scale"], "d-sweep": ["sweep_scale", "Sweep scale on tan Λ"],
  "d-blades": ["blades", "Blades B"], "d-j": ["advance_ratio", "Advance ratio J"], "d-pitch": ["pitch_075_deg", "Blade pitch β0.75"],
  "d-mach-min": ["mach_min", "Flight Mach, start of the line"], "d-mach-max": ["mach_max", "Flight Mach, top of the line"],
};
const CUSTOM = "custom";
let materials = [];
const shortNum = (v) => String(Number(Number(v).toPrecision(6)));

function fillMaterialList() {
  materials = pf.material_list();
  ui.dMaterial.replaceChildren(...materials.map((m) => new Option(m.name, m.key)), new Option("custom constants", CUSTOM));
}

function showMaterial() {
  const custom = ui.dMaterial.value === CUSTOM;
  ui.dCustom.hidden = !custom || ui.dMaterial.disabled;
  const m = materials.find((x) => x.key === ui.dMaterial.value);
  ui.dMaterialSource.textContent = ui.dMaterial.disabled ? "(this case gives section properties directly: no material)" :
    m ? `Source: ${m.source}.` : "Lamina constants of your own.";
}

function setCustomConstants(c) {
  for (const el of ui.dCustom.querySelectorAll("input")) el.value = shortNum(c[el.dataset.key] / Number(el.dataset.scale || 1));
}

/** Show the loaded case's values and the ranges the core accepts (CaseInfo.design). */
function setDesignForm(info) {
  const d = info.design;
  ui.designError.hidden = true;
  for (const id of Object.keys(DESIGN_FIELDS)) $(id).removeAttribute("aria-invalid");
  if (!state.designBase) for (const el of [ui.dChord, ui.dThick, ui.dSweep]) el.value = "1";
  ui.dBlades.value = String(d.blades);
  for (const [el, v] of [[ui.dJ, d.advance_ratio], [ui.dPitch, d.pitch_075_deg], [ui.dMachMin, d.mach_min], [ui.dMachMax, d.mach_max]]) {
    el.disabled = !d.propeller;
    el.value = v == null ? "" : shortNum(v);
  }
  ui.dThick.disabled = d.thickness_scale_max == null;
  ui.dThick.max = d.thickness_scale_max == null ? "" : String(Math.floor(d.thickness_scale_max * 100) / 100);
  $("d-thick-range").textContent = d.thickness_scale_max == null ? "no station built of the material" : `> 0, ≤ ${(Math.floor(d.thickness_scale_max * 100) / 100).toFixed(2)} (t/c ≤ 0.5)`;
  ui.dSweep.max = d.sweep_scale_max == null ? "" : String(Math.floor(d.sweep_scale_max * 100) / 100);
  $("d-sweep-range").textContent = d.sweep_scale_max == null ? "≥ 0 (no swept station)" : `0 … < ${(Math.floor(d.sweep_scale_max * 100) / 100).toFixed(2)} (|Λ| < 80°)`;
  const top = d.mach_max_limit;
  if (top != null) ui.dMachMax.max = String(top);
  $("d-mach-max-range").textContent = top == null ? "does not apply (fixed wing)" : `≥ the start, ≤ ${top.toFixed(3)} (M₀cos Λ < 1 at every station)`;
  ui.dMaterial.disabled = !d.material;
  if (d.material) {
    ui.dMaterial.value = d.material_key ?? CUSTOM;
    setCustomConstants(d.material);
  }
  showMaterial();
}

/** The form as the core's DesignEdit, or an error naming the field. */
function designEdit() {
  const edit = {};
  for (const [id, [key, name]] of Object.entries(DESIGN_FIELDS)) {
    const el = $(id);
    if (el.disabled) continue;
    const v = el.value.trim() === "" ? NaN : Number(el.value);
    if (!Number.isFinite(v)) return { error: { id, text: `${name}: enter a number (got “${el.value}”)` } };
    if (key === "blades" && !(Number.isInteger(v) && v >= 1)) return { error: { id, text: `${name}: must be a whole number ≥ 1 (got ${el.value})` } };
    edit[key] = v;
  }
  if (!ui.dMaterial.disabled) {
    const m = materials.find((x) => x.key === ui.dMaterial.value);
    if (m) edit.material = { ...m.constants };
    else {
      const c = {};
      for (const el of ui.dCustom.querySelectorAll("input")) {
        const v = el.value.trim() === "" ? NaN : Number(el.value) * Number(el.dataset.scale || 1);
        if (!Number.isFinite(v)) return { error: { id: el.id, text: `Material ${el.dataset.key}: enter a number (got “${el.value}”)` } };
        c[el.dataset.key] = v;
      }
      edit.material = c;
    }
  }
  return { edit };
}

/** The form input a core error's key belongs to (`operating.mach_max` → the top-of-line Mach field). */
function designFieldOf(field) {
  const m = field.match(/^blade\.material\.(\w+)$/);
  if (m) return ui.dCustom.querySelector(`input[data-key="${m[1]}"]`)?.id ?? "d-material";
  if (/^blade\.material/.test(field)) return "d-material";
  if (/thickness_(scale|ratio)$/.test(field)) return "d-thick";
  if (/sweep_(scale|deg)$/.test(field)) return "d-sweep";
  for (const [id, [key]] of Object.entries(DESIGN_FIELDS)) if (field === key || field.endsWith("." + key)) return id;
  return null;
}

function designError(id, text) {
  for (const x of Object.keys(DESIGN_FIELDS)) $(x).removeAttribute("aria-invalid");
  for (const el of ui.dCustom.querySelectorAll("input")) el.removeAttribute("aria-invalid");
  ui.designError.textContent = text;
  ui.designError.hidden = false;
  ui.design.open = true;
  probe.designError = text;
  const el = id && $(id);
  if (el) {
    if (el.closest("#d-custom") && ui.dMaterial.value !== CUSTOM) { ui.dMaterial.value = CUSTOM; showMaterial(); }
    el.setAttribute("aria-invalid", "true");
    ui.designError.dataset.input = id;
    el.focus();
  } else delete ui.designError.dataset.input;
}

/** Apply the what-if: the core edits the case (apply_design); then it loads as after “Use this case”. */
async function onDesignApply(e) {
  e?.preventDefault();
  if (!state.info) return;
  const { edit, error } = designEdit();
  if (error) { designError(error.id, error.text); return; }
  const base = state.designBase ?? state.base;
  const r = await call("apply_design", [base, edit]);
  if (r.error) {
    const m = r.error.match(/invalid input `([^`]+)`: ([\s\S]*)/);
    const id = m ? designFieldOf(m[1]) : null;
    const name = id && DESIGN_FIELDS[id] ? DESIGN_FIELDS[id][1] : id ? $(id).closest("label")?.textContent.trim().split(/\s{2,}|\n/)[0] : null;
    designError(id, m ? `${name ? name + " (" + m[1] + ")" : m[1]}: ${m[2]}` : r.error);
    return;
  }
  state.designBase = base;
  probe.designError = null;
  ui.caseJson.value = r.result;
  if (await loadCase(r.result)) { ui.preset.value = ""; probe.designApplied = (probe.designApplied ?? 0) + 1; }
}

/** Back to the case the factors apply to. */
async function onDesignReset() {
  const base = state.designBase;
  if (base == null) return;
  state.designBase = null;
  if (await loadCase(base)) ui.preset.value = PRESETS.includes(base) ? base : "";
}

/** Settings of the URL that do not depend on the case (units, abscissa, teaching panel). */
function applyGlobalRestore(h) {
  if (h.rotor) setRadio("u-rotor", h.rotor);
  if (h.freq) setRadio("u-freq", h.freq);
  if (h.damp) setRadio("u-damp", h.damp);
  if (h.x) setRadio("x-axis", h.x);
  if (h.ldm != null) { ui.ldMach.value = String(Math.max(0, Math.min(0.9, h.ldm))); ui.ldMachValue.textContent = Number(ui.ldMach.value).toFixed(2); }
  if (h.ldlog != null) ui.ldLog.checked = h.ldlog !== "0";
  if (h.secm != null) ui.secMach.value = h.secm;
  if (h.seck != null) ui.secK.value = h.seck;
  if (h.parts && [...ui.secParts.options].some((o) => o.value === h.parts)) ui.secParts.value = h.parts;
  ui.animate.checked = h.anim;
  ui.big.checked = h.big;
  applyPresentation();
  applyUnits();
}

// ---- units ----------------------------------------------------------------------------------------------

const units = { rotor: "rpm", freq: "hz", damp: "re_p" };
function applyUnits() {
  units.rotor = radio("u-rotor") || "rpm";
  units.freq = radio("u-freq") || "hz";
  units.damp = radio("u-damp") || "re_p";
  try { unitLabels = pf.unit_labels(units); } catch (e) { showError(e, "Units"); }
  const rl = document.querySelector("input[name=x-axis][value=rpm]")?.parentElement;
  if (rl) rl.lastChild.textContent = " " + unitLabels.rotor_symbol;
  updateCaptions();
  showRpmBox();
}
/** The core's unit texts of the units in force (`unit_labels`). */
let unitLabels = null;
function updateCaptions() {
  if (!unitLabels) return;
  for (const [id, text] of Object.entries(CAPTIONS)) { const el = $(id); if (el) el.textContent = text(unitLabels); }
}
/** The rotor-speed box in the display unit (the state keeps rpm; the core converts). */
function showRpmBox() {
  if (!unitLabels || !state.info) return;
  const shown = pf.rotor_display(state.rpm, units), top = pf.rotor_display(state.info.rpm_max, units);
  ui.rpm.value = String(units.rotor === "rpm" ? Math.round(shown) : Number(shown.toFixed(1)));
  ui.rpm.step = String(niceCeil(top / 50) || 1);
  ui.rpm.setAttribute("aria-valuetext", fmtRotor(state.rpm));
  showRpmNote();
}

/** Warn when the rotor speed of the fibre plot lies off the case's operating line (rpm_min … rpm_max). */
function showRpmNote() {
  const note = $("rpm-note"), info = state.info;
  const off = info && info.rotating && info.has_material && info.aerodynamics !== false
    ? (state.rpm > info.rpm_max + 0.5 ? "above" : state.rpm < info.rpm_min - 0.5 ? "below" : null) : null;
  probe.rpmOffLine = off;
  note.hidden = !off;
  note.className = off ? "note rpm-note out" : "note rpm-note";
  note.textContent = off ? `Off the operating line: ${fmtRotor(state.rpm)} is ${off} its ${fmtRotor(off === "above" ? info.rpm_max : info.rpm_min)} ` +
    `(the line runs ${fmtRotor(info.rpm_min).replace(/ (rpm|rad\/s)$/, "")} … ${fmtRotor(info.rpm_max)}); the fibre plot and the mode shapes are at a speed the propeller does not fly.` : "";
}
const fmtRotor = (rpm) => pf.rotor_text(rpm, units);
const fmtFreq = (hz) => pf.frequency_text(hz, units);

function onUnitsChange() {
  applyUnits();
  if (flutter.solution) { showOnset(); }
  setSpeedLabel();
  scheduleFlutterDraw();
  scheduleDraw("shapes", () => drawShapes(1));
  scheduleDraw("fiber", drawFiber);
  scheduleDraw("campbell", drawCampbell);
  updateHash();
}

// ---- flutter: the worker computes, the page draws ---------------------------------------------

const flutter = {
  worker: null, token: 0, info: null, ready: false, solution: null, sigmas: [],
  inFlight: null,    // {kind: "solve"|"row", seq, fiber, sent} of the job the worker is running
  pending: null,     // the newest fibre sweep asked for meanwhile (older ones are dropped)
  seq: 0, requested: null, tableStart: 0, autoAxis: false, message: null,
  map: { rows: [], next: 0, start: 0 },
};

function startFlutterWorker() {
  flutter.worker = flutterPool(FLUTTER_WORKERS);
}

/**
 * The flutter workers as one: every solve and map row is split by interblade phase over the
 * workers (each holds its own wasm FlutterSession) and the parts are joined by the core
 * (`merge_flutter_solutions`, `merge_tailoring_rows`) before `onWorkerMessage` sees them.
 */
function flutterPool(n) {
  const workers = Array.from({ length: n }, () => {
    const w = new Worker(WORKER_URL, { type: "module" });
    w.onmessage = (e) => collect(e.data);
    w.onerror = (e) => { flutterError(`a flutter worker failed: ${e.message || "script error"}`); e.preventDefault(); };
    return w;
  });
  const jobs = new Map(); // key → {parts, waiting, ms}
  let phases = null;      // phase indices per worker (set when the workers are ready)
  const key = (m) => `${m.type === "ready" ? "load" : m.type === "rowResult" ? "row" : m.type === "solution" ? "solve" : m.type}:${m.token}:${m.seq ?? ""}`;
  function collect(m) {
    if (m.type === "progress") { onWorkerMessage(m); return; }
    if (m.type === "error") {
      const k = `${m.stage === "row" ? "row" : m.stage === "solve" ? "solve" : "load"}:${m.token}:${m.seq ?? ""}`;
      if (jobs.has(k)) { jobs.delete(k); onWorkerMessage(m); }
      return;
    }
    const k = key(m), job = jobs.get(k);
    if (!job) return;
    job.parts.push(m);
    job.ms = Math.max(job.ms, m.ms ?? m.tableMs ?? 0);
    if (job.parts.length < job.expected) return;
    jobs.delete(k);
    const first = job.parts[0];
    try {
      if (m.type === "ready") {
        const b = first.sigmas.length;
        phases = workers.map((_, w) => Array.from({ length: b }, (_, i) => i).filter((i) => i % workers.length === w));
        onWorkerMessage({ ...first, tableMs: job.ms });
      } else if (m.type === "solution") {
        onWorkerMessage({ ...first, ms: job.ms, solution: pf.merge_flutter_solutions(job.parts.map((p) => p.solution)) });
      } else if (m.type === "rowResult") {
        onWorkerMessage({ ...first, ms: job.ms, row: pf.merge_tailoring_rows(job.parts.map((p) => p.row)) });
      }
    } catch (e) {
      onWorkerMessage({ type: "error", token: first.token, seq: first.seq, stage: m.type === "rowResult" ? "row" : "solve", message: String(e?.message ?? e) });
    }
  }
  return {
    count: n,
    postMessage(msg) {
      const split = (msg.type === "solve" || msg.type === "row") && phases;
      // A worker without a share (more workers than phases) gets no message.
      const targets = workers.map((w, i) => [w, split ? { ...msg, phases: phases[i] } : msg]).filter(([, m]) => !m.phases || m.phases.length > 0);
      if (msg.type === "solve" || msg.type === "row" || msg.type === "load") {
        jobs.set(`${msg.type}:${msg.token}:${msg.seq ?? ""}`, { parts: [], ms: 0, expected: targets.length });
      }
      for (const [w, m] of targets) w.postMessage(m);
    },
  };
}

function flutterError(text) {
  ui.flutterError.textContent = text;
  ui.flutterError.hidden = false;
  probe.flutter.error = text;
  console.warn("flutter:", text); // shown in the page, so a warning and not console.error
}

/** No solution to show: a note on the three flutter canvases (kept for redraws after a resize). */
function flutterMessage(title, text) {
  flutter.solution = null;
  flutter.message = [title, text];
  scheduleFlutterDraw();
}

/** The case changed: a new table in the worker; plots wait for it. */
function flutterLoad(source, info) {
  const token = ++flutter.token;
  Object.assign(flutter, { info, ready: false, solution: null, inFlight: null, pending: null, requested: null, sigmas: [] });
  flutter.map = { rows: [], next: 0, start: 0 };
  Object.assign(probe.flutter, { ready: false, progress: 0, tableMs: null, fiberDeg: null, onset: null, warnings: 0, error: null });
  Object.assign(probe.map, { rows: 0, done: false, rowMs: null, totalMs: null });
  ui.flutterError.hidden = true;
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
  const rpmRadio = document.querySelector("input[name=x-axis][value=rpm]");
  rpmRadio.disabled = !info.rotating;
  if (!info.rotating) { document.querySelector("input[name=x-axis][value=speed]").checked = true; flutter.autoAxis = true; }
  else if (flutter.autoAxis) { document.querySelector("input[name=x-axis][value=mach]").checked = true; flutter.autoAxis = false; }
  ui.flutterProgressBox.hidden = false;
  ui.flutterProgress.value = 0;
  ui.flutterProgressText.textContent = `Setting up ${info.line.length} operating points…`;
  ui.flutterOnset.textContent = "Flutter onset: waiting for the first solution…";
  ui.flutterOnset.className = "onset na";
  ui.flutterWarnings.hidden = true;
  ui.validity.hidden = true;
  ui.mapProgress.value = 0;
  ui.mapProgressText.textContent = info.rotating && info.has_material ? "Waiting for the first flutter solution…" :
    "The tailoring map needs a propeller case with a material (fibre sweep).";
  probe.flutter.note = null;
  if (!info.aerodynamics) { noAerodynamics(); return; }
  flutter.tableStart = performance.now();
  busy("table", "setting up the flutter workers");
  flutterMessage("Setting up the flutter solution…",
    "Smith's cascade coefficients are solved in the flutter workers (one per core, each a share of the interblade phases) as the p-k iterations ask for them; the first solve takes a few seconds, and later solves near the same fibre angle reuse what the workers solved meanwhile.");
  scheduleDraw("map", drawMap);
  flutter.worker.postMessage({ type: "load", token, source });
}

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
  probe.flutter.note = text;
  flutterMessage("No aerodynamics in this case", text);
  scheduleDraw("map", drawMap);
}

function onWorkerMessage(m) {
  if (m.token !== flutter.token) return; // an older case
  switch (m.type) {
    case "progress": {
      ui.flutterProgress.value = m.progress;
      probe.flutter.progress = m.progress;
      const n = flutter.info.line.length, done = Math.round(m.progress * n);
      ui.flutterProgressText.textContent = `Setting up: ${done} of ${n} operating points (${(m.ms / 1000).toFixed(1)} s)…`;
      busy("table", `flutter set-up ${Math.round(100 * m.progress)} %`);
      break;
    }
    case "ready":
      busy("table", null);
      flutter.ready = true;
      flutter.sigmas = m.sigmas;
      probe.flutter.tableMs = m.tableMs;
      probe.flutter.ready = true;
      ui.flutterProgress.value = 1;
      ui.flutterProgressText.textContent = `${flutter.info.line.length} operating points × ${m.sigmas.length} phases set up in ${(m.tableMs / 1000).toFixed(2)} s${m.reused ? " (aerodynamics kept from the previous case)" : ""}.`;
      ui.phase.disabled = flutter.info.blades <= 1;
      ui.speed.disabled = false;
      setPhaseLabel();
      flutter.map.start = performance.now();
      requestSolve(state.fiber, true);
      break;
    case "solution": {
      const sent = flutter.inFlight;
      flutter.inFlight = null;
      probe.flutter.lastSolveMs = m.ms;
      if (flutter.pending != null) {          // the slider moved on: this result is stale
        probe.flutter.droppedCount += 1;
        pumpFlutter();
        break;
      }
      flutter.solution = m.solution;
      flutter.message = null;
      setAllSigmaModes(m.solution);
      probe.flutter.onset = m.solution.onset;
      probe.flutter.warnings = m.solution.warnings.length;
      ui.flutterError.hidden = true;
      showOnset();
      showWarnings();
      showValidity();
      scheduleFlutterDraw(() => {
        probe.flutter.fiberDeg = m.fiber;
        probe.flutter.solveCount += 1;
        if (sent) probe.flutter.lastRoundTripMs = performance.now() - sent.sent;
      });
      ui.flutterProgressText.textContent = ui.flutterProgressText.textContent.replace(/ · solv.*$/, "") +
        ` · solve at Λ_F = ${m.fiber}°: ${m.ms.toFixed(0)} ms`;
      pumpFlutter();
      break;
    }
    case "rowResult": {
      flutter.inFlight = null;
      flutter.map.rows.push(m.row);
      probe.map.rows = flutter.map.rows.length;
      probe.map.rowMs = m.ms;
      const n = MAP_FIBERS.length, done = flutter.map.rows.length;
      ui.mapProgress.value = done / n;
      ui.mapProgressText.textContent = `Tailoring map: ${done} of ${n} fibre angles (one p-k solve each, ${m.ms.toFixed(0)} ms)` + (done === n ? "." : "…");
      if (done === n) {
        probe.map.done = true;
        probe.map.totalMs = performance.now() - flutter.map.start;
        busy("map", null);
        ui.mapProgressText.textContent += ` Done in ${(probe.map.totalMs / 1000).toFixed(1)} s.`;
      } else busy("map", `tailoring map ${done}/${n}`);
      scheduleDraw("map", drawMap);
      pumpFlutter();
      break;
    }
    case "error":
      if (m.stage === "row") {
        flutter.inFlight = null;
        flutter.map.next = MAP_FIBERS.length; // stop the map
        busy("map", null);
        ui.mapProgressText.textContent = `Tailoring map stopped: ${m.message}`;
        pumpFlutter();
        break;
      }
      if (m.stage === "solve") flutter.inFlight = null;
      busy("table", null);
      flutterError(`Flutter ${m.stage === "table" ? "set-up" : m.stage} failed: ${m.message}`);
      ui.flutterOnset.textContent = "Flutter onset: not available (see the message below).";
      ui.flutterOnset.className = "onset na";
      if (m.stage !== "solve") { ui.flutterProgressBox.hidden = true; ui.mapProgressText.textContent = "No tailoring map: " + m.message; }
      flutterMessage(m.stage === "solve" ? "No flutter solution at this fibre sweep" : "No flutter solution for this case", m.message);
      if (m.stage === "solve") pumpFlutter();
      break;
  }
}

/** Send the next job: a waiting solve first, else the next tailoring-map row. */
function pumpFlutter() {
  if (!flutter.ready || flutter.inFlight) return;
  if (flutter.pending != null) {
    const fiber = flutter.pending;
    flutter.pending = null;
    const seq = ++flutter.seq;
    flutter.inFlight = { kind: "solve", seq, fiber, sent: performance.now() };
    flutter.requested = fiber;
    flutter.worker.postMessage({ type: "solve", token: flutter.token, seq, fiber });
    ui.flutterProgressText.textContent = ui.flutterProgressText.textContent.replace(/ · solv.*$/, "") + ` · solving at Λ_F = ${fiber}°…`;
    return;
  }
  const map = flutter.map;
  if (flutter.solution && flutter.info.rotating && state.info?.has_material && map.next < MAP_FIBERS.length) {
    const fiber = MAP_FIBERS[map.next++];
    const seq = ++flutter.seq;
    flutter.inFlight = { kind: "row", seq, fiber, sent: performance.now() };
    flutter.worker.postMessage({ type: "row", token: flutter.token, seq, fiber });
  }
}

/** Ask for the solution at `fiber`: at most one job runs; only the newest waiting fibre is kept. */
function requestSolve(fiber, force = false) {
  if (!flutter.ready) return;
  if (flutter.inFlight?.kind === "solve" && flutter.inFlight.fiber === fiber && !force) { flutter.pending = null; return; }
  if (!force && !flutter.inFlight && fiber === flutter.requested && flutter.solution) return;
  flutter.pending = fiber;
  if (flutter.inFlight) {
    ui.flutterProgressText.textContent = ui.flutterProgressText.textContent.replace(/ · solv.*$/, "") +
      ` · solving at Λ_F = ${flutter.inFlight.fiber}°, then ${fiber}°…`;
  }
  pumpFlutter();
}

/** Phase index for the plots: n, or −1 for "least stable". */
function phaseIndex() {
  const v = Number(ui.phase.value), b = Number(ui.phase.max);
  return v >= b ? -1 : v;
}

function setPhaseLabel() {
  const n = phaseIndex(), b = Math.max(1, flutter.info?.blades ?? 1);
  const text = n < 0 ? "least stable" : `${(360 * n / b).toFixed(1).replace(/\.0$/, "")}° (n = ${n})`;
  ui.phaseValue.textContent = text;
  ui.phase.setAttribute("aria-valuetext", n < 0 ? "interblade phase: least stable" : `interblade phase ${text.replace("°", " degrees")}`);
  probe.flutter.phase = n;
}

function setSpeedLabel() {
  const p = flutter.info?.line[Number(ui.speed.value)];
  if (!p) { ui.speedValue.textContent = "–"; return; }
  const parts = [`M ${p.mach.toFixed(3)}`];
  if (flutter.info.rotating) parts.push(fmtRotor(p.rpm));
  parts.push(`${p.speed_m_s.toFixed(1)} m/s`);
  ui.speedValue.textContent = parts.join(" · ");
  ui.speed.setAttribute("aria-valuetext", `operating point: flight Mach ${p.mach.toFixed(3)}, ${flutter.info.rotating ? fmtRotor(p.rpm) + ", " : ""}${p.speed_m_s.toFixed(1)} metres per second`);
}

function xAxis() {
  return radio("x-axis") || "mach";
}

const FLUTTER_IDS = ["flutter-frequency-plot", "flutter-damping-plot", "flutter-phase-plot", "flutter-allsigma-plot"];
/** The mode (1-based) of the all-σ view. */
const allSigmaMode = () => Math.max(1, Number(ui.allSigmaMode.value) || 1);

/** A new solution: the all-σ view's mode list (its labels), keeping the chosen mode. */
function setAllSigmaModes(sol) {
  const keep = ui.allSigmaMode.value || String(sol.onset?.mode ?? 1);
  ui.allSigmaMode.replaceChildren(...sol.labels.map((l, i) => new Option(`mode ${i + 1} (${l})`, String(i + 1))));
  ui.allSigmaMode.value = Number(keep) <= sol.labels.length ? keep : "1";
  ui.allSigmaMode.disabled = false;
}

/** Draw flutter plot `k` (0 frequency, 1 damping, 2 damping against σ, 3 one mode at every σ) from the last solution. */
function drawFlutterPlot(k) {
  const sol = flutter.solution, ids = FLUTTER_IDS;
  if (!sol) {
    if (flutter.message) pf.draw_message(ids[k], ...flutter.message);
    return;
  }
  const phase = phaseIndex(), speed = Number(ui.speed.value), x = xAxis();
  try {
    if (k === 0) pf.draw_flutter_frequency(ids[0], sol, phase, x, speed, units);
    if (k === 1) pf.draw_flutter_damping(ids[1], sol, phase, x, speed, units);
    if (k === 2) pf.draw_damping_vs_phase(ids[2], sol, speed, phase, units);
    if (k === 3) pf.draw_damping_all_phases(ids[3], sol, allSigmaMode(), x, speed, units);
  } catch (e) {
    flutterError(`Drawing the flutter plots failed: ${message(e)}`);
  }
  if (k === 0) {
    const nums = [];
    for (const ph of sol.phases) for (const sp of ph.speeds) for (const r of sp.roots) nums.push(r.p[0], r.p[1], r.frequency_hz);
    for (const id of ids) plotted(id, nums);
  }
}

/** Draw the three flutter plots from the last solution, one per task; `then` after the last. */
function scheduleFlutterDraw(then) {
  let t = 0;
  const one = (k) => () => {
    const t0 = performance.now();
    drawFlutterPlot(k);
    t += performance.now() - t0;
    if (k === 3) {
      probe.flutter.drawCount += 1;
      probe.flutter.lastDrawMs = t;
      then?.(t);
    }
  };
  for (let k = 0; k < 4; k++) scheduleDraw(`flutter${k}`, one(k));
}

/** Phase slider, speed slider, abscissa: redraw from the last solution (no recompute). */
function redrawFlutter(what) {
  scheduleFlutterDraw((t) => {
    if (what === "phase") probe.flutter.phaseRedrawMs = t;
    if (what === "speed") probe.flutter.speedRedrawMs = t;
  });
  if (what === "phase") scheduleDraw("map", drawMap);
  updateHash();
}

function onPhaseInput() { setPhaseLabel(); redrawFlutter("phase"); }
function onSpeedInput() { setSpeedLabel(); redrawFlutter("speed"); }

function showOnset() {
  const sol = flutter.solution, o = sol.onset;
  const line = flutter.info.line, first = line[0], last = line[line.length - 1];
  if (!o) {
    const range = flutter.info.rotating
      ? `M ${first.mach.toFixed(2)} … ${last.mach.toFixed(2)}, ${fmtRotor(first.rpm).replace(/ (rpm|rad\/s)$/, "")} … ${fmtRotor(last.rpm)}`
      : `${first.speed_m_s.toFixed(0)} … ${last.speed_m_s.toFixed(0)} m/s`;
    ui.flutterOnset.textContent = `No flutter in the range (${range}) at Λ_F = ${sol.fiber_deg}°.` + modelText(sol);
    ui.flutterOnset.className = "onset";
    return;
  }
  const b = Math.max(1, flutter.info.blades);
  const n = Math.round(o.sigma_deg * b / 360) % b;
  const label = sol.labels[o.mode - 1] ?? "?";
  const parts = [`M ${o.mach.toFixed(3)}`];
  if (flutter.info.rotating) parts.push(fmtRotor(o.rpm));
  parts.push(`V ${o.speed_m_s.toFixed(1)} m/s`, fmtFreq(o.frequency_hz), `mode ${o.mode} (${label})`);
  if (b > 1) parts.push(`σ = ${o.sigma_deg.toFixed(1).replace(/\.0$/, "")}° (n = ${n})`);
  ui.flutterOnset.textContent = `Flutter onset at Λ_F = ${sol.fiber_deg}°: ` + parts.join(" · ") +
    (o.at_range_start ? " — already unstable at the start of the line" : "") + bandsText(sol) + modelText(sol);
  ui.flutterOnset.className = "onset unstable";
}

/** Every unstable band of the solution (the core's `bands`), in flight Mach along the line. */
function bandsText(sol) {
  const bands = sol.bands ?? [];
  if (bands.length === 0) return "";
  const b = Math.max(1, flutter.info.blades);
  const one = (x) => `${x.label}${b > 1 ? ` σ ${x.sigma_deg.toFixed(1).replace(/\.0$/, "")}°` : ""} M ${x.from.mach.toFixed(3)}–` +
    (x.to.at_line_end ? `${x.to.mach.toFixed(3)} (line end)` : x.to.mach.toFixed(3));
  return `. Unstable bands (${bands.length}): ` + bands.map(one).join("; ");
}

function showWarnings() {
  const w = flutter.solution.warnings;
  ui.flutterWarnings.hidden = w.length === 0;
  ui.flutterWarningsSummary.textContent = `${w.length} p-k warning${w.length === 1 ? "" : "s"} (non-converged roots, resonances)`;
  ui.flutterWarningsList.replaceChildren(...w.slice(0, 200).map((t) => { const li = document.createElement("li"); li.textContent = t; return li; }));
  if (w.length > 200) { const li = document.createElement("li"); li.textContent = `… and ${w.length - 200} more`; ui.flutterWarningsList.append(li); }
}

/** The core's validity check of the solution (subsonic effective Mach, moderate deflections, small twist). */
function showValidity() {
  const v = flutter.solution.validity;
  if (!v) { ui.validity.hidden = true; probe.flutter.validityWarnings = 0; return; }
  const summary = `Validity along the line: largest effective Mach M₀cos Λ ${v.max_effective_mach.toFixed(3)}, ` +
    `largest steady deflection ${(100 * v.max_tip_deflection_ratio).toFixed(2)} % of the blade length, ` +
    `largest steady elastic twist ${v.max_steady_twist_deg.toFixed(2)}°.`;
  ui.validity.replaceChildren();
  const p = document.createElement("p");
  p.textContent = summary;
  ui.validity.append(p);
  if (v.warnings.length) {
    const ul = document.createElement("ul");
    for (const w of v.warnings) { const li = document.createElement("li"); li.textContent = "Outside the model's range: " + w; ul.append(li); }
    ui.validity.append(ul);
  }
  ui.validity.className = v.warnings.length ? "validity out" : "validity";
  ui.validity.setAttribute("role", v.warnings.length ? "alert" : "status");
  ui.validity.hidden = false;
  probe.flutter.validityWarnings = v.warnings.length;
}

// ---- tailoring map ---------------------------------------------------------------------------------------

function drawMap() {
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

// ---- mode shapes ----------------------------------------------------------------------------------------

async function computeShapes() {
  if (!state.info) return;
  const fiber = state.fiber, rpm = state.rpm;
  const r = await chan.shapes("mode_shapes", [state.source, fiber, rpm, MODE_COUNT]);
  if (!r) return;
  if (r.error) { ui.shapesNote.textContent = `Mode shapes: ${r.error}`; return; }
  state.shapes = r.result;
  probe.shapes.ms = r.ms;
  ui.shapesNote.textContent = `Mode shapes at Λ_F = ${r.result.fiber_deg}°, ${fmtRotor(r.result.rpm)}: computed in ${r.ms.toFixed(0)} ms. Coupling: ` +
    r.result.modes.map((m, i) => `mode ${i + 1} (${m.label}) ${m.coupling.toExponential(2)}`).join(", ") + ".";
  scheduleDraw("shapes", () => { drawShapes(anim.on ? anim.scale : 1); probe.shapes.fiberDeg = fiber; });
}

function drawShapes(scale) {
  if (!state.shapes) return;
  pf.draw_mode_shapes(ui.shapesPlot.id, state.shapes, scale, units);
  plotted(ui.shapesPlot.id, [...state.shapes.radius, ...state.shapes.modes.flatMap((m) => [...m.lead, ...m.flap, ...m.torsion, ...m.elongation, m.coupling])]);
  probe.shapes.couplings = state.shapes.modes.map((m) => m.coupling);
  probe.shapes.drawCount += 1;
}

// Animation: the shapes scaled by sin ωt (ω slowed down to one cycle per 1.6 s for the eye), drawn
// on the main thread at most every 40 ms.
const anim = { on: false, frame: 0, last: 0, scale: 1 };
function animate(t) {
  anim.frame = 0;
  if (!anim.on) return;
  if (t - anim.last >= 40 && state.shapes && !drawQueue.size) {
    anim.last = t;
    anim.scale = Math.sin(2 * Math.PI * t / 1600);
    drawShapes(anim.scale);
    probe.shapes.frames += 1;
  }
  anim.frame = requestAnimationFrame(animate);
}
function setAnimation(on) {
  anim.on = on;
  if (on && !anim.frame) anim.frame = requestAnimationFrame(animate);
  if (!on) { if (anim.frame) cancelAnimationFrame(anim.frame); anim.frame = 0; anim.scale = 1; scheduleDraw("shapes", () => drawShapes(1)); }
}

// ---- teaching panel: cascade aerodynamics ----------------------------------------------------------

const LD_K_MIN = 0.01, LD_K_MAX = 2, LD_POINTS = 60, SECTION_POINTS = 145; // σ every 2.5°
/** Typing in the section's Mach or k recomputes after this pause [ms]. */
const SECTION_DEBOUNCE_MS = 300;
let sectionTyping = 0;
const teaching = { lift: null, liftMach: null, section: null, liftMs: null, sectionMs: null };

function teachingError(text) {
  ui.teachingError.textContent = text;
  ui.teachingError.hidden = false;
  probe.teaching.error = text;
  console.warn("teaching panel:", text);
}

function teachingStatus() {
  const ms = (x) => (x == null ? "–" : `${x.toFixed(0)} ms`);
  ui.teachingStatus.textContent = `C′(k) (${LD_POINTS} k values): ${ms(teaching.liftMs)} · section against σ (${SECTION_POINTS} phases): ${ms(teaching.sectionMs)} (in the worker)`;
}

/**
 * New case: the section selector lists the radii of the aerodynamic strips the section plot uses
 * (`section_radii`, so that the selector and the plot title name the same radius; the blade's
 * stations for a case without a cascade); default: the one nearest 0.75 R.
 */
function teachingCase(info, stripRadii) {
  ui.secRadius.replaceChildren();
  const radii = stripRadii?.length ? stripRadii : info.station_radii_m;
  const stations = info.station_radii_m;
  const tip = stations.length ? stations[stations.length - 1] : 1;
  let best = 0;
  radii.forEach((r, i) => {
    ui.secRadius.add(new Option(`r = ${r.toFixed(3)} m (r/R ${(r / tip).toFixed(2)})`, String(r)));
    if (Math.abs(r - 0.75 * tip) < Math.abs(radii[best] - 0.75 * tip)) best = i;
  });
  const want = state.restore?.sec;
  ui.secRadius.selectedIndex = want != null && want >= 0 && want < radii.length ? want : best;
  const last = info.line[info.line.length - 1];
  if (last && state.restore?.secm == null) ui.secMach.value = last.mach.toFixed(2);
  for (const el of [ui.secRadius, ui.secMach, ui.secK, ui.secParts]) el.disabled = !info.rotating;
}

function computeTeaching() {
  ui.teachingError.hidden = true;
  probe.teaching.error = null;
  computeLift();
  computeSection();
}

async function computeLift() {
  const m = Number(ui.ldMach.value);
  const machs = m > 0 ? [0, m] : [0];
  const r = await chan.lift("lift_deficiency", [new Float64Array(machs), LD_K_MIN, LD_K_MAX, LD_POINTS]);
  if (!r) return;
  if (r.error) { teaching.lift = null; teachingError(`C′(k): ${r.error}`); return; }
  teaching.lift = r.result;
  teaching.liftMach = m;
  teaching.liftMs = probe.teaching.liftMs = r.ms;
  teachingStatus();
  scheduleDraw("lift", drawLift);
}

async function computeSection() {
  if (!state.info?.rotating) { teaching.section = null; scheduleDraw("section", drawSection); return; }
  const mach = Number(ui.secMach.value), k = Number(ui.secK.value), radius = Number(ui.secRadius.value);
  const r = await chan.section("section_vs_phase", [state.source, mach, radius, k, SECTION_POINTS]);
  if (!r) return;
  const opt = ui.secRadius.selectedOptions[0];
  const station = `section ${ui.secRadius.selectedIndex + 1} of ${ui.secRadius.options.length}, ${opt?.textContent ?? `r = ${radius} m`}`;
  if (r.error) {
    teaching.section = null;
    teachingError(`Section coefficients at ${station}, flight Mach ${ui.secMach.value}, k ${ui.secK.value}: ${r.error}`);
    $("section-readout").textContent = "";
  } else {
    teaching.section = r.result;
    teaching.sectionMs = probe.teaching.sectionMs = r.ms;
    ui.teachingError.hidden = true;
    probe.teaching.error = null;
    const d = r.result;
    $("section-readout").textContent = `At ${station} and flight Mach ${Number(ui.secMach.value).toFixed(2)}: M_eff = ${d.effective_mach.toFixed(3)}, ` +
      `stagger ξ = ${d.stagger_deg.toFixed(1)}°, s/c = ${d.spacing.toFixed(2)}.`;
  }
  teachingStatus();
  scheduleDraw("section", drawSection);
}

function drawLift() {
  if (!teaching.lift) return;
  try {
    pf.draw_lift_deficiency(ui.liftPlot.id, teaching.lift, ui.ldLog.checked, teaching.liftMach);
    plotted(ui.liftPlot.id, [...teaching.lift.k, ...teaching.lift.c_prime.flat(2)]);
    probe.teaching.liftDrawCount += 1;
  } catch (e) { teachingError(`Drawing C′(k): ${message(e)}`); }
}

function drawSection() {
  try {
    if (teaching.section) {
      pf.draw_section_vs_phase(ui.sectionPlot.id, teaching.section, ui.secParts.value);
      const d = teaching.section;
      plotted(ui.sectionPlot.id, [...d.sigma_deg, ...d.l_h.flat(), ...d.l_delta.flat(), ...d.m_h.flat(), ...d.m_delta.flat()].filter(Number.isFinite));
    } else if (state.info && !state.info.rotating) {
      pf.draw_message(ui.sectionPlot.id, "Cascade coefficients do not apply",
        `The case “${state.info.name}” is a fixed wing: there is no cascade of blades, so no interblade phase.`);
    } else {
      pf.draw_message(ui.sectionPlot.id, "Cascade coefficients", "Not available (see the message above).");
    }
    probe.teaching.sectionDrawCount += 1;
  } catch (e) { teachingError(`Drawing the section coefficients: ${message(e)}`); }
}

function onLdMachInput() {
  ui.ldMachValue.textContent = Number(ui.ldMach.value).toFixed(2);
  ui.ldMach.setAttribute("aria-valuetext", `Mach ${Number(ui.ldMach.value).toFixed(2)}`);
  computeLift();
  updateHash();
}

// ---- exports ----------------------------------------------------------------------------------------------

function download(name, blob) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
/** A CSV cell: numbers to 6 significant digits, texts quoted when needed, empty for null or non-finite. */
const csvCell = (v) => (v == null || (typeof v === "number" && !Number.isFinite(v)) ? "" :
  typeof v === "number" ? String(Number(v.toPrecision(6))) :
  typeof v === "string" && /[",\n]/.test(v) ? `"${v.replace(/"/g, '""')}"` : String(v));
/** CSV text: '#' comment lines `meta` (settings, units), then the header row and the rows. */
const csv = (meta, header, rows) => meta.map((l) => `# ${l}\n`).join("") + [header, ...rows].map((r) => r.map(csvCell).join(",")).join("\n") + "\n";
const caseName = () => (state.info?.name || "case").replace(/[^\w.-]+/g, "_");
/** A number for a file name (no signs or dots that a file system or a mail tool would mangle). */
const tag = (v, digits = 0) => (v < 0 ? "m" : "") + Math.abs(v).toFixed(digits);
const sigmaTag = () => (phaseIndex() < 0 || (flutter.info?.blades ?? 1) <= 1 ? "least-stable" : `sigma${tag(flutter.sigmas[phaseIndex()] ?? 0)}`);
const FLUTTER_TABLE = { "flutter-frequency-plot": "frequency", "flutter-damping-plot": "damping", "flutter-phase-plot": "phase" };
/** The flutter view names of `flutter_nearest`, by canvas. */
const FLUTTER_VIEW = { "flutter-frequency-plot": "frequency", "flutter-damping-plot": "damping", "flutter-phase-plot": "phase", "flutter-allsigma-plot": "all" };

/** The CSV of what canvas `id` draws, with its file name: {name, text}, or null if it shows nothing. */
function exportOf(id) {
  const sol = flutter.solution, L = unitLabels;
  const canvas = $(id), what = canvas?.getAttribute("aria-label") || id;
  const head = [`propflutter ${pf.version()}: ${what}`, `case: ${caseLabel()}`];
  const file = (...parts) => [caseName(), id, ...parts].join("-") + ".csv";
  switch (id) {
    case "fiber-plot": {
      const s = state.sweep; if (!s) return null;
      return {
        name: file(`${tag(s.rpm)}rpm`),
        text: csv([...head, `rotor speed: ${s.rpm} rpm`, `fibre sweep Λ_F: ${FIBER_FROM} … ${FIBER_TO} deg in ${FIBER_STEP} deg steps (slider at ${state.fiber} deg)`,
          "units: fibre sweep deg, frequencies Hz"],
        ["fiber_deg", ...pf.fiber_sweep_labels(s, state.fiber).map((l, i) => `mode${i + 1}_${l}_hz`)], s.points.map((p) => [p.fiber_deg, ...p.frequencies_hz])),
      };
    }
    case "campbell-plot": {
      const c = state.campbell;
      if (c) return {
        name: file(`LF${tag(c.fiber_deg)}`),
        text: csv([...head, `fibre sweep Λ_F: ${c.fiber_deg} deg`, "units: rotor speed rpm, frequencies Hz (engine order nP: f = n·rpm/60)"],
          ["rpm", ...pf.campbell_labels(c, campbellMarker()).map((l, i) => `mode${i + 1}_${l}_hz`)], c.rpm.map((r, i) => [r, ...c.frequencies_hz.map((f) => f[i])])),
      };
      const m = state.modes; if (!m) return null;
      return { name: file("at-rest"), text: csv([...head, "natural frequencies at rest", "units: frequency Hz"], ["mode", "label", "frequency_hz"], m.modes.map((x) => [x.index, x.label, x.frequency_hz])) };
    }
    case "flutter-frequency-plot": case "flutter-damping-plot": case "flutter-phase-plot": {
      if (!sol) return null;
      const kind = FLUTTER_TABLE[id], speed = Number(ui.speed.value);
      const t = pf.flutter_table(sol, kind, phaseIndex(), speed, units);
      const meta = [...head, `fibre sweep Λ_F: ${sol.fiber_deg} deg`];
      const p = flutter.info.line[speed];
      const unitsLine = `units: Mach –, rotor speed ${L.rotor}, flight speed m/s, σ deg, ` +
        (kind === "frequency" ? `frequency ${L.frequency_of_root}` : L.damping_caption);
      if (kind === "phase") {
        meta.push(`operating point: M ${p.mach.toFixed(4)}, ${flutter.info.rotating ? fmtRotor(p.rpm) + ", " : ""}${p.speed_m_s.toFixed(2)} m/s`, unitsLine);
        return { name: file(`LF${tag(sol.fiber_deg)}`, `M${tag(p.mach, 3)}`, ...(flutter.info.rotating ? [`${tag(p.rpm)}rpm`] : [])), text: csv(meta, t.columns, t.rows) };
      }
      meta.push(`interblade phase σ: ${phaseIndex() < 0 ? "least stable (per mode and speed the σ of largest Re p, column sigma_deg)" : `${flutter.sigmas[phaseIndex()]} deg (n = ${phaseIndex()})`}`, unitsLine);
      return { name: file(`LF${tag(sol.fiber_deg)}`, sigmaTag()), text: csv(meta, t.columns, t.rows) };
    }
    case "flutter-allsigma-plot": {
      if (!sol) return null;
      const mode = allSigmaMode(), t = pf.mode_vg_table(sol, mode, units);
      return {
        name: file(`LF${tag(sol.fiber_deg)}`, `mode${mode}`),
        text: csv([...head, `fibre sweep Λ_F: ${sol.fiber_deg} deg`, `V-g/V-f table of mode ${mode} (${sol.labels[mode - 1]}) at every interblade phase σ`,
          `units: Mach –, rotor speed ${L.rotor}, flight speed m/s, σ deg, ${L.damping_caption}, frequency ${L.frequency_of_root}`], t.columns, t.rows),
      };
    }
    case "tailoring-plot": {
      const rows = [];
      for (const r of flutter.map.rows) r.sigma_deg.forEach((s, j) => rows.push([r.fiber_deg, s, r.onset_mach[j], r.onset_mode?.[j]]));
      if (!rows.length) return null;
      return {
        name: file(),
        text: csv([...head, `fibre sweep Λ_F: ${MAP_FIBERS[0]} … ${MAP_FIBERS[MAP_FIBERS.length - 1]} deg in ${MAP_FIBERS[1] - MAP_FIBERS[0]} deg steps (${flutter.map.rows.length} of ${MAP_FIBERS.length} computed)`,
          "units: fibre sweep deg, σ deg, onset flight Mach – (empty: no flutter up to the top of the line)"],
        ["fiber_deg", "sigma_deg", "onset_mach", "onset_mode"], rows),
      };
    }
    case "shapes-plot": {
      const d = state.shapes; if (!d) return null;
      const header = ["radius_m"], cols = [];
      d.modes.forEach((m, i) => { for (const c of ["lead", "flap", "torsion", "elongation"]) { header.push(`mode${i + 1}_${m.label}_${c}`); cols.push(m[c]); } });
      return {
        name: file(`LF${tag(d.fiber_deg)}`, `${tag(d.rpm)}rpm`),
        text: csv([...head, `fibre sweep Λ_F: ${d.fiber_deg} deg`, `rotor speed: ${d.rpm} rpm`,
          `frequency_hz: ${d.modes.map((m, i) => `mode${i + 1} ${csvCell(m.frequency_hz)}`).join(", ")}`,
          `coupling: ${d.modes.map((m, i) => `mode${i + 1} ${csvCell(m.coupling)}`).join(", ")}`,
          "units: radius m; lead v, flap w, torsion φ·c/2 and elongation u normalised by the largest of them"],
        header, d.radius.map((r, j) => [r, ...cols.map((c) => c[j])])),
      };
    }
    case "lift-deficiency-plot": {
      const d = teaching.lift; if (!d) return null;
      return {
        name: file(`M${tag(teaching.liftMach, 2)}`),
        text: csv([...head, `isolated airfoil at Mach ${d.mach.join(", ")}`, "units: reduced frequency k –, C′(k) –"],
          ["k", ...d.mach.flatMap((m) => [`re_c_prime_M${m}`, `im_c_prime_M${m}`])], d.k.map((k, i) => [k, ...d.c_prime.flatMap((c) => c[i])])),
      };
    }
    case "section-plot": {
      const d = teaching.section; if (!d) return null;
      return {
        name: file(`r${tag(d.radius, 3)}`, `M${tag(Number(ui.secMach.value), 2)}`, `k${tag(d.reduced_frequency, 2)}`),
        text: csv([...head, `section r = ${csvCell(d.radius)} m, flight Mach ${ui.secMach.value}, effective Mach ${csvCell(d.effective_mach)}, k = ${d.reduced_frequency}, stagger ${csvCell(d.stagger_deg)} deg, s/c ${csvCell(d.spacing)}`,
          "units: σ deg, coefficients – (L/(ρW²c) = L_h h/c + L_δ δ, M_LE/(ρW²c²) = M_h h/c + M_δ δ)"],
        ["sigma_deg", "re_l_h", "im_l_h", "re_l_delta", "im_l_delta", "re_m_h", "im_m_h", "re_m_delta", "im_m_delta"],
        d.sigma_deg.map((s, i) => [s, ...d.l_h[i], ...d.l_delta[i], ...d.m_h[i], ...d.m_delta[i]])),
      };
    }
  }
  return null;
}
/** CSV text of what canvas `id` draws (null if it shows nothing). */
const csvOf = (id) => exportOf(id)?.text ?? null;

/** The loaded case as JSON with the slider's fibre sweep (the core writes it). */
const caseAtSlider = () => pf.case_json_at_fiber(state.source, state.fiber);
const caseFileName = () => `${caseName()}${state.info?.has_material ? `-LF${tag(state.fiber)}` : ""}.json`;

/** Everything on screen as one object (the JSON bundle). */
function bundle() {
  return {
    propflutter: pf.version(), url: location.href, case: state.info?.name, case_source: PRESETS.includes(state.base) ? state.base : "custom",
    settings: { fiber_deg: state.fiber, rpm_fibre_plot: state.rpm, phase_index: phaseIndex(), speed_index: Number(ui.speed.value), abscissa: xAxis(), units: { ...units } },
    case_file: state.info ? JSON.parse(caseAtSlider()) : null,
    case_info: state.info, fiber_sweep: state.sweep, campbell: state.campbell, modes_at_rest: state.modes,
    flutter: flutter.solution, tailoring_map: { fibers_deg: MAP_FIBERS, rows: flutter.map.rows }, mode_shapes: state.shapes,
    teaching: { lift_deficiency: teaching.lift, section_vs_phase: teaching.section },
  };
}

/** Redraw canvas `id` from its data (the PNG export draws it at a higher resolution). */
const REDRAW = {
  "fiber-plot": () => drawFiber(), "campbell-plot": () => drawCampbell(),
  "flutter-frequency-plot": () => drawFlutterPlot(0), "flutter-damping-plot": () => drawFlutterPlot(1), "flutter-phase-plot": () => drawFlutterPlot(2),
  "flutter-allsigma-plot": () => drawFlutterPlot(3),
  "tailoring-plot": () => drawMap(), "shapes-plot": () => drawShapes(anim.on ? anim.scale : 1), "lift-deficiency-plot": () => drawLift(), "section-plot": () => drawSection(),
};
/** PNG exports are drawn at (at least) twice the on-screen CSS size, for slides. */
const PNG_SCALE = 2;
/** The PNG of canvas `c` at PNG_SCALE: drawn once at that size, snapshot, then drawn back. */
function pngOf(c) {
  return new Promise((resolve) => {
    const scale = Math.max(PNG_SCALE, window.devicePixelRatio || 1);
    c.width = Math.round(c.clientWidth * scale);
    c.height = Math.round(c.clientHeight * scale);
    try { REDRAW[c.id](); } catch (e) { showError(e, "PNG export"); }
    c.toBlob((b) => resolve(b), "image/png"); // the bitmap is copied now (the encoding follows)
    sizeCanvas(c);
    try { REDRAW[c.id](); } catch (e) { showError(e, "Redraw"); }
  });
}

function addPlotTools() {
  for (const c of ALL_CANVASES()) {
    const bar = document.createElement("div");
    bar.className = "plot-tools";
    const name = c.getAttribute("aria-label") || c.id;
    const png = document.createElement("button");
    png.type = "button"; png.textContent = "PNG"; png.dataset.export = "png"; png.setAttribute("aria-label", `Download ${name} as PNG (${PNG_SCALE}× size)`);
    png.addEventListener("click", async () => {
      const name = exportOf(c.id)?.name.replace(/\.csv$/, ".png") ?? `${caseName()}-${c.id}.png`;
      const b = await pngOf(c);
      if (b) download(name, b);
    });
    const cs = document.createElement("button");
    cs.type = "button"; cs.textContent = "CSV"; cs.dataset.export = "csv"; cs.setAttribute("aria-label", `Download the data of ${name} as CSV`);
    cs.addEventListener("click", () => {
      const t = exportOf(c.id);
      if (t == null) { showError("nothing to export yet", `CSV of ${name}`); return; }
      download(t.name, new Blob([t.text], { type: "text/csv" }));
    });
    bar.append(png, cs);
    c.parentElement.insertBefore(bar, c);
    const stale = document.createElement("span");
    stale.className = "stale-badge";
    stale.hidden = true;
    stale.setAttribute("role", "status");
    stale.textContent = "stale: showing the last valid case";
    c.parentElement.insertBefore(stale, c);
    c.addEventListener("mousemove", (e) => hover(c, e));
    c.addEventListener("mouseleave", () => { ui.tooltip.hidden = true; });
  }
}

// ---- hover read-outs -----------------------------------------------------------------------------------

/** The tailoring-map cell at plot coordinates (x, y): its fibre angle, phase index and row (if computed). */
function mapCell(x, y) {
  const i = Math.round(x), j = Math.round(y), fib = MAP_FIBERS[i];
  const ns = flutter.sigmas.length || flutter.info?.blades || 0;
  return { fib, j: j >= 0 && j < ns ? j : null, row: flutter.map.rows.find((q) => q.fiber_deg === fib) };
}

/** Plot coordinates of a mouse event on canvas `c` (null outside its plot area). */
function plotPoint(c, e) {
  let k;
  try { k = pf.plot_coords(c.id); } catch { k = []; }
  if (k.length !== 8) return null;
  const rect = c.getBoundingClientRect();
  const px = (e.clientX - rect.left) * c.width / rect.width, py = (e.clientY - rect.top) * c.height / rect.height;
  const [l, r, t, b, x0, x1, y0, y1] = k;
  if (px < l || px > r || py < t || py > b) return null;
  return { x: x0 + (px - l) / (r - l) * (x1 - x0), y: y1 - (py - t) / (b - t) * (y1 - y0), pxPerX: (r - l) / (x1 - x0), pxPerY: (b - t) / (y1 - y0) };
}

/** The core's reading of a pointer on a flutter plot: the nearest drawn point and operating point (`flutter_nearest`). */
function flutterPointer(c, pt) {
  const sol = flutter.solution;
  if (!sol || !FLUTTER_VIEW[c.id] || !pt) return null;
  try {
    return pf.flutter_nearest(sol, { view: FLUTTER_VIEW[c.id], phase: phaseIndex(), mode: allSigmaMode(), x_axis: xAxis(),
      speed_index: Number(ui.speed.value), x: pt.x, y: pt.y, px_per_x: pt.pxPerX, px_per_y: pt.pxPerY }, units);
  } catch (e) { flutterError(`Reading the plot failed: ${message(e)}`); return null; }
}

/** A click on a flutter plot: the operating point nearest the abscissa (the σ plot: the nearest σ). */
function flutterClick(c, e) {
  const a = flutterPointer(c, plotPoint(c, e));
  if (!a) return;
  if (c.id === "flutter-phase-plot") {
    const b = Math.max(1, flutter.info?.blades ?? 1);
    if (ui.phase.disabled || !a.nearest) return;
    ui.phase.value = String(Math.round(a.nearest.sigma_deg * b / 360) % b);
    onPhaseInput();
    return;
  }
  if (a.speed_index_at == null || ui.speed.disabled) return;
  ui.speed.value = String(a.speed_index_at);
  onSpeedInput();
}

/** Hover text of a flutter plot: the nearest curve's mode, σ, abscissa and value. */
function flutterHoverText(c, pt) {
  const a = flutterPointer(c, pt), n = a?.nearest;
  if (!n) return null;
  probe.lastNearest = { id: c.id, ...n };
  const L = unitLabels, f = (v) => (Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 1 ? v.toFixed(2) : v.toPrecision(3));
  const p = flutter.info.line[n.speed_index];
  const where = c.id === "flutter-phase-plot" ? `at M ${p.mach.toFixed(3)}`
    : xAxis() === "mach" ? `M ${n.x.toFixed(3)}` : xAxis() === "speed" ? `V ${n.x.toFixed(1)} m/s` : `${f(n.x)} ${L.rotor}`;
  const sym = c.id === "flutter-frequency-plot" ? L.frequency_symbol : L.damping_symbol;
  const b = Math.max(1, flutter.info.blades);
  return `mode ${n.mode} (${n.label})${b > 1 ? ` · σ ${n.sigma_deg.toFixed(1).replace(/\.0$/, "")}°` : ""} · ${where} · ${sym} ${f(n.value)}${n.converged ? "" : " (not converged)"}` +
    (c.id === "flutter-phase-plot" ? " · click: set σ" : " · click: set the operating point");
}

/** A click on the tailoring map sets the fibre slider and the phase slider to that cell. */
function mapClick(e) {
  const p = plotPoint(ui.mapPlot, e);
  if (!p || !state.info?.has_material) return;
  const { fib, j } = mapCell(p.x, p.y);
  if (fib == null || j == null) return;
  if (!ui.phase.disabled) { ui.phase.value = String(j); onPhaseInput(); }
  ui.fiber.value = String(fib);
  onFiberChange();
}

function hover(c, e) {
  const pt = plotPoint(c, e);
  if (!pt) { ui.tooltip.hidden = true; return; }
  const { x, y } = pt;
  const f = (v) => (Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 1 ? v.toFixed(2) : v.toPrecision(3));
  let text;
  if (c.id === "tailoring-plot") {
    const { fib, j, row } = mapCell(x, y);
    if (fib == null || !row || row.sigma_deg[j] == null) { text = fib == null ? "" : `Λ_F = ${fib}°: pending`; }
    else { const m = row.onset_mach[j]; text = `Λ_F = ${fib}°, σ = ${row.sigma_deg[j]}°: ${m == null ? "no flutter in the range" : `onset M ${m.toFixed(3)} (mode ${row.onset_mode?.[j]})`} · click: set Λ_F and σ`; }
  } else if (FLUTTER_VIEW[c.id] && flutter.solution) {
    text = flutterHoverText(c, pt);
  } else {
    const L = unitLabels, rotor = L.rotor_symbol;
    const xl = { "fiber-plot": "Λ_F [deg]", "campbell-plot": rotor, "flutter-phase-plot": "σ [deg]", "section-plot": "σ [deg]" }[c.id] ??
      (xAxis() === "mach" ? "M" : xAxis() === "speed" ? "V [m/s]" : rotor);
    const yl = c.id === "section-plot" ? "coefficient" : c.id === "flutter-damping-plot" || c.id === "flutter-phase-plot" ? L.damping_symbol : L.frequency_symbol;
    text = `${xl} ${f(x)} · ${yl} ${f(y)}`;
  }
  if (!text) { ui.tooltip.hidden = true; return; }
  ui.tooltip.textContent = text;
  ui.tooltip.hidden = false;
  ui.tooltip.style.left = `${e.pageX + 12}px`;
  ui.tooltip.style.top = `${e.pageY + 12}px`;
  probe.lastHover = text;
}

// ---- cascade benchmark (the aerodynamics issue) ---------------------------------------------------------

/** Time `n` cascade coefficient sets in the studies worker after a warm-up: µs per set. */
async function cascadeBench(n = 200) {
  const args = [0.7, 0.5, 60, 45, 1, 12];
  for (let i = 0; i < 20; i++) await call("cascade_set", args);
  let total = 0;
  for (let i = 0; i < n; i++) { const r = await call("cascade_set", args); if (r.error) throw new Error(r.error); total += r.ms; }
  probe.cascadeBench = { n, usPerSet: 1000 * total / n };
  return probe.cascadeBench;
}

// ---- start ---------------------------------------------------------------------------------------------

let PRESETS = [];

let wasmExports = null;
async function main() {
  try {
    pf = await import("./pkg/propflutter.js");
    wasmExports = await pf.default();
  } catch (e) {
    probe.loadError = message(e);
    window.__propflutterLoadFailed?.("module", message(e));
    return;
  }
  PRESETS = pf.preset_names();
  ui.version.textContent = `propflutter ${pf.version()}`;
  for (const name of PRESETS) ui.preset.add(new Option(name, name));
  ui.preset.add(new Option("custom (JSON)", "", false, false));
  ui.preset.options[ui.preset.options.length - 1].disabled = true;
  ui.preset.disabled = false;
  fillMaterialList();

  ALL_CANVASES().forEach(sizeCanvas);
  addPlotTools();
  setTitleReserve();
  startStudiesWorker();
  startFlutterWorker();

  const h = readHash();
  applyGlobalRestore(h);
  state.restore = h;
  state.model = h.model;
  if (h.model) showModel(h.model);
  const source = await sourceOfHash(h);
  ui.preset.value = PRESETS.includes(source) ? source : "";
  await loadCase(source);
  if (ui.animate.checked) setAnimation(true);

  ui.preset.addEventListener("change", () => { if (ui.preset.value) { state.model = null; state.designBase = null; loadCase(ui.preset.value); } });
  ui.designForm.addEventListener("submit", onDesignApply);
  ui.dMaterial.addEventListener("change", () => {
    const m = materials.find((x) => x.key === ui.dMaterial.value);
    if (m) setCustomConstants(m.constants); // custom starts from the last choice
    showMaterial();
  });
  ui.dReset.addEventListener("click", onDesignReset);
  for (const el of [ui.mPitch, ui.mAir, ui.mRho, ui.mA, ui.mAltitude, ui.mP0, ui.mT0]) el.addEventListener("change", onModelChange);
  ui.fiber.addEventListener("input", onFiberInput);
  ui.fiber.addEventListener("change", onFiberChange);
  ui.rpm.addEventListener("change", onRpmChange);
  ui.phase.addEventListener("input", onPhaseInput);
  ui.speed.addEventListener("input", onSpeedInput);
  ui.mapPlot.addEventListener("click", mapClick);
  for (const c of [ui.freqPlot, ui.dampPlot, ui.phasePlot, ui.allSigmaPlot]) c.addEventListener("click", (e) => flutterClick(c, e));
  ui.allSigmaMode.addEventListener("change", () => scheduleDraw("flutter3", () => drawFlutterPlot(3)));
  for (const r of document.querySelectorAll("input[name=x-axis]")) r.addEventListener("change", () => { flutter.autoAxis = false; redrawFlutter("x"); });
  for (const r of document.querySelectorAll("input[name=u-rotor], input[name=u-freq], input[name=u-damp]")) r.addEventListener("change", onUnitsChange);
  ui.animate.addEventListener("change", () => { setAnimation(ui.animate.checked); updateHash(); });
  ui.ldMach.addEventListener("input", onLdMachInput);
  ui.ldLog.addEventListener("change", () => { scheduleDraw("lift", drawLift); updateHash(); });
  for (const el of [ui.secRadius, ui.secMach, ui.secK]) el.addEventListener("change", () => { clearTimeout(sectionTyping); computeSection(); updateHash(); });
  // While typing: the section follows, debounced (the channel drops superseded results anyway).
  for (const el of [ui.secMach, ui.secK]) el.addEventListener("input", () => {
    clearTimeout(sectionTyping);
    sectionTyping = setTimeout(() => { computeSection(); updateHash(); }, SECTION_DEBOUNCE_MS);
  });
  ui.secParts.addEventListener("change", () => { scheduleDraw("section", drawSection); updateHash(); });
  window.addEventListener("resize", onResize);
  ui.big.addEventListener("change", onBigChange);
  window.addEventListener("hashchange", async () => {
    const h2 = readHash();
    applyGlobalRestore(h2);
    state.restore = h2;
    state.model = h2.model;
    if (h2.model) showModel(h2.model);
    state.designBase = null;
    const source = await sourceOfHash(h2);
    ui.preset.value = PRESETS.includes(source) ? source : "";
    await loadCase(source);
  });
  // An edited or loaded case file carries its own model choices.
  ui.applyCase.addEventListener("click", async () => {
    state.model = null;
    state.designBase = null;
    if (await loadCase(ui.caseJson.value)) ui.preset.value = "";
  });
  ui.caseFile.addEventListener("change", async () => {
    const file = ui.caseFile.files?.[0];
    if (!file) return;
    ui.caseJson.value = await file.text();
    state.model = null;
    state.designBase = null;
    if (await loadCase(ui.caseJson.value)) ui.preset.value = "";
  });
  ui.download.addEventListener("click", () => { if (state.info) download(caseFileName(), new Blob([caseAtSlider()], { type: "application/json" })); });
  ui.exportJson.addEventListener("click", () => download(`${caseName()}-view.json`, new Blob([JSON.stringify(bundle(), null, 1)], { type: "application/json" })));
  ui.exportCsv.addEventListener("click", () => {
    const parts = ALL_CANVASES().map((c) => [c.id, csvOf(c.id)]).filter(([, t]) => t != null).map(([id, t]) => `# ${id}\n${t}`);
    download(`${caseName()}-view.csv`, new Blob([parts.join("\n")], { type: "text/csv" }));
  });

  window.__propflutter.cascadeBenchRun = cascadeBench;
  /** wasm memory [bytes] of the page and of the studies worker (the browser test's memory check). */
  window.__propflutter.wasmMemory = async () => ({ page: wasmExports.memory.buffer.byteLength, studies: (await call("memory_bytes", [])).result });
  window.__propflutter.csvOf = csvOf;
  /** The texts (titles, axis titles, notes) of the last drawing on a canvas (`plot_texts`). */
  window.__propflutter.plotTexts = (id) => pf.plot_texts(id);
  /** The plot area of a canvas for hover and clicks (`plot_coords`). */
  window.__propflutter.plotCoords = (id) => Array.from(pf.plot_coords(id));
  /** True when no drawing is queued (the browser test waits for it before screenshots). */
  window.__propflutter.idle = () => drawQueue.size === 0 && !drawTimer;
  window.__propflutter.bundle = bundle;
  probe.ready = true;
  document.body.dataset.ready = "true";
}

main().catch((e) => showError(e, "Unexpected failure"));
