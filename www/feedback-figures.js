// The figures of observer-based feedback (`control`): the plant's energy
// with and without the feedback (in J, as Fig. 1's), the whole loop's
// eigenvalues in the complex plane (the open-loop plant's ±iω_j, the closed
// loop's, the spillover modes highlighted and numbered), and the verdict:
// stable or not, the slowest rate, the spillover modes by name. Always
// shown: with the feedback off, the open loop (the plant's own energy and
// eigenvalues, the observer's error eigenvalues) and how to switch it on;
// where the loop's growth or decay is too slow to see within T, the energy
// figure says so and offers the horizon that shows it.

import { COLORS, Plot } from "./plot.js";
import { formatValue, symlog as signedLog } from "./scale.js";
import { nearestIndices, thinned } from "./points.js";
import { element } from "./dom.js";
import { NO_SIMULATION } from "./estimate-figures.js";
import { HorizonNote } from "./horizon-note.js";

const SPILLOVER = "spill";

/** Spillover modes numbered in the figure at most: the ones that moved
 * furthest right (fewer where their numbers would overlap). */
export const TAGGED = 10;

/** From this many eigenvalues in the upper half plane on, the figure draws
 * one per cell of its grid (and every one right of its open-loop value). */
export const THIN_FROM = 1000;

/** Where the feedback is switched on, said with the figures that need it. */
export const FEEDBACK_OFF = "feedback is off: switch on the LQR in Control (or follow “Try this”, step 4)";

/** "mode 5", "modes 5, 6 and 9", or for many "57 modes (4, 8, …, 398)";
 * `kind` goes before "mode(s)" ("plant modes 5 and 6"). */
export function modeList(modes, kind = "") {
  const noun = (plural) => `${kind ? `${kind} ` : ""}mode${plural ? "s" : ""}`;
  if (modes.length === 1) return `${noun(false)} ${modes[0]}`;
  if (modes.length > 12) return `${modes.length} ${noun(true)} (${modes.slice(0, 8).join(", ")}, …, ${modes[modes.length - 1]})`;
  return `${noun(true)} ${modes.slice(0, -1).join(", ")} and ${modes[modes.length - 1]}`;
}

/** The verdict on the loop, one paragraph. */
export function verdictOf(analysis) {
  const c = analysis.control;
  const n = analysis.observer.error_eigenvalues.length / 2;
  const plant = (c.closed_loop_eigenvalues.length - 2 * n) / 2;
  const rate = formatValue(Math.abs(c.slowest_decay_rate));
  const parts = [];
  if (c.stable) parts.push(`Stable: every one of the loop's ${c.closed_loop_eigenvalues.length} eigenvalues has Re < 0; the slowest decays at ${rate} 1/s.`);
  else if (c.verdict === "unstable") parts.push(`Unstable: the loop grows at ${rate} 1/s.`);
  else if (c.rounding > 0) parts.push(`Marginal within rounding: an eigenvalue's real part is within ${formatValue(c.rounding)} 1/s of 0, the rounding of the dense decomposition, which cannot tell its side.`);
  else parts.push("Marginal: an eigenvalue stays on the imaginary axis (not asymptotically stable).");
  if (c.spillover_modes.length) {
    const worst = c.spillover_modes.reduce((a, b) => (b.shift > a.shift ? b : a));
    const numbered = c.spillover_modes.length > TAGGED ? "those that moved furthest numbered in the figure" : "numbered in the figure";
    parts.push(`Spillover destabilises ${modeList(c.spillover_modes.map((m) => m.mode), "plant")} beyond the observer's N = ${n} (✕, ${numbered}; the worst, mode ${worst.mode}, moved right to Re = +${formatValue(worst.shift)} 1/s).`);
  } else if (plant > n) parts.push(`Spillover: the plant's modes ${n + 1}–${plant}, which the observer does not model, all stay in the left half plane or on the axis.`);
  // the loop no faster than the observer: the feedback acts on an estimate that has not converged
  const o = analysis.observer;
  if (c.slowest_decay_rate > 0 && Math.abs(c.slowest_decay_rate - o.slowest_decay_rate) <= 1e-6 * o.slowest_decay_rate + 1e-15) {
    parts.push(`The loop is only as fast as the observer: its slowest eigenvalue is the observer's error in mode ${o.slowest_mode} (${formatValue(o.slowest_decay_rate)} 1/s). u = u_ext − K ẑ acts on the estimate ẑ, which converges no faster; a faster observer (Use best γ by Fig. 1, or step 3 of Try this) lets the feedback act.`);
  }
  if (c.uncontrollable_modes.length) parts.push(`No input moves ${modeList(c.uncontrollable_modes)}: the feedback leaves ${c.uncontrollable_modes.length > 1 ? "them" : "it"} undamped.`);
  parts.push(c.method === "given" ? "K is the gain given." : `K is the LQR gain (Riccati residual ${c.residual.toExponential(1)}, ${c.method === "secular" ? "secular equation" : "matrix sign function"}).`);
  return parts.join(" ");
}

/** ½ Σ (λⱼqⱼ² + pⱼ²) at each sample over the modes with a known λ (J; feedback off). */
export function openLoopEnergy(analysis) {
  const s = analysis.simulation;
  const modes = Math.min(s.q.length, analysis.modes.length);
  const out = new Float64Array(s.t.length);
  for (let j = 0; j < modes; j++) {
    const [lambda, q, p] = [analysis.modes[j].lambda, s.q[j], s.p[j]];
    for (let k = 0; k < out.length; k++) out[k] += 0.5 * (lambda * q[k] * q[k] + p[k] * p[k]);
  }
  return { energy: out, modes, plant: s.q.length };
}

const half = (values) => Float64Array.from(values, (v) => 0.5 * v);

/**
 * The plant's mechanical energy ½ Σ (λⱼqⱼ² + pⱼ²) in J (the modes have unit
 * H-norm, so this is the beam's and the body's kinetic and elastic energy),
 * with and without feedback, on a log axis.
 */
export class ControlEnergyPlot {
  constructor(container, onExport, onHorizon) {
    this.plot = new Plot(container, {
      title: "Plant energy with and without feedback", name: "control-energy", xLabel: "t (s)", yLabel: "energy ½Σ(λⱼqⱼ² + pⱼ²) (J)",
      x: { symbol: "t", unit: "s" }, y: { symbol: "energy", unit: "J", scale: "log", toggle: true }, onExport,
    });
    this.note = new HorizonNote(container, "loop-slow", onHorizon);
  }

  show(analysis, scenario) {
    const c = analysis.control;
    const s = analysis.simulation;
    this.note.hide();
    if (!s) return this.plot.empty(NO_SIMULATION);
    if (!c) {
      if (!s.q.length) return this.plot.empty(FEEDBACK_OFF);
      const open = openLoopEnergy(analysis);
      const of = open.plant > open.modes ? ` (modes 1–${open.modes} of ${open.plant})` : "";
      this.plot.set({ series: [{ label: `without feedback${of}; ${FEEDBACK_OFF}`, symbol: "energy", x: s.t, y: open.energy, color: COLORS[8] }] });
      this.plot.describe(`Feedback is off: the plant's energy${of} goes from ${formatValue(open.energy[0])} J to ${formatValue(open.energy[open.energy.length - 1])} J.`);
      return;
    }
    const [energy, without] = [half(s.energy), half(s.open_loop_energy)];
    this.plot.set({
      series: [
        { label: "without feedback", symbol: "energy", x: s.t, y: without, color: COLORS[8], dash: [6, 3] },
        { label: "with feedback u = u_ext − K ẑ", symbol: "energy", x: s.t, y: energy, color: c.stable ? COLORS[0] : SPILLOVER, width: 2 },
      ],
    });
    this.note.show("the plant's energy", c.slowest_decay_rate, scenario);
    const k = s.t.length - 1;
    this.plot.describe(`Plant energy over ${s.t[k]} s: from ${formatValue(energy[0])} J to ${formatValue(energy[k])} J with feedback, ${formatValue(without[k])} J without.`);
  }
}

/** The open loop's eigenvalues of the model's modes: −ζω ± iω√(1−ζ²) (±iω undamped). */
function modeEigenvalues(modes) {
  return modes.map((m) => {
    const z = m.zeta || 0;
    return z < 1 ? [-z * m.omega, m.omega * Math.sqrt(1 - z * z)] : [-m.omega * (z - Math.sqrt(z * z - 1)), 0];
  });
}

/**
 * Each closed-loop eigenvalue's name: the open-loop eigenvalue it is
 * closest to ("plant mode 3", "observer, mode 2"): the open loop lists ±iω_j
 * per plant mode, then the observer's error eigenvalues two per mode.
 */
export function loopNames(closed, open, plantModes, nearest = nearestIndices(closed, open)) {
  return nearest.map((best) => {
    const mode = Math.floor(best / 2) + 1;
    return best < 2 * plantModes ? `near plant mode ${mode}` : `near observer mode ${mode - plantModes}`;
  });
}

/**
 * What the closed-loop figure draws of the loop's eigenvalues (upper half
 * plane) and of the open loop's: all of them up to THIN_FROM; beyond, one
 * per cell of a grid over the figure (x through the axis's transform) and
 * every closed-loop eigenvalue right of its nearest open-loop one, so that
 * thinning never hides a mode the loop moved towards instability.
 */
export function drawnEigenvalues(upper, open, allOpen, tx) {
  const nearest = nearestIndices(upper, allOpen);
  const movedRight = (k) => upper[k][0] > allOpen[nearest[k]][0];
  const all = (values) => values.map((_, k) => k);
  return {
    nearest,
    closed: upper.length > THIN_FROM ? thinned(upper, { keep: movedRight, tx }) : all(upper),
    open: open.length > THIN_FROM ? thinned(open, { tx }) : all(open),
  };
}

/**
 * The loop's eigenvalues with Im >= 0 (the others mirror them): the
 * open loop's (K = 0: the plant's iω_j on the axis and the observer's error
 * eigenvalues, dashes), the closed loop's (dots), the spillover modes'
 * (numbered, in the spillover colour). Re s is on a signed log axis by
 * default: a spillover mode moves right by a hundredth of what the damped
 * modes move left, and only a log axis shows both; it spans every
 * eigenvalue. On the linear axis the view spans the oscillatory
 * eigenvalues, and real ones further left are counted in the text (zoom
 * out to see them). With the feedback off: the open loop alone.
 */
export class ClosedLoopPlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Closed-loop eigenvalues (upper half plane)", name: "closed-loop", xLabel: "Re s (1/s)", yLabel: "Im s (rad/s)",
      x: { symbol: "Re s", unit: "1/s", scale: "symlog", toggle: true }, y: { symbol: "Im s", unit: "rad/s" }, onExport,
      onScale: () => this.analysis && this.show(this.analysis),
    });
    this.text = element("p", { class: "bo-why", "data-role": "control-verdict", "aria-live": "polite" });
    container.append(this.text);
    this.analysis = null;
  }

  show(analysis) {
    const c = analysis.control;
    this.analysis = analysis;
    const symlog = this.plot.types.x === "symlog";
    if (!c) {
      const plant = modeEigenvalues(analysis.modes);
      const error = analysis.observer.error_eigenvalues.filter(([, im]) => im >= 0);
      const all = plant.concat(error);
      this.plot.set({
        series: [
          { label: "plant ±iωⱼ (model's modes)", x: plant.map(([re]) => re), y: plant.map(([, im]) => im), names: analysis.modes.map((m) => `plant mode ${m.index}`), mode: "points", marker: "dash", color: COLORS[8] },
          { label: "observer error", x: error.map(([re]) => re), y: error.map(([, im]) => im), names: error.map((_, k) => `observer mode ${k + 1}`), mode: "points", marker: "ring", color: COLORS[0] },
        ],
        vlines: [{ x: 0, color: "ref" }],
        xRange: this.range(all),
        xPad: 0.06,
        constant: { x: linearPart(all.map(([re]) => re)) },
      });
      this.text.textContent = `Open loop: ${FEEDBACK_OFF}. Without feedback the plant keeps its eigenvalues (on the axis, undamped) and the observer's error decays at its own rates, the slowest at ${formatValue(analysis.observer.slowest_decay_rate)} 1/s.`;
      this.plot.describe(this.text.textContent);
      return;
    }
    const plantModes = c.open_loop_eigenvalues.length / 2 - analysis.modes.length;
    const open = c.open_loop_eigenvalues.filter(([, im]) => im >= 0);
    const upper = c.closed_loop_eigenvalues.filter(([, im]) => im >= 0);
    // the spillover modes furthest right first: their tags win where tags would overlap
    const spilling = [...c.spillover_modes].sort((a, b) => b.shift - a.shift);
    const spilled = spilling.map((m) => m.closed_loop);
    const oscillatory = upper.filter(([, im]) => im > 0);
    const shown = symlog || !oscillatory.length ? upper : oscillatory;
    const [left, right] = this.range(shown);
    const pad = 0.08 * (right - left || 1);
    const beyond = symlog ? 0 : upper.filter(([re]) => re < left - pad).length;
    const constant = linearPart(upper.map(([re]) => re));
    const drawn = drawnEigenvalues(upper, open, c.open_loop_eigenvalues, symlog ? signedLog(constant).forward : (v) => v);
    const pick = (values, indices) => indices.map((k) => values[k]);
    const [closedShown, openShown] = [pick(upper, drawn.closed), pick(open, drawn.open)];
    const names = loopNames(closedShown, c.open_loop_eigenvalues, plantModes, pick(drawn.nearest, drawn.closed));
    this.plot.set({
      series: [
        { label: "open loop (K = 0)", x: openShown.map(([re]) => re), y: openShown.map(([, im]) => im), mode: "points", marker: "dash", color: COLORS[8] },
        { label: "closed loop", x: closedShown.map(([re]) => re), y: closedShown.map(([, im]) => im), names, mode: "points", color: COLORS[0] },
        ...(spilled.length ? [{
          label: "spillover (moved right)", x: spilled.map(([re]) => re), y: spilled.map(([, im]) => im), mode: "points", marker: "cross", color: SPILLOVER, width: 2,
          names: spilling.map((m) => `plant mode ${m.mode}`), tags: spilling.map((m, k) => (k < TAGGED ? String(m.mode) : "")),
        }] : []),
      ],
      vlines: [{ x: 0, color: "ref" }],
      xRange: [left, right],
      xPad: 0.06,
      constant: { x: constant },
    });
    const thin = drawn.closed.length < upper.length
      ? ` The figure draws ${drawn.closed.length} of the ${upper.length} eigenvalues with Im ≥ 0: one per cell of a fine grid over it, and every one right of its open-loop value (zoom shows only these).`
      : "";
    this.text.textContent = verdictOf(analysis) + (beyond ? ` ${beyond} real eigenvalue${beyond > 1 ? "s lie" : " lies"} further left, outside the view (zoom out).` : "") + thin;
    this.plot.describe(this.text.textContent);
  }

  /** The Re range of the values (0 included). */
  range(values) {
    const res = values.map(([re]) => re);
    return [Math.min(...res, 0), Math.max(...res, 0)];
  }
}

/**
 * The linear part ±c of the signed log Re axis: the smallest |Re| of an
 * eigenvalue off the axis (so that the closest one to the axis, often a
 * spillover mode, stands clear of it), at least 1e-9 of the largest.
 */
export function linearPart(res) {
  const sizes = res.map(Math.abs).filter((a) => a > 0 && Number.isFinite(a));
  if (!sizes.length) return 1;
  const largest = Math.max(...sizes);
  return Math.max(Math.min(...sizes), 1e-9 * largest);
}
