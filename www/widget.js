// The embeddable widget: `mount(element, scenario, options)` or the custom
// element <beam-observer-widget>. Wires state, controls, the worker and the
// figures: every change recomputes (latest first) and redraws; a refused
// scenario shows its message at the control it names and the last good
// figures stay.

import { Computer } from "./compute.js";
import { Controls } from "./controls.js";
import { seriesColumns, toCsv } from "./csv.js";
import { styleNode } from "./platform.js";
import { addSensor, clone, completeScenario as complete, decodeHash, encodeHash, fieldOfError, requestFor, summaryOf, withNumber } from "./state.js";
import { BeamAnimation, EigenvaluePlot, ErrorPlot, KalmanPlot, ModeErrorPlot, ModeTable, PlacementMap, ShapePlot, TuningPlot, element } from "./views.js";

function download(name, blob) {
  const a = element("a", { href: URL.createObjectURL(blob), download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

export class Widget {
  /**
   * @param {HTMLElement} root
   * @param {object} scenario a scenario of contract.md (partial is fine)
   * @param {{hash?: boolean | string}} options hash: keep the scenario in the
   *   page's URL hash, under the key "scenario" (true) or the key given
   */
  constructor(root, scenario, options = {}) {
    this.root = root;
    this.options = options;
    this.hashKey = options.hash === true ? "scenario" : options.hash || null;
    this.computer = new Computer();
    this.analysis = null;
    this.cleanups = [];
    this.build();
    let initial = scenario;
    if (this.hashKey) {
      const fromHash = decodeHash(location.hash, this.hashKey);
      if (fromHash && fromHash.scenario) initial = fromHash.scenario;
      else if (fromHash && fromHash.error) this.banner(fromHash.error);
      this.listen(window, "hashchange", () => {
        if (location.hash === this.hash) return;
        const next = decodeHash(location.hash, this.hashKey);
        if (next && next.scenario) this.setScenario(complete(next.scenario), { render: true });
      });
    }
    this.setScenario(complete(initial), { render: true });
  }

  /** addEventListener, removed again by destroy(). */
  listen(target, type, handler) {
    target.addEventListener(type, handler);
    this.cleanups.push(() => target.removeEventListener(type, handler));
  }

  build() {
    this.root.classList.add("bo-widget");
    this.status = element("div", { class: "bo-status", "data-role": "status", "aria-live": "polite" });
    this.message = element("div", { class: "bo-banner", "data-role": "banner", role: "alert" });
    const controls = element("form", { class: "bo-controls", "data-role": "controls" });
    controls.addEventListener("submit", (e) => e.preventDefault());
    const figures = element("div", { class: "bo-figures" });
    const panel = (role) => {
      const p = element("div", { class: "bo-panel", "data-role": role });
      figures.append(p);
      return p;
    };
    const tools = element("div", { class: "bo-tools" });
    const file = element("input", { type: "file", accept: "application/json,.json", hidden: "" });
    file.addEventListener("change", () => this.importFile(file));
    tools.append(
      this.tool("Export scenario JSON", () => this.exportScenario(), "export-json"),
      this.tool("Import JSON…", () => file.click(), "import-json"),
      this.tool("Series CSV", () => this.exportCsv(), "export-csv"),
      this.tool("Plots PNG", () => this.exportPngs(), "export-png"),
      file,
    );
    this.root.replaceChildren(
      styleNode(),
      element("div", { class: "bo-top" }, this.status, tools),
      this.message,
      element("div", { class: "bo-layout" }, controls, figures),
    );
    this.controls = new Controls(controls, {
      onNumber: (path, value) => {
        const next = withNumber(this.scenario, path, value);
        this.setScenario(next, { path, edited: true });
        this.controls.sync(next, path);
      },
      onScenario: (s) => this.setScenario(complete(s), { render: true, edited: true }),
      onInvalid: (path, message) => {
        this.controls.clearErrors();
        this.controls.showError(path, message);
      },
    });
    this.table = new ModeTable(panel("table"));
    this.eigen = new EigenvaluePlot(panel("eigenvalues"));
    this.shapes = new ShapePlot(panel("shapes"));
    this.error = new ErrorPlot(panel("error"));
    this.modeError = new ModeErrorPlot(panel("mode-error"));
    this.beam = new BeamAnimation(panel("beam"));
    this.tuning = new TuningPlot(panel("tuning"), (gamma) => {
      const s = clone(this.scenario);
      s.observer.gamma = gamma.map((g) => Number(g.toPrecision(6)));
      this.setScenario(s, { render: true, edited: true });
    });
    this.placement = new PlacementMap(panel("placement"), (kind, at) => this.setScenario(addSensor(this.scenario, kind, at), { render: true, edited: true }));
    this.kalman = new KalmanPlot(panel("kalman"));
    this.plots = [this.eigen.plot, this.shapes.plot, this.error.plot, this.modeError.plot, this.beam.plot, this.tuning.plot, this.placement.plot, this.kalman.plot];
  }

  tool(text, onClick, role) {
    const b = element("button", { type: "button", text, "data-role": role });
    b.addEventListener("click", onClick);
    return b;
  }

  banner(text) {
    this.message.textContent = text || "";
  }

  /** The scenario being edited (a full copy). */
  getScenario() {
    return clone(this.scenario);
  }

  /**
   * Shows and computes `scenario` (partial is fine). `edited` marks a change
   * the user made in the widget: it fires "scenariochange" on the root.
   */
  setScenario(scenario, { render = false, edited = false } = {}) {
    if (this.destroyed) return;
    this.scenario = scenario;
    if (render) this.controls.render(scenario);
    else this.controls.scenario = scenario;
    if (this.hashKey) {
      this.hash = encodeHash(scenario, this.hashKey, location.hash);
      history.replaceState(null, "", this.hash);
    }
    if (edited) this.root.dispatchEvent(new CustomEvent("scenariochange", { detail: clone(scenario) }));
    this.compute();
  }

  /** A scenario from outside (an attribute, a notebook kernel): completed, shown, computed. */
  load(scenario) {
    this.setScenario(complete(scenario), { render: true });
  }

  async compute() {
    const serial = (this.serial = (this.serial || 0) + 1);
    const scenario = clone(this.scenario);
    const started = performance.now();
    this.root.dataset.state = "computing";
    clearInterval(this.timer);
    this.timer = setInterval(() => {
      this.status.textContent = `computing… ${((performance.now() - started) / 1000).toFixed(1)} s`;
      this.status.classList.add("bo-busy");
    }, 150);
    const result = await this.computer.request(requestFor(scenario));
    if (result.stale || this.destroyed) return;
    if (serial !== this.serial) {
      // an older request finished while a newer one waits: show it, keep waiting
      if (result.ok) {
        this.analysis = result.analysis;
        this.analysed = scenario;
        this.draw();
      }
      return;
    }
    clearInterval(this.timer);
    this.status.classList.remove("bo-busy");
    this.controls.clearErrors();
    if (!result.ok) {
      this.root.dataset.state = "refused";
      const path = fieldOfError(result.message, this.controls.errorPaths);
      if (!(path && this.controls.showError(path, result.message))) this.banner(result.message);
      else this.banner("");
      this.status.textContent = "input refused; the figures show the last valid scenario";
      this.report(summaryOf(null, null, result.message));
      return;
    }
    this.banner(result.analysis.notes.join(" "));
    this.analysis = result.analysis;
    this.analysed = scenario;
    this.draw();
    this.status.textContent = `computed in ${result.ms.toFixed(1)} ms (${result.analysis.modes.length} modes, error spectrum by ${result.analysis.observer.method} solver)`;
    this.root.dataset.state = "ready";
    this.root.dispatchEvent(new CustomEvent("analysis", { detail: this.analysis }));
    this.report(summaryOf(result.analysis, result.ms));
  }

  /** Keeps the summary a host reads back and announces it ("summary" on the root). */
  report(summary) {
    this.summary = summary;
    this.root.dispatchEvent(new CustomEvent("summary", { detail: summary }));
  }

  draw() {
    const a = this.analysis;
    const s = this.analysed;
    this.table.show(a);
    this.eigen.show(a);
    this.shapes.show(a, s);
    this.tuning.show(a);
    this.placement.show(a);
    this.kalman.show(a);
    if (a.simulation) {
      this.error.show(a);
      this.modeError.show(a);
      this.beam.show(a, s);
    }
  }

  exportScenario() {
    download("scenario.json", new Blob([JSON.stringify(this.scenario, null, 2) + "\n"], { type: "application/json" }));
  }

  exportCsv() {
    if (!this.analysis) return;
    download("series.csv", new Blob([toCsv(seriesColumns(this.analysis))], { type: "text/csv" }));
  }

  exportPngs() {
    const names = ["eigenvalues", "mode-shapes", "error", "mode-error", "beam", "tuning", "placement", "kalman"];
    this.plots.forEach((plot, i) => plot.canvas.toBlob((blob) => blob && download(`${names[i]}.png`, blob), "image/png"));
  }

  async importFile(input) {
    const file = input.files && input.files[0];
    input.value = "";
    if (!file) return;
    try {
      const value = JSON.parse(await file.text());
      if (typeof value !== "object" || value === null || Array.isArray(value)) throw new Error("not a JSON object");
      this.setScenario(complete(value), { render: true, edited: true });
    } catch (e) {
      this.banner(`${file.name}: cannot import (${e.message})`);
    }
  }

  /** Ends the worker, the timers, the animation and every listener; empties the root. */
  destroy() {
    if (this.destroyed) return;
    this.destroyed = true;
    clearInterval(this.timer);
    this.computer.destroy();
    for (const cleanup of this.cleanups.splice(0)) cleanup();
    for (const plot of this.plots) plot.destroy();
    this.beam.stop();
    this.root.replaceChildren();
    this.root.classList.remove("bo-widget");
    delete this.root.dataset.state;
  }
}

/**
 * Puts a widget into `element`; returns it (getScenario, setScenario, load,
 * destroy). Options: `hash` keeps the scenario in the URL hash (true: under
 * "scenario"; a string: under that key).
 */
export function mount(target, scenario = {}, options = {}) {
  return new Widget(target, scenario, options);
}

/**
 * <beam-observer-widget scenario='{"modes": 8}' hash></beam-observer-widget>
 *
 * - `scenario` (attribute, JSON; or the property) may change at any time:
 *   the widget recomputes.
 * - `hash` keeps the scenario in the URL under the attribute's value, the
 *   element's id, or "scenario" (one key per widget).
 * - `.value` is `{scenario, summary}` (contract.md, "Notebook hosts"); an
 *   `input` event fires on the element after every computation, so that
 *   an Observable view or any page script can follow it. The controls' own
 *   input events stay inside.
 * - Removing the element ends its worker; putting it back starts a new one
 *   on the last scenario.
 */
export class BeamObserverElement extends HTMLElement {
  static get observedAttributes() {
    return ["scenario"];
  }

  constructor() {
    super();
    this.value = { scenario: null, summary: null };
    this.addEventListener("input", (e) => {
      if (e.target !== this) e.stopImmediatePropagation();
    });
    this.addEventListener("summary", (e) => {
      this.value = { scenario: this.widget ? this.widget.getScenario() : null, summary: e.detail };
      this.dispatchEvent(new Event("input", { bubbles: true }));
    });
  }

  /** The scenario to show: the attribute's JSON, or what was set as the property. */
  get scenario() {
    return this.widget ? this.widget.getScenario() : this.pending || this.parsed().scenario;
  }

  set scenario(value) {
    if (this.widget) this.widget.load(value || {});
    else this.pending = value || {};
  }

  parsed() {
    const attribute = this.getAttribute("scenario");
    if (!attribute) return { scenario: {} };
    try {
      const value = JSON.parse(attribute);
      if (typeof value !== "object" || value === null || Array.isArray(value)) throw new Error("not a JSON object");
      return { scenario: value };
    } catch (e) {
      return { scenario: {}, error: `beam-observer-widget: the scenario attribute is not a valid JSON object (${e.message})` };
    }
  }

  /** Mounts the widget (on connection, or at once for a view). */
  start() {
    clearTimeout(this.ending);
    if (this.widget) return;
    const { scenario, error } = this.parsed();
    const hash = this.hasAttribute("hash") ? this.getAttribute("hash") || this.id || "scenario" : false;
    this.widget = mount(this, this.kept || this.pending || scenario, { hash });
    this.pending = null;
    this.value = { scenario: this.widget.getScenario(), summary: null };
    if (error) this.widget.banner(error);
  }

  connectedCallback() {
    this.start();
  }

  attributeChangedCallback(name, old, value) {
    if (!this.widget || old === value) return;
    const { scenario, error } = this.parsed();
    if (error) this.widget.banner(error);
    else this.widget.load(scenario);
  }

  disconnectedCallback() {
    // a move within the page reconnects at once: end the worker only when
    // the element stays out of the document
    clearTimeout(this.ending);
    this.ending = setTimeout(() => {
      if (this.isConnected) return;
      this.destroy();
    }, 0);
  }

  /** Ends the widget now (its worker, timers, listeners). */
  destroy() {
    clearTimeout(this.ending);
    if (!this.widget) return;
    this.kept = this.widget.getScenario();
    this.widget.destroy();
    this.widget = null;
  }
}

if (typeof customElements !== "undefined" && !customElements.get("beam-observer-widget")) customElements.define("beam-observer-widget", BeamObserverElement);

/**
 * An Observable view: a live widget whose `.value` is `{scenario, summary}`,
 * firing `input` after every computation (`const beam = view(beamView({modes:
 * 8}))` in a notebook). Its worker ends when the element leaves the page
 * (a re-run cell) or when `invalidation` resolves.
 */
export function view(scenario = {}, { invalidation } = {}) {
  const el = document.createElement("beam-observer-widget");
  el.scenario = scenario;
  el.start();
  if (invalidation) invalidation.then(() => el.destroy());
  return el;
}
