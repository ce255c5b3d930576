#!/usr/bin/env bash
# Write a self-contained static site folder: the page, its ES modules (www/main.js, www/app/*.js),
# its worker, the built WebAssembly module and the preset case files, with relative URLs only, so
# that any static web host can serve it from any sub-path (https://example.org/some/path/).
#
#   bash scripts/build-site.sh [--no-build] [OUT_DIR]      (default OUT_DIR: site/ in the repository)
#
# Builds the wasm module first (as scripts/serve.sh does; --no-build copies the www/pkg already
# built). OUT_DIR is replaced if it is a folder this script wrote before (it holds .propflutter-site)
# or empty; any other existing folder is refused.
set -euo pipefail
CALLER_PWD="$PWD" # common.sh changes to the repository root
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

BUILD=1
OUT=""
for a in "$@"; do
  case "$a" in
    --no-build) BUILD=0 ;;
    -h|--help) sed -n '2,11p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) die "unknown option $a (use --no-build)" ;;
    *) [[ -z "$OUT" ]] || die "one output folder only"; OUT="$a" ;;
  esac
done
OUT="${OUT:-$ROOT/site}"
[[ "$OUT" = /* ]] || OUT="$CALLER_PWD/$OUT"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
[[ "$OUT" != "$ROOT" && "$OUT" != "/" ]] || die "refusing to write the site into $OUT"
if [[ -n "$(ls -A "$OUT")" && ! -f "$OUT/.propflutter-site" ]]; then
  die "$OUT is not empty and was not written by this script; choose another folder"
fi

if [[ $BUILD -eq 1 ]]; then
  ensure_wasm_target
  ensure_wasm_bindgen
  build_wasm
fi
[[ -f "$WASM_OUT/propflutter.js" && -f "$WASM_OUT/propflutter_bg.wasm" ]] ||
  die "www/pkg is not built: run without --no-build (or bash scripts/serve.sh)"

say "Writing the static site to $OUT"
find "$OUT" -mindepth 1 -delete
mkdir -p "$OUT/www/pkg" "$OUT/www/app" "$OUT/presets"
cp "$ROOT/index.html" "$ROOT/README.md" "$OUT/"
cp "$ROOT/www/main.js" "$ROOT/www/worker.js" "$ROOT/www/style.css" "$OUT/www/"
cp "$ROOT/www/app/"*.js "$OUT/www/app/"
cp "$WASM_OUT/propflutter.js" "$WASM_OUT/propflutter_bg.wasm" "$WASM_OUT/build-id.txt" "$OUT/www/pkg/"
cp "$ROOT/presets/"*.json "$OUT/presets/"
echo "propflutter static site, written by scripts/build-site.sh" > "$OUT/.propflutter-site"

# Relative URLs only: an absolute src/href ("/www/…") would break under a sub-path.
if grep -nE '(src|href)="/' "$OUT/index.html"; then die "index.html has an absolute URL (above)"; fi
# Every module, worker and wasm file the scripts load is in the folder, by a relative URL.
for js in "$OUT/www/main.js" "$OUT/www/worker.js" "$OUT/www/app/"*.js; do
  while read -r spec; do
    [[ "$spec" == ./* || "$spec" == ../* ]] || die "${js#"$OUT"/} loads $spec: not a relative URL"
    [[ -f "$(dirname "$js")/$spec" ]] || die "${js#"$OUT"/} loads $spec, which is not in the site"
  done < <(grep -oE '(from|import\(|new URL\() *"[^"]+"' "$js" | sed -E 's/.*"([^"]+)"/\1/')
done

(cd "$OUT" && find . -type f ! -name .propflutter-site | sort | while read -r f; do printf '  %-32s %9s bytes\n' "${f#./}" "$(stat -c %s "$f")"; done)
echo "Serve $OUT with any static web server (.wasm as application/wasm), e.g.: python3 -m http.server -d '$OUT'"
