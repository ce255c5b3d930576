// Display units without a browser: the page's rules (www/app/display-units.js) and the core's
// conversions and unit texts the page calls (`rotor_display`, `rotor_to_rpm`, `unit_labels`, …; the
// wasm module of www/pkg, skipped when it is not built) (node --test).
import { test } from "node:test";
import assert from "node:assert/strict";
import { existsSync, readFileSync } from "node:fs";
import { offLine, rpmBoxNumber, unitsFrom } from "../../www/app/display-units.js";

const PKG = new URL("../../www/pkg/", import.meta.url);
const built = existsSync(new URL("propflutter_bg.wasm", PKG));

test("the radio groups' units, rpm, Hz and Re p when none is checked", () => {
  assert.deepEqual(unitsFrom(() => undefined), { rotor: "rpm", freq: "hz", damp: "re_p" });
  const chosen = { "u-rotor": "rad/s", "u-freq": "rad/s", "u-damp": "ratio" };
  assert.deepEqual(unitsFrom((name) => chosen[/** @type {keyof typeof chosen} */ (name)]), { rotor: "rad/s", freq: "rad/s", damp: "ratio" });
});

test("the rotor-speed box: whole rpm, rad/s to 0.1", () => {
  assert.equal(rpmBoxNumber(6684.6, { rotor: "rpm", freq: "hz", damp: "re_p" }), 6685);
  assert.equal(rpmBoxNumber(700.04, { rotor: "rad/s", freq: "hz", damp: "re_p" }), 700);
  assert.equal(rpmBoxNumber(700.06, { rotor: "rad/s", freq: "hz", damp: "re_p" }), 700.1);
});

test("a rotor speed off the operating line, with 0.5 rpm of slack; none without a fibre sweep on a line", () => {
  const info = { rotating: true, has_material: true, aerodynamics: true, rpm_min: 5000, rpm_max: 7000 };
  assert.equal(offLine(info, 6000), null);
  assert.equal(offLine(info, 7000.5), null);
  assert.equal(offLine(info, 7000.6), "above");
  assert.equal(offLine(info, 4999.4), "below");
  assert.equal(offLine({ ...info, rotating: false }, 0), null);
  assert.equal(offLine({ ...info, has_material: false }, 0), null);
  assert.equal(offLine({ ...info, aerodynamics: false }, 0), null);
  assert.equal(offLine(null, 0), null);
});

test("the core's rotor-speed and frequency conversions round-trip in every display unit", { skip: !built && "www/pkg is not built" }, async () => {
  const pf = await import(new URL("propflutter.js", PKG).href);
  await pf.default({ module_or_path: readFileSync(new URL("propflutter_bg.wasm", PKG)) });
  for (const rotor of ["rpm", "rad/s"]) {
    const units = { rotor, freq: "hz", damp: "re_p" };
    for (const rpm of [0, 1, 2450, 6685.04]) {
      const shown = pf.rotor_display(rpm, units);
      assert.ok(Math.abs(pf.rotor_to_rpm(shown, units) - rpm) <= 1e-9 * Math.max(1, rpm), `${rotor} ${rpm}`);
    }
  }
  const rpm = { rotor: "rpm", freq: "hz", damp: "re_p" }, rad = { rotor: "rad/s", freq: "rad/s", damp: "g" };
  assert.equal(pf.rotor_display(6000, rpm), 6000);
  assert.ok(Math.abs(pf.rotor_display(6000, rad) - 6000 * 2 * Math.PI / 60) < 1e-9);
  assert.match(pf.rotor_text(6000, rpm), /6000 rpm/);
  assert.match(pf.rotor_text(6000, rad), /rad\/s/);
  assert.match(pf.frequency_text(100, rpm), /Hz/);
  assert.match(pf.frequency_text(100, rad), /rad\/s/);
  const L = pf.unit_labels(rpm);
  for (const k of ["frequency", "rotor", "rotor_symbol", "damping_caption", "frequency_of_root", "engine_order"]) assert.equal(typeof L[k], "string", k);
  assert.notEqual(pf.unit_labels(rad).frequency, L.frequency);
});
