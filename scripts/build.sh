#!/usr/bin/env bash
# Builds everything the page, the notebooks and the tests load:
# - pkg/: the wasm package (wasm-pack --target web, npm's wasm-opt);
# - dist/beam-observer.js: the self-contained module (front end, worker,
#   wasm core, stylesheet; scripts/bundle.mjs);
# - dist/beam_observer-*.whl: the notebook package carrying that module;
# - docs/observable/.observable/dist/: the Observable example, built by
#   Notebook Kit with the module beside it.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/node_modules/.bin:$PATH"
wasm-pack build --target web --release --no-pack
node scripts/bundle.mjs
if [ -x .venv/bin/python ]; then
  rm -f dist/beam_observer-*.whl
  .venv/bin/python -m pip wheel --quiet --no-deps --no-build-isolation -w dist ./python
  ls dist/beam_observer-*.whl
else
  echo "[build] no .venv (scripts/setup.sh makes it): the Python wheel is not built"
fi
cp dist/beam-observer.js docs/observable/beam-observer.js
notebooks build --root docs/observable -- docs/observable/index.html > /dev/null
echo "docs/observable/.observable/dist/index.html"
