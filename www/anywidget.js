// The anywidget front end (Jupyter, JupyterLab, Notebook 7, VS Code, Colab,
// marimo), over the model's traits (contract.md, "Notebook hosts"):
// - `scenario`: set from Python, every view loads it; edits in a view go
//   back to Python, debounced;
// - `summary`, `error`: written after every computation, by one view of the
//   model at a time (a widget shown in two cells reports once).
// `initialize` sets up that per-model bookkeeping; `render` mounts one widget
// per view and returns its cleanup, which ends the widget's worker.

import { mount } from "./widget.js";

/** Edits reach the kernel at most this often. */
const SEND_AFTER_MS = 300;

/** Per model: its live views, the first of which reports the summary. */
const views = new WeakMap();

function report(model, summary) {
  model.set("summary", summary);
  model.set("error", summary.error);
  model.save_changes();
}

function initialize({ model }) {
  views.set(model, []);
  return () => views.delete(model);
}

function render({ model, el }) {
  if (!views.has(model)) views.set(model, []);
  const live = views.get(model);
  const initial = model.get("scenario") || {};
  // the scenario last exchanged with the kernel, as JSON: a change event
  // carrying it is our own echo
  let exchanged = JSON.stringify(initial);
  const widget = mount(el, initial);
  live.push(widget);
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
      exchanged = JSON.stringify(event.detail);
      model.set("scenario", event.detail);
      model.save_changes();
    }, SEND_AFTER_MS);
  };
  const computed = (event) => {
    if (live[0] === widget) report(model, event.detail);
  };
  el.addEventListener("scenariochange", edited);
  el.addEventListener("summary", computed);
  return () => {
    clearTimeout(timer);
    model.off("change:scenario", fromKernel);
    el.removeEventListener("scenariochange", edited);
    el.removeEventListener("summary", computed);
    live.splice(live.indexOf(widget), 1);
    widget.destroy();
    // the next view, if any, reports from now on
    if (live[0] && live[0].summary) report(model, live[0].summary);
  };
}

export default { initialize, render };
