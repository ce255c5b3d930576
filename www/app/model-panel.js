// @ts-check
// The Model panel: the aerodynamic pitch, the air, the structural damping and the tip loss
// (docs/method/strip-theory.md, atmosphere.md, flutter.md §4).
// The core applies the choices (`apply_model`, Case::with_model). A change reloads the case through
// the `loadCase` that www/main.js passes to `wireModelPanel` (case.js sits above this module).
import { $, numberIn, state, ui } from "./state.js";

/** @typedef {import("./url-codec.js").ModelSetting} ModelSetting */
/** @typedef {import("./url-codec.js").Air} Air */

const MODEL_CONTROLS = () => [ui.mPitch, ui.mAir, ui.mRho, ui.mA, ui.mAltitude, ui.mP0, ui.mT0, ui.mZeta, ui.mTipLoss];

/** The panel's choices as the core's ModelSetting. @returns {ModelSetting} */
function panelModel() {
  const kind = ui.mAir.value;
  /** @type {Air} */
  const air = kind === "altitude" ? { kind, altitude_m: Number(ui.mAltitude.value) }
    : kind === "wind_tunnel" ? { kind, total_pressure_pa: Number(ui.mP0.value), total_temperature_k: Number(ui.mT0.value) }
    : { kind: "fixed", air_density: Number(ui.mRho.value), speed_of_sound: Number(ui.mA.value) };
  return { aero_pitch: ui.mPitch.value, air, structural_damping: Number(ui.mZeta.value) / 100, tip_loss: ui.mTipLoss.checked };
}

function showDampingG() {
  const z = Number(ui.mZeta.value) / 100;
  ui.mZetaG.textContent = Number.isFinite(z) ? `g = ${(2 * z).toFixed(3)}` : "";
}

function showModelFields() {
  ui.mFixed.hidden = ui.mAir.value !== "fixed";
  ui.mAlt.hidden = ui.mAir.value !== "altitude";
  ui.mTunnel.hidden = ui.mAir.value !== "wind_tunnel";
}

/** Show the loaded case's own choices; choices the user made in the panel stay as they are typed.
 * @param {import("./state.js").CaseInfo} info */
export function setModelPanel(info) {
  // A fixed wing flies in fixed air: only ρ and a apply.
  for (const o of ui.mAir.options) o.disabled = !info.rotating && o.value !== "fixed";
  // A case without aerodynamics (uniform-beam) has no pitch model or air to choose.
  for (const el of MODEL_CONTROLS()) el.disabled = !info.aerodynamics;
  if (!state.model) showModel(info.model);
}

/** Put a ModelSetting into the panel's controls. @param {ModelSetting} m */
export function showModel(m) {
  const a = m.air;
  ui.mPitch.value = m.aero_pitch;
  if (m.structural_damping != null) ui.mZeta.value = String(Math.round(m.structural_damping * 1e4) / 100);
  if (m.tip_loss != null) ui.mTipLoss.checked = m.tip_loss;
  showDampingG();
  if (!a) return; // the case's own air
  ui.mAir.value = a.kind;
  if (a.kind === "fixed") { ui.mRho.value = String(a.air_density); ui.mA.value = String(a.speed_of_sound); }
  if (a.kind === "altitude") ui.mAltitude.value = String(a.altitude_m);
  if (a.kind === "wind_tunnel") { ui.mP0.value = String(a.total_pressure_pa); ui.mT0.value = String(a.total_temperature_k); }
  showModelFields();
}

/** The panel's field of each key the core names (`Case::with_model`, `Case::validate`).
 * @type {Record<string, string>} */
const MODEL_FIELDS = {
  "operating.air_density": "m-rho", "operating.speed_of_sound": "m-a", "operating.altitude_m": "m-altitude",
  "operating.wind_tunnel.total_pressure_pa": "m-p0", "operating.wind_tunnel.total_temperature_k": "m-t0",
  "analysis.structural_damping": "m-zeta",
};

/**
 * A choice the core refused, said in the panel beside its field (the field marked), not in the
 * case editor: the case file holds the case's own value, not the one typed. The case shown stays.
 * @param {string|null} text  the core's message (naming its key), or null to clear
 * @param {HTMLElement|null} field  the field, when the page found the fault itself
 */
export function showModelError(text, field = null) {
  for (const id of Object.values(MODEL_FIELDS)) $(id).removeAttribute("aria-invalid");
  ui.modelError.hidden = text == null;
  ui.modelError.textContent = text ?? "";
  if (text == null) return;
  const m = text.match(/invalid input `([^`]+)`: ([\s\S]*)/);
  const el = field ?? (m && MODEL_FIELDS[m[1]] && document.getElementById(MODEL_FIELDS[m[1]]));
  if (!el) return;
  el.setAttribute("aria-invalid", "true");
  const label = /** @type {HTMLLabelElement} */ (el.closest("label")).textContent.trim(); // every field of the panel is in its label
  ui.modelError.textContent = m ? `${label} (${m[1]}): ${m[2]}` : `${label}: ${text}`;
}

/**
 * The panel's controls: a change of the pitch model or the air reloads the case with the new choices.
 * @param {(base: string) => Promise<boolean>} loadCase  case.js `loadCase` (passed in by www/main.js)
 */
export function wireModelPanel(loadCase) {
  const onModelChange = () => {
    showModelFields();
    showDampingG();
    const fields = [...({ fixed: [ui.mRho, ui.mA], altitude: [ui.mAltitude], wind_tunnel: [ui.mP0, ui.mT0] }[ui.mAir.value] ?? []), ui.mZeta];
    const empty = fields.find((el) => Number.isNaN(numberIn(el)));
    if (empty) { showModelError("enter a number", empty); return; }
    state.model = panelModel();
    loadCase(state.base);
  };
  for (const el of MODEL_CONTROLS()) el.addEventListener("change", onModelChange);
}
