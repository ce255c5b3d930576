// The shared state of the page: the wasm module once loaded (`pf`), the page's constants, its
// elements (`ui`; `$` and `radio` read them) and what is loaded (`state`). Imports nothing, so every
// module can import it.

/** The wasm module www/pkg/propflutter.js once loaded (`setWasm`). */
export let pf = null;
/** The preset names of the core (`preset_names`). */
export let PRESETS = [];
/** Set the loaded wasm module (www/main.js imports it dynamically, so that a missing www/pkg says so). */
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

export const $ = (id) => document.getElementById(id);
/** The value of the checked radio button of group `name` (undefined if none). */
export const radio = (name) => document.querySelector(`input[name=${name}]:checked`)?.value;
/** The number in input `el`; NaN for an emptied box (Number("") is 0, which read “ISA at 0 m”). */
export const numberIn = (el) => (el.value.trim() === "" ? NaN : Number(el.value));
export const ui = {
  preset: $("preset"), fiber: $("fiber"), fiberValue: $("fiber-value"), fiberNote: $("fiber-note"),
  rpm: $("rpm"), description: $("description"), error: $("error"), status: $("status"),
  fiberPlot: $("fiber-plot"), campbellPlot: $("campbell-plot"),
  caseJson: $("case-json"), applyCase: $("apply-case"), caseFile: $("case-file"), download: $("download-case"),
  caseError: $("case-error"), caseEditor: $("case-editor"), linkNote: $("link-note"),
  version: $("version"), campbellCaption: $("campbell-caption"),
  busy: $("busy"), busyText: $("busy-text"),
  // flutter
  phase: $("phase"), phaseValue: $("phase-value"), speed: $("speed"), speedValue: $("speed-value"),
  flutterProgressBox: $("flutter-progress-box"), flutterProgress: $("flutter-progress"), flutterProgressText: $("flutter-progress-text"), flutterAeroState: $("flutter-aero-state"),
  flutterOnset: $("flutter-onset"), flutterError: $("flutter-error"),
  flutterWarnings: $("flutter-warnings"), flutterWarningsSummary: $("flutter-warnings-summary"), flutterWarningsList: $("flutter-warnings-list"),
  validity: $("validity"),
  modelPanel: $("model-panel"), modelError: $("model-error"), mPitch: $("m-pitch"), mAir: $("m-air"), mRho: $("m-rho"), mA: $("m-a"), mAltitude: $("m-altitude"),
  mP0: $("m-p0"), mT0: $("m-t0"), mZeta: $("m-zeta"), mZetaG: $("m-zeta-g"), mTipLoss: $("m-tip-loss"), mFixed: $("m-fixed"), mAlt: $("m-alt"), mTunnel: $("m-tunnel"),
  freqPlot: $("flutter-frequency-plot"), dampPlot: $("flutter-damping-plot"), phasePlot: $("flutter-phase-plot"),
  allSigmaPlot: $("flutter-allsigma-plot"), allSigmaMode: $("allsigma-mode"),
  // tailoring map, mode shapes
  mapPlot: $("tailoring-plot"), requiredPlot: $("required-damping-plot"), mapProgress: $("map-progress"), mapProgressText: $("map-progress-text"),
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
export const ALL_CANVASES = () => [ui.fiberPlot, ui.campbellPlot, ui.freqPlot, ui.dampPlot, ui.phasePlot, ui.allSigmaPlot, ui.mapPlot, ui.requiredPlot, ui.shapesPlot, ui.liftPlot, ui.sectionPlot];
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

export const message = (e) => (e instanceof Error ? e.message : String(e));
