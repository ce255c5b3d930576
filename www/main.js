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
};
const CAMPBELL_CAPTION = "Campbell diagram at the slider's fibre sweep: frequencies [Hz] against rotor speed [rpm], " +
  "with engine-order lines f = n·rpm/60 (1P, 2P, …).";
const WING_CAPTION = "A fixed wing does not rotate: its natural frequencies [Hz] at rest, by mode number.";

// State read by the browser test (tests/browser/page.test.mjs).
const probe = (window.__propflutter = {
  ready: false, busy: false, preset: null, fiberDeg: null,
  lastComputeMs: null, sweepComputeMs: null, campbellComputeMs: null, drawMs: null,
  drawCount: 0, fiberDrawCount: 0, campbellDrawCount: 0, computeCount: 0, campbellSpeeds: null,
  lastError: null, errorCount: 0,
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
  ui.status.textContent = `Case ${caseLabel()} · computing…`;
  await nextPaint();
  if (token !== loadToken) return false; // another case was chosen meanwhile
  if (info.has_material) state.fiber = Number(ui.fiber.value);
  guarded("Computation failed", () => {
    computeSweep();
    computeCampbell();
    draw({ fiber: true, campbell: true });
  });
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
    sizeCanvas(ui.fiberPlot);
    sizeCanvas(ui.campbellPlot);
    if (state.info) guarded("Drawing failed", () => draw({ fiber: true, campbell: true }));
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

  sizeCanvas(ui.fiberPlot);
  sizeCanvas(ui.campbellPlot);

  const h = readHash();
  ui.preset.value = h.preset;
  state.pendingFiber = h.fiber;
  await loadCase(h.preset);

  ui.preset.addEventListener("change", () => { if (ui.preset.value) loadCase(ui.preset.value); });
  ui.fiber.addEventListener("input", onFiberInput);
  ui.fiber.addEventListener("change", onFiberChange);
  ui.rpm.addEventListener("change", onRpmChange);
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
