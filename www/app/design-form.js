// @ts-check
// The design what-if form: the core applies the edit (`apply_design`, Case::with_design), as it
// does the Model panel's choices; the edited case loads through the `loadCase` that www/main.js
// passes to `wireDesignForm` (case.js sits above this module).
import { $, PRESETS, numberIn, pf, state, ui } from "./state.js";
import { recordDesignApplied, recordDesignError } from "./probe.js";
import { callHere, failed } from "./workers.js";

/** @param {string} id */ const $input = (id) => /** @type {HTMLInputElement} */ ($(id));
/** @param {string} id */ const $select = (id) => /** @type {HTMLSelectElement} */ ($(id));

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

// ---- the layup editor: one fibre angle, or the plies of `blade.laminate` ----

/** A laminate as the case file gives it (docs/method/laminates.md §1), equal plies.
 * @typedef {{angle_deg: number, material?: string | Record<string, number>, fraction?: number}} PlySpec
 * @typedef {{plies: PlySpec[], repeat?: number, symmetry?: string, rotate?: string | number[]}} LaminateSpec */

/** The material choice of a ply that keeps its own constants from the case file. */
const OWN = "own";
/** The templates of the layup editor at angle θ [deg]: the listed plies and the stack. */
/** @type {Record<string, (t: number) => {angles: number[], symmetry: string, repeat: number}>} */
const TEMPLATES = {
  theta: (t) => ({ angles: [t], symmetry: "none", repeat: 4 }),
  theta0s: (t) => ({ angles: [t, 0], symmetry: "symmetric", repeat: 1 }),
  pm0s: (t) => ({ angles: [t, -t, 0], symmetry: "symmetric", repeat: 1 }),
  pms: (t) => ({ angles: [t, -t], symmetry: "symmetric", repeat: 1 }),
  quasi: (t) => ({ angles: [0, t, -t, 90], symmetry: "symmetric", repeat: 1 }),
};

/** One row of the ply table; a ply's own constants and thickness share from the case file are kept.
 * @param {number} angle @param {PlySpec["material"]} material a key of the list, the ply's constants, or none for the blade's
 * @param {boolean} turned @param {number} [fraction] */
function plyRow(angle, material, turned, fraction) {
  const tr = document.createElement("tr");
  if (fraction !== undefined) tr.dataset.fraction = String(fraction);
  const cell = (/** @type {Node} */ n) => { const td = document.createElement("td"); td.append(n); tr.append(td); return td; };
  cell(document.createTextNode(""));
  const a = document.createElement("input");
  Object.assign(a, { type: "number", min: "-90", max: "90", step: "5", value: String(angle), className: "ply-angle" });
  a.setAttribute("aria-label", "ply angle θ [deg]");
  cell(a);
  const m = document.createElement("select");
  m.className = "ply-material";
  m.setAttribute("aria-label", "ply material");
  m.append(new Option("the blade's material", ""), ...materials.map((x) => new Option(x.name, x.key)));
  if (material !== undefined && typeof material !== "string") {
    tr.dataset.constants = JSON.stringify(material);
    m.append(new Option("its own constants (case file)", OWN));
  }
  m.value = material === undefined ? "" : typeof material === "string" ? material : OWN;
  cell(m);
  const t = document.createElement("input");
  Object.assign(t, { type: "checkbox", checked: turned, className: "ply-turned" });
  t.setAttribute("aria-label", "turned by the fibre sweep");
  cell(t);
  const x = document.createElement("button");
  Object.assign(x, { type: "button", textContent: "Remove" });
  x.addEventListener("click", () => { tr.remove(); numberPlies(); });
  cell(x);
  return tr;
}

function numberPlies() {
  const rows = /** @type {HTMLTableElement} */ ($("d-plies")).tBodies[0].rows;
  for (let i = 0; i < rows.length; i++) rows[i].cells[0].textContent = String(i + 1);
}

/** Fill the layup editor from a laminate (null: one fibre angle). @param {LaminateSpec | null | undefined} lam */
function setLayup(lam) {
  $select("d-construction").value = lam ? "laminate" : "unidirectional";
  const body = /** @type {HTMLTableElement} */ ($("d-plies")).tBodies[0];
  body.replaceChildren();
  if (lam) {
    const all = lam.rotate === undefined || lam.rotate === "all";
    lam.plies.forEach((p, i) => body.append(plyRow(p.angle_deg, p.material, all || (Array.isArray(lam.rotate) && lam.rotate.includes(i)), p.fraction)));
    $select("d-symmetry").value = lam.symmetry ?? "none";
    $input("d-repeat").value = String(lam.repeat ?? 1);
  }
  numberPlies();
  showLayup();
}

function showLayup() {
  $("d-laminate").hidden = $select("d-construction").value !== "laminate" || $select("d-construction").disabled;
}

/** The template chosen at θ, into the ply table. */
function fillTemplate() {
  const t = numberIn($input("d-layup-theta"));
  const { angles, symmetry, repeat } = TEMPLATES[$select("d-layup-template").value](Number.isFinite(t) ? t : 45);
  setLayup({ plies: angles.map((a) => ({ angle_deg: a })), symmetry, repeat, rotate: "all" });
}

/** The layup as the core's edit, or an error naming the field.
 * @returns {{layup: unknown} | {error: {id: string, text: string}}} */
function layupEdit() {
  if ($select("d-construction").value !== "laminate") return { layup: state.info?.design?.laminate ? "unidirectional" : undefined };
  const rows = [.../** @type {HTMLTableElement} */ ($("d-plies")).tBodies[0].rows];
  if (!rows.length) return { error: { id: "d-ply-add", text: "Layup: add at least one ply (or choose one fibre angle)" } };
  /** @type {PlySpec[]} */
  const plies = [];
  /** @type {number[]} */
  const turned = [];
  for (const [i, r] of rows.entries()) {
    const a = /** @type {HTMLInputElement} */ (r.querySelector(".ply-angle")), v = numberIn(a);
    if (!Number.isFinite(v)) { a.id ||= `d-ply-angle-${i + 1}`; return { error: { id: a.id, text: `Layup: ply ${i + 1}'s angle: enter a number (got “${a.value}”)` } }; }
    const m = /** @type {HTMLSelectElement} */ (r.querySelector(".ply-material")).value;
    /** @type {PlySpec} */
    const ply = { angle_deg: v };
    if (r.dataset.fraction !== undefined) ply.fraction = Number(r.dataset.fraction);
    if (m === OWN) ply.material = JSON.parse(r.dataset.constants ?? "{}");
    else if (m) ply.material = m;
    plies.push(ply);
    if (/** @type {HTMLInputElement} */ (r.querySelector(".ply-turned")).checked) turned.push(i);
  }
  const repeat = numberIn($input("d-repeat"));
  const rotate = turned.length === rows.length ? "all" : turned.length === 0 ? "none" : turned;
  return { layup: { laminate: { plies, repeat, symmetry: $select("d-symmetry").value, rotate } } };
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
  $select("d-construction").disabled = !d.material && !d.laminate; // section properties given directly
  setLayup(d.laminate);
  $("d-layup-notation").textContent = d.laminate ? `This case: ${d.layup_notation}.` : d.material || d.laminate ? "This case: one fibre angle." : "";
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
  if (!$select("d-construction").disabled) {
    const l = layupEdit();
    if ("error" in l) return { error: l.error };
    if (l.layup !== undefined) edit.layup = l.layup;
  }
  return { edit };
}

/** The form input a core error's key belongs to (`operating.mach_max` → the top-of-line Mach field).
 * @param {string} field @returns {string | null} */
function designFieldOf(field) {
  const m = field.match(/^blade\.material\.(\w+)$/);
  if (m) return ui.dCustom.querySelector(`input[data-key="${m[1]}"]`)?.id ?? "d-material";
  if (/^blade\.material/.test(field)) return "d-material";
  if (/^blade\.laminate/.test(field)) return "d-construction";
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
  $select("d-construction").addEventListener("change", () => {
    if ($select("d-construction").value === "laminate" && !/** @type {HTMLTableElement} */ ($("d-plies")).tBodies[0].rows.length) fillTemplate();
    showLayup();
  });
  $("d-layup-fill").addEventListener("click", fillTemplate);
  $("d-ply-add").addEventListener("click", () => {
    /** @type {HTMLTableElement} */ ($("d-plies")).tBodies[0].append(plyRow(0, "", true));
    numberPlies();
  });
}
