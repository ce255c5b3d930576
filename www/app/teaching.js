// @ts-check
// The teaching panel: the lift-deficiency function C′(k) and one section's cascade coefficients
// against interblade phase.
import { $, message, numberIn, pf, state, ui } from "./state.js";
import { recordTeachingDraw, recordTeachingError, recordTeachingSolve } from "./probe.js";
import { panelsWaiting } from "./page.js";
import { chan, failed } from "./workers.js";
import { plotted, scheduleDraw } from "./draw-queue.js";
import { updateHash } from "./url-state.js";

const LD_K_MIN = 0.01, LD_K_MAX = 2, LD_POINTS = 60, SECTION_POINTS = 145; // σ every 2.5°
/** Typing in the section's Mach or k recomputes after this pause [ms]. */
const SECTION_DEBOUNCE_MS = 300;
let sectionTyping = 0;
/** The core's C′(k) curves (`lift_deficiency`) and section coefficients against σ (`section_vs_phase`).
 * @typedef {{mach: number[], k: number[], c_prime: number[][][]}} LiftDeficiency
 * @typedef {{radius: number, reduced_frequency: number, sigma_deg: number[], l_h: number[][], l_delta: number[][], m_h: number[][], m_delta: number[][], effective_mach: number, stagger_deg: number, spacing: number}} SectionVsPhase */
/** The panel's last results and the worker's times [ms].
 * @type {{lift: LiftDeficiency | null, liftMach: number | null, section: SectionVsPhase | null, liftMs: number | null, sectionMs: number | null}} */
export const teaching = { lift: null, liftMach: null, section: null, liftMs: null, sectionMs: null };

/** @param {string} text */
function teachingError(text) {
  ui.teachingError.textContent = text;
  ui.teachingError.hidden = false;
  recordTeachingError(text);
  console.warn("teaching panel:", text);
}

function teachingStatus() {
  const ms = (/** @type {number | null} */ x) => (x == null ? "–" : `${x.toFixed(0)} ms`);
  ui.teachingStatus.textContent = `C′(k) (${LD_POINTS} k values): ${ms(teaching.liftMs)} · section against σ (${SECTION_POINTS} phases): ${ms(teaching.sectionMs)} (in the worker)`;
}

/**
 * New case: the section selector lists the radii of the aerodynamic strips the section plot uses
 * (`section_radii`, so that the selector and the plot title name the same radius; the blade's
 * stations for a case without a cascade); default: the one nearest 0.75 R.
 * @param {import("./state.js").CaseInfo} info @param {number[] | null | undefined} stripRadii
 */
export function teachingCase(info, stripRadii) {
  ui.secRadius.replaceChildren();
  /** @type {number[]} */
  const radii = stripRadii?.length ? stripRadii : info.station_radii_m;
  const tip = info.tip_radius_m;
  let best = 0;
  radii.forEach((r, i) => {
    ui.secRadius.add(new Option(`r = ${r.toFixed(3)} m (r/R ${(r / tip).toFixed(2)})`, String(r)));
    if (Math.abs(r - 0.75 * tip) < Math.abs(radii[best] - 0.75 * tip)) best = i;
  });
  const want = state.restore?.sec;
  ui.secRadius.selectedIndex = want != null && want >= 0 && want < radii.length ? want : best;
  const last = info.line[info.line.length - 1];
  if (last && state.restore?.secm == null) ui.secMach.value = last.mach.toFixed(2);
  for (const el of [ui.secRadius, ui.secMach, ui.secK, ui.secParts]) el.disabled = !(info.rotating && info.aerodynamics);
}

export function computeTeaching() {
  ui.teachingError.hidden = true;
  recordTeachingError(null);
  computeLift();
  computeSection();
}

async function computeLift() {
  const m = Number(ui.ldMach.value);
  const machs = m > 0 ? [0, m] : [0];
  const r = await chan.lift("lift_deficiency", [new Float64Array(machs), LD_K_MIN, LD_K_MAX, LD_POINTS]);
  if (!r) return;
  if (failed(r)) { teaching.lift = null; teachingError(`C′(k): ${r.error}`); return; }
  teaching.lift = /** @type {LiftDeficiency} */ (r.result);
  teaching.liftMach = m;
  teaching.liftMs = r.ms;
  recordTeachingSolve("lift", r.ms);
  teachingStatus();
  scheduleDraw("lift", drawLift);
}

async function computeSection() {
  if (!state.info?.rotating || !state.info.aerodynamics) { teaching.section = null; $("section-readout").textContent = ""; scheduleDraw("section", drawSection); return; }
  const mach = numberIn(ui.secMach), k = numberIn(ui.secK), radius = Number(ui.secRadius.value);
  const empty = [[mach, "flight Mach"], [k, "k"]].find(([v]) => Number.isNaN(v));
  if (empty) { teaching.section = null; teachingError(`Section coefficients: ${empty[1]}: enter a number`); return; }
  const r = await chan.section("section_vs_phase", [state.source, mach, radius, k, SECTION_POINTS]);
  if (!r) return;
  const opt = ui.secRadius.selectedOptions[0];
  const station = `section ${ui.secRadius.selectedIndex + 1} of ${ui.secRadius.options.length}, ${opt?.textContent ?? `r = ${radius} m`}`;
  if (failed(r)) {
    teaching.section = null;
    teachingError(`Section coefficients at ${station}, flight Mach ${ui.secMach.value}, k ${ui.secK.value}: ${r.error}`);
    $("section-readout").textContent = "";
  } else {
    teaching.section = /** @type {SectionVsPhase} */ (r.result);
    teaching.sectionMs = r.ms;
    recordTeachingSolve("section", r.ms);
    ui.teachingError.hidden = true;
    recordTeachingError(null);
    const d = /** @type {SectionVsPhase} */ (r.result);
    $("section-readout").textContent = `At ${station} and flight Mach ${Number(ui.secMach.value).toFixed(2)}: M_eff = ${d.effective_mach.toFixed(3)}, ` +
      `stagger ξ = ${d.stagger_deg.toFixed(1)}°, s/c = ${d.spacing.toFixed(2)}.`;
  }
  teachingStatus();
  scheduleDraw("section", drawSection);
}

export function drawLift() {
  if (panelsWaiting() || !teaching.lift) return;
  try {
    pf.draw_lift_deficiency(ui.liftPlot.id, teaching.lift, ui.ldLog.checked, /** @type {number} */ (teaching.liftMach)); // set with `lift`
    plotted(ui.liftPlot.id, [...teaching.lift.k, ...teaching.lift.c_prime.flat(2)]);
    recordTeachingDraw("lift");
  } catch (e) { teachingError(`Drawing C′(k): ${message(e)}`); }
}

export function drawSection() {
  if (panelsWaiting()) return;
  try {
    if (teaching.section) {
      pf.draw_section_vs_phase(ui.sectionPlot.id, teaching.section, ui.secParts.value);
      const d = teaching.section;
      plotted(ui.sectionPlot.id, [...d.sigma_deg, ...d.l_h.flat(), ...d.l_delta.flat(), ...d.m_h.flat(), ...d.m_delta.flat()].filter(Number.isFinite));
    } else if (state.info && !state.info.rotating) {
      pf.draw_message(ui.sectionPlot.id, "Cascade coefficients do not apply",
        `The case “${state.info.name}” is a fixed wing: there is no cascade of blades, so no interblade phase.`);
    } else if (state.info && !state.info.aerodynamics) {
      pf.draw_message(ui.sectionPlot.id, "Cascade coefficients do not apply",
        `The case “${state.info.name}” is a structural benchmark without aerodynamics (its blade starts at the rotation axis, where the momentum theory and the strips do not apply).`);
    } else {
      pf.draw_message(ui.sectionPlot.id, "Cascade coefficients", "Not available (see the message above).");
    }
    recordTeachingDraw("section");
  } catch (e) { teachingError(`Drawing the section coefficients: ${message(e)}`); }
}

function onLdMachInput() {
  ui.ldMachValue.textContent = Number(ui.ldMach.value).toFixed(2);
  ui.ldMach.setAttribute("aria-valuetext", `Mach ${Number(ui.ldMach.value).toFixed(2)}`);
  computeLift();
  updateHash();
}

/** The panel's controls: the Mach slider, the axis, the section, its Mach and k (debounced while typing), the parts. */
export function wireTeaching() {
  ui.ldMach.addEventListener("input", onLdMachInput);
  ui.ldLog.addEventListener("change", () => { scheduleDraw("lift", drawLift); updateHash(); });
  for (const el of [ui.secRadius, ui.secMach, ui.secK]) el.addEventListener("change", () => { clearTimeout(sectionTyping); computeSection(); updateHash(); });
  // While typing: the section follows, debounced (the channel drops superseded results anyway).
  for (const el of [ui.secMach, ui.secK]) el.addEventListener("input", () => {
    clearTimeout(sectionTyping);
    sectionTyping = setTimeout(() => { computeSection(); updateHash(); }, SECTION_DEBOUNCE_MS);
  });
  ui.secParts.addEventListener("change", () => { scheduleDraw("section", drawSection); updateHash(); });
}
