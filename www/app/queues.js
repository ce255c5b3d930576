// @ts-check
// The page's two queues as pure logic (no DOM, no workers), so that node can test them
// (tests/js/queues.test.mjs): the coalescing channel of the studies worker (workers.js `chan`) and
// the choice of the next plot of the drawing queue (draw-queue.js).

/**
 * A coalescing channel over `run` (a call that resolves once): at most one call in flight; while it
 * runs only the newest request waits. A superseded request (or the reply to one) resolves to null,
 * and `onSuperseded` is called for it.
 * @template A, R
 * @param {(fn: string, args: A) => Promise<R>} run
 * @param {() => void} [onSuperseded]
 * @returns {(fn: string, args: A) => Promise<R | null>}
 */
export function coalescing(run, onSuperseded = () => {}) {
  /** @typedef {{fn: string, args: A, resolve: (r: R | null) => void, gen: number}} Job */
  /** @type {{busy: boolean, next: Job | null, gen: number}} */
  const ch = { busy: false, next: null, gen: 0 };
  const pump = () => {
    if (ch.busy || !ch.next) return;
    const job = ch.next;
    ch.next = null;
    ch.busy = true;
    run(job.fn, job.args).then((r) => {
      ch.busy = false;
      if (job.gen === ch.gen) job.resolve(r); else { onSuperseded(); job.resolve(null); }
      pump();
    });
  };
  return (fn, args) => new Promise((resolve) => {
    const gen = ++ch.gen;
    if (ch.next) { onSuperseded(); ch.next.resolve(null); }
    ch.next = { fn, args, resolve, gen };
    pump();
  });
}

/**
 * The key of the plot to draw next from `queue` (key → entry, in the order asked for, each plot
 * once with its newest drawing): the first urgent one, else the first; undefined when it is empty.
 * @param {Map<string, {urgent: boolean}>} queue
 * @returns {string | undefined}
 */
export function nextDrawKey(queue) {
  for (const [key, entry] of queue) if (entry.urgent) return key;
  return queue.keys().next().value;
}
