// The view in the URL hash without a browser (www/app/url-codec.js): a view written and read back,
// what a link the page cannot show says, and the edited case's compression (node --test).
import { test } from "node:test";
import assert from "node:assert/strict";
import { b64url, decodeCase, encodeCase, parseHash, unb64url, viewHash } from "../../www/app/url-codec.js";

const PRESETS = ["sr3", "wing", "uniform-beam"];
/** @returns {import("../../www/app/url-codec.js").View} */
const view = (over = {}) => ({
  base: "sr3", presets: PRESETS, caseLink: null, model: null, hasMaterial: true, rotating: true, fiber: 30, rpm: 6685.04,
  phase: 2, speed: "7", mode: null, x: "mach", rotor: "rpm", freq: "hz", damp: "re_p",
  ldm: "0.5", ldlog: true, sec: 3, secm: "0.6", seck: "0.4", parts: "re", anim: false, big: false, ...over,
});

test("a preset's view is written in the page's order and read back", () => {
  const hash = viewHash(view());
  assert.equal(hash, "preset=sr3&fiber=30&rpm=6685&phase=2&speed=7&x=mach&rotor=rpm&freq=hz&damp=re_p&ldm=0.5&ldlog=1&sec=3&secm=0.6&seck=0.4&parts=re");
  const h = parseHash(hash ?? "", PRESETS);
  assert.deepEqual(h.notes, []);
  assert.equal(h.preset, "sr3");
  assert.equal(h.fiber, 30);
  assert.equal(h.rpm, 6685);
  assert.equal(h.phase, 2);
  assert.equal(h.speed, 7);
  assert.equal(h.x, "mach");
  assert.deepEqual([h.rotor, h.freq, h.damp], ["rpm", "hz", "re_p"]);
  assert.deepEqual([h.ldm, h.ldlog, h.sec, h.secm, h.seck, h.parts], [0.5, "1", 3, "0.6", "0.4", "re"]);
  assert.equal(h.anim, false);
  assert.equal(h.big, false);
  assert.equal(h.model, null);
  assert.equal(h.caseLink, null);
  assert.equal(h.mode, null);
});

test("least stable, a chosen mode, animation, projector mode and the Model panel round-trip", () => {
  for (const air of [
    { kind: /** @type {const} */ ("fixed"), air_density: 1.1, speed_of_sound: 330 },
    { kind: /** @type {const} */ ("altitude"), altitude_m: 5000 },
    { kind: /** @type {const} */ ("wind_tunnel"), total_pressure_pa: 90000, total_temperature_k: 280 },
  ]) {
    const model = { aero_pitch: "elastic_twist", air, structural_damping: 0.015, tip_loss: false };
    const h = parseHash(viewHash(view({ phase: -1, mode: "2", anim: true, big: true, model })) ?? "", PRESETS);
    assert.equal(h.phase, "least");
    assert.equal(h.mode, 2);
    assert.equal(h.anim, true);
    assert.equal(h.big, true);
    assert.deepEqual(h.model, model);
  }
  // The case's own air and tip loss: not written, read back as null.
  const own = { aero_pitch: "section_rotation", air: null, structural_damping: null, tip_loss: null };
  assert.deepEqual(parseHash(viewHash(view({ model: own })) ?? "", PRESETS).model, own);
});

test("no fibre sweep or rotor speed for a case without them", () => {
  assert.doesNotMatch(viewHash(view({ hasMaterial: false })) ?? "", /fiber=|rpm=/);
  const wing = viewHash(view({ rotating: false })) ?? "";
  assert.match(wing, /fiber=30/);
  assert.doesNotMatch(wing, /rpm=/);
});

test("an edited case waits for its compressed text, then goes last", () => {
  assert.equal(viewHash(view({ base: "{\"name\":\"x\"}" })), null);
  const hash = viewHash(view({ base: "{\"name\":\"x\"}", caseLink: "abc_-" })) ?? "";
  assert.ok(hash.endsWith("&case=abc_-"), hash);
  assert.doesNotMatch(hash, /preset=/);
  assert.equal(parseHash(hash, PRESETS).caseLink, "abc_-");
});

test("what a link cannot show is said, and clamped or dropped", () => {
  const h = parseHash("preset=nope&fiber=120&mode=0&x=time&rpm=-5&phase=", PRESETS);
  assert.equal(h.preset, "sr3");
  assert.equal(h.fiber, 90);
  assert.equal(h.mode, null);
  assert.equal(h.x, null);
  assert.equal(h.rpm, null);
  assert.equal(h.phase, null);
  assert.equal(h.notes.length, 2);
  assert.match(h.notes[0], /“nope” is not a preset \(sr3, wing, uniform-beam\): showing sr3/);
  assert.match(h.notes[1], /120° is outside −90 … 90°: shown at 90°/);
  assert.match(parseHash("fiber=abc", PRESETS).notes[0], /“abc” is not a number/);
  assert.equal(parseHash("fiber=-33.6", PRESETS).fiber, -34);
  assert.equal(parseHash("", PRESETS).preset, "sr3");
});

test("base64url round-trips every byte; the edited case round-trips through deflate-raw", async () => {
  const bytes = Uint8Array.from({ length: 256 }, (_, i) => i);
  const text = b64url(bytes);
  assert.match(text, /^[A-Za-z0-9_-]+$/);
  assert.deepEqual(unb64url(text), bytes);
  for (let n = 0; n < 5; n++) assert.deepEqual(unb64url(b64url(bytes.slice(0, n))), bytes.slice(0, n));
  const json = JSON.stringify({ name: "edited", blade: { chord_m: 0.25, note: "σ ζ Λ_F" }, list: Array.from({ length: 50 }, (_, i) => i) }, null, 2);
  const link = await encodeCase(json);
  assert.match(link, /^[A-Za-z0-9_-]+$/);
  assert.ok(link.length < json.length);
  assert.equal(await decodeCase(link), JSON.stringify(JSON.parse(json))); // the JSON without its spacing
  await assert.rejects(encodeCase("{not json"));
});
