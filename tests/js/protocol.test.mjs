// The worker protocol without workers (www/app/protocol.js): the split of the interblade phases and
// of the approximants over the flutter workers, the messages each worker gets, and the job keys
// that join the workers' replies (node --test).
import { test } from "node:test";
import assert from "node:assert/strict";
import * as P from "../../www/app/protocol.js";

test("the phases split over the workers: each phase once, worker w the phases i % n == w", () => {
  assert.deepEqual(P.splitPhases(8, 2), [[0, 2, 4, 6], [1, 3, 5, 7]]);
  assert.deepEqual(P.splitPhases(7, 3), [[0, 3, 6], [1, 4], [2, 5]]);
  assert.deepEqual(P.splitPhases(1, 4), [[0], [], [], []]);
  for (const [b, n] of [[1, 1], [5, 2], [8, 4], [3, 4], [16, 3]]) {
    const parts = P.splitPhases(b, n);
    assert.equal(parts.length, n);
    assert.deepEqual(parts.flat().sort((x, y) => x - y), Array.from({ length: b }, (_, i) => i), `b ${b}, n ${n}`);
    assert.ok(Math.max(...parts.map((p) => p.length)) - Math.min(...parts.map((p) => p.length)) <= 1, "balanced");
  }
});

test("each worker gets its share of a job; a worker without phases gets none", () => {
  const phases = P.splitPhases(3, 4);
  const solve = P.solveMsg(5, 9, 30);
  const to = P.workerMessages(solve, phases, 4);
  assert.deepEqual(to.map(([i]) => i), [0, 1, 2]);
  assert.deepEqual(to.map(([, m]) => m), [0, 1, 2].map((i) => ({ type: "solve", token: 5, seq: 9, fiber: 30, phases: [i] })));
  const row = P.workerMessages(P.rowMsg(5, 10, -90, true), P.splitPhases(4, 2), 2);
  assert.deepEqual(row.map(([, m]) => m), [{ type: "row", token: 5, seq: 10, fiber: -90, margin: true, phases: [0, 2] }, { type: "row", token: 5, seq: 10, fiber: -90, margin: true, phases: [1, 3] }]);
  // Before the workers are ready (no phases yet) a job goes whole to every worker.
  assert.deepEqual(P.workerMessages(P.presolveMsg(5, 11, 2), null, 2).map(([, m]) => m), [P.presolveMsg(5, 11, 2), P.presolveMsg(5, 11, 2)]);
  // A load tells each worker its share of the approximants.
  assert.deepEqual(P.workerMessages(P.loadMsg(6, "sr3"), phases, 2).map(([, m]) => m),
    [{ type: "load", token: 6, source: "sr3", share: 0, shares: 2 }, { type: "load", token: 6, source: "sr3", share: 1, shares: 2 }]);
});

test("the approximant slots split over the workers in batches, each slot once", () => {
  for (const [total, count, per] of [[10, 2, 3], [17, 3, 4], [5, 1, 64], [0, 2, 4]]) {
    const seen = [];
    for (let index = 0; index < count; index++) {
      const share = { index, count, next: 0 };
      for (;;) {
        const { batch, next } = P.shareBatch(share, total, per);
        assert.ok(batch.length <= per);
        assert.ok(batch.every((i) => i % count === index));
        share.next = next;
        if (batch.length === 0) break;
        seen.push(...batch);
      }
      assert.equal(share.next, total);
    }
    assert.deepEqual(seen.sort((a, b) => a - b), Array.from({ length: total }, (_, i) => i));
  }
});

test("replies find their job: a solve's curves and solution are two jobs, an error ends its own", () => {
  const solve = P.solveMsg(3, 7, 10);
  assert.equal(P.jobKey("solve", 3, 7), "solve:3:7");
  assert.equal(P.jobKey("load", 3), "load:3:");
  assert.equal(P.jobKey(P.replyJob(P.curvesMsg(solve, null, 1)), 3, 7), "curves:3:7");
  assert.equal(P.jobKey(P.replyJob(P.solutionMsg(solve, null, 1)), 3, 7), "solve:3:7");
  assert.equal(P.replyJob(P.presolvedMsg(P.presolveMsg(3, 8, 12), null, 1)), "presolve");
  assert.equal(P.replyJob(P.rowResultMsg(P.rowMsg(3, 9, 0), null, 1)), "row");
  assert.equal(P.replyJob(P.readyMsg(3, 1, [0, 90])), "load");
  assert.equal(P.errorJob(P.errorMsg(3, 7, "solve", "x")), "solve");
  assert.equal(P.errorJob(P.errorMsg(3, 9, "row", "x")), "row");
  assert.equal(P.errorJob(P.errorMsg(3, undefined, "setup", "x")), "load");
  assert.equal(P.errorJob(P.errorMsg(3, undefined, "init", "x")), "load");
  assert.ok(P.isSolveJob("solve:3:7") && P.isSolveJob("curves:3:7") && P.isSolveJob("presolve:3:8"));
  assert.ok(!P.isSolveJob("row:3:9") && !P.isSolveJob("load:3:"));
});

test("the messages carry what the comment of each type says, and nothing undefined", () => {
  const m = P.rowMsg(1, 2, 3);
  assert.deepEqual(m, { type: "row", token: 1, seq: 2, fiber: 3, margin: false });
  assert.deepEqual(P.rowResultMsg(m, "row", 4), { type: "rowResult", token: 1, seq: 2, fiber: 3, row: "row", margin: false, ms: 4 });
  assert.deepEqual(P.solutionMsg(P.solveMsg(1, 2, 3), "s", 5, true), { type: "solution", token: 1, seq: 2, fiber: 3, solution: "s", ms: 5, presolved: true });
  assert.ok(!("presolved" in P.solutionMsg(P.solveMsg(1, 2, 3), "s", 5)));
  assert.ok(!("reused" in P.readyMsg(1, 2, [])));
  assert.equal(P.readyMsg(1, 2, [], true).reused, true);
  assert.ok(!("seq" in P.errorMsg(1, undefined, "setup", "e")));
  assert.deepEqual(P.callMsg(4, "campbell", ["sr3"]), { type: "call", id: 4, fn: "campbell", args: ["sr3"] });
  assert.deepEqual(P.resultMsg(4, "campbell", 1, 2), { type: "result", id: 4, fn: "campbell", result: 1, ms: 2 });
  assert.deepEqual(P.callErrorMsg(4, "campbell", "no"), { type: "callError", id: 4, fn: "campbell", message: "no" });
});
