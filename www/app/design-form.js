// @ts-check
// The design what-if form: the core applies the edit (`apply_design`, Case::with_design), as it
// does the Model panel's choices; the edited case loads through the `loadCase` that www/main.js
// passes to `wireDesignForm` (case.js sits above this module).
import { $, PRESETS, numberIn, pf, state, ui } from "./state.js";
import { recordDesignApplied, recordDesignError } from "./probe.js";
import { callHere, failed } from "./workers.js";

/** The form's number inputs: id → [key of the core's DesignEdit, what the field is called].
 * @type {Record<string, [string, string]>} */
const DESIGN_FIELDS = {
  "d-chord": ["chord_scale", "Chord scale"], "d-thick": ["thickness_scale", "Thickness scale"], "d-sweep": ["sweep_scale", "Sweep scale on tan Λ"],
  "d-blades": ["blades", "Blades B"], "d-j": ["advance_ratio", "Advance ratio J"], "d-pitch": ["pitch_075_deg", "Blade pitch β0.75"],
  "d-mach-min": ["mach_min", "Flight Mach, start of the line"], "d-mach-max": ["mach_max", "Flight Mach, top of the line"],
};
const CUSTOM = "custom";
/** A material of the core's list (`material_list`): its lamina constants and where they come from.
 * @typedef {{key: string, name: string, source: string, constants: Record<string, number>}} Material */
/** @type {Material[]} */
let materials = [];
/** case.js `loadCase`, set by `wireDesignForm`. @type {(base: string) => Promise<boolean>} */
let loadCase = async () => false;
/** case.js `loadUnnamedCase` (a what-if is no preset), set by `wireDesignForm`. @type {(source: string) => Promise<boolean>} */
let loadUnnamedCase = async () => false;
const shortNum = (/** @type {number} */ v) => String(Number(Number(v).toPrecision(6)));

export function fillMaterialList() {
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

/** @param {Record<string, number>} c the lamina constants */
function setCustomConstants(c) {
  for (const el of ui.dCustom.querySelectorAll("input")) el.value = shortNum(c[String(el.dataset.key)] / Number(el.dataset.scale || 1));
}

/** Show the loaded case's values and the ranges the core accepts (CaseInfo.design).
 * @param {import("./state.js").CaseInfo} info */
export function setDesignForm(info) {
  const d = info.design;
  ui.designError.hidden = true;
  for (const id of Object.keys(DESIGN_FIELDS)) $(id).removeAttribute("aria-invalid");
  if (!state.designBase) for (const el of [ui.dChord, ui.dThick, ui.dSweep]) el.value = "1";
  ui.dBlades.value = String(d.blades);
  ui.dBlades.disabled = !d.propeller; // a fixed wing is one blade
  for (const [el, v] of [[ui.dJ, d.advance_ratio], [ui.dPitch, d.pitch_075_deg], [ui.dMachMin, d.mach_min], [ui.dMachMax, d.mach_max]]) {
    el.disabled = !d.propeller;
    // every digit (String round-trips): an untouched field gives the case its own value back, so an
    // edit of the material alone keeps the solved aerodynamics
    el.value = v == null ? "" : String(v);
  }
  ui.dThick.disabled = d.thickness_scale_max == null;
  ui.dThick.max = d.thickness_scale_max == null ? "" : String(Math.floor(d.thickness_scale_max * 100) / 100);
  $("d-thick-range").textContent = d.thickness_scale_max == null ? "no station built of the material" : `0.2 … ${(Math.floor(d.thickness_scale_max * 100) / 100).toFixed(2)} (t/c ≤ 0.5)`;
  ui.dSweep.max = d.sweep_scale_max == null ? "" : String(Math.floor(d.sweep_scale_max * 100) / 100);
  $("d-sweep-range").textContent = d.sweep_scale_max == null ? "≥ 0 (no swept station)" : `0 … < ${(Math.floor(d.sweep_scale_max * 100) / 100).toFixed(2)} (|Λ| < 80°)`;
  const top = d.mach_max_limit;
  if (top != null) ui.dMachMax.max = "0.999";
  $("d-mach-max-range").textContent = top == null ? "does not apply (fixed wing)"
    : `≥ the start, < 1 (solved whole up to ${top.toFixed(3)}: M₀cos Λ < 1 at every station)`;
  ui.dMaterial.disabled = !d.material;
  if (d.material) {
    ui.dMaterial.value = d.material_key ?? CUSTOM;
    setCustomConstants(d.material);
  }
  showMaterial();
}

/** The form as the core's DesignEdit, or an error naming the field.
 * @returns {{edit: Record<string, unknown>, error?: undefined} | {error: {id: string, text: string}, edit?: undefined}} */
function designEdit() {
  /** @type {Record<string, unknown>} */
  const edit = {};
  for (const [id, [key, name]] of Object.entries(DESIGN_FIELDS)) {
    const el = /** @type {HTMLInputElement} */ ($(id));
    if (el.disabled) continue;
    const v = numberIn(el);
    if (!Number.isFinite(v)) return { error: { id, text: `${name}: enter a number (got “${el.value}”)` } };
    if (key === "blades" && !(Number.isInteger(v) && v >= 1)) return { error: { id, text: `${name}: must be a whole number ≥ 1 (got ${el.value})` } };
    edit[key] = v;
  }
  if (!ui.dMaterial.disabled) {
    const m = materials.find((x) => x.key === ui.dMaterial.value);
    if (m) edit.material = { ...m.constants };
    else {
      /** @type {Record<string, number>} */
      const c = {};
      for (const el of ui.dCustom.querySelectorAll("input")) {
        const v = numberIn(el) * Number(el.dataset.scale || 1);
        if (!Number.isFinite(v)) return { error: { id: el.id, text: `Material ${el.dataset.key}: enter a number (got “${el.value}”)` } };
        c[String(el.dataset.key)] = v;
      }
      edit.material = c;
    }
  }
  return { edit };
}

/** The form input a core error's key belongs to (`operating.mach_max` → the top-of-line Mach field).
 * @param {string} field @returns {string | null} */
function designFieldOf(field) {
  const m = field.match(/^blade\.material\.(\w+)$/);
  if (m) return ui.dCustom.querySelector(`input[data-key="${m[1]}"]`)?.id ?? "d-material";
  if (/^blade\.material/.test(field)) return "d-material";
  if (/thickness_(scale|ratio)$/.test(field)) return "d-thick";
  if (/sweep_(scale|deg)$/.test(field)) return "d-sweep";
  for (const [id, [key]] of Object.entries(DESIGN_FIELDS)) if (field === key || field.endsWith("." + key)) return id;
  return null;
}

/** @param {string | null} id the field at fault, if known @param {string} text */
function designError(id, text) {
  for (const x of Object.keys(DESIGN_FIELDS)) $(x).removeAttribute("aria-invalid");
  for (const el of ui.dCustom.querySelectorAll("input")) el.removeAttribute("aria-invalid");
  ui.designError.textContent = text;
  ui.designError.hidden = false;
  ui.design.open = true;
  recordDesignError(text);
  const el = id && $(id);
  if (el) {
    if (el.closest("#d-custom") && ui.dMaterial.value !== CUSTOM) { ui.dMaterial.value = CUSTOM; showMaterial(); }
    el.setAttribute("aria-invalid", "true");
    ui.designError.dataset.input = id;
    el.focus();
  } else delete ui.designError.dataset.input;
}

/** Apply the what-if: the core edits the case (apply_design); then it loads as after “Use this case”.
 * @param {Event} [e] */
async function onDesignApply(e) {
  e?.preventDefault();
  if (!state.info) return;
  const { edit, error } = designEdit();
  if (error) { designError(error.id, error.text); return; }
  const base = state.designBase ?? state.base;
  const r = await callHere("apply_design", [base, edit]);
  if (failed(r)) {
    const m = r.error.match(/invalid input `([^`]+)`: ([\s\S]*)/);
    const id = m ? designFieldOf(m[1]) : null;
    const name = id && DESIGN_FIELDS[id] ? DESIGN_FIELDS[id][1] : id ? $(id).closest("label")?.textContent.trim().split(/\s{2,}|\n/)[0] : null;
    designError(id, m ? `${name ? name + " (" + m[1] + ")" : m[1]}: ${m[2]}` : r.error);
    return;
  }
  state.designBase = base;
  recordDesignError(null);
  const edited = /** @type {string} */ (r.result); // the case JSON of the what-if
  ui.caseJson.value = edited;
  if (await loadUnnamedCase(edited)) recordDesignApplied();
}

/** While an error is shown, an edit of the field at fault checks the form again (its own checks,
 *  then the core's, which edit no case): the error goes once the form is valid, and follows the
 *  field that is now at fault otherwise.
 * @param {Event} e */
async function onDesignInput(e) {
  const target = /** @type {HTMLElement | null} */ (e.target);
  if (ui.designError.hidden || !target?.id || target.id !== ui.designError.dataset.input) return;
  const { edit, error } = designEdit();
  if (error) { if (error.id !== target.id) designError(error.id, error.text); return; }
  const r = await callHere("apply_design", [state.designBase ?? state.base, edit]);
  if (!failed(r)) {
    ui.designError.hidden = true;
    target.removeAttribute("aria-invalid");
    delete ui.designError.dataset.input;
    recordDesignError(null);
  }
}

/** Back to the case the factors apply to. */
async function onDesignReset() {
  const base = state.designBase;
  // No what-if applied (one refused, say): the fields go back to the case shown, the error goes.
  if (base == null) { if (state.info) setDesignForm(state.info); return; }
  state.designBase = null;
  if (await loadCase(base)) ui.preset.value = PRESETS.includes(base) ? base : "";
}

/**
 * The form's controls: the material choice, Apply and Back.
 * @param {(base: string) => Promise<boolean>} load  case.js `loadCase` (passed in by www/main.js)
 * @param {(source: string) => Promise<boolean>} loadUnnamed  case.js `loadUnnamedCase`
 */
export function wireDesignForm(load, loadUnnamed) {
  loadCase = load;
  loadUnnamedCase = loadUnnamed;
  ui.designForm.addEventListener("submit", onDesignApply);
  ui.designForm.addEventListener("input", onDesignInput);
  ui.dMaterial.addEventListener("change", () => {
    const m = materials.find((x) => x.key === ui.dMaterial.value);
    if (m) setCustomConstants(m.constants); // custom starts from the last choice
    showMaterial();
  });
  ui.dReset.addEventListener("click", onDesignReset);
}
