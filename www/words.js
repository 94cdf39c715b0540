// What the widget says about its numbers, so that the words agree with the
// table and the figures: which bare-beam mode a node mode is, why the
// slowest mode is slow (typeset), whether a rate can be seen within the
// horizon at all and which horizon shows it. Pure functions, no DOM.

import { formatValue } from "./scale.js";

/**
 * The bare beam's mode number n of a node mode (W = sin(n pi x / l),
 * lambda = (n pi / l)^4 EI / rho), or null for a coupled mode.
 */
export function bareMode(mode, beam) {
  if (mode.kind !== "node") return null;
  const n = Math.round(((mode.lambda * beam.rho) / (beam.E * beam.I)) ** 0.25 * (beam.l / Math.PI));
  return n >= 1 ? n : null;
}

/** "4 (sin 4πx/l)" for a node mode, "4" for a coupled one. */
export function modeLabel(mode, beam) {
  const n = bareMode(mode, beam);
  return n === null ? String(mode.index) : `${mode.index} (${sine(n)})`;
}

/** "sin πx/l", "sin 2πx/l". */
export function sine(n) {
  return `sin ${n === 1 ? "" : n}πx/l`;
}

/** A length in m, mm or µm, whichever reads best. */
export function formatLength(metres) {
  const a = Math.abs(metres);
  if (a >= 0.1 || a === 0) return `${formatValue(metres)} m`;
  if (a >= 1e-4) return `${formatValue(metres * 1e3)} mm`;
  return `${formatValue(metres * 1e6)} µm`;
}

/**
 * Why the slowest mode is slow (the sweep's `why`), typeset: its rate, the
 * weak-gain estimate Σ γₛ c²ₛⱼ / (2λⱼ), the margin and each point sensor's
 * distance from the mode's nearest node.
 */
export function whyText(why, scenario) {
  if (why.rate === 0) return `Mode ${why.mode} is not observed: no sensor sees it, so its error does not decay at all.`;
  const parts = [
    `Mode ${why.mode} decays slowest, at ${formatValue(why.rate)} 1/s (the weak-gain estimate Σₛ γₛ c²ₛⱼ / (2λⱼ) gives ${formatValue(why.rate_estimate)} 1/s)`,
    `the sensors see it with margin ${formatValue(Math.max(...why.margin))}`,
  ];
  why.nearest_node.forEach((d, s) => {
    const sensor = scenario.sensors[s];
    if (d === null || !sensor) return;
    const at = sensor.at === undefined ? scenario.beam.l0 : sensor.at;
    parts.push(`sensor ${s + 1} at x = ${formatValue(at)} m is ${formatLength(d)} from a node of mode ${why.mode}`);
  });
  return `${parts.join("; ")}.`;
}

/** Energies grow or fall as exp(2 rate t): below this change over T a curve looks flat. */
export const VISIBLE_CHANGE = 0.1;

/**
 * Whether an energy decaying (rate > 0) or growing (rate < 0) at |rate|
 * changes visibly within `horizon`: null when it does (or rate is 0), else
 * {change} the fraction it changes by over T.
 */
export function tooSlowToSee(rate, horizon) {
  if (!(Math.abs(rate) > 0) || !(horizon > 0)) return null;
  const change = Math.expm1(2 * Math.abs(rate) * horizon);
  return change < VISIBLE_CHANGE ? { change } : null;
}

/** The simulation's limits (src/scenario/read.rs): phase over the horizon and per sample. */
export const MAX_PHASE = 1e12;
export const MAX_PHASE_STEP = 1e6;
/** At most this many samples are offered with a longer horizon. */
export const MAX_OFFERED_SAMPLES = 20001;

/**
 * The horizon over which an energy at |rate| changes tenfold, two
 * significant digits, with the samples the exact propagation needs for it
 * (the fastest simulated mode at most 1e6 rad per sample, bounded as the
 * core bounds it: the bare beam's next mode or the body's kappa/m), or
 * {horizon, feasible: false} when no simulation can show it.
 */
export function horizonToSee(rate, scenario) {
  const horizon = Number((Math.log(10) / (2 * Math.abs(rate))).toPrecision(2));
  const { beam, simulation } = scenario;
  const plant = (simulation && simulation.plant_modes) || scenario.modes;
  const bare = ((plant + 1) * Math.PI / beam.l) ** 4 * (beam.E * beam.I) / beam.rho;
  const body = beam.m > 0 ? beam.kappa / beam.m : 0;
  let omega = Math.sqrt(Math.max(bare, body));
  for (const signal of [scenario.input.force, ...(scenario.input.torques || [])]) if (signal && signal.kind === "sine") omega = Math.max(omega, signal.omega);
  const samples = Math.max((simulation && simulation.samples) || 2001, Math.ceil((omega * horizon) / MAX_PHASE_STEP) + 2);
  const feasible = Number.isFinite(horizon) && omega * horizon <= MAX_PHASE && samples <= MAX_OFFERED_SAMPLES;
  return { horizon, samples, feasible };
}

/** Two significant digits: "0.52", "5.2e-4", "8.9e+6". */
export function formatShort(v) {
  const a = Math.abs(v);
  return a !== 0 && (a >= 1e4 || a < 1e-3) ? v.toExponential(1) : String(Number(v.toPrecision(2)));
}

/** "20 s", "1.8e+5 s (2.1 days)". */
export function formatDuration(seconds) {
  const days = seconds / 86400;
  const plain = `${formatShort(seconds)} s`;
  if (days >= 365 * 2) return `${plain} (${formatShort(days / 365.25)} years)`;
  if (days >= 1) return `${plain} (${formatShort(days)} days)`;
  if (seconds >= 3600) return `${plain} (${formatShort(seconds / 3600)} h)`;
  return plain;
}

/** The loop's verdict in words: "stable, slowest decay 0.5 1/s". */
export function loopWords(control) {
  const rate = control.slowest_decay_rate;
  const verdict = control.verdict === "marginal" ? (control.rounding > 0 ? "marginal within rounding" : "marginal") : control.stable ? "stable" : "not stable";
  return `${verdict}, ${rate >= 0 ? "slowest decay" : "growth"} ${formatValue(Math.abs(rate))} 1/s`;
}
