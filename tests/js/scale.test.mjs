import { test } from "node:test";
import assert from "node:assert/strict";
import { extent, formatSymlogTicks, formatTick, formatTicks, formatValue, linearTicks, logTicks, makeScale, makeSymlogScale, symlog, symlogTicks } from "../../www/scale.js";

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

test("a signed log scale: v = ±c(10^k - 1) lie k decades from 0, equally spaced, and invert", () => {
  const c = 0.02;
  const s = makeSymlogScale(-c * (1e5 - 1), c * (10 - 1), 0, 600, c);
  // from -5 decades to +1: 100 px a decade, 0 at 500 px
  assert.ok(Math.abs(s(0) - 500) < 1e-9);
  for (let k = -5; k <= 1; k++) {
    const v = Math.sign(k) * c * (10 ** Math.abs(k) - 1);
    assert.ok(Math.abs(s(v) - (500 + 100 * k)) < 1e-9, `k = ${k}`);
    assert.ok(Math.abs(s.invert(500 + 100 * k) - v) <= 1e-12 * Math.max(1, Math.abs(v)), `invert at k = ${k}`);
  }
  // linear within ±c: the slope at 0 is 1/(c ln 10) decades per unit
  const slope = (s(1e-9 * c) - s(-1e-9 * c)) / (2e-9 * c);
  assert.ok(Math.abs(slope / (100 / (c * Math.LN10)) - 1) < 1e-6);
  // a spillover shift of +c shows 30 px right of the axis, where a linear axis over the same range puts it 0.006 px away
  assert.ok(s(c) - s(0) > 30);
});

test("signed log ticks are 0 and ±powers of ten inside the range, labelled in one notation", () => {
  const t = symlogTicks(-9.3e4, 0.18, 0.0178, 12);
  assert.deepEqual(t, [-1e4, -1e3, -100, -10, -1, -0.1, 0, 0.1]);
  assert.deepEqual(formatSymlogTicks(t), ["-10⁴", "-10³", "-10²", "-10¹", "-10⁰", "-10⁻¹", "0", "10⁻¹"]);
  const thin = symlogTicks(-9.3e4, 0.18, 0.0178, 4);
  assert.ok(thin.length <= 5 && thin.includes(0) && thin.includes(-1e4), String(thin));
  // a range holding no power of ten beyond c falls back to linear ticks
  assert.deepEqual(symlogTicks(-0.5, 0.5, 1, 6), linearTicks(-0.5, 0.5, 6));
  assert.deepEqual(formatSymlogTicks([-0.4, 0, 0.4]), ["-0.4", "0", "0.4"]);
});

test("signed log ticks stand at least 0.75 of a decade apart in the axis's units, 0 and the first one included (generated)", () => {
  // the closed-loop figure at 1200 plant modes: c = 1e-4 put 10^-4 at 0.3 of
  // a decade from 0, and their labels overlapped
  const closed = symlogTicks(-3e5, 0.01, 1e-4, 20);
  assert.ok(closed.includes(0) && !closed.includes(1e-4) && closed.includes(1e-3), String(closed));
  let seed = 12345;
  let checked = 0;
  const random = () => {
    seed = (seed * 1103515245 + 12345) % 2147483648;
    return seed / 2147483648;
  };
  for (let k = 0; k < 2000; k++) {
    const c = 10 ** (-9 + 12 * random());
    const lo = -(10 ** (-9 + 16 * random()));
    const hi = random() < 0.3 ? 0 : 10 ** (-9 + 16 * random());
    const count = 2 + Math.floor(20 * random());
    const ticks = symlogTicks(lo, hi, c, count);
    const linear = linearTicks(lo, hi, count);
    if (ticks.length === linear.length && ticks.every((t, i) => t === linear[i])) continue; // the linear fallback
    checked += 1;
    const { forward } = symlog(c);
    for (let i = 1; i < ticks.length; i++) {
      assert.ok(forward(ticks[i]) - forward(ticks[i - 1]) >= 0.75 - 1e-9, `c = ${c}: ${ticks[i - 1]} and ${ticks[i]} in [${lo}, ${hi}]`);
    }
  }
  assert.ok(checked > 1000, `signed-log ticks in ${checked} of 2000 cases`);
});

test("log ticks over less than two decades: 1-2-5 steps, then every digit, labelled in the axis's notation", () => {
  assert.deepEqual(logTicks(246, 4010), [500, 1000, 2000]);
  assert.deepEqual(logTicks(300, 2500), [500, 1000, 2000]);
  const narrow = logTicks(6e4, 1.5e5);
  assert.deepEqual(narrow, [6e4, 7e4, 8e4, 9e4, 1e5]);
  assert.deepEqual(formatTicks([500, 1000, 2000], true), ["500", "10³", "2000"]);
  assert.deepEqual(formatTicks([6e4, 1e5], true), ["6×10⁴", "10⁵"]);
});
