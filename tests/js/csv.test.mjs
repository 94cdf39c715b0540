import { test } from "node:test";
import assert from "node:assert/strict";
import { seriesColumns, toCsv } from "../../www/csv.js";

const analysis = {
  simulation: {
    t: new Float64Array([0, 0.5]), error_norm2: new Float64Array([2, 1]), lyapunov: new Float64Array([3, 2]),
    deflection_error2: new Float64Array([0.1, 0.05]),
    mode_error_energy: [new Float64Array([2, 1])],
    q: [new Float64Array([0.1, 0.2])], q_hat: [new Float64Array([0, 0.15])],
    y: [new Float64Array([0.02, 0.03])], y_hat: [new Float64Array([0, 0.01])],
  },
};

test("the series CSV has one named column per series and full precision", () => {
  const text = toCsv(seriesColumns(analysis));
  const lines = text.trimEnd().split("\r\n");
  assert.equal(lines[0], "t_s,error_norm2,lyapunov,deflection_error2,mode_error_energy_1,q_1,q_hat_1,y_1,y_hat_1");
  assert.equal(lines.length, 3);
  assert.equal(lines[2], "0.5,1,2,0.05,1,0.2,0.15,0.03,0.01");
  assert.ok(text.endsWith("\r\n"));
});

test("no simulation, no CSV", () => {
  assert.equal(toCsv(seriesColumns({})), "");
});

test("dropped modal series leave the rest", () => {
  const a = structuredClone(analysis);
  a.simulation.q = [];
  a.simulation.q_hat = [];
  assert.equal(toCsv(seriesColumns(a)).split("\r\n")[0], "t_s,error_norm2,lyapunov,deflection_error2,mode_error_energy_1,y_1,y_hat_1");
});

import { eigenvalueColumns, modeColumns } from "../../www/csv.js";
import { readFileSync } from "node:fs";

const parity = JSON.parse(readFileSync(new URL("../fixtures/parity-analysis.json", import.meta.url), "utf8"));

test("the mode table's CSV: one row per mode, every sensor's c and every input's b, numbers at full precision", () => {
  const lines = toCsv(modeColumns(parity)).trimEnd().split("\r\n");
  const head = lines[0].split(",");
  const m = parity.modes;
  assert.equal(lines.length, 1 + m.length);
  assert.deepEqual(head.slice(0, 6), ["mode", "lambda_1_per_s2", "omega_rad_per_s", "f_hz", "kind", "w_l0"]);
  assert.equal(head.filter((h) => h.startsWith("c_")).length, m[0].c.length);
  assert.equal(head.filter((h) => h.startsWith("b_")).length, m[0].b.length);
  const row = lines[m.length].split(",");
  assert.equal(Number(row[1]), m[m.length - 1].lambda);
  assert.equal(Number(row[head.indexOf("zeta")]), m[m.length - 1].zeta);
});

test("the eigenvalues' CSV: the model's lambda_j, the observer's error and (with feedback) the loop's, each re and im", () => {
  const cols = eigenvalueColumns(parity);
  const sets = cols[0].values;
  assert.equal(sets.filter((s) => s === "lambda").length, parity.eigenvalues.length);
  assert.equal(sets.filter((s) => s === "observer_error").length, parity.observer.error_eigenvalues.length);
  const k = sets.indexOf("observer_error");
  assert.deepEqual([cols[2].values[k], cols[3].values[k]], parity.observer.error_eigenvalues[0]);
  assert.ok(!sets.includes("loop_closed"), "no feedback, no loop");
  const withLoop = { ...parity, control: { open_loop_eigenvalues: [[0, 27.7], [0, -27.7]], closed_loop_eigenvalues: [[-1.5, 27.6], [-1.5, -27.6]] } };
  const loop = eigenvalueColumns(withLoop);
  const at = loop[0].values.indexOf("loop_closed");
  assert.deepEqual([loop[1].values[at], loop[2].values[at], loop[3].values[at]], [1, -1.5, 27.6]);
  assert.equal(loop[0].values.filter((s) => s === "loop_open").length, 2);
});
