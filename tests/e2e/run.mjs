// Browser tests: serve the built page on loopback, drive Debian's chromium
// with playwright-core, check what a user sees, save screenshots to
// tests/e2e/artifacts/. Fails on any console error or failed request.

import { PAPER, Suite, launch, port as pickPort, serve } from "../browser.mjs";
import { FIGURES } from "../../www/figures.js";
import { controlTests } from "./control.mjs";
import { frequencyTests } from "./frequency.mjs";
import { accessTests, layoutTests, pathTests, readmeTests, schematicTests, storyTests } from "./story.mjs";
import { truthTests } from "./truth.mjs";
import assert from "node:assert/strict";

const suite = new Suite("e2e");
const artifacts = suite.artifacts;
const port = pickPort(18000);
const base = `http://127.0.0.1:${port}/`;
const server = await serve(port);
const browser = await launch();

async function newPage(url = base, viewport = { width: 1400, height: 1700 }) {
  const page = suite.watch(await browser.newPage({ viewport, deviceScaleFactor: 2 }));
  await page.goto(url);
  await ready(page);
  return page;
}

/** Waits until the widget has finished an analysis (or refused one). */
async function ready(page, states = ["ready"]) {
  await page.waitForFunction((s) => {
    const w = document.querySelector(".bo-widget");
    return w && s.includes(w.dataset.state);
  }, states, { timeout: 30000 });
}

async function tableLambdas(page) {
  return page.$$eval('[data-role="mode-table"] td[data-col="lambda"]', (cells) => cells.map((c) => Number(c.textContent)));
}

/** Per canvas: how many distinct colours it holds (a blank one has 1). */
/** The number of colours in each figure's canvas, by its panel's role (figures.js). */
async function canvasColours(page) {
  return page.$$eval(".bo-panel", (panels) => Object.fromEntries(panels.filter((p) => p.querySelector(".bo-plot canvas")).map((p) => {
    const c = p.querySelector(".bo-plot canvas");
    const data = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    for (let i = 0; i < data.length; i += 4 * 97) colours.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
    return [p.dataset.role, colours.size];
  })));
}

/** A fingerprint of each figure's canvas, by its panel's role. */
async function canvasHashes(page) {
  return page.$$eval(".bo-panel", (panels) => Object.fromEntries(panels.filter((p) => p.querySelector("canvas")).map((p) => {
    const url = p.querySelector("canvas").toDataURL();
    return [p.dataset.role, url.length + ":" + url.slice(-64)];
  })));
}

async function fill(page, path, value) {
  const input = page.locator(`[data-path="${path}"]`);
  // its section opened first (some start closed)
  await input.evaluate((el) => { const d = el.closest("details"); if (d) d.open = true; });
  await input.fill(String(value));
}

const test = (name, body) => suite.test(name, body);

await test("the mode table shows the paper preset's eigenvalues", async () => {
  const page = await newPage();
  const lambdas = await tableLambdas(page);
  assert.equal(lambdas.length, 6);
  lambdas.forEach((l, j) => assert.ok(Math.abs(l - PAPER[j]) / PAPER[j] < 1e-5, `lambda_${j + 1} = ${l}`));
  await page.screenshot({ path: `${artifacts}paper-preset.png`, fullPage: true });
  await page.close();
});

await test("every plot canvas has been drawn", async () => {
  const page = await newPage();
  await page.waitForTimeout(300);
  const colours = await canvasColours(page);
  const plotted = FIGURES.filter((f) => f.id !== "table");
  assert.deepEqual(Object.keys(colours), plotted.map((f) => f.id), "a canvas per figure of the registry, in its order");
  // the optional ones (the feedback's, the Kalman comparison) are hidden until switched on
  for (const f of plotted) assert.ok(f.optional || colours[f.id] > 3, `${f.id} looks blank (${colours[f.id]} colours)`);
  await page.close();
});

await test("changing the number of modes and gamma updates table and plots", async () => {
  const page = await newPage();
  const before = await canvasHashes(page);
  await fill(page, "modes", 9);
  await page.waitForFunction(() => document.querySelectorAll('[data-role="mode-table"] tbody tr').length === 9);
  await ready(page);
  const lambdas = await tableLambdas(page);
  assert.equal(lambdas.length, 9);
  PAPER.forEach((l, j) => assert.ok(Math.abs(lambdas[j] - l) / l < 1e-5));
  const decayBefore = await page.$$eval('[data-role="mode-table"] tbody tr td:nth-child(7)', (c) => c.map((x) => x.textContent));
  await fill(page, "observer.gamma[0]", 30);
  await page.waitForFunction((d) => {
    const now = [...document.querySelectorAll('[data-role="mode-table"] tbody tr td:nth-child(7)')].map((x) => x.textContent);
    return now.length && now[0] !== d[0];
  }, decayBefore);
  await ready(page);
  await page.waitForTimeout(200);
  const after = await canvasHashes(page);
  assert.ok(after.eigenvalues !== before.eigenvalues, "eigenvalue plot redrawn for N = 9");
  assert.ok(after.error !== before.error, "error plot redrawn for the new gain");
  assert.ok(after["mode-error"] !== before["mode-error"], "mode error plot redrawn");
  await page.screenshot({ path: `${artifacts}nine-modes-gamma-30.png`, fullPage: true });
  await page.close();
});

await test("the l0 = l/2 preset marks the modes with a node there unobservable, each named as the bare beam's sine it is", async () => {
  const page = await newPage();
  await page.selectOption('[data-role="preset"]', "half");
  await page.waitForFunction(() => document.querySelectorAll("tr.bo-unobserved").length > 0);
  await ready(page);
  const rows = await page.$$eval('[data-role="mode-table"] tbody tr', (trs) => trs.map((tr) => ({
    kind: tr.children[3].textContent, observed: tr.querySelector('[data-col="observed"]').textContent, unobservedClass: tr.classList.contains("bo-unobserved"),
    lambda: Number(tr.querySelector('[data-col="lambda"]').textContent),
  })));
  const EI_rho = 7.1e10 * 1.6875e-10 / 0.5985;
  const unobserved = rows.filter((r) => r.unobservedClass);
  assert.equal(unobserved.length, 3, "the bare beam's modes 2, 4, 6 among the first 6");
  for (const r of unobserved) {
    assert.equal(r.observed, "NO");
    const n = Math.round(Math.sqrt(Math.sqrt(r.lambda / EI_rho)) * 1.875 / Math.PI);
    assert.equal(n % 2, 0, `lambda ${r.lambda} is lambda_${n}^0`);
    assert.equal(r.kind, `node: sin ${n}πx/l`, "the table names the sine");
  }
  assert.match(await page.$eval('[data-role="preset"] option[value="half"]', (o) => o.textContent), /node there/, "the preset's words agree with the table");
  assert.match(await page.textContent('[data-role="why"]'), /^Not observable: no sensor sees modes 1 \(sin 2πx\/l\), 4 \(sin 4πx\/l\), 6 \(sin 6πx\/l\)/);
  assert.ok(await page.$eval('[data-role="use-best-gamma"]', (b) => b.hidden), "no best gain offered: none helps");
  const summary = await page.textContent('[data-role="summary"]');
  assert.match(summary, /Not observable/);
  await page.screenshot({ path: `${artifacts}half-length.png`, fullPage: true });
  await page.selectOption('[data-role="preset"]', "half_gauge");
  await page.waitForFunction(() => document.querySelectorAll("tr.bo-unobserved").length === 0);
  await ready(page);
  assert.match(await page.textContent('[data-role="summary"]'), /^Observable/);
  await page.close();
});

await test("an invalid value shows the inline message and keeps the plots", async () => {
  const page = await newPage();
  await page.waitForTimeout(200);
  const before = await canvasHashes(page);
  const lambdasBefore = await tableLambdas(page);
  await fill(page, "beam.l0", 2.5);
  await ready(page, ["refused"]);
  const message = await page.textContent('[data-error-for="beam.l0"]');
  assert.match(message, /^beam\.l0: must lie strictly between 0 and l/);
  assert.deepEqual(await tableLambdas(page), lambdasBefore);
  // every figure kept as it was (the beam animation runs on, and the configuration's beam bends with it)
  const { beam: _, schematic: _s, ...kept } = await canvasHashes(page);
  const { beam: __, schematic: __s, ...was } = before;
  assert.deepEqual(kept, was, "every figure kept as it was");
  await page.screenshot({ path: `${artifacts}invalid-l0.png`, fullPage: true });
  await fill(page, "beam.l0", "");
  assert.match(await page.textContent('[data-error-for="beam.l0"]'), /must be a finite number/);
  await fill(page, "beam.l0", 1.4);
  await ready(page);
  assert.equal(await page.textContent('[data-error-for="beam.l0"]'), "");
  await page.close();
});

await test("a URL with a scenario in its hash restores that scenario", async () => {
  const scenario = { beam: { m: 0.09 }, modes: 4, observer: { gamma: 7 } };
  const page = await newPage(`${base}#scenario=${encodeURIComponent(JSON.stringify(scenario))}`);
  assert.equal(await page.inputValue('[data-path="beam.m"]'), "0.09");
  assert.equal(await page.inputValue('[data-path="modes"]'), "4");
  assert.equal(await page.inputValue('[data-path="observer.gamma[0]"]'), "7");
  assert.equal((await tableLambdas(page)).length, 4);
  // and edits go back into the hash
  await fill(page, "modes", 5);
  await page.waitForFunction(() => document.querySelectorAll('[data-role="mode-table"] tbody tr').length === 5);
  const hash = await page.evaluate(() => location.hash);
  assert.equal(JSON.parse(decodeURIComponent(hash.replace("#scenario=", ""))).modes, 5);
  await page.close();
});

await test("a heavy request does not freeze the page", async () => {
  const page = await newPage();
  await fill(page, "simulation.samples", 100000);
  await fill(page, "modes", 60);
  await page.waitForTimeout(150);
  // the main thread answers while the worker computes
  const t0 = Date.now();
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
  assert.ok(Date.now() - t0 < 1000, "main thread blocked");
  await ready(page);
  assert.match(await page.textContent('[data-role="summary"]'), /rank 120 of 120/);
  await page.close();
});

await test("use best gamma applies the sweep's maximiser", async () => {
  const page = await newPage();
  const rateBefore = await page.evaluate(() => document.querySelector('[data-role="summary"]').textContent);
  assert.match(await page.textContent('[data-role="why"]'), /Mode 4 decays slowest/);
  await page.click('[data-role="use-best-gamma"]');
  await page.waitForFunction(() => Number(document.querySelector('[data-path="observer.gamma[0]"]').value) > 1000);
  await ready(page);
  const gamma = Number(await page.inputValue('[data-path="observer.gamma[0]"]'));
  assert.ok(gamma > 1e4 && gamma < 1e7, `best gamma ${gamma}`);
  const rateAfter = await page.textContent('[data-role="summary"]');
  const rate = (t) => Number(/decay ([0-9.e+-]+) 1\/s/.exec(t)[1]);
  assert.ok(rate(rateAfter) > 1e4 * rate(rateBefore), `${rateBefore} -> ${rateAfter}`);
  await page.screenshot({ path: `${artifacts}best-gamma.png`, fullPage: true });
  await page.close();
});

await test("clicking the placement map adds a sensor there", async () => {
  const page = await newPage();
  await page.selectOption('[data-role="placement-kind"]', "strain");
  await page.locator('[data-role="placement"] canvas').scrollIntoViewIfNeeded();
  const box = await page.locator('[data-role="placement"] canvas').boundingBox();
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  await page.waitForFunction(() => document.querySelectorAll("[data-sensor]").length === 2);
  await ready(page);
  const at = Number(await page.inputValue('[data-path="sensors[1].at"]'));
  assert.ok(at > 0.5 && at < 1.4, `sensor at ${at}`);
  assert.equal(await page.inputValue('[data-path="observer.gamma[1]"]'), "0.001");
  await page.close();
});

await test("the Kalman filter comparison draws both observers on noisy data", async () => {
  const page = await newPage();
  await page.evaluate(() => (document.querySelector('details[data-section="kalman"]').open = true));
  await page.check('[data-role="kalman-toggle"]');
  await page.waitForFunction(() => /Kalman filter/.test(document.querySelector('[data-role="kalman-summary"]').textContent));
  await ready(page);
  const summary = await page.textContent('[data-role="kalman-summary"]');
  const rates = [...summary.matchAll(/([0-9.]+(?:e[-+]?[0-9]+)?) 1\/s/g)].map((m) => Number(m[1]));
  assert.ok(rates[0] > 1e3 * rates[1], summary);
  assert.match(summary, /solved by the secular equation/);
  const colours = await canvasColours(page);
  assert.ok(colours.kalman > 3, "Kalman plot drawn");
  assert.match(await page.evaluate(() => location.hash), /kalman/);
  await page.screenshot({ path: `${artifacts}kalman.png`, fullPage: true });
  await page.close();
});

await test("two widgets embed on one page", async () => {
  const page = await newPage(`${base}tests/e2e/embed.html`);
  await page.waitForFunction(() => [...document.querySelectorAll(".bo-widget")].every((w) => w.dataset.state === "ready"));
  const counts = await page.$$eval(".bo-widget", (ws) => ws.map((w) => w.querySelectorAll('[data-role="mode-table"] tbody tr').length));
  assert.deepEqual(counts, [3, 6]);
  await page.screenshot({ path: `${artifacts}embed.png`, fullPage: true });
  await page.close();
});

await truthTests({ test, newPage, ready, base, artifacts, fill, tableLambdas });
await controlTests({ test, newPage, ready, artifacts, fill, base });
await frequencyTests({ test, newPage, ready, artifacts, fill });
await storyTests({ test, newPage, ready, base, artifacts, fill, browser, suite });
await pathTests({ test, newPage, ready, base, artifacts, fill, browser, suite });
await layoutTests({ test, ready, base, artifacts, browser, suite });
await accessTests({ test, ready, base, browser, suite });
await schematicTests({ test, newPage, ready, artifacts });
await readmeTests({ test, ready, base, artifacts, browser, suite });

await browser.close();
server.kill();
process.exit(suite.finish());
