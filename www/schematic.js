// The configuration drawn to scale along the beam (what a PhET-style
// simulation shows first): the hinged beam, the shaker as a mass on a
// spring at l0, the sensors (displacement arrows, strain gauges, strain
// patches) and the piezo patches, with x marked at 0, l0 and l. While the
// simulation plays, the beam bends with the animation's frame (the true
// deflection, scaled to the drawing). Drag the shaker or a sensor along the
// beam to move it (or focus the drawing and use the arrow keys: l0 moves,
// Shift for ten steps; Tab stops on it once). PNG and SVG as the plots.

import { element } from "./dom.js";
import { beginFigure } from "./marks.js";
import { exportScale, printCanvas, screenContext } from "./plot.js";
import { formatValue } from "./scale.js";
import { SvgContext } from "./svg.js";
import { THEMES, paint, themeOf } from "./theme.js";

const HEIGHT = 150;
const SIDE = 34;
const BEAM_Y = 58;
/** The largest deflection is drawn this many pixels from the rest line. */
const SWING = 22;
/** A press within this many pixels of an item picks it up. */
const GRAB = 9;

export class Schematic {
  /**
   * @param {HTMLElement} container
   * @param {(path: string, value: number) => void} onMove a position dragged to a new value
   */
  constructor(container, onMove, onExport) {
    this.onMove = onMove;
    this.onExport = onExport;
    this.canvas = element("canvas", { role: "img", tabindex: "0", "data-role": "schematic-canvas", "aria-label": "the configuration to scale: drag the shaker or a sensor along the beam, or use the arrow keys to move l₀" });
    this.canvas.style.height = `${HEIGHT}px`;
    this.alternative = element("p", { class: "bo-alt", id: `bo-alt-${Math.random().toString(36).slice(2)}` });
    this.canvas.setAttribute("aria-describedby", this.alternative.id);
    this.readout = element("figcaption", { class: "bo-readout", text: "drag the shaker (l₀) or a sensor along the beam to move it; arrow keys move l₀" });
    const png = element("button", { type: "button", text: "PNG", "aria-label": "PNG of the configuration", title: "save the configuration as PNG" });
    const svg = element("button", { type: "button", text: "SVG", "aria-label": "SVG of the configuration", title: "save the configuration as SVG" });
    png.addEventListener("click", () => this.exportPng());
    svg.addEventListener("click", () => this.exportSvg());
    this.figure = element("figure", { class: "bo-plot bo-schematic" }, element("div", { class: "bo-plot-tools" }, png, svg), this.canvas, this.readout, this.alternative);
    container.append(this.figure);
    this.scenario = null;
    this.deflection = null;
    this.drag = null;
    this.listen();
    this.resizer = new ResizeObserver(() => this.draw());
    this.resizer.observe(this.canvas);
  }

  show(analysis, scenario) {
    this.scenario = scenario;
    this.alternative.textContent = describe(scenario);
    this.field = analysis.simulation && analysis.simulation.field;
    this.deflection = null;
    if (this.field) {
      let max = 0;
      for (const row of this.field.w) for (const v of row) max = Math.max(max, Math.abs(v));
      this.peak = max || 1;
    }
    this.draw();
  }

  /** The animation's frame k: the beam bends with it. */
  frame(k) {
    if (!this.field || !this.field.w[k]) return;
    this.deflection = this.field.w[k];
    this.draw();
  }

  /** x (m) to pixels and back, for a drawing `width` wide. */
  scale(width) {
    const l = this.scenario.beam.l;
    const px = (x) => SIDE + (x / l) * (width - 2 * SIDE);
    px.invert = (p) => ((p - SIDE) / (width - 2 * SIDE)) * l;
    return px;
  }

  /** The draggable items: the shaker and every sensor with a position of its own. */
  items() {
    const s = this.scenario;
    const out = [{ path: "beam.l0", x: s.beam.l0, name: "the shaker (l₀)" }];
    s.sensors.forEach((sensor, i) => {
      if (sensor.kind !== "strain_patch" && sensor.at !== undefined) out.push({ path: `sensors[${i}].at`, x: sensor.at, name: `sensor ${i + 1}` });
    });
    return out;
  }

  listen() {
    const c = this.canvas;
    const at = (e) => e.clientX - c.getBoundingClientRect().left;
    c.addEventListener("pointerdown", (e) => {
      if (!this.scenario) return;
      const px = this.scale(c.clientWidth);
      const hit = this.items().map((item) => ({ item, d: Math.abs(px(item.x) - at(e)) })).filter((h) => h.d <= GRAB).sort((a, b) => a.d - b.d)[0];
      if (!hit) return;
      this.drag = { ...hit.item };
      if (c.setPointerCapture) c.setPointerCapture(e.pointerId);
      e.preventDefault();
    });
    c.addEventListener("pointermove", (e) => {
      if (!this.scenario) return;
      const px = this.scale(c.clientWidth);
      if (!this.drag) {
        const near = this.items().some((item) => Math.abs(px(item.x) - at(e)) <= GRAB);
        c.style.cursor = near ? "ew-resize" : "default";
        return;
      }
      this.drag.x = this.clamp(px.invert(at(e)));
      this.readout.textContent = `${this.drag.name}: x = ${formatValue(this.drag.x)} m (release to apply)`;
      this.draw();
    });
    const release = () => {
      if (!this.drag) return;
      const { path, x } = this.drag;
      this.drag = null;
      this.onMove(path, x);
    };
    c.addEventListener("pointerup", release);
    c.addEventListener("pointercancel", () => {
      this.drag = null;
      this.draw();
    });
    c.addEventListener("keydown", (e) => {
      if (!this.scenario || (e.key !== "ArrowLeft" && e.key !== "ArrowRight")) return;
      e.preventDefault();
      const step = (this.scenario.beam.l / 200) * (e.shiftKey ? 10 : 1) * (e.key === "ArrowRight" ? 1 : -1);
      this.onMove("beam.l0", this.clamp(this.scenario.beam.l0 + step));
    });
  }

  /** A position inside the beam, to the drawing's resolution (4 decimals of a metre). */
  clamp(x) {
    const l = this.scenario.beam.l;
    return Number(Math.min(0.995 * l, Math.max(0.005 * l, x)).toFixed(4));
  }

  draw() {
    if (!this.canvas.isConnected) return;
    const width = Math.max(240, this.canvas.clientWidth || 600);
    this.render(screenContext(this.canvas, width, HEIGHT), width, themeOf(this.canvas));
    this.width = width;
  }

  /** The drawing on a canvas context or an SvgContext. */
  render(ctx, width, theme = THEMES.light) {
    beginFigure(ctx, width, HEIGHT, theme);
    ctx.fillText("The configuration, to scale along the beam", 6, 4);
    const s = this.scenario;
    if (!s) return;
    const px = this.scale(width);
    const { l } = s.beam;
    const l0 = this.drag && this.drag.path === "beam.l0" ? this.drag.x : s.beam.l0;
    // the beam: its rest line, bent by the animation's frame
    const bend = (x) => {
      if (!this.deflection || !this.field) return 0;
      // the field's samples are evenly spaced over [0, l]: interpolated between them
      const u = Math.min(1, Math.max(0, x / l)) * (this.field.x.length - 1);
      const i = Math.min(this.field.x.length - 2, Math.floor(u));
      const w = this.deflection[i] + (u - i) * (this.deflection[i + 1] - this.deflection[i]);
      return (-SWING * w) / this.peak;
    };
    const y = (x) => BEAM_Y + bend(x);
    ctx.lineWidth = 1;
    // the patches (actuators) under the beam, the strain patches (sensors) over it
    for (const [i, a] of s.actuators.entries()) {
      ctx.fillStyle = paint(theme, "c3");
      ctx.fillRect(px(a.from), y((a.from + a.to) / 2) + 3, px(a.to) - px(a.from), 5);
      this.label(ctx, theme, `M${sub(i + 1)}`, px((a.from + a.to) / 2), y((a.from + a.to) / 2) + 10, "top");
    }
    // hinges at both ends
    for (const x of [0, l]) {
      const [cx, cy] = [px(x), y(x)];
      ctx.strokeStyle = theme.fg;
      ctx.fillStyle = theme.fg;
      ctx.beginPath();
      ctx.moveTo(cx, cy);
      ctx.lineTo(cx - 7, cy + 12);
      ctx.lineTo(cx + 7, cy + 12);
      ctx.lineTo(cx, cy);
      ctx.stroke();
      ctx.beginPath();
      ctx.moveTo(cx - 11, cy + 12);
      ctx.lineTo(cx + 11, cy + 12);
      ctx.stroke();
      for (let k = -10; k <= 6; k += 4) {
        ctx.beginPath();
        ctx.moveTo(cx + k, cy + 16);
        ctx.lineTo(cx + k + 4, cy + 12);
        ctx.stroke();
      }
    }
    // the beam itself
    ctx.strokeStyle = theme.fg;
    ctx.lineWidth = 3;
    ctx.beginPath();
    const steps = 120;
    for (let k = 0; k <= steps; k++) {
      const x = (k / steps) * l;
      if (k === 0) ctx.moveTo(px(x), y(x));
      else ctx.lineTo(px(x), y(x));
    }
    ctx.stroke();
    ctx.lineWidth = 1.5;
    // the shaker: a spring (kappa) from the beam at l0 down to the mass m
    const [sx, sy] = [px(l0), y(l0)];
    ctx.strokeStyle = paint(theme, "c0");
    ctx.beginPath();
    ctx.moveTo(sx, sy + 2);
    const coils = 6;
    for (let k = 0; k <= coils; k++) ctx.lineTo(sx + (k % 2 ? 6 : -6) * (k > 0 && k < coils ? 1 : 0), sy + 6 + k * 4.5);
    ctx.lineTo(sx, sy + 36);
    ctx.stroke();
    ctx.fillStyle = paint(theme, "c0");
    ctx.fillRect(sx - 13, sy + 36, 26, 16);
    ctx.fillStyle = theme.bg;
    ctx.font = "600 11px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.fillText("m", sx, sy + 44);
    this.label(ctx, theme, "κ", sx + 10, sy + 18, "middle", "left");
    // sensors: displacement arrows and strain gauges over the beam, strain patches as bars
    s.sensors.forEach((sensor, i) => {
      const name = `y${sub(i + 1)}`;
      ctx.strokeStyle = paint(theme, sensor.kind === "displacement" ? "c2" : "strain");
      ctx.fillStyle = ctx.strokeStyle;
      if (sensor.kind === "strain_patch") {
        ctx.fillRect(px(sensor.from), y((sensor.from + sensor.to) / 2) - 9, px(sensor.to) - px(sensor.from), 4);
        this.label(ctx, theme, name, px((sensor.from + sensor.to) / 2), y((sensor.from + sensor.to) / 2) - 11, "bottom");
        return;
      }
      const dragged = this.drag && this.drag.path === `sensors[${i}].at`;
      const x = dragged ? this.drag.x : sensor.at === undefined ? l0 : sensor.at;
      const [cx, cy] = [px(x), y(x)];
      if (sensor.kind === "displacement") {
        ctx.beginPath();
        ctx.moveTo(cx, cy - 26);
        ctx.lineTo(cx, cy - 5);
        ctx.stroke();
        ctx.beginPath();
        ctx.moveTo(cx - 4, cy - 11);
        ctx.lineTo(cx, cy - 4);
        ctx.lineTo(cx + 4, cy - 11);
        ctx.stroke();
        this.label(ctx, theme, name, cx, cy - 28, "bottom");
      } else {
        ctx.fillRect(cx - 5, cy - 7, 10, 4);
        this.label(ctx, theme, name, cx, cy - 9, "bottom");
      }
    });
    // x marked at 0, l0 and l
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillStyle = theme.muted;
    ctx.textBaseline = "bottom";
    const marks = [[0, "0"], [l0, `l₀ = ${formatValue(l0)} m`], [l, `l = ${formatValue(l)} m`]];
    for (const [x, text] of marks) {
      ctx.textAlign = x === 0 ? "left" : x === l ? "right" : "center";
      ctx.fillText(text, x === 0 ? px(0) - 8 : x === l ? px(l) + 8 : px(x), HEIGHT - 4);
    }
    if (this.deflection) {
      ctx.textAlign = "right";
      ctx.textBaseline = "top";
      ctx.fillText("deflection not to scale", width - 6, 4);
    }
  }

  label(ctx, theme, text, x, y, baseline, align = "center") {
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillStyle = theme.fg;
    ctx.textAlign = align;
    ctx.textBaseline = baseline;
    ctx.fillText(text, x, y);
  }

  exportPng() {
    const width = this.width || 600;
    const canvas = printCanvas(width, HEIGHT, exportScale(this.figure), (ctx) => this.render(ctx, width));
    canvas.toBlob((blob) => blob && this.onExport && this.onExport("configuration.png", blob), "image/png");
  }

  exportSvg() {
    const svg = new SvgContext(this.width || 600, HEIGHT);
    this.render(svg, this.width || 600);
    if (this.onExport) this.onExport("configuration.svg", new Blob([svg.toString()], { type: "image/svg+xml" }));
  }

  destroy() {
    this.resizer.disconnect();
  }
}

/** The configuration in words (the drawing's text alternative). */
export function describe(s) {
  const at = (x) => `${formatValue(x)} m`;
  const sensors = s.sensors.map((sensor, i) => {
    if (sensor.kind === "strain_patch") return `sensor ${i + 1}, a strain patch from ${at(sensor.from)} to ${at(sensor.to)}`;
    const x = sensor.at === undefined ? s.beam.l0 : sensor.at;
    return `sensor ${i + 1}, ${sensor.kind === "strain" ? "a strain gauge" : "a displacement sensor"} at ${at(x)}`;
  });
  const patches = s.actuators.map((a, i) => `piezo patch ${i + 1} from ${at(a.from)} to ${at(a.to)}`);
  return `A beam hinged at both ends, from 0 to l = ${at(s.beam.l)}; the shaker (mass m = ${formatValue(s.beam.m)} kg on a spring κ = ${formatValue(s.beam.kappa)} N/m) at l₀ = ${at(s.beam.l0)}; ` +
    `${sensors.join("; ") || "no sensor"}${patches.length ? `; ${patches.join("; ")}` : ""}.`;
}

const SUBSCRIPTS = "₀₁₂₃₄₅₆₇₈₉";

function sub(n) {
  return String(n).split("").map((d) => SUBSCRIPTS[Number(d)]).join("");
}
