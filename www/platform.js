// Where the page finds what the widget needs besides its own modules: the
// worker script, the compiled wasm core and the stylesheet, as files next
// to these modules (www/, pkg/). The self-contained bundle
// (dist/beam-observer.js) replaces this module with platform-inline.js,
// which carries all three inside it; every other module is the same.

let compiled = null;

/**
 * The compiled wasm core, compiled once per page and handed to every
 * worker. A host that serves .wasm with the wrong MIME type still works
 * (compileStreaming refuses it; the bytes are compiled instead).
 */
export function wasmModule() {
  if (!compiled) {
    const url = new URL("../pkg/beam_observer_bg.wasm", import.meta.url);
    compiled = WebAssembly.compileStreaming(fetch(url)).catch(async () => {
      const response = await fetch(url);
      if (!response.ok) throw new Error(`cannot load ${url} (HTTP ${response.status})`);
      return WebAssembly.compile(await response.arrayBuffer());
    });
  }
  return compiled;
}

/** A new worker running www/worker.js. */
export function createWorker() {
  return new Worker(new URL("./worker.js", import.meta.url), { type: "module" });
}

/** The node that styles a widget, placed inside its root (works in a shadow root). */
export function styleNode() {
  const link = document.createElement("link");
  link.rel = "stylesheet";
  link.href = new URL("./widget.css", import.meta.url).href;
  return link;
}
