// Edits of the scenario the widget holds, with what follows from each (a
// plant of at least N modes, a gain reshaped, one gamma per sensor, one
// torque per patch). Pure functions on copies, no DOM.
import { clone, setPath } from "./paths.js";

/**
 * A number edited at `path`, with what follows from it: the simulated plant
 * keeps at least the observer's modes; it follows N when it had N and the
 * feedback is off (no spillover asked for), and stays as it is once the
 * user set it apart from N or the feedback is on (so that fewer observer
 * modes leave the plant's modes as spillover, the question feedback asks).
 */
export function withNumber(scenario, path, value) {
  if (path.startsWith("beam.damping.")) return withDamping(scenario, path.slice("beam.damping.".length), value);
  const s = setPath(scenario, path, value);
  if (path === "modes" && s.simulation && typeof s.simulation === "object") {
    const plant = s.simulation.plant_modes;
    const follows = plant === scenario.modes && !scenario.control;
    if (plant === undefined || follows || plant < value) s.simulation.plant_modes = value;
  }
  return path === "modes" ? fitGain(s) : s;
}

/**
 * Rayleigh damping's alpha or beta set (undefined: removed); with neither
 * left, beam.damping goes (the undamped beam, as the paper's).
 */
export function withDamping(scenario, key, value) {
  const s = clone(scenario);
  const damping = { ...(s.beam.damping || {}) };
  if (value === undefined) delete damping[key];
  else damping[key] = value;
  if (Object.keys(damping).length) s.beam.damping = damping;
  else delete s.beam.damping;
  return s;
}

/**
 * The damping that gives mode 1 the ratio zeta, from its frequency omega1
 * (zeta_1 = (alpha / omega1 + beta omega1) / 2): the given alpha and beta
 * scaled together; from none, beta alone (stiffness-proportional, the
 * Kelvin-Voigt material damping of a beam: the higher modes damped more).
 */
export function withFirstModeDamping(scenario, zeta, omega1) {
  const d = scenario.beam.damping || {};
  const [alpha, beta] = [d.alpha || 0, d.beta || 0];
  const now = (alpha / omega1 + beta * omega1) / 2;
  const s = clone(scenario);
  if (zeta === 0) delete s.beam.damping;
  else if (now > 0) s.beam.damping = { alpha: round(alpha * (zeta / now)), beta: round(beta * (zeta / now)) };
  else s.beam.damping = { alpha: 0, beta: round((2 * zeta) / omega1) };
  return s;
}

const round = (v) => Number(v.toPrecision(6));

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
export const KALMAN_DEFAULTS = { process: 1, measurement: 1e-8, seed: 1 };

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

/**
 * The simulation switched on (the paper's horizon and samples, a plant of
 * the observer's N modes, or `settings` kept from before) or off.
 */
export function withSimulation(scenario, on, settings) {
  const s = clone(scenario);
  s.simulation = on ? { horizon: 20, samples: 2001, ...(settings || {}), plant_modes: Math.max(Number(s.modes) || 1, (settings && settings.plant_modes) || 0) } : false;
  return s;
}
