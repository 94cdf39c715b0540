// A small canvas plotter: axes with ticks and units, linear or log scales,
// lines, points and reference lines, a legend, a hover readout, HiDPI and
// resizing handled here once. Data go in as plain or typed arrays.

import { extent, formatTick, formatValue, makeScale } from "./scale.js";

export const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"];

const MARGIN = { left: 64, right: 14, top: 26, bottom: 42 };

export class Plot {
  /**
   * @param {HTMLElement} container where the figure goes
   * @param {{title: string, xLabel: string, yLabel: string, logX?: boolean, logY?: boolean, height?: number}} options
   */
  constructor(container, options) {
    this.options = { height: 240, ...options };
    this.figure = document.createElement("figure");
    this.figure.className = "bo-plot";
    this.canvas = document.createElement("canvas");
    this.canvas.setAttribute("role", "img");
    this.canvas.setAttribute("aria-label", options.title);
    this.canvas.style.height = `${this.options.height}px`;
    this.readout = document.createElement("figcaption");
    this.readout.className = "bo-readout";
    this.readout.textContent = " ";
    this.figure.append(this.canvas, this.readout);
    container.append(this.figure);
    this.data = null;
    this.drawn = false;
    this.canvas.addEventListener("mousemove", (e) => this.hover(e));
    this.canvas.addEventListener("mouseleave", () => {
      this.readout.textContent = " ";
      this.draw();
    });
    this.resizer = new ResizeObserver(() => this.draw());
    this.resizer.observe(this.canvas);
  }

  /**
   * @param {{series: Array<{label: string, x: ArrayLike<number>, y: ArrayLike<number>, color?: string,
   *   mode?: "line"|"points", dash?: number[], width?: number}>,
   *   hlines?: Array<{y: number, label: string, color?: string}>,
   *   vlines?: Array<{x: number, label?: string, color?: string}>,
   *   spans?: Array<{from: number, to: number, color?: string}>,
   *   xRange?: [number, number], yRange?: [number, number]}} data
   */
  set(data) {
    this.data = data;
    this.draw();
  }

  /** Stops watching the canvas's size. */
  destroy() {
    this.resizer.disconnect();
  }

  layout() {
    const dpr = window.devicePixelRatio || 1;
    const width = Math.max(200, this.canvas.clientWidth || 400);
    const height = this.options.height;
    if (this.canvas.width !== Math.round(width * dpr) || this.canvas.height !== Math.round(height * dpr)) {
      this.canvas.width = Math.round(width * dpr);
      this.canvas.height = Math.round(height * dpr);
    }
    const ctx = this.canvas.getContext("2d");
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const { logX, logY } = this.options;
    const d = this.data;
    const xs = d.series.map((s) => s.x).concat(d.vlines ? [d.vlines.map((v) => v.x)] : []).concat(d.heat ? [d.heat.x] : []);
    const ys = d.series.map((s) => s.y).concat(d.hlines ? [d.hlines.map((h) => h.y)] : []);
    const [x0, x1] = d.xRange || extent(xs, { log: logX, pad: 0 });
    const [y0, y1] = d.yRange || extent(ys, { log: logY });
    const x = makeScale(x0, x1, MARGIN.left, width - MARGIN.right, logX);
    const y = makeScale(y0, y1, height - MARGIN.bottom, MARGIN.top, logY);
    return { ctx, width, height, x, y };
  }

  draw(highlight = null) {
    if (!this.data || !this.canvas.isConnected) return;
    const { ctx, width, height, x, y } = this.layout();
    const o = this.options;
    ctx.clearRect(0, 0, width, height);
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, width, height);
    const left = MARGIN.left;
    const right = width - MARGIN.right;
    const top = MARGIN.top;
    const bottom = height - MARGIN.bottom;

    // heat map cells, spans (patches) and grid
    if (this.data.heat) drawHeat(ctx, this.data.heat, x, y);
    for (const span of this.data.spans || []) {
      ctx.fillStyle = span.color || "rgba(255, 165, 0, 0.18)";
      ctx.fillRect(Math.min(x(span.from), x(span.to)), top, Math.abs(x(span.to) - x(span.from)), bottom - top);
    }
    ctx.font = "11px system-ui, sans-serif";
    ctx.strokeStyle = "#e5e5e5";
    ctx.fillStyle = "#333";
    ctx.lineWidth = 1;
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    for (const t of x.ticks(Math.max(2, Math.floor((right - left) / 80)))) {
      const px = x(t);
      if (px < left - 0.5 || px > right + 0.5) continue;
      ctx.beginPath();
      ctx.moveTo(px, top);
      ctx.lineTo(px, bottom);
      ctx.stroke();
      ctx.fillText(formatTick(t), px, bottom + 4);
    }
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    for (const t of y.ticks(Math.max(2, Math.floor((bottom - top) / 40)))) {
      const py = y(t);
      if (py < top - 0.5 || py > bottom + 0.5) continue;
      ctx.beginPath();
      ctx.moveTo(left, py);
      ctx.lineTo(right, py);
      ctx.stroke();
      ctx.fillText(formatTick(t), left - 5, py);
    }
    ctx.strokeStyle = "#444";
    ctx.strokeRect(left, top, right - left, bottom - top);

    // labels
    ctx.fillStyle = "#111";
    ctx.textAlign = "center";
    ctx.textBaseline = "bottom";
    ctx.fillText(o.xLabel, (left + right) / 2, height - 4);
    ctx.save();
    ctx.translate(13, (top + bottom) / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textBaseline = "middle";
    ctx.fillText(o.yLabel, 0, 0);
    ctx.restore();
    ctx.font = "600 12px system-ui, sans-serif";
    ctx.textAlign = "left";
    ctx.textBaseline = "top";
    ctx.fillText(o.title, left, 6);

    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, right - left, bottom - top);
    ctx.clip();
    for (const h of this.data.hlines || []) {
      ctx.strokeStyle = h.color || "#999";
      ctx.setLineDash([5, 4]);
      ctx.beginPath();
      ctx.moveTo(left, y(h.y));
      ctx.lineTo(right, y(h.y));
      ctx.stroke();
    }
    for (const v of this.data.vlines || []) {
      ctx.strokeStyle = v.color || "#999";
      ctx.setLineDash([3, 3]);
      ctx.beginPath();
      ctx.moveTo(x(v.x), top);
      ctx.lineTo(x(v.x), bottom);
      ctx.stroke();
    }
    ctx.setLineDash([]);
    this.data.series.forEach((s, i) => {
      const color = s.color || COLORS[i % COLORS.length];
      ctx.strokeStyle = color;
      ctx.fillStyle = color;
      ctx.lineWidth = s.width || 1.5;
      ctx.setLineDash(s.dash || []);
      if (s.mode === "points") drawPoints(ctx, s, x, y, s.marker || "circle");
      else drawLine(ctx, s, x, y, o.logY);
    });
    ctx.setLineDash([]);
    if (highlight) {
      ctx.fillStyle = "#000";
      ctx.beginPath();
      ctx.arc(x(highlight.x), y(highlight.y), 3.5, 0, 2 * Math.PI);
      ctx.fill();
    }
    ctx.restore();
    this.drawLegend(ctx, left, right, top, bottom);
    this.drawn = true;
  }

  drawLegend(ctx, left, right, top, bottom) {
    const entries = this.data.series
      .map((s, i) => ({ label: s.label, color: s.color || COLORS[i % COLORS.length], dash: s.dash, points: s.mode === "points" }))
      .concat((this.data.hlines || []).filter((h) => h.label).map((h) => ({ label: h.label, color: h.color || "#999", dash: [5, 4] })))
      .filter((e) => e.label);
    if (entries.length === 0) return;
    ctx.font = "11px system-ui, sans-serif";
    const w = Math.max(...entries.map((e) => ctx.measureText(e.label).width)) + 34;
    const place = this.options.legend || "top-right";
    const x0 = place.endsWith("left") ? left + 6 : right - w - 6;
    let y0 = place.startsWith("bottom") ? bottom - entries.length * 15 - 6 : top + 6;
    ctx.fillStyle = "rgba(255,255,255,0.85)";
    ctx.fillRect(x0, y0 - 2, w, entries.length * 15 + 4);
    for (const e of entries) {
      ctx.strokeStyle = e.color;
      ctx.fillStyle = e.color;
      ctx.setLineDash(e.dash || []);
      ctx.lineWidth = 1.5;
      if (e.points) {
        ctx.beginPath();
        ctx.arc(x0 + 14, y0 + 6, 3, 0, 2 * Math.PI);
        ctx.fill();
      } else {
        ctx.beginPath();
        ctx.moveTo(x0 + 4, y0 + 6);
        ctx.lineTo(x0 + 24, y0 + 6);
        ctx.stroke();
      }
      ctx.setLineDash([]);
      ctx.fillStyle = "#111";
      ctx.textAlign = "left";
      ctx.textBaseline = "middle";
      ctx.fillText(e.label, x0 + 30, y0 + 6);
      y0 += 15;
    }
  }

  /** Data coordinates of a mouse event. */
  at(event) {
    const rect = this.canvas.getBoundingClientRect();
    const { x, y } = this.layout();
    return { x: x.invert(event.clientX - rect.left), y: y.invert(event.clientY - rect.top) };
  }

  /** The readout: the nearest data point to the mouse (or the heat cell under it). */
  hover(event) {
    if (!this.data) return;
    const rect = this.canvas.getBoundingClientRect();
    const mx = event.clientX - rect.left;
    const my = event.clientY - rect.top;
    const { x, y } = this.layout();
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
      // candidates: near the mouse in x (sorted series) or all points
      const indices = s.mode === "points" ? range(n) : nearIndices(s.x, x.invert(mx));
      for (const i of indices) {
        const px = x(s.x[i]);
        const py = y(s.y[i]);
        if (!Number.isFinite(px) || !Number.isFinite(py)) continue;
        const d = (px - mx) ** 2 + (py - my) ** 2;
        if (!best || d < best.d) best = { d, s, i };
      }
    }
    if (!best) return;
    const { s, i } = best;
    this.readout.textContent = `${s.label || "value"}: ${this.options.xLabel.split(" ")[0]} = ${formatValue(s.x[i])}, ${this.options.yLabel.split(" ")[0]} = ${formatValue(s.y[i])}`;
    this.draw({ x: s.x[i], y: s.y[i] });
  }
}

/** Viridis-like colour for t in [0, 1]. */
export function heatColour(t) {
  const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const u = Math.min(1, Math.max(0, t)) * (stops.length - 1);
  const k = Math.min(stops.length - 2, Math.floor(u));
  const f = u - k;
  const c = stops[k].map((a, i) => Math.round(a + f * (stops[k + 1][i] - a)));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

/** Rows j = 1..n of cells centred on h.x, coloured by h.colour(value). */
function drawHeat(ctx, h, x, y) {
  const n = h.x.length;
  for (let j = 0; j < h.values.length; j++) {
    const top = y(j + 1.5);
    const bottom = y(j + 0.5);
    for (let i = 0; i < n; i++) {
      const left = x(i === 0 ? h.x[0] : 0.5 * (h.x[i - 1] + h.x[i]));
      const right = x(i === n - 1 ? h.x[n - 1] : 0.5 * (h.x[i] + h.x[i + 1]));
      ctx.fillStyle = h.colour(h.values[j][i]);
      ctx.fillRect(left, Math.min(top, bottom), right - left + 0.5, Math.abs(bottom - top) + 0.5);
    }
  }
}

function range(n) {
  return Array.from({ length: n }, (_, i) => i);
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

/** A polyline, min/max-decimated to the pixel columns for long series. */
function drawLine(ctx, s, x, y, logY) {
  const n = Math.min(s.x.length, s.y.length);
  ctx.beginPath();
  let started = false;
  let column = null;
  let lo = 0;
  let hi = 0;
  const flush = () => {
    if (column === null) return;
    if (!started) {
      ctx.moveTo(column, lo);
      started = true;
    } else ctx.lineTo(column, lo);
    if (hi !== lo) ctx.lineTo(column, hi);
  };
  for (let i = 0; i < n; i++) {
    const v = s.y[i];
    if (!Number.isFinite(v) || (logY && !(v > 0))) {
      flush();
      column = null;
      if (started) ctx.stroke();
      ctx.beginPath();
      started = false;
      continue;
    }
    const px = Math.round(x(s.x[i]));
    const py = y(v);
    if (px !== column) {
      flush();
      column = px;
      lo = py;
      hi = py;
    } else {
      lo = Math.min(lo, py);
      hi = Math.max(hi, py);
    }
  }
  flush();
  if (started) ctx.stroke();
}

function drawPoints(ctx, s, x, y, marker) {
  const n = Math.min(s.x.length, s.y.length);
  for (let i = 0; i < n; i++) {
    const px = x(s.x[i]);
    const py = y(s.y[i]);
    if (!Number.isFinite(px) || !Number.isFinite(py)) continue;
    ctx.beginPath();
    if (marker === "cross") {
      ctx.moveTo(px - 4, py);
      ctx.lineTo(px + 4, py);
      ctx.stroke();
    } else {
      ctx.arc(px, py, 3, 0, 2 * Math.PI);
      ctx.fill();
    }
  }
}
