#!/usr/bin/env bash
# Builds everything the page, the notebooks and the tests load:
# - pkg/: the wasm package (wasm-pack --target web, npm's wasm-opt);
# - dist/beam-observer.js: the self-contained module (front end, worker,
#   wasm core, stylesheet; scripts/bundle.mjs);
# - dist/beam-observer-core.wasm: the same core with its C ABI (src/ffi.rs,
#   --features ffi) for the Python package, which runs it in the kernel;
# - dist/beam_observer-*.whl: the notebook package carrying that module;
# - docs/observable/.observable/dist/: the Observable example, built by
#   Notebook Kit with the module beside it.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/node_modules/.bin:$PATH"
wasm-pack build --target web --release --no-pack
node scripts/bundle.mjs
# its own target directory: wasm-pack's build of the same target would
# overwrite it (and the other way round)
cargo build --quiet --release --target wasm32-unknown-unknown --lib --features ffi --target-dir target/ffi
mkdir -p dist
wasm-opt -O3 --one-caller-inline-max-function-size 200 --strip-debug --enable-simd --enable-bulk-memory --enable-mutable-globals --enable-nontrapping-float-to-int --enable-sign-ext --enable-multivalue \
  target/ffi/wasm32-unknown-unknown/release/beam_observer.wasm -o dist/beam-observer-core.wasm
echo "dist/beam-observer-core.wasm: $(( $(stat -c %s dist/beam-observer-core.wasm) / 1024 )) KiB"
if [ -x .venv/bin/python ]; then
  rm -f dist/beam_observer-*.whl
  .venv/bin/python -m pip wheel --quiet --no-deps --no-build-isolation -w dist ./python
  ls dist/beam_observer-*.whl
else
  echo "[build] no .venv (scripts/setup.sh makes it): the Python wheel is not built"
fi
cp dist/beam-observer.js docs/observable/beam-observer.js
notebooks build --root docs/observable -- docs/observable/index.html > /dev/null
# opened from disk (file://) a browser blocks the notebook's modules and
# shows nothing of it: a note says to serve it (a classic script, which
# file:// runs, removes it where the page is served)
python3 scripts/served-note.py docs/observable/.observable/dist/index.html
echo "docs/observable/.observable/dist/index.html"
