// Browser test of the propflutter page: headless Debian Chromium driven by playwright-core.
//
//   PROPFLUTTER_URL=http://127.0.0.1:PORT/ node --test      (scripts/test.sh starts the server)
//
// Without PROPFLUTTER_URL the test serves the repository root itself on a free port.
// CHROMIUM overrides the browser path (default /usr/bin/chromium).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { createServer } from "node:http";
import { readFile } from "node:fs/promises";
import { fileURLToPath } from "node:url";
import path from "node:path";
import { chromium } from "playwright-core";

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, "..", "..");
const SCREENSHOT = path.join(here, "page.png");

let server, url, browser, page;
const pageErrors = [];
const consoleErrors = [];

/** Minimal static server for the repository root (used only when PROPFLUTTER_URL is unset). */
async function serveRoot() {
  const types = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css", ".wasm": "application/wasm", ".json": "application/json" };
  const s = createServer(async (req, res) => {
    const rel = decodeURIComponent(new URL(req.url, "http://x").pathname);
    const file = path.join(root, rel.endsWith("/") ? rel + "index.html" : rel);
    if (!file.startsWith(root)) { res.writeHead(403).end(); return; }
    try {
      const body = await readFile(file);
      res.writeHead(200, { "content-type": types[path.extname(file)] ?? "application/octet-stream", "cache-control": "no-store" });
      res.end(body);
    } catch {
      res.writeHead(404).end("not found");
    }
  });
  await new Promise((ok) => s.listen(0, "127.0.0.1", ok));
  return s;
}

const probe = () => page.evaluate(() => ({ ...window.__propflutter }));
const canvases = () =>
  page.evaluate(() => ({
    fiber: document.getElementById("fiber-plot").toDataURL(),
    campbell: document.getElementById("campbell-plot").toDataURL(),
  }));
const FLUTTER_PLOTS = ["flutter-frequency-plot", "flutter-damping-plot", "flutter-phase-plot"];
const TEACHING_PLOTS = ["lift-deficiency-plot", "section-plot"];
const images = (ids) => page.evaluate((ids) => Object.fromEntries(ids.map((id) => [id, document.getElementById(id).toDataURL()])), ids);
const blankOf = (id) =>
  page.evaluate((id) => {
    const c = document.getElementById(id);
    const b = document.createElement("canvas");
    b.width = c.width;
    b.height = c.height;
    return b.toDataURL();
  }, id);
const flutterProbe = () => page.evaluate(() => ({ ...window.__propflutter.flutter }));
/** Set a range/number input and fire input (and change) as a user's drag and release would. */
const setInput = (id, value, events = ["input", "change"]) =>
  page.evaluate(([id, value, events]) => {
    const el = document.getElementById(id);
    el.value = String(value);
    for (const e of events) el.dispatchEvent(new Event(e, { bubbles: true }));
  }, [id, value, events]);
const ms = (x) => (x == null ? "–" : `${x.toFixed(1)} ms`);

const blank = () =>
  page.evaluate(() => {
    const c = document.getElementById("fiber-plot");
    const b = document.createElement("canvas");
    b.width = c.width;
    b.height = c.height;
    return b.toDataURL();
  });

before(async () => {
  url = process.env.PROPFLUTTER_URL;
  if (!url) {
    server = await serveRoot();
    url = `http://127.0.0.1:${server.address().port}/`;
  }
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-dev-shm-usage",
      "--disable-component-update", "--no-first-run"],
  });
  page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  page.on("pageerror", (e) => pageErrors.push(String(e)));
  page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });
  await page.goto(url);
  await page.waitForFunction(() => window.__propflutter?.ready === true, null, { timeout: 60_000 });
});

after(async () => {
  await browser?.close();
  await new Promise((ok) => (server ? server.close(ok) : ok()));
});

test("opens on the sr3 preset with both plots drawn", async () => {
  const p = await probe();
  assert.equal(p.preset, "sr3");
  assert.equal(await page.locator("#preset").inputValue(), "sr3");
  assert.ok(p.drawCount >= 1, `drawCount ${p.drawCount}`);
  assert.ok(p.fiberDrawCount >= 1 && p.campbellDrawCount >= 1);
  assert.equal(p.lastError, null, `unexpected error: ${p.lastError}`);
  assert.ok(await page.locator("#error").isHidden());
  const c = await canvases();
  const empty = await blank();
  assert.notEqual(c.fiber, empty, "fibre-sweep canvas is blank");
  assert.notEqual(c.campbell, empty, "Campbell canvas is blank");
  assert.ok(Number.isFinite(p.sweepComputeMs) && Number.isFinite(p.campbellComputeMs));
  const status = await page.locator("#status").textContent();
  assert.match(status, /sr3/);
  assert.match(status, /fibre sweep \(\d+ points\): \d+\.\d ms/);
  assert.match(status, /Campbell \(\d+ speeds\): \d+\.\d ms/);
  assert.match(await page.locator("#description").textContent(), /stand-in/i);
  assert.ok(await page.locator("#fiber").isEnabled());
  assert.equal(await page.locator("label[for=fiber]").count(), 1);
  console.log(`sr3 page timing: fibre sweep ${p.sweepComputeMs.toFixed(1)} ms, Campbell ${p.campbellComputeMs.toFixed(1)} ms, draw ${p.drawMs.toFixed(1)} ms`);
});

test("flutter: the worker builds the aerodynamic table with progress, then the first solution is drawn", { timeout: 200_000 }, async () => {
  // The progress bar is there while the table builds (or already full if it was quick).
  assert.ok(await page.locator("#flutter-progress").isVisible());
  await page.waitForFunction(() => {
    const f = window.__propflutter.flutter;
    return (f.ready && f.solveCount >= 1) || f.error;
  }, null, { timeout: 180_000, polling: 250 });
  const f = await flutterProbe();
  assert.equal(f.error, null, `flutter error: ${f.error}`);
  assert.ok(f.ready && f.progress === 1);
  assert.equal(Number(await page.locator("#flutter-progress").evaluate((e) => e.value)), 1);
  assert.match(await page.locator("#flutter-progress-text").textContent(), /25 operating points × 8 phases in \d+\.\d s/);
  assert.ok(Number.isFinite(f.tableMs) && Number.isFinite(f.lastSolveMs));
  const img = await images(FLUTTER_PLOTS);
  for (const id of FLUTTER_PLOTS) assert.notEqual(img[id], await blankOf(id), `${id} is blank`);
  // Onset readout: Mach, rpm, speed, frequency, mode and σ — or no flutter in the range.
  const onset = await page.locator("#flutter-onset").textContent();
  if (f.onset) {
    assert.match(onset, /Flutter onset at Λ_F = -?\d+°: M \d\.\d{3} · \d+ rpm · V \d+\.\d m\/s · \d+\.\d Hz · mode \d \(.+\) · σ = [\d.]+° \(n = \d\)/);
  } else {
    assert.match(onset, /No flutter in the range \(M [\d.]+ … [\d.]+, \d+ … \d+ rpm\)/);
  }
  // Warnings of the p-k solution are listed in the page (the list is hidden when there are none).
  const warningsShown = await page.locator("#flutter-warnings").isVisible();
  assert.equal(warningsShown, f.warnings > 0);
  if (f.warnings > 0) assert.equal(await page.locator("#flutter-warnings-list li").count(), Math.min(f.warnings, 201));
  console.log(`flutter timing (headless Chromium, worker): aerodynamic table ${ms(f.tableMs)}, first solve ${ms(f.lastSolveMs)}, ` +
    `draw of the three plots ${ms(f.lastDrawMs)}; onset: ${onset}; ${f.warnings} p-k warnings`);
});

test("flutter: a fibre-slider move re-solves in the worker and redraws the frequency and damping plots", async () => {
  const before = await flutterProbe();
  const img0 = await images(FLUTTER_PLOTS);
  const v = Number(await page.locator("#fiber").inputValue()) === 10 ? 12 : 10;
  await setInput("fiber", v);
  await page.waitForFunction((n) => window.__propflutter.flutter.solveCount > n, before.solveCount, { timeout: 30_000 });
  const after = await flutterProbe();
  assert.equal(after.fiberDeg, v);
  const img1 = await images(FLUTTER_PLOTS);
  assert.notEqual(img1["flutter-frequency-plot"], img0["flutter-frequency-plot"], "frequency plot did not redraw");
  assert.notEqual(img1["flutter-damping-plot"], img0["flutter-damping-plot"], "damping plot did not redraw");
  assert.match(await page.locator("#flutter-onset").textContent(), new RegExp(`Λ_F = ${v}°`));
  console.log(`flutter timing: full SR-3 solve after a fibre-slider move ${ms(after.lastSolveMs)} (in the worker), ` +
    `slider move → plots drawn ${ms(after.lastRoundTripMs)}, draw ${ms(after.lastDrawMs)}`);
});

test("flutter: while a solve runs only the newest fibre value is kept", async () => {
  const before = await flutterProbe();
  // Three releases in one go: the first is solved, the second is superseded by the third before it is sent.
  await page.evaluate(() => {
    const s = document.getElementById("fiber");
    for (const v of [14, 15, 16]) { s.value = String(v); s.dispatchEvent(new Event("input", { bubbles: true })); s.dispatchEvent(new Event("change", { bubbles: true })); }
  });
  await page.waitForFunction(() => window.__propflutter.flutter.fiberDeg === 16, null, { timeout: 30_000 });
  await page.waitForTimeout(300);
  const after = await flutterProbe();
  assert.equal(after.solveCount - before.solveCount, 1, "stale solutions were drawn");
  assert.ok(after.droppedCount > before.droppedCount, "the superseded result was not dropped");
  assert.equal(after.fiberDeg, 16);
});

test("flutter: the phase slider, the speed selector and the abscissa redraw without a new solve", async () => {
  const before = await flutterProbe();
  const img0 = await images(FLUTTER_PLOTS);
  assert.match(await page.locator("#phase-value").textContent(), /least stable/);
  await setInput("phase", 1, ["input"]);
  await page.waitForFunction((n) => window.__propflutter.flutter.drawCount > n, before.drawCount);
  let p = await flutterProbe();
  assert.equal(p.solveCount, before.solveCount, "the phase slider must not recompute");
  assert.equal(p.phase, 1);
  assert.match(await page.locator("#phase-value").textContent(), /^45° \(n = 1\)$/);
  const img1 = await images(FLUTTER_PLOTS);
  assert.notEqual(img1["flutter-frequency-plot"], img0["flutter-frequency-plot"], "frequency plot did not redraw for σ");
  assert.notEqual(img1["flutter-damping-plot"], img0["flutter-damping-plot"], "damping plot did not redraw for σ");
  assert.notEqual(img1["flutter-phase-plot"], img0["flutter-phase-plot"], "the σ marker did not move");
  const phaseMs = p.phaseRedrawMs;
  // Back to "least stable" (the last position), then another phase.
  await setInput("phase", 8, ["input"]);
  await page.waitForFunction((n) => window.__propflutter.flutter.drawCount > n, p.drawCount);
  assert.match(await page.locator("#phase-value").textContent(), /least stable/);
  await setInput("phase", 4, ["input"]);
  await page.waitForFunction((n) => window.__propflutter.flutter.drawCount > n, p.drawCount + 1);
  assert.match(await page.locator("#phase-value").textContent(), /^180° \(n = 4\)$/);
  // Speed selector: the σ plot changes to another operating point.
  p = await flutterProbe();
  const img2 = await images(FLUTTER_PLOTS);
  await setInput("speed", 10, ["input"]);
  await page.waitForFunction((n) => window.__propflutter.flutter.drawCount > n, p.drawCount);
  const img3 = await images(FLUTTER_PLOTS);
  assert.notEqual(img3["flutter-phase-plot"], img2["flutter-phase-plot"], "damping against σ did not change with the speed");
  assert.match(await page.locator("#speed-value").textContent(), /^M \d\.\d{3} · \d+ rpm · \d+\.\d m\/s$/);
  // Abscissa rpm.
  p = await flutterProbe();
  await page.locator("input[name=x-axis][value=rpm]").check();
  await page.waitForFunction((n) => window.__propflutter.flutter.drawCount > n, p.drawCount);
  const img4 = await images(FLUTTER_PLOTS);
  assert.notEqual(img4["flutter-damping-plot"], img3["flutter-damping-plot"], "the abscissa did not change");
  const end = await flutterProbe();
  assert.equal(end.solveCount, before.solveCount, "redraws must not recompute");
  console.log(`flutter timing: phase-slider redraw (three plots, no recompute) ${ms(phaseMs)}, speed-selector redraw ${ms(end.speedRedrawMs)}`);
  await page.locator("input[name=x-axis][value=mach]").check();
  await setInput("phase", 8, ["input"]);
});

test("teaching panel: C′(k) and the section coefficients against σ are drawn and follow their inputs", async () => {
  const t0 = await page.evaluate(() => ({ ...window.__propflutter.teaching }));
  assert.equal(t0.error, null, `teaching panel error: ${t0.error}`);
  assert.ok(t0.liftDrawCount >= 1 && t0.sectionDrawCount >= 1);
  const img0 = await images(TEACHING_PLOTS);
  for (const id of TEACHING_PLOTS) assert.notEqual(img0[id], await blankOf(id), `${id} is blank`);
  assert.ok((await page.locator("#sec-radius option").count()) >= 2, "no stations in the radius selector");
  await setInput("ld-mach", 0.7, ["input"]);
  await page.waitForFunction((n) => window.__propflutter.teaching.liftDrawCount > n, t0.liftDrawCount);
  assert.equal(await page.locator("#ld-mach-value").textContent(), "0.70");
  await setInput("sec-k", 0.5, ["change"]);
  await page.waitForFunction((n) => window.__propflutter.teaching.sectionDrawCount > n, t0.sectionDrawCount);
  await page.locator("#sec-parts").selectOption("m_delta");
  await page.waitForFunction((n) => window.__propflutter.teaching.sectionDrawCount > n + 1, t0.sectionDrawCount);
  const img1 = await images(TEACHING_PLOTS);
  assert.notEqual(img1["lift-deficiency-plot"], img0["lift-deficiency-plot"], "C′(k) did not redraw for the Mach slider");
  assert.notEqual(img1["section-plot"], img0["section-plot"], "the section plot did not redraw");
  const t1 = await page.evaluate(() => ({ ...window.__propflutter.teaching }));
  assert.equal(t1.error, null, `teaching panel error: ${t1.error}`);
  console.log(`teaching panel timing: C′(k) ${ms(t1.liftMs)}, section against σ ${ms(t1.sectionMs)}`);
  await page.locator("#sec-parts").selectOption("abs");
  await setInput("sec-k", 0.2, ["change"]);
  await setInput("ld-mach", 0.5, ["input"]);
});

test("keyboard ArrowRight on the fibre slider redraws both plots", async () => {
  const before = await probe();
  const c0 = await canvases();
  const v0 = Number(await page.locator("#fiber").inputValue());
  await page.locator("#fiber").focus();
  for (let i = 0; i < 3; i++) await page.keyboard.press("ArrowRight");
  await page.waitForFunction((v) => window.__propflutter.fiberDeg === v, v0 + 3, { timeout: 10_000 });
  const after = await probe();
  const c1 = await canvases();
  assert.ok(after.drawCount > before.drawCount, "drawCount did not increase");
  assert.ok(after.fiberDrawCount > before.fiberDrawCount && after.campbellDrawCount > before.campbellDrawCount);
  assert.ok(after.computeCount > before.computeCount, "Campbell was not recomputed");
  assert.notEqual(c1.fiber, c0.fiber, "fibre-sweep plot did not change");
  assert.notEqual(c1.campbell, c0.campbell, "Campbell diagram did not change");
  assert.equal(await page.locator("#fiber-value").textContent(), `${v0 + 3}°`);
  assert.equal(after.campbellSpeeds, 25, "a key press gives the full-resolution Campbell diagram");
  console.log(`sr3 page timing: Campbell after a key press (25 speeds) ${after.campbellComputeMs.toFixed(1)} ms`);
  assert.match(await page.locator("#status").textContent(), /Campbell \(\d+ speeds\): \d+\.\d ms/);
});

test("setting the slider value and dispatching input redraws both plots", async () => {
  const before = await probe();
  const c0 = await canvases();
  await page.evaluate(() => {
    const s = document.getElementById("fiber");
    s.value = "-45";
    s.dispatchEvent(new Event("input", { bubbles: true }));
  });
  await page.waitForFunction(() => window.__propflutter.fiberDeg === -45, null, { timeout: 10_000 });
  const after = await probe();
  const c1 = await canvases();
  assert.ok(after.drawCount > before.drawCount);
  assert.notEqual(c1.fiber, c0.fiber);
  assert.notEqual(c1.campbell, c0.campbell);
  assert.ok(Number.isFinite(after.lastComputeMs) && after.lastComputeMs >= 0);
  assert.match(await page.locator("#status").textContent(), /\d+\.\d ms/);
  assert.match(page.url(), /fiber=-45/);
  console.log(`sr3 page timing: Campbell preview while dragging (${after.campbellSpeeds} speeds) ${after.campbellComputeMs.toFixed(1)} ms`);
});

test("releasing the slider (change) recomputes the Campbell diagram at full resolution", async () => {
  const coarse = (await probe()).campbellSpeeds;
  const c0 = await canvases();
  await page.evaluate(() => document.getElementById("fiber").dispatchEvent(new Event("change", { bubbles: true })));
  await page.waitForFunction((n) => window.__propflutter.campbellSpeeds > n, coarse, { timeout: 10_000 });
  assert.notEqual((await canvases()).campbell, c0.campbell);
  assert.doesNotMatch(await page.locator("#status").textContent(), /preview/);
});

test("a burst of input events is coalesced into at most one update per frame", async () => {
  const before = await probe();
  await page.evaluate(() => {
    const s = document.getElementById("fiber");
    for (let v = -40; v <= 0; v++) { s.value = String(v); s.dispatchEvent(new Event("input", { bubbles: true })); }
  });
  await page.waitForFunction(() => window.__propflutter.fiberDeg === 0, null, { timeout: 10_000 });
  const after = await probe();
  assert.ok(after.drawCount - before.drawCount <= 2, `41 input events caused ${after.drawCount - before.drawCount} redraws`);
});

test("screenshot at 1280x720 (tests/browser/page.png)", async () => {
  await page.evaluate(() => {
    const s = document.getElementById("fiber");
    s.value = "23";
    s.dispatchEvent(new Event("input", { bubbles: true }));
    s.dispatchEvent(new Event("change", { bubbles: true }));
  });
  await page.waitForFunction(() => window.__propflutter.fiberDeg === 23 && window.__propflutter.campbellSpeeds === 25);
  await page.waitForFunction(() => window.__propflutter.flutter.fiberDeg === 23, null, { timeout: 30_000 });
  await page.screenshot({ path: SCREENSHOT });
});

test("changing the rotor speed of the fibre plot recomputes the fibre sweep", async () => {
  const before = await probe();
  const c0 = await canvases();
  await page.locator("#rpm").fill("0");
  await page.locator("#rpm").dispatchEvent("change");
  await page.waitForFunction((n) => window.__propflutter.computeCount > n && !window.__propflutter.busy, before.computeCount);
  assert.notEqual((await canvases()).fiber, c0.fiber);
  assert.equal((await probe()).lastError, null);
  console.log(`sr3 page timing: fibre sweep at 0 rpm ${(await probe()).sweepComputeMs.toFixed(1)} ms`);
});

test("resizing to a laptop and a narrow window redraws crisp canvases", async () => {
  for (const [w, h, name] of [[1440, 900, "laptop"], [820, 1100, "narrow"]]) {
    const before = (await probe()).drawCount;
    await page.setViewportSize({ width: w, height: h });
    await page.waitForFunction((n) => window.__propflutter.drawCount > n, before);
    const size = await page.evaluate(() => {
      const c = document.getElementById("campbell-plot");
      return { w: c.width, cw: c.clientWidth, dpr: devicePixelRatio };
    });
    assert.equal(size.w, Math.round(size.cw * size.dpr), "canvas backing store not matched to its CSS size");
    await page.screenshot({ path: path.join(here, `page-${name}.png`), fullPage: true });
  }
  await page.setViewportSize({ width: 1280, height: 720 });
});

test("goland: fibre slider disabled with a note, plots redrawn", async () => {
  const before = await probe();
  await page.selectOption("#preset", "goland");
  await page.waitForFunction(() => window.__propflutter.preset === "goland" && !window.__propflutter.busy);
  const after = await probe();
  assert.ok(after.drawCount > before.drawCount);
  assert.ok(await page.locator("#fiber").isDisabled());
  assert.ok(await page.locator("#fiber-note").isVisible());
  assert.match(await page.locator("#fiber-note").textContent(), /section properties/);
  assert.equal(after.lastError, null);
  assert.match(await page.locator("#status").textContent(), /goland/);
  // Flutter of the wing: one phase (σ slider disabled), flight speed as abscissa.
  await page.waitForFunction(() => window.__propflutter.flutter.fiberDeg !== null || window.__propflutter.flutter.error, null, { timeout: 60_000 });
  const f = await flutterProbe();
  assert.equal(f.error, null, `flutter error: ${f.error}`);
  assert.ok(await page.locator("#phase").isDisabled());
  assert.ok(await page.locator("input[name=x-axis][value=rpm]").isDisabled());
  assert.ok(await page.locator("input[name=x-axis][value=speed]").isChecked());
  assert.match(await page.locator("#flutter-onset").textContent(), /^(Flutter onset at Λ_F = 0°: M \d\.\d{3} · V \d+\.\d m\/s · \d+\.\d Hz · mode \d|No flutter in the range)/);
  console.log(`goland flutter: table ${ms(f.tableMs)}, solve ${ms(f.lastSolveMs)}; ${await page.locator("#flutter-onset").textContent()}`);
  await page.screenshot({ path: path.join(here, "page-goland.png") });
});

test("uniform-beam: slider disabled, Campbell diagram drawn", async () => {
  await page.selectOption("#preset", "uniform-beam");
  await page.waitForFunction(() => window.__propflutter.preset === "uniform-beam" && !window.__propflutter.busy);
  assert.ok(await page.locator("#fiber").isDisabled());
  assert.match(await page.locator("#status").textContent(), /Campbell \(\d+ speeds\): \d+\.\d ms/);
  assert.equal((await probe()).lastError, null);
  // The nondimensional beam has no aerodynamic model: the flutter section shows the core's message
  // in its own box (not the page's error box), or a solution if the core can give one.
  await page.waitForFunction(() => window.__propflutter.flutter.fiberDeg !== null || window.__propflutter.flutter.error, null, { timeout: 60_000 });
  const f = await flutterProbe();
  if (f.error) {
    assert.ok(await page.locator("#flutter-error").isVisible());
    assert.match(await page.locator("#flutter-onset").textContent(), /not available/);
  }
  assert.equal((await probe()).lastError, null, "a flutter failure must not use the page's error box");
  await page.screenshot({ path: path.join(here, "page-uniform-beam.png") });
});

test("an invalid case shows the core's message in the error box, not an exception", async () => {
  await page.selectOption("#preset", "sr3");
  await page.waitForFunction(() => window.__propflutter.preset === "sr3" && !window.__propflutter.busy);
  await page.locator("#case-editor summary").click();
  const text = await page.locator("#case-json").inputValue();
  const bad = JSON.parse(text);
  bad.blade.stations[3].chord = "wide";
  await page.locator("#case-json").fill(JSON.stringify(bad, null, 2));
  await page.locator("#apply-case").click();
  await page.locator("#error").waitFor({ state: "visible" });
  const msg = await page.locator("#error").textContent();
  assert.match(msg, /blade\.stations\[3\]\.chord/);
  assert.match((await probe()).lastError, /blade\.stations\[3\]\.chord/);
  // A valid edited case is accepted and clears the error.
  bad.blade.stations[3].chord = 0.11;
  await page.locator("#case-json").fill(JSON.stringify(bad));
  await page.locator("#apply-case").click();
  await page.locator("#error").waitFor({ state: "hidden" });
  await page.waitForFunction(() => window.__propflutter.preset === "custom" && !window.__propflutter.busy);
  assert.equal(await page.locator("#preset").inputValue(), "");
});

test("no uncaught page errors and no console errors", () => {
  assert.deepEqual(pageErrors, []);
  assert.deepEqual(consoleErrors, []);
});
