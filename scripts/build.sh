#!/usr/bin/env bash
# Builds the wasm package pkg/ (wasm-pack, --target web) with npm's wasm-opt.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/node_modules/.bin:$PATH"
wasm-pack build --target web --release --no-pack
