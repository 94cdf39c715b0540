// The presets of the widget: the paper preset and the scenarios a student
// reaches from it. Pure functions, no DOM.
import { completeScenario, paperScenario } from "./scenario.js";

/** The presets of the widget, by id. */
export const PRESETS = {
  paper: { label: "Paper (section 7)", make: paperScenario },
  half: {
    label: "l0 = l/2: the modes with a node there unobservable",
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

/** The id of the preset `scenario` equals, or "custom". */
export function presetOf(scenario) {
  const text = JSON.stringify(scenario);
  for (const [id, p] of Object.entries(PRESETS)) if (JSON.stringify(completeScenario(p.make())) === text) return id;
  return "custom";
}
