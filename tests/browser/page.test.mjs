// Browser test of the propflutter page: headless Debian Chromium driven by playwright-core.
//
//   PROPFLUTTER_URL=http://127.0.0.1:PORT/ node --test      (scripts/test.sh starts the server)
//
// Without PROPFLUTTER_URL the test serves the repository root itself on a free port.
// CHROMIUM overrides the browser path (default /usr/bin/chromium).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { createServer } from "node:http";
import { readFile, readdir, mkdir, stat, mkdtemp, rm } from "node:fs/promises";
import { execFileSync } from "node:child_process";
import { fileURLToPath, pathToFileURL } from "node:url";
import os from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";

const here = path.dirname(fileURLToPath(import.meta.url));
/** How long a wait on the page's state may take before the test fails: a bound for a page that never
 *  gets there, not a speed check (the slowest cold solve here takes a few seconds; a machine shared with
 *  other CPU-bound work stretches it many times). */
const SETTLE = 180_000;
const root = path.resolve(here, "..", "..");
const SCREENSHOT = path.join(here, "page.png");
// The README's screenshots are rewritten only on request (UPDATE_SCREENSHOTS=1), so that a test run
// leaves the work tree clean; otherwise they go next to this test (git-ignored).
const SHOTS = process.env.UPDATE_SCREENSHOTS ? path.join(root, "docs", "screenshots") : path.join(here, "screenshots");

let server, url, browser, page;
const pageErrors = [];
const consoleErrors = [];

/**
 * Minimal static server of folder `dir` under the URL path `prefix` (the repository root when
 * PROPFLUTTER_URL is unset; the folder of scripts/build-site.sh under a sub-path).
 */
async function serveRoot(dir = root, prefix = "/") {
  const types = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css", ".wasm": "application/wasm", ".json": "application/json" };
  const s = createServer(async (req, res) => {
    const pathname = decodeURIComponent(new URL(req.url, "http://x").pathname);
    if (!pathname.startsWith(prefix)) { res.writeHead(404).end("not found"); return; }
    const rel = "/" + pathname.slice(prefix.length);
    const file = path.join(dir, rel.endsWith("/") ? rel + "index.html" : rel);
    if (!file.startsWith(dir)) { res.writeHead(403).end(); return; }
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
/** Resize the window and wait until the page has redrawn its canvases for the new width. */
async function resizeTo(width, height) {
  const widthChanges = await page.evaluate((w) => window.innerWidth !== w, width);
  const before = await page.evaluate(() => window.__propflutter.drawCount);
  await page.setViewportSize({ width, height });
  if (widthChanges) await page.waitForFunction((n) => window.__propflutter.drawCount > n, before, { timeout: 30_000 });
  await page.waitForFunction(() => window.__propflutter.idle(), null, { timeout: 30_000 });
}
/** Two animation frames: what the page did before is painted. */
const painted = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
/** Wait until the URL (written at most every 150 ms) matches `re`. */
const urlMatches = (re) => page.waitForFunction((src) => new RegExp(src).test(location.href), re.source, { timeout: 5_000 });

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
      "--disable-component-update", "--no-first-run", "--js-flags=--expose-gc", "--enable-precise-memory-info"],
  });
  page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  page.on("pageerror", (e) => pageErrors.push(String(e)));
  page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });
  await page.goto(url);
  await page.waitForFunction(() => window.__propflutter?.ready === true, null, { timeout: SETTLE });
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
  assert.match(await page.locator("#description").textContent(), /^Stand-in geometry: SR-3 STAND-IN/);
  // First load: a "start here" line, the paper and the README, no references to notes the visitor cannot open.
  assert.match(await page.locator("#start-here").textContent(), /^Start here: drag the fibre sweep/);
  assert.ok(await page.locator("#start-here").isVisible());
  assert.match(await page.locator("header").textContent(), /Yamane & Friedmann, AIAA paper 90-1160 \(1990\)/);
  assert.match(await page.locator("footer").textContent(), /T\. Yamane and P\. P\. Friedmann, Aeroelastic tailoring analysis/);
  assert.equal(await page.locator("#readme-link").getAttribute("href"), "README.md");
  assert.equal(await page.evaluate(async () => (await fetch(new URL("README.md", location.href))).status), 200);
  assert.doesNotMatch(await page.evaluate(() => document.body.innerText), /\.md §|docs\/method/);
  assert.equal(await page.locator("#busy").evaluate((e) => e.closest("header") !== null), true, "the spinner is not in the header line");
  assert.ok(await page.locator("#fiber").isEnabled());
  assert.equal(await page.locator("label[for=fiber]").count(), 1);
  console.log(`sr3 page timing: fibre sweep ${p.sweepComputeMs.toFixed(1)} ms, Campbell ${p.campbellComputeMs.toFixed(1)} ms, draw ${p.drawMs.toFixed(1)} ms`);
});

test("flutter: the workers set up the line, then the first solution is drawn", { timeout: 200_000 }, async () => {
  // The progress bar is there while the workers set up (or already full if it was quick).
  assert.ok(await page.locator("#flutter-progress").isVisible());
  await page.waitForFunction(() => {
    const f = window.__propflutter.flutter;
    return (f.ready && f.solveCount >= 1) || f.error;
  }, null, { timeout: 180_000, polling: 250 });
  const f = await flutterProbe();
  assert.equal(f.error, null, `flutter error: ${f.error}`);
  assert.ok(f.ready && f.progress === 1);
  assert.equal(Number(await page.locator("#flutter-progress").evaluate((e) => e.value)), 1);
  assert.match(await page.locator("#flutter-progress-text").textContent(), /25 operating points × 8 phases set up in \d+\.\d+ s/);
  assert.ok(Number.isFinite(f.setupMs) && Number.isFinite(f.lastSolveMs));
  const img = await images(FLUTTER_PLOTS);
  for (const id of FLUTTER_PLOTS) assert.notEqual(img[id], await blankOf(id), `${id} is blank`);
  // Onset readout: Mach, rpm, speed, frequency, mode and σ — or no flutter in the range.
  const onset = await page.locator("#flutter-onset").textContent();
  if (f.onset) {
    assert.match(onset, /Flutter onset at Λ_F = -?\d+°: M \d\.\d{3} · \d+ rpm · V \d+\.\d m\/s · \d+\.\d Hz · mode \d \(.+\) · σ = [\d.]+° \(n = \d\)/);
    // The bands' damping and margin flags, the speed margin and the margin damping's reading, the choices.
    assert.match(onset, /Unstable bands \(\d+(, \d+ marginal: stable at the margin damping ζ_m 1\.5 %)?\): .*\(ζ -?\d+\.\d %/);
    assert.match(onset, /Speed margin of the onset -?\d+ % \(MIL-A-8870C asks \+15 %\); at the margin damping ζ_m 1\.5 % \(g 0\.03\) (the first band it leaves starts at M \d\.\d{3}|it removes every band)/);
    assert.match(onset, /structural damping ζ_s 0\.0 %/);
    assert.match(onset, /Structural damping for no flutter up to the top of the line: about ζ_s \d+\.\d % \(from the least damping ratio; the CLI verifies it\)\./);
  } else {
    assert.match(onset, /No flutter in the range \(M [\d.]+ … [\d.]+, \d+ … \d+ rpm\)/);
  }
  // Warnings of the p-k solution are listed in the page (the list is hidden when there are none).
  const warningsShown = await page.locator("#flutter-warnings").isVisible();
  assert.equal(warningsShown, f.warnings > 0);
  if (f.warnings > 0) assert.equal(await page.locator("#flutter-warnings-list li").count(), Math.min(f.warnings, 201));
  await page.waitForFunction(() => window.__propflutter.flutter.firstDrawAt !== null, null, { timeout: 30_000 });
  const firstDrawAt = await page.evaluate(() => window.__propflutter.flutter.firstDrawAt);
  const firstCurvesAt = await page.evaluate(() => window.__propflutter.flutter.firstCurvesAt);
  console.log(`flutter timing: navigation → first flutter plots drawn, cold (nothing cached) ${ms(firstDrawAt)}` +
    (firstCurvesAt === null ? "" : `; their curves (grid roots, the onset pending) ${ms(firstCurvesAt)}`));
  console.log(`flutter timing (headless Chromium, ${await page.evaluate(() => navigator.hardwareConcurrency)} cores, one flutter worker each): set-up ${ms(f.setupMs)}, first solve ${ms(f.lastSolveMs)}, ` +
    `draw of the three plots ${ms(f.lastDrawMs)}; onset: ${onset}; ${f.warnings} p-k warnings`);
});

test("tailoring map: computed row by row in the worker with a moving progress bar, then drawn", { timeout: 400_000 }, async () => {
  const seen = new Set();
  /** Rectangles of the spinner and of every caption and text block it must not cover. */
  const overlaps = () => page.evaluate(() => {
    const busy = document.getElementById("busy");
    if (busy.hidden) return null;
    const b = busy.getBoundingClientRect();
    return [...document.querySelectorAll("figcaption, #description, #start-here, .onset, .section-head")].filter((el) => {
      const r = el.getBoundingClientRect();
      return r.width > 0 && r.left < b.right && b.left < r.right && r.top < b.bottom && b.top < r.bottom;
    }).map((el) => el.id || el.className || el.tagName);
  });
  let spinnerSeen = false;
  for (let i = 0; i < 1500; i++) {
    const m = await page.evaluate(() => ({ ...window.__propflutter.map }));
    seen.add(m.rows);
    if (i % 4 === 0) {
      for (const y of [0, 700, 1400]) {
        await page.evaluate((y) => window.scrollTo(0, y), y);
        const o = await overlaps();
        if (o) { spinnerSeen = true; assert.deepEqual(o, [], "the spinner covers text"); }
      }
      await page.evaluate(() => window.scrollTo(0, 0));
    }
    if (m.done) break;
    await page.waitForTimeout(250);
  }
  const m = await page.evaluate(() => ({ ...window.__propflutter.map }));
  assert.ok(m.done, "the tailoring map did not finish");
  assert.equal(m.rows, 19);
  // The onset at the margin damping ζ_m, solved by the workers before the map (idle work): the CLI's
  // value at 30° (docs/validation.md: M 0.7059, σ 135°; one solve of every phase at once, here one
  // phase per message), and never before the lower bound the read-out gave until then.
  const fp = await flutterProbe();
  if (fp.fiberDeg === 30) {
    assert.equal(fp.marginOnset?.fiber, 30, JSON.stringify(fp.marginOnset));
    assert.ok(Math.abs(fp.marginOnset.mach - 0.7059) < 5e-4, `onset at ζ_m M ${fp.marginOnset.mach}`);
    const text = await page.locator("#flutter-onset").textContent();
    assert.match(text, /at the margin damping ζ_m 1\.5 % \(g 0\.03\) the onset is M 0\.706 \(σ 135°\), mode 1, speed margin -1[23] %\./);
    console.log(`onset at the margin damping on the page: M ${fp.marginOnset.mach.toFixed(4)} (CLI 0.7059)`);
  }
  assert.ok(seen.size >= 3, `the progress did not move row by row (${[...seen]})`);
  assert.equal(Number(await page.locator("#map-progress").evaluate((e) => e.value)), 1);
  assert.notEqual((await images(["tailoring-plot"]))["tailoring-plot"], await blankOf("tailoring-plot"));
  const csv = await page.evaluate(() => window.__propflutter.csvOf("tailoring-plot"));
  assert.match(csv, /^# propflutter .*\n# case: sr3\n# fibre sweep Λ_F: /);
  const lines = csv.trim().split("\n").filter((l) => !l.startsWith("#"));
  assert.equal(lines.length, 1 + 19 * 8, "one CSV line per fibre angle and σ");
  assert.ok(lines.slice(1).some((l) => l.split(",")[2] === ""), "no 'no flutter' cell (empty onset) in the SR-3 map");
  assert.ok(spinnerSeen, "the spinner was never seen while the map was computed");
  // −90 … 90° like the slider; the colour scale spans the onsets found; the title fits.
  assert.deepEqual([...new Set(lines.slice(1).map((l) => Number(l.split(",")[0])))], Array.from({ length: 19 }, (_, i) => -90 + 10 * i));
  const onsets = await page.evaluate(() => window.__propflutter.bundle().tailoring_map.rows.flatMap((r) => r.onset_mach.filter((m) => m != null)));
  const lo = Math.min(...onsets), hi = Math.max(...onsets), dm = hi - lo < 0.2 ? 3 : 2;
  const mapTexts = await page.evaluate(() => window.__propflutter.plotTexts("tailoring-plot"));
  assert.ok(mapTexts.includes(`colour scale: onset M ${lo.toFixed(dm)} … ${hi.toFixed(dm)}`), mapTexts.join(" | "));
  assert.ok(mapTexts.includes("title fits: Flutter-onset Mach over Λ_F and σ (19 of 19 fibre angles)"), mapTexts.join(" | "));
  // The structural damping each angle needs: the map rows' V-g estimates, max(0, ζ_s − ζ_least), drawn and in the CSV.
  await page.waitForFunction(() => window.__propflutter.idle());
  assert.notEqual((await images(["required-damping-plot"]))["required-damping-plot"], await blankOf("required-damping-plot"));
  const reqTexts = await page.evaluate(() => window.__propflutter.plotTexts("required-damping-plot"));
  assert.ok(reqTexts.includes("curve estimate: 19"), reqTexts.join(" | "));
  assert.ok(reqTexts.some((t) => /^title fits: Structural damping for no flutter up to the line's top \(19 of 19 fibre angles\)$/.test(t)), reqTexts.join(" | "));
  const req = (await page.evaluate(() => window.__propflutter.csvOf("required-damping-plot"))).trim().split("\n").filter((l) => !l.startsWith("#")).map((l) => l.split(","));
  assert.deepEqual(req[0], ["fiber_deg", "least_damping_ratio", "required_damping_estimate", "required_damping_verified"]);
  assert.equal(req.length, 1 + 19);
  for (const [f, least, est] of req.slice(1)) {
    assert.ok(Math.abs(Number(est) - Math.max(0, -Number(least))) < 1e-5, `Λ_F = ${f}: estimate ${est} for ζ_least ${least}`);
  }
  // SR-3 flutters at every angle with ζ_s = 0, so every angle needs some damping.
  assert.ok(req.slice(1).every((r) => Number(r[2]) > 0), req.join(" | "));
  // A click on a cell sets Λ_F and σ.
  await page.locator("#tailoring-plot").scrollIntoViewIfNeeded();
  const [cx, cy] = await page.evaluate(([i, j]) => {
    const c = document.getElementById("tailoring-plot"), [l, r, t, b, x0, x1, y0, y1] = window.__propflutter.plotCoords("tailoring-plot");
    const rect = c.getBoundingClientRect(), k = rect.width / c.width;
    return [rect.left + k * (l + (i - x0) / (x1 - x0) * (r - l)), rect.top + k * (t + (y1 - j) / (y1 - y0) * (b - t))];
  }, [13, 2]);
  const solves = (await flutterProbe()).solveCount;
  const mapTop = () => page.evaluate(() => document.getElementById("tailoring-plot").getBoundingClientRect().top);
  await page.mouse.click(cx, cy);
  assert.equal(await page.locator("#fiber").inputValue(), "40");
  assert.equal(await page.locator("#phase").inputValue(), "2");
  await page.waitForFunction((n) => window.__propflutter.flutter.solveCount > n && window.__propflutter.flutter.fiberDeg === 40, solves, { timeout: SETTLE });
  // The cursor (that cell's frame) is on the transparent canvas stacked over the map, the map's size and place.
  await page.waitForFunction(() => window.__propflutter.idle());
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0))));
  const cursor = await page.evaluate(([i, j]) => {
    const c = document.getElementById("tailoring-plot"), o = c.parentElement.querySelector("canvas.map-cursor");
    const a = c.getBoundingClientRect(), b = o.getBoundingClientRect();
    const [l, r, t, bt, x0, x1, y0, y1] = window.__propflutter.plotCoords("tailoring-plot");
    const px = (x) => Math.round(l + (x - x0) / (x1 - x0) * (r - l)), y = Math.round(t + (y1 - j) / (y1 - y0) * (bt - t));
    const alpha = (x) => o.getContext("2d").getImageData(x, y, 1, 1).data[3];
    return { place: [a.x - b.x, a.y - b.y, a.width - b.width, a.height - b.height], size: [o.width - c.width, o.height - c.height],
      edge: alpha(px(i - 0.5)), centre: alpha(px(i)), events: getComputedStyle(o).pointerEvents };
  }, [13, 2]);
  assert.ok(cursor.place.every((d) => Math.abs(d) < 0.5), `the cursor canvas is not over the map (${cursor.place})`);
  assert.deepEqual(cursor.size, [0, 0], "the cursor canvas has not the map's pixel size");
  assert.ok(cursor.edge > 0 && cursor.centre === 0, `no cursor frame around the clicked cell (edge alpha ${cursor.edge}, centre ${cursor.centre})`);
  assert.equal(cursor.events, "none", "the cursor canvas takes the pointer");
  // The map stays under the pointer while the texts above it change with the new solution (from
  // 40° to −70° the onset read-out, the validity box and the warnings grow: the map moved 48 px).
  const [cx2, cy2] = await page.evaluate(([i, j]) => {
    const c = document.getElementById("tailoring-plot"), [l, r, t, b, x0, x1, y0, y1] = window.__propflutter.plotCoords("tailoring-plot");
    const rect = c.getBoundingClientRect(), k = rect.width / c.width;
    return [rect.left + k * (l + (i - x0) / (x1 - x0) * (r - l)), rect.top + k * (t + (y1 - j) / (y1 - y0) * (b - t))];
  }, [2, 2]);
  const top0 = await mapTop(), solves2 = (await flutterProbe()).solveCount;
  await page.mouse.click(cx2, cy2);
  await page.waitForFunction((n) => window.__propflutter.flutter.solveCount > n && window.__propflutter.flutter.fiberDeg === -70 && window.__propflutter.idle(), solves2, { timeout: SETTLE });
  assert.ok(Math.abs((await mapTop()) - top0) < 2, `the map moved from ${top0} to ${await mapTop()} px after the click`);
  await setInput("phase", 8, ["input"]);
  console.log(`tailoring map: ${m.rows} fibre angles × 8 σ in ${ms(m.totalMs)} (last row ${ms(m.rowMs)}), progress seen at ${[...seen].join(", ")} rows`);
});

test("flutter: a fibre-slider move re-solves in the worker and redraws the frequency and damping plots", async () => {
  const before = await flutterProbe();
  const img0 = await images(FLUTTER_PLOTS);
  // An angle the workers have not solved (the map rows' angles, every 10°, and the slider's
  // neighbours solved ahead are drawn from memory: the next test).
  const v = [12, 11, 13, 14, 16, 17, 18, 19].find((x) => !before.presolved.includes(x) && x !== before.fiberDeg);
  assert.ok(v !== undefined, `no unsolved angle among 11 … 19: ${before.presolved}`);
  await setInput("fiber", v);
  await page.waitForFunction((n) => window.__propflutter.flutter.solveCount > n, before.solveCount, { timeout: 30_000 });
  const after = await flutterProbe();
  assert.equal(after.fiberDeg, v);
  const img1 = await images(FLUTTER_PLOTS);
  assert.notEqual(img1["flutter-frequency-plot"], img0["flutter-frequency-plot"], "frequency plot did not redraw");
  assert.notEqual(img1["flutter-damping-plot"], img0["flutter-damping-plot"], "damping plot did not redraw");
  assert.match(await page.locator("#flutter-onset").textContent(), new RegExp(`Λ_F = ${v}°`));
  // The curves (the grid roots) are drawn before the onset is located, once per solve.
  assert.equal(after.curvesCount - before.curvesCount, 1, "the solve's curves were not drawn first (or twice)");
  console.log(`flutter timing: full SR-3 solve after a fibre-slider move ${ms(after.lastSolveMs)} (in the worker), ` +
    `slider move (${before.fiberDeg}° → ${v}°) → plots drawn ${ms(after.lastRoundTripMs)}, draw ${ms(after.lastDrawMs)}; ` +
    `slider move → curves drawn (grid roots, the onset pending) ${ms(after.lastCurvesRoundTripMs)} (the grid stage ${ms(after.lastCurvesSolveMs)} in the worker)`);
});

test("flutter: while a solve runs only the newest fibre value is kept", async () => {
  const before = await flutterProbe();
  // Three releases in one go: each supersedes the solve sent before it (the workers drop those at
  // their next phase), so only the third is solved and drawn.
  // Angles the workers have not solved yet (they solve the slider's neighbours ahead while idle).
  const solved = new Set(before.presolved);
  const base = [11, 21, 41, 51, 61, -19, -39, -59, -79].find((b) => [0, 1, 2, 4, 6].every((d) => !solved.has(b + d)));
  assert.ok(base !== undefined, `no free angles among ${[...solved]}`);
  await page.evaluate((b) => {
    const s = document.getElementById("fiber");
    for (const v of [b, b + 1, b + 2]) { s.value = String(v); s.dispatchEvent(new Event("input", { bubbles: true })); s.dispatchEvent(new Event("change", { bubbles: true })); }
  }, base);
  await page.waitForFunction((v) => window.__propflutter.flutter.fiberDeg === v, base + 2, { timeout: 30_000 });
  await page.waitForTimeout(300);
  const after = await flutterProbe();
  assert.equal(after.solveCount - before.solveCount, 1, "stale solutions were drawn");
  assert.ok(after.droppedCount > before.droppedCount, "the superseded result was not dropped");
  assert.equal(after.fiberDeg, base + 2);
  // Issue 9: the slider moved on while a solve runs (reported, not asserted): the newest angle waits
  // for the workers' current phase, not for the whole solve of the old angle.
  const release = (v) => page.evaluate((x) => {
    const s = document.getElementById("fiber");
    s.value = String(x); s.dispatchEvent(new Event("input", { bubbles: true })); s.dispatchEvent(new Event("change", { bubbles: true }));
  }, v);
  await release(base + 4);
  await page.waitForTimeout(300);
  const moved = Date.now();
  await release(base + 6);
  await page.waitForFunction((v) => window.__propflutter.flutter.fiberDeg === v, base + 6, { timeout: 30_000 });
  const last = await flutterProbe();
  console.log(`flutter timing: slider moved on 300 ms into a solve (${base + 4}° → ${base + 6}°) → ${base + 6}° drawn ${Date.now() - moved} ms (its solve ${ms(last.lastSolveMs)})`);
});

test("flutter: a move back, or to an angle solved ahead while idle, is drawn from memory with the same solution", { timeout: 120_000 }, async () => {
  // Back to an angle solved before: the page keeps it, the same solution is drawn without a solve.
  const a = await flutterProbe();
  const from = a.fiberDeg, back = a.presolved.includes(from - 2) ? from + 1 : from - 1;
  await setInput("fiber", back);
  await page.waitForFunction((n) => window.__propflutter.flutter.solveCount > n, a.solveCount, { timeout: 30_000 });
  const b = await flutterProbe();
  await setInput("fiber", from);
  await page.waitForFunction((n) => window.__propflutter.flutter.solveCount > n, b.solveCount, { timeout: 30_000 });
  const c = await flutterProbe();
  assert.equal(c.fiberDeg, from);
  assert.ok(c.lastFromPresolved, "the move back was solved again");
  assert.deepEqual(c.onset, a.onset, "the solution drawn from memory is not the one solved there");
  assert.match(await page.locator("#flutter-onset").textContent(), new RegExp(`Λ_F = ${from}°`));
  // Idle: the workers solve the slider's neighbours ahead; a move to one is drawn from memory.
  const aheadOf = ([f, b]) => window.__propflutter.flutter.kept.find((x) => Math.abs(x - f) >= 2 && x !== b) ?? null;
  const to = await (await page.waitForFunction(aheadOf, [from, back], { timeout: 90_000, polling: 250 })).jsonValue();
  const img0 = await images(FLUTTER_PLOTS);
  await setInput("fiber", to);
  await page.waitForFunction((n) => window.__propflutter.flutter.solveCount > n, c.solveCount, { timeout: 30_000 });
  const d = await flutterProbe();
  assert.equal(d.fiberDeg, to);
  assert.ok(d.lastFromPresolved, "an angle solved ahead was solved again");
  assert.match(await page.locator("#flutter-onset").textContent(), new RegExp(`Λ_F = ${to}°`));
  assert.match(await page.locator("#flutter-progress-text").textContent(), new RegExp(`set up in [\\d.]+ s[^·]*· from memory: Λ_F = ${to}° \\(solved ahead or before\\)$`));
  assert.notEqual((await images(FLUTTER_PLOTS))["flutter-damping-plot"], img0["flutter-damping-plot"], "damping plot did not redraw");
  // A move to an angle not solved yet and at once on to a kept one: the kept one is drawn, and the
  // progress line does not keep saying that the first is being solved.
  const e0 = await flutterProbe();
  const fresh = [-89, -87, -83, -77, -71, -63].find((x) => !e0.presolved.includes(x));
  const keptAngle = e0.kept.find((x) => x !== to);
  if (fresh !== undefined && keptAngle !== undefined) {
    await page.evaluate(([a, b]) => {
      const s = document.getElementById("fiber");
      for (const v of [a, b]) { s.value = String(v); s.dispatchEvent(new Event("input", { bubbles: true })); s.dispatchEvent(new Event("change", { bubbles: true })); }
    }, [fresh, keptAngle]);
    await page.waitForFunction((n) => window.__propflutter.flutter.solveCount > n, e0.solveCount, { timeout: 30_000 });
    await page.waitForTimeout(1500);
    assert.equal((await flutterProbe()).fiberDeg, keptAngle);
    assert.match(await page.locator("#flutter-progress-text").textContent(), new RegExp(`· from memory: Λ_F = ${keptAngle}° \\(solved ahead or before\\)$`));
  }
  console.log(`flutter timing: slider move to an angle solved ahead (${from}° → ${to}°) → plots drawn ${ms(d.lastRoundTripMs)}; ` +
    `move back (${back}° → ${from}°) ${ms(c.lastRoundTripMs)}; solved by the workers so far: ${d.presolved.length} angles, kept on the page ${d.kept.length}`);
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
  // The curves keep their names (those at the line's top) when only the operating point moves.
  const names = () => page.evaluate(() => [window.__propflutter.plotTexts("flutter-frequency-plot").filter((t) => t.startsWith("curve ")),
    [...document.getElementById("allsigma-mode").options].map((o) => o.text)]);
  const names0 = await names();
  await setInput("speed", 10, ["input"]);
  await page.waitForFunction((n) => window.__propflutter.flutter.drawCount > n, p.drawCount);
  const img3 = await images(FLUTTER_PLOTS);
  assert.notEqual(img3["flutter-phase-plot"], img2["flutter-phase-plot"], "damping against σ did not change with the speed");
  assert.deepEqual(await names(), names0, "a curve was renamed by a move of the operating point");
  assert.ok(names0[0].length >= 6, `curve labels: ${names0[0]}`);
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

test("reading the plots: hover names the nearest curve, a click sets the operating point, one mode at every σ", { timeout: 200_000 }, async () => {
  await page.waitForFunction(() => window.__propflutter.flutter.solveCount > 0 && window.__propflutter.idle(), null, { timeout: 180_000 });
  const id = "flutter-damping-plot";
  await page.locator("#" + id).scrollIntoViewIfNeeded();
  /** Client coordinates of plot point (x, y) on canvas `id` (the plot area of `plot_coords`). */
  const clientOf = (id, x, y) => page.evaluate(([id, x, y]) => {
    const c = document.getElementById(id), [l, r, t, b, x0, x1, y0, y1] = window.__propflutter.plotCoords(id), rect = c.getBoundingClientRect();
    const px = l + (x - x0) / (x1 - x0) * (r - l), py = t + (y1 - y) / (y1 - y0) * (b - t);
    return [rect.left + px * rect.width / c.width, rect.top + py * rect.height / c.height];
  }, [id, x, y]);
  // The highest drawn point of the damping plot (least stable σ): hover shows its mode, σ and value.
  const top = await page.evaluate(() => {
    const f = window.__propflutter, t = f.csvOf("flutter-damping-plot").split("\n").filter((l) => l && !l.startsWith("#"));
    const cols = t[0].split(","), rows = t.slice(1).map((l) => l.split(","));
    const d = cols.length - 2, best = rows.reduce((a, r) => (Number(r[d]) > Number(a[d]) ? r : a));
    return { mach: Number(best[0]), mode: Number(best[cols.indexOf("mode")]), label: best[cols.indexOf("label")], sigma: Number(best[cols.indexOf("sigma_deg")]), value: Number(best[d]) };
  });
  const [cx, cy] = await clientOf(id, top.mach, top.value);
  await page.mouse.move(cx - 3, cy + 3); // inside the plot area (the top point may lie on its right edge)
  await page.waitForFunction(() => window.__propflutter.lastNearest?.id === "flutter-damping-plot", null, { timeout: 5000 });
  const n = (await probe()).lastNearest;
  assert.equal(n.mode, top.mode);
  assert.ok(Math.abs(n.value - top.value) <= 1e-5 * Math.max(1, Math.abs(top.value)), `nearest value ${n.value} vs ${top.value}`);
  assert.equal(n.sigma_deg, top.sigma);
  const tip = await page.locator("#tooltip").textContent();
  assert.ok(tip.startsWith(`mode ${top.mode} (${top.label}) · σ ${String(top.sigma)}°`), tip);
  assert.match(tip, /· M \d\.\d{3} · Re p \[1\/s\] -?[\d.]+/);
  // The read-out stays inside the plot's canvas, also at its right and bottom edges.
  const canvasBox = await page.locator("#" + id).boundingBox();
  const [, , , , x0, x1, y0, y1] = await page.evaluate((id) => window.__propflutter.plotCoords(id), id);
  for (const [fx, fy] of [[0.99, 0.5], [0.5, 0.01], [0.99, 0.01]]) {
    const [px, py] = await clientOf(id, x0 + fx * (x1 - x0), y0 + fy * (y1 - y0)); // near the plot area's right and bottom edges
    await page.mouse.move(px, py);
    await page.waitForFunction(() => !document.getElementById("tooltip").hidden, null, { timeout: SETTLE });
    const t = await page.locator("#tooltip").boundingBox();
    assert.ok(t.x >= canvasBox.x - 1 && t.x + t.width <= canvasBox.x + canvasBox.width + 1 && t.y + t.height <= canvasBox.y + canvasBox.height + 1,
      `the read-out at (${fx}, ${fy}) leaves the canvas: ${JSON.stringify(t)} in ${JSON.stringify(canvasBox)}`);
  }
  await page.mouse.move(cx - 3, cy + 3);
  await page.waitForFunction((t) => document.getElementById("tooltip").textContent === t, tip, { timeout: SETTLE });
  // Under a still pointer the read-out follows a new solution (here a fibre move, and back).
  const fiber0 = Number(await page.locator("#fiber").inputValue());
  for (const v of [fiber0 + 10, fiber0]) {
    await setInput("fiber", v);
    await page.waitForFunction((v) => window.__propflutter.flutter.fiberDeg === v && window.__propflutter.idle(), v, { timeout: SETTLE });
    const t = await page.locator("#tooltip").textContent();
    if (v !== fiber0) assert.notEqual(t, tip, "the read-out kept the old solution's value");
    else assert.equal(t, tip, "the read-out of the same solution changed");
  }
  // A click moves the operating point to the nearest speed (no solve).
  const before = await flutterProbe();
  const line = await page.evaluate(() => { const t = window.__propflutter.csvOf("flutter-frequency-plot").split("\n").filter((l) => l && !l.startsWith("#")); return [...new Set(t.slice(1).map((l) => Number(l.split(",")[0])))]; });
  const k = 5;
  const y = (await page.evaluate((id) => window.__propflutter.plotCoords(id), id));
  const [kx, ky] = await clientOf(id, line[k], 0.5 * (y[6] + y[7]));
  await page.mouse.click(kx, ky);
  await page.waitForFunction((k) => document.getElementById("speed").value === String(k), k, { timeout: 5000 });
  assert.match(await page.locator("#speed-value").textContent(), new RegExp(`^M ${line[k].toFixed(3)}`));
  await page.waitForFunction(() => window.__propflutter.idle());
  assert.equal((await flutterProbe()).solveCount, before.solveCount, "a click re-solved");
  // One mode at every σ (Figs. 12–13): one curve per σ, its V-g/V-f table as CSV.
  await page.locator("#flutter-allsigma-plot").scrollIntoViewIfNeeded();
  const blades = await page.evaluate(() => Number(document.getElementById("phase").max));
  assert.ok(await page.locator("#allsigma-mode").isEnabled());
  await page.selectOption("#allsigma-mode", "2");
  await page.waitForFunction(() => window.__propflutter.plotTexts("flutter-allsigma-plot").some((t) => /^Mode 2 \(\w+\) at every σ, Λ_F = -?\d+°$/.test(t)), null, { timeout: 5000 });
  const vg = await page.evaluate(() => window.__propflutter.csvOf("flutter-allsigma-plot"));
  const vrows = vg.split("\n").filter((l) => l && !l.startsWith("#"));
  assert.equal(vrows[0], "mach,rotor_speed_rpm,speed_m_s,sigma_deg,re_p_per_s,frequency_hz,converged");
  assert.equal(vrows.length - 1, blades * line.length);
  assert.match(vg, /# V-g\/V-f table of mode 2 \(\w+\) at every interblade phase σ/);
  assert.equal(new Set(vrows.slice(1).map((l) => l.split(",")[3])).size, blades);
  // Hover on the all-σ view names a σ; a click there also sets the operating point.
  const b = await page.locator("#flutter-allsigma-plot").boundingBox();
  await page.mouse.move(b.x + b.width * 0.6, b.y + b.height * 0.5);
  await page.waitForFunction(() => window.__propflutter.lastNearest?.id === "flutter-allsigma-plot", null, { timeout: 5000 });
  assert.equal((await probe()).lastNearest.mode, 2);
  assert.match(await page.locator("#tooltip").textContent(), /^mode 2 \(\w+\) · σ \d+(\.\d)?° · M /);
  await page.mouse.move(0, 0);
});

test("teaching panel: C′(k) and the section coefficients against σ are drawn and follow their inputs", async () => {
  const t0 = await page.evaluate(() => ({ ...window.__propflutter.teaching }));
  assert.equal(t0.error, null, `teaching panel error: ${t0.error}`);
  assert.ok(t0.liftDrawCount >= 1 && t0.sectionDrawCount >= 1);
  const img0 = await images(TEACHING_PLOTS);
  for (const id of TEACHING_PLOTS) assert.notEqual(img0[id], await blankOf(id), `${id} is blank`);
  assert.ok((await page.locator("#sec-radius option").count()) >= 2, "no stations in the radius selector");
  // r/R against the blade's tip radius (the last station lies inboard of it): the tip strip is 1.00.
  const rr = (await page.locator("#sec-radius option").allTextContents()).map((t) => Number(t.match(/\(r\/R (\d\.\d\d)\)$/)[1]));
  assert.equal(Math.max(...rr), 1, `r/R of the strips: ${rr}`);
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

test("teaching panel: the Mach inputs, M_eff and stagger explained; selector and title agree; errors name the section; typing updates", { timeout: SETTLE }, async () => {
  await page.locator("#teaching-title").scrollIntoViewIfNeeded();
  assert.match(await page.locator("#teaching-explain").textContent(), /Two Mach numbers\..*isolated airfoil.*flight Mach.*M_eff = M₀ cos Λ.*stagger.*s\/c/s);
  const n = await page.locator("#sec-radius option").count();
  assert.ok(n >= 3);
  await page.selectOption("#sec-radius", { index: 2 });
  const r = (await page.locator("#sec-radius option:checked").textContent()).match(/^r = (\d+\.\d{3}) m \(r\/R \d\.\d\d\)$/)[1];
  await page.waitForFunction((r) => window.__propflutter.plotTexts("section-plot").some((t) => t.startsWith(`Section r = ${r} m:`)), r, { timeout: 30_000 });
  assert.match(await page.locator("#section-readout").textContent(),
    new RegExp(`^At section 3 of ${n}, r = ${r} m \\(r/R [\\d.]+\\) and flight Mach \\d\\.\\d\\d: M_eff = \\d\\.\\d{3}, stagger ξ = -?\\d+\\.\\d°, s/c = \\d+\\.\\d\\d\\.$`));
  // Typing (input events, no change) updates the section, debounced.
  const before = (await probe()).teaching.sectionDrawCount;
  await page.locator("#sec-mach").fill("0.6");
  await page.waitForFunction((n) => window.__propflutter.teaching.sectionDrawCount > n && /flight Mach 0\.60:/.test(document.getElementById("section-readout").textContent), before, { timeout: 30_000 });
  // An error names the selected section.
  await page.locator("#sec-k").fill("-1");
  await page.locator("#teaching-error").waitFor({ state: "visible", timeout: 30_000 });
  assert.match(await page.locator("#teaching-error").textContent(), new RegExp(`^Section coefficients at section 3 of ${n}, r = ${r} m .*: invalid input \`k\``));
  // An emptied box is no value (it was read as k = 0).
  await page.locator("#sec-k").fill("");
  await page.waitForFunction(() => document.getElementById("teaching-error").textContent === "Section coefficients: k: enter a number", null, { timeout: 30_000 });
  await page.locator("#sec-k").fill("0.2");
  await page.locator("#sec-mach").fill("0.8");
  await page.locator("#teaching-error").waitFor({ state: "hidden", timeout: 30_000 });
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
  await urlMatches(/fiber=-45/);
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
  // Each plot is drawn from the newest result only; the worker calls are coalesced (one in flight, one waiting).
  assert.ok(after.campbellDrawCount - before.campbellDrawCount <= 2, `41 input events caused ${after.campbellDrawCount - before.campbellDrawCount} Campbell redraws`);
  assert.ok(after.computeCount - before.computeCount <= 3, `41 input events caused ${after.computeCount - before.computeCount} Campbell computations`);
  assert.ok(after.fiberDrawCount - before.fiberDrawCount <= 3, `41 input events caused ${after.fiberDrawCount - before.fiberDrawCount} fibre-plot redraws`);
});

test("mode shapes: four modes along the span with their coupling, following the fibre slider; animation", async () => {
  await page.waitForFunction(() => window.__propflutter.shapes.drawCount >= 1, null, { timeout: 30_000 });
  let sh = await page.evaluate(() => ({ ...window.__propflutter.shapes }));
  assert.equal(sh.couplings.length, 4);
  for (const c of sh.couplings) assert.ok(Number.isFinite(c) && c >= 0 && c <= 0.5, `coupling ${c}`);
  assert.match(await page.locator("#shapes-note").textContent(), /mode 1 \(\w+\) \d\.\d\de[-+]\d+/);
  const img0 = (await images(["shapes-plot"]))["shapes-plot"];
  assert.notEqual(img0, await blankOf("shapes-plot"));
  const v = Number(await page.locator("#fiber").inputValue()) === 45 ? 40 : 45;
  await setInput("fiber", v);
  await page.waitForFunction((v) => window.__propflutter.shapes.fiberDeg === v, v, { timeout: 30_000 });
  assert.notEqual((await images(["shapes-plot"]))["shapes-plot"], img0, "the mode shapes did not follow the fibre sweep");
  await page.locator("#animate").check();
  const f0 = (await page.evaluate(() => window.__propflutter.shapes.frames));
  await page.waitForFunction((n) => window.__propflutter.shapes.frames >= n + 3, f0, { timeout: 30_000 }); // the animation runs
  await urlMatches(/anim=1/);
  await page.locator("#animate").uncheck();
  sh = await page.evaluate(() => ({ ...window.__propflutter.shapes }));
  console.log(`mode shapes: computed in ${ms(sh.ms)} (worker), couplings ${sh.couplings.map((c) => c.toExponential(2)).join(", ")}`);
});

test("one mode, one name: the fibre plot, the Campbell diagram, the mode shapes and their CSVs name a mode alike", { timeout: 180_000 }, async () => {
  // On sr3 already (choosing it again would reload the case and restart the tailoring map).
  assert.equal((await probe()).preset, "sr3");
  await page.waitForFunction(() => !window.__propflutter.busy, null, { timeout: SETTLE });
  // The slider on a computed fibre angle, the rotor speed on a Campbell point (0 … 10 000 rpm in 24 steps).
  const rpm0 = await page.locator("#rpm").inputValue();
  await setInput("fiber", 30);
  await page.locator("#rpm").fill("8750");
  await page.locator("#rpm").dispatchEvent("change");
  await page.waitForFunction(() => {
    const f = window.__propflutter, b = f.bundle();
    return !f.busy && f.idle() && b.mode_shapes?.fiber_deg === 30 && b.mode_shapes.rpm === 8750 && b.fiber_sweep?.rpm === 8750 &&
      b.campbell?.fiber_deg === 30 && b.campbell.rpm.length === 25 && f.fiberDeg === 30;
  }, null, { timeout: SETTLE });
  await page.waitForFunction(() => window.__propflutter.idle());
  const data = await page.evaluate(() => {
    const f = window.__propflutter, rows = (id) => f.csvOf(id).split("\n").filter((l) => l && !l.startsWith("#")).map((l) => l.split(","));
    return { shapes: f.bundle().mode_shapes.modes.map((m) => ({ label: m.label, f: m.frequency_hz })), fiber: rows("fiber-plot"), campbell: rows("campbell-plot"),
      fiberTexts: f.plotTexts("fiber-plot"), campbellTexts: f.plotTexts("campbell-plot"), shapeTexts: f.plotTexts("shapes-plot") };
  });
  /** The name a CSV gives the mode of frequency f in its row whose first cell is x. */
  const nameIn = (rows, x, f) => {
    const row = rows.find((r, i) => i > 0 && Number(r[0]) === x);
    const k = row.findIndex((v, j) => j > 0 && Math.abs(Number(v) - f) <= 2e-5 * f);
    return k > 0 ? rows[0][k].match(/^mode\d+_(\w+?)_hz$/)[1] : null;
  };
  let compared = 0;
  for (const m of data.shapes) {
    assert.ok(data.shapeTexts.some((t) => t.includes(`(${m.label})`)), `shape title without ${m.label}`);
    for (const [what, rows, x, texts] of [["fibre plot", data.fiber, 30, data.fiberTexts], ["Campbell diagram", data.campbell, 8750, data.campbellTexts]]) {
      const name = nameIn(rows, x, m.f);
      if (name == null) continue;
      assert.equal(name, m.label, `the ${m.f.toFixed(1)} Hz mode is ${m.label} in the mode shapes but ${name} in the ${what} CSV`);
      assert.ok(texts.includes(`curve ${m.label}`), `the ${what} does not label a curve ${m.label}`);
      compared += 1;
    }
  }
  assert.ok(compared >= 6, `only ${compared} names compared`);
  // At another angle the fibre plot's names follow the slider (the curve labels drawn are those at the slider).
  await setInput("fiber", -60);
  await page.waitForFunction(() => window.__propflutter.fiberDeg === -60 && window.__propflutter.idle() && window.__propflutter.bundle().mode_shapes?.fiber_deg === -60, null, { timeout: SETTLE });
  const at60 = await page.evaluate(() => {
    const f = window.__propflutter, rows = f.csvOf("fiber-plot").split("\n").filter((l) => l && !l.startsWith("#")).map((l) => l.split(","));
    return { shapes: f.bundle().mode_shapes.modes.map((m) => ({ label: m.label, f: m.frequency_hz })), rows };
  });
  for (const m of at60.shapes) {
    const name = nameIn(at60.rows, -60, m.f);
    if (name != null) assert.equal(name, m.label, `at −60°: ${m.label} in the shapes, ${name} in the fibre CSV`);
  }
  // Back to the rotor speed and 30°, and wait for its flutter solution, so that the next test starts settled.
  const n0 = (await probe()).computeCount;
  await page.locator("#rpm").fill(rpm0);
  await page.locator("#rpm").dispatchEvent("change");
  await page.waitForFunction((n) => window.__propflutter.computeCount > n && !window.__propflutter.busy, n0);
  const solves = (await flutterProbe()).solveCount;
  await setInput("fiber", 30);
  await page.waitForFunction((n) => window.__propflutter.fiberDeg === 30 && window.__propflutter.flutter.solveCount > n &&
    window.__propflutter.flutter.fiberDeg === 30 && window.__propflutter.idle(), solves, { timeout: 120_000 });
});

test("units: rad/s, damping ratio and hover read-outs", async () => {
  const f0 = await flutterProbe();
  const img0 = await images(FLUTTER_PLOTS);
  await page.locator("input[name=u-damp][value=ratio]").check();
  await page.waitForFunction((n) => window.__propflutter.flutter.drawCount > n, f0.drawCount);
  const img1 = await images(FLUTTER_PLOTS);
  assert.notEqual(img1["flutter-damping-plot"], img0["flutter-damping-plot"], "damping ratio not drawn");
  // Captions and the texts drawn in the plots follow the units (the core's unit texts).
  const caps = () => page.evaluate(() => Object.fromEntries(["fiber-caption", "campbell-caption", "flutter-frequency-caption", "flutter-damping-caption",
    "flutter-phase-caption", "rpm-label"].map((id) => [id, document.getElementById(id).textContent])));
  const texts = (id) => page.evaluate((id) => window.__propflutter.plotTexts(id).join(" | "), id);
  let cap = await caps();
  assert.match(cap["flutter-damping-caption"], /Damping ratio ζ = −Re p\/\|p\| \[–\].*ζ < 0: unstable/);
  assert.match(cap["flutter-phase-caption"], /^Damping ratio ζ = −Re p\/\|p\|/);
  assert.doesNotMatch(cap["flutter-damping-caption"] + cap["flutter-phase-caption"], /Re p \[1\/s\]/);
  assert.match(await texts("flutter-damping-plot"), /Damping ratio ζ = −Re p\/\|p\| \[–\].*ζ < 0: unstable/);
  assert.match(await texts("flutter-phase-plot"), /Damping ratio ζ/);
  const rpm0 = Number(await page.locator("#rpm").inputValue());
  assert.match(cap["rpm-label"], /\[rpm\]$/);
  const camp0 = (await canvases()).campbell;
  const cd = (await probe()).campbellDrawCount;
  await page.locator("input[name=u-rotor][value='rad/s']").check();
  await page.locator("input[name=u-freq][value='rad/s']").check();
  await page.waitForFunction((n) => window.__propflutter.campbellDrawCount >= n + 2, cd);
  assert.notEqual((await canvases()).campbell, camp0, "the Campbell diagram did not change units");
  assert.match(await page.locator("#speed-value").textContent(), /rad\/s/);
  await page.waitForFunction((n) => window.__propflutter.flutter.drawCount > n, (await flutterProbe()).drawCount - 1);
  await page.waitForFunction(() => window.__propflutter.idle());
  cap = await caps();
  assert.match(cap["rpm-label"], /\[rad\/s\]$/);
  assert.ok(Math.abs(Number(await page.locator("#rpm").inputValue()) - rpm0 * Math.PI / 30) < 0.06, "the rotor-speed box is not in rad/s");
  assert.match(cap["fiber-caption"], /^Natural frequencies \[rad\/s\]/);
  assert.match(cap["campbell-caption"], /frequencies \[rad\/s\] against rotor speed \[rad\/s\], with engine-order lines ω = n·Ω/);
  assert.match(cap["flutter-frequency-caption"], /Im p \[rad\/s\]/);
  for (const id of FLUTTER_PLOTS) assert.doesNotMatch(await texts(id), /Hz|rpm/, `${id} still shows Hz or rpm`);
  assert.match(await texts("flutter-phase-plot"), /^Damping vs σ at M \d\.\d{3}, \d+\.\d rad\/s/);
  assert.match(await texts("flutter-frequency-plot"), /Frequency ω \[rad\/s\]/);
  if ((await flutterProbe()).onset) assert.match(await texts("flutter-damping-plot"), /flutter M \d\.\d{3}, \d+ rad\/s/);
  assert.match(await texts("campbell-plot"), /Rotor speed Ω \[rad\/s\].*Frequency ω \[rad\/s\]/);
  // The structural figures' CSVs follow the units too (they stayed in Hz and rpm).
  const exp = await page.evaluate(() => ["fiber-plot", "campbell-plot", "shapes-plot"].map((id) => window.__propflutter.csvOf(id)));
  const firstRow = (t) => t.split("\n").find((l) => l && !l.startsWith("#"));
  assert.match(firstRow(exp[0]), /^fiber_deg(,mode\d+_\w+_rad_s)+$/);
  assert.match(exp[0], /# units: fibre sweep deg, frequencies rad\/s/);
  assert.match(firstRow(exp[1]), /^rotor_speed_rad_s(,mode\d+_\w+_rad_s)+$/);
  assert.match(exp[2], /# rotor speed: \d+\.\d rad\/s/);
  for (const t of exp) assert.doesNotMatch(t, /Hz|rpm|_hz/, "a structural CSV in Hz or rpm");
  // The V-g convention: g = 2 Re p/|p|, positive unstable.
  let fd = (await flutterProbe()).drawCount;
  await page.locator("input[name=u-damp][value=g]").check();
  await page.waitForFunction((n) => window.__propflutter.flutter.drawCount > n, fd);
  cap = await caps();
  assert.match(cap["flutter-damping-caption"], /^Damping g = 2 Re p\/\|p\| \[–\] \(NASTRAN V-g convention: g > 0: unstable, flutter is an upward crossing of zero\)/);
  assert.match(await texts("flutter-damping-plot"), /Damping g = 2 Re p\/\|p\| \[–\].*g > 0: unstable/);
  await urlMatches(/damp=g/);
  fd = (await flutterProbe()).drawCount;
  await page.locator("input[name=u-damp][value=ratio]").check();
  await page.waitForFunction((n) => window.__propflutter.flutter.drawCount > n, fd);
  if ((await flutterProbe()).onset) assert.match(await page.locator("#flutter-onset").textContent(), /\d+\.\d rad\/s · .* \d+ rad\/s · mode/);
  await urlMatches(/rotor=rad(%2F|\/)s/);
  await urlMatches(/damp=ratio/);
  // Hover read-out over the damping plot.
  await page.waitForFunction(() => !document.querySelector("#busy") || true);
  const box = await page.locator("#flutter-damping-plot").boundingBox();
  await page.locator("#flutter-damping-plot").scrollIntoViewIfNeeded();
  const b2 = await page.locator("#flutter-damping-plot").boundingBox();
  await page.mouse.move(b2.x + b2.width * 0.5, b2.y + b2.height * 0.5);
  await page.locator("#tooltip").waitFor({ state: "visible", timeout: 5000 });
  assert.match(await page.locator("#tooltip").textContent(), /^mode \d \(\w+\) · σ \d+(\.\d)?° · M \d\.\d+ · ζ -?[\d.e-]+/);
  await page.locator("#tailoring-plot").scrollIntoViewIfNeeded();
  const b3 = await page.locator("#tailoring-plot").boundingBox();
  await page.mouse.move(b3.x + b3.width * 0.4, b3.y + b3.height * 0.4);
  await page.waitForFunction(() => /Λ_F = -?\d+°, σ = \d+°: (onset M|no flutter)/.test(document.getElementById("tooltip").textContent));
  console.log(`hover read-out over the tailoring map: “${await page.evaluate(() => window.__propflutter.lastHover)}”`);
  void box;
  for (const [n, v] of [["u-damp", "re_p"], ["u-rotor", "rpm"], ["u-freq", "hz"]]) await page.locator(`input[name=${n}][value='${v}']`).check();
  await page.mouse.move(1, 1);
  cap = await caps();
  assert.match(cap["fiber-caption"], /^Natural frequencies \[Hz\]/);
  assert.match(cap["flutter-damping-caption"], /^Damping Re p \[1\/s\] \(Re p > 0: unstable\)/);
  assert.equal(Number(await page.locator("#rpm").inputValue()), rpm0);
});

test("the URL keeps the view: a link reproduces it", async () => {
  await setInput("fiber", 33);
  await setInput("phase", 3, ["input"]);
  await setInput("speed", 12, ["input"]);
  await page.locator("input[name=x-axis][value=speed]").check();
  await page.locator("input[name=u-damp][value=ratio]").check();
  await setInput("ld-mach", 0.3, ["input"]);
  await page.waitForFunction(() => window.__propflutter.flutter.fiberDeg === 33 && !document.getElementById("allsigma-mode").disabled, null, { timeout: SETTLE });
  await page.selectOption("#allsigma-mode", "3");
  const rpm0 = await page.locator("#rpm").inputValue();
  const cc = (await probe()).computeCount;
  await page.locator("#rpm").fill("7000");
  await page.locator("#rpm").dispatchEvent("change");
  await page.waitForFunction((n) => window.__propflutter.computeCount > n && !window.__propflutter.busy, cc);
  await page.waitForFunction(() => /fiber=33/.test(location.hash) && /ldm=0\.3/.test(location.hash) && /rpm=7000/.test(location.hash) && /mode=3/.test(location.hash));
  const link = page.url();
  assert.match(link, /preset=sr3/);
  assert.match(link, /phase=3/);
  assert.match(link, /speed=12/);
  assert.match(link, /x=speed/);
  const p2 = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  const errs = [];
  p2.on("pageerror", (e) => errs.push(String(e)));
  await p2.goto(link);
  // Restored when the flutter solution at 33° is shown (the all-σ mode needs its modes) and the page has
  // written its URL back.
  await p2.waitForFunction(() => { const f = window.__propflutter; return f?.ready === true && !f.busy && f.flutter.fiberDeg === 33 &&
    f.flutter.verdict != null && f.flutter.verdict !== "pending" && !document.getElementById("allsigma-mode").disabled; }, null, { timeout: 180_000 });
  await p2.waitForFunction((h) => location.hash === h, "#" + link.split("#")[1], { timeout: 30_000 }).catch(() => {});
  const v = await p2.evaluate(() => ({
    fiber: document.getElementById("fiber").value, phase: document.getElementById("phase").value, speed: document.getElementById("speed").value,
    x: document.querySelector("input[name=x-axis]:checked").value, damp: document.querySelector("input[name=u-damp]:checked").value,
    ldm: document.getElementById("ld-mach").value, fiberLabel: document.getElementById("fiber-value").textContent, hash: location.hash,
    rpm: document.getElementById("rpm").value, mode: document.getElementById("allsigma-mode").value,
  }));
  assert.deepEqual([v.fiber, v.phase, v.speed, v.x, v.damp, v.ldm, v.fiberLabel, v.rpm, v.mode], ["33", "3", "12", "speed", "ratio", "0.3", "33°", "7000", "3"]);
  assert.equal("#" + link.split("#")[1], v.hash, "the restored page writes the same URL");
  // A link the page cannot follow whole says what it did instead.
  await p2.goto(link.split("#")[0] + "#preset=foo&fiber=200");
  await p2.reload();
  await p2.waitForFunction(() => window.__propflutter?.ready === true && !window.__propflutter.busy, null, { timeout: SETTLE });
  assert.equal(await p2.locator("#fiber").inputValue(), "90");
  assert.match(await p2.locator("#link-note").textContent(), /^The link was read as far as it could be: its case “foo” is not a preset \(sr3, .*\): showing sr3; its fibre sweep 200° is outside −90 … 90°: shown at 90°\.$/);
  await p2.close();
  assert.deepEqual(errs, []);
  // Back to the defaults for the later tests.
  await page.locator("input[name=x-axis][value=mach]").check();
  await page.locator("input[name=u-damp][value=re_p]").check();
  await setInput("phase", 8, ["input"]);
  await setInput("speed", 24, ["input"]);
  await setInput("ld-mach", 0.5, ["input"]);
  await page.waitForFunction(() => !window.__propflutter.busy && window.__propflutter.idle(), null, { timeout: SETTLE });
  const cc2 = (await probe()).computeCount;
  await page.locator("#rpm").fill(rpm0);
  await page.locator("#rpm").dispatchEvent("change");
  await page.waitForFunction((n) => window.__propflutter.computeCount > n && !window.__propflutter.busy, cc2);
});

test("the first load: the panels below say they wait for the flutter solution, and a unit chosen meanwhile counts", async () => {
  const p3 = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  const errs = [];
  p3.on("pageerror", (e) => errs.push(String(e)));
  await p3.goto(url);
  const texts = (id) => p3.evaluate((id) => window.__propflutter.plotTexts(id).join(" "), id);
  // While the flutter solution is computed (about 2 s here), the panels below say what they wait for.
  const waitingNote = (id) => document.getElementById(id).closest("figure").getAttribute("data-waiting") ?? "";
  await p3.waitForFunction(() => {
    const p = window.__propflutter, w = document.getElementById("fiber-plot").closest("figure").getAttribute("data-waiting") ?? "";
    return p?.flutter && (w.startsWith("Waiting for the flutter solution") || p.flutter.firstDrawAt !== null);
  }, null, { timeout: 30_000 });
  const early = await p3.evaluate(() => window.__propflutter.flutter.firstDrawAt === null);
  assert.ok(early, "the flutter solution came before the waiting note could be seen");
  assert.match(await p3.evaluate(waitingNote, "campbell-plot"), /^Waiting for the flutter solution: the natural frequencies/);
  await p3.locator("input[name=u-freq][value='rad/s']").check();
  await p3.waitForFunction(() => { const f = window.__propflutter; return f.ready && !f.busy && f.flutter.firstDrawAt !== null && f.idle(); }, null, { timeout: SETTLE });
  assert.equal(await p3.evaluate(waitingNote, "fiber-plot"), "", "the waiting note stayed");
  assert.match(await texts("fiber-plot"), /rad\/s/, "the unit chosen during the load was lost");
  assert.match(await texts("flutter-frequency-plot"), /rad\/s/);
  assert.match(await p3.locator("#status").textContent(), /fibre sweep \(\d+ points\): \d+\.\d ms/);
  await p3.close();
  assert.deepEqual(errs, []);
});

test("a reload draws the slider's angle from the earlier visit at once, then the workers' same solution; other builds' entries are dropped", async () => {
  const p5 = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  const errs = [];
  p5.on("pageerror", (e) => errs.push(String(e)));
  await p5.goto(url);
  await p5.waitForFunction(() => window.__propflutter?.ready && !window.__propflutter.busy && window.__propflutter.flutter.firstDrawAt !== null, null, { timeout: SETTLE });
  const first = await p5.evaluate(() => ({ fiber: window.__propflutter.flutter.fiberDeg, onset: window.__propflutter.flutter.onset, at: window.__propflutter.flutter.firstDrawAt }));
  assert.equal((await p5.evaluate(() => window.__propflutter.flutter.fromStorage)), false, "a first visit has nothing stored");
  // An entry of another build, which the page must never read.
  await p5.evaluate(() => new Promise((ok, fail) => {
    const r = indexedDB.open("propflutter", 2);
    r.onsuccess = () => { const tx = r.result.transaction("solutions", "readwrite"); tx.objectStore("solutions").put({ fiber: 0, solution: null, at: 0 }, "0000000000000000|other|0"); tx.oncomplete = ok; tx.onerror = () => fail(tx.error); };
    r.onerror = () => fail(r.error);
  }));
  // The slider's solution is written for a later visit.
  await p5.waitForFunction((f) => window.__propflutter.flutter.stored.some((e) => e.fiber === f), first.fiber, { timeout: 30_000 });
  const presetKey = await p5.evaluate((f) => window.__propflutter.flutter.stored.find((e) => e.fiber === f).key, first.fiber);
  await p5.reload();
  await p5.waitForFunction(() => window.__propflutter?.flutter?.fromStorage === true && window.__propflutter.flutter.firstDrawAt !== null, null, { timeout: 30_000 });
  const stored = await p5.evaluate(() => ({ fiber: window.__propflutter.flutter.fiberDeg, onset: window.__propflutter.flutter.onset, at: window.__propflutter.flutter.firstDrawAt, note: document.getElementById("flutter-progress-text").textContent }));
  assert.equal(stored.fiber, first.fiber);
  assert.deepEqual(stored.onset, first.onset);
  assert.match(stored.note, /· kept from before at Λ_F = \d+° \(the workers solve it again\)$/);
  // The workers' set-up rewrites the progress line: the note stays while the stored solution is shown.
  await p5.waitForFunction(() => window.__propflutter.flutter.ready || !window.__propflutter.flutter.fromStorage, null, { timeout: 30_000 });
  if (await p5.evaluate(() => window.__propflutter.flutter.fromStorage)) {
    assert.match(await p5.locator("#flutter-progress-text").textContent(), /· kept from before at Λ_F/);
  }
  console.log(`flutter timing: reload → the slider's angle drawn from the earlier visit ${stored.at.toFixed(0)} ms after navigation (the first visit: ${first.at.toFixed(0)} ms)`);
  // The workers' own solution follows, and is the same.
  await p5.waitForFunction(() => window.__propflutter.flutter.fromStorage === false && window.__propflutter.flutter.solveCount > 0, null, { timeout: SETTLE });
  assert.deepEqual(await p5.evaluate(() => window.__propflutter.flutter.onset), first.onset);
  const keys = await p5.evaluate(() => new Promise((ok) => { const r = indexedDB.open("propflutter", 2); r.onsuccess = () => { const q = r.result.transaction("solutions").objectStore("solutions").getAllKeys(); q.onsuccess = () => ok(q.result.map(String)); }; }));
  assert.ok(!keys.some((k) => k.startsWith("0000000000000000|")), "an entry of another build was kept");
  assert.ok(keys.length >= 1 && keys.length <= 60, `${keys.length} entries`);
  // A what-if is found again after a reload (the link's case, read back, is the case applied).
  await p5.locator("#design summary").click();
  await p5.selectOption("#d-material", "glass_epoxy");
  const n0 = await p5.evaluate(() => window.__propflutter.flutter.solveCount);
  await p5.locator("#d-apply").click();
  await p5.waitForFunction((n) => { const f = window.__propflutter; return f.preset === "custom" && !f.busy && f.flutter.solveCount > n && /&case=/.test(location.hash); }, n0, { timeout: SETTLE });
  const whatIf = await p5.evaluate(() => window.__propflutter.flutter.onset);
  // The what-if's solution (another case key than the preset's) is written, and its link too.
  await p5.waitForFunction((k) => { const f = window.__propflutter.flutter; return f.stored.some((e) => e.key !== k && e.fiber === f.fiberDeg) && !window.__propflutter.hashPending; }, presetKey, { timeout: 30_000 });
  await p5.reload();
  await p5.waitForFunction(() => window.__propflutter?.flutter?.fromStorage === true, null, { timeout: 30_000 });
  assert.deepEqual(await p5.evaluate(() => window.__propflutter.flutter.onset), whatIf);
  await p5.close();
  assert.deepEqual(errs, []);
});

test("exports: PNG and CSV of a plot, JSON and CSV bundles, the case file", async () => {
  const got = async (click) => {
    const [d] = await Promise.all([page.waitForEvent("download"), click()]);
    const file = await d.path();
    return { name: d.suggestedFilename(), text: await readFile(file, "utf8").catch(() => ""), size: (await stat(file)).size, file };
  };
  const fiber = Number(await page.locator("#fiber").inputValue());
  // Settled: the flutter solution, the fibre sweep (recomputed after the URL test's rotor speed) and the map.
  await page.waitForFunction((v) => { const f = window.__propflutter; return f.flutter.fiberDeg === v && f.fiberDeg === v && f.idle() && !f.busy && f.bundle().fiber_sweep && f.map.done; }, fiber, { timeout: 120_000 });
  const png = await got(() => page.locator("#flutter-damping-plot").locator("xpath=..").locator("button[data-export=png]").click());
  assert.equal(png.name, `sr3-flutter-damping-plot-LF${fiber}-least-stable.png`);
  const head = await readFile(png.file);
  assert.equal(head.subarray(1, 4).toString(), "PNG");
  // Twice the on-screen size, for slides (IHDR width and height).
  const css = await page.evaluate(() => { const c = document.getElementById("flutter-damping-plot"); return [c.clientWidth, c.clientHeight, c.width]; });
  assert.deepEqual([head.readUInt32BE(16), head.readUInt32BE(20)], [2 * css[0], 2 * css[1]]);
  assert.equal(css[2], Math.round(css[0] * await page.evaluate(() => devicePixelRatio)), "the canvas was not drawn back at screen size");
  // SVG: the same figure drawn again by the core as a vector document, with the plot's texts.
  const svg = await got(() => page.locator("#flutter-damping-plot").locator("xpath=..").locator("button[data-export=svg]").click());
  assert.equal(svg.name, `sr3-flutter-damping-plot-LF${fiber}-least-stable.svg`);
  assert.match(svg.text, /^<svg[^>]* width="\d+" height="\d+"/);
  const texts = await page.evaluate(() => window.__propflutter.plotTexts("flutter-damping-plot"));
  for (const t of texts.slice(0, 3)) assert.ok(svg.text.includes(t.replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;")), `“${t}” is not in the SVG`);
  const svgs = await page.evaluate(() => [...document.querySelectorAll("button[data-export=svg]")].length);
  assert.equal(svgs, 11, "one SVG button per plot");
  /** '#' comment lines and the table of a CSV. */
  const parse = (text) => { const lines = text.trimEnd().split("\n"); return { meta: lines.filter((l) => l.startsWith("#")), table: lines.filter((l) => !l.startsWith("#")) }; };
  /** At most 6 significant digits in every number of a table. */
  const sixDigits = (table) => table.slice(1).every((l) => l.split(",").every((cell) => !/^-?[\d.]+(e[-+]?\d+)?$/.test(cell) ||
    cell.replace(/^-/, "").replace(/e.*$/, "").replace(".", "").replace(/^0+/, "").length <= 6));
  const c = await got(() => page.locator("#campbell-plot").locator("xpath=..").locator("button[data-export=csv]").click());
  assert.equal(c.name, `sr3-campbell-plot-LF${fiber}.csv`);
  let t = parse(c.text);
  assert.ok(c.text.startsWith("# propflutter "), "the CSV does not start with its '#' header");
  assert.ok(t.meta.includes("# case: sr3") && t.meta.includes(`# fibre sweep Λ_F: ${fiber} deg`), t.meta.join("\n"));
  assert.ok(t.meta.some((l) => /^# units: rotor speed rpm, frequencies Hz/.test(l)));
  assert.match(t.table[0], /^rotor_speed_rpm,mode1_/); // named as the flutter CSVs name the rotor speed
  assert.ok(sixDigits(t.table), "more than 6 significant digits in the Campbell CSV");
  const rpmTop = Number(await page.locator("#rpm").inputValue());
  // The CLI writes the same table (one writer in the core, figures::tables): `campbell --csv` on the
  // same case, fibre sweep, speeds and marked rotor speed gives the same lines below its '#' header.
  const cb = await page.evaluate(() => window.__propflutter.bundle().campbell);
  const cli = path.join(root, "target", "release", "propflutter");
  const cliCsv = execFileSync(cli, ["campbell", "--preset", "sr3", "--fiber-deg", String(cb.fiber_deg), "--rpm-max", String(cb.rpm[cb.rpm.length - 1]),
    "--steps", String(cb.rpm.length - 1), "--rpm", String(rpmTop), "--csv"], { encoding: "utf8" });
  assert.deepEqual(parse(cliCsv).table, t.table, "the CLI's campbell --csv differs from the page's Campbell CSV");
  // The three flutter CSVs: each what its plot draws.
  const fq = await got(() => page.locator("#flutter-frequency-plot").locator("xpath=..").locator("button[data-export=csv]").click());
  const dm = await got(() => page.locator("#flutter-damping-plot").locator("xpath=..").locator("button[data-export=csv]").click());
  const ph = await got(() => page.locator("#flutter-phase-plot").locator("xpath=..").locator("button[data-export=csv]").click());
  assert.equal(fq.name, `sr3-flutter-frequency-plot-LF${fiber}-least-stable.csv`);
  assert.equal(dm.name, `sr3-flutter-damping-plot-LF${fiber}-least-stable.csv`);
  assert.equal(ph.name, `sr3-flutter-phase-plot-LF${fiber}-M0.800-${rpmTop}rpm.csv`);
  t = parse(fq.text);
  assert.equal(t.table[0], "mach,rotor_speed_rpm,speed_m_s,mode,label,sigma_deg,frequency_hz,converged");
  assert.equal(t.table.length, 1 + 25 * 6);
  assert.ok(t.meta.includes(`# fibre sweep Λ_F: ${fiber} deg`) && t.meta.some((l) => /^# interblade phase σ: least stable/.test(l)) && t.meta.some((l) => /^# units: .*Im p\/2π \[Hz\]/.test(l)));
  assert.ok(sixDigits(t.table), "more than 6 significant digits in the flutter CSV");
  t = parse(dm.text);
  assert.equal(t.table[0], "mach,rotor_speed_rpm,speed_m_s,mode,label,sigma_deg,re_p_per_s,converged");
  assert.equal(t.table.length, 1 + 25 * 6);
  t = parse(ph.text);
  assert.equal(t.table[0], "sigma_deg,mode,label,re_p_per_s,unstable,converged");
  assert.equal(t.table.length, 1 + 8 * 6);
  assert.ok(t.meta.some((l) => new RegExp(`^# operating point: M 0\\.8000, ${rpmTop} rpm, \\d+\\.\\d\\d m/s$`).test(l)), t.meta.join("\n"));
  const j = await got(() => page.locator("#export-json").click());
  const b = JSON.parse(j.text);
  assert.equal(b.case, "sr3");
  assert.ok(b.flutter && b.fiber_sweep && b.campbell && b.mode_shapes && b.tailoring_map.rows.length === 19);
  assert.match(b.url, /#preset=sr3/);
  assert.equal(b.case_file.name, "sr3", "the JSON bundle lacks the case");
  assert.equal(b.case_file.blade.fiber_deg, fiber, "the bundle's case is not at the slider's fibre sweep");
  const all = await got(() => page.locator("#export-csv").click());
  for (const id of ["fiber-plot", "campbell-plot", "flutter-frequency-plot", "flutter-damping-plot", "flutter-phase-plot", "tailoring-plot", "shapes-plot", "lift-deficiency-plot", "section-plot"]) assert.match(all.text, new RegExp(`^# ${id}$`, "m"));
  await page.locator("#case-editor summary").click();
  const cs = await got(() => page.locator("#download-case").click());
  assert.equal(cs.name, `sr3-LF${fiber}.json`);
  assert.equal(JSON.parse(cs.text).name, "sr3");
  assert.equal(JSON.parse(cs.text).blade.fiber_deg, fiber, "the downloaded case is not at the slider's fibre sweep");
  await page.locator("#case-editor summary").click();
  const f = fq;
  console.log(`exports: PNG ${png.size} bytes, flutter CSV ${f.text.length} bytes, JSON bundle ${j.size} bytes, CSV bundle ${all.size} bytes`);
});

/** Drag a slider with the mouse across its width and back while a PerformanceObserver records long tasks. */
async function dragLongTasks(id) {
  const el = page.locator("#" + id);
  await el.scrollIntoViewIfNeeded();
  const b = await el.boundingBox();
  const y = b.y + b.height / 2;
  await page.evaluate(() => { window.__longtasks = []; });
  await page.mouse.move(b.x + 4, y);
  await page.mouse.down();
  for (let i = 0; i <= 60; i++) {
    const t = i <= 30 ? i / 30 : (60 - i) / 30;
    await page.mouse.move(b.x + 4 + (b.width - 8) * t, y);
    await page.waitForTimeout(16);
  }
  await page.mouse.up();
  await page.waitForTimeout(800); // let the last results arrive and be drawn
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => setTimeout(r, 50))));
  return page.evaluate(() => window.__longtasks.slice());
}

test("dragging any slider keeps the main thread free of solver work (no flutter session there; long tasks logged against the 50 ms goal)", { timeout: 120_000 }, async () => {
  await page.evaluate(() => {
    window.__longtasks = [];
    new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__longtasks.push(e.duration); }).observe({ type: "longtask" });
  });
  // The observer works: a deliberate 80 ms task is reported.
  await page.evaluate(() => new Promise((r) => setTimeout(() => { const t = performance.now(); while (performance.now() - t < 80); setTimeout(r, 100); }, 0)));
  const check = await page.evaluate(() => window.__longtasks.slice());
  assert.ok(check.some((d) => d >= 75), `the longtask observer did not see an 80 ms task (${check})`);
  const report = [];
  let worst = 0;
  for (const id of ["fiber", "phase", "speed", "ld-mach"]) {
    const before = await probe();
    const lt = await dragLongTasks(id);
    const after = await probe();
    const longest = lt.length ? Math.max(...lt) : 0;
    worst = Math.max(worst, longest);
    report.push(`${id}: ${lt.length} long tasks, longest ${longest.toFixed(0)} ms`);
    assert.ok(after.drawCount + after.flutter.drawCount + after.teaching.liftDrawCount > before.drawCount + before.flutter.drawCount + before.teaching.liftDrawCount, `dragging ${id} redrew nothing`);
    // The fibre and phase sliders move the map's cursor (an overlay) and never redraw the map itself.
    if ((id === "fiber" || id === "phase") && before.map.done) {
      assert.equal(after.map.drawCount, before.map.drawCount, `dragging ${id} redrew the tailoring map`);
      assert.ok(after.map.cursorDrawCount > before.map.cursorDrawCount, `dragging ${id} did not move the map's cursor`);
    }
  }
  // The task lengths are measured (logged below, and in the notes), not asserted: the workers share
  // the cores with the main thread, so a busy machine stretches every task. What must never happen
  // is solver work on the main thread: its instance of the module (www/main.js imports it, so this
  // import gets the same instance) has created no flutter session (the solves run in the workers,
  // each with its own instance).
  assert.equal(await page.evaluate(async () => (await import(new URL("www/pkg/propflutter.js", document.baseURI).href)).sessions_created()), 0, "the main thread created a flutter session");
  const p = await probe();
  console.log(`main thread while dragging: ${report.join("; ")}; longest drawing task ${p.longestDrawMs.toFixed(0)} ms (${Object.entries(p.drawTimes).map(([k, v]) => `${k} ${v.toFixed(0)}`).join(", ")})`);
  console.log(`longest main-thread task while dragging: ${worst.toFixed(0)} ms`);
});

test("1000 slider moves (fibre and phase, mixed): no page error, bounded memory, no NaN on a plot", { timeout: 300_000 }, async () => {
  const errorsBefore = pageErrors.length;
  const heap = () => page.evaluate(() => { if (window.gc) window.gc(); return performance.memory.usedJSHeapSize; });
  const moves = (from, to) => page.evaluate(async ([from, to]) => {
    const fib = document.getElementById("fiber"), ph = document.getElementById("phase");
    let seed = 12345 + from;
    const rnd = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
    for (let i = from; i < to; i++) {
      const el = i % 3 === 2 ? ph : fib;
      const v = el === fib ? Math.round(-90 + 180 * rnd()) : Math.floor(9 * rnd());
      el.value = String(v);
      el.dispatchEvent(new Event("input", { bubbles: true }));
      if (i % 10 === 9) el.dispatchEvent(new Event("change", { bubbles: true }));
      await new Promise((r) => setTimeout(r, i % 5 === 0 ? 8 : 1));
    }
  }, [from, to]);
  const settle = async () => {
    await page.waitForFunction(() => Number(document.getElementById("fiber").value) === window.__propflutter.fiberDeg && window.__propflutter.flutter.fiberDeg === Number(document.getElementById("fiber").value), null, { timeout: SETTLE });
    await page.waitForTimeout(300);
  };
  const t0 = Date.now();
  await moves(0, 100);
  await settle();
  const h100 = await heap();
  const w100 = await page.evaluate(() => window.__propflutter.wasmMemory());
  await moves(100, 1000);
  await settle();
  const h1000 = await heap();
  const w1000 = await page.evaluate(() => window.__propflutter.wasmMemory());
  assert.ok(w1000.page < 2 * w100.page && w1000.studies < 2 * w100.studies, `wasm memory grew: ${JSON.stringify(w100)} → ${JSON.stringify(w1000)}`);
  const secs = (Date.now() - t0) / 1000;
  assert.equal(pageErrors.length, errorsBefore, `page errors: ${pageErrors.slice(errorsBefore)}`);
  assert.equal((await probe()).lastError, null);
  assert.ok(h1000 < 2 * h100, `JS heap grew from ${h100} to ${h1000} bytes`);
  const bad = await page.evaluate(() => Object.entries(window.__propflutter.plotted).filter(([, a]) => a.some((v) => typeof v !== "number" || !Number.isFinite(v))).map(([k]) => k));
  assert.deepEqual(bad, [], `non-finite numbers reached the plots ${bad}`);
  const p = await probe();
  console.log(`1000 slider moves in ${secs.toFixed(1)} s: JS heap ${(h100 / 1e6).toFixed(1)} MB after 100 moves, ${(h1000 / 1e6).toFixed(1)} MB after 1000 (×${(h1000 / h100).toFixed(2)}); wasm memory page ${(w100.page / 1e6).toFixed(1)} → ${(w1000.page / 1e6).toFixed(1)} MB, studies worker ${(w100.studies / 1e6).toFixed(1)} → ${(w1000.studies / 1e6).toFixed(1)} MB; ` +
    `${p.supersededCount} superseded worker results dropped, ${p.flutter.droppedCount} stale flutter solutions dropped, ${p.flutter.solveCount} solves drawn`);
});

test("cascade benchmark in the browser: one coefficient set (M 0.7, k 0.5, σ 60°, ξ 45°, s/c 1, N 12)", { timeout: 120_000 }, async () => {
  const r = await page.evaluate(() => window.__propflutter.cascadeBenchRun(200));
  assert.ok(Number.isFinite(r.usPerSet) && r.usPerSet > 0);
  console.log(`cascade set: ${r.usPerSet.toFixed(0)} µs (mean of ${r.n} calls in the studies worker after 20 warm-up calls; performance.now())`);
});

test("accessible: labelled sliders with units in aria-valuetext, keyboard operation", async () => {
  for (const id of ["fiber", "phase", "speed", "ld-mach"]) {
    assert.equal(await page.locator(`label[for=${id}]`).count(), 1, `#${id} has no label`);
    const vt = await page.locator("#" + id).getAttribute("aria-valuetext");
    assert.ok(vt && /degrees|Mach|least stable|metres per second/.test(vt), `#${id} aria-valuetext “${vt}”`);
  }
  await page.locator("#phase").focus();
  await page.keyboard.press("Home");
  assert.equal(await page.locator("#phase").inputValue(), "0");
  assert.match(await page.locator("#phase").getAttribute("aria-valuetext"), /0 degrees/);
  await page.keyboard.press("End");
  assert.match(await page.locator("#phase").getAttribute("aria-valuetext"), /least stable/);
  const unlabelled = await page.evaluate(() => [...document.querySelectorAll("input, select, textarea, button")].filter((el) => {
    if (el.type === "hidden") return false;
    const hasLabel = el.labels?.length || el.getAttribute("aria-label") || el.closest("label") || (el.tagName === "BUTTON" && el.textContent.trim());
    return !hasLabel;
  }).map((el) => el.id || el.outerHTML.slice(0, 60)));
  assert.deepEqual(unlabelled, []);
});

test("projector and phone: large text and thick lines, titles clear the PNG/CSV buttons, 390×844 readable", { timeout: 180_000 }, async () => {
  const CHARTS = ["fiber-plot", "campbell-plot", ...FLUTTER_PLOTS, "flutter-allsigma-plot", "tailoring-plot", "required-damping-plot", ...TEACHING_PLOTS];
  await page.waitForFunction(() => window.__propflutter.flutter.solveCount > 0 && window.__propflutter.map.done, null, { timeout: 170_000 });
  const drawn = async () => {
    await page.waitForFunction(() => window.__propflutter.idle());
    await page.waitForTimeout(50);
    await page.waitForFunction(() => window.__propflutter.idle());
  };
  /** Every chart's title was fitted (shrunk if need be) to clear the buttons. */
  const titlesFit = async (label) => {
    await drawn();
    for (const id of CHARTS) {
      const t = await page.evaluate((id) => window.__propflutter.plotTexts(id), id);
      const fit = t.filter((x) => /^title (fits|clipped): /.test(x));
      assert.ok(fit.length >= 1, `${label}: ${id} has no fitted title (${t.slice(0, 2).join(" | ")})`);
      assert.ok(fit.every((x) => x.startsWith("title fits: ")), `${label}: ${id}: ${fit.join(" | ")}`);
    }
  };
  await titlesFit("1280×720");
  const before = await images(["flutter-damping-plot", "fiber-plot"]);
  await page.locator("#big").check();
  await page.waitForFunction(() => window.__propflutter.presentation === 1.5);
  await urlMatches(/big=1/);
  await drawn();
  const after = await images(["flutter-damping-plot", "fiber-plot"]);
  for (const id of Object.keys(before)) assert.notEqual(after[id], before[id], `${id} not redrawn in the projector mode`);
  assert.ok(await page.evaluate(() => parseFloat(getComputedStyle(document.documentElement).fontSize)) > 17, "the page text did not grow");
  await titlesFit("projector 1280×720");
  await page.locator("#big").uncheck();
  await page.waitForFunction(() => window.__propflutter.presentation === 1);
  await urlMatches(/^(?!.*big=1)/);
  // A phone: the buttons above the canvases, every title fitting, no horizontal scrolling.
  await resizeTo(390, 844);
  assert.ok(await page.evaluate(() => document.getElementById("fiber-plot").clientWidth < 390));
  await titlesFit("390×844");
  const layout = await page.evaluate(() => {
    const bar = document.querySelector("#tailoring-plot").parentElement.querySelector(".plot-tools").getBoundingClientRect();
    const c = document.getElementById("tailoring-plot").getBoundingClientRect();
    return { scroll: document.documentElement.scrollWidth, barBottom: bar.bottom, canvasTop: c.top };
  });
  assert.ok(layout.scroll <= 391, `horizontal scrolling at 390 px: ${layout.scroll}`);
  assert.ok(layout.barBottom <= layout.canvasTop + 0.5, "the PNG/CSV buttons cover the map on a phone");
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.waitForFunction(() => document.getElementById("fiber-plot").clientWidth > 500);
  await drawn();
  await titlesFit("1280×720 again");
});

test("screenshots at 1280×720 and 1920×1080 (docs/screenshots)", async () => {
  await mkdir(SHOTS, { recursive: true });
  await setInput("speed", 24, ["input"]);
  await setInput("phase", 8, ["input"]);
  await setInput("ld-mach", 0.5, ["input"]);
  await page.evaluate(() => document.activeElement?.blur());
  await setInput("fiber", 23);
  await page.waitForFunction(() => window.__propflutter.flutter.fiberDeg === 23 && window.__propflutter.shapes.fiberDeg === 23, null, { timeout: 30_000 });
  for (const [w, h] of [[1280, 720], [1920, 1080]]) {
    await resizeTo(w, h);
    await page.evaluate(() => window.scrollTo(0, 0));
    await painted();
    const file = path.join(SHOTS, `page-${w}x${h}.png`);
    await page.screenshot({ path: file });
    const size = (await stat(file)).size;
    assert.ok(size < 400_000, `${file}: ${size} bytes`);
    // No horizontal scrolling at either size.
    assert.ok(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth + 1), `horizontal scroll at ${w}×${h}`);
  }
  await page.locator("#tailoring-plot").scrollIntoViewIfNeeded();
  await page.evaluate(() => document.querySelector(".tailoring").scrollIntoView());
  await page.waitForFunction(() => window.__propflutter.idle());
  await painted();
  await page.screenshot({ path: path.join(SHOTS, "tailoring-1920x1080.png") });
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.evaluate(() => window.scrollTo(0, 0));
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
  await page.waitForFunction(() => window.__propflutter.idle());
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
  // Off the operating line: warned next to the box, as the validity box does; on the line: no warning.
  assert.equal((await probe()).rpmOffLine, "below");
  assert.ok(await page.locator("#rpm-note.out").isVisible());
  assert.match(await page.locator("#rpm-note").textContent(), /^Off the operating line: 0 rpm is below its \d+ rpm \(the line runs \d+ … \d+ rpm\)/);
  const top = Number((await page.locator("#rpm-note").textContent()).match(/… (\d+) rpm/)[1]);
  for (const [v, off] of [[2 * top, "above"], [top, null]]) {
    const n = (await probe()).computeCount;
    await page.locator("#rpm").fill(String(v));
    await page.locator("#rpm").dispatchEvent("change");
    await page.waitForFunction((n) => window.__propflutter.computeCount > n && !window.__propflutter.busy, n);
    assert.equal((await probe()).rpmOffLine, off);
    assert.equal(await page.locator("#rpm-note").isVisible(), off != null);
  }
  // A speed the core refuses, and an emptied box: said, and the box, the plot and the link keep the last speed.
  await page.waitForFunction(() => !window.__propflutter.hashPending); // the URL shows the last speed
  const href = await page.evaluate(() => location.href);
  assert.match(href, new RegExp(`rpm=${top}&`));
  for (const [v, said] of [["1e9", /rpm/], ["", /rotor speed: enter a non-negative number/]]) {
    await page.locator("#rpm").fill(v);
    await page.locator("#rpm").dispatchEvent("change");
    await page.waitForFunction((re) => new RegExp(re).test(document.getElementById("error").textContent) && !window.__propflutter.busy, said.source, { timeout: 30_000 });
    assert.equal(await page.locator("#rpm").inputValue(), String(top));
    assert.equal((await probe()).rpmOffLine, null);
    assert.equal(await page.evaluate(() => location.href), href);
    assert.ok(!(await page.evaluate(() => window.__propflutter.plotTexts("fiber-plot").join(" "))).includes("does not apply"));
  }
  await page.locator("#rpm").dispatchEvent("change"); // the box's own speed again: the error goes
  await page.waitForFunction(() => document.getElementById("error").hidden && !window.__propflutter.busy, null, { timeout: 30_000 });
});

test("resizing to a laptop and a narrow window redraws crisp canvases", async () => {
  for (const [w, h, name] of [[1440, 900, "laptop"], [820, 1100, "narrow"]]) {
    const before = (await probe()).drawCount;
    await page.setViewportSize({ width: w, height: h });
    await page.waitForFunction((n) => window.__propflutter.drawCount > n, before);
    await page.waitForFunction(() => window.__propflutter.idle());
    const size = await page.evaluate(() => {
      const c = document.getElementById("campbell-plot");
      return { w: c.width, cw: c.clientWidth, dpr: devicePixelRatio };
    });
    assert.equal(size.w, Math.round(size.cw * size.dpr), "canvas backing store not matched to its CSS size");
    await page.screenshot({ path: path.join(here, `page-${name}.png`), fullPage: true });
  }
  await page.setViewportSize({ width: 1280, height: 720 });
});

test("a fibre move made while a case loads is solved and drawn when the load ends", async () => {
  await page.selectOption("#preset", "sr3");
  await page.waitForFunction(() => window.__propflutter.busy === true, null, { timeout: 10_000 });
  const v = Number(await page.locator("#fiber").inputValue()) === 21 ? 22 : 21;
  await setInput("fiber", v);
  await page.waitForFunction((v) => { const f = window.__propflutter; return !f.busy && f.fiberDeg === v && f.flutter.fiberDeg === v && f.shapes.fiberDeg === v; }, v, { timeout: SETTLE });
  assert.equal(Number(await page.locator("#fiber").inputValue()), v);
});

test("goland: fibre slider disabled with a note, plots redrawn", async () => {
  const before = await probe();
  await page.selectOption("#preset", "goland");
  await page.waitForFunction(() => window.__propflutter.preset === "goland" && !window.__propflutter.busy);
  assert.ok(await page.locator("#d-blades").isDisabled(), "a blade count for a fixed wing");
  const after = await probe();
  assert.ok(after.drawCount > before.drawCount);
  assert.ok(await page.locator("#fiber").isDisabled());
  assert.ok(await page.locator("#fiber-note").isVisible());
  assert.match(await page.locator("#fiber-note").textContent(), /section properties/);
  assert.match(await page.locator("#description").textContent(), /^Goland wing \(Goland 1945\): semispan/);
  assert.equal(after.lastError, null);
  assert.match(await page.locator("#status").textContent(), /goland/);
  // Flutter of the wing: one phase (σ slider disabled), flight speed as abscissa.
  await page.waitForFunction(() => window.__propflutter.flutter.fiberDeg !== null || window.__propflutter.flutter.error, null, { timeout: SETTLE });
  const f = await flutterProbe();
  assert.equal(f.error, null, `flutter error: ${f.error}`);
  assert.ok(await page.locator("#phase").isDisabled());
  assert.ok(await page.locator("input[name=x-axis][value=rpm]").isDisabled());
  assert.ok(await page.locator("input[name=x-axis][value=speed]").isChecked());
  assert.match(await page.locator("#flutter-onset").textContent(), /^(Flutter onset: M \d\.\d{3} · V \d+\.\d m\/s · \d+\.\d Hz · mode \d|No flutter in the range \([^)]*\)\.)/, "a case without a material names no fibre sweep");
  assert.doesNotMatch(await page.locator("#flutter-progress-text").textContent(), /Λ_F/, "a case without a material names no fibre sweep");
  for (const id of ["flutter-frequency-plot", "flutter-damping-plot", "flutter-allsigma-plot"]) {
    assert.doesNotMatch((await page.evaluate((c) => window.__propflutter.plotTexts(c), id)).join(" "), /Λ_F/, `${id} names a fibre sweep for goland`);
  }
  await page.waitForFunction(() => /^Mode shapes.*computed in/.test(document.getElementById("shapes-note").textContent), null, { timeout: 30_000 });
  assert.match(await page.locator("#shapes-note").textContent(), /^Mode shapes: computed in/, "the wing has neither a fibre sweep nor a rotor speed");
  // The all-σ view opens on the onset's mode (mode 2 here), though the curves came first.
  if (f.onset) assert.equal(await page.locator("#allsigma-mode").inputValue(), String(f.onset.mode), "the all-σ view is not on the onset's mode");
  console.log(`goland flutter: table ${ms(f.setupMs)}, solve ${ms(f.lastSolveMs)}; ${await page.locator("#flutter-onset").textContent()}`);
  await page.screenshot({ path: path.join(here, "page-goland.png") });
});

test("uniform-beam: slider disabled, Campbell diagram drawn", async () => {
  await page.selectOption("#preset", "uniform-beam");
  await page.waitForFunction(() => window.__propflutter.preset === "uniform-beam" && !window.__propflutter.busy);
  assert.ok(await page.locator("#fiber").isDisabled());
  assert.match(await page.locator("#status").textContent(), /Campbell \(\d+ speeds\): \d+\.\d ms/);
  assert.doesNotMatch(await page.locator("#description").textContent(), /\.md|docs\/method|\(\)/);
  assert.equal((await probe()).lastError, null);
  // The nondimensional beam has no aerodynamic model: a neutral note (no red box, no flutter set-up)
  // and no operating-point read-out.
  await page.waitForFunction(() => window.__propflutter.flutter.note !== null && window.__propflutter.idle(), null, { timeout: 30_000 });
  const f = await flutterProbe();
  assert.equal(f.error, null);
  assert.match(f.note, /structural benchmark with no aerodynamic model/);
  assert.ok(await page.locator("#flutter-error").isHidden(), "a red flutter error box for uniform-beam");
  assert.ok(await page.locator("#error").isHidden());
  assert.match(await page.locator("#flutter-onset").textContent(), /does not apply — a structural benchmark without aerodynamics/);
  assert.equal(await page.locator("#flutter-onset").getAttribute("class"), "onset na");
  assert.equal(await page.locator("#speed-value").textContent(), "–");
  assert.ok(await page.locator("#validity").isHidden());
  assert.ok(await page.locator("#flutter-progress-box").isHidden());
  // No control left over from sr3: the all-σ mode list (sr3's modes) and the Model panel (no air here).
  assert.ok(await page.locator("#allsigma-mode").isDisabled());
  assert.deepEqual(await page.locator("#allsigma-mode option").allTextContents(), ["–"]);
  for (const id of ["#m-pitch", "#m-air", "#m-rho"]) assert.ok(await page.locator(id).isDisabled(), `${id} enabled for uniform-beam`);
  assert.match(await page.evaluate(() => window.__propflutter.plotTexts("flutter-damping-plot").join(" ")), /^No aerodynamics in this case/);
  assert.equal((await probe()).lastError, null, "a flutter failure must not use the page's error box");
  // A CSV of the blank plot: a note beside its buttons, not the page's error box, and no file.
  const tools = page.locator("#flutter-damping-plot").locator("xpath=..").locator(".plot-tools");
  await tools.locator('button[data-export="csv"]').click();
  assert.equal(await tools.locator(".tool-note").textContent(), "this plot has no data");
  assert.ok(await page.locator("#error").isHidden());
  assert.equal((await probe()).lastError, null);
  // Nor a cascade section: a neutral note in the teaching panel, its inputs disabled.
  await page.waitForFunction(() => /^Cascade coefficients do not apply/.test(window.__propflutter.plotTexts("section-plot").join(" ")), null, { timeout: 30_000 });
  assert.ok(await page.locator("#teaching-error").isHidden(), "a red teaching-panel error for uniform-beam");
  assert.ok(await page.locator("#sec-mach").isDisabled());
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
  // Next to the editor: the field, its line, and the editor's selection on it.
  await page.locator("#case-error").waitFor({ state: "visible" });
  assert.equal(await page.locator("#case-error code.field").textContent(), "blade.stations[3].chord");
  const line = Number((await page.locator("#case-error").textContent()).match(/line (\d+)/)[1]);
  const sel = await page.locator("#case-json").evaluate((t) => t.value.slice(t.selectionStart, t.selectionEnd));
  assert.match(sel, /^"chord": "wide"$/);
  const expected = JSON.stringify(bad, null, 2).split("\n").findIndex((l) => l.includes('"wide"')) + 1;
  assert.equal(line, expected);
  // The old plots are marked stale, visibly, on every canvas.
  assert.equal((await probe()).stale, true);
  // (one badge per plot: the plots are the role=img canvases; the map's cursor overlay is none)
  assert.equal(await page.locator("figure canvas[role=img]").count(), 11);
  assert.equal(await page.locator(".stale-badge:visible").count(), await page.locator("figure canvas[role=img]").count());
  assert.equal(await page.locator("figure:has(#flutter-damping-plot) .stale-badge").textContent(), "stale: showing the last valid case");
  // A missing comma (after the non-ASCII description): the core's line and column, selected in the editor.
  const lines = JSON.stringify({ ...bad, blade: { ...bad.blade, stations: bad.blade.stations.map((s) => ({ ...s, chord: 0.11 })) } }, null, 2).split("\n");
  const k = lines.findIndex((l) => l.trimStart().startsWith('"description":'));
  assert.ok(k > 0 && lines[k].endsWith(","));
  lines[k] = lines[k].slice(0, -1);
  await page.locator("#case-json").fill(lines.join("\n"));
  await page.locator("#apply-case").click();
  await page.waitForFunction(() => document.getElementById("case-error").dataset.field === "case", null, { timeout: 20_000 });
  const col = Buffer.byteLength(lines[k], "utf8") + 1;
  assert.equal(await page.locator("#case-error code.field").textContent(), `line ${k + 1} column ${col}`);
  assert.match(await page.locator("#case-error").textContent(), /^JSON syntax error at line \d+ column \d+: expected `,`/);
  const sel2 = await page.locator("#case-json").evaluate((t) => t.value.slice(t.selectionStart, t.selectionEnd));
  assert.equal(sel2, lines[k].trimStart());
  assert.equal((await probe()).stale, true);
  // A valid edited case is accepted and clears the error.
  bad.blade.stations[3].chord = 0.11;
  await page.locator("#case-json").fill(JSON.stringify(bad));
  await page.locator("#apply-case").click();
  await page.locator("#error").waitFor({ state: "hidden" });
  await page.waitForFunction(() => window.__propflutter.preset === "custom" && !window.__propflutter.busy);
  assert.equal(await page.locator("#preset").inputValue(), "");
  assert.ok(await page.locator("#case-error").isHidden());
  assert.equal((await probe()).stale, false);
  assert.equal(await page.locator(".stale-badge:visible").count(), 0);
  // The edited case is in the link (compressed); the link and a reload restore it.
  await urlMatches(/#.*&case=[\w-]+$/);
  assert.doesNotMatch(page.url(), /preset=/);
  assert.ok(await page.locator("#link-note").isHidden(), "a short link flagged as long");
  const link = page.url();
  const p2 = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  const errs = [];
  p2.on("pageerror", (e) => errs.push(String(e)));
  for (const go of [() => p2.goto(link), () => p2.reload()]) {
    await go();
    await p2.waitForFunction(() => window.__propflutter?.ready === true && window.__propflutter.preset === "custom" && !window.__propflutter.busy, null, { timeout: SETTLE });
    const c2 = JSON.parse(await p2.locator("#case-json").inputValue());
    assert.equal(c2.blade.stations[3].chord, 0.11, "the link did not restore the edited case");
    assert.equal(await p2.locator("#preset").inputValue(), "");
    assert.match(await p2.locator("#status").textContent(), /custom case/);
    await p2.waitForFunction(() => /&case=/.test(location.hash));
  }
  assert.equal(p2.url(), link, "the restored page writes the same link");
  await p2.close();
  assert.deepEqual(errs, []);
  // A case whose link is long: said so, visibly.
  const long = { ...bad, description: Array.from({ length: 1400 }, (_, i) => ((i * 2654435761) >>> 0).toString(36)).join(" ") };
  await page.locator("#case-json").fill(JSON.stringify(long));
  await page.locator("#apply-case").click();
  await page.locator("#link-note").waitFor({ state: "visible", timeout: 20_000 });
  assert.match(await page.locator("#link-note").textContent(), /The link holds the edited case, compressed, and is \d+ characters long/);
  assert.ok(page.url().length > 8000);
  // A case file through the file input: an error names the field next to the editor.
  bad.analysis.elements = 0;
  await page.locator("#case-file").setInputFiles({ name: "bad.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(bad, null, 2)) });
  await page.locator("#case-error").waitFor({ state: "visible" });
  assert.equal(await page.locator("#case-error code.field").textContent(), "analysis.elements");
  bad.analysis.elements = 12;
  await page.locator("#case-file").setInputFiles({ name: "good.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(bad)) });
  await page.locator("#case-error").waitFor({ state: "hidden" });
});

test("validity: a line beyond the model's range is flagged with the core's warnings", { timeout: 200_000 }, async () => {
  const c = JSON.parse(await page.evaluate(() => (window.__propflutter.csvOf, document.getElementById("case-json").value)));
  if (c.operating?.kind !== "propeller") return;
  c.operating.mach_max = 0.83;
  await page.locator("#case-editor").evaluate((d) => { d.open = true; });
  await page.locator("#case-json").fill(JSON.stringify(c, null, 2));
  const before = (await flutterProbe()).solveCount;
  await page.locator("#apply-case").click();
  await page.waitForFunction((n) => { const f = window.__propflutter.flutter; return f.error || (f.ready && f.solveCount > n && f.fiberDeg !== null); }, before, { timeout: 180_000, polling: 250 });
  const f = await flutterProbe();
  if (f.error) {
    // The core may reject the line outright (effective Mach ≥ 1): its message is shown, not thrown.
    assert.ok(await page.locator("#flutter-error").isVisible());
    console.log(`validity: M = 0.83 rejected by the core: ${f.error}`);
    return;
  }
  assert.ok(f.validityWarnings > 0, "no validity warning at mach_max 0.83");
  assert.ok(await page.locator("#validity.out").isVisible());
  assert.match(await page.locator("#validity").textContent(), /Outside the model's range: /);
  console.log(`validity at mach_max 0.83: ${(await page.locator("#validity").textContent()).slice(0, 240)}`);
  await page.locator("#case-editor").evaluate((d) => { d.open = false; });
});

test("model panel: the pitch model and the air re-solve live, the read-out names them, the URL keeps them", { timeout: 400_000 }, async () => {
  const solvedWith = (re) => page.waitForFunction((src) => {
    const f = window.__propflutter.flutter;
    return f.error || (f.ready && f.solveCount > 0 && new RegExp(src).test(document.getElementById("flutter-onset").textContent));
  }, re.source, { timeout: 180_000, polling: 250 });
  await page.selectOption("#preset", "sr3");
  await solvedWith(/Model: δ = section rotation; fixed air, ρ = 1\.2250 kg\/m³/);
  await page.selectOption("#m-pitch", "elastic_twist");
  await solvedWith(/Model: δ = elastic twist; fixed air/);
  assert.equal((await flutterProbe()).error, null);
  await urlMatches(/pitch=elastic_twist/);
  assert.match(await page.locator("#case-json").inputValue(), /"aero_pitch": "elastic_twist"/);
  await page.selectOption("#m-air", "altitude");
  assert.ok(await page.locator("#m-altitude").isVisible());
  assert.ok(!(await page.locator("#m-rho").isVisible()));
  await solvedWith(/Model: δ = elastic twist; ISA at 10668 m, ρ = 0\.3796 kg\/m³/);
  await urlMatches(/air=altitude&alt=10668/);
  const onsetAltitude = (await flutterProbe()).onset;
  // A reload of the link restores the choices and the same answer.
  await page.reload();
  await page.waitForFunction(() => window.__propflutter?.ready, null, { timeout: SETTLE });
  await solvedWith(/Model: δ = elastic twist; ISA at 10668 m/);
  assert.equal(await page.locator("#m-pitch").inputValue(), "elastic_twist");
  assert.equal(await page.locator("#m-air").inputValue(), "altitude");
  assert.deepEqual((await flutterProbe()).onset, onsetAltitude);
  // The wind tunnel: static air falls with Mach along the line.
  await page.selectOption("#m-air", "wind_tunnel");
  await solvedWith(/Model: δ = elastic twist; wind tunnel, p₀ = 101325 Pa, T₀ = 288\.15 K/);
  await urlMatches(/air=wind_tunnel&p0=101325&t0=288.15/);
  // A bad value is the core's error naming the key, not an exception.
  await page.selectOption("#m-air", "altitude");
  await page.locator("#m-altitude").fill("30000");
  await page.locator("#m-altitude").dispatchEvent("change");
  // It is said in the panel, beside the field (not in the case editor, whose file holds the case's own air).
  await page.waitForFunction(() => /^altitude \[m\] \(operating\.altitude_m\): must lie in 0 … \d+ m/.test(document.getElementById("model-error").textContent), null, { timeout: 30_000 });
  assert.equal(await page.locator("#m-altitude").getAttribute("aria-invalid"), "true");
  assert.ok(await page.locator("#case-error").isHidden(), "a Model-panel value reported in the case editor");
  // An emptied field is no value (it was read as 0 m).
  await page.locator("#m-altitude").fill("");
  await page.locator("#m-altitude").dispatchEvent("change");
  assert.equal(await page.locator("#model-error").textContent(), "altitude [m]: enter a number");
  assert.equal(await page.locator("#m-altitude").getAttribute("aria-invalid"), "true");
  // A value refused while the case shown is still loading leaves that load to finish its panels.
  await page.selectOption("#m-air", "fixed");
  await page.waitForFunction(() => window.__propflutter.busy, null, { timeout: 10_000 });
  await page.locator("#m-rho").fill("99");
  await page.locator("#m-rho").dispatchEvent("change");
  await page.waitForFunction(() => /^ρ \[kg\/m³\] \(operating\.air_density\): 99 kg\/m³ is not the air/.test(document.getElementById("model-error").textContent), null, { timeout: 30_000 });
  assert.equal(await page.locator("#m-rho").getAttribute("aria-invalid"), "true");
  await page.waitForFunction(() => !window.__propflutter.busy && /Campbell \(\d+ speeds\): \d+\.\d ms/.test(document.getElementById("status").textContent), null, { timeout: SETTLE });
  await page.locator("#m-rho").fill("1.225");
  await page.locator("#m-rho").dispatchEvent("change");
  await page.waitForFunction(() => document.getElementById("model-error").hidden, null, { timeout: 30_000 });
  assert.equal(await page.locator("#m-rho").getAttribute("aria-invalid"), null);
  // Structural damping and tip loss: each re-solves; the read-out, the case and the URL name them.
  await page.locator("#m-zeta").fill("2");
  await page.locator("#m-zeta").dispatchEvent("change");
  assert.equal(await page.locator("#m-zeta-g").textContent(), "g = 0.040");
  await solvedWith(/structural damping ζ_s 2\.0 %/);
  await urlMatches(/zeta=0\.02/);
  assert.match(await page.locator("#case-json").inputValue(), /"structural_damping": 0\.02/);
  await page.locator("#m-tip-loss").uncheck();
  await solvedWith(/structural damping ζ_s 2\.0 %; no tip loss/);
  await urlMatches(/tiploss=0/);
  assert.match(await page.locator("#case-json").inputValue(), /"tip_loss": false/);
  // Choosing a preset drops the panel's overrides.
  await page.selectOption("#preset", "sr3");
  await solvedWith(/Model: δ = section rotation; fixed air/);
  assert.equal(await page.locator("#m-zeta").inputValue(), "0");
  assert.ok(await page.locator("#m-tip-loss").isChecked());
  await page.waitForFunction(() => !/pitch=/.test(location.href), null, { timeout: 5_000 });
  console.log(`model panel: elastic twist at 10 668 m: onset ${onsetAltitude ? `M ${onsetAltitude.mach?.toFixed?.(3)}` : "none"}`);
});

test("a solution with unconverged roots is never shown as safe: amber read-out and validity box, the verdict named", { timeout: 200_000 }, async () => {
  // SR-3 at Λ_F = −60°: 2 of 1 200 grid roots do not converge below the onset (verdict flutter_possibly_earlier).
  await page.selectOption("#preset", "sr3");
  await page.waitForFunction(() => window.__propflutter.preset === "sr3" && !window.__propflutter.busy, null, { timeout: SETTLE });
  await setInput("fiber", -60);
  await page.waitForFunction(() => { const f = window.__propflutter.flutter; return f.fiberDeg === -60 && f.verdict && f.verdict !== "pending"; }, null, { timeout: 180_000 });
  const sol = await page.evaluate(() => window.__propflutter.flutter.verdict);
  const onsetClass = await page.locator("#flutter-onset").getAttribute("class");
  const text = await page.locator("#flutter-onset").textContent();
  const validity = await page.locator("#validity").getAttribute("class");
  // Whatever the verdict, green ("onset" alone, "validity" alone) only for a complete solution.
  if (sol === "no_flutter") assert.equal(onsetClass, "onset");
  else assert.notEqual(onsetClass, "onset", `verdict ${sol} shown green: ${text}`);
  if (sol === "incomplete" || sol === "flutter_possibly_earlier") {
    assert.match(text, /did not converge|stopped short/);
    assert.match(validity, /open|out/);
    assert.match(await page.locator("#validity").textContent(), /Not resolved: /);
  }
  assert.equal(sol, "flutter_possibly_earlier", "the −60° case of this test no longer has unconverged roots below its onset: choose another");
  assert.match(text, /flutter may begin earlier: \d+ of \d+ p-k roots did not converge/);
  console.log(`unconverged roots at −60°: ${text.slice(0, 200)}`);
  await setInput("fiber", 30);
  await page.waitForFunction(() => window.__propflutter.flutter.fiberDeg === 30 && window.__propflutter.flutter.verdict !== "pending", null, { timeout: 180_000 });
});

test("design what-if form: units and ranges, the core applies the edit, the JSON view follows, errors name the field", { timeout: 200_000 }, async () => {
  const settled = (what) => page.waitForFunction((w) => window.__propflutter.preset === w && !window.__propflutter.busy, what, { timeout: SETTLE });
  await page.selectOption("#preset", "sr3");
  await settled("sr3");
  const orig = JSON.parse(await page.locator("#case-json").inputValue());
  await page.locator("#design summary").click();
  // Every field shows its unit and the range the core accepts.
  const labels = await page.locator("#design-form > label").allTextContents();
  for (const l of labels.filter((x) => !/^Material/.test(x))) assert.match(l, /\[(–|deg)\]/, `no unit in “${l}”`);
  assert.match(await page.locator("#d-mach-max-range").textContent(), /< 1 \(solved whole up to 0\.\d{3}: M₀cos Λ < 1 at every station\)/);
  assert.match(await page.locator("#d-thick-range").textContent(), /^0\.2 … \d+\.\d\d \(t\/c ≤ 0\.5\)$/);
  assert.equal(await page.locator("#d-chord-range").textContent(), "0.2 … 5");
  assert.match(await page.locator("#d-sweep-range").textContent(), /< \d+\.\d\d \(\|Λ\| < 80°\)/);
  assert.equal(await page.locator("#d-mach-max").inputValue(), String(orig.operating.mach_max));
  assert.equal(await page.locator("#d-blades").inputValue(), String(orig.blade.blades));
  // Every field's input on one line: a label with a subscript (β₀.₇₅) does not wrap onto three.
  const tops = await page.evaluate(() => ["d-chord", "d-blades", "d-j", "d-pitch"].map((id) => document.getElementById(id).getBoundingClientRect().top));
  assert.ok(Math.max(...tops) - Math.min(...tops) <= 2, `the design inputs sit at ${tops.map((t) => t.toFixed(0))} px`);
  // The material list: five materials with their sources, and custom constants.
  assert.equal(await page.locator("#d-material option").count(), 6);
  assert.equal(await page.locator("#d-material").inputValue(), "graphite_epoxy");
  assert.match(await page.locator("#d-material-source").textContent(), /Yamane & Friedmann/);
  // A Mach beyond the subsonic limit: the case loads, the page says at once that the line is cut
  // at its last subsonic point (naming operating.mach_max), and the operating line ends below the limit.
  const limit = Number((await page.locator("#d-mach-max-range").textContent()).match(/up to (0\.\d+)/)[1]);
  await page.locator("#d-mach-max").fill(String(Math.min(0.99, limit + 0.04)));
  await page.locator("#d-apply").click();
  await page.locator("#line-cut").waitFor({ state: "visible", timeout: SETTLE });
  const cutText = await page.locator("#line-cut").textContent();
  const cut = cutText.match(/operating\.mach_max: .*M₀cos Λ = 1\.\d{3} ≥ 1.*solved up to M (0\.\d{4}), (\d+) of its (\d+) points/);
  assert.ok(cut, `the cut is not named: “${cutText}”`);
  assert.ok(Number(cut[1]) <= limit + 1e-3 && Number(cut[2]) < Number(cut[3]), `the cut line ends at M ${cut[1]} (${cut[2]} of ${cut[3]} points), the limit is ${limit}`);
  console.log(`design form: mach_max ${Math.min(0.99, limit + 0.04).toFixed(3)} beyond the subsonic limit ${limit}: ${cutText.slice(0, 240)}`);
  await settled("custom"); // the cut line is shown early in the load: let the load finish before going back
  await page.locator("#d-reset").click();
  await settled("sr3");
  assert.equal(await page.locator("#line-cut").isHidden(), true);
  // A Mach the core refuses (not subsonic): the error names the field, the field is marked, nothing loads.
  await page.locator("#design summary").evaluate((s) => { if (!s.parentElement.open) s.click(); });
  await page.locator("#d-mach-max").fill("1");
  await page.locator("#d-apply").click();
  await page.locator("#design-error").waitFor({ state: "visible" });
  assert.match(await page.locator("#design-error").textContent(), /^Flight Mach, top of the line \(operating\.mach_max\): /);
  assert.equal(await page.locator("#d-mach-max").getAttribute("aria-invalid"), "true");
  assert.equal(await page.locator("#line-cut").isHidden(), true);
  // "Back" with no what-if applied (this one was refused): the fields of the case shown, the error gone.
  await page.locator("#d-reset").click();
  assert.ok(await page.locator("#design-error").isHidden());
  assert.equal(await page.locator("#d-mach-max").inputValue(), String(orig.operating.mach_max));
  // Issue 9's figure "edit of the material only → no aerodynamic rebuild": the workers keep the
  // strips and every solved panel (reported, not asserted beyond the kept aerodynamics).
  await page.locator("#d-mach-max").fill(String(orig.operating.mach_max));
  await page.selectOption("#d-material", "glass_epoxy");
  // The reset's own solve drawn (a reload of sr3 shows its stored solution first, before its solve
  // ends): the edit's figure is then the edit's alone, not a wait behind that solve's turn.
  await page.waitForFunction(() => !window.__propflutter.flutter.fromStorage, null, { timeout: SETTLE });
  const m0 = (await probe()).flutter;
  // From the click to the solution drawn, on the page's clock (the page computes its other panels
  // after the flutter solution, so the load settles later).
  const pageNow = () => page.evaluate(() => performance.now());
  const material0 = await pageNow();
  await page.locator("#d-apply").click();
  // The selector leaves the preset when the edit is applied, not when its load ends.
  await page.waitForFunction(() => document.getElementById("preset").value === "" && window.__propflutter.preset === "sr3", null, { timeout: 10_000 });
  await settled("custom");
  assert.match(await page.locator("#description").textContent(), /stand-in.* What-if on this case: material E-glass\/epoxy\.$/i);
  await page.waitForFunction(([n, d]) => window.__propflutter.flutter.solveCount > n && window.__propflutter.flutter.drawCount > d, [m0.solveCount, m0.drawCount], { timeout: SETTLE });
  // The counts can rise with the previous case's last drawing, before the edited case's workers
  // report ready: wait for that report (it says whether they kept the aerodynamics), not a count.
  await page.waitForFunction(() => !/Setting up/.test(document.getElementById("flutter-progress-text")?.textContent ?? "Setting up"), null, { timeout: SETTLE });
  const keptText = await page.locator("#flutter-progress-text").textContent();
  assert.match(keptText, /aerodynamics kept from the previous case/);
  console.log(`flutter timing: material-only edit (glass/epoxy) → first flutter plot ${((await probe()).flutter.solveDrawnAt - material0).toFixed(0)} ms; ${keptText}`);
  // A valid what-if: glass/epoxy, chord × 1.1, three fewer blades … written into the case.
  await page.selectOption("#d-material", "glass_epoxy");
  assert.match(await page.locator("#d-material-source").textContent(), /Tsai & Hahn/);
  await page.locator("#d-chord").fill("1.1");
  await page.locator("#d-blades").fill(String(orig.blade.blades - 2));
  const { solveCount: solves0, drawCount: draws0 } = (await probe()).flutter;
  const edited0 = await pageNow();
  await page.locator("#d-apply").click();
  await settled("custom");
  // Issue 9's figure "an edited case → first flutter plot" (a new geometry: strips and the solve anew; reported, not asserted).
  await page.waitForFunction(([n, d]) => window.__propflutter.flutter.solveCount > n && window.__propflutter.flutter.drawCount > d, [solves0, draws0], { timeout: 120_000 });
  console.log(`flutter timing: edited case (chord × 1.1, glass/epoxy, B − 2) → first flutter plot ${((await probe()).flutter.solveDrawnAt - edited0).toFixed(0)} ms`);
  assert.ok(await page.locator("#design-error").isHidden());
  let c = JSON.parse(await page.locator("#case-json").inputValue());
  assert.ok(Math.abs(c.blade.stations[0].chord - 1.1 * orig.blade.stations[0].chord) < 1e-9);
  assert.equal(c.blade.material.e_l, 38.6e9);
  assert.equal(c.blade.blades, orig.blade.blades - 2);
  assert.equal(await page.locator("#preset").inputValue(), "");
  // The description keeps the preset's text (8 blades, graphite/epoxy) and says what the what-if changed.
  assert.match(await page.locator("#description").textContent(), new RegExp(` What-if on this case: chord ×1\\.1, ${orig.blade.blades - 2} blades \\(not ${orig.blade.blades}\\), material E-glass/epoxy\\.$`));
  assert.equal(await page.locator("#d-material").inputValue(), "glass_epoxy");
  assert.equal(await page.locator("#d-chord").inputValue(), "1.1", "the factor did not stay as typed");
  // The factors apply to the case before the first what-if: 1.2 is 1.2 × the original, not 1.2 × 1.1.
  await page.locator("#d-chord").fill("1.2");
  await page.locator("#d-apply").click();
  await page.waitForFunction((n) => JSON.parse(document.getElementById("case-json").value).blade.stations[0].chord > n, 1.15 * orig.blade.stations[0].chord, { timeout: SETTLE });
  await settled("custom");
  c = JSON.parse(await page.locator("#case-json").inputValue());
  assert.ok(Math.abs(c.blade.stations[0].chord - 1.2 * orig.blade.stations[0].chord) < 1e-9);
  await urlMatches(/&case=[\w-]+$/);
  // Custom constants out of range: the core's key and the field.
  await page.selectOption("#d-material", "custom");
  assert.ok(await page.locator("#d-nutt").isVisible());
  await page.locator("#d-nutt").fill("1.5");
  await page.locator("#d-apply").click();
  await page.waitForFunction(() => /blade\.material\.nu_tt/.test(document.getElementById("design-error").textContent), null, { timeout: 30_000 });
  assert.equal(await page.locator("#d-nutt").getAttribute("aria-invalid"), "true");
  // Corrected, the field's error goes (the form is checked again as it is edited), without an Apply.
  await page.locator("#d-nutt").fill("0.3");
  await page.waitForFunction(() => document.getElementById("design-error").hidden, null, { timeout: SETTLE });
  assert.equal(await page.locator("#d-nutt").getAttribute("aria-invalid"), null);
  // A modulus refused in the form's unit: E_L = −10 GPa is said as −10 GPa.
  await page.locator("#d-el").fill("-10");
  await page.locator("#d-apply").click();
  await page.waitForFunction(() => /blade\.material\.e_l/.test(document.getElementById("design-error").textContent), null, { timeout: SETTLE });
  assert.match(await page.locator("#design-error").textContent(), /-10 GPa/);
  await page.locator("#d-el").fill("140");
  await page.waitForFunction(() => document.getElementById("design-error").hidden, null, { timeout: SETTLE });
  // A lamina of 1 kg/m³ is no structural material (its p-k roots would not converge): refused, named.
  await page.locator("#d-rho").fill("1");
  await page.locator("#d-apply").click();
  await page.waitForFunction(() => /blade\.material\.density/.test(document.getElementById("design-error").textContent), null, { timeout: 30_000 });
  assert.match(await page.locator("#design-error").textContent(), /100 … 25000 kg\/m³/);
  await page.selectOption("#d-material", "graphite_epoxy");
  // A chord 50 times the blade's is another blade: refused with the plausibility range, never solved.
  await page.locator("#d-chord").fill("50");
  await page.locator("#d-apply").click();
  await page.waitForFunction(() => /chord_scale/.test(document.getElementById("design-error").textContent), null, { timeout: 30_000 });
  assert.match(await page.locator("#design-error").textContent(), /0\.2 … 5/);
  assert.equal(await page.locator("#d-chord").getAttribute("aria-invalid"), "true");
  await page.locator("#d-chord").fill("1");
  // The layup editor: the form's [±θ/0]s template at θ = 30° on the stand-in goes into the case file
  // (blade.laminate), its description and a solve; the editor then shows the case's layup.
  assert.equal(await page.locator("#d-laminate").isVisible(), false, "the ply table shows for a blade of one fibre angle");
  await page.selectOption("#d-construction", "laminate");
  await page.locator("#d-layup-theta").fill("30");
  await page.selectOption("#d-layup-template", "pm0s");
  await page.locator("#d-layup-fill").click();
  assert.equal(await page.locator("#d-plies tbody tr").count(), 3);
  const layupSolves = (await probe()).flutter.solveCount;
  await page.locator("#d-apply").click();
  await settled("custom");
  await page.waitForFunction(() => / layup \[30\/-30\/0\]s\.$/.test(document.getElementById("description").textContent ?? ""), null, { timeout: SETTLE });
  const lc = JSON.parse(await page.locator("#case-json").inputValue());
  assert.deepEqual(lc.blade.laminate.plies.map((/** @type {{angle_deg: number}} */ p) => p.angle_deg), [30, -30, 0]);
  assert.equal(lc.blade.laminate.symmetry, "symmetric");
  await page.waitForFunction((n) => window.__propflutter.flutter.solveCount > n, layupSolves, { timeout: SETTLE });
  assert.match(await page.locator("#d-layup-notation").textContent(), /^This case: \[30\/-30\/0\]s\.$/);
  assert.equal(await page.locator("#d-plies tbody tr").count(), 3);
  // Back to the case before the what-if.
  await page.locator("#d-reset").click();
  await settled("sr3");
  assert.equal(await page.locator("#d-construction").inputValue(), "unidirectional");
  assert.equal(await page.locator("#preset").inputValue(), "sr3");
  assert.equal(await page.locator("#d-chord").inputValue(), "1");
  assert.equal(JSON.parse(await page.locator("#case-json").inputValue()).blade.stations[0].chord, orig.blade.stations[0].chord);
  await page.locator("#design").evaluate((d) => { d.open = false; });
});

test("deployment: the build-site.sh folder works from a sub-path; a missing module or file:// says what to do", { timeout: 120_000 }, async () => {
  const dir = await mkdtemp(path.join(os.tmpdir(), "propflutter-site-"));
  execFileSync("bash", [path.join(root, "scripts", "build-site.sh"), "--no-build", dir], { stdio: "pipe" });
  for (const f of ["index.html", "README.md", "www/main.js", "www/worker.js", "www/style.css", "www/pkg/propflutter.js", "www/pkg/propflutter_bg.wasm",
    "presets/sr3.json", "presets/goland.json", "presets/uniform-beam.json"]) assert.ok((await stat(path.join(dir, f))).size > 0, `${f} missing in the site folder`);
  // Every ES module of the page (www/app/*.js) is in the site.
  const modules = (await readdir(path.join(root, "www", "app"))).filter((f) => f.endsWith(".js"));
  assert.ok(modules.length > 10, `www/app holds ${modules.length} modules`);
  for (const f of modules) assert.ok((await stat(path.join(dir, "www", "app", f))).size > 0, `www/app/${f} missing in the site folder`);
  const site = await serveRoot(dir, "/deep/sub/path/");
  const base = `http://127.0.0.1:${site.address().port}/deep/sub/path/`;
  try {
    const p = await browser.newPage({ viewport: { width: 1280, height: 720 } });
    const errs = [];
    p.on("pageerror", (e) => errs.push(String(e)));
    await p.goto(base);
    await p.waitForFunction(() => window.__propflutter?.ready === true && window.__propflutter.preset === "sr3" && !window.__propflutter.busy, null, { timeout: SETTLE });
    assert.ok(await p.locator("#load-error").isHidden());
    assert.equal(await p.evaluate(async () => (await fetch(new URL("README.md", location.href))).status), 200, "the README link of the site");
    assert.equal((await p.evaluate(() => window.__propflutter.lastError)), null);
    await p.close();
    assert.deepEqual(errs, []);
    // The module missing (www/pkg is built, not checked in): a visible message with what to do.
    const q = await browser.newPage({ viewport: { width: 1280, height: 720 } });
    await q.route("**/www/pkg/**", (r) => r.fulfill({ status: 404, body: "not found" }));
    await q.goto(base);
    await q.locator("#load-error").waitFor({ state: "visible", timeout: 20_000 });
    const text = await q.locator("#load-error").textContent();
    assert.match(text, /The WebAssembly module could not load \(www\/pkg\/propflutter\.js/);
    assert.match(text, /bash scripts\/serve\.sh/);
    assert.match(text, /bash scripts\/build-site\.sh/);
    assert.match(await q.locator("#status").textContent(), /could not start/);
    // Opened from a file: the same box, saying so.
    await q.unroute("**/www/pkg/**");
    await q.goto(pathToFileURL(path.join(dir, "index.html")).href);
    await q.locator("#load-error").waitFor({ state: "visible", timeout: 20_000 });
    assert.match(await q.locator("#load-error").textContent(), /opened from a file \(file:\/\/\).*serve the folder over http/);
    await q.close();
  } finally {
    await new Promise((ok) => site.close(ok));
    await rm(dir, { recursive: true, force: true });
  }
});

test("no uncaught page errors and no console errors", () => {
  assert.deepEqual(pageErrors, []);
  assert.deepEqual(consoleErrors, []);
});
