// The frequency domain (`frequency`): the Bode figure of one input/output
// pair, the magnitude on log-log axes and the phase below, the continuum's
// exact response (every mode) and the observer's N-mode model's overlaid
// with their difference |H − H_N| (where it rises, the model stops being the
// beam), the beam's resonances marked × (the model's own in its colour, the
// ones it leaves out in the spillover colour) and the undamped beam's antiresonances ○; with
// feedback, the whole loop's response from u_ext. Magnitude and phase are
// the figure's reading of the core's re/im; it computes nothing else.

import { element } from "./dom.js";
import { COLORS, Plot } from "./plot.js";
import { formatValue } from "./scale.js";

const UNMODELLED = "unmodelled";

/** A sensor's reading and an input's unit: H is in sensor unit per input unit. */
const SENSOR_UNITS = { displacement: "m", strain: "1/m", strain_patch: "rad" };
const INPUT_UNITS = ["N", "N·m"];

/** "m/N", "1/(m·N)", "rad/(N·m)", ... */
export function transferUnit(sensorKind, input) {
  const out = SENSOR_UNITS[sensorKind] || "";
  const per = INPUT_UNITS[input === 0 ? 0 : 1];
  if (out === "1/m") return input === 0 ? "1/(m·N)" : "1/(N·m²)";
  if (out === "m" && input > 0) return "1/N";
  return `${out}/${per.includes("·") ? `(${per})` : per}`;
}

/** A sensor's name in the pair picker. */
export function sensorName(sensor, i, l0) {
  const n = i + 1;
  if (!sensor) return `sensor ${n}`;
  if (sensor.kind === "strain_patch") return `${n}. strain patch ${formatValue(sensor.from)}–${formatValue(sensor.to)} m`;
  const at = sensor.at === undefined || sensor.at === null ? l0 : sensor.at;
  return `${n}. ${sensor.kind === "strain" ? "strain gauge" : "displacement"} at ${formatValue(at)} m`;
}

/** Magnitude and phase (degrees, in (−180, 180]) of a response. */
export function polar(response) {
  const n = response.re.length;
  const magnitude = new Float64Array(n);
  const phase = new Float64Array(n);
  for (let k = 0; k < n; k++) {
    magnitude[k] = Math.hypot(response.re[k], response.im[k]);
    phase[k] = (Math.atan2(response.im[k], response.re[k]) * 180) / Math.PI;
  }
  return { magnitude, phase };
}

/** |a − b| pointwise. */
function difference(a, b) {
  return Float64Array.from(a.re, (re, k) => Math.hypot(re - b.re[k], a.im[k] - b.im[k]));
}

/** The smallest and largest finite positive value over the arrays. */
function positiveExtent(arrays) {
  let lo = Infinity;
  let hi = 0;
  for (const a of arrays) for (const v of a) if (v > 0 && Number.isFinite(v)) [lo, hi] = [Math.min(lo, v), Math.max(hi, v)];
  return hi > 0 ? [lo, hi] : [1e-12, 1];
}

/** The pair picker's options, kept when they are the same. */
function fill(select, names) {
  const now = [...select.options].map((o) => o.textContent);
  if (now.length === names.length && now.every((t, i) => t === names[i])) return;
  const was = select.selectedIndex;
  select.replaceChildren(...names.map((text, i) => element("option", { value: String(i), text })));
  select.selectedIndex = was >= 0 && was < names.length ? was : 0;
}

export class BodeFigure {
  constructor(container, onExport) {
    this.input = element("select", { "data-role": "bode-input", "aria-label": "input of the frequency response" });
    this.sensor = element("select", { "data-role": "bode-sensor", "aria-label": "sensor of the frequency response" });
    container.append(element("div", { class: "bo-row bo-pair" },
      element("label", { class: "bo-inline" }, "from ", this.input),
      element("label", { class: "bo-inline" }, " to ", this.sensor)));
    const x = { symbol: "ω", unit: "rad/s", scale: "log" };
    this.magnitude = new Plot(container, {
      title: "Frequency response: magnitude", name: "bode-magnitude", xLabel: "ω (rad/s)", yLabel: "|H(iω)|",
      x, y: { symbol: "|H|", unit: "m/N", scale: "log", toggle: true }, onExport,
    });
    this.phase = new Plot(container, {
      title: "Frequency response: phase", name: "bode-phase", xLabel: "ω (rad/s)", yLabel: "∠H (°)",
      x, y: { symbol: "∠H", unit: "°" }, height: 170, onExport,
    });
    this.plot = this.magnitude;
    this.text = element("p", { class: "bo-why", "data-role": "bode-text", "aria-live": "polite" });
    container.append(this.text);
    for (const s of [this.input, this.sensor]) s.addEventListener("change", () => this.analysis && this.show(this.analysis, this.scenario));
    this.analysis = null;
  }

  /** The plots the exports and the tests walk. */
  get plots() {
    return [this.magnitude, this.phase];
  }

  show(analysis, scenario) {
    this.analysis = analysis;
    this.scenario = scenario;
    const f = analysis.frequency;
    if (!f || !f.exact.length || !f.exact[0].length) {
      this.text.textContent = "";
      const reason = scenario && scenario.frequency === false ? "frequency response off (frequency: false)" : "no frequency response for more than 64 sensor–input pairs: set frequency in the scenario";
      for (const p of this.plots) p.empty(reason);
      return;
    }
    const sensors = (scenario && scenario.sensors) || [];
    const l0 = scenario && scenario.beam ? scenario.beam.l0 : undefined;
    fill(this.sensor, f.exact.map((_, s) => sensorName(sensors[s], s, l0)));
    fill(this.input, f.exact[0].map((_, i) => (i === 0 ? "shaker force u₀" : `piezo patch ${i} torque u${subscript(i)}`)));
    const [s, i] = [this.sensor.selectedIndex, this.input.selectedIndex];
    const n = analysis.modes.length;
    const exact = polar(f.exact[s][i]);
    const model = polar(f.galerkin[s][i]);
    const error = difference(f.exact[s][i], f.galerkin[s][i]);
    const loop = f.closed_loop ? polar(f.closed_loop[s][i]) : null;
    const plantModes = analysis.control ? (analysis.control.closed_loop_eigenvalues.length - 2 * n) / 2 : n;
    const [lo, hi] = positiveExtent([exact.magnitude, model.magnitude, error, ...(loop ? [loop.magnitude] : [])]);
    const top = hi * 3;
    const bottom = lo / 3;
    // the resonances: the model's own (its N modes are the beam's lowest,
    // so up to its highest frequency) and the rest
    const own = analysis.modes.map((m) => m.omega);
    const highest = own[own.length - 1] * (1 + 1e-9);
    const modelled = f.poles.filter((w) => w <= highest);
    const missing = f.poles.filter((w) => w > highest);
    const zeros = f.zeros[s][i];
    const unit = transferUnit(sensors[s] && sensors[s].kind, i);
    this.magnitude.options.y.unit = unit;
    this.magnitude.options.yLabel = `|H(iω)| (${unit})`;
    const w = f.omega;
    this.magnitude.set({
      series: [
        { label: "beam (exact, every mode)", symbol: "|H|", x: w, y: exact.magnitude, color: COLORS[0] },
        { label: `${n}-mode model`, symbol: "|H_N|", x: w, y: model.magnitude, color: COLORS[3], dash: [6, 3] },
        { label: "|H − H_N|", symbol: "|H − H_N|", x: w, y: error, color: COLORS[8], width: 1 },
        ...(loop ? [{ label: `closed loop (plant of ${plantModes} modes)`, symbol: "|T|", x: w, y: loop.magnitude, color: COLORS[2] }] : []),
        ...(modelled.length ? [{ label: "resonance (modelled)", symbol: "ω", x: modelled, y: modelled.map(() => top / 1.7), mode: "points", marker: "cross", color: COLORS[3] }] : []),
        ...(missing.length ? [{ label: "resonance (not modelled)", symbol: "ω", x: missing, y: missing.map(() => top / 1.7), mode: "points", marker: "cross", color: UNMODELLED }] : []),
        ...(zeros.length ? [{ label: "antiresonance (undamped)", symbol: "ω", x: zeros, y: zeros.map(() => bottom * 1.7), mode: "points", marker: "ring", color: COLORS[0] }] : []),
      ],
      xRange: [w[0], w[w.length - 1]],
      yRange: [bottom, top],
    });
    this.phase.set({
      series: [
        { label: "beam (exact)", symbol: "∠H", x: w, y: exact.phase, color: COLORS[0] },
        { label: `${n}-mode model`, symbol: "∠H_N", x: w, y: model.phase, color: COLORS[3], dash: [6, 3] },
        ...(loop ? [{ label: "closed loop", symbol: "∠T", x: w, y: loop.phase, color: COLORS[2] }] : []),
      ],
      xRange: [w[0], w[w.length - 1]],
      yRange: [-190, 190],
    });
    const first = missing[0];
    const parts = [`From the ${this.input.selectedOptions[0].textContent} to the ${this.sensor.selectedOptions[0].textContent.replace(/^\d+\. /, "")}, ω from ${formatValue(w[0])} to ${formatValue(w[w.length - 1])} rad/s:`];
    parts.push(`the beam has ${f.poles.length} resonance${f.poles.length === 1 ? "" : "s"} here, the ${n}-mode model ${modelled.length} of them.`);
    // mode N + 1 is the first one left out when the range holds all N of the model's
    const which = modelled.length === n ? `mode ${n + 1}` : "a mode";
    if (first !== undefined) parts.push(`The first it leaves out is ${which} at ${formatValue(first)} rad/s (× “not modelled”): from there on the model is not the beam, and |H − H_N| rises to the size of |H|.`);
    else if (!missing.length) parts.push("It leaves none out in this range.");
    const k = exact.magnitude[0] > 0 ? error[0] / exact.magnitude[0] : NaN;
    if (Number.isFinite(k)) parts.push(`At ${formatValue(w[0])} rad/s the model is off by ${formatValue(100 * k)} % (the modes it leaves out).`);
    if (zeros.length) parts.push(`${zeros.length} antiresonance${zeros.length === 1 ? "" : "s"} of the undamped beam (○).`);
    if (loop) parts.push(`With feedback: the loop from u_ext, through the plant's ${plantModes} modes, the observer and K (“closed loop”).`);
    this.text.textContent = parts.join(" ");
    this.magnitude.describe(this.text.textContent);
    this.phase.describe(`Phase of the same responses, in degrees, over ω from ${formatValue(w[0])} to ${formatValue(w[w.length - 1])} rad/s.`);
  }
}

function subscript(i) {
  return String(i).replace(/\d/g, (d) => "₀₁₂₃₄₅₆₇₈₉"[Number(d)]);
}
