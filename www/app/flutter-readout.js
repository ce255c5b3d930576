// @ts-check
// The flutter read-outs: onset and unstable bands, p-k warnings, the validity check.
import { pf, ui } from "./state.js";
import { recordMarginOnset, recordValidityWarnings, recordVerdict } from "./probe.js";
import { fmtFreq, fmtRotor } from "./units.js";
import { atFiber, flutter } from "./flutter-state.js";

/** @typedef {import("./protocol.js").FlutterSolution} FlutterSolution */
/** An edge of an unstable band (the core's `bands[].from`, `.to`).
 * @typedef {{mach: number, speed_m_s: number, at_line_end?: boolean}} BandEdge */
/** An unstable band of a solution (the core's `bands`).
 * @typedef {{label: string, sigma_deg: number, from: BandEdge, to: BandEdge, least_damping_ratio: number | null, marginal: boolean, non_unique: boolean}} Band */
/** @typedef {{mach: number, speed_m_s: number}} LinePoint */
/** The least onset over σ of a margin row. @typedef {{mach: number, sigma: number, mode: number}} OnsetAt */

/** The choices in force, for the read-out (from the solution: the core names them).
 * @param {FlutterSolution} sol */
function modelText(sol) {
  if (!sol.model) return "";
  const pitch = sol.model.aero_pitch === "elastic_twist" ? "δ = elastic twist" : "δ = section rotation";
  const m = sol.model;
  const damping = m.structural_damping != null ? `; structural damping ζ_s ${(100 * m.structural_damping).toFixed(1)} %` : "";
  return ` Model: ${pitch}; ${m.air}${damping}${m.tip_loss === false ? "; no tip loss" : ""}.`;
}

export function showOnset() {
  const sol = flutter.solution, o = sol.onset;
  const line = flutter.info.line, first = line[0], last = line[line.length - 1];
  const at = atFiber(sol.fiber_deg);
  if (sol.onset_pending) {
    recordVerdict("pending");
    // Keep the read-out's height meanwhile, so that the plots below do not jump up and back.
    ui.flutterOnset.style.minHeight = `${ui.flutterOnset.offsetHeight}px`;
    ui.flutterOnset.textContent = `Flutter onset${at}: locating the crossings between the ${line.length} operating points… (the curves are drawn).`;
    ui.flutterOnset.className = "onset na";
    return;
  }
  ui.flutterOnset.style.minHeight = "";
  const verdict = sol.verdict ?? (o ? "flutter" : "no_flutter");
  recordVerdict(verdict);
  if (!o) {
    const range = flutter.info.rotating
      ? `M ${first.mach.toFixed(2)} … ${last.mach.toFixed(2)}, ${fmtRotor(first.rpm).replace(/ (rpm|rad\/s)$/, "")} … ${fmtRotor(last.rpm)}`
      : `${first.speed_m_s.toFixed(0)} … ${last.speed_m_s.toFixed(0)} m/s`;
    if (verdict === "incomplete") {
      // Never a green "no flutter" for an answer the solver did not get.
      ui.flutterOnset.textContent = `No verdict${at}: no onset found in the range (${range}), but the solution is incomplete — ` +
        openText(sol) + ". This is not a “no flutter”." + modelText(sol);
      ui.flutterOnset.className = "onset unknown";
      return;
    }
    ui.flutterOnset.textContent = `No flutter in the range (${range})${at}.` + leastText(sol) + modelText(sol);
    ui.flutterOnset.className = "onset";
    return;
  }
  const b = Math.max(1, flutter.info.blades);
  const n = Math.round(o.sigma_deg * b / 360) % b;
  let label = sol.labels[o.mode - 1] ?? "?";
  try { label = pf.flutter_mode_name_at(sol, o.mode, o.mach); } catch { /* the first point's name */ }
  const parts = [`M ${o.mach.toFixed(3)}`];
  if (flutter.info.rotating) parts.push(fmtRotor(o.rpm));
  parts.push(`V ${o.speed_m_s.toFixed(1)} m/s`, fmtFreq(o.frequency_hz), `mode ${o.mode} (${label})`);
  if (b > 1) parts.push(`σ = ${o.sigma_deg.toFixed(1).replace(/\.0$/, "")}° (n = ${n})`);
  const earlier = verdict === "flutter_possibly_earlier" ? ` — flutter may begin earlier: ${openText(sol)}` : "";
  // The headline, then the bands, margins and choices in a smaller block of their own.
  const details = document.createElement("span");
  details.className = "details";
  details.textContent = (bandsText(sol) + "." + marginText(sol) + modelText(sol)).replace(/^\. /, "").trim();
  ui.flutterOnset.replaceChildren(`Flutter onset${at}: ` + parts.join(" · ") +
    (o.at_range_start ? " — already unstable at the start of the line" : "") + earlier + ". ", details);
  ui.flutterOnset.className = "onset unstable";
}

/** The speed margin of a band start: its flight speed over the top of the line's, minus one.
 * @param {{speed_m_s: number}} edge */
function speedMargin(edge) {
  const line = flutter.info.line, top = line[line.length - 1].speed_m_s;
  return `${(100 * (edge.speed_m_s / top - 1)).toFixed(0)} %`;
}

/** The flight speed [m/s] at flight Mach `mach` on the line (linear between its points).
 * @param {number} mach */
function speedAtMach(mach) {
  const line = flutter.info.line;
  const i = Math.max(1, line.findIndex((/** @type {LinePoint} */ p) => p.mach >= mach));
  const a = line[i - 1], b = line[Math.min(i, line.length - 1)];
  const t = b.mach > a.mach ? (mach - a.mach) / (b.mach - a.mach) : 0;
  return a.speed_m_s + t * (b.speed_m_s - a.speed_m_s);
}

/** The onset at the margin damping from the workers' margin row of the shown angle (least over σ),
 *  or null while it is being solved or could not be. */
/** @param {FlutterSolution} sol */
function marginOnset(sol) {
  const row = flutter.margin.get(sol.fiber_deg);
  if (!row) return null;
  /** @type {OnsetAt | null} */
  let best = null;
  row.onset_mach.forEach((/** @type {number | null} */ m, /** @type {number} */ j) => { if (m != null && (best == null || m < best.mach)) best = { mach: m, sigma: row.sigma_deg[j], mode: row.onset_mode[j] }; });
  return { best: /** @type {OnsetAt | null} */ (best), open: (row.unresolved ?? []).some(Boolean) }; // (set in the callback)
}

/**
 * The margins of the read-out (docs/method/flutter.md §4): the speed margin of the onset, and the
 * onset at the margin damping ζ_m, solved by the workers as idle work (`marginWanted` in
 * flutter.js); until it is, the first band ζ_m does not remove (`marginal` false). Raising the
 * damping only shrinks a band, so that band's start is the earliest the onset at ζ_m can be.
 */
/** @param {FlutterSolution} sol */
function marginText(sol) {
  /** @type {Band[]} */
  const bands = sol.bands ?? [];
  if (!bands.length || !flutter.info.rotating) return "";
  const zm = sol.model?.margin_damping ?? 0;
  const first = bands.reduce((a, x) => (x.from.mach < a.from.mach ? x : a));
  const kept = bands.filter((x) => !x.marginal);
  const b = Math.max(1, flutter.info.blades);
  const bound = kept.length
    ? (() => { const k = kept.reduce((a, x) => (x.from.mach < a.from.mach ? x : a));
      return `the first band it leaves starts at M ${k.from.mach.toFixed(3)}${b > 1 ? ` (σ ${k.sigma_deg.toFixed(0)}°)` : ""}, speed margin ${speedMargin(k.from)} at the earliest`; })()
    : "it removes every band";
  const solved = zm === (sol.model?.structural_damping ?? 0) ? null : marginOnset(sol);
  recordMarginOnset(solved ? { fiber: sol.fiber_deg, mach: solved.best?.mach ?? null, open: solved.open } : null);
  let atMargin;
  if (zm === (sol.model?.structural_damping ?? 0)) {
    atMargin = "is the case's own damping: the onset above";
  } else if (solved?.best) {
    const o = solved.best;
    atMargin = `the onset is M ${o.mach.toFixed(3)}${b > 1 ? ` (σ ${o.sigma.toFixed(0)}°)` : ""}, mode ${o.mode}, speed margin ${speedMargin({ speed_m_s: speedAtMach(o.mach) })}` +
      (solved.open ? " or earlier (not every root converged there)" : "");
  } else if (solved) {
    atMargin = solved.open ? `no onset was found, but not every root converged there (no verdict; ${bound})` : "there is no flutter up to the top of the line";
  } else {
    atMargin = `${bound} (${flutter.marginFailed.has(sol.fiber_deg) ? "its solve failed" : "its onset is being solved"})`;
  }
  // The V-g reading: the structural damping that lifts the least damping ratio to zero (an estimate; the CLI verifies it).
  const l = sol.least_damping, zs = sol.model?.structural_damping ?? 0;
  const needed = l ? ` Structural damping for no flutter up to the top of the line: about ζ_s ${(100 * Math.max(0, zs - l.damping_ratio)).toFixed(1)} % (from the least damping ratio; the CLI verifies it).` : "";
  return ` Speed margin of the onset ${speedMargin(first.from)} (MIL-A-8870C asks +15 %); at the margin damping ζ_m ${(100 * zm).toFixed(1)} % (g ${(2 * zm).toFixed(2)}) ${atMargin}.` + needed;
}

/** What the solver left open (the core's `completeness`), in a few words.
 * @param {FlutterSolution} sol */
function openText(sol) {
  const c = sol.completeness ?? {};
  const out = [];
  if (c.unconverged_roots > 0) {
    out.push(`${c.unconverged_roots} of ${c.roots} p-k roots did not converge` +
      (c.first_unknown_mach != null ? ` (the first at M ${c.first_unknown_mach.toFixed(3)})` : ""));
  }
  if (c.incomplete?.length) out.push(`${c.incomplete.length} search${c.incomplete.length === 1 ? "" : "es"} stopped short (${c.incomplete[0]}${c.incomplete.length > 1 ? "; …" : ""})`);
  return out.length ? out.join("; ") : "some roots are not resolved";
}

/** The least damping ratio along the line (structural damping included), when no band is unstable.
 * @param {FlutterSolution} sol */
function leastText(sol) {
  const l = sol.least_damping;
  if (!l) return "";
  const b = Math.max(1, flutter.info.blades);
  return ` Least damping ratio ${(100 * l.damping_ratio).toFixed(2)} % (mode ${l.mode}${b > 1 ? `, σ ${l.sigma_deg.toFixed(0)}°` : ""}, M ${l.mach.toFixed(3)}).`;
}

/** Every unstable band of the solution (the core's `bands`), in flight Mach along the line.
 * @param {FlutterSolution} sol */
function bandsText(sol) {
  /** @type {Band[]} */
  const bands = sol.bands ?? [];
  if (bands.length === 0) return "";
  const b = Math.max(1, flutter.info.blades);
  const one = (/** @type {Band} */ x) => `${x.label}${b > 1 ? ` σ ${x.sigma_deg.toFixed(1).replace(/\.0$/, "")}°` : ""} M ${x.from.mach.toFixed(3)}–` +
    (x.to.at_line_end ? `${x.to.mach.toFixed(3)} (line end)` : x.to.mach.toFixed(3)) +
    (x.least_damping_ratio != null ? ` (ζ ${(100 * x.least_damping_ratio).toFixed(1)} %${x.marginal ? ", marginal" : ""}${x.non_unique ? ", non-unique" : ""})` : "");
  const marginal = bands.filter((x) => x.marginal).length;
  return `. Unstable bands (${bands.length}${marginal ? `, ${marginal} marginal: stable at the margin damping ζ_m ${(100 * (sol.model?.margin_damping ?? 0)).toFixed(1)} %` : ""}): ` + bands.map(one).join("; ");
}

export function showWarnings() {
  const w = flutter.solution.warnings;
  ui.flutterWarnings.hidden = w.length === 0;
  ui.flutterWarningsSummary.textContent = `${w.length} p-k warning${w.length === 1 ? "" : "s"} (non-converged roots, resonances)`;
  ui.flutterWarningsList.replaceChildren(...w.slice(0, 200).map((/** @type {string} */ t) => { const li = document.createElement("li"); li.textContent = t; return li; }));
  if (w.length > 200) { const li = document.createElement("li"); li.textContent = `… and ${w.length - 200} more`; ui.flutterWarningsList.append(li); }
}

/** The core's validity check of the solution (subsonic effective Mach, moderate deflections, small twist). */
export function showValidity() {
  const v = flutter.solution.validity;
  if (!v) { ui.validity.hidden = true; recordValidityWarnings(0); return; }
  const summary = `Validity along the line: largest effective Mach M₀cos Λ ${v.max_effective_mach.toFixed(3)}, ` +
    `largest steady deflection ${(100 * v.max_tip_deflection_ratio).toFixed(2)} % of the blade length, ` +
    `largest steady elastic twist ${v.max_steady_twist_deg.toFixed(2)}°.`;
  ui.validity.replaceChildren();
  const p = document.createElement("p");
  p.textContent = summary;
  ui.validity.append(p);
  const sol = flutter.solution;
  const open = sol.verdict === "incomplete" || sol.verdict === "flutter_possibly_earlier";
  if (v.warnings.length || open) {
    const ul = document.createElement("ul");
    for (const w of v.warnings) { const li = document.createElement("li"); li.textContent = "Outside the model's range: " + w; ul.append(li); }
    if (open) { const li = document.createElement("li"); li.textContent = "Not resolved: " + openText(sol) + "."; ul.append(li); }
    ui.validity.append(ul);
  }
  ui.validity.className = v.warnings.length ? "validity out" : open ? "validity open" : "validity";
  ui.validity.setAttribute("role", v.warnings.length || open ? "alert" : "status");
  ui.validity.hidden = false;
  recordValidityWarnings(v.warnings.length);
}
