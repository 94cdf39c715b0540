// The self-contained module dist/beam-observer.js (scripts/build.sh): its
// size raw and gzipped, what inlining the wasm gzipped saves against
// inlining it as is, and in chromium the median time from import() to the
// first summary of the paper preset (module evaluation, wasm inflation and
// compilation, worker start, analysis), against the page's own modules
// (www/ with pkg/ fetched). Usage: node benches/bundle.mjs
import { readFileSync } from "node:fs";
import { gzipSync } from "node:zlib";
import os from "node:os";
import { launch, port as pickPort, root, serve } from "../tests/browser.mjs";

const bundle = readFileSync(`${root}dist/beam-observer.js`);
const wasm = readFileSync(`${root}pkg/beam_observer_bg.wasm`);
const kib = (n) => `${(n / 1024).toFixed(1)} KiB`;
const base64 = (n) => Math.ceil(n / 3) * 4;
console.log(`node ${process.version}, ${os.cpus()[0].model}, ${os.cpus().length} cores`);
console.log(`dist/beam-observer.js: ${kib(bundle.length)} raw, ${kib(gzipSync(bundle, { level: 9 }).length)} gzipped`);
console.log(`the wasm inside: ${kib(wasm.length)} raw -> ${kib(gzipSync(wasm, { level: 9 }).length)} gzipped; as base64 ${kib(base64(wasm.length))} (inlined as is) vs ${kib(base64(gzipSync(wasm, { level: 9 }).length))} (inlined gzipped)`);

const port = pickPort(23000);
const server = await serve(port);
const browser = await launch();
async function firstSummary(url, runs = 15) {
  const times = [];
  for (let i = 0; i < runs; i++) {
    const page = await browser.newPage();
    await page.goto(`http://127.0.0.1:${port}/tests/e2e/blank.html`);
    times.push(await page.evaluate(async (module) => {
      const t0 = performance.now();
      const { mount } = await import(module);
      const el = document.createElement("div");
      document.body.append(el);
      await new Promise((resolve) => {
        el.addEventListener("summary", resolve, { once: true });
        mount(el, {});
      });
      return performance.now() - t0;
    }, url));
    await page.close();
  }
  times.sort((a, b) => a - b);
  return times[times.length >> 1];
}
const page = await firstSummary(`/www/beam-observer.js`);
const bundled = await firstSummary(`/dist/beam-observer.js`);
console.log(`import() to the first summary in chromium, median of 15 fresh pages: page modules ${page.toFixed(0)} ms, bundle ${bundled.toFixed(0)} ms`);
await browser.close();
server.kill();
