// The figures of observer-based feedback (`control`): the plant's energy
// with and without the feedback, the whole loop's eigenvalues in the
// complex plane (the open-loop plant's ±iω_j, the closed loop's, the
// spillover modes highlighted), and the verdict: stable or not, the
// slowest rate, the spillover modes by name. Hidden while the feedback is
// off; each says why when it has nothing current to show.

import { COLORS, Plot } from "./plot.js";
import { formatValue } from "./scale.js";
import { element } from "./dom.js";
import { NO_SIMULATION } from "./estimate-figures.js";

const SPILLOVER = "spill";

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
  else if (c.slowest_decay_rate < 0) parts.push(`Unstable: the loop grows at ${rate} 1/s.`);
  else parts.push("Not asymptotically stable: an eigenvalue stays on the imaginary axis.");
  if (c.spillover_modes.length) {
    const worst = c.spillover_modes.reduce((a, b) => (b.shift > a.shift ? b : a));
    parts.push(`Spillover destabilises ${modeList(c.spillover_modes.map((m) => m.mode), "plant")} beyond the observer's N = ${n} (the worst, mode ${worst.mode}, moved right to Re = +${formatValue(worst.shift)} 1/s).`);
  } else if (plant > n) parts.push(`Spillover: the plant's modes ${n + 1}–${plant}, which the observer does not model, all stay in the left half plane or on the axis.`);
  if (c.uncontrollable_modes.length) parts.push(`No input moves ${modeList(c.uncontrollable_modes)}: the feedback leaves ${c.uncontrollable_modes.length > 1 ? "them" : "it"} undamped.`);
  parts.push(c.method === "given" ? "K is the gain given." : `K is the LQR gain (Riccati residual ${c.residual.toExponential(1)}, ${c.method === "secular" ? "secular equation" : "matrix sign function"}).`);
  return parts.join(" ");
}

/** E(t) of the plant with feedback and without, on a log axis. */
export class ControlEnergyPlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Plant energy with and without feedback", name: "control-energy", xLabel: "t (s)", yLabel: "E = Σ λⱼqⱼ² + pⱼ² (1/s²)",
      x: { symbol: "t", unit: "s" }, y: { symbol: "E", unit: "1/s²", scale: "log", toggle: true }, onExport,
    });
    this.container = container;
  }

  show(analysis) {
    const c = analysis.control;
    this.container.hidden = !c;
    if (!c) return this.plot.empty("feedback is off (Control)");
    const s = analysis.simulation;
    if (!s) return this.plot.empty(NO_SIMULATION);
    this.plot.set({
      series: [
        { label: "without feedback", symbol: "E", x: s.t, y: s.open_loop_energy, color: COLORS[8] },
        { label: "with feedback u = u_ext − K ẑ", symbol: "E", x: s.t, y: s.energy, color: c.stable ? COLORS[0] : SPILLOVER },
      ],
    });
    const k = s.t.length - 1;
    this.plot.describe(`Plant energy over ${s.t[k]} s: from ${formatValue(s.energy[0])} to ${formatValue(s.energy[k])} with feedback, ${formatValue(s.open_loop_energy[k])} without.`);
  }
}

/**
 * The loop's eigenvalues with Im >= 0 (the others mirror them): the
 * open loop's (K = 0: the plant's iω_j on the axis and the observer's error
 * eigenvalues, dashes), the closed loop's (dots), the spillover modes'
 * (red). Re s is on a signed log axis by default: a spillover mode moves
 * right by a hundredth of what the damped modes move left, and only a log
 * axis shows both; it spans every eigenvalue. On the linear axis the view
 * spans the oscillatory eigenvalues, and real ones further left are
 * counted in the text (zoom out to see them).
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
    this.container = container;
    this.analysis = null;
  }

  show(analysis) {
    const c = analysis.control;
    this.container.hidden = !c;
    this.analysis = c ? analysis : null;
    if (!c) {
      this.text.textContent = "";
      return this.plot.empty("feedback is off (Control)");
    }
    const open = c.open_loop_eigenvalues.filter(([, im]) => im >= 0);
    const upper = c.closed_loop_eigenvalues.filter(([, im]) => im >= 0);
    const spilled = c.spillover_modes.map((m) => m.closed_loop);
    const symlog = this.plot.types.x === "symlog";
    const oscillatory = upper.filter(([, im]) => im > 0);
    const res = (symlog || !oscillatory.length ? upper : oscillatory).map(([re]) => re);
    const left = Math.min(...res, 0);
    const right = Math.max(...res, 0);
    const pad = 0.08 * (right - left || 1);
    const beyond = symlog ? 0 : upper.filter(([re]) => re < left - pad).length;
    this.plot.set({
      series: [
        { label: "open loop (K = 0)", symbol: "s", x: open.map(([re]) => re), y: open.map(([, im]) => im), mode: "points", marker: "dash", color: COLORS[8] },
        { label: "closed loop", symbol: "s", x: upper.map(([re]) => re), y: upper.map(([, im]) => im), mode: "points", color: COLORS[0] },
        ...(spilled.length ? [{ label: "spillover (moved right)", symbol: "s", x: spilled.map(([re]) => re), y: spilled.map(([, im]) => im), mode: "points", color: SPILLOVER }] : []),
      ],
      vlines: [{ x: 0, color: "ref" }],
      xRange: [left, right],
      xPad: 0.06,
      constant: { x: linearPart(upper.map(([re]) => re)) },
    });
    this.text.textContent = verdictOf(analysis) + (beyond ? ` ${beyond} real eigenvalue${beyond > 1 ? "s lie" : " lies"} further left, outside the view (zoom out).` : "");
    this.plot.describe(this.text.textContent);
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
