// @ts-check
// A rejected case: the core's field shown next to the editor, its line selected, the plots marked
// stale.
import { message, state, ui } from "./state.js";
import { recordStale, recordSyntaxAt } from "./probe.js";
import { showError } from "./page.js";

/** Tokens of a dotted path `blade.stations[3].chord` → ["blade", "stations", 3, "chord"].
 * @param {string} field @returns {(string | number)[]} */
function pathTokens(field) {
  /** @type {(string | number)[]} */
  const out = [];
  for (const part of field.split(".")) {
    const m = part.match(/^([^[\]]*)((?:\[\d+\])*)$/);
    if (!m) { out.push(part); continue; }
    if (m[1]) out.push(m[1]);
    for (const ix of m[2].matchAll(/\[(\d+)\]/g)) out.push(Number(ix[1]));
  }
  return out;
}

/**
 * Where the path `tokens` is in the JSON `text`: [start, end] of the deepest key or element found
 * (a tiny JSON scanner; the text need not be valid JSON after the target).
 * @param {string} text @param {(string | number)[]} tokens @returns {[number, number] | null}
 */
function locateJsonPath(text, tokens) {
  let i = 0, best = null;
  const ws = () => { while (i < text.length && /\s/.test(text[i])) i++; };
  const str = () => { const s = i; i++; while (i < text.length && text[i] !== '"') { if (text[i] === "\\") i++; i++; } i++; return [s, i]; };
  /** @param {number} depth @returns {void} */
  function value(depth) {
    ws();
    const c = text[i];
    if (c === "{") {
      i++;
      for (;;) {
        ws();
        if (text[i] === "}") { i++; return; }
        if (text[i] !== '"') throw 0;
        const [ks, ke] = str();
        const key = text.slice(ks + 1, ke - 1);
        ws(); if (text[i] !== ":") throw 0; i++;
        if (depth < tokens.length && key === tokens[depth]) { best = [ks, ke]; if (depth === tokens.length - 1) { ws(); const vs = i; value(depth + 1); best = [ks, i]; void vs; throw 1; } value(depth + 1); }
        else value(tokens.length + 1);
        ws();
        if (text[i] === ",") { i++; continue; }
        if (text[i] === "}") { i++; return; }
        throw 0;
      }
    } else if (c === "[") {
      i++;
      let n = 0;
      for (;;) {
        ws();
        if (text[i] === "]") { i++; return; }
        const s = i;
        if (depth < tokens.length && n === tokens[depth]) {
          best = [s, s + 1];
          if (depth === tokens.length - 1) { value(depth + 1); best = [s, i]; throw 1; }
          value(depth + 1);
        } else value(tokens.length + 1);
        n++;
        ws();
        if (text[i] === ",") { i++; continue; }
        if (text[i] === "]") { i++; return; }
        throw 0;
      }
    } else if (c === '"') str();
    else { while (i < text.length && !/[,}\]\s]/.test(text[i])) i++; }
  }
  try { value(0); } catch (e) { /* found (1) or malformed (0): keep the deepest match */ }
  return best;
}

/** A case the core rejected (`e`): the error box, and its place in the editor where the core names one.
 * @param {unknown} e */
export function showCaseError(e) {
  const text = message(e);
  showError(text, "Case rejected");
  const m = text.match(/invalid input `([^`]+)`: ([\s\S]*)/);
  ui.caseEditor.open = true;
  ui.caseError.hidden = false;
  ui.caseError.replaceChildren();
  if (state.info) setStale(true);
  if (!m) { ui.caseError.textContent = text; return; }
  const [, field, msg] = m;
  if (field === "case" && /^JSON syntax:/.test(msg)) {
    const where = selectSyntaxError(msg);
    const b = document.createElement("code");
    b.className = "field";
    b.textContent = where ?? "case";
    ui.caseError.append("JSON syntax error at ", b, `: ${msg.replace(/^JSON syntax: /, "")} (selected in the editor)`);
    ui.caseError.dataset.field = "case";
    return;
  }
  const b = document.createElement("code");
  b.className = "field";
  b.textContent = field;
  const where = locateJsonPath(ui.caseJson.value, pathTokens(field));
  let lineText = "";
  if (where) {
    const line = ui.caseJson.value.slice(0, where[0]).split("\n").length;
    lineText = ` (line ${line})`;
    ui.caseJson.focus();
    ui.caseJson.setSelectionRange(where[0], where[1]);
    const lh = parseFloat(getComputedStyle(ui.caseJson).lineHeight) || 16;
    ui.caseJson.scrollTop = Math.max(0, (line - 3) * lh);
  }
  ui.caseError.append("Error in ", b, `${lineText}: ${msg}`);
  ui.caseError.dataset.field = field;
}

/**
 * A JSON syntax error of the core (field `case`, "JSON syntax: … at line L column C", the column in
 * UTF-8 bytes): select that place in the editor, from the start of the line's text to the column
 * (a missing comma: the value after which it is missing). Returns the "line L column C" text.
 * @param {string} msg @returns {string | null}
 */
function selectSyntaxError(msg) {
  const m = msg.match(/at line (\d+) column (\d+)/);
  if (!m) return null;
  const text = ui.caseJson.value, line = Number(m[1]), col = Number(m[2]);
  let start = 0;
  for (let l = 1; l < line && start >= 0; l++) start = text.indexOf("\n", start) + 1;
  if (start < 0 || (line > 1 && start === 0)) return null;
  const lineEnd = text.indexOf("\n", start) < 0 ? text.length : text.indexOf("\n", start);
  const enc = new TextEncoder();
  let at = start, bytes = 0;
  while (at < lineEnd && bytes < col - 1) { const ch = String.fromCodePoint(/** @type {number} */ (text.codePointAt(at))); /* at < lineEnd: a code point */ bytes += enc.encode(ch).length; at += ch.length; }
  const lead = start + (text.slice(start, lineEnd).length - text.slice(start, lineEnd).trimStart().length);
  ui.caseJson.focus();
  if (at > lead) ui.caseJson.setSelectionRange(lead, at); else ui.caseJson.setSelectionRange(start, Math.max(lineEnd, start + 1));
  const lh = parseFloat(getComputedStyle(ui.caseJson).lineHeight) || 16;
  ui.caseJson.scrollTop = Math.max(0, (line - 3) * lh);
  recordSyntaxAt({ line, column: col, offset: at });
  return `line ${line} column ${col}`;
}

/** Mark every plot stale after a rejected case (they still show the last valid case); cleared by a good load.
 * @param {boolean} on */
export function setStale(on) {
  recordStale(on);
  document.body.classList.toggle("stale", on);
  for (const b of document.querySelectorAll(".stale-badge")) /** @type {HTMLElement} */ (b).hidden = !on;
}
