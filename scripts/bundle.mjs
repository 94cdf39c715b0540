// Builds dist/beam-observer.js: one ES module holding the front end (www/),
// the worker, the wasm core (gzipped, inlined by esbuild's binary loader,
// inflated by DecompressionStream) and the stylesheet (text loader), so that
// it runs from a blob: or data: URL, a CDN or a file next to a page.
// www/ stays the one source: only platform.js is swapped for
// platform-inline.js. Fails if anything in the output would make a request
// of its own (import.meta, fetch, a relative URL).
// Usage: node scripts/bundle.mjs (after scripts/build.sh wrote pkg/)
import * as esbuild from "esbuild";
import { gzipSync } from "node:zlib";
import { mkdirSync, readFileSync, statSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";

const root = new URL("../", import.meta.url).pathname;
const www = join(root, "www");
const out = join(root, "dist", "beam-observer.js");

// the worker as the text of its own bundle (a classic worker: an IIFE)
const worker = await esbuild.build({
  entryPoints: [join(www, "worker.js")],
  bundle: true,
  format: "iife",
  minify: true,
  write: false,
  logLevel: "warning",
  // the glue's default init (import.meta.url, fetch) is never imported
  // (the worker uses initSync) and is dropped; the check below proves it
  logOverride: { "empty-import-meta": "silent" },
});

const wasm = readFileSync(join(root, "pkg", "beam_observer_bg.wasm"));
const wasmGzip = gzipSync(wasm, { level: 9 });

const inline = {
  name: "beam-observer-inline",
  setup(build) {
    build.onResolve({ filter: /^\.\/platform\.js$/ }, (args) => ({ path: join(args.resolveDir, "platform-inline.js") }));
    build.onResolve({ filter: /^beam-observer:/ }, (args) => ({ path: args.path, namespace: "beam-observer" }));
    build.onLoad({ filter: /^beam-observer:wasm$/, namespace: "beam-observer" }, () => ({ contents: wasmGzip, loader: "binary" }));
    build.onLoad({ filter: /^beam-observer:worker$/, namespace: "beam-observer" }, () => ({ contents: worker.outputFiles[0].text, loader: "text" }));
  },
};

const result = await esbuild.build({
  entryPoints: [join(www, "beam-observer.js")],
  bundle: true,
  format: "esm",
  minify: true,
  write: false,
  loader: { ".css": "text" },
  plugins: [inline],
  legalComments: "none",
  logLevel: "warning",
});
const text = result.outputFiles[0].text;

// nothing in the module may reach for a file of its own (the wasm's import
// namespace "./beam_observer_bg.js" is a key of its import object, not a URL)
const forbidden = [/import\.meta/, /\bfetch\s*\(/, /new URL\s*\(/, /["'`]\.{1,2}\//, /importScripts/];
const checked = text.replaceAll('"./beam_observer_bg.js"', "");
const found = forbidden.filter((pattern) => pattern.test(checked));
if (found.length) {
  console.error(`dist/beam-observer.js would make requests of its own: ${found.join(", ")}`);
  process.exit(1);
}

mkdirSync(dirname(out), { recursive: true });
writeFileSync(out, text);
const kb = (n) => `${(n / 1024).toFixed(1)} KiB`;
console.log(
  `dist/beam-observer.js: ${kb(statSync(out).size)} (${kb(gzipSync(text, { level: 9 }).length)} gzipped); ` +
    `wasm ${kb(wasm.length)} -> ${kb(wasmGzip.length)} gzipped inside; worker ${kb(worker.outputFiles[0].text.length)}`,
);
