// The bundle's platform (see platform.js): the wasm core, the worker and the
// stylesheet all travel inside dist/beam-observer.js, so that it runs when
// imported from a blob: or data: URL, from a CDN or from a file, with no
// request of its own. The build (scripts/bundle.mjs) supplies the three
// imports below: the gzipped wasm by esbuild's binary loader, the worker
// as the text of its own bundle, the stylesheet by the text loader.

import wasmGzip from "beam-observer:wasm";
import workerSource from "beam-observer:worker";
import css from "./widget.css";

let compiled = null;
let workerUrl = null;

/** The wasm core, inflated and compiled once per page, handed to every worker. */
export function wasmModule() {
  if (!compiled) {
    const inflated = new Blob([wasmGzip]).stream().pipeThrough(new DecompressionStream("gzip"));
    compiled = new Response(inflated).arrayBuffer().then((bytes) => WebAssembly.compile(bytes));
  }
  return compiled;
}

/** A new (classic) worker from the bundled worker script. */
export function createWorker() {
  workerUrl = workerUrl || URL.createObjectURL(new Blob([workerSource], { type: "text/javascript" }));
  return new Worker(workerUrl);
}

/** A <style> with the widget's stylesheet, placed inside its root. */
export function styleNode() {
  const style = document.createElement("style");
  style.textContent = css;
  return style;
}
