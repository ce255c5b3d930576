#!/usr/bin/env bash
# Build the wasm module and serve the page at http://127.0.0.1:8000 (PORT=... to change).
# Installs what is missing: the wasm32 target (rustup) and wasm-bindgen-cli at the version of
# Cargo.lock (cargo install). Quick when everything is installed and built.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

PORT="${PORT:-8000}"
need python3 "install python3 (it serves the page)"
ensure_wasm_target
ensure_wasm_bindgen
build_wasm

say "Serving the page"
echo "Open http://127.0.0.1:$PORT/"
exec python3 "$ROOT/scripts/serve.py" --port "$PORT" --bind 127.0.0.1
