// The view in the URL hash (preset or compressed edited case, sliders, units, teaching panel, …),
// written at most every 150 ms and read back on load and on `hashchange`.
import { PRESETS, message, radio, state, ui } from "./state.js";
import { applyPresentation, showError } from "./page.js";
import { applyUnits } from "./units.js";
import { phaseIndex, xAxis } from "./flutter-state.js";
import { recordHashPending } from "./probe.js";

const setRadio = (name, v) => { const r = document.querySelector(`input[name=${name}][value="${CSS.escape(v)}"]`); if (r && !r.disabled) r.checked = true; };

// Written at most every 150 ms (browsers throttle history.replaceState when a slider calls it at 60 Hz).
let hashTimer = 0;
export function updateHash() {
  recordHashPending(true);
  if (!hashTimer) hashTimer = setTimeout(() => { hashTimer = 0; recordHashPending(false); writeHash(); }, 150);
}

function writeHash() {
  if (!state.info || state.restore) return;
  const p = new URLSearchParams();
  if (PRESETS.includes(state.base)) p.set("preset", state.base);
  else if (!state.caseLink) return; // an edited case: wait for its compressed text
  if (state.model) {
    const a = state.model.air;
    p.set("pitch", state.model.aero_pitch);
    if (a) p.set("air", a.kind);
    if (!a) { /* the case's own air */ } else if (a.kind === "fixed") { p.set("rho", String(a.air_density)); p.set("a", String(a.speed_of_sound)); }
    if (a.kind === "altitude") p.set("alt", String(a.altitude_m));
    if (a.kind === "wind_tunnel") { p.set("p0", String(a.total_pressure_pa)); p.set("t0", String(a.total_temperature_k)); }
    if (state.model.structural_damping != null) p.set("zeta", String(state.model.structural_damping));
    if (state.model.tip_loss === false) p.set("tiploss", "0");
  }
  if (state.info?.has_material) p.set("fiber", String(state.fiber));
  if (state.info?.has_material && state.info.rotating) p.set("rpm", String(Number(state.rpm.toFixed(1))));
  p.set("phase", phaseIndex() < 0 ? "least" : String(phaseIndex()));
  p.set("speed", ui.speed.value);
  if (ui.allSigmaMode.value && ui.allSigmaMode.dataset.chosen === "1") p.set("mode", ui.allSigmaMode.value); // not the onset's, which follows the case
  p.set("x", xAxis());
  p.set("rotor", radio("u-rotor")); p.set("freq", radio("u-freq")); p.set("damp", radio("u-damp"));
  p.set("ldm", ui.ldMach.value); p.set("ldlog", ui.ldLog.checked ? "1" : "0");
  if (ui.secRadius.selectedIndex >= 0) p.set("sec", String(ui.secRadius.selectedIndex));
  p.set("secm", ui.secMach.value); p.set("seck", ui.secK.value); p.set("parts", ui.secParts.value);
  if (ui.animate.checked) p.set("anim", "1");
  if (ui.big.checked) p.set("big", "1");
  if (!PRESETS.includes(state.base)) p.set("case", state.caseLink); // last: the long one
  history.replaceState(null, "", "#" + p.toString());
  if (state.caseLink) {
    const n = location.href.length;
    showLinkNote(n > LINK_WARN ? `The link holds the edited case, compressed, and is ${n} characters long: ` +
      `some mail and chat tools cut links beyond about ${LINK_WARN} characters, so download the case file to share it safely.` : null);
  }
}

/** Links longer than this are flagged (some mail and chat tools cut them). */
const LINK_WARN = 8000;

export function showLinkNote(text) {
  ui.linkNote.hidden = !text;
  ui.linkNote.textContent = text || "";
}

const b64url = (bytes) => { let bin = ""; for (const b of bytes) bin += String.fromCharCode(b); return btoa(bin).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, ""); };
const unb64url = (text) => { const b = text.replace(/-/g, "+").replace(/_/g, "/"); return Uint8Array.from(atob(b + "=".repeat((4 - b.length % 4) % 4)), (c) => c.charCodeAt(0)); };

/** Case JSON text → deflate-raw (CompressionStream) → base64url, for the link's `case=`. */
export async function encodeCase(text) {
  const json = JSON.stringify(JSON.parse(text));
  const stream = new Blob([json]).stream().pipeThrough(new CompressionStream("deflate-raw"));
  return b64url(new Uint8Array(await new Response(stream).arrayBuffer()));
}

/** The inverse of `encodeCase`. */
async function decodeCase(link) {
  const stream = new Blob([unb64url(link)]).stream().pipeThrough(new DecompressionStream("deflate-raw"));
  return new Response(stream).text();
}

/** The case a link asks for: its edited case (`case=`) if any, else its preset. */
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

export function readHash() {
  const p = new URLSearchParams(location.hash.slice(1));
  const num = (k) => (p.get(k) != null && p.get(k) !== "" && Number.isFinite(Number(p.get(k))) ? Number(p.get(k)) : null);
  const preset = p.get("preset");
  const fiber = num("fiber");
  // What the link asks for that the page cannot show, said when it loads (case.js shows `notes`).
  const notes = [];
  if (preset != null && !PRESETS.includes(preset)) notes.push(`its case “${preset}” is not a preset (${PRESETS.join(", ")}): showing ${PRESETS[0]}`);
  if (p.get("fiber") != null && fiber == null) notes.push(`its fibre sweep “${p.get("fiber")}” is not a number`);
  else if (fiber != null && Math.abs(fiber) > 90) notes.push(`its fibre sweep ${fiber}° is outside −90 … 90°: shown at ${Math.sign(fiber) * 90}°`);
  return {
    notes,
    preset: PRESETS.includes(preset) ? preset : PRESETS[0],
    fiber: fiber != null ? Math.max(-90, Math.min(90, Math.round(fiber))) : null,
    phase: p.get("phase") === "least" ? "least" : num("phase"),
    speed: num("speed"),
    mode: num("mode") != null && num("mode") >= 1 ? Math.round(num("mode")) : null,
    x: ["mach", "rpm", "speed"].includes(p.get("x")) ? p.get("x") : null,
    rotor: p.get("rotor"), freq: p.get("freq"), damp: p.get("damp"),
    ldm: num("ldm"), ldlog: p.get("ldlog"), sec: num("sec"), secm: num("secm") != null ? p.get("secm") : null,
    seck: num("seck") != null ? p.get("seck") : null, parts: p.get("parts"),
    anim: p.get("anim") === "1",
    big: p.get("big") === "1",
    model: modelFromHash(p, num),
    rpm: num("rpm") != null && num("rpm") >= 0 ? num("rpm") : null,
    caseLink: p.get("case") || null,
  };
}

/** The Model panel's choices in the URL (`pitch`, `air` and its values, `zeta`, `tiploss`), or null. */
function modelFromHash(p, num) {
  const pitch = p.get("pitch"), kind = p.get("air");
  if (!pitch && !kind) return null;
  const zeta = num("zeta"), tipLoss = p.get("tiploss") === "0" ? false : null;
  const air = kind === "altitude" ? { kind, altitude_m: num("alt") ?? 10668 }
    : kind === "wind_tunnel" ? { kind, total_pressure_pa: num("p0") ?? 101325, total_temperature_k: num("t0") ?? 288.15 }
    : kind === "fixed" ? { kind, air_density: num("rho") ?? 1.225, speed_of_sound: num("a") ?? 340.3 } : null; // null: the case's own
  return { aero_pitch: pitch === "elastic_twist" ? "elastic_twist" : "section_rotation", air, structural_damping: zeta ?? null, tip_loss: tipLoss };
}

/**
 * Settings of the URL that do not depend on the case (units, abscissa, teaching panel, projector mode).
 * @returns {boolean} whether the projector mode changed: the plots are wider, so the caller sizes the
 *   canvases again and redraws what is shown (controls.js `onResize`)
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
