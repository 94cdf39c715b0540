// The marks a Plot draws on a 2-D context (a canvas, or the SVG recorder):
// lines decimated to pixel columns, markers, a heat map with its colour bar,
// the legend. Pure drawing: no state, no events, no scales of its own.

import { formatTicks } from "./scale.js";
import { COLORS, paint } from "./theme.js";

export { COLORS };

/**
 * A figure's ground: the canvas cleared to the theme's background, the
 * title's font and colour set, text anchored at its top left.
 */
export function beginFigure(ctx, width, height, theme) {
  ctx.clearRect(0, 0, width, height);
  ctx.fillStyle = theme.bg;
  ctx.fillRect(0, 0, width, height);
  ctx.font = "600 12px system-ui, sans-serif";
  ctx.fillStyle = theme.fg;
  ctx.textAlign = "left";
  ctx.textBaseline = "top";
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
export function drawHeat(ctx, h, x, y, frame) {
  const n = h.x.length;
  for (let j = 0; j < h.values.length; j++) {
    const top = Math.max(frame.top, Math.min(y(j + 1.5), y(j + 0.5)));
    const bottom = Math.min(frame.bottom, Math.max(y(j + 1.5), y(j + 0.5)));
    if (bottom <= top) continue;
    for (let i = 0; i < n; i++) {
      const left = Math.max(frame.left, x(i === 0 ? h.x[0] : 0.5 * (h.x[i - 1] + h.x[i])));
      const right = Math.min(frame.right, x(i === n - 1 ? h.x[n - 1] : 0.5 * (h.x[i] + h.x[i + 1])));
      if (right <= left) continue;
      ctx.fillStyle = h.colour(h.values[j][i]);
      ctx.fillRect(left, top, right - left + 0.5, bottom - top + 0.5);
    }
  }
}

/** The heat map's colour bar right of the frame, with its log ticks. */
export function drawColorbar(ctx, h, frame, theme) {
  const { from, to, label } = h.scale;
  const x0 = frame.right + 10;
  const w = 10;
  const steps = 40;
  for (let k = 0; k < steps; k++) {
    const v = 10 ** (Math.log10(from) + ((Math.log10(to) - Math.log10(from)) * (k + 0.5)) / steps);
    ctx.fillStyle = h.colour(v);
    const y0 = frame.bottom - ((k + 1) * (frame.bottom - frame.top)) / steps;
    ctx.fillRect(x0, y0, w, (frame.bottom - frame.top) / steps + 0.5);
  }
  ctx.strokeStyle = theme.frame;
  ctx.strokeRect(x0, frame.top, w, frame.bottom - frame.top);
  ctx.font = "10px system-ui, sans-serif";
  ctx.fillStyle = theme.fg;
  ctx.textAlign = "left";
  ctx.textBaseline = "middle";
  const decades = [];
  for (let e = Math.ceil(Math.log10(from)); e <= Math.floor(Math.log10(to)); e++) decades.push(10 ** e);
  formatTicks(decades, true).forEach((text, i) => {
    const t = (Math.log10(decades[i]) - Math.log10(from)) / (Math.log10(to) - Math.log10(from));
    ctx.fillText(text, x0 + w + 3, frame.bottom - t * (frame.bottom - frame.top));
  });
  // the label along the bar, right of its ticks (clear of every tick's text)
  ctx.save();
  ctx.translate(x0 + w + 38, (frame.top + frame.bottom) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textAlign = "center";
  ctx.textBaseline = "middle";
  ctx.fillText(label, 0, 0);
  ctx.restore();
}

/** The legend rows in their band above the frame, from y = top. */
export function drawLegend(ctx, legend, top, rowHeight, theme) {
  ctx.font = "11px system-ui, sans-serif";
  legend.rows.forEach((row, r) => {
    const y = top + r * rowHeight + 6;
    for (const e of row) {
      ctx.strokeStyle = paint(theme, e.color);
      ctx.fillStyle = paint(theme, e.color);
      ctx.lineWidth = 1.5;
      ctx.setLineDash(e.dash || []);
      if (e.marker) drawMarker(ctx, e.marker, e.at + 14, y);
      else {
        ctx.beginPath();
        ctx.moveTo(e.at + 4, y);
        ctx.lineTo(e.at + 24, y);
        ctx.stroke();
      }
      ctx.setLineDash([]);
      ctx.fillStyle = theme.fg;
      ctx.textAlign = "left";
      ctx.textBaseline = "middle";
      ctx.fillText(e.label, e.at + 30, y);
    }
  });
}

/** A polyline, min/max-decimated to the pixel columns for long series. */
export function drawLine(ctx, s, x, y, logY) {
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

/**
 * One marker's outline added to the current path: a circle (filled), a
 * short horizontal dash, or the pole-zero map's signs: a cross (a pole)
 * and a ring (a zero).
 */
export function markerPath(ctx, marker, px, py) {
  if (marker === "dash") {
    ctx.moveTo(px - 5, py);
    ctx.lineTo(px + 5, py);
  } else if (marker === "cross") {
    ctx.moveTo(px - 4, py - 4);
    ctx.lineTo(px + 4, py + 4);
    ctx.moveTo(px - 4, py + 4);
    ctx.lineTo(px + 4, py - 4);
  } else {
    const r = marker === "ring" ? 3.5 : 3;
    ctx.moveTo(px + r, py);
    ctx.arc(px, py, r, 0, 2 * Math.PI);
  }
}

/** Fills a circle marker's path, strokes the others'. */
function paintMarkers(ctx, marker) {
  if (marker === "circle" || !marker) ctx.fill();
  else ctx.stroke();
}

/** One marker, drawn on its own (the legend's). */
export function drawMarker(ctx, marker, px, py) {
  ctx.beginPath();
  markerPath(ctx, marker, px, py);
  paintMarkers(ctx, marker);
}

/**
 * Every point's marker in one path, filled or stroked once (thousands of
 * eigenvalues draw in a few milliseconds); points within 1.5 px of one
 * drawn already are not drawn again.
 */
export function drawPoints(ctx, s, x, y, marker) {
  const n = Math.min(s.x.length, s.y.length);
  const seen = new Set();
  ctx.beginPath();
  for (let i = 0; i < n; i++) {
    const px = x(s.x[i]);
    const py = y(s.y[i]);
    if (!Number.isFinite(px) || !Number.isFinite(py)) continue;
    // one marker per cell of 1.5 px: the same picture, thousands fewer arcs
    const key = Math.round(px / 1.5) * 65536 + Math.round(py / 1.5);
    if (seen.has(key)) continue;
    seen.add(key);
    markerPath(ctx, marker, px, py);
  }
  paintMarkers(ctx, marker);
}
