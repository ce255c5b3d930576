// @ts-check
// The view in the URL hash (preset or compressed edited case, sliders, units, teaching panel, …),
// written at most every 150 ms and read back on load and on `hashchange`; the encoding itself is
// url-codec.js's (no DOM).
import { PRESETS, message, radio, state, ui } from "./state.js";
import { applyPresentation, showError } from "./page.js";
import { applyUnits } from "./units.js";
import { phaseIndex, xAxis } from "./flutter-state.js";
import { recordHashPending } from "./probe.js";
import { decodeCase, parseHash, viewHash } from "./url-codec.js";

export { encodeCase } from "./url-codec.js";

/** @param {string} name @param {string} v */
const setRadio = (name, v) => { const r = /** @type {HTMLInputElement | null} */ (document.querySelector(`input[name=${name}][value="${CSS.escape(v)}"]`)); if (r && !r.disabled) r.checked = true; };

// Written at most every 150 ms (browsers throttle history.replaceState when a slider calls it at 60 Hz).
let hashTimer = 0;
export function updateHash() {
  recordHashPending(true);
  if (!hashTimer) hashTimer = setTimeout(() => { hashTimer = 0; recordHashPending(false); writeHash(); }, 150);
}

function writeHash() {
  if (!state.info || state.restore) return;
  const hash = viewHash({
    base: state.base, presets: PRESETS, caseLink: state.caseLink, model: state.model,
    hasMaterial: !!state.info.has_material, rotating: !!state.info.rotating, fiber: state.fiber, rpm: state.rpm,
    phase: phaseIndex(), speed: ui.speed.value,
    // the user's choice only, not the onset's, which follows the case
    mode: ui.allSigmaMode.value && ui.allSigmaMode.dataset.chosen === "1" ? ui.allSigmaMode.value : null,
    x: xAxis(), rotor: radio("u-rotor"), freq: radio("u-freq"), damp: radio("u-damp"),
    ldm: ui.ldMach.value, ldlog: ui.ldLog.checked, sec: ui.secRadius.selectedIndex,
    secm: ui.secMach.value, seck: ui.secK.value, parts: ui.secParts.value,
    anim: ui.animate.checked, big: ui.big.checked,
  });
  if (hash == null) return;
  history.replaceState(null, "", "#" + hash);
  if (state.caseLink) {
    const n = location.href.length;
    showLinkNote(n > LINK_WARN ? `The link holds the edited case, compressed, and is ${n} characters long: ` +
      `some mail and chat tools cut links beyond about ${LINK_WARN} characters, so download the case file to share it safely.` : null);
  }
}

/** Links longer than this are flagged (some mail and chat tools cut them). */
const LINK_WARN = 8000;

/** @param {string | null} text */
export function showLinkNote(text) {
  ui.linkNote.hidden = !text;
  ui.linkNote.textContent = text || "";
}

/** The case a link asks for: its edited case (`case=`) if any, else its preset.
 * @param {import("./url-codec.js").HashView} h @returns {Promise<string>} */
export async function sourceOfHash(h) {
  if (!h.caseLink) return h.preset;
  try {
    const text = await decodeCase(h.caseLink);
    ui.caseJson.value = text;
    return text;
  } catch (e) {
    showError(`the link's case could not be read (${message(e)}); showing the preset ${h.preset}`, "Link");
    return h.preset;
  }
}

/** What the page's link asks for (url-codec.js `parseHash`). */
export function readHash() {
  return parseHash(location.hash.slice(1), PRESETS);
}

/**
 * Settings of the URL that do not depend on the case (units, abscissa, teaching panel, projector mode).
 * @returns {boolean} whether the projector mode changed: the plots are wider, so the caller sizes the
 *   canvases again and redraws what is shown (controls.js `onResize`)
 * @param {import("./url-codec.js").HashView} h
 */
export function applyGlobalRestore(h) {
  if (h.rotor) setRadio("u-rotor", h.rotor);
  if (h.freq) setRadio("u-freq", h.freq);
  if (h.damp) setRadio("u-damp", h.damp);
  if (h.x) setRadio("x-axis", h.x);
  if (h.ldm != null) { ui.ldMach.value = String(Math.max(0, Math.min(0.9, h.ldm))); ui.ldMachValue.textContent = Number(ui.ldMach.value).toFixed(2); }
  if (h.ldlog != null) ui.ldLog.checked = h.ldlog !== "0";
  if (h.secm != null) ui.secMach.value = h.secm;
  if (h.seck != null) ui.secK.value = h.seck;
  if (h.parts && [...ui.secParts.options].some((o) => o.value === h.parts)) ui.secParts.value = h.parts;
  ui.animate.checked = h.anim;
  ui.big.checked = h.big;
  const was = state.presentation;
  applyPresentation();
  applyUnits();
  return state.presentation !== was;
}
