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
  return s;
}

/** The Kalman comparison's settings when it is switched on. */
const KALMAN_DEFAULTS = { process: 1, measurement: 1e-8, seed: 1 };

/**
 * The full scenario the controls edit, from a partial one (a link, an
 * import, an embedding attribute): the paper preset where fields are
 * missing, one gamma per sensor, one torque per patch, a plant of at least
 * N modes, and of the design aids only the Kalman comparison (the others are
 * asked for by `requestFor`).
 */
export function completeScenario(partial) {
  const s = paperScenario();
  const p = clone(partial || {});
  if (p.beam) Object.assign(s.beam, p.beam);
  for (const key of ["modes", "sensors", "actuators"]) if (p[key] !== undefined) s[key] = p[key];
  if (p.initial) s.initial = { ...s.initial, ...p.initial };
  if (p.observer && p.observer.gamma !== undefined) {
    s.observer.gamma = Array.isArray(p.observer.gamma) ? p.observer.gamma : s.sensors.map(() => p.observer.gamma);
  } else s.observer.gamma = s.sensors.map((_, i) => (i < s.observer.gamma.length ? s.observer.gamma[i] : 3));
  if (p.input) {
    if (p.input.force) s.input.force = p.input.force;
    if (p.input.torques) s.input.torques = p.input.torques;
  }
  while (s.input.torques.length < s.actuators.length) s.input.torques.push({ kind: "zero" });
  if (p.simulation === false) s.simulation = false;
  else {
    s.simulation = { ...s.simulation, ...(typeof p.simulation === "object" ? p.simulation : {}) };
    if (!(p.simulation && p.simulation.plant_modes)) s.simulation.plant_modes = Math.max(6, s.modes);
    delete s.simulation.field;
  }
  if (p.design && p.design.kalman) s.design = { kalman: p.design.kalman === true ? { ...KALMAN_DEFAULTS } : p.design.kalman };
  return s;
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
  return s;
}

export function removeActuator(scenario, index) {
  const s = clone(scenario);
  s.actuators.splice(index, 1);
  s.input.torques.splice(index, 1);
  return s;
}

/** A signal of the given kind, keeping what carries over. */
export function signalOfKind(signal, kind) {
  const amplitude = signal && signal.amplitude !== undefined ? signal.amplitude : 1;
  if (kind === "zero") return { kind };
  if (kind === "sine") return { kind, amplitude, omega: (signal && signal.omega) || 4, phase: (signal && signal.phase) || 0 };
  return { kind: "step", amplitude, at: (signal && signal.at) || 0 };
}

/**
 * What the widget asks the core for besides the scenario: mode shapes for
 * the plot and, for the animation, a deflection field of at most ~400
 * frames on 101 points.
 */
export function requestFor(scenario) {
  const s = clone(scenario);
  s.output = { galerkin: false, shapes: 161 };
  // the design aids, while they stay cheap
  if ((Number(s.modes) || 0) <= 40) s.design = { ...(s.design || {}), tuning: { points: 120 }, placement: { points: 200 } };
  // long runs: the page draws the error measures, not the modal coordinates
  if (s.simulation && (Number(s.simulation.samples) || 0) * (Number(s.simulation.plant_modes) || 0) > 2e6) s.output.modal_series = false;
  if (s.simulation && typeof s.simulation === "object") {
    const samples = Number(s.simulation.samples) || 2001;
    s.simulation.field = { points: 81, every: Math.max(1, Math.ceil(samples / 400)) };
  }
  return s;
}
