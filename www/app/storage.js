// @ts-check
// Flutter solutions kept across visits (IndexedDB): those the page keeps for the slider's nearest
// angles (flutter.js, `kept`), per build of the wasm module and per case, so that a reload draws
// the slider's angle at once while the workers solve it again. Best effort: without IndexedDB or
// the build's id (www/pkg/build-id.txt, the wasm file's SHA-256, written with it by the build)
// nothing is kept, and a failure only writes a console warning. A solution of another build is
// never read: the store drops every entry of other builds when it opens.
/** @typedef {import("./protocol.js").FlutterSolution} FlutterSolution */
const DB_NAME = "propflutter", STORE = "solutions";
/** At most this many solutions in all (the oldest go first): about 0.3 MB each for SR-3. */
const MAX_KEPT = 60;
/** The page's use of a solution; raised when that changes, so that older entries are not read. */
const SCHEMA = 1;

/** @param {string} what @param {unknown} e */
const warn = (what, e) => console.warn(`stored solutions: ${what}: ${e instanceof Error ? e.message : String(e)}`);

/** The build's id, or null. */
const buildId = () => fetch(new URL("../pkg/build-id.txt", import.meta.url), { cache: "no-store" })
  .then((r) => (r.ok ? r.text() : null))
  .then((t) => (t && /^[0-9a-f]{16,64}$/.test(t.trim()) ? t.trim() : null))
  .catch(() => null);

/** The result of an IndexedDB request. @template T @param {IDBRequest<T>} r @returns {Promise<T>} */
const request = (r) => new Promise((ok, fail) => { r.onsuccess = () => ok(r.result); r.onerror = () => fail(r.error); });

/** @type {Promise<{db: IDBDatabase, build: string} | null> | null} */
let opened = null;
/** The database, with the other builds' entries dropped; null where there is none. */
function database() {
  opened ??= (async () => {
    const id = await buildId();
    if (!id || !globalThis.indexedDB || !globalThis.crypto?.subtle) return null;
    const build = `${id}-${SCHEMA}`;
    const open = indexedDB.open(DB_NAME, 2);
    open.onupgradeneeded = () => {
      const d = open.result;
      if (d.objectStoreNames.contains(STORE)) d.deleteObjectStore(STORE);
      d.createObjectStore(STORE).createIndex("at", "at"); // the oldest found without reading a solution
    };
    const db = await request(open);
    const store = db.transaction(STORE, "readwrite").objectStore(STORE);
    for (const key of await request(store.getAllKeys())) if (!String(key).startsWith(`${build}|`)) store.delete(key);
    return { db, build };
  })().catch((e) => { warn("not available", e); return null; });
  return opened;
}

/** The key prefix of the case `key` (flutter.js: the core's JSON of the case, model choices applied),
 * hashed once per case (every solution the page keeps is stored under it). */
/** @type {{key: string | null, value: string}} */
let lastPrefix = { key: null, value: "" };
/** @param {string} build @param {string} key */
async function prefix(build, key) {
  if (lastPrefix.key !== key) {
    const h = new Uint8Array(await crypto.subtle.digest("SHA-256", new TextEncoder().encode(key)));
    lastPrefix = { key, value: `${build}|${[...h.slice(0, 12)].map((b) => b.toString(16).padStart(2, "0")).join("")}|` };
  }
  return lastPrefix.value;
}

/** The solutions kept for the case `key`: fibre angle [deg] → solution (empty where none).
 * @param {string} key @returns {Promise<Map<number, FlutterSolution>>} */
export async function storedSolutions(key) {
  const out = new Map();
  try {
    const s = await database();
    if (!s) return out;
    const p = await prefix(s.build, key);
    const store = s.db.transaction(STORE, "readonly").objectStore(STORE);
    for (const v of await request(store.getAll(IDBKeyRange.bound(p, `${p}\uffff`)))) out.set(v.fiber, v.solution);
  } catch (e) { warn("reading", e); }
  return out;
}

/** Keep `solution` at fibre angle `fiber` of the case `key`, and forget `dropped` angles of it;
 *  true once the entry is written. */
/** @param {string} key @param {number} fiber @param {FlutterSolution} solution @param {number[]} [dropped] */
export async function storeSolution(key, fiber, solution, dropped = []) {
  try {
    const s = await database();
    if (!s) return false;
    const p = await prefix(s.build, key);
    const tx = s.db.transaction(STORE, "readwrite");
    const written = new Promise((ok) => { tx.oncomplete = () => ok(true); tx.onabort = () => ok(false); });
    const store = tx.objectStore(STORE);
    store.put({ fiber, solution, at: Date.now() }, `${p}${fiber}`);
    for (const f of dropped) store.delete(`${p}${f}`);
    // Beyond MAX_KEPT the oldest go, found by the index on `at` (keys only: reading the solutions
    // back would take the main thread tens of milliseconds).
    let excess = (await request(store.count())) - MAX_KEPT;
    if (excess > 0) {
      const cursor = store.index("at").openKeyCursor();
      await /** @type {Promise<void>} */ (new Promise((ok, fail) => {
        cursor.onsuccess = () => {
          const c = cursor.result;
          if (!c || excess <= 0) return ok();
          store.delete(c.primaryKey);
          excess -= 1;
          c.continue();
        };
        cursor.onerror = () => fail(cursor.error);
      }));
    }
    return await written;
  } catch (e) { warn("writing", e); return false; }
}
