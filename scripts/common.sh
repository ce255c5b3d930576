# Shared helpers of scripts/serve.sh and scripts/test.sh (sourced, not run).
# Each ensure_* function checks first and installs only what is missing or at the wrong version.

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

# rustup/cargo installs put binaries in ~/.cargo/bin; make sure they are found in non-login shells.
if [[ -f "${CARGO_HOME:-$HOME/.cargo}/env" ]]; then
  # shellcheck disable=SC1091
  source "${CARGO_HOME:-$HOME/.cargo}/env"
fi
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
export DEBIAN_FRONTEND=noninteractive

TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
WASM_OUT="$ROOT/www/pkg"

say() { printf '\n==> %s\n' "$*"; }
die() { printf 'error: %s\n' "$*" >&2; exit 1; }

need() { command -v "$1" >/dev/null 2>&1 || die "$1 not found: $2"; }

# The wasm-bindgen version pinned in Cargo.lock (the CLI must match it exactly).
wasm_bindgen_version() {
  awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' "$ROOT/Cargo.lock"
}

ensure_wasm_target() {
  need rustup "install rustup (https://rustup.rs) first"
  if rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    echo "wasm32-unknown-unknown target: installed"
  else
    say "Installing the wasm32-unknown-unknown target"
    rustup target add wasm32-unknown-unknown || return 1
  fi
}

ensure_clippy() {
  if cargo clippy --version >/dev/null 2>&1; then
    echo "clippy: $(cargo clippy --version)"
  else
    need rustup "install rustup (https://rustup.rs) first"
    say "Installing the clippy component"
    rustup component add clippy || return 1
  fi
}

# Clippy with warnings as errors on both targets: the native crate with its tests, benches and the
# CLI, and the wasm library (src/web included).
run_clippy() {
  cargo clippy --all-targets --release -- -D warnings || return 1
  cargo clippy --lib --target wasm32-unknown-unknown --profile wasm -- -D warnings || return 1
}

ensure_wasm_bindgen() {
  local want have
  want="$(wasm_bindgen_version)"
  [[ -n "$want" ]] || die "no wasm-bindgen entry in Cargo.lock"
  have="$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)"
  if [[ "$have" == "$want" ]]; then
    echo "wasm-bindgen-cli $have: installed"
  else
    say "Installing wasm-bindgen-cli $want (found: ${have:-none}; takes about 4 minutes)"
    # No --locked: the upstream lock pins a webpki-roots the registry mirror lacks.
    # --no-default-features drops rustls/aws-lc (no C build); TLS is only for remote WebDriver.
    cargo install wasm-bindgen-cli --version "=$want" --no-default-features --force || return 1
  fi
}

build_wasm() {
  say "Building the wasm module"
  cargo build --profile wasm --lib --target wasm32-unknown-unknown || return 1
  # With its TypeScript declarations (propflutter.d.ts): the type check of www/ reads them.
  wasm-bindgen --target web --out-dir "$WASM_OUT" \
    "$TARGET_DIR/wasm32-unknown-unknown/wasm/propflutter.wasm" || return 1
  # The build's id for the solutions the page keeps across visits (www/app/storage.js): another
  # build never reads them.
  sha256sum "$WASM_OUT/propflutter_bg.wasm" | cut -c1-32 > "$WASM_OUT/build-id.txt" || return 1
  # No wasm-opt on purpose: Debian's binaryen 108 corrupts wasm-bindgen output
  # (docs/method/toolchain.md §1.3); npm binaryen@132 works but saves only about a quarter.
  echo "www/pkg/propflutter_bg.wasm: $(stat -c %s "$WASM_OUT/propflutter_bg.wasm") bytes" \
       "($(gzip -c "$WASM_OUT/propflutter_bg.wasm" | wc -c) bytes gzipped)"
}

CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"

ensure_chromium() {
  if [[ -x "$CHROMIUM" ]] && command -v chromedriver >/dev/null 2>&1; then
    echo "chromium: $("$CHROMIUM" --version 2>/dev/null | head -n1)"
    return
  fi
  say "Installing Debian chromium and chromium-driver"
  local sudo=()
  if [[ "$(id -u)" -ne 0 ]]; then
    command -v sudo >/dev/null 2>&1 || die "chromium is missing and I am not root (run: apt-get install chromium chromium-driver)"
    sudo=(sudo -n)
  fi
  "${sudo[@]}" apt-get update || return 1
  "${sudo[@]}" apt-get install -y chromium chromium-driver || return 1
  [[ -x "$CHROMIUM" ]] || die "chromium was installed but $CHROMIUM does not exist (set CHROMIUM=/path/to/chromium)"
}

ensure_browser_test_deps() {
  need node "install node (Debian: apt-get install nodejs npm)"
  need npm "install npm"
  local dir="$ROOT/tests/browser" pkg want have stale=""
  # The pinned devDependencies (playwright-core for the browser test, typescript for the type
  # check): npm ci again when one is missing or at another version.
  for pkg in playwright-core typescript; do
    want="$(node -p "require('$dir/package.json').devDependencies['$pkg']")"
    have="$(node -p "try { require('$dir/node_modules/$pkg/package.json').version } catch { '' }")"
    if [[ "$have" == "$want" ]]; then
      echo "$pkg $have: installed (tests/browser/node_modules)"
    else
      stale+=" $pkg $want (found: ${have:-none})"
    fi
  done
  if [[ -n "$stale" ]]; then
    say "Installing into tests/browser:$stale"
    # playwright-core downloads no browser; the test drives Debian's chromium.
    (cd "$dir" && npm ci --no-audit --no-fund) || return 1
  fi
}
