// Front-end logic that is not drawing: paths, URL hash, error placement,
// presets and derived edits.
import { test } from "node:test";
import assert from "node:assert/strict";
import { addActuator, addSensor, fitGain, removeActuator, removeSensor, signalOfKind, withControl, withKalman, withNumber, withSimulation } from "../../www/edits.js";
import { fieldOfError } from "../../www/field-values.js";
import { decodeHash, encodeHash } from "../../www/hash.js";
import { clone, getPath, parsePath, setPath } from "../../www/paths.js";
import { PRESETS } from "../../www/presets.js";
import { completeScenario, mergeEdit, paperScenario, requestFor, unrenderable } from "../../www/scenario.js";
import { summaryOf } from "../../www/summary.js";

test("paths split into keys and indices", () => {
  assert.deepEqual(parsePath("sensors[1].at"), ["sensors", 1, "at"]);
  assert.deepEqual(parsePath("observer.gamma[0]"), ["observer", "gamma", 0]);
  assert.throws(() => parsePath("a..b"));
});

test("setPath copies; getPath reads", () => {
  const s = paperScenario();
  const t = setPath(s, "observer.gamma[0]", 7);
  assert.equal(getPath(t, "observer.gamma[0]"), 7);
  assert.equal(getPath(s, "observer.gamma[0]"), 3, "the original is untouched");
  assert.equal(getPath(s, "sensors[4].at"), undefined);
});

test("the URL hash round-trips a scenario and reports bad JSON", () => {
  const s = PRESETS.half_gauge.make();
  const hash = encodeHash(s);
  assert.match(hash, /^#scenario=/);
  assert.deepEqual(decodeHash(hash).scenario, s);
  assert.equal(decodeHash(""), null);
  assert.equal(decodeHash("#other=1"), null);
  assert.match(decodeHash("#scenario=%7Bnot json").error, /not valid JSON/);
  assert.match(decodeHash("#scenario=%5B1%5D").error, /not a JSON object/);
});

test("each widget keeps its scenario under its own key of the hash", async () => {
  const left = { modes: 3 };
  const right = { modes: 4, beam: { l0: 0.9 } };
  let hash = encodeHash(left, "left", "");
  hash = encodeHash(right, "right", hash);
  assert.deepEqual(decodeHash(hash, "left").scenario, left);
  assert.deepEqual(decodeHash(hash, "right").scenario, right);
  hash = encodeHash({ modes: 5 }, "left", hash);
  assert.deepEqual(decodeHash(hash, "left").scenario, { modes: 5 }, "rewriting one key");
  assert.deepEqual(decodeHash(hash, "right").scenario, right, "keeps the other");
  assert.equal(decodeHash(hash, "scenario"), null);
  assert.equal(hash.split("&").length, 2);
  // an unencoded hand-written link reads too
  assert.deepEqual(decodeHash('#scenario={"modes":2}').scenario, { modes: 2 });
  assert.match(decodeHash("#scenario=%E0%A4%A").error, /not valid/);
});

test("the summary a host reads back: small, fixed, null numbers for a refused scenario", async () => {
  const analysis = {
    eigenvalues: [767.1, 6532.8],
    observability: { observable: true, rank: 4, dimension: 4, unobservable_modes: [], margin: [1, 1] },
    observer: { slowest_decay_rate: 1e-7, slowest_mode: 2, F: [[1]] },
    modes: [],
  };
  const s = summaryOf(analysis, 1.5);
  assert.deepEqual(s, {
    eigenvalues: [767.1, 6532.8],
    observability: { observable: true, rank: 4, unobservable_modes: [] },
    observer: { slowest_decay_rate: 1e-7, slowest_mode: 2 },
    compute_ms: 1.5,
    error: "",
  });
  assert.notEqual(s.eigenvalues, analysis.eigenvalues, "a copy, not the analysis's array");
  assert.deepEqual(summaryOf(null, null, "beam.l0: must lie"), { eigenvalues: null, observability: null, observer: null, compute_ms: null, error: "beam.l0: must lie" });
});

test("an error message lands on the control it names, or the nearest enclosing one", () => {
  const controls = ["beam.l0", "sensors[0].at", "sensors[0]", "sensors", "observer.gamma[0]", "initial.q", "modes"];
  assert.equal(fieldOfError("beam.l0: must lie strictly between 0 and l (got 2.1; l = 1.875)", controls), "beam.l0");
  assert.equal(fieldOfError("sensors[0].at: must lie on the beam", controls), "sensors[0].at");
  assert.equal(fieldOfError("sensors[0]: needs from < to", controls), "sensors[0]");
  assert.equal(fieldOfError("initial.q[3]: must be a finite number", controls), "initial.q");
  assert.equal(fieldOfError("observer.gamma: needs one gamma per sensor", controls), null);
  assert.equal(fieldOfError("scenario: not valid JSON", controls), null);
});

test("sensors come with their gamma, patches with their torque", () => {
  let s = addSensor(paperScenario(), "strain");
  assert.equal(s.sensors.length, 2);
  assert.equal(s.observer.gamma.length, 2);
  assert.equal(s.sensors[1].kind, "strain");
  s = removeSensor(s, 0);
  assert.deepEqual(s.sensors.map((x) => x.kind), ["strain"]);
  assert.equal(s.observer.gamma.length, 1);
  s = addActuator(s);
  assert.equal(s.input.torques.length, s.actuators.length);
  assert.ok(s.actuators[0].from < s.actuators[0].to);
});

test("signals change kind keeping the amplitude", () => {
  assert.deepEqual(signalOfKind({ kind: "sine", amplitude: 2, omega: 5, phase: 0 }, "step"), { kind: "step", amplitude: 2, at: 0 });
  assert.deepEqual(signalOfKind({ kind: "step", amplitude: 2, at: 1 }, "zero"), { kind: "zero" });
});

test("the plant keeps at least the observer's modes", () => {
  const s = paperScenario();
  assert.equal(withNumber(s, "modes", 9).simulation.plant_modes, 9, "follows N without spillover");
  const spill = PRESETS.spillover.make();
  assert.equal(withNumber(spill, "modes", 8).simulation.plant_modes, 30, "a spillover plant stays");
  assert.equal(withNumber(spill, "modes", 40).simulation.plant_modes, 40);
  // with feedback on, fewer observer modes leave the plant as it was: spillover
  const loop = PRESETS.feedback.make();
  assert.equal(loop.simulation.plant_modes, loop.modes);
  assert.equal(withNumber(loop, "modes", 2).simulation.plant_modes, 6, "the plant kept: modes 3-6 are spillover");
  assert.equal(withNumber(loop, "modes", 8).simulation.plant_modes, 8, "but never fewer than N");
});

test("requests ask for shapes and a bounded animation field", () => {
  const r = requestFor(paperScenario());
  assert.equal(r.output.shapes, 161);
  assert.ok(Math.ceil(r.simulation.samples / r.simulation.field.every) <= 401);
  const long = requestFor(setPath(PRESETS.spillover.make(), "simulation.samples", 200001));
  assert.equal(long.output.modal_series, false);
  assert.equal(requestFor(paperScenario()).output.modal_series, undefined, "kept for the usual runs");
});

test("every preset is a full scenario", () => {
  for (const [id, preset] of Object.entries(PRESETS)) {
    const s = preset.make();
    assert.equal(s.sensors.length, s.observer.gamma.length, id);
    assert.ok(s.beam.l0 > 0 && s.beam.l0 < s.beam.l, id);
  }
  assert.equal(PRESETS.half.make().beam.l0, 1.875 / 2);
  assert.equal(PRESETS.spillover.make().simulation.plant_modes, 30);
});

test("the Kalman comparison switches on with defaults and off cleanly", async () => {
  const on = withKalman(paperScenario(), true);
  assert.deepEqual(on.design.kalman, { process: 1, measurement: 1e-8, seed: 1 });
  const request = requestFor(on);
  assert.ok(request.design.kalman && request.design.tuning, "the request keeps the user's Kalman settings");
  const off = withKalman(on, false);
  assert.equal(off.design, undefined);
});

test("a partial scenario is completed for the controls", async () => {
  const s = completeScenario({ modes: 9, observer: { gamma: 7 }, actuators: [{ kind: "piezo_patch", from: 0.3, to: 0.5 }], design: { kalman: true, tuning: true } });
  assert.equal(s.simulation.plant_modes, 9, "the plant has at least N modes");
  assert.deepEqual(s.observer.gamma, [7]);
  assert.deepEqual(s.input.torques, [{ kind: "zero" }]);
  assert.deepEqual(s.design, { kalman: { process: 1, measurement: 1e-8, seed: 1 } });
  assert.equal(s.beam.l0, 1.4);
  assert.equal(completeScenario({ simulation: false }).simulation, false);
  const spill = completeScenario({ simulation: { plant_modes: 30, field: { points: 5 } } });
  assert.equal(spill.simulation.plant_modes, 30);
  assert.equal(spill.simulation.field, undefined);
  assert.equal(spill.simulation.horizon, 20);
  assert.deepEqual(completeScenario({ initial: { q: 0.5 } }).initial, { q: 0.5, p: 0.1, q_hat: 0, p_hat: 0 });
});

test("the feedback switches between off, the LQR and a given gain of the scenario's shape", async () => {
  const lqr = withControl(paperScenario(), "lqr");
  assert.deepEqual(lqr.control, { kind: "lqr", state_weight: 1, input_weight: 1 });
  assert.deepEqual(withControl({ ...lqr, control: { kind: "lqr", state_weight: 7, input_weight: 2 } }, "lqr").control.state_weight, 7, "weights kept");
  assert.equal(withControl(lqr, "off").control, undefined);
  // a gain: the last K when it fits (rounded to 6 digits), else zeros
  const k = [Array.from({ length: 12 }, (_, j) => 1 / (j + 3))];
  const given = withControl(lqr, "gain", k);
  assert.equal(given.control.K[0][0], Number((1 / 3).toPrecision(6)));
  assert.deepEqual(withControl(lqr, "gain", [[1, 2]]).control.K, [new Array(12).fill(0)]);
  // N and the patches reshape it: kept where it exists, zeros where new
  const eight = withNumber(given, "modes", 4);
  assert.deepEqual(eight.control.K, [given.control.K[0].slice(0, 8)]);
  const patched = addActuator(eight);
  assert.deepEqual(patched.control.K.map((r) => r.length), [8, 8]);
  assert.deepEqual(patched.control.K[1], new Array(8).fill(0));
  assert.deepEqual(removeActuator(patched, 0).control.K, eight.control.K);
  assert.equal(fitGain(paperScenario()).control, undefined);
  // shapes the controls cannot show
  assert.equal(unrenderable({ control: 3 }), "control");
  assert.equal(unrenderable({ control: { kind: "pid" } }), "control");
  assert.equal(unrenderable({ control: { kind: "gain", K: 5 } }), "control.K");
  assert.equal(unrenderable({ control: { kind: "lqr", input_weight: [1, 2] } }), null);
});

test("the feedback presets: without spillover, with spillover kept stable, and one mode pair fewer", () => {
  const stable = PRESETS.spillover_stable.make();
  const unstable = PRESETS.spillover_unstable.make();
  assert.equal(stable.simulation.plant_modes, 12);
  assert.equal(stable.modes, 4);
  assert.deepEqual({ ...unstable, modes: 4 }, stable, "they differ in N only");
  assert.equal(PRESETS.feedback.make().control.kind, "lqr");
});

test("mergeEdit: an edit comes back as the scenario set, with the edited fields changed", () => {
  const given = { modes: 8 };
  const before = completeScenario(given);
  // one field edited in the widget
  assert.deepEqual(mergeEdit(given, before, setPath(before, "beam.l0", 0.9)), { modes: 8, beam: { l0: 0.9 } });
  // a list is replaced whole; fields that are not touched stay as given (absent)
  const gauge = addSensor(before, "strain", 0.6);
  assert.deepEqual(mergeEdit(given, before, gauge), { modes: 8, sensors: gauge.sensors, observer: { gamma: [3, 1e-3] } });
  // a field the edit removes is removed
  const withLoop = { modes: 4, control: { kind: "lqr", state_weight: 10, input_weight: 1 } };
  const off = withControl(completeScenario(withLoop), "off");
  assert.deepEqual(mergeEdit(withLoop, completeScenario(withLoop), off), { modes: 4 });
  // an object switched to false and back to an object
  const noSim = withSimulation(before, false);
  assert.deepEqual(mergeEdit(given, before, noSim), { modes: 8, simulation: false });
  // nothing changed: the scenario as given
  assert.deepEqual(mergeEdit(given, before, clone(before)), given);
  // the merged scenario completes to what the widget shows
  const after = setPath(setPath(before, "beam.m", 0.05), "observer.gamma", [30]);
  assert.deepEqual(completeScenario(mergeEdit(given, before, after)), after);
});
