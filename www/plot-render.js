// What a Plot draws, on a canvas or on the SVG recorder: the title, the
// frame with its ticks and grid, the axis labels, reference lines and
// spans, the series (marks.js), the heat map and its colour bar, the
// legend, the hover highlight; or the empty frame with its reason.

import { COLORS, beginFigure, drawColorbar, drawHeat, drawLegend, drawLine, drawPoints } from "./marks.js";
import { formatTick } from "./scale.js";
import { THEMES, paint } from "./theme.js";

/** The frame's margins around the plot area, and a legend row's height. */
export const MARGIN = { left: 64, right: 14, top: 24, bottom: 42 };
export const LEGEND_ROW = 15;
/** A wrapped title's further lines, each this much lower. */
export const TITLE_LINE = 15;

/**
 * Draws `plot`'s figure on `ctx` (a canvas context or an SvgContext) in
 * `theme` (theme.js; the light one by default, as exports are).
 */
export function render(plot, ctx, width, height, highlight = null, theme = THEMES.light) {
  const o = plot.options;
  const c = (color) => paint(theme, color);
  beginFigure(ctx, width, height, theme);
  const title = plot.titleLayout((t) => ctx.measureText(t).width, width);
  plot.titleLines = title.lines.length;
  title.lines.forEach((line, i) => ctx.fillText(line, title.left, 6 + i * TITLE_LINE));
  if (!plot.data) {
    const frame = { left: MARGIN.left, right: width - MARGIN.right, top: MARGIN.top + (title.lines.length - 1) * TITLE_LINE, bottom: height - MARGIN.bottom };
    ctx.strokeStyle = theme.ref;
    ctx.lineWidth = 1;
    ctx.strokeRect(frame.left, frame.top, frame.right - frame.left, frame.bottom - frame.top);
    ctx.font = "12px system-ui, sans-serif";
    ctx.fillStyle = theme.muted;
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.fillText(plot.reason || "nothing to show yet", (frame.left + frame.right) / 2, (frame.top + frame.bottom) / 2);
    return;
  }
  ctx.font = "11px system-ui, sans-serif";
  const { x, y, frame, legend } = plot.layout(width, height, (t) => ctx.measureText(t).width);
  const { left, right, top, bottom } = frame;
  const d = plot.data;

  if (d.heat) drawHeat(ctx, d.heat, x, y, frame);
  for (const span of d.spans || []) {
    ctx.fillStyle = c(span.color || "fill:span");
    ctx.fillRect(Math.min(x(span.from), x(span.to)), top, Math.abs(x(span.to) - x(span.from)), bottom - top);
  }
  ctx.font = "11px system-ui, sans-serif";
  ctx.strokeStyle = theme.grid;
  ctx.fillStyle = theme.fg;
  ctx.lineWidth = 1;
  ctx.setLineDash([]);
  const inside = (s, lo, hi) => (t) => s(t) >= Math.min(lo, hi) - 0.5 && s(t) <= Math.max(lo, hi) + 0.5;
  let xTicks = x.ticks(Math.max(3, Math.floor((right - left) / 80))).filter(inside(x, left, right));
  let yTicks = y.ticks(Math.max(4, Math.floor((bottom - top) / 36))).filter(inside(y, bottom, top));
  // a mode-number axis: integers only
  if (d.xIntegers) xTicks = integerTicks(x, xTicks, Math.floor((right - left) / 40)).filter(inside(x, left, right));
  if (d.yIntegers) yTicks = integerTicks(y, yTicks, Math.floor((bottom - top) / 18)).filter(inside(y, bottom, top));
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
  ctx.strokeStyle = theme.frame;
  ctx.strokeRect(left, top, right - left, bottom - top);
  ctx.fillStyle = theme.fg;
  ctx.textAlign = "center";
  ctx.textBaseline = "bottom";
  ctx.fillText(plot.scale("x") === "symlog" ? `${o.xLabel}: signed log axis (log |x| on each side of 0, linear within ±${formatTick(d.constant.x)})` : o.xLabel, (left + right) / 2, height - 4);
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
    ctx.strokeStyle = c(h.color || "ref");
    ctx.setLineDash([5, 4]);
    ctx.beginPath();
    ctx.moveTo(left, y(h.y));
    ctx.lineTo(right, y(h.y));
    ctx.stroke();
  }
  for (const v of d.vlines || []) {
    ctx.strokeStyle = c(v.color || "ref");
    ctx.setLineDash([3, 3]);
    ctx.beginPath();
    ctx.moveTo(x(v.x), top);
    ctx.lineTo(x(v.x), bottom);
    ctx.stroke();
  }
  ctx.setLineDash([]);
  d.series.forEach((s, i) => {
    const color = c(s.color || COLORS[i % COLORS.length]);
    ctx.strokeStyle = color;
    ctx.fillStyle = color;
    ctx.lineWidth = s.width || 1.5;
    ctx.setLineDash(s.dash || []);
    if (s.mode === "points") drawPoints(ctx, s, x, y, s.marker || "circle");
    else drawLine(ctx, s, x, y, plot.scale("y") === "log");
    if (s.tags) {
      ctx.font = "600 10px system-ui, sans-serif";
      ctx.textAlign = "left";
      ctx.textBaseline = "bottom";
      // in the order given (the caller's most important first), each tag
      // only where it does not overlap one already drawn
      const placed = [];
      s.tags.forEach((tag, k) => {
        if (!tag) return;
        const [left, baseline] = [x(s.x[k]) + 5, y(s.y[k]) - 3];
        const box = [left, baseline - 11, left + ctx.measureText(tag).width, baseline];
        if (placed.some((b) => box[0] < b[2] && b[0] < box[2] && box[1] < b[3] && b[1] < box[3])) return;
        placed.push(box);
        ctx.fillText(tag, left, baseline);
      });
    }
  });
  ctx.setLineDash([]);
  if (d.cursor) {
    ctx.strokeStyle = theme.cursor;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x(d.cursor.x), top);
    ctx.lineTo(x(d.cursor.x), bottom);
    ctx.stroke();
  }
  if (highlight) {
    ctx.fillStyle = theme.cursor;
    ctx.beginPath();
    ctx.arc(x(highlight.x), y(highlight.y), 3.5, 0, 2 * Math.PI);
    ctx.fill();
  }
  ctx.restore();
  if (d.heat && d.heat.scale) drawColorbar(ctx, d.heat, frame, theme);
  drawLegend(ctx, legend, legend.top, LEGEND_ROW, theme);
}

/** The integer ticks of an axis: every integer where `room` of them fit, else the integer ones of `ticks`. */
export function integerTicks(scale, ticks, room) {
  const lo = Math.ceil(Math.min(scale.lo, scale.hi));
  const hi = Math.floor(Math.max(scale.lo, scale.hi));
  if (hi - lo + 1 <= Math.max(2, room)) return Array.from({ length: Math.max(0, hi - lo + 1) }, (_, k) => lo + k);
  return ticks.filter((t) => Number.isInteger(t));
}
