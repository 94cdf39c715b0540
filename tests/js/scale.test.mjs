import { test } from "node:test";
import assert from "node:assert/strict";
import { extent, formatTick, formatTicks, formatValue, linearTicks, logTicks, makeScale } from "../../www/scale.js";

test("linear ticks are nice and cover the range", () => {
  const unit = linearTicks(0, 1, 5);
  assert.equal(unit.length, 6);
  unit.forEach((v, i) => assert.ok(Math.abs(v - 0.2 * i) < 1e-12));
  const t = linearTicks(0, 20, 4);
  assert.deepEqual(t, [0, 5, 10, 15, 20]);
  const u = linearTicks(-1.3, 1.7, 6);
  assert.ok(u[0] >= -1.3 && u[u.length - 1] <= 1.7 && u.includes(0));
  assert.deepEqual(linearTicks(3, 3), [3]);
});

test("log ticks are powers of ten, thinned", () => {
  assert.deepEqual(logTicks(100, 2e5), [100, 1000, 10000, 100000]);
  assert.ok(logTicks(1e-10, 1e10, 5).length <= 6);
  assert.deepEqual(logTicks(-1, 10), []);
});

test("scales map and invert", () => {
  const s = makeScale(10, 1000, 0, 200, true);
  assert.equal(s(10), 0);
  assert.equal(s(1000), 200);
  assert.ok(Math.abs(s(100) - 100) < 1e-9);
  assert.ok(Math.abs(s.invert(100) - 100) < 1e-9);
  const l = makeScale(0, 2, 100, 0);
  assert.equal(l(1), 50);
});

test("extent skips non-finite values and non-positive ones on log axes", () => {
  assert.deepEqual(extent([[1, NaN, 3]], { pad: 0 }), [1, 3]);
  const [lo, hi] = extent([[0, -1, 10, 1000]], { log: true, pad: 0 });
  assert.equal(lo, 10);
  assert.equal(hi, 1000);
  assert.deepEqual(extent([[]]), [0, 1]);
});

test("numbers format compactly", () => {
  assert.equal(formatTick(0), "0");
  assert.equal(formatTick(100000), "10⁵");
  assert.equal(formatTick(2e-7), "2×10⁻⁷");
  assert.equal(formatTick(0.25), "0.25");
  assert.equal(formatValue(767.1325737), "767.133");
  assert.equal(formatValue(1.2962e-7), "1.29620e-7");
});

test("one axis, one notation", () => {
  assert.deepEqual(formatTicks([1e3, 1e4, 1e5], true), ["10³", "10⁴", "10⁵"], "never 1000 beside 10⁵");
  assert.deepEqual(formatTicks([0, 5e4, 1e5, 1.5e5]), ["0", "5×10⁴", "10⁵", "1.5×10⁵"]);
  assert.deepEqual(formatTicks([0, 0.5, 1]), ["0", "0.5", "1"]);
  assert.deepEqual(formatTicks([-2e-4, 0, 2e-4]), ["-2×10⁻⁴", "0", "2×10⁻⁴"]);
});
