// The Web Worker that runs the wasm core, so that heavy requests (hundreds
// of modes, 10^5 samples) never block the page. One Analyzer per worker keeps
// the spectrum while only gains, inputs or the horizon change.

import init, { Analyzer } from "../pkg/beam_observer.js";

// a browser without WebAssembly SIMD cannot compile the core: say so
const ready = init().catch((e) => {
  throw new Error(
    `this browser cannot run the computation core (it needs WebAssembly with SIMD: Chrome or Edge 91+, Firefox 89+, Safari 16.4+): ${e instanceof Error ? e.message : e}`,
  );
});
let analyzer = null;

/**
 * The ArrayBuffers of the typed arrays in an analysis, each once (the rows
 * of a per-mode or per-frame series share one), to transfer them.
 */
function buffers(value, out = new Set()) {
  if (ArrayBuffer.isView(value)) out.add(value.buffer);
  else if (Array.isArray(value)) for (const v of value) buffers(v, out);
  else if (value && typeof value === "object") for (const v of Object.values(value)) buffers(v, out);
  return out;
}

self.onmessage = async (event) => {
  const { id, scenario } = event.data;
  try {
    await ready;
    analyzer = analyzer || new Analyzer();
    const start = performance.now();
    const analysis = analyzer.analyze(scenario);
    const ms = performance.now() - start;
    self.postMessage({ id, ok: true, analysis, ms }, [...buffers(analysis.simulation)]);
  } catch (e) {
    // a refused scenario (an Error naming the field) or, should the core
    // ever panic, the RuntimeError: a fresh analyser for the next request
    if (!(e instanceof Error && /^[a-z_]+(\[\d+\])?[.:[]/.test(e.message))) analyzer = null;
    self.postMessage({ id, ok: false, message: e instanceof Error ? e.message : String(e) });
  }
};
