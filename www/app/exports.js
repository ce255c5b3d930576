// @ts-check
// Exports: PNG, SVG and CSV of every plot (the tool bar and the stale badge above each canvas), the
// JSON and CSV bundles, the case file at the slider's fibre sweep.
import { $, ALL_CANVASES, FIBER_FROM, FIBER_STEP, FIBER_TO, MAP_FIBERS, PRESETS, pf, state, ui } from "./state.js";
import { caseLabel, showError, sizeCanvas } from "./page.js";
import { campbellMarker, drawCampbell, drawFiber } from "./frequencies.js";
import { fmtRotor, unitLabels, units } from "./units.js";
import { flutter, phaseIndex, xAxis } from "./flutter-state.js";
import { allSigmaMode, drawFlutterPlot } from "./flutter-plots.js";
import { drawMap, drawMapForExport, drawRequiredDamping } from "./tailoring-map.js";
import { anim, drawShapes } from "./shapes.js";
import { drawLift, drawSection, teaching } from "./teaching.js";

/** Download `blob` as the file `name`. @param {string} name @param {Blob} blob */
function download(name, blob) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
/** A CSV cell as the core writes it: numbers to 6 significant digits, texts quoted when needed, empty for null. */
const csvCell = (/** @type {unknown} */ v) => pf.csv_cell(v ?? null);
/** CSV text: '#' comment lines `meta` (settings, units), then the header row and the rows (the core's writer, as the CLI's `--csv`). */
const csv = (/** @type {string[]} */ meta, /** @type {string[]} */ header, /** @type {unknown[][]} */ rows) => pf.csv_text(meta, header, rows);
const caseName = () => (state.info?.name || "case").replace(/[^\w.-]+/g, "_");
/** A number for a file name (no signs or dots that a file system or a mail tool would mangle). */
const tag = (/** @type {number} */ v, digits = 0) => (v < 0 ? "m" : "") + Math.abs(v).toFixed(digits);
/** A rotor speed in a file name, in the display unit (`8754rpm`, `916.7rad_s`). */
const rotorTag = (/** @type {number} */ rpm) => (units.rotor === "rpm" ? `${tag(rpm)}rpm` : `${tag(pf.rotor_display(rpm, units), 1)}rad_s`);
const sigmaTag = () => (phaseIndex() < 0 || (flutter.info?.blades ?? 1) <= 1 ? "least-stable" : `sigma${tag(flutter.sigmas[phaseIndex()] ?? 0)}`);
/** @type {Record<string, string>} */
const FLUTTER_TABLE = { "flutter-frequency-plot": "frequency", "flutter-damping-plot": "damping", "flutter-phase-plot": "phase" };

/** The CSV of what canvas `id` draws, with its file name: {name, text}, or null if it shows nothing.
 * @param {string} id @returns {{name: string, text: string} | null} */
function exportOf(id) {
  const sol = flutter.solution, L = /** @type {import("./units.js").UnitLabels} */ (unitLabels); // set when the wasm module loads
  const canvas = $(id), what = canvas?.getAttribute("aria-label") || id;
  const head = [`propflutter ${pf.version()}: ${what}`, `case: ${caseLabel()}`];
  const file = (/** @type {string[]} */ ...parts) => [caseName(), id, ...parts].join("-") + ".csv";
  switch (id) {
    // The structural figures' tables come from the core in the display units, as the flutter plots'.
    case "fiber-plot": {
      const s = state.sweep; if (!s) return null;
      const t = pf.fiber_sweep_table(s, state.fiber, units);
      return {
        name: file(rotorTag(s.rpm)),
        text: csv([...head, `rotor speed: ${fmtRotor(s.rpm)}`, `fibre sweep Λ_F: ${FIBER_FROM} … ${FIBER_TO} deg in ${FIBER_STEP} deg steps (slider at ${state.fiber} deg)`,
          `units: fibre sweep deg, frequencies ${L.frequency}`], t.columns, t.rows),
      };
    }
    case "campbell-plot": {
      const c = state.campbell;
      if (c) {
        const t = pf.campbell_table(c, campbellMarker(), units);
        const order = ` (engine order nP: ${L.engine_order})`;
        return {
          name: file(`LF${tag(c.fiber_deg)}`),
          text: csv([...head, `fibre sweep Λ_F: ${c.fiber_deg} deg`, `units: rotor speed ${L.rotor}, frequencies ${L.frequency}${order}`], t.columns, t.rows),
        };
      }
      const m = state.modes; if (!m) return null;
      const t = pf.modes_table(m, units);
      return { name: file("at-rest"), text: csv([...head, "natural frequencies at rest", `units: frequency ${L.frequency}`], t.columns, t.rows) };
    }
    case "flutter-frequency-plot": case "flutter-damping-plot": case "flutter-phase-plot": {
      if (!sol) return null;
      const kind = FLUTTER_TABLE[id], speed = Number(ui.speed.value);
      const t = pf.flutter_table(sol, kind, phaseIndex(), speed, units);
      const meta = [...head, `fibre sweep Λ_F: ${sol.fiber_deg} deg`];
      const p = flutter.info.line[speed];
      const unitsLine = `units: Mach –, rotor speed ${L.rotor}, flight speed m/s, σ deg, ` +
        (kind === "frequency" ? `frequency ${L.frequency_of_root}` : L.damping_caption);
      if (kind === "phase") {
        meta.push(`operating point: M ${p.mach.toFixed(4)}, ${flutter.info.rotating ? fmtRotor(p.rpm) + ", " : ""}${p.speed_m_s.toFixed(2)} m/s`, unitsLine);
        return { name: file(`LF${tag(sol.fiber_deg)}`, `M${tag(p.mach, 3)}`, ...(flutter.info.rotating ? [rotorTag(p.rpm)] : [])), text: csv(meta, t.columns, t.rows) };
      }
      meta.push(`interblade phase σ: ${phaseIndex() < 0 ? "least stable (per mode and speed the σ of largest Re p, column sigma_deg)" : `${flutter.sigmas[phaseIndex()]} deg (n = ${phaseIndex()})`}`, unitsLine);
      return { name: file(`LF${tag(sol.fiber_deg)}`, sigmaTag()), text: csv(meta, t.columns, t.rows) };
    }
    case "flutter-allsigma-plot": {
      if (!sol) return null;
      const mode = allSigmaMode(), t = pf.mode_vg_table(sol, mode, units);
      return {
        name: file(`LF${tag(sol.fiber_deg)}`, `mode${mode}`),
        text: csv([...head, `fibre sweep Λ_F: ${sol.fiber_deg} deg`, `V-g/V-f table of mode ${mode} (${pf.flutter_curve_names(sol)[mode - 1]}) at every interblade phase σ (named as at the top of the line, as its curves)`,
          `units: Mach –, rotor speed ${L.rotor}, flight speed m/s, σ deg, ${L.damping_caption}, frequency ${L.frequency_of_root}`], t.columns, t.rows),
      };
    }
    case "tailoring-plot": {
      /** @type {unknown[][]} */
      const rows = [];
      for (const r of flutter.map.rows) r.sigma_deg.forEach((/** @type {number} */ s, /** @type {number} */ j) => rows.push([r.fiber_deg, s, r.onset_mach[j], r.onset_mode?.[j], r.unresolved?.[j] ? 1 : 0]));
      if (!rows.length) return null;
      return {
        name: file(),
        text: csv([...head, `fibre sweep Λ_F: ${MAP_FIBERS[0]} … ${MAP_FIBERS[MAP_FIBERS.length - 1]} deg in ${MAP_FIBERS[1] - MAP_FIBERS[0]} deg steps (${flutter.map.rows.length} of ${MAP_FIBERS.length} computed)`,
          "units: fibre sweep deg, σ deg, onset flight Mach – (empty: no onset up to the top of the line; a \"no flutter\" only where unresolved is 0)"],
        ["fiber_deg", "sigma_deg", "onset_mach", "onset_mode", "unresolved"], rows),
      };
    }
    case "required-damping-plot": {
      const rows = [...flutter.map.rows].sort((a, b) => a.fiber_deg - b.fiber_deg)
        .map((r) => [r.fiber_deg, r.least_damping_ratio, r.required_damping_estimate, r.required_damping?.damping_ratio]);
      if (!rows.length) return null;
      return {
        name: file(),
        text: csv([...head, `margin level ζ_m: ${state.info?.margin_damping}`, `structural damping of the case ζ_s: ${flutter.solution?.model?.structural_damping ?? ""}`,
          "required_damping_estimate = max(0, ζ_s − least_damping_ratio) (V-g reading, docs/method/flutter.md §4); required_damping_verified empty: not verified on the page (the CLI's tailoring --verify-damping)",
          "units: fibre sweep deg, damping ratios – (g = 2ζ)"],
        ["fiber_deg", "least_damping_ratio", "required_damping_estimate", "required_damping_verified"], rows),
      };
    }
    case "shapes-plot": {
      const d = state.shapes; if (!d) return null;
      /** @type {number[][]} */
      const cols = [];
      const header = ["radius_m"];
      d.modes.forEach((/** @type {import("./shapes.js").ModeShape} */ m, /** @type {number} */ i) => { for (const c of /** @type {const} */ (["lead", "flap", "torsion", "elongation"])) { header.push(`mode${i + 1}_${m.label}_${c}`); cols.push(m[c]); } });
      return {
        name: file(`LF${tag(d.fiber_deg)}`, rotorTag(d.rpm)),
        text: csv([...head, `fibre sweep Λ_F: ${d.fiber_deg} deg`, `rotor speed: ${fmtRotor(d.rpm)}`,
          `frequencies: ${d.modes.map((/** @type {{frequency_hz: number}} */ m, /** @type {number} */ i) => `mode${i + 1} ${pf.frequency_text(m.frequency_hz, units)}`).join(", ")}`,
          `coupling: ${d.modes.map((/** @type {{coupling: number}} */ m, /** @type {number} */ i) => `mode${i + 1} ${csvCell(m.coupling)}`).join(", ")}`,
          "units: radius m; lead v, flap w, torsion φ·c/2 and elongation u normalised by the largest of them"],
        header, d.radius.map((/** @type {number} */ r, /** @type {number} */ j) => [r, ...cols.map((c) => c[j])])),
      };
    }
    case "lift-deficiency-plot": {
      const d = teaching.lift; if (!d) return null;
      return {
        name: file(`M${tag(/** @type {number} */ (teaching.liftMach), 2)}`), // set with `lift`
        text: csv([...head, `isolated airfoil at Mach ${d.mach.join(", ")}`, "units: reduced frequency k –, C′(k) –"],
          ["k", ...d.mach.flatMap((m) => [`re_c_prime_M${m}`, `im_c_prime_M${m}`])], d.k.map((k, i) => [k, ...d.c_prime.flatMap((c) => c[i])])),
      };
    }
    case "section-plot": {
      const d = teaching.section; if (!d) return null;
      return {
        name: file(`r${tag(d.radius, 3)}`, `M${tag(Number(ui.secMach.value), 2)}`, `k${tag(d.reduced_frequency, 2)}`),
        text: csv([...head, `section r = ${csvCell(d.radius)} m, flight Mach ${ui.secMach.value}, effective Mach ${csvCell(d.effective_mach)}, k = ${d.reduced_frequency}, stagger ${csvCell(d.stagger_deg)} deg, s/c ${csvCell(d.spacing)}`,
          "units: σ deg, coefficients – (L/(ρW²c) = L_h h/c + L_δ δ, M_LE/(ρW²c²) = M_h h/c + M_δ δ)"],
        ["sigma_deg", "re_l_h", "im_l_h", "re_l_delta", "im_l_delta", "re_m_h", "im_m_h", "re_m_delta", "im_m_delta"],
        d.sigma_deg.map((s, i) => [s, ...d.l_h[i], ...d.l_delta[i], ...d.m_h[i], ...d.m_delta[i]])),
      };
    }
  }
  return null;
}
/** CSV text of what canvas `id` draws (null if it shows nothing). */
/** The CSV text of canvas `id` (null: no data). @param {string} id */
export const csvOf = (id) => exportOf(id)?.text ?? null;

/** The loaded case as JSON with the slider's fibre sweep (the core writes it). */
const caseAtSlider = () => pf.case_json_at_fiber(state.source, state.fiber);
const caseFileName = () => `${caseName()}${state.info?.has_material ? `-LF${tag(state.fiber)}` : ""}.json`;

/** Everything on screen as one object (the JSON bundle). */
export function bundle() {
  return {
    propflutter: pf.version(), url: location.href, case: state.info?.name, case_source: PRESETS.includes(state.base) ? state.base : "custom",
    settings: { fiber_deg: state.fiber, rpm_fibre_plot: state.rpm, phase_index: phaseIndex(), speed_index: Number(ui.speed.value), abscissa: xAxis(), units: { ...units } },
    case_file: state.info ? JSON.parse(caseAtSlider()) : null,
    case_info: state.info, fiber_sweep: state.sweep, campbell: state.campbell, modes_at_rest: state.modes,
    flutter: flutter.solution, tailoring_map: { fibers_deg: MAP_FIBERS, rows: flutter.map.rows }, mode_shapes: state.shapes,
    teaching: { lift_deficiency: teaching.lift, section_vs_phase: teaching.section },
  };
}

/** Redraw canvas `id` from its data (the PNG export draws it at a higher resolution).
 * @type {Record<string, () => void>} */
const REDRAW = {
  "fiber-plot": () => drawFiber(), "campbell-plot": () => drawCampbell(),
  "flutter-frequency-plot": () => drawFlutterPlot(0), "flutter-damping-plot": () => drawFlutterPlot(1), "flutter-phase-plot": () => drawFlutterPlot(2),
  "flutter-allsigma-plot": () => drawFlutterPlot(3),
  "tailoring-plot": () => drawMap(), "required-damping-plot": () => drawRequiredDamping(), "shapes-plot": () => drawShapes(anim.on ? anim.scale : 1), "lift-deficiency-plot": () => drawLift(), "section-plot": () => drawSection(),
};
/** What a PNG export draws where it differs from the screen's drawing: the map with its cursor (on screen an overlay).
 * @type {Record<string, () => void>} */
const PNG_DRAW = { "tailoring-plot": () => drawMapForExport() };
/** PNG exports are drawn at (at least) twice the on-screen CSS size, for slides. */
const PNG_SCALE = 2;
/** The PNG of canvas `c` at PNG_SCALE: drawn once at that size, snapshot, then drawn back.
 * @param {HTMLCanvasElement} c @returns {Promise<Blob | null>} */
function pngOf(c) {
  return new Promise((resolve) => {
    const scale = Math.max(PNG_SCALE, window.devicePixelRatio || 1);
    c.width = Math.round(c.clientWidth * scale);
    c.height = Math.round(c.clientHeight * scale);
    try { (PNG_DRAW[c.id] ?? REDRAW[c.id])(); } catch (e) { showError(e, "PNG export"); }
    c.toBlob((b) => resolve(b), "image/png"); // the bitmap is copied now (the encoding follows)
    sizeCanvas(c);
    try { REDRAW[c.id](); } catch (e) { showError(e, "Redraw"); }
  });
}

/** A short note in a plot's tool bar, cleared after a few seconds.
 * @param {HTMLElement & {clearTimer?: number}} note @param {string} text */
function showToolNote(note, text) {
  note.textContent = text;
  clearTimeout(note.clearTimer);
  note.clearTimer = setTimeout(() => { note.textContent = ""; }, 4000);
}

export function addPlotTools() {
  for (const c of ALL_CANVASES()) {
    const bar = document.createElement("div");
    bar.className = "plot-tools";
    const name = c.getAttribute("aria-label") || c.id;
    const png = document.createElement("button");
    png.type = "button"; png.textContent = "PNG"; png.dataset.export = "png"; png.setAttribute("aria-label", `Download ${name} as PNG (${PNG_SCALE}× size)`);
    png.addEventListener("click", async () => {
      const name = exportOf(c.id)?.name.replace(/\.csv$/, ".png") ?? `${caseName()}-${c.id}.png`;
      const b = await pngOf(c);
      if (b) download(name, b);
    });
    const cs = document.createElement("button");
    cs.type = "button"; cs.textContent = "CSV"; cs.dataset.export = "csv"; cs.setAttribute("aria-label", `Download the data of ${name} as CSV`);
    cs.addEventListener("click", () => {
      const t = exportOf(c.id);
      if (t == null) { showToolNote(note, "this plot has no data"); return; }
      download(t.name, new Blob([t.text], { type: "text/csv" }));
    });
    // Said beside the buttons, not in the page's error box: an empty plot is no error.
    /** @type {HTMLSpanElement & {clearTimer?: number}} */
    const note = document.createElement("span");
    note.className = "tool-note";
    note.setAttribute("role", "status");
    const svg = document.createElement("button");
    svg.type = "button"; svg.textContent = "SVG"; svg.dataset.export = "svg";
    svg.setAttribute("aria-label", `Download ${name} as SVG (vector${c.id === "tailoring-plot" ? ", without the cursor" : ""})`);
    svg.addEventListener("click", () => {
      let text;
      try { text = pf.plot_svg(c.id); } catch (e) { showError(e, `SVG of ${name}`); return; }
      const name_ = exportOf(c.id)?.name.replace(/\.csv$/, ".svg") ?? `${caseName()}-${c.id}.svg`;
      download(name_, new Blob([text], { type: "image/svg+xml" }));
    });
    bar.append(note, png, svg, cs);
    const figure = /** @type {HTMLElement} */ (c.parentElement); // every canvas sits in its figure
    figure.insertBefore(bar, c);
    const stale = document.createElement("span");
    stale.className = "stale-badge";
    stale.hidden = true;
    stale.setAttribute("role", "status");
    stale.textContent = "stale: showing the last valid case";
    figure.insertBefore(stale, c);
  }
}

/** The page's export buttons: the case file at the slider's fibre sweep, the JSON and CSV bundles. */
export function wireExports() {
  ui.download.addEventListener("click", () => { if (state.info) download(caseFileName(), new Blob([caseAtSlider()], { type: "application/json" })); });
  ui.exportJson.addEventListener("click", () => download(`${caseName()}-view.json`, new Blob([JSON.stringify(bundle(), null, 1)], { type: "application/json" })));
  ui.exportCsv.addEventListener("click", () => {
    const parts = ALL_CANVASES().map((c) => [c.id, csvOf(c.id)]).filter(([, t]) => t != null).map(([id, t]) => `# ${id}\n${t}`);
    download(`${caseName()}-view.csv`, new Blob([parts.join("\n")], { type: "text/csv" }));
  });
}
