// The form: one labelled field (with its unit) per scenario value,
// lists of sensors and patches, signals, presets, the simulation switch.
// Editing a number reports (path, value); structural edits (add/remove,
// kinds, presets, switches) report a new scenario. Every control has an
// accessible name saying what it is; an inline error sits next to the
// control it names and is linked to it (aria-describedby). A re-render
// keeps the keyboard focus on the control the user used, or moves it to
// the one that replaced it.

import { element } from "./dom.js";
import { addActuator, addSensor, removeActuator, removeSensor, signalOfKind, withControl, withFirstModeDamping, withKalman, withSimulation } from "./edits.js";
import { formatField, stepped } from "./field-values.js";
import { getPath, setPath } from "./paths.js";
import { PRESETS, presetOf } from "./presets.js";

// [key, symbol, unit, name, {min, integer}]
const BEAM_FIELDS = [
  ["l", "l", "m", "beam length", { min: 0 }],
  ["l0", "l₀", "m", "shaker position", { min: 0 }],
  ["E", "E", "Pa", "Young modulus", { min: 0 }],
  ["I", "I", "m⁴", "area moment of the cross section", { min: 0 }],
  ["rho", "ρ", "kg/m", "mass per unit length", { min: 0 }],
  ["m", "m", "kg", "shaker mass", { min: 0 }],
  ["kappa", "κ", "N/m", "shaker stiffness", { min: 0 }],
];

const SENSOR_NAMES = { displacement: "displacement w(x)", strain: "strain gauge w''(x)", strain_patch: "strain patch ∫w''" };

let ids = 0;

/** The width of the first laid-out box around `node` (through shadow roots): the widget's own may not be styled yet. */
function laidOutWidth(node) {
  for (let at = node; at; at = at.parentElement || (at.getRootNode && at.getRootNode().host)) {
    if (at.clientWidth > 0) return at.clientWidth;
  }
  return window.innerWidth;
}

/** The sections in the form's order: the beam, the model and its sensors, the loop and the simulation first. */
const SECTION_ORDER = ["beam", "model", "sensors", "control", "simulation", "force", "actuators", "initial", "kalman"];
/** Closed when the form first shows on a wide widget. */
const CLOSED_AT_FIRST = new Set(["force", "actuators", "initial", "kalman"]);
/** Below this widget width (px) only these sections start open. */
const NARROW = 820;
const OPEN_WHEN_NARROW = new Set(["beam", "model"]);

export class Fields {
  /**
   * @param {HTMLElement} container
   * @param {{onNumber: (path: string, value: number) => void, onScenario: (s: object, focus?: string) => void,
   *   onInvalid: (path: string, message: string) => void}} handlers
   */
  constructor(container, handlers) {
    this.container = container;
    this.handlers = handlers;
    this.prefix = `bo${++ids}`;
  }

  /**
   * Rebuilds every control from the scenario; the focus stays on the
   * control with the same key, or moves to `focus` (a data-focus key).
   */
  render(scenario, focus) {
    const active = this.container.contains(document.activeElement) ? document.activeElement.dataset.focus : null;
    const open = new Map([...this.container.querySelectorAll("details[data-section]")].map((d) => [d.dataset.section, d.open]));
    this.scenario = scenario;
    const c = this.container;
    c.replaceChildren();
    const current = presetOf(scenario);
    const presets = element("select", { "data-role": "preset", "data-focus": "preset", "aria-label": "preset scenario" },
      element("option", { value: "custom", text: "custom scenario" }),
      ...Object.entries(PRESETS).map(([id, p]) => element("option", { value: id, text: p.label })));
    presets.value = current;
    presets.addEventListener("change", () => {
      if (PRESETS[presets.value]) this.handlers.onScenario(PRESETS[presets.value].make(), "preset");
    });
    c.append(element("div", { class: "bo-row" }, element("label", { class: "bo-inline" }, "Preset ", presets)));
    const sections = new Map();
    const add = (section) => sections.set(section.dataset.section, section);

    add(this.section("beam", "Beam and shaker", [
      ...BEAM_FIELDS.map(([key, symbol, unit, name, opts]) => this.number(`beam.${key}`, symbol, unit, name, opts)),
      ...this.dampingFields(),
    ]));
    add(this.section("model", "Model", [
      this.number("modes", "N", "modes", "number of modes of the observer's model", { integer: true, min: 1 }),
    ]));
    add(this.section("sensors", "Sensors (output y) and gains γ", [
      ...scenario.sensors.map((s, i) => this.sensorRow(s, i)),
      element("div", { class: "bo-row" },
        this.button("+ displacement", "add a displacement sensor", () => this.added(addSensor(this.scenario, "displacement")), "add-displacement"),
        this.button("+ strain gauge", "add a strain gauge", () => this.added(addSensor(this.scenario, "strain")), "add-strain"),
        this.button("+ strain patch", "add a strain patch", () => this.added(addSensor(this.scenario, "strain_patch")), "add-strain-patch")),
      this.errorSlot("sensors"),
      this.errorSlot("observer.gamma"),
    ]));
    add(this.section("force", "Shaker force F(t)", [this.signal("input.force", scenario.input.force, "N", "shaker force")]));
    add(this.section("actuators", "Piezo patches (torques M_i)", [
      ...scenario.actuators.map((a, i) => this.actuatorRow(a, i)),
      element("div", { class: "bo-row" }, this.button("+ piezo patch", "add a piezo patch", () => this.handlers.onScenario(addActuator(this.scenario), `actuators[${this.scenario.actuators.length}].from`), "add-actuator")),
      this.errorSlot("actuators"),
      this.errorSlot("input"),
    ]));
    add(this.section("initial", "Initial state (every mode)", [
      this.number("initial.q", "q(0)", "", "initial plant modal displacement"),
      this.number("initial.p", "p(0)", "1/s", "initial plant modal velocity"),
      this.number("initial.q_hat", "q̂(0)", "", "initial observer modal displacement"),
      this.number("initial.p_hat", "p̂(0)", "1/s", "initial observer modal velocity"),
      this.errorSlot("initial"),
    ]));
    const kalman = scenario.design && scenario.design.kalman;
    add(this.section("kalman", "Kalman filter (comparison)", [
      this.toggle("kalman-toggle", "compare with the steady-state Kalman–Bucy filter", Boolean(kalman), (on) => this.handlers.onScenario(withKalman(this.scenario, on), "kalman-toggle")),
      ...(kalman ? [
        this.number("design.kalman.process", "Q", "", "Kalman process noise intensity (a white force on every mode)", { min: 0 }),
        this.number("design.kalman.measurement", "R", "", "Kalman measurement noise intensity (every sensor)", { min: 0 }),
        this.number("design.kalman.seed", "seed", "", "seed of the measurement noise", { integer: true, min: 0 }),
      ] : []),
      this.errorSlot("design.kalman"),
      this.errorSlot("design"),
    ]));
    add(this.section("control", "Control (feedback u = u_ext − K ẑ)", this.controlFields(scenario)));
    const sim = scenario.simulation;
    add(this.section("simulation", "Simulation", [
      this.toggle("simulation-toggle", "simulate plant and observer", Boolean(sim), (on) => this.handlers.onScenario(withSimulation(this.scenario, on), "simulation-toggle")),
      ...(sim ? [
        this.number("simulation.horizon", "T", "s", "simulation horizon", { min: 0 }),
        this.number("simulation.samples", "K", "samples", "number of time samples", { integer: true, min: 2 }),
        this.number("simulation.plant_modes", "plant", "modes", "modes of the simulated beam (more than N: spillover)", { integer: true, min: 1 }),
      ] : [element("p", { class: "bo-note", text: "not simulated: the analysis covers up to 2000 modes" })]),
      this.errorSlot("simulation"),
    ]));
    for (const id of SECTION_ORDER) c.append(sections.get(id));
    c.append(this.errorSlot("scenario"));
    // compact at first: on a narrow widget only the beam and the model start
    // open (the figures come next), on a wide one all but the rarely used ones
    const narrow = this.first !== false && laidOutWidth(c) < NARROW;
    for (const d of c.querySelectorAll("details[data-section]")) {
      if (open.has(d.dataset.section)) d.open = open.get(d.dataset.section);
      else if (this.first !== false) d.open = narrow ? OPEN_WHEN_NARROW.has(d.dataset.section) : !CLOSED_AT_FIRST.has(d.dataset.section);
    }
    this.first = false;
    const target = (focus && c.querySelector(`[data-focus="${CSS.escape(focus)}"]`)) || (active && c.querySelector(`[data-focus="${CSS.escape(active)}"]`));
    if (target) {
      const section = target.closest("details");
      if (section) section.open = true;
      target.focus({ preventScroll: false });
    }
  }

  /**
   * Rayleigh damping: alpha and beta (empty: 0), and the ratio of mode 1
   * they give, which may be typed to set them (Enter or leaving the field:
   * [`withFirstModeDamping`], from mode 1's frequency in the figures shown).
   */
  dampingFields() {
    const id = `${this.prefix}-zeta1`;
    const label = "damping ratio ζ₁ of mode 1 (typing it scales α and β; from none, sets β alone)";
    const zeta = element("input", {
      type: "text", inputmode: "decimal", spellcheck: "false", autocomplete: "off", id,
      "data-role": "zeta1", "data-focus": "zeta1", "aria-label": label, title: label, "aria-describedby": this.errorId("beam.damping"),
    });
    this.zeta = zeta;
    this.showZeta();
    zeta.addEventListener("change", () => {
      const mode = this.handlers.firstMode ? this.handlers.firstMode() : null;
      if (!mode) return;
      const v = Number(zeta.value.trim());
      if (zeta.value.trim() === "" || !Number.isFinite(v) || v < 0) {
        this.handlers.onInvalid("beam.damping", `beam.damping: ζ₁ must be a number ≥ 0 (got "${zeta.value.trim()}")`);
        return;
      }
      this.handlers.onScenario(withFirstModeDamping(this.scenario, v, mode.omega), "zeta1");
    });
    return [
      this.number("beam.damping.alpha", "α", "1/s", "Rayleigh damping α (mass-proportional)", { min: 0, optional: "0" }),
      this.number("beam.damping.beta", "β", "s", "Rayleigh damping β (stiffness-proportional)", { min: 0, optional: "0" }),
      element("div", { class: "bo-field" },
        element("label", { for: id, class: "bo-symbol", text: "ζ₁", title: label }), zeta,
        element("span", { class: "bo-unit", text: "", "aria-hidden": "true" })),
      element("p", { class: "bo-note", text: "2ζⱼωⱼ = α + βλⱼ for every mode (ζⱼ in the mode table)" }),
      this.errorSlot("beam.damping"),
    ];
  }

  /**
   * The feedback: off, the LQR (its two weights on log sliders beside their
   * fields; one field per input when the weights are per input) or a gain
   * K given as JSON rows (the LQR's K of the last result to start from).
   */
  controlFields(scenario) {
    const control = scenario.control;
    const kind = control ? control.kind : "off";
    const select = element("select", { "data-role": "control-kind", "data-focus": "control-kind", "aria-label": "feedback" },
      element("option", { value: "off", text: "off (observer only)" }),
      element("option", { value: "lqr", text: "LQR (weights)" }),
      element("option", { value: "gain", text: "own gain K" }));
    select.value = kind;
    select.addEventListener("change", () => {
      const gain = this.handlers.lastGain ? this.handlers.lastGain() : null;
      this.handlers.onScenario(withControl(this.scenario, select.value, gain), "control-kind");
    });
    const fields = [element("div", { class: "bo-row" }, element("label", { class: "bo-inline" }, "Feedback ", select))];
    if (kind === "lqr") {
      fields.push(this.logSlider("control.state_weight", "s", "state weight s of the LQR cost on the energy E(z)"));
      if (Array.isArray(control.input_weight)) {
        const names = ["shaker force", ...scenario.actuators.map((_, i) => `piezo patch ${i + 1}`)];
        control.input_weight.forEach((_, i) => fields.push(this.number(`control.input_weight[${i}]`, `r${i}`, "", `input weight of the ${names[i] || `input ${i}`}`, { min: 0 })));
      } else fields.push(this.logSlider("control.input_weight", "r", "input weight r of the LQR cost on every input"));
      fields.push(element("p", { class: "bo-note", text: "cost ∫ s·E(z) + r·|u|² dt; a larger s/r is a stronger feedback" }));
    } else if (kind === "gain") fields.push(this.gainField(scenario));
    fields.push(this.errorSlot("control"));
    return fields;
  }

  /** A number field with a log10 slider beside it (1e-6 … 1e6). */
  logSlider(path, symbol, name) {
    const field = this.number(path, symbol, "", name, { min: 0 });
    const input = field.querySelector("input");
    const value = getPath(this.scenario, path);
    const slider = element("input", {
      type: "range", min: "-6", max: "6", step: "0.1", "data-log-path": path, "data-focus": `${path}-slider`, "aria-label": `${name}, log scale`,
    });
    slider.value = String(value > 0 ? Math.log10(value) : 0);
    slider.addEventListener("input", () => {
      const v = Number((10 ** Number(slider.value)).toPrecision(2));
      input.value = formatField(v);
      this.handlers.onNumber(path, v);
    });
    return element("div", { class: "bo-weight" }, field, slider);
  }

  /** K as JSON rows: one per input (the force, then each patch), 2N numbers each. */
  gainField(scenario) {
    const id = `${this.prefix}-control_K`;
    const inputs = 1 + scenario.actuators.length;
    const label = `gain K: ${inputs} row(s) (the force, then each piezo patch) of 2N = ${2 * scenario.modes} numbers, order q₁, p₁, q₂, …`;
    const area = element("textarea", { id, rows: String(Math.min(6, inputs + 1)), spellcheck: "false", "data-gain": "", "data-focus": "control.K", "aria-label": label, "aria-describedby": this.errorId("control.K") });
    area.value = JSON.stringify(scenario.control.K);
    area.addEventListener("input", () => {
      let value;
      try {
        value = JSON.parse(area.value);
      } catch {
        value = null;
      }
      if (!(Array.isArray(value) && value.every((row) => Array.isArray(row) && row.every((v) => typeof v === "number")))) {
        this.handlers.onInvalid("control.K", "control.K: must be a JSON list of rows of numbers, e.g. [[0, 0, …]]");
        return;
      }
      this.handlers.onNumber("control.K", value);
    });
    return element("div", { class: "bo-field bo-gain" }, element("label", { for: id, class: "bo-symbol", text: "K", title: label }), area, this.errorSlot("control.K"));
  }

  /** A sensor was added: its first field takes the focus. */
  added(scenario) {
    const i = scenario.sensors.length - 1;
    const kind = scenario.sensors[i].kind;
    this.handlers.onScenario(scenario, kind === "strain_patch" ? `sensors[${i}].from` : kind === "displacement" ? `observer.gamma[${i}]` : `sensors[${i}].at`);
  }

  section(id, title, children) {
    return element("details", { class: "bo-section", "data-section": id, open: "" }, element("summary", { text: title }), ...children);
  }

  button(text, name, onClick, role) {
    // the visible text is the name (the description a tooltip), but for a
    // lone symbol such as ×, which names nothing
    const symbol = text.length === 1 && !/\w/.test(text);
    const b = element("button", { type: "button", text, "data-role": role, "data-focus": role, title: name, ...(symbol ? { "aria-label": name } : {}) });
    b.addEventListener("click", onClick);
    return b;
  }

  toggle(role, text, checked, onChange) {
    const box = element("input", { type: "checkbox", "data-role": role, "data-focus": role });
    box.checked = checked;
    box.addEventListener("change", () => onChange(box.checked));
    return element("label", { class: "bo-row bo-check" }, box, ` ${text}`);
  }

  errorSlot(path) {
    return element("div", { class: "bo-error", "data-error-for": path, id: this.errorId(path), role: "alert" });
  }

  errorId(path) {
    return `${this.prefix}-error-${path.replace(/[^a-zA-Z0-9_-]/g, "_")}`;
  }

  /**
   * A labelled number field bound to `path`; `name` is its accessible name
   * (the unit is added). Arrow keys step it ([`stepped`]).
   */
  number(path, symbol, unit, name, { integer = false, min, optional } = {}) {
    const id = `${this.prefix}-${path.replace(/[^a-zA-Z0-9_-]/g, "_")}`;
    const label = unit ? `${name} (${unit})` : name;
    const input = element("input", {
      type: "text", inputmode: integer ? "numeric" : "text", spellcheck: "false", autocomplete: "off", id,
      "data-path": path, "data-focus": path, "aria-label": label, title: label, "aria-describedby": this.errorId(path),
    });
    if (optional) input.placeholder = optional;
    const value = getPath(this.scenario, path);
    input.value = formatField(value);
    const report = () => {
      const text = input.value.trim();
      const v = Number(text);
      if (text === "" && optional) {
        this.handlers.onNumber(path, undefined);
        return;
      }
      if (text === "" || !Number.isFinite(v) || (integer && !Number.isInteger(v))) {
        this.handlers.onInvalid(path, `${path}: must be ${integer ? "a whole number" : "a finite number"} (got "${text}")`);
        return;
      }
      this.handlers.onNumber(path, v);
    };
    input.addEventListener("input", report);
    input.addEventListener("keydown", (e) => {
      if (e.key !== "ArrowUp" && e.key !== "ArrowDown") return;
      const v = Number(input.value.trim());
      if (!Number.isFinite(v)) return;
      e.preventDefault();
      input.value = formatField(stepped(v, e.key === "ArrowUp" ? 1 : -1, { integer, min }));
      report();
    });
    return element("div", { class: "bo-field" },
      element("label", { for: id, class: "bo-symbol", text: symbol, title: label }),
      input,
      element("span", { class: "bo-unit", text: unit, "aria-hidden": "true" }),
      this.errorSlot(path));
  }

  sensorRow(sensor, i) {
    const base = `sensors[${i}]`;
    const n = i + 1;
    const fields = sensor.kind === "strain_patch"
      ? [this.number(`${base}.from`, "from", "m", `start of strain patch ${n}`, { min: 0 }), this.number(`${base}.to`, "to", "m", `end of strain patch ${n}`, { min: 0 })]
      : [this.number(`${base}.at`, "at", "m", `position of sensor ${n}`, sensor.kind === "displacement" ? { optional: "l₀", min: 0 } : { min: 0 })];
    const next = i + 1 < this.scenario.sensors.length ? `remove-sensor-${i}` : this.scenario.sensors.length > 1 ? `remove-sensor-${i - 1}` : "add-displacement";
    return element("div", { class: "bo-item", "data-sensor": String(i) },
      element("span", { class: "bo-kind", text: `${n}. ${SENSOR_NAMES[sensor.kind]}` }),
      ...fields,
      this.number(`observer.gamma[${i}]`, "γ", "", `gain γ of sensor ${n}`, { min: 0 }),
      this.button("×", `remove sensor ${n}`, () => this.handlers.onScenario(removeSensor(this.scenario, i), next), `remove-sensor-${i}`),
      this.errorSlot(base));
  }

  actuatorRow(_actuator, i) {
    const base = `actuators[${i}]`;
    const n = i + 1;
    const next = i + 1 < this.scenario.actuators.length ? `remove-actuator-${i}` : this.scenario.actuators.length > 1 ? `remove-actuator-${i - 1}` : "add-actuator";
    return element("div", { class: "bo-item" },
      element("span", { class: "bo-kind", text: `${n}. piezo patch` }),
      this.number(`${base}.from`, "from", "m", `start of piezo patch ${n}`, { min: 0 }),
      this.number(`${base}.to`, "to", "m", `end of piezo patch ${n}`, { min: 0 }),
      this.signal(`input.torques[${i}]`, this.scenario.input.torques[i] || { kind: "zero" }, "N·m", `torque of piezo patch ${n}`),
      this.button("×", `remove piezo patch ${n}`, () => this.handlers.onScenario(removeActuator(this.scenario, i), next), `remove-actuator-${i}`),
      this.errorSlot(base));
  }

  signal(path, signal, unit, name) {
    const kind = element("select", { "data-role": `${path}.kind`, "data-focus": `${path}.kind`, "aria-label": `kind of the ${name}` },
      ...["zero", "sine", "step"].map((k) => element("option", { value: k, text: k })));
    kind.value = signal.kind;
    kind.addEventListener("change", () => this.handlers.onScenario(setPath(this.scenario, path, signalOfKind(signal, kind.value)), `${path}.kind`));
    const fields = signal.kind === "sine"
      ? [this.number(`${path}.amplitude`, "A", unit, `amplitude of the ${name}`), this.number(`${path}.omega`, "ω", "rad/s", `angular frequency of the ${name}`, { min: 0 }), this.number(`${path}.phase`, "φ", "rad", `phase of the ${name}`)]
      : signal.kind === "step" ? [this.number(`${path}.amplitude`, "A", unit, `amplitude of the ${name}`), this.number(`${path}.at`, "at", "s", `onset time of the ${name}`, { min: 0 })] : [];
    return element("div", { class: "bo-signal" }, kind, ...fields, this.errorSlot(path));
  }

  /**
   * The ζ₁ field from the scenario's damping and mode 1's frequency in the
   * figures shown (empty and disabled until there is one).
   */
  showZeta() {
    const zeta = this.zeta;
    if (!zeta || zeta === document.activeElement) return;
    const mode = this.handlers.firstMode ? this.handlers.firstMode() : null;
    const d = this.scenario.beam.damping || {};
    const ok = Boolean(mode && mode.omega > 0);
    zeta.disabled = !ok;
    zeta.placeholder = ok ? "" : "–";
    zeta.value = ok ? formatField(Number((((d.alpha || 0) / mode.omega + (d.beta || 0) * mode.omega) / 2).toPrecision(6))) : "";
  }

  /** Updates the other fields whose values a change implied. */
  sync(scenario, editedPath) {
    this.scenario = scenario;
    this.showZeta();
    for (const input of this.container.querySelectorAll("input[data-path]")) {
      if (input.dataset.path === editedPath) continue;
      const text = formatField(getPath(scenario, input.dataset.path));
      if (input.value !== text) input.value = text;
    }
    for (const slider of this.container.querySelectorAll("input[data-log-path]")) {
      const v = getPath(scenario, slider.dataset.logPath);
      if (slider !== document.activeElement && typeof v === "number" && v > 0) slider.value = String(Math.log10(v));
    }
    const gain = this.container.querySelector("textarea[data-gain]");
    if (gain && gain !== document.activeElement && scenario.control && scenario.control.K) gain.value = JSON.stringify(scenario.control.K);
    const presets = this.container.querySelector('[data-role="preset"]');
    if (presets) presets.value = presetOf(scenario);
  }

  /**
   * Shows `message` at the control `path` names (or the nearest enclosing
   * slot) and, when the user edited another one (`edited`), there too,
   * scrolled into view; false when there is no slot for it.
   */
  showError(path, message, edited) {
    const slot = this.container.querySelector(`[data-error-for="${CSS.escape(path)}"]`);
    if (!slot) return false;
    slot.textContent = message;
    const input = this.container.querySelector(`[data-path="${CSS.escape(path)}"]`);
    if (input) input.setAttribute("aria-invalid", "true");
    let shown = slot;
    if (edited && edited !== path) {
      const own = this.container.querySelector(`[data-error-for="${CSS.escape(edited)}"]`);
      if (own) {
        own.textContent = message;
        shown = own;
        const field = this.container.querySelector(`[data-path="${CSS.escape(edited)}"]`);
        if (field) field.setAttribute("aria-invalid", "true");
      }
    }
    const section = shown.closest("details");
    if (section) section.open = true;
    shown.scrollIntoView({ block: "nearest" });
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
