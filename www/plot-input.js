// The pointer and the keys of a Plot's canvas: drag to pan, pinch, wheel
// (once focused) and + - to zoom, arrows to pan, double-click or 0 to
// reset, a click for the figure's own action, and the hover readout of the
// nearest point (or the heat cell under the pointer) with units.

/**
 * The pointer, the wheel and the keys of `plot`'s canvas: pan, zoom, hover,
 * click. On a touch screen one finger scrolls the page over a plot until
 * the plot is tapped (focused: its touch-action becomes none, widget.css);
 * two fingers pinch-zoom it at any time.
 */
export function listen(plot) {
  const c = plot.canvas;
  const focused = () => document.activeElement === c || c.getRootNode().activeElement === c;
  const engaged = (e) => e.pointerType !== "touch" || focused() || plot.pointers.size === 2;
  c.addEventListener("pointerdown", (e) => {
    plot.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, startX: e.clientX, startY: e.clientY });
    if (c.setPointerCapture) c.setPointerCapture(e.pointerId);
  });
  c.addEventListener("pointermove", (e) => {
    const p = plot.pointers.get(e.pointerId);
    if (!p) return hover(plot, e);
    if (plot.pointers.size === 2) {
      const [a, b] = [...plot.pointers.values()];
      const before = Math.hypot(a.x - b.x, a.y - b.y);
      p.x = e.clientX;
      p.y = e.clientY;
      const after = Math.hypot(a.x - b.x, a.y - b.y);
      const rect = c.getBoundingClientRect();
      if (before > 0 && after > 0) plot.zoom(before / after, (a.x + b.x) / 2 - rect.left, (a.y + b.y) / 2 - rect.top);
      return;
    }
    const dx = e.clientX - p.x;
    const dy = e.clientY - p.y;
    p.x = e.clientX;
    p.y = e.clientY;
    if (Math.hypot(e.clientX - p.startX, e.clientY - p.startY) > 3 && engaged(e)) plot.pan(dx, dy);
  });
  const up = (e) => {
    const p = plot.pointers.get(e.pointerId);
    plot.pointers.delete(e.pointerId);
    if (p && Math.hypot(e.clientX - p.startX, e.clientY - p.startY) <= 3 && plot.onClick && plot.data) plot.onClick(plot.at(e));
  };
  c.addEventListener("pointerup", up);
  c.addEventListener("pointercancel", (e) => plot.pointers.delete(e.pointerId));
  c.addEventListener("pointerleave", () => {
    plot.readout.textContent = " ";
    if (plot.data) plot.draw();
  });
  c.addEventListener("dblclick", () => plot.reset());
  c.addEventListener("wheel", (e) => {
    if (!focused()) return;
    e.preventDefault();
    const rect = c.getBoundingClientRect();
    plot.zoom(e.deltaY > 0 ? 1.25 : 0.8, e.clientX - rect.left, e.clientY - rect.top);
  }, { passive: false });
  c.addEventListener("keydown", (e) => {
    if (plot.onKey && plot.onKey(e)) return e.preventDefault();
    const { frame } = plot.data ? plot.scales() : {};
    if (!frame) return;
    const cx = (frame.left + frame.right) / 2;
    const cy = (frame.top + frame.bottom) / 2;
    const actions = {
      "+": () => plot.zoom(0.8, cx, cy), "=": () => plot.zoom(0.8, cx, cy), "-": () => plot.zoom(1.25, cx, cy),
      ArrowLeft: () => plot.pan(40, 0), ArrowRight: () => plot.pan(-40, 0), ArrowUp: () => plot.pan(0, 40), ArrowDown: () => plot.pan(0, -40),
      0: () => plot.reset(), Escape: () => plot.reset(),
    };
    if (actions[e.key] && plot.options.zoom) {
      e.preventDefault();
      actions[e.key]();
    }
  });
}

/** The readout of `plot`: the nearest data point to the pointer (or the heat cell under it), with units. */
export function hover(plot, event) {
  if (!plot.data) return;
  const rect = plot.canvas.getBoundingClientRect();
  const mx = event.clientX - rect.left;
  const my = event.clientY - rect.top;
  const { x, y } = plot.scales();
  if (plot.data.heat) {
    const h = plot.data.heat;
    const row = Math.round(y.invert(my));
    const xv = x.invert(mx);
    const i = nearIndices(h.x, xv).reduce((b, k) => (Math.abs(h.x[k] - xv) < Math.abs(h.x[b] - xv) ? k : b), 0);
    if (row >= 1 && row <= h.values.length) plot.readout.textContent = h.describe(h.x[i], row, h.values[row - 1][i]);
    return;
  }
  let best = null;
  for (const s of plot.data.series) {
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
  plot.readout.textContent = plot.readoutOf(best.s, best.s.x[best.i], best.s.y[best.i], best.i);
  plot.draw({ x: best.s.x[best.i], y: best.s.y[best.i] });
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
