import { test } from "node:test";
import assert from "node:assert/strict";
import { linearPart, modeList, verdictOf } from "../../www/feedback-figures.js";

test("the modes a verdict names: one, a few, or many shortened", () => {
  assert.equal(modeList([4]), "mode 4");
  assert.equal(modeList([4, 8, 10]), "modes 4, 8 and 10");
  const many = Array.from({ length: 57 }, (_, i) => 4 + 7 * i);
  assert.equal(modeList(many), `57 modes (4, 11, 18, 25, 32, 39, 46, 53, …, ${4 + 7 * 56})`);
  assert.equal(modeList([4, 8], "plant"), "plant modes 4 and 8");
  assert.equal(modeList(many, "plant").slice(0, 18), "57 plant modes (4,");
});

test("a verdict with spillover in a 400-mode plant stays a paragraph", () => {
  const spilled = Array.from({ length: 57 }, (_, i) => ({ mode: 3 + 7 * i, open_loop: [0, 100 * i], closed_loop: [1e-3 * (i + 1), 100 * i], shift: 1e-3 * (i + 1) }));
  const analysis = {
    observer: { error_eigenvalues: new Array(4).fill([-1, 1]) },
    control: {
      closed_loop_eigenvalues: new Array(2 * 400 + 4).fill([-1, 1]).map((z, i) => (i === 0 ? [0.057, 5] : z)),
      slowest_decay_rate: -0.057, stable: false, verdict: "unstable", rounding: 0, spillover_modes: spilled, uncontrollable_modes: [], method: "sign", residual: 1e-15,
    },
  };
  const text = verdictOf(analysis);
  assert.match(text, /^Unstable: the loop grows at 0\.057 1\/s\. Spillover destabilises 57 plant modes \(3, 10, /);
  assert.match(text, /the worst, mode 395, moved right to Re = \+0\.057 1\/s/);
  assert.ok(text.length < 400, `${text.length} characters`);
});

test("the signed log axis is linear within the smallest |Re| off the axis", () => {
  assert.equal(linearPart([0, -3, 0.04, -1e5]), 0.04);
  assert.equal(linearPart([0, 0]), 1);
  assert.equal(linearPart([-1e-30, -1e5]), 1e-4, "at least 1e-9 of the largest");
});

test("a marginal loop says so: on the axis, or within the dense decomposition's rounding", () => {
  const loop = (rounding) => ({
    observer: { error_eigenvalues: [[-1, 1], [-1, -1]] },
    control: { closed_loop_eigenvalues: [[0, 5], [0, -5], [-1, 1], [-1, -1]], slowest_decay_rate: -0, stable: false, verdict: "marginal", rounding, spillover_modes: [], uncontrollable_modes: [], method: "given", residual: null },
  });
  assert.match(verdictOf(loop(0)), /^Marginal: an eigenvalue stays on the imaginary axis/);
  assert.match(verdictOf(loop(3e-9)), /^Marginal within rounding: an eigenvalue's real part is within 3(\.0+)?e-9 1\/s of 0/);
});
