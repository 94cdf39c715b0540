// The widget's public module: what a page imports from www/ and what
// dist/beam-observer.js (the same code, bundled with the worker, the wasm
// core and the stylesheet inside) exports.
//
// - mount(element, scenario, options) -> widget (getScenario, setScenario,
//   load, destroy)
// - view(scenario, {invalidation}) -> an Observable view ({scenario, summary})
// - the custom element <beam-observer-widget>
// - default: the anywidget module {render}

export { BeamObserverElement, Widget, mount, view } from "./widget.js";
export { default } from "./anywidget.js";
