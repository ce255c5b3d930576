#!/usr/bin/env bash
# Run every test: the format check (cargo fmt --check, rustfmt.toml), native unit and validation tests (cargo test --release: src/**, tests/*.rs),
# clippy on both targets (-D warnings), the wasm build, the JS unit tests (node --test tests/js), the type
# check of www/ (tsc --noEmit), and the browser test (headless Chromium + playwright-core, node --test).
# Installs what is missing: rustfmt, clippy, wasm32 target, wasm-bindgen-cli (Cargo.lock version), Debian chromium and
# chromium-driver (apt), playwright-core and typescript (npm ci in tests/browser). Exits non-zero on any failure.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

need cargo "install Rust with rustup"
need python3 "install python3 (it serves the page for the browser test)"

TMP="$(mktemp -d)"
SERVER_PID=""
cleanup() {
  if [[ -n "$SERVER_PID" ]] && kill -0 "$SERVER_PID" 2>/dev/null; then
    kill "$SERVER_PID" 2>/dev/null || true
    wait "$SERVER_PID" 2>/dev/null || true
  fi
  rm -rf "$TMP"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

declare -A RESULT=()
STAGES=()
record() { STAGES+=("$1"); RESULT["$1"]="$2"; }

# 0. Format check (rustfmt.toml), before the native tests.
say "Format: cargo fmt --check"
if { cargo fmt --version >/dev/null 2>&1 || rustup component add rustfmt; } && cargo fmt --check; then
  record "format (cargo fmt --check)" ok
else
  record "format (cargo fmt --check)" FAILED
fi

# 1. Native tests.
say "Native tests: cargo test --release"
if cargo test --release --no-fail-fast 2>&1 | tee "$TMP/cargo-test.log"; then
  record "native tests (cargo test --release)" ok
else
  record "native tests (cargo test --release)" FAILED
fi

# 2. Clippy on both targets (native with all targets, wasm library), warnings as errors.
say "Clippy: native (--all-targets) and wasm32 (--lib), -D warnings"
if ensure_clippy && ensure_wasm_target && (run_clippy); then
  record "clippy (native and wasm32)" ok
else
  record "clippy (native and wasm32)" FAILED
fi

# 3. wasm build.
say "wasm build"
if ensure_wasm_target && ensure_wasm_bindgen && (build_wasm); then
  record "wasm build" ok
else
  record "wasm build" FAILED
fi

# 4. JS unit tests: the page's pure logic (URL hash, queues, the worker protocol, display units),
#    node only, a few seconds; after the wasm build, so that the core's unit conversions are
#    checked too (units.test.mjs skips them when www/pkg is not built).
say "JS unit tests: node --test tests/js"
need node "install node (Debian: apt-get install nodejs npm)"
if (cd "$ROOT/tests/js" && node --test --test-reporter=spec ./*.test.mjs) 2>&1 | tee "$TMP/js-unit.log"; then
  record "JS unit tests (node --test tests/js)" ok
else
  record "JS unit tests (node --test tests/js)" FAILED
fi

# 5. Type check of www/ (tsc --noEmit, checkJs; the page and the worker), after the wasm build
#    (its www/pkg/propflutter.d.ts types the wasm module). typescript is a pinned devDependency of
#    tests/browser (npm ci).
if [[ "${RESULT["wasm build"]}" == ok ]]; then
  say "Type check: tsc -p www, tsc -p www/tsconfig.worker.json"
  if ensure_browser_test_deps && (cd "$ROOT/tests/browser" && npx --no-install tsc -p ../../www \
        && npx --no-install tsc -p ../../www/tsconfig.worker.json); then
    record "type check (tsc --noEmit, www)" ok
  else
    record "type check (tsc --noEmit, www)" FAILED
  fi
else
  record "type check (tsc --noEmit, www)" "SKIPPED (wasm build failed)"
fi

# 6. Browser test (needs the wasm build).
if [[ "${RESULT["wasm build"]}" == ok ]]; then
  say "Browser test"
  if ! { ensure_chromium && ensure_browser_test_deps; }; then
    die "could not install chromium / playwright-core for the browser test"
  fi
  SERVE_QUIET=1 python3 "$ROOT/scripts/serve.py" --port 0 --bind 127.0.0.1 --port-file "$TMP/port" \
    >"$TMP/server.log" 2>&1 &
  SERVER_PID=$!
  for _ in $(seq 1 100); do
    [[ -s "$TMP/port" ]] && break
    kill -0 "$SERVER_PID" 2>/dev/null || { cat "$TMP/server.log" >&2; die "the HTTP server did not start"; }
    sleep 0.1
  done
  [[ -s "$TMP/port" ]] || die "the HTTP server did not report its port"
  URL="http://127.0.0.1:$(cat "$TMP/port")/"
  echo "page served at $URL (server pid $SERVER_PID)"
  if (cd "$ROOT/tests/browser" && PROPFLUTTER_URL="$URL" CHROMIUM="$CHROMIUM" \
        node --test --test-reporter=spec page.test.mjs) 2>&1 | tee "$TMP/browser.log"; then
    record "browser test (node --test)" ok
  else
    record "browser test (node --test)" FAILED
  fi
else
  record "browser test (node --test)" "SKIPPED (wasm build failed)"
fi

# Summary: the runners' own summary lines, then one line per stage.
say "Summary"
grep -E '^test result:' "$TMP/cargo-test.log" || true
if [[ -f "$TMP/js-unit.log" ]]; then
  grep -E '^ℹ (tests|pass|fail) ' "$TMP/js-unit.log" | sed 's/^/JS unit: /' || true
fi
if [[ -f "$TMP/browser.log" ]]; then
  grep -E '^ℹ (tests|pass|fail|cancelled|skipped|todo|duration_ms) ' "$TMP/browser.log" || true
fi
failed=0
for s in "${STAGES[@]}"; do
  printf '  %-40s %s\n' "$s" "${RESULT[$s]}"
  [[ "${RESULT[$s]}" == ok ]] || failed=1
done
if [[ $failed -ne 0 ]]; then
  echo "SOME TESTS FAILED"
  exit 1
fi
echo "ALL TESTS PASSED"
