// @ts-check
// Loading a case (a preset name or case JSON text): the core reads it (`case_info`), then every
// panel is reset and recomputed.
import { $, PRESETS, message, pf, state, ui } from "./state.js";
import { recordBusy, recordCaseShown } from "./probe.js";
import { busy, caseLabel, clearError, niceCeil, setPanelsWaiting } from "./page.js";
import { call, callHere, failed } from "./workers.js";
import { drawsSettled, scheduleDraw } from "./draw-queue.js";
import { computeCampbell, computeSweep, drawCampbell, drawFiber } from "./frequencies.js";
import { setStale, showCaseError } from "./case-errors.js";
import { onFiberChange, onRpmChange, setFiberLabel } from "./controls.js";
import { encodeCase, showLinkNote, updateHash } from "./url-state.js";
import { setModelPanel, showModelError } from "./model-panel.js";
import { setDesignForm } from "./design-form.js";
import { showRpmBox, units, updateCaptions } from "./units.js";
import { firstFlutterResult, flutterLoad } from "./flutter.js";
import { computeShapes } from "./shapes.js";
import { computeTeaching, teachingCase } from "./teaching.js";

/** The newest case asked for, and the newest accepted: a refused case leaves the load of the case
 * shown (perhaps still computing its panels) to go on. */
let requestToken = 0;
let loadToken = 0;

/** Load the case `base` (a preset name or case JSON) with the Model panel's choices; false if it is refused.
 * @param {string} base @returns {Promise<boolean>} */
export async function loadCase(base) {
  const request = ++requestToken;
  busy("case", "reading the case…");
  // The Model panel's choices are applied by the core (Case::with_model), never here.
  let source = base;
  if (state.model) {
    const m = await callHere("apply_model", [base, state.model]);
    if (m.error) {
      busy("case", null);
      if (request === requestToken) { showModelError(message(m.error)); if (state.info) setStale(true); }
      return false;
    }
    source = /** @type {string} */ (m.result); // the case JSON with the choices applied
  }
  const r = await callHere("case_info", [source]);
  busy("case", null);
  if (!r) return false;
  if (failed(r)) { if (request === requestToken) showCaseError(r.error); return false; }
  const info = /** @type {import("./state.js").CaseInfo} */ (r.result);
  if (request !== requestToken) return false;
  const token = ++loadToken;
  setPanelsWaiting(false); // set again below, once the flutter workers have the case
  showModelError(null);
  clearError();
  setStale(false);
  state.base = base;
  state.source = source;
  state.info = info;
  setModelPanel(info);
  setDesignForm(info);
  // A line leaving the subsonic theory: said at once (the core's words, naming operating.mach_max).
  const cut = $("line-cut");
  cut.hidden = !info.line_cut;
  cut.textContent = info.line_cut ? `Line cut at its last subsonic point: ${info.line_cut}` : "";
  // An edited case goes into the link, compressed (the URL is written once it is ready).
  state.caseLink = null;
  showLinkNote(state.restore?.notes?.length ? `The link was read as far as it could be: ${state.restore.notes.join("; ")}.` : null);
  if (!PRESETS.includes(base)) {
    encodeCase(base).then((l) => { if (token === loadToken) { state.caseLink = l; updateHash(); } },
      (e) => { if (token === loadToken) showLinkNote(`The link cannot hold this case (${message(e)}): download the case file to share it.`); });
  }
  state.sweep = state.campbell = state.modes = state.shapes = null;
  recordBusy(true);

  ui.description.innerHTML = "";
  if (info.stand_in) {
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

  callHere("case_json", [source]).then((j) => { if (token === loadToken) ui.caseJson.value = j.error ? source : /** @type {string} */ (j.result); });
  flutterLoad(source, info);     // the flutter workers set up the line and solve meanwhile
  // The flutter plots at the top first: the other panels are computed once its first solution is
  // shown, and say so meanwhile (not the last case's plots and texts).
  setPanelsWaiting(true);
  ui.status.textContent = `Case ${caseLabel()} · the natural frequencies and the cascade panel follow the flutter solution…`;
  ui.shapesNote.textContent = "";
  $("section-readout").textContent = "";
  await firstFlutterResult();
  if (token !== loadToken) return false;
  setPanelsWaiting(false);
  ui.status.textContent = `Case ${caseLabel()} · computing…`;
  const strips = info.rotating && info.aerodynamics ? await call("section_radii", [source]) : null;
  if (token !== loadToken) return false;
  teachingCase(info, /** @type {number[] | undefined} */ (strips?.result));
  busy("load", "natural frequencies…");
  const [okSweep, okCampbell] = await Promise.all([computeSweep(), computeCampbell()]);
  busy("load", null);
  if (token !== loadToken) return false; // another case was chosen meanwhile
  if (okSweep) scheduleDraw("fiber", drawFiber);
  if (okCampbell) scheduleDraw("campbell", drawCampbell);
  computeShapes();
  computeTeaching();
  await drawsSettled();
  recordCaseShown(PRESETS.includes(base) ? base : "custom", state.fiber);
  state.restore = null;
  // A fibre move or a rotor speed typed during the load was not acted on (the load computes at
  // `state.fiber` and `state.rpm`): now it is (the box shows whole rpm or tenths of rad/s).
  if (info.has_material && Number(ui.fiber.value) !== state.fiber) onFiberChange();
  if (info.has_material && info.rotating && Math.abs(pf.rotor_to_rpm(Number(ui.rpm.value), units) - state.rpm) > 1) onRpmChange();
  updateHash();
  return true;
}

/**
 * Load a case that is no preset (a what-if, or the editor's JSON): the case selector leaves the
 * preset at once, not when the load ends about a second later, and goes back to it if the case
 * does not load (unless another choice came meanwhile).
 * @param {string} source @returns {Promise<boolean>}
 */
export async function loadUnnamedCase(source) {
  const shown = ui.preset.value;
  ui.preset.value = "";
  const loaded = await loadCase(source);
  if (!loaded && ui.preset.value === "") ui.preset.value = shown;
  return loaded;
}
