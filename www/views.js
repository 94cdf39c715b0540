// The widget's figures, each drawn from one analysis or, when the analysis
// has nothing current for it, an empty frame saying why: eigenvalues with
// the poles of D, mode shapes with sensors and patches, the observation
// error (Fig. 1) with why it decays as it does, the per-mode error energy
// (Figs. 2-3), the beam animation, the gain sweep, the placement map, the
// Kalman comparison and the mode table (rendered a screenful at a time).
// Each figure has a text alternative with its key numbers.

import { heatColour } from "./marks.js";
import { COLORS, Plot } from "./plot.js";
import { formatValue } from "./scale.js";

function element(tag, attributes = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (k === "class") e.className = v;
    else if (k === "text") e.textContent = v;
    else e.setAttribute(k, v);
  }
  e.append(...children);
  return e;
}

export { element };

export const NO_SIMULATION = "not simulated: switch the simulation on (Simulation) to see this";

/** lambda_j (points), lambda_n^0 (dashes) and kappa/m on a log axis. */
export class EigenvaluePlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Eigenvalues λⱼ and the poles of D", name: "eigenvalues", xLabel: "j (mode number)", yLabel: "λ (1/s²)",
      x: { symbol: "j", unit: "" }, y: { symbol: "λ", unit: "1/s²" }, logY: true, logToggle: true, onExport,
    });
  }

  show(analysis) {
    const n = analysis.eigenvalues.length;
    const index = Array.from({ length: n }, (_, j) => j + 1);
    const hlines = analysis.body_eigenvalue ? [{ y: analysis.body_eigenvalue, label: "κ/m (body)", color: "#2ca02c" }] : [];
    this.plot.set({
      series: [
        { label: "λⱼ (beam with body)", x: index, y: analysis.eigenvalues, mode: "points", color: COLORS[0] },
        { label: "λₙ⁰ (bare beam)", x: index, y: analysis.pinned_eigenvalues, mode: "points", marker: "dash", color: COLORS[1] },
      ],
      hlines,
      xRange: [0.5, n + 0.5],
    });
    const e = analysis.eigenvalues;
    this.plot.describe(`Eigenvalues of ${n} modes from λ1 = ${formatValue(e[0])} to λ${n} = ${formatValue(e[n - 1])} 1/s², beside the bare beam's λn⁰` +
      (analysis.body_eigenvalue ? ` and the body's κ/m = ${formatValue(analysis.body_eigenvalue)} 1/s²` : "") + ".");
  }
}

/** The mode picker has a checkbox per mode up to this many modes. */
const CHECKBOXES = 60;

/** "1-3, 7" -> {1, 2, 3, 7}, modes 1..n only. */
export function parseModes(text, n) {
  const out = new Set();
  for (const part of String(text).split(/[,\s]+/).filter(Boolean)) {
    const [a, b] = part.split("-").map(Number);
    const hi = b === undefined ? a : b;
    for (let j = Math.max(1, a); j <= Math.min(n, hi) && j - a < 2000; j++) if (Number.isInteger(j)) out.add(j);
  }
  return out;
}

/** {1, 2, 3, 7} -> "1-3, 7". */
export function formatModes(modes) {
  const sorted = [...modes].sort((x, y) => x - y);
  const parts = [];
  for (let i = 0; i < sorted.length; i++) {
    let j = i;
    while (j + 1 < sorted.length && sorted[j + 1] === sorted[j] + 1) j++;
    parts.push(j > i ? `${sorted[i]}-${sorted[j]}` : String(sorted[i]));
    i = j;
  }
  return parts.join(", ");
}

/** W_j(x) of the chosen modes, with l0, sensors and patches marked. */
export class ShapePlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Mode shapes Wⱼ(x) (unit H-norm)", name: "mode-shapes", xLabel: "x (m)", yLabel: "W (1/√kg)",
      x: { symbol: "x", unit: "m" }, y: { symbol: "W", unit: "1/√kg" }, onExport,
    });
    this.box = element("fieldset", { class: "bo-shape-picker" }, element("legend", { text: "modes to show" }));
    container.append(this.box);
    this.selected = new Set([1, 2, 3]);
  }

  show(analysis, scenario) {
    this.analysis = analysis;
    this.scenario = scenario;
    const n = analysis.modes.length;
    for (const j of [...this.selected]) if (j > n) this.selected.delete(j);
    if (this.picked !== n) {
      this.picked = n;
      // a checkbox per mode up to CHECKBOXES, and a list for the rest
      const boxes = analysis.modes.slice(0, CHECKBOXES).map((m) => {
        const box = element("input", { type: "checkbox", "data-mode": String(m.index), "aria-label": `show mode ${m.index}${m.observed ? "" : " (not observed)"}` });
        box.addEventListener("change", () => {
          if (box.checked) this.selected.add(m.index);
          else this.selected.delete(m.index);
          this.syncList();
          this.draw();
        });
        return element("label", { class: m.observed ? "" : "bo-unobserved", title: m.observed ? "" : "not observed" }, box, `${m.index}`);
      });
      this.list = null;
      if (n > CHECKBOXES) {
        this.list = element("input", { type: "text", "data-role": "mode-list", "aria-label": `modes to show, from 1 to ${n} (a list such as 1-3, 1500)`, placeholder: `e.g. 1-3, ${n}` });
        this.list.addEventListener("change", () => {
          this.selected = parseModes(this.list.value, n);
          this.show(this.analysis, this.scenario);
        });
        boxes.push(element("label", { class: "bo-inline" }, `modes (1–${n}): `, this.list));
      }
      this.box.replaceChildren(element("legend", { text: `modes to show (${n})` }), ...boxes);
    }
    for (const box of this.box.querySelectorAll("input[data-mode]")) {
      const j = Number(box.dataset.mode);
      box.checked = this.selected.has(j);
      box.parentElement.className = analysis.modes[j - 1].observed ? "" : "bo-unobserved";
    }
    this.syncList();
    this.draw();
  }

  syncList() {
    if (this.list && document.activeElement !== this.list) this.list.value = formatModes([...this.selected]);
  }

  draw() {
    const { analysis, scenario } = this;
    const shapes = analysis.shapes;
    const chosen = [...this.selected].sort((a, b) => a - b);
    if (chosen.length === 0) return this.plot.empty("no mode selected: tick one below");
    const series = chosen.map((j, k) => ({
      label: `W${j}${analysis.modes[j - 1].observed ? "" : " (unobserved)"}`,
      symbol: `W${j}`,
      x: shapes.x,
      y: shapes.w[j - 1],
      color: COLORS[k % COLORS.length],
    }));
    const vlines = [{ x: scenario.beam.l0, color: "#000" }];
    const spans = [];
    for (const s of scenario.sensors) {
      if (s.kind === "strain_patch") spans.push({ from: s.from, to: s.to, color: "rgba(31,119,180,0.15)" });
      else vlines.push({ x: s.at === undefined ? scenario.beam.l0 : s.at, color: s.kind === "strain" ? "#9467bd" : "#1f77b4" });
    }
    for (const a of scenario.actuators) spans.push({ from: a.from, to: a.to, color: "rgba(255,127,14,0.18)" });
    this.plot.set({ series, vlines, spans, xRange: [0, scenario.beam.l] });
    this.plot.describe(`Mode shapes ${chosen.map((j) => `W${j}`).join(", ")} on the beam from 0 to ${scenario.beam.l} m; the shaker at l0 = ${scenario.beam.l0} m.`);
  }
}

/** ||e(t)||^2 (Fig. 1) with V(e) on a log axis. */
export class ErrorPlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Observation error ‖e(t)‖² (Fig. 1) and V(e)", name: "error", xLabel: "t (s)", yLabel: "energy (J)",
      x: { symbol: "t", unit: "s" }, y: { symbol: "energy", unit: "J" }, logY: true, logToggle: true, onExport,
    });
  }

  show(analysis) {
    const s = analysis.simulation;
    if (!s) return this.plot.empty(NO_SIMULATION);
    this.plot.set({
      series: [
        { label: "‖e‖² = κ/2 ΣΔⱼ² + m/2 Σδⱼ²", symbol: "‖e‖²", x: s.t, y: s.error_norm2 },
        { label: "V(e) (Theorem 1)", symbol: "V", x: s.t, y: s.lyapunov, dash: [6, 3], color: COLORS[3] },
      ],
    });
    const last = s.t.length - 1;
    this.plot.describe(`Observation error energy from ${formatValue(s.error_norm2[0])} J at t = 0 to ${formatValue(s.error_norm2[last])} J at t = ${formatValue(s.t[last])} s; V(e) from ${formatValue(s.lyapunov[0])} to ${formatValue(s.lyapunov[last])}.`);
  }
}

/**
 * Why the error decays as it does, beside Fig. 1: the slowest mode, its
 * rate and the sensor's distance from its node, with the best gain of the
 * sweep one click away.
 */
export class Diagnosis {
  constructor(container, onUseBest) {
    this.text = element("p", { class: "bo-why", "data-role": "why" });
    this.button = element("button", { type: "button", "data-role": "use-best-gamma" });
    this.box = element("div", { class: "bo-diagnosis", "data-role": "diagnosis" }, this.text, this.button);
    container.prepend(this.box);
    this.button.addEventListener("click", () => this.best && onUseBest(this.best));
  }

  show(analysis, limit) {
    const t = analysis.tuning;
    const o = analysis.observer;
    if (!t) {
      this.best = null;
      this.text.textContent = `Slowest error decay ${formatValue(o.slowest_decay_rate)} 1/s (mode ${o.slowest_mode}). The gain sweep that explains it runs for N ≤ ${limit} (here N = ${analysis.modes.length}).`;
      this.button.hidden = true;
      return;
    }
    this.best = t.best_gamma;
    this.text.textContent = `Why it decays so slowly: ${t.why.text}.`;
    this.button.hidden = false;
    this.button.textContent = `Use best γ (${t.best_gamma.map((g) => g.toPrecision(3)).join(", ")}: rate ${t.best_rate.toPrecision(3)} 1/s)`;
  }
}

/** Up to this many modes the mode of Figs. 2-3 is picked from a menu. */
const MENU_MODES = 100;

/** kappa/2 Delta_j^2 + m/2 delta_j^2 of a chosen mode (Figs. 2-3). */
export class ModeErrorPlot {
  constructor(container, onExport) {
    // a menu of the modes, or for many modes a number field
    this.picker = element("select", { "aria-label": "mode whose error energy is shown", "data-role": "mode-error-mode" });
    this.number = element("input", { type: "number", min: "1", step: "1", "aria-label": "mode whose error energy is shown", "data-role": "mode-error-number", hidden: "" });
    this.number.addEventListener("change", () => {
      const j = Math.round(Number(this.number.value));
      if (this.analysis && j >= 1 && j <= this.analysis.modes.length) {
        this.mode = j;
        this.show(this.analysis);
      }
    });
    this.plot = new Plot(container, {
      title: "Error energy of one mode (Figs. 2-3)", name: "mode-error", xLabel: "t (s)", yLabel: "energy (J)",
      x: { symbol: "t", unit: "s" }, y: { symbol: "energy", unit: "J" }, logY: true, logToggle: true, onExport,
    });
    container.append(element("label", { class: "bo-inline" }, "mode ", this.picker, this.number));
    this.mode = null;
    this.picker.addEventListener("change", () => {
      this.mode = Number(this.picker.value);
      if (this.analysis) this.show(this.analysis);
    });
  }

  show(analysis) {
    this.analysis = analysis;
    const n = analysis.modes.length;
    if (this.mode === null || this.mode > n) this.mode = n;
    const menu = n <= MENU_MODES;
    this.picker.hidden = !menu;
    this.number.hidden = menu;
    if (menu && this.picker.options.length !== n) this.picker.replaceChildren(...analysis.modes.map((m) => element("option", { value: String(m.index), text: `${m.index}` })));
    if (menu) this.picker.value = String(this.mode);
    else {
      this.number.max = String(n);
      this.number.value = String(this.mode);
    }
    const s = analysis.simulation;
    this.picker.disabled = this.number.disabled = !s;
    if (!s) return this.plot.empty(NO_SIMULATION);
    const j = this.mode;
    const series = s.mode_error_energy[j - 1];
    this.plot.set({ series: [{ label: `κ/2 Δ${j}² + m/2 δ${j}²`, symbol: `E${j}`, x: s.t, y: series, color: COLORS[2] }] });
    this.plot.describe(`Error energy of mode ${j}: ${formatValue(series[0])} J at t = 0, ${formatValue(series[series.length - 1])} J at the end.`);
  }
}

/** The beam moving: true deflection and the observer's estimate. */
export class BeamAnimation {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Beam: true deflection w(x, t) and estimate ŵ(x, t)", name: "beam", xLabel: "x (m)", yLabel: "w (m)",
      x: { symbol: "x", unit: "m" }, y: { symbol: "w", unit: "m" }, height: 220, zoom: false, onExport,
    });
    this.play = element("button", { type: "button", "data-role": "play", text: "Pause", "aria-label": "pause the animation" });
    this.slider = element("input", { type: "range", min: "0", max: "0", value: "0", "aria-label": "animation time" });
    this.time = element("span", { class: "bo-time" });
    container.append(element("div", { class: "bo-inline" }, this.play, this.slider, this.time));
    this.playing = true;
    this.frame = 0;
    this.play.addEventListener("click", () => {
      this.playing = !this.playing;
      this.play.textContent = this.playing ? "Pause" : "Play";
      this.play.setAttribute("aria-label", this.playing ? "pause the animation" : "play the animation");
      if (this.playing) this.tick();
    });
    this.slider.addEventListener("input", () => {
      this.frame = Number(this.slider.value);
      this.drawFrame();
    });
    this.last = 0;
  }

  show(analysis, scenario) {
    this.field = analysis.simulation && analysis.simulation.field;
    this.scenario = scenario;
    this.slider.disabled = this.play.disabled = !this.field;
    if (!this.field) {
      this.time.textContent = "";
      return this.plot.empty(NO_SIMULATION);
    }
    const frames = this.field.w.length;
    let max = 0;
    for (const rows of [this.field.w, this.field.w_hat]) for (const row of rows) for (const v of row) max = Math.max(max, Math.abs(v));
    this.range = [-(max || 1) * 1.1, (max || 1) * 1.1];
    this.slider.max = String(frames - 1);
    this.frame = Math.min(this.frame, frames - 1);
    this.plot.describe(`Animation of the beam's deflection and the observer's estimate over ${frames} frames; largest deflection ${formatValue(max)} m.`);
    this.drawFrame();
    if (this.playing && !this.raf) this.tick();
  }

  drawFrame() {
    const f = this.field;
    if (!f) return;
    const k = this.frame;
    this.slider.value = String(k);
    this.time.textContent = `t = ${f.t[k].toFixed(2)} s`;
    this.plot.set({
      series: [
        { label: "w (plant)", symbol: "w", x: f.x, y: f.w[k], color: COLORS[0], width: 2 },
        { label: "ŵ (observer)", symbol: "ŵ", x: f.x, y: f.w_hat[k], color: COLORS[1], dash: [6, 3], width: 2 },
      ],
      vlines: [{ x: this.scenario.beam.l0, color: "#000" }],
      xRange: [0, this.scenario.beam.l],
      yRange: this.range,
    });
  }

  /** Ends the animation loop. */
  stop() {
    this.playing = false;
    if (this.raf) cancelAnimationFrame(this.raf);
    this.raf = null;
  }

  tick() {
    this.raf = requestAnimationFrame((now) => {
      this.raf = null;
      if (!this.playing || !this.field || !this.plot.canvas.isConnected) return;
      if (now - this.last > 40) {
        this.last = now;
        this.frame = (this.frame + 1) % this.field.w.length;
        this.drawFrame();
      }
      this.tick();
    });
  }
}

/** Rows of the mode table rendered at a time (the rest as they scroll into view). */
const TABLE_WINDOW = 40;
const ROW_HEIGHT = 21;

/** The mode table: lambda, Hz, c_sj, margin, decay rate, observed. */
export class ModeTable {
  constructor(container) {
    this.summary = element("p", { class: "bo-summary", "data-role": "summary" });
    this.table = element("table", { class: "bo-table", "data-role": "mode-table" });
    this.caption = element("caption", { class: "bo-alt" });
    this.wrap = element("div", { class: "bo-table-wrap", tabindex: "0", role: "region", "aria-label": "mode table (scrolls)" }, this.table);
    this.cue = element("p", { class: "bo-scroll-cue", "aria-hidden": "true", text: "⟷ the table scrolls" });
    container.append(this.summary, this.wrap, this.cue);
    this.wrap.addEventListener("scroll", () => this.window());
    new ResizeObserver(() => this.cueVisible()).observe(this.wrap);
  }

  show(analysis) {
    this.analysis = analysis;
    const o = analysis.observability;
    const sensors = analysis.modes.length ? analysis.modes[0].c.length : 0;
    const slowest = analysis.observer.slowest_mode;
    const weakest = o.weakest_mode;
    this.summary.textContent =
      `${o.observable ? "Observable" : "Not observable"}: rank ${o.rank} of ${o.dimension}` +
      (o.unobservable_modes.length ? `; no sensor sees mode${o.unobservable_modes.length > 1 ? "s" : ""} ${o.unobservable_modes.join(", ")}` : "") +
      (o.distinct_eigenvalues ? "" : "; repeated eigenvalues") +
      `. Slowest error decay ${formatValue(analysis.observer.slowest_decay_rate)} 1/s (mode ${slowest}` +
      (slowest === weakest ? `, the one the sensors see least: margin ${formatValue(o.weakest_margin)}` : "") +
      ").";
    this.columns = ["j", "λⱼ (1/s²)", "f (Hz)", "kind", ...Array.from({ length: Math.min(sensors, 8) }, (_, s) => `c${s + 1}ⱼ`), ...(sensors > 8 ? [`c9ⱼ … c${sensors}ⱼ`] : []), "margin", "decay (1/s)", "observed"];
    this.caption.textContent = `Modes 1 to ${analysis.modes.length}: eigenvalue, frequency, kind, sensor coefficients, observability margin, error decay rate, observed.`;
    this.rendered = null;
    this.wrap.scrollTop = 0;
    this.window(true);
    this.cueVisible();
  }

  /** Renders the rows around the scroll position, spacers for the rest. */
  window(force = false) {
    const a = this.analysis;
    if (!a) return;
    const n = a.modes.length;
    const first = Math.max(0, Math.floor(this.wrap.scrollTop / ROW_HEIGHT) - 10);
    const start = n <= TABLE_WINDOW ? 0 : Math.min(first, n - TABLE_WINDOW);
    const end = Math.min(n, start + TABLE_WINDOW);
    if (!force && this.rendered && this.rendered[0] === start && this.rendered[1] === end) return;
    this.rendered = [start, end];
    const cells = (m) => {
      const c = m.c.length > 8 ? [...m.c.slice(0, 8).map(formatValue), "…"] : m.c.map(formatValue);
      return [String(m.index), formatValue(m.lambda), formatValue(m.hz), m.kind, ...c, formatValue(m.margin), formatValue(m.decay_rate), m.observed ? "yes" : "NO"];
    };
    const row = (m) => {
      const tr = element("tr", { class: m.observed ? "" : "bo-unobserved", "data-mode": String(m.index) });
      cells(m).forEach((text, i) => tr.append(element("td", { text, ...(i === 1 ? { "data-col": "lambda" } : {}), ...(i === cells(m).length - 1 ? { "data-col": "observed" } : {}) })));
      return tr;
    };
    const spacer = (rows) => element("tr", { class: "bo-spacer", "aria-hidden": "true", style: `height: ${rows * ROW_HEIGHT}px` });
    const body = element("tbody", {});
    if (start > 0) body.append(spacer(start));
    for (let j = start; j < end; j++) body.append(row(a.modes[j]));
    if (end < n) body.append(spacer(n - end));
    this.table.replaceChildren(this.caption, element("thead", {}, element("tr", {}, ...this.columns.map((t) => element("th", { text: t, scope: "col" })))), body);
  }

  cueVisible() {
    this.cue.hidden = !(this.wrap.scrollWidth > this.wrap.clientWidth + 1);
  }
}

/** Slowest decay rate vs the gain scale. */
export class TuningPlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Slowest error decay vs gain (common scale of γ)", name: "tuning", xLabel: "γ₁ (gain of sensor 1)", yLabel: "rate (1/s)",
      x: { symbol: "γ₁", unit: "" }, y: { symbol: "rate", unit: "1/s" }, logX: true, logY: true, onExport,
    });
  }

  show(analysis, limit) {
    const t = analysis.tuning;
    if (!t) return this.plot.empty(`the gain sweep runs for N ≤ ${limit} (here N = ${analysis.modes.length})`);
    const g0 = analysis.observer.gamma[0];
    const x = t.scale.map((s) => s * g0);
    const y = t.slowest_decay_rate.map((r) => (r === null ? NaN : r));
    this.plot.set({
      series: [
        { label: "slowest decay rate", x, y },
        { label: "current γ", x: [g0], y: [t.base_rate > 0 ? t.base_rate : NaN], mode: "points", color: COLORS[1] },
        { label: "best γ", x: [t.best_gamma[0]], y: [t.best_rate], mode: "points", color: COLORS[2] },
      ],
    });
    this.plot.describe(`Slowest error decay rate against the gain: ${formatValue(t.base_rate)} 1/s at the current γ, best ${formatValue(t.best_rate)} 1/s at γ1 = ${formatValue(t.best_gamma[0])}.`);
  }
}

/**
 * Observability margin of one more sensor at x, per mode, with its colour
 * bar; a click adds one there, and so does Enter at the keyboard cursor
 * (arrow keys move it).
 */
export class PlacementMap {
  constructor(container, onAdd, onExport) {
    this.kind = element("select", { "data-role": "placement-kind", "aria-label": "sensor kind for the placement map" },
      element("option", { value: "displacement", text: "displacement sensor" }),
      element("option", { value: "strain", text: "strain gauge" }));
    this.plot = new Plot(container, {
      title: "Sensor placement: margin |cⱼ(x)|/scale (dark = node)", name: "placement", xLabel: "x (m)", yLabel: "mode j",
      x: { symbol: "x", unit: "m" }, y: { symbol: "j", unit: "" }, height: 260, zoom: false, onExport,
    });
    this.plot.canvas.setAttribute("aria-label", "sensor placement map: arrow keys move the cursor, Enter adds a sensor there");
    container.append(element("div", { class: "bo-inline" }, "map for a ", this.kind, " — click the map, or Enter at the cursor, to add one there"));
    this.kind.addEventListener("change", () => this.analysis && this.show(this.analysis));
    this.cursor = null;
    this.plot.onClick = ({ x }) => this.add(x);
    this.plot.onKey = (e) => {
      const p = this.analysis && this.analysis.placement;
      if (!p) return false;
      const n = p.x.length;
      if (e.key === "ArrowLeft" || e.key === "ArrowRight") {
        this.cursor = Math.max(0, Math.min(n - 1, (this.cursor === null ? Math.floor(n / 2) : this.cursor) + (e.key === "ArrowRight" ? 1 : -1) * (e.shiftKey ? 10 : 1)));
        this.draw();
        this.plot.readout.textContent = `cursor at x = ${formatValue(p.x[this.cursor])} m: Enter adds a ${this.kind.value === "strain" ? "strain gauge" : "displacement sensor"} there`;
        return true;
      }
      if (e.key === "Enter" && this.cursor !== null) {
        this.add(p.x[this.cursor]);
        return true;
      }
      return false;
    };
    this.onAdd = onAdd;
  }

  add(x) {
    const p = this.analysis && this.analysis.placement;
    if (p && x >= p.x[0] && x <= p.x[p.x.length - 1]) this.onAdd(this.kind.value, Number(x.toFixed(4)));
  }

  show(analysis, limit) {
    this.analysis = analysis;
    if (!analysis.placement) return this.plot.empty(`the placement map runs for N ≤ ${limit} (here N = ${analysis.modes.length})`);
    this.draw();
    const p = analysis.placement;
    const values = this.kind.value === "strain" ? p.strain : p.displacement;
    const weakest = values.map((row) => Math.min(...row));
    this.plot.describe(`Placement map of ${values.length} modes over ${p.x.length} positions; the darkest cell of each mode marks its node (smallest margin ${formatValue(Math.min(...weakest))}).`);
  }

  draw() {
    const p = this.analysis.placement;
    const values = this.kind.value === "strain" ? p.strain : p.displacement;
    const colour = (v) => heatColour((Math.log10(Math.max(v, 1e-4)) + 4) / 4);
    const describe = (x, j, v) => `mode ${j} at x = ${formatValue(x)} m: margin ${formatValue(v)}`;
    this.plot.set({
      series: [],
      heat: { x: p.x, values, colour, describe, scale: { from: 1e-4, to: 1, label: "margin" } },
      cursor: this.cursor === null ? undefined : { x: p.x[this.cursor] },
      xRange: [p.x[0], p.x[p.x.length - 1]],
      yRange: [0.5, values.length + 0.5],
    });
  }
}

/** Theorem 1's observer and the Kalman-Bucy filter on the same noisy y. */
export class KalmanPlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Noisy y: Theorem 1's observer vs the Kalman filter", name: "kalman", xLabel: "t (s)", yLabel: "‖e‖² (J)",
      x: { symbol: "t", unit: "s" }, y: { symbol: "‖e‖²", unit: "J" }, logY: true, logToggle: true, onExport,
    });
    this.text = element("p", { class: "bo-why", "data-role": "kalman-summary" });
    container.append(this.text);
    this.container = container;
  }

  show(analysis) {
    const k = analysis.kalman;
    this.container.hidden = !k;
    if (!k) return this.plot.empty("the Kalman comparison is off");
    this.text.textContent =
      `Slowest error decay: Kalman filter ${formatValue(k.slowest_decay_rate)} 1/s, Theorem 1's observer ${formatValue(analysis.observer.slowest_decay_rate)} 1/s ` +
      `(Riccati residual ${k.residual.toExponential(1)}, ${k.method === "secular" ? "solved by the secular equation" : "solved by the matrix sign function"}).`;
    const s = k.simulation;
    if (!s) return this.plot.empty(NO_SIMULATION);
    const t = analysis.simulation.t;
    this.plot.set({
      series: [
        { label: "Theorem 1 observer, noisy y", symbol: "‖e‖²", x: t, y: s.paper_error_norm2 },
        { label: "Kalman filter, noisy y", symbol: "‖e‖²", x: t, y: s.error_norm2, color: COLORS[2] },
      ],
    });
    this.plot.describe(this.text.textContent);
  }
}
