// The scatter helpers of the closed-loop figure at 2000 plant modes: the
// nearest search against a linear scan, the thinning's promises (one point
// per cell, every kept point drawn), and the figure's choice on a loop of
// the size the issue names.
import { test } from "node:test";
import assert from "node:assert/strict";
import { nearestIndices, thinned } from "../../www/points.js";
import { drawnEigenvalues, THIN_FROM } from "../../www/feedback-figures.js";

function stream(seed) {
  let s = seed >>> 0;
  return () => {
    s = (Math.imul(s, 1664525) + 1013904223) >>> 0;
    return s / 2 ** 32;
  };
}

function scan(points, targets) {
  return points.map(([x, y]) => {
    let best = 0;
    let distance = Infinity;
    targets.forEach(([a, b], k) => {
      const d = Math.hypot(a - x, b - y);
      if (d < distance) [best, distance] = [k, d];
    });
    return best;
  });
}

test("nearestIndices is the linear scan's answer, ties included", () => {
  const random = stream(7);
  for (let trial = 0; trial < 40; trial++) {
    const grid = trial % 3 === 0; // integer coordinates: many ties
    const point = () => (grid ? [Math.floor(6 * random()), Math.floor(6 * random())] : [1e3 * (random() - 0.5), 1e5 * random()]);
    const targets = Array.from({ length: 1 + Math.floor(200 * random()) }, point);
    const points = Array.from({ length: 100 }, point);
    assert.deepEqual(nearestIndices(points, targets), scan(points, targets));
  }
});

test("thinned keeps one point per cell and every point asked for, in order", () => {
  const random = stream(11);
  const points = Array.from({ length: 5000 }, () => [random(), random()]);
  const keep = (k) => k % 97 === 0;
  const drawn = thinned(points, { keep, columns: 20, rows: 10 });
  assert.ok(drawn.every((k, i) => i === 0 || drawn[i - 1] < k), "ascending");
  for (let k = 0; k < points.length; k += 97) assert.ok(drawn.includes(k), `kept ${k}`);
  // at most one point that was not asked for per cell of the 20 x 10 grid over the extent
  const extent = (i) => [Math.min(...points.map((p) => p[i])), Math.max(...points.map((p) => p[i]))];
  const [[x0, x1], [y0, y1]] = [extent(0), extent(1)];
  const cellOf = ([x, y]) => `${Math.min(19, Math.floor(((x - x0) / (x1 - x0)) * 20))},${Math.min(9, Math.floor(((y - y0) / (y1 - y0)) * 10))}`;
  const cells = drawn.filter((k) => !keep(k)).map((k) => cellOf(points[k]));
  assert.equal(new Set(cells).size, cells.length, "one per cell");
  assert.equal(cells.length, 200, "every cell of a dense cloud drawn once");
});

test("a loop of 2000 plant modes: thinned, and no eigenvalue right of its open-loop one hidden", () => {
  const random = stream(3);
  const plant = 2000;
  const open = [];
  for (let j = 1; j <= plant; j++) open.push([0, (j * Math.PI) ** 2], [0, -((j * Math.PI) ** 2)]);
  for (let j = 1; j <= 20; j++) open.push([-50 * j, 30 * j], [-50 * j, -30 * j]);
  // closed loop: most plant modes damped a little, every 37th pushed right, the observer far left
  const upper = [];
  const right = [];
  for (let j = 1; j <= plant; j++) {
    const moved = j % 37 === 0;
    if (moved) right.push(upper.length);
    upper.push([moved ? 1e-6 * random() : -1e-3 * random() * j, (j * Math.PI) ** 2 * (1 + 1e-9 * random())]);
  }
  for (let j = 1; j <= 20; j++) upper.push([-1e4 * j, 25 * j]);
  const openUpper = open.filter(([, im]) => im >= 0);
  const drawn = drawnEigenvalues(upper, openUpper, open, (v) => Math.sign(v) * Math.log10(1 + Math.abs(v) / 1e-6));
  assert.ok(upper.length > THIN_FROM);
  assert.ok(drawn.closed.length < upper.length, `${drawn.closed.length} of ${upper.length}`);
  for (const k of right) assert.ok(drawn.closed.includes(k), `the moved mode at ${k} is drawn`);
  assert.equal(drawn.nearest[right[0]], 2 * 36, "mode 37's nearest open-loop eigenvalue is its own +i omega");
});
