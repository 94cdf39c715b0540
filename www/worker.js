// The Web Worker that runs the wasm core, so that heavy requests (hundreds
// of modes, 10^5 samples) never block the page. The page compiles the core
// once and sends it as the first message ({module}); one Analyzer per
// worker keeps the spectrum while only gains, inputs or the horizon change.
// An analysis reports its progress ({id, progress}) as it goes, and a loop
// with spillover its analysis without the simulation ({id, partial}: the
// loop's verdict) before the simulation, the long stage, starts; a
// validation ({id, validate}) answers with the refusal message, if any. The
// same source runs as a module worker on the page and, bundled, as a
// classic worker inside dist/beam-observer.js.

import { Analyzer, initSync, validate } from "../pkg/beam_observer.js";

let failure = null;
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

self.onmessage = (event) => {
  const { id, scenario, module } = event.data;
  if (module) {
    try {
      initSync({ module });
    } catch (e) {
      failure = `the computation core cannot start: ${e instanceof Error ? e.message : e}`;
    }
    return;
  }
  if (failure) {
    self.postMessage({ id, ok: false, message: failure });
    return;
  }
  if ("validate" in event.data) {
    let message;
    try {
      message = validate(event.data.validate);
    } catch (e) {
      message = e instanceof Error ? e.message : String(e);
    }
    self.postMessage({ id, message });
    return;
  }
  try {
    analyzer = analyzer || new Analyzer();
    const start = performance.now();
    const analysis = analyzer.analyze(
      scenario,
      (progress) => self.postMessage({ id, progress }),
      (partial) => self.postMessage({ id, partial, ms: performance.now() - start }, [...buffers([partial.shapes, partial.frequency])]),
    );
    const ms = performance.now() - start;
    self.postMessage({ id, ok: true, analysis, ms }, [...buffers([analysis.simulation, analysis.shapes, analysis.frequency])]);
  } catch (e) {
    // a refused scenario (an Error naming the field) or, should the core
    // ever panic, the RuntimeError: a fresh analyser for the next request
    if (!(e instanceof Error && /^[a-z_]+(\[\d+\])?[.:[]/.test(e.message))) analyzer = null;
    self.postMessage({ id, ok: false, message: e instanceof Error ? e.message : String(e) });
  }
};
