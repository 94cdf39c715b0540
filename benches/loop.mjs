// The feedback loop with spillover at scale, in wasm under node: medians of
// the analysis with the loop's spectrum and a two-sample simulation (the
// spectrum's share; the dense exponential of the loop is the rest), for
// plants of 100 to 400 modes (N = 20, LQR) and the loop_method each took.
// With BASELINE_PKG=path/to/another/pkg the same cases run on that build too,
// in the same process (variants compared in one run).
// Then whole analyses with a simulation: plant 400 over 2001 samples, plants
// of 1000 and 2000 modes over 401 (the loop by its eigenvectors, or the
// dense exponential of the baseline where it is not refused), and a plant
// of 2000 modes without feedback over 2001 samples (the error by the
// eigenvectors at K = 0). Last the verdict heard first and the whole
// analysis of the largest loops the work model takes (N = 20 and 60 with a
// 2000-mode plant). Last of all the long simulation, N = 20 over 20001
// samples, the builds interleaved run by run.
// Usage: node benches/loop.mjs   (after scripts/build.sh)
import { readFileSync } from "node:fs";
import os from "node:os";
import { pathToFileURL } from "node:url";

async function load(dir) {
  const glue = await import(pathToFileURL(`${dir}/beam_observer.js`).href);
  await glue.default({ module_or_path: readFileSync(`${dir}/beam_observer_bg.wasm`) });
  return glue;
}

function median(name, body, seconds = 3) {
  body();
  const samples = [];
  const start = performance.now();
  while (performance.now() - start < seconds * 1000 || samples.length < 5) {
    const t = performance.now();
    body();
    samples.push(performance.now() - t);
  }
  samples.sort((a, b) => a - b);
  const m = samples[samples.length >> 1];
  console.log(`${name.padEnd(66)} median ${m.toFixed(1).padStart(8)} ms  (${samples.length} runs)`);
  return m;
}

const PATCH = [{ kind: "piezo_patch", from: 0.2, to: 0.9 }];
const loop = (modes, plant, samples = 2) => ({
  modes, actuators: PATCH, input: { torques: [{ kind: "zero" }] }, observer: { gamma: 3e5 },
  control: { kind: "lqr", state_weight: 1e4, input_weight: 1e-4 },
  simulation: { horizon: samples > 2 ? 1 : 0.1, samples, plant_modes: plant },
});

console.log(`node ${process.version}, ${os.cpus()[0].model}, ${os.cpus().length} cores`);
const builds = [["this build", new URL("../pkg", import.meta.url).pathname]];
if (process.env.BASELINE_PKG) builds.push(["baseline", process.env.BASELINE_PKG]);
for (const [label, dir] of builds) {
  const { analyze } = await load(dir);
  for (const [n, plant] of [[20, 100], [20, 200], [20, 400], [6, 400]]) {
    const s = loop(n, plant);
    const method = analyze(s).control.loop_method || "dense";
    median(`${label}: N = ${n}, plant ${plant}, 2 samples (loop_method ${method})`, () => analyze(s), plant >= 400 && label === "baseline" ? 8 : 3);
  }
  for (const [n, plant, samples, feedback] of [[20, 400, 2001, true], [20, 1000, 401, true], [20, 2000, 401, true], [20, 2000, 2001, false]]) {
    const sim = loop(n, plant, samples);
    if (!feedback) delete sim.control;
    let outcome;
    try {
      const simulated = analyze(sim).simulation;
      outcome = feedback ? simulated.propagation : "no feedback";
    } catch (e) {
      console.log(`${label}: N = ${n}, plant ${plant}, ${samples} samples: refused (${String(e.message || e).slice(0, 90)})`);
      continue;
    }
    median(`${label}: N = ${n}, plant ${plant}, ${samples} samples (${feedback ? `propagation ${outcome || "exponential"}` : outcome})`, () => analyze(sim), 8);
  }
}

// The loop's verdict first (Analyzer.analyze with its early callback: the
// analysis without the simulation, heard before the loop is simulated) and
// the whole analysis, for the largest loops the work model takes: N = 20
// and N = 60 with a 2000-mode plant; a fresh analyser each run (the beam's
// spectrum of all the plant's modes solved in it first, as the page's
// worker keeps it while a slider moves).
for (const [label, dir] of builds) {
  const glue = await load(dir);
  if (!glue.Analyzer) continue;
  for (const [n, plant, samples] of [[20, 400, 2001], [20, 2000, 201], [60, 2000, 101]]) {
    const s = { ...loop(n, plant, samples), simulation: { horizon: 0.01, samples, plant_modes: plant } };
    const early = [], whole = [];
    let refused = null;
    for (let run = 0; run < 5 && !refused; run++) {
      const analyser = new glue.Analyzer();
      analyser.analyze({ ...s, control: undefined, simulation: { ...s.simulation, samples: 2 } });
      const t = performance.now();
      try {
        analyser.analyze(s, undefined, () => early.push(performance.now() - t));
        whole.push(performance.now() - t);
      } catch (e) {
        refused = String(e.message || e).slice(0, 90);
      }
      analyser.free();
    }
    const med = (a) => [...a].sort((x, y) => x - y)[a.length >> 1];
    console.log(refused ? `${label}: N = ${n}, plant ${plant}, ${samples} samples: refused (${refused})` : `${`${label}: N = ${n}, plant ${plant}, ${samples} samples: the verdict`.padEnd(66)} median ${med(early).toFixed(1).padStart(8)} ms; whole ${med(whole).toFixed(0)} ms  (5 runs)`);
  }
}

// The loop's spectrum against numpy's eigvals (benches/loop_numpy.py):
// plant 400, N = 20, the builds interleaved run by run (40 runs each, the
// order alternating), the model kept as above. "feedback" is the time from
// the first to the last progress report of the feedback stage (the LQR and
// the loop's eigenvalues, the stage's share of the progress below 0.3),
// "verdict" the early callback's (with the observer, the Galerkin model of
// the plant and the analysis converted to JS).
{
  const glues = [];
  for (const [label, dir] of builds) glues.push([label, await load(dir)]);
  const s = { ...loop(20, 400, 2), simulation: { horizon: 0.01, samples: 2, plant_modes: 400 } };
  const verdicts = glues.map(() => []), spectra = glues.map(() => []);
  for (let run = 0; run < 40; run++) {
    for (let k = 0; k < glues.length; k++) {
      const i = (k + run) % glues.length;
      const analyser = new glues[i][1].Analyzer();
      analyser.analyze({ ...s, control: undefined });
      let first = null, last = null, verdict = null;
      const t = performance.now();
      analyser.analyze(s, (f) => { const now = performance.now(); first ??= now; if (f < 0.3) last = now; }, () => { verdict = performance.now() - t; });
      verdicts[i].push(verdict);
      spectra[i].push(last - first);
      analyser.free();
    }
  }
  const med = (a) => [...a].sort((x, y) => x - y)[a.length >> 1];
  glues.forEach(([label], i) => console.log(`${`${label}: N = 20, plant 400: feedback (LQR and the loop's spectrum)`.padEnd(66)} median ${med(spectra[i]).toFixed(2).padStart(8)} ms; the verdict ${med(verdicts[i]).toFixed(2)} ms  (40 runs)`));
}

// The long simulation: N = 20 over 20001 samples (the paper's beam, its
// default input), the whole analysis with its conversion to JS, the builds
// interleaved run by run (60 runs each, the order alternating), medians and
// minima. In node the runs are bimodal by sitting: some get fresh pages
// for the JS arrays (thousands of minor faults, see BENCHMARKS.md).
{
  const glues = [];
  for (const [label, dir] of builds) glues.push([label, await load(dir)]);
  const s = { modes: 20, simulation: { samples: 20001 } };
  for (const [, glue] of glues) for (let i = 0; i < 5; i++) glue.analyze(s);
  const times = glues.map(() => []);
  for (let run = 0; run < 60; run++) {
    for (let k = 0; k < glues.length; k++) {
      const i = (k + run) % glues.length;
      const t = performance.now();
      glues[i][1].analyze(s);
      times[i].push(performance.now() - t);
    }
  }
  const med = (a) => [...a].sort((x, y) => x - y)[a.length >> 1];
  glues.forEach(([label], i) => console.log(`${`${label}: N = 20, 20001 samples: the whole analysis`.padEnd(66)} median ${med(times[i]).toFixed(2).padStart(8)} ms; min ${Math.min(...times[i]).toFixed(2)} ms  (60 runs)`));
}
