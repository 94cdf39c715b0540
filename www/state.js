// Scenario state of the widget: the paper preset written out in full, the
// presets, path-based editing, and the URL-hash encoding. Pure functions, no
// DOM: tested in node (tests/js/state.test.mjs).

/** The paper's section 7 setup, every field explicit (contract.md). */
export function paperScenario() {
  return {
    beam: { l: 1.875, l0: 1.4, E: 7.1e10, I: 1.6875e-10, rho: 0.5985, m: 0.045, kappa: 2630.0 },
    modes: 6,
    sensors: [{ kind: "displacement" }], // at l0, wherever l0 is moved
    actuators: [],
    observer: { gamma: [3.0] },
    input: { force: { kind: "sine", amplitude: 1.0, omega: 4.0, phase: 0.0 }, torques: [] },
    initial: { q: 0.1, p: 0.1, q_hat: 0.0, p_hat: 0.0 },
    simulation: { horizon: 20.0, samples: 2001, plant_modes: 6 },
  };
}

/** The presets of the widget, by id. */
export const PRESETS = {
  paper: { label: "Paper (section 7)", make: paperScenario },
  half: {
    label: "l0 = l/2: even modes unobservable",
    make() {
      const s = paperScenario();
      s.beam.l0 = s.beam.l / 2;
      return s;
    },
  },
  half_gauge: {
    label: "l0 = l/2 plus a strain gauge: observable again",
    make() {
      const s = PRESETS.half.make();
      s.sensors.push({ kind: "strain", at: 0.6 });
      s.observer.gamma.push(1e-3);
      return s;
    },
  },
  heavy: {
    label: "Heavy body (m = 5 kg)",
    make() {
      const s = paperScenario();
      s.beam.m = 5;
      return s;
    },
  },
  spillover: {
    label: "Spillover: observer 6 modes, plant 30",
    make() {
      const s = paperScenario();
      s.simulation.plant_modes = 30;
      return s;
    },
  },
  feedback: {
    label: "Feedback: LQR on the observer's estimate",
    make() {
      const s = paperScenario();
      s.observer.gamma = [3e5];
      s.control = { kind: "lqr", state_weight: 100, input_weight: 0.01 };
      return s;
    },
  },
  spillover_stable: {
    label: "Feedback with spillover: stays stable (N = 4, plant 12)",
    make() {
      const s = paperScenario();
      s.modes = 4;
      s.actuators = [{ kind: "piezo_patch", from: 0.2, to: 0.9 }];
      s.input.torques = [{ kind: "zero" }];
      s.observer.gamma = [3e5];
      s.control = { kind: "lqr", state_weight: 1e4, input_weight: 1e-4 };
      s.simulation.plant_modes = 12;
      return s;
    },
  },
  spillover_unstable: {
    label: "Feedback with spillover: destabilised (N = 2, plant 12)",
    make() {
      const s = PRESETS.spillover_stable.make();
      s.modes = 2;
      return s;
    },
  },
};

/** A deep copy of a JSON value. */
export function clone(value) {
  return JSON.parse(JSON.stringify(value));
}

/** Splits "sensors[1].at" into ["sensors", 1, "at"]. */
export function parsePath(path) {
  const parts = [];
  for (const piece of path.split(".")) {
    const match = /^([^[\]]+)((?:\[\d+\])*)$/.exec(piece);
    if (!match) throw new Error(`bad path ${path}`);
    parts.push(match[1]);
    for (const index of match[2].matchAll(/\[(\d+)\]/g)) parts.push(Number(index[1]));
  }
  return parts;
}

/** The value at a path, or undefined. */
export function getPath(object, path) {
  let value = object;
  for (const key of parsePath(path)) {
    if (value === undefined || value === null) return undefined;
    value = value[key];
  }
  return value;
}

/** A copy of `object` with the value at `path` replaced. */
export function setPath(object, path, value) {
  const copy = clone(object);
  const keys = parsePath(path);
  let target = copy;
  for (const key of keys.slice(0, -1)) target = target[key];
  target[keys[keys.length - 1]] = value;
  return copy;
}

/**
 * The control path an error message is about: the message starts with the
 * field ("sensors[0].at: must lie on the beam ..."); the longest prefix of it
 * that a control has wins, so "initial.q[3]" lands on "initial.q".
 */
export function fieldOfError(message, controlPaths) {
  const field = String(message).split(":")[0].trim();
  let candidate = field;
  for (;;) {
    if (controlPaths.includes(candidate)) return candidate;
    const shorter = candidate.replace(/(\[\d+\]|\.[^.[\]]+)$/, "");
    if (shorter === candidate || shorter === "") return null;
    candidate = shorter;
  }
}

/**
 * The URL hash as `key=value` entries (`#scenario=...&left=...`): one entry
 * per widget that keeps its scenario in the hash, each under its own key,
 * so that two widgets on one page do not overwrite each other.
 */
function hashEntries(hash) {
  const text = String(hash || "").replace(/^#/, "");
  if (!text) return [];
  return text.split("&").map((part) => {
    const at = part.indexOf("=");
    return at < 0 ? [part, ""] : [part.slice(0, at), part.slice(at + 1)];
  });
}

/**
 * The hash with `scenario` stored under `key` ("#scenario=<JSON,
 * URI-encoded>" for the default key), the other entries kept as they are.
 */
export function encodeHash(scenario, key = "scenario", hash = "") {
  const value = encodeURIComponent(JSON.stringify(scenario));
  const entries = hashEntries(hash).filter(([k]) => k !== key);
  entries.push([key, value]);
  return "#" + entries.map(([k, v]) => `${k}=${v}`).join("&");
}

/**
 * The scenario stored under `key` in a URL hash, or null when the hash
 * carries none. A value that is not a JSON object gives { error } so the
 * page can say so.
 */
export function decodeHash(hash, key = "scenario") {
  const entry = hashEntries(hash).find(([k]) => k === key);
  if (!entry) return null;
  let text;
  try {
    text = decodeURIComponent(entry[1]);
  } catch (e) {
    return { error: `the link's scenario is not valid (${e.message})` };
  }
  try {
    const value = JSON.parse(text);
    if (typeof value !== "object" || value === null || Array.isArray(value)) {
      return { error: "the link's scenario is not a JSON object" };
    }
    return { scenario: value };
  } catch (e) {
    return { error: `the link's scenario is not valid JSON (${e.message})` };
  }
}

/**
 * The small, fixed summary a notebook host reads back (contract.md,
 * "Notebook hosts"): the same numbers as the analysis. For a refused
 * scenario only `error` is set; the numbers are null, so that nothing old
 * passes for the current scenario.
 */
export function summaryOf(analysis, ms, error = "") {
  if (!analysis) return { eigenvalues: null, observability: null, observer: null, compute_ms: null, error };
  const o = analysis.observability;
  return {
    eigenvalues: [...analysis.eigenvalues],
    observability: { observable: o.observable, rank: o.rank, unobservable_modes: [...o.unobservable_modes] },
    observer: { slowest_decay_rate: analysis.observer.slowest_decay_rate, slowest_mode: analysis.observer.slowest_mode },
    compute_ms: ms,
    error,
  };
}

/**
 * A number edited at `path`, with what follows from it: the simulated plant
 * keeps at least the observer's modes, and follows N when it had N (no
 * spillover).
 */
export function withNumber(scenario, path, value) {
  const s = setPath(scenario, path, value);
  if (path === "modes" && s.simulation && typeof s.simulation === "object") {
    const plant = s.simulation.plant_modes;
    if (plant === undefined || plant === scenario.modes || plant < value) s.simulation.plant_modes = value;
  }
  return path === "modes" ? fitGain(s) : s;
}

/**
 * A given gain K reshaped to the scenario (one row per input, 2N columns):
 * rows and columns kept where they still exist, zeros where they are new.
 */
export function fitGain(scenario) {
  const c = scenario.control;
  if (!c || c.kind !== "gain" || !Array.isArray(c.K) || !Number.isInteger(scenario.modes) || scenario.modes < 1) return scenario;
  const inputs = 1 + scenario.actuators.length;
  const width = 2 * scenario.modes;
  c.K = Array.from({ length: inputs }, (_, i) => Array.from({ length: width }, (_, j) => (Array.isArray(c.K[i]) && typeof c.K[i][j] === "number" ? c.K[i][j] : 0)));
  return scenario;
}

/** The Kalman comparison's settings when it is switched on. */
const KALMAN_DEFAULTS = { process: 1, measurement: 1e-8, seed: 1 };

const isObject = (v) => typeof v === "object" && v !== null && !Array.isArray(v);
const SIGNAL_KINDS = ["zero", "sine", "step"];
const SENSOR_KINDS = ["displacement", "strain", "strain_patch"];
const CONTROL_KINDS = ["lqr", "gain"];

/** The LQR's weights when the feedback is switched on. */
export const LQR_DEFAULTS = { state_weight: 1, input_weight: 1 };

/**
 * The feedback switched off (kind "off"), to the LQR (its weights kept, or
 * the defaults) or to a given gain: `gain` (inputs x 2N) when its shape
 * fits, else zeros of the right shape.
 */
export function withControl(scenario, kind, gain) {
  const s = clone(scenario);
  const before = s.control;
  if (kind === "off") delete s.control;
  else if (kind === "lqr") {
    s.control = before && before.kind === "lqr" ? before : { kind: "lqr", ...LQR_DEFAULTS };
  } else {
    const inputs = 1 + s.actuators.length;
    const width = 2 * s.modes;
    const fits = Array.isArray(gain) && gain.length === inputs && gain.every((row) => Array.isArray(row) && row.length === width);
    s.control = { kind: "gain", K: fits ? clone(gain).map((row) => row.map((v) => Number(v.toPrecision(6)))) : Array.from({ length: inputs }, () => new Array(width).fill(0)) };
  }
  return s;
}

/**
 * Where a partial scenario has a shape the controls cannot show (a list
 * that is not a list, an item that is not an object of a known kind, ...):
 * its path, or null when the controls can show it. The core says what is
 * wrong (naming the field); this only decides whether the controls can
 * render the scenario at all.
 */
export function unrenderable(partial) {
  if (!isObject(partial)) return "scenario";
  for (const key of ["beam", "observer", "input", "initial", "design", "output"]) {
    if (partial[key] !== undefined && partial[key] !== null && !isObject(partial[key])) return key;
  }
  const numberOrList = (v) => v === undefined || v === null || typeof v === "number" || (Array.isArray(v) && v.every((x) => typeof x === "number"));
  if (partial.beam) for (const [k, v] of Object.entries(partial.beam)) if (v !== null && typeof v !== "number") return `beam.${k}`;
  if (partial.modes !== undefined && partial.modes !== null && typeof partial.modes !== "number") return "modes";
  for (const [key, kinds] of [["sensors", SENSOR_KINDS], ["actuators", ["piezo_patch"]]]) {
    const list = partial[key];
    if (list === undefined || list === null) continue;
    if (!Array.isArray(list)) return key;
    for (const [i, item] of list.entries()) if (!isObject(item) || !kinds.includes(item.kind)) return `${key}[${i}]`;
  }
  if (partial.observer && !numberOrList(partial.observer.gamma)) return "observer.gamma";
  if (partial.input) {
    const { force, torques } = partial.input;
    if (force !== undefined && force !== null && !(isObject(force) && SIGNAL_KINDS.includes(force.kind))) return "input.force";
    if (torques !== undefined && torques !== null) {
      if (!Array.isArray(torques)) return "input.torques";
      for (const [i, t] of torques.entries()) if (!(isObject(t) && SIGNAL_KINDS.includes(t.kind))) return `input.torques[${i}]`;
    }
  }
  if (partial.initial) for (const [k, v] of Object.entries(partial.initial)) if (!numberOrList(v)) return `initial.${k}`;
  const sim = partial.simulation;
  if (sim !== undefined && sim !== null && typeof sim !== "boolean" && !isObject(sim)) return "simulation";
  if (isObject(sim)) for (const [k, v] of Object.entries(sim)) if (k !== "field" && v !== null && typeof v !== "number") return `simulation.${k}`;
  if (partial.design && partial.design.kalman !== undefined && typeof partial.design.kalman !== "boolean" && !isObject(partial.design.kalman)) return "design.kalman";
  const control = partial.control;
  if (control !== undefined && control !== null) {
    if (!isObject(control) || !CONTROL_KINDS.includes(control.kind)) return "control";
    const w = control.input_weight;
    if (control.kind === "lqr" && !(numberOrList(w) && (control.state_weight === undefined || typeof control.state_weight === "number"))) return "control";
    if (control.kind === "gain" && control.K !== undefined && !(Array.isArray(control.K) && control.K.every((row) => Array.isArray(row)))) return "control.K";
  }
  return null;
}

/**
 * The full scenario the controls edit, from a partial one (a link, an
 * import, an embedding attribute, a notebook kernel) that the controls can
 * show ([`unrenderable`] is null): the paper preset where fields are
 * missing, one gamma per sensor, one torque per patch, a plant of at least
 * N modes. Every field it does not know is kept, at every level, so that
 * the core refuses it by name and nothing is dropped silently.
 */
export function completeScenario(partial) {
  const s = paperScenario();
  const p = clone(partial || {});
  for (const [key, value] of Object.entries(p)) {
    if (!(key in s) && key !== "design") s[key] = value;
  }
  if (p.beam) for (const [k, v] of Object.entries(p.beam)) if (v !== null) s.beam[k] = v;
  for (const key of ["modes", "sensors", "actuators"]) if (p[key] !== undefined && p[key] !== null) s[key] = p[key];
  if (p.initial) s.initial = { ...s.initial, ...p.initial };
  if (p.observer) {
    const { gamma, ...rest } = p.observer;
    Object.assign(s.observer, rest);
    if (gamma !== undefined && gamma !== null) s.observer.gamma = Array.isArray(gamma) ? gamma : s.sensors.map(() => gamma);
  }
  if (!(p.observer && Array.isArray(p.observer.gamma))) {
    const given = s.observer.gamma;
    s.observer.gamma = s.sensors.map((_, i) => (i < given.length ? given[i] : 3));
  }
  if (p.input) {
    const { force, torques, ...rest } = p.input;
    Object.assign(s.input, rest);
    if (force) s.input.force = force;
    if (torques) s.input.torques = torques;
  }
  while (s.input.torques.length < s.actuators.length) s.input.torques.push({ kind: "zero" });
  if (p.simulation === false) s.simulation = false;
  else {
    s.simulation = { ...s.simulation, ...(p.simulation && typeof p.simulation === "object" ? p.simulation : {}) };
    if (!(p.simulation && p.simulation.plant_modes)) s.simulation.plant_modes = Math.max(6, s.modes);
    delete s.simulation.field;
  }
  if (p.design) {
    const { kalman, tuning, placement, ...rest } = p.design;
    // the gain sweep and the placement map are the widget's own (requestFor)
    const design = { ...rest };
    if (kalman) design.kalman = kalman === true ? { ...KALMAN_DEFAULTS } : kalman;
    if (Object.keys(design).length) s.design = design;
  }
  if (p.output) {
    const { galerkin, shapes, modal_series, ...rest } = p.output;
    if (Object.keys(rest).length) s.output = rest;
  }
  return s;
}

/**
 * The scenario a kernel set (`given`, partial), with the edits the widget
 * made to it: `before` is the widget's full form of `given` (what it
 * showed), `after` the full form after the edits. What the edits changed is
 * written into `given` (objects merged key by key, any other value, a list
 * included, replaced whole; a field the edit removed is removed); what they
 * did not touch stays as it was given, so that a notebook reads back its own
 * scenario with the edited fields, not the widget's full form of it.
 */
export function mergeEdit(given, before, after) {
  if (!isObject(given) || !isObject(before) || !isObject(after)) return clone(after);
  const out = clone(given);
  for (const key of new Set([...Object.keys(before), ...Object.keys(after)])) {
    const [was, now] = [before[key], after[key]];
    if (JSON.stringify(was) === JSON.stringify(now)) continue;
    if (now === undefined) delete out[key];
    else if (isObject(was) && isObject(now)) out[key] = mergeEdit(isObject(given[key]) ? given[key] : {}, was, now);
    else out[key] = clone(now);
  }
  return out;
}

/** A copy of `object` without the value at `path` (a field the core does not know). */
export function withoutPath(object, path) {
  const copy = clone(object);
  const keys = parsePath(path);
  let target = copy;
  for (const key of keys.slice(0, -1)) {
    if (target === undefined || target === null) return copy;
    target = target[key];
  }
  if (target && typeof target === "object") {
    if (Array.isArray(target)) target.splice(keys[keys.length - 1], 1);
    else delete target[keys[keys.length - 1]];
  }
  return copy;
}

/** The field a refusal is about, when it says the field is unknown. */
export function unknownFieldOf(message) {
  const match = /^([^:]+): (unknown field|is not a field of kind)/.exec(String(message));
  return match ? match[1] : null;
}

/** The id of the preset `scenario` equals, or "custom". */
export function presetOf(scenario) {
  const text = JSON.stringify(scenario);
  for (const [id, p] of Object.entries(PRESETS)) if (JSON.stringify(completeScenario(p.make())) === text) return id;
  return "custom";
}

/**
 * A number as a field shows it: short and whole, in exponent notation
 * outside 1e-3 .. 1e5 ("7.1e10", not "71000000000"); the input reads it back
 * exactly (shortest round-trip digits).
 */
export function formatField(v) {
  if (typeof v !== "number" || !Number.isFinite(v)) return v === undefined || v === null ? "" : String(v);
  const a = Math.abs(v);
  if (v === 0 || (a >= 1e-3 && a < 1e5)) return String(v);
  return v.toExponential().replace("e+", "e");
}

/**
 * The value an arrow key moves a field to: integers by 1 (not below `min`),
 * other numbers by one unit of their second significant digit (0.045 ->
 * 0.046, 7.1e10 -> 7.2e10, 1.6875e-10 -> 1.7875e-10), not below `min`.
 */
export function stepped(value, direction, { integer = false, min } = {}) {
  let next;
  if (integer) next = Math.round(value) + direction;
  else {
    const a = Math.abs(value);
    const unit = a > 0 ? 10 ** (Math.floor(Math.log10(a)) - 1) : 0.01;
    next = Number((value + direction * unit).toPrecision(12));
  }
  return min !== undefined && next < min ? min : next;
}

/** The Kalman filter comparison switched on (default intensities) or off. */
export function withKalman(scenario, on) {
  const s = clone(scenario);
  if (on) s.design = { ...(s.design || {}), kalman: { ...KALMAN_DEFAULTS } };
  else if (s.design) {
    delete s.design.kalman;
    if (Object.keys(s.design).length === 0) delete s.design;
  }
  return s;
}

/** Adds a sensor (with its gamma) to a scenario, at `at` if given; returns the new scenario. */
export function addSensor(scenario, kind, at) {
  const s = clone(scenario);
  const l = s.beam.l;
  const sensor =
    at !== undefined && kind !== "strain_patch" ? { kind, at }
    : kind === "displacement" ? { kind }
      : kind === "strain" ? { kind, at: Number((0.32 * l).toFixed(4)) }
        : { kind: "strain_patch", from: Number((0.1 * l).toFixed(4)), to: Number((0.2 * l).toFixed(4)) };
  s.sensors.push(sensor);
  s.observer.gamma.push(kind === "displacement" ? 3 : 1e-3);
  return s;
}

export function removeSensor(scenario, index) {
  const s = clone(scenario);
  s.sensors.splice(index, 1);
  s.observer.gamma.splice(index, 1);
  return s;
}

export function addActuator(scenario) {
  const s = clone(scenario);
  const l = s.beam.l;
  s.actuators.push({ kind: "piezo_patch", from: Number((0.16 * l).toFixed(4)), to: Number((0.27 * l).toFixed(4)) });
  s.input.torques.push({ kind: "zero" });
  if (s.control && Array.isArray(s.control.input_weight)) s.control.input_weight.push(s.control.input_weight[0]);
  return fitGain(s);
}

export function removeActuator(scenario, index) {
  const s = clone(scenario);
  s.actuators.splice(index, 1);
  s.input.torques.splice(index, 1);
  if (s.control && Array.isArray(s.control.input_weight)) s.control.input_weight.splice(index + 1, 1);
  if (s.control && s.control.kind === "gain" && Array.isArray(s.control.K)) s.control.K.splice(index + 1, 1);
  return fitGain(s);
}

/** A signal of the given kind, keeping what carries over. */
export function signalOfKind(signal, kind) {
  const amplitude = signal && signal.amplitude !== undefined ? signal.amplitude : 1;
  if (kind === "zero") return { kind };
  if (kind === "sine") return { kind, amplitude, omega: (signal && signal.omega) || 4, phase: (signal && signal.phase) || 0 };
  return { kind: "step", amplitude, at: (signal && signal.at) || 0 };
}

/** The widget computes the gain sweep and the placement map up to this many modes. */
export const DESIGN_AIDS_MODES = 40;

/**
 * What the widget asks the core for besides the scenario: mode shapes for
 * the plot and, for the animation, a deflection field of at most ~400
 * frames on 101 points.
 */
export function requestFor(scenario) {
  const s = clone(scenario);
  s.output = { ...(s.output || {}), galerkin: false, shapes: 161 };
  // the design aids, while they stay cheap
  if ((Number(s.modes) || 0) <= DESIGN_AIDS_MODES) s.design = { tuning: { points: 120 }, placement: { points: 200 }, ...(s.design || {}) };
  // long runs: the page draws the error measures, not the modal coordinates
  if (s.simulation && (Number(s.simulation.samples) || 0) * (Number(s.simulation.plant_modes) || 0) > 2e6) s.output.modal_series = false;
  if (s.simulation && typeof s.simulation === "object") {
    const samples = Number(s.simulation.samples) || 2001;
    s.simulation.field = { points: 81, every: Math.max(1, Math.ceil(samples / 400)) };
  }
  return s;
}

/**
 * The simulation switched on (the paper's horizon and samples, a plant of
 * the observer's N modes, or `settings` kept from before) or off.
 */
export function withSimulation(scenario, on, settings) {
  const s = clone(scenario);
  s.simulation = on ? { horizon: 20, samples: 2001, ...(settings || {}), plant_modes: Math.max(Number(s.modes) || 1, (settings && settings.plant_modes) || 0) } : false;
  return s;
}
