// The widget's figures, each drawn from one analysis: eigenvalues with the
// poles of D, mode shapes with sensors and patches, the observation error
// (Fig. 1), the per-mode error energy (Figs. 2-3), the beam animation and
// the mode table.

import { COLORS, Plot, heatColour } from "./plot.js";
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

/** lambda_j (points), lambda_n^0 (crosses) and kappa/m on a log axis. */
export class EigenvaluePlot {
  constructor(container) {
    this.plot = new Plot(container, { title: "Eigenvalues λⱼ and the poles of D", xLabel: "j (mode number)", yLabel: "λ (1/s²)", logY: true, legend: "bottom-right" });
  }

  show(analysis) {
    const n = analysis.eigenvalues.length;
    const index = Array.from({ length: n }, (_, j) => j + 1);
    const hlines = analysis.body_eigenvalue ? [{ y: analysis.body_eigenvalue, label: "κ/m (body)", color: "#2ca02c" }] : [];
    this.plot.set({
      series: [
        { label: "λⱼ (beam with body)", x: index, y: analysis.eigenvalues, mode: "points", color: COLORS[0] },
        { label: "λₙ⁰ (bare beam)", x: index, y: analysis.pinned_eigenvalues, mode: "points", marker: "cross", color: COLORS[1] },
      ],
      hlines,
      xRange: [0.5, n + 0.5],
    });
  }
}

/** W_j(x) of the chosen modes, with l0, sensors and patches marked. */
export class ShapePlot {
  constructor(container, onPick) {
    this.box = element("div", { class: "bo-shape-picker", "aria-label": "modes to show" });
    this.plot = new Plot(container, { title: "Mode shapes Wⱼ(x) (unit H-norm)", xLabel: "x (m)", yLabel: "W (1/√kg)" });
    container.append(this.box);
    this.selected = new Set([1, 2, 3]);
    this.onPick = onPick;
  }

  show(analysis, scenario) {
    const shapes = analysis.shapes;
    const n = analysis.modes.length;
    for (const j of [...this.selected]) if (j > n) this.selected.delete(j);
    if (this.selected.size === 0) this.selected.add(1);
    this.box.replaceChildren(
      element("span", { text: "show modes: " }),
      ...analysis.modes.slice(0, 24).map((m) => {
        const box = element("input", { type: "checkbox", "data-mode": String(m.index) });
        box.checked = this.selected.has(m.index);
        box.addEventListener("change", () => {
          if (box.checked) this.selected.add(m.index);
          else this.selected.delete(m.index);
          this.show(analysis, scenario);
        });
        const label = element("label", { class: m.observed ? "" : "bo-unobserved", title: m.observed ? "" : "not observed" }, box, `${m.index}`);
        return label;
      }),
    );
    const series = [...this.selected].sort((a, b) => a - b).map((j, k) => ({
      label: `W${j}${analysis.modes[j - 1].observed ? "" : " (unobserved)"}`,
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
  }
}

/** ||e(t)||^2 (Fig. 1) with V(e) on a log axis. */
export class ErrorPlot {
  constructor(container) {
    this.plot = new Plot(container, { title: "Observation error ‖e(t)‖² (Fig. 1) and V(e)", xLabel: "t (s)", yLabel: "energy (J)", logY: true });
  }

  show(analysis) {
    const s = analysis.simulation;
    this.plot.set({
      series: [
        { label: "‖e‖² = κ/2 ΣΔⱼ² + m/2 Σδⱼ²", x: s.t, y: s.error_norm2 },
        { label: "V(e) (Theorem 1)", x: s.t, y: s.lyapunov, dash: [6, 3], color: COLORS[3] },
      ],
    });
  }
}

/** kappa/2 Delta_j^2 + m/2 delta_j^2 of a chosen mode (Figs. 2-3). */
export class ModeErrorPlot {
  constructor(container) {
    this.picker = element("select", { "aria-label": "mode for the error energy", "data-role": "mode-error-mode" });
    this.plot = new Plot(container, { title: "Error energy of one mode (Figs. 2-3)", xLabel: "t (s)", yLabel: "energy (J)", logY: true });
    container.append(element("label", { class: "bo-inline" }, "mode ", this.picker));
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
    this.picker.replaceChildren(...analysis.modes.map((m) => element("option", { value: String(m.index), text: `${m.index}` })));
    this.picker.value = String(this.mode);
    const s = analysis.simulation;
    this.plot.set({ series: [{ label: `κ/2 Δ${this.mode}² + m/2 δ${this.mode}²`, x: s.t, y: s.mode_error_energy[this.mode - 1], color: COLORS[2] }] });
  }
}

/** The beam moving: true deflection and the observer's estimate. */
export class BeamAnimation {
  constructor(container) {
    this.plot = new Plot(container, { title: "Beam: true deflection w(x, t) and estimate ŵ(x, t)", xLabel: "x (m)", yLabel: "w (m)", height: 220 });
    this.play = element("button", { type: "button", "data-role": "play", text: "Pause" });
    this.slider = element("input", { type: "range", min: "0", max: "0", value: "0", "aria-label": "animation time" });
    this.time = element("span", { class: "bo-time" });
    container.append(element("div", { class: "bo-inline" }, this.play, this.slider, this.time));
    this.playing = true;
    this.frame = 0;
    this.play.addEventListener("click", () => {
      this.playing = !this.playing;
      this.play.textContent = this.playing ? "Pause" : "Play";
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
    if (!this.field) return;
    const frames = this.field.w.length;
    let max = 0;
    for (const rows of [this.field.w, this.field.w_hat]) for (const row of rows) for (const v of row) max = Math.max(max, Math.abs(v));
    this.range = [-(max || 1) * 1.1, (max || 1) * 1.1];
    this.slider.max = String(frames - 1);
    this.frame = Math.min(this.frame, frames - 1);
    this.drawFrame();
    if (this.playing && !this.raf) this.tick();
  }

  drawFrame() {
    const f = this.field;
    if (!f) return;
    const k = this.frame;
    this.slider.value = String(k);
    this.time.textContent = `t = ${f.t[k].toFixed(2)} s`;
    const vlines = [{ x: this.scenario.beam.l0, color: "#000" }];
    this.plot.set({
      series: [
        { label: "w (plant)", x: f.x, y: f.w[k], color: COLORS[0], width: 2 },
        { label: "ŵ (observer)", x: f.x, y: f.w_hat[k], color: COLORS[1], dash: [6, 3], width: 2 },
      ],
      vlines,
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

/** The mode table: lambda, Hz, c_sj, margin, decay rate, observed. */
export class ModeTable {
  constructor(container) {
    this.summary = element("p", { class: "bo-summary", "data-role": "summary" });
    this.table = element("table", { class: "bo-table", "data-role": "mode-table" });
    this.wrap = element("div", { class: "bo-table-wrap" }, this.table);
    container.append(this.summary, this.wrap);
  }

  show(analysis) {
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
    const head = element("tr", {},
      ...["j", "λⱼ (1/s²)", "f (Hz)", "kind", ...Array.from({ length: sensors }, (_, s) => `c${s + 1}ⱼ`), "margin", "decay (1/s)", "observed"].map((t) => element("th", { text: t })));
    const rows = analysis.modes.map((m) =>
      element("tr", { class: m.observed ? "" : "bo-unobserved", "data-mode": String(m.index) },
        element("td", { text: String(m.index) }),
        element("td", { text: formatValue(m.lambda), "data-col": "lambda" }),
        element("td", { text: formatValue(m.hz) }),
        element("td", { text: m.kind }),
        ...m.c.map((c) => element("td", { text: formatValue(c) })),
        element("td", { text: formatValue(m.margin) }),
        element("td", { text: formatValue(m.decay_rate) }),
        element("td", { text: m.observed ? "yes" : "NO", "data-col": "observed" })));
    this.table.replaceChildren(element("thead", {}, head), element("tbody", {}, ...rows));
  }
}

/** Slowest decay rate vs the gain scale, with the best gain one click away. */
export class TuningPlot {
  constructor(container, onUseBest) {
    this.plot = new Plot(container, { title: "Slowest error decay vs gain (common scale of γ)", xLabel: "γ₁ (gain of sensor 1)", yLabel: "rate (1/s)", logX: true, logY: true, legend: "bottom-right" });
    this.button = element("button", { type: "button", "data-role": "use-best-gamma", text: "Use best γ" });
    this.why = element("p", { class: "bo-why", "data-role": "why" });
    container.append(element("div", { class: "bo-inline" }, this.button), this.why);
    this.button.addEventListener("click", () => this.best && onUseBest(this.best));
  }

  show(analysis) {
    const t = analysis.tuning;
    if (!t) return;
    const g0 = analysis.observer.gamma[0];
    const x = t.scale.map((s) => s * g0);
    const y = t.slowest_decay_rate.map((r) => (r === null ? NaN : r));
    this.best = t.best_gamma;
    this.button.textContent = `Use best γ (${t.best_gamma.map((g) => g.toPrecision(3)).join(", ")}: rate ${t.best_rate.toPrecision(3)} 1/s)`;
    this.why.textContent = t.why.text + ".";
    this.plot.set({
      series: [
        { label: "slowest decay rate", x, y },
        { label: "current γ", x: [g0], y: [t.base_rate > 0 ? t.base_rate : NaN], mode: "points", color: COLORS[1] },
        { label: "best γ", x: [t.best_gamma[0]], y: [t.best_rate], mode: "points", color: COLORS[2] },
      ],
    });
  }
}

/** Observability margin of one more sensor at x, per mode; a click adds it. */
export class PlacementMap {
  constructor(container, onAdd) {
    this.kind = element("select", { "data-role": "placement-kind", "aria-label": "sensor kind for the placement map" },
      element("option", { value: "displacement", text: "displacement sensor" }),
      element("option", { value: "strain", text: "strain gauge" }));
    this.plot = new Plot(container, { title: "Sensor placement: margin |cⱼ(x)|/scale (dark = node)", xLabel: "x (m)", yLabel: "mode j", height: 260 });
    container.append(element("div", { class: "bo-inline" }, "map for a ", this.kind, " — click the map to add one there"));
    this.kind.addEventListener("change", () => this.analysis && this.show(this.analysis));
    this.plot.canvas.addEventListener("click", (e) => {
      if (!this.analysis) return;
      const { x } = this.plot.at(e);
      const p = this.analysis.placement;
      if (x >= p.x[0] && x <= p.x[p.x.length - 1]) onAdd(this.kind.value, Number(x.toFixed(4)));
    });
  }

  show(analysis) {
    this.analysis = analysis;
    const p = analysis.placement;
    if (!p) return;
    const values = this.kind.value === "strain" ? p.strain : p.displacement;
    const colour = (v) => heatColour((Math.log10(Math.max(v, 1e-4)) + 4) / 4);
    const describe = (x, j, v) => `mode ${j} at x = ${formatValue(x)} m: margin ${formatValue(v)}`;
    this.plot.set({
      series: [],
      heat: { x: p.x, values, colour, describe },
      xRange: [p.x[0], p.x[p.x.length - 1]],
      yRange: [0.5, values.length + 0.5],
    });
  }
}

/** Theorem 1's observer and the Kalman-Bucy filter on the same noisy y. */
export class KalmanPlot {
  constructor(container) {
    this.plot = new Plot(container, { title: "Noisy y: Theorem 1's observer vs the Kalman filter", xLabel: "t (s)", yLabel: "‖e‖² (J)", logY: true, legend: "bottom-left" });
    this.text = element("p", { class: "bo-why", "data-role": "kalman-summary" });
    container.append(this.text);
    this.container = container;
  }

  show(analysis) {
    const k = analysis.kalman;
    this.container.hidden = !k;
    if (!k) return;
    this.text.textContent =
      `Slowest error decay: Kalman filter ${formatValue(k.slowest_decay_rate)} 1/s, Theorem 1's observer ${formatValue(analysis.observer.slowest_decay_rate)} 1/s ` +
      `(Riccati residual ${k.residual.toExponential(1)}, ${k.method === "secular" ? "solved by the secular equation" : "solved by the matrix sign function"}).`;
    const s = k.simulation;
    if (!s) return;
    const t = analysis.simulation.t;
    this.plot.set({
      series: [
        { label: "Theorem 1 observer, noisy y", x: t, y: s.paper_error_norm2 },
        { label: "Kalman filter, noisy y", x: t, y: s.error_norm2, color: COLORS[2] },
      ],
    });
  }
}
