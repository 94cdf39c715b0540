// Scatters of thousands of points (a loop of 2000 plant modes has 4040
// eigenvalues): the nearest of one set to each of another without the
// quadratic search, and a thinning for drawing that keeps one point per
// cell of the figure, and every point the caller must not lose.

/**
 * For each [x, y] of `points`, the index of the nearest of `targets` (the
 * Euclidean distance in the plane): targets sorted by y once, then a search
 * outwards from each point's y that stops where |dy| alone exceeds the best
 * distance. Ties go to the lower index, as a linear scan's would.
 */
export function nearestIndices(points, targets) {
  const order = targets.map((_, k) => k).sort((a, b) => targets[a][1] - targets[b][1] || a - b);
  const ys = order.map((k) => targets[k][1]);
  return points.map(([x, y]) => {
    // first position with ys >= y
    let lo = 0;
    let hi = ys.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (ys[mid] < y) lo = mid + 1;
      else hi = mid;
    }
    let best = -1;
    let distance = Infinity;
    const consider = (k) => {
      const d = Math.hypot(targets[k][0] - x, targets[k][1] - y);
      if (d < distance || (d === distance && k < best)) [best, distance] = [k, d];
    };
    for (let i = lo; i < ys.length && ys[i] - y <= distance; i++) consider(order[i]);
    for (let i = lo - 1; i >= 0 && y - ys[i] <= distance; i--) consider(order[i]);
    return best;
  });
}

/**
 * The indices of `points` ([x, y]) to draw: the first point in each cell of
 * a `columns` x `rows` grid over the points' extent (x through `tx`, the
 * axis's own transform, e.g. the signed log), and every index for which
 * `keep(k)` holds, in their original order. Points closer than a cell to a
 * drawn one add nothing to the figure at its full extent.
 */
export function thinned(points, { keep = () => false, tx = (v) => v, columns = 480, rows = 360 } = {}) {
  const xs = points.map(([x]) => tx(x));
  const ys = points.map(([, y]) => y);
  const span = (values) => {
    const finite = values.filter(Number.isFinite);
    const lo = Math.min(...finite);
    const hi = Math.max(...finite);
    return [lo, hi > lo ? hi - lo : 1];
  };
  const [x0, dx] = span(xs);
  const [y0, dy] = span(ys);
  const seen = new Set();
  const out = [];
  points.forEach((_, k) => {
    if (keep(k)) {
      out.push(k);
      return;
    }
    const cx = Math.min(columns - 1, Math.floor(((xs[k] - x0) / dx) * columns));
    const cy = Math.min(rows - 1, Math.floor(((ys[k] - y0) / dy) * rows));
    const cell = cy * columns + cx;
    if (!Number.isFinite(cell) || !seen.has(cell)) {
      seen.add(cell);
      out.push(k);
    }
  });
  return out;
}
