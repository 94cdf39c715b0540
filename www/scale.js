// Scales and ticks for the canvas plots: linear, log10 and signed-log
// scales, "nice" tick positions, and number formatting. Pure functions,
// tested in node. Every scale carries its ticks and their labels.

/** Nice linear ticks covering [lo, hi], about `count` of them. */
export function linearTicks(lo, hi, count = 6) {
  if (!(Number.isFinite(lo) && Number.isFinite(hi))) return [];
  if (hi < lo) [lo, hi] = [hi, lo];
  if (hi === lo) return [lo];
  const raw = (hi - lo) / Math.max(1, count);
  const magnitude = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((f) => f * magnitude).find((s) => s >= raw) || 10 * magnitude;
  const first = Math.ceil(lo / step - 1e-9) * step;
  const ticks = [];
  for (let v = first; v <= hi + step * 1e-9; v += step) ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return ticks;
}

/** Powers of ten in [lo, hi] (lo > 0); thinned to at most `count`. */
export function logTicks(lo, hi, count = 8) {
  if (!(lo > 0 && hi > 0)) return [];
  if (hi < lo) [lo, hi] = [hi, lo];
  const first = Math.ceil(Math.log10(lo) - 1e-9);
  const last = Math.floor(Math.log10(hi) + 1e-9);
  const decades = last - first + 1;
  const every = Math.max(1, Math.ceil(decades / count));
  const ticks = [];
  for (let e = first; e <= last; e += every) ticks.push(10 ** e);
  // under two decades: 1-2-5 steps (and every digit where even those are too few)
  if (ticks.length < 2) {
    for (const mantissas of [[1, 2, 5], [1, 2, 3, 4, 5, 6, 7, 8, 9]]) {
      const more = [];
      for (let e = first - 1; e <= last + 1; e++) for (const m of mantissas) {
        const v = Number((m * 10 ** e).toPrecision(12));
        if (v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)) more.push(v);
      }
      if (more.length >= 3 || mantissas.length === 9) return more.length >= 2 ? more : linearTicks(lo, hi, 3).filter((v) => v > 0);
    }
  }
  return ticks;
}

/** [lo, hi] to [from, to] pixels, linear in forward(v); its inverse too. */
function transformed(lo, hi, from, to, forward, inverse) {
  const a = forward(lo);
  const span = forward(hi) - a || 1;
  const map = (v) => from + ((forward(v) - a) / span) * (to - from);
  map.invert = (p) => inverse(a + ((p - from) / (to - from)) * span);
  map.lo = lo;
  map.hi = hi;
  return map;
}

/** A scale mapping [lo, hi] to [from, to] pixels, linear or log10. */
export function makeScale(lo, hi, from, to, log = false) {
  const map = log ? transformed(lo, hi, from, to, Math.log10, (u) => 10 ** u) : transformed(lo, hi, from, to, (v) => v, (u) => u);
  map.ticks = (n) => (log ? logTicks(lo, hi, n) : linearTicks(lo, hi, n));
  map.format = (ticks) => formatTicks(ticks, log);
  map.log = log;
  return map;
}

/** v -> sign(v) log10(1 + |v|/c) and its inverse. */
export function symlog(c) {
  return {
    forward: (v) => Math.sign(v) * Math.log10(1 + Math.abs(v) / c),
    inverse: (u) => Math.sign(u) * c * (10 ** Math.abs(u) - 1),
  };
}

/**
 * A signed log scale: linear within about ±c, logarithmic beyond, so that
 * values of both signs across many decades show beside 0 (a real part of
 * +0.04 next to one of -9e4).
 */
export function makeSymlogScale(lo, hi, from, to, c) {
  const { forward, inverse } = symlog(c);
  const map = transformed(lo, hi, from, to, forward, inverse);
  map.ticks = (n) => symlogTicks(lo, hi, c, n);
  map.format = formatSymlogTicks;
  map.log = false;
  map.symlog = c;
  return map;
}

/**
 * The closest a signed log axis's first tick beyond 0 comes to it, in the
 * axis's own units (decades beyond c): 10^k at c would stand only log10(2)
 * = 0.3 of a decade from 0, where their labels overlap.
 */
const FIRST_TICK_STEP = 0.75;

/**
 * Ticks of a signed log axis: 0 and ±10^k from the first power of ten at
 * least FIRST_TICK_STEP of a decade beyond 0 (10^k >= c (10^0.75 - 1)),
 * thinned to about `count` (the largest decades kept); linear ticks when the
 * range holds fewer than two of them.
 */
export function symlogTicks(lo, hi, c, count = 6) {
  if (!(Number.isFinite(lo) && Number.isFinite(hi) && c > 0)) return [];
  if (hi < lo) [lo, hi] = [hi, lo];
  const top = Math.max(Math.abs(lo), Math.abs(hi));
  const first = Math.ceil(Math.log10(c * (10 ** FIRST_TICK_STEP - 1)) - 1e-9);
  const last = Math.floor(Math.log10(top) + 1e-9);
  const inside = (v) => v >= lo - 1e-12 * top && v <= hi + 1e-12 * top;
  const exponents = [];
  for (let e = last; e >= first; e--) exponents.push(e);
  const side = (sign) => exponents.filter((e) => inside(sign * 10 ** e));
  const candidates = side(1).length + side(-1).length + (inside(0) ? 1 : 0);
  const every = Math.max(1, Math.ceil(candidates / Math.max(2, count)));
  const ticks = inside(0) ? [0] : [];
  for (const sign of [1, -1]) side(sign).forEach((e, k) => k % every === 0 && ticks.push(sign * 10 ** e));
  ticks.sort((u, v) => u - v);
  return ticks.length >= 2 ? ticks : linearTicks(lo, hi, count);
}

/** Labels of signed-log ticks: 0, ±10ⁿ (and plain ones from a linear fallback). */
export function formatSymlogTicks(ticks) {
  const powers = ticks.every((t) => t === 0 || Math.abs(Math.log10(Math.abs(t)) - Math.round(Math.log10(Math.abs(t)))) < 1e-9);
  if (!powers) return formatTicks(ticks, false);
  return ticks.map((t) => (t === 0 ? "0" : `${t < 0 ? "-" : ""}10${superscript(Math.round(Math.log10(Math.abs(t))))}`));
}

/** [min, max] of finite values (positive only for a log axis), padded. */
export function extent(arrays, { log = false, pad = 0.05 } = {}) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const values of arrays) {
    for (const v of values) {
      if (!Number.isFinite(v) || (log && !(v > 0))) continue;
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
  }
  if (lo === Infinity) return log ? [1e-3, 1] : [0, 1];
  if (log) {
    if (hi / lo < 10) {
      const mid = Math.sqrt(hi * lo);
      return [mid / 10 ** 1.2, mid * 10 ** 1.2].map((v, i) => (i ? Math.max(v, hi) : Math.min(v, lo)));
    }
    const f = (hi / lo) ** pad;
    return [lo / f, hi * f];
  }
  if (hi === lo) return [lo - 1, hi + 1];
  const d = (hi - lo) * pad;
  return [lo - d, hi + d];
}

/** A short label for a tick value. */
export function formatTick(v) {
  if (v === 0) return "0";
  const a = Math.abs(v);
  if (a >= 1e5 || a < 1e-3) {
    const e = Math.floor(Math.log10(a));
    const m = v / 10 ** e;
    const mantissa = Math.abs(Math.abs(m) - 1) < 1e-9 ? (m < 0 ? "-" : "") : `${Number(m.toPrecision(3))}×`;
    return `${mantissa}10${superscript(e)}`;
  }
  return String(Number(v.toPrecision(4)));
}

/**
 * Labels for one axis's ticks, in one notation: powers of ten on a log axis
 * (10⁻², 10⁰, 10²: never "1000" beside "10⁵"), and on a linear axis plain
 * numbers unless one needs an exponent, then all of them in a×10ⁿ form.
 */
export function formatTicks(ticks, log = false) {
  if (log) {
    return ticks.map((t) => {
      const e = Math.log10(t);
      if (Math.abs(e - Math.round(e)) < 1e-9) return `10${superscript(Math.round(e))}`;
      // m×10ⁿ between the decades, in the decades' notation
      const n = Math.floor(e + 1e-12);
      const m = Number((t / 10 ** n).toPrecision(3));
      return n >= -2 && n <= 3 ? String(Number(t.toPrecision(3))) : `${m}×10${superscript(n)}`;
    });
  }
  const exponent = ticks.some((t) => t !== 0 && (Math.abs(t) >= 1e5 || Math.abs(t) < 1e-3));
  if (!exponent) return ticks.map((t) => String(Number(t.toPrecision(4))));
  return ticks.map((t) => {
    if (t === 0) return "0";
    const e = Math.floor(Math.log10(Math.abs(t)) + 1e-12);
    const m = Number((t / 10 ** e).toPrecision(3));
    return `${m === 1 ? "" : m === -1 ? "-" : `${m}×`}10${superscript(e)}`;
  });
}

const SUPERSCRIPTS = { "-": "⁻", 0: "⁰", 1: "¹", 2: "²", 3: "³", 4: "⁴", 5: "⁵", 6: "⁶", 7: "⁷", 8: "⁸", 9: "⁹" };

function superscript(n) {
  return String(n).split("").map((c) => SUPERSCRIPTS[c]).join("");
}

/** A value for the readout and the table: 6 significant digits. */
export function formatValue(v) {
  if (!Number.isFinite(v)) return String(v);
  if (v === 0) return "0";
  const a = Math.abs(v);
  return a >= 1e6 || a < 1e-3 ? v.toExponential(5) : String(Number(v.toPrecision(6)));
}
