// The anywidget front end (Jupyter, JupyterLab, Notebook 7, VS Code, Colab,
// marimo), over the model's traits (contract.md, "Notebook hosts"):
// - `scenario`: set from Python, every view loads it; edits in a view go
//   back to Python, debounced, as the scenario Python set with the edited
//   fields changed (scenario.js mergeEdit), never as the widget's full form;
// - `summary`, `error`: the kernel computes them (the same core, run by
//   wasmtime), so that a notebook reads them with no front end at all; the
//   views only draw (each computes what it shows in its own worker).
// `render` mounts one widget per view and returns its cleanup, which ends
// the widget's worker.

import { mount } from "./widget.js";
import { completeScenario, mergeEdit, unrenderable } from "./scenario.js";

/** Edits reach the kernel at most this often. */
const SEND_AFTER_MS = 300;

function render({ model, el }) {
  const initial = model.get("scenario") || {};
  // the scenario last exchanged with the kernel, as JSON: a change event
  // carrying it is our own echo
  let exchanged = JSON.stringify(initial);
  const widget = mount(el, initial);
  const fromKernel = () => {
    const scenario = model.get("scenario") || {};
    const text = JSON.stringify(scenario);
    if (text === exchanged) return;
    exchanged = text;
    widget.load(scenario);
  };
  model.on("change:scenario", fromKernel);
  let timer = null;
  const edited = (event) => {
    clearTimeout(timer);
    timer = setTimeout(() => {
      const given = JSON.parse(exchanged);
      const next = unrenderable(given) === null ? mergeEdit(given, completeScenario(given), event.detail) : event.detail;
      exchanged = JSON.stringify(next);
      model.set("scenario", next);
      model.save_changes();
    }, SEND_AFTER_MS);
  };
  el.addEventListener("scenariochange", edited);
  return () => {
    clearTimeout(timer);
    model.off("change:scenario", fromKernel);
    el.removeEventListener("scenariochange", edited);
    widget.destroy();
  };
}

export default { render };
