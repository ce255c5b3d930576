// @ts-check
// propflutter page: the entry module. It loads the wasm module, then wires the page's modules in
// www/app/ (native ES modules, no bundler) to the controls. No physics in JavaScript: every number
// shown comes from the Rust core. Every computation runs in a module Web Worker (www/worker.js):
// a "studies" worker (fibre sweep, Campbell, teaching panel, mode shapes) and a "flutter" worker
// pool (p-k solutions split by interblade phase, tailoring map). The modules only size canvases,
// schedule the plotters drawing on the main thread (one plot per task), write read-outs with the
// core's unit conversions and texts (unit_labels, rotor_text, …), keep the state (and an edited
// case) in the URL, and export what is on screen:
//
//   app/state.js        the wasm module (`pf`), constants, the page's elements, what is loaded
//   app/protocol.js     the worker protocol: every message to and from the workers (types and
//                       constructors) and the flutter pool's job keys; www/worker.js imports it too
//   app/probe.js        the test probe window.__propflutter, written only by its record* functions
//                       (its functions for the browser test are added below)
//   app/url-codec.js, app/queues.js, app/display-units.js   pure logic (no DOM; tests/js): the URL
//                       hash of a view, the coalescing channel and the drawing queue's order, units
//   app/storage.js      the flutter solutions kept across visits (IndexedDB, per build and case)
//   app/page.js         error box, status line, busy indicator, canvas sizing, projector mode
//   app/workers.js      the studies worker and its coalescing channels, the flutter worker pool
//   app/draw-queue.js   one plot per task, each from its newest data
//   app/units.js        display units and the captions that name them
//   app/case-errors.js  a rejected case next to the editor
//   app/flutter-state.js  the last flutter solution, the phase and operating-point sliders' reading
//   app/url-state.js    the view in the URL hash
//   app/model-panel.js, app/design-form.js   the Model panel and the design what-if form
//   app/frequencies.js  fibre sweep and Campbell diagram
//   app/shapes.js       mode shapes and their animation; app/teaching.js: the cascade teaching panel
//   app/tailoring-map.js  the map and its cursor on an overlay canvas
//   app/flutter-plots.js, app/flutter-readout.js   the flutter plots and read-outs
//   app/flutter.js      the flutter jobs (set-up, solves, map rows)
//   app/exports.js      PNG/SVG/CSV of every plot, JSON and CSV bundles
//   app/controls.js     fibre slider, rotor-speed box, unit choices, projector mode, resizing
//   app/hover.js        hover read-outs and clicks on the plots
//   app/case.js         loading a case
//
// Listed from the bottom up: a module imports only modules listed above it (README "Architecture"),
// so there is no import circle. Where a lower module must call an upper one, this module passes the
// function in: `loadCase` to the Model panel and the design form.
//
// The wasm module is imported dynamically in main(), so that a missing www/pkg (it is built, not
// checked in) shows what to do (index.html's `__propflutterLoadFailed`) instead of a page that waits.
import { ALL_CANVASES, PRESETS, message, pf, setWasm, state, ui } from "./app/state.js";
import { addProbeFunctions, recordCascadeBench, recordLoadError, recordReady } from "./app/probe.js";
import { showError, sizeCanvas } from "./app/page.js";
import { call, failed, startStudiesWorker } from "./app/workers.js";
import { drawIdle, scheduleDraw } from "./app/draw-queue.js";
import { loadCase, loadUnnamedCase } from "./app/case.js";
import { onBigChange, onFiberChange, onFiberInput, onResize, onRpmChange, onUnitsChange, setTitleReserve } from "./app/controls.js";
import { applyGlobalRestore, readHash, sourceOfHash, updateHash } from "./app/url-state.js";
import { showModel, wireModelPanel } from "./app/model-panel.js";
import { fillMaterialList, wireDesignForm } from "./app/design-form.js";
import { flutter } from "./app/flutter-state.js";
import { startFlutterWorker } from "./app/flutter.js";
import { drawFlutterPlot, onPhaseInput, onSpeedInput, redrawFlutter } from "./app/flutter-plots.js";
import { addMapOverlay } from "./app/tailoring-map.js";
import { setAnimation } from "./app/shapes.js";
import { wireTeaching } from "./app/teaching.js";
import { addPlotTools, bundle, csvOf, wireExports } from "./app/exports.js";
import { flutterClick, mapClick, wireHover } from "./app/hover.js";

/** Time `n` cascade coefficient sets in the studies worker after a warm-up: µs per set. */
async function cascadeBench(n = 200) {
  const args = [0.7, 0.5, 60, 45, 1, 12];
  for (let i = 0; i < 20; i++) await call("cascade_set", args);
  let total = 0;
  for (let i = 0; i < n; i++) { const r = await call("cascade_set", args); if (failed(r)) throw new Error(r.error); total += r.ms; }
  return recordCascadeBench(n, 1000 * total / n);
}

/** Load the case a link asks for (at start and on `hashchange`). */
async function restoreFromHash() {
  const h = readHash();
  // The projector mode widens the plots: size the canvases again (and redraw what is shown).
  if (applyGlobalRestore(h)) onResize();
  state.restore = h;
  state.model = h.model;
  if (h.model) showModel(h.model);
  const source = await sourceOfHash(h);
  ui.preset.value = PRESETS.includes(source) ? source : "";
  await loadCase(source);
}

/** The case editor's own case (edited or from a file) carries its own model choices. */
async function loadEditedCase() {
  state.model = null;
  state.designBase = null;
  await loadUnnamedCase(ui.caseJson.value);
}

/** The wasm instance's exports (its memory, for `wasmMemory`). @type {import("./pkg/propflutter.js").InitOutput | null} */
let wasmExports = null;
/** index.html's note on a page that could not start (a missing www/pkg, a file: URL).
 * @type {Window & {__propflutterLoadFailed?: (why: string, detail?: string) => void}} */
const page = window;
async function main() {
  try {
    const module = await import("./pkg/propflutter.js");
    wasmExports = await module.default();
    setWasm(module);
  } catch (e) {
    recordLoadError(message(e));
    page.__propflutterLoadFailed?.("module", message(e));
    return;
  }
  ui.version.textContent = `propflutter ${pf.version()}`;
  for (const name of PRESETS) ui.preset.add(new Option(name, name));
  ui.preset.add(new Option("custom (JSON)", "", false, false));
  ui.preset.options[ui.preset.options.length - 1].disabled = true;
  ui.preset.disabled = false;
  fillMaterialList();

  ALL_CANVASES().forEach(sizeCanvas);
  addPlotTools();
  wireHover();
  addMapOverlay();
  setTitleReserve();
  startStudiesWorker();
  startFlutterWorker();

  // The controls work from the start: the first load waits for its flutter solution (a few
  // seconds), and a choice made meanwhile (a preset, a unit, a what-if) must not be lost.
  ui.preset.addEventListener("change", () => { if (ui.preset.value) { state.model = null; state.designBase = null; loadCase(ui.preset.value); } });
  wireDesignForm(loadCase, loadUnnamedCase);
  wireModelPanel(loadCase);
  ui.fiber.addEventListener("input", onFiberInput);
  ui.fiber.addEventListener("change", onFiberChange);
  ui.rpm.addEventListener("change", onRpmChange);
  ui.phase.addEventListener("input", onPhaseInput);
  ui.speed.addEventListener("input", onSpeedInput);
  ui.mapPlot.addEventListener("click", mapClick);
  for (const c of [ui.freqPlot, ui.dampPlot, ui.phasePlot, ui.allSigmaPlot]) c.addEventListener("click", (e) => flutterClick(c, e));
  ui.allSigmaMode.addEventListener("change", () => {
    ui.allSigmaMode.dataset.provisional = "0"; // the user's choice, kept over later solutions
    ui.allSigmaMode.dataset.chosen = "1"; // and written into the link
    delete ui.allSigmaMode.dataset.linked; // in place of a link's
    scheduleDraw("allsigma", () => drawFlutterPlot(3));
    updateHash();
  });
  for (const r of document.querySelectorAll("input[name=x-axis]")) r.addEventListener("change", () => { flutter.autoAxis = false; redrawFlutter("x"); });
  for (const r of document.querySelectorAll("input[name=u-rotor], input[name=u-freq], input[name=u-damp]")) r.addEventListener("change", onUnitsChange);
  ui.animate.addEventListener("change", () => { setAnimation(ui.animate.checked); updateHash(); });
  wireTeaching();
  window.addEventListener("resize", onResize);
  ui.big.addEventListener("change", onBigChange);
  window.addEventListener("hashchange", () => { state.designBase = null; return restoreFromHash(); });
  ui.applyCase.addEventListener("click", loadEditedCase);
  ui.caseFile.addEventListener("change", async () => {
    const file = ui.caseFile.files?.[0];
    if (!file) return;
    ui.caseJson.value = await file.text();
    await loadEditedCase();
  });
  wireExports();

  addProbeFunctions({
    cascadeBenchRun: cascadeBench,
    /** wasm memory [bytes] of the page and of the studies worker (the browser test's memory check). */
    wasmMemory: async () => ({ page: /** @type {import("./pkg/propflutter.js").InitOutput} */ (wasmExports).memory.buffer.byteLength, studies: (await call("memory_bytes", [])).result }),
    csvOf,
    /** The texts (titles, axis titles, notes) of the last drawing on a canvas (`plot_texts`). */
    plotTexts: (/** @type {string} */ id) => pf.plot_texts(id),
    /** The plot area of a canvas for hover and clicks (`plot_coords`). */
    plotCoords: (/** @type {string} */ id) => Array.from(pf.plot_coords(id)),
    /** True when no drawing is queued (the browser test waits for it before screenshots). */
    idle: drawIdle,
    bundle,
  });

  await restoreFromHash();
  if (ui.animate.checked) setAnimation(true);
  recordReady();
  document.body.dataset.ready = "true";
}

main().catch((e) => showError(e, "Unexpected failure"));
