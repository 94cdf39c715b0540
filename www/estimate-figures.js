// The estimation's figures: the observation error (Fig. 1) with why it
// decays as it does, the per-mode error energy (Figs. 2-3), the beam moving
// with its estimate, and the Kalman filter beside Theorem 1's observer.
// Each says why when the analysis has nothing current for it.

import { element } from "./dom.js";
import { COLORS, Plot } from "./plot.js";
import { formatValue } from "./scale.js";
import { modeLabel, whyText } from "./words.js";

export const NO_SIMULATION = "not simulated: switch the simulation on (Simulation) to see this";

/** ||e(t)||^2 (Fig. 1) with V(e) on a log axis. */
export class ErrorPlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Observation error ‖e(t)‖² (Fig. 1) and V(e)", name: "error", xLabel: "t (s)", yLabel: "energy (J)",
      x: { symbol: "t", unit: "s" }, y: { symbol: "energy", unit: "J", scale: "log", toggle: true }, onExport,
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

/** The slowest mode is "much slower than the rest" below this share of the next slowest rate. */
export const MUCH_SLOWER = 0.2;

/** The best gain is worth offering when it is this much faster than the current one. */
const BETTER = 1.05;

/**
 * Why the error decays as it does, beside Fig. 1: for an unobservable
 * system which modes no sensor sees (and no gain offered: none helps);
 * where one mode is much slower than the rest, why (its rate, the
 * weak-gain estimate, the sensor's distance from its node); else that the
 * modes decay alike; the sweep's best gain one click away when it is better.
 */
export class Diagnosis {
  constructor(container, onUseBest) {
    this.text = element("p", { class: "bo-why", "data-role": "why" });
    this.button = element("button", { type: "button", "data-role": "use-best-gamma" });
    this.box = element("div", { class: "bo-diagnosis", "data-role": "diagnosis" }, this.text, this.button);
    container.prepend(this.box);
    this.button.addEventListener("click", () => this.best && onUseBest(this.best));
  }

  show(analysis, limit, scenario) {
    const t = analysis.tuning;
    const o = analysis.observer;
    const seen = analysis.observability;
    this.best = null;
    this.button.hidden = true;
    this.box.dataset.kind = "rates";
    if (!seen.observable) {
      const labels = seen.unobservable_modes.map((j) => modeLabel(analysis.modes[j - 1], scenario.beam));
      this.box.dataset.kind = "unobservable";
      this.text.textContent = `Not observable: no sensor sees ${labels.length > 1 ? "modes" : "mode"} ${labels.join(", ")}, so ${labels.length > 1 ? "their" : "its"} error never decays, whatever the gains. ` +
        "Add a sensor where they move (the placement map below shows where; dark = a node).";
      return;
    }
    const rates = analysis.modes.map((m) => m.decay_rate).sort((a, b) => a - b);
    const lone = rates.length > 1 && rates[0] < MUCH_SLOWER * rates[1];
    if (lone && t && t.why) {
      this.box.dataset.kind = "why";
      this.text.textContent = `Why it decays so slowly: ${whyText(t.why, scenario)}`;
    } else {
      this.text.textContent = `Slowest error decay ${formatValue(o.slowest_decay_rate)} 1/s (mode ${o.slowest_mode})` +
        (rates.length > 1 ? (lone ? `, far below the next slowest (${formatValue(rates[1])} 1/s).` : `; the modes decay alike (the next slowest at ${formatValue(rates[1])} 1/s): no one mode holds the observer back.`) : ".") +
        (t ? "" : ` The gain sweep runs for N ≤ ${limit} (here N = ${analysis.modes.length}).`);
    }
    if (!t) return;
    if (t.best_rate > BETTER * t.base_rate) {
      this.best = t.best_gamma;
      this.button.hidden = false;
      this.button.textContent = `Use best γ (${t.best_gamma.map((g) => g.toPrecision(3)).join(", ")}: rate ${t.best_rate.toPrecision(3)} 1/s)`;
    } else this.text.textContent += " These gains are the sweep's best.";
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
      x: { symbol: "t", unit: "s" }, y: { symbol: "energy", unit: "J", scale: "log", toggle: true }, onExport,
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
    if (this.onFrame) this.onFrame(k);
    this.plot.set({
      series: [
        { label: "w (plant)", symbol: "w", x: f.x, y: f.w[k], color: COLORS[0], width: 2 },
        { label: "ŵ (observer)", symbol: "ŵ", x: f.x, y: f.w_hat[k], color: COLORS[1], dash: [6, 3], width: 2 },
      ],
      vlines: [{ x: this.scenario.beam.l0, color: "cursor" }],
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

/** Theorem 1's observer and the Kalman-Bucy filter on the same noisy y. */
export class KalmanPlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Noisy y: Theorem 1's observer vs the Kalman filter", name: "kalman", xLabel: "t (s)", yLabel: "‖e‖² (J)",
      x: { symbol: "t", unit: "s" }, y: { symbol: "‖e‖²", unit: "J", scale: "log", toggle: true }, onExport,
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
