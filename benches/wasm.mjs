// Times the wasm build (pkg/, from scripts/build.sh) in node: medians of the
// paper preset's full analysis, a gamma change through the Analyzer handle
// (the default request, and the widget's), the analysis without
// simulation, and the frequency response. Usage: node benches/wasm.mjs
import init, { analyze, Analyzer } from "../pkg/beam_observer.js";
import { readFileSync } from "node:fs";
import { paperScenario, requestFor } from "../www/scenario.js";
import os from "node:os";

await init({ module_or_path: readFileSync(new URL("../pkg/beam_observer_bg.wasm", import.meta.url)) });

function median(name, body) {
  for (let i = 0; i < 50; i++) body(i); // warm up the JIT
  const samples = [];
  const start = performance.now();
  let i = 0;
  while (performance.now() - start < 2000 || samples.length < 20) {
    const t = performance.now();
    body(i++);
    samples.push(performance.now() - t);
  }
  samples.sort((a, b) => a - b);
  const m = samples[samples.length >> 1];
  console.log(`${name.padEnd(58)} median ${m < 1 ? (m * 1000).toFixed(1) + " us" : m.toFixed(3) + " ms"}  (${samples.length} runs)`);
  return m;
}

console.log(`node ${process.version}, ${os.cpus()[0].model}, ${os.cpus().length} cores`);
median("wasm analysis: paper preset, no simulation", () => analyze({ simulation: false }));
median("wasm analysis: paper preset, K = 2001", () => analyze({}));
const handle = new Analyzer();
median("wasm gamma change through Analyzer: paper preset, K = 2001", (i) => handle.analyze({ observer: { gamma: 3 + (i % 50) } }));
median("wasm gamma change through Analyzer: no simulation", (i) => handle.analyze({ observer: { gamma: 3 + (i % 50) }, simulation: false }));
// what the widget asks for on a gain change: shapes, the animation's field,
// the gain sweep and the placement map besides the analysis
const widget = requestFor(paperScenario());
const withoutDesign = { ...widget, design: undefined };
const widgetHandle = new Analyzer();
median("wasm gamma change, the widget's request (paper preset)", (i) => widgetHandle.analyze({ ...widget, observer: { gamma: [3 + (i % 50)] } }));
median("wasm gamma change, the widget's request without design aids", (i) => widgetHandle.analyze({ ...withoutDesign, observer: { gamma: [3 + (i % 50)] } }));
// the frequency response: per point of the exact response (the
// difference of 4002 and 2 points, one pair), the paper's 400 points with
// the zeros, and the widget's request without it
const few = median("wasm frequency: 2 points (no simulation)", () => analyze({ simulation: false, frequency: { points: 2 } }));
const many = median("wasm frequency: 2000 points (no simulation)", () => analyze({ simulation: false, frequency: { points: 2000 } }));
console.log(`${"wasm frequency: per point of one pair (difference)".padEnd(58)} ${(((many - few) / 1998) * 1000).toFixed(2)} us`);
median("wasm frequency: paper, 400 points + zeros (no simulation)", () => analyze({ simulation: false, frequency: true }));
median("wasm analysis: paper, no simulation (for comparison)", () => analyze({ simulation: false }));
median("wasm gamma change, the widget's request without frequency", (i) => widgetHandle.analyze({ ...widget, frequency: false, observer: { gamma: [3 + (i % 50)] } }));
median("wasm analysis: N = 50, K = 10^4", () => analyze({ modes: 50, simulation: { samples: 10000 } }));
median("wasm analysis: N = 50 with the Kalman filter, no simulation", () => analyze({ modes: 50, simulation: false, design: { kalman: true } }));
if (handle.solves !== 1 || widgetHandle.solves !== 1) throw new Error(`a handle re-solved the spectrum (${handle.solves}, ${widgetHandle.solves} solves)`);
