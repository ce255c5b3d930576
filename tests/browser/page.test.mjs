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
  await page.screenshot({ path: path.join(here, "page-goland.png") });
});

test("uniform-beam: slider disabled, Campbell diagram drawn", async () => {
  await page.selectOption("#preset", "uniform-beam");
  await page.waitForFunction(() => window.__propflutter.preset === "uniform-beam" && !window.__propflutter.busy);
  assert.ok(await page.locator("#fiber").isDisabled());
  assert.match(await page.locator("#status").textContent(), /Campbell \(\d+ speeds\): \d+\.\d ms/);
  assert.equal((await probe()).lastError, null);  await page.screenshot({ path: path.join(here, "page-uniform-beam.png") });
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
