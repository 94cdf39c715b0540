// The widget's public module: what a page imports from www/ and what
// dist/beam-observer.js (the same code, bundled with the worker, the wasm
// core and the stylesheet inside) exports.
//
// - mount(element, scenario, options) -> widget (getScenario, setScenario,
//   load, undo, reset, destroy)
// - view(scenario, {invalidation}) -> an Observable view ({scenario, summary})
// - the custom element <beam-observer-widget>
// - default: the anywidget module {initialize, render}

export { Widget, mount } from "./widget.js";
export { BeamObserverElement, view } from "./element.js";
export { default } from "./anywidget.js";
