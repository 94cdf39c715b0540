// The page's redraw after a slider change, in headless chromium (after
// scripts/build.sh): the paper preset with the LQR on, its state-weight
// slider moved, timed from the input event to the Bode figure drawn again
// (its data-version changes when it is given new data) and to the whole
// widget being ready; and the Bode figure's own drawing (show) alone.
// Medians of 40 moves. Then the longest main-thread task of a page at
// N = 2000 (the browser suite checks what keeps it short, the table's
// window of rows and the sliced drawing; the time is measured here).
// Usage: node benches/page.mjs
import { launch, port as pickPort, serve } from "../tests/browser.mjs";
import os from "node:os";

const port = pickPort(18700);
await serve(port);
const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1400, height: 1700 } });
await page.goto(`http://127.0.0.1:${port}/`);
const ready = () => page.waitForFunction(() => document.querySelector(".bo-widget")?.dataset.state === "ready", null, { timeout: 30000 });
await ready();
await page.selectOption('[data-role="control-kind"]', "lqr");
await ready();

const times = await page.evaluate(async () => {
  const slider = document.querySelector('[data-log-path="control.state_weight"]');
  const bode = document.querySelector('[data-role="bode"] .bo-plot');
  const widget = document.querySelector(".bo-widget");
  const moves = { bode: [], ready: [], first: [], compute: [] };
  const w = widget.beamObserver;
  const error = document.querySelector('[data-role="error"] .bo-plot');
  for (let i = 0; i < 40; i++) {
    let started = 0;
    // attribute changes are heard in the same task (a microtask), not by polling
    const done = new Promise((resolve) => {
      const seen = new Set();
      const observer = new MutationObserver((records) => {
        for (const r of records) {
          const at = performance.now() - started;
          if (r.target === error && !seen.has("first")) {
            seen.add("first");
            moves.first.push(at);
          }
          if (r.target === bode && !seen.has("bode")) {
            seen.add("bode");
            moves.bode.push(at);
          }
          if (r.target === widget && widget.dataset.state === "ready" && seen.has("bode")) {
            moves.ready.push(at);
            moves.compute.push(Number(w.status.textContent.match(/computed in ([0-9.]+) ms/)[1]));
            observer.disconnect();
            resolve();
          }
        }
      });
      observer.observe(widget, { attributes: true, attributeFilter: ["data-state"] });
      for (const target of [error, bode]) observer.observe(target, { attributes: true, attributeFilter: ["data-version"] });
    });
    started = performance.now();
    slider.value = String(-1 + (i % 20) * 0.1);
    slider.dispatchEvent(new Event("input", { bubbles: true }));
    await done;
    await new Promise((r) => setTimeout(r, 50));
  }
  // the Bode figure's show() alone, on the analysis shown
  const figure = w.figure("bode");
  const draws = [];
  for (let i = 0; i < 40; i++) {
    const t = performance.now();
    figure.show(w.analysis, w.analysed);
    draws.push(performance.now() - t);
  }
  return { ...moves, draw: draws };
});
const median = (a) => [...a].sort((x, y) => x - y)[a.length >> 1];
console.log(`chromium (headless), ${os.cpus()[0].model}, ${os.cpus().length} cores; paper preset with the LQR, 40 slider moves`);
for (const [name, key] of [["the analysis in the worker (its own clock)", "compute"], ["slider input -> Fig. 1 drawn again", "first"], ["slider input -> Bode figure drawn again", "bode"], ["slider input -> every figure drawn (ready)", "ready"], ["the Bode figure's show() alone", "draw"]]) {
  console.log(`${name.padEnd(48)} median ${median(times[key]).toFixed(1)} ms  (min ${Math.min(...times[key]).toFixed(1)}, max ${Math.max(...times[key]).toFixed(1)})`);
}

// N = 2000 without simulation: the main thread's long tasks (the Long Tasks
// API reports every task over 50 ms) while the page computes and draws it
// and three gains after it, and while the mode table is scrolled; five runs
const longest = [];
for (let run = 0; run < 5; run++) {
  const big = await browser.newPage({ viewport: { width: 1400, height: 1700 } });
  await big.goto(`http://127.0.0.1:${port}/`);
  const bigReady = () => big.waitForFunction(() => document.querySelector(".bo-widget")?.dataset.state === "ready", null, { timeout: 60000 });
  await bigReady();
  await big.click('[data-role="simulation-toggle"]');
  await bigReady();
  await big.evaluate(() => {
    window.longTasks = [];
    new PerformanceObserver((list) => window.longTasks.push(...list.getEntries().map((e) => e.duration))).observe({ type: "longtask", buffered: false });
  });
  const fill = (path, value) => big.locator(`[data-path="${path}"]`).fill(String(value));
  await fill("modes", 2000);
  await big.waitForFunction(() => document.querySelector('[data-role="summary"]').textContent.includes("of 4000"), null, { timeout: 60000 });
  await bigReady();
  for (const gamma of [4, 5, 6]) {
    await fill("observer.gamma[0]", gamma);
    await bigReady();
  }
  await big.locator(".bo-table-wrap").evaluate((e) => (e.scrollTop = 20000));
  await big.waitForTimeout(300);
  const tasks = await big.evaluate(() => window.longTasks);
  longest.push(tasks.length ? Math.max(...tasks) : 0);
  await big.close();
}
console.log(`${"N = 2000, no simulation: the longest task over 50 ms".padEnd(48)} median ${median(longest).toFixed(0)} ms  (runs: ${longest.map((d) => d.toFixed(0)).join(", ")}; 0 = none over 50 ms)`);
await browser.close();
process.exit(0);
