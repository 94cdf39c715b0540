// The guided path from the paper to spillover ("Try this"): six steps, each
// a scenario and one sentence on what to look at, written from the
// analysis of that scenario so that it is true of what the figures show.
// Pure: no DOM (the widget's guide.js shows them).

import { PRESETS } from "./presets.js";
import { formatValue } from "./scale.js";
import { paperScenario } from "./scenario.js";
import { formatLength } from "./words.js";

/** The paper preset's best single gain from the sweep (tested against the sweep in the browser suite). */
export const PAPER_BEST_GAMMA = 4.68e5;

/** The loop of steps 4-6: a patch and the shaker as inputs, a fast observer, an LQR; N observer modes, a plant of `plant`. */
export function loopScenario(modes, plant) {
  const s = PRESETS.spillover_stable.make();
  s.modes = modes;
  s.simulation.plant_modes = plant;
  return s;
}

const energyAt = (s, k) => 0.5 * s.energy[k];

export const STEPS = [
  {
    id: "paper", title: "The paper's observer", look: "error",
    make: paperScenario,
    say: (a) => `Fig. 1: with the paper's γ = 3 the observation error ‖e‖² barely moves in 20 s: its slowest mode decays at ${formatValue(a.observer.slowest_decay_rate)} 1/s.`,
  },
  {
    id: "why", title: "Why it is so slow", look: "table",
    make: paperScenario,
    highlight: (a) => a.observer.slowest_mode,
    say: (a, s) => {
      const why = a.tuning && a.tuning.why;
      const d = why && why.nearest_node[0];
      const node = d === null || d === undefined ? "" : `: the sensor at l₀ = ${s.beam.l0} m sits ${formatLength(d)} from that mode's node, so it barely sees it`;
      return `Mode ${a.observer.slowest_mode} (highlighted in the table) holds it back${node} (margin ${formatValue(a.modes[a.observer.slowest_mode - 1].margin)}, the smallest; its error decays at ${formatValue(a.observer.slowest_decay_rate)} 1/s).`;
    },
  },
  {
    id: "best", title: "The best γ", look: "error",
    make: () => {
      const s = paperScenario();
      s.observer.gamma = [PAPER_BEST_GAMMA];
      return s;
    },
    say: (a) => `Fig. 1 now falls: γ = ${PAPER_BEST_GAMMA.toPrecision(3)}, the sweep's best single gain, makes the slowest mode decay at ${formatValue(a.observer.slowest_decay_rate)} 1/s; a larger γ is slower again (the sweep's figure).`,
  },
  {
    id: "feedback", title: "Feedback on: the beam calms", look: "control-energy",
    make: () => loopScenario(6, 6),
    say: (a) => {
      const s = a.simulation;
      const k = s.t.length - 1;
      return `Plant energy: with LQR feedback on the observer's estimate (through the shaker and a piezo patch) it falls from ${formatValue(energyAt(s, 0))} J to ${formatValue(energyAt(s, k))} J in ${formatValue(s.t[k])} s; without feedback it stays near ${formatValue(0.5 * s.open_loop_energy[k])} J.`;
    },
  },
  {
    id: "fewer", title: "Fewer observer modes, the plant kept", look: "closed-loop",
    make: () => loopScenario(4, 12),
    say: (a, s) => `The observer now models ${s.modes} modes of the beam's ${s.simulation.plant_modes}: modes ${s.modes + 1}–${s.simulation.plant_modes} are spillover, felt by the sensor and moved by the inputs but unknown to the observer. ` +
      (a.control.stable ? "The loop stays stable: every eigenvalue stays left of the axis." : `Already unstable: ${a.control.spillover_modes.length} modes move right.`),
  },
  {
    id: "spillover", title: "Spillover destabilises", look: "closed-loop",
    make: () => loopScenario(2, 12),
    say: (a, s) => {
      const c = a.control;
      const modes = c.spillover_modes.map((m) => m.mode);
      return c.stable ? `With N = ${s.modes} the loop still holds.` :
        `With N = ${s.modes} the feedback pushes plant mode${modes.length > 1 ? "s" : ""} ${modes.join(", ")} right of the axis (✕, numbered): the loop grows at ${formatValue(-c.slowest_decay_rate)} 1/s, and the plant's energy with feedback climbs (the energy figure).`;
    },
  },
];
