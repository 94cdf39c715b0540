// A small canvas plotter: axes with ticks in one notation per axis, one
// scale type per axis ("linear", "log" or "symlog", its constant from the
// data) set by one setScale (a toggle where two make sense), lines, markers, reference
// lines, a heat map with its colour bar, a legend in a band of its own
// above the frame (it never covers data), a hover readout with units, zoom
// and pan (wheel once focused, drag, pinch, keys; double-click resets),
// exports of the figure itself as PNG and SVG (the same draw code on a
// canvas or on an SVG recorder), a text alternative, and an empty frame
// with a one-line reason when there is nothing current to show. HiDPI and
// resizing are handled here once. The drawing is plot-render.js, the
// pointer and the keys plot-input.js, the marks marks.js.

import { listen } from "./plot-input.js";
import { COLORS } from "./marks.js";
import { LEGEND_ROW, MARGIN, TITLE_LINE, render } from "./plot-render.js";
import { extent, formatValue, makeScale, makeSymlogScale } from "./scale.js";
import { SvgContext } from "./svg.js";
import { THEMES, themeOf } from "./theme.js";

/** PNG exports are this many pixels per CSS pixel unless the widget says otherwise. */
export const PNG_SCALE = 3;

const COLORBAR = 46;

/** The words of a scale type on its toggle. */
const SCALE_NAMES = { linear: "linear", log: "log", symlog: "signed log" };

/** A tool button: `name` (its accessible name) starts with its visible text; `description` is its tooltip. */
function button(text, name, description, onClick) {
  const b = document.createElement("button");
  b.type = "button";
  b.textContent = text;
  b.setAttribute("aria-label", name);
  b.title = description;
  b.addEventListener("click", onClick);
  return b;
}

export class Plot {
  /**
   * @param {HTMLElement} container where the figure goes
   * @param {{title: string, name?: string, xLabel: string, yLabel: string,
   *   x?: {symbol: string, unit: string, scale?: "linear"|"log"|"symlog", toggle?: boolean},
   *   y?: {symbol: string, unit: string, scale?: "linear"|"log"|"symlog", toggle?: boolean},
   *   onScale?: () => void, height?: number, zoom?: boolean, onExport?: (name: string, blob: Blob) => void}} options
   * (an axis's `scale` is its type, linear by default; `toggle` offers a
   * button between it and linear; onScale: called when a toggle changes a
   * scale, before the figure is drawn again)
   */
  constructor(container, options) {
    this.options = { height: 240, zoom: true, ...options };
    this.name = options.name || options.title.toLowerCase().replace(/[^a-z0-9]+/g, "-").replace(/^-|-$/g, "");
    this.figure = document.createElement("figure");
    this.figure.className = "bo-plot";
    const tools = document.createElement("div");
    tools.className = "bo-plot-tools";
    this.types = {};
    this.toggles = {};
    for (const axis of ["x", "y"]) {
      const spec = options[axis] || {};
      this.types[axis] = spec.scale || "linear";
      if (spec.toggle) {
        const other = () => (this.types[axis] === "linear" ? spec.scale : "linear");
        const text = `${SCALE_NAMES[other()]} ${axis}`;
        this.toggles[axis] = button(text, `${text} axis: ${options.title}`, `switch the ${axis} axis between ${SCALE_NAMES[spec.scale]} and linear`, () => this.setScale(axis, other()));
        tools.append(this.toggles[axis]);
      }
    }
    if (this.options.zoom) tools.append(button("reset", `reset zoom: ${options.title}`, "reset zoom and pan", () => this.reset()));
    tools.append(
      button("PNG", `PNG of ${options.title}`, `save ${options.title} as PNG (for print: light, at the widget's PNG scale)`, () => this.exportPng()),
      button("SVG", `SVG of ${options.title}`, `save ${options.title} as SVG (for print: light)`, () => this.exportSvg()));
    this.canvas = document.createElement("canvas");
    this.canvas.setAttribute("role", "img");
    this.canvas.tabIndex = 0;
    this.canvas.style.height = `${this.options.height}px`;
    this.alternative = document.createElement("p");
    this.alternative.className = "bo-alt";
    this.alternative.id = `bo-alt-${Math.random().toString(36).slice(2)}`;
    this.canvas.setAttribute("aria-label", options.title);
    this.canvas.setAttribute("aria-describedby", this.alternative.id);
    this.readout = document.createElement("figcaption");
    this.readout.className = "bo-readout";
    this.readout.textContent = this.options.zoom ? "drag to pan; click, then wheel or + − to zoom; double-click resets" : " ";
    this.figure.append(tools, this.canvas, this.readout, this.alternative);
    container.append(this.figure);
    this.data = null;
    this.reason = null;
    this.view = null;
    this.pointers = new Map();
    listen(this);
    this.resizer = new ResizeObserver(() => this.draw());
    this.resizer.observe(this.canvas);
  }

  /**
   * @param {{series: Array<{label: string, x: ArrayLike<number>, y: ArrayLike<number>, color?: string,
   *   mode?: "line"|"points", marker?: "circle"|"dash"|"cross"|"ring", dash?: number[], width?: number, symbol?: string,
   *   names?: string[], tags?: string[]}>,
   *   hlines?: Array<{y: number, label: string, color?: string}>,
   *   vlines?: Array<{x: number, label?: string, color?: string}>,
   *   spans?: Array<{from: number, to: number, color?: string}>,
   *   heat?: {x: ArrayLike<number>, values: ArrayLike<number>[], colour: (v: number) => string, describe: Function, scale?: {from: number, to: number, label: string}},
   *   cursor?: {x: number}, xRange?: [number, number], yRange?: [number, number], xPad?: number,
   *   constant?: {x?: number, y?: number}}} data
   * (xPad: xRange padded by this fraction of the frame, in the axis's own scale;
   * constant: a signed log axis's linear part, ±c; a series' names: each
   * point's name in the hover readout; tags: short labels drawn by its points)
   */
  set(data) {
    this.data = data;
    this.reason = null;
    this.figure.dataset.state = "drawn";
    // how many times it was given data: a redraw is observable (tests, benchmarks)
    this.figure.dataset.version = String(Number(this.figure.dataset.version || 0) + 1);
    this.draw();
  }

  /** An empty frame saying why there is nothing current to show. */
  empty(reason) {
    this.data = null;
    this.reason = reason;
    this.figure.dataset.state = "empty";
    this.figure.dataset.reason = reason;
    this.describe(`${this.options.title}: ${reason}`);
    this.draw();
  }

  /** The text alternative: what the figure shows and its key numbers. */
  describe(text) {
    this.alternative.textContent = text;
  }

  /** The scale type of an axis now ("linear", "log", "symlog"). */
  scale(axis) {
    const type = this.types[axis];
    return type === "symlog" && !(this.data && this.data.constant && this.data.constant[axis] > 0) ? "linear" : type;
  }

  /** Sets an axis's scale type; the view resets and the figure is drawn again. */
  setScale(axis, type) {
    this.types[axis] = type;
    this.view = null;
    const spec = this.options[axis] || {};
    if (this.toggles[axis]) {
      const text = `${SCALE_NAMES[type === "linear" ? spec.scale : "linear"]} ${axis}`;
      this.toggles[axis].textContent = text;
      this.toggles[axis].setAttribute("aria-label", `${text} axis: ${this.options.title}`);
    }
    if (this.options.onScale) this.options.onScale();
    this.draw();
  }

  reset() {
    this.view = null;
    this.draw();
  }

  /** Stops watching the canvas's size. */
  destroy() {
    this.resizer.disconnect();
  }

  /** The scale of an axis from lo to hi on the pixels from..to, of its type now. */
  axisScale(axis, lo, hi, from, to) {
    const type = this.scale(axis);
    return type === "symlog" ? makeSymlogScale(lo, hi, from, to, this.data.constant[axis]) : makeScale(lo, hi, from, to, type === "log");
  }

  /** The scales of the current data and view for a drawing of this size. */
  layout(width, height, measure) {
    const d = this.data;
    const legend = this.legendLayout(measure, width);
    const right = MARGIN.right + (d.heat && d.heat.scale ? COLORBAR : 0);
    const extra = (this.titleLines || 1) - 1;
    const frame = { left: MARGIN.left, right: width - right, top: MARGIN.top + extra * TITLE_LINE + legend.height, bottom: height - MARGIN.bottom };
    const xs = d.series.map((s) => s.x).concat(d.vlines ? [d.vlines.map((v) => v.x)] : []).concat(d.heat ? [d.heat.x] : []);
    const ys = d.series.map((s) => s.y).concat(d.hlines ? [d.hlines.map((h) => h.y)] : []);
    let xr = d.xRange;
    if (xr && d.xPad) {
      const unit = this.axisScale("x", xr[0], xr[1], 0, 1);
      xr = [unit.invert(-d.xPad), unit.invert(1 + d.xPad)];
    }
    const [x0, x1] = (this.view && this.view.x) || xr || extent(xs, { log: this.scale("x") === "log", pad: 0 });
    const [y0, y1] = (this.view && this.view.y) || d.yRange || extent(ys, { log: this.scale("y") === "log" });
    const x = this.axisScale("x", x0, x1, frame.left, frame.right);
    const y = this.axisScale("y", y0, y1, frame.bottom, frame.top);
    return { x, y, frame, legend };
  }

  /**
   * The title's lines and where they start: at the frame's left edge where
   * it fits, else from the canvas's edge, else wrapped at spaces (never
   * cut). `measure` gives a text's width in the title's font.
   */
  titleLayout(measure, width) {
    const title = this.options.title;
    if (measure(title) <= width - MARGIN.left - 6) return { lines: [title], left: MARGIN.left };
    const room = width - 12;
    if (measure(title) <= room) return { lines: [title], left: 6 };
    const lines = [];
    let line = "";
    for (const word of title.split(" ")) {
      const next = line ? `${line} ${word}` : word;
      if (line && measure(next) > room) {
        lines.push(line);
        line = word;
      } else line = next;
    }
    if (line) lines.push(line);
    return { lines, left: 6 };
  }

  /** The legend's entries laid out in rows above the frame. */
  legendLayout(measure, width) {
    const d = this.data;
    const entries = d.series
      .map((s, i) => ({ label: s.label, color: s.color || COLORS[i % COLORS.length], dash: s.dash, marker: s.mode === "points" ? s.marker || "circle" : null }))
      .concat((d.hlines || []).filter((h) => h.label).map((h) => ({ label: h.label, color: h.color || "ref", dash: [5, 4], marker: null })))
      .filter((e) => e.label);
    const rows = [];
    let row = [];
    let used = MARGIN.left;
    const top = MARGIN.top + ((this.titleLines || 1) - 1) * TITLE_LINE;
    for (const e of entries) {
      const w = measure(e.label) + 34;
      if (row.length && used + w > width - MARGIN.right) {
        rows.push(row);
        row = [];
        used = MARGIN.left;
      }
      row.push({ ...e, at: used });
      used += w;
    }
    if (row.length) rows.push(row);
    return { rows, top, height: rows.length ? rows.length * LEGEND_ROW + 4 : 0 };
  }

  draw(highlight = null) {
    if (!this.canvas.isConnected) return;
    const width = Math.max(200, this.canvas.clientWidth || 400);
    const height = this.options.height;
    this.render(screenContext(this.canvas, width, height), width, height, highlight, themeOf(this.canvas));
    this.size = { width, height };
  }

  /** Draws the figure on `ctx` (a canvas context or an SvgContext), in `theme` (light: as exported). */
  render(ctx, width, height, highlight = null, theme = THEMES.light) {
    render(this, ctx, width, height, highlight, theme);
  }

  /** The figure's width in CSS pixels as shown (600 before it was drawn). */
  get width() {
    return (this.size && this.size.width) || 600;
  }

  /** The figure as an SVG document (the same drawing as the canvas, in the light theme). */
  toSvg() {
    const svg = new SvgContext(this.width, this.options.height);
    this.render(svg, this.width, this.options.height);
    return svg.toString();
  }

  /**
   * The figure drawn for print: the light theme, `scale` pixels per CSS
   * pixel (the widget's choice, PNG_SCALE by default), on a canvas of its own.
   */
  toCanvas(scale = exportScale(this.figure)) {
    return printCanvas(this.width, this.options.height, scale, (ctx) => this.render(ctx, this.width, this.options.height));
  }

  exportPng() {
    this.toCanvas().toBlob((blob) => blob && this.options.onExport && this.options.onExport(`${this.name}.png`, blob), "image/png");
  }

  exportSvg() {
    if (this.options.onExport) this.options.onExport(`${this.name}.svg`, new Blob([this.toSvg()], { type: "image/svg+xml" }));
  }

  /** True when the figure shows data (not an empty frame). */
  get shown() {
    return Boolean(this.data) && this.figure.isConnected && !this.figure.closest("[hidden]");
  }

  /** Data coordinates of a pointer event. */
  at(event) {
    const rect = this.canvas.getBoundingClientRect();
    const { x, y } = this.layout(rect.width, this.options.height, (t) => t.length * 6);
    return { x: x.invert(event.clientX - rect.left), y: y.invert(event.clientY - rect.top) };
  }

  scales() {
    const rect = this.canvas.getBoundingClientRect();
    const ctx = this.canvas.getContext("2d");
    ctx.font = "11px system-ui, sans-serif";
    return this.layout(rect.width || 400, this.options.height, (t) => ctx.measureText(t).width);
  }

  /** Zooms by `factor` (< 1 in) about the pixel (px, py). */
  zoom(factor, px, py) {
    if (!this.data || !this.options.zoom) return;
    const { x, y } = this.scales();
    const around = (s, p, [lo, hi]) => [s.invert(p + (s(lo) - p) * factor), s.invert(p + (s(hi) - p) * factor)];
    const xr = this.range(x);
    const yr = this.range(y);
    this.view = { x: around(x, px, xr), y: around(y, py, yr) };
    this.draw();
  }

  /** Pans by (dx, dy) pixels. */
  pan(dx, dy) {
    if (!this.data || !this.options.zoom) return;
    const { x, y } = this.scales();
    const shift = (s, delta, [lo, hi]) => [s.invert(s(lo) - delta), s.invert(s(hi) - delta)];
    this.view = { x: shift(x, dx, this.range(x)), y: shift(y, dy, this.range(y)) };
    this.draw();
  }

  range(scale) {
    return [scale.lo, scale.hi];
  }

  /**
   * "label: t = 1.79 s, ‖e‖² = 100.5 J"; a series' own name of point i
   * (`names`) goes first where it has one ("plant mode 10: Re s = …").
   */
  readoutOf(series, xv, yv, i) {
    const o = this.options;
    const quantity = (axis, symbol, value) => `${symbol || (axis && axis.symbol) || "value"} = ${formatValue(value)}${axis && axis.unit ? ` ${axis.unit}` : ""}`;
    const name = series.names && series.names[i] ? `${series.names[i]}` : "";
    const label = [series.label, name].filter(Boolean).join(", ");
    return `${label ? `${label}: ` : ""}${quantity(o.x, null, xv)}, ${quantity(o.y, series.symbol, yv)}`;
  }
}

/**
 * `canvas` sized for `width` x `height` CSS pixels at the screen's pixel
 * ratio (its pixels reallocated only when that changes), and its context
 * scaled to CSS pixels.
 */
export function screenContext(canvas, width, height) {
  const dpr = window.devicePixelRatio || 1;
  if (canvas.width !== Math.round(width * dpr) || canvas.height !== Math.round(height * dpr)) {
    canvas.width = Math.round(width * dpr);
    canvas.height = Math.round(height * dpr);
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return ctx;
}

/** A new canvas of `width` x `height` CSS pixels at `scale` pixels each, drawn by `draw(ctx)` (a print). */
export function printCanvas(width, height, scale, draw) {
  const canvas = document.createElement("canvas");
  canvas.width = Math.round(width * scale);
  canvas.height = Math.round(height * scale);
  const ctx = canvas.getContext("2d");
  ctx.setTransform(scale, 0, 0, scale, 0, 0);
  draw(ctx);
  return canvas;
}

/** The PNG scale the widget around `node` asks for (data-png-scale), else PNG_SCALE. */
export function exportScale(node) {
  const root = node.closest(".bo-widget");
  const scale = root ? Number(root.dataset.pngScale) : NaN;
  return scale >= 1 && scale <= 4 ? scale : PNG_SCALE;
}

export { COLORS };
