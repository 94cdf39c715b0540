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
