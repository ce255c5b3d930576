// @ts-check
// The view in the URL hash, encoded and decoded without the page: `viewHash` writes the parameters
// of a view, `parseHash` reads a hash back (with the notes on what it cannot show), and
// `encodeCase`/`decodeCase` compress an edited case for `case=`. Imports nothing and touches no
// DOM, so that node can test it (tests/js/url-codec.test.mjs); url-state.js reads the page into a
// view and applies what is read back.

/** The air of the Model panel's choice (null in `ModelSetting.air`: the case's own).
 * @typedef {{kind: "fixed", air_density: number, speed_of_sound: number}
 *   | {kind: "altitude", altitude_m: number}
 *   | {kind: "wind_tunnel", total_pressure_pa: number, total_temperature_k: number}} Air */
/** The Model panel's choices when they override the case's own (state.js `state.model`).
 * @typedef {{aero_pitch: string, air: Air | null, structural_damping: number | null, tip_loss: boolean | null}} ModelSetting */

/** What the URL holds of the page.
 * @typedef {{
 *   base: string, presets: string[], caseLink: string | null, model: ModelSetting | null,
 *   hasMaterial: boolean, rotating: boolean, fiber: number, rpm: number,
 *   phase: number, speed: string, mode: string | null,
 *   x: string, rotor: string | undefined, freq: string | undefined, damp: string | undefined,
 *   ldm: string, ldlog: boolean, sec: number, secm: string, seck: string, parts: string,
 *   anim: boolean, big: boolean,
 * }} View
 * `phase`: the phase index (−1: least stable); `mode`: the all-σ mode the user chose (null: the
 * onset's, which follows the case); `sec`: the section's index (−1: none). */

/** The hash's parameters of `view` (without "#"), or null while an edited case waits for its
 * compressed text (`caseLink`).
 * @param {View} view @returns {string | null} */
export function viewHash(view) {
  const p = new URLSearchParams();
  const preset = view.presets.includes(view.base);
  if (preset) p.set("preset", view.base);
  else if (!view.caseLink) return null; // an edited case: wait for its compressed text
  const m = view.model;
  if (m) {
    const a = m.air;
    p.set("pitch", m.aero_pitch);
    if (a) {
      p.set("air", a.kind);
      if (a.kind === "fixed") { p.set("rho", String(a.air_density)); p.set("a", String(a.speed_of_sound)); }
      if (a.kind === "altitude") p.set("alt", String(a.altitude_m));
      if (a.kind === "wind_tunnel") { p.set("p0", String(a.total_pressure_pa)); p.set("t0", String(a.total_temperature_k)); }
    }
    if (m.structural_damping != null) p.set("zeta", String(m.structural_damping));
    if (m.tip_loss === false) p.set("tiploss", "0");
  }
  if (view.hasMaterial) p.set("fiber", String(view.fiber));
  if (view.hasMaterial && view.rotating) p.set("rpm", String(Number(view.rpm.toFixed(1))));
  p.set("phase", view.phase < 0 ? "least" : String(view.phase));
  p.set("speed", view.speed);
  if (view.mode) p.set("mode", view.mode);
  p.set("x", view.x);
  p.set("rotor", String(view.rotor)); p.set("freq", String(view.freq)); p.set("damp", String(view.damp));
  p.set("ldm", view.ldm); p.set("ldlog", view.ldlog ? "1" : "0");
  if (view.sec >= 0) p.set("sec", String(view.sec));
  p.set("secm", view.secm); p.set("seck", view.seck); p.set("parts", view.parts);
  if (view.anim) p.set("anim", "1");
  if (view.big) p.set("big", "1");
  if (!preset && view.caseLink) p.set("case", view.caseLink); // last: the long one
  return p.toString();
}

/** What a link asks for (`notes`: what the page cannot show, said when it loads).
 * @typedef {ReturnType<typeof parseHash>} HashView */

/** Read the hash `hash` (without "#") of a link; `presets`: the core's preset names (the first is
 * the default).
 * @param {string} hash @param {string[]} presets */
export function parseHash(hash, presets) {
  const p = new URLSearchParams(hash);
  /** @param {string} k */
  const num = (k) => (p.get(k) != null && p.get(k) !== "" && Number.isFinite(Number(p.get(k))) ? Number(p.get(k)) : null);
  const preset = p.get("preset");
  const fiber = num("fiber");
  /** @type {string[]} */
  const notes = [];
  if (preset != null && !presets.includes(preset)) notes.push(`its case “${preset}” is not a preset (${presets.join(", ")}): showing ${presets[0]}`);
  if (p.get("fiber") != null && fiber == null) notes.push(`its fibre sweep “${p.get("fiber")}” is not a number`);
  else if (fiber != null && Math.abs(fiber) > 90) notes.push(`its fibre sweep ${fiber}° is outside −90 … 90°: shown at ${Math.sign(fiber) * 90}°`);
  const mode = num("mode"), rpm = num("rpm"), x = p.get("x");
  return {
    notes,
    preset: preset != null && presets.includes(preset) ? preset : presets[0],
    fiber: fiber != null ? Math.max(-90, Math.min(90, Math.round(fiber))) : null,
    /** @type {"least" | number | null} */
    phase: p.get("phase") === "least" ? "least" : num("phase"),
    speed: num("speed"),
    mode: mode != null && mode >= 1 ? Math.round(mode) : null,
    x: x != null && ["mach", "rpm", "speed"].includes(x) ? x : null,
    rotor: p.get("rotor"), freq: p.get("freq"), damp: p.get("damp"),
    ldm: num("ldm"), ldlog: p.get("ldlog"), sec: num("sec"), secm: num("secm") != null ? p.get("secm") : null,
    seck: num("seck") != null ? p.get("seck") : null, parts: p.get("parts"),
    anim: p.get("anim") === "1",
    big: p.get("big") === "1",
    model: modelFromHash(p, num),
    rpm: rpm != null && rpm >= 0 ? rpm : null,
    caseLink: p.get("case") || null,
  };
}

/** The Model panel's choices in the URL (`pitch`, `air` and its values, `zeta`, `tiploss`), or null.
 * @param {URLSearchParams} p @param {(k: string) => number | null} num @returns {ModelSetting | null} */
function modelFromHash(p, num) {
  const pitch = p.get("pitch"), kind = p.get("air");
  if (!pitch && !kind) return null;
  const zeta = num("zeta"), tipLoss = p.get("tiploss") === "0" ? false : null;
  /** @type {Air | null} */
  const air = kind === "altitude" ? { kind, altitude_m: num("alt") ?? 10668 }
    : kind === "wind_tunnel" ? { kind, total_pressure_pa: num("p0") ?? 101325, total_temperature_k: num("t0") ?? 288.15 }
    : kind === "fixed" ? { kind, air_density: num("rho") ?? 1.225, speed_of_sound: num("a") ?? 340.3 } : null; // null: the case's own
  return { aero_pitch: pitch === "elastic_twist" ? "elastic_twist" : "section_rotation", air, structural_damping: zeta ?? null, tip_loss: tipLoss };
}

/** @param {Uint8Array} bytes */
export const b64url = (bytes) => { let bin = ""; for (const b of bytes) bin += String.fromCharCode(b); return btoa(bin).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, ""); };
/** @param {string} text */
export const unb64url = (text) => { const b = text.replace(/-/g, "+").replace(/_/g, "/"); return Uint8Array.from(atob(b + "=".repeat((4 - b.length % 4) % 4)), (c) => c.charCodeAt(0)); };

/** Case JSON text → deflate-raw (CompressionStream) → base64url, for the link's `case=`.
 * @param {string} text */
export async function encodeCase(text) {
  const json = JSON.stringify(JSON.parse(text));
  const stream = new Blob([json]).stream().pipeThrough(new CompressionStream("deflate-raw"));
  return b64url(new Uint8Array(await new Response(stream).arrayBuffer()));
}

/** The inverse of `encodeCase`. @param {string} link */
export async function decodeCase(link) {
  const stream = new Blob([unb64url(link)]).stream().pipeThrough(new DecompressionStream("deflate-raw"));
  return new Response(stream).text();
}
