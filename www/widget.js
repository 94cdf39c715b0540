// The embeddable widget: `mount(element, scenario, options)`. Wires state,
// controls, the worker and the figures, so that what is shown is always the
// truth about the scenario the fields hold:
//
// - every change recomputes (latest first); a result that arrives for an
//   older edit is dropped, never shown over a newer state;
// - a refused scenario (or a field holding no number) shows its message at
//   the field the user edited and the one it names, the figures stay but
//   say they show the last valid scenario, and the summary a host reads
//   says so too;
// - a figure with nothing current to show says why, in its own frame;
// - a link, an import or a kernel's scenario the controls cannot show, or
//   cannot read, keeps its message until the user acts, offers a way out
//   (remove an unknown field, reset) and does not overwrite the link.

import { Computer } from "./compute.js";
import { element } from "./dom.js";
import { addSensor, withNumber, withSimulation } from "./edits.js";
import { fieldOfError, unknownFieldOf } from "./field-values.js";
import { Fields } from "./fields.js";
import { Guide } from "./guide.js";
import { Panels } from "./panels.js";
import { decodeHash, encodeHash } from "./hash.js";
import { clone, withoutPath } from "./paths.js";
import { styleNode } from "./platform.js";
import * as exports from "./exports.js";
import { formatValue } from "./scale.js";
import { completeScenario as complete, requestFor, unrenderable } from "./scenario.js";
import { summaryOf } from "./summary.js";
import { watchTheme } from "./theme.js";
import { loopWords } from "./words.js";
import { toolbar } from "./toolbar.js";

/** Undo keeps this many earlier scenarios. */
const HISTORY = 50;
/** Edits of one field within this time are one step of undo. */
const COALESCE_MS = 1500;

let widgets = 0;

/** Above this many modes the drawing waits for a task of its own. */
const LARGE_MODES = 200;

export class Widget {
  /**
   * @param {HTMLElement} root
   * @param {object} scenario a scenario of contract.md (partial is fine)
   * @param {{hash?: boolean | string, name?: string}} options hash: keep the
   *   scenario in the page's URL hash, under the key "scenario" (true) or the
   *   key given; name: the prefix of exported files (default the element's
   *   id, or "beam-observer" numbered from the second widget on); theme:
   *   "light", "dark" or "auto" (the host's, the default)
   */
  constructor(root, scenario, options = {}) {
    this.root = root;
    // for scripts and tests: the element knows its widget
    Object.defineProperty(root, "beamObserver", { value: this, configurable: true });
    this.options = options;
    this.hashKey = options.hash === true ? "scenario" : options.hash || null;
    widgets += 1;
    this.name = options.name || root.id || (widgets === 1 ? "beam-observer" : `beam-observer-${widgets}`);
    this.computer = new Computer();
    this.analysis = null;
    this.cleanups = [];
    this.history = [];
    this.serial = 0;
    this.build();
    this.cleanups.push(watchTheme(root, options.theme, () => this.redraw()));
    let initial = scenario;
    let linkError = null;
    if (this.hashKey) {
      const fromHash = decodeHash(location.hash, this.hashKey);
      if (fromHash && fromHash.scenario) initial = fromHash.scenario;
      else if (fromHash && fromHash.error) linkError = fromHash.error;
      this.listen(window, "hashchange", () => {
        if (location.hash === this.hash) return;
        const next = decodeHash(location.hash, this.hashKey);
        if (next && next.error) this.banner(`${next.error}: the address bar's scenario is ignored; the widget keeps the current one.`);
        else if (next && next.scenario) this.load(next.scenario, "the link");
      });
    }
    this.initial = initial;
    // the paper preset until the scenario is loaded (a link's may need the
    // core's word first)
    this.scenario = complete({});
    this.load(initial, this.hashKey && initial !== scenario ? "the link" : "the scenario");
    if (linkError) {
      this.banner(`${linkError}: the link could not be read; the widget shows the paper preset instead.`, this.resetActions());
      this.keepBanner = true;
    }
  }

  /** addEventListener, removed again by destroy(). */
  listen(target, type, handler) {
    target.addEventListener(type, handler);
    this.cleanups.push(() => target.removeEventListener(type, handler));
  }

  build() {
    this.root.classList.add("bo-widget");
    this.status = element("div", { class: "bo-status", "data-role": "status" });
    this.announcer = element("div", { class: "bo-alt", "aria-live": "polite", "data-role": "announce" });
    this.message = element("div", { class: "bo-banner", "data-role": "banner", role: "alert" });
    this.notes = element("div", { class: "bo-notes", "data-role": "notes" });
    const controls = element("form", { class: "bo-controls", "data-role": "controls", "aria-label": "scenario" });
    controls.addEventListener("submit", (e) => e.preventDefault());
    this.staleNote = element("p", { class: "bo-stale-note", "data-role": "stale", hidden: "" });
    const figures = element("div", { class: "bo-figures", "data-role": "figures" });
    const file = element("input", { type: "file", accept: "application/json,.json", hidden: "", "aria-label": "scenario file to import" });
    file.addEventListener("change", () => this.importFile(file));
    const tools = toolbar(this, file);
    // the guided path and the controls first (the tab order, and narrow
    // screens), the figures after; a skip link past the controls
    const side = element("div", { class: "bo-side" });
    this.guide = new Guide(side, {
      go: (s) => this.change(complete(s), { render: true }),
      look: (id, mode) => this.look(id, mode),
    });
    side.append(controls);
    const skip = element("a", { class: "bo-skip", href: `#${this.name}-figures`, text: "Skip to the figures" });
    skip.addEventListener("click", (e) => {
      e.preventDefault();
      const target = this.root.querySelector(".bo-results");
      target.focus();
      target.scrollIntoView({ block: "start" });
    });
    this.root.replaceChildren(
      styleNode(),
      skip,
      this.status,
      this.announcer,
      this.message,
      this.notes,
      element("div", { class: "bo-layout" }, side, element("div", { class: "bo-results", id: `${this.name}-figures`, tabindex: "-1" }, this.staleNote, figures)),
      // shown beside the status line (widget.css), reached after the figures
      tools,
    );
    this.controls = new Fields(controls, {
      onNumber: (path, value) => {
        const next = withNumber(this.scenario, path, value);
        this.change(next, { path });
        this.controls.sync(next, path);
      },
      onScenario: (s, focus) => this.change(complete(s), { render: true, focus }),
      onInvalid: (path, message) => this.invalid(path, message),
      // the LQR's K of the figures shown, to start an own gain from
      lastGain: () => (this.current && this.analysis && this.analysis.control ? this.analysis.control.K : null),
      // mode 1 of the figures shown, for the damping ratio zeta_1
      firstMode: () => (this.analysis && this.analysis.modes.length ? this.analysis.modes[0] : null),
    });
    const actions = {
      save: (name, blob) => exports.download(this.root, `${this.name}-${name}`, blob),
      useGamma: (gamma) => {
        const s = clone(this.scenario);
        s.observer.gamma = gamma.map((g) => Number(g.toPrecision(6)));
        this.change(s, { render: true, focus: "observer.gamma[0]" });
      },
      addSensor: (kind, at) => this.change(addSensor(this.scenario, kind, at), { render: true }),
      highlightMode: (j) => this.highlightMode(j),
      // a position dragged on the configuration's drawing
      move: (path, value) => this.change(withNumber(this.scenario, path, value), { render: true, path }),
      setHorizon: (horizon, samples) => {
        const s = clone(this.scenario);
        s.simulation = { ...s.simulation, horizon, samples };
        this.change(s, { render: true, focus: "simulation.horizon" });
      },
    };
    // the figures of the registry, each in its panel
    this.panels = new Panels(figures, actions);
    this.plots = this.panels.plots;
  }

  /**
   * Brings figure `id` into view and outlines it for a moment; with a mode,
   * that mode is highlighted in the table, the eigenvalues and the shapes.
   */
  look(id, mode) {
    const panel = this.root.querySelector(`.bo-panel[data-role="${id}"]`);
    if (mode) this.highlightMode(mode);
    if (!panel) return;
    panel.scrollIntoView({ block: "nearest" });
    panel.classList.add("bo-look");
    clearTimeout(this.lookTimer);
    this.lookTimer = setTimeout(() => panel.classList.remove("bo-look"), 2500);
  }

  /** Mode j highlighted together in the mode table, the eigenvalue plot and the mode shapes. */
  highlightMode(j) {
    this.highlighted = j;
    this.figure("table").highlight(j);
    this.figure("eigenvalues").highlight(j);
    this.figure("shapes").highlight(j);
  }

  /** The figure of the registry with this id (figures.js). */
  figure(id) {
    return this.panels.get(id);
  }

  /** The banner: a message, with buttons for the ways out. */
  banner(text, actions = []) {
    this.message.replaceChildren();
    if (!text) return;
    this.message.append(element("span", { text }));
    for (const { label, run, role } of actions) {
      const b = element("button", { type: "button", text: label, "data-role": role });
      b.addEventListener("click", run);
      this.message.append(" ", b);
    }
  }

  resetActions() {
    return [{ label: "Reset to the paper preset", run: () => this.change(complete({}), { render: true, focus: "preset" }), role: "reset-paper" }];
  }

  /** The scenario being edited (a full copy). */
  getScenario() {
    return clone(this.scenario);
  }

  /** Shows and computes a complete scenario (as the controls hold it). */
  setScenario(scenario, { render = true } = {}) {
    this.change(scenario, { render, edited: false });
  }

  /**
   * A scenario from outside (an attribute, a link, an import, a notebook
   * kernel), partial or not: completed, shown, computed. One whose shape the
   * controls cannot show is refused with the core's message naming the
   * field; the widget then shows the paper preset, and says so.
   */
  async load(partial, source = "the scenario") {
    if (this.destroyed) return;
    const where = unrenderable(partial);
    if (where === null) {
      this.change(complete(partial), { render: true, edited: false, source });
      return;
    }
    const serial = ++this.serial;
    const message = (await this.computer.validate(partial)) || `${where}: cannot be shown by the controls`;
    if (this.destroyed || serial !== this.serial) return;
    this.change(complete({}), { render: true, edited: false });
    this.banner(`${source} is refused: ${message}. The widget shows the paper preset instead.`, this.resetActions());
    this.keepBanner = true;
    this.report(summaryOf(null, null, message));
  }

  /**
   * The scenario becomes `scenario`: rendered or kept in the controls,
   * remembered for undo, written to the hash (only after an edit of the
   * user's), announced ("scenariochange") and computed.
   */
  change(scenario, { render = false, edited = true, path = null, focus, fromUndo = false } = {}) {
    if (this.destroyed) return;
    if (edited && !fromUndo && this.scenario) this.remember(path);
    this.scenario = scenario;
    this.lastEdited = path;
    if (render) this.controls.render(scenario, focus);
    else this.controls.scenario = scenario;
    if (edited) {
      this.keepBanner = false;
      if (this.hashKey) {
        this.hash = encodeHash(scenario, this.hashKey, location.hash);
        history.replaceState(null, "", this.hash);
      }
      this.root.dispatchEvent(new CustomEvent("scenariochange", { detail: clone(scenario) }));
    }
    this.compute();
  }

  remember(path) {
    const now = performance.now();
    const last = this.history[this.history.length - 1];
    if (last && path && last.path === path && now - last.at < COALESCE_MS) {
      last.at = now;
      return;
    }
    this.history.push({ scenario: clone(this.scenario), path, at: now });
    if (this.history.length > HISTORY) this.history.shift();
  }

  /** Back to the scenario before the last change. */
  undo() {
    const last = this.history.pop();
    if (last) this.change(last.scenario, { render: true, fromUndo: true, focus: last.path || "undo" });
    else this.status.textContent = "nothing to undo";
  }

  /** Back to the scenario the widget started with. */
  reset() {
    this.change(complete(unrenderable(this.initial) === null ? this.initial : {}), { render: true, focus: "reset" });
  }

  /** A field holds no number: the figures are not of what it says. */
  invalid(path, message) {
    this.serial += 1;
    this.lastEdited = path;
    this.controls.clearErrors();
    this.controls.showError(path, message);
    this.refused(message, false);
  }

  /** The widget's state for a refused scenario or field. */
  refused(message, placed) {
    clearInterval(this.timer);
    this.status.classList.remove("bo-busy");
    this.root.dataset.state = "refused";
    this.markCurrent(false);
    if (!placed) this.status.textContent = "input refused; the figures show the last valid scenario";
    this.announce(`Input refused: ${message}`);
    this.report(summaryOf(null, null, message));
  }

  /** Marks the figures as the current scenario's, or as an older one's. */
  markCurrent(current) {
    this.root.dataset.current = String(current);
    this.staleNote.hidden = current || !this.analysis;
    this.staleNote.textContent = current ? "" : "These figures show the last valid scenario, not what the fields say now.";
  }

  announce(text) {
    this.announcer.textContent = text;
  }

  async compute() {
    this.serial += 1;
    const serial = this.serial;
    const scenario = clone(this.scenario);
    const started = performance.now();
    this.root.dataset.state = "computing";
    clearInterval(this.timer);
    this.progress = null;
    // the loop's verdict, where the core sends it before the simulation
    let partial = null;
    this.timer = setInterval(() => {
      const percent = this.progress === null ? "" : ` ${Math.round(100 * this.progress)} %`;
      const seconds = `${((performance.now() - started) / 1000).toFixed(1)} s`;
      this.status.textContent = partial
        ? `the loop computed in ${(partial.ms / 1000).toFixed(2)} s; simulating…${percent} ${seconds}`
        : `computing…${percent} ${seconds}`;
      this.status.classList.add("bo-busy");
    }, 100);
    const result = await this.computer.request(
      requestFor(scenario),
      (fraction) => {
        if (serial === this.serial) this.progress = fraction;
      },
      (early) => {
        if (serial !== this.serial || this.destroyed) return;
        partial = early;
        this.showPartial(early.analysis, scenario, serial);
      },
    );
    // a result for an older edit never overwrites a newer state
    if (result.stale || this.destroyed || serial !== this.serial) return;
    clearInterval(this.timer);
    this.status.classList.remove("bo-busy");
    this.controls.clearErrors();
    if (!result.ok && partial && this.analysis) {
      // the loop drawn from a scenario that is then refused: its figures
      // go back to the last valid analysis, as every other figure is
      await this.drawFigures(this.analysis, this.analysed, serial, (f) => !f.simulated);
      if (this.destroyed || serial !== this.serial) return;
    }
    if (!result.ok) {
      const path = fieldOfError(result.message, this.controls.errorPaths);
      const placed = Boolean(path && this.controls.showError(path, result.message, this.lastEdited));
      const actions = [];
      const unknown = unknownFieldOf(result.message);
      if (unknown) actions.push({ label: `Remove ${unknown}`, run: () => this.change(withoutPath(this.scenario, unknown), { render: true }), role: "remove-unknown" });
      if (/"simulation": false/.test(result.message) && this.scenario.simulation) {
        actions.push({ label: "Switch the simulation off", run: () => this.change(withSimulation(this.scenario, false), { render: true, focus: "simulation-toggle" }), role: "simulation-off" });
      }
      if (!this.keepBanner) {
        // the message at its field is enough, unless there is a way out to offer
        if (actions.length || !placed) this.banner(result.message, [...actions, ...this.resetActions()]);
        else this.banner("");
      }
      this.status.textContent = "input refused; the figures show the last valid scenario";
      this.refused(result.message, true);
      return;
    }
    if (!this.keepBanner) this.banner("");
    this.notes.textContent = result.analysis.notes.join(" ");
    this.analysis = result.analysis;
    this.analysed = scenario;
    this.controls.showZeta();
    // a large analysis took its own task to arrive (its message is
    // deserialised on this thread): the drawing starts in a task of its own
    if (result.analysis.modes.length > LARGE_MODES) {
      await new Promise((r) => setTimeout(r, 0));
      if (this.destroyed || serial !== this.serial) return;
    }
    // where the loop's figures are drawn already (from its partial
    // analysis: the same numbers), the simulation's alone
    const which = this.partialDrawn === serial ? (f) => f.simulated : undefined;
    if (!(await this.drawFigures(result.analysis, scenario, serial, which))) return;
    this.markCurrent(true);
    if (this.highlighted && this.highlighted <= result.analysis.modes.length) this.highlightMode(this.highlighted);
    this.guide.shown(result.analysis, scenario);
    const a = result.analysis;
    this.status.textContent = `computed in ${result.ms.toFixed(1)} ms (${a.modes.length} modes, error spectrum by ${a.observer.method} solver)`;
    const loop = a.control ? ` Feedback: ${loopWords(a.control)}.` : "";
    this.announce(`Computed: ${a.modes.length} modes, ${a.observability.observable ? "observable" : "not observable"}, slowest error decay ${formatValue(a.observer.slowest_decay_rate)} 1/s.${loop}`);
    this.root.dataset.state = "ready";
    this.root.dispatchEvent(new CustomEvent("analysis", { detail: this.analysis }));
    this.report(summaryOf(result.analysis, result.ms));
  }

  /**
   * Draws the figures of `analysis` (those `which` picks) in slices
   * (panels.js); a newer edit or a newer drawing stops it: false then.
   */
  drawFigures(analysis, scenario, serial, which = () => true) {
    return this.panels.draw(analysis, scenario, which, () => this.destroyed || serial !== this.serial);
  }

  /**
   * The analysis of a loop with spillover without its simulation, which is
   * still being computed: the figures that do not read the simulation show
   * it (the verdict among them), the simulation's keep the last ones and
   * the note says so.
   */
  async showPartial(analysis, scenario, serial) {
    if (!(await this.drawFigures(analysis, scenario, serial, (f) => !f.simulated))) return;
    this.partialDrawn = serial;
    this.root.dataset.state = "simulating";
    this.staleNote.hidden = false;
    this.staleNote.textContent = "The loop's figures show this scenario; the simulation's are still being computed and show the last one.";
    const c = analysis.control;
    if (c) this.announce(`The loop computed: ${loopWords(c)}; simulating.`);
  }

  /** Keeps the summary a host reads back and announces it ("summary" on the root). */
  report(summary) {
    this.summary = summary;
    this.root.dispatchEvent(new CustomEvent("summary", { detail: summary }));
  }

  /** Draws every figure again as it is (a theme change: nothing recomputed). */
  redraw() {
    this.panels.redraw();
  }

  /** True when the figures show the scenario the fields hold. */
  get current() {
    return this.root.dataset.current === "true";
  }

  /** A one-line answer in the status line (and to screen readers). */
  say(text) {
    this.status.textContent = text;
    this.announce(text);
  }

  async importFile(input) {
    const file = input.files && input.files[0];
    input.value = "";
    if (!file) return;
    let value;
    try {
      value = JSON.parse(await file.text());
      if (typeof value !== "object" || value === null || Array.isArray(value)) throw new Error("not a JSON object");
    } catch (e) {
      this.banner(`${file.name}: cannot import (${e.message})`);
      return;
    }
    this.remember(null);
    await this.load(value, file.name);
    this.root.dispatchEvent(new CustomEvent("scenariochange", { detail: clone(this.scenario) }));
  }

  /** Ends the worker, the timers, the animation and every listener; empties the root. */
  destroy() {
    if (this.destroyed) return;
    this.destroyed = true;
    clearInterval(this.timer);
    clearTimeout(this.lookTimer);
    this.computer.destroy();
    for (const cleanup of this.cleanups.splice(0)) cleanup();
    this.panels.destroy();
    this.root.replaceChildren();
    this.root.classList.remove("bo-widget");
    delete this.root.dataset.state;
    delete this.root.dataset.current;
  }
}

/**
 * Puts a widget into `element`; returns it (getScenario, setScenario, load,
 * undo, reset, destroy). Options: `hash` keeps the scenario in the URL hash
 * (true: under "scenario"; a string: under that key); `name` prefixes
 * exported files.
 */
export function mount(target, scenario = {}, options = {}) {
  return new Widget(target, scenario, options);
}
