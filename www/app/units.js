// @ts-check
// Display units (rotor speed, frequency, damping): the core converts and writes the unit texts
// (`unit_labels`, `rotor_text`, …); the page passes `units` with every drawing call.
import { $, pf, radio, state, ui } from "./state.js";
import { recordRpmOffLine } from "./probe.js";
import { niceCeil, showError } from "./page.js";
import { offLine, rpmBoxNumber, unitsFrom } from "./display-units.js";

/** The core's unit texts (`unit_labels`).
 * (frequency, rotor, rotor_symbol, frequency_symbol, damping_symbol, engine_order, frequency_of_root, damping_caption, …)
 * @typedef {Record<string, string>} UnitLabels */
/** Captions that name units: rebuilt from the core's unit texts (`unit_labels`) whenever the units change.
 * @type {Record<string, (L: UnitLabels) => string>} */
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

export const units = { rotor: "rpm", freq: "hz", damp: "re_p" };
export function applyUnits() {
  Object.assign(units, unitsFrom(radio));
  try { unitLabels = pf.unit_labels(units); } catch (e) { showError(e, "Units"); }
  const rl = document.querySelector("input[name=x-axis][value=rpm]")?.parentElement;
  if (rl?.lastChild && unitLabels) rl.lastChild.textContent = " " + unitLabels.rotor_symbol;
  updateCaptions();
  showRpmBox();
}
/** The core's unit texts of the units in force (`unit_labels`). */
export let unitLabels = /** @type {UnitLabels | null} */ (null);
export function updateCaptions() {
  if (!unitLabels) return;
  for (const [id, text] of Object.entries(CAPTIONS)) { const el = $(id); if (el) el.textContent = text(unitLabels); }
}
/** The rotor-speed box in the display unit (the state keeps rpm; the core converts). */
export function showRpmBox() {
  if (!unitLabels || !state.info) return;
  const shown = pf.rotor_display(state.rpm, units), top = pf.rotor_display(state.info.rpm_max, units);
  ui.rpm.value = String(rpmBoxNumber(shown, units));
  ui.rpm.step = String(niceCeil(top / 50) || 1);
  ui.rpm.setAttribute("aria-valuetext", fmtRotor(state.rpm));
  showRpmNote();
}

/** Warn when the rotor speed of the fibre plot lies off the case's operating line (rpm_min … rpm_max). */
export function showRpmNote() {
  const note = $("rpm-note"), info = state.info;
  const off = offLine(info, state.rpm);
  recordRpmOffLine(off);
  note.hidden = !off;
  note.className = off ? "note rpm-note out" : "note rpm-note";
  note.textContent = off ? `Off the operating line: ${fmtRotor(state.rpm)} is ${off} its ${fmtRotor(off === "above" ? info.rpm_max : info.rpm_min)} ` +
    `(the line runs ${fmtRotor(info.rpm_min).replace(/ (rpm|rad\/s)$/, "")} … ${fmtRotor(info.rpm_max)}); the fibre plot and the mode shapes are at a speed the propeller does not fly.` : "";
}
export const fmtRotor = (/** @type {number} */ rpm) => pf.rotor_text(rpm, units);
export const fmtFreq = (/** @type {number} */ hz) => pf.frequency_text(hz, units);
