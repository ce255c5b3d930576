// propflutter page: wires the controls to the wasm API (src/web). No physics here: every number
// shown comes from the Rust core; this file only sizes canvases, schedules redraws and times calls.
import init, * as pf from "./pkg/propflutter.js";

const FIBER_FROM = -90, FIBER_TO = 90, FIBER_STEP = 2; // fibre-sweep curve [deg]
const CAMPBELL_STEPS = 24;       // rotor-speed intervals of the Campbell diagram (slider released)
const CAMPBELL_STEPS_DRAG = 8;   // coarser preview while the slider is being dragged

const $ = (id) => document.getElementById(id);
const ui = {
  preset: $("preset"), fiber: $("fiber"), fiberValue: $("fiber-value"), fiberNote: $("fiber-note"),
  rpm: $("rpm"), description: $("description"), error: $("error"), status: $("status"),
  fiberPlot: $("fiber-plot"), campbellPlot: $("campbell-plot"),
  caseJson: $("case-json"), applyCase: $("apply-case"), caseFile: $("case-file"), download: $("download-case"),
  version: $("version"), campbellCaption: $("campbell-caption"),
  // flutter
  phase: $("phase"), phaseValue: $("phase-value"), speed: $("speed"), speedValue: $("speed-value"),
  flutterProgressBox: $("flutter-progress-box"), flutterProgress: $("flutter-progress"), flutterProgressText: $("flutter-progress-text"),
  flutterOnset: $("flutter-onset"), flutterError: $("flutter-error"),
  flutterWarnings: $("flutter-warnings"), flutterWarningsSummary: $("flutter-warnings-summary"), flutterWarningsList: $("flutter-warnings-list"),
  freqPlot: $("flutter-frequency-plot"), dampPlot: $("flutter-damping-plot"), phasePlot: $("flutter-phase-plot"),
  // teaching panel
  ldMach: $("ld-mach"), ldMachValue: $("ld-mach-value"), ldLog: $("ld-log"),
  secRadius: $("sec-radius"), secMach: $("sec-mach"), secK: $("sec-k"), secParts: $("sec-parts"),
  liftPlot: $("lift-deficiency-plot"), sectionPlot: $("section-plot"), teachingError: $("teaching-error"), teachingStatus: $("teaching-status"),
};
const ALL_CANVASES = () => [ui.fiberPlot, ui.campbellPlot, ui.freqPlot, ui.dampPlot, ui.phasePlot, ui.liftPlot, ui.sectionPlot];
const CAMPBELL_CAPTION = "Campbell diagram at the slider's fibre sweep: frequencies [Hz] against rotor speed [rpm], " +
  "with engine-order lines f = n·rpm/60 (1P, 2P, …).";
const WING_CAPTION = "A fixed wing does not rotate: its natural frequencies [Hz] at rest, by mode number.";

// State read by the browser test (tests/browser/page.test.mjs).
const probe = (window.__propflutter = {
  ready: false, busy: false, preset: null, fiberDeg: null,
  lastComputeMs: null, sweepComputeMs: null, campbellComputeMs: null, drawMs: null,
  drawCount: 0, fiberDrawCount: 0, campbellDrawCount: 0, computeCount: 0, campbellSpeeds: null,
  lastError: null, errorCount: 0,
  // Flutter (worker): table build and solve times [ms] as measured in the worker, the round trip
  // slider move → solution drawn, and the redraw after a phase-slider move (no recompute).
  flutter: {
    ready: false, progress: 0, tableMs: null, lastSolveMs: null, lastRoundTripMs: null, lastDrawMs: null,
    phaseRedrawMs: null, speedRedrawMs: null, solveCount: 0, droppedCount: 0, drawCount: 0,
    fiberDeg: null, phase: null, onset: null, warnings: 0, error: null,
  },
  teaching: { liftMs: null, sectionMs: null, liftDrawCount: 0, sectionDrawCount: 0, error: null },
});

const state = {
  source: "sr3", // preset name or case JSON text
  info: null,    // CaseInfo
  sweep: null,   // FiberSweep (per case and fibre-plot rpm)
  campbell: null, modes: null,
  fiber: 0, rpm: 0, campbellRpmMax: 0, campbellSteps: CAMPBELL_STEPS,
  timing: { sweep: null, campbell: null, draw: null },
};

function message(e) {
  if (e instanceof Error) return e.message;
  return String(e);
}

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
}

/** Run `fn`, returning [result, milliseconds]. */
function timed(fn) {
  const t0 = performance.now();
  const r = fn();
  return [r, performance.now() - t0];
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
  ui.fiber.setAttribute("aria-valuetext", `${v} degrees`);
}

function caseLabel() {
  const name = state.info?.name || "custom";
  return PRESETS.includes(state.source) ? name : `${name} (custom case)`;
}

function updateStatus() {
  const t = state.timing, parts = [`Case ${caseLabel()}`];
  const ms = (x) => (x == null ? "–" : `${x.toFixed(1)} ms`);
  if (state.info?.has_material) parts.push(`fibre sweep (${state.sweep?.points.length ?? 0} points): ${ms(t.sweep)}`);
  if (state.info?.rotating) {
    const preview = state.campbellSteps < CAMPBELL_STEPS ? ", preview" : "";
    parts.push(`Campbell (${state.campbell?.rpm.length ?? 0} speeds${preview}): ${ms(t.campbell)}`);
  }
  else parts.push(`modes at rest: ${ms(t.campbell)}`);
  parts.push(`draw: ${ms(t.draw)}`);
  ui.status.textContent = parts.join(" · ");
}

function updateHash() {
  const p = new URLSearchParams();
  if (PRESETS.includes(state.source)) p.set("preset", state.source);
  if (state.info?.has_material) p.set("fiber", String(state.fiber));
  history.replaceState(null, "", "#" + p.toString());
}

// ---- compute (wasm calls, timed) --------------------------------------------------------------

function computeSweep() {
  state.sweep = null;
  state.timing.sweep = null;
  if (!state.info.has_material) return;
  const [r, ms] = timed(() => pf.fiber_sweep(state.source, FIBER_FROM, FIBER_TO, FIBER_STEP, state.rpm));
  state.sweep = r;
  state.timing.sweep = ms;
  probe.sweepComputeMs = ms;
  probe.lastComputeMs = ms;
  probe.computeCount += 1;
}

function computeCampbell(steps = CAMPBELL_STEPS) {
  state.campbellSteps = steps;
  const [r, ms] = state.info.rotating
    ? timed(() => pf.campbell(state.source, state.fiber, state.campbellRpmMax, steps))
    : timed(() => pf.modes_at(state.source, state.fiber, 0));
  if (state.info.rotating) { state.campbell = r; state.modes = null; } else { state.modes = r; state.campbell = null; }
  probe.campbellSpeeds = state.campbell ? state.campbell.rpm.length : null;
  state.timing.campbell = ms;
  probe.campbellComputeMs = ms;
  probe.lastComputeMs = ms;
  probe.computeCount += 1;
}

// ---- draw (wasm draw calls) ---------------------------------------------------------------------

function drawFiber() {
  if (state.sweep) {
    pf.draw_fiber_sweep(ui.fiberPlot.id, state.sweep, state.fiber);
  } else {
    pf.draw_message(ui.fiberPlot.id, "Fibre sweep does not apply",
      `The case “${state.info.name}” gives its section properties directly (no blade.material), ` +
      "so its stiffness does not depend on a fibre angle. Choose the sr3 preset for fibre tailoring.");
  }
  probe.fiberDrawCount += 1;
}

function drawCampbell() {
  if (state.campbell) {
    pf.draw_campbell(ui.campbellPlot.id, state.campbell, state.info.has_material ? state.rpm : NaN);
  } else if (state.modes) {
    pf.draw_modes(ui.campbellPlot.id, state.modes, "Natural frequencies at rest (fixed wing: no Campbell diagram)");
  }
  probe.campbellDrawCount += 1;
}

function draw(which) {
  const t0 = performance.now();
  if (which.fiber) drawFiber();
  if (which.campbell) drawCampbell();
  state.timing.draw = performance.now() - t0;
  probe.drawMs = state.timing.draw;
  probe.drawCount += 1;
}

/** Guard: core errors (thrown as JS Errors with the core's message) go to the error box. */
function guarded(context, fn) {
  try {
    fn();
    return true;
  } catch (e) {
    showError(e, context);
    console.warn(`${context}:`, e); // a warning, not console.error: the error is shown in the page
    return false;
  } finally {
    updateStatus();
  }
}

// ---- case loading -------------------------------------------------------------------------------

/** Resolve after the browser has painted (so "computing…" shows before a long wasm call). */
const nextPaint = () => new Promise((resolve) => requestAnimationFrame(() => setTimeout(resolve, 0)));
let loadToken = 0;

async function loadCase(source) {
  const token = ++loadToken;
  let info;
  try {
    info = pf.case_info(source);
  } catch (e) {
    showError(e, "Case rejected");
    return false;
  }
  clearError();
  state.source = source;
  state.info = info;
  state.sweep = state.campbell = state.modes = null;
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
  ui.fiberNote.textContent = info.has_material ? "" :
    "Disabled: this case gives section properties directly (no material).";
  const f0 = Math.max(-90, Math.min(90, Math.round(info.fiber_deg)));
  if (state.pendingFiber != null && info.has_material) { state.fiber = state.pendingFiber; } else { state.fiber = f0; }
  state.pendingFiber = null;
  ui.fiber.value = String(state.fiber);
  setFiberLabel(state.fiber);

  ui.campbellCaption.textContent = info.rotating ? CAMPBELL_CAPTION : WING_CAPTION;

  // Rotor speeds: the fibre-sweep plot at the top of the operating line; the Campbell diagram a bit beyond.
  ui.rpm.disabled = !(info.rotating && info.has_material);
  state.rpm = info.rotating ? Math.round(info.rpm_max) : 0;
  ui.rpm.value = String(state.rpm);
  ui.rpm.step = String(niceCeil(info.rpm_max / 50) || 1);
  state.campbellRpmMax = niceCeil(info.rpm_max * 1.05);

  ui.caseJson.value = guardedJson(source);
  flutterLoad(source, info);     // the worker builds the aerodynamic table meanwhile
  teachingCase(info);
  ui.status.textContent = `Case ${caseLabel()} · computing…`;
  await nextPaint();
  if (token !== loadToken) return false; // another case was chosen meanwhile
  if (info.has_material) state.fiber = Number(ui.fiber.value);
  guarded("Computation failed", () => {
    computeSweep();
    computeCampbell();
    draw({ fiber: true, campbell: true });
  });
  computeTeaching();
  probe.preset = PRESETS.includes(source) ? source : "custom";
  probe.fiberDeg = state.fiber;
  probe.busy = false;
  updateHash();
  return true;
}

function guardedJson(source) {
  try { return pf.case_json(source); } catch (e) { return source; }
}

// ---- events -------------------------------------------------------------------------------------

// While dragging (`input`), at most one coarse update per animation frame; on release or a key press
// (`change`, which follows its `input` synchronously) one full-resolution update.
let frame = 0;
function onFiberInput() {
  setFiberLabel(Number(ui.fiber.value));
  if (!frame) frame = requestAnimationFrame(() => { frame = 0; updateFiber(CAMPBELL_STEPS_DRAG); });
}

function onFiberChange() {
  if (frame) { cancelAnimationFrame(frame); frame = 0; }
  setFiberLabel(Number(ui.fiber.value));
  updateFiber(CAMPBELL_STEPS);
}

function updateFiber(steps) {
  const v = Number(ui.fiber.value);
  if (!state.info?.has_material || probe.busy) return; // a case load in progress uses the slider value
  if (v === state.fiber && steps <= state.campbellSteps) return;
  state.fiber = v;
  probe.fiberDeg = v;
  requestSolve(v);                            // the flutter solution, in the worker
  const ok = guarded("Computation failed", () => {
    computeCampbell(steps);                   // the Campbell diagram depends on the fibre sweep
    draw({ fiber: true, campbell: true });    // the fibre curve does not: only its marker moves
  });
  if (ok) clearError();
  updateHash();
}

async function onRpmChange() {
  const v = Number(ui.rpm.value);
  if (!Number.isFinite(v) || v < 0) { showError(`rotor speed must be a non-negative number, got “${ui.rpm.value}”`, "Input"); return; }
  if (probe.busy) return;
  state.rpm = v;
  probe.busy = true;
  ui.status.textContent = `Case ${caseLabel()} · computing the fibre sweep at ${v} rpm…`;
  await nextPaint();
  const ok = guarded("Computation failed", () => {
    computeSweep();
    if (state.campbellSteps < CAMPBELL_STEPS) computeCampbell();
    draw({ fiber: true, campbell: true });
  });
  probe.busy = false;
  if (ok) clearError();
}

let resizeFrame = 0;
function onResize() {
  if (resizeFrame) return;
  resizeFrame = requestAnimationFrame(() => {
    resizeFrame = 0;
    ALL_CANVASES().forEach(sizeCanvas);
    if (state.info) guarded("Drawing failed", () => draw({ fiber: true, campbell: true }));
    if (state.info) { drawFlutter(); drawLift(); drawSection(); }
  });
}

function readHash() {
  const p = new URLSearchParams(location.hash.slice(1));
  const preset = p.get("preset");
  const fiber = p.get("fiber");
  return {
    preset: PRESETS.includes(preset) ? preset : PRESETS[0],
    fiber: fiber != null && Number.isFinite(Number(fiber)) ? Math.max(-90, Math.min(90, Math.round(Number(fiber)))) : null,
  };
}


// ---- flutter: the worker computes, the page draws ---------------------------------------------

const flutter = {
  worker: null, token: 0, info: null, ready: false, solution: null, sigmas: [],
  inFlight: null,   // {seq, fiber, sent} of the solve the worker is running
  pending: null,    // the newest fibre sweep asked for meanwhile (older ones are dropped)
  seq: 0, requested: null, phaseFrame: 0, speedFrame: 0, tableStart: 0, autoAxis: false, message: null,
};

function startWorker() {
  flutter.worker = new Worker(new URL("./worker.js", import.meta.url), { type: "module" });
  flutter.worker.onmessage = (e) => onWorkerMessage(e.data);
  flutter.worker.onerror = (e) => flutterError(`the flutter worker failed: ${e.message || "script error"}`);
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
  for (const c of [ui.freqPlot, ui.dampPlot, ui.phasePlot]) pf.draw_message(c.id, title, text);
}

/** The case changed: a new table in the worker; plots wait for it. */
function flutterLoad(source, info) {
  const token = ++flutter.token;
  Object.assign(flutter, { info, ready: false, solution: null, inFlight: null, pending: null, requested: null, sigmas: [] });
  Object.assign(probe.flutter, { ready: false, progress: 0, tableMs: null, fiberDeg: null, onset: null, warnings: 0, error: null });
  ui.flutterError.hidden = true;
  const b = Math.max(1, info.blades);
  ui.phase.max = String(b);          // n = 0 … B−1, and B = "least stable"
  ui.phase.value = String(b > 1 ? b : 0); // one blade or a wing: σ = 0 only
  ui.phase.disabled = true;
  ui.speed.max = String(Math.max(0, info.line.length - 1));
  ui.speed.value = ui.speed.max;
  ui.speed.disabled = true;
  setPhaseLabel();
  setSpeedLabel();
  // A wing does not rotate: the rpm abscissa does not apply.
  const rpmRadio = document.querySelector("input[name=x-axis][value=rpm]");
  rpmRadio.disabled = !info.rotating;
  // A wing: flight speed as abscissa; back on a propeller, Mach again unless the user chose otherwise.
  if (!info.rotating) { document.querySelector("input[name=x-axis][value=speed]").checked = true; flutter.autoAxis = true; }
  else if (flutter.autoAxis) { document.querySelector("input[name=x-axis][value=mach]").checked = true; flutter.autoAxis = false; }
  ui.flutterProgressBox.hidden = false;
  ui.flutterProgress.value = 0;
  ui.flutterProgressText.textContent = `Aerodynamic table: 0 of ${info.line.length} operating points…`;
  ui.flutterOnset.textContent = "Flutter onset: waiting for the aerodynamic table…";
  ui.flutterOnset.className = "onset na";
  ui.flutterWarnings.hidden = true;
  flutter.tableStart = performance.now();
  flutterMessage("Building the aerodynamic table…",
    "The cascade coefficients of every operating point and interblade phase are tabulated once per case, in a Web Worker; then each fibre sweep takes one p-k solve.");
  flutter.worker.postMessage({ type: "load", token, source });
}

function onWorkerMessage(m) {
  if (m.token !== flutter.token) return; // an older case
  switch (m.type) {
    case "progress": {
      ui.flutterProgress.value = m.progress;
      probe.flutter.progress = m.progress;
      const n = flutter.info.line.length, done = Math.round(m.progress * n);
      ui.flutterProgressText.textContent = `Aerodynamic table: ${done} of ${n} operating points (${(m.ms / 1000).toFixed(1)} s)…`;
      break;
    }
    case "ready":
      flutter.ready = true;
      flutter.sigmas = m.sigmas;
      probe.flutter.tableMs = m.tableMs;
      probe.flutter.ready = true;
      ui.flutterProgress.value = 1;
      ui.flutterProgressText.textContent = `Aerodynamic table: ${flutter.info.line.length} operating points × ${m.sigmas.length} phases in ${(m.tableMs / 1000).toFixed(1)} s.`;
      ui.phase.disabled = flutter.info.blades <= 1;
      ui.speed.disabled = false;
      setPhaseLabel();
      requestSolve(state.fiber, true);
      break;
    case "solution": {
      const sent = flutter.inFlight;
      flutter.inFlight = null;
      probe.flutter.lastSolveMs = m.ms;
      if (flutter.pending != null) {          // the slider moved on: this result is stale
        probe.flutter.droppedCount += 1;
        const f = flutter.pending;
        flutter.pending = null;
        postSolve(f);
        break;
      }
      flutter.solution = m.solution;
      flutter.message = null;
      probe.flutter.solveCount += 1;
      probe.flutter.fiberDeg = m.fiber;
      probe.flutter.onset = m.solution.onset;
      probe.flutter.warnings = m.solution.warnings.length;
      ui.flutterError.hidden = true;
      showOnset();
      showWarnings();
      const t = drawFlutter();
      probe.flutter.lastDrawMs = t;
      if (sent) probe.flutter.lastRoundTripMs = performance.now() - sent.sent;
      ui.flutterProgressText.textContent = ui.flutterProgressText.textContent.replace(/ · solv.*$/, "") +
        ` · solve at Λ_F = ${m.fiber}°: ${m.ms.toFixed(0)} ms, draw ${t.toFixed(0)} ms`;
      break;
    }
    case "error":
      if (m.stage === "solve") flutter.inFlight = null;
      flutterError(`Flutter ${m.stage === "table" ? "table" : m.stage} failed: ${m.message}`);
      ui.flutterOnset.textContent = "Flutter onset: not available (see the message below).";
      ui.flutterOnset.className = "onset na";
      if (m.stage !== "solve") ui.flutterProgressBox.hidden = true;
      flutterMessage(m.stage === "solve" ? "No flutter solution at this fibre sweep" : "No flutter solution for this case", m.message);
      if (m.stage === "solve" && flutter.pending != null) { const f = flutter.pending; flutter.pending = null; postSolve(f); }
      break;
  }
}

function postSolve(fiber) {
  const seq = ++flutter.seq;
  flutter.inFlight = { seq, fiber, sent: performance.now() };
  flutter.requested = fiber;
  flutter.worker.postMessage({ type: "solve", token: flutter.token, seq, fiber });
  ui.flutterProgressText.textContent = ui.flutterProgressText.textContent.replace(/ · solv.*$/, "") + ` · solving at Λ_F = ${fiber}°…`;
}

/** Ask for the solution at `fiber`: at most one solve runs; only the newest waiting one is kept. */
function requestSolve(fiber, force = false) {
  if (!flutter.ready) return;
  if (flutter.inFlight) {
    flutter.pending = fiber === flutter.inFlight.fiber ? null : fiber;
    const then = flutter.pending == null ? "" : `, then ${fiber}°`;
    ui.flutterProgressText.textContent = ui.flutterProgressText.textContent.replace(/ · solv.*$/, "") +
      ` · solving at Λ_F = ${flutter.inFlight.fiber}°${then}…`;
    return;
  }
  if (!force && fiber === flutter.requested && flutter.solution) return;
  postSolve(fiber);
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
  ui.phase.setAttribute("aria-valuetext", n < 0 ? "least stable phase" : `${text}`);
  probe.flutter.phase = n;
}

function setSpeedLabel() {
  const p = flutter.info?.line[Number(ui.speed.value)];
  if (!p) { ui.speedValue.textContent = "–"; return; }
  const parts = [`M ${p.mach.toFixed(3)}`];
  if (flutter.info.rotating) parts.push(`${p.rpm.toFixed(0)} rpm`);
  parts.push(`${p.speed_m_s.toFixed(1)} m/s`);
  ui.speedValue.textContent = parts.join(" · ");
  ui.speed.setAttribute("aria-valuetext", ui.speedValue.textContent);
}

function xAxis() {
  return document.querySelector("input[name=x-axis]:checked")?.value || "mach";
}

/** Draw the three flutter plots from the last solution; returns the time [ms]. */
function drawFlutter() {
  const sol = flutter.solution;
  if (!sol) {
    if (flutter.message) for (const c of [ui.freqPlot, ui.dampPlot, ui.phasePlot]) pf.draw_message(c.id, ...flutter.message);
    return 0;
  }
  const t0 = performance.now();
  const phase = phaseIndex(), speed = Number(ui.speed.value), x = xAxis();
  try {
    pf.draw_flutter_frequency(ui.freqPlot.id, sol, phase, x, speed);
    pf.draw_flutter_damping(ui.dampPlot.id, sol, phase, x, speed);
    pf.draw_damping_vs_phase(ui.phasePlot.id, sol, speed, phase);
  } catch (e) {
    flutterError(`Drawing the flutter plots failed: ${message(e)}`);
  }
  probe.flutter.drawCount += 1;
  return performance.now() - t0;
}

/** Phase slider, speed slider, abscissa: redraw from the last solution (no recompute). */
function redrawFlutter(what) {
  const t = drawFlutter();
  if (what === "phase") probe.flutter.phaseRedrawMs = t;
  if (what === "speed") probe.flutter.speedRedrawMs = t;
}

function onPhaseInput() {
  setPhaseLabel();
  if (!flutter.phaseFrame) flutter.phaseFrame = requestAnimationFrame(() => { flutter.phaseFrame = 0; redrawFlutter("phase"); });
}

function onSpeedInput() {
  setSpeedLabel();
  if (!flutter.speedFrame) flutter.speedFrame = requestAnimationFrame(() => { flutter.speedFrame = 0; redrawFlutter("speed"); });
}

function showOnset() {
  const sol = flutter.solution, o = sol.onset;
  const line = flutter.info.line, first = line[0], last = line[line.length - 1];
  if (!o) {
    const range = flutter.info.rotating
      ? `M ${first.mach.toFixed(2)} … ${last.mach.toFixed(2)}, ${first.rpm.toFixed(0)} … ${last.rpm.toFixed(0)} rpm`
      : `${first.speed_m_s.toFixed(0)} … ${last.speed_m_s.toFixed(0)} m/s`;
    ui.flutterOnset.textContent = `No flutter in the range (${range}) at Λ_F = ${sol.fiber_deg}°.`;
    ui.flutterOnset.className = "onset";
    return;
  }
  const b = Math.max(1, flutter.info.blades);
  const n = Math.round(o.sigma_deg * b / 360) % b;
  const label = sol.labels[o.mode - 1] ?? "?";
  const parts = [`M ${o.mach.toFixed(3)}`];
  if (flutter.info.rotating) parts.push(`${o.rpm.toFixed(0)} rpm`);
  parts.push(`V ${o.speed_m_s.toFixed(1)} m/s`, `${o.frequency_hz.toFixed(1)} Hz`, `mode ${o.mode} (${label})`);
  if (b > 1) parts.push(`σ = ${o.sigma_deg.toFixed(1).replace(/\.0$/, "")}° (n = ${n})`);
  ui.flutterOnset.textContent = `Flutter onset at Λ_F = ${sol.fiber_deg}°: ` + parts.join(" · ") +
    (o.at_range_start ? " — already unstable at the start of the line" : "");
  ui.flutterOnset.className = "onset unstable";
}

function showWarnings() {
  const w = flutter.solution.warnings;
  ui.flutterWarnings.hidden = w.length === 0;
  ui.flutterWarningsSummary.textContent = `${w.length} p-k warning${w.length === 1 ? "" : "s"} (non-converged roots, resonances)`;
  ui.flutterWarningsList.replaceChildren(...w.slice(0, 200).map((t) => { const li = document.createElement("li"); li.textContent = t; return li; }));
  if (w.length > 200) { const li = document.createElement("li"); li.textContent = `… and ${w.length - 200} more`; ui.flutterWarningsList.append(li); }
}

// ---- teaching panel: cascade aerodynamics ----------------------------------------------------------

const LD_K_MIN = 0.01, LD_K_MAX = 2, LD_POINTS = 60, SECTION_POINTS = 145; // σ every 2.5°
const teaching = { lift: null, liftMach: null, section: null, liftMs: null, sectionMs: null, frame: 0 };

function teachingError(text) {
  ui.teachingError.textContent = text;
  ui.teachingError.hidden = false;
  probe.teaching.error = text;
  console.warn("teaching panel:", text);
}

function teachingStatus() {
  const ms = (x) => (x == null ? "–" : `${x.toFixed(0)} ms`);
  ui.teachingStatus.textContent = `C′(k) (${LD_POINTS} k values): ${ms(teaching.liftMs)} · section against σ (${SECTION_POINTS} phases): ${ms(teaching.sectionMs)}`;
}

/** New case: the section selector lists the blade's stations (default: the one nearest 0.75 R). */
function teachingCase(info) {
  ui.secRadius.replaceChildren();
  const radii = info.station_radii_m;
  const tip = radii.length ? radii[radii.length - 1] : 1;
  let best = 0;
  radii.forEach((r, i) => {
    ui.secRadius.add(new Option(`${r.toFixed(3)} m (r/R ${(r / tip).toFixed(2)})`, String(r)));
    if (Math.abs(r - 0.75 * tip) < Math.abs(radii[best] - 0.75 * tip)) best = i;
  });
  ui.secRadius.selectedIndex = best;
  const last = info.line[info.line.length - 1];
  if (last) ui.secMach.value = last.mach.toFixed(2);
  for (const el of [ui.secRadius, ui.secMach, ui.secK, ui.secParts]) el.disabled = !info.rotating;
}

function computeTeaching() {
  ui.teachingError.hidden = true;
  probe.teaching.error = null;
  computeLift();
  computeSection();
  drawLift();
  drawSection();
}

function computeLift() {
  const m = Number(ui.ldMach.value);
  const machs = m > 0 ? [0, m] : [0];
  try {
    const [r, ms] = timed(() => pf.lift_deficiency(new Float64Array(machs), LD_K_MIN, LD_K_MAX, LD_POINTS));
    teaching.lift = r;
    teaching.liftMach = m;
    teaching.liftMs = probe.teaching.liftMs = ms;
  } catch (e) {
    teaching.lift = null;
    teachingError(`C′(k): ${message(e)}`);
  }
  teachingStatus();
}

function computeSection() {
  teaching.section = null;
  if (!state.info?.rotating) return;
  const mach = Number(ui.secMach.value), k = Number(ui.secK.value), radius = Number(ui.secRadius.value);
  try {
    const [r, ms] = timed(() => pf.section_vs_phase(state.source, mach, radius, k, SECTION_POINTS));
    teaching.section = r;
    teaching.sectionMs = probe.teaching.sectionMs = ms;
    ui.teachingError.hidden = true;
  } catch (e) {
    teachingError(`Section coefficients: ${message(e)}`);
  }
  teachingStatus();
}

function drawLift() {
  if (!teaching.lift) return;
  try {
    pf.draw_lift_deficiency(ui.liftPlot.id, teaching.lift, ui.ldLog.checked, teaching.liftMach);
    probe.teaching.liftDrawCount += 1;
  } catch (e) { teachingError(`Drawing C′(k): ${message(e)}`); }
}

function drawSection() {
  try {
    if (teaching.section) {
      pf.draw_section_vs_phase(ui.sectionPlot.id, teaching.section, ui.secParts.value);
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
  if (!teaching.frame) teaching.frame = requestAnimationFrame(() => { teaching.frame = 0; computeLift(); drawLift(); });
}

let PRESETS = [];

async function main() {
  try {
    await init();
  } catch (e) {
    ui.status.textContent = "The WebAssembly module did not load.";
    showError(e, "Could not load www/pkg/propflutter_bg.wasm (build it with scripts/serve.sh)");
    return;
  }
  PRESETS = pf.preset_names();
  ui.version.textContent = `propflutter ${pf.version()}`;
  for (const name of PRESETS) ui.preset.add(new Option(name, name));
  ui.preset.add(new Option("custom (JSON)", "", false, false));
  ui.preset.options[ui.preset.options.length - 1].disabled = true;
  ui.preset.disabled = false;

  ALL_CANVASES().forEach(sizeCanvas);
  startWorker();

  const h = readHash();
  ui.preset.value = h.preset;
  state.pendingFiber = h.fiber;
  await loadCase(h.preset);

  ui.preset.addEventListener("change", () => { if (ui.preset.value) loadCase(ui.preset.value); });
  ui.fiber.addEventListener("input", onFiberInput);
  ui.fiber.addEventListener("change", onFiberChange);
  ui.rpm.addEventListener("change", onRpmChange);
  ui.phase.addEventListener("input", onPhaseInput);
  ui.speed.addEventListener("input", onSpeedInput);
  for (const r of document.querySelectorAll("input[name=x-axis]")) r.addEventListener("change", () => { flutter.autoAxis = false; redrawFlutter("x"); });
  ui.ldMach.addEventListener("input", onLdMachInput);
  ui.ldLog.addEventListener("change", () => drawLift());
  for (const el of [ui.secRadius, ui.secMach, ui.secK]) el.addEventListener("change", () => { computeSection(); drawSection(); });
  ui.secParts.addEventListener("change", () => drawSection());
  window.addEventListener("resize", onResize);
  ui.applyCase.addEventListener("click", async () => {
    if (await loadCase(ui.caseJson.value)) ui.preset.value = "";
  });
  ui.caseFile.addEventListener("change", async () => {
    const file = ui.caseFile.files?.[0];
    if (!file) return;
    ui.caseJson.value = await file.text();
    if (await loadCase(ui.caseJson.value)) ui.preset.value = "";
  });
  ui.download.addEventListener("click", () => {
    const blob = new Blob([ui.caseJson.value], { type: "application/json" });
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = `${state.info?.name || "case"}.json`;
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  });

  probe.ready = true;
  document.body.dataset.ready = "true";
}

main().catch((e) => showError(e, "Unexpected failure"));
