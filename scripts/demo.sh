#!/usr/bin/env bash
# Sets up what is missing, builds the wasm package and serves the demo on
# http://127.0.0.1:${PORT:-8080}/ (Ctrl-C stops it).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
exec python3 scripts/serve.py "${PORT:-8080}"
