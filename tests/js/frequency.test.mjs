// The damping and frequency-response logic of the front end that is not
// drawing: the damping edits, the Bode figure's grid, its magnitude and
// phase, its units.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { withDamping, withFirstModeDamping, withNumber } from "../../www/edits.js";
import { polar, sensorName, transferUnit } from "../../www/frequency-figures.js";
import { setPath } from "../../www/paths.js";
import { BODE_PAIRS, bodeRange, completeScenario, paperScenario, requestFor, unrenderable } from "../../www/scenario.js";

const PAPER = JSON.parse(readFileSync(new URL("../fixtures/paper.json", import.meta.url), "utf8"));

test("damping fields set and clear beam.damping", () => {
  const a = withNumber(paperScenario(), "beam.damping.alpha", 0.5);
  assert.deepEqual(a.beam.damping, { alpha: 0.5 });
  const ab = withNumber(a, "beam.damping.beta", 1e-5);
  assert.deepEqual(ab.beam.damping, { alpha: 0.5, beta: 1e-5 });
  const b = withNumber(ab, "beam.damping.alpha", undefined);
  assert.deepEqual(b.beam.damping, { beta: 1e-5 });
  assert.equal(withDamping(b, "beta", undefined).beam.damping, undefined, "neither left: the undamped beam");
  assert.equal(paperScenario().beam.damping, undefined, "the paper's beam is undamped");
});

test("zeta_1 typed gives mode 1 that ratio by the Rayleigh formula", () => {
  const omega1 = Math.sqrt(PAPER.eigenvalues[0]);
  const zeta = (s) => ((s.beam.damping.alpha || 0) / omega1 + (s.beam.damping.beta || 0) * omega1) / 2;
  // from none: beta alone
  const fresh = withFirstModeDamping(paperScenario(), 0.01, omega1);
  assert.equal(fresh.beam.damping.alpha, 0);
  assert.ok(Math.abs(zeta(fresh) - 0.01) < 1e-7, `${zeta(fresh)}`);
  // given both, both scaled: their ratio stays
  const both = withDamping(withDamping(paperScenario(), "alpha", 0.2), "beta", 4e-5);
  const scaled = withFirstModeDamping(both, 0.02, omega1);
  assert.ok(Math.abs(zeta(scaled) - 0.02) < 1e-7);
  assert.ok(Math.abs(scaled.beam.damping.alpha / scaled.beam.damping.beta - 0.2 / 4e-5) / (0.2 / 4e-5) < 1e-5);
  assert.equal(withFirstModeDamping(both, 0, omega1).beam.damping, undefined, "zeta 0: undamped");
});

test("a damping object is shown by the form, anything else is left to the core", () => {
  assert.equal(unrenderable({ beam: { damping: { alpha: 1, beta: null } } }), null);
  assert.equal(unrenderable({ beam: { damping: 3 } }), "beam.damping");
  assert.equal(unrenderable({ beam: { damping: { alpha: "x" } } }), "beam.damping.alpha");
  const s = completeScenario({ beam: { damping: { alpha: 1 } } });
  assert.deepEqual(s.beam.damping, { alpha: 1 });
  assert.equal(s.beam.l, 1.875);
});

test("the Bode grid brackets the first resonance and the first ones the model leaves out", () => {
  // the paper: the contract's default range, 1 to 1e4 rad/s
  assert.deepEqual(bodeRange(PAPER.beam, 6), { from: 1, to: 1e4, points: 400 });
  const omega1 = Math.sqrt(PAPER.eigenvalues[0]);
  for (const n of [1, 6, 40, 2000]) {
    const { from, to } = bodeRange(PAPER.beam, n);
    assert.ok(from <= omega1 / 3, `N = ${n}: from ${from}`);
    // omega_(N+1) grows like (N+1)^2 omega_1 (the beam's modes beyond the body's)
    assert.ok(to >= 2 * (n + 1) ** 2 * omega1, `N = ${n}: to ${to}`);
    assert.ok(Number.isInteger(Math.log10(from)) && Number.isInteger(Math.log10(to)), "whole decades");
  }
  // beam fields that are not numbers yet: the default (the core names the field)
  assert.deepEqual(bodeRange({ ...PAPER.beam, l: -1 }, 6), { from: 1, to: 1e4, points: 400 });
  assert.deepEqual(bodeRange({ ...PAPER.beam, rho: 0 }, 6), { from: 1, to: 1e4, points: 400 });
});

test("requests ask for the frequency response unless the scenario has its own, or too many pairs", () => {
  assert.deepEqual(requestFor(paperScenario()).frequency, { from: 1, to: 1e4, points: 400 });
  const own = { ...paperScenario(), frequency: { from: 3, to: 30, points: 5 } };
  assert.deepEqual(requestFor(own).frequency, own.frequency);
  assert.equal(requestFor({ ...paperScenario(), frequency: false }).frequency, false);
  const many = setPath(paperScenario(), "sensors", Array.from({ length: BODE_PAIRS + 1 }, (_, i) => ({ kind: "strain", at: 0.01 * (i + 1) })));
  assert.equal(requestFor(many).frequency, undefined);
});

test("magnitude and phase of a response, in degrees", () => {
  const { magnitude, phase } = polar({ re: [3, 0, -1, 0], im: [4, 2, 0, -0.5] });
  assert.deepEqual([...magnitude], [5, 2, 1, 0.5]);
  assert.deepEqual([...phase].map((p) => Math.round(p * 1e9) / 1e9), [53.130102354, 90, 180, -90]);
});

test("the transfer function's units are the sensor's per the input's", () => {
  assert.equal(transferUnit("displacement", 0), "m/N");
  assert.equal(transferUnit("displacement", 1), "1/N");
  assert.equal(transferUnit("strain", 0), "1/(m·N)");
  assert.equal(transferUnit("strain", 2), "1/(N·m²)");
  assert.equal(transferUnit("strain_patch", 0), "rad/N");
  assert.equal(transferUnit("strain_patch", 1), "rad/(N·m)");
  assert.equal(sensorName({ kind: "displacement" }, 0, 1.4), "1. displacement at 1.4 m");
  assert.equal(sensorName({ kind: "strain_patch", from: 0.2, to: 0.4 }, 1, 1.4), "2. strain patch 0.2–0.4 m");
});
