// The control panel: one labelled input (with its unit) per scenario field,
// lists of sensors and patches, signals, presets. Editing a number reports
// (path, value); structural edits (add/remove, kinds, presets) report a new
// scenario. Inline error messages sit next to the control they name.

import { PRESETS, addActuator, addSensor, getPath, removeActuator, removeSensor, setPath, signalOfKind, withKalman } from "./state.js";
import { element } from "./views.js";

const BEAM_FIELDS = [
  ["l", "l", "m", "beam length"],
  ["l0", "l₀", "m", "shaker position"],
  ["E", "E", "Pa", "Young modulus"],
  ["I", "I", "m⁴", "area moment"],
  ["rho", "ρ", "kg/m", "mass per length"],
  ["m", "m", "kg", "shaker mass"],
  ["kappa", "κ", "N/m", "shaker stiffness"],
];

export class Controls {
  /**
   * @param {HTMLElement} container
   * @param {{onNumber: (path: string, value: number) => void, onScenario: (s: object) => void,
   *   onInvalid: (path: string, message: string) => void}} handlers
   */
  constructor(container, handlers) {
    this.container = container;
    this.handlers = handlers;
  }

  /** Rebuilds every control from the scenario. */
  render(scenario) {
    this.scenario = scenario;
    const c = this.container;
    c.replaceChildren();
    const presets = element("select", { "data-role": "preset", "aria-label": "preset" },
      element("option", { value: "", text: "Presets…" }),
      ...Object.entries(PRESETS).map(([id, p]) => element("option", { value: id, text: p.label })));
    presets.addEventListener("change", () => {
      if (presets.value) this.handlers.onScenario(PRESETS[presets.value].make());
    });
    c.append(element("div", { class: "bo-row" }, presets));

    c.append(this.section("Beam and shaker", BEAM_FIELDS.map(([key, symbol, unit, title]) => this.number(`beam.${key}`, symbol, unit, title))));
    c.append(this.section("Model", [
      this.number("modes", "N", "modes", "number of modes of the observer's Galerkin model", { step: "1", min: "1" }),
    ]));
    c.append(this.section("Sensors (output y) and gains γ", [
      ...scenario.sensors.map((s, i) => this.sensorRow(s, i)),
      element("div", { class: "bo-row" },
        this.button("+ displacement", () => this.handlers.onScenario(addSensor(this.scenario, "displacement")), "add-displacement"),
        this.button("+ strain gauge", () => this.handlers.onScenario(addSensor(this.scenario, "strain")), "add-strain"),
        this.button("+ strain patch", () => this.handlers.onScenario(addSensor(this.scenario, "strain_patch")), "add-strain-patch")),
      this.errorSlot("sensors"),
      this.errorSlot("observer.gamma"),
    ]));
    c.append(this.section("Shaker force F(t)", [this.signal("input.force", scenario.input.force, "N")]));
    c.append(this.section("Piezo patches (torques M_i)", [
      ...scenario.actuators.map((a, i) => this.actuatorRow(a, i)),
      element("div", { class: "bo-row" }, this.button("+ piezo patch", () => this.handlers.onScenario(addActuator(this.scenario)), "add-actuator")),
      this.errorSlot("actuators"),
    ]));
    c.append(this.section("Initial state (every mode)", [
      this.number("initial.q", "q(0)", "", "plant modal displacement"),
      this.number("initial.p", "p(0)", "1/s", "plant modal velocity"),
      this.number("initial.q_hat", "q̂(0)", "", "observer"),
      this.number("initial.p_hat", "p̂(0)", "1/s", "observer"),
    ]));
    const kalman = scenario.design && scenario.design.kalman;
    const toggle = element("input", { type: "checkbox", "data-role": "kalman-toggle" });
    toggle.checked = Boolean(kalman);
    toggle.addEventListener("change", () => this.handlers.onScenario(withKalman(this.scenario, toggle.checked)));
    c.append(this.section("Kalman filter (comparison)", [
      element("label", { class: "bo-row" }, toggle, " compare with the steady-state Kalman–Bucy filter"),
      ...(kalman ? [
        this.number("design.kalman.process", "Q", "", "process noise intensity: a white force on every mode"),
        this.number("design.kalman.measurement", "R", "", "measurement noise intensity (every sensor)"),
        this.number("design.kalman.seed", "seed", "", "seed of the measurement noise", { step: "1", min: "0" }),
      ] : []),
      this.errorSlot("design.kalman"),
    ]));
    const sim = scenario.simulation;
    c.append(this.section("Simulation", sim ? [
      this.number("simulation.horizon", "T", "s", "horizon"),
      this.number("simulation.samples", "K", "samples", "time samples", { step: "1", min: "2" }),
      this.number("simulation.plant_modes", "plant", "modes", "modes of the simulated beam (> N: spillover)", { step: "1", min: "1" }),
    ] : [element("p", { text: "no simulation" })]));
  }

  section(title, children) {
    return element("fieldset", { class: "bo-section" }, element("legend", { text: title }), ...children);
  }

  button(text, onClick, role) {
    const b = element("button", { type: "button", text, "data-role": role });
    b.addEventListener("click", onClick);
    return b;
  }

  errorSlot(path) {
    return element("div", { class: "bo-error", "data-error-for": path, role: "alert" });
  }

  /** A labelled number input bound to `path`. */
  number(path, symbol, unit, title, { step = "any", min, optional } = {}) {
    const input = element("input", { type: "number", step, "data-path": path, "aria-label": `${symbol} ${unit}`.trim(), title: title || symbol });
    if (min !== undefined) input.min = min;
    if (optional) input.placeholder = optional;
    const value = getPath(this.scenario, path);
    input.value = value === undefined ? "" : String(value);
    input.addEventListener("input", () => {
      const text = input.value.trim();
      const v = Number(text);
      if (text === "" && optional) {
        this.handlers.onNumber(path, undefined);
        return;
      }
      if (text === "" || !Number.isFinite(v)) {
        this.handlers.onInvalid(path, `${path}: must be a number`);
        return;
      }
      this.handlers.onNumber(path, v);
    });
    return element("label", { class: "bo-field" },
      element("span", { class: "bo-symbol", text: symbol }),
      input,
      element("span", { class: "bo-unit", text: unit }),
      this.errorSlot(path));
  }

  sensorRow(sensor, i) {
    const base = `sensors[${i}]`;
    const names = { displacement: "displacement w(x)", strain: "strain gauge w''(x)", strain_patch: "strain patch ∫w''" };
    const fields = sensor.kind === "strain_patch"
      ? [this.number(`${base}.from`, "from", "m"), this.number(`${base}.to`, "to", "m")]
      : [this.number(`${base}.at`, "at", "m", "sensor position", sensor.kind === "displacement" ? { optional: "l₀" } : {})];
    return element("div", { class: "bo-item", "data-sensor": String(i) },
      element("span", { class: "bo-kind", text: `${i + 1}. ${names[sensor.kind]}` }),
      ...fields,
      this.number(`observer.gamma[${i}]`, "γ", "", "observer gain of this sensor"),
      this.button("×", () => this.handlers.onScenario(removeSensor(this.scenario, i)), `remove-sensor-${i}`),
      this.errorSlot(base));
  }

  actuatorRow(actuator, i) {
    const base = `actuators[${i}]`;
    return element("div", { class: "bo-item" },
      element("span", { class: "bo-kind", text: `${i + 1}. piezo patch` }),
      this.number(`${base}.from`, "from", "m"),
      this.number(`${base}.to`, "to", "m"),
      this.signal(`input.torques[${i}]`, this.scenario.input.torques[i] || { kind: "zero" }, "N·m"),
      this.button("×", () => this.handlers.onScenario(removeActuator(this.scenario, i)), `remove-actuator-${i}`),
      this.errorSlot(base));
  }

  signal(path, signal, unit) {
    const kind = element("select", { "data-role": `${path}.kind`, "aria-label": `${path} kind` },
      ...["zero", "sine", "step"].map((k) => element("option", { value: k, text: k })));
    kind.value = signal.kind;
    kind.addEventListener("change", () => this.handlers.onScenario(setPath(this.scenario, path, signalOfKind(signal, kind.value))));
    const fields = signal.kind === "sine"
      ? [this.number(`${path}.amplitude`, "A", unit), this.number(`${path}.omega`, "ω", "rad/s"), this.number(`${path}.phase`, "φ", "rad")]
      : signal.kind === "step" ? [this.number(`${path}.amplitude`, "A", unit), this.number(`${path}.at`, "at", "s")] : [];
    return element("div", { class: "bo-signal" }, kind, ...fields, this.errorSlot(path));
  }

  /** Updates the other number inputs whose values a change implied. */
  sync(scenario, editedPath) {
    this.scenario = scenario;
    for (const input of this.container.querySelectorAll("input[data-path]")) {
      if (input.dataset.path === editedPath) continue;
      const value = getPath(scenario, input.dataset.path);
      const text = value === undefined ? "" : String(value);
      if (input.value !== text) input.value = text;
    }
  }

  /** Shows `message` at the control it names (or the nearest enclosing slot). */
  showError(path, message) {
    const slot = this.container.querySelector(`[data-error-for="${CSS.escape(path)}"]`);
    if (!slot) return false;
    slot.textContent = message;
    const input = this.container.querySelector(`[data-path="${CSS.escape(path)}"]`);
    if (input) input.setAttribute("aria-invalid", "true");
    return true;
  }

  clearErrors() {
    for (const slot of this.container.querySelectorAll(".bo-error")) slot.textContent = "";
    for (const input of this.container.querySelectorAll("[aria-invalid]")) input.removeAttribute("aria-invalid");
  }

  /** The error slots' paths (controls and list slots). */
  get errorPaths() {
    return [...this.container.querySelectorAll("[data-error-for]")].map((e) => e.dataset.errorFor);
  }
}
