// The embeddable widget: `mount(element, scenario, options)` or the custom
// element <beam-observer-widget>. Wires state, controls, the worker and the
// figures: every change recomputes (latest first) and redraws; a refused
// scenario shows its message at the control it names and the last good
// figures stay.

import { Computer } from "./compute.js";
import { Controls } from "./controls.js";
import { seriesColumns, toCsv } from "./csv.js";
import { addSensor, clone, completeScenario as complete, decodeHash, encodeHash, fieldOfError, requestFor, withNumber } from "./state.js";
import { BeamAnimation, EigenvaluePlot, ErrorPlot, KalmanPlot, ModeErrorPlot, ModeTable, PlacementMap, ShapePlot, TuningPlot, element } from "./views.js";

const STYLESHEET = new URL("./widget.css", import.meta.url).href;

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
   * @param {{hash?: boolean}} options hash: keep the scenario in the page's URL hash
   */
  constructor(root, scenario, options = {}) {
    this.root = root;
    this.options = options;
    this.computer = new Computer();
    this.analysis = null;
    this.build();
    let initial = scenario;
    if (options.hash) {
      const fromHash = decodeHash(location.hash);
      if (fromHash && fromHash.scenario) initial = fromHash.scenario;
      else if (fromHash && fromHash.error) this.banner(fromHash.error);
      window.addEventListener("hashchange", () => {
        if (location.hash === this.hash) return;
        const next = decodeHash(location.hash);
        if (next && next.scenario) this.setScenario(complete(next.scenario), { render: true });
      });
    }
    this.setScenario(complete(initial), { render: true });
  }

  build() {
    this.root.classList.add("bo-widget");
    if (!document.querySelector(`link[href="${STYLESHEET}"]`)) {
      document.head.append(element("link", { rel: "stylesheet", href: STYLESHEET }));
    }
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
      element("div", { class: "bo-top" }, this.status, tools),
      this.message,
      element("div", { class: "bo-layout" }, controls, figures),
    );
    this.controls = new Controls(controls, {
      onNumber: (path, value) => {
        const next = withNumber(this.scenario, path, value);
        this.setScenario(next, { path });
        this.controls.sync(next, path);
      },
      onScenario: (s) => this.setScenario(complete(s), { render: true }),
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
      this.setScenario(s, { render: true });
    });
    this.placement = new PlacementMap(panel("placement"), (kind, at) => this.setScenario(addSensor(this.scenario, kind, at), { render: true }));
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

  setScenario(scenario, { render = false } = {}) {
    this.scenario = scenario;
    if (render) this.controls.render(scenario);
    else this.controls.scenario = scenario;
    if (this.options.hash) {
      this.hash = encodeHash(scenario);
      history.replaceState(null, "", this.hash);
    }
    this.compute();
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
    if (result.stale) return;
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
      return;
    }
    this.banner(result.analysis.notes.join(" "));
    this.analysis = result.analysis;
    this.analysed = scenario;
    this.draw();
    this.status.textContent = `computed in ${result.ms.toFixed(1)} ms (${result.analysis.modes.length} modes, error spectrum by ${result.analysis.observer.method} solver)`;
    this.root.dataset.state = "ready";
    this.root.dispatchEvent(new CustomEvent("analysis", { detail: this.analysis }));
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
      this.setScenario(complete(value), { render: true });
    } catch (e) {
      this.banner(`${file.name}: cannot import (${e.message})`);
    }
  }
}

/** Puts a widget into `element`; returns it (getScenario, setScenario). */
export function mount(target, scenario = {}, options = {}) {
  return new Widget(target, scenario, options);
}

/** <beam-observer-widget scenario='{"modes": 8}' hash></beam-observer-widget> */
class BeamObserverElement extends HTMLElement {
  connectedCallback() {
    if (this.widget) return;
    let scenario = {};
    const attribute = this.getAttribute("scenario");
    if (attribute) {
      try {
        scenario = JSON.parse(attribute);
      } catch (e) {
        this.textContent = `beam-observer-widget: the scenario attribute is not valid JSON (${e.message})`;
        return;
      }
    }
    this.widget = mount(this, scenario, { hash: this.hasAttribute("hash") });
  }
}

if (!customElements.get("beam-observer-widget")) customElements.define("beam-observer-widget", BeamObserverElement);
