#!/usr/bin/env bash
# Installs what a fresh machine lacks to build and test beam-observer.
# Idempotent: every step checks first. Needs crates.io, npm, PyPI and
# Debian's package archive; nothing else is downloaded.
set -euo pipefail
cd "$(dirname "$0")/.."

WASM_BINDGEN_VERSION=$(grep -A1 'name = "wasm-bindgen"$' Cargo.lock | sed -n 's/version = "\(.*\)"/\1/p' | head -n1)

say() { printf '[setup] %s\n' "$*"; }

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

if ! command -v wasm-pack >/dev/null 2>&1; then
  say "installing wasm-pack (about 3 minutes)"
  cargo install wasm-pack
fi

if ! command -v wasm-bindgen >/dev/null 2>&1 \
   || ! wasm-bindgen --version | grep -q " ${WASM_BINDGEN_VERSION}$"; then
  say "installing wasm-bindgen-cli ${WASM_BINDGEN_VERSION} (about 4 minutes)"
  cargo install wasm-bindgen-cli --version "${WASM_BINDGEN_VERSION}" --force
fi

# wasm-opt comes from npm's binaryen (package.json): Debian's binaryen 108 is
# too old for rustc's wasm32 output (it breaks the externref table).
apt_missing=()
[ -x /usr/bin/chromium ] || apt_missing+=(chromium)
if [ ${#apt_missing[@]} -gt 0 ]; then
  say "installing Debian packages: ${apt_missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y "${apt_missing[@]}"
fi

if [ ! -x node_modules/.bin/wasm-opt ] || [ ! -d node_modules/playwright-core ] \
   || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  say "installing npm packages from package-lock.json"
  npm ci --no-audit --no-fund
fi

# The notebook hosts (JupyterLab, Notebook 7, marimo), the kernel, nbclient,
# hatchling and pytest in a virtual environment of the project's own
# (.venv, ignored by git), at the versions of python/requirements-dev.txt.
if [ ! -x .venv/bin/python ]; then
  say "creating the Python virtual environment .venv"
  python3 -m venv .venv
fi
# node resolves .js files under .venv as ES modules otherwise (package.json
# above it says "type": "module"), which breaks jupyterlab's bundled yarn
[ -f .venv/package.json ] || echo '{"type": "commonjs"}' > .venv/package.json
if [ python/requirements-dev.txt -nt .venv/.requirements-installed ]; then
  say "installing the notebook hosts into .venv (python/requirements-dev.txt)"
  .venv/bin/python -m pip install --quiet --upgrade pip
  .venv/bin/python -m pip install --quiet -r python/requirements-dev.txt
  touch .venv/.requirements-installed
fi

say "done"
