// The page's queues without a browser (www/app/queues.js): the studies worker's coalescing channel
// and the drawing queue's choice of the next plot (node --test).
import { test } from "node:test";
import assert from "node:assert/strict";
import { coalescing, nextDrawKey } from "../../www/app/queues.js";

/** A fake call: each is answered when the test says so (`answer(i)`), in any order. */
function fakeCalls() {
  /** @type {{fn: string, args: unknown, resolve: (r: string) => void}[]} */
  const calls = [];
  const run = (/** @type {string} */ fn, /** @type {unknown} */ args) => new Promise((resolve) => calls.push({ fn, args, resolve }));
  return { calls, run, answer: (/** @type {number} */ i) => calls[i].resolve(`${calls[i].fn}(${calls[i].args})`) };
}
const tick = () => new Promise((r) => setTimeout(r, 0));

test("a channel runs one call at a time and then only the newest request", async () => {
  const { calls, run, answer } = fakeCalls();
  let superseded = 0;
  const ch = coalescing(run, () => { superseded += 1; });
  const a = ch("sweep", 1);
  const b = ch("sweep", 2); // waits
  const c = ch("sweep", 3); // replaces b
  assert.equal(calls.length, 1, "one call in flight");
  assert.equal(await b, null, "the replaced request resolves to null at once");
  assert.equal(superseded, 1);
  answer(0);
  // `a` was superseded while it ran (a newer request came): dropped too.
  assert.equal(await a, null);
  assert.equal(superseded, 2);
  await tick();
  assert.equal(calls.length, 2, "the newest request runs next");
  assert.equal(calls[1].args, 3);
  answer(1);
  assert.equal(await c, "sweep(3)");
  assert.equal(superseded, 2);
});

test("a channel's request without a newer one gets its reply; the channels are independent", async () => {
  const { calls, run, answer } = fakeCalls();
  const one = coalescing(run), two = coalescing(run);
  const a = one("campbell", "x"), b = two("shapes", "y");
  assert.equal(calls.length, 2, "each channel has its own call in flight");
  answer(1);
  answer(0);
  assert.equal(await a, "campbell(x)");
  assert.equal(await b, "shapes(y)");
  const c = one("campbell", "z");
  await tick();
  answer(2);
  assert.equal(await c, "campbell(z)");
});

test("the drawing queue draws the first urgent plot, else the oldest, one entry per plot", () => {
  /** @type {Map<string, {urgent: boolean}>} */
  const q = new Map();
  assert.equal(nextDrawKey(q), undefined);
  q.set("fiber", { urgent: false });
  q.set("campbell", { urgent: false });
  assert.equal(nextDrawKey(q), "fiber");
  q.set("flutter-damping", { urgent: true });
  q.set("flutter-frequency", { urgent: true });
  assert.equal(nextDrawKey(q), "flutter-damping");
  q.delete("flutter-damping");
  assert.equal(nextDrawKey(q), "flutter-frequency");
  q.delete("flutter-frequency");
  // A plot asked for again goes to the end (scheduleDraw deletes and sets it).
  q.delete("fiber");
  q.set("fiber", { urgent: false });
  assert.equal(nextDrawKey(q), "campbell");
});
