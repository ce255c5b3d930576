// @ts-check
// The shared state of the page: the wasm module once loaded (`pf`), the page's constants, its
// elements (`ui`; `$` and `radio` read them) and what is loaded (`state`). Imports nothing, so every
// module can import it.

/** The wasm module's exports (wasm-bindgen's www/pkg/propflutter.d.ts; the values the core returns
 * as JSON are `any` there).
 * @typedef {typeof import("../pkg/propflutter.js")} Wasm */
/** What the core returns as JSON, named for the reader (wasm-bindgen declares them `any`).
 * @typedef {ReturnType<Wasm["case_info"]>} CaseInfo
 * @typedef {ReturnType<Wasm["fiber_sweep"]>} FiberSweep
 * @typedef {ReturnType<Wasm["campbell"]>} Campbell
 * @typedef {ReturnType<Wasm["modes_at"]>} ModesReport
 * @typedef {ReturnType<Wasm["mode_shapes"]>} ModeShapes */
/** @typedef {import("./url-codec.js").ModelSetting} ModelSetting */
/** @typedef {import("./url-codec.js").HashView} HashView */

/** The wasm module www/pkg/propflutter.js once loaded (`setWasm`): www/main.js loads it before it
 * wires any module, so the modules use it as loaded. */
export let pf = /** @type {Wasm} */ (/** @type {unknown} */ (null));
/** The preset names of the core (`preset_names`). */
export let PRESETS = /** @type {string[]} */ ([]);
/** Set the loaded wasm module (www/main.js imports it dynamically, so that a missing www/pkg says so).
 * @param {Wasm} module */
export function setWasm(module) {
  pf = module;
  PRESETS = pf.preset_names();
}

export const FIBER_FROM = -90, FIBER_TO = 90, FIBER_STEP = 2; // fibre-sweep curve [deg]
export const CAMPBELL_STEPS = 24;       // rotor-speed intervals of the Campbell diagram (slider released)
export const CAMPBELL_STEPS_DRAG = 8;   // coarser preview while the slider is being dragged
// Tailoring map columns −90 … 90° [deg] like the slider, in 10° steps: 19 fibre angles, the cost of
// the former 0 … 90° in 5° steps (one p-k solve each).
export const MAP_FIBERS = Array.from({ length: 19 }, (_, i) => -90 + 10 * i);
// Flutter workers: one per core (at most 4), each solving a share of the interblade phases.
export const FLUTTER_WORKERS = Math.max(1, Math.min(navigator.hardwareConcurrency || 2, 4));
export const MODE_COUNT = 4;

/** The element `id` of the page. Every id the modules ask for is in index.html (the browser test
 * loads every panel), so the element is there; `$input` and the others below name its kind.
 * @param {string} id @returns {HTMLElement} */
export const $ = (id) => /** @type {HTMLElement} */ (document.getElementById(id));
/** @param {string} id */ const $input = (id) => /** @type {HTMLInputElement} */ ($(id));
/** @param {string} id */ const $select = (id) => /** @type {HTMLSelectElement} */ ($(id));
/** @param {string} id */ const $canvas = (id) => /** @type {HTMLCanvasElement} */ ($(id));
/** @param {string} id */ const $textarea = (id) => /** @type {HTMLTextAreaElement} */ ($(id));
/** @param {string} id */ const $button = (id) => /** @type {HTMLButtonElement} */ ($(id));
/** @param {string} id */ const $details = (id) => /** @type {HTMLDetailsElement} */ ($(id));
/** @param {string} id */ const $progress = (id) => /** @type {HTMLProgressElement} */ ($(id));
/** @param {string} id */ const $output = (id) => /** @type {HTMLOutputElement} */ ($(id));
/** @param {string} id */ const $form = (id) => /** @type {HTMLFormElement} */ ($(id));
/** The value of the checked radio button of group `name` (undefined if none).
 * @param {string} name @returns {string | undefined} */
export const radio = (name) => /** @type {HTMLInputElement | null} */ (document.querySelector(`input[name=${name}]:checked`))?.value;
/** The number in input `el`; NaN for an emptied box (Number("") is 0, which read “ISA at 0 m”).
 * @param {HTMLInputElement} el */
export const numberIn = (el) => (el.value.trim() === "" ? NaN : Number(el.value));
export const ui = {
  preset: $select("preset"), fiber: $input("fiber"), fiberValue: $output("fiber-value"), fiberNote: $("fiber-note"),
  rpm: $input("rpm"), description: $("description"), error: $("error"), status: $("status"),
  fiberPlot: $canvas("fiber-plot"), campbellPlot: $canvas("campbell-plot"),
  caseJson: $textarea("case-json"), applyCase: $button("apply-case"), caseFile: $input("case-file"), download: $button("download-case"),
  caseError: $("case-error"), caseEditor: $details("case-editor"), linkNote: $("link-note"),
  version: $("version"), campbellCaption: $("campbell-caption"),
  busy: $("busy"), busyText: $("busy-text"),
  // flutter
  phase: $input("phase"), phaseValue: $output("phase-value"), speed: $input("speed"), speedValue: $output("speed-value"),
  flutterProgressBox: $("flutter-progress-box"), flutterProgress: $progress("flutter-progress"), flutterProgressText: $("flutter-progress-text"), flutterAeroState: $("flutter-aero-state"),
  flutterOnset: $("flutter-onset"), flutterError: $("flutter-error"),
  flutterWarnings: $details("flutter-warnings"), flutterWarningsSummary: $("flutter-warnings-summary"), flutterWarningsList: $("flutter-warnings-list"),
  validity: $("validity"),
  modelPanel: $("model-panel"), modelError: $("model-error"), mPitch: $select("m-pitch"), mAir: $select("m-air"), mRho: $input("m-rho"), mA: $input("m-a"), mAltitude: $input("m-altitude"),
  mP0: $input("m-p0"), mT0: $input("m-t0"), mZeta: $input("m-zeta"), mZetaG: $("m-zeta-g"), mTipLoss: $input("m-tip-loss"), mFixed: $("m-fixed"), mAlt: $("m-alt"), mTunnel: $("m-tunnel"),
  freqPlot: $canvas("flutter-frequency-plot"), dampPlot: $canvas("flutter-damping-plot"), phasePlot: $canvas("flutter-phase-plot"),
  allSigmaPlot: $canvas("flutter-allsigma-plot"), allSigmaMode: $select("allsigma-mode"),
  // tailoring map, mode shapes
  mapPlot: $canvas("tailoring-plot"), requiredPlot: $canvas("required-damping-plot"), mapProgress: $progress("map-progress"), mapProgressText: $("map-progress-text"),
  shapesPlot: $canvas("shapes-plot"), animate: $input("animate"), shapesNote: $("shapes-note"),
  // teaching panel
  ldMach: $input("ld-mach"), ldMachValue: $output("ld-mach-value"), ldLog: $input("ld-log"),
  secRadius: $select("sec-radius"), secMach: $input("sec-mach"), secK: $input("sec-k"), secParts: $select("sec-parts"),
  liftPlot: $canvas("lift-deficiency-plot"), sectionPlot: $canvas("section-plot"), teachingError: $("teaching-error"), teachingStatus: $("teaching-status"),
  // design what-if form
  design: $details("design"), designForm: $form("design-form"), dChord: $input("d-chord"), dThick: $input("d-thick"), dSweep: $input("d-sweep"),
  dBlades: $input("d-blades"), dJ: $input("d-j"), dPitch: $input("d-pitch"), dMachMin: $input("d-mach-min"), dMachMax: $input("d-mach-max"),
  dMaterial: $select("d-material"), dCustom: $("d-custom"), dMaterialSource: $("d-material-source"), dReset: $button("d-reset"), designError: $("design-error"),
  big: $input("big"),
  exportJson: $button("export-json"), exportCsv: $button("export-csv"), tooltip: $("tooltip"),
};
export const ALL_CANVASES = () => [ui.fiberPlot, ui.campbellPlot, ui.freqPlot, ui.dampPlot, ui.phasePlot, ui.allSigmaPlot, ui.mapPlot, ui.requiredPlot, ui.shapesPlot, ui.liftPlot, ui.sectionPlot];
/** What is loaded.
 * @type {{
 *   source: string, base: string, model: ModelSetting | null, info: CaseInfo | null, sweep: FiberSweep | null,
 *   campbell: Campbell | null, modes: ModesReport | null, shapes: ModeShapes | null,
 *   fiber: number, rpm: number, campbellRpmMax: number, campbellSteps: number, campbellWant: number,
 *   timing: {sweep: number | null, campbell: number | null, draw: number | null},
 *   restore: HashView | null, panelsWaiting: boolean, caseLink: string | null, designBase: string | null, presentation: number,
 * }} */
export const state = {
  source: "sr3", // what the workers compute: the preset name or case JSON text, with the Model panel's choices applied
  base: "sr3",   // what the user chose: preset name or case JSON text
  model: null,   // the Model panel's ModelSetting when it overrides the case's own choices
  info: null,    // CaseInfo
  sweep: null,   // FiberSweep (per case and fibre-plot rpm)
  campbell: null, modes: null, shapes: null,
  fiber: 0, rpm: 0, campbellRpmMax: 0, campbellSteps: CAMPBELL_STEPS, campbellWant: CAMPBELL_STEPS,
  timing: { sweep: null, campbell: null, draw: null },
  restore: null, // settings from the URL, applied when the case is loaded
  panelsWaiting: false, // a case load's other panels wait for its first flutter solution (case.js)
  caseLink: null, // an edited case, compressed for the link (null for a preset)
  designBase: null, // the case (preset name or JSON) the Design form's factors apply to, once a what-if is applied
  presentation: 1, // the projector mode's factor on the plots' texts, lines and margins (`set_presentation`)
};

/** The text of an error (or of anything thrown). @param {unknown} e */
export const message = (e) => (e instanceof Error ? e.message : String(e));
