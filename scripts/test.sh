#!/usr/bin/env bash
# Runs every test of the project and fails if any fails, is skipped, or if a
# suite runs nothing: the toolchain's checks (rustfmt, clippy, biome,
# ruff), Rust unit and integration tests, the wasm API under node
# (wasm-bindgen-test), the front end's logic under node, the browser
# tests in headless Chromium against the built page, the notebook package
# (pytest, the example notebook under nbclient) and the notebook hosts
# (the bundle from blob: and data: URLs, JupyterLab, marimo, Observable).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/node_modules/.bin:$PATH"
log=$(mktemp -d)

step() { printf '\n[test] %s\n' "$*"; }

# a suite that reports no passed test fails the run
require_tests() {
  local name=$1 file=$2 pattern=$3
  if ! grep -Eq "$pattern" "$file"; then
    echo "[test] $name ran no test" >&2
    exit 1
  fi
}

step "toolchain: rustfmt and clippy (-D warnings, every target, native and wasm)"
cargo fmt --check
cargo clippy --quiet --release --all-targets -- -D warnings
cargo clippy --quiet --release --target wasm32-unknown-unknown --lib --tests -- -D warnings
cargo clippy --quiet --release --target wasm32-unknown-unknown --lib --features ffi -- -D warnings
step "toolchain: biome (www/, the tests and scripts) and ruff (python/, the Python helpers)"
biome lint --error-on-warnings
.venv/bin/ruff check .

step "cargo test (native core, CLI)"
cargo test --release 2>&1 | tee "$log/cargo.txt"
require_tests "cargo test" "$log/cargo.txt" "test result: ok\. [1-9][0-9]* passed"

step "wasm-pack test --node (wasm API)"
wasm-pack test --node --release -- --test node 2>&1 | tee "$log/wasm.txt"
require_tests "wasm-pack test" "$log/wasm.txt" "test result: ok\. [1-9][0-9]* passed"

step "front-end logic (node --test)"
node --test tests/js/ 2>&1 | tee "$log/js.txt"
require_tests "node --test" "$log/js.txt" "^# pass [1-9]"

step "browser tests (playwright-core, chromium)"
scripts/build.sh
node tests/e2e/run.mjs 2>&1 | tee "$log/e2e.txt"
require_tests "browser tests" "$log/e2e.txt" "^[1-9][0-9]* passed, 0 failed, 0 page problems"

step "the notebook package (pytest: traits, the wheel, the example notebook under nbclient)"
.venv/bin/python -m pip install --quiet --no-deps --no-build-isolation --force-reinstall dist/beam_observer-*.whl
.venv/bin/python -m pytest -q -rs python/tests 2>&1 | tee "$log/pytest.txt"
require_tests "pytest" "$log/pytest.txt" "^[1-9][0-9]* passed(,| in)"
if grep -q "skipped" "$log/pytest.txt"; then
  echo "[test] pytest skipped a test" >&2
  exit 1
fi

step "notebook hosts (the bundle from blob: and data: URLs, JupyterLab, marimo, Observable)"
node tests/hosts/run.mjs 2>&1 | tee "$log/hosts.txt"
require_tests "host tests" "$log/hosts.txt" "^[1-9][0-9]* passed, 0 failed, 0 page problems"

step "all suites passed"
