// The design aids' figures: the slowest error decay against the gain, and
// the sensor placement map (a click adds a sensor).

import { element } from "./dom.js";
import { heatColour } from "./marks.js";
import { COLORS, Plot } from "./plot.js";
import { formatValue } from "./scale.js";

/** Slowest decay rate vs the gain scale. */
export class TuningPlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Slowest error decay vs gain (common scale of γ)", name: "tuning", xLabel: "γ₁ (gain of sensor 1)", yLabel: "rate (1/s)",
      x: { symbol: "γ₁", unit: "", scale: "log" }, y: { symbol: "rate", unit: "1/s", scale: "log" }, onExport,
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
        { label: "current γ", x: [g0], y: [t.base_rate > 0 ? t.base_rate : NaN], mode: "points", marker: "cross", color: COLORS[1], width: 2 },
        { label: "best γ", x: [t.best_gamma[0]], y: [t.best_rate], mode: "points", marker: "ring", color: COLORS[2], width: 2 },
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
