// A small canvas plotter: axes with ticks in one notation per axis, linear
// or log scales (a toggle where both make sense), lines, markers, reference
// lines, a heat map with its colour bar, a legend in a band of its own
// above the frame (it never covers data), a hover readout with units, zoom
// and pan (wheel once focused, drag, pinch, keys; double-click resets),
// exports of the figure itself as PNG and SVG (the same draw code on a
// canvas or on an SVG recorder), a text alternative, and an empty frame
// with a one-line reason when there is nothing current to show. HiDPI and
// resizing are handled here once.

import { extent, formatTick, formatValue, makeScale, makeSymlogScale } from "./scale.js";
import { SvgContext } from "./svg.js";
import { drawColorbar, drawHeat, drawLegend, drawLine, drawPoints } from "./marks.js";

export const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"];

const MARGIN = { left: 64, right: 14, top: 24, bottom: 42 };
const LEGEND_ROW = 15;
const COLORBAR = 46;

function button(text, label, onClick) {
  const b = document.createElement("button");
  b.type = "button";
  b.textContent = text;
  b.setAttribute("aria-label", label);
  b.title = label;
  b.addEventListener("click", onClick);
  return b;
}

export class Plot {
  /**
   * @param {HTMLElement} container where the figure goes
   * @param {{title: string, name?: string, xLabel: string, yLabel: string, x?: {symbol: string, unit: string},
   *   y?: {symbol: string, unit: string}, logX?: boolean, logY?: boolean, logToggle?: boolean,
   *   symlogX?: boolean, symlogToggle?: boolean, onAxis?: () => void, height?: number,
   *   zoom?: boolean, onExport?: (name: string, blob: Blob) => void}} options
   * (symlogX: a signed log x axis where the data give `xLinearWithin`; onAxis: called when
   * a toggle changes an axis, before the figure is drawn again)
   */
  constructor(container, options) {
    this.options = { height: 240, zoom: true, ...options };
    this.name = options.name || options.title.toLowerCase().replace(/[^a-z0-9]+/g, "-").replace(/^-|-$/g, "");
    this.figure = document.createElement("figure");
    this.figure.className = "bo-plot";
    const tools = document.createElement("div");
    tools.className = "bo-plot-tools";
    if (options.logToggle) {
      this.logButton = button(this.options.logY ? "linear y" : "log y", "switch the y axis between log and linear", () => this.setLog(!this.options.logY));
      tools.append(this.logButton);
    }
    if (options.symlogToggle) {
      this.symlogButton = button(this.options.symlogX ? "linear x" : "signed log x", "switch the x axis between signed log and linear", () => this.setSymlog(!this.options.symlogX));
      tools.append(this.symlogButton);
    }
    if (this.options.zoom) tools.append(button("reset", "reset zoom and pan", () => this.reset()));
    tools.append(button("PNG", `save ${options.title} as PNG`, () => this.exportPng()), button("SVG", `save ${options.title} as SVG`, () => this.exportSvg()));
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
    this.listen();
    this.resizer = new ResizeObserver(() => this.draw());
    this.resizer.observe(this.canvas);
  }

  /**
   * @param {{series: Array<{label: string, x: ArrayLike<number>, y: ArrayLike<number>, color?: string,
   *   mode?: "line"|"points", marker?: "circle"|"dash", dash?: number[], width?: number, symbol?: string}>,
   *   hlines?: Array<{y: number, label: string, color?: string}>,
   *   vlines?: Array<{x: number, label?: string, color?: string}>,
   *   spans?: Array<{from: number, to: number, color?: string}>,
   *   heat?: {x: ArrayLike<number>, values: ArrayLike<number>[], colour: (v: number) => string, describe: Function, scale?: {from: number, to: number, label: string}},
   *   cursor?: {x: number}, xRange?: [number, number], yRange?: [number, number], xPad?: number,
   *   xLinearWithin?: number}} data
   * (xPad: xRange padded by this fraction of the frame, in the axis's own scale;
   * xLinearWithin: the signed log axis's linear part, ±c)
   */
  set(data) {
    this.data = data;
    this.reason = null;
    this.figure.dataset.state = "drawn";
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

  setLog(on) {
    this.options.logY = on;
    this.view = null;
    if (this.logButton) this.logButton.textContent = on ? "linear y" : "log y";
    this.draw();
  }

  setSymlog(on) {
    this.options.symlogX = on;
    this.view = null;
    if (this.symlogButton) this.symlogButton.textContent = on ? "linear x" : "signed log x";
    if (this.options.onAxis) this.options.onAxis();
    this.draw();
  }

  /** True when the x axis is drawn signed-log now. */
  get symlog() {
    return Boolean(this.options.symlogX && this.data && this.data.xLinearWithin > 0);
  }

  reset() {
    this.view = null;
    this.draw();
  }

  /** Stops watching the canvas's size. */
  destroy() {
    this.resizer.disconnect();
  }

  /** The scales of the current data and view for a drawing of this size. */
  layout(width, height, measure) {
    const { logX, logY } = this.options;
    const d = this.data;
    const legend = this.legendLayout(measure, width);
    const right = MARGIN.right + (d.heat && d.heat.scale ? COLORBAR : 0);
    const frame = { left: MARGIN.left, right: width - right, top: MARGIN.top + legend.height, bottom: height - MARGIN.bottom };
    const xs = d.series.map((s) => s.x).concat(d.vlines ? [d.vlines.map((v) => v.x)] : []).concat(d.heat ? [d.heat.x] : []);
    const ys = d.series.map((s) => s.y).concat(d.hlines ? [d.hlines.map((h) => h.y)] : []);
    const xScale = (lo, hi, from, to) => (this.symlog ? makeSymlogScale(lo, hi, from, to, d.xLinearWithin) : makeScale(lo, hi, from, to, logX));
    let xr = d.xRange;
    if (xr && d.xPad) {
      const unit = xScale(xr[0], xr[1], 0, 1);
      xr = [unit.invert(-d.xPad), unit.invert(1 + d.xPad)];
    }
    const [x0, x1] = (this.view && this.view.x) || xr || extent(xs, { log: logX, pad: 0 });
    const [y0, y1] = (this.view && this.view.y) || d.yRange || extent(ys, { log: logY });
    const x = xScale(x0, x1, frame.left, frame.right);
    const y = makeScale(y0, y1, frame.bottom, frame.top, logY);
    return { x, y, frame, legend };
  }

  /** The legend's entries laid out in rows above the frame. */
  legendLayout(measure, width) {
    const d = this.data;
    const entries = d.series
      .map((s, i) => ({ label: s.label, color: s.color || COLORS[i % COLORS.length], dash: s.dash, marker: s.mode === "points" ? s.marker || "circle" : null }))
      .concat((d.hlines || []).filter((h) => h.label).map((h) => ({ label: h.label, color: h.color || "#999", dash: [5, 4], marker: null })))
      .filter((e) => e.label);
    const rows = [];
    let row = [];
    let used = MARGIN.left;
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
    return { rows, height: rows.length ? rows.length * LEGEND_ROW + 4 : 0 };
  }

  draw(highlight = null) {
    if (!this.canvas.isConnected) return;
    const dpr = window.devicePixelRatio || 1;
    const width = Math.max(200, this.canvas.clientWidth || 400);
    const height = this.options.height;
    if (this.canvas.width !== Math.round(width * dpr) || this.canvas.height !== Math.round(height * dpr)) {
      this.canvas.width = Math.round(width * dpr);
      this.canvas.height = Math.round(height * dpr);
    }
    const ctx = this.canvas.getContext("2d");
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    this.render(ctx, width, height, highlight);
    this.size = { width, height };
  }

  /** Draws the figure on `ctx` (a canvas context or an SvgContext). */
  render(ctx, width, height, highlight = null) {
    const o = this.options;
    ctx.clearRect(0, 0, width, height);
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, width, height);
    ctx.font = "600 12px system-ui, sans-serif";
    ctx.fillStyle = "#111";
    ctx.textAlign = "left";
    ctx.textBaseline = "top";
    ctx.fillText(o.title, MARGIN.left, 6);
    if (!this.data) {
      const frame = { left: MARGIN.left, right: width - MARGIN.right, top: MARGIN.top, bottom: height - MARGIN.bottom };
      ctx.strokeStyle = "#bbb";
      ctx.lineWidth = 1;
      ctx.strokeRect(frame.left, frame.top, frame.right - frame.left, frame.bottom - frame.top);
      ctx.font = "12px system-ui, sans-serif";
      ctx.fillStyle = "#555";
      ctx.textAlign = "center";
      ctx.textBaseline = "middle";
      ctx.fillText(this.reason || "nothing to show yet", (frame.left + frame.right) / 2, (frame.top + frame.bottom) / 2);
      return;
    }
    ctx.font = "11px system-ui, sans-serif";
    const { x, y, frame, legend } = this.layout(width, height, (t) => ctx.measureText(t).width);
    const { left, right, top, bottom } = frame;
    const d = this.data;

    if (d.heat) drawHeat(ctx, d.heat, x, y, frame);
    for (const span of d.spans || []) {
      ctx.fillStyle = span.color || "rgba(255, 165, 0, 0.18)";
      ctx.fillRect(Math.min(x(span.from), x(span.to)), top, Math.abs(x(span.to) - x(span.from)), bottom - top);
    }
    ctx.font = "11px system-ui, sans-serif";
    ctx.strokeStyle = "#e5e5e5";
    ctx.fillStyle = "#333";
    ctx.lineWidth = 1;
    ctx.setLineDash([]);
    const xTicks = x.ticks(Math.max(3, Math.floor((right - left) / 80))).filter((t) => x(t) >= left - 0.5 && x(t) <= right + 0.5);
    const yTicks = y.ticks(Math.max(4, Math.floor((bottom - top) / 36))).filter((t) => y(t) >= top - 0.5 && y(t) <= bottom + 0.5);
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    x.format(xTicks).forEach((label, i) => {
      const px = x(xTicks[i]);
      ctx.beginPath();
      ctx.moveTo(px, top);
      ctx.lineTo(px, bottom);
      ctx.stroke();
      ctx.fillText(label, px, bottom + 4);
    });
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    y.format(yTicks).forEach((label, i) => {
      const py = y(yTicks[i]);
      ctx.beginPath();
      ctx.moveTo(left, py);
      ctx.lineTo(right, py);
      ctx.stroke();
      ctx.fillText(label, left - 5, py);
    });
    ctx.strokeStyle = "#444";
    ctx.strokeRect(left, top, right - left, bottom - top);
    ctx.fillStyle = "#111";
    ctx.textAlign = "center";
    ctx.textBaseline = "bottom";
    ctx.fillText(this.symlog ? `${o.xLabel}, signed log: linear within ±${formatTick(d.xLinearWithin)}` : o.xLabel, (left + right) / 2, height - 4);
    ctx.save();
    ctx.translate(13, (top + bottom) / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textBaseline = "middle";
    ctx.fillText(o.yLabel, 0, 0);
    ctx.restore();

    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, right - left, bottom - top);
    ctx.clip();
    for (const h of d.hlines || []) {
      ctx.strokeStyle = h.color || "#999";
      ctx.setLineDash([5, 4]);
      ctx.beginPath();
      ctx.moveTo(left, y(h.y));
      ctx.lineTo(right, y(h.y));
      ctx.stroke();
    }
    for (const v of d.vlines || []) {
      ctx.strokeStyle = v.color || "#999";
      ctx.setLineDash([3, 3]);
      ctx.beginPath();
      ctx.moveTo(x(v.x), top);
      ctx.lineTo(x(v.x), bottom);
      ctx.stroke();
    }
    ctx.setLineDash([]);
    d.series.forEach((s, i) => {
      const color = s.color || COLORS[i % COLORS.length];
      ctx.strokeStyle = color;
      ctx.fillStyle = color;
      ctx.lineWidth = s.width || 1.5;
      ctx.setLineDash(s.dash || []);
      if (s.mode === "points") drawPoints(ctx, s, x, y, s.marker || "circle");
      else drawLine(ctx, s, x, y, o.logY);
    });
    ctx.setLineDash([]);
    if (d.cursor) {
      ctx.strokeStyle = "#000";
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(x(d.cursor.x), top);
      ctx.lineTo(x(d.cursor.x), bottom);
      ctx.stroke();
    }
    if (highlight) {
      ctx.fillStyle = "#000";
      ctx.beginPath();
      ctx.arc(x(highlight.x), y(highlight.y), 3.5, 0, 2 * Math.PI);
      ctx.fill();
    }
    ctx.restore();
    if (d.heat && d.heat.scale) drawColorbar(ctx, d.heat, frame);
    drawLegend(ctx, legend, MARGIN.top, LEGEND_ROW);
  }

  /** The figure as an SVG document (the same drawing as the canvas). */
  toSvg() {
    const width = (this.size && this.size.width) || 600;
    const svg = new SvgContext(width, this.options.height);
    this.render(svg, width, this.options.height);
    return svg.toString();
  }

  exportPng() {
    this.draw();
    this.canvas.toBlob((blob) => blob && this.options.onExport && this.options.onExport(`${this.name}.png`, blob), "image/png");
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

  listen() {
    const c = this.canvas;
    c.addEventListener("pointerdown", (e) => {
      this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, startX: e.clientX, startY: e.clientY });
      if (c.setPointerCapture) c.setPointerCapture(e.pointerId);
    });
    c.addEventListener("pointermove", (e) => {
      const p = this.pointers.get(e.pointerId);
      if (!p) return this.hover(e);
      if (this.pointers.size === 2) {
        const [a, b] = [...this.pointers.values()];
        const before = Math.hypot(a.x - b.x, a.y - b.y);
        p.x = e.clientX;
        p.y = e.clientY;
        const after = Math.hypot(a.x - b.x, a.y - b.y);
        const rect = c.getBoundingClientRect();
        if (before > 0 && after > 0) this.zoom(before / after, (a.x + b.x) / 2 - rect.left, (a.y + b.y) / 2 - rect.top);
        return;
      }
      const dx = e.clientX - p.x;
      const dy = e.clientY - p.y;
      p.x = e.clientX;
      p.y = e.clientY;
      if (Math.hypot(e.clientX - p.startX, e.clientY - p.startY) > 3) this.pan(dx, dy);
    });
    const up = (e) => {
      const p = this.pointers.get(e.pointerId);
      this.pointers.delete(e.pointerId);
      if (p && Math.hypot(e.clientX - p.startX, e.clientY - p.startY) <= 3 && this.onClick && this.data) this.onClick(this.at(e));
    };
    c.addEventListener("pointerup", up);
    c.addEventListener("pointercancel", (e) => this.pointers.delete(e.pointerId));
    c.addEventListener("pointerleave", () => {
      this.readout.textContent = " ";
      if (this.data) this.draw();
    });
    c.addEventListener("dblclick", () => this.reset());
    c.addEventListener("wheel", (e) => {
      if (document.activeElement !== c && c.getRootNode().activeElement !== c) return;
      e.preventDefault();
      const rect = c.getBoundingClientRect();
      this.zoom(e.deltaY > 0 ? 1.25 : 0.8, e.clientX - rect.left, e.clientY - rect.top);
    }, { passive: false });
    c.addEventListener("keydown", (e) => {
      if (this.onKey && this.onKey(e)) return e.preventDefault();
      const { frame } = this.data ? this.scales() : {};
      if (!frame) return;
      const cx = (frame.left + frame.right) / 2;
      const cy = (frame.top + frame.bottom) / 2;
      const actions = {
        "+": () => this.zoom(0.8, cx, cy), "=": () => this.zoom(0.8, cx, cy), "-": () => this.zoom(1.25, cx, cy),
        ArrowLeft: () => this.pan(40, 0), ArrowRight: () => this.pan(-40, 0), ArrowUp: () => this.pan(0, 40), ArrowDown: () => this.pan(0, -40),
        0: () => this.reset(), Escape: () => this.reset(),
      };
      if (actions[e.key] && this.options.zoom) {
        e.preventDefault();
        actions[e.key]();
      }
    });
  }

  /** The readout: the nearest data point to the pointer (or the heat cell under it), with units. */
  hover(event) {
    if (!this.data) return;
    const rect = this.canvas.getBoundingClientRect();
    const mx = event.clientX - rect.left;
    const my = event.clientY - rect.top;
    const { x, y } = this.scales();
    if (this.data.heat) {
      const h = this.data.heat;
      const row = Math.round(y.invert(my));
      const xv = x.invert(mx);
      const i = nearIndices(h.x, xv).reduce((b, k) => (Math.abs(h.x[k] - xv) < Math.abs(h.x[b] - xv) ? k : b), 0);
      if (row >= 1 && row <= h.values.length) this.readout.textContent = h.describe(h.x[i], row, h.values[row - 1][i]);
      return;
    }
    let best = null;
    for (const s of this.data.series) {
      const n = s.x.length;
      if (n === 0) continue;
      const indices = s.mode === "points" ? Array.from({ length: n }, (_, i) => i) : nearIndices(s.x, x.invert(mx));
      for (const i of indices) {
        const px = x(s.x[i]);
        const py = y(s.y[i]);
        if (!Number.isFinite(px) || !Number.isFinite(py)) continue;
        const d = (px - mx) ** 2 + (py - my) ** 2;
        if (!best || d < best.d) best = { d, s, i };
      }
    }
    if (!best) return;
    this.readout.textContent = this.readoutOf(best.s, best.s.x[best.i], best.s.y[best.i]);
    this.draw({ x: best.s.x[best.i], y: best.s.y[best.i] });
  }

  /** "label: t = 1.79 s, ‖e‖² = 100.5 J". */
  readoutOf(series, xv, yv) {
    const o = this.options;
    const quantity = (axis, symbol, value) => `${symbol || (axis && axis.symbol) || "value"} = ${formatValue(value)}${axis && axis.unit ? ` ${axis.unit}` : ""}`;
    return `${series.label ? `${series.label}: ` : ""}${quantity(o.x, null, xv)}, ${quantity(o.y, series.symbol, yv)}`;
  }
}

/** Indices around the first x >= target in an ascending array. */
function nearIndices(xs, target) {
  let lo = 0;
  let hi = xs.length - 1;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (xs[mid] < target) lo = mid + 1;
    else hi = mid;
  }
  const out = [];
  for (let i = Math.max(0, lo - 2); i <= Math.min(xs.length - 1, lo + 2); i++) out.push(i);
  return out;
}
