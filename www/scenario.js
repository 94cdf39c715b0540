// The scenario the widget shows: completed from a partial one (a link, an
// import, an attribute, a kernel), whether the form can show it at all,
// an edit merged back into the scenario a kernel set, and what the widget
// asks the core for besides; the paper preset written out in full is its
// default. Pure functions, no DOM.
import { KALMAN_DEFAULTS } from "./edits.js";
import { clone } from "./paths.js";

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

const isObject = (v) => typeof v === "object" && v !== null && !Array.isArray(v);

const SIGNAL_KINDS = ["zero", "sine", "step"];

const SENSOR_KINDS = ["displacement", "strain", "strain_patch"];

const CONTROL_KINDS = ["lqr", "gain"];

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
  if (partial.beam) {
    for (const [k, v] of Object.entries(partial.beam)) {
      if (k === "damping" && v !== null) {
        if (!isObject(v)) return "beam.damping";
        for (const [d, x] of Object.entries(v)) if (x !== null && typeof x !== "number") return `beam.damping.${d}`;
      } else if (v !== null && typeof v !== "number") return `beam.${k}`;
    }
  }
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
  // the Bode figure's, unless the scenario has its own (or false)
  if (s.frequency === undefined || s.frequency === null) {
    const pairs = (Array.isArray(s.sensors) ? s.sensors.length : 1) * (1 + (Array.isArray(s.actuators) ? s.actuators.length : 0));
    if (pairs <= BODE_PAIRS) s.frequency = bodeRange(s.beam, s.modes);
  }
  return s;
}

/** The widget asks for the frequency response up to this many sensor/input pairs. */
export const BODE_PAIRS = 64;

/**
 * The Bode figure's grid: 400 log-spaced points over whole decades from
 * below the first resonance to well above the first one the N-mode model
 * leaves out, placed by the bare beam's omega_n = (n pi / l)^2 sqrt(EI/rho)
 * (an axis range, not a result: the core finds the resonances); the
 * contract's default 1 to 1e4 rad/s where the beam's fields are not
 * numbers yet (the core names them).
 */
export function bodeRange(beam, modes) {
  const b = beam || {};
  const n = Number.isInteger(modes) && modes > 0 ? modes : 6;
  const omega = (k) => (k * Math.PI / b.l) ** 2 * Math.sqrt((b.E * b.I) / b.rho);
  const [low, high] = [omega(1) / 3, 10 * omega(n + 1)];
  const physical = [b.l, b.E, b.I, b.rho].every((v) => typeof v === "number" && v > 0);
  if (!(physical && low > 0 && high > low && Number.isFinite(high))) return { from: 1, to: 1e4, points: 400 };
  return { from: 10 ** Math.floor(Math.log10(low)), to: 10 ** Math.ceil(Math.log10(high)), points: 400 };
}
